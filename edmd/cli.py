"""``plugflow edmd ...``: run a scene, benchmark the engine.

JSON keys are public interface (README.md): ``run --json`` prints the run summary with
``pressure, temperature, number_density, collisions, collisions_per_second`` (pressure as force
per unit length, temperature as MODEL.md defines it, both averaged over the second half of the
run); ``bench --json`` prints ``collisions_per_second, events_per_second, N, f,
events_per_collision`` ({pair, wall, cell_crossing, cell_crossing_x, cell_crossing_y, stale,
all}), ``state`` (what was timed: ``steady`` by default, or ``lattice``), ``state_time``,
``state_detail`` and ``frame_velocity``.
"""

from __future__ import annotations

import sys
import time

from plugflow.io import print_json


def cmd_run(args) -> int:
    from .run import run_scene

    profile = None
    if args.profile:
        from .profiles import hydro_profile

        profile = hydro_profile(args.profile, args.scene)
    summary = run_scene(args.scene, args.out, progress=not args.quiet, force=args.force,
                        profile=profile)
    for w in summary.get("warnings", []):
        print(f"plugflow edmd: warning: {w}", file=sys.stderr)
    if args.json:
        print_json(summary, sort_keys=True)
    return 0


def cmd_make_scene(args) -> int:
    """Write a scene file from the pipeline's grid point and engine settings."""
    import yaml

    from plugflow.io import atomic_path

    from .run import load_scene

    if args.run_settings:  # the run length and frames plugflow settings chose
        from plugflow.io import read_run_settings

        rs = read_run_settings(args.run_settings, "edmd")
        args.t_end, args.sample_interval = rs["t_end"], rs["frame_interval"]
        if args.checkpoint_interval is not None:
            args.checkpoint_interval = min(args.checkpoint_interval, args.t_end)
    scene = {"N": args.N, "f": args.f, "L_over_H": args.L_over_H, "r": args.r,
             "gravity": args.gravity, "walls": args.walls, "t_end": args.t_end,
             "sample_interval": args.sample_interval, "seed": args.seed, "tc": args.tc,
             "checkpoint_interval": args.checkpoint_interval, "start": args.start,
             "wave_amplitude": args.wave_amplitude, "column_interval": args.column_interval,
             "plug_angle": args.plug_angle}
    scene = load_scene(scene)  # named errors before anything runs
    with atomic_path(args.out) as tmp:
        tmp.write_text(yaml.safe_dump(scene, sort_keys=True))
    return 0


def cmd_bench(args) -> int:
    from .bench import bench

    res = bench(N=args.N, f=args.f, L_over_H=args.L_over_H, collisions=args.collisions,
                state=args.state, t_steady=args.t_steady, frame_interval=args.frame_interval,
                progress=True)  # (on stderr: the JSON on stdout stays clean)
    if args.json:
        print_json(res, sort_keys=True)
    else:
        ev = res["events_per_collision"]
        print(f"N = {res['N']}, f = {res['f']} ({res['state_detail']}): "
              f"{res['collisions_per_second']:.4g} collisions/s, "
              f"{res['events_per_second']:.4g} events/s; per collision: "
              + ", ".join(f"{k} {v:.3g}" for k, v in ev.items()))
    return 0


def cmd_box(args) -> int:
    """Z and G in periodic boxes (edmd/box.py), written as JSON."""
    from plugflow.io import write_json

    from .box import box_measurements

    if not args.quiet:
        print(f"boxes of {args.N} disks at area fractions {args.area_fractions} ...",
              file=sys.stderr, flush=True)
    t0 = time.process_time()
    out = box_measurements(args.area_fractions, N=args.N, r=args.r, seed=args.seed)
    out["cpu_seconds"] = time.process_time() - t0
    write_json(args.out, out)
    if args.json:
        print_json(out)
    return 0


