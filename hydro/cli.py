"""``plugflow hydro ...``: steady states, phase border and bifurcation diagram.

JSON keys are public interface (README.md): ``solve`` prints ``{"solutions": [...]}`` with
``status, phases, plug_width, stable, u0, T0, P`` per state; ``border`` prints ``{"f", "R_c"}``;
``branch`` prints ``{"R", "w", "stable", "folds"}``.
"""

from __future__ import annotations

import json
import sys

from plugflow import args as A
from plugflow.io import json_clean, print_json, read_json, write_json
from plugflow.walls import names as wall_names

from .closures import available, closure_label
from .solver import DEFAULT_TOL


def _closure_arg(name: str) -> str:
    """Check a closure name (or fitted:PATH) at parse time; the commands take the string."""
    import argparse

    from .closures import get

    try:
        get(name)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return name


def _print(data):
    print_json(data)


_clean = json_clean  # JSON has no NaN: a missing number is reported as null


def _wall(args):
    """The boundary conditions a command was asked for (--boundary, --eps, --wall-spacing)."""
    from .walls import NO_SLIP, kinetic

    if args.boundary in ("no-slip", None):
        return NO_SLIP
    if args.eps is None:
        raise ValueError("--boundary kinetic needs --eps (the wall's roughness d/H enters the "
                         "slip condition)")
    return kinetic(args.eps, args.wall_spacing)


def cmd_solve(args) -> int:
    from .branch import solve
    from .io import write_solutions

    wall = _wall(args)
    sols = solve(args.R, args.f, args.closure, args.gap, args.tol, wall=wall)
    data = _clean({"R": args.R, "f": args.f, "closure": args.closure, "gap": args.gap,
                   "eps": args.eps, **wall.describe(),
                   "solutions": [s.summary(args.eps) for s in sols]})
    if args.out:
        write_solutions(args.out, sols, eps=args.eps,
                        meta={"closure": args.closure, "gap": args.gap, "R": args.R, "f": args.f,
                              **wall.describe()})
    if args.json:
        _print(data)
    else:
        if not sols:
            print(f"no steady state found at R = {args.R:g}, f = {args.f:g}")
        for s in sols:
            if not s.converged:
                print(f"{s.phases}-phase  status = {s.status}: {s.message}")
                continue
            print(f"{s.phases}-phase  w = {s.plug_width:.5f}  stable = {s.stable}  "
                  f"status = {s.status}  n(0) = {s.summary()['n_center']:.5f}")
    return 0 if sols and all(s.converged for s in sols) else 1


def _geometry_wall(args, f: float):
    """(wall conditions, eps) of the channel of density ``f`` at the fixed --N, --L-over-H and
    --walls (the sweep's geometry: eps = sqrt(3)/(4 sqrt(pi)) d/H changes with f at fixed N)."""
    from plugflow.scene import Scene

    from .walls import for_scene

    # f is the hydro's density (of the filled width, the phase diagram's axis): find the
    # channel whose filled-width density it is (fixed point; 1e-12 after a few steps)
    f_md = f
    for _ in range(30):
        geo = Scene(r=1.0, f=f_md, N=args.N, L_over_H=args.L_over_H, walls=args.walls)
        hp = geo.hydro()  # r is unused by the geometry
        if abs(hp["f"] - f) < 1e-12 * f:
            break
        f_md *= f / hp["f"]
    return for_scene(args.walls, args.boundary or "auto", hp["eps"], geo.L), hp["eps"]


def _geometry(args) -> dict:
    return {"N": args.N, "L_over_H": args.L_over_H, "walls": args.walls}


def _check_geometry(args) -> None:
    given = [o for o, v in (("--N", args.N), ("--L-over-H", args.L_over_H),
                            ("--walls", args.walls)) if v is not None]
    if given and len(given) < 3:
        raise ValueError("--N, --L-over-H and --walls go together (the channel whose eps and "
                         "wall conditions each f takes)")
    if given and args.eps is not None:
        raise ValueError("--eps and --N/--L-over-H/--walls both give eps; choose one")
    if not given and args.boundary == "auto":
        raise ValueError("--boundary auto needs --walls (with --N and --L-over-H)")


