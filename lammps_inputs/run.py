"""Running LAMMPS: channel runs (``lmp`` executable, optional MPI and OpenMP) and the two-disk
restitution measurement (LAMMPS Python module)."""

from __future__ import annotations

import math
import os
import re
import subprocess
from pathlib import Path

import numpy as np

from plugflow.io import LAMMPS_DUMP, LAMMPS_INSITU, read_lammps_meta, write_json

from .generate import contact_commands
from .runtime import executable, lammps, mpiexec
from .soft import Contact


class LammpsError(RuntimeError):
    """LAMMPS stopped with an error; the message is LAMMPS' own."""


def _error_line(text: str) -> str | None:
    for line in text.splitlines():
        if line.startswith("ERROR") or " ERROR" in line[:12]:
            return line.strip()
    return None


def run_lammps(workdir, ranks: int = 1, threads: int = 1, input_name: str = "in.lmp",
               log=None) -> None:
    """Run ``input_name`` in ``workdir``; raise :class:`LammpsError` with LAMMPS' message."""
    workdir = Path(workdir)
    cmd = [executable(), "-in", input_name, "-log", "log.lammps", "-screen", "none"]
    if threads > 1:
        cmd += ["-sf", "omp", "-pk", "omp", str(threads)]
    if ranks > 1:
        cmd = [mpiexec(), "-n", str(ranks)] + cmd
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    proc = subprocess.run(cmd, cwd=workdir, capture_output=True, text=True, env=env)
    logtext = (workdir / "log.lammps").read_text() if (workdir / "log.lammps").exists() else ""
    if log:
        Path(log).write_text(proc.stdout + proc.stderr + logtext)
    err = _error_line(logtext) or _error_line(proc.stdout + proc.stderr)
    if proc.returncode != 0 or err:
        raise LammpsError(f"LAMMPS failed in {workdir} (exit {proc.returncode}): "
                          f"{err or proc.stderr.strip()[-500:] or 'no message'}")


def read_thermo(logfile) -> dict:
    """Columns of every thermo block of a LAMMPS log (concatenated)."""
    cols, rows = None, []
    for line in Path(logfile).read_text().splitlines():
        parts = line.split()
        if parts[:2] == ["Step", "Time"]:
            cols = parts
            continue
        if cols and len(parts) == len(cols):
            try:
                rows.append([float(x) for x in parts])
            except ValueError:
                cols = None if line.startswith("Loop") else cols
        elif line.startswith("Loop"):
            cols = None
    if not rows:
        raise LammpsError(f"{logfile} holds no thermo output")
    arr = np.array(rows)
    return {c: arr[:, i] for i, c in enumerate(["Step", "Time", "vxm", "ke", "dmin"])}


def finish_run(workdir) -> dict:
    """After a successful run: steady-state check, peak overlap, rename the trajectory."""
    from plugflow.steady import steady_start, steady_state

    workdir = Path(workdir)
    th = read_thermo(workdir / "log.lammps")
    meta = read_lammps_meta(workdir, needs=("derived", "settings"))
    # Steady: judged as the trajectories are (level reached, no drift over the window), with
    # the block means held to their own correlation time, since the thermo is sampled ten
    # times per frame, far more often than the flow decorrelates (the default plug scene's
    # kinetic energy: tau = 33 time units; with samples taken as independent, a 680-unit run
    # of it was "not steady" while its frames passed every test). The averaging start of the
    # in-situ profiles stays the stricter independent-sample one (a later start, never an
    # earlier one than before).
    series = {"mean_velocity": th["vxm"], "kinetic_energy": th["ke"]}
    _, steady, _ = steady_state(th["Time"], series, correlated=True)
    t_steady = max(steady_start(th["Time"], x)[0] for x in series.values())
    loop = re.findall(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps",
                      (workdir / "log.lammps").read_text())
    cpu = sum(float(t) * int(p) for t, p, _ in loop)
    steps = sum(int(s) for *_, s in loop)
    dmin = th["dmin"][th["dmin"] > 0]
    summary = {
        "steady_state_reached": bool(steady),
        "t_steady": t_steady,
        "t_end": float(th["Time"][-1]),
        "max_overlap_over_d": float(1.0 - dmin.min()) if len(dmin) else 0.0,
        "cpu_seconds": cpu,
        "steps": steps,
        "steps_per_second": steps / max(sum(float(t) for t, *_ in loop), 1e-12),
        "derived": meta["derived"],
        "settings": meta["settings"],
    }
    summary["output"] = "trajectory" if meta["settings"].get("dump", True) else "profiles"
    for name in (LAMMPS_DUMP, LAMMPS_INSITU):
        part = workdir / f"{name}.part"
        if part.exists():
            os.replace(part, workdir / name)
    write_json(workdir / "run_summary.json", summary)
    return summary


