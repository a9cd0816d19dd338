"""The tables of docs/fig3.md and docs/fig4.md from a finished fig3 or fig4 preset.

    .venv/bin/python docs/scripts/preset_table.py fig3 [results/fig3]
    .venv/bin/python docs/scripts/preset_table.py fig4 [results/fig4]

fig3, per scene sorted by R (the hydro's R, filled width H - d): R over enskog's no-slip
border R_c(0.5) = 379.66, r, R; the MD's plug widths by area fraction (nu >= 0.71) and by
shear (|du/dy| below 3 sigma) with the errors `plugflow profiles` gives; the centre area
fraction; the hydro's widths (`enskog` with the rough wall's kinetic conditions and with
no-slip, `gzb` kinetic); u0 of the MD and of `enskog` kinetic.

fig4, per scene sorted by L/H: N, t_end, the time-averaged maps' chi^2 (`x_dependence_chi2`),
the centre line's sinuous mode (power over the noise floor, its k, its amplitude), the
time-averaged plug width (nu >= 0.71), the wave's speed where the frames resolve it, the
averaging window.

Both end with the EDMD run's CPU seconds (`cpu_seconds` of its run summary: every segment of
a run resumed from checkpoints).
"""

import argparse
import json
from pathlib import Path

import h5py
import yaml

R_C = 379.66  # enskog, no-slip, f = 0.5, at the Fig. 1 geometry's eps (docs/fig3.md)


def _read(scene_dir: Path):
    sc = json.loads((scene_dir / "scene.json").read_text())
    with h5py.File(scene_dir / "edmd" / "profiles.h5", "r") as h5:
        summary = json.loads(h5.attrs["summary"])
    # the engine's own CPU seconds, summed over the segments of a run resumed from checkpoints
    # (a Snakemake benchmark file times the last job only)
    cpu = float(json.loads((scene_dir / "edmd" / "run_summary.json").read_text())["cpu_seconds"])
    return sc, summary, cpu


def fig3_row(scene_dir: Path) -> tuple[float, str, float]:
    sc, s, cpu = _read(scene_dir)
    c = json.loads((scene_dir / "edmd" / "compare.json").read_text())["comparison"]
    pw, var, R = s["plug_width"], c["variants"], sc["hydro"]["R"]
    return R, (f"| {R / R_C:.2f} | {sc['r']:.6f} | {R:.1f} | {pw['area_fraction']:.1f} ± "
               f"{pw['area_fraction_err']:.1f} | {pw['shear']:.1f} ± {pw['shear_err']:.1f} | "
               f"{c['nu_center_md']:.4f} ± {c['nu_center_md_err']:.4f} | "
               f"{c['plug_width_hydro']:.1f} | {var['enskog_no-slip']['plug_width_hydro']:.1f} | "
               f"{var['gzb_kinetic']['plug_width_hydro']:.1f} | {c['u_center_md']:.2f} ± "
               f"{c['u_center_md_err']:.2f} | {c['u_center_hydro']:.1f} | {cpu:.0f} |"), cpu


def fig4_row(scene_dir: Path) -> tuple[float, str, float]:
    sc, s, cpu = _read(scene_dir)
    run = yaml.safe_load((scene_dir / "edmd" / "scene.yaml").read_text())
    w, pw = s["waves"]["sinuous"], s["plug_width"]
    amp = f"{w['amplitude']:.1f}" if w["detected"] else "-"
    speed = ("- (no wave)" if not w.get("detected") else f"{w['speed']:.1f}"
             if w.get("speed_resolved") else "not resolved")
    win = s["averaging_window"]
    return sc["L_over_H"], (
        f"| {sc['L_over_H']:g} | {sc['N']} | {run['t_end']:g} | {s['x_dependence_chi2']:.2f} | "
        f"{w['power_ratio']:.3g} (k = {w['k']}) | {amp} | {pw['area_fraction']:.1f} ± "
        f"{pw['area_fraction_err']:.1f} | {speed} | {win[0]:g}-{win[1]:g} | {cpu:.0f} |"), cpu


HEADERS = {
    "fig3": ["R/R_c", "r", "R", "w MD (nu >= 0.71) / d", "w MD (shear) / d",
             "centre area fraction", "w enskog kinetic", "w enskog no-slip", "w gzb kinetic",
             "u0 MD", "u0 enskog kinetic", "EDMD CPU s"],
    "fig4": ["L/H", "N", "t_end", "chi^2 (time-averaged maps)", "sinuous mode: power / noise",
             "its amplitude / d", "plug width (time-averaged, nu >= 0.71) / d", "wave speed",
             "averaged over t", "EDMD CPU s"],
}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("preset", choices=sorted(HEADERS))
    ap.add_argument("results", nargs="?")
    a = ap.parse_args()
    make, needs = (fig3_row, "compare.json") if a.preset == "fig3" else (fig4_row, "profiles.h5")
    dirs = [p.parent for p in Path(a.results or f"results/{a.preset}").glob("r~*/*/*/*/*/edmd")
            if (p / needs).exists()]
    rows = sorted(make(d) for d in dirs)
    print("| " + " | ".join(HEADERS[a.preset]) + " |")
    print("|" + "---|" * len(HEADERS[a.preset]))
    for _, line, _ in rows:
        print(line)
    print(f"\n{len(rows)} scenes; EDMD {sum(r[2] for r in rows) / 60:.1f} CPU minutes")


if __name__ == "__main__":
    main()
