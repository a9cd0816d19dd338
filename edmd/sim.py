"""Python face of the event-driven engine: scenes, initial states, runs, observables.

Example
-------
>>> sim = Simulation.random(N=200, L=20.0, H=20.0, restitution=1.0, gravity=0.0,
...                         walls="periodic", seed=1)
>>> e0 = sim.kinetic_energy()
>>> n_events = sim.run(duration=5.0)
>>> abs(sim.kinetic_energy() / e0 - 1) < 1e-12   # elastic, no gravity: energy is conserved
True

Units: disk diameter 1, mass 1, gravity g (default 1) along +x. y is measured from the channel
centre, y in [-H/2, H/2]; x is periodic on [0, L).
"""

from __future__ import annotations

import ctypes
import math
import time as _time

import h5py
import numpy as np

from plugflow.io import atomic_path
from plugflow.placement import (  # noqa: F401 (re-exported: the engine's placement API)
    PlacementError,
    accessible_y,
    initial_state,
    random_positions,
)
from plugflow.scene import filled_width

from ._core import BIN_FIELDS, ERR_STUCK, ERRORS, WALLS, Stats, lib

#: Default time between choices of the cells' moving frame in channels (Simulation). A choice
#: is a rebuild of every event, O(N): at N = 6480 it costs as much as ~3000 collisions, about
#: 0.05 % of the 5e6 collisions the seed's Fig. 1 channel makes in this interval.
FRAME_INTERVAL = 10.0


class EDMDError(RuntimeError):
    """The engine refused a configuration or stopped with an error."""


def events_per_collision(st: dict) -> dict:
    """Events of each kind per pair collision from counters like :meth:`Simulation.stats`:
    ``pair`` (1), ``wall``, ``cell_crossing`` (= ``cell_crossing_x + cell_crossing_y``, along
    and across the flow), ``stale``, ``all``."""
    pc = max(st["pair_collisions"], 1.0)
    return {"pair": 1.0, "wall": st["wall_collisions"] / pc,
            "cell_crossing": st["cell_crossings"] / pc,
            "cell_crossing_x": (st["cell_crossings"] - st["cell_crossings_y"]) / pc,
            "cell_crossing_y": st["cell_crossings_y"] / pc, "stale": st["stale"] / pc,
            "all": st["events"] / pc}


