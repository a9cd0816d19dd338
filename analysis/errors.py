r"""The statistical error an MD run of a scene will reach, predicted before it runs.

Used by ``plugflow plan`` (the ``error`` key) and by ``accuracy: {target: ...}`` (the run
lengths it chooses); measured and checked in docs/errors.md.

A time average over a steady window of length T, sampled by frames Delta t apart, has the
relative error

    e_X = sqrt((K_X + V_X Delta t) / T)

for each quantity X: the flow rate Q, the centre-line velocity u0 and the n, u, T profiles
(their rms error over slabs of width d, symmetrised, relative to the profile's maximum: the
measure of analysis/accuracy.py). Two parts:

- **Collective** (K_X): the channel's momentum wanders as a whole, relaxed by the walls. Its
  correlation time is set by the flow itself, tau ~ u_bar / g (the time gravity takes to
  supply the channel's momentum; measured tau g / u_bar = 0.17-0.69 on 27 runs), and its
  spread falls as 1/sqrt(N), so K_X = C_X u_bar / (g N), with u_bar the mean velocity
  int n u dy / int n dy of the scene's own hydro state. C_X is measured (:data:`C_COLL`, an
  upper envelope).
- **Local** (V_X, per frame): the sampling noise of each slab's particles, from the hydro
  state with no fitted number: Var(u_j) = T_j / N_j, Var(T_j) = T_j^2 / N_j (2D Maxwellian),
  Var(n_j) = n_j^2 S / N_j with S = 1 / (Z + n dZ/dn) the compressibility factor of the
  ``enskog`` closure, N_j the disks of a symmetrised slab. A frame interval below the
  particles' own decorrelation (about a collision time) brings nothing new: Delta t is taken as
  at least :data:`LOCAL_DT_MIN`.

The steady window starts after a transient of 150 + 4 u_bar / g (:data:`TRANSIENT`: the
envelope of the measured window starts, so the window the steady-state test finds is not
shorter than planned).

Measured range: steady channels at f = 0.3-0.7, N = 600-2310, r = 0.8-0.95, L/H = 1.25 and
2.5, both wall models. At f <= 0.2 the density profile's error time is 16 times this
(clusters): the n error is then understated by 4. What it is not: a model of systematic errors
(TC time, LAMMPS stiffness and step, bins: docs/speed_accuracy.md), nor of channels near an
instability, whose momentum wanders more (the f = 0.3-0.4 channels at N = 1155-2310, within
reach of their sinuous mode, docs/stability.md: K_Q 3-10 times the prediction; the
steady-state test does not pass them either).
"""

from __future__ import annotations

import math

import numpy as np

from plugflow.scene import N_MAX

#: collective error-time coefficients K_X g N / u_bar: the 90th percentile over the 19 steady
#: channels at f >= 0.3 of docs/errors.md (docs/scripts/error_model_fit.py), so that the
#: prediction is an upper envelope: one run in ten may exceed it (the same scene's K_Q varies
#: by 3 between seeds; a median would understate half the runs)
C_COLL = {"Q": 0.10, "u0": 0.10, "n": 0.12, "u": 0.066, "T": 0.60}
#: transient before the steady window: TRANSIENT[0] + TRANSIENT[1] u_bar / g, the envelope of
#: the 20 steady runs' window starts (every one within a block of the steady-state test of it)
TRANSIENT = (150.0, 4.0)
#: frames closer than this (time units) do not sample the slabs' particles anew
LOCAL_DT_MIN = 1.0
#: the quantities, in the order the plan prints them
QUANTITIES = ("Q", "u0", "n", "u", "T")


def _slabs(state: dict, H: float):
    """The hydro state on symmetrised slabs of width ~1 d over one half of the channel:
    centres, n, u, T, and the disks per slab per unit length (two mirror slabs, one at the
    centre)."""
    nb = max(int(round(H)), 2)
    edges = np.linspace(-0.5 * H, 0.5 * H, nb + 1)
    yc = 0.5 * (edges[1:] + edges[:-1])
    half = (nb + 1) // 2
    yc = yc[:half]
    folds = np.where(np.arange(half) == nb - 1 - np.arange(half), 1.0, 2.0)
    y = np.asarray(state["y"], float)
    ya = np.abs(yc)
    n = np.interp(ya, y, state["n"])
    u = np.interp(ya, y, state["u"])
    T = np.maximum(np.interp(ya, y, state["T"]), 0.0)
    return n, u, T, n * (edges[1] - edges[0]) * folds


def mean_velocity(state: dict) -> float:
    """u_bar of a hydro state (MD units: y, n, u): the density-weighted mean velocity,
    int n u dy / int n dy, sqrt(g d)."""
    n, y = np.asarray(state["n"], float), np.asarray(state["y"], float)
    return float(np.trapezoid(n * np.asarray(state["u"], float), y) / np.trapezoid(n, y))


