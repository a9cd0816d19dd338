"""Scene runner: a channel (or box) from a scene file to an H5MD trajectory, resumable.

Scene file keys (YAML): ``N``, ``f``, ``L_over_H``, ``r``, ``gravity``, ``walls`` (``rough`` |
``bounce-back`` | ``periodic``), ``t_end``, ``sample_interval``, ``seed``, ``tc``; optional
``checkpoint_interval`` (default t_end/10), ``start`` (``random``, ``hydro`` or
``hydro-wave``: then ``run_scene(..., profile=...)`` gives the initial density, velocity and
temperature profiles; ``hydro-wave`` displaces them across the channel by
``wave_amplitude`` sin(2 pi x / L), an S-shaped plug, key ``wave_amplitude`` in d, default
H/10, only with that start), ``plug_angle`` (degrees, -30 to 30, with a profile start
only: the placement's lattice, and so the plug's crystal, turned by that angle from rows
along x, :func:`plugflow.placement.initial_state`), ``column_interval`` (time between the
column sums of the wave tests in a channel, default :data:`plugflow.columns.COLUMN_INTERVAL`
or ``sample_interval`` if shorter). Both keys stay out of a scene that does not set them.

Output ``RUN.h5`` is H5MD 1.1 (MDAnalysis reads it with ``convert_units=False``):
``/particles/all/{position,velocity}`` (frames, N, 3) with z = 0, ``box/edges`` = (L, H, 1);
positions are box coordinates: x in [0, L), y + H/2 in [0, H] (so y = 0 is the lower wall
line). ``/observables/*`` hold time series over each sample interval: temperature,
pressure, pair and wall collisions, events per second, mean velocity; in a channel also
``columns_count``, ``columns_ysum``, ``columns_central`` (``plugflow.columns``: per column of
L/64 along x the disks, the sum of their y from the centre and those with |y| < H/4), every
``column_interval``: the waves' record between frames, a few kB per time unit.
``/parameters`` holds the scene, and the summary (``summary`` attribute, JSON) is written
when the run completes.

While running, the trajectory is ``RUN.h5.part`` and the state is checkpointed to
``RUN.ckpt.h5`` every ``checkpoint_interval``; a rerun of the same command resumes from the
checkpoint and ends in the same state, bit for bit, as an uninterrupted run. Only a complete
run is renamed to ``RUN.h5``.
"""

from __future__ import annotations

import contextlib
import gc
import json
import math
import os
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import yaml

from plugflow import __version__
from plugflow.columns import NCOL, column_interval, column_sums
from plugflow.io import DiskFullError, disk_full_errno
from plugflow.placement import MAX_PLUG_ANGLE
from plugflow.scene import Scene, SceneError
from plugflow.walls import names as wall_names

from .sim import (
    EDMDError,
    Simulation,
    events_per_collision,
    kinetic_temperature,
    load_checkpoint,
    save_checkpoint,
)

REQUIRED = ("N", "f", "L_over_H", "r", "gravity", "walls", "t_end", "sample_interval", "seed",
            "tc")
OPTIONAL = {"checkpoint_interval": None, "start": "random", "wave_amplitude": None,
            "column_interval": None, "plug_angle": None}
#: column sums recorded per sample (the time series of the wave tests)
COLUMN_OBSERVABLES = ("columns_count", "columns_ysum", "columns_central")
#: starts that need a hydro profile (``plugflow edmd run --profile``)
PROFILE_STARTS = ("hydro", "hydro-wave")
#: a run whose TC guard made more than this fraction of its pair collisions elastic says so
#: (JSON "warnings" and stderr). Measured at tc = 1e-4: the default scenes 0.6-1.8 %, the
#: Fig. 1 channel (N = 6480) 4.5 %, all with profiles within 1 % of tc = 1e-5 where the
#: accuracy study resolves them (docs/speed_accuracy.md); a wider plug channel (N = 4620,
#: f = 0.6) 15 %, r = 0.3 29 %. Most such collisions are slow ones inside the plug, so the
#: fraction overstates the dissipation lost; the check is a smaller tc.
TC_WARN_FRACTION = 0.10


