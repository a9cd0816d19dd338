"""Hydrodynamic solver: speed, tolerance study, and the physics figures quoted in hydro/README.md.

Run:  .venv/bin/python benchmarks/bench_hydro.py [--quick]
Prints plain text; nothing here is a test (no assertion depends on machine speed).
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from hydro import bistable_window, border, border_point, one_phase, plug_at_width, plug_branch
from plugflow.scene import Scene


def timed(fn, *a, repeat=1, **kw):
    ts, out = [], None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn(*a, **kw)
        ts.append(time.perf_counter() - t)
    return out, ts


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="speed figures only")
    args = ap.parse_args()

    print("== speed ==")
    Rs = np.geomspace(1, 300, 25)
    ts = [timed(one_phase, R, 0.5)[1][0] for R in Rs]
    print(f"one-phase solve, f = 0.5, 25 R in [1, 300]: "
          f"median {1e3 * statistics.median(ts):.1f} ms, max {1e3 * max(ts):.1f} ms")
    fs = list(np.linspace(0.05, 0.75, 40))
    for closure in ("enskog", "gzb"):
        _, t = timed(border, fs, closure)
        print(f"phase border, 40 f in [0.05, 0.75], {closure}: {t[0]:.2f} s")
    for closure in ("enskog", "gzb"):
        for gap in (0.0, 0.022):
            b, t = timed(plug_branch, 0.5, closure, gap)
            print(f"full plug branch f = 0.5, {closure}, gap = {gap}: {t[0]:.2f} s, "
                  f"{len(b.s)} points, w up to {b.s[-1]:.3f}, R up to {b.lam[-1]:.4g}")
    if args.quick:
        return

    print("\n== tolerance study (f = 0.5, enskog) ==")
    print(f"{'tol':>8} {'R_c':>14} {'nodes':>6} {'ms':>7} {'R(w=0.2)':>14} {'nodes':>6} {'ms':>7}")
    for tol in (1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8):
        b, tb = timed(border_point, 0.5, tol=tol)
        p, tp = timed(plug_at_width, 0.2, 0.5, tol=tol)
        print(f"{tol:8.0e} {b.R:14.8f} {b.nodes:6d} {1e3 * tb[0]:7.1f} {p.R:14.8f} {p.nodes:6d} "
              f"{1e3 * tp[0]:7.1f}")

    print("\n== phase border R_c(f) ==")
    fs = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7]
    for closure in ("enskog", "gzb"):
        sols = border(fs, closure)
        pairs = zip(fs, sols, strict=True)
        print(f"{closure:>7}: " + "  ".join(f"f={f:.1f}: {s.R:9.2f}" for f, s in pairs))

    fig1 = Scene(r=0.95, f=0.5, N=6480, L_over_H=1.25)
    print("\n== Fig. 1 scene against the border (seed: R(Fig. 1)/R_c(0.5) = 4.34) ==")
    for closure in ("enskog", "gzb"):
        Rc = border_point(0.5, closure).R
        hp = fig1.hydro()
        Rc_h = border_point(hp["f"], closure).R
        print(f"{closure:>7}: R_c(0.5) = {Rc:.2f}; R/R_c = {fig1.R / Rc:.2f} (wall-line H); "
              f"with the rough-wall width H - d: R = {hp['R']:.1f}, f = {hp['f']:.4f}, "
              f"R/R_c = {hp['R'] / Rc_h:.2f}")

    print("\n== w(R) at f = 0.5 ==")
    for closure in ("enskog", "gzb"):
        b = plug_branch(0.5, closure)
        sel = [i for i in range(0, len(b.s), max(1, len(b.s) // 8))]
        print(f"{closure:>7}: " + ", ".join(f"w={b.s[i]:.3f}@R={b.lam[i]:.1f}" for i in sel))
        print(f"         end: {b.message}")

    print("\n== bistable window against the solid-phase density gap (f = 0.5) ==")
    print("(physical hard-disk gap: area fractions 0.70 -> 0.72, i.e. gap = 0.0221 n_max)")
    for closure in ("enskog", "gzb"):
        Rc = border_point(0.5, closure).R
        for gap in (0.0, 0.002, 0.005, 0.01, 0.0221, 0.05):
            b = plug_branch(0.5, closure, gap, w_stop=0.2)
            win = bistable_window(b, Rc)
            if win:
                wf = min(b.folds, key=lambda x: x[1])[0]
                print(f"{closure:>7} gap={gap:<7}: window R in ({win[0]:.3f}, {win[1]:.3f}), "
                      f"width {100 * (win[1] - win[0]) / win[1]:.3f} % of R_c, "
                      f"fold at w = {wf:.4f}")
            else:
                d = (b.lam[1] - b.lam[0]) / (b.s[1] - b.s[0])
                print(f"{closure:>7} gap={gap:<7}: no fold; dR/dw at w->0 = {d:.2f}")

    print("\n== small-w expansion, gap = 0: R(w) - R_c against w ==")
    for closure in ("enskog", "gzb"):
        Rc = border_point(0.5, closure).R
        ws = np.array([0.004, 0.008, 0.016, 0.032])
        dR = np.array([plug_at_width(w, 0.5, closure).R - Rc for w in ws])
        k = np.polyfit(np.log(ws), np.log(dR), 1)[0]
        print(f"{closure:>7}: R - R_c = " + ", ".join(f"{d:.3e}" for d in dR)
              + f"  -> exponent {k:.2f}")


if __name__ == "__main__":
    main()
