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


class TrajectoryError(ValueError):
    """A trajectory that cannot be used: missing, truncated, irregular, or of unknown kind."""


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

    @property
    def frame_interval(self) -> float:
        return float(self.times[1] - self.times[0]) if len(self.times) > 1 else float("nan")

    def frames(self, start: int = 0, stop: int | None = None, step: int = 1):
        """Yield (time, positions (N, 2), velocities (N, 2)) as float64, y from the centre."""
        u = self._universe
        for ts in _read(self.path, u.trajectory[start:stop:step]):
            pos = ts.positions[:, :2].astype(np.float64)
            vel = ts.velocities[:, :2].astype(np.float64)
            pos[:, 1] += self.y_offset
            pos[:, 0] %= self.L
            yield float(self.times[ts.frame]), pos, vel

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


def _open_with_scene(path: Path, scene: dict) -> Trajectory:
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
    times = np.array([t.time for t in u.trajectory])
    _check_times(path, times)
    y = ts.positions[:, 1]
    if float(y.min()) < -1e-6:
        offset = 0.0
    elif float(y.max()) > 0.5 * H + 1e-6:
        offset = -0.5 * H
    else:
        raise TrajectoryError(f"{path}: cannot tell whether y is measured from the centre or "
                              "from the lower wall (every disk in the upper half)")
    return Trajectory(path, "md", N, L, H, walls, offset, times, dict(scene), u)


def open_trajectory(path, scene: dict | None = None) -> Trajectory:
    """Open an EDMD H5MD file or a LAMMPS dump (with its ``.meta.json``) through MDAnalysis.

    With ``scene`` (a scene JSON dict) any trajectory MDAnalysis reads with velocities is
    opened, its geometry taken from the scene (:func:`_open_with_scene`).
    """
    import MDAnalysis as mda

    path = Path(path)
    if not path.is_file():
        raise TrajectoryError(f"trajectory {path} does not exist")
    if scene is not None:
        return _open_with_scene(path, scene)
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
        return Trajectory(path, "edmd", N, L, H, scene["walls"], -0.5 * H, times, scene, u)
    meta_path = path.with_name(path.name + ".meta.json")
    if not meta_path.is_file():
        raise TrajectoryError(f"{path}: unknown trajectory kind (no {meta_path.name} beside a "
                              "LAMMPS dump, and not an .h5 H5MD file)")
    meta = json.loads(meta_path.read_text())
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            # the reader computes time = step * dt, with dt the MD time step
            u = mda.Universe(str(path), format="LAMMPSDUMP", dt=meta["derived"]["dt"])
            times = np.array([ts.time for ts in u.trajectory])
    except Exception as exc:  # MDAnalysis raises several kinds on damaged dumps
        raise TrajectoryError(f"{path} cannot be read as a LAMMPS dump (truncated?): "
                              f"{exc}") from None
    flowing = u.atoms[u.atoms.types == "1"]
    if len(flowing) != meta["N"]:
        raise TrajectoryError(f"{path}: {len(flowing)} flowing atoms, expected {meta['N']}")
    # a run extended from its restart writes the seam frame twice: keep the first
    keep = np.concatenate([[0], np.nonzero(np.diff(times) > 0)[0] + 1])
    _check_times(path, times[keep])
    return _LammpsTrajectory(path, "lammps", meta["N"], meta["L"], meta["H"], meta["walls"],
                             meta["y_low"], times[keep], meta, u, indices=flowing.indices,
                             frame_index=keep)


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

    def frames(self, start=0, stop=None, step=1):
        js = range(len(self._frames))[start:stop:step]
        steps = (self._universe.trajectory[int(self._frames[j])] for j in js)
        for j, ts in zip(js, _read(self.path, steps), strict=True):
            pos = ts.positions[self._idx, :2].astype(np.float64)
            vel = ts.velocities[self._idx, :2].astype(np.float64)
            pos[:, 1] += self.y_offset
            pos[:, 0] %= self.L
            yield float(self.times[j]), pos, vel
