"""Column sums along the channel: the raw material of the wave tests, one convention for all.

The channel is cut into ``ncol`` columns of width L/ncol along x. Per column three sums:
the number of disks, the sum of their y (from the channel centre) and the number of them in
the central half, |y| < H/4. The EDMD run records them every ``column_interval`` time units
(``/observables/columns_*`` of its trajectory, :data:`NCOL` columns), much more often than
it writes frames; ``analysis.waves`` turns them into the centre line y_c(x, t) and the central
density n_c(x, t), from that record or from the frames, with this same function.

Example
-------
>>> pos = np.array([[0.5, 1.0], [0.6, -3.0], [9.9, 0.0]])
>>> count, ysum, central = column_sums(pos, L=10.0, H=8.0, ncol=2)
>>> count.tolist(), ysum.tolist(), central.tolist()
([2.0, 1.0], [-2.0, 0.0], [1.0, 1.0])
>>> [c.tolist() for c in coarsen((count[None], ysum[None], central[None]), 1)]
[[[3.0]], [[-2.0]], [[2.0]]]
"""

from __future__ import annotations

import numpy as np

#: columns the EDMD records (a multiple of the 32 of the wave test and the 64 of the kymograph)
NCOL = 64
#: default time between the column sums of a channel run: the S of the shortest wavy Fig. 4
#: channel (L/H = 1.9375, wavelength L = 184 d) travels at 102 sqrt(gd) and turns its phase
#: by 0.87 rad per 0.25 time units (measured), above the pi/4 the wave test asks for to resolve
#: its speed (analysis/waves.py); at 0.125 it is 0.44 rad (0.3 rad at the 240 d of L/H = 2.5).
#: The cost is one state read per sample (benchmarks/README.md, "column record")
COLUMN_INTERVAL = 0.125


def column_interval(scene: dict) -> float | None:
    """The time between column sums of a run of ``scene`` (keys ``walls``,
    ``sample_interval``, optional ``column_interval``): the scene's, else
    :data:`COLUMN_INTERVAL` or the frame interval if shorter; None in a periodic box."""
    if scene["walls"] == "periodic":
        return None
    return scene.get("column_interval") or min(COLUMN_INTERVAL, scene["sample_interval"])


def column_sums(pos, L: float, H: float, ncol: int = NCOL):
    """(count, y sum, central count) per column of one frame; ``pos`` (N, 2), y from the
    centre, x taken modulo L."""
    ix = np.clip((np.mod(pos[:, 0], L) / L * ncol).astype(int), 0, ncol - 1)
    count = np.bincount(ix, minlength=ncol).astype(float)
    ysum = np.bincount(ix, pos[:, 1], minlength=ncol)
    central = np.bincount(ix, (np.abs(pos[:, 1]) < H / 4).astype(float), minlength=ncol)
    return count, ysum, central


def coarsen(sums, ncol: int):
    """The sums (each frames x n) of n columns summed into ``ncol`` wider ones (n a multiple
    of ncol)."""
    out = []
    for s in sums:
        s = np.asarray(s, dtype=float)
        n = s.shape[1]
        if n % ncol:
            raise ValueError(f"{n} columns do not coarsen into {ncol}")
        out.append(s.reshape(s.shape[0], ncol, n // ncol).sum(axis=2))
    return tuple(out)
