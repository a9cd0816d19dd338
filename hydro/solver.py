r"""Steady granular Poiseuille flow: one-phase and fluid-solid (plug) solutions.

Equations (MODEL.md section 2, scaled; prime = d/dy, y in [-1/2, 1/2])::

    fluid:  eps (sqrt(T) F_eta u')' + n = 0
            (sqrt(T) F_k T')' + (1/4) sqrt(T) F_eta u'^2 - R n^2 G T^{3/2} = 0
    solid:  u = const,  (sqrt(T) F_k T')' - R n^2 G T^{3/2} = 0
    both:   n T Z(n) = P,  int n dy = f,  wall conditions at y = +-1/2 (hydro/walls.py;
            no-slip walls: T' = 0, u = 0)

**The eps scaling.** With tau = eps T, v = sqrt(eps) u and Pi = eps P the equations become

    (sqrt(tau) F_eta v')' + n = 0
    (sqrt(tau) F_k tau')' + (1/4) sqrt(tau) F_eta v'^2 - R n^2 G tau^{3/2} = 0
    n tau Z(n) = Pi

(every term of the energy equation scales as eps^{-3/2}, the momentum equation as eps^{1/2}),
so n(y), the phase border R_c(f) and the plug width w(R, f) depend on (R, f) only. This module
solves the eps-free problem; :class:`HydroSolution` restores u, T, P for any eps.

**The first-order system** (symmetric, solved on [0, 1/2]). The shear stress is the weight of
the slab between the centre and y, m(y) = int_0^y n dy (it holds in either phase), and the
fluidity phi = 1/F_eta vanishes at n_eta, so nothing diverges at the interface::

    tau' = q / (sqrt(tau) F_k(n))                            q = sqrt(tau) F_k tau' (heat flux)
    q'   = R n^2 G tau^{3/2} - m^2 phi / (4 sqrt(tau))
    m'   = n
    v'   = -m phi(n) / sqrt(tau)

with n = n(Pi / tau) from the equation of state n Z(n) = Pi / tau (inverted once per closure,
``Closure.n_of_h``), q(0) = m(0) = 0 (symmetry), m(1/2) = f/2 (mass), and at the wall the two
conditions of the scene's wall (:mod:`hydro.walls`): q(1/2) = 0 and v(1/2) = 0 for no-slip
walls; slip heating q = v m / 4 and the slip law Phi(v / sqrt(tau)) Pi = eps m for kinetic
walls.

**The plug.** For |y| < y_i the solid equations hold (no viscous heating, v = const). The plug
interval [0, y_i] and the fluid interval [y_i, 1/2] are both mapped onto s in [0, 1] and solved
as one system; n = n_eta on both sides of the interface, q and m are continuous (T is then
continuous too, since P is uniform). With the ``gap`` option the plug's density is
n_fluid(P, T) + gap, where n_fluid solves n T Z(n) = P: the plug's state variable is that
fluid-equivalent density, so T stays continuous while n jumps by ``gap``.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_bvp

from plugflow.scene import N_ETA

from .closures import Closure, get
from .walls import NO_SLIP, Wall

#: Default solve_bvp tolerance and node budget; see the tolerance study in hydro/README.md.
DEFAULT_TOL = 1e-5
DEFAULT_MAX_NODES = 20000
#: A guess handed from one solve to the next is resampled onto this many nodes, because
#: solve_bvp never removes nodes and continuation would otherwise grow the mesh without end.
GUESS_NODES = 120



class HydroError(RuntimeError):
    """Invalid input to the hydrodynamic solver."""


#: summary keys that describe the state itself (null for a solve that did not converge)
STATE_KEYS = ("plug_width", "n_center", "n_wall", "v0", "tau0", "Pi", "flow_rate_scaled",
              "v_wall", "u0", "T0", "P", "T_wall", "u_wall", "flow_rate")


@dataclass
class HydroSolution:
    """One steady state, eps-free (tau = eps T, v = sqrt(eps) u, Pi = eps P).

    Attributes
    ----------
    status : ``"converged"`` or ``"failed"`` (a failed solution is never written as converged)
    message : solver message, or why it failed
    phases : 1 (fluid everywhere) or 2 (plug in the middle, fluid at the walls)
    R, f, closure, gap : the parameters
    y : grid on [-1/2, 1/2] (channel width units)
    n : density / n_max;  v : sqrt(eps) u / sqrt(g H);  tau : eps T / (g H)
    Pi : eps P / (n_max g H)
    y_interface : |y| of the fluid-solid interfaces (0 for one phase)
    residual : largest relative residual solve_bvp reported
    stable : True/False from the branch (see :mod:`hydro.branch`), None if not known
    """

    status: str
    message: str
    phases: int
    R: float
    f: float
    closure: str
    gap: float
    y: np.ndarray
    n: np.ndarray
    v: np.ndarray
    tau: np.ndarray
    Pi: float
    y_interface: float = 0.0
    residual: float = float("nan")
    nodes: int = 0
    seconds: float = 0.0
    stable: bool | None = None
    boundary: str = "no-slip"
    _raw: object = field(default=None, repr=False, compare=False)

    @property
    def converged(self) -> bool:
        return self.status == "converged"

    @property
    def plug_width(self) -> float:
        """Total width of the region with n >= n_eta, in units of H."""
        return 2.0 * self.y_interface

    @property
    def n_max_profile(self) -> float:
        return float(np.max(self.n))

    def u(self, eps: float) -> np.ndarray:
        """Velocity in units of sqrt(g H)."""
        return self.v / math.sqrt(eps)

    def T(self, eps: float) -> np.ndarray:
        """Granular temperature in units of g H."""
        return self.tau / eps

    def P(self, eps: float) -> float:
        return self.Pi / eps

    @property
    def v0(self) -> float:
        return float(np.interp(0.0, self.y, self.v))

    @property
    def tau0(self) -> float:
        return float(np.interp(0.0, self.y, self.tau))

    @property
    def flow_rate(self) -> float:
        """Q = int n v dy (eps-free; divide by sqrt(eps) for units of n_max H sqrt(gH))."""
        return float(np.trapezoid(self.n * self.v, self.y))

    @property
    def mass(self) -> float:
        return float(np.trapezoid(self.n, self.y))

    def summary(self, eps: float | None = None) -> dict:
        """JSON-ready scalars (the keys of ``plugflow hydro solve --json``)."""
        out = {
            "status": self.status,
            "message": self.message,
            "phases": self.phases,
            "plug_width": self.plug_width,
            "stable": self.stable,
            "R": self.R,
            "f": self.f,
            "closure": self.closure,
            "gap": self.gap,
            "n_center": float(np.interp(0.0, self.y, self.n)),
            "n_wall": float(self.n[-1]),
            "residual": self.residual,
            "nodes": self.nodes,
            "v0": self.v0,
            "tau0": self.tau0,
            "Pi": self.Pi,
            "flow_rate_scaled": self.flow_rate,
            "boundary": self.boundary,
            "v_wall": float(self.v[-1]),
        }
        if eps is not None:
            out.update(eps=eps, u0=self.v0 / math.sqrt(eps), T0=self.tau0 / eps,
                       P=self.Pi / eps, T_wall=float(self.tau[-1]) / eps,
                       u_wall=float(self.v[-1]) / math.sqrt(eps),
                       flow_rate=self.flow_rate / math.sqrt(eps))
        else:
            out.update(u0=None, T0=None, P=None)
        if not self.converged:
            # the numbers of a failed solve are the solver's last iterate, not a state (e.g.
            # v0 = -1.7e141 at f = 0.001, R = 300): null, so that nothing reads them as one
            for k in STATE_KEYS:
                if k in out:
                    out[k] = None
        return out


# --------------------------------------------------------------------------------------------
# right-hand sides
# --------------------------------------------------------------------------------------------
def _density(c: Closure, tau, Pi):
    """Fluid(-equivalent) density from the equation of state n tau Z(n) = Pi."""
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        return c.n_of_h(Pi / np.maximum(tau, 1e-300))


def _fluid_rhs(c: Closure, tau, q, m, Pi, R):
    tau = np.maximum(tau, 1e-300)
    n = _density(c, tau, Pi)
    st = np.sqrt(tau)
    phi = c.fluidity(n)
    dtau = q / (st * c.F_k(n))
    dq = R * n * n * c.G(n) * tau * st - m * m * phi / (4.0 * st)
    return dtau, dq, n, -m * phi / st


def _solid_rhs(c: Closure, tau, q, m, Pi, R, gap):
    tau = np.maximum(tau, 1e-300)
    n = np.minimum(_density(c, tau, Pi), 1.0 - gap - 1e-12) + gap
    st = np.sqrt(tau)
    dtau = q / (st * c.F_k(n))
    dq = R * n * n * c.G(n) * tau * st
    return dtau, dq, n


def _check(R, f, gap):
    if not (np.isfinite(f) and 0.0 < f < 1.0):
        raise HydroError(f"f = {f} is outside the allowed range (0, 1)")
    if R is not None and not (np.isfinite(R) and R > 0):
        raise HydroError(f"R = {R} must be positive and finite")
    if not (0.0 <= gap < 1.0 - N_ETA):
        raise HydroError(f"gap = {gap} is outside the allowed range [0, {1 - N_ETA:.3f})")


def _resample(x_old, y_old, nodes=GUESS_NODES):
    """Interpolate a previous solution onto a fresh, modest mesh (see GUESS_NODES)."""
    x = np.linspace(x_old[0], x_old[-1], nodes)
    return x, np.array([np.interp(x, x_old, row) for row in y_old])


# --------------------------------------------------------------------------------------------
# one phase
# --------------------------------------------------------------------------------------------
def uniform_guess(R: float, f: float, closure="enskog", nodes: int = 41):
    """The small-R asymptotic solution, used as initial guess.

    For R -> 0 conduction flattens T, so n = f, m = f y and, from the global energy balance
    int (1/4) m^2 phi/sqrt(tau) = int R f^2 G tau^{3/2},

        tau_0^2 = 1 / (48 R G(f) F_eta(f)),   v = f (1/4 - y^2) / (2 sqrt(tau_0) F_eta(f)).

    Returns (x, Y, Pi) on [0, 1/2] with Y rows (tau, q, m, v).
    """
    c = get(closure)
    x = np.linspace(0.0, 0.5, nodes)
    fa = np.asarray(f)
    G, phi = float(c.G(fa)), float(c.fluidity(fa))
    tau0 = math.sqrt(phi / (48.0 * R * G))
    st = math.sqrt(tau0)
    q = R * f * f * G * tau0 * st * x - f * f * x**3 * phi / (12.0 * st)
    Y = np.vstack([np.full_like(x, tau0), q, f * x, f * phi / (2 * st) * (0.25 - x * x)])
    return x, Y, f * tau0 * float(c.Z(fa))


def _one_phase_raw(R, f, c, x, Y, Pi, tol, max_nodes, border=False, wall: Wall = NO_SLIP):
    def fun(s, Yv, p):
        Pi_, R_ = (p[0], p[1]) if border else (p[0], R)
        return np.vstack(_fluid_rhs(c, Yv[0], Yv[1], Yv[2], Pi_, R_))

    def bc(ya, yb, p):
        res = [ya[1], ya[2], *wall.residuals(yb[0], yb[1], yb[2], yb[3], p[0]),
               yb[2] - 0.5 * f]
        if border:
            res.append(ya[0] * c.h(N_ETA) - p[0])  # tau(0) = Pi / h(n_eta): n(0) = n_eta
        return np.array(res)

    p0 = [Pi, R] if border else [Pi]
    with np.errstate(all="ignore"):
        return solve_bvp(fun, bc, x, Y, p=p0, tol=tol, max_nodes=max_nodes)


def _mirror(x, rows):
    """Extend a profile on [0, 1/2] to [-1/2, 1/2] (even in y)."""
    y = np.concatenate([-x[::-1], x[1:]])
    return y, [np.concatenate([r[::-1], r[1:]]) for r in rows]


def _one_phase_result(raw, R, f, c, gap, t0, border=False, wall: Wall = NO_SLIP) -> HydroSolution:
    Pi = float(raw.p[0])
    R_ = float(raw.p[1]) if border else R
    tau = raw.y[0]
    n = _density(c, tau, Pi)
    y, (n_, v_, tau_) = _mirror(raw.x, [n, raw.y[3], tau])
    ok = bool(raw.success) and np.all(np.isfinite(raw.y)) and Pi > 0 and np.all(tau > 0)
    msg = raw.message
    if ok and np.max(n) > N_ETA * (1 + 1e-6) and not border and not c.single_phase:
        ok, msg = False, (f"the one-phase solution would need n = {np.max(n):.4f} > n_eta "
                          f"= {N_ETA:.4f} at the centre: R = {R_:.6g} is above the phase border")
    return HydroSolution(
        status="converged" if ok else "failed", message=msg, phases=1, R=R_, f=f,
        closure=c.name, gap=gap, y=y, n=n_, v=v_, tau=tau_, Pi=Pi,
        residual=float(np.max(raw.rms_residuals)) if raw.rms_residuals is not None else np.nan,
        nodes=len(raw.x), seconds=time.perf_counter() - t0, boundary=wall.kind, _raw=raw,
    )


def one_phase(R: float, f: float, closure="enskog", tol: float = DEFAULT_TOL,
              max_nodes: int = DEFAULT_MAX_NODES, guess: HydroSolution | None = None,
              gap: float = 0.0, wall: Wall = NO_SLIP,
              _continuation: bool = True) -> HydroSolution:
    """The one-phase steady state at (R, f): fluid everywhere, n < n_eta.

    Starts from ``guess`` (a neighbouring solution) or from the small-R asymptotics
    (:func:`uniform_guess`); if that fails, continues in R from a small R upward. With kinetic
    wall conditions (:mod:`hydro.walls`) that need it, it continues in the wall's eps from the
    no-slip state.

    >>> s = one_phase(10.0, 0.3)
    >>> s.status, round(s.mass, 6)
    ('converged', 0.3)
    """
    _check(R, f, gap)
    c = get(closure)
    t0 = time.perf_counter()
    if guess is not None:
        x, Y = _resample(guess._raw.x, guess._raw.y)
        raw = _one_phase_raw(R, f, c, x, Y, guess.Pi, tol, max_nodes, wall=wall)
    else:
        x, Y, Pi = uniform_guess(R, f, c)
        raw = _one_phase_raw(R, f, c, x, Y, Pi, tol, max_nodes, wall=wall)
    res = _one_phase_result(raw, R, f, c, gap, t0, wall=wall)
    if res.converged or "above the phase border" in res.message:
        return res
    if wall.kind != "no-slip":
        if not _continuation:
            return res
        start = one_phase(R, f, c, tol, max_nodes, guess=guess, gap=gap)
        if not start.converged:
            return start
        return _continue_in_wall(
            start, wall, lambda w, g: one_phase(R, f, c, tol, max_nodes, guess=g, gap=gap,
                                                wall=w, _continuation=False))
    # continuation in R from the small-R limit, where the asymptotic guess is exact
    R_k = min(R, 1.0)
    x, Y, Pi = uniform_guess(R_k, f, c)
    raw = _one_phase_raw(R_k, f, c, x, Y, Pi, tol, max_nodes)
    factor = 2.0
    while raw.success and R_k < R:
        R_next = min(R, R_k * factor)
        x, Y = _resample(raw.x, raw.y)
        trial = _one_phase_raw(R_next, f, c, x, Y, raw.p[0], tol, max_nodes)
        if trial.success:
            raw, R_k = trial, R_next
            factor = min(factor * 1.5, 4.0)
        else:
            factor = math.sqrt(factor)
            if factor < 1.0005:
                break
    res = _one_phase_result(raw, R_k, f, c, gap, t0)
    if R_k < R:
        res.status = "failed"
        res.message = f"continuation in R stalled at R = {R_k:.6g} < {R:.6g}: {raw.message}"
        res.R = R
    return res


# --------------------------------------------------------------------------------------------
# phase border
# --------------------------------------------------------------------------------------------
def border_point(f: float, closure="enskog", tol: float = DEFAULT_TOL,
                 max_nodes: int = DEFAULT_MAX_NODES, guess: HydroSolution | None = None,
                 wall: Wall = NO_SLIP):
    """R_c(f): the R at which the one-phase maximum (centre) density reaches n_eta.

    Returns the border solution (its ``R`` is R_c). For f >= n_eta no one-phase state exists
    at any R (the mean density alone exceeds n_eta): status ``"no_solution"``. With kinetic
    wall conditions R_c depends on the wall's eps too.
    """
    _check(None, f, 0.0)
    c = get(closure)
    t0 = time.perf_counter()
    if f >= N_ETA:
        y = np.linspace(-0.5, 0.5, 3)
        return HydroSolution("no_solution", f"f = {f} >= n_eta = {N_ETA:.6f}: every steady "
                             "state has a plug", 1, 0.0, f, c.name, 0.0, y, y * 0 + f, y * 0,
                             y * 0, float("nan"))
    if guess is None:
        guess = _approach_border(f, c, tol, max_nodes, wall)
        if not guess.converged:
            return guess
    x, Y = _resample(guess._raw.x, guess._raw.y)
    raw = _one_phase_raw(guess.R, f, c, x, Y, guess.Pi, tol, max_nodes, border=True, wall=wall)
    return _one_phase_result(raw, None, f, c, 0.0, t0, border=True, wall=wall)


def _approach_border(f, c, tol, max_nodes, wall: Wall = NO_SLIP):
    """One-phase solutions at growing R until the centre density nears n_eta.

    The last one below the border, with R extrapolated linearly in n_centre, is the guess for
    the border problem.
    """
    R, prev = 1.0, None
    sol = one_phase(R, f, c, tol, max_nodes, wall=wall)
    while sol.converged and sol.n.max() < N_ETA - 0.02:
        prev = sol
        R *= 2.0
        sol = one_phase(R, f, c, tol, max_nodes, guess=prev, wall=wall)
        if R > 1e12:
            sol.status, sol.message = "failed", "no border found below R = 1e12"
            return sol
    if not sol.converged or sol.n.max() >= N_ETA:
        if prev is None:
            return sol
        # bisect between prev (below) and R (above or failed)
        lo, hi = prev, R
        for _ in range(40):
            Rm = math.sqrt(lo.R * hi)
            s = one_phase(Rm, f, c, tol, max_nodes, guess=lo, wall=wall)
            if s.converged:
                lo = s
                if s.n.max() > N_ETA - 0.02:
                    break
            else:
                hi = Rm
        sol = lo
    return sol


def border(fs, closure="enskog", tol: float = DEFAULT_TOL, max_nodes: int = DEFAULT_MAX_NODES,
           wall: Wall = NO_SLIP):
    """R_c for each f (continuation in f from one border point to the next).

    Returns a list of border solutions in the order of ``fs``.
    """
    fs = [float(x) for x in fs]
    order = np.argsort(fs)
    out = [None] * len(fs)
    prev = None
    for i in order:
        f = fs[i]
        s = None
        if prev is not None and f < N_ETA:
            guess = prev
            s = border_point(f, closure, tol, max_nodes, guess=guess, wall=wall)
            if not s.converged:
                s = None
        if s is None:
            s = border_point(f, closure, tol, max_nodes, wall=wall)
        out[i] = s
        if s.converged:
            prev = s
    return out


# --------------------------------------------------------------------------------------------
# two phases: plug on [0, y_i], fluid on [y_i, 1/2], both mapped onto s in [0, 1]
# rows: 0 tau_p, 1 q_p, 2 m_p | 3 tau_f, 4 q_f, 5 m_f, 6 v_f
# --------------------------------------------------------------------------------------------
def _two_phase_raw(f, c, gap, s, Y, p0, tol, max_nodes, R=None, y_i=None, wall=NO_SLIP):
    """Solve with either R fixed (unknowns Pi, y_i) or y_i fixed (unknowns Pi, R)."""

    def unpack(p):
        return (p[0], R, p[1]) if R is not None else (p[0], p[1], y_i)

    def fun(sv, Yv, p):
        Pi, R_, yi = unpack(p)
        a, b = yi, 0.5 - yi
        dtp, dqp, n_p = _solid_rhs(c, Yv[0], Yv[1], Yv[2], Pi, R_, gap)
        dtf, dqf, n_f, dvf = _fluid_rhs(c, Yv[3], Yv[4], Yv[5], Pi, R_)
        return np.vstack([a * dtp, a * dqp, a * n_p, b * dtf, b * dqf, b * n_f, b * dvf])

    def bc(ya, yb, p):
        Pi = p[0]
        tau_i = Pi / c.h(N_ETA)  # n = n_eta (fluid side) and n_eta + gap (solid side)
        return np.array([
            ya[1], ya[2],                           # symmetry at the centre
            yb[0] - tau_i, ya[3] - tau_i,           # interface density on both sides
            ya[4] - yb[1], ya[5] - yb[2],           # heat flux and stress continuous
            *wall.residuals(yb[3], yb[4], yb[5], yb[6], Pi),   # wall: heat flux, slip
            yb[5] - 0.5 * f,                        # mass
        ])

    with np.errstate(all="ignore"):
        return solve_bvp(fun, bc, s, Y, p=p0, tol=tol, max_nodes=max_nodes)


def _two_phase_result(raw, f, c, gap, t0, R=None, y_i=None, wall=NO_SLIP) -> HydroSolution:
    Pi = float(raw.p[0])
    R_, yi = (R, float(raw.p[1])) if R is not None else (float(raw.p[1]), y_i)
    s = raw.x
    tp, tf = raw.y[0], raw.y[3]
    n_p = np.minimum(_density(c, tp, Pi), 1 - gap - 1e-12) + gap
    n_f = _density(c, tf, Pi)
    v_f = raw.y[6]
    x = np.concatenate([yi * s, yi + (0.5 - yi) * s[1:]])
    n = np.concatenate([n_p, n_f[1:]])
    tau = np.concatenate([tp, tf[1:]])
    v = np.concatenate([np.full_like(s, v_f[0]), v_f[1:]])
    y, (n_, v_, tau_) = _mirror(x, [n, v, tau])
    ok = bool(raw.success) and np.all(np.isfinite(raw.y)) and Pi > 0 and np.all(tau > 0)
    msg = raw.message
    if ok and not (0.0 < yi < 0.5):
        ok, msg = False, f"interface at y = {yi:.4g} outside (0, 1/2)"
    if ok and R_ <= 0:
        ok, msg = False, f"R = {R_:.4g} <= 0 on this branch"
    if ok and (np.min(n_p) < N_ETA + gap - 1e-6 or np.max(n_f) > N_ETA + 1e-6):
        ok, msg = False, "not a fluid-solid state: the plug is not denser than n_eta everywhere"
    return HydroSolution(
        status="converged" if ok else "failed", message=msg, phases=2, R=float(R_), f=f,
        closure=c.name, gap=gap, y=y, n=n_, v=v_, tau=tau_, Pi=Pi, y_interface=float(yi),
        residual=float(np.max(raw.rms_residuals)) if raw.rms_residuals is not None else np.nan,
        nodes=len(raw.x), seconds=time.perf_counter() - t0, boundary=wall.kind, _raw=raw,
    )


def _two_phase_guess_from_border(b: HydroSolution, y_i: float, nodes: int = GUESS_NODES):
    """Split a border solution (n(0) = n_eta) into a thin plug and the fluid around it."""
    raw = b._raw
    s = np.linspace(0.0, 1.0, nodes)
    yp, yf = y_i * s, y_i + (0.5 - y_i) * s
    ev = lambda yy: np.array([np.interp(yy, raw.x, r) for r in raw.y])  # noqa: E731
    P, F = ev(yp), ev(yf)
    Y = np.vstack([P[0], P[1], P[2], F[0], F[1], F[2], F[3]])
    return s, Y


def plug_at_width(w: float, f: float, closure="enskog", gap: float = 0.0,
                  tol: float = DEFAULT_TOL, max_nodes: int = DEFAULT_MAX_NODES,
                  guess: HydroSolution | None = None, wall: Wall = NO_SLIP) -> HydroSolution:
    """The two-phase state whose plug has total width ``w`` (units of H); R is the unknown.

    Parametrising by w is what lets :func:`hydro.branch.plug_branch` pass through folds of
    w(R): w increases monotonically along the branch while R turns back.
    """
    _check(None, f, gap)
    if not (0.0 < w < 1.0):
        raise HydroError(f"plug width w = {w} is outside (0, 1)")
    c = get(closure)
    t0 = time.perf_counter()
    y_i = 0.5 * w
    if guess is None:
        b = border_point(f, c, tol, max_nodes, wall=wall)
        if not b.converged:
            return b
        s, Y = _two_phase_guess_from_border(b, y_i)
        p0 = [b.Pi, b.R]
    else:
        s, Y = _resample(guess._raw.x, guess._raw.y)
        p0 = [guess.Pi, guess.R]
    raw = _two_phase_raw(f, c, gap, s, Y, p0, tol, max_nodes, y_i=y_i, wall=wall)
    return _two_phase_result(raw, f, c, gap, t0, y_i=y_i, wall=wall)


def plug_at_R(R: float, f: float, guess: HydroSolution, closure="enskog", gap: float = 0.0,
              tol: float = DEFAULT_TOL, max_nodes: int = DEFAULT_MAX_NODES,
              wall: Wall = NO_SLIP) -> HydroSolution:
    """The two-phase state at fixed R nearest to ``guess`` (the plug width is the unknown)."""
    _check(R, f, gap)
    c = get(closure)
    t0 = time.perf_counter()
    s, Y = _resample(guess._raw.x, guess._raw.y)
    raw = _two_phase_raw(f, c, gap, s, Y, [guess.Pi, guess.y_interface], tol, max_nodes, R=R,
                         wall=wall)
    return _two_phase_result(raw, f, c, gap, t0, R=R, wall=wall)


def _continue_in_wall(start: HydroSolution, wall: Wall, solve_with, steps: int = 40):
    """Continuation from a no-slip state to ``wall`` through walls with eps -> lam eps.

    ``solve_with(wall, guess)`` solves the problem with the given wall from a guess. lam
    grows from 0 (no-slip, ``start``) to 1, the step halved when a solve fails.
    """
    lam, dlam, sol = 0.0, 0.25, start
    for _ in range(steps):
        trial_lam = min(1.0, lam + dlam)
        trial = solve_with(wall.scaled(trial_lam), sol)
        if trial.converged:
            lam, sol = trial_lam, trial
            if lam >= 1.0:
                return sol
            dlam = min(2 * dlam, 0.5)
        else:
            dlam *= 0.5
            if dlam < 1e-3:
                break
    sol = trial if lam < 1.0 else sol
    sol.status = "failed"
    sol.message = (f"continuation from no-slip to the {wall.kind} wall stalled at "
                   f"{lam:.3g} of its eps: {trial.message}")
    return sol
