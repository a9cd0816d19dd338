"""EDMD engine speed: collisions and events per second on one core.

Run:  .venv/bin/python benchmarks/bench_edmd.py [--quick]
Default scene: seed Fig. 1 channel (f = 0.5, L/H = 1.25, r = 0.95, rough walls, g = 1), for
N from 10^3 to 10^6; and an elastic periodic box at area fraction 0.5 for comparison.

"channel" is `plugflow edmd bench`: max(2e6, 3N) collisions after 2 time units, so a small
channel is timed far later in its evolution (hundreds of collisions per disk: denser, fewer cell
crossings per collision) than a large one (3 per disk). "equal state" times every N over the
same stretch of the same evolution: from t = 2, 3 collisions per disk, repeated over seeds
until 2e6 collisions are timed; N is then the only difference. The box is in equilibrium.
"""

from __future__ import annotations

import argparse
import math
import time

from edmd import Simulation
from edmd.bench import bench
from plugflow.scene import Scene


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


def channel_equal_state(N, per_disk=3.0, total=2_000_000):
    """Collisions/s of the Fig. 1 channel from t = 2 over per_disk collisions per disk."""
    geo = Scene(r=0.95, f=0.5, N=N, L_over_H=1.25, walls="rough")
    done, dt, seed = 0.0, 0.0, 1
    while done < total:
        s = Simulation.random(N, geo.L, geo.H, 0.95, 1.0, "rough", 1e-4, seed=seed)
        s.run(duration=2.0)
        s.reset_stats()
        t = time.perf_counter()
        s.run_collisions(int(per_disk * N))
        dt += time.perf_counter() - t
        done += s.stats()["pair_collisions"]
        seed += 1
    return done / dt


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    a = ap.parse_args()
    Ns = [1000, 6480, 100_000] if a.quick else [1000, 6480, 30_000, 100_000, 300_000, 1_000_000]
    print(f"{'N':>9} {'channel coll/s':>15} {'events/s':>12} {'cross frac':>10} "
          f"{'equal state':>12} {'box(0.5) coll/s':>16}")
    for N in Ns:
        coll = max(2_000_000, 3 * N)
        r = bench(N=N, collisions=coll, warmup=2.0, state="lattice", progress=False)
        ev = r["events_per_collision"]
        eq = channel_equal_state(N)
        bc, _ = box(N, collisions=coll)
        print(f"{N:9d} {r['collisions_per_second']:15.4g} {r['events_per_second']:12.4g} "
              f"{ev['cell_crossing'] / ev['all']:10.3f} {eq:12.4g} {bc:16.4g}", flush=True)


if __name__ == "__main__":
    main()