def load_scene(source) -> dict:
    """Read and check a scene (a path to YAML, or a dict); raise EDMDError naming the key."""
    if isinstance(source, (str, os.PathLike)):
        path = Path(source)
        if not path.is_file():
            raise EDMDError(f"scene file {path} does not exist")
        try:
            scene = yaml.safe_load(path.read_text(encoding="utf-8"))
        except UnicodeDecodeError as exc:
            raise EDMDError(f"scene file {path} is not a text file (byte {exc.start} is not "
                            "UTF-8)") from None
        except yaml.YAMLError as exc:
            mark = getattr(exc, "problem_mark", None)
            where = f" at line {mark.line + 1}" if mark else ""
            raise EDMDError(f"scene file {path} is not valid YAML{where}") from None
        try:
            return _checked_scene(scene)
        except EDMDError as exc:
            raise EDMDError(f"scene file {path}: {exc}") from None
    return _checked_scene(dict(source))


def _checked_scene(scene) -> dict:
    if not isinstance(scene, dict):
        raise EDMDError("a scene must be a mapping of keys to values")
    missing = [k for k in REQUIRED if k not in scene]
    unknown = [k for k in scene if k not in REQUIRED and k not in OPTIONAL]
    if missing:
        raise EDMDError(f"scene is missing key(s): {', '.join(missing)}")
    if unknown:
        raise EDMDError(f"scene has unknown key(s): {', '.join(unknown)}; allowed: "
                        f"{', '.join(REQUIRED + tuple(OPTIONAL))}")
    out = {k: scene.get(k, OPTIONAL.get(k)) for k in REQUIRED + tuple(OPTIONAL)}
    for k in ("N", "seed"):
        try:
            whole = not isinstance(out[k], bool) and float(out[k]).is_integer()
        except (TypeError, ValueError, OverflowError):
            whole = False
        if not whole:
            raise EDMDError(f"{k} = {out[k]!r} must be a whole number")
    try:
        out["N"] = int(out["N"])
        for k in ("f", "L_over_H", "r", "gravity", "t_end", "sample_interval", "tc"):
            out[k] = float(out[k])
        out["seed"] = int(out["seed"])
    except (TypeError, ValueError, OverflowError) as exc:
        raise EDMDError(f"scene value has the wrong type: {exc}") from None
    bad = [k for k in ("f", "L_over_H", "r", "gravity", "t_end", "sample_interval", "tc")
           if not math.isfinite(out[k])]
    if bad:
        raise EDMDError(f"scene value(s) not finite: {', '.join(f'{k} = {out[k]}' for k in bad)}")
    if out["walls"] not in wall_names("edmd"):
        raise EDMDError(f"walls = {out['walls']!r}: choose {', '.join(wall_names('edmd'))}")
    for k, lo in (("t_end", 0.0), ("sample_interval", 0.0)):
        if not out[k] > lo:
            raise EDMDError(f"{k} = {out[k]} must be positive")
    if out["sample_interval"] > out["t_end"]:
        raise EDMDError(f"sample_interval = {out['sample_interval']} exceeds t_end = "
                        f"{out['t_end']}")
    if not (out["gravity"] >= 0 and math.isfinite(out["gravity"])):
        raise EDMDError(f"gravity = {out['gravity']} must be >= 0 (it points along +x)")
    if not out["tc"] >= 0:
        raise EDMDError(f"tc = {out['tc']} must be >= 0")
    if out["checkpoint_interval"] is None:
        out["checkpoint_interval"] = out["t_end"] / 10
    out["checkpoint_interval"] = float(out["checkpoint_interval"])
    if not (out["checkpoint_interval"] > 0 and math.isfinite(out["checkpoint_interval"])):
        raise EDMDError("checkpoint_interval must be positive and finite")
    if out["start"] not in ("random",) + PROFILE_STARTS:
        raise EDMDError(f"start = {out['start']!r}: choose random, hydro or hydro-wave")
    try:
        geo = geometry(out)
    except SceneError as exc:
        raise EDMDError(str(exc)) from None
    amp = out.pop("wave_amplitude")  # a key of hydro-wave scenes only (others stay as they were)
    if out["start"] == "hydro-wave":
        try:
            amp = 0.1 * geo.H if amp is None else float(amp)
        except (TypeError, ValueError):
            raise EDMDError(f"wave_amplitude = {amp!r} must be a number") from None
        if not (math.isfinite(amp) and 0 <= amp < 0.5 * geo.H):
            raise EDMDError(f"wave_amplitude = {amp} must be >= 0 and below H/2 = "
                            f"{0.5 * geo.H:.4g}")
        out["wave_amplitude"] = amp
    elif amp is not None:
        raise EDMDError(f"wave_amplitude = {amp!r} is for start: hydro-wave only "
                        f"(start = {out['start']!r})")
    ci = out.pop("column_interval")  # kept only where set (other scenes stay as they were)
    if ci is not None:
        try:
            ci = float(ci)
        except (TypeError, ValueError):
            raise EDMDError(f"column_interval = {ci!r} must be a number") from None
        if not (math.isfinite(ci) and 0 < ci <= out["sample_interval"]):
            raise EDMDError(f"column_interval = {ci} must be positive and at most "
                            f"sample_interval = {out['sample_interval']:g}")
        if out["walls"] == "periodic":
            raise EDMDError("column_interval is for channels (walls = periodic has no "
                            "column sums)")
        out["column_interval"] = ci
    angle = out.pop("plug_angle")  # kept only where set (other scenes stay as they were)
    if angle is not None:
        if out["start"] not in PROFILE_STARTS:
            raise EDMDError(f"plug_angle = {angle!r} is for the profile starts (hydro, "
                            f"hydro-wave) only (start = {out['start']!r})")
        try:
            angle = float(angle)
        except (TypeError, ValueError):
            raise EDMDError(f"plug_angle = {angle!r} must be a number (degrees)") from None
        if not (math.isfinite(angle) and abs(angle) <= MAX_PLUG_ANGLE):
            raise EDMDError(f"plug_angle = {angle} must be between -{MAX_PLUG_ANGLE:g} and "
                            f"{MAX_PLUG_ANGLE:g} degrees (a triangular lattice repeats every "
                            "60)")
        if out["walls"] == "periodic":
            raise EDMDError("plug_angle is for channels (walls = periodic has no plug)")
        out["plug_angle"] = angle
    return out


