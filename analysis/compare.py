"""MD profiles against the hydrodynamic solution of the same scene.

The hydro solution (``plugflow hydro scene``) is scaled with the filled width H_hydro
(plugflow.scene); it is mapped to MD units (y H_hydro, n n_max, u sqrt(g H_hydro),
T g H_hydro) and interpolated onto the MD grid. Only MD points inside the filled width are
compared.
"""

from __future__ import annotations

import math

import h5py
import numpy as np

from .coarse import Profiles

N_MAX = 2 / math.sqrt(3)


def load_hydro(path, H_hydro: float, g: float = 1.0):
    """The stable hydro state with the widest plug, in MD units; None if none converged."""
    with h5py.File(path, "r") as h5:
        best = None
        for name, grp in h5["solutions"].items():
            a = grp.attrs
            if a["status"] != "converged" or str(a.get("stable")) in ("False", "false"):
                continue
            if best is None or a["plug_width"] > best[0]:
                best = (float(a["plug_width"]), name)
        if best is None:
            return None
        grp = h5["solutions"][best[1]]
        return {
            "y": grp["y"][()] * H_hydro, "n": grp["n"][()] * N_MAX,
            "u": grp["u"][()] * math.sqrt(g * H_hydro), "T": grp["T"][()] * g * H_hydro,
            "plug_width": best[0] * H_hydro, "phases": int(grp.attrs["phases"]),
            "closure": str(h5.attrs.get("closure", "")),
        }


def compare(p: Profiles, hyd: dict, H_hydro: float, plug: dict) -> dict:
    inside = np.abs(p.y) <= 0.5 * H_hydro
    out = {"phases_hydro": hyd["phases"], "plug_width_hydro": hyd["plug_width"],
           "plug_width_md_area_fraction": plug["area_fraction"],
           "plug_width_md_shear": plug["shear"]}
    for k in ("n", "u", "T"):
        h = np.interp(p.y[inside], hyd["y"], hyd[k])
        m = getattr(p, k)[inside]
        d = m - h
        scale = max(np.max(np.abs(h)), 1e-300)
        out[f"{k}_rms"] = float(np.sqrt(np.mean(d * d)))
        out[f"{k}_max"] = float(np.max(np.abs(d)))
        out[f"{k}_rms_relative"] = float(np.sqrt(np.mean(d * d)) / scale)
    y = p.y[inside]
    out["flow_rate_md"] = float(np.trapezoid(p.n[inside] * p.u[inside], y))
    out["flow_rate_hydro"] = float(np.trapezoid(np.interp(y, hyd["y"], hyd["n"] * hyd["u"]), y))
    out["u_center_md"] = float(np.interp(0.0, p.y, p.u))
    out["u_center_hydro"] = float(np.interp(0.0, hyd["y"], hyd["u"]))
    out["T_center_md"] = float(np.interp(0.0, p.y, p.T))
    out["T_center_hydro"] = float(np.interp(0.0, hyd["y"], hyd["T"]))
    return out