def cmd_border(args) -> int:
    from .solver import border, border_point

    _check_geometry(args)
    if args.walls is not None:  # each f in the channel of the sweep's N, L/H and walls
        walls = [_geometry_wall(args, f) for f in args.f]
        sols = [border_point(f, args.closure, args.tol, wall=w)
                for f, (w, _) in zip(args.f, walls, strict=True)]
        wall = walls[0][0]
        extra = {"geometry": _geometry(args), "eps": [e for _, e in walls]}
    else:
        wall = _wall(args)
        sols = border(args.f, args.closure, args.tol, wall=wall)
        extra = {}
    data = _clean({"f": list(args.f), "R_c": [s.R if s.converged else float("nan") for s in sols],
                   "status": [s.status for s in sols], "closure": args.closure,
                   **wall.describe(), **extra})
    if args.out:
        write_json(args.out, data)
    if args.plot:
        from .plots import phase_diagram

        g = extra.get("geometry")
        name = args.closure + (f", {g['walls']} walls, N = {g['N']}, {wall.kind}" if g else "")
        phase_diagram({name: (args.f, [x if x is not None else float("nan")
                                       for x in data["R_c"]])}, args.plot)
    if args.json or not args.out:
        _print(data)
    return 0 if all(s.status in ("converged", "no_solution") for s in sols) else 1


def cmd_branch(args) -> int:
    from .branch import bistable_window, plug_branch
    from .solver import border_point

    _check_geometry(args)
    extra = {}
    if args.walls is not None:  # the channel of density f at the sweep's N, L/H and walls
        wall, eps = _geometry_wall(args, args.f)
        extra = {"geometry": _geometry(args), "eps": eps}
    else:
        wall = _wall(args)
    b = plug_branch(args.f, args.closure, args.gap, R_max=args.R_max, tol=args.tol, wall=wall)
    bp = border_point(args.f, args.closure, args.tol, wall=wall)
    data = b.as_dict()
    data.update(wall.describe())
    data.update(extra)
    win = bistable_window(b, bp.R) if bp.converged else None
    data.update(f=args.f, closure=args.closure, gap=args.gap,
                R_c=bp.R if bp.converged else None,
                bistable_window=list(win) if win else None,
                bistable_fraction=(win[1] - win[0]) / win[1] if win else 0.0)
    data = _clean(data)
    if args.out:
        write_json(args.out, data)
    if args.plot and bp.converged:
        from .plots import bifurcation

        g = extra.get("geometry")
        where = f"; {g['walls']} walls, N = {g['N']}, L/H = {g['L_over_H']:g}" if g else ""
        bifurcation(b, bp.R, args.plot, title=f"{args.closure}, f = {args.f:g}, gap = "
                                              f"{args.gap:g} ({wall.kind}{where})")
    if args.json or not args.out:
        _print(data)
    return 0 if b.status == "converged" else 1


def cmd_scene(args) -> int:
    """Hydro profiles for one pipeline scene (reads the scene JSON written by `plugflow scene`)."""
    from .branch import solve
    from .io import write_solutions
    from .plots import profiles
    from .walls import WallError, for_scene

    scene = read_json(args.scene, "scene", needs=("hydro", "walls", "L", "N", "r", "f",
                                                  "L_over_H"))
    hp = scene["hydro"]
    try:
        wall = for_scene(scene["walls"], args.boundary, hp["eps"], scene.get("L"))
    except WallError as exc:
        raise WallError(f"{args.scene}: {exc}") from None
    sols = solve(hp["R"], hp["f"], args.closure, args.gap, args.tol, wall=wall)
    meta = {"closure": args.closure, "gap": args.gap, "R": hp["R"], "f": hp["f"],
            "H": hp["H"], "wall_convention": scene["walls"], **wall.describe()}
    # the same scene with the hydro's walls elsewhere (plugflow.scene.WIDTH_CONVENTIONS): the
    # spread of these is the comparison's systematic error
    from plugflow.scene import WIDTH_CONVENTIONS, Scene

    geo = Scene(r=scene["r"], f=scene["f"], N=scene["N"], L_over_H=scene["L_over_H"],
                walls=scene["walls"])
    conventions = {}
    for name, sub in WIDTH_CONVENTIONS.get(scene["walls"], {}).items():
        hc = geo.hydro(geo.H - sub)
        if abs(hc["H"] - hp["H"]) < 1e-9:
            conventions[name] = (hc, sols)
            continue
        wc = for_scene(scene["walls"], args.boundary, hc["eps"], scene.get("L"))
        conventions[name] = (hc, solve(hc["R"], hc["f"], args.closure, args.gap, args.tol,
                                       wall=wc))
    variants = {}
    if args.variants:
        kinds = ["no-slip"] + (["kinetic"] if scene["walls"] == "rough" else [])
        for cname in available():
            for kind in kinds:
                if cname == args.closure and kind == wall.kind:
                    continue
                wv = for_scene(scene["walls"], kind, hp["eps"], scene.get("L"))
                variants[f"{cname}_{kind}"] = (hp, solve(hp["R"], hp["f"], cname, args.gap,
                                                         args.tol, wall=wv))
    write_solutions(args.out, sols, eps=hp["eps"], meta=meta, conventions=conventions,
                    variants=variants)
    if args.plot:
        profiles(sols, hp["eps"], args.plot,
                 title=f"hydro: R = {hp['R']:.4g}, f = {hp['f']:.4g} ({args.closure})")
    if args.json:
        _print(_clean({**wall.describe(), "solutions": [s.summary(hp["eps"]) for s in sols]}))
    # "no_solution" is a result (written, with its reason); only a failed solve fails the job
    return 0 if sols and not any(s.status == "failed" for s in sols) else 1


