"""The regularised plug's critical L/H as DELTA -> 0 and under refinement (docs/stability.md).

The seed's Fig. 1 state (kinetic walls, the rough wall's spacing) with the plug's fluidity
floored at DELTA (hydro.closures.Regularised). For each DELTA (largest first) and each
resolution (intervals per Chebyshev domain), the sinuous mode that bounds the unstable band is
followed by shift-invert (hydro.stability.nearest_eigenpair, one LU per solve) from the
eigenvalue of the previous DELTA or resolution, and the band edge k_c (Re s(k_c) = 0) is found
by the secant method in k. A full QZ spectrum is computed once, at the first (DELTA, points),
to pick the mode. At each k_c the mode's Chebyshev tail and its eigenvalue at 3/2 of the
resolution are reported (hydro.stability's two tests of a resolved mode), and the leading
eigenvalue of the full sinuous spectrum is not recomputed (the band edge is what the critical
L/H needs; the fastest mode lies at smaller k).

    .venv/bin/python docs/scripts/stability_delta.py --deltas 1e-3 3e-4 1e-4 3e-5 \
        --points 64 96 128 --json delta.json
    .venv/bin/python docs/scripts/stability_delta.py --deltas 3e-5 1e-5 --points 96 128 192 \
        --seed K RE_S IM_S      # from the last DELTA's row (k_c, growth_at_k_c, frequency)
    .venv/bin/python docs/scripts/stability_delta.py --closure fitted:results/closures/fitted.json \
        --deltas 3e-4 1e-4 --points 64 96 128 --seed 2.7925 0.1633 -32.95 \
        --at-lh 2.0 2.125 2.25 2.375 --json stability_fitted.json   # the fitted closure's edge
"""

import argparse
import json
import math
import sys
import time

import numpy as np

from hydro import stability as st
from hydro.walls import kinetic

#: the Fig. 1 state in the hydro's convention (docs/stability.md)
R, F, EPS, SPACING = 1795.03, 0.50533, 0.0026057, 0.99535


def sinuous(base, k):
    """The sinuous class's reduced pencil (A, B) and its map Q back to the full stacking."""
    return st._reduced(base, k)["sinuous"]


def track(base, k, sigma):
    """The sinuous eigenvalue nearest sigma at k, and its eigenvector (full stacking)."""
    Ar, Br, Q = sinuous(base, k)
    s, v = st.nearest_eigenpair(Ar, Br, sigma)
    return s, Q @ v


def edge(base, k0, s0, k1, tol=2e-5, steps=40, max_step=0.05):
    """Secant in k for Re s = 0 along the branch through (k0, s0); returns k_c, s(k_c) and
    its eigenvector.

    Each step is at most ``max_step`` of k (the branch is followed by shift-invert from the
    previous eigenvalue, which holds only for small steps; a flat Re s(k) would otherwise throw
    the secant far away). Every iterate is printed to stderr. ``tol`` 2e-5 of k: below DELTA =
    1e-4 the eigenvalue's real part carries a numerical noise of about 5e-4 at fixed k (the
    secant's last iterates jitter by 1e-4 in k), so a finer tolerance buys nothing."""
    s_a = track(base, k0, s0)[0]
    ka, kb = k0, k1
    s_b, v_b = track(base, kb, s_a)
    for _ in range(steps):
        print(f"  k = {kb:.7f}  s = {s_b.real:+.3e} {s_b.imag:+.5f}i", file=sys.stderr,
              flush=True)
        if s_b.real == s_a.real:
            break
        kc = kb - s_b.real * (kb - ka) / (s_b.real - s_a.real)
        kc = min(max(kc, kb * (1 - max_step)), kb * (1 + max_step))
        ka, s_a = kb, s_b
        kb, (s_b, v_b) = kc, track(base, kc, s_b)
        if abs(kb - ka) < tol * kb:
            break
    return kb, s_b, v_b


