"""LAMMPS soft-disk channel: steps and particle-steps per second, serial, 2 MPI ranks,
2 OpenMP threads, for N = 1155 and 6480 (f = 0.5, L/H = 1.25, r = 0.95, rough walls).

Run:  .venv/bin/python benchmarks/bench_lammps.py
"""

from __future__ import annotations

import re
import tempfile
from pathlib import Path

from lammps_inputs.generate import LammpsSettings, derived, write_inputs
from lammps_inputs.run import run_lammps
from plugflow.scene import Scene


def timing(log):
    text = Path(log).read_text()
    steps = re.findall(r"Performance: .*?([0-9.]+) timesteps/s", text)
    sections = dict(re.findall(r"^(\w+)\s*\|[^|]+\|[^|]+\|[^|]+\|[^|]+\|\s*([0-9.]+)", text,
                               re.M))
    return float(steps[-1]), sections


def main():
    print(f"{'N':>6} {'mode':>10} {'steps/s':>10} {'particle-steps/s':>17}  time split (%)")
    for N in (1155, 6480):
        sc = Scene(r=0.95, f=0.5, N=N, L_over_H=1.25)
        s = LammpsSettings(t_end=4.0, dump_interval=2.0)
        d = derived(sc, s)
        for mode, ranks, threads in (("serial", 1, 1), ("2 MPI", 2, 1), ("2 OpenMP", 1, 2)):
            with tempfile.TemporaryDirectory() as tmp:
                write_inputs(sc, s, tmp)
                run_lammps(tmp, ranks, threads)
                sps, sec = timing(Path(tmp) / "log.lammps")
            split = ", ".join(f"{k} {v}" for k, v in sec.items() if k in
                              ("Pair", "Neigh", "Comm", "Modify", "Output"))
            print(f"{N:6d} {mode:>10} {sps:10.0f} {sps * N:17.4g}  {split}  "
                  f"(dt = {d['dt']:.3g}, {d['steps']} steps)", flush=True)


if __name__ == "__main__":
    main()
