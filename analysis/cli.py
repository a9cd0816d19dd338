"""``plugflow profiles``, ``plugflow compare``, ``plugflow summary``.

``profiles`` JSON keys: ``steady_state_reached, averaging_window, plug_width`` (both MD
estimates with errors), ``x_dependence_chi2``, ``x_dependent``, ``asymmetry``, ``frames``.
"""

from __future__ import annotations

import json
import math
import sys
import time
from pathlib import Path

import numpy as np

from plugflow import args as A
from plugflow.io import (
    LAMMPS_INSITU,
    InputError,
    atomic_path,
    print_json,
    read_json,
    read_lammps_meta,
    write_json,
)
from plugflow.scene import filled_width

#: chi^2 per cell of the density's variation along x, against its noise, above which a scene
#: is called x-dependent (an x-independent flow gives ~1; the seed's wavy Fig. 4 is >> 1).
X_DEPENDENT_CHI2 = 4.0


def _profile_info(args, p, H_fill: float, frame_interval: float, engine: str, chi2, t0: float,
                  label: str, **extra):
    """Symmetrize if asked; the summary of `plugflow profiles --json` (the public keys)."""
    from .coarse import plug_widths

    asym = p.asymmetry()
    if args.symmetrize:
        p = p.symmetrized()
    info = {
        "steady_state_reached": p.steady, "averaging_window": list(p.t_window),
        "frames": p.frames, "frame_interval": frame_interval,
        "plug_width": plug_widths(p, H_fill), "x_dependence_chi2": chi2,
        "x_dependent": None if chi2 is None else bool(chi2 > X_DEPENDENT_CHI2),
        "asymmetry": asym, "symmetrized": bool(args.symmetrize), "engine": engine,
        "coarse_graining": label, **extra, "cpu_seconds": time.process_time() - t0,
    }
    if p.T_frame is not None:  # the centre's temperature without the local mean's motion
        tc, tf, te = (float(np.interp(0.0, p.y, a)) for a in (p.T, p.T_frame, p.T_frame_err))
        ok = math.isfinite(tf)  # (not measured where a frame holds too few disks per bin)
        info["frame_temperature"] = {
            "T_center": tc, "T_frame_center": tf if ok else None,
            "T_frame_center_err": te if ok and math.isfinite(te) else None,
            "collective_share_center": 1.0 - tf / tc if ok and tc > 0 else None}
    if (p.meta or {}).get("steady") is not None:
        info["steady_state_detail"] = p.meta["steady"]
    if (p.meta or {}).get("series") is not None:  # trajectories: errors from the time series
        info["series"] = p.meta["series"]
    return p, info


def _write_profiles(args, p, prov: dict, info: dict) -> None:
    from .io import write_profiles

    write_profiles(args.out, p, prov, extra={"summary": info})
    if args.json:
        print_json(info)


def _profiles_insitu(args) -> int:
    """`plugflow profiles profiles_insitu.txt`: a LAMMPS run that kept no trajectory."""
    from .insitu import insitu_profiles

    if (args.snapshot or args.map or args.kernel_width is not None or args.bins
            or args.t_start is not None):
        print("plugflow profiles: in-situ profiles have fixed 1 d slabs and no positions: "
              "--snapshot, --map, --bins, --kernel-width and --t-start need a trajectory "
              "(lammps.output: trajectory)", file=sys.stderr)
        return 2
    t0 = time.process_time()
    work = Path(args.trajectory).parent
    try:
        p = insitu_profiles(args.trajectory)
    except ValueError as exc:
        print(f"plugflow profiles: {exc}", file=sys.stderr)
        return 2
    meta = read_lammps_meta(work, needs=("H", "walls", "dump_dt", "scene"))
    # no x-dependence test without positions: chi2 None
    p, info = _profile_info(args, p, filled_width(meta["H"], meta["walls"]), meta["dump_dt"],
                            "lammps", None, t0, p.grid, source="in-situ")
    prov = {"engine": "lammps", "trajectory": None, "insitu": str(args.trajectory),
            "scene": meta["scene"]}
    _write_profiles(args, p, prov, info)
    return 0


