"""Profiles on disk (h5py, atomic writes)."""

from __future__ import annotations

import json

import h5py
import numpy as np

from plugflow import __version__
from plugflow.io import atomic_path

from .coarse import Profiles

UNITS = {"y": "d (from the channel centre)", "n": "1/d^2", "u": "sqrt(g d)", "T": "g d",
         "area_fraction": "1"}


def write_profiles(path, p: Profiles, provenance: dict, extra: dict | None = None) -> None:
    with atomic_path(path) as tmp, h5py.File(tmp, "w") as h5:
        for name in ("y", "n", "u", "T", "n_err", "u_err", "T_err"):
            ds = h5.create_dataset(name, data=getattr(p, name))
            ds.attrs["units"] = UNITS.get(name.replace("_err", ""), "")
        if p.T_frame is not None:
            for name in ("T_frame", "T_frame_err"):
                h5.create_dataset(name, data=getattr(p, name)).attrs["units"] = UNITS["T"]
        h5.create_dataset("area_fraction", data=p.area_fraction).attrs["units"] = "1"
        h5.attrs["plugflow_version"] = __version__
        h5.attrs["coarse_graining"] = p.grid
        h5.attrs["averaging_window"] = np.array(p.t_window)
        h5.attrs["steady_state_reached"] = p.steady
        h5.attrs["frames"] = p.frames
        h5.attrs["provenance"] = json.dumps(provenance, sort_keys=True, default=str)
        for k, v in (extra or {}).items():
            h5.attrs[k] = json.dumps(v, default=float) if isinstance(v, (dict, list)) else v


def read_profiles(path) -> tuple[Profiles, dict]:
    """A profiles file of ``plugflow profiles``; a missing, truncated or foreign file is an
    :class:`plugflow.io.InputError` naming it."""
    from plugflow.io import InputError

    try:
        with h5py.File(path, "r") as h5:
            a = dict(h5.attrs)
            p = Profiles(*(h5[k][()] for k in ("y", "n", "u", "T", "n_err", "u_err", "T_err")),
                         grid=str(a["coarse_graining"]), t_window=tuple(a["averaging_window"]),
                         steady=bool(a["steady_state_reached"]), frames=int(a["frames"]))
            if "T_frame" in h5:
                p.T_frame, p.T_frame_err = h5["T_frame"][()], h5["T_frame_err"][()]
    except (OSError, KeyError) as exc:
        raise InputError(f"{path} is not a complete profiles file (plugflow profiles --out): "
                         f"{exc}") from None
    return p, a