def cmd_closure_states(args) -> int:
    """One scene's steady states under several closures, for the closure tables.

    One HDF5 file (``--out``, the layout of hydro.io.write_solutions): its attribute
    ``summary`` (JSON; also printed by ``--json``) holds ``scene``, ``R``, ``f``, ``boundary``
    (the scene's own wall conditions) and, per closure label, ``closure``, ``R_c`` (the phase
    border at the scene's f with those conditions) and ``w`` (the plug widths of every
    converged state at the scene's R, units of H); per closure and each wall condition the
    scene's wall admits (no-slip; and kinetic for rough walls) the compared state is
    ``/variants/{label}_{condition}``.
    """
    from .branch import solve
    from .io import write_solutions
    from .solver import border_point
    from .walls import for_scene

    scene = read_json(args.scene, "scene", needs=("hydro", "walls", "L", "N", "r", "f",
                                                  "L_over_H"))
    hp = scene["hydro"]
    own = for_scene(scene["walls"], "auto", hp["eps"], scene.get("L"))
    kinds = ["no-slip"] + (["kinetic"] if own.kind == "kinetic" else [])
    out = {"scene": {k: scene[k] for k in ("r", "f", "N", "L_over_H", "walls")},
           "R": hp["R"], "f": hp["f"], "boundary": own.kind, "closures": {}}
    variants = {}
    for closure in args.closure:
        label = closure_label(closure)
        row = {"closure": closure}
        for kind in kinds:
            wall = for_scene(scene["walls"], kind, hp["eps"], scene.get("L"))
            sols = solve(hp["R"], hp["f"], closure, 0.0, args.tol, wall=wall)
            variants[f"{label}_{kind}"] = (hp, sols)
            if kind == own.kind:
                b = border_point(hp["f"], closure, args.tol, wall=wall)
                ok = [s.plug_width for s in sols if s.converged]
                row.update(R_c=b.R if b.converged else None, w=ok or None)
        out["closures"][label] = row
    write_solutions(args.out, [], eps=hp["eps"], variants=variants,
                    meta={"R": hp["R"], "f": hp["f"], "H": hp["H"],
                          "summary": json.dumps(_clean(out))})
    if args.json:
        _print(_clean(out))
    return 0


