"""The cost model of `plugflow plan` (analysis/plan.py) against measured runs.

Usage: .venv/bin/python benchmarks/plan_check.py [benchmarks/plan_runs.json]
           [--count plan|enskog|free-volume]
Prints, per run, the predicted and the measured CPU seconds and their ratio, then the spread
and how many lie within a factor 1.5. ``--count``: the collisions counted on the plan's state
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
    ratios, calibrated, banded = [], [], []
    print("| run | engine | N | predicted CPU s | measured CPU s | ratio | chatter range CPU s |")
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
        band = ""
        if "cpu_seconds_range" in est:
            lo, hi = est["cpu_seconds_range"]
            band = f"{lo:.4g}-{hi:.4g}"
            banded.append(lo <= r["cpu_seconds"] <= hi)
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
        print(f"EDMD below r = 0.95: {sum(banded)} of {len(banded)} measured inside their "
              "chatter range (the cost at the ends of analysis.plan.chatter_band; the rest of "
              "the model's error comes on top)")


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("runs", nargs="?", default=Path(__file__).with_name("plan_runs.json"))
    ap.add_argument("--count", choices=("plan", "enskog", "free-volume"), default="plan",
                    help="the state and contact value the collisions are counted with")
    args = ap.parse_args()
    if args.count != "plan":
        analysis.plan.count_state = enskog_state
    if args.count == "free-volume":
        analysis.plan._chi_cost = free_volume_chi
    main(args.runs)