def geometry(scene: dict) -> Scene:
    return Scene(r=scene["r"], f=scene["f"], N=scene["N"], L_over_H=scene["L_over_H"],
                 walls=scene["walls"])


# --------------------------------------------------------------------------------------------
# H5MD
# --------------------------------------------------------------------------------------------
OBSERVABLES = ("temperature", "pressure", "pair_collisions", "wall_collisions",
               "events_per_second", "collisions_per_second", "mean_vx", "kinetic_energy",
               "tc_elastic")
#: per-bin accumulators across y (cumulative since t = 0, one slab per d), per frame
BIN_OBSERVABLES = tuple(f"bins_{k}" for k in ("flux_xy", "flux_yy", "dissipation",
                                              "collisions"))


def _create_h5md(path, scene, L, H, N):
    with h5py.File(path, "w") as h5:
        h = h5.create_group("h5md")
        h.attrs["version"] = np.array([1, 1])
        h.create_group("author").attrs["name"] = "plugflow"
        c = h.create_group("creator")
        c.attrs["name"] = "plugflow-edmd"
        c.attrs["version"] = __version__
        p = h5.create_group("particles/all")
        box = p.create_group("box")
        box.attrs["dimension"] = 3
        box.attrs["boundary"] = np.array([b"periodic", b"periodic" if scene["walls"] ==
                                          "periodic" else b"none", b"none"])
        for name in ("edges", "position", "velocity"):
            g = (box if name == "edges" else p).create_group(name)
            shape = (0, 3) if name == "edges" else (0, N, 3)
            g.create_dataset("value", shape=shape, maxshape=(None,) + shape[1:],
                             dtype="f8", chunks=(1,) + shape[1:])
            g.create_dataset("step", shape=(0,), maxshape=(None,), dtype="i8")
            g.create_dataset("time", shape=(0,), maxshape=(None,), dtype="f8")
        p["position"].attrs["unit"] = "d"
        p["velocity"].attrs["unit"] = "d sqrt(g/d)"
        obs = h5.create_group("observables")
        nbin = n_bins(scene, H)
        for name in OBSERVABLES + (BIN_OBSERVABLES if nbin else ()):
            g = obs.create_group(name)
            shape = (0, nbin) if name.startswith("bins_") else (0,)
            g.create_dataset("value", shape=shape, maxshape=(None,) + shape[1:], dtype="f8")
            g.create_dataset("step", shape=(0,), maxshape=(None,), dtype="i8")
            g.create_dataset("time", shape=(0,), maxshape=(None,), dtype="f8")
        if column_interval(scene):
            for name in COLUMN_OBSERVABLES:
                g = obs.create_group(name)
                g.create_dataset("value", shape=(0, NCOL), maxshape=(None, NCOL), dtype="f8",
                                 chunks=(32, NCOL))
                g.create_dataset("step", shape=(0,), maxshape=(None,), dtype="i8",
                                 chunks=(256,))
                g.create_dataset("time", shape=(0,), maxshape=(None,), dtype="f8",
                                 chunks=(256,))
            obs.attrs["columns"] = NCOL
            obs.attrs["columns_note"] = ("columns_*: per column of L/ncol along x, the disks, "
                                         "the sum of their y from the centre, those with "
                                         "|y| < H/4 (plugflow.columns), every column_interval")
            obs.attrs["column_interval"] = column_interval(scene)
        if nbin:
            obs.attrs["bins"] = nbin
            obs.attrs["bins_note"] = ("bins_*: sums since t = 0 over nbin slabs of [-H/2, H/2]; "
                                      "flux_*: collisional momentum flux across y times the "
                                      "slab height (divide by L h dt for the stress)")
        par = h5.create_group("parameters")
        par.attrs["scene"] = json.dumps(scene, sort_keys=True)
        par.attrs["L"] = L
        par.attrs["H"] = H
        par.attrs["y_origin"] = "y_box = y + H/2: the lower wall line is y_box = 0"


