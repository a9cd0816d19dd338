"""The plug oscillating across the channel on its gas layers: the MD's k = 0 mode against the
linearised hydrodynamics'.

Run:  .venv/bin/python docs/scripts/plug_sloshing.py RUN.h5 [RUN.h5 ...] [--t-start 180]
          [--delta 3e-4] [--wall-positions] [--json]

MD: the centre of mass y_cm(t) of all disks from the run's column record (every 0.125 time
units), after --t-start; its autocorrelation over lags up to 20 fitted by
A exp(-gamma t) cos(omega t) + c in each of 8 consecutive segments; printed: the standard
deviation of y_cm, omega and gamma as the mean over the segments with its standard error.
Hydro: the run's scene (`plugflow scene` with its r, f, N, L/H, walls) and `plugflow hydro
stability --scene ... --k 0 --regularise DELTA --modes 40 --json`: the resolved sinuous mode
with the largest growth rate among those that oscillate (|frequency| > 0.1 sqrt(g/H)),
converted to sqrt(g/d) by the hydro width H (with --wall-positions also at each of the hydro's
wall positions, the systematic part); its undamped frequency omega0 = |s| against the
plug on its gas layers as springs, from the steady state alone (`springs`). All in MD units
(d, sqrt(d/g)).
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import tempfile
from pathlib import Path

import h5py
import numpy as np
from scipy.optimize import curve_fit


def md_mode(path, t_start: float, segments: int = 8, max_lag: float = 20.0) -> dict:
    with h5py.File(path, "r") as h5:
        obs = h5["observables"]
        t = obs["columns_ysum/time"][()]
        ys, cnt = obs["columns_ysum/value"][()], obs["columns_count/value"][()]
    from analysis.trajectory import open_trajectory

    scene = open_trajectory(path).scene
    sel = t > t_start
    y = ys[sel].sum(1) / cnt[sel].sum(1)
    dt = float(t[1] - t[0])
    lags = int(max_lag / dt)
    tau = np.arange(lags) * dt

    def model(s, a, g, w, c):
        return a * np.exp(-g * s) * np.cos(w * s) + c

    fits = []
    for seg in np.array_split(y - y.mean(), segments):
        x = seg - seg.mean()
        ac = np.correlate(x, x, "full")[len(x) - 1:len(x) - 1 + lags] / np.arange(
            len(x), len(x) - lags, -1)
        ac /= ac[0]
        p, _ = curve_fit(model, tau, ac, p0=(1.0, 0.3, 1.2, 0.0), maxfev=20000)
        fits.append((abs(p[2]), p[1]))
    w, g = np.array(fits).T
    se = math.sqrt(segments)
    return {"y_cm_sd": float(y.std()), "omega": float(w.mean()),
            "omega_err": float(w.std(ddof=1) / se), "gamma": float(g.mean()),
            "gamma_err": float(g.std(ddof=1) / se), "scene": scene}


def springs(scene: dict) -> dict:
    """The plug on its two gas layers as springs, from the steady state alone
    (`hydro.stability.plug_on_gas_springs` of the scene's hydro state, in MD units)."""
    from analysis.plan import hydro_state
    from hydro.stability import plug_on_gas_springs
    from plugflow.scene import N_MAX, Scene

    sc = Scene(r=scene["r"], f=scene["f"], N=scene["N"], L_over_H=scene["L_over_H"],
               walls=scene["walls"])
    st = hydro_state(sc, "enskog", "auto")
    est = plug_on_gas_springs(st["y"], st["n"] / N_MAX, st["T"], "enskog")
    return dict(est, plug_mass=est["plug_mass"] * N_MAX)  # disks per d of channel


def hydro_mode(scene: dict, delta: float, work: Path) -> dict:
    exe = str(Path(sys.executable).with_name("plugflow"))
    sc = work / "scene.json"
    subprocess.run([exe, "scene", "--r", str(scene["r"]), "--f", str(scene["f"]),
                    "--N", str(scene["N"]), "--L-over-H", str(scene["L_over_H"]),
                    "--walls", scene["walls"], "--out", str(sc)], check=True,
                   stdout=subprocess.DEVNULL)
    out = subprocess.run([exe, "hydro", "stability", "--scene", str(sc), "--k", "0",
                          "--regularise", str(delta), "--modes", "40", "--json"],
                         check=True, capture_output=True, text=True)
    res = json.loads(out.stdout)
    H = res["H"]
    osc = [m for m in res["modes"][0] if m["resolved"] and m["symmetry"] == "sinuous"
           and abs(m["frequency"]) > 0.1]
    if not osc:
        return {"H": H, "omega": None, "gamma": None, "plug_width": res.get("plug_width")}
    m = max(osc, key=lambda m: m["growth_rate"])
    return {"H": H, "omega": abs(m["frequency"]) / math.sqrt(H),
            "gamma": -m["growth_rate"] / math.sqrt(H), "plug_width": res.get("plug_width")}


def wall_positions(scene: dict, delta: float) -> dict:
    """The same k = 0 mode with the hydro's walls at each of the scene's wall positions (the
    width conventions of the hydro stage): {convention: (omega, gamma)} in sqrt(g/d)."""
    from hydro.stability import analyse
    from hydro.walls import for_scene
    from plugflow.scene import Scene

    sc = Scene(r=scene["r"], f=scene["f"], N=scene["N"], L_over_H=scene["L_over_H"],
               walls=scene["walls"])
    out = {}
    for name, hp in sc.as_dict()["hydro_conventions"].items():
        res = analyse(hp["R"], hp["f"], hp["eps"], [0.0], "enskog",
                      for_scene(sc.walls, "auto", hp["eps"], sc.L), count=40, points=64,
                      regularise=delta)
        osc = [m for m in res["modes"][0] if m["resolved"] and m["symmetry"] == "sinuous"
               and abs(m["frequency"]) > 0.1]
        m = max(osc, key=lambda m: m["growth_rate"])
        out[name] = (abs(m["frequency"]) / math.sqrt(hp["H"]),
                     -m["growth_rate"] / math.sqrt(hp["H"]))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--t-start", type=float, default=180.0)
    ap.add_argument("--delta", type=float, default=3e-4)
    ap.add_argument("--wall-positions", action="store_true",
                    help="also the hydro mode at each of the hydro's wall positions (the "
                         "systematic part; three analyses per run)")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for i, path in enumerate(args.runs):
            md = md_mode(path, args.t_start)
            work = Path(tmp) / str(i)
            work.mkdir()
            scene = md.pop("scene")
            hy = hydro_mode(scene, args.delta, work)
            rows.append({"run": path, "md": md, "hydro": hy, "springs": springs(scene)})
            if args.wall_positions:
                rows[-1]["wall_positions"] = wall_positions(scene, args.delta)
    if args.json:
        print(json.dumps(rows, indent=1))
        return
    print("| run | y_cm sd (d) | MD omega | MD gamma | hydro omega | hydro gamma | "
          "MD period | hydro period | hydro omega0 = abs(s) | springs: isothermal | adiabatic |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        md, hy, sp = r["md"], r["hydro"], r["springs"]
        w0 = f"{math.hypot(hy['omega'], hy['gamma']):.3f}" if hy["omega"] else "-"
        hp = f"{2 * math.pi / hy['omega']:.2f}" if hy["omega"] else "-"
        hw = f"{hy['omega']:.3f}" if hy["omega"] else "-"
        hg = f"{hy['gamma']:.3f}" if hy["gamma"] is not None else "-"
        print(f"| {r['run']} | {md['y_cm_sd']:.3f} | {md['omega']:.3f} +- {md['omega_err']:.3f} "
              f"| {md['gamma']:.3f} +- {md['gamma_err']:.3f} | {hw} | {hg} | "
              f"{2 * math.pi / md['omega']:.2f} | {hp} | {w0} | {sp['isothermal']:.3f} | "
              f"{sp['adiabatic']:.3f} |")
    if args.wall_positions:
        print()
        print("| run | hydro omega at each wall position | hydro gamma |")
        print("|---|---|---|")
        for r in rows:
            w = r["wall_positions"]
            print(f"| {r['run']} | " + ", ".join(f"{k} {v[0]:.3f}" for k, v in w.items())
                  + " | " + ", ".join(f"{k} {v[1]:.3f}" for k, v in w.items()) + " |")


if __name__ == "__main__":
    main()