def cmd_profiles(args) -> int:
    from .coarse import Grid, coarse_grain, density_map
    from .trajectory import open_trajectory

    if Path(args.trajectory).name == LAMMPS_INSITU:
        return _profiles_insitu(args)
    t0 = time.process_time()
    scene = None
    if args.dt is not None and not args.scene:
        raise ValueError("--dt goes with --scene (a LAMMPS dump without its .meta.json); a "
                         "plugflow trajectory carries its own times")
    if args.scene:
        scene = read_json(args.scene, "scene", needs=("N", "L", "H", "walls"))
    # one read of the file, five passes over the frames in memory (unless --low-memory)
    traj = open_trajectory(args.trajectory, scene=scene, in_memory=not args.low_memory,
                           dt=args.dt)
    if args.kernel_width is not None:
        grid = Grid(traj.H, kernel_width=args.kernel_width)
    else:
        grid = Grid(traj.H, bins=args.bins or max(8, int(round(traj.H))))
    p = coarse_grain(traj, grid, t_min=args.t_start)
    nx = max(2, int(round(traj.L / 4)))
    ny = max(2, int(round(traj.H / 4)))
    dens, ux, chi2 = density_map(traj, nx, ny, p.t_window[0])
    # travelling waves average out of the maps: the frame-by-frame test (analysis/waves.py)
    from .waves import kymograph, record_series, series_test, wave_test

    first = int((traj.times < p.t_window[0] - 1e-9).sum())
    frames, u_max = [], 0.0
    for t, pos, vel in traj.frames(start=first):
        frames.append((t, pos))
        central = np.abs(pos[:, 1]) < traj.H / 8
        if central.any():  # the centre line's speed bounds what the flow carries
            u_max = max(u_max, abs(float(vel[central, 0].mean())))
    # the run's column record between frames where it has one (it resolves a carried
    # wave's speed, which frames 10 time units apart alias), else the frames themselves
    record = traj.column_record(p.t_window[0])
    if record is not None:
        record = tuple(a[record[0] <= p.t_window[1] + 1e-9] for a in record)
    from_record = record is not None and len(record[0]) > 2
    if from_record:
        waves = series_test(record_series(record, 32), traj.L, max_speed=u_max)
    else:
        waves = wave_test(frames, traj.L, traj.H, max_speed=u_max)
    p, info = _profile_info(args, p, filled_width(traj.H, traj.walls), traj.frame_interval,
                            traj.engine, chi2, t0, grid.label,
                            waves={k: {x: waves[k][x] for x in ("k", "wavelength",
                                                                "power_ratio", "detected",
                                                                "speed", "speed_resolved",
                                                                "amplitude")}
                                   for k in ("sinuous", "varicose")}
                            | {"source": "column record" if from_record else "frames",
                               "interval": waves["interval"]})
    if args.kymograph:
        w = waves["sinuous"] if waves["sinuous"]["detected"] else waves["varicose"]
        speed = w["speed"] if w["detected"] and w["speed_resolved"] else None
        kymograph(frames, traj.L, traj.H, args.kymograph,
                  series=record_series(record, 64) if from_record else None, speed=speed,
                  title=f"{traj.engine}: centre line and central density along x "
                        f"(sinuous mode k = {waves['sinuous']['k']}: "
                        f"{waves['sinuous']['power_ratio']:.1f} x noise"
                        + (f", wavelength {w['wavelength']:.3g} d, speed {speed:.3g} "
                           "(gd)^1/2)" if speed is not None else ")"))
    prov = {"engine": traj.engine, "trajectory": str(args.trajectory), "scene": traj.scene}
    _write_profiles(args, p, prov, info)
    if args.snapshot:
        from .plots import snapshot

        *_, (t, pos, _) = traj.frames(start=len(traj) - 1)
        snapshot(pos, traj.L, traj.H, args.snapshot,
                 title=f"{traj.engine}, t = {t:g}: local area fraction and $|\\psi_6|$")
    if args.map:
        from .plots import density_map as plot_map

        plot_map(dens, ux, traj.L, traj.H, args.map,
                 title=f"{traj.engine}: time-averaged maps, chi2 of x-variation = {chi2:.2f}"
                       + (" (x-dependent: 1D hydro does not apply)" if info["x_dependent"]
                          else ""))
    return 0