def n_bins(scene, H) -> int:
    """One accumulator slab per d across channels; none in periodic boxes."""
    return 0 if scene["walls"] == "periodic" else max(1, int(round(H)))


def _append(group, step, t, value):
    _append_rows(group, [step], [t], np.asarray(value)[None])


def _append_rows(group, steps, times, values):
    """Append rows to an H5MD time series (its ``value``, ``step`` and ``time``)."""
    n, m = group["value"].shape[0], len(steps)
    for name, v in (("value", values), ("step", steps), ("time", times)):
        ds = group[name]
        ds.resize(n + m, axis=0)
        ds[n:] = v


def _truncate(path, t_max):
    """Drop frames and observables after t_max (a resumed run rewrites them)."""
    with h5py.File(path, "a") as h5:
        groups = [h5["particles/all/position"], h5["particles/all/velocity"],
                  h5["particles/all/box/edges"]] + [h5["observables"][k]
                                                    for k in h5["observables"]]
        for g in groups:
            keep = int(np.searchsorted(g["time"][()], t_max, side="right"))
            for name in ("value", "step", "time"):
                g[name].resize(keep, axis=0)


# --------------------------------------------------------------------------------------------
# the run
# --------------------------------------------------------------------------------------------
def _fmt_eta(seconds):
    if not math.isfinite(seconds):
        return "--:--:--"
    s = int(seconds)
    return f"{s // 3600:02d}:{s % 3600 // 60:02d}:{s % 60:02d}"


