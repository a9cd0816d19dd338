"""One reading path for every trajectory: MDAnalysis, for the EDMD's H5MD and LAMMPS dumps.

Frames come out as double-precision numpy arrays with y measured from the channel centre (the
readers put the lower box edge at y = 0; this module undoes that with the offset each engine
records). MDAnalysis stores coordinates in float32, so positions carry ~1e-7 relative
round-off (1e-5 d in a 100 d box), far below any bin width used here.

Example
-------
>>> path = "results/r~0.9/f~0.6/N~1155/LH~1.25/walls~rough/edmd/trajectory.h5"
>>> traj = open_trajectory(path)  # doctest: +SKIP
>>> for t, pos, vel in traj.frames(): ...  # doctest: +SKIP
"""

from __future__ import annotations

import json
import warnings
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np

from plugflow.io import read_json


class TrajectoryError(ValueError):
    """A trajectory that cannot be used: missing, truncated, irregular, or of unknown kind."""


#: the share of the machine's memory a trajectory may take when held (Trajectory.load)
MEMORY_FRACTION = 0.25


def memory_bytes(frames: int, N: int) -> int:
    """Bytes :meth:`Trajectory.load` holds: x, y, v_x, v_y in float32 per disk and frame."""
    return 16 * int(frames) * int(N)


def _fits(frames: int, N: int, max_fraction: float = MEMORY_FRACTION) -> bool:
    import os

    return memory_bytes(frames, N) <= max_fraction * (os.sysconf("SC_PAGE_SIZE")
                                                      * os.sysconf("SC_PHYS_PAGES"))


@dataclass
class Trajectory:
    path: Path
    engine: str          # "edmd" or "lammps"
    N: int
    L: float
    H: float             # wall-line distance
    walls: str
    y_offset: float      # y_centre = y_reader + y_offset
    times: np.ndarray
    scene: dict
    _universe: object = None
    _memory: tuple | None = None  # (positions, velocities) of every frame, as read (float32)

    @property
    def frame_interval(self) -> float:
        return float(self.times[1] - self.times[0]) if len(self.times) > 1 else float("nan")

    def frames(self, start: int = 0, stop: int | None = None, step: int = 1):
        """Yield (time, positions (N, 2), velocities (N, 2)) as float64, y from the centre."""
        if self._memory is not None:
            for j in range(len(self.times))[start:stop:step]:
                yield self._frame(j, self._memory[0][j], self._memory[1][j])
            return
        for j, (p, v) in self._stream(start, stop, step):
            yield self._frame(j, p, v)

    def _frame(self, j, p, v):
        """Frame j from the reader's arrays, in the same arithmetic read or held."""
        pos = p.astype(np.float64)
        vel = v.astype(np.float64)
        pos[:, 1] += self.y_offset
        pos[:, 0] %= self.L
        return float(self.times[j]), pos, vel

    def _stream(self, start=0, stop=None, step=1):
        """(frame index, (positions, velocities) in the reader's float32, x and y only)."""
        for ts in _read(self.path, self._universe.trajectory[start:stop:step]):
            yield ts.frame, (ts.positions[:, :2], ts.velocities[:, :2])

    def load(self, max_fraction: float = MEMORY_FRACTION) -> bool:
        """Read every frame once and keep it (float32, as read): later :meth:`frames` calls
        do not touch the file, and give the same arrays bit for bit. A trajectory larger
        than ``max_fraction`` of the machine's memory stays on disk (returns False)."""
        if self._memory is not None:
            return True
        if not _fits(len(self.times), self.N, max_fraction):
            return False
        pos = vel = None
        for j, (p, v) in self._stream():
            if pos is None:  # the reader's own precision (float32 in MDAnalysis)
                pos = np.empty((len(self.times),) + p.shape, dtype=p.dtype)
                vel = np.empty((len(self.times),) + v.shape, dtype=v.dtype)
            pos[j], vel[j] = p, v
        self._memory = (pos, vel)
        return True

    @property
    def in_memory(self) -> bool:
        return self._memory is not None

    def column_record(self, t_min: float = -np.inf):
        """The run's column sums between frames from ``t_min`` on (plugflow.columns; the
        EDMD records them every ``column_interval``): (times, count, ysum, central), each
        array frames x columns, or None where the file has none (LAMMPS, other writers, an
        EDMD run begun before the record existed) or its record does not reach back to
        ``t_min`` (a run resumed across that change)."""
        if self.engine != "edmd":
            return None
        try:
            with h5py.File(self.path, "r") as h5:
                obs = h5.get("observables")
                if obs is None or "columns_count" not in obs:
                    return None
                t = obs["columns_count/time"][()]
                keep = t >= t_min - 1e-9
                if not keep.any() or t[keep][0] > max(t_min, 0.0) + float(
                        obs.attrs.get("column_interval", np.inf)) + 1e-9:
                    return None
                sums = [obs[f"columns_{k}/value"][()][keep] for k in
                        ("count", "ysum", "central")]
        except (OSError, KeyError) as exc:
            raise TrajectoryError(f"{self.path}: its column record is unreadable ({exc})"
                                  ) from None
        if any(len(s) != int(keep.sum()) for s in sums):
            raise TrajectoryError(f"{self.path}: its column record is damaged (series of "
                                  "different lengths)")
        return (t[keep],) + tuple(sums)

    def __len__(self):
        return len(self.times)