def cmd_compare(args) -> int:
    from hydro.io import load_hydro

    from .compare import compare, insitu_crosscheck, wall_conditions
    from .io import read_profiles
    from .plots import overlay

    p, attrs = read_profiles(args.profiles)
    info = json.loads(attrs["summary"])
    scene = read_json(args.scene, "scene", needs=("hydro", "walls", "L", "N", "r", "f", "L_over_H"))
    Hh = scene["hydro"]["H"]
    hyd = load_hydro(args.hydro, Hh) if args.hydro else None
    if args.run_summary:
        run = read_json(args.run_summary, "run summary")
        info["md_cpu_seconds"] = run.get("cpu_seconds")
        info["min_gap"] = run.get("min_gap")
        info["max_overlap_over_d"] = run.get("max_overlap_over_d")
        info["warnings"] = run.get("warnings", [])  # the engine's (e.g. the TC guard's)
        if "steady_state_reached" in run:  # the engine's own criterion must agree too
            info["steady_state_reached"] = bool(info["steady_state_reached"]
                                                and run["steady_state_reached"])
    if args.insitu:
        meta = read_lammps_meta(Path(args.insitu).parent, needs=("derived",))
        info["insitu"] = insitu_crosscheck(p, args.insitu, meta["derived"]["dt"])
    from .errors import achieved

    # the relative errors reached, in the error model's measures (docs/errors.md)
    info["errors_reached"] = achieved(p, filled_width(scene["H"], scene["walls"]),
                                      info.get("series"))
    out = {"engine": info["engine"], "md": info, "scene": scene}
    # the EDMD's wall normal stress (its wall impulses), for P and the wall's friction law
    P_md = (float(run["pressure"]) if args.run_summary and info["engine"] == "edmd"
            and scene["walls"] != "periodic" and "pressure" in run else None)
    if not args.hydro:
        out["comparison"] = None
        out["note"] = ("no hydro solution given (engines.hydro: false): the MD profiles, "
                       "flow rate and plug width without a comparison")
    elif hyd is None:
        out["comparison"] = None
        out["note"] = "no converged stable hydro state to compare with"
    elif info["x_dependent"]:
        out["comparison"] = None
        out["note"] = ("the MD flow varies along x beyond noise: the x-independent hydro "
                       "does not apply; see the 2D maps")
    else:
        out["comparison"] = compare(p, hyd, Hh, info["plug_width"], wall_normal_stress=P_md,
                                    series=info.get("series"))
    if P_md is not None:
        out["wall"] = wall_conditions(p, scene, P_md)
    write_json(args.out, out)
    if args.plot:
        overlay(p, hyd if not info["x_dependent"] else None, args.plot,
                title=f"{info['engine']} vs hydro: r = {scene['r']}, f = {scene['f']}, "
                      f"N = {scene['N']}, L/H = {scene['L_over_H']} "
                      f"(R = {scene['hydro']['R']:.4g})")
    return 0


def cmd_summary(args) -> int:
    from .summary import summary_table

    rows = summary_table(args.compare, args.out, args.fitted, args.settings)
    print(f"summary of {len(rows)} run(s) written to {args.out}")
    if args.markdown:
        from plugflow.io import atomic_path

        from .summary import comparison_markdown

        with atomic_path(args.markdown) as tmp:
            tmp.write_text(comparison_markdown(args.compare, args.fitted))
    return 0


def _geometry_of(d: dict) -> dict:
    sc = d["scene"]
    return {k: sc.get(k) for k in ("N", "L_over_H", "walls")}


def same_geometry(a: dict | None, b: dict) -> bool:
    """Whether a border or branch of geometry ``a`` ({N, L_over_H, walls}, from ``plugflow
    hydro border --N --L-over-H --walls``) belongs to a scene of geometry ``b``; one without a
    geometry (eps-free no-slip) holds for every channel."""
    if a is None:
        return True
    return (a["N"] == b.get("N") and a["walls"] == b.get("walls")
            and b.get("L_over_H") is not None and abs(a["L_over_H"] - b["L_over_H"]) < 1e-9)


def cmd_figures(args) -> int:
    """MD scenes in the phase diagram, and MD plug widths on the hydro branch w(R)."""
    from .plots import borders_with_md, md_on_branch

    runs = [read_json(p, "comparison", needs=("scene", "md")) for p in args.compare]
    borders = [read_json(p, "border", needs=("f", "R_c")) for p in args.border]

    def label(b):
        g = b.get("geometry")
        where = f", {g['walls']} walls, N = {g['N']}" if g else ""
        return f"{b.get('closure', '')}{where} ({b.get('boundary', 'no-slip')})"

    scenes = []
    for d in runs:
        pw = d["md"]["plug_width"]
        Hh = d["scene"]["hydro"]["H"]
        geo = _geometry_of(d)
        scenes.append({"engine": d["engine"], "f": d["scene"]["hydro"]["f"],
                       "R": d["scene"]["hydro"]["R"], "w_md": pw["area_fraction"],
                       "w_nu": pw["area_fraction"] / Hh, "w_nu_err": pw["area_fraction_err"] / Hh,
                       "w_shear": pw["shear"] / Hh, "w_shear_err": pw["shear_err"] / Hh,
                       "walls": geo["walls"], "geometry": geo,
                       # the border drawn for this scene's channel (its colour)
                       "border": next((label(b) for b in borders
                                       if same_geometry(b.get("geometry"), geo)), None)})
    borders_with_md({label(b): (b["f"], b["R_c"]) for b in borders}, scenes, args.phase_plot)
    for bpath in args.branch or []:
        b = read_json(bpath)
        near = [s for s in scenes if abs(s["f"] - b["f"]) <= args.f_tolerance
                and same_geometry(b.get("geometry"), s["geometry"])]
        out = Path(args.branch_plot_dir) / f"{Path(bpath).stem}_with_md.png"
        g = b.get("geometry")
        where = f", {g['walls']} walls, N = {g['N']}, {b.get('boundary')}" if g else ""
        md_on_branch(b, b["R_c"] or 0.0, near, out,
                     title=f"f = {b['f']:g} ({b['closure']}{where}, gap {b['gap']:g}); MD "
                           f"scenes with |f - {b['f']:g}| <= {args.f_tolerance:g}")
    return 0


