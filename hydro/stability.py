r"""Linear stability of the x-independent steady states (MODEL.md section 2b).

The time-dependent granular Navier-Stokes equations of MODEL.md (mass, both momentum
components, energy; the closures of the steady problem plus the bulk viscosity
:meth:`hydro.closures.Closure.F_zeta`) are linearised about a steady state (n0, u0, T0)(y) of
the hydro stage. Perturbations go as exp(i k x + s t); in y they are discretised by Chebyshev
collocation on the Gauss-Lobatto points of [-1/2, 1/2]. The result is the generalised
eigenvalue problem

    A(k) q = s B q,      q = (n1, u1, v1, T1) at the collocation points,

solved densely (``scipy.linalg.eig``); B is singular in the rows that hold the wall conditions,
which give infinite eigenvalues that are dropped.

**Units.** Lengths in H, time in sqrt(H/g), so s is in units of sqrt(g/H) and k in 1/H; u in
sqrt(gH), T in gH, n in n_max, pressure in n_max g H. Unlike the steady problem, the
time-dependent one does not lose eps: inertia and pressure are O(1) while viscosity, heat
conduction and gravity are O(eps) in the eps-free variables, so a state is fixed by (R, f, eps).

**Symmetry.** For a state symmetric about y = 0 the operator commutes with the reflection
y -> -y (v1 -> -v1): each mode is either *varicose* (n1, u1, T1 even, v1 odd: the two fluid
layers breathe in phase) or *sinuous* (n1, u1, T1 odd, v1 even: the centre line moves
sideways, the S-shape of the seed's Fig. 4). The two classes are solved as two separate
problems on the reflection's eigenspaces, so they separate exactly.

**Which eigenvalues are trusted.** Collocation of the compressible equations has spurious
modes: the density has no wall condition, and a density perturbation near the highest
Chebyshev polynomial T_N (the saw-tooth of the grid) can satisfy the discrete equations (the
spurious pressure mode of equal-order collocation; neutral at k = 0). Imposing v1 = 0 in place
of the mass equation at the walls, so that the y-momentum equation holds at every point,
removes it from the varicose class; one such mode is left in the sinuous class. A mode is
``resolved`` when (i) its eigenfunction's Chebyshev coefficients have decayed, the last three
below ``TAIL`` of the largest (each field measured in the base state's own scale), and (ii) the
same eigenvalue (relative difference below ``RESOLVED``) is found at 3/2 of the resolution.
Unresolved modes are reported as such, never as the leading mode.

**Plug states.** The steady model does not define the plug's dynamics (MODEL.md section 2b),
so a plug state is refused (:class:`PlugState`) unless one of two closed choices is made:
``rigid`` (the sharp model's plug as a rigid solid with its phase boundary,
:mod:`hydro.rigid_plug`) or ``regularise`` = delta (the plug a fluid of finite viscosity,
:class:`hydro.closures.Regularised`, on three Chebyshev domains split at the plug's edges,
:func:`domains`). States at the phase border (n = n_eta at the centre, where the viscosity
diverges) are refused.

Example
-------
>>> from hydro.solver import one_phase
>>> sol = one_phase(50.0, 0.3, tol=1e-8)
>>> res = modes(base_state(sol, eps=0.005), k=2.0, count=2)
>>> [m["symmetry"] for m in res], all(m["growth_rate"] < 0 for m in res)
(['varicose', 'varicose'], True)
"""

from __future__ import annotations

import functools
import math
import time
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from plugflow.scene import N_ETA

from .closures import Closure, get
from .walls import NO_SLIP, Wall

#: Chebyshev points (N + 1 with N = POINTS) of the default resolution; the convergence study in
#: docs/stability.md shows the leading eigenvalues fixed to 6 digits there on the default scenes.
POINTS = 64
#: Relative agreement of an eigenvalue between the two resolutions for it to count as resolved
#: (of |s|, or of NEUTRAL for |s| < NEUTRAL): the one-phase modes agree to 1e-6 or better, the
#: regularised and rigid plugs' to 1e-5 to 2e-4 (docs/stability.md).
RESOLVED = 1e-3
#: Largest relative size of an eigenfunction's last three Chebyshev coefficients (resolved).
TAIL = 1e-2
#: The |s| below which a mode's resolution error is measured absolutely (in sqrt(g/H)): a
#: neutral mode has |s| ~ 0, so its relative error would be meaningless.
NEUTRAL = 1e-3
#: Largest |s| kept (the singular rows of B give |s| -> infinity).
S_MAX = 1e10


class StabilityError(ValueError):
    """A state whose linear stability this module cannot compute (with the reason)."""


class PlugState(StabilityError):
    """The state has a plug (R at or above the phase border, or f >= n_eta): analysed only
    with ``regularise``."""


def chebyshev(N: int):
    """Gauss-Lobatto points on [-1/2, 1/2] (ascending, exactly antisymmetric) and d/dy there.

    The points are sin(pi (2 j - N) / (2 N)) / 2, which is cos(pi (N - j) / N) / 2 written so
    that y_j = -y_{N-j} holds in floating point (the reflection symmetry is then exact); the
    matrix is Trefethen's (Spectral Methods in MATLAB, cheb.m) with the negative-sum diagonal.
    """
    if N < 4:
        raise StabilityError(f"points = {N}: at least 4 Chebyshev intervals are needed")
    j = np.arange(N + 1)
    x = np.sin(np.pi * (2 * j - N) / (2 * N))
    c = np.ones(N + 1)
    c[0] = c[-1] = 2.0
    c *= (-1.0) ** j
    dx = x[:, None] - x[None, :]
    D = np.outer(c, 1.0 / c) / (dx + np.eye(N + 1))
    D -= np.diag(D.sum(axis=1))
    return 0.5 * x, 2.0 * D