def _check_times(path, times):
    if len(times) < 2:
        raise TrajectoryError(f"{path} holds {len(times)} frame(s): at least 2 are needed")
    d = np.diff(times)
    if np.any(d <= 0) or np.ptp(d) > 1e-6 * max(abs(d.mean()), 1e-300):
        bad = int(np.argmax(np.abs(d - np.median(d)) > 1e-6 * abs(np.median(d)))) + 1
        raise TrajectoryError(
            f"{path}: frames are not evenly spaced in time (interval {np.median(d):g} expected, "
            f"frame {bad} at t = {times[bad]:g}); the file is damaged or was cut")


#: file names MDAnalysis' LAMMPS dump reader is given by suffix (it guesses only .lammpsdump)
LAMMPS_DUMP_SUFFIXES = (".dump", ".lammpsdump", ".lammpstrj")


def _open_with_scene(path: Path, scene: dict, in_memory: bool, dt: float | None = None
                     ) -> Trajectory:
    """Any trajectory MDAnalysis reads with positions and velocities (H5MD from any writer,
    ...), the geometry taken from ``scene`` (a ``plugflow scene`` JSON: N, L, H, walls).

    y may be stored from the channel centre or from the lower wall line; which is read from
    the first frame (negative y: from the centre).
    """
    import MDAnalysis as mda

    try:
        N, L, H, walls = int(scene["N"]), float(scene["L"]), float(scene["H"]), scene["walls"]
    except (KeyError, TypeError, ValueError) as exc:
        raise TrajectoryError(f"the scene for {path} lacks {exc} (write it with plugflow "
                              "scene --out)") from None
    kw = {"format": "H5MD", "convert_units": False} if path.suffix in (".h5", ".h5md") else {}
    if path.suffix in LAMMPS_DUMP_SUFFIXES:
        # a dump's frames carry step numbers, not times: time = step * dt needs the time step
        if dt is None:
            raise TrajectoryError(f"{path}: a LAMMPS dump read without its .meta.json needs "
                                  "the run's time step (--dt) to turn steps into times")
        kw = {"format": "LAMMPSDUMP", "dt": float(dt)}
    u = mda.Universe.empty(N, trajectory=True)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            u.load_new(str(path), **kw)
    except Exception as exc:  # MDAnalysis raises several kinds on foreign or damaged files
        raise TrajectoryError(f"{path} cannot be read by MDAnalysis with {N} atoms: "
                              f"{exc}") from None
    ts = u.trajectory[0]
    if not ts.has_velocities:
        raise TrajectoryError(f"{path} has no velocities: the profiles need them (write the "
                              "trajectory with velocities, e.g. H5MD)")
    y = ts.positions[:, 1].copy()
    in_memory = in_memory and _fits(u.trajectory.n_frames, N)
    times, held = _times(path, u, None, in_memory)
    _check_times(path, times)
    if kw.get("format") == "LAMMPSDUMP":
        # the reader puts the box's lower y bound at 0; the channel is taken to lie in the
        # middle of the dump's box (as plugflow's own, whose box reaches 1 d past each wall)
        ylo, yhi = _dump_y_bounds(path)
        offset = -0.5 * (yhi - ylo)
    elif float(y.min()) < -1e-6:
        offset = 0.0
    elif float(y.max()) > 0.5 * H + 1e-6:
        offset = -0.5 * H
    else:
        raise TrajectoryError(f"{path}: cannot tell whether y is measured from the centre or "
                              "from the lower wall (every disk in the upper half)")
    return Trajectory(path, "md", N, L, H, walls, offset, times, dict(scene), u, held)


def _dump_y_bounds(path) -> tuple[float, float]:
    """The y bounds of a LAMMPS dump's first frame (its ``ITEM: BOX BOUNDS`` block), read from
    the text in double precision: MDAnalysis' ``ts.dimensions`` holds the box in float32, which
    would move y by ~4e-7 d from the native path's offset (the meta file's y_low)."""
    with open(path) as fh:
        for line in fh:
            if line.startswith("ITEM: BOX BOUNDS"):
                next(fh)
                lo, hi = (float(v) for v in next(fh).split()[:2])
                return lo, hi
    raise TrajectoryError(f"{path}: no ITEM: BOX BOUNDS in the dump")


def _times(path, u, idx, in_memory: bool):
    """The frame times of ``u`` in one pass over the file, and, if ``in_memory``, the frames'
    x, y and v_x, v_y (of the atoms ``idx``, or all) read in the same pass."""
    times, pos, vel = [], [], []
    sel = slice(None) if idx is None else idx
    for ts in _read(path, u.trajectory):
        times.append(ts.time)
        if in_memory:
            pos.append(ts.positions[sel, :2].copy())
            vel.append(ts.velocities[sel, :2].copy())
    times = np.array(times)
    return times, ((np.array(pos), np.array(vel)) if in_memory else None)