class _Abort(Exception):
    """Raised by the test hook ``abort_after_checkpoints`` to simulate a crash."""


def run_scene(scene, out, progress: bool = True, resume: bool = True, force: bool = False,
              profile=None, abort_after_checkpoints: int | None = None) -> dict:
    """Run ``scene`` (dict or YAML path) and write the trajectory ``out``; return the summary.

    ``profile``: (y, n, u, T) in MD units for ``start: hydro``. ``force``: overwrite an
    existing complete ``out``. ``abort_after_checkpoints`` is a test hook (simulated crash).
    """
    scene = load_scene(scene)
    out = Path(out)
    part = out.with_name(out.name + ".part")
    ckpt = out.with_name(out.stem + ".ckpt.h5")
    with _disk_full_is_one_error(part, ckpt):
        return _run_scene(scene, out, part, ckpt, progress, resume, force, profile,
                          abort_after_checkpoints)


#: interval counters a run starts from (a resumed one adds its checkpoint's)
NO_STATS = {"pair_collisions": 0.0, "wall_collisions": 0.0, "events": 0.0, "tc_elastic": 0.0,
            "cell_crossings": 0.0, "cell_crossings_y": 0.0, "stale": 0.0}


def _frame_observables(pos, vel, H, walls) -> dict:
    """The observables of one frame's state: mean v_x, kinetic energy, temperature."""
    return {"mean_vx": float(vel[:, 0].mean()),
            "kinetic_energy": 0.5 * float(np.sum(vel * vel)),
            "temperature": kinetic_temperature(pos[:, 1], vel, H,
                                               None if walls == "periodic" else 1.0)}


def _resume(out, part, ckpt, key, force, progress):
    """(simulation, counters, bin sums) of the run continued from its checkpoint, or None:
    no checkpoint, or a damaged or stale one (said on stderr and removed; a stale one without
    ``force`` is an error)."""
    if not (ckpt.exists() and part.exists()):
        return None
    try:
        sim, attrs = load_checkpoint(ckpt)
        stale = attrs.get("scene") != key
    except (OSError, KeyError, ValueError, EDMDError) as exc:
        # truncated or corrupt (a kill while writing, a full disk): start again, say so
        print(f"edmd: checkpoint {ckpt} is damaged ({exc}); starting {out.name} afresh",
              file=sys.stderr)
        ckpt.unlink()
        return None
    if stale:
        if not force:
            raise EDMDError(f"checkpoint {ckpt} belongs to a different scene; rerun with "
                            f"--force to discard it (and {part}) and start afresh")
        print(f"edmd: checkpoint {ckpt} is of another scene; --force: starting afresh",
              file=sys.stderr)
        ckpt.unlink()
        return None
    try:
        _truncate(part, sim.report_time)
    except (OSError, KeyError, ValueError) as exc:
        print(f"edmd: {part} is damaged ({exc}); starting {out.name} afresh", file=sys.stderr)
        ckpt.unlink()
        return None
    base_stats = {k: float(attrs["stats"].get(k, 0.0)) + float(attrs.get(f"base_{k}", 0.0))
                  for k in NO_STATS}
    if progress:
        print(f"edmd: resuming {out.name} from t = {sim.report_time:g}", file=sys.stderr)
    return sim, base_stats, attrs["bins"]


