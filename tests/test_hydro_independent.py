"""The hydro stage's numbers against an independent computation written for this test.

The solver (hydro/solver.py) integrates the eps-free first-order system with solve_bvp, the
enskog closure of hydro/closures.py and its tabulated inverse of the equation of state. Here
the same physics is computed another way: the steady equations of docs/MODEL.md section 2
*with eps written out* (T, u, P in units of g H, sqrt(g H), not tau, v, Pi), the enskog
closure typed afresh from MODEL.md section 3, the equation of state inverted by brentq at each
point, and the boundary-value problem solved by shooting from the channel centre with
solve_ivp (DOP853) and a root finder. A mistake in the solver's scaling, its closure, its
equation-of-state inverse, its plug interface or its wall conditions moves these numbers.

Shooting: from y = 0 with m = 0 (symmetry), Q = sqrt(T) F_k T' = 0 (symmetry), u = 0 (the
constant is fixed afterwards by u(1/2) = 0, no slip), the unknowns (T0, P) are found from
Q(1/2) = 0 (adiabatic wall) and m(1/2) = f/2 (mass). Inside the plug (n >= n_eta) the fluidity
1/F_eta is zero, so u is constant and there is no viscous heating: the solid equations.
"""

import math

import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, root

NU_MAX = math.pi / (2 * math.sqrt(3))
N_ETA = 0.71 / NU_MAX
EPS = math.sqrt(3) / (4 * math.sqrt(math.pi)) / 40.0  # a channel 40 d wide


# ---- the enskog closure, from docs/MODEL.md section 3 ------------------------------------
def chi(n):
    nu = NU_MAX * n

    def henderson(x):
        return (1 - 7 * x / 16) / (1 - x) ** 2
    return henderson(nu) if nu < 0.70 else henderson(0.70) * (NU_MAX - 0.70) / (NU_MAX - nu)


def Z(n):
    return 1 + 2 * NU_MAX * n * chi(n)


def fluidity(n):
    """1 / F_eta, zero at and above n_eta (the viscosity diverges there)."""
    if n >= N_ETA:
        return 0.0
    nu, c = NU_MAX * n, chi(n)
    D = (1 - n) / (1 - n / N_ETA)
    return 1.0 / ((1 / c + 2 * nu + (1 + 8 / math.pi) * nu * nu * c) * D)


def F_k(n):
    nu, c = NU_MAX * n, chi(n)
    return 1 / c + 3 * nu + (9 / 4 + 4 / math.pi) * nu * nu * c


def density(P, T):
    """n from n T Z(n) = P."""
    h = P / T
    return brentq(lambda n: n * Z(n) - h, 1e-14, 1 - 1e-12, xtol=1e-15, rtol=1e-14)


# ---- shooting -----------------------------------------------------------------------------
def _rhs(R, P):
    def rhs(y, s):
        T, Q, m, u, I = s
        n = density(P, T)
        st = math.sqrt(T)
        du = -m * fluidity(n) / (EPS * st)
        return [Q / (st * F_k(n)),
                R * n * n * chi(n) * T * st - m * m * fluidity(n) / (4 * EPS**2 * st),
                n, du, n * u]
    return rhs


def _integrate(R, T0, P):
    def interface(y, s):  # n = n_eta: where the plug ends
        return density(P, s[0]) - N_ETA
    return solve_ivp(_rhs(R, P), (0.0, 0.5), [T0, 0.0, 0.0, 0.0, 0.0], method="DOP853",
                     rtol=1e-11, atol=1e-14, events=interface, dense_output=True)