def cmd_stability(args) -> int:
    """Dispersion relation s(k) of the steady state at (R, f, eps) or of a pipeline scene."""
    import numpy as np

    from .stability import analyse

    if args.scene:
        import math

        from .walls import for_scene

        scene = read_json(args.scene, "scene", needs=("hydro", "walls", "L", "L_over_H"))
        hp = scene["hydro"]
        args.R, args.f, args.eps = hp["R"], hp["f"], hp["eps"]
        wall = for_scene(scene["walls"], "auto" if args.boundary is None else args.boundary,
                         hp["eps"], scene["L"])
        if args.k is None:  # the channel's own harmonics and a curve around them
            LH = scene["L"] / hp["H"]
            args.k = sorted({*(2 * math.pi * j / LH for j in range(1, 4)),
                             *np.geomspace(0.5, 12.0, 16).tolist()})
    else:
        missing = [o for o, v in (("--f", args.f), ("--R", args.R), ("--k", args.k)) if v is None]
        if missing:
            raise ValueError(f"hydro stability needs {', '.join(missing)} (or --scene)")
        if args.eps is None:
            raise ValueError("hydro stability needs --eps (the time-dependent equations keep "
                             "eps: inertia against viscosity; eps = sqrt(3)/(4 sqrt(pi)) d/H)")
        args.boundary = args.boundary or "no-slip"
        wall = _wall(args)
    _one_plug_model(args)
    if args.rigid_plug and any(k == 0 for k in args.k):
        from .rigid_plug import K_ZERO

        raise ValueError(K_ZERO)
    res = analyse(args.R, args.f, args.eps, args.k, args.closure, wall, count=args.modes,
                  points=_points(args, 64), tol=args.tol, regularise=args.regularise,
                  rigid=args.rigid_plug,
                  progress=None if args.json else (lambda m: print(m, file=sys.stderr)))
    data = _clean(res)
    if args.out:
        write_json(args.out, data)
    if args.json:
        _print(data)
    elif res["status"] == "refused":
        print(f"hydro stability: {res['message']}", file=sys.stderr)
    elif res["status"] == "unresolved":
        print(f"unresolved: {res['message']}; raise --points")
    else:
        Lc = res["critical_L_over_H"]
        print(f"{res['status']}: critical L/H = "
              + ("none (no k of the grid grows)" if Lc is None else
                 f"{Lc:.4g}" + (" (a bound: the largest k grows)" if res["critical_is_bound"]
                                else ""))
              + (f" ({res['message']})" if res["message"] else ""))
    # the figure after the result is out: a failed plot loses no computed number
    if args.plot and res["status"] != "refused":
        from .plots import dispersion

        dispersion(data, args.plot)
    elif args.plot and args.record_refusal:
        from .plots import message_figure

        message_figure(f"linear stability not computed: {res['message']}", args.plot)
    return 1 if res["status"] == "refused" and not args.record_refusal else 0


def _one_plug_model(args):
    if args.rigid_plug and args.regularise is not None:
        raise ValueError("--rigid-plug and --regularise are two models of the plug: give one")


def _points(args, fluid: int) -> int:
    """--points, or its default: ``fluid`` for fluid states, hydro.rigid_plug.POINTS for a
    rigid plug (its five domains make a finer mesh four times dearer for 1e-5)."""
    if args.points is not None:
        return args.points
    if args.rigid_plug:
        from .rigid_plug import POINTS

        return POINTS
    return fluid


def cmd_stability_map(args) -> int:
    """Stable / unstable / plug over a grid of (f, R) at one L/H (hydro/stability.py)."""
    from .stability import stability_map

    _one_plug_model(args)
    res = _clean(stability_map(args.r, args.f, args.R, args.L_over_H, args.boundary,
                               args.closure, args.harmonics, _points(args, 48),
                               progress=None if args.json else
                               (lambda m: print(m, file=sys.stderr)),
                               regularise=args.regularise, rigid=args.rigid_plug))
    if args.out:
        write_json(args.out, res)
    if args.plot:
        from .plots import stability_map as plot

        plot(res, args.plot)
    if args.json or not args.out:
        _print(res)
    return 0


def cmd_accuracy(args) -> int:
    """Solver knobs (tolerance, mesh cap) of one scene against a tight-tolerance reference."""
    from .accuracy import MAX_NODES, TOLS, study

    hp = read_json(args.scene, "scene", needs=("hydro",))["hydro"]
    rows = study(hp["R"], hp["f"], args.closure, args.gap, tols=args.tols or TOLS,
                 max_nodes=args.max_nodes or MAX_NODES, default_tol=args.tol,
                 ref_tol=args.ref_tol, progress=lambda m: print(m, file=sys.stderr, flush=True))
    write_json(args.out, _clean({"rows": rows}))
    if args.json:
        _print(_clean({"rows": rows}))
    return 0