def error_times(state: dict, N: int, L: float, H: float) -> dict:
    """{X: (K_X, V_X)} of a scene's hydro state (MD units: y, n, u, T of
    :func:`analysis.plan.hydro_state`); relative errors (module docstring)."""
    from hydro.closures import get

    y = np.asarray(state["y"], float)
    n_all, u_all = np.asarray(state["n"], float), np.asarray(state["u"], float)
    mass = float(np.trapezoid(n_all, y))
    u_bar = mean_velocity(state)
    T_bar = float(np.trapezoid(n_all * np.maximum(state["T"], 0.0), y)) / mass
    n, u, T, per_len = _slabs(state, H)
    Nj = np.maximum(per_len * L, 1e-12)  # disks of each symmetrised slab
    rel = np.minimum(n / N_MAX, 0.999)
    cl = get("enskog")
    S = 1.0 / (cl.Z(rel) + rel * cl.dZ(rel))
    u0, T0, n0 = float(np.interp(0.0, y, u_all)), float(np.interp(0.0, y, state["T"])), \
        float(np.interp(0.0, y, n_all))
    core = 2.0 * n0 * L  # disks within 1 d of the centre line
    local = {
        "Q": T_bar / (N * u_bar ** 2),
        "u0": T0 / (core * u0 ** 2),
        "n": float(np.mean(n ** 2 * S / Nj)) / float(np.max(n)) ** 2,
        "u": float(np.mean(T / Nj)) / float(np.max(np.abs(u))) ** 2,
        "T": float(np.mean(T ** 2 / Nj)) / float(np.max(T)) ** 2,
    }
    return {X: (C_COLL[X] * u_bar / N, local[X]) for X in QUANTITIES} | {"u_bar": u_bar}


#: the range the model was measured on (N = 600-2310) and checked on (N = 1800, 3000)
MEASURED_RANGE = {"f": (0.3, 0.7), "N": (600, 3000), "r": (0.8, 0.95)}


def outside_range(scene) -> list[str]:
    """What of a scene lies outside the error model's measured range (empty: inside)."""
    out = []
    for k, (lo, hi) in MEASURED_RANGE.items():
        v = getattr(scene, k)
        if not lo <= v <= hi:
            out.append(f"{k} = {v:g} outside the error model's measured {lo:g}-{hi:g}"
                       + (" (dilute: the n error may be 4 times the prediction)"
                          if k == "f" and v < lo else ""))
    return out


def relative_errors(times: dict, t_avg: float, frame_interval: float) -> dict:
    """Predicted relative error of each quantity for a window ``t_avg`` sampled every
    ``frame_interval``."""
    dt = max(frame_interval, LOCAL_DT_MIN)
    return {X: math.sqrt((K + V * dt) / t_avg) for X, (K, V) in
            ((X, times[X]) for X in QUANTITIES)}


def transient(times: dict) -> float:
    """Predicted time before the steady window (time units)."""
    return TRANSIENT[0] + TRANSIENT[1] * times["u_bar"]


def window(t_end: float, times: dict) -> float:
    """The averaging window a run to ``t_end`` leaves after its transient; the steady-state
    test starts the window at a tenth of the run's blocks, so up to t_end / 10 more is lost."""
    return max(0.9 * t_end - transient(times), 0.0)


#: the averaging window is at least this many of the longest correlation time measured
#: (TAU_MAX u_bar / g), so that the series errors the pipeline reports rest on enough of them
MIN_WINDOW_TAU = 10.0
TAU_MAX = 0.7
#: at least this many frames in the window (the steady-state test cuts it into blocks)
MIN_FRAMES = 50


def _round_down(x: float) -> float:
    """The largest of 1, 2, 2.5, 5 times a power of ten not above ``x``."""
    e = 10.0 ** math.floor(math.log10(x))
    return max(m * e for m in (1.0, 2.0, 2.5, 5.0) if m * e <= x * (1 + 1e-12))


def choose(times: dict, target: float, frame_interval: float, t_end: float | None = None,
           fixed_frames: bool = False) -> dict:
    """The cheapest run whose predicted errors are all at most ``target``.

    The cost is the run length (collisions per unit time are the scene's), so the window is
    the shortest that meets the target for every quantity, at least :data:`MIN_WINDOW_TAU`
    correlation times; the frame interval is the configured one, closer where the window
    would hold fewer than :data:`MIN_FRAMES` frames (unless ``fixed_frames``). A given
    ``t_end`` (a fixed setting) is kept and only its errors predicted. Returns {"t_end",
    "frame_interval", "window", "transient", "errors" {X: relative error}, "limited_by"}.
    """
    dt = float(frame_interval)
    floor = MIN_WINDOW_TAU * TAU_MAX * times["u_bar"]
    for _ in range(3):  # the window and the frame interval settle in two passes
        need = {X: (K + V * max(dt, LOCAL_DT_MIN)) / target ** 2
                for X, (K, V) in ((X, times[X]) for X in QUANTITIES)}
        worst = max(need, key=need.get)
        win = max(need[worst], floor)
        if t_end is not None:
            win = window(t_end, times)
        if not fixed_frames and win > 0 and win / dt < MIN_FRAMES:
            dt = _round_down(win / MIN_FRAMES)
    if t_end is None:
        t_end = (transient(times) + win) / 0.9
        step = max(dt, 10.0)  # a run length of whole frames, rounded up to tens
        t_end = math.ceil(t_end / step - 1e-9) * step
        limited = worst if need[worst] >= floor else "correlation time"
    else:
        limited = "fixed t_end"
    win = window(t_end, times)
    errs = relative_errors(times, win, dt) if win > 0 else {X: None for X in QUANTITIES}
    return {"t_end": float(t_end), "frame_interval": float(dt), "window": win,
            "transient": transient(times), "errors": errs, "limited_by": limited}


