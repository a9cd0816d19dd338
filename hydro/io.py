"""HDF5 output of hydrodynamic solutions (h5py), written atomically.

Layout of a file::

    /                     attrs: closure, gap, R, f, eps, plugflow version, units note
    /solutions/0000/      attrs: status, message, phases, plug_width, stable, Pi, residual, ...
                          (a solve that failed: attrs only, its state numbers "none")
        y                 [H]        position across the channel, -1/2 ... 1/2
        n                 [n_max]    number density / close packing
        u                 [sqrt(gH)] mean velocity (only if eps was given)
        T                 [gH]       granular temperature (only if eps was given)
        v, tau            eps-free profiles v = sqrt(eps) u, tau = eps T
    /conventions/NAME/    (per-scene files) the compared state with the hydro's walls
                          elsewhere (plugflow.scene.WIDTH_CONVENTIONS): attrs H, f, R, eps,
                          status, phases, plug_width; y, n, u, T in units of that H
    /variants/NAME/       (per-scene files) the same for other closures and wall conditions,
                          NAME = {closure}_{boundary}
    /branch/              (optional) R, w, stable, folds
"""

from __future__ import annotations

import math

import h5py
import numpy as np

from plugflow import __version__
from plugflow.io import atomic_path
from plugflow.scene import N_MAX


def _attrs(obj, d: dict):
    for k, v in d.items():
        if v is None:
            v = "none"
        obj.attrs[k] = v


def compared_state(solutions):
    """The state the MD is compared with: the stable converged state with the widest plug
    (None if none); :func:`load_hydro` picks the same one from a file."""
    ok = [s for s in solutions if s.converged and s.stable is not False]
    return max(ok, key=lambda s: s.plug_width) if ok else None


def write_solutions(path, solutions, eps: float | None = None, branch=None, meta=None,
                    conventions=None, variants=None) -> None:
    """Write solutions (and optionally a branch) to ``path``; failed ones keep their status.

    ``conventions``: {name: (hydro parameters {H, f, R, eps}, solutions)} of the same scene
    with the hydro's walls elsewhere; for each, the compared state goes to
    /conventions/NAME (y, n, u, T in units of that H; attrs H, f, R, eps, phases, plug_width).
    ``variants``: the same for other closures and wall conditions ({closure}_{boundary}), in
    /variants/NAME.
    """
    with atomic_path(path) as tmp, h5py.File(tmp, "w") as h5:
        _attrs(h5, {"plugflow_version": __version__, "eps": eps,
                    "units": "y in H, n in n_max, u in sqrt(gH), T in gH, P in n_max g H"})
        if meta:
            _attrs(h5, meta)
        grp = h5.create_group("solutions")
        for i, s in enumerate(solutions):
            g = grp.create_group(f"{i:04d}")
            summary = {k: v for k, v in s.summary(eps).items() if not isinstance(v, dict)}
            _attrs(g, summary)
            if not s.converged:  # attrs only: a failed solve's arrays are no state
                continue
            for name, data, unit in (("y", s.y, "H"), ("n", s.n, "n_max"),
                                     ("v", s.v, "sqrt(eps g H)"), ("tau", s.tau, "eps g H")):
                g.create_dataset(name, data=data).attrs["units"] = unit
            if eps is not None:
                g.create_dataset("u", data=s.u(eps)).attrs["units"] = "sqrt(g H)"
                g.create_dataset("T", data=s.T(eps)).attrs["units"] = "g H"
        groups = [("conventions", k, v) for k, v in (conventions or {}).items()]
        groups += [("variants", k, v) for k, v in (variants or {}).items()]
        for top, name, (hc, sols) in groups:
            best = compared_state(sols)
            g = h5.create_group(f"{top}/{name}")
            _attrs(g, {k: hc[k] for k in ("H", "f", "R", "eps")})
            g.attrs["status"] = "converged" if best is not None else "failed"
            if best is None:
                continue
            _attrs(g, {"phases": best.phases, "plug_width": best.plug_width,
                       "P": best.P(hc["eps"])})
            for key, data in (("y", best.y), ("n", best.n), ("u", best.u(hc["eps"])),
                              ("T", best.T(hc["eps"]))):
                g.create_dataset(key, data=data)
        if branch is not None:
            b = h5.create_group("branch")
            b.create_dataset("R", data=branch.lam)
            b.create_dataset("w", data=branch.s).attrs["units"] = "H"
            b.create_dataset("stable", data=np.asarray(branch.stable, dtype=bool))
            b.create_dataset("folds", data=np.array(branch.folds, dtype=float).reshape(-1, 2))
            _attrs(b, {"status": branch.status, "message": branch.message})


