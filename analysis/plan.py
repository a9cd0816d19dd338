r"""What a sweep will cost, before any job runs (``plugflow plan CONFIG``).

**EDMD.** The CPU time of a run is its number of pair collisions over the engine's rate. The
collisions come from the scene's own steady hydro state (the state the comparison uses, with
the scene's wall conditions): per unit time

    Gamma = (L/2) int n(y) omega(y) dy,   omega = 2 sqrt(pi) n d chi(n) sqrt(T / m),

the Enskog collision frequency of 2D hard disks (checked against elastic EDMD boxes within
0.5-2.5 % at area fractions 0.1-0.65), with chi `enskog`'s, and above the freezing area
fraction 0.70 the smaller of it and the hard-disk crystal's free-volume value
(:func:`_chi_solid`), times ``edmd.t_end``. The rate, collisions per CPU
second, is :data:`EDMD_RATE`: the engine's equal-state channel benchmark (benchmarks/README.md)
at each N, times 0.9, the ratio of a steady channel's production rate to that benchmark
(1.19-1.26 M/s against 1.38 M/s at N = 6480, measured on the Fig. 3 and Fig. 1 runs), plus
the frames written (:data:`EDMD_FRAME_SECONDS` each).

**LAMMPS.** Steps = t_end / dt (dt from the stiffness and ``dt_factor``, as the inputs are
written), times the atoms (flowing disks and wall disks), over :data:`LAMMPS_RATE`
particle-steps per CPU second (the median of eight default-scene runs; one rank).

**Other jobs.** The hydro solve, linear stability, borders, branches, coarse-graining and the
small jobs at their measured costs (:data:`JOB_SECONDS`).

Memory: a base plus a cost per disk, from the runs' peak resident sizes.

The predictions are checked against measured runs in docs/plan.md (ratio predicted/measured).
Errors: the statistical error each run will reach, from the same hydro state
(analysis/errors.py); with ``accuracy.target`` set, the run lengths it needs (:func:`run_settings`).
Not modelled: queue waits on a cluster; the other jobs' costs at settings other than the
defaults they were measured at.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from plugflow.scene import N_MAX, NU_MAX
from plugflow.walls import WALLS

#: EDMD pair collisions per CPU second against N (log-linear between the points)
EDMD_RATE = ((1_000, 1.23e6), (6_480, 1.24e6), (30_000, 0.81e6), (100_000, 0.81e6),
             (300_000, 0.72e6), (1_000_000, 0.65e6))
#: ``plugflow plan --calibrate``: the engine's rate on a short run made on the spot
#: (:func:`edmd.bench.bench` at N = 1620, lattice start, 10^6 collisions after t = 2, 0.7 CPU s)
#: over its production rate on the steady Fig. 1 channel, the two measured in alternation on
#: 2026-12-19 (5 rounds: 0.88-0.97, median 0.907). The short run's rate now over this ratio is
#: today's production rate; over EDMD_RATE at N = 6480, the speed the EDMD's predictions are
#: divided by (the machine's speed of the day and the engine's since the rates were measured).
EDMD_CALIBRATION_RATIO = 0.907
EDMD_CALIBRATION_RUN = {"N": 1620, "state": "lattice", "collisions": 1_000_000}
#: EDMD CPU seconds per trajectory frame (the observables, the HDF5 write: default plug scene,
#: N = 1155, t = 200, frames every 2 against every 10, two A/B pairs on 2026-12-17: 0.023 and
#: 0.036 s; taken as a cost per frame, since at N = 12960 a disk-proportional cost would
#: overpredict the run with frames every time unit by 1.8)
EDMD_FRAME_SECONDS = 0.03
#: LAMMPS particle-steps per CPU second on one rank (default sweep, gran/hooke, rough walls):
#: the median of the eight default-scene runs of benchmarks/plan_runs.json, 0.91e7-4.0e7 (the
#: same run cost 279 CPU s alone on 2026-12-15 and 604-869 in the pipelines of 2026-12-16/17)
LAMMPS_RATE = 1.5e7
#: ``plugflow plan --calibrate`` on a sweep with LAMMPS runs: a short LAMMPS run made on the spot
#: (the default plug scene from its random start to t = 1, default stiffness and step, about
#: 3 CPU s; particle-steps over the LAMMPS process's own CPU time) over a production run's rate
#: (the same scene to t = 200 as the pipeline runs it), the two measured in alternation
#: (benchmarks/lammps_calibration.py, 2 rounds on 2026-12-22: 1.041 and 1.108, the production
#: runs 362-369 CPU s; docs/plan.md). Today's production rate is the short run's over this
#: ratio; over :data:`LAMMPS_RATE`, the speed the LAMMPS predictions are divided by.
LAMMPS_CALIBRATION_RATIO = 1.074
LAMMPS_CALIBRATION_RUN = {"r": 0.9, "f": 0.6, "N": 1155, "L_over_H": 1.25, "t_end": 1.0}
#: peak memory: MB base + bytes per disk (EDMD: 117 MB at 6480; LAMMPS: 161 MB at 1250 atoms)
EDMD_MEMORY = (100.0, 2500.0)
LAMMPS_MEMORY = (150.0, 9000.0)


def edmd_rate(N: int) -> float:
    """Collisions per CPU second at N (:data:`EDMD_RATE`)."""
    lx = np.log([n for n, _ in EDMD_RATE])
    return float(np.interp(math.log(N), lx, [r for _, r in EDMD_RATE]))


def _chi_solid(rel):
    """Contact value of the hard-disk crystal from its free-volume equation of state,
    Z = 2 / (1 - n/n_max) (Salsburg and Wood, J. Chem. Phys. 37, 798, 1962), Z = 1 + 2 nu chi.

    Enskog's extrapolation above area fraction 0.70 overestimates the crystal's collision rate
    (by 1.6 at 0.88, the Fig. 1 plug; the periodic boxes measure Z 24 % below it at 0.72-0.75),
    so above area fraction 0.70 the cost model takes the smaller of the two.
    """
    nu = NU_MAX * np.asarray(rel)
    return (2.0 / (1.0 - np.asarray(rel)) - 1.0) / (2.0 * nu)


def collision_rate(hyd: dict, L: float) -> float:
    """Pair collisions per unit time of the steady state ``hyd`` (MD units, load_hydro)."""
    from hydro.closures import get

    n, T = np.asarray(hyd["n"]), np.maximum(np.asarray(hyd["T"]), 0.0)
    rel = np.minimum(n / N_MAX, 0.999)
    chi = get("enskog").chi(rel)
    # above the freezing area fraction 0.70 the crystal's free-volume value where it is lower
    chi = np.where(NU_MAX * rel > 0.70, np.minimum(chi, _chi_solid(rel)), chi)
    omega = 2.0 * math.sqrt(math.pi) * n * chi * np.sqrt(T)
    return 0.5 * L * float(np.trapezoid(n * omega, hyd["y"]))


#: CPU seconds of the pipeline's other jobs at the default settings: medians of four fresh-clone
#: pipelines of the default sweep (2026-12-16, their Snakemake benchmark files): the scene's
#: hydro solve (with the variants and wall positions), its linear stability (one-phase: 9-15 s;
#: a plug state: 73.2-74.2 s over the six plug scenes of the default sweep and the fig4 preset
#: on 2026-12-22, since the job's shift-invert speed-up; 159-217 s before), a phase border (per
#: channel geometry, at the default 11 densities of hydro.border_f), a branch (per geometry and
#: density), coarse-graining one MD run (:data:`PROFILES_SECONDS`), the closures' periodic
#: boxes, and about 3 s (Python start, imports) for each small job: scene, EDMD scene, compare,
#: closures, summary, figures. On 2026-12-22, a fast day, the borders, branches, closure states
#: and boxes took 0.4-0.6 of these (the default sweep's fresh-clone pipeline). The fitted
#: closure's hydro jobs (fresh-clone pipeline of 2026-12-17, their benchmark files' CPU time):
#: a scene's closure states, 38.3 s with both wall conditions (rough walls) and 18.8 s with one
#: (bounce-back); a closure's phase border at the 7 densities of its figure, 2.7-4.6 s
JOB_SECONDS = {"hydro_scene": 14.8, "stability_plug": 74.0, "stability_one_phase": 11.0,
               "border": 12.0, "branch": 11.0, "box": 7.0, "small": 3.0,
               "closure_states_two_walls": 38.3, "closure_states_one_wall": 18.8,
               "closure_border": 3.4}
#: coarse-graining one MD run: (fixed, per disk and frame) CPU seconds, the least-squares line
#: through eight jobs of 2026-12-22 (the default sweep's three EDMD runs and its LAMMPS dump,
#: 2.4e4-7.0e4 disk-frames, 3.39-3.54 s; the fig4 preset's four, 0.78-3.1e6, 3.41-4.99 s;
#: residuals within 0.4 s): mostly the start-up, the frames read once into memory
PROFILES_SECONDS = (3.4, 5.0e-7)
BORDER_F_REF = 11

#: solve_bvp tolerance of the plan's hydro states: the collision rate it needs moves by 0.05 %
#: between 1e-5 and 1e-3 on the default scenes (13116 against 13113 and 27936 against 27951
#: collisions per time), far below the cost model's own spread, at less than half the solve time
PLAN_TOL = 1e-3


def hydro_state(scene, closure: str, boundary: str, tol: float = PLAN_TOL):
    """The compared hydro state of a scene in MD units (d, sqrt(g d), g d): y, n, u, T
    (None if none converged)."""
    from hydro.branch import solve
    from hydro.io import compared_state
    from hydro.walls import for_scene

    hp = scene.hydro()
    # a wall the hydro has no conditions for (flat: no steady state) is estimated as no-slip
    walls = scene.walls if WALLS[scene.walls].hydro else "bounce-back"
    wall = for_scene(walls, boundary, hp["eps"], scene.L)
    s = compared_state(solve(hp["R"], hp["f"], closure, 0.0, tol, wall=wall))
    if s is None:
        return None
    Hh = hp["H"]
    return {"y": s.y * Hh, "n": s.n * N_MAX, "u": s.u(hp["eps"]) * math.sqrt(Hh),
            "T": s.T(hp["eps"]) * Hh, "plug": bool(s.plug_width > 0)}


#: each engine's config key of its time between frames
FRAME_KEY = {"edmd": "sample_interval", "lammps": "dump_interval"}


def run_settings(config: dict, scene, engine: str, state=None) -> dict:
    """Run length and frame interval of one engine on one scene, and their predicted errors
    (analysis/errors.py): the configured ones, or with ``accuracy.target`` set the cheapest the
    error model says meet it (keys of ``accuracy.fixed`` keep their configured values).

    Returns {"t_end", "frame_interval", "errors" {X: relative error or None}, "window",
    "transient", "target", "chosen" (the keys the model set), "why"} and for LAMMPS "overlap"
    (the stiffness: with a target the softest whose measured systematic error is at most half
    of it, :func:`analysis.errors.lammps_overlap`); errors are None where no hydro state
    converged to predict them from.
    """
    from .errors import QUANTITIES, choose, error_times, lammps_overlap, outside_range

    sec = config.get(engine, {})
    t_key, f_key = "t_end", FRAME_KEY[engine]
    defaults = {"edmd": (600.0, 10.0), "lammps": (200.0, 10.0)}[engine]
    t_end = float(sec.get(t_key, defaults[0]))
    frames = float(sec.get(f_key, defaults[1]))
    acc = config.get("accuracy", {}) or {}
    target = acc.get("target")
    fixed = set(acc.get("fixed") or [])
    if state is None:
        state = hydro_state(scene, config.get("closure", "enskog"),
                            config.get("hydro", {}).get("boundary", "auto"))
    out = {"t_end": t_end, "frame_interval": frames, "target": target, "chosen": [],
           "errors": {X: None for X in QUANTITIES}, "window": None, "transient": None}
    if engine == "lammps":
        out["overlap"] = float(sec.get("overlap", 0.02))
    if state is None:
        out["why"] = "no hydro state converged to predict the errors from"
        return out
    times = error_times(state, scene.N, scene.L, scene.H)
    out["outside_range"] = outside_range(scene)
    keep_t = target is None or f"{engine}.{t_key}" in fixed
    keep_f = target is None or f"{engine}.{f_key}" in fixed
    ch = choose(times, target if target is not None else 1.0, frames,
                t_end=t_end if keep_t else None, fixed_frames=keep_f)
    out.update({"t_end": ch["t_end"], "frame_interval": ch["frame_interval"],
                "errors": ch["errors"], "window": ch["window"], "transient": ch["transient"],
                "chosen": [k for k, keep in ((f"{engine}.{t_key}", keep_t),
                                             (f"{engine}.{f_key}", keep_f)) if not keep]})
    if ch["window"] <= 0:
        out["why"] = (f"{engine}.{t_key} = {t_end:g} leaves no steady window after the "
                      f"predicted transient ({ch['transient']:.0f}, an upper envelope)")
    elif target is None:
        out["why"] = "configured settings (no accuracy.target)"
    else:
        worst = max(ch["errors"], key=ch["errors"].get)
        out["why"] = (f"window {ch['window']:.0f} after a transient of {ch['transient']:.0f} "
                      f"(limited by {ch['limited_by']}); largest predicted error "
                      f"{ch['errors'][worst]:.2%} ({worst})")
    if out["outside_range"]:
        out["why"] += "; " + "; ".join(out["outside_range"])
    if engine == "lammps" and target is not None and "lammps.overlap" not in fixed:
        out["overlap"], why = lammps_overlap(target)
        out["chosen"].append("lammps.overlap")
        out["why"] += "; " + why
    return out


def lammps_short_run(t_end: float | None = None) -> dict:
    """One run of :data:`LAMMPS_CALIBRATION_RUN` (or to ``t_end``) in a temporary directory:
    ``particle_steps_per_second`` over the LAMMPS process's CPU time (user + sys, so other
    jobs on the machine do not count), ``cpu_seconds``, ``steps``, ``atoms``."""
    import resource
    import shutil
    import tempfile

    from lammps_inputs.generate import LammpsSettings, derived, wall_disks, write_inputs
    from lammps_inputs.run import run_lammps
    from plugflow.scene import Scene

    c = LAMMPS_CALIBRATION_RUN
    sc = Scene(r=c["r"], f=c["f"], N=c["N"], L_over_H=c["L_over_H"], walls="rough")
    t = float(t_end if t_end is not None else c["t_end"])
    s = LammpsSettings(t_end=t, dump_interval=min(10.0, t / 2))
    d = derived(sc, s)
    atoms = sc.N + len(wall_disks(sc.L, sc.H))
    work = Path(tempfile.mkdtemp(prefix="plugflow-calibrate-"))
    try:
        write_inputs(sc, s, work)
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        run_lammps(work)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    cpu = (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)
    return {"particle_steps_per_second": d["steps"] * atoms / max(cpu, 1e-9),
            "cpu_seconds": cpu, "steps": d["steps"], "atoms": atoms}


def calibrate(rounds: int = 3, lammps: bool = False, lammps_rounds: int = 2) -> dict:
    """The EDMD's speed on this machine now, relative to :data:`EDMD_RATE`: the median of
    ``rounds`` short runs (:data:`EDMD_CALIBRATION_RUN`, about 1 CPU s each) over
    :data:`EDMD_CALIBRATION_RATIO` times the table's rate at N = 6480. Keys ``edmd_speed``,
    ``edmd_rate_now`` (production collisions per CPU second), ``runs``, ``cpu_seconds`` (of
    all the timing runs). With ``lammps``, LAMMPS' too: the median of ``lammps_rounds`` short
    runs (:func:`lammps_short_run`, about 3 CPU s each) over
    :data:`LAMMPS_CALIBRATION_RATIO` and :data:`LAMMPS_RATE`: keys ``lammps_speed``,
    ``lammps_rate_now`` (production particle-steps per CPU second), ``lammps_runs``."""
    import statistics

    from edmd.bench import bench

    rates, cpu = [], 0.0
    for _ in range(rounds):
        r = bench(**EDMD_CALIBRATION_RUN, progress=False)
        rates.append(r["collisions_per_second"])
        cpu += r["cpu_seconds"]
    now = statistics.median(rates) / EDMD_CALIBRATION_RATIO
    out = {"edmd_speed": now / edmd_rate(6480), "edmd_rate_now": now, "runs": rates}
    if lammps:
        lrates = []
        for _ in range(lammps_rounds):
            r = lammps_short_run()
            lrates.append(r["particle_steps_per_second"])
            cpu += r["cpu_seconds"]
        lnow = statistics.median(lrates) / LAMMPS_CALIBRATION_RATIO
        out.update({"lammps_speed": lnow / LAMMPS_RATE, "lammps_rate_now": lnow,
                    "lammps_runs": lrates})
    out["cpu_seconds"] = cpu
    return out


def plan(config: dict, cores: int = 2, edmd_speed: float = 1.0,
         lammps_speed: float = 1.0) -> dict:
    """Per scene and engine: predicted CPU seconds, peak memory and relative errors
    (analysis/errors.py); totals (the keys of ``plugflow plan --json``). ``edmd_speed``: the
    engine's speed relative to :data:`EDMD_RATE` (:func:`calibrate`), dividing the EDMD runs'
    predicted CPU time (not their fixed start-up second, nor the frames); ``lammps_speed``
    likewise relative to :data:`LAMMPS_RATE`, dividing the LAMMPS runs'."""
    for name, v in (("edmd_speed", edmd_speed), ("lammps_speed", lammps_speed)):
        if not (v > 0 and math.isfinite(v)):
            raise ValueError(f"{name} = {v} must be positive and finite")
    from lammps_inputs.generate import LammpsSettings, derived, wall_disks
    from plugflow.config import lammps_runs, scenes

    engines = config.get("engines", {})
    lmp = config.get("lammps", {})
    hyd_cfg = config.get("hydro", {})
    rows = []
    for sc, with_lammps in zip(scenes(config), lammps_runs(config), strict=True):
        row = {"scene": {"r": sc.r, "f": sc.f, "N": sc.N, "L_over_H": sc.L_over_H,
                         "walls": sc.walls}}
        st = hydro_state(sc, config.get("closure", "enskog"), hyd_cfg.get("boundary", "auto"))
        if engines.get("edmd", True):
            rs = run_settings(config, sc, "edmd", state=st)
            if st is None:
                row["edmd"] = {"cpu_seconds": None, "memory_mb": None,
                               "note": "no hydro state to predict the collisions from"}
            else:
                coll = collision_rate(st, sc.L) * rs["t_end"]
                frames = rs["t_end"] / rs["frame_interval"]
                row["edmd"] = {"cpu_seconds": coll / (edmd_rate(sc.N) * edmd_speed) + 1.0
                               + EDMD_FRAME_SECONDS * frames,
                               "collisions": coll,
                               "memory_mb": EDMD_MEMORY[0] + EDMD_MEMORY[1] * sc.N / 1e6}
            row["edmd"].update({"error": rs["errors"], "settings": rs})
            if (config.get("hysteresis") or {}).get("plug_from_r") is not None:
                # the second run from a plug: the same scene, settings and length
                row["edmd_plug"] = dict(row["edmd"])
        if with_lammps:  # not between bounce-back walls, nor where a scene switches it off
            rs = run_settings(config, sc, "lammps", state=st)
            s = LammpsSettings(**({k: lmp[k] for k in ("v_ref", "dt_factor", "walls", "seed")
                                   if k in lmp}
                                  | {"t_end": rs["t_end"], "dump_interval": rs["frame_interval"],
                                     "overlap": rs["overlap"]}))
            d = derived(sc, s)
            atoms = sc.N + (len(wall_disks(sc.L, sc.H)) if s.walls == "rough" else 0)
            ranks = int(lmp.get("ranks", 1))
            row["lammps"] = {"cpu_seconds": d["steps"] * atoms / (LAMMPS_RATE * lammps_speed),
                             "steps": d["steps"], "atoms": atoms,
                             "memory_mb": ranks * (LAMMPS_MEMORY[0]
                                                   + LAMMPS_MEMORY[1] * atoms / 1e6),
                             "error": rs["errors"], "settings": rs}
        row["other"] = {"cpu_seconds": _other_jobs(config, sc, st, row)}
        rows.append(row)
    geometries = len({(r["scene"]["N"], r["scene"]["L_over_H"], r["scene"]["walls"])
                      for r in rows})
    sweep = 0.0
    if engines.get("hydro", True):
        nf = len(hyd_cfg.get("border_f", [0] * BORDER_F_REF))
        sweep += geometries * (JOB_SECONDS["border"] * nf / BORDER_F_REF
                               + JOB_SECONDS["branch"] * len(hyd_cfg.get("branch_f", [0.5])))
    fit = engines.get("edmd", True) and config.get("closures", {}).get("fit", True)
    if fit:  # the boxes, the fit, the table; a phase border per closure (enskog, gzb, fitted)
        sweep += JOB_SECONDS["box"] + 2 * JOB_SECONDS["small"] + 3 * JOB_SECONDS["closure_border"]
    if (engines.get("edmd", True) and engines.get("hydro", True)
            and config.get("figures", {}).get("md_branches", False)):
        sweep += 4 * JOB_SECONDS["branch"] + JOB_SECONDS["small"]  # the w(R) figure's branches
    sweep += 2 * JOB_SECONDS["small"]  # summary and figures
    if any("edmd_plug" in r for r in rows):  # the plug's own hydro state, per geometry
        sweep += geometries * (JOB_SECONDS["small"] + JOB_SECONDS["hydro_scene"])
    jobs = [r[e]["cpu_seconds"] for r in rows for e in ("edmd", "edmd_plug", "lammps", "other")
            if e in r and r[e]["cpu_seconds"] is not None] + [sweep]
    total = sum(jobs)
    # wall time on the given cores: the jobs are independent; the longest bounds it below
    wall = max(total / max(cores, 1), max(jobs) if jobs else 0.0)
    return {"scenes": rows, "sweep_jobs": {"cpu_seconds": sweep},
            "total_cpu_hours": total / 3600.0, "wall_hours": wall / 3600.0, "cores": cores,
            "edmd_speed": edmd_speed, "lammps_speed": lammps_speed}