class Simulation:
    """A running event-driven simulation (wraps the C core).

    Parameters
    ----------
    positions, velocities : (N, 2) arrays; y measured from the channel centre
    L, H : box length (periodic, along gravity) and distance between the wall lines
    restitution : r in (0, 1]; gravity : g along +x
    walls : ``rough`` | ``bounce-back`` | ``periodic``
    tc : TC-model time (a collision is elastic if either disk collided less than tc ago)
    frame_interval : the cells move along x with the median x-velocity of the disks, chosen
        afresh at every multiple of this time (``edmd_set_frame``; fewer cell crossings in a
        flowing channel, the same physics); 0: cells fixed in the lab. Default (None):
        :data:`FRAME_INTERVAL` for channels with gravity, 0 otherwise.
    """

    def __init__(self, positions, velocities, L, H, restitution, gravity=1.0, walls="rough",
                 tc=0.0, time=0.0, frame_interval=None):
        if walls not in WALLS:
            raise EDMDError(f"walls = {walls!r} is not one of {', '.join(WALLS)}")
        pos = np.ascontiguousarray(positions, dtype=np.float64).reshape(-1, 2)
        vel = np.ascontiguousarray(velocities, dtype=np.float64).reshape(-1, 2)
        if pos.shape != vel.shape:
            raise EDMDError("positions and velocities must have the same shape (N, 2)")
        self.N, self.L, self.H = len(pos), float(L), float(H)
        self.restitution, self.gravity, self.walls, self.tc = (float(restitution),
                                                              float(gravity), walls, float(tc))
        if frame_interval is None:
            frame_interval = FRAME_INTERVAL if walls != "periodic" and self.gravity > 0 else 0.0
        self.frame_interval = float(frame_interval)
        if not (self.frame_interval >= 0 and math.isfinite(self.frame_interval)):
            raise EDMDError(f"frame_interval must be >= 0 and finite, not {frame_interval}")
        err = ctypes.c_int(0)
        self._h = lib.edmd_create(self.N, self.L, self.H, WALLS[walls], self.restitution,
                                  self.gravity, self.tc, pos.ravel(), vel.ravel(), float(time),
                                  ctypes.byref(err))
        if not self._h:
            raise EDMDError(f"cannot create the simulation: {ERRORS.get(err.value, err.value)}")
        self._cpu_time = 0.0
        if self.frame_interval > 0 and lib.edmd_set_frame(self._h, self.frame_interval) != 0:
            raise EDMDError("cannot set the moving frame: out of memory")

    @classmethod
    def random(cls, N, L, H, restitution, gravity=1.0, walls="rough", tc=0.0, seed=0,
               temperature=1.0, profile=None, frame_interval=None, wave_amplitude=0.0,
               plug_angle=0.0):
        """Random non-overlapping disks with Maxwell velocities at ``temperature``.

        ``profile``: optional (y, n, u, T) arrays in MD units; density sampled from n(y),
        velocities from u(y) and T(y) (to start near a hydrodynamic steady state).
        ``wave_amplitude``: that profile displaced by A sin(2 pi x / L) across the channel
        (:func:`plugflow.placement.initial_state`). ``plug_angle``: the placement's lattice
        turned by that many degrees from rows along x (with a profile).
        """
        try:
            pos, vel = initial_state(N, L, H, walls, np.random.default_rng(seed), temperature,
                                     profile, wave_amplitude, plug_angle)
        except PlacementError as exc:
            raise EDMDError(str(exc)) from None
        return cls(pos, vel, L, H, restitution, gravity, walls, tc,
                   frame_interval=frame_interval)

    def __del__(self):
        h = getattr(self, "_h", None)
        if h:
            lib.edmd_destroy(h)
            self._h = None

    # -- running --------------------------------------------------------------------------
    @property
    def time(self) -> float:
        return lib.edmd_time(self._h)

    def run(self, t_end: float | None = None, duration: float | None = None,
            max_events: int = 0) -> int:
        """Advance to ``t_end`` (or by ``duration``), or until ``max_events`` events.

        Returns the number of events processed. The state is then reported at ``t_end``.
        """
        if (t_end is None) == (duration is None):
            if max_events <= 0:
                raise EDMDError("give exactly one of t_end or duration (or max_events)")
            t_end = math.inf
        if duration is not None:
            t_end = self.report_time + duration
        before = self.stats()["events"]
        t0 = _time.process_time()  # CPU time: the core is single-threaded
        rc = lib.edmd_run(self._h, float(t_end), int(max_events))
        self._cpu_time += _time.process_time() - t0
        if rc < 0:
            if rc == ERR_STUCK and self.tc == 0 and self.restitution < 1:
                # without the TC model inelastic hard disks collapse: infinitely many
                # collisions in a finite time (MODEL.md, the TC model); not an engine fault
                raise EDMDError(f"the run stopped at t = {self.time:.6g}: inelastic collapse "
                                f"(tc = 0 with r = {self.restitution:g}: a few disks collide "
                                "ever faster and time stops); set tc > 0, e.g. 1e-4")
            raise EDMDError(f"the run stopped at t = {self.time:.6g}: {ERRORS.get(rc, rc)}")
        self._t_report = t_end if rc == 0 and math.isfinite(t_end) else self.time
        return int(self.stats()["events"] - before)

    def run_collisions(self, n: int) -> int:
        """Advance by (at least) ``n`` pair collisions; returns the events processed."""
        target = self.stats()["pair_collisions"] + n
        events = 0
        while self.stats()["pair_collisions"] < target:
            events += self.run(max_events=max(1000, int(2 * (target - self.stats()
                                                              ["pair_collisions"]))))
        return events

    @property
    def frame_velocity(self) -> float:
        """The x-velocity U of the cells' frame (0: the lab frame; see ``frame_interval``)."""
        return lib.edmd_frame_velocity(self._h)

    def check_event_order(self, on: bool = True) -> None:
        """Testing aid: verify at every event that the queue pops the disk with the smallest
        (event time, index), by a scan of all disks (O(N) per event, so small runs only); a
        violation stops the run with an EDMDError."""
        lib.edmd_check_order(self._h, int(bool(on)))

    def synchronize(self, t: float | None = None) -> None:
        """Move every disk to time t (default: the report time) and rebuild the event queue.

        Checkpoints are taken right after this; an uninterrupted run calls it at the same
        times, so a restored run continues bit for bit.
        """
        t = self.report_time if t is None else t
        if lib.edmd_synchronize(self._h, float(t)) != 0:
            raise EDMDError(f"cannot synchronize to t = {t} before the current time")
        self._t_report = t

    @property
    def report_time(self) -> float:
        """The time the state refers to: the last t_end reached (>= the last event time)."""
        return getattr(self, "_t_report", self.time)

    # -- state ----------------------------------------------------------------------------
    def state(self, t: float | None = None):
        """(positions, velocities) as (N, 2) arrays at time t (default: report time)."""
        t = self.report_time if t is None else t
        pos = np.empty(2 * self.N)
        vel = np.empty(2 * self.N)
        lib.edmd_state(self._h, float(t), pos, vel)
        return pos.reshape(-1, 2), vel.reshape(-1, 2)

    @property
    def positions(self):
        return self.state()[0]

    @property
    def velocities(self):
        return self.state()[1]

    def last_collision_times(self):
        out = np.empty(self.N)
        lib.edmd_get_last_collision(self._h, out)
        return out

    def set_last_collision_times(self, t):
        t = np.ascontiguousarray(t, dtype=np.float64)
        if t.shape != (self.N,):
            raise EDMDError(f"last-collision times must be {self.N} numbers, got shape "
                            f"{t.shape}")
        lib.edmd_set_last_collision(self._h, t)

    def stats(self) -> dict:
        """Counters since creation or :meth:`reset_stats` (see edmd.h, ``edmd_stats_t``)."""
        st = Stats()
        lib.edmd_get_stats(self._h, st)
        return st.as_dict()

    def reset_stats(self) -> None:
        lib.edmd_reset_stats(self._h)

    def enable_bins(self, nbin: int) -> None:
        """Start per-bin accumulators over ``nbin`` equal slabs across y (0: off).

        Per slab, summed from now: the collisional flux of x- and y-momentum across y times
        the slab height (``flux_xy``, ``flux_yy``; divide by L h dt for the stress), the energy
        dissipated in collisions and the number of collisions whose contact lies in it.
        """
        if lib.edmd_set_bins(self._h, int(nbin)) != 0:
            raise EDMDError("out of memory for the bin accumulators")
        self._nbin = int(nbin)

    def bins(self) -> dict:
        """The per-bin accumulators (arrays of length nbin), see :meth:`enable_bins`."""
        nb = getattr(self, "_nbin", 0)
        out = np.zeros(nb * len(BIN_FIELDS))
        if nb:
            lib.edmd_get_bins(self._h, out)
        out = out.reshape(nb, len(BIN_FIELDS))
        return {name: out[:, k].copy() for k, name in enumerate(BIN_FIELDS)}

    def min_gap(self) -> float:
        """Smallest surface-to-surface distance (negative: overlap), disks and wall disks."""
        gap = lib.edmd_min_gap(self._h, float(self.report_time))
        if gap != gap:
            raise EDMDError("the overlap check ran out of memory")
        return gap

    # -- observables ----------------------------------------------------------------------
    def kinetic_energy(self) -> float:
        v = self.velocities
        return 0.5 * float(np.sum(v * v))

    def momentum(self):
        return self.velocities.sum(axis=0)

    def temperature(self, bin_width: float | None = 1.0) -> float:
        """Granular temperature T = <|v - u|^2>/2 (MODEL.md), u the mean velocity of the
        particle's own slab of width ``bin_width`` across y (None: the global mean)."""
        pos, vel = self.state()
        return kinetic_temperature(pos[:, 1], vel, self.H, bin_width)

    @property
    def area(self) -> float:
        """Area available to the disks: L times the filled width (see plugflow.scene)."""
        return self.L * filled_width(self.H, self.walls)

    def pressure(self, stats: dict, temperature: float, duration: float) -> float:
        """Pressure (force per unit length) over an interval with the given counters.

        Periodic boxes: the virial pressure (N T + sum r_ij.dp_ij / (2 dt)) / A.
        Channels: the normal stress on the walls, sum |dp_y| / (2 L dt), which the y-momentum
        balance makes uniform across the channel.
        """
        if duration <= 0:
            return float("nan")
        if self.walls == "periodic":
            return (self.N * temperature + stats["virial"] / (2.0 * duration)) / (self.L * self.H)
        return stats["wall_impulse"] / (2.0 * self.L * duration)

    @property
    def cpu_time(self) -> float:
        """CPU seconds spent inside the C core (process time, so another job on the same core
        does not count)."""
        return self._cpu_time


