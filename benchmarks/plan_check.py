"""The cost model of `plugflow plan` (analysis/plan.py) against measured runs.

Usage: .venv/bin/python benchmarks/plan_check.py [benchmarks/plan_runs.json]
Prints, per run, the predicted and the measured CPU seconds and their ratio, then the spread.
A run recorded with a ``speed`` (benchmarks/plan_batch.py: `plugflow plan --calibrate`'s
measurement just before it) is predicted at that speed, the others uncalibrated (speed 1).
"""

import json
import sys
from pathlib import Path

from analysis.plan import plan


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
    print(f"\n{len(ratios)} runs: ratio {min(ratios):.3f} ... {max(ratios):.3f}, "
          f"median {sorted(ratios)[len(ratios) // 2]:.3f}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).with_name("plan_runs.json"))
