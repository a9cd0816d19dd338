"""The cost model's pair-collision count against the MD's, split by the virial.

Usage:
  .venv/bin/python benchmarks/plan_collisions.py RUN.h5 [RUN.h5 ...]
      [--steady N,f,L_over_H,r,duration ...] [--json]

In a steady channel the normal stress p across y is uniform and, by the virial, the
collisions per unit area are 4 p_c / ((1 + r) <v_n>) (p_c the collisional part, <v_n> the
mean normal approach speed of the colliding pairs, d = m = 1). The hydro state fixes p, with
the elastic equation of state p_c = 2 nu chi n T (MODEL.md 3), and `enskog`'s count
(sqrt(pi) n^2 chi sqrt(T) integrated over the channel) is 4 p_c / (2 sqrt(pi T)) at the hydro's
own p and T: molecular chaos, <v_n> = sqrt(pi T), with 2 for 1 + r. So

    enskog count / MD count = (p_hydro / p_md) x (1 + r) / 2 x sqrt(T_coll / T_hydro)

where T_coll = <v_n>^2 / pi is the temperature the MD's collisions come at: the first factor
is the hydro's pressure error, the last what the MD's collisions are not like chaos at the
hydro's temperature (the kinetic part n T of p, a few per cent of it where the collisions are,
is counted in both pressures). Printed per run: the MD's wall normal stress and pair
collisions per unit time (the last half of the run's samples), the hydro state's p
(`enskog`, the plan's walls and tolerance), `enskog`'s count, the plan's count
(`analysis.plan.collision_rate` on `analysis.plan.count_state`: `enskog` with the crystal's
measured G), both over the MD's, and the implied T_coll / T_hydro (the channel's
collision-weighted mean), and T_coll over the count's state's temperature likewise (at its own
pressure).

Trajectories are EDMD runs (`plugflow edmd run`); `--steady` runs a cached steady channel
(`edmd.bench.steady_checkpoint`, rough walls, tc 1e-4, seed 1, t = 300) on for ``duration``.
"""

from __future__ import annotations

import argparse
import json

import numpy as np


def hydro_side(scene) -> dict:
    """The hydro state's p and the two collision counts (per unit time) of a Scene."""
    from analysis.plan import N_MAX, collision_rate, count_state, hydro_state
    from hydro.closures import get

    def pressure(st):  # n T Z(n): both states have `enskog`'s equation of state
        n, T = np.asarray(st["n"]), np.maximum(np.asarray(st["T"]), 0.0)
        return n * T * get("enskog").Z(np.minimum(n / N_MAX, 0.999))

    hyd = hydro_state(scene, "enskog", "auto")
    cst = count_state(scene, "auto", hyd)
    p, pc = pressure(hyd), pressure(cst)
    return {"p_hydro": float(np.median(p)), "p_hydro_spread": float(np.ptp(p) / np.median(p)),
            "p_plan": float(np.median(pc)), "enskog": collision_rate(hyd, scene.L),
            "plan": collision_rate(cst, scene.L)}


def from_trajectory(path) -> dict:
    import h5py

    from plugflow.scene import Scene

    with h5py.File(path, "r") as h5:
        sc = json.loads(h5["parameters"].attrs["scene"])
        obs = h5["observables"]
        t = obs["pair_collisions/time"][()]
        i0 = int(np.searchsorted(t, 0.5 * t[-1]))
        pc = obs["pair_collisions/value"][()]
        rate = float((pc[-1] - pc[i0]) / (t[-1] - t[i0]))
        pm = float(np.mean(obs["pressure/value"][()][i0 + 1:]))
    scene = Scene(r=sc["r"], f=sc["f"], N=sc["N"], L_over_H=sc["L_over_H"], walls=sc["walls"])
    return {"run": str(path), "scene": scene, "p_md": pm, "md": rate,
            "window": [float(t[i0]), float(t[-1])]}


def from_steady(spec: str) -> dict:
    from edmd.bench import steady_checkpoint
    from edmd.sim import load_checkpoint
    from plugflow.scene import Scene

    N, f, lh, r, dur = spec.split(",")
    N, f, lh, r, dur = int(N), float(f), float(lh), float(r), float(dur)
    sim, _ = load_checkpoint(steady_checkpoint(N, f, lh, r, "rough", 1e-4, 1, 300.0, True))
    sim.reset_stats()
    t0 = sim.report_time
    sim.run(t_end=t0 + dur)
    st = sim.stats()
    return {"run": f"steady N = {N}, f = {f}, L/H = {lh}, r = {r}",
            "scene": Scene(r=r, f=f, N=N, L_over_H=lh, walls="rough"),
            "p_md": sim.pressure(st, 0.0, sim.report_time - t0),
            "md": st["pair_collisions"] / (sim.report_time - t0),
            "window": [t0, sim.report_time]}


def row(m: dict) -> dict:
    h = hydro_side(m["scene"])
    sc = m.pop("scene")
    out = {**m, **h, "r": sc.r, "N": sc.N, "f": sc.f, "L_over_H": sc.L_over_H}
    out["enskog_over_md"] = h["enskog"] / m["md"]
    out["plan_over_md"] = h["plan"] / m["md"]
    out["p_hydro_over_md"] = h["p_hydro"] / m["p_md"]
    out["T_coll_over_T_hydro"] = (out["enskog_over_md"] / out["p_hydro_over_md"]
                                  * 2.0 / (1.0 + sc.r)) ** 2
    # the same against the count's state (its own pressure)
    out["T_coll_over_T_plan"] = (out["plan_over_md"] / (h["p_plan"] / m["p_md"])
                                 * 2.0 / (1.0 + sc.r)) ** 2
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("runs", nargs="*")
    ap.add_argument("--steady", action="append", default=[],
                    help="N,f,L_over_H,r,duration of a cached steady channel, run on")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    rows = [row(from_trajectory(p)) for p in args.runs] + [row(from_steady(s))
                                                           for s in args.steady]
    if args.json:
        print(json.dumps(rows, indent=1))
        return
    print("| run | r | N | f | p md | p hydro | collisions per time md | enskog | plan | "
          "enskog / md | plan / md | T_coll / T_hydro | T_coll / T_plan |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for o in rows:
        print(f"| {o['run']} | {o['r']:g} | {o['N']} | {o['f']:g} | {o['p_md']:.2f} | "
              f"{o['p_hydro']:.2f} | {o['md']:.4g} | {o['enskog']:.4g} | {o['plan']:.4g} | "
              f"{o['enskog_over_md']:.3f} | {o['plan_over_md']:.3f} | "
              f"{o['T_coll_over_T_hydro']:.2f} | {o['T_coll_over_T_plan']:.2f} |")


if __name__ == "__main__":
    main()