def shoot(R, f, T0, P):
    """The state at (R, f) from a starting guess (T0, P): T0, P, u0, flow rate, n_center,
    n_wall, plug width (all in MD-free units: y in H, u in sqrt(g H), T in g H)."""
    def miss(x):
        sol = _integrate(R, math.exp(x[0]), math.exp(x[1]))
        T, Q, m, _, _ = sol.y[:, -1]
        return [Q / (R * T**1.5), m / (0.5 * f) - 1.0]

    r = root(miss, [math.log(T0), math.log(P)], method="hybr", options={"xtol": 1e-12})
    assert r.success, r.message
    T0, P = math.exp(r.x[0]), math.exp(r.x[1])
    sol = _integrate(R, T0, P)
    T, Q, m, u_w, I_w = sol.y[:, -1]
    y_plug = sol.t_events[0][0] if len(sol.t_events[0]) else 0.0
    return {"T0": T0, "P": P, "u0": -u_w, "flow_rate": 2 * (I_w - u_w * m),
            "n_center": density(P, T0), "n_wall": density(P, T), "plug_width": 2 * y_plug}


def _solver_numbers(s):
    sm = s.summary(EPS)
    return {"T0": sm["T0"], "P": sm["P"], "u0": sm["u0"], "flow_rate": sm["flow_rate"],
            "n_center": sm["n_center"], "n_wall": sm["n_wall"], "plug_width": s.plug_width}


# Tolerances. State numbers: solve_bvp at the default tol 1e-5 bounds the relative residual;
# the shooting is converged to ~1e-10; measured disagreement (these seven states) at most
# 4.6e-6 (T0 of the w = 0.3 plug), most below 3e-7; 2e-5 is the solver's own tolerance with a
# factor 2 of room. A wrong factor in any term, the eps scaling off by a power or a misplaced
# interface moves these numbers by percents. The flow rate: the solver integrates Q = int n u
# dy by the trapezoid rule on its collocation mesh (~120 nodes), measured 1.5e-4 off at most
# (one-phase states; 4e-6 with a plug); 1e-3 bounds that quadrature error, still far below
# the MD's statistical error of Q (about 1 %, docs/errors.md).
RTOL = 2e-5
RTOL_Q = 1e-3


def _check(got, want):
    for k in ("T0", "P", "u0", "n_center", "n_wall"):
        assert got[k] == pytest.approx(want[k], rel=RTOL), (k, got[k], want[k])
    assert got["flow_rate"] == pytest.approx(want["flow_rate"], rel=RTOL_Q)


@pytest.mark.parametrize("R, f", [(100.0, 0.3), (350.0, 0.5), (30.0, 0.6)])
def test_one_phase_states_equal_the_shooting_solution(R, f):
    from hydro.solver import one_phase

    s = one_phase(R, f, "enskog")
    assert s.converged and s.phases == 1
    want = _solver_numbers(s)
    # start the shooting 10 % away from the solver's answer: it must find the state itself
    got = shoot(R, f, 1.1 * want["T0"], 0.9 * want["P"])
    assert got["plug_width"] == 0.0
    _check(got, want)


def test_phase_border_equals_the_shooting_border():
    """R_c(f = 0.5): the R at which the centre density of the one-phase state reaches n_eta.
    By shooting: the unknowns (P, R) with T0 = P / (n_eta Z(n_eta))."""
    from hydro.solver import border_point

    b = border_point(0.5, "enskog")
    assert b.converged

    def miss(x):
        P, R = math.exp(x[0]), math.exp(x[1])
        sol = solve_ivp(_rhs(R, P), (0.0, 0.5), [P / (N_ETA * Z(N_ETA)), 0, 0, 0, 0],
                        method="DOP853", rtol=1e-11, atol=1e-14)
        T, Q, m, _, _ = sol.y[:, -1]
        return [Q / (R * T**1.5), m / 0.25 - 1.0]

    r = root(miss, [math.log(0.9 * b.Pi / EPS), math.log(1.1 * b.R)], method="hybr",
             options={"xtol": 1e-12})
    assert r.success, r.message
    R_c = math.exp(r.x[1])
    assert R_c == pytest.approx(b.R, rel=RTOL), (R_c, b.R)
    assert 300 < R_c < 450  # the enskog no-slip border at f = 0.5 (hydro/README.md: 379.66)


