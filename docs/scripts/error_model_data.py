"""Error times of an EDMD run's flow rate, centre-line velocity and profiles, beside the hydro
quantities the error model of analysis/errors.py predicts them from (docs/errors.md).

For each trajectory (frames every 2 time units or closer, so the series resolve tau), over its
steady window (found as ``plugflow profiles`` finds it):

- Q, u0: the error time K = 2 tau (sd / mean)^2 (docs/scripts/error_scaling.py);
- the n, u, T profiles in slabs of width 1 d, symmetrised about the centre line as the pipeline
  does: per slab the absolute error time 2 tau_j sd_j^2, and the profile's
  K_X = mean_j(2 tau_j sd_j^2) / max_j |X_j|^2, so that the rms error over the slabs relative to
  the profile's maximum (the measure of analysis/accuracy.py) is sqrt(K_X / T);
- the start of the steady window t_steady (a run the steady-state test does not pass has
  "steady": false and its error times from its second half);
- the scene's own hydro state (enskog, the scene's wall conditions): mean velocity u_bar =
  int n u dy / int n dy and mean temperature T_bar = int n T dy / int n dy, in MD units, and
  the error model's local parts V_X (analysis/errors.py).

Usage:
    .venv/bin/python docs/scripts/error_model_data.py TRAJ.h5 [...] --json OUT.json
"""

import argparse
import json
from pathlib import Path

import numpy as np

from analysis.trajectory import open_trajectory
from plugflow.steady import mean_error, steady_state


def slab_series(tr):
    """Per frame: Q, u0, kinetic energy, and per symmetrised slab n, u, T."""
    nb = max(int(round(tr.H)), 2)
    edges = np.linspace(-0.5 * tr.H, 0.5 * tr.H, nb + 1)
    width = edges[1] - edges[0]
    mirror = nb - 1 - np.arange(nb)
    Q, u0, ke, n, u, T = [], [], [], [], [], []
    for _, pos, vel in tr.frames():
        Q.append(vel[:, 0].sum() / tr.L)
        ke.append(0.5 * np.mean(np.sum(vel * vel, axis=1)))
        core = np.abs(pos[:, 1]) < 1.0
        u0.append(vel[core, 0].mean())
        j = np.clip(np.searchsorted(edges, pos[:, 1]) - 1, 0, nb - 1)
        j = np.minimum(j, mirror[j])  # fold onto one half: symmetrised slabs
        cnt = np.bincount(j, minlength=nb).astype(float)
        sx = np.bincount(j, vel[:, 0], minlength=nb)
        sy = np.bincount(j, vel[:, 1], minlength=nb)
        with np.errstate(invalid="ignore", divide="ignore"):
            ux, uy = sx / cnt, sy / cnt
            dv2 = (vel[:, 0] - ux[j]) ** 2 + (vel[:, 1] - uy[j]) ** 2
            Tj = 0.5 * np.bincount(j, dv2, minlength=nb) / cnt
        half = (nb + 1) // 2
        folds = np.where(np.arange(half) == mirror[:half], 1.0, 2.0)
        n.append(cnt[:half] / (tr.L * width * folds))
        u.append(ux[:half])
        T.append(Tj[:half])
    return (np.array(Q), np.array(u0), np.array(ke),
            {"n": np.array(n), "u": np.array(u), "T": np.array(T)})


def K_rel(x, dt):
    e = mean_error(x, dt)
    return {"K": 2 * e["tau"] * (e["sd"] / e["mean"]) ** 2, "tau": e["tau"],
            "sd_rel": e["sd"] / abs(e["mean"]), "mean": e["mean"]}


def K_profile(X, dt):
    ok = np.all(np.isfinite(X), axis=0)
    k = []
    for jj in np.nonzero(ok)[0]:
        e = mean_error(X[:, jj], dt)
        k.append(2 * e["tau"] * e["sd"] ** 2)
    return float(np.mean(k) / np.max(np.abs(X[:, ok].mean(axis=0))) ** 2)


def hydro_means(scene):
    """u_bar, T_bar and the model's local parts V_X (analysis.errors) of the hydro state."""
    from analysis.errors import QUANTITIES, error_times
    from analysis.plan import hydro_state
    from plugflow.scene import Scene

    sc = Scene(float(scene["r"]), float(scene["f"]), int(scene["N"]),
               float(scene["L_over_H"]), scene["walls"])
    st = hydro_state(sc, "enskog", "auto")
    w = np.trapezoid(st["n"], st["y"])
    times = error_times(st, sc.N, sc.L, sc.H)
    return {"u_bar": float(np.trapezoid(st["n"] * st["u"], st["y"]) / w),
            "T_bar": float(np.trapezoid(st["n"] * st["T"], st["y"]) / w),
            "V": {X: times[X][1] for X in QUANTITIES}}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("trajectories", nargs="+")
    ap.add_argument("--json", required=True)
    args = ap.parse_args()
    rows = []
    for path in args.trajectories:
        tr = open_trajectory(path)
        t = np.asarray(tr.times, float)
        Q, u0, ke, prof = slab_series(tr)
        t0, steady, _ = steady_state(t, {"mean_velocity": Q * tr.L / tr.N, "kinetic_energy": ke})
        sc = {k: tr.scene.get(k) for k in ("r", "f", "N", "L_over_H", "walls")}
        row = {"trajectory": path, **sc, "H": tr.H, "steady": bool(steady),
               "t_steady": float(t0) if steady else None, "t_end": float(t[-1])}
        if not steady:  # the error times from the run's second half, marked as such
            t0 = 0.5 * t[-1]
        if True:
            s = t >= t0 - 1e-9
            dt = float(np.median(np.diff(t)))
            row["window"] = float(t[s][-1] - t[s][0] + dt)
            row["frame_interval"] = dt
            row["Q"] = K_rel(Q[s], dt)
            row["u0"] = K_rel(u0[s], dt)
            for k, X in prof.items():
                row[f"{k}_profile"] = {"K": K_profile(X[s], dt)}
        row.update(hydro_means(sc))
        rows.append(row)
        print(json.dumps({k: v for k, v in row.items() if k != "trajectory"}))
    Path(args.json).write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
