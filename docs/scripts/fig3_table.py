"""The Fig. 3 table of docs/fig3.md from a finished fig3 preset (results/fig3 by default).

Per scene, sorted by R (the hydro's R, filled width H - d): R over enskog's no-slip border
R_c(0.5) = 379.66, r, R; the MD's plug widths by area fraction (nu >= 0.71) and by shear
(|du/dy| below 3 sigma) with the errors `plugflow profiles` gives; the centre area fraction;
the hydro's widths (`enskog` with the rough wall's kinetic conditions and with no-slip, gzb
kinetic); u0 of the MD and of `enskog` kinetic; the EDMD run's CPU seconds (Snakemake's
benchmark file).

    .venv/bin/python docs/scripts/fig3_table.py results/fig3
"""

import argparse
import csv
import json
from pathlib import Path

import h5py

R_C = 379.66  # enskog, no-slip, f = 0.5, at the Fig. 1 geometry's eps (docs/fig3.md)


def row(scene_dir: Path) -> dict:
    sc = json.loads((scene_dir / "scene.json").read_text())
    cmp_ = json.loads((scene_dir / "edmd" / "compare.json").read_text())["comparison"]
    with h5py.File(scene_dir / "edmd" / "profiles.h5", "r") as h5:
        pw = json.loads(h5.attrs["summary"])["plug_width"]
    with open(scene_dir / "benchmarks" / "edmd_run.tsv") as fh:
        cpu = float(list(csv.DictReader(fh, delimiter="\t"))[-1]["cpu_time"])
    var = cmp_["variants"]
    return {"R": sc["hydro"]["R"], "r": sc["r"], "w_nu": pw["area_fraction"],
            "w_nu_err": pw["area_fraction_err"], "w_shear": pw["shear"],
            "w_shear_err": pw["shear_err"], "nu": cmp_["nu_center_md"],
            "nu_err": cmp_["nu_center_md_err"], "w_ek": cmp_["plug_width_hydro"],
            "w_en": var["enskog_no-slip"]["plug_width_hydro"],
            "w_gk": var["gzb_kinetic"]["plug_width_hydro"], "u0": cmp_["u_center_md"],
            "u0_err": cmp_["u_center_md_err"], "u0_ek": cmp_["u_center_hydro"], "cpu": cpu}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("results", nargs="?", default="results/fig3")
    a = ap.parse_args()
    rows = sorted((row(p.parent) for p in Path(a.results).glob("r~*/*/*/*/*/edmd")
                   if (p / "compare.json").exists()), key=lambda x: x["R"])
    print("| R/R_c | r | R | w MD (nu >= 0.71) / d | w MD (shear) / d | centre area fraction "
          "| w enskog kinetic | w enskog no-slip | w gzb kinetic | u0 MD | u0 enskog kinetic "
          "| EDMD CPU s |")
    print("|" + "---|" * 12)
    for x in rows:
        print(f"| {x['R'] / R_C:.2f} | {x['r']:.6f} | {x['R']:.1f} | {x['w_nu']:.1f} ± "
              f"{x['w_nu_err']:.1f} | {x['w_shear']:.1f} ± {x['w_shear_err']:.1f} | "
              f"{x['nu']:.4f} ± {x['nu_err']:.4f} | {x['w_ek']:.1f} | {x['w_en']:.1f} | "
              f"{x['w_gk']:.1f} | {x['u0']:.2f} ± {x['u0_err']:.2f} | {x['u0_ek']:.1f} | "
              f"{x['cpu']:.0f} |")
    print(f"\n{len(rows)} scenes; EDMD {sum(x['cpu'] for x in rows) / 60:.1f} CPU minutes")


if __name__ == "__main__":
    main()
