"""What the EDMD run's column record (the wave tests' sums between frames) costs.

Run:  .venv/bin/python benchmarks/column_record_cost.py [--N 1155] [--f 0.6] [--t-end 100]
          [--rounds 3] [--interval 0.25]
The same scene (rough channel, r = 0.9, L/H = 1.25, frames every 10) is run whole by
``edmd.run.run_scene``, alternately with ``column_interval`` equal to the frame interval (the
run stops at its frames only, and records the sums there) and with ``--interval`` (a stop, a
state read and the sums every ``--interval``); the process CPU time of each run, all of it
(engine, stops, sums, HDF5), is printed with the ratio of the two medians. The trajectories of
the two are the same bit for bit (tests/test_edmd_run.py), so the ratio is the record's cost.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from edmd.run import run_scene  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--N", type=int, default=1155)
    ap.add_argument("--f", type=float, default=0.6)
    ap.add_argument("--t-end", type=float, default=100.0)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--interval", type=float, default=0.25)
    a = ap.parse_args()
    scene = {"N": a.N, "f": a.f, "L_over_H": 1.25, "r": 0.9, "gravity": 1.0, "walls": "rough",
             "t_end": a.t_end, "sample_interval": 10.0, "seed": 1, "tc": 1e-4}
    cpu = {"frames only": [], f"every {a.interval:g}": []}
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(a.rounds):
            for name, ci in (("frames only", 10.0), (f"every {a.interval:g}", a.interval)):
                out = Path(tmp) / f"{k}_{ci}.h5"
                t0 = time.process_time()
                run_scene(dict(scene, column_interval=ci), out, progress=False)
                cpu[name].append(time.process_time() - t0)
                print(f"round {k}: {name:12s} {cpu[name][-1]:7.2f} CPU s", flush=True)
    med = {name: statistics.median(v) for name, v in cpu.items()}
    base, rec = med["frames only"], med[f"every {a.interval:g}"]
    print(f"N = {a.N}, f = {a.f}, t_end = {a.t_end:g}: medians {base:.2f} and {rec:.2f} CPU s, "
          f"ratio {rec / base:.4f} ({1e3 * (rec - base) / (a.t_end / a.interval):.3g} ms "
          f"per sample)")


if __name__ == "__main__":
    main()
