"""The ratio behind ``plugflow plan --calibrate``'s LAMMPS speed: the short timing run's rate
over a production run's, measured in alternation on this machine.

Run:  .venv/bin/python benchmarks/lammps_calibration.py [--rounds 2] [--t-end 200]
Per round: the short run (``analysis.plan.lammps_short_run``: the default plug scene from its
random start to t = 1), a production run of the same scene to ``--t-end`` (200: as the default
pipeline runs it, frames every 10), the short run again. Rates are particle-steps per CPU
second of the LAMMPS process. Prints each run, then per round the short runs' mean over the
production run's rate (the machine's drift within a round cancels), their median and range:
the value of ``analysis.plan.LAMMPS_CALIBRATION_RATIO``.
"""

from __future__ import annotations

import argparse
import statistics
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from analysis.plan import lammps_short_run  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--t-end", type=float, default=200.0)
    a = ap.parse_args()
    ratios = []
    for k in range(a.rounds):
        short = [lammps_short_run()]
        prod = lammps_short_run(t_end=a.t_end)
        short.append(lammps_short_run())
        for name, r in (("short", short[0]), ("production", prod), ("short", short[1])):
            print(f"round {k}: {name:10s} {r['particle_steps_per_second']:.4g} particle-steps "
                  f"per CPU s ({r['steps']} steps, {r['atoms']} atoms, "
                  f"{r['cpu_seconds']:.1f} CPU s)", flush=True)
        ratios.append(statistics.mean(s["particle_steps_per_second"] for s in short)
                      / prod["particle_steps_per_second"])
        print(f"round {k}: ratio short / production {ratios[-1]:.4f}", flush=True)
    print(f"ratio: median {statistics.median(ratios):.4f} (range {min(ratios):.4f}-"
          f"{max(ratios):.4f}) over {len(ratios)} rounds")


if __name__ == "__main__":
    main()
