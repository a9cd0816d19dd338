"""A/B of `hydro.stability.modes` against another version of the module, interleaved.

Loads the module from a file (e.g. `git show REV:hydro/stability.py > /tmp/old.py`) beside the
current one and times `modes` at the same k on the same base state, alternating A and B, and
prints the per-k ratios (A time over B time). The modes must agree (eigenvalues bit for bit).
Usage:
    .venv/bin/python benchmarks/ab_stability.py OLD.py SCENE.json [--k K ...] [--rounds R]
(SCENE.json: a pipeline scene; plug scenes are regularised at delta = 3e-4, as the pipeline).
"""

import argparse
import importlib.util
import json
import sys
import time

import numpy as np

from hydro import stability as B
from hydro.walls import for_scene


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("old")
    ap.add_argument("scene")
    ap.add_argument("--k", type=float, nargs="+", default=[0.5, 2.7, 12.0])
    ap.add_argument("--rounds", type=int, default=2)
    args = ap.parse_args()
    spec = importlib.util.spec_from_file_location("hydro.stability_a", args.old)
    A = importlib.util.module_from_spec(spec)
    A.__package__ = "hydro"
    sys.modules["hydro.stability_a"] = A
    spec.loader.exec_module(A)
    sc = json.load(open(args.scene))
    hp = sc["hydro"]
    wall = for_scene(sc["walls"], "auto", hp["eps"], sc["L"])
    _, base, fine, used = B.prepared(hp["R"], hp["f"], hp["eps"], "enskog", wall, B.POINTS,
                                     1e-8, 3e-4)
    print(f"{args.scene}: {len(base.y)} points, regularised {used}")
    ratios = []
    for rnd in range(args.rounds):
        for k in args.k:
            t = {}
            for name, mod in (("A", A), ("B", B)) if rnd % 2 == 0 else (("B", B), ("A", A)):
                t0 = time.perf_counter()
                m = mod.modes(base, k, 6, check=fine, shapes=True)
                t[name] = (time.perf_counter() - t0, m)
            same = [x["growth_rate"] for x in t["A"][1]] == [x["growth_rate"] for x in t["B"][1]]
            ratios.append(t["A"][0] / t["B"][0])
            print(f"round {rnd} k = {k:g}: A {t['A'][0]:.2f} s, B {t['B'][0]:.2f} s, "
                  f"A/B {ratios[-1]:.2f}, same eigenvalues {same}", flush=True)
    print(f"A/B median {np.median(ratios):.2f} (range {min(ratios):.2f}-{max(ratios):.2f})")


if __name__ == "__main__":
    main()