def domains(N: int, y_i: float):
    """Three Chebyshev domains [-1/2, -y_i], [-y_i, y_i], [y_i, 1/2] of N intervals each: the
    points crowd at the domain ends, so a thin layer at +-y_i (the edge of a plug) is resolved
    without a mapping.

    Returns (y, D, blocks): the points with the interface points doubled (each domain keeps
    its own end points), the block-diagonal d/dy, and per domain the slice of its points and
    its Chebyshev coordinate in [-1, 1] (for the spectral-tail test).
    """
    if not (0.0 < y_i < 0.5):
        raise StabilityError(f"interface at y = {y_i} is outside (0, 1/2)")
    return mesh([y_i], [N, N])


def mesh(cuts, sizes):
    """Chebyshev domains split at +-cuts (ascending, in (0, 1/2)), symmetric about y = 0:
    ``sizes`` gives the intervals of each domain from the wall inwards, the last one the
    middle domain's ([N_wall, ..., N_middle], one more than ``cuts``). Returns (y, D, blocks)
    as :func:`domains`; the points are exactly antisymmetric."""
    cuts = [float(c) for c in cuts]
    if len(sizes) != len(cuts) + 1:
        raise StabilityError(f"{len(cuts)} cut(s) need {len(cuts) + 1} domain sizes")
    if not all(a < b for a, b in zip([0.0, *cuts], [*cuts, 0.5], strict=True)):
        raise StabilityError(f"cuts {cuts} are not ascending inside (0, 1/2)")
    edges = [-0.5, *(-c for c in cuts[::-1]), *cuts, 0.5]
    Ns = [*sizes, *sizes[-2::-1]]
    parts, Ds, blocks, start = [], [], [], 0
    for d, N in enumerate(Ns):
        y0, D0 = chebyshev(N)
        lo, hi = edges[d], edges[d + 1]
        parts.append(0.5 * (lo + hi) + (hi - lo) * y0)
        Ds.append(D0 / (hi - lo))
        blocks.append((slice(start, start + N + 1), 2.0 * y0))
        start += N + 1
    y = np.concatenate(parts)
    half = len(y) // 2
    y[:half] = -y[::-1][:half]  # mirror the lower half exactly
    if len(y) % 2:
        y[half] = 0.0
    return y, sla.block_diag(*Ds), blocks


def _derivative(fn, n, h=1e-6):
    return (fn(n + h) - fn(n - h)) / (2.0 * h)


@dataclass
class BaseState:
    """A steady x-independent state on the Chebyshev points, in the units of the module.

    n (in n_max), u, T and their y-derivatives du, dT; p the uniform pressure; the parameters
    R, f, eps, the closure and the wall conditions it was solved with.
    """

    y: np.ndarray
    D: np.ndarray
    n: np.ndarray
    u: np.ndarray
    T: np.ndarray
    du: np.ndarray
    dT: np.ndarray
    p: float
    R: float
    f: float
    eps: float
    closure: Closure
    wall: Wall = NO_SLIP
    #: no walls: D is i q for a single Fourier mode exp(i q y) of a uniform state
    periodic: bool = False
    #: several Chebyshev domains (:func:`domains`): per domain (slice, Chebyshev coordinate)
    blocks: list | None = None
    #: the base shear stress eta u' (kept where it is finite and eta is not: the rigid plug)
    stress: np.ndarray | None = None
    #: points of a rigid plug (:mod:`hydro.rigid_plug`), a boolean mask; None: all fluid
    plug: np.ndarray | None = None

    @property
    def H(self) -> float:
        """Channel width in d that this eps belongs to (MODEL.md: eps = sqrt(3)/(4 sqrt(pi) H))."""
        return math.sqrt(3.0) / (4.0 * math.sqrt(math.pi) * self.eps)


def base_state(sol, eps: float, points: int = POINTS, wall: Wall = NO_SLIP,
               closure: Closure | None = None, interface: bool = False) -> BaseState:
    """The steady solution ``sol`` (:class:`hydro.solver.HydroSolution`) on ``points`` + 1
    Chebyshev points, converted from the solver's eps-free variables with this ``eps``;
    ``wall`` is the wall the state was solved with (its conditions are linearised too);
    ``closure`` the closure object, when it is not a registered name (:class:`Regularised`);
    ``interface``: split the channel into three Chebyshev domains at the edges of the dense
    middle (where n = n_eta; :func:`domains`), for states whose plug has a finite viscosity.

    The profiles are taken from solve_bvp's interpolant at |y| (so the base is exactly
    symmetric); the derivatives from the solver's own first-order relations
    (u' = -m phi / sqrt(tau), T' = q / (sqrt(tau) F_k)), not by differentiating the interpolant.
    """
    if not (math.isfinite(eps) and eps > 0):
        raise StabilityError(f"eps = {eps} must be positive and finite")
    if not sol.converged:
        raise StabilityError(f"the steady state did not converge ({sol.message})")
    if sol.phases != 1:
        raise PlugState(
            "the linear stability of plug (two-phase) states needs the perturbed fluid-solid "
            "interface, which is not implemented; only one-phase states are analysed")
    if sol.boundary != wall.kind:
        raise StabilityError(f"the state was solved with {sol.boundary} walls, the stability "
                             f"problem was given {wall.kind} walls")
    c = closure if closure is not None else get(sol.closure)
    Pi = float(sol._raw.p[0])
    blocks = None
    if interface:
        xs, taus = sol._raw.x, sol._raw.y[0]
        t_i = Pi / c.h(N_ETA)  # the temperature at which n = n_eta
        dense = taus <= t_i
        if not dense.any() or dense.all():
            raise StabilityError("interface = True needs a state with a dense middle "
                                 "(n >= n_eta) and fluid at the walls")
        j = int(np.nonzero(~dense)[0][0])  # first fluid node; interpolate the crossing
        y_i = xs[j - 1] + (xs[j] - xs[j - 1]) * (t_i - taus[j - 1]) / (taus[j] - taus[j - 1])
        y, D, blocks = domains(points, float(y_i))
    else:
        y, D = chebyshev(points)
    x = np.abs(y)
    sgn = np.sign(y)
    tau, q, m, v = sol._raw.sol(x)
    with np.errstate(divide="ignore", invalid="ignore"):
        n = c.n_of_h(Pi / tau)
    if np.max(n) > N_ETA * (1.0 - 1e-4) and not c.single_phase:
        raise StabilityError(
            f"n = {np.max(n):.6f} reaches n_eta = {N_ETA:.6f} (the phase border): the shear "
            "viscosity diverges there and the linearisation does not exist")
    st = np.sqrt(tau)
    dv = -sgn * m * c.fluidity(n) / st
    dtau = sgn * q / (st * c.F_k(n))
    return BaseState(y=y, D=D, n=n, u=v / math.sqrt(eps), T=tau / eps,
                     du=dv / math.sqrt(eps), dT=dtau / eps, p=Pi / eps, R=float(sol.R),
                     f=float(sol.f), eps=float(eps), closure=c, wall=wall, blocks=blocks)