def cmd_md_branches(args) -> int:
    """MD plug widths on the hydro's w(R) of every closure and wall condition (seed Fig. 3)."""
    from plugflow.io import write_json

    from .branches import plot, study

    data = study(args.compare, args.branches, plug_start=args.plug_start or [])
    write_json(args.out, data)
    if args.plot:
        plot(data, args.plot)
    if args.json:
        h = data["hysteresis"]
        print_json({"md_border": data["md_border"],
                    "R_c": {k: b["R_c"] for k, b in data["branches"].items()},
                    "bistable": h["bistable"], "hysteresis_window": h["window"],
                    "max_abs_z": h["max_abs_z"]})
    return 0


def cmd_order(args) -> int:
    """psi_6 across the channel of each run, against elastic hard disks in equilibrium."""
    from .order import boxes, channel_profile, plot
    from .trajectory import open_trajectory

    chans = []
    for path in args.trajectory:
        traj = open_trajectory(path, in_memory=True)  # read once, used twice
        from plugflow.steady import steady_start

        mvx = np.array([v[:, 0].mean() for _, _, v in traj.frames()])
        t0 = args.t_start if args.t_start is not None else steady_start(traj.times, mvx)[0]
        c = channel_profile(traj, t0)
        c["source"], c["r"] = str(path), traj.scene.get("r")
        chans.append((f"r = {traj.scene.get('r')}", c))
    box = boxes(args.box, N=args.box_N) if args.box else None
    from plugflow.io import json_clean

    data = json_clean({"channels": [c for _, c in chans], "boxes": box})
    write_json(args.out, data)
    if args.plot:
        plot(chans, box, args.plot)
    if args.json:
        print_json({"plug_global_psi6": [[c["r"], c["plug_global_psi6"],
                                          c["plug_global_psi6_err"]] for c in data["channels"]],
                    "boxes": data["boxes"]})
    return 0


def _plan_errors(row: dict) -> str:
    """', t_end 600 (chosen), errors Q 0.5 %, ...' of one engine's plan row."""
    st = row.get("settings") or {}
    err = row.get("error") or {}
    if not st:
        return ""
    chosen = " (chosen)" if st.get("chosen") else ""
    if all(v is None for v in err.values()):
        return f", t_end {st['t_end']:g}{chosen}: errors not predicted ({st.get('why')})"
    return (f", t_end {st['t_end']:g}{chosen}, errors "
            + ", ".join(f"{k} {v:.2%}" for k, v in err.items() if v is not None)
            + "".join(f" [{w}]" for w in st.get("outside_range") or []))


def cmd_plan(args) -> int:
    """Predicted CPU time and memory of a sweep, before any job runs (analysis/plan.py)."""
    from plugflow.config import REPO, load

    from .plan import calibrate, plan, plan_line

    base = None
    if Path(args.config).resolve() != (REPO / "config.yaml").resolve():
        base = REPO / "config.yaml"  # as Snakemake lays a --configfile over it
    config = load(args.config, base=base)  # (a bad config fails before the timing runs)
    cal = None
    if args.calibrate:  # LAMMPS timed only where the sweep runs it
        from plugflow.config import lammps_runs

        cal = calibrate(lammps=any(lammps_runs(config)))
    data = plan(config, cores=args.cores, edmd_speed=cal["edmd_speed"] if cal else 1.0,
                lammps_speed=cal.get("lammps_speed", 1.0) if cal else 1.0)
    if cal:
        data["calibration"] = cal
    if args.json:
        print_json(data)
    else:
        for r in data["scenes"]:
            sc = r["scene"]
            parts = [f"{e} {r[e]['cpu_seconds'] / 60:.3g} CPU min{_plan_band(r[e])}, "
                     f"{r[e]['memory_mb']:.0f} MB" + _plan_errors(r[e])
                     for e in ("edmd", "lammps") if e in r and r[e]["cpu_seconds"] is not None]
            if "edmd_plug" in r and r["edmd_plug"]["cpu_seconds"] is not None:
                parts.insert(1, f"edmd from a plug {r['edmd_plug']['cpu_seconds'] / 60:.3g} "
                                "CPU min more")
            parts += [f"({e}: {r[e]['note']})" for e in ("edmd", "lammps")
                      if e in r and r[e].get("note")]
            print(f"r = {sc['r']:g}, f = {sc['f']:g}, N = {sc['N']}, L/H = {sc['L_over_H']:g}, "
                  f"{sc['walls']} walls: "
                  + "; ".join(parts))
        if cal:
            lmp = (f"; LAMMPS {cal['lammps_rate_now']:.3g} particle-steps per CPU second, "
                   f"{cal['lammps_speed']:.3g} times the model's" if "lammps_speed" in cal
                   else "; LAMMPS not run by this sweep")
            print(f"calibrated on this machine: EDMD {cal['edmd_rate_now'] / 1e6:.3g} M "
                  f"collisions per CPU second, {cal['edmd_speed']:.3g} times the cost "
                  f"model's (analysis/plan.py){lmp}; the other jobs at their measured costs")
        print(f"total: {plan_line(data)}")
    if args.max_cpu_hours is not None and data["total_cpu_hours"] > args.max_cpu_hours:
        print(f"plugflow plan: the sweep needs about {data['total_cpu_hours']:.3g} CPU hours, "
              f"more than --max-cpu-hours {args.max_cpu_hours:g}", file=sys.stderr)
        return 2
    return 0