def kinetic_temperature(y, vel, H, bin_width=1.0) -> float:
    """<|v - u(y)|^2>/2 with u averaged over slabs of ``bin_width`` (None: whole system)."""
    if bin_width is None:
        dv = vel - vel.mean(axis=0)
    else:
        nb = max(1, int(round(H / bin_width)))
        idx = np.clip(((y + 0.5 * H) / H * nb).astype(int), 0, nb - 1)
        cnt = np.bincount(idx, minlength=nb)
        ux = np.bincount(idx, vel[:, 0], minlength=nb) / np.maximum(cnt, 1)
        uy = np.bincount(idx, vel[:, 1], minlength=nb) / np.maximum(cnt, 1)
        dv = vel - np.column_stack([ux[idx], uy[idx]])
    return 0.5 * float(np.mean(np.sum(dv * dv, axis=1)))


# --------------------------------------------------------------------------------------------
# checkpoints
# --------------------------------------------------------------------------------------------
def save_checkpoint(sim: Simulation, path, extra: dict | None = None,
                    base_bins: dict | None = None) -> None:
    """Synchronize and write the full state (atomic); ``extra`` attributes go along, and the
    bin accumulators plus ``base_bins`` (sums carried over from earlier segments)."""
    sim.synchronize()
    pos, vel = sim.state()
    with atomic_path(path) as tmp, h5py.File(tmp, "w") as h5:
        h5["positions"] = pos
        h5["velocities"] = vel
        h5["last_collision"] = sim.last_collision_times()
        for k in ("L", "H", "restitution", "gravity", "tc", "walls", "frame_interval"):
            h5.attrs[k] = getattr(sim, k)
        h5.attrs["time"] = sim.report_time
        h5.attrs["cpu_time"] = sim.cpu_time
        for k, v in (extra or {}).items():
            h5.attrs[k] = v
        st = h5.create_group("stats")
        for k, v in sim.stats().items():
            st.attrs[k] = v
        b = h5.create_group("bins")
        for k, v in sim.bins().items():
            b[k] = v + (base_bins or {}).get(k, 0.0)


def load_checkpoint(path, frame_interval=None) -> tuple[Simulation, dict]:
    """The simulation a checkpoint holds, and its attributes; ``frame_interval`` (None: the
    checkpoint's own, or the default) sets the cells' moving frame (:class:`Simulation`)."""
    with h5py.File(path, "r") as h5:
        a = dict(h5.attrs)
        if frame_interval is None:
            frame_interval = a.get("frame_interval")
        sim = Simulation(h5["positions"][()], h5["velocities"][()], a["L"], a["H"],
                         a["restitution"], a["gravity"], str(a["walls"]), a["tc"],
                         time=a["time"], frame_interval=frame_interval)
        sim.set_last_collision_times(h5["last_collision"][()])
        sim._t_report = float(a["time"])
        sim._cpu_time = float(a.get("cpu_time", a.get("wall_clock", 0.0)))
        a["stats"] = dict(h5["stats"].attrs)
        a["bins"] = {k: h5["bins"][k][()] for k in h5["bins"]} if "bins" in h5 else {}
    return sim, a