def uniform_state(n: float, T: float, R: float, eps: float, closure="enskog", u: float = 0.0,
                  points: int = 16, wall: Wall = NO_SLIP) -> BaseState:
    """A uniform state (n, T, u constant): the quiescent gas of the validation tests.

    It is a steady state of the equations only for g = 0 and R = 0 (elastic disks); with R > 0
    it is the frozen homogeneous cooling state.
    """
    y, D = chebyshev(points)
    one = np.ones_like(y)
    c = get(closure)
    return BaseState(y=y, D=D, n=n * one, u=u * one, T=T * one, du=0 * one, dT=0 * one,
                     p=float(n * T * c.Z(np.asarray(n))), R=R, f=n, eps=eps, closure=c,
                     wall=wall)


def periodic_state(n: float, T: float, R: float, eps: float, q: float,
                   closure="enskog") -> BaseState:
    """A uniform state without walls and one Fourier mode exp(i q y) across: the operator is
    the same code with d/dy = i q (the homogeneous cooling state of the validation tests)."""
    c = get(closure)
    one = np.ones(1)
    return BaseState(y=np.zeros(1), D=np.array([[1j * q]]), n=n * one, u=0 * one, T=T * one,
                     du=0 * one, dT=0 * one, p=float(n * T * c.Z(np.asarray(n))), R=R, f=n,
                     eps=eps, closure=c, periodic=True)


# --------------------------------------------------------------------------------------------
# the linear operator
# --------------------------------------------------------------------------------------------
@dataclass
class _Coefficients:
    eta: np.ndarray
    zeta: np.ndarray
    kap: np.ndarray
    eta_n: np.ndarray
    eta_T: np.ndarray
    kap_n: np.ndarray
    kap_T: np.ndarray
    gam_n: np.ndarray
    gam_T: np.ndarray
    p_n: np.ndarray
    p_T: np.ndarray


def coefficients(b: BaseState) -> _Coefficients:
    """Transport coefficients of the scaled equations and their derivatives in n and T.

    eta = eps sqrt(T) F_eta, zeta = eps sqrt(T) F_zeta, kappa = 4 eps sqrt(T) F_k,
    Gamma = 4 eps R n^2 G T^{3/2}, p = n T Z (MODEL.md section 2b).
    """
    c, n, T, eps, R = b.closure, b.n, b.T, b.eps, b.R
    st = np.sqrt(T)
    with np.errstate(divide="ignore", invalid="ignore"):  # n = n_eta at a rigid plug's edge
        eta = eps * st * c.F_eta(n)
        kap = 4.0 * eps * st * c.F_k(n)
        gam = 4.0 * eps * R * n * n * c.G(n) * T * st
        return _Coefficients(
            eta=eta, zeta=eps * st * c.F_zeta(n), kap=kap,
            eta_n=eps * st * _derivative(c.F_eta, n), eta_T=eta / (2.0 * T),
            kap_n=4.0 * eps * st * _derivative(c.F_k, n), kap_T=kap / (2.0 * T),
            gam_n=4.0 * eps * R * T * st * _derivative(lambda x: x * x * c.G(x), n),
            gam_T=1.5 * gam / T, p_n=T * c.dh(n), p_T=n * c.Z(n))


def operator(b: BaseState, k: float, gravity: float = 1.0):
    """The matrices (A, B) of A q = s B q at wavenumber k (q = (n1, u1, v1, T1) stacked).

    ``gravity`` is g in units of the scaling (1 in the channel; 0 for the quiescent gas of the
    validation tests). Rows 0 and -1 of the n1, u1 and T1 blocks hold the wall conditions.
    A state with a rigid plug (``b.plug``) has its own operator (:func:`hydro.rigid_plug.operator`).
    """
    if b.plug is not None:
        from .rigid_plug import operator as rigid

        return rigid(b, k, gravity)
    P = len(b.y)
    D, I = b.D, np.eye(P)
    dg = np.diag
    cf = coefficients(b)
    n, u, du, dT, p = b.n, b.u, b.du, b.dT, b.p
    ik = 1j * k
    eta, zeta = cf.eta, cf.zeta
    A = np.zeros((4 * P, 4 * P), dtype=complex)

    def put(i, j, block):
        A[i * P:(i + 1) * P, j * P:(j + 1) * P] += block

    # mass: s n1 = -ik u n1 - ik n u1 - (n v1)'
    put(0, 0, -ik * dg(u))
    put(0, 1, -ik * dg(n))
    put(0, 2, -D @ dg(n))
    # x-momentum: n (s u1 + ik u u1 + u' v1) = ik sxx1 + (sxy1)' + g n1
    put(1, 0, -ik * dg(cf.p_n) + D @ dg(du * cf.eta_n) + gravity * I)
    put(1, 1, -ik * dg(n * u) + ik * ik * dg(eta + zeta) + D @ dg(eta) @ D)
    put(1, 2, -dg(n * du) + ik * dg(zeta - eta) @ D + ik * D @ dg(eta))
    put(1, 3, -ik * dg(cf.p_T) + D @ dg(du * cf.eta_T))
    # y-momentum: n (s v1 + ik u v1) = ik sxy1 + (syy1)'
    put(2, 0, ik * dg(du * cf.eta_n) - D @ dg(cf.p_n))
    put(2, 1, ik * dg(eta) @ D + ik * D @ dg(zeta - eta))
    put(2, 2, -ik * dg(n * u) + ik * ik * dg(eta) + D @ dg(eta + zeta) @ D)
    put(2, 3, ik * dg(du * cf.eta_T) - D @ dg(cf.p_T))
    # energy: n (s T1 + ik u T1 + T' v1) = (kappa T1' + kappa1 T')' - k^2 kappa T1
    #         + eta1 u'^2 + 2 eta u' (u1' + ik v1) - p (ik u1 + v1') - Gamma1
    put(3, 0, D @ dg(dT * cf.kap_n) + dg(du * du * cf.eta_n) - dg(cf.gam_n))
    put(3, 1, dg(2 * eta * du) @ D - ik * p * I)
    put(3, 2, -dg(n * dT) + ik * dg(2 * eta * du) - p * D)
    put(3, 3, -ik * dg(n * u) + D @ dg(cf.kap) @ D + D @ dg(dT * cf.kap_T)
        - k * k * dg(cf.kap) + dg(du * du * cf.eta_T) - dg(cf.gam_T))
    Bd = np.concatenate([np.ones(P), n, n, n]).astype(complex)
    if not b.periodic:
        _wall_rows(A, Bd, b, cf, k)
    if b.blocks and len(b.blocks) > 1:
        _interface_rows(A, Bd, b)
    return A, np.diag(Bd)