def _start(scene, part, L, H, N, profile):
    """A new run: its simulation, and the trajectory file with frame 0 written."""
    sim = Simulation.random(N, L, H, scene["r"], scene["gravity"], scene["walls"],
                            scene["tc"], seed=scene["seed"], profile=profile,
                            wave_amplitude=scene.get("wave_amplitude", 0.0),
                            plug_angle=scene.get("plug_angle", 0.0))
    _create_h5md(part, scene, L, H, N)
    with h5py.File(part, "a") as h5:
        _write_frame(h5, sim, 0, sim.report_time)
        # observables are per frame (MDAnalysis reads them by frame index); at t = 0 the
        # interval quantities are undefined
        pos, vel = sim.state()
        first = dict.fromkeys(OBSERVABLES, float("nan"))
        first.update(pair_collisions=0.0, wall_collisions=0.0, tc_elastic=0.0,
                     **_frame_observables(pos, vel, H, scene["walls"]))
        nb0 = n_bins(scene, H)
        if nb0:
            first.update({name: np.zeros(nb0) for name in BIN_OBSERVABLES})
        for name, v in first.items():
            _append(h5["observables"][name], 0, sim.report_time, v)
    return sim


def _run_scene(scene, out, part, ckpt, progress, resume, force, profile,
               abort_after_checkpoints):
    if out.exists() and not force:
        raise EDMDError(f"{out} exists (a completed run); use --force to overwrite it")
    if scene["start"] in PROFILE_STARTS and profile is None:
        raise EDMDError(f"start: {scene['start']} needs a hydro profile (plugflow edmd run "
                        "--profile FILE)")
    geo = geometry(scene)
    L, H, N = geo.L, geo.H, scene["N"]
    key = json.dumps(scene, sort_keys=True)
    resumed = _resume(out, part, ckpt, key, force, progress) if resume else None
    if resumed is not None:
        sim, base_stats, base_bins = resumed
    else:
        sim, base_stats, base_bins = _start(scene, part, L, H, N, profile), dict(NO_STATS), {}

    nbin = n_bins(scene, H)
    if nbin:
        sim.enable_bins(nbin)  # restarts at 0; a resumed run adds the checkpoint's sums
    dt_s, dt_c, t_end = scene["sample_interval"], scene["checkpoint_interval"], scene["t_end"]
    n_samples = int(round(t_end / dt_s))
    k = k0 = int(math.floor(sim.report_time / dt_s + 1e-9))
    next_ck = (math.floor(sim.report_time / dt_c + 1e-9) + 1) * dt_c
    prev = sim.stats()
    prev_t, prev_wall = sim.report_time, time.perf_counter()
    t_start_wall, last_print, ck_done = time.perf_counter(), 0.0, 0
    h5 = h5py.File(part, "a")
    # the column sums between frames (a trajectory begun before they existed goes on without)
    cols = _Columns(h5, sim, L, H, column_interval(scene)) if (
        COLUMN_OBSERVABLES[0] in h5["observables"]) else None
    advance = cols.advance if cols else (lambda t: sim.run(t_end=t))
    try:
        while k < n_samples:
            t_sample = (k + 1) * dt_s
            while next_ck < t_sample - 1e-12:  # checkpoints between samples
                advance(next_ck)
                if cols:
                    cols.write()
                _checkpoint(sim, ckpt, key, base_stats, h5, base_bins)
                next_ck += dt_c
            advance(t_sample)
            if cols:
                cols.write()
            k += 1
            now = time.perf_counter()
            cur = sim.stats()
            d = {name: cur[name] - prev[name] for name in cur}
            dt = sim.report_time - prev_t
            pos, vel = sim.state()
            frame = _frame_observables(pos, vel, H, scene["walls"])
            T = frame["temperature"]
            obs = {
                **frame,
                "pressure": sim.pressure(d, T, dt),
                "pair_collisions": base_stats["pair_collisions"] + cur["pair_collisions"],
                "wall_collisions": base_stats["wall_collisions"] + cur["wall_collisions"],
                "events_per_second": d["events"] / max(now - prev_wall, 1e-12),
                "collisions_per_second": d["pair_collisions"] / max(now - prev_wall, 1e-12),
                "tc_elastic": base_stats["tc_elastic"] + cur["tc_elastic"],
            }
            if nbin:
                for name, v in sim.bins().items():
                    obs[f"bins_{name}"] = base_bins.get(name, 0.0) + v
            for name, v in obs.items():
                _append(h5["observables"][name], k, t_sample, v)
            _write_frame(h5, sim, k, t_sample, pos, vel)
            prev, prev_t, prev_wall = cur, sim.report_time, now
            if abs(t_sample - next_ck) < 1e-9 * max(1.0, t_sample):
                _checkpoint(sim, ckpt, key, base_stats, h5, base_bins)
                prev = sim.stats()
                next_ck += dt_c
                ck_done += 1
                if abort_after_checkpoints is not None and ck_done >= abort_after_checkpoints:
                    raise _Abort(f"aborted after {ck_done} checkpoint(s)")
            if progress and (now - last_print > 2.0 or k == n_samples):
                last_print = now
                el = now - t_start_wall
                frac = sim.report_time / t_end
                eta = el / max(k - k0, 1) * (n_samples - k)
                print(f"edmd: t = {sim.report_time:.4g}/{t_end:g} ({100 * frac:5.1f} %)  "
                      f"{obs['collisions_per_second']:.3g} coll/s  "
                      f"{obs['events_per_second']:.3g} events/s  T = {T:.4g}  "
                      f"ETA {_fmt_eta(eta)}", file=sys.stderr)
        summary = _summary(h5, sim, scene, geo, base_stats)
        h5["parameters"].attrs["summary"] = json.dumps(summary, sort_keys=True)
    except BaseException:
        h5.close()
        raise
    h5.close()
    os.replace(part, out)
    if ckpt.exists():
        ckpt.unlink()
    return summary


