"""Interleaved A/B timing of two builds of the EDMD core on the same state, in one process.

Run:  .venv/bin/python benchmarks/ab_edmd.py A.so[:FRAME] B.so[:FRAME] [--state CKPT]
          [--rounds 8] [--collisions 500000]
Each build is loaded with ctypes from its own path (two copies of the core side by side), a
simulation of each is made from the same checkpoint (default: the cached steady state of the
seed's Fig. 1 channel, edmd/bench.py), and the two are advanced in alternating chunks of
``--collisions`` pair collisions, each timed in process CPU time: on a noisy machine both see
the same noise, and the ratio of each pair of chunks is the figure. ``:FRAME`` sets the
moving-frame interval of that build (edmd_set_frame; only builds that have it). Prints JSON.
To make build A from an earlier commit: ``git worktree add /tmp/base REV`` and, in it,
``python setup.py build_ext --inplace``.
"""

from __future__ import annotations

import argparse
import ctypes
import json
import statistics
import time

import h5py
import numpy as np

_dp = np.ctypeslib.ndpointer(dtype=np.float64, flags="C_CONTIGUOUS")


class Core:
    """Just enough of a build's C API to run and count (edmd.h)."""

    def __init__(self, path, state, frame):
        self.lib = lib = ctypes.CDLL(path)
        lib.edmd_create.restype = ctypes.c_void_p
        lib.edmd_create.argtypes = [ctypes.c_int, ctypes.c_double, ctypes.c_double,
                                    ctypes.c_int, ctypes.c_double, ctypes.c_double,
                                    ctypes.c_double, _dp, _dp, ctypes.c_double,
                                    ctypes.POINTER(ctypes.c_int)]
        lib.edmd_run.restype = ctypes.c_int
        lib.edmd_run.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_int64]
        lib.edmd_get_stats.argtypes = [ctypes.c_void_p, ctypes.c_void_p]
        lib.edmd_set_last_collision.argtypes = [ctypes.c_void_p, _dp]
        lib.edmd_wall_model.restype = ctypes.c_int
        lib.edmd_wall_model.argtypes = [ctypes.c_char_p]
        size = lib.edmd_stats_size() if hasattr(lib, "edmd_stats_size") else 80
        self.buf = (ctypes.c_double * (size // 8))()
        err = ctypes.c_int(0)
        a = state["attrs"]
        self.h = lib.edmd_create(len(state["pos"]), a["L"], a["H"],
                                 lib.edmd_wall_model(str(a["walls"]).encode()),
                                 a["restitution"], a["gravity"], a["tc"],
                                 state["pos"].ravel().copy(), state["vel"].ravel().copy(),
                                 a["time"], ctypes.byref(err))
        if not self.h:
            raise SystemExit(f"{path}: edmd_create failed ({err.value})")
        lib.edmd_set_last_collision(self.h, state["t_last"].copy())
        if frame:
            lib.edmd_set_frame.restype = ctypes.c_int
            lib.edmd_set_frame.argtypes = [ctypes.c_void_p, ctypes.c_double]
            if lib.edmd_set_frame(self.h, frame) != 0:
                raise SystemExit(f"{path}: edmd_set_frame({frame}) failed")

    def counts(self):
        self.lib.edmd_get_stats(self.h, self.buf)
        return self.buf[0], self.buf[2]  # events, pair collisions (edmd_stats_t order)

    def chunk(self, collisions):
        ev0, c0 = self.counts()
        t0 = time.process_time()
        while self.counts()[1] < c0 + collisions:
            rc = self.lib.edmd_run(self.h, float("inf"), int(max(1000, collisions)))
            if rc < 0:
                raise SystemExit(f"edmd_run failed ({rc})")
        dt = time.process_time() - t0
        ev1, c1 = self.counts()
        return (c1 - c0) / dt, (ev1 - ev0) / (c1 - c0)


def load_state(path):
    with h5py.File(path, "r") as h5:
        return {"pos": np.ascontiguousarray(h5["positions"][()]),
                "vel": np.ascontiguousarray(h5["velocities"][()]),
                "t_last": np.ascontiguousarray(h5["last_collision"][()]),
                "attrs": dict(h5.attrs)}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--state", help="EDMD checkpoint (default: the cached Fig. 1 steady state)")
    ap.add_argument("--rounds", type=int, default=8)
    ap.add_argument("--collisions", type=int, default=500_000)
    args = ap.parse_args()
    if args.state is None:
        from edmd.bench import steady_checkpoint

        args.state = str(steady_checkpoint())
    state = load_state(args.state)
    cores = []
    for spec in (args.a, args.b):
        path, _, frame = spec.partition(":")
        cores.append(Core(path, state, float(frame) if frame else 0.0))
    rates = [[], []]
    epc = [0.0, 0.0]
    for _ in range(args.rounds):
        for k, c in enumerate(cores):
            r, e = c.chunk(args.collisions)
            rates[k].append(r)
            epc[k] = e
    ratio = [b / a for a, b in zip(*rates, strict=True)]
    print(json.dumps({"a": args.a, "b": args.b, "state": args.state,
                      "a_collisions_per_second": statistics.median(rates[0]),
                      "b_collisions_per_second": statistics.median(rates[1]),
                      "a_events_per_collision": epc[0], "b_events_per_collision": epc[1],
                      "ratio_b_over_a_median": statistics.median(ratio),
                      "ratio_min": min(ratio), "ratio_max": max(ratio),
                      "rounds": args.rounds, "collisions_per_chunk": args.collisions},
                     indent=2))


if __name__ == "__main__":
    main()
