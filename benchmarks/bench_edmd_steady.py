"""EDMD at the steady state of a channel: events per collision by kind, and the rate.

Run:  .venv/bin/python benchmarks/bench_edmd_steady.py [--N 6480] [--t-steady 300]
The seed's Fig. 1 channel (f = 0.5, L/H = 1.25, r = 0.95, rough walls, tc = 1e-4) is run from
the lattice start to ``--t-steady`` (steady from t ~ 300: docs/fig3.md, benchmarks/README.md),
then 3 million collisions are timed (process CPU time). Prints JSON.
"""

import argparse
import json
import time

from edmd import Simulation
from plugflow.scene import Scene


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--N", type=int, default=6480)
    ap.add_argument("--t-steady", dest="t_steady", type=float, default=300.0)
    ap.add_argument("--collisions", type=int, default=3_000_000)
    a = ap.parse_args()
    geo = Scene(r=0.95, f=0.5, N=a.N, L_over_H=1.25, walls="rough")
    s = Simulation.random(a.N, geo.L, geo.H, 0.95, 1.0, "rough", 1e-4, seed=1)
    t0 = time.process_time()
    s.run(t_end=a.t_steady)
    warm = time.process_time() - t0
    s.reset_stats()
    t0 = time.process_time()
    s.run_collisions(a.collisions)
    dt = time.process_time() - t0
    st = s.stats()
    pc = st["pair_collisions"]
    print(json.dumps({
        "N": a.N, "state": f"steady, from t = {a.t_steady:g}",
        "collisions_per_second": pc / dt, "events_per_second": st["events"] / dt,
        "events_per_collision": {"pair": 1.0, "wall": st["wall_collisions"] / pc,
                                 "cell_crossing": st["cell_crossings"] / pc,
                                 "stale": st["stale"] / pc, "all": st["events"] / pc},
        "tc_elastic_fraction": st["tc_elastic"] / pc, "warmup_cpu_seconds": warm,
        "timed_cpu_seconds": dt}, indent=2))


if __name__ == "__main__":
    main()
