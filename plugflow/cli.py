"""The ``plugflow`` command line. Each stage registers its subcommands here.

Run ``plugflow --help`` for the list, ``plugflow SUBCOMMAND --help`` for each.
"""

from __future__ import annotations

import argparse
import os
import sys

from . import __version__
from . import args as A
from .config import ConfigError, load
from .io import DiskFullError, disk_full_errno, print_json, write_json
from .scene import WALL_MODELS, Scene, SceneError


def _print_json(data) -> None:
    print_json(data, sort_keys=True)


def cmd_scene(args) -> int:
    scene = Scene(r=args.r, f=args.f, N=args.N, L_over_H=args.L_over_H, walls=args.walls)
    data = scene.as_dict()
    if args.out:
        write_json(args.out, data)
    if args.json or not args.out:
        if args.json:
            _print_json(data)
        else:
            for key in ("H", "L", "area_fraction", "R", "eps"):
                print(f"{key:>14s} = {data[key]:.6g}")
            hydro = ", ".join(f"{k}={v:.6g}" for k, v in data["hydro"].items())
            print(f"{'hydro':>14s} : {hydro}")
    return 0


def cmd_check(args) -> int:
    from pathlib import Path

    from .config import REPO, scenes

    base = args.base
    if base is None and not args.alone:
        # as Snakemake reads it: the file laid over the workflow's config.yaml
        default = REPO / "config.yaml"
        if Path(args.config).resolve() != default.resolve():
            base = default
    cfg = load(args.config, base=base)
    over = f" (over {base})" if base else ""
    print(f"{args.config}: valid{over}, {len(scenes(cfg))} scene(s)")
    return 0


def cmd_unlock(args) -> int:
    from .recover import remove_stale_lock, snakemake_processes_in

    if remove_stale_lock(args.directory):
        print(f"{args.directory}: removed the stale lock of an interrupted run", file=sys.stderr)
    elif pids := snakemake_processes_in(args.directory):
        print(f"{args.directory}: Snakemake is running here (pid {pids[0]}); lock kept",
              file=sys.stderr)
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="plugflow",
        description="Dense granular Poiseuille flow: hydrodynamics, event-driven MD, LAMMPS.",
    )
    p.add_argument("--version", action="version", version=f"plugflow {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")

    s = sub.add_parser("scene", help="derived geometry of one scene (H, L, R, eps, ...)")
    s.add_argument("--r", type=A.restitution, required=True, help="restitution coefficient, (0, 1]")
    s.add_argument("--f", type=A.density, required=True, help="density / close packing, (0, 1)")
    s.add_argument("--N", type=A.count, required=True, help="number of disks")
    s.add_argument("--L-over-H", dest="L_over_H", type=A.positive, required=True,
                   help="aspect ratio")
    s.add_argument("--walls", default="rough", choices=WALL_MODELS,
                   help="wall model (plugflow/walls.py)")
    s.add_argument("--json", action="store_true", help="print JSON")
    s.add_argument("--out", help="also write the JSON to this file")
    s.set_defaults(func=cmd_scene)

    c = sub.add_parser("check", help="validate a sweep configuration file")
    c.add_argument("config", help="path to a config YAML file")
    c.add_argument("--base", help="the config the file is laid over, as by snakemake "
                                  "--configfile (default: the workflow's config.yaml)")
    c.add_argument("--alone", action="store_true", help="check the file on its own")
    c.set_defaults(func=cmd_check)

    u = sub.add_parser("unlock", help="remove Snakemake's stale lock after a crash (only when "
                                      "no Snakemake runs in the folder)")
    u.add_argument("directory", nargs="?", default=".", help="the workflow folder")
    u.set_defaults(func=cmd_unlock)

    for register in _stage_registrars():
        register(sub)
    return p


def _stage_registrars():
    """Each stage package exposes ``register_cli(subparsers)``."""
    from analysis.cli import register_cli as analysis_cli
    from edmd.cli import register_cli as edmd_cli
    from hydro.cli import register_cli as hydro_cli
    from lammps_inputs.cli import register_cli as lammps_cli

    return [hydro_cli, edmd_cli, lammps_cli, analysis_cli]


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except BaseException as exc:
        return _failure(args.command, exc)


def _failure(command: str, exc: BaseException) -> int:
    """Exit code 2 and one line on stderr for an error the user can act on; anything else is
    a defect and keeps its traceback. A reader that closed the pipe (``plugflow plan ... |
    head``) is no error: quiet, the shell's code for it (128 + SIGPIPE)."""
    if isinstance(exc, BrokenPipeError):
        # stdout is gone: point it at /dev/null so the interpreter's final flush is silent
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141
    code = disk_full_errno(exc)
    if code:
        msg = str(exc) if isinstance(exc, DiskFullError) else (
            f"{os.strerror(code)} (errno {code}); outputs of completed jobs are kept, this "
            "one's are not complete: free space and rerun")
        print(f"plugflow {command}: error: {msg}", file=sys.stderr)
        # HDF5 still holds the file it could not flush: its exit handler would try again,
        # print a traceback per open object and crash. Completed outputs and checkpoints are
        # closed files (written atomically), so nothing is lost by ending the process here.
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(2)
    # OSError: e.g. an HDF5 file that is truncated or not HDF5
    if isinstance(exc, (SceneError, ConfigError, ValueError, RuntimeError, OSError)):
        msg = str(exc)
    elif isinstance(exc, KeyError):  # an input file without a key the command needs
        msg = f"an input file lacks the key {exc}"
    else:
        raise exc
    print(f"plugflow {command}: error: {msg}", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