def _plan_band(est: dict) -> str:
    """`` (95 % range LO-HI)``, the cost model's measured range for one run
    (``cpu_seconds_range``, analysis.plan.cost_sigma) in CPU minutes, where the estimate has
    one (the EDMD's), else ``""``."""
    if "cpu_seconds_range" not in est:
        return ""
    lo, hi = est["cpu_seconds_range"]
    return f" (95 % range {lo / 60:.3g}-{hi / 60:.3g})"


def cmd_settings(args) -> int:
    """One engine's run length and frame interval on one scene, and their predicted errors
    (analysis.plan.run_settings); with --target, the cheapest the error model says meet it."""
    from plugflow.scene import Scene

    from .plan import FRAME_KEY, run_settings

    scene = Scene.from_dict(read_json(args.scene))
    t_key, f_key = "t_end", FRAME_KEY[args.engine]
    fixed = [f"{args.engine}.{k}" for k, on in ((t_key, args.fixed_t_end),
                                                (f_key, args.fixed_frames),
                                                ("overlap", args.fixed_overlap)) if on]
    if args.engine == "edmd" and (args.overlap is not None or args.fixed_overlap):
        raise InputError("--overlap and --fixed-overlap are LAMMPS settings (--engine lammps)")
    sec = {t_key: args.t_end, f_key: args.frame_interval}
    if args.overlap is not None:
        sec["overlap"] = args.overlap
    config = {"closure": args.closure, "hydro": {"boundary": args.boundary},
              args.engine: sec, "accuracy": {"target": args.target, "fixed": fixed}}
    out = run_settings(config, scene, args.engine)
    out = {"engine": args.engine, "scene": {k: getattr(scene, k) for k in
                                            ("r", "f", "N", "L_over_H", "walls")},
           "model": "analysis/errors.py (docs/errors.md)", **out}
    write_json(args.out, out)
    print(f"plugflow settings: {args.engine} t_end {out['t_end']:g}, frames every "
          f"{out['frame_interval']:g}" + (f", peak overlap {out['overlap']:g}"
                                         if "overlap" in out else "") + f": {out['why']}")
    return 0


def cmd_accuracy(args) -> int:
    import h5py

    from .accuracy import collect, recommendations, write_report

    runs = []
    for knob, value, default, prof, costfile in args.run:
        if costfile.endswith(".json"):
            cost = read_json(costfile)["cpu_seconds"]
        else:
            with h5py.File(costfile, "r") as h5:
                cost = json.loads(h5.attrs["summary"])["cpu_seconds"]
        runs.append({"knob": knob, "value": float(value), "default": default == "1",
                     "profiles": prof, "cost": float(cost)})
    H_fill = read_json(args.scene)["hydro"]["H"]
    rows = collect(runs, args.reference, H_fill)
    for path in args.hydro_rows or []:
        # solver knobs, measured against a tight-tolerance solve (plugflow hydro accuracy)
        rows += [{k: (math.nan if v is None else v) for k, v in r.items()}
                 for r in read_json(path)["rows"]]
    write_report(rows, args.out_json, args.out_png, args.out_md)
    print(recommendations(rows))
    return 0


def _read_box(path):
    """The periodic-box measurements written by ``plugflow edmd box`` (None without a file)."""
    if path is None:
        return None
    try:
        box = read_json(path)
    except (OSError, json.JSONDecodeError) as exc:
        raise ValueError(f"{path}: not a readable box-measurement JSON file ({exc})") from None
    missing = [k for k in ("area_fraction", "n", "Z", "G", "G_err", "r") if k not in box]
    if missing:
        raise ValueError(f"{path}: not a box-measurement file (missing {', '.join(missing)}; "
                         "write it with plugflow edmd box)")
    return box


def cmd_closures(args) -> int:
    from .closures import NotSteady, measure, plot, plot_absent, to_json, verdict

    try:
        m = measure(args.trajectory, t_start=args.t_start)
    except NotSteady as exc:
        if args.if_unsteady != "record":
            raise
        # the pipeline's choice: a scene that never becomes steady (a growing wave, a flow
        # that heats for ever) is a result, recorded as such, not a failed job
        print(f"plugflow closures: {exc}", file=sys.stderr)
        write_json(args.out, {"status": "not_steady", "message": str(exc),
                              "trajectory": str(args.trajectory)})
        if args.plot:
            plot_absent(str(exc), args.plot)
        if args.json:
            print_json({"status": "not_steady", "message": str(exc)})
        return 0
    v = verdict(m)

    box = _read_box(args.box_file)
    if box is not None:
        m["box"] = box
    with atomic_path(args.out) as tmp:
        tmp.write_text(to_json(dict(m, verdict=v)))
    if args.plot:
        plot(m, args.plot, box=box)
    if args.json:
        print_json({"verdict": v, "t_window": m["t_window"], "blocks": m["blocks"]})
    return 0