def walk(base, fine, k0, s0, k1, step=0.02):
    """The branch through (k0, s0) followed to k1 in steps of at most ``step`` of k H; the
    eigenvalue there, its eigenvalue at 3/2 of the resolution and its Chebyshev tail."""
    n = max(1, math.ceil(abs(k1 - k0) / step))
    s, v = s0, None
    for j in range(1, n + 1):
        s, v = track(base, k0 + (k1 - k0) * j / n, s)
    Af, Bf, _ = sinuous(fine, k1)
    s_fine = st.nearest_eigenpair(Af, Bf, s, vector=False)[0]
    return {"growth": float(s.real), "frequency": float(s.imag),
            "fine_growth": float(s_fine.real), "tail": st.tail(base, v)}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--deltas", type=float, nargs="+", default=[1e-3, 3e-4, 1e-4, 3e-5])
    ap.add_argument("--points", type=int, nargs="+", default=[64, 96, 128])
    ap.add_argument("--k-start", type=float, default=2.45,
                    help="k H where the sinuous mode is picked from the full spectrum")
    ap.add_argument("--seed", type=float, nargs=3, metavar=("K", "RE_S", "IM_S"),
                    help="start from this eigenvalue at this k H (a row of an earlier run) "
                    "instead of the full spectrum")
    ap.add_argument("--closure", default="enskog",
                    help="enskog | gzb | fitted:PATH (a file of plugflow closure-fit)")
    ap.add_argument("--at-lh", type=float, nargs="*", default=[], metavar="L_OVER_H",
                    help="also the band-edge mode's growth rate at these channel lengths "
                    "(k H = 2 pi H / L), followed from k_c")
    ap.add_argument("--json")
    args = ap.parse_args()
    wall = kinetic(EPS, SPACING)
    rows, seed_k, seed_s = [], args.k_start, None
    if args.seed:
        seed_k, seed_s = args.seed[0], complex(args.seed[1], args.seed[2])
    for delta in args.deltas:
        k_here, s_here = seed_k, seed_s
        for P in args.points:
            t0 = time.process_time()
            try:
                sol, base, fine, _ = st.prepared(R, F, EPS, args.closure, wall, P, 1e-8, delta)
            except st.StabilityError as exc:
                rows.append({"delta": delta, "points": P, "error": str(exc)})
                print(json.dumps(rows[-1]), flush=True)
                continue
            if s_here is None:  # the first state: pick the least stable resolved sinuous mode
                ms = [m for m in st.modes(base, k_here, 6, check=fine)
                      if m["symmetry"] == "sinuous"]
                best = ([m for m in ms if m["resolved"]] or ms)[0]
                s_here = complex(best["growth_rate"], best["frequency"])
            s_here = track(base, k_here, s_here)[0]  # carry the seed to this (delta, P)
            kc, sc, vec = edge(base, k_here, s_here, k_here * 1.01)
            Af, Bf, _ = sinuous(fine, kc)
            s_fine = st.nearest_eigenpair(Af, Bf, sc, vector=False)[0]
            width = float(np.ptp(sol.y[sol.n >= st.N_ETA]))
            row = {"delta": delta, "points": P, "plug_width": width,
                   "k_c": float(kc), "critical_L_over_H": 2 * math.pi / kc,
                   "frequency": float(sc.imag), "growth_at_k_c": float(sc.real),
                   "fine_shift": float(abs(s_fine - sc)), "fine_growth": float(s_fine.real),
                   "tail": st.tail(base, vec)}
            row["at"] = [dict(L_over_H=lh, **walk(base, fine, kc, sc, 2 * math.pi / lh))
                         for lh in args.at_lh]
            row["cpu_seconds"] = time.process_time() - t0
            rows.append(row)
            print(json.dumps(row), flush=True)
            k_here, s_here = kc, sc
        # the next DELTA starts from this DELTA's coarsest resolved result
        first = next((r for r in rows if r.get("delta") == delta and "k_c" in r), None)
        if first is not None:
            seed_k, seed_s = first["k_c"], complex(first["growth_at_k_c"], first["frequency"])
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"R": R, "f": F, "eps": EPS, "wall_spacing": SPACING,
                       "closure": args.closure, "rows": rows}, fh,
                      indent=1)


if __name__ == "__main__":
    main()