def open_trajectory(path, scene: dict | None = None, in_memory: bool = False,
                    dt: float | None = None) -> Trajectory:
    """Open an EDMD H5MD file or a LAMMPS dump (with its ``.meta.json``) through MDAnalysis.

    With ``scene`` (a scene JSON dict) any trajectory MDAnalysis reads with velocities is
    opened, its geometry taken from the scene (:func:`_open_with_scene`). With ``in_memory``
    the frames are read once and held (:meth:`Trajectory.load`; the readers that must pass
    over the file for its times read the frames in that same pass), unless they would take
    more than ``MEMORY_FRACTION`` of the machine's memory. ``dt``: the MD time step of a
    LAMMPS dump opened with ``scene`` (no meta file): its frames hold step numbers only.
    """
    import MDAnalysis as mda

    path = Path(path)
    if not path.is_file():
        raise TrajectoryError(f"trajectory {path} does not exist")
    if scene is not None:
        return _open_with_scene(path, scene, in_memory, dt)
    if path.suffix in (".h5", ".h5md"):
        try:
            with h5py.File(path, "r") as h5:
                par = h5["parameters"].attrs
                scene = json.loads(par["scene"])
                L, H = float(par["L"]), float(par["H"])
                N = h5["particles/all/position/value"].shape[1]
                times = h5["particles/all/position/time"][()]
                n_vel = h5["particles/all/velocity/value"].shape[0]
        except (OSError, KeyError) as exc:
            raise TrajectoryError(f"{path} is not a complete plugflow H5MD trajectory "
                                  f"(truncated or not H5MD): {exc}") from None
        if n_vel != len(times):
            raise TrajectoryError(f"{path} is truncated: {len(times)} position frames but "
                                  f"{n_vel} velocity frames")
        _check_times(path, times)
        u = mda.Universe.empty(N, trajectory=True)
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                u.load_new(str(path), format="H5MD", convert_units=False)
        except (OSError, KeyError, ValueError) as exc:  # the reader reads frame 0 at once
            raise TrajectoryError(f"{path}: frame 0 cannot be read (damaged file?): {exc}"
                                  ) from None
        traj = Trajectory(path, "edmd", N, L, H, scene["walls"], -0.5 * H, times, scene, u)
        if in_memory:
            traj.load()
        return traj
    meta_path = path.with_name(path.name + ".meta.json")
    if not meta_path.is_file():
        raise TrajectoryError(f"{path}: unknown trajectory kind (no {meta_path.name} beside a "
                              "LAMMPS dump, and not an .h5 H5MD file)")
    meta = read_json(meta_path, "LAMMPS run meta", needs=("N", "L", "H", "walls", "y_low",
                                                          "derived"))
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            # the reader computes time = step * dt, with dt the MD time step
            u = mda.Universe(str(path), format="LAMMPSDUMP", dt=meta["derived"]["dt"])
            flowing = u.atoms[u.atoms.types == "1"]
            if len(flowing) != meta["N"]:
                raise TrajectoryError(f"{path}: {len(flowing)} flowing atoms, expected "
                                      f"{meta['N']}")
            in_memory = in_memory and _fits(u.trajectory.n_frames, meta["N"])
            times, held = _times(path, u, flowing.indices, in_memory)
    except TrajectoryError:
        raise
    except Exception as exc:  # MDAnalysis raises several kinds on damaged dumps
        raise TrajectoryError(f"{path} cannot be read as a LAMMPS dump (truncated?): "
                              f"{exc}") from None
    # a run extended from its restart writes the seam frame twice: keep the first
    keep = np.concatenate([[0], np.nonzero(np.diff(times) > 0)[0] + 1])
    _check_times(path, times[keep])
    return _LammpsTrajectory(path, "lammps", meta["N"], meta["L"], meta["H"], meta["walls"],
                             meta["y_low"], times[keep], meta, u,
                             None if held is None else (held[0][keep], held[1][keep]),
                             indices=flowing.indices, frame_index=keep)


def _read(path, steps):
    """Yield the timesteps of ``steps`` (an iterator over an MDAnalysis trajectory); a frame
    that cannot be read (damaged data past a good header) becomes a :class:`TrajectoryError`
    that names the file, not the reader's bare message."""
    it = iter(steps)
    k = 0
    while True:
        try:
            ts = next(it)
        except StopIteration:
            return
        except (OSError, ValueError, EOFError, RuntimeError) as exc:
            raise TrajectoryError(f"{path}: frame {k} cannot be read (damaged file?): {exc}"
                                  ) from None
        k += 1
        yield ts


class _LammpsTrajectory(Trajectory):
    def __init__(self, *args, indices, frame_index):
        super().__init__(*args)
        self._idx = indices
        self._frames = frame_index

    def _stream(self, start=0, stop=None, step=1):
        js = range(len(self._frames))[start:stop:step]
        steps = (self._universe.trajectory[int(self._frames[j])] for j in js)
        for j, ts in zip(js, _read(self.path, steps), strict=True):
            yield j, (ts.positions[self._idx, :2], ts.velocities[self._idx, :2])
