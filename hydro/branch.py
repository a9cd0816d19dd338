"""Branch tracing through folds, and the set of all steady states at given (R, f).

**Method.** A family of solutions is followed in a coordinate ``s`` that grows monotonically
along the branch, with the physical parameter (here R, for Bratu lambda) as an *unknown* of
the boundary-value problem. For the plug branch the coordinate is the plug width w: w grows
while R may turn back, so folds of w(R) are passed without special treatment (a natural
continuation in R would stop at them). Steps adapt: halved on failure, grown on easy success,
and limited so that R changes by at most a set factor per step.

**Stability.** One-phase states below the border are taken as stable (they are the only
state at small R). Along the plug branch stability can only change at a fold (a saddle-node:
a real eigenvalue crosses zero there), and the branch leaves the one-phase border at
w = 0. If R(w) first *decreases* (dR/dw < 0), the small-w plug states coexist with the
stable one-phase state at the same R and are the unstable middle branch of an S-shaped
diagram; past the fold (dR/dw > 0) the plug states are stable. So: a plug state is marked
stable iff dR/dw > 0 at its position. This is the criterion of the seed's Fig. 3; it is a
statement about the steady equations, not a linear stability analysis of the full
time-dependent hydrodynamics.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .closures import get
from .solver import (
    DEFAULT_MAX_NODES,
    DEFAULT_TOL,
    HydroSolution,
    border_point,
    one_phase,
    plug_at_R,
    plug_at_width,
)
from .walls import NO_SLIP, Wall

#: A plug branch ends when its centre is this close to close packing (T -> 0 there).
CLOSE_PACKED = 1e-6
#: Healthy branch points need about 120-300 nodes; a solve that wants far more is at the end of
#: the branch, and letting it grow to the global budget only costs time.
BRANCH_MAX_NODES = 3000


@dataclass
class Branch:
    """A traced family: coordinate ``s`` (plug width w), parameter ``lam`` (R), solutions."""

    s: np.ndarray
    lam: np.ndarray
    solutions: list = field(repr=False)
    stable: np.ndarray = None
    folds: list = field(default_factory=list)
    status: str = "converged"
    message: str = ""

    def as_dict(self) -> dict:
        return {
            "R": self.lam.tolist(),
            "w": self.s.tolist(),
            "stable": [bool(x) for x in self.stable],
            "folds": [{"R": float(r), "w": float(w)} for w, r in self.folds],
            "status": self.status,
            "message": self.message,
        }


def trace(solve_at, s_start: float, s_stop: float, ds: float, guess=None,
          ds_min: float = 1e-5, ds_max: float | None = None, lam_ratio: float = 1.3,
          lam_of=lambda sol: sol.R, max_steps: int = 2000, stop=None):
    """Follow ``solve_at(s, guess) -> solution`` from ``s_start`` to ``s_stop``.

    ``solve_at`` must return an object with ``converged`` and a parameter read by ``lam_of``.
    The step in s is halved when a solve fails or when lambda would change by more than the
    factor ``lam_ratio``, and grown by 1.5 after an easy step; tracing ends early when
    ``stop(solution)`` is true. Returns (s, lam, solutions, message); the message is empty when
    s_stop was reached.
    """
    ds_max = ds_max or 8 * ds
    sign = 1.0 if s_stop > s_start else -1.0
    s_list, lam_list, sols = [], [], []
    s = s_start
    sol = solve_at(s, guess)
    if not sol.converged:
        return np.array([]), np.array([]), [], f"first point s = {s} failed: {sol.message}"
    s_list.append(s), lam_list.append(lam_of(sol)), sols.append(sol)
    message = ""
    for _ in range(max_steps):
        if sign * (s_stop - s) <= 1e-12:
            break
        step = min(ds, abs(s_stop - s))
        trial = solve_at(s + sign * step, sol)
        lam_prev, lam_new = lam_of(sol), lam_of(trial) if trial.converged else None
        jump = (lam_new is not None and lam_prev != 0 and lam_new / lam_prev > 0
                and max(lam_new / lam_prev, lam_prev / lam_new) > lam_ratio)
        if not trial.converged or jump:
            ds = step / 2
            if ds < ds_min:
                message = (f"stopped at s = {s:.6g}: step below {ds_min:g} "
                           f"({trial.message if not trial.converged else 'parameter too steep'})")
                break
            continue
        s += sign * step
        sol = trial
        s_list.append(s), lam_list.append(lam_of(sol)), sols.append(sol)
        ds = min(step * 1.5, ds_max)
        if stop is not None and stop(sol):
            break
    return np.array(s_list), np.array(lam_list), sols, message


def find_folds(s: np.ndarray, lam: np.ndarray, width: int = 3) -> list[tuple[float, float]]:
    """Local extrema of lam(s), each refined by a parabola through the three nearest points.

    An extremum counts only if lam is monotone over ``width`` steps on each side, so that
    round-off wiggles where a branch ends (the solver losing accuracy) are not taken for folds.
    """
    folds = []
    d = np.diff(lam)
    for i in range(width, len(d) - width + 1):
        left, right = d[i - width:i], d[i:i + width]
        if (np.all(left > 0) and np.all(right < 0)) or (np.all(left < 0) and np.all(right > 0)):
            x, y = s[i - 1:i + 2], lam[i - 1:i + 2]
            a, b, c = np.polyfit(x, y, 2)
            xs = -b / (2 * a) if a != 0 else x[1]
            xs = float(np.clip(xs, x[0], x[2]))
            folds.append((xs, float(np.polyval([a, b, c], xs))))
    return folds


def refine_fold(solve_at, s_lo: float, s_hi: float, guess, lam_of=lambda sol: sol.R,
                xtol: float = 1e-7):
    """Locate the extremum of lam(s) in [s_lo, s_hi] by golden-section search.

    Near a fold lam is quadratic in s, so an s accurate to ``xtol`` gives lam to ~xtol^2.
    Returns (s, lam) or None if a solve fails.
    """
    gr = (math.sqrt(5) - 1) / 2
    cache = {}

    def lam_at(x):
        if x not in cache:
            sol = solve_at(x, guess)
            if not sol.converged:
                raise RuntimeError(sol.message)
            cache[x] = lam_of(sol)
        return cache[x]

    try:
        sign = 1.0 if lam_at(0.5 * (s_lo + s_hi)) > 0.5 * (lam_at(s_lo) + lam_at(s_hi)) else -1.0
        a, b = s_lo, s_hi
        c, d = b - gr * (b - a), a + gr * (b - a)
        while abs(b - a) > xtol:
            if sign * lam_at(c) > sign * lam_at(d):
                b, d = d, c
                c = b - gr * (b - a)
            else:
                a, c = c, d
                d = a + gr * (b - a)
        x = 0.5 * (a + b)
        return x, lam_at(x)
    except RuntimeError:
        return None


def refined_folds(solve_at, s, lam, sols, lam_of=lambda sol: sol.R):
    """:func:`find_folds`, then each fold polished by :func:`refine_fold` (kept if it fails)."""
    out = []
    for s_f, lam_f in find_folds(s, lam):
        i = int(np.clip(np.searchsorted(s, s_f), 1, len(s) - 1))
        lo, hi = s[max(i - 2, 0)], s[min(i + 1, len(s) - 1)]
        r = refine_fold(solve_at, lo, hi, sols[i - 1], lam_of)
        out.append(r if r is not None else (s_f, lam_f))
    return out


def plug_branch(f: float, closure="enskog", gap: float = 0.0, w_stop: float = 0.9,
                R_max: float = 1e6, w_start: float = 2e-3, dw: float = 2e-3,
                tol: float = DEFAULT_TOL, max_nodes: int = BRANCH_MAX_NODES,
                wall: Wall = NO_SLIP) -> Branch:
    """The two-phase branch R(w) at density f, from w = ``w_start`` until w_stop or R_max.

    ``wall``: the boundary conditions (:mod:`hydro.walls`); with kinetic conditions the branch
    is that of fixed eps (R varied through r at fixed H, as in the seed's Fig. 3).

    >>> b = plug_branch(0.5, gap=0.022, w_stop=0.1)
    >>> len(b.folds), bool(b.stable[0]), bool(b.stable[-1])  # unstable small plugs, then stable
    (1, False, True)
    """
    c = get(closure)
    if gap > 0:
        # the fold sits at w ~ gap (hydro/README.md, small-w expansion): resolve it
        w_start, dw = min(w_start, gap / 10), min(dw, gap / 10)

    def solve_at(w, guess):
        return plug_at_width(w, f, c, gap, tol, max_nodes, guess=guess, wall=wall)

    def stop(sol):
        return sol.R > R_max or sol.n_max_profile > 1.0 - CLOSE_PACKED

    s, lam, sols, msg = trace(solve_at, w_start, w_stop, dw, ds_max=0.02, ds_min=1e-4, stop=stop)
    if len(lam) and lam[-1] > R_max:
        msg = f"reached R_max = {R_max:g} at w = {s[-1]:.4g}"
    elif sols and sols[-1].n_max_profile > 1.0 - CLOSE_PACKED:
        msg = (f"the plug centre reached close packing (n = {sols[-1].n_max_profile:.7f}) at "
               f"w = {s[-1]:.4g}, R = {lam[-1]:.6g}: T -> 0 there, and the solver finds no "
               "wider plug in this closure")
    elif msg and sols:
        msg += (f"; last state: plug centre at n = {sols[-1].n_max_profile:.4f}, "
                f"w = {s[-1]:.4g}, R = {lam[-1]:.6g}")
        if gap > 0:
            msg += (f" (with gap = {gap:g} the solid density n_fluid + gap reaches close packing "
                    "at finite pressure, where G and F_k diverge: the gap model ends there)")
    stable = _stability(s, lam)
    for sol, st in zip(sols, stable, strict=True):
        sol.stable = bool(st)
    status = "converged" if len(s) > 1 else "failed"
    folds = refined_folds(solve_at, s, lam, sols)
    return Branch(s=s, lam=lam, solutions=sols, stable=stable, folds=folds,
                  status=status, message=msg)


def _stability(s, lam):
    if len(s) < 2:
        return np.zeros(len(s), bool)
    dl = np.gradient(lam, s)
    return dl > 0


def solve(R: float, f: float, closure="enskog", gap: float = 0.0, tol: float = DEFAULT_TOL,
          max_nodes: int = DEFAULT_MAX_NODES, branch: Branch | None = None,
          wall: Wall = NO_SLIP) -> list:
    """Every steady state at (R, f): the one-phase state if R <= R_c(f), and each plug state
    where the plug branch R(w) crosses R (found on the traced branch, then solved at fixed R).

    Returns a list of :class:`HydroSolution` ordered by plug width. A state the solver found on
    the branch but could not polish at fixed R is returned with status ``failed``. Where no
    state is found the list holds one entry with status ``no_solution`` and the reason: for
    f >= n_eta there is no one-phase state and the plug branch, which this solver traces from
    the phase border, does not exist (plug states there are not computed); above the end of
    the branch the plug centre has reached close packing. If the phase border itself cannot be
    computed (e.g. ``max_nodes`` too small), the one entry has status ``failed``.

    >>> [s.phases for s in solve(300.0, 0.5)]
    [1]
    """
    c = get(closure)
    out: list[HydroSolution] = []
    b = border_point(f, c, tol, max_nodes, wall=wall)
    if b.status == "no_solution":
        b.message += ("; plug states at f >= n_eta are not computed (the plug branch is traced "
                      "from the phase border, which does not exist here)")
        b.R = R
        return [b]
    if not b.converged:
        # without R_c(f) the states cannot be told apart: report the failure, not "no state"
        b.status = "failed"
        b.message = f"the phase border R_c(f = {f:g}) could not be computed: {b.message}"
        b.R = R
        return [b]
    R_c = b.R
    if R <= R_c:
        s = one_phase(R, f, c, tol, max_nodes, gap=gap, wall=wall)
        if not s.converged and R > 0.5 * R_c:
            # near the border the continuation from the border solution is the better start
            s = one_phase(R, f, c, tol, max_nodes, guess=b, gap=gap, wall=wall)
        s.stable = True
        out.append(s)
    if branch is None:
        branch = plug_branch(f, c, gap, R_max=max(10 * R, 1e3), tol=tol, wall=wall)
    w, lam = branch.s, branch.lam
    for i in range(len(w) - 1):
        if (lam[i] - R) * (lam[i + 1] - R) <= 0 and lam[i] != lam[i + 1]:
            t = (R - lam[i]) / (lam[i + 1] - lam[i])
            g = branch.solutions[i] if t < 0.5 else branch.solutions[i + 1]
            s = plug_at_R(R, f, g, c, gap, tol, max_nodes, wall=wall)
            if s.converged and any(abs(s.plug_width - o.plug_width) < 1e-6
                                   for o in out if o.phases == 2):
                continue
            s.stable = bool(branch.stable[i] if t < 0.5 else branch.stable[i + 1])
            out.append(s)
    if not out:
        y = np.linspace(-0.5, 0.5, 3)
        why = (f"R = {R:g} is above R_c = {R_c:.6g} and beyond the traced plug branch "
               f"(R up to {lam.max() if len(lam) else float('nan'):.6g}): {branch.message}")
        out.append(HydroSolution("no_solution", why, 2, R, f, c.name, gap, y, y * 0 + f,
                                 y * 0, y * 0, float("nan")))
    return sorted(out, key=lambda x: x.plug_width)


def bistable_window(branch: Branch, R_c: float):
    """(R_fold, R_c) if the branch folds below R_c, else None."""
    lows = [r for _, r in branch.folds if r < R_c]
    return (min(lows), R_c) if lows else None


def md_geometry(scenes) -> dict:
    """What ``plugflow hydro branch`` needs to trace the w(R) of one MD figure's scenes
    (:class:`plugflow.scene.Scene` of one geometry): the filled-width f and eps, the rough
    wall's disk spacing, and R_max = 1.3 times the largest R of the scenes."""
    from .walls import rough_wall_spacing

    hyd = [s.hydro() for s in scenes]
    if len({(s.N, s.f, s.L_over_H, s.walls) for s in scenes}) != 1:
        raise ValueError("figures.md_branches: the scenes of one w(R) figure must share N, f, "
                         "L/H and walls")
    s0 = scenes[0]
    spacing = rough_wall_spacing(s0.L) if s0.walls == "rough" else 1.0
    return {"f": hyd[0]["f"], "eps": hyd[0]["eps"], "spacing": spacing,
            "R_max": 1.3 * max(h["R"] for h in hyd)}