def register_cli(sub) -> None:
    h = sub.add_parser("hydro", help="steady hydrodynamics: solve, border, branch")
    hs = h.add_subparsers(dest="hydro_command", metavar="HYDRO_COMMAND", required=True)

    def common(p):
        p.add_argument("--closure", default="enskog", type=_closure_arg,
                       help=f"{' | '.join(available())} | fitted:PATH (plugflow closure-fit)")
        p.add_argument("--tol", type=A.tolerance, default=DEFAULT_TOL,
                       help="solve_bvp tolerance (see the tolerance study in hydro/README.md)")
        p.add_argument("--json", action="store_true", help="print JSON")

    def walls(p, auto=False):
        if auto:  # the conditions may come from --walls (geometry below)
            p.add_argument("--boundary", choices=("no-slip", "kinetic", "auto"), default=None,
                           help="wall conditions: no-slip (default; u = 0, T' = 0), kinetic "
                                "(slip and slip heating of a wall of fixed disks; needs --eps "
                                "or the geometry) or auto (those of --walls: kinetic for "
                                "rough, no-slip for bounce-back), docs/MODEL.md section 2a")
        else:
            p.add_argument("--boundary", choices=("no-slip", "kinetic"), default="no-slip",
                           help="wall conditions: no-slip (u = 0, T' = 0; bounce-back walls) "
                                "or kinetic (slip and slip heating of a wall of fixed disks; "
                                "needs --eps), docs/MODEL.md section 2a")
        p.add_argument("--wall-spacing", dest="wall_spacing", type=A.positive, default=1.0,
                       help="centre spacing of the wall disks in d (kinetic walls)")

    def geometry(p):
        p.add_argument("--N", type=A.count, default=None,
                       help="with --L-over-H and --walls: take each f's eps and wall spacing "
                            "from the channel of N disks of that f (a sweep's geometry)")
        p.add_argument("--L-over-H", dest="L_over_H", type=A.positive, default=None)
        p.add_argument("--walls", choices=wall_names("hydro"), default=None)

    s = hs.add_parser("solve", help="every steady state at (R, f)")
    s.add_argument("--f", type=A.density, required=True, help="mean density / close packing")
    s.add_argument("--R", type=A.positive, required=True, help="heat-loss parameter")
    s.add_argument("--eps", type=A.positive, default=None, help="Knudsen parameter (for u, T, P)")
    s.add_argument("--gap", type=A.non_negative, default=0.0, help="solid-phase density gap")
    s.add_argument("--out", help="write the solutions to this HDF5 file")
    common(s)
    walls(s)
    s.set_defaults(func=cmd_solve)

    b = hs.add_parser("border", help="phase border R_c(f)")
    b.add_argument("--f", type=A.density, nargs="+", required=True)
    b.add_argument("--gap", type=A.non_negative, default=0.0,
                   help="accepted for symmetry; the border is a one-phase property")
    b.add_argument("--out", help="write the JSON here")
    b.add_argument("--plot", help="write the phase diagram (PNG) here")
    b.add_argument("--eps", type=A.positive, default=None, help="Knudsen parameter (kinetic walls)")
    common(b)
    walls(b, auto=True)
    geometry(b)
    b.set_defaults(func=cmd_border)

    r = hs.add_parser("branch", help="plug branch w(R) through its folds")
    r.add_argument("--f", type=A.density, required=True)
    r.add_argument("--gap", type=A.non_negative, default=0.0)
    r.add_argument("--R-max", dest="R_max", type=A.positive, default=1e6)
    r.add_argument("--out", help="write the JSON here")
    r.add_argument("--plot", help="write the bifurcation diagram (PNG) here")
    r.add_argument("--eps", type=A.positive, default=None, help="Knudsen parameter (kinetic walls)")
    common(r)
    walls(r, auto=True)
    geometry(r)
    r.set_defaults(func=cmd_branch)

    cs = hs.add_parser("closure-states", help="one scene's states under several closures "
                                               "(R_c, plug widths, compared states)")
    cs.add_argument("scene", help="scene.json written by `plugflow scene`")
    cs.add_argument("--closure", nargs="+", required=True,
                    help="closures: built-in names or fitted:PATH (plugflow closure-fit)")
    cs.add_argument("--out", required=True,
                    help="HDF5: attribute summary (R_c, plug widths per closure) and "
                         "/variants/{label}_{no-slip|kinetic}, the compared states")
    cs.add_argument("--tol", type=A.tolerance, default=DEFAULT_TOL)
    cs.add_argument("--json", action="store_true")
    cs.set_defaults(func=cmd_closure_states)

    c = hs.add_parser("scene", help="hydro profiles for one scene JSON of the pipeline")
    c.add_argument("scene", help="scene.json written by `plugflow scene`")
    c.add_argument("--out", required=True, help="HDF5 output")
    c.add_argument("--plot", help="profile figure (PNG)")
    c.add_argument("--gap", type=A.non_negative, default=0.0)
    c.add_argument("--boundary", choices=("auto", "no-slip", "kinetic"), default="auto",
                   help="wall conditions: auto (the scene's wall model: no-slip for bounce-back, "
                        "kinetic for rough walls), no-slip or kinetic")
    c.add_argument("--variants", action="store_true",
                   help="also solve with every built-in closure and wall condition (for the "
                        "comparison table of compare.json 'variants')")
    common(c)
    c.set_defaults(func=cmd_scene)

    st = hs.add_parser("stability", help="linear stability s(k) of the x-independent state "
                       "(one-phase states; docs/stability.md)")
    st.add_argument("--f", type=A.density, default=None, help="mean density / close packing")
    st.add_argument("--R", type=A.positive, default=None, help="heat-loss parameter")
    st.add_argument("--eps", type=A.positive, default=None,
                    help="Knudsen parameter sqrt(3)/(4 sqrt(pi)) d/H (required with --R)")
    st.add_argument("--k", type=A.non_negative, nargs="+", default=None,
                    help="wavenumbers k H (the channel of length L has k = 2 pi j H / L; with "
                         "--scene the default is its first three harmonics and 16 k in "
                         "[0.5, 12])")
    st.add_argument("--scene", help="take R, f, eps and the walls (boundary auto) from a "
                                    "scene.json of the pipeline instead")
    st.add_argument("--modes", type=A.count, default=6, help="least stable modes kept per k")
    st.add_argument("--points", type=A.count, default=None,
                    help="Chebyshev intervals across the channel (checked at 3/2 of it); "
                         "default 64, with --rigid-plug 40 per domain")
    st.add_argument("--regularise", type=A.positive, default=None, metavar="DELTA",
                    help="give the plug a finite viscosity (fluidity floored at DELTA, "
                         "MODEL.md section 2b), so that plug states can be analysed; "
                         "docs/stability.md shows how the result depends on DELTA")
    st.add_argument("--rigid-plug", dest="rigid_plug", action="store_true",
                    help="analyse a plug state with the plug a rigid solid and its phase "
                         "boundary (MODEL.md section 2b; k > 0)")
    st.add_argument("--out", help="write the JSON here")
    st.add_argument("--plot", help="dispersion relation and leading eigenfunctions (PNG)")
    st.add_argument("--record-refusal", dest="record_refusal", action="store_true",
                    help="a state that cannot be analysed is a result: write the JSON "
                         "(status refused, message) and a figure saying why, and exit 0")
    common(st)
    walls(st)
    st.set_defaults(func=cmd_stability, tol=1e-8, boundary=None)
    sm = hs.add_parser("stability-map", help="linear stability over a grid of (f, R) at one L/H")
    sm.add_argument("--r", type=A.restitution, required=True,
                    help="restitution (with R it fixes H and so eps)")
    sm.add_argument("--f", type=A.density, nargs="+", required=True)
    sm.add_argument("--R", type=A.positive, nargs="+", required=True)
    sm.add_argument("--L-over-H", dest="L_over_H", type=A.positive, required=True,
                    help="channel aspect ratio: k = 2 pi j / (L/H), j = 1 .. --harmonics")
    sm.add_argument("--harmonics", type=A.count, default=4)
    sm.add_argument("--points", type=A.count, default=None,
                    help="Chebyshev intervals (default 48, with --rigid-plug 40 per domain)")
    sm.add_argument("--boundary", choices=("no-slip", "kinetic"), default="kinetic",
                    help="wall conditions (kinetic: touching wall disks)")
    sm.add_argument("--closure", default="enskog", type=_closure_arg)
    sm.add_argument("--regularise", type=A.positive, default=None, metavar="DELTA",
                    help="analyse plug points too, the plug's fluidity floored at DELTA")
    sm.add_argument("--rigid-plug", dest="rigid_plug", action="store_true",
                    help="analyse plug points too, the plug a rigid solid")
    sm.add_argument("--out", help="write the JSON here")
    sm.add_argument("--plot", help="the map (PNG)")
    sm.add_argument("--json", action="store_true")
    sm.set_defaults(func=cmd_stability_map)
    a = hs.add_parser("accuracy", help="solve_bvp tolerance and mesh cap: error against CPU time")
    a.add_argument("scene", help="scene.json written by `plugflow scene`")
    a.add_argument("--out", required=True, help="JSON with one row per setting")
    a.add_argument("--gap", type=A.non_negative, default=0.0)
    a.add_argument("--tols", type=float, nargs="+", help="tolerances to test")
    a.add_argument("--max-nodes", dest="max_nodes", type=int, nargs="+",
                   help="mesh caps to test (at the default tolerance --tol)")
    a.add_argument("--ref-tol", dest="ref_tol", type=float, default=1e-9,
                   help="tolerance of the reference solve")
    common(a)
    a.set_defaults(func=cmd_accuracy)
