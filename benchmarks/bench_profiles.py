"""Coarse-graining cost against the MD time that produced the frames.

Run:  .venv/bin/python benchmarks/bench_profiles.py TRAJECTORY.h5 RUN_SUMMARY.json
(defaults: the f = 0.6 scene of the default pipeline). Prints frames per second of the
reading path and of the binned and kernel coarse-graining, and the ratio to the MD CPU time.

      .venv/bin/python benchmarks/bench_profiles.py --ab [--rounds 5] TRAJECTORY ...
times the whole ``plugflow profiles`` command as the pipeline runs it (profiles, maps,
kymograph, snapshot) with the trajectory read once into memory (A) against read from disk at
each pass (B, ``--low-memory``), interleaved A B A B ..., CPU seconds of the child process.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from analysis.coarse import Grid, coarse_grain
from analysis.trajectory import open_trajectory

DEFAULT = Path("results/r~0.9/f~0.6/N~1155/LH~1.25/walls~rough/edmd")


def cost(traj_path: Path, run_path: Path) -> None:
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


def child_cpu(cmd: list[str]) -> tuple[float, float]:
    """CPU seconds (user + system) and peak RSS (MB) of one child process."""
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, ru = os.wait4(proc.pid, 0)
    if status != 0:
        sys.exit(f"{' '.join(cmd)} failed: {proc.stderr.read().decode()}")
    return ru.ru_utime + ru.ru_stime, ru.ru_maxrss / 1024


def ab(paths: list[Path], rounds: int) -> None:
    plugflow = str(Path(sys.executable).with_name("plugflow"))
    with tempfile.TemporaryDirectory() as tmp:
        for path in paths:
            out = [f"--out={tmp}/p.h5", f"--snapshot={tmp}/s.png", f"--map={tmp}/m.png",
                   f"--kymograph={tmp}/k.png"]
            res = {"memory": [], "low-memory": []}
            rss = {}
            for _ in range(rounds):
                for name, extra in (("memory", []), ("low-memory", ["--low-memory"])):
                    c, m = child_cpu([plugflow, "profiles", str(path), *out, *extra])
                    res[name].append(c)
                    rss[name] = max(rss.get(name, 0.0), m)
            ratio = [b / a for a, b in zip(res["memory"], res["low-memory"], strict=True)]
            print(f"{path} ({path.stat().st_size / 1e6:.1f} MB):")
            for name, v in res.items():
                print(f"  {name:>10}: median {statistics.median(v):.2f} CPU s "
                      f"(min {min(v):.2f}, max {max(v):.2f}), peak RSS {rss[name]:.0f} MB")
            print(f"  low-memory / memory: median {statistics.median(ratio):.2f} "
                  f"(range {min(ratio):.2f}-{max(ratio):.2f}, {rounds} interleaved pairs)")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("paths", nargs="*", type=Path)
    ap.add_argument("--ab", action="store_true", help="A/B of plugflow profiles: memory or not")
    ap.add_argument("--rounds", type=int, default=5)
    a = ap.parse_args()
    if a.ab:
        ab(a.paths or [DEFAULT / "trajectory.h5"], a.rounds)
        return
    traj = a.paths[0] if a.paths else DEFAULT / "trajectory.h5"
    run = a.paths[1] if len(a.paths) > 1 else DEFAULT / "run_summary.json"
    cost(traj, run)


if __name__ == "__main__":
    main()
