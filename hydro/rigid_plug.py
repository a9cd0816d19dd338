r"""Linear stability of plug states with the plug as a rigid solid (MODEL.md section 2b).

The sharp model's plug (n >= n_eta, u = const) is taken as a rigid body: perturbed as
exp(i k x + s t) with k != 0 it cannot move at all (rigidity asks d_x u1 = d_y v1 =
d_y u1 + d_x v1 = 0, so u1 = v1 = 0), its density is frozen (s n1 = -i k U0 n1: neutral,
advected modes at s = -i k U0, left out: n1 = 0 in the plug) and its stress is whatever the
rigidity needs (statically indeterminate), so it imposes nothing on the fluid's stresses. Its
temperature obeys the solid's energy equation,

    n0 (s + i k U0) T1 = (kappa0 T1' + kappa_T T1 T0')' - k^2 kappa0 T1 - Gamma_T T1.

At the fluid-solid interface y = +-h the conditions of the steady problem, linearised about
the moving interface h + delta exp(i k x + s t) (MODEL.md section 2b derives them): u1 = 0
(u0' = 0 at the interface, where the viscosity diverges), v1 = 0 (no mass flux across a
boundary whose two sides have the same density), T1 and the heat flux continuous. The
interface's displacement delta = -n1(h) / n0'(h) follows from n = n_eta on the fluid side;
the equations make n1(h) -> 0 within a layer of width ~ eta h s / p_n at the interface, so
delta = 0 at linear order (the phase boundary does not move).

**The singular interface.** The fluid's shear viscosity diverges at the interface like
1 / (y - h) (the fluidity goes linearly to zero at n_eta). The equations are written with no
derivative acting on a coefficient, every term a coefficient profile (computed in closed form
from the base state, :func:`coefficient_profiles`) times the field or its first or second
derivative, so the singular coefficients only appear in the rows at the interface point
itself, which hold the interface conditions. The fluid's solutions are regular there (the
indicial exponents of u1 and v1 are 0 and 2), so Chebyshev collocation converges, though not
spectrally: the eigenvalues move by ~1e-3 relative from 64 to 128 intervals
(docs/stability.md). The fluid next to the interface moves nearly with the plug, which gives
a continuum of weakly damped modes at s ~ -i k U0 (their Re s -> 0 as the resolution grows);
they change with resolution and are reported unresolved.

At k = 0 the rigid plug can translate along x and its density is free at s = 0: a different
problem, which is not analysed (k = 0 is refused).
"""

from __future__ import annotations

import math

import numpy as np

from plugflow.scene import N_ETA

from .closures import get
from .stability import (
    BaseState,
    StabilityError,
    _derivative,
    _wall_rows,
    coefficients,
    join_rows,
    mesh,
    put_mirrored,
)
from .walls import NO_SLIP, Wall

#: why k = 0 is not analysed with a rigid plug (the CLI, analyse and the operator say it)
K_ZERO = ("k = 0 with a rigid plug: the plug may translate along x and its density is free at "
          "s = 0, a problem not set up here (give k > 0)")


def _d2(fn, n, h=1e-4):
    return (fn(n + h) - 2.0 * fn(n) + fn(n - h)) / (h * h)


#: Default Chebyshev intervals per domain: at 40 the discrete modes of the seed's Fig. 1 state
#: agree with 60 and with 64 (checked at 96) to 1e-5, at a quarter of the cost of 64
#: (docs/stability.md).
POINTS = 40
#: Width of the fluid's inner Chebyshev domain next to each interface, as a fraction of the
#: fluid layer: it holds the thin layer where n1 and v1' go to zero (docs/stability.md).
INNER = 0.03


