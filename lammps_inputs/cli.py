"""``plugflow lammps ...``: inputs, runs, and the restitution check.

``restitution --json`` keys (public): ``target, measured_pair, measured_wall,
max_overlap_over_d`` (plus ``target_wall``, the separate overlaps, ``k_n``).
"""

from __future__ import annotations

from pathlib import Path

import yaml

from plugflow import args as A
from plugflow.io import print_json, read_json
from plugflow.walls import names as wall_names


def _settings(args):
    from .generate import LammpsSettings

    kw = {}
    if args.settings:
        with open(args.settings) as fh:
            kw = yaml.safe_load(fh) or {}
    if getattr(args, "no_dump", False):
        kw["dump"] = False
    if getattr(args, "run_settings", None):  # the run length and frames plugflow settings chose
        from plugflow.io import read_run_settings

        rs = read_run_settings(args.run_settings, "lammps")
        args.t_end, args.dump_interval = rs["t_end"], rs["frame_interval"]
        args.overlap = rs.get("overlap", args.overlap)
    for k in ("overlap", "v_ref", "dt_factor", "t_end", "dump_interval", "walls", "seed",
              "wall_restitution"):
        v = getattr(args, k, None)
        if v is not None:
            kw[k] = v
    try:
        return LammpsSettings(**kw)
    except TypeError as exc:
        raise ValueError(f"LAMMPS settings: {exc}") from None


def _scene(args):
    from plugflow.scene import Scene

    if args.scene.endswith(".json"):
        sc = read_json(args.scene, "scene", needs=("r", "f", "N", "L_over_H"))
    else:
        with open(args.scene) as fh:
            sc = yaml.safe_load(fh)
        missing = [k for k in ("r", "f", "N", "L_over_H") if not isinstance(sc, dict)
                   or k not in sc]
        if missing:
            raise ValueError(f"{args.scene} is not a scene file (it lacks {', '.join(missing)})")
    from plugflow.walls import WallError, wall

    try:
        wall(sc.get("walls", "rough"), "lammps")
    except WallError:
        raise ValueError(f"{args.scene}: a {sc.get('walls')} scene; LAMMPS has no such wall "
                         f"(its walls: {', '.join(wall_names('lammps'))}; plugflow/walls.py)"
                         ) from None
    walls = "flat" if getattr(args, "walls", None) == "flat" else "rough"
    return Scene(r=sc["r"], f=sc["f"], N=sc["N"], L_over_H=sc["L_over_H"], walls=walls)


def _profile(args, scene):
    if not getattr(args, "profile", None):
        return None
    from hydro.io import load_hydro

    hyd = load_hydro(args.profile, scene.H_hydro)
    if hyd is None:
        raise ValueError(f"{args.profile} holds no converged stable hydro state with u and T")
    return hyd["y"], hyd["n"], hyd["u"], hyd["T"]


def cmd_input(args) -> int:
    from .generate import write_inputs

    out = Path(args.o)
    sc = _scene(args)
    p = write_inputs(sc, _settings(args), out.parent, profile=_profile(args, sc))
    if p.name != out.name:
        p.rename(out)
    print(f"wrote {out} (and init.data, trajectory.dump.meta.json in {out.parent})")
    return 0


def cmd_run(args) -> int:
    from .generate import write_inputs
    from .run import finish_run, run_lammps

    work = Path(args.workdir)
    if args.extend is not None:
        write_inputs(_scene(args), _settings(args), work, extend_to=args.extend)
        done = work / "trajectory.dump"
        if done.exists():  # LAMMPS appends the new frames to it, then it is renamed back
            done.rename(work / "trajectory.dump.part")
        run_lammps(work, args.ranks, args.threads, "extend.lmp", log=args.log)
    else:
        for done in ("trajectory.dump", "profiles_insitu.txt"):
            if (work / done).exists() and not args.force:
                raise ValueError(f"{work}/{done} exists (a completed run); use --force "
                                 "or --extend T")
        sc = _scene(args)
        write_inputs(sc, _settings(args), work, profile=_profile(args, sc))
        run_lammps(work, args.ranks, args.threads, log=args.log)
    summary = finish_run(work)
    if args.json:
        print_json(summary)
    return 0


