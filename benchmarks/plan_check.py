"""The cost model of `plugflow plan` (analysis/plan.py) against measured runs.

Usage: .venv/bin/python benchmarks/plan_check.py [benchmarks/plan_runs.json]
           [--count plan|enskog|free-volume] [--fit] [--split]
Prints, per run, the predicted and the measured CPU seconds and their ratio, then the spread,
how many lie within a factor 1.5 and how many EDMD runs inside their predicted 95 % range
(``cpu_seconds_range``). ``--fit``: the maximum-likelihood (s0, s) of the cost model's scatter
(analysis.plan.EDMD_COST_SCATTER: ln(predicted / measured) normal about 0 with variance
s0^2 + (s ln K)^2 + b^2, K the run's chatter factor, b the bounce-back term held) over the
calibrated EDMD runs, and how many of them the fitted range would hold. ``--split``: over the
calibrated EDMD runs that recorded their pair collisions, ln(predicted / measured collisions)
and ln(measured / predicted collisions per CPU second), mean and standard error, by TC time
(tc <= 3e-6 or not), restitution (r < 0.95 or not) and length (t_end <= 250 or not): where
the count or the cost per collision leans, and the collisions' trend in ln t_end (least
squares). ``--count``: the
collisions counted on the plan's state
(`enskog` with the crystal's measured G, analysis.plan.COUNT_G; the default), on the plain
`enskog` state, or on it with the hard-disk crystal's free-volume contact value above area
fraction 0.70 (the model until 2026-12-24; docs/plan.md).
A run recorded with a ``speed`` (benchmarks/plan_batch.py: `plugflow plan --calibrate`'s
measurement just before it) is predicted at that speed, the others uncalibrated (speed 1).
"""

import argparse
import json
from pathlib import Path

import numpy as np

import analysis.plan
from analysis.plan import plan


def free_volume_chi(n):
    """`enskog`'s contact value, above area fraction 0.70 the smaller of it and the hard-disk
    crystal's free-volume value, from Z = 2 / (1 - n / n_max) (Salsburg and Wood, J. Chem.
    Phys. 37, 798, 1962) and Z = 1 + 2 nu chi: the plan's count until 2026-12-24."""
    from hydro.closures import get
    from plugflow.scene import NU_MAX

    rel = np.minimum(np.asarray(n) / analysis.plan.N_MAX, 0.999)
    chi = get("enskog").chi(rel)
    solid = (2.0 / (1.0 - rel) - 1.0) / (2.0 * NU_MAX * rel)
    return np.where(NU_MAX * rel > 0.70, np.minimum(chi, solid), chi)


def enskog_state(scene, boundary, fallback=None, tol=analysis.plan.PLAN_TOL):
    """The plain `enskog` state (the scene's own) for the count."""
    return fallback


def main(path):
    runs = json.loads(Path(path).read_text())["runs"]
    ratios, calibrated, banded, fit, split = [], [], [], [], []
    print("| run | engine | N | predicted CPU s | measured CPU s | ratio | 95 % range CPU s |")
    print("|---|---|---|---|---|---|---|")
    for r in runs:
        sc = r["scene"]
        cfg = {"scenes": [{k: sc[k] for k in ("r", "f", "N", "L_over_H")}],
               "walls": sc["walls"],
               "engines": {"hydro": True, "edmd": r["engine"] == "edmd",
                           "lammps": r["engine"] == "lammps"},
               r["engine"]: r["settings"]}
        # a run measured with the day's calibration (benchmarks/plan_batch.py) is predicted
        # with it; the others at speed 1
        speed = r.get("speed", 1.0)
        est = plan(cfg, edmd_speed=speed, lammps_speed=speed)["scenes"][0][r["engine"]]
        pred = est["cpu_seconds"]
        ratio = pred / r["cpu_seconds"]
        ratios.append(ratio)
        if "speed" in r:
            calibrated.append(ratio)
            if r["engine"] == "edmd":
                fit.append((ratio, est["tc_chatter"], sc["r"], sc["walls"]))
                if "collisions" in r:
                    rate = (r["collisions"] / r["cpu_seconds"]) / (est["collisions"] / pred)
                    split.append((r["settings"].get("tc", analysis.plan.EDMD_TC_DEFAULT),
                                  sc["r"], r["settings"]["t_end"],
                                  np.log(est["collisions"] / r["collisions"]), np.log(rate)))
        band = ""
        if "cpu_seconds_range" in est:
            lo, hi = est["cpu_seconds_range"]
            band = f"{lo:.4g}-{hi:.4g}"
            banded.append((lo <= r["cpu_seconds"] <= hi, "speed" in r))
        print(f"| {r['name']} | {r['engine']} | {sc['N']} | {pred:.4g} | {r['cpu_seconds']:.4g} "
              f"| {ratio:.3f} | {band} |")

    def within(x):
        return sum(1 / 1.5 <= v <= 1.5 for v in x)

    print(f"\n{len(ratios)} runs: ratio {min(ratios):.3f} ... {max(ratios):.3f}, "
          f"median {sorted(ratios)[len(ratios) // 2]:.3f}; within 1.5: {within(ratios)}")
    if calibrated:
        print(f"calibrated (a speed measured just before the run): {within(calibrated)} of "
              f"{len(calibrated)} within 1.5, ratio {min(calibrated):.3f} ... "
              f"{max(calibrated):.3f}")
    if banded:
        cal = [inside for inside, c in banded if c]
        print(f"EDMD: {sum(i for i, _ in banded)} of {len(banded)} measured inside their "
              f"predicted 95 % range (cpu_seconds_range); of the calibrated {sum(cal)} of "
              f"{len(cal)}")
    return fit, split