def _wall_rows(A, Bd, b: BaseState, cf: _Coefficients, k: float):
    """Put the linearised wall conditions in place of the mass, x-momentum and energy
    equations at the two walls (the y-momentum equation holds up to the wall).

    Each row is written so that the reflection y -> -y maps the lower wall's row onto the
    upper wall's (outward normal nu = -1, +1): the operator then commutes with the reflection.
    """
    P = len(b.y)
    D = b.D
    ik = 1j * k
    for j, nu in ((0, -1.0), (P - 1, 1.0)):
        ra, rT = P + j, 3 * P + j
        # the impenetrable wall v1 = 0 takes the place of the mass equation there (n1 has no
        # wall condition, and the y-momentum equation kept at the wall fixes the pressure's
        # derivative at every point, which removes the spurious saw-tooth pressure mode)
        rn = j
        for r in (ra, rn, rT):
            A[r, :] = 0.0
            Bd[r] = 0.0
        A[rn, 2 * P + j] = nu  # (times nu: the row then has the parity of the n1 rows)
        if b.wall.kind == "no-slip":
            A[ra, P + j] = 1.0  # u1 = 0
            A[rT, 3 * P:] = nu * D[j]  # no heat flux: T1' = 0
            continue
        # kinetic wall: Phi(u / sqrt T) (-syy) + nu sxy = 0 and kappa T' + u sxy = 0 (MODEL 2a)
        eta, zeta = cf.eta[j], cf.zeta[j]
        T, u, du, dT, p = b.T[j], b.u[j], b.du[j], b.dT[j], b.p
        e = np.zeros(P)
        e[j] = 1.0  # picks the field's value at the wall
        s0 = u / math.sqrt(T)
        phi = float(b.wall.friction(s0))
        dphi = float(_derivative(b.wall.friction, np.asarray(s0)))
        # sxy1 = eta u1' + ik eta v1 + u' (eta_n n1 + eta_T T1): row vectors per field
        sxy = {0: e * du * cf.eta_n[j], 1: eta * D[j],
               2: ik * eta * e, 3: e * du * cf.eta_T[j]}
        # -syy1 = p_n n1 + p_T T1 - ik (zeta - eta) u1 - (eta + zeta) v1'
        nsyy = {0: e * cf.p_n[j], 1: -ik * (zeta - eta) * e,
                2: -(eta + zeta) * D[j], 3: e * cf.p_T[j]}
        for f in range(4):
            A[ra, f * P:(f + 1) * P] = phi * nsyy[f] + nu * sxy[f]
        A[ra, P + j] += dphi * p / math.sqrt(T)
        A[ra, 3 * P + j] += -dphi * p * u / (2.0 * T**1.5)
        heat = {f: u * sxy[f] for f in range(4)}
        heat[0] = heat[0] + e * dT * cf.kap_n[j]
        heat[1] = heat[1] + e * eta * du
        heat[3] = heat[3] + cf.kap[j] * D[j] + e * dT * cf.kap_T[j]
        for f in range(4):
            A[rT, f * P:(f + 1) * P] = nu * heat[f]


def _interface_rows(A, Bd, b: BaseState):
    """Join the Chebyshev domains (:func:`domains`): at each doubled interface point the fields
    and the y-derivatives of u1, v1, T1 are continuous (the coefficients are continuous, so
    this is continuity of the shear and normal stresses and of the heat flux); the density,
    which no equation differentiates twice, is continuous, and the y-momentum equation is kept
    on one side. The rows of the upper interface are the mirror images of the lower one's, so the
    operator keeps commuting with the reflection."""
    P = len(b.y)
    L, Rn = b.blocks[0][0].stop - 1, b.blocks[1][0].start  # the two copies of y = -y_i
    put_mirrored(A, Bd, join_rows(b.D, L, Rn, P), P)


def join_rows(D, L: int, Rn: int, P: int) -> dict:
    """Rows joining two fluid domains at the doubled point (L, Rn) (:func:`_interface_rows`):
    {row index: row}, the fields continuous, the slopes of u1, v1, T1 too."""
    rows = {}
    for f in range(4):
        value = np.zeros(4 * P)
        value[f * P + L], value[f * P + Rn] = 1.0, -1.0
        rows[f * P + L] = value
        if f > 0:
            slope = np.zeros(4 * P)
            slope[f * P:(f + 1) * P] = D[L] - D[Rn]
            # v1's slope condition takes the mass equation's place, as v1 = 0 does at the
            # wall: the y-momentum equation then holds at every point of each domain but one
            # end, which leaves no room for a saw-tooth pressure in any domain
            rows[(0 if f == 2 else f) * P + Rn] = slope
    return rows