def cmd_closure_fit(args) -> int:
    """Fit the closure to closure measurements (fitted.json: the fit and its deviations)."""
    from . import closure_fit as cf

    try:
        channel = cf.load_measurements(args.measurements)
    except ValueError as exc:
        print(f"plugflow closure-fit: {exc}", file=sys.stderr)
        return 2
    box = _read_box(args.box_file)
    data = cf.fit(channel, box, sources=[str(p) for p in args.measurements])
    if not any(data["params"].values()):
        print("plugflow closure-fit: too few usable points to fit anything", file=sys.stderr)
        return 1
    cf.write(data, args.out)
    # the deviations read the fitted closure back from its file, as every user of it does
    data["deviations"] = cf.deviations(data, channel, box, args.out)
    cf.write(data, args.out)
    if args.plot:
        cf.plot(data, channel, args.plot, args.out)
    if args.json:
        print_json({"params": data["params"], "deviations": data["deviations"]})
    return 0


def cmd_closure_table(args) -> int:
    """The fitted closure against the MD scenes: plug widths and R_c per closure, the fitted
    closure's comparison rows, the phase borders; from the hydro stage's files."""
    from . import closure_fit as cf

    fitted = read_json(args.fitted, "fitted closure", needs=("params", "deviations"))
    compares = [read_json(p, "comparison", needs=("scene", "md", "engine"))
                for p in args.compare]
    for opt, files in (("--states", args.states), ("--profiles", args.profiles or None)):
        if files is not None and len(files) != len(compares):
            raise ValueError(f"closure-table: {len(files)} {opt} files for {len(compares)} "
                             "--compare files; give one per run, in order")
    if args.phase_plot and not args.borders:  # before anything is written
        raise ValueError("closure-table: --phase-plot draws the --borders files; give them")
    states = [cf.read_states(p) for p in args.states]
    rows = cf.plug_widths(compares, states, args.states)
    out = {"params": fitted["params"], "deviations": fitted["deviations"],
           "fitted": str(args.fitted), "plug_widths": rows}
    if args.profiles:
        out["comparisons"] = cf.fitted_comparisons(compares, args.profiles, states, args.states)
    if args.borders:
        out["borders"] = cf.borders(args.borders)
    cf.write(out, args.out)
    if args.phase_plot:
        cf.phase_plot(out["borders"], rows, args.phase_plot)
    md = cf.table(rows, fitted["deviations"])
    if args.table:
        with atomic_path(args.table) as tmp:
            tmp.write_text(md)
    if args.html:
        with atomic_path(args.html) as tmp:
            tmp.write_text(cf.table_html(md, "Closures against the EDMD: deviations, and plug "
                                             "widths per scene"))
    if args.json:
        print_json({"deviations": fitted["deviations"], "plug_widths": rows})
    return 0