def print_split(split):
    """``--split``: the count's and the cost per collision's lean by tc, r and length."""
    from scipy.stats import linregress

    def label(tc, r, t_end, *_):
        return ("tc <= 3e-6" if tc <= 3e-6 else "tc > 3e-6", "r < 0.95" if r < 0.95 else
                "r >= 0.95", "t_end <= 250" if t_end <= 250 else "t_end > 250")

    groups = {}
    for x in split:
        groups.setdefault(label(*x), []).append((x[3], x[4]))
    print("\n| tc | r | length | runs | ln(predicted / measured collisions) "
          "| ln(measured / predicted collisions per CPU s) |")
    print("|---|---|---|---|---|---|")

    def stat(v):
        v = np.asarray(v)
        se = v.std(ddof=1) / np.sqrt(len(v)) if len(v) > 1 else float("nan")
        return f"{v.mean():+.3f} +- {se:.3f}"

    for key in sorted(groups):
        g = groups[key]
        print(f"| {' | '.join(key)} | {len(g)} | {stat([c for c, _ in g])} "
              f"| {stat([q for _, q in g])} |")
    for tcs in ("tc <= 3e-6", "tc > 3e-6"):
        name = f"{tcs}, r < 0.95"
        g = [x for x in split if label(*x)[:2] == (tcs, "r < 0.95")]
        if len(g) > 2:
            fit = linregress(np.log([x[2] for x in g]), [x[3] for x in g])
            print(f"all {name}: {len(g)} runs, collisions {stat([x[3] for x in g])}, "
                  f"cost per collision {stat([x[4] for x in g])}; collisions against ln t_end: "
                  f"slope {fit.slope:+.3f} +- {fit.stderr:.3f}")


def fit_scatter(fit):
    """The maximum-likelihood (s0, s) of ln(ratio) ~ normal(0, s0^2 + (s ln K)^2 + b^2) over
    the runs ``fit`` (ratio, K, r, walls; b the bounce-back term,
    analysis.plan.bounce_back_scatter, held), printed with how many lie within 1 and 2
    standard deviations."""
    from scipy.optimize import minimize

    y = np.log([f[0] for f in fit])
    k = np.log([f[1] for f in fit])
    b2 = np.array([analysis.plan.bounce_back_scatter(r, w) ** 2 for _, _, r, w in fit])

    def nll(p):
        var = np.exp(2 * p[0]) + (np.exp(p[1]) * k) ** 2 + b2
        return 0.5 * np.sum(y ** 2 / var + np.log(var))

    res = minimize(nll, np.log([0.15, 0.2]), method="Nelder-Mead",
                   options={"xatol": 1e-6, "fatol": 1e-9})
    s0, s = np.exp(res.x)
    z = np.abs(y) / np.sqrt(s0 ** 2 + (s * k) ** 2 + b2)
    print(f"\nfit over {len(fit)} calibrated EDMD runs: s0 = {s0:.3f}, s = {s:.3f} "
          f"(analysis.plan.EDMD_COST_SCATTER = {analysis.plan.EDMD_COST_SCATTER}); within "
          f"1 sigma {int(np.sum(z <= 1))}, within 2 sigma {int(np.sum(z <= 2))}, largest "
          f"|ln ratio| / sigma {z.max():.2f}")


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("runs", nargs="?", default=Path(__file__).with_name("plan_runs.json"))
    ap.add_argument("--count", choices=("plan", "enskog", "free-volume"), default="plan",
                    help="the state and contact value the collisions are counted with")
    ap.add_argument("--fit", action="store_true",
                    help="fit the cost model's scatter (analysis.plan.EDMD_COST_SCATTER)")
    ap.add_argument("--split", action="store_true",
                    help="the count's and the cost per collision's lean by tc, r and length")
    args = ap.parse_args()
    if args.count != "plan":
        analysis.plan.count_state = enskog_state
    if args.count == "free-volume":
        analysis.plan._chi_cost = free_volume_chi
    pairs, split = main(args.runs)
    if args.fit:
        fit_scatter(pairs)
    if args.split:
        print_split(split)