def put_mirrored(A, Bd, rows: dict, P: int):
    """Put condition rows of the lower half in place of the equations there, and their mirror
    images (the reflection y -> -y) in the upper half, so the operator keeps commuting with
    the reflection."""
    S = reflection(P)
    for r, row in rows.items():
        f, i = divmod(r, P)
        m = f * P + (P - 1 - i)
        sign = -1.0 if f == 2 else 1.0
        A[r, :], Bd[r] = row, 0.0
        A[m, :], Bd[m] = sign * (row @ S), 0.0


def reflection(P: int) -> np.ndarray:
    """y -> -y on (n1, u1, v1, T1): the sign of v1 flips (it is a y-component)."""
    J = np.fliplr(np.eye(P))
    Z = np.zeros((P, P))
    return np.block([[J, Z, Z, Z], [Z, J, Z, Z], [Z, Z, -J, Z], [Z, Z, Z, J]])


@functools.lru_cache(maxsize=8)
def _symmetric_bases(P: int):
    S = reflection(P)
    I = np.eye(4 * P)
    return {"varicose": sla.orth(0.5 * (I + S)), "sinuous": sla.orth(0.5 * (I - S))}


# --------------------------------------------------------------------------------------------
# spectra
# --------------------------------------------------------------------------------------------
def spectrum(b: BaseState, k: float, gravity: float = 1.0, vectors: bool = False):
    """All finite eigenvalues at k, per symmetry class: {class: (s, vectors or None)}.

    Vectors are returned in the full (n1, u1, v1, T1) stacking, one column per eigenvalue.
    """
    A, B = operator(b, k, gravity)
    out = {}
    bases = ({"none": np.eye(4 * len(b.y))} if b.periodic
             else _symmetric_bases(len(b.y)))
    for name, Q in bases.items():
        Ar, Br = Q.T @ A @ Q, Q.T @ B @ Q
        if vectors:
            w, V = sla.eig(Ar, Br, homogeneous_eigvals=True)
        else:
            w, V = sla.eig(Ar, Br, right=False, homogeneous_eigvals=True), None
        alpha, beta = w
        with np.errstate(divide="ignore", invalid="ignore"):
            s = alpha / beta
        keep = np.isfinite(s) & (np.abs(s) < S_MAX)
        out[name] = (s[keep], (Q @ V[:, keep]) if vectors else None)
    return out


def _reduced(b: BaseState, k: float, gravity: float = 1.0) -> dict:
    """The operator pair at k on each symmetry class's basis: {class: (A_r, B_r, Q)}."""
    A, B = operator(b, k, gravity)
    bases = ({"none": np.eye(4 * len(b.y))} if b.periodic
             else _symmetric_bases(len(b.y)))
    return {name: (Q.T @ A @ Q, Q.T @ B @ Q, Q) for name, Q in bases.items()}


def _finite(Ar: np.ndarray, Br: np.ndarray) -> np.ndarray:
    """The finite eigenvalues of A_r q = s B_r q (QZ, no vectors), as :func:`spectrum`."""
    alpha, beta = sla.eig(Ar, Br, right=False, homogeneous_eigvals=True)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = alpha / beta
    return s[np.isfinite(s) & (np.abs(s) < S_MAX)]


def nearest_eigenpair(A: np.ndarray, B: np.ndarray, sigma: complex, vector: bool = True):
    """The eigenvalue of A q = s B q nearest ``sigma`` and its eigenvector (None without
    ``vector``): ARPACK (scipy.sparse.linalg.eigs) on the shift-inverted operator
    (A - sigma B)^-1 B, whose largest eigenvalue 1 / (s - sigma) belongs to the s nearest
    sigma; the infinite eigenvalues of a singular B map to 0 and never compete. The shift is
    moved off sigma by 1e-9 of its size, so that an exact eigenvalue never makes the LU
    singular; the start vector is fixed, so the result is reproducible."""
    from scipy.sparse.linalg import LinearOperator, eigs

    n = A.shape[0]
    shift = sigma + 1e-9 * max(abs(sigma), 1.0) * (1 + 1j)
    lu = sla.lu_factor(A - shift * B, check_finite=False)
    op = LinearOperator((n, n), dtype=complex,
                        matvec=lambda x: sla.lu_solve(lu, B @ x, check_finite=False))
    res = eigs(op, k=1, which="LM", v0=np.ones(n, complex), return_eigenvectors=vector,
               tol=1e-14)
    nu, V = res if vector else (res, None)
    return shift + 1.0 / nu[0], (V[:, 0] if vector else None)


def _kind(b: BaseState, cf: _Coefficients, vec: np.ndarray) -> str:
    """A label for a mode from where its energy sits (heuristic; docs/stability.md).

    Kinetic part n (|u1|^2 + |v1|^2), pressure part |p1|^2 / (n p_n) and isobaric (heat) part
    |p_T T1|^2 / (n p_n), each integrated over y with the point spacing as weights.
    ``sound`` when the pressure part holds over a fifth of the sum, else ``shear`` or ``heat``
    by the larger of the other two.
    """
    P = len(b.y)
    n1, u1, v1, T1 = (vec[i * P:(i + 1) * P] for i in range(4))
    p1 = cf.p_n * n1 + cf.p_T * T1
    w = np.gradient(b.y)
    K = np.sum(w * b.n * (abs(u1) ** 2 + abs(v1) ** 2))
    Pr = np.sum(w * abs(p1) ** 2 / (b.n * cf.p_n))
    Hh = np.sum(w * abs(cf.p_T * T1) ** 2 / (b.n * cf.p_n))
    tot = K + Pr + Hh
    if tot == 0:
        return "heat"
    if Pr > 0.2 * tot:
        return "sound"
    return "shear" if K >= Hh else "heat"


