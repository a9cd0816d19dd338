"""The Fig. 4 preset's rows of the table in docs/fig4.md, from a finished run (results/fig4).

Per scene, sorted by L/H: N, t_end, the time-averaged maps' chi^2 (`x_dependence_chi2`), the
centre line's sinuous mode (power over the noise floor, its k, its amplitude), the
time-averaged plug width (nu >= 0.71) with its error, the wave's speed where the frames
resolve it, the averaging window, and the EDMD run's CPU seconds (Snakemake's benchmark file).

    .venv/bin/python docs/scripts/fig4_table.py results/fig4
"""

import argparse
import csv
import json
from pathlib import Path

import h5py
import yaml


def row(scene_dir: Path) -> dict:
    sc = json.loads((scene_dir / "scene.json").read_text())
    run = yaml.safe_load((scene_dir / "edmd" / "scene.yaml").read_text())
    with h5py.File(scene_dir / "edmd" / "profiles.h5", "r") as h5:
        s = json.loads(h5.attrs["summary"])
    with open(scene_dir / "benchmarks" / "edmd_run.tsv") as fh:
        cpu = float(list(csv.DictReader(fh, delimiter="\t"))[-1]["cpu_time"])
    w = s["waves"]["sinuous"]
    return {"LH": sc["L_over_H"], "N": sc["N"], "t_end": run["t_end"],
            "chi2": s["x_dependence_chi2"], "power": w["power_ratio"], "k": w["k"],
            "amp": w["amplitude"] if w["detected"] else None,
            "speed": w["speed"] if w.get("speed_resolved") else None,
            "w": s["plug_width"]["area_fraction"], "w_err": s["plug_width"]["area_fraction_err"],
            "window": s["averaging_window"], "cpu": cpu}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("results", nargs="?", default="results/fig4")
    a = ap.parse_args()
    rows = sorted((row(p.parent) for p in Path(a.results).glob("r~*/*/*/*/*/edmd")
                   if (p / "profiles.h5").exists()), key=lambda x: x["LH"])
    print("| L/H | N | t_end | chi^2 (time-averaged maps) | sinuous mode: power / noise "
          "| its amplitude / d | plug width (time-averaged, nu >= 0.71) / d | wave speed "
          "| averaged over t | EDMD CPU s |")
    print("|" + "---|" * 10)
    for x in rows:
        amp = f"{x['amp']:.1f}" if x["amp"] is not None else "-"
        speed = f"{x['speed']:.1f}" if x["speed"] is not None else "not resolved"
        print(f"| {x['LH']:g} | {x['N']} | {x['t_end']:g} | {x['chi2']:.2f} | "
              f"{x['power']:.3g} (k = {x['k']}) | {amp} | {x['w']:.1f} ± {x['w_err']:.1f} | "
              f"{speed} | {x['window'][0]:g}-{x['window'][1]:g} | {x['cpu']:.0f} |")
    print(f"\n{len(rows)} scenes; EDMD {sum(x['cpu'] for x in rows) / 60:.1f} CPU minutes")


if __name__ == "__main__":
    main()
