"""Speed of `plugflow hydro stability` on the default one-phase scene (docs/stability.md).

Prints the wall time of the leading modes at one k (with the check at 3/2 of the resolution)
and of a 40-k dispersion curve, at the default resolution; with --rigid-plug the same for the
seed's Fig. 1 plug state with its plug rigid (one k, 4 modes, 40 intervals per domain checked
at 60). Usage:
    .venv/bin/python benchmarks/bench_stability.py [--points N] [--rigid-plug]
"""

import argparse
import time

import numpy as np

from hydro import rigid_plug as RP
from hydro import stability as S
from hydro.walls import kinetic

# the default sweep's f = 0.3 scene (results/r~0.9/f~0.3/N~1155/LH~1.25/walls~rough/scene.json)
R, F, EPS, SPACING = 1020.729, 0.3059234, 0.0048236578, 0.99320


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--points", type=int, default=None)
    ap.add_argument("--rigid-plug", dest="rigid_plug", action="store_true")
    args = ap.parse_args()
    if args.rigid_plug:
        return rigid(args.points or RP.POINTS)
    args.points = args.points or S.POINTS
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


def rigid(points):
    """The Fig. 1 state (docs/stability.md) with its plug rigid, at k H = 1.676."""
    eps = 0.0026057
    wall = kinetic(eps, 0.99535)
    t0 = time.perf_counter()
    sol = RP.plug_state(1795.03, 0.50533, wall=wall)
    base, fine = RP.state(sol, eps, points, wall), RP.state(sol, eps, (3 * points) // 2, wall)
    t_base = time.perf_counter() - t0
    times = []
    for _ in range(3):
        t = time.perf_counter()
        m = S.modes(base, 1.676, 4, check=fine)
        times.append(time.perf_counter() - t)
    print(f"rigid plug, points {points} ({len(base.y)} collocation points): base states "
          f"{t_base:.2f} s; one k (4 modes, checked) median {np.median(times):.2f} s, max "
          f"{max(times):.2f} s; leading s = {m[0]['growth_rate']:.6f} "
          f"{m[0]['frequency']:+.6f}i")


if __name__ == "__main__":
    main()