def tail(b: BaseState, vec: np.ndarray) -> float:
    """Size of the last three Chebyshev coefficients of an eigenfunction relative to its
    largest, each field scaled by the base state (n1 / n, u1 and v1 / sqrt(T), T1 / T), over
    every Chebyshev domain."""
    P = len(b.y)
    scales = (np.max(b.n), math.sqrt(np.max(b.T)), math.sqrt(np.max(b.T)), np.max(b.T))
    big = end = 0.0
    for sl, xi in b.blocks or [(slice(0, P), 2.0 * b.y)]:
        for i, sc in enumerate(scales):
            coef = np.abs(np.polynomial.chebyshev.chebfit(xi, vec[i * P:(i + 1) * P][sl] / sc,
                                                          len(xi) - 1))
            big, end = max(big, float(np.max(coef))), max(end, float(np.max(coef[-3:])))
    return end / big if big > 0 else 0.0


def modes(b: BaseState, k: float, count: int = 6, gravity: float = 1.0,
          check: BaseState | None = None, shapes: bool = False) -> list[dict]:
    """The ``count`` least stable modes at k (largest growth rate first).

    Each is a dict ``growth_rate`` (Re s), ``frequency`` (Im s; the pattern moves at
    ``phase_speed`` = -Im s / k), ``symmetry`` (sinuous | varicose), ``kind`` (shear | sound |
    heat), ``resolved`` (the eigenfunction's Chebyshev tail is below TAIL and, with ``check``
    (the same state at a finer resolution), the eigenvalue agrees with it within RESOLVED;
    resolved modes come first) and, with ``shapes``, the eigenfunctions
    (``n``, ``u``, ``v``, ``T`` on ``y``, normalised to max |.| = 1 over the four fields).
    """
    # Every eigenvalue of the analysis grid by QZ (without vectors); the eigenvector of each
    # candidate, and the check grid's eigenvalue nearest it, by shift-invert at that
    # eigenvalue (one LU each): the same numbers as the full QZ of both grids with vectors
    # (tests/test_hydro_stability.py), at a fraction of the cost (benchmarks/README.md).
    red = _reduced(b, k, gravity)
    spec = {name: _finite(Ar, Br) for name, (Ar, Br, _) in red.items()}
    red_fine = _reduced(check, k, gravity) if check is not None else None
    cf = coefficients(b)
    candidates = sorted(((float(s[i].real), name, i) for name, s in spec.items()
                         for i in range(len(s))), reverse=True)
    rows, resolved = [], 0
    for _, name, i in candidates[: 6 * max(count, 1)]:
        s = spec[name]
        Ar, Br, Q = red[name]
        vec = Q @ nearest_eigenpair(Ar, Br, s[i])[1]
        tl = tail(b, vec)
        mode = {"growth_rate": float(s[i].real), "frequency": float(s[i].imag),
                "phase_speed": float(-s[i].imag / k) if k != 0 else None,
                "symmetry": name, "kind": _kind(b, cf, vec), "tail": tl,
                "resolved": bool(tl < TAIL)}
        if red_fine is not None:
            scale = max(abs(s[i]), NEUTRAL)  # a neutral mode has |s| ~ 0
            Af, Bf, _ = red_fine[name]
            err = float(abs(nearest_eigenpair(Af, Bf, s[i], vector=False)[0] - s[i])) / scale
            mode["resolved"] = bool(err < RESOLVED and tl < TAIL)
            mode["resolution_error"] = err
        if shapes:
            P = len(b.y)
            vec = vec / vec[np.argmax(abs(vec))]
            mode.update(y=b.y.tolist(), **{key: vec[j * P:(j + 1) * P]
                                           for j, key in enumerate("nuvT")})
        rows.append(mode)
        resolved += mode["resolved"]
        if resolved >= count:
            break
    rows = [m for m in rows if m["resolved"]] + [m for m in rows if not m["resolved"]]
    return rows[:count]


# --------------------------------------------------------------------------------------------
# the state, the dispersion relation, the critical length
# --------------------------------------------------------------------------------------------
def steady_state(R: float, f: float, eps: float, closure="enskog", wall: Wall = NO_SLIP,
                 tol: float = 1e-8):
    """The one-phase steady state at (R, f) with a tight tolerance (the stability problem
    inherits the base state's error). Above the phase border R_c(f) every state has a plug,
    which this module does not analyse: StabilityError with R_c."""
    from .solver import border_point, one_phase

    if f >= N_ETA:
        raise PlugState(f"f = {f} >= n_eta: every state has a plug, and the linear "
                             "stability of plug (two-phase) states is not implemented")
    bp = border_point(f, closure, tol=max(tol, 1e-6), wall=wall)
    if bp.converged and R >= bp.R:
        raise PlugState(
            f"R = {R:.6g} is at or above the phase border R_c(f = {f:g}) = {bp.R:.6g}: every "
            "state has a plug, and the linear stability of plug (two-phase) states is not "
            "implemented")
    sol = one_phase(R, f, closure, tol=tol, wall=wall)
    if not sol.converged and bp.converged:
        sol = one_phase(R, f, closure, tol=tol, wall=wall, guess=bp)
    return sol


def plug_on_gas_springs(y, n, T, closure="enskog") -> dict:
    """The k = 0 sinuous mode of a plug state estimated from the steady state alone: the plug
    (n >= n_eta) a mass M per unit length on the two fluid layers as springs, each layer its
    slabs in series of stiffness K / dy (MODEL.md section 2b, "k = 0"):
    omega0^2 = sum over the layers of (int dy / K)^-1, over M. ``n`` relative to close
    packing, y and T in any one system of units (the density's scale cancels); returns
    ``isothermal`` (K = n T (Z + n Z')), ``adiabatic`` (K = n T (Z + n Z' + Z^2)) omega0 in the
    units of sqrt(T) / y, and ``plug_mass`` (int over the plug of n dy)."""
    c = get(closure)
    y, n, T = (np.asarray(a, dtype=float) for a in (y, n, T))
    Z, nZ = c.Z(n), n * c.dZ(n)
    plug = n >= N_ETA
    M = float(np.trapezoid(np.where(plug, n, 0.0), y))

    def omega0(K):
        return math.sqrt(sum(1.0 / np.trapezoid(np.where(~plug & side, 1.0 / K, 0.0), y)
                             for side in (y > 0, y < 0)) / M)

    return {"plug_mass": M, "isothermal": omega0(n * T * (Z + nZ)),
            "adiabatic": omega0(n * T * (Z + nZ + Z * Z))}


