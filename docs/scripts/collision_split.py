"""G split into the contact value of the collisions and their energy against molecular chaos.

Run:  .venv/bin/python docs/scripts/collision_split.py RUN.h5 [RUN.h5 ...] [--json] [--closure C]

For each steady EDMD channel run (with the per-slab accumulators) `analysis.closures.measure`
gives per slab chi_c (the collision rate over the dilute rate sqrt(pi) n^2 sqrt(T)) and T_c/T
(the energy each collision dissipates over (1 - r^2) T, its value for uncorrelated Maxwellian
disks), with block errors, and T_c/T_frame, the same against the temperature about each
frame's own local mean velocity (without the motion of a plug as a body). Printed: the plug's
centre (|y| < 0.1 H) and the fluid layers
(slabs of 0.2 < n < 0.6 at least 3 d from the walls), each as the mean over its slabs with the
largest block error of them, chi_c also over `enskog`'s chi at the slab's density, and the
run's fraction of collisions the TC guard made elastic over the same window (counted in the
rate, dissipating nothing). A second table: the plug centre's share of the run's collisions,
its contact value against T_frame (chi_c sqrt(T / T_frame)) over `enskog`'s, the standard
deviations over the frames of its disks' mean velocity, and their temperature about each
frame's mean of them, whole and in 9 pieces along x (`plug_motion`). A third: the hydro
state's (`enskog`, or the closure ``--closure`` names, e.g. `fitted:G.json` for a file
``{"closure": "fitted", "params": {"G": {"a": -0.90, "k": 6}}}``) plug temperature at y = 0
and over |y| < 0.1 H at each of the hydro's wall positions (`hydro_plug_temperature`).
"""

from __future__ import annotations

import argparse
import json

import h5py
import numpy as np

from analysis.closures import measure
from hydro.closures import get


def tc_fraction(path, t0: float) -> float:
    with h5py.File(path, "r") as h5:
        obs = h5["observables"]
        t = obs["pair_collisions/time"][()]
        i = int(np.searchsorted(t, t0 - 1e-9))
        pc, te = obs["pair_collisions/value"][()], obs["tc_elastic/value"][()]
        return float((te[-1] - te[i]) / (pc[-1] - pc[i]))


def plug_motion(path, t0: float, pieces: int = 9) -> dict:
    """The disks of |y| < 0.1 H over the frames from t0: the standard deviations of their mean
    velocity (the plug's centre moving as a body), and their temperature about each frame's
    mean of them (``T_frame_centre``) and about each frame's mean in ``pieces`` equal pieces
    along x (``T_pieces``; motion that varies along x within the slab, e.g. a bending, left
    out too), both with n - 1 degrees of freedom per mean."""
    from analysis.trajectory import open_trajectory

    tr = open_trajectory(path)
    first = int(np.searchsorted(tr.times, t0 - 1e-9))
    mv, e1, d1, e2, d2 = [], 0.0, 0, 0.0, 0
    for _, p, v in tr.frames(first):
        sel = np.abs(p[:, 1]) < 0.1 * tr.H
        w, x = v[sel], p[sel, 0] % tr.L
        mv.append(w.mean(0))
        e1, d1 = e1 + ((w - w.mean(0)) ** 2).sum(), d1 + len(w) - 1
        piece = np.minimum((x / tr.L * pieces).astype(int), pieces - 1)
        for k in range(pieces):
            wk = w[piece == k]
            if len(wk) > 1:
                e2, d2 = e2 + ((wk - wk.mean(0)) ** 2).sum(), d2 + len(wk) - 1
    mv = np.array(mv)
    return {"vx_sd": float(mv[:, 0].std()), "vy_sd": float(mv[:, 1].std()),
            "T_frame_centre": 0.5 * e1 / d1, "T_pieces": 0.5 * e2 / d2, "pieces": pieces}


def hydro_plug_temperature(scene: dict, closure: str = "enskog") -> dict:
    """The hydro state's temperature (``closure``, kinetic walls) at y = 0 and averaged over
    |y| < 0.1 H, with the hydro's walls at each of the scene's wall positions (the hydro
    stage's width conventions), in g d: {convention: (centre, mean)}."""
    from analysis.plan import PLAN_TOL
    from hydro.branch import solve
    from hydro.io import compared_state
    from hydro.walls import for_scene
    from plugflow.scene import Scene

    sc = Scene(r=scene["r"], f=scene["f"], N=scene["N"], L_over_H=scene["L_over_H"],
               walls=scene["walls"])
    out = {}
    for name, hp in sc.as_dict()["hydro_conventions"].items():
        st = compared_state(solve(hp["R"], hp["f"], closure, 0.0, PLAN_TOL,
                                  wall=for_scene(sc.walls, "auto", hp["eps"], sc.L)))
        y, T = st.y * hp["H"], st.T(hp["eps"]) * hp["H"]
        yy = np.linspace(-0.1 * sc.H, 0.1 * sc.H, 2001)
        out[name] = (float(np.interp(0.0, y, T)), float(np.interp(yy, y, T).mean()))
    return out