def register_cli(sub) -> None:
    p = sub.add_parser("profiles", help="coarse-grain a trajectory into n(y), u(y), T(y)")
    p.add_argument("trajectory", help="EDMD H5MD (.h5) or LAMMPS dump (with .meta.json); with "
                                      "--scene any trajectory MDAnalysis reads with velocities")
    p.add_argument("--out", required=True, help="profiles HDF5")
    p.add_argument("--scene", help="scene JSON (plugflow scene --out) giving N, L, H and the "
                                   "walls of a trajectory from another writer")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--bins", type=int, help="number of slabs across the channel (default H/d)")
    g.add_argument("--kernel-width", type=float, help="Gaussian kernel width in d")
    p.add_argument("--symmetrize", action="store_true", help="average y and -y")
    p.add_argument("--snapshot", help="PNG of the last frame (area fraction, |psi_6|)")
    p.add_argument("--map", help="PNG of the 2D density and velocity maps")
    p.add_argument("--kymograph", help="PNG: centre line and central density against x and t")
    p.add_argument("--dt", type=A.positive,
                   help="with --scene, a LAMMPS dump without its .meta.json: the run's time "
                        "step (the dump holds step numbers; time = step * dt)")
    p.add_argument("--t-start", type=A.non_negative, dest="t_start",
                   help="average from no earlier than this time (the detected steady start "
                        "is kept if later): a transient the mean velocity and kinetic energy "
                        "do not show, e.g. a plug start's melting density")
    p.add_argument("--low-memory", action="store_true",
                   help="read the trajectory from disk at each of its passes instead of "
                        "once into memory (16 bytes per disk and frame; one above a "
                        "quarter of the machine's memory is never held)")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_profiles)

    c = sub.add_parser("compare", help="MD profiles against the hydro solution")
    c.add_argument("profiles")
    c.add_argument("--hydro", help="hydro.h5 of the same scene")
    c.add_argument("--scene", required=True, help="scene.json")
    c.add_argument("--run-summary", help="the run's summary JSON (cost, overlaps)")
    c.add_argument("--insitu", help="LAMMPS fix ave/chunk file to cross-check the profiles")
    c.add_argument("--out", required=True, help="comparison JSON")
    c.add_argument("--plot", help="overlay PNG")
    c.set_defaults(func=cmd_compare)

    fg = sub.add_parser("figures", help="MD scenes in the phase diagram and on w(R)")
    fg.add_argument("compare", nargs="+", help="comparison JSON files")
    fg.add_argument("--border", nargs="+", required=True,
                    help="border JSON files (plugflow hydro border), one per channel geometry; "
                         "each MD scene is drawn in the colour of its channel's border")
    fg.add_argument("--branch", nargs="*", help="branch JSON files (plugflow hydro branch)")
    fg.add_argument("--phase-plot", required=True)
    fg.add_argument("--branch-plot-dir", default=".")
    fg.add_argument("--f-tolerance", type=float, default=0.05,
                    help="MD scenes within this f of a branch are drawn on it")
    fg.set_defaults(func=cmd_figures)

    a = sub.add_parser("accuracy", help="errors of knob settings against a reference run")
    a.add_argument("--reference", required=True, help="profiles HDF5 of the reference run")
    a.add_argument("--scene", required=True, help="scene.json of the accuracy scene")
    a.add_argument("--run", nargs=5, action="append", required=True,
                   metavar=("KNOB", "VALUE", "DEFAULT", "PROFILES", "COST"),
                   help="one run: knob name, value, 1 if default, profiles.h5, and the file "
                        "holding its cost (run_summary.json or profiles.h5)")
    a.add_argument("--hydro-rows", action="append",
                   help="rows of `plugflow hydro accuracy` (solver knobs) to add")
    a.add_argument("--out-json", required=True)
    a.add_argument("--out-png", required=True)
    a.add_argument("--out-md", required=True)
    a.set_defaults(func=cmd_accuracy)

    cl = sub.add_parser("closures", help="Z, G, F_eta measured in a steady EDMD channel")
    cl.add_argument("trajectory", help="EDMD H5MD trajectory (with per-bin accumulators)")
    cl.add_argument("--out", required=True, help="JSON with the per-slab measurements")
    cl.add_argument("--plot", help="PNG: measured functions against the closures")
    cl.add_argument("--t-start", type=float, default=None, help="start of the average")
    cl.add_argument("--json", action="store_true", help="print the verdict")
    cl.add_argument("--if-unsteady", dest="if_unsteady", choices=("fail", "record"),
                    default="fail",
                    help="a run without a steady state: fail (exit 2, no output) or record "
                         "it (JSON with status not_steady and the reason; exit 0)")
    cl.add_argument("--box-file", dest="box_file",
                    help="periodic-box measurements to draw beside the channel's (JSON from "
                         "plugflow edmd box)")
    cl.set_defaults(func=cmd_closures)

    cf = sub.add_parser("closure-fit",
                        help="fit a closure to `plugflow closures` measurements")
    cf.add_argument("measurements", nargs="+", help="closures.json files of steady EDMD runs")
    cf.add_argument("--out", required=True,
                    help="fitted-closure JSON (load with --closure fitted:PATH)")
    cf.add_argument("--box-file", dest="box_file",
                    help="add the periodic-box measurements of this file (JSON from "
                         "plugflow edmd box)")
    cf.add_argument("--plot", help="PNG: the fitted points against enskog, gzb and the fit")
    cf.add_argument("--json", action="store_true")
    cf.set_defaults(func=cmd_closure_fit)

    ct = sub.add_parser("closure-table",
                        help="the fitted closure against the MD scenes (plug widths, R_c, "
                             "comparison rows, phase borders)")
    ct.add_argument("fitted", help="fitted-closure JSON (plugflow closure-fit --out)")
    ct.add_argument("--compare", nargs="*", default=[], help="compare.json of MD runs")
    ct.add_argument("--states", nargs="*", default=[],
                    help="per --compare run, in order: its scene's plugflow hydro "
                         "closure-states file (enskog gzb fitted:FITTED)")
    ct.add_argument("--profiles", nargs="*",
                    help="profiles.h5 of the --compare runs, in order: the fitted closure's "
                         "comparison rows (JSON key comparisons; plugflow summary --fitted)")
    ct.add_argument("--borders", nargs="*",
                    help="plugflow hydro border JSON files (one per closure) for --phase-plot")
    ct.add_argument("--out", required=True, help="JSON: deviations, plug_widths, comparisons, "
                                                 "borders")
    ct.add_argument("--table", help="Markdown: deviations and plug widths")
    ct.add_argument("--html", help="the same tables as HTML (for the report)")
    ct.add_argument("--phase-plot", dest="phase_plot",
                    help="PNG: the phase border of each closure with the MD scenes")
    ct.add_argument("--json", action="store_true")
    ct.set_defaults(func=cmd_closure_table)

    mb = sub.add_parser("md-branches", help="MD plug widths on the hydro's w(R) of every "
                                            "closure and wall condition (seed Fig. 3)")
    mb.add_argument("compare", nargs="+", help="compare.json of scenes of one geometry")
    mb.add_argument("--plug-start", dest="plug_start", nargs="*",
                    help="compare.json of the same scenes started from a plug")
    mb.add_argument("--branches", nargs="+", required=True,
                    help="plugflow hydro branch --out files, one per closure and wall "
                         "condition, at the scenes' f and eps (e.g. --f F --eps EPS "
                         "--wall-spacing S --boundary kinetic --R-max X)")
    mb.add_argument("--out", required=True, help="JSON: MD points, MD border, branches")
    mb.add_argument("--plot", help="PNG")
    mb.add_argument("--json", action="store_true", help="print the borders")
    mb.set_defaults(func=cmd_md_branches)

    od = sub.add_parser("order", help="bond-orientational order across the channel against "
                                      "equilibrium hard disks")
    od.add_argument("trajectory", nargs="+", help="EDMD trajectories (steady channels)")
    od.add_argument("--t-start", dest="t_start", type=float, help="start of the averaging")
    od.add_argument("--box", type=float, nargs="*", help="area fractions of elastic boxes")
    od.add_argument("--box-N", dest="box_N", type=int, default=2000)
    od.add_argument("--out", required=True, help="JSON")
    od.add_argument("--plot", help="PNG")
    od.add_argument("--json", action="store_true")
    od.set_defaults(func=cmd_order)

    pl = sub.add_parser("plan", help="predicted CPU time and memory of a sweep, before it runs")
    pl.add_argument("config", help="config YAML (a preset is laid over config.yaml)")
    pl.add_argument("--cores", type=int, default=2, help="cores for the wall-time estimate")
    pl.add_argument("--max-cpu-hours", dest="max_cpu_hours", type=float,
                    help="refuse (exit 2) a sweep predicted to need more")
    pl.add_argument("--calibrate", action="store_true",
                    help="time the EDMD on this machine first (3 short runs, ~5 s), and "
                         "LAMMPS where the sweep runs it (2 short runs, ~6 s), and scale "
                         "their predictions by the speeds found (JSON key calibration)")
    pl.add_argument("--json", action="store_true")
    pl.set_defaults(func=cmd_plan)

    st = sub.add_parser("settings", help="an engine's run length and frame interval for a "
                                         "scene, and their predicted errors (docs/errors.md)")
    st.add_argument("scene", help="scene.json")
    st.add_argument("--engine", choices=("edmd", "lammps"), required=True)
    st.add_argument("--t-end", dest="t_end", type=float, required=True,
                    help="the configured run length")
    st.add_argument("--frame-interval", dest="frame_interval", type=float, required=True,
                    help="the configured time between frames (edmd.sample_interval, "
                         "lammps.dump_interval)")
    st.add_argument("--target", type=float, help="relative error to meet (accuracy.target); "
                                                 "absent: predict the configured run's errors")
    st.add_argument("--fixed-t-end", dest="fixed_t_end", action="store_true",
                    help="keep --t-end even with --target")
    st.add_argument("--fixed-frames", dest="fixed_frames", action="store_true",
                    help="keep --frame-interval even with --target")
    st.add_argument("--overlap", type=float, help="the configured LAMMPS peak overlap "
                                                  "(lammps.overlap; default 0.02)")
    st.add_argument("--fixed-overlap", dest="fixed_overlap", action="store_true",
                    help="keep --overlap even with --target")
    st.add_argument("--closure", default="enskog")
    st.add_argument("--boundary", default="auto")
    st.add_argument("--out", required=True, help="settings JSON")
    st.set_defaults(func=cmd_settings)

    s = sub.add_parser("summary", help="table of every compared run (HTML)")
    s.add_argument("compare", nargs="+", help="comparison JSON files")
    s.add_argument("--out", required=True)
    s.add_argument("--markdown", help="also write the comparison with every closure and wall "
                                      "condition, one table per run (Markdown)")
    s.add_argument("--fitted", help="the JSON of plugflow closure-table --profiles: add the "
                                    "fitted closure's rows (in sample) to its runs' tables")
    s.add_argument("--settings", nargs="*", help="settings.json of plugflow settings (beside "
                                                 "each compare.json): predicted errors against "
                                                 "reached")
    s.set_defaults(func=cmd_summary)
