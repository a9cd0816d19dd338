"""Initial profiles from a hydrodynamic solution (start a run near its steady state)."""

from __future__ import annotations

import math

import h5py
import numpy as np

from .run import geometry, load_scene
from .sim import EDMDError


def hydro_profile(hydro_h5, scene) -> tuple:
    """(y, n, u, T) in MD units (d, 1/d^2, sqrt(g d), g d) from ``plugflow hydro scene``
    output, using its stable state with the widest plug. y is measured from the centre."""
    scene = load_scene(scene)
    geo = geometry(scene)
    H = geo.H_hydro
    g = scene["gravity"]
    with h5py.File(hydro_h5, "r") as h5:
        best = None
        for name, grp in h5["solutions"].items():
            a = grp.attrs
            if a["status"] != "converged" or "u" not in grp:
                continue
            if str(a.get("stable")) in ("False", "false"):
                continue
            if best is None or a["plug_width"] > best[0]:
                best = (a["plug_width"], name)
        if best is None:
            raise EDMDError(f"{hydro_h5} holds no converged stable state with u and T")
        grp = h5["solutions"][best[1]]
        y, n, u, T = (grp[k][()] for k in ("y", "n", "u", "T"))
    n_max = 2 / math.sqrt(3)
    return (y * H, n * n_max, u * math.sqrt(g * H), np.maximum(T * g * H, 1e-12))
