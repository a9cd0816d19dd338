"""Statistical error of the flow rate Q and the centre-line velocity u0 against the averaging
time, from EDMD trajectories of steady channels (docs/errors.md).

For each trajectory: per frame the flow rate Q(t) = sum(v_x) / L (the x-momentum per unit
length of channel: exactly the integral of n u over the width) and u0(t), the mean v_x of the
disks within 1 d of the centre line. Over the steady window (from t_start):

- the mean, the standard deviation sd, and the integrated autocorrelation time
  tau = dt (1/2 + sum_k rho_k), summed while rho_k > 0 (the initial positive sequence);
- the error time K = 2 tau (sd / mean)^2, so that the relative error of a time average over T
  is sqrt(K / T) for T >> tau;
- the check of that law: the window cut into disjoint stretches of length T, the scatter of
  their means against sqrt(K / T) (the ratio should be ~1; fewer than 4 stretches: not given).

Usage (trajectories of `plugflow edmd run`, e.g. the pipeline's):
    .venv/bin/python docs/scripts/error_scaling.py TRAJ.h5 [TRAJ.h5 ...] [--t-start T] [--json]
"""

import argparse
import json
import math

import numpy as np

from analysis.trajectory import open_trajectory
from plugflow.steady import mean_error


def series(path):
    tr = open_trajectory(path)
    t = np.asarray(tr.times, float)
    Q, u0, ke = [], [], []
    for _, pos, vel in tr.frames():
        Q.append(vel[:, 0].sum() / tr.L)
        ke.append(0.5 * np.mean(np.sum(vel * vel, axis=1)))
        core = np.abs(pos[:, 1]) < 1.0  # frames give y from the centre line
        u0.append(vel[core, 0].mean() if core.any() else np.nan)
    return tr, t, {"Q": np.array(Q), "u0": np.array(u0)}, np.array(ke)


def error_time(x: np.ndarray, dt: float) -> dict:
    """mean, sd and tau of the series (plugflow.steady.mean_error), and K = 2 tau (sd/mean)^2."""
    e = mean_error(x, dt)
    return {"mean": e["mean"], "sd": e["sd"], "tau": e["tau"],
            "K": 2 * e["tau"] * (e["sd"] / e["mean"]) ** 2}


def check(x: np.ndarray, dt: float, K: float, m: float) -> list:
    out = []
    for nwin in (4, 8, 16):
        n = len(x) // nwin
        if n < 2:
            continue
        means = x[: n * nwin].reshape(nwin, n).mean(axis=1)
        T = n * dt
        out.append({"T": T, "windows": nwin, "scatter_rel": float(np.std(means, ddof=1) / m),
                    "predicted_rel": math.sqrt(K / T)})
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("trajectories", nargs="+")
    ap.add_argument("--t-start", type=float, default=None,
                    help="start of the window (default: where the run is steady, as "
                         "plugflow profiles finds it: mean velocity and kinetic energy)")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    rows = []
    for path in args.trajectories:
        tr, t, s, ke = series(path)
        t0 = args.t_start
        if t0 is None:
            from plugflow.steady import steady_state

            mean_vx = s["Q"] * tr.L / tr.N
            t0, steady, _ = steady_state(t, {"mean_velocity": mean_vx, "kinetic_energy": ke})
            if not steady:
                print(f"{path}: not steady (plugflow.steady); skipped")
                continue
        sel = t >= t0 - 1e-9
        dt = float(np.median(np.diff(t)))
        row = {"trajectory": path, "N": tr.N, "L": tr.L, "H": tr.H, "t_start": float(t0),
               "frames": int(sel.sum()),
               "dt": dt, "window": float(t[sel][-1] - t[sel][0] + dt)}
        for name, x in s.items():
            e = error_time(x[sel], dt)
            e["check"] = check(x[sel], dt, e["K"], e["mean"])
            row[name] = e
        rows.append(row)
    if args.json:
        print(json.dumps(rows, indent=2))
        return
    for r in rows:
        print(f"{r['trajectory']}: N = {r['N']}, window {r['window']:g} from t = "
              f"{r['t_start']:g} ({r['frames']} frames)")
        for name in ("Q", "u0"):
            e = r[name]
            chk = "; ".join(f"T = {c['T']:g}: {c['scatter_rel']:.2e} vs {c['predicted_rel']:.2e}"
                            for c in e["check"])
            print(f"  {name}: mean {e['mean']:.4g}, sd {e['sd']:.3g}, tau {e['tau']:.3g}, "
                  f"K {e['K']:.3g} -> 1 % needs T = {e['K'] / 1e-4:.3g}; check {chk}")


if __name__ == "__main__":
    main()
