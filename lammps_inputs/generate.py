"""Self-contained LAMMPS inputs for one scene (template ``channel.lmp`` + a data file).

The initial state comes from :func:`plugflow.placement.initial_state`, so LAMMPS and the EDMD start
from the same random placement and velocities for the same seed. Wall models:

* ``rough`` (default): wall disks (type 2, outside the integrated group, so they never move)
  centred on y = +-H/2 at spacing L/ceil(L), as in the EDMD; their contacts are elastic (e = 1)
  with twice the pair stiffness, so the contact time and the peak overlap match those of two
  flowing disks. A damped wall contact (``wall_restitution`` < 1) needs the flowing disk's full
  mass as the contact's effective mass, which ``pair granular`` takes only for disks of a
  ``fix freeze`` group: the freeze is written then, and only then (an elastic contact's force
  does not depend on the mass).
* ``flat``: ``fix wall/gran`` planes at y = +-H/2 with twice the pair k_n (the wall has
  infinite mass; shared notes measured e_wall = e^2 otherwise), damping chosen elastic.

The contact is frictionless (tangential coefficients 0), so no force has a torque and no disk
spins: ``fix nve`` integrates exactly what ``fix nve/sphere`` would (bit for bit, tested), and,
as every force and velocity has z component exactly 0 in a 2D box with gravity along x, no
``fix enforce2d`` is needed either (also tested bit for bit). :func:`contact_commands` is the
one definition of these lines, shared by the channel input and the restitution check.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path
from string import Template

import numpy as np

from plugflow.io import LAMMPS_INSITU, LAMMPS_META
from plugflow.scene import Scene
from plugflow.walls import names as wall_names

from .soft import Contact

TEMPLATE = Path(__file__).with_name("channel.lmp")


@dataclass(frozen=True)
class LammpsSettings:
    """Numerical settings of a LAMMPS run (MODEL.md section 7)."""

    overlap: float = 0.02        # peak overlap / d at v_ref: the hardness knob
    v_ref: float = 40.0          # reference normal speed (sqrt(g d)) for the overlap
    dt_factor: float = 50.0      # dt = t_c / dt_factor
    t_end: float = 200.0         # simulated time (sqrt(d/g))
    dump_interval: float = 10.0  # time between trajectory frames
    walls: str = "rough"         # rough | flat
    gravity: float = 1.0
    seed: int = 1
    wall_restitution: float = 1.0  # MODEL.md: elastic walls
    dump: bool = True            # False: no trajectory, only the in-situ slab profiles

    def __post_init__(self):
        if self.walls not in wall_names("lammps"):
            raise ValueError(f"LAMMPS walls = {self.walls!r}: choose "
                             f"{' or '.join(wall_names('lammps'))}")
        if not self.dt_factor >= 10:
            raise ValueError(f"dt_factor = {self.dt_factor} must be >= 10 (dt <= t_c/10)")
        for k in ("t_end", "dump_interval"):
            if not getattr(self, k) > 0:
                raise ValueError(f"{k} = {getattr(self, k)} must be positive")
        if not (0 < self.wall_restitution <= 1):
            raise ValueError(f"wall_restitution = {self.wall_restitution} is outside (0, 1]")
        if self.dump_interval > self.t_end:
            raise ValueError("dump_interval exceeds t_end")


def wall_disks(L: float, H: float) -> np.ndarray:
    nw = math.ceil(L - 1e-9)
    x = (np.arange(nw) + 0.5) * (L / nw)
    return np.vstack([np.column_stack([x, np.full(nw, -H / 2)]),
                      np.column_stack([x, np.full(nw, H / 2)])])


def contact_commands(k_n: float, restitution: float, walls: str, wall_restitution: float,
                     planes: tuple[str, str]) -> list[str]:
    """LAMMPS commands of the contact model: pair style and coefficients (flowing disks type 1,
    wall disks type 2, wall stiffness 2 k_n), the integrator of group ``flow`` and the wall
    (``fix freeze`` of the wall disks when their contact is damped, or ``fix wall/gran``
    planes at y = ``planes``, e.g. ``("-9.5", "NULL")``)."""
    e_w = float(wall_restitution)
    coeff = "tangential linear_nohistory 0.0 0.0 damping coeff_restitution"
    cmds = ["pair_style      granular",
            f"pair_coeff      1 1 hooke {k_n!r} {float(restitution)!r} {coeff}",
            f"pair_coeff      1 2 hooke {2 * k_n!r} {e_w!r} {coeff}",
            f"pair_coeff      2 2 hooke {k_n!r} 1.0 {coeff}",
            "fix             integrate flow nve"]
    if walls == "rough" and e_w < 1:
        cmds.append("fix             frozen wall freeze")
    elif walls == "flat":
        cmds.append(f"fix             wlo flow wall/gran granular hooke {2 * k_n!r} {e_w!r} "
                    f"{coeff} yplane {planes[0]} {planes[1]}")
    return cmds


def derived(scene: Scene, s: LammpsSettings) -> dict:
    c = Contact.from_overlap(scene.r, s.overlap, s.v_ref)
    dt = c.timestep(s.dt_factor)
    steps = int(math.ceil(s.t_end / dt))
    # a multiple of 10, so that fix ave/chunk can sample 10 times per frame
    dump_every = max(10, 10 * int(round(s.dump_interval / dt / 10)))
    wall = Contact(1.0, 2 * c.k_n, m_eff=1.0)
    return {"k_n": c.k_n, "k_wall": 2 * c.k_n, "gamma_n": c.gamma_n, "t_c": c.t_c,
            "t_c_wall": wall.t_c, "dt": dt, "steps": steps, "dump_every": dump_every,
            "dump_dt": dump_every * dt, "overlap_at_v_ref": c.overlap_at(s.v_ref),
            "omega0": c.omega0}


def write_inputs(scene: Scene, s: LammpsSettings, workdir, extend_to: float | None = None,
                 profile=None, start=None) -> Path:
    """Write ``in.lmp``, ``init.data`` and ``trajectory.dump.meta.json`` into ``workdir``.

    ``extend_to``: instead, write ``extend.lmp`` that reads ``final.restart`` of a finished
    run and continues it to time ``extend_to`` (appending to the trajectory).
    ``profile``: (y, n, u, T) in MD units (e.g. from :func:`hydro.io.load_hydro`): the disks
    are placed with density ~ n(y) and given velocities u(y) + sqrt(T(y)) * normal noise, so the
    run starts near the hydrodynamic steady state.
    ``start``: (positions, velocities) of the N flowing disks, (N, 2) arrays in MD units with
    x in [0, L) and |y| < H/2 (e.g. an EDMD state, as ``benchmarks/bench_lammps.py`` uses).
    """
    from plugflow.placement import initial_state

    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    L, H, N = scene.L, scene.H, scene.N
    d = derived(scene, s)
    rng = np.random.default_rng(s.seed)
    if start is not None:
        if profile is not None:
            raise ValueError("give either a start state or a profile, not both")
        pos, vel = (np.array(a, dtype=float) for a in start)
        if pos.shape != (N, 2) or vel.shape != (N, 2):
            raise ValueError(f"start state: positions {pos.shape} and velocities {vel.shape}, "
                             f"expected ({N}, 2) each")
        if not (np.isfinite(pos).all() and np.isfinite(vel).all()):
            raise ValueError("start state has non-finite positions or velocities")
        pos[:, 0] %= L
        if np.abs(pos[:, 1]).max() >= H / 2:
            raise ValueError("start state: a disk centre lies on or beyond a wall (|y| >= H/2)")
    else:
        pos, vel = initial_state(N, L, H, s.walls, rng, profile=profile)
    ylo, yhi = -H / 2 - 1.0, H / 2 + 1.0
    atoms = [(pos, vel, 1)]
    if s.walls == "rough":
        wd = wall_disks(L, H)
        atoms.append((wd, np.zeros_like(wd), 2))
    n_atoms = sum(len(a[0]) for a in atoms)
    lines = [f"plugflow initial state: N = {N} flowing disks", "",
             f"{n_atoms} atoms", "2 atom types", "",
             f"0.0 {L!r} xlo xhi", f"{ylo!r} {yhi!r} ylo yhi", "-0.5 0.5 zlo zhi", "",
             "Atoms # sphere", ""]
    rho = 4 / math.pi  # disk of diameter 1 and mass 1 (density/disc convention)
    k = 1
    for p, _, typ in atoms:
        for x, y in p:
            lines.append(f"{k} {typ} 1.0 {rho!r} {float(x)!r} {float(y)!r} 0.0")
            k += 1
    lines += ["", "Velocities", ""]
    k = 1
    for _, v, _ in atoms:
        for vx, vy in v:
            lines.append(f"{k} {float(vx)!r} {float(vy)!r} 0.0 0.0 0.0 0.0")
            k += 1
    (workdir / "init.data").write_text("\n".join(lines) + "\n")

    header = "\n".join(f"#   {k:<18s} = {v:.8g}" if isinstance(v, float) else
                       f"#   {k:<18s} = {v}" for k, v in {
        "r (restitution)": scene.r, "f": scene.f, "N": N, "L_over_H": scene.L_over_H,
        "H (wall lines)": H, "L": L, "R": scene.R, "walls": s.walls,
        "k_n (pair)": d["k_n"], "k_n (wall)": d["k_wall"], "gamma_n (pair)": d["gamma_n"],
        "t_c (pair)": d["t_c"], "dt = t_c/factor": d["dt"], "dt_factor": s.dt_factor,
        "steps": d["steps"], "overlap/d at v_ref": d["overlap_at_v_ref"], "v_ref": s.v_ref,
        "t_end": s.t_end, "dump interval": d["dump_dt"], "seed": s.seed}.items())
    contact = "\n".join(contact_commands(d["k_n"], scene.r, s.walls, s.wall_restitution,
                                          (repr(-H / 2), repr(H / 2))))
    steps, read, name = d["steps"], "read_data       init.data", "in.lmp"
    if extend_to is not None:
        if not (workdir / "final.restart").is_file():
            raise FileNotFoundError(f"{workdir}/final.restart: nothing to extend")
        steps = int(math.ceil(extend_to / d["dt"]))
        read, name = "read_restart    final.restart", "extend.lmp"
    text = Template(TEMPLATE.read_text()).substitute(
        header=header, read=read, skin="0.3", contact=contact,
        gravity=repr(s.gravity), dt=repr(d["dt"]),
        thermo_every=max(1, d["dump_every"] // 10), prof_every=max(1, d["dump_every"] // 10),
        prof_repeat=10, prof_window=d["dump_every"],
        prof_file=LAMMPS_INSITU if s.dump else LAMMPS_INSITU + ".part",
        dump_every=d["dump_every"], dump_file="trajectory.dump.part",
        dump_append="yes" if extend_to is not None else "no",
        restart_every=max(d["dump_every"] * 10, 1), restart_a="restart.a",
        restart_b="restart.b", steps=steps, restart_final="final.restart")
    if not s.dump:  # profiles only: the in-situ slabs are the output (renamed when complete)
        if extend_to is not None:
            raise ValueError("--extend needs the trajectory (a run with dump); this one has "
                             "only in-situ profiles")
        text = "\n".join(ln for ln in text.splitlines()
                         if not ln.startswith(("dump ", "dump_modify "))) + "\n"
    (workdir / name).write_text(text)
    if extend_to is not None:
        return workdir / name
    meta = {"N": N, "L": L, "H": H, "walls": s.walls, "y_low": ylo, "dump_dt": d["dump_dt"],
            "scene": asdict(scene), "settings": asdict(s), "derived": d}
    (workdir / LAMMPS_META).write_text(json.dumps(meta, indent=2))
    return workdir / "in.lmp"