def state(sol, eps: float, points: int, wall: Wall = NO_SLIP, inner: float = INNER,
          inner_points: int | None = None):
    """The plug state ``sol`` (two phases, :class:`hydro.solver.HydroSolution`) on Chebyshev
    domains split at the interfaces and, ``inner`` of the fluid layer further out, at the
    edge of an inner fluid domain of ``inner_points`` intervals (default ``points``;
    :func:`hydro.stability.mesh`); ``inner`` = 0: no inner domain. The plug's points are
    marked rigid (``BaseState.plug``) and the base shear stress kept (``stress``: it is finite
    where eta is infinite and u' zero)."""
    if sol.phases != 2:
        raise StabilityError("a rigid plug needs a plug state (two phases)")
    if sol.gap != 0:
        raise StabilityError(f"gap = {sol.gap}: the rigid-plug analysis takes the plug's "
                             "density from the equation of state (gap = 0)")
    if sol.boundary != wall.kind:
        raise StabilityError(f"the state was solved with {sol.boundary} walls, the stability "
                             f"problem was given {wall.kind} walls")
    c = get(sol.closure)
    raw = sol._raw
    Pi, yi = float(raw.p[0]), float(sol.y_interface)
    if inner > 0:
        y, D, blocks = mesh([yi, yi + inner * (0.5 - yi)],
                            [points, inner_points or points, points])
    else:
        y, D, blocks = mesh([yi], [points, points])
    x, sgn = np.abs(y), np.sign(y)
    plug = np.zeros(len(y), bool)
    plug[blocks[len(blocks) // 2][0]] = True
    tau, q, m, v = (np.empty(len(y)) for _ in range(4))
    # rows of the two-phase solution: 0-2 plug (tau, q, m) on s = |y| / yi; 3-6 fluid
    # (tau, q, m, v) on s = (|y| - yi) / (1/2 - yi)
    Yp = raw.sol(np.clip(x[plug] / yi, 0.0, 1.0))
    Yf = raw.sol(np.clip((x[~plug] - yi) / (0.5 - yi), 0.0, 1.0))
    tau[plug], q[plug], m[plug] = Yp[0], Yp[1], Yp[2]
    v[plug] = raw.sol(0.0)[6]
    tau[~plug], q[~plug], m[~plug], v[~plug] = Yf[3], Yf[4], Yf[5], Yf[6]
    ends = np.abs(x - yi) < 1e-14  # the doubled interface points: n = n_eta exactly
    tau[ends] = Pi / c.h(N_ETA)
    n = c.n_of_h(Pi / tau)
    n[ends] = N_ETA
    st = np.sqrt(tau)
    with np.errstate(divide="ignore", invalid="ignore"):
        dv = np.where(plug, 0.0, -sgn * m * c.fluidity(n) / st)
    dtau = sgn * q / (st * c.F_k(n))
    return BaseState(y=y, D=D, n=n, u=v / math.sqrt(eps), T=tau / eps,
                     du=dv / math.sqrt(eps), dT=dtau / eps, p=Pi / eps, R=float(sol.R),
                     f=float(sol.f), eps=float(eps), closure=c, wall=wall, blocks=blocks,
                     stress=-sgn * m, plug=plug)


def coefficient_profiles(b) -> dict:
    """Every coefficient of the expanded equations and its y-derivative in closed form.

    From n, T, T' and the base shear stress sigma0 = eta u0' (sigma0' = -n, the steady
    x-momentum equation), with n' = -h T' / (h' T) (uniform pressure) and the conductive flux
    Q = kappa T' (Q' = Gamma - sigma0^2 / eta, the steady energy equation). Products that are
    finite at the interface (eta u0' = sigma0, eta_n u0'^2, ...) are written as such. Units and
    closures as :func:`hydro.stability.coefficients`.
    """
    c, n, T, eps, R = b.closure, b.n, b.T, b.eps, b.R
    dT = b.dT
    if b.stress is not None:
        s0 = b.stress
    else:  # a one-phase state: eta u' is finite everywhere
        s0 = coefficients(b).eta * b.du
    st = np.sqrt(T)
    with np.errstate(divide="ignore", invalid="ignore"):
        phi, phn, phnn = c.fluidity(n), _derivative(c.fluidity, n), _d2(c.fluidity, n)
        Fk, Fkn = c.F_k(n), _derivative(c.F_k, n)
        Fz, Fzn = c.F_zeta(n), _derivative(c.F_zeta, n)
        h, dh, d2h = c.h(n), c.dh(n), _derivative(c.dh, n)
        gam = 4.0 * eps * R * n * n * c.G(n) * T * st
        eta, zeta, kap = eps * st / phi, eps * st * Fz, 4.0 * eps * st * Fk
        dn = -h * dT / (dh * T)
        Qh = kap * dT
        heating = s0 * s0 * phi / (eps * st)  # eta u0'^2 = sigma0^2 / eta
        Qh_y = gam - heating
        out = dict(
            stress=s0, eta=eta, zeta=zeta, kap=kap, p_n=T * dh, p_T=h, dn=dn, gam=gam,
            gam_n=4.0 * eps * R * T * st * _derivative(lambda x: x * x * c.G(x), n),
            gam_T=1.5 * gam / T,
            p_n_y=dT * dh + T * d2h * dn, p_T_y=dh * dn,
            eta_y=eta * (dT / (2.0 * T) - phn * dn / phi),
            zeta_y=zeta * (dT / (2.0 * T) + Fzn / Fz * dn),
            kap_y=kap * (dT / (2.0 * T) + Fkn / Fk * dn),
            # u0' eta_n = sigma0 F_eta_n / F_eta = -sigma0 phi_n / phi, and its derivative
            Xn=-s0 * phn / phi,
            Xn_y=n * phn / phi - s0 * dn * (phnn * phi - phn**2) / phi**2,
            # u0' eta_T = sigma0 / (2 T)
            XT=s0 / (2.0 * T), XT_y=-n / (2.0 * T) - s0 * dT / (2.0 * T * T),
            # u0'^2 eta_n and u0'^2 eta_T
            Wn=-s0 * s0 * phn / (eps * st), WT=heating / (2.0 * T),
            Kn=Qh * Fkn / Fk,
            Kn_y=Qh_y * Fkn / Fk
            + Qh * _derivative(lambda x: _derivative(c.F_k, x) / c.F_k(x), n) * dn,
            KT=Qh / (2.0 * T), KT_y=Qh_y / (2.0 * T) - Qh * dT / (2.0 * T * T))
    return out


def expanded_operator(b, k: float, gravity: float = 1.0):
    """The fluid equations of :func:`hydro.stability.operator` with the derivatives of the
    coefficients taken in closed form (no D acting on a coefficient): (A, diagonal of B, the
    coefficient profiles). Without wall or interface rows; on a one-phase state with those
    rows added it has the spectrum of :func:`hydro.stability.operator` (a test)."""
    P = len(b.y)
    D = b.D
    D2 = D @ D
    I = np.eye(P)
    cp = coefficient_profiles(b)
    n, u, du, dT, p = b.n, b.u, b.du, b.dT, b.p
    eta, zeta, kap = cp["eta"], cp["zeta"], cp["kap"]
    ik = 1j * k
    dg = np.diag
    A = np.zeros((4 * P, 4 * P), dtype=complex)

    def put(i, j, block):
        A[i * P:(i + 1) * P, j * P:(j + 1) * P] += block

    with np.errstate(invalid="ignore"):
        # mass: s n1 = -ik u n1 - ik n u1 - n v1' - n' v1
        put(0, 0, -ik * dg(u))
        put(0, 1, -ik * dg(n))
        put(0, 2, -(dg(n) @ D + dg(cp["dn"])))
        # x-momentum: n (s + ik u) u1 + n u' v1 = ik sxx1 + (sxy1)' + g n1
        put(1, 0, dg(-ik * cp["p_n"] + cp["Xn_y"] + gravity) + dg(cp["Xn"]) @ D)
        put(1, 1, dg(-ik * n * u - k * k * (eta + zeta)) + dg(cp["eta_y"]) @ D + dg(eta) @ D2)
        put(1, 2, dg(-n * du + ik * cp["eta_y"]) + ik * dg(zeta) @ D)
        put(1, 3, dg(-ik * cp["p_T"] + cp["XT_y"]) + dg(cp["XT"]) @ D)
        # y-momentum: n (s + ik u) v1 = ik sxy1 + (syy1)'
        put(2, 0, dg(-cp["p_n_y"] + ik * cp["Xn"]) - dg(cp["p_n"]) @ D)
        put(2, 1, dg(ik * (cp["zeta_y"] - cp["eta_y"])) + ik * dg(zeta) @ D)
        put(2, 2, dg(-ik * n * u - k * k * eta) + dg(cp["eta_y"] + cp["zeta_y"]) @ D
            + dg(eta + zeta) @ D2)
        put(2, 3, dg(-cp["p_T_y"] + ik * cp["XT"]) - dg(cp["p_T"]) @ D)
        # energy: n (s + ik u) T1 + n T' v1 = (kappa T1' + kappa1 T')' - k^2 kappa T1
        #         + eta1 u'^2 + 2 eta u' (u1' + ik v1) - p (ik u1 + v1') - Gamma1
        put(3, 0, dg(cp["Kn_y"] + cp["Wn"] - cp["gam_n"]) + dg(cp["Kn"]) @ D)
        put(3, 1, -ik * p * I + dg(2.0 * cp["stress"]) @ D)
        put(3, 2, dg(-n * dT + 2j * k * cp["stress"]) - p * D)
        put(3, 3, dg(-ik * n * u + cp["KT_y"] - k * k * kap + cp["WT"] - cp["gam_T"])
            + dg(cp["kap_y"] + cp["KT"]) @ D + dg(kap) @ D2)
    Bd = np.concatenate([np.ones(P), n, n, n]).astype(complex)
    return A, Bd, cp


def operator(b, k: float, gravity: float = 1.0, scaled: bool = True):
    """(A, B) of A q = s B q for a plug state of :func:`state` (q = (n1, u1, v1, T1)).

    Fluid rows from :func:`expanded_operator`, the walls' rows as in the one-phase problem,
    in the plug n1 = u1 = v1 = 0 and the solid's energy equation, at the interfaces the rows
    of the module docstring (mirror images of each other, so the operator commutes with the
    reflection y -> -y). ``scaled``: rows scaled to a largest entry of 1 (below)."""
    if k == 0:
        raise StabilityError(K_ZERO)
    A, Bd, cp = expanded_operator(b, k, gravity)
    P = len(b.y)
    D = b.D
    D2 = D @ D
    with np.errstate(divide="ignore", invalid="ignore"):
        _wall_rows(A, Bd, b, coefficients(b), k)
    ik = 1j * k
    kap, KT, gam, T = cp["kap"], cp["KT"], cp["gam"], b.T
    # the plug: no viscous heating, so the flux's derivative is Gamma alone
    KT_plug_y = gam / (2.0 * T) - kap * b.dT**2 / (2.0 * T * T)
    for i in np.nonzero(b.plug)[0]:
        for f in range(3):  # n1 = u1 = v1 = 0
            A[f * P + i, :] = 0.0
            A[f * P + i, f * P + i] = 1.0
            Bd[f * P + i] = 0.0
        r = 3 * P + i
        A[r, :] = 0.0
        A[r, 3 * P:] = (cp["kap_y"][i] + KT[i]) * D[i] + kap[i] * D2[i]
        A[r, r] += (-ik * b.n[i] * b.u[i] + KT_plug_y[i] - k * k * kap[i]
                    - 1.5 * gam[i] / T[i])
    mid = len(b.blocks) // 2
    F, Pp = b.blocks[mid - 1][0].stop - 1, b.blocks[mid][0].start  # y = -h: fluid, plug side

    def unit(field, j):
        e = np.zeros(4 * P, dtype=complex)
        e[field * P + j] = 1.0
        return e

    # at the fluid's interface point the mass equation holds (its coefficients are finite
    # there); u1 = 0 and v1 = 0 take the x- and y-momentum rows, continuity of T1 the energy
    # row; on the plug's side the heat flux kappa T1' + kappa1 T0' is continuous
    flux = np.zeros(4 * P, dtype=complex)
    flux[3 * P:] = kap[F] * D[F] - kap[Pp] * D[Pp]
    flux[F] += cp["Kn"][F]
    flux[3 * P + F] += KT[F]
    flux[3 * P + Pp] -= KT[Pp]
    rows = {P + F: unit(1, F), 2 * P + F: unit(2, F), 3 * P + F: unit(3, F) - unit(3, Pp),
            3 * P + Pp: flux}
    for d in range(mid - 1):  # the fluid's own domains, joined as in the one-fluid problem
        rows.update(join_rows(D, b.blocks[d][0].stop - 1, b.blocks[d + 1][0].start, P))
    put_mirrored(A, Bd, rows, P)
    if not np.all(np.isfinite(A)):
        raise StabilityError("the rigid-plug operator has non-finite entries (a singular "
                             "coefficient outside the interface rows)")
    # rows scaled to a largest entry of 1 (A and B alike: the eigenvalues are unchanged, and a
    # row and its mirror image get the same factor): the coefficients near the interface grow
    # like 1/(y - h)^2, and unscaled the eigenvectors carry their ill-conditioning
    if not scaled:
        return A, np.diag(Bd)
    scale = 1.0 / np.max(np.abs(A), axis=1)
    return scale[:, None] * A, np.diag(scale * Bd)


def plug_state(R: float, f: float, closure="enskog", wall: Wall = NO_SLIP,
               tol: float = 1e-8):
    """The plug state at (R, f) that the rigid-plug analysis takes: the plug states of
    :func:`hydro.branch.solve` on the branch's stable part (dR/dw > 0), the widest if there
    are several; StabilityError when there is none."""
    from .branch import solve

    states = [s for s in solve(R, f, closure, tol=tol, wall=wall)
              if s.phases == 2 and s.converged]
    stable = [s for s in states if s.stable]
    if not stable:
        raise StabilityError(f"no stable plug state at R = {R:g}, f = {f:g} "
                             f"({len(states)} plug state(s) found)")
    return max(stable, key=lambda s: s.plug_width)