def cmd_restitution(args) -> int:
    from .run import measure_restitution

    res = measure_restitution(args.r, args.kn, args.wall, speed=args.speed,
                              wall_restitution=args.wall_restitution)
    if args.json:
        print_json(res)
    else:
        print(f"target {res['target']}: pair {res['measured_pair']:.5f}, wall "
              f"{res['measured_wall']:.5f} (target {res['target_wall']}), peak overlap "
              f"{res['max_overlap_over_d']:.4g} d")
    return 0


def register_cli(sub) -> None:
    lp = sub.add_parser("lammps", help="LAMMPS soft-disk stage: input, run, restitution")
    ls = lp.add_subparsers(dest="lammps_command", metavar="LAMMPS_COMMAND", required=True)

    def settings_args(p):
        p.add_argument("scene", help="scene JSON (plugflow scene --out) or YAML with r f N "
                                     "L_over_H")
        p.add_argument("--settings", help="YAML of LAMMPS settings (see LammpsSettings)")
        p.add_argument("--overlap", type=A.positive, help="peak overlap / d at v_ref")
        p.add_argument("--v-ref", dest="v_ref", type=A.positive)
        p.add_argument("--dt-factor", dest="dt_factor", type=A.positive, help="dt = t_c / factor")
        p.add_argument("--t-end", dest="t_end", type=A.positive)
        p.add_argument("--dump-interval", dest="dump_interval", type=A.positive,
                       help="time between trajectory frames (and in-situ profile blocks)")
        p.add_argument("--no-dump", dest="no_dump", action="store_true",
                       help="no trajectory: only the in-situ slab profiles (profiles_insitu.txt)")
        p.add_argument("--walls", choices=wall_names("lammps"))
        p.add_argument("--wall-restitution", dest="wall_restitution", type=A.restitution)
        p.add_argument("--seed", type=int)
        p.add_argument("--profile", help="hydro.h5 of the scene: start near its steady state")
        p.add_argument("--run-settings", dest="run_settings",
                       help="JSON of plugflow settings: its t_end and frame_interval replace "
                            "--t-end and --dump-interval")

    i = ls.add_parser("input", help="write a LAMMPS input for a scene")
    settings_args(i)
    i.add_argument("-o", required=True, help="input file to write (in.lmp)")
    i.set_defaults(func=cmd_input)

    r = ls.add_parser("run", help="generate and run a scene in WORKDIR (or extend it)")
    settings_args(r)
    r.add_argument("--workdir", required=True)
    r.add_argument("--ranks", type=A.count, default=1,
                   help="MPI ranks (mpiexec of the mpich wheel)")
    r.add_argument("--threads", type=A.count, default=1, help="OpenMP threads (-sf omp)")
    r.add_argument("--extend", type=A.positive, help="continue a finished run to this time")
    r.add_argument("--force", action="store_true")
    r.add_argument("--log", help="copy LAMMPS' screen output and log here")
    r.add_argument("--json", action="store_true")
    r.set_defaults(func=cmd_run)

    t = ls.add_parser("restitution", help="measure restitution of a head-on collision")
    t.add_argument("--r", type=A.restitution, required=True)
    t.add_argument("--kn", type=A.positive, required=True)
    t.add_argument("--wall", choices=wall_names("lammps"), default="rough")
    t.add_argument("--speed", type=A.positive, default=1.0)
    t.add_argument("--wall-restitution", type=A.restitution, default=None,
                   help="restitution of the wall contact (default: r)")
    t.add_argument("--json", action="store_true")
    t.set_defaults(func=cmd_restitution)
