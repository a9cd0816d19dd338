"""EDMD engine speed: collisions and events per second on one core.

Run:  .venv/bin/python benchmarks/bench_edmd.py [--quick]
Default scene: seed Fig. 1 channel (f = 0.5, L/H = 1.25, r = 0.95, rough walls, g = 1), for
N from 10^3 to 10^6; and an elastic periodic box at area fraction 0.5 for comparison.
"""

from __future__ import annotations

import argparse
import math
import time

from edmd import Simulation
from edmd.cli import bench


def box(N, nu=0.5, collisions=2_000_000):
    L = math.sqrt(N * math.pi / 4 / nu)
    s = Simulation.random(N, L, L, 1.0, 0.0, "periodic", 0.0, seed=1)
    s.run(duration=2.0)
    s.reset_stats()
    t = time.perf_counter()
    s.run_collisions(collisions)
    dt = time.perf_counter() - t
    st = s.stats()
    return st["pair_collisions"] / dt, st["events"] / dt


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    a = ap.parse_args()
    Ns = [1000, 6480, 100_000] if a.quick else [1000, 6480, 30_000, 100_000, 300_000, 1_000_000]
    print(f"{'N':>9} {'channel coll/s':>15} {'events/s':>12} {'cross frac':>10} "
          f"{'box(0.5) coll/s':>16}")
    for N in Ns:
        coll = max(2_000_000, 3 * N)
        r = bench(N=N, collisions=coll, warmup=2.0)
        bc, _ = box(N, collisions=coll)
        print(f"{N:9d} {r['collisions_per_second']:15.4g} {r['events_per_second']:12.4g} "
              f"{r['cell_crossing_fraction']:10.3f} {bc:16.4g}", flush=True)


if __name__ == "__main__":
    main()
