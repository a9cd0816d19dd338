"""The error model against runs it was not built on (docs/errors.md): for each scene of a
config with ``accuracy.target`` set, the pipeline's chain by hand (``plugflow settings`` ->
``edmd make-scene --run-settings`` -> ``edmd run`` -> ``profiles`` -> the reached errors) with
several seeds; per scene the predicted errors, the errors each run reports (series and block
errors, median over seeds) and the scatter between the seeds' results (the error a user
actually gets: the sd over seeds of Q and u0 over their mean, and for each profile the rms over
slabs of the sd over seeds, over the profile's maximum).

Usage:
    .venv/bin/python docs/scripts/error_model_check.py CONFIG.yaml --seeds 1 2 3 4 --work DIR
"""

import argparse
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

from analysis.errors import QUANTITIES, achieved
from analysis.io import read_profiles
from plugflow.config import REPO, load, scenes
from plugflow.scene import filled_width

PF = str(Path(sys.executable).with_name("plugflow"))


def sh(*args):
    subprocess.run([PF, *map(str, args)], check=True, stdout=subprocess.DEVNULL)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("config")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4])
    ap.add_argument("--work", required=True)
    args = ap.parse_args()
    cfg = load(args.config, base=REPO / "config.yaml")
    target = cfg["accuracy"]["target"]
    e = cfg["edmd"]
    out = []
    for sc in scenes(cfg):
        d = Path(args.work) / f"r{sc.r:g}_f{sc.f:g}_N{sc.N}_LH{sc.L_over_H:g}_{sc.walls}"
        d.mkdir(parents=True, exist_ok=True)
        sh("scene", "--r", sc.r, "--f", sc.f, "--N", sc.N, "--L-over-H", sc.L_over_H,
           "--walls", sc.walls, "--out", d / "scene.json")
        sh("settings", d / "scene.json", "--engine", "edmd", "--t-end", e["t_end"],
           "--frame-interval", e["sample_interval"], "--target", target,
           "--out", d / "settings.json")
        st = json.loads((d / "settings.json").read_text())
        runs = []
        for seed in args.seeds:
            s = d / f"seed{seed}"
            s.mkdir(exist_ok=True)
            if not (s / "profiles.h5").exists():
                sh("edmd", "make-scene", "--r", sc.r, "--f", sc.f, "--N", sc.N, "--L-over-H",
                   sc.L_over_H, "--walls", sc.walls, "--t-end", e["t_end"],
                   "--sample-interval", e["sample_interval"], "--seed", seed, "--tc", e["tc"],
                   "--run-settings", d / "settings.json", "--out", s / "scene.yaml")
                sh("edmd", "run", s / "scene.yaml", "--out", s / "trajectory.h5", "--quiet")
                sh("profiles", s / "trajectory.h5", "--out", s / "profiles.h5", "--symmetrize")
            p, attrs = read_profiles(s / "profiles.h5")
            info = json.loads(attrs["summary"])
            runs.append((p, info))
        H_fill = filled_width(sc.H, sc.walls)
        reached = [achieved(p, H_fill, info.get("series")) for p, info in runs]
        inside = np.abs(runs[0][0].y) <= 0.5 * H_fill
        scatter = {}
        for X, key in (("Q", "flow_rate"), ("u0", "u_center")):
            v = np.array([info["series"][key]["mean"] for _, info in runs])
            scatter[X] = float(np.std(v, ddof=1) / abs(v.mean()))
        for X in ("n", "u", "T"):
            v = np.array([np.asarray(getattr(p, X))[inside] for p, _ in runs])
            scatter[X] = float(np.sqrt(np.mean(np.var(v, axis=0, ddof=1)))
                               / np.max(np.abs(v.mean(axis=0))))
        row = {"scene": {k: getattr(sc, k) for k in ("r", "f", "N", "L_over_H", "walls")},
               "target": target, "t_end": st["t_end"], "frame_interval": st["frame_interval"],
               "seeds": args.seeds,
               "steady": [bool(info["steady_state_reached"]) for _, info in runs],
               "predicted": st["errors"],
               "reached_median": {X: float(np.median([r[X] for r in reached]))
                                  for X in QUANTITIES},
               "seed_scatter": scatter}
        out.append(row)
        print(json.dumps(row))
    (Path(args.work) / "check.json").write_text(json.dumps(out, indent=1))
    print("\n| scene | target | t_end / frames | steady | "
          + " | ".join(f"{X}: predicted / reached / seeds" for X in QUANTITIES) + " |")
    print("|---" * (4 + len(QUANTITIES)) + "|")
    for r in out:
        s = r["scene"]
        print(f"| r = {s['r']:g}, f = {s['f']:g}, N = {s['N']}, L/H = {s['L_over_H']:g}, "
              f"{s['walls']} | {r['target']:g} | {r['t_end']:g} / {r['frame_interval']:g} | "
              f"{sum(r['steady'])}/{len(r['steady'])} | "
              + " | ".join(f"{r['predicted'][X]:.2%} / {r['reached_median'][X]:.2%} / "
                           f"{r['seed_scatter'][X]:.2%}" for X in QUANTITIES) + " |")


if __name__ == "__main__":
    main()