def _largest_k_grows(ks, growth) -> bool:
    """Whether the leading growth rate at the largest k with a resolved mode is positive (then
    :func:`critical_length` is a bound)."""
    resolved = [(k, g) for k, g in zip(ks, growth, strict=True) if np.isfinite(g)]
    return bool(resolved) and max(resolved)[1] > 0


def critical_length(ks, growth) -> float | None:
    """The smallest L/H for which the channel's fundamental k = 2 pi / L grows.

    From the largest k of the grid at which the leading growth rate is positive, the zero
    crossing above it interpolated linearly; None when no k of the grid grows. When the
    largest k of the grid grows, the bound 2 pi / k_max is returned (the true value is
    smaller; the caller says so). k values whose growth is not finite (no resolved mode there)
    are left out: the crossing is interpolated between resolved values only.
    """
    ks, growth = np.asarray(ks, float), np.asarray(growth, float)
    keep = np.isfinite(growth)
    ks, growth = ks[keep], growth[keep]
    order = np.argsort(ks)
    ks, growth = ks[order], growth[order]
    up = np.nonzero((growth > 0) & (ks > 0))[0]
    if len(up) == 0:
        return None
    i = up[-1]
    if i == len(ks) - 1:
        return 2 * math.pi / ks[i]
    k0 = ks[i] + (ks[i + 1] - ks[i]) * growth[i] / (growth[i] - growth[i + 1])
    return 2 * math.pi / k0


def regularised_state(R: float, f: float, closure, delta: float, wall: Wall = NO_SLIP,
                      tol: float = 1e-8):
    """The steady state of the closure with the plug's fluidity floored at ``delta``
    (:class:`hydro.closures.Regularised`): plug states become one fluid with a very viscous
    middle. Returns (solution, closure object)."""
    from .closures import Regularised
    from .solver import one_phase

    c = Regularised(closure, delta)
    sol = one_phase(R, f, c, tol=tol, wall=wall)
    if not sol.converged:
        raise StabilityError(f"the regularised steady state (delta = {delta:g}) did not "
                             f"converge: {sol.message}")
    return sol, c