def test_plug_states_equal_the_shooting_solution():
    """Plugs of width w = 0.2 and 0.3 (the solver's R(w), continued from one to the next as
    the branch does) shot at that R: the same width, T, P, u. At f = 0.5 these are R = 656
    and 2318 (1.7 and 6.1 R_c)."""
    from hydro.solver import plug_at_width

    guess = None
    for w in (0.2, 0.3):
        s = plug_at_width(w, 0.5, "enskog", guess=guess)
        assert s.converged and s.phases == 2
        want = _solver_numbers(s)
        got = shoot(s.R, 0.5, 1.1 * want["T0"], 0.9 * want["P"])
        assert got["plug_width"] == pytest.approx(w, rel=RTOL)
        assert got["n_center"] > N_ETA
        _check(got, want)
        guess = s


GAP = 0.022  # the gap of tests/test_hydro_branch.py's bistable window


def _solid_rhs(R, P):
    """Inside a plug with the ``gap`` option: the density n_fluid(P, T) + gap, no shear."""
    def rhs(y, s):
        T, Q, m, u, I = s
        n = min(density(P, T), 1 - GAP - 1e-12) + GAP
        st = math.sqrt(T)
        return [Q / (st * F_k(n)), R * n * n * chi(n) * T * st, n, 0.0, n * u]
    return rhs


def _R_of_w(w, f, guess):
    """R of the plug of width w by shooting: unknowns (T0, P, R); conditions n_fluid = n_eta
    at the interface y = w/2, Q(1/2) = 0, m(1/2) = f/2."""
    yi = 0.5 * w

    def miss(x):
        T0, P, R = (math.exp(v) for v in x)
        a = solve_ivp(_solid_rhs(R, P), (0, yi), [T0, 0, 0, 0, 0], method="DOP853",
                      rtol=1e-11, atol=1e-14)
        b = solve_ivp(_rhs(R, P), (yi, 0.5), a.y[:, -1], method="DOP853", rtol=1e-11,
                      atol=1e-14)
        T, Q, m, _, _ = b.y[:, -1]
        return [a.y[0, -1] * N_ETA * Z(N_ETA) / P - 1, Q / (R * T**1.5), m / (0.5 * f) - 1]

    r = root(miss, [math.log(v) for v in guess], method="hybr", options={"xtol": 1e-12})
    assert r.success, r.message
    return [math.exp(v) for v in r.x]


@pytest.mark.slow
def test_bistable_window_equals_the_shooting_fold():
    """With the gap option the plug branch folds below R_c: the bistable window R_fold < R <
    R_c. The fold by shooting: the minimum over w of R(w), each R(w) shot independently."""
    from scipy.optimize import minimize_scalar

    from hydro import bistable_window, border_point, plug_branch

    b = plug_branch(0.5, "enskog", gap=GAP, w_stop=0.1)
    R_c = border_point(0.5).R
    R_fold, _ = bistable_window(b, R_c)
    w_fold = b.folds[0][0]
    near = min(b.solutions, key=lambda s: abs(s.plug_width - w_fold))
    guess = [1.05 * near.tau0 / EPS, 0.95 * near.Pi / EPS, 1.02 * near.R]

    def R(w):
        guess[:] = _R_of_w(w, 0.5, guess)  # continue from the last root
        return guess[2]

    m = minimize_scalar(R, bounds=(0.3 * w_fold, 3 * w_fold), method="bounded",
                        options={"xatol": 1e-7})
    # measured 2.8e-8 in R_fold (the solver refines its folds to its tolerance); the width at
    # the fold is flat to second order in R, so only to 4e-4 relative (bound 1e-2)
    assert m.fun == pytest.approx(R_fold, rel=RTOL)
    assert m.x == pytest.approx(w_fold, rel=1e-2)
    # the window itself, (R_c - R_fold) / R_c = 0.70 %, pinned by both computations
    assert (R_c - m.fun) / R_c == pytest.approx((R_c - R_fold) / R_c, rel=1e-3)
