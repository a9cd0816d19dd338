"""Coarse-graining cost against the MD time that produced the frames.

Run:  .venv/bin/python benchmarks/bench_profiles.py TRAJECTORY.h5 RUN_SUMMARY.json
(defaults: the f = 0.6 scene of the default pipeline). Prints frames per second of the
reading path and of the binned and kernel coarse-graining, and the ratio to the MD CPU time.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

from analysis.coarse import Grid, coarse_grain
from analysis.trajectory import open_trajectory

DEFAULT = Path("results/r~0.9/f~0.6/N~1155/LH~1.25/walls~rough/edmd")


def main():
    traj_path = Path(sys.argv[1]) if len(sys.argv) > 1 else DEFAULT / "trajectory.h5"
    run_path = Path(sys.argv[2]) if len(sys.argv) > 2 else DEFAULT / "run_summary.json"
    md_cpu = json.loads(run_path.read_text())["cpu_seconds"]
    t = time.process_time()
    traj = open_trajectory(traj_path)
    t_open = time.process_time() - t
    t = time.process_time()
    n = sum(1 for _ in traj.frames())
    t_read = time.process_time() - t
    print(f"{traj_path}: {n} frames of {traj.N} disks; MD cost {md_cpu:.2f} CPU s")
    print(f"open {t_open:.3f} s; read {n / t_read:.0f} frames/s")
    for grid in (Grid(traj.H, bins=int(round(traj.H))), Grid(traj.H, kernel_width=1.0)):
        t = time.process_time()
        coarse_grain(traj, grid)
        dt = time.process_time() - t
        print(f"{grid.label:>18}: {dt:.3f} CPU s = {100 * dt / md_cpu:.2f} % of the MD time "
              f"({n / dt:.0f} frames/s, 3 passes)")


if __name__ == "__main__":
    main()
