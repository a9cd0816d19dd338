"""Steady-state detection of a time series (shared by the engines and the coarse-graining)."""

from __future__ import annotations

import math

import numpy as np


def steady_start(t: np.ndarray, x: np.ndarray, blocks: int = 10,
                 correlated: bool = False) -> tuple[float, bool]:
    """First time after which ``x`` stays at its late-time level.

    The last half of the series defines the level m and its spread s (standard deviation);
    the start is the beginning of the first of ``blocks`` blocks whose mean lies within
    3 s/sqrt(block length) + 1 % of |m| of it, with every later block too. Returns
    (t_start, reached); ``reached`` is False if only the last block qualifies.

    ``correlated``: the block length counts independent samples only, len * dt / (2 tau) with
    tau the integrated autocorrelation time of the late half (:func:`mean_error`), so that a
    series sampled much more often than it decorrelates (LAMMPS' thermo: ten samples per
    frame, tau of the plug scene's kinetic energy 33 time units) is not held to a tolerance
    its block means cannot meet. Without it the samples are taken as independent, which is
    what the frame-based checks of the coarse-graining have always done (and were measured
    with: docs/errors.md).
    """
    t, x = np.asarray(t), np.asarray(x)
    n = len(x)
    if n < 2 * blocks:
        return float(t[n // 2]), False
    late = x[n // 2:]
    m, s = late.mean(), late.std(ddof=1)
    size = n // blocks
    independent = size
    if correlated:  # n >= 2 * blocks here (returned above otherwise)
        dt = float(t[1] - t[0])
        tau = mean_error(late, dt)["tau"]
        if tau is not None and dt > 0:
            independent = min(size, size * dt / (2.0 * tau))
    means = np.array([x[i * size:(i + 1) * size].mean() for i in range(blocks)])
    tol = 3 * s / math.sqrt(independent) + 0.01 * abs(m)
    ok = np.abs(means - m) <= tol
    first = blocks - 1
    for i in range(blocks - 1, -1, -1):
        if ok[i]:
            first = i
        else:
            break
    return float(t[first * size]), first < blocks - 2


def drift(t: np.ndarray, x: np.ndarray, t_start: float, blocks: int = 8,
          rel: float = 0.02) -> dict:
    """Does ``x`` drift over the window t >= t_start?

    The window is cut into ``blocks`` blocks; a straight line is fitted to the block means,
    and the change it makes over the window is compared with its standard error (from the
    scatter of the block means about the line, blocks taken as independent). A drift is a
    change above 3 standard errors plus ``rel`` of the mean: a change under 2 % over the
    averaging window is accepted as steady, since the comparisons do not resolve less.
    Returns {"change", "change_err", "allowed", "drifts"}.
    """
    t, x = np.asarray(t, dtype=float), np.asarray(x, dtype=float)
    sel = t >= t_start - 1e-9
    tw, w = t[sel], x[sel]
    if len(w) < 2 * blocks:
        blocks = len(w) // 2
    if blocks < 3:
        return {"change": None, "change_err": None, "allowed": None, "drifts": False}
    tb = np.array([b.mean() for b in np.array_split(tw, blocks)])
    xb = np.array([b.mean() for b in np.array_split(w, blocks)])
    A = np.column_stack([np.ones(blocks), tb - tb.mean()])
    coef, res, *_ = np.linalg.lstsq(A, xb, rcond=None)
    resid = xb - A @ coef
    s2 = float(resid @ resid) / (blocks - 2)
    slope_err = math.sqrt(s2 / float(np.sum((tb - tb.mean()) ** 2)))
    span = float(tw[-1] - tw[0])
    change, change_err = float(coef[1]) * span, slope_err * span
    allowed = 3.0 * change_err + rel * abs(float(xb.mean()))
    return {"change": change, "change_err": change_err, "allowed": allowed,
            "drifts": bool(abs(change) > allowed)}


def steady_state(t, series: dict, correlated: bool = False) -> tuple[float, bool, dict]:
    """Steady state judged on several series at once (e.g. mean velocity and kinetic energy).

    The averaging window starts at the latest :func:`steady_start` of the series (with its
    ``correlated`` option); the run is steady if every series reached its level and none
    drifts over that window (:func:`drift`: the drift test is what keeps a correlated start,
    whose tolerance a drifting series widens, honest). Returns (t_start, steady, detail) with
    detail {name: {"start", "reached", "drift"}}.
    """
    starts = {name: steady_start(t, x, correlated=correlated) for name, x in series.items()}
    t0 = max(s for s, _ in starts.values())
    detail = {name: {"start": s, "reached": ok, "drift": drift(t, series[name], t0)}
              for name, (s, ok) in starts.items()}
    steady = all(d["reached"] and not d["drift"]["drifts"] for d in detail.values())
    return t0, steady, detail


def mean_error(x, dt: float) -> dict:
    """The mean of a time series sampled every ``dt`` and its statistical error from the
    series itself: sd sqrt(2 tau / T), tau the integrated autocorrelation time (dt (1/2 +
    sum rho_k), summed while rho_k > 0) and T = len(x) dt. Measured on six steady channels
    against the scatter of disjoint stretches (docs/errors.md): it does not understate.
    Returns {"mean", "err", "tau", "sd", "samples"}; err, tau and sd are None for fewer than 4
    samples (mean too for none); err is never below the naive sd / sqrt(samples).
    """
    x = np.asarray(x, dtype=float)
    n = len(x)
    m = float(np.mean(x)) if n else None
    if n < 4:
        return {"mean": m, "err": None, "tau": None, "sd": None, "samples": n}
    d = x - m
    var = float(np.mean(d * d))
    rho_sum = 0.0
    if var > 0:
        for k in range(1, n // 2):
            rho = float(np.mean(d[:-k] * d[k:]) / var)
            if rho <= 0:
                break
            rho_sum += rho
    tau = dt * (0.5 + rho_sum)
    sd = float(np.std(x, ddof=1))
    err = max(sd * math.sqrt(2.0 * tau / (n * dt)), sd / math.sqrt(n))
    return {"mean": m, "err": float(err), "tau": float(tau), "sd": sd, "samples": n}
