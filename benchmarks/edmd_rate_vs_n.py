"""Production rate of the EDMD on steady channels of several N against the short calibration run
of `plugflow plan --calibrate`, measured in alternation.

Usage: .venv/bin/python benchmarks/edmd_rate_vs_n.py [--N 1155 2310 6480] [--rounds 4]
    [--collisions 1000000]

The channels are the seed's Fig. 1 geometry (f = 0.5, L/H = 1.25, r = 0.95, rough walls) at each
N, from their steady states at t = 300 (edmd.bench's cached checkpoints; made once, about 15,
30 and 150 CPU s at these N). Each round times the calibration run
(analysis.plan.EDMD_CALIBRATION_RUN) and then each channel for ``--collisions`` pair
collisions; prints each rate, and per N the median over the rounds of the channel's rate over
the calibration run's of the same round: at N = 6480 that is the inverse of
``EDMD_CALIBRATION_RATIO``; the others give the table ``EDMD_RATE``'s shape in N.
"""

from __future__ import annotations

import argparse
import statistics

from analysis.plan import EDMD_CALIBRATION_RUN
from edmd.bench import bench


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--N", type=int, nargs="+", default=[1155, 2310, 6480])
    ap.add_argument("--rounds", type=int, default=4)
    ap.add_argument("--collisions", type=int, default=1_000_000)
    a = ap.parse_args(argv)
    ratios = {N: [] for N in a.N}
    for k in range(a.rounds):
        cal = bench(**EDMD_CALIBRATION_RUN, progress=False)["collisions_per_second"]
        line = [f"round {k + 1}: calibration run {cal / 1e6:.3f} M/s"]
        for N in a.N:
            r = bench(N=N, collisions=a.collisions, progress=k == 0)["collisions_per_second"]
            ratios[N].append(r / cal)
            line.append(f"N = {N} {r / 1e6:.3f} M/s ({r / cal:.3f})")
        print("; ".join(line), flush=True)
    for N in a.N:
        med = statistics.median(ratios[N])
        print(f"N = {N}: steady channel over calibration run, median {med:.3f} "
              f"({min(ratios[N]):.3f}-{max(ratios[N]):.3f})")


if __name__ == "__main__":
    main()
