"""Solver knobs against accuracy: ``solve_bvp`` tolerance and mesh cap, error against CPU time.

The hydrodynamic solution of a scene is solved once with a tight tolerance (the reference) and
then once per setting of each knob; the error is measured on what users read, as for the MD
knobs (:mod:`analysis.accuracy`): relative rms differences of the density, velocity and
temperature profiles at the setting's mesh nodes, the plug width (in units of H) and the flow
rate, the largest over all steady states of the scene. A setting that loses or gains a state, or
fails, has error NaN and its status says why. The rows have the keys of
:func:`analysis.accuracy.errors` plus ``knob``, ``value``, ``default``, ``cost`` (CPU seconds),
``noise`` (0: the solver is deterministic) and ``status``.

>>> rows = study(100.0, 0.3, tols=(1e-3,), max_nodes=(), ref_tol=1e-8)
>>> rows[0]["knob"], rows[0]["status"], rows[0]["error"] < 1e-3
('hydro_tol', 'ok', True)
"""

from __future__ import annotations

import math
import time

import numpy as np

from .branch import solve
from .solver import DEFAULT_MAX_NODES, DEFAULT_TOL

TOLS = (1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7)
MAX_NODES = (60, 100, 300, 1000, DEFAULT_MAX_NODES)


def _errors(sols, ref) -> dict:
    nan = {k: math.nan for k in ("n_rms_relative", "u_rms_relative", "T_rms_relative",
                                 "plug_width_error", "flow_rate_relative", "error")}
    bad = [s for s in sols if s.status not in ("converged", "no_solution")]
    if bad:
        return dict(nan, status=f"{bad[0].status}: {bad[0].message}")
    if [s.status for s in sols] != [s.status for s in ref]:
        return dict(nan, status=f"{len(sols)} states where the reference has {len(ref)}")
    if ref[0].status == "no_solution":
        return dict(nan, status="no steady state at this scene")
    out = {k: 0.0 for k in nan}
    for s, r in zip(sols, ref, strict=True):
        for key, a, b in (("n", s.n, r.n), ("u", s.v, r.v), ("T", s.tau, r.tau)):
            # at the setting's own mesh nodes (what hydro.h5 holds), against the reference
            # interpolated there: its mesh is fine enough that its interpolation error is
            # below the differences measured
            d = a - np.interp(s.y, r.y, b)
            e = float(np.sqrt(np.mean(d**2)) / np.max(np.abs(b)))
            out[f"{key}_rms_relative"] = max(out[f"{key}_rms_relative"], e)
        out["plug_width_error"] = max(out["plug_width_error"], abs(s.plug_width - r.plug_width))
        out["flow_rate_relative"] = max(out["flow_rate_relative"],
                                        abs(s.flow_rate - r.flow_rate) / abs(r.flow_rate))
    out["error"] = max(out["n_rms_relative"], out["u_rms_relative"], out["T_rms_relative"])
    out["status"] = "ok"
    return out


def _timed(fn):
    t0 = time.process_time()
    res = fn()
    return res, time.process_time() - t0


def study(R: float, f: float, closure: str = "enskog", gap: float = 0.0, tols=TOLS,
          max_nodes=MAX_NODES, default_tol: float = DEFAULT_TOL, ref_tol: float = 1e-9,
          progress=None) -> list[dict]:
    """Rows for the knobs ``hydro_tol`` (at the default mesh cap) and ``hydro_max_nodes`` (at
    the default tolerance), each against a solve at ``ref_tol``."""
    ref, ref_cost = _timed(lambda: solve(R, f, closure, gap, ref_tol))
    if any(s.status == "failed" for s in ref):
        raise RuntimeError(f"the reference solve at tol {ref_tol:g} failed: {ref[0].message}")
    plan = ([("hydro_tol", t, t == default_tol, dict(tol=t)) for t in tols]
            + [("hydro_max_nodes", m, m == DEFAULT_MAX_NODES,
                dict(tol=default_tol, max_nodes=m)) for m in max_nodes])
    rows = []
    for knob, value, default, kw in plan:
        sols, cost = _timed(lambda kw=kw: solve(R, f, closure, gap, **kw))
        row = {"knob": knob, "value": float(value), "default": bool(default), "cost": cost,
               "noise": 0.0, "reference_tol": ref_tol, "reference_cost": ref_cost}
        row.update(_errors(sols, ref))
        rows.append(row)
        if progress:
            progress(f"{knob} = {value:g}: error {row['error']:.3g}, {cost:.3g} CPU s "
                     f"({row['status']})")
    return rows
