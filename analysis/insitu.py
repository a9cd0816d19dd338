"""Profiles from LAMMPS' in-situ slab averages, for runs that keep no trajectory.

A LAMMPS run with ``--no-dump`` (config ``lammps.output: profiles``) writes only
``profiles_insitu.txt``: ``fix ave/chunk`` over slabs of 1 d across the channel, one block per
dump interval (10 samples each), with the number density, <v_x>, <v_x^2> and <v_y^2>. From the
blocks after the run's steady-state time: n, u = <v_x> and T = (<v_x^2> - <v_x>^2 + <v_y^2>)/2,
with block errors over ``blocks`` groups of blocks. This T subtracts the slab's mean velocity,
not the local one at each disk (MODEL.md section 4): with slabs of 1 d the difference is (u'
d)^2/24, below 1 % of T wherever the shear rate u' < sqrt(0.24 T). `plugflow compare` cross-
checks the in-situ slabs against the post-hoc coarse-graining of trajectory runs: on the default
scenes n within 1.7-2.0 % and u within 3.2-5.1 % rms of their maxima (the two grids differ: 1 d
slabs centred on the axis, against H/round(H) slabs from the wall, and the velocity is steep
near the walls). No snapshots, maps or x-dependence test: those need positions.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from plugflow.io import LAMMPS_META, read_lammps_meta

from .coarse import Profiles, profile_shapes_hold
from .compare import read_insitu


def insitu_profiles(path, t_start: float | None = None, blocks: int = 8) -> Profiles:
    """Profiles from ``profiles_insitu.txt`` of a finished LAMMPS run (its directory holds
    ``trajectory.dump.meta.json`` and ``run_summary.json``)."""
    path = Path(path)
    work = path.parent
    for need in (LAMMPS_META, "run_summary.json"):
        if not (work / need).is_file():
            raise ValueError(f"{work / need} is missing: {path} is not in a finished LAMMPS "
                             "run directory")
    meta = read_lammps_meta(work, needs=("H", "derived"))
    summary = json.loads((work / "run_summary.json").read_text())
    t, y, blk = read_insitu(path, meta["derived"]["dt"])
    if len(t) == 0:
        raise ValueError(f"{path} holds no complete block of in-situ profiles")
    given = t_start
    if t_start is None:
        t_start = summary["t_steady"]
    sel = np.flatnonzero(t >= t_start - 1e-9)
    if len(sel) < 2:
        raise ValueError(f"{path}: {len(sel)} in-situ block(s) after t = {t_start:g}; the run "
                         "is too short to average (lengthen lammps.t_end)")
    groups = [g for g in np.array_split(sel, min(blocks, len(sel))) if len(g)]
    per = []
    for g in groups:
        m = blk[g].mean(axis=0)  # columns: density/number, vx, vx^2, vy^2
        n, u = m[:, 0], m[:, 1]
        per.append((n, u, 0.5 * (m[:, 2] - u**2 + m[:, 3])))
    arr = np.array(per)  # groups x 3 x slabs
    mean = arr.mean(axis=0)
    err = (arr.std(axis=0, ddof=1) / math.sqrt(len(groups)) if len(groups) > 1
           else np.full_like(mean, np.nan))
    H = meta["H"]
    inside = np.abs(y) <= 0.5 * H + 1e-9
    # steady: the run's own test (mean velocity and kinetic energy of its thermo output) and,
    # as for trajectories, the profile shapes of the window's two halves (with the window
    # the run found, not one given by hand)
    steady = bool(summary["steady_state_reached"])
    detail = {"run": "steady" if steady else "not steady (the run's thermo test)"}
    if given is None:
        shapes = profile_shapes_hold({name: arr[:, j, inside]
                                      for j, name in enumerate(("n", "u", "T"))})
        detail["profile_shapes"] = shapes
        steady = steady and shapes["hold"]
    return Profiles(y[inside], mean[0][inside], mean[1][inside], mean[2][inside],
                    err[0][inside], err[1][inside], err[2][inside],
                    grid="in-situ slabs of 1 d (LAMMPS ave/chunk)",
                    t_window=(float(t[sel[0]]), float(t[sel[-1]])),
                    steady=steady, frames=int(len(sel)),
                    meta={"engine": "lammps", "source": "in-situ", "steady": detail})
