"""Steady-state detection of a time series (shared by the engines and the coarse-graining)."""

from __future__ import annotations

import math

import numpy as np


def steady_start(t: np.ndarray, x: np.ndarray, blocks: int = 10) -> tuple[float, bool]:
    """First time after which ``x`` stays at its late-time level.

    The last half of the series defines the level m and its spread s (standard deviation);
    the start is the beginning of the first of ``blocks`` blocks whose mean lies within
    3 s/sqrt(block length) + 1 % of |m| of it, with every later block too. Returns
    (t_start, reached); ``reached`` is False if only the last block qualifies.
    """
    t, x = np.asarray(t), np.asarray(x)
    n = len(x)
    if n < 2 * blocks:
        return float(t[n // 2]), False
    late = x[n // 2:]
    m, s = late.mean(), late.std(ddof=1)
    size = n // blocks
    means = np.array([x[i * size:(i + 1) * size].mean() for i in range(blocks)])
    tol = 3 * s / math.sqrt(size) + 0.01 * abs(m)
    ok = np.abs(means - m) <= tol
    first = blocks - 1
    for i in range(blocks - 1, -1, -1):
        if ok[i]:
            first = i
        else:
            break
    return float(t[first * size]), first < blocks - 2
