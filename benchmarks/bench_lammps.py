"""LAMMPS soft-disk channel: steps and particle-steps per second at the steady state.

The seed's Fig. 1 channel family (f = 0.5, L/H = 1.25, r = 0.95, rough walls, default
stiffness), N = 1155 and 6480, started from the steady state of the same channel run by the
EDMD to t = 300 (`edmd.bench.steady_checkpoint`, cached; the plug moves at ~140 sqrt(g d) there,
so the neighbour lists are rebuilt as often as in production, which the lattice start, at
rest, does not show). Input variants, run in interleaved rounds on the same start:

* ``now``: the input `plugflow lammps input` writes;
* ``full``: the same with the fixes it no longer needs (``nve/sphere disc``, ``enforce2d``,
  ``freeze``), i.e. the input before they were dropped (the same trajectory bit for bit,
  tests/test_lammps_stage.py);
* ``skinS``: ``now`` with neighbour skin S (d) instead of 0.3;
* ``newton``: ``now`` with ``newton on`` (pairs across ranks computed once, forces sent back).

Modes: ``serial``, ``mpi2`` (2 MPI ranks), ``omp2`` (1 rank, 2 OpenMP threads, ``-sf omp``).

Run:  .venv/bin/python benchmarks/bench_lammps.py [--N 1155 6480] [--modes serial mpi2]
      [--variants now full] [--rounds 2] [--t 0.5] [--state steady|lattice]
"""

from __future__ import annotations

import argparse
import re
import shutil
import tempfile
from pathlib import Path

from lammps_inputs.generate import LammpsSettings, derived, write_inputs
from lammps_inputs.run import run_lammps
from plugflow.scene import Scene

MODES = {"serial": (1, 1), "mpi2": (2, 1), "omp2": (1, 2)}


def timing(log):
    text = Path(log).read_text()
    steps = re.findall(r"Performance: .*?([0-9.]+) timesteps/s", text)
    sections = dict(re.findall(r"^(\w+)\s*\|[^|]+\|[^|]+\|[^|]+\|[^|]+\|\s*([0-9.]+)", text,
                               re.M))
    builds = re.findall(r"Neighbor list builds = (\d+)", text)
    return float(steps[-1]), sections, int(builds[-1])


def variant(text: str, name: str) -> str:
    if name == "now":
        return text
    if name == "full":
        extra = "fix             twod all enforce2d\n"
        if "wall freeze" not in text:  # the earlier input froze the wall group always
            extra += "fix             frozen wall freeze\n"
        out = text.replace("flow nve\n", "flow nve/sphere disc\n" + extra)
        assert out != text, "no integrator line found"
        return out
    if name == "newton":
        out = text.replace("newton          off", "newton          on")
        assert out != text, "no newton line found"
        return out
    if name.startswith("skin"):
        out = text.replace("neighbor        0.3 bin", f"neighbor        {float(name[4:])} bin")
        assert out != text, "no neighbor line found"
        return out
    raise ValueError(f"unknown variant {name!r}")


def start_state(N, state):
    if state == "lattice":
        return None
    from edmd.bench import steady_checkpoint
    from edmd.sim import load_checkpoint

    sim, _ = load_checkpoint(steady_checkpoint(N=N))
    return sim.state()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--N", type=int, nargs="+", default=[1155, 6480])
    ap.add_argument("--modes", nargs="+", default=["serial", "mpi2"], choices=list(MODES))
    ap.add_argument("--variants", nargs="+", default=["now", "full"])
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--t", type=float, default=0.5, help="simulated time per run")
    ap.add_argument("--state", default="steady", choices=["steady", "lattice"])
    a = ap.parse_args(argv)
    print(f"{'N':>6} {'mode':>7} {'variant':>8} {'steps/s':>9} {'particle-steps/s':>17} "
          f"{'builds':>6}  time split (%)", flush=True)
    rows = []
    for N in a.N:
        sc = Scene(r=0.95, f=0.5, N=N, L_over_H=1.25)
        s = LammpsSettings(t_end=a.t, dump_interval=a.t / 2)
        d = derived(sc, s)
        base = Path(tempfile.mkdtemp())
        write_inputs(sc, s, base, start=start_state(N, a.state))
        text = (base / "in.lmp").read_text()
        for rnd in range(a.rounds):
            for mode in a.modes:
                for name in a.variants:
                    work = Path(tempfile.mkdtemp())
                    for f in base.iterdir():
                        shutil.copy(f, work)
                    (work / "in.lmp").write_text(variant(text, name))
                    run_lammps(work, *MODES[mode])
                    sps, sec, builds = timing(work / "log.lammps")
                    shutil.rmtree(work)
                    rows.append((N, mode, name, rnd, sps))
                    split = ", ".join(f"{k} {v}" for k, v in sec.items() if k in
                                      ("Pair", "Neigh", "Comm", "Modify", "Output", "Other"))
                    print(f"{N:6d} {mode:>7} {name:>8} {sps:9.0f} {sps * N:17.4g} {builds:6d}  "
                          f"{split}  (round {rnd + 1}, dt = {d['dt']:.3g}, {d['steps']} steps)",
                          flush=True)
        shutil.rmtree(base)
    summary(rows, a.variants[0])


def summary(rows, ref):
    """Median steps/s per (N, mode, variant) and the median (range) over rounds of the ratio
    to variant ``ref`` of the same round (the paired ratio cancels the machine's drift)."""
    import numpy as np

    print(f"\nmedian over rounds; ratio = variant / {ref} in the same round, median (min-max)")
    runs = {(N, m, v, r): sps for N, m, v, r, sps in rows}
    for N, m, v in dict.fromkeys((N, m, v) for N, m, v, _, _ in rows):
        sps = [x for (N2, m2, v2, _), x in runs.items() if (N2, m2, v2) == (N, m, v)]
        ratio = [x / runs[(N, m, ref, r)] for (N2, m2, v2, r), x in runs.items()
                 if (N2, m2, v2) == (N, m, v)]
        print(f"{N:6d} {m:>7} {v:>8} {np.median(sps):9.0f} steps/s {np.median(sps) * N:10.3g} "
              f"particle-steps/s  ratio {np.median(ratio):.2f} ({min(ratio):.2f}-{max(ratio):.2f})")


if __name__ == "__main__":
    main()