def achieved(p, H_fill: float, series: dict | None) -> dict:
    """The relative errors a run reached, in the measures :func:`relative_errors` predicts:
    Q and u0 from their per-frame series (plugflow.steady.mean_error), the profiles as the rms
    of their slabs' block errors within the filled width over the profile's maximum.
    ``p``: Profiles; ``series``: the ``series`` of ``plugflow profiles``' summary (None:
    Q and u0 unknown, e.g. in-situ profiles)."""
    out = {}
    for X, key in (("Q", "flow_rate"), ("u0", "u_center")):
        e = (series or {}).get(key) or {}
        ok = e.get("err") is not None and e.get("mean")
        out[X] = float(e["err"] / abs(e["mean"])) if ok else None
    inside = np.abs(p.y) <= 0.5 * H_fill
    for X in ("n", "u", "T"):
        v, err = np.asarray(getattr(p, X))[inside], np.asarray(getattr(p, X + "_err"))[inside]
        ok = np.isfinite(err)
        scale = float(np.max(np.abs(v))) if v.size else 0.0
        out[X] = (float(np.sqrt(np.mean(err[ok] ** 2)) / scale)
                  if ok.any() and scale > 0 else None)
    return out


#: LAMMPS' systematic error against true hard disks per unit peak overlap (at v_ref), taken as
#: linear in the overlap (the soft disks' effective diameter shrinks by about it), the largest
#: factor measured: on the default plug scene at overlap 0.04, Q 10.8 % and u0 10.6 % (+- 0.6)
#: above the EDMD (2.7 per unit overlap; the accuracy-target run of docs/errors.md, 2026-12-17);
#: at 0.02 the same scene gave 4.4 % and 4.2 % (2.2; fresh-clone pipeline of 2026-12-16), the
#: f = 0.3 rough scene 4.7 % and 4.1 % (2.3), the accuracy study's N = 400 scene 1.25 at 0.04
#: and 0.08 (docs/speed_accuracy.md): the error grows faster than linearly on the plug scene,
#: and the envelope is taken
LAMMPS_ERROR_PER_OVERLAP = 2.7
#: the peak overlaps the accuracy study measured, softest (cheapest) first
LAMMPS_OVERLAPS = (0.08, 0.04, 0.02, 0.01)


def lammps_overlap(target: float) -> tuple[float, str]:
    """The softest measured LAMMPS stiffness (the time step grows with the overlap, so the
    cheapest) whose predicted systematic error is at most half the target, and why; the
    stiffest measured one, said as short of the target, where none is."""
    ok = [ov for ov in LAMMPS_OVERLAPS if LAMMPS_ERROR_PER_OVERLAP * ov <= 0.5 * target + 1e-12]
    if ok:
        ov = ok[0]
        err = LAMMPS_ERROR_PER_OVERLAP * ov
        return ov, f"peak overlap {ov:g}: systematic error {err:.1%}, at most half the target"
    ov = LAMMPS_OVERLAPS[-1]
    return ov, (f"peak overlap {ov:g}, the stiffest measured: its systematic error, "
                f"{LAMMPS_ERROR_PER_OVERLAP * ov:.1%}, is more than half the target, which "
                f"LAMMPS then does not meet")


def difference(p, ref, H_fill: float, q: tuple, q_ref: tuple) -> dict:
    """The relative differences of a run from a reference run of the same scene (LAMMPS
    against the EDMD's true hard disks), in the measures of :func:`achieved`: Q and u0 as
    |a - b| / |b| (``q``, ``q_ref``: (Q, u0) of each, None where unknown), the profiles as the
    rms over the reference's slabs within the filled width of a - b, over the reference's
    maximum. It holds both runs' statistical errors and the engine's systematic one."""
    from .accuracy import errors  # the same profile measure as the speed-accuracy study's

    out = {}
    for X, a, b in (("Q", q[0], q_ref[0]), ("u0", q[1], q_ref[1])):
        out[X] = abs(a - b) / abs(b) if a is not None and b else None
    prof = errors(p, ref, H_fill)
    return out | {X: prof[f"{X}_rms_relative"] for X in ("n", "u", "T")}