def md_state(solution, H: float, eps: float, g: float = 1.0) -> dict:
    """One converged solution in MD units, as :func:`load_hydro`'s ``conventions`` entries
    (y from the centre in d, n in 1/d^2, u in sqrt(g d), T in g d, P), for the hydro width
    ``H`` and Knudsen parameter ``eps``."""
    n_max = N_MAX
    s = solution
    return {"H": H, "y": s.y * H, "n": s.n * n_max, "u": s.u(eps) * math.sqrt(g * H),
            "T": s.T(eps) * g * H, "P": float(s.P(eps)) * n_max * g * H,
            "plug_width": s.plug_width * H, "phases": int(s.phases)}


def load_hydro(path, H_hydro: float, g: float = 1.0):
    """The stable state with the widest plug from ``path``, in MD units (d, 1/d^2, sqrt(g d),
    g d; y from the centre), scaled with the filled width ``H_hydro``; None if none converged.
    A missing, truncated or foreign file is an :class:`plugflow.io.InputError` naming it.
    """
    from plugflow.io import InputError

    try:
        return _load_hydro(path, H_hydro, g)
    except (OSError, KeyError) as exc:
        raise InputError(f"{path} is not a complete hydro file (plugflow hydro scene --out): "
                         f"{exc}") from None


def _load_hydro(path, H_hydro: float, g: float = 1.0):
    n_max = N_MAX
    with h5py.File(path, "r") as h5:
        best = None
        for name, grp in h5["solutions"].items():
            a = grp.attrs
            if a["status"] != "converged" or str(a.get("stable")) in ("False", "false"):
                continue
            if "u" not in grp:
                continue
            if best is None or a["plug_width"] > best[0]:
                best = (float(a["plug_width"]), name)
        if best is None:
            return None
        grp = h5["solutions"][best[1]]
        return {
            "y": grp["y"][()] * H_hydro, "n": grp["n"][()] * n_max,
            "u": grp["u"][()] * math.sqrt(g * H_hydro), "T": grp["T"][()] * g * H_hydro,
            "plug_width": best[0] * H_hydro, "phases": int(grp.attrs["phases"]),
            "P": _number(grp.attrs.get("P")) * n_max * g * H_hydro,
            "closure": str(h5.attrs.get("closure", "")),
            "boundary": str(h5.attrs.get("boundary", "no-slip")),
            "conventions": _conventions(h5, g, n_max),
            "variants": _conventions(h5, g, n_max, "variants"),
        }


def load_variants(path, g: float = 1.0) -> dict:
    """The ``/variants`` of ``path`` (``plugflow hydro scene --variants`` or ``plugflow hydro
    closure-states --out``): {name: the compared state in MD units as :func:`load_hydro`,
    or None where none converged}. A missing or foreign file is an InputError naming it."""
    from plugflow.io import InputError

    try:
        with h5py.File(path, "r") as h5:
            return _conventions(h5, g, N_MAX, "variants")
    except (OSError, KeyError) as exc:
        raise InputError(f"{path} is not a complete hydro file (plugflow hydro scene or "
                         f"closure-states --out): {exc}") from None


def _number(x) -> float:
    """An HDF5 attribute as a float (NaN where it is missing or "none")."""
    try:
        return float(x)
    except (TypeError, ValueError):
        return float("nan")


def _conventions(h5, g: float, n_max: float, top: str = "conventions") -> dict:
    """The compared state of each width convention (or variant), in MD units as
    :func:`load_hydro`."""
    out = {}
    for name, grp in h5.get(top, {}).items():
        if grp.attrs["status"] != "converged":
            out[name] = None
            continue
        Hc = float(grp.attrs["H"])
        out[name] = {"H": Hc, "y": grp["y"][()] * Hc, "n": grp["n"][()] * n_max,
                     "P": _number(grp.attrs.get("P")) * n_max * g * Hc,
                     "u": grp["u"][()] * math.sqrt(g * Hc), "T": grp["T"][()] * g * Hc,
                     "plug_width": float(grp.attrs["plug_width"]) * Hc,
                     "phases": int(grp.attrs["phases"])}
    return out
