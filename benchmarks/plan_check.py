"""The cost model of `plugflow plan` (analysis/plan.py) against measured runs.

Usage: .venv/bin/python benchmarks/plan_check.py [benchmarks/plan_runs.json] [--chi enskog]
Prints, per run, the predicted and the measured CPU seconds and their ratio, then the spread
and how many lie within a factor 1.5. ``--chi enskog``: the collision count with `enskog`'s
contact value everywhere (the model before the crystal's free-volume value, docs/plan.md).
A run recorded with a ``speed`` (benchmarks/plan_batch.py: `plugflow plan --calibrate`'s
measurement just before it) is predicted at that speed, the others uncalibrated (speed 1).
"""

import argparse
import json
from pathlib import Path

import numpy as np

import analysis.plan
from analysis.plan import plan


def enskog_chi(n):
    """`enskog`'s contact value at every density (no free-volume value in the crystal)."""
    from hydro.closures import get

    return get("enskog").chi(np.minimum(np.asarray(n) / analysis.plan.N_MAX, 0.999))


def main(path):
    runs = json.loads(Path(path).read_text())["runs"]
    ratios = []
    print("| run | engine | N | predicted CPU s | measured CPU s | ratio |")
    print("|---|---|---|---|---|---|")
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
        pred = plan(cfg, edmd_speed=speed, lammps_speed=speed)["scenes"][0][r["engine"]][
            "cpu_seconds"]
        ratio = pred / r["cpu_seconds"]
        ratios.append(ratio)
        print(f"| {r['name']} | {r['engine']} | {sc['N']} | {pred:.4g} | {r['cpu_seconds']:.4g} "
              f"| {ratio:.3f} |")
    within = sum(1 / 1.5 <= x <= 1.5 for x in ratios)
    print(f"\n{len(ratios)} runs: ratio {min(ratios):.3f} ... {max(ratios):.3f}, "
          f"median {sorted(ratios)[len(ratios) // 2]:.3f}; within 1.5: {within}")


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("runs", nargs="?", default=Path(__file__).with_name("plan_runs.json"))
    ap.add_argument("--chi", choices=("plan", "enskog"), default="plan",
                    help="the collision count's contact value: the plan's, or enskog's")
    args = ap.parse_args()
    if args.chi == "enskog":
        analysis.plan._chi_cost = enskog_chi
    main(args.runs)
