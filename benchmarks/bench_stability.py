"""Speed of `plugflow hydro stability` on the default one-phase scene (docs/stability.md).

Prints the wall time of the leading modes at one k (with the check at 3/2 of the resolution)
and of a 40-k dispersion curve, at the default resolution. Usage:
    .venv/bin/python benchmarks/bench_stability.py [--points N]
"""

import argparse
import time

import numpy as np

from hydro import stability as S
from hydro.walls import kinetic

# the default sweep's f = 0.3 scene (results/r~0.9/f~0.3/N~1155/LH~1.25/walls~rough/scene.json)
R, F, EPS, SPACING = 1020.729, 0.3059234, 0.0048236578, 0.99320


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--points", type=int, default=S.POINTS)
    args = ap.parse_args()
    wall = kinetic(EPS, SPACING)
    t0 = time.perf_counter()
    sol = S.steady_state(R, F, EPS, wall=wall)
    base = S.base_state(sol, EPS, args.points, wall)
    fine = S.base_state(sol, EPS, (3 * args.points) // 2, wall)
    t_base = time.perf_counter() - t0
    times = []
    for _ in range(5):
        t = time.perf_counter()
        S.modes(base, 2 * np.pi / 2.5, 6, check=fine)
        times.append(time.perf_counter() - t)
    t = time.perf_counter()
    res = S.analyse(R, F, EPS, np.geomspace(0.25, 40, 40), wall=wall, count=4,
                    points=args.points)
    t_curve = time.perf_counter() - t
    print(f"points {args.points}: base state {t_base:.2f} s; one k (6 modes, checked) "
          f"median {np.median(times):.3f} s, max {max(times):.3f} s; 40 k {t_curve:.1f} s "
          f"(status {res['status']}, critical L/H {res['critical_L_over_H']:.4g})")


if __name__ == "__main__":
    main()
