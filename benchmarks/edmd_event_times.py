"""Where the EDMD's time goes, per kind of work, at the steady state of the seed's Fig. 1 channel.

Run:  .venv/bin/python benchmarks/edmd_event_times.py [--state CKPT] [--rounds 6]
          [--collisions 500000] [--frame 10] [--json]
The core is compiled a second time with -DEDMD_TIMERS (into a temporary directory; the package
never carries that build): a time stamp (rdtsc) around every event, summed per kind: the pop
(q_top with its refills), a pair collision with the two predictions after it, a stale event
and its prediction, a cell crossing and its partial prediction, a wall collision, the frame's
rebuild. Each kind includes the entry of its predictions into the queue. Ticks are turned into
nanoseconds by the timed chunks' own process CPU time. The timer build and the production build
(edmd/_edmd*.so) are advanced from the same state in alternating chunks (benchmarks/ab_edmd.py),
so the timers' own cost is printed beside the figures (ratio of the two rates).
"""

from __future__ import annotations

import argparse
import ctypes
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))
sys.path.insert(0, str(ROOT))

from ab_edmd import Core, load_state  # noqa: E402

KINDS = ("pop", "pair", "stale", "cell_crossing", "wall", "other", "reframe")


def build_timed(out: Path) -> Path:
    so = out / "_edmd_timed.so"
    cc = os.environ.get("CC", "gcc")
    cmd = [cc, "-std=c11", "-O3", "-DEDMD_TIMERS", "-fPIC", "-shared",
           str(ROOT / "edmd" / "src" / "edmd.c"), "-o", str(so), "-lm"]
    subprocess.run(cmd, check=True)
    return so


def production_library() -> Path:
    import importlib.machinery

    for suffix in importlib.machinery.EXTENSION_SUFFIXES:
        p = ROOT / "edmd" / f"_edmd{suffix}"
        if p.is_file():
            return p
    raise SystemExit("edmd/_edmd*.so is missing: ./run.sh setup")


def timers(core):
    n = len(KINDS)
    ticks, counts = np.zeros(n), np.zeros(n)
    fn = core.lib.edmd_timers
    fn.restype = ctypes.c_int
    fn.argtypes = [ctypes.c_void_p, np.ctypeslib.ndpointer(np.float64),
                   np.ctypeslib.ndpointer(np.float64)]
    if fn(core.h, ticks, counts) != n:
        raise SystemExit("the timer build has other kinds than this script")
    return ticks, counts


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--state", help="EDMD checkpoint (default: the cached Fig. 1 steady state)")
    ap.add_argument("--rounds", type=int, default=6)
    ap.add_argument("--collisions", type=int, default=500_000)
    ap.add_argument("--frame", type=float, default=10.0,
                    help="moving-frame interval of both builds (0: cells in the lab)")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    if args.state is None:
        from edmd.bench import steady_checkpoint

        args.state = str(steady_checkpoint())
    state = load_state(args.state)
    with tempfile.TemporaryDirectory() as tmp:
        timed = Core(str(build_timed(Path(tmp))), state, args.frame)
        plain = Core(str(production_library()), state, args.frame)
        rates = [[], []]
        sum_ticks, sum_counts, cpu, coll = np.zeros(len(KINDS)), np.zeros(len(KINDS)), 0.0, 0.0
        for _ in range(args.rounds):
            k0, n0 = timers(timed)
            _, c0 = timed.counts()
            t0 = time.process_time()
            r, _ = timed.chunk(args.collisions)
            cpu += time.process_time() - t0
            k1, n1 = timers(timed)
            coll += timed.counts()[1] - c0
            sum_ticks += k1 - k0
            sum_counts += n1 - n0
            rates[0].append(r)
            rates[1].append(plain.chunk(args.collisions)[0])
    ns_per_tick = cpu * 1e9 / sum_ticks.sum()
    kinds = {}
    for k, name in enumerate(KINDS):
        ns = sum_ticks[k] * ns_per_tick
        kinds[name] = {"per_collision": sum_counts[k] / coll,
                       "ns_per_event": ns / sum_counts[k] if sum_counts[k] else 0.0,
                       "ns_per_collision": ns / coll,
                       "share": sum_ticks[k] / sum_ticks.sum()}
    overhead = statistics.median(b / a for a, b in zip(*rates, strict=True))
    out = {"state": args.state, "frame_interval": args.frame, "collisions": coll,
           "ns_per_collision": cpu * 1e9 / coll, "kinds": kinds,
           "timed_collisions_per_second": statistics.median(rates[0]),
           "production_collisions_per_second": statistics.median(rates[1]),
           "production_over_timed": overhead}
    if args.json:
        print(json.dumps(out, indent=2))
        return
    print(f"{coll:.0f} pair collisions from {args.state} (frame interval {args.frame:g}); "
          f"timer build {out['timed_collisions_per_second'] / 1e6:.3f} M/s, production "
          f"{out['production_collisions_per_second'] / 1e6:.3f} M/s (ratio {overhead:.3f}: "
          "the timers' own cost)")
    print(f"{'kind':<14} {'per collision':>13} {'ns / event':>11} {'ns / collision':>15} "
          f"{'share':>7}")
    for name, v in kinds.items():
        print(f"{name:<14} {v['per_collision']:>13.4f} {v['ns_per_event']:>11.1f} "
              f"{v['ns_per_collision']:>15.1f} {100 * v['share']:>6.1f}%")
    print(f"{'all':<14} {'':>13} {'':>11} {out['ns_per_collision']:>15.1f}")


if __name__ == "__main__":
    main()
