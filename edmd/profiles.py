"""Initial profiles from a hydrodynamic solution (start a run near its steady state)."""

from __future__ import annotations

import numpy as np

from hydro.io import load_hydro

from .run import geometry, load_scene
from .sim import EDMDError


def hydro_profile(hydro_h5, scene) -> tuple:
    """(y, n, u, T) in MD units from ``plugflow hydro scene`` output (its stable state with the
    widest plug), for the EDMD scene ``scene``; y is measured from the centre."""
    scene = load_scene(scene)
    geo = geometry(scene)
    hyd = load_hydro(hydro_h5, geo.H_hydro, scene["gravity"])
    if hyd is None:
        raise EDMDError(f"{hydro_h5} holds no converged stable state with u and T")
    return hyd["y"], hyd["n"], hyd["u"], np.maximum(hyd["T"], 1e-12)