def measure_restitution(r: float, k_n: float, wall: str = "rough", speed: float = 1.0,
                        wall_restitution: float | None = None, dt_factor: float = 200.0) -> dict:
    """Head-on two-disk and disk-wall collisions in LAMMPS; measured restitution and peak
    overlap. The wall is a frozen disk (``rough``) or a ``wall/gran`` plane (``flat``), with
    twice the pair stiffness (MODEL.md section 7) and restitution ``wall_restitution``
    (default: r, so that one number is tested for both). The contact, integrator and wall
    commands are the channel input's own (:func:`~lammps_inputs.generate.contact_commands`)."""
    e_w = r if wall_restitution is None else wall_restitution
    c = Contact(r, k_n)
    dt = c.t_c / dt_factor
    steps = int(math.ceil(4.0 / speed / dt))  # both contacts start at t = 2 / speed
    lmp = lammps(cmdargs=["-log", "none", "-screen", "none"])
    try:
        cmds = [
            "units lj", "dimension 2", "atom_style sphere", "boundary p f p",
            "comm_modify vel yes", "newton off", "atom_modify map array",
            "region box block -20 20 -20 20 -0.5 0.5", "create_box 2 box",
            "create_atoms 1 single -1.5 10 0", "create_atoms 1 single 1.5 10 0",
            "create_atoms 1 single 0 -8 0",
        ]
        if wall == "rough":
            cmds.append("create_atoms 2 single 0 -10 0")
        cmds += [
            "set type 1 diameter 1.0", "set type 2 diameter 1.0",
            f"set type 1 density/disc {4 / math.pi!r}", f"set type 2 density/disc {4 / math.pi!r}",
            "group flow type 1", "group wall type 2", "velocity all set 0 0 0",
            f"set atom 1 vx {speed / 2!r}", f"set atom 2 vx {-speed / 2!r}",
            f"set atom 3 vy {-speed!r}",
        ]
        # the channel's own contact lines (pair, integrator, wall), no gravity
        cmds += contact_commands(k_n, r, wall, e_w, ("-9.5", "NULL"))
        # the wall disk sits at y = -10 (rough) and the plane at -9.5 (flat): contact at
        # y = -9 either way for the disk that starts at y = -8
        cmds.append(f"timestep {dt!r}")
        for cmd in cmds:
            lmp.command(cmd)
        gap_pair, gap_wall = 1.0, 1.0
        for _ in range(steps // 10 + 1):
            lmp.command("run 10 post no")
            x = np.ctypeslib.as_array(lmp.gather_atoms("x", 1, 3)).reshape(-1, 3)
            gap_pair = min(gap_pair, float(np.hypot(*(x[1, :2] - x[0, :2]))))
            gap_wall = min(gap_wall, float(x[2, 1] + 10.0))  # distance to the wall centre
        vel = np.ctypeslib.as_array(lmp.gather_atoms("v", 1, 3)).reshape(-1, 3)
    finally:
        lmp.close()
    pair = (vel[1, 0] - vel[0, 0]) / speed
    walle = vel[2, 1] / speed
    return {"target": r, "target_wall": e_w, "measured_pair": float(pair),
            "measured_wall": float(walle),
            "max_overlap_over_d": float(max(1.0 - gap_pair, 1.0 - gap_wall)),
            "pair_overlap_over_d": float(1.0 - gap_pair),
            "wall_overlap_over_d": float(1.0 - gap_wall), "k_n": k_n, "wall": wall,
            "speed": speed, "dt": dt}