def _other_jobs(config: dict, scene, state, row: dict) -> float:
    """CPU seconds of a scene's jobs besides the MD runs (:data:`JOB_SECONDS`)."""
    engines = config.get("engines", {})
    md = [e for e in ("edmd", "edmd_plug", "lammps") if e in row]
    t = JOB_SECONDS["small"]  # the scene file
    if md or engines.get("hydro", True):
        t += JOB_SECONDS["hydro_scene"]
    if engines.get("hydro", True) and config.get("figures", {}).get("stability", True):
        plug = state is not None and state["plug"]
        t += JOB_SECONDS["stability_plug" if plug else "stability_one_phase"]
    for e in md:
        st = row[e].get("settings") or {}
        frames = st.get("t_end", 0.0) / max(st.get("frame_interval", 10.0), 1e-9)
        t += PROFILES_SECONDS[0] + PROFILES_SECONDS[1] * (frames + 1) * scene.N
        t += 2 * JOB_SECONDS["small"]  # its scene file or settings, and the comparison
    if "edmd" in row:
        t += JOB_SECONDS["small"]  # the closures measured from the run
        if config.get("closures", {}).get("fit", True):  # its states under each closure
            two = WALLS[scene.walls].hydro == "kinetic"
            t += JOB_SECONDS["closure_states_two_walls" if two else "closure_states_one_wall"]
    return t