def register_cli(sub) -> None:
    e = sub.add_parser("edmd", help="event-driven MD of inelastic hard disks")
    es = e.add_subparsers(dest="edmd_command", metavar="EDMD_COMMAND", required=True)
    r = es.add_parser("run", help="run a scene file to an H5MD trajectory (resumable)")
    r.add_argument("scene", help="scene YAML (keys: N f L_over_H r gravity walls t_end "
                                 "sample_interval seed tc)")
    r.add_argument("--out", required=True, help="trajectory file (H5MD)")
    r.add_argument("--json", action="store_true", help="print the summary as JSON")
    r.add_argument("--force", action="store_true", help="overwrite a completed trajectory")
    r.add_argument("--quiet", action="store_true", help="no progress lines")
    r.add_argument("--profile",
                   help="hydro.h5 to start from (scene key start: hydro or hydro-wave)")
    r.set_defaults(func=cmd_run)
    m = es.add_parser("make-scene", help="write a scene file (used by the pipeline)")
    for name, typ in (("--r", float), ("--f", float), ("--N", int), ("--t-end", float),
                      ("--sample-interval", float), ("--seed", int), ("--tc", float)):
        m.add_argument(name, type=typ, required=True)
    m.add_argument("--L-over-H", dest="L_over_H", type=float, required=True)
    m.add_argument("--gravity", type=float, default=1.0)
    m.add_argument("--walls", default="rough")
    m.add_argument("--checkpoint-interval", type=float, default=None)
    m.add_argument("--start", default="random",  # checked by load_scene, with the rest
                   help="random, or hydro: the density, velocity and temperature of a hydro "
                   "profile (run --profile), its plug placed as one crystal with rows along x, "
                   "which a plug formed by the flow is not (docs/fig4.md); or hydro-wave: "
                   "that profile displaced across the channel by A sin(2 pi x / L), an "
                   "S-shaped plug")
    m.add_argument("--wave-amplitude", dest="wave_amplitude", type=float, default=None,
                   help="A of --start hydro-wave, in d (default H/10)")
    m.add_argument("--plug-angle", dest="plug_angle", type=float, default=None,
                   help="with --start hydro or hydro-wave: the plug's lattice turned by this "
                        "many degrees from rows along x (-30 to 30; default 0)")
    m.add_argument("--column-interval", dest="column_interval", type=float, default=None,
                   help="time between the column sums of the wave tests recorded between "
                        "frames (default 0.125, at most --sample-interval)")
    m.add_argument("--run-settings", dest="run_settings",
                   help="JSON of plugflow settings: its t_end and frame_interval replace "
                        "--t-end and --sample-interval")
    m.add_argument("--out", required=True)
    m.set_defaults(func=cmd_make_scene)
    b = es.add_parser("bench", help="collisions per second of the channel scene")
    b.add_argument("--N", type=int, default=6480)
    b.add_argument("--f", type=float, default=0.5)
    b.add_argument("--L-over-H", dest="L_over_H", type=float, default=1.25)
    b.add_argument("--collisions", type=int, default=3_000_000)
    b.add_argument("--state", choices=("steady", "lattice"), default="steady",
                   help="time the steady state (cached after the first run, $PLUGFLOW_CACHE or "
                        "~/.cache/plugflow) or the start (after 2 time units)")
    b.add_argument("--t-steady", dest="t_steady", type=float, default=300.0,
                   help="time the steady state is taken at (default 300: the Fig. 1 channel)")
    b.add_argument("--frame-interval", dest="frame_interval", type=float, default=None,
                   help="the cells' moving frame (0: fixed in the lab; default: the engine's)")
    b.add_argument("--json", action="store_true")
    b.set_defaults(func=cmd_bench)
    x = es.add_parser("box", help="Z and G in homogeneous periodic boxes (closure measurement)")
    x.add_argument("--area-fractions", dest="area_fractions", type=float, nargs="+",
                   required=True, help="area fractions of the boxes, each in (0, 0.9)")
    x.add_argument("--N", type=int, default=1000, help="disks per box")
    x.add_argument("--r", type=float, default=0.9, help="restitution of the cooling run (G)")
    x.add_argument("--seed", type=int, default=1)
    x.add_argument("--out", required=True, help="JSON file")
    x.add_argument("--json", action="store_true")
    x.add_argument("--quiet", action="store_true")
    x.set_defaults(func=cmd_box)