@contextlib.contextmanager
def _disk_full_is_one_error(part: Path, ckpt: Path):
    """Turn a write that found no space into one :class:`~plugflow.io.DiskFullError` that
    says what a rerun does (the checkpoint is written atomically, so it is the last complete
    one; a trajectory HDF5 failed to flush is usually unreadable, and the rerun then starts
    afresh: :func:`run_scene` checks both).

    HDF5 cannot flush a file whose writes fail, and h5py then reports the failed write once
    for every object it releases (a traceback through ``sys.excepthook`` and another through
    ``sys.unraisablehook``, from ``ObjectID.__dealloc__``; hundreds of them): while the run
    lasts, those reports, and only those, are dropped; the error says it once.
    """
    unraisable_hook, excepthook = sys.unraisablehook, sys.excepthook

    def failed_write(exc):
        return disk_full_errno(exc) or "file write failed" in str(exc)

    def drop_unraisable(unraisable):
        if not failed_write(unraisable.exc_value):
            unraisable_hook(unraisable)

    def drop_except(kind, value, tb):
        if not failed_write(value):
            excepthook(kind, value, tb)

    sys.unraisablehook, sys.excepthook = drop_unraisable, drop_except
    try:
        yield
    except BaseException as exc:
        code = disk_full_errno(exc)
        if not code:
            raise
        gc.collect()  # release h5py's objects of the failed file while the filter is on
        kept = (f"free space and rerun: it resumes from the last checkpoint ({ckpt.name}) if "
                f"HDF5 left the partial trajectory readable, else starts afresh (and says so)"
                if ckpt.exists() else "free space and rerun (it starts afresh)")
        raise DiskFullError(code, f"{os.strerror(code)} while writing the run {part}; "
                                  f"{kept}") from None
    finally:
        sys.unraisablehook, sys.excepthook = unraisable_hook, excepthook