def plan_line(data: dict) -> str:
    """The plan in one line (``plugflow plan``'s last line; printed when the pipeline starts)."""
    per = {e: sum(r[e]["cpu_seconds"] for r in data["scenes"]
                  if e in r and r[e]["cpu_seconds"] is not None)
           for e in ("edmd", "edmd_plug", "lammps")}
    label = {"edmd_plug": "edmd plug starts"}
    parts = ", ".join(f"{label.get(e, e)} {v / 60:.3g}" for e, v in per.items()
                      if any(e in r for r in data["scenes"]))
    other = (sum(r["other"]["cpu_seconds"] for r in data["scenes"])
             + data["sweep_jobs"]["cpu_seconds"])
    parts += f", other jobs {other / 60:.3g}"
    errs = [(v, X) for r in data["scenes"] for e in ("edmd", "lammps") if e in r
            for X, v in (r[e].get("error") or {}).items() if v is not None]
    worst = (f"; largest predicted statistical error {max(errs)[0]:.2%} ({max(errs)[1]})"
             if errs else "")
    return (f"{len(data['scenes'])} scene(s), about {data['total_cpu_hours']:.3g} CPU hours "
            f"({parts} CPU min), {data['wall_hours']:.3g} hours on {data['cores']} cores"
            + worst)