def prepared(R, f, eps, closure, wall, points, tol=1e-8, regularise=None, rigid=False):
    """The state at (R, f, eps) on the analysis points and on 3/2 of them (the check).

    One-phase states as they are; above the phase border, with ``regularise`` = delta, the
    state of the regularised closure on three Chebyshev domains, with ``rigid`` the sharp
    model's plug state with the plug rigid (:mod:`hydro.rigid_plug`); StabilityError with
    neither. Returns (solution, base, fine, plug model: None, "regularised" or "rigid").
    """
    if rigid and regularise is not None:
        raise StabilityError("a plug is either rigid or regularised, not both")
    try:
        sol = steady_state(R, f, eps, closure, wall, tol)
    except PlugState:
        if rigid:
            from . import rigid_plug

            sol = rigid_plug.plug_state(R, f, closure, wall, tol)
            return (sol, rigid_plug.state(sol, eps, points, wall),
                    rigid_plug.state(sol, eps, (3 * points) // 2, wall), "rigid")
        if regularise is None:
            raise
        sol, c = regularised_state(R, f, closure, regularise, wall, tol)
        plug = bool(np.max(sol.n) > N_ETA)
        return (sol, base_state(sol, eps, points, wall, closure=c, interface=plug),
                base_state(sol, eps, (3 * points) // 2, wall, closure=c, interface=plug),
                "regularised")
    return (sol, base_state(sol, eps, points, wall),
            base_state(sol, eps, (3 * points) // 2, wall), None)


def analyse(R: float, f: float, eps: float, ks, closure="enskog", wall: Wall = NO_SLIP,
            count: int = 6, points: int = POINTS, tol: float = 1e-8, progress=None,
            regularise: float | None = None, rigid: bool = False) -> dict:
    """Dispersion relation of the steady state at (R, f, eps): the public ``plugflow hydro
    stability`` result (JSON keys ``k``, ``modes``, ``critical_L_over_H``, ``status``).

    ``status``: ``unstable`` (a resolved mode grows at some k of the grid), ``stable`` (none
    does), ``unresolved`` (no mode is resolved at any k: neither is claimed; more ``points``
    may resolve them), or ``refused`` (no analysable state: the reason in ``message``). The
    k values without a resolved mode are named in ``message``. With ``regularise`` = delta
    a plug state (R above the border) is replaced by that of the regularised closure (a plug of
    finite viscosity, MODEL.md section 2b), solved on three Chebyshev domains split at the
    plug's edges; one-phase states are analysed as they are (``regularise`` null in the
    result). With ``rigid`` a plug state is analysed with its plug a rigid solid
    (:mod:`hydro.rigid_plug`; k = 0 refused). ``plug_model`` in the result: null (one phase),
    ``regularised`` or ``rigid``.
    """
    t0 = time.perf_counter()
    out = {"R": R, "f": f, "eps": eps, "closure": get(closure).name, **wall.describe(),
           "points": points, "k": [float(k) for k in ks], "regularise": regularise,
           "plug_model": None,
           "units": "k in 1/H, growth_rate and frequency in sqrt(g/H), phase_speed in sqrt(gH)"}
    sol = None
    try:
        sol, base, fine, model = prepared(R, f, eps, closure, wall, points, tol, regularise,
                                          rigid)
        out["regularise"] = regularise if model == "regularised" else None
        out["plug_model"] = model
        if model == "regularised":
            out["plug_width"] = float(np.ptp(sol.y[sol.n >= N_ETA])) if np.max(sol.n) > N_ETA \
                else 0.0
        elif model == "rigid":
            out["plug_width"] = sol.plug_width
            if any(k == 0 for k in out["k"]):
                from .rigid_plug import K_ZERO

                raise StabilityError(K_ZERO)
    except StabilityError as exc:
        out.update(status="refused", message=str(exc), modes=[], critical_L_over_H=None,
                   phases=sol.phases if sol is not None else 2)
        return out
    rows = []  # with eigenfunctions, which only the leading mode keeps in the result
    for i, k in enumerate(out["k"]):
        rows.append(modes(base, k, count, check=fine, shapes=True))
        if progress:
            lead = rows[-1][0] if rows[-1] else None
            progress(f"k = {k:.4g} ({i + 1}/{len(out['k'])}): leading s = "
                     f"{lead['growth_rate']:.4g} {lead['frequency']:+.4g}i ({lead['symmetry']})"
                     if lead else f"k = {k:.4g}: no mode")
    lead = [max((m["growth_rate"] for m in r if m["resolved"]), default=-math.inf)
            for r in rows]
    Lc = critical_length(out["k"], lead)
    resolved = np.isfinite(lead)  # per k: a resolved mode exists
    # the least stable resolved mode of the whole curve, with its eigenfunctions (for figures)
    best = int(np.argmax(lead)) if resolved.any() else None
    if best is not None:
        top = [m for m in rows[best] if m["resolved"]][0]
        out["leading_mode"] = {
            "k": out["k"][best], **{key: top[key] for key in
                                    ("growth_rate", "frequency", "symmetry", "kind")},
            "y": top["y"], **{f"{key}_{part}": getattr(np.asarray(top[key]), part).tolist()
                              for key in "nuvT" for part in ("real", "imag")}}
    shape_keys = {"y", *"nuvT"}
    rows = [[{key: v for key, v in m.items() if key not in shape_keys} for m in r] for r in rows]
    out.update(modes=rows, critical_L_over_H=Lc,
               critical_is_bound=bool(Lc is not None and _largest_k_grows(out["k"], lead)),
               status=("unstable" if any(x > 0 for x in lead) else
                       "stable" if best is not None else "unresolved"),
               message=("" if resolved.all() else "no resolved mode at k = " + ", ".join(
                   f"{k:.4g}" for k, ok in zip(out["k"], resolved, strict=True) if not ok)),
               phases=sol.phases, H=base.H, seconds=time.perf_counter() - t0,
               state={"n_center": float(np.max(base.n)), "u0": float(np.max(base.u)),
                      "T0": float(base.T[len(base.y) // 2]), "P": base.p})
    return out


def channel_eps(R: float, r: float) -> float:
    """eps of the channel whose heat-loss parameter is R at restitution r (MODEL.md section 2:
    R = (2 pi / 3)(1 - r^2) H^2, eps = sqrt(3) / (4 sqrt(pi) H), H the hydro width in d)."""
    H = math.sqrt(3.0 * R / (2.0 * math.pi * (1.0 - r * r)))
    return math.sqrt(3.0) / (4.0 * math.sqrt(math.pi) * H)


def stability_map(r: float, fs, Rs, L_over_H: float, boundary: str = "kinetic",
                  closure="enskog", harmonics: int = 4, points: int = 48,
                  progress=None, regularise: float | None = None, rigid: bool = False) -> dict:
    """Leading growth rate over the channel's own wavenumbers k = 2 pi j / (L/H),
    j = 1 .. ``harmonics``, on a grid of (f, R) at restitution r (so eps follows from R).

    Per grid point: ``growth`` (largest resolved Re s, in sqrt(g/H)), the ``symmetry`` and ``j``
    of that mode, and ``state``: ``one-phase`` (analysed), ``plug`` (R at or above the border:
    not analysed), ``plug-regularised`` (analysed with the plug's fluidity floored at
    ``regularise``), ``plug-rigid`` (analysed with the plug rigid, ``rigid``) or ``failed``;
    ``growth`` is null for an analysed point without a resolved
    mode at this resolution. JSON keys of ``plugflow hydro stability-map``.
    """
    from .walls import kinetic

    if not (0.0 < r < 1.0):
        raise StabilityError(f"r = {r} is outside (0, 1): R = 0 at r = 1")
    ks = [2.0 * math.pi * j / L_over_H for j in range(1, harmonics + 1)]
    out = {"r": r, "L_over_H": L_over_H, "boundary": boundary, "closure": get(closure).name,
           "f": [float(x) for x in fs], "R": [float(x) for x in Rs], "k": ks,
           "growth": [], "symmetry": [], "j": [], "state": [], "points": points,
           "regularise": regularise, "plug_model": "rigid" if rigid else
           ("regularised" if regularise is not None else None)}
    for f in fs:
        rows = {key: [] for key in ("growth", "symmetry", "j", "state")}
        for R in Rs:
            eps = channel_eps(R, r)
            wall = kinetic(eps) if boundary == "kinetic" else NO_SLIP
            try:
                _, base, fine, model = prepared(R, f, eps, closure, wall, points,
                                                regularise=regularise, rigid=rigid)
            except StabilityError as exc:
                state = "plug" if isinstance(exc, PlugState) else "failed"
                for key, val in (("growth", None), ("symmetry", None), ("j", None),
                                 ("state", state)):
                    rows[key].append(val)
                continue
            best = (-math.inf, None, None)
            # a rigid plug's interface continuum puts many unresolved modes near Re s = 0
            # ahead of the resolved ones: look further down the list there
            count = 6 if model == "rigid" else 1
            for j, k in enumerate(ks, start=1):
                m = [x for x in modes(base, k, count, check=fine) if x["resolved"]]
                if m and m[0]["growth_rate"] > best[0]:
                    best = (m[0]["growth_rate"], m[0]["symmetry"], j)
            for key, val in zip(("growth", "symmetry", "j"), best, strict=True):
                rows[key].append(val if val != -math.inf else None)
            rows["state"].append(f"plug-{model}" if model else "one-phase")
            if progress:
                progress(f"f = {f:g}, R = {R:.4g}: growth {best[0]:.4g} ({best[1]}, j = {best[2]})")
        for key in rows:
            out[key].append(rows[key])
    return out