def split(path, closure: str = "enskog") -> dict:
    m = measure(path)
    chi = get("enskog").chi
    y, n = np.asarray(m["y"]), np.asarray(m["n"])
    H = y[-1] - y[0] + (y[1] - y[0])
    out = {"run": str(path), "r": m["r"], "t_window": m["t_window"],
           "tc_elastic_fraction": tc_fraction(path, m["t_window"][0])}
    for name, sel in (("plug_centre", np.abs(y) < 0.1 * H),
                      ("fluid", (np.abs(y) < H / 2 - 3.0) & (n > 0.2) & (n < 0.6))):
        row = {"slabs": int(np.count_nonzero(sel)), "n": float(n[sel].mean()),
               "T": float(np.mean(m["T"][sel])), "T_frame": float(np.mean(m["T_frame"][sel])),
               "T_frame_err": float(np.max(m["T_frame_err"][sel]))}
        for key in ("chi_c", "T_c_over_T", "T_c_over_T_frame"):
            row[key] = float(np.mean(m[key][sel]))
            row[key + "_err"] = float(np.max(m[key + "_err"][sel]))
        row["chi_c_over_enskog"] = float(np.mean(m["chi_c"][sel] / chi(n[sel])))
        # the contact value against T_frame: chi_c sqrt(T / T_frame)
        row["chi_c_frame_over_enskog"] = float(np.mean(
            m["chi_c"][sel] * np.sqrt(m["T"][sel] / m["T_frame"][sel]) / chi(n[sel])))
        row["collision_share"] = float(np.sum(m["collision_rate"][sel])
                                       / np.nansum(m["collision_rate"]))
        row["G_over_enskog"] = float(np.mean(m["G"][sel] / chi(n[sel])))
        out[name] = row
    out["plug_motion"] = plug_motion(path, m["t_window"][0])
    from analysis.trajectory import open_trajectory

    out["hydro_T"] = hydro_plug_temperature(open_trajectory(path).scene, closure)
    out["hydro_closure"] = closure
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--closure", default="enskog", help="the hydro plug temperature's closure")
    args = ap.parse_args()
    rows = [split(p, args.closure) for p in args.runs]
    if args.json:
        print(json.dumps(rows, indent=1))
        return
    print("| run | r | TC elastic | where | n | T | T_frame | chi_c | chi_c / enskog | T_c/T | "
          "T_c/T_frame | G / enskog |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for o in rows:
        for where in ("plug_centre", "fluid"):
            w = o[where]
            print(f"| {o['run']} | {o['r']:g} | {o['tc_elastic_fraction']:.3f} | {where} "
                  f"({w['slabs']} slabs) | {w['n']:.3f} | {w['T']:.3g} | {w['T_frame']:.3g} +- "
                  f"{w['T_frame_err']:.2g} | "
                  f"{w['chi_c']:.3g} +- "
                  f"{w['chi_c_err']:.2g} | {w['chi_c_over_enskog']:.2f} | "
                  f"{w['T_c_over_T']:.3f} +- {w['T_c_over_T_err']:.3f} | "
                  f"{w['T_c_over_T_frame']:.3f} +- {w['T_c_over_T_frame_err']:.3f} | "
                  f"{w['G_over_enskog']:.2f} |")
    print()
    print("| run | plug centre: share of the collisions | contact value against T_frame / "
          "enskog | plug's mean velocity, sd over frames: along x | across | T about each "
          "frame's mean | the same in pieces along x |")
    print("|---|---|---|---|---|---|---|")
    for o in rows:
        w, pm = o["plug_centre"], o["plug_motion"]
        print(f"| {o['run']} | {w['collision_share']:.3f} | {w['chi_c_frame_over_enskog']:.2f} "
              f"| {pm['vx_sd']:.3f} | {pm['vy_sd']:.3f} | {pm['T_frame_centre']:.3g} | "
              f"{pm['T_pieces']:.3g} ({pm['pieces']}) |")
    print()
    print(f"| run | hydro plug T ({args.closure}, kinetic walls) at y = 0 | over abs(y) < 0.1 H |")
    print("|---|---|---|")
    for o in rows:
        h = o["hydro_T"]
        print(f"| {o['run']} | " + ", ".join(f"{k} {v[0]:.4f}" for k, v in h.items()) + " | "
              + ", ".join(f"{k} {v[1]:.4f}" for k, v in h.items()) + " |")


if __name__ == "__main__":
    main()