class _Columns:
    """The column sums of a run at every multiple of ``interval``, held until :meth:`write`
    (at each frame and before each checkpoint, so a resumed run's record has no gap)."""

    def __init__(self, h5, sim, L, H, interval):
        self.h5, self.sim, self.L, self.H, self.interval = h5, sim, L, H, interval
        self.j = int(math.floor(sim.report_time / interval + 1e-9))
        self.rows = []

    def advance(self, t):
        """Run to t, taking the sums at each sample time on the way (the stops do not change
        the trajectory: a stop only reports the state, tests/test_edmd_run.py)."""
        while True:
            ts = (self.j + 1) * self.interval
            if ts > t + 1e-9 * max(1.0, t):
                break
            ts = min(ts, t)
            self.sim.run(t_end=ts)
            self.j += 1
            pos, _ = self.sim.state()
            self.rows.append((self.j, ts, column_sums(pos, self.L, self.H)))
        self.sim.run(t_end=t)

    def write(self):
        if not self.rows:
            return
        steps = [r[0] for r in self.rows]
        times = [r[1] for r in self.rows]
        for i, name in enumerate(COLUMN_OBSERVABLES):
            _append_rows(self.h5["observables"][name], steps, times,
                         np.array([r[2][i] for r in self.rows]))
        self.rows = []


def _write_frame(h5, sim, step, t, pos=None, vel=None):
    if pos is None:
        pos, vel = sim.state()
    p3 = np.zeros((sim.N, 3))
    p3[:, 0] = pos[:, 0]
    p3[:, 1] = pos[:, 1] + 0.5 * sim.H
    v3 = np.zeros((sim.N, 3))
    v3[:, :2] = vel
    parts = h5["particles/all"]
    _append(parts["position"], step, t, p3)
    _append(parts["velocity"], step, t, v3)
    _append(parts["box/edges"], step, t, np.array([sim.L, sim.H, 1.0]))


def _checkpoint(sim, ckpt, key, base_stats, h5, base_bins=None):
    h5.flush()
    extra = {"scene": key}
    extra.update({f"base_{k}": v for k, v in base_stats.items()})
    save_checkpoint(sim, ckpt, extra=extra, base_bins=base_bins)


def _summary(h5, sim, scene, geo, base_stats) -> dict:
    obs = h5["observables"]
    t = obs["temperature/time"][()]
    half = (t > 0.5 * scene["t_end"] + 1e-12) & (t > 0)
    if not np.any(half):
        half = t > 0
    pair = obs["pair_collisions/value"][()]
    st = sim.stats()
    total_pairs = base_stats["pair_collisions"] + st["pair_collisions"]
    total_events = base_stats["events"] + st["events"]
    tc_frac = float((base_stats["tc_elastic"] + st["tc_elastic"]) / max(total_pairs, 1))
    whole = {k: base_stats[k] + st[k] for k in NO_STATS}
    warnings = []
    if tc_frac > TC_WARN_FRACTION:
        warnings.append(f"{100 * tc_frac:.3g} % of the collisions were made elastic by the TC "
                        f"guard (tc = {scene['tc']:g}): the flow may dissipate less than r = "
                        f"{scene['r']:g} says; check with a smaller tc (docs/speed_accuracy.md)")
    return {
        "warnings": warnings,
        "pressure": float(np.mean(obs["pressure/value"][()][half])),
        "temperature": float(np.mean(obs["temperature/value"][()][half])),
        "number_density": scene["N"] / sim.area,
        "collisions": int(pair[-1]) if len(pair) else 0,
        "collisions_per_second": float(total_pairs / max(sim.cpu_time, 1e-12)),
        "events_per_second": float(total_events / max(sim.cpu_time, 1e-12)),
        "tc": scene["tc"],
        "tc_elastic_fraction": tc_frac,
        "events_per_collision": events_per_collision(whole),
        "min_gap": float(sim.min_gap()),
        "t_end": scene["t_end"],
        "cpu_seconds": float(sim.cpu_time),
        "H": geo.H,
        "L": geo.L,
        "walls": scene["walls"],
        "averaged_over": [float(t[half][0]), float(t[half][-1])],
    }
