import math
from types import SimpleNamespace

import numpy as np
import pytest
from scipy.integrate import solve_bvp
from scipy.optimize import brentq

from hydro import bistable_window, border_point, plug_branch, solve, trace
from hydro.branch import find_folds, refined_folds


def _bratu_exact_fold():
    """u = 2 ln[cosh(theta/4) / cosh((x - 1/2) theta/2)], lambda = theta^2 / (2 cosh^2(theta/4));
    the fold is where d lambda / d theta = 0, i.e. (theta/4) tanh(theta/4) = 1."""
    z = brentq(lambda z: z * math.tanh(z) - 1.0, 0.5, 3.0)
    theta = 4 * z
    return theta**2 / (2 * math.cosh(z) ** 2), 2 * math.log(math.cosh(z))


BRATU_FOLD, BRATU_FOLD_AMPLITUDE = _bratu_exact_fold()  # 3.513830719..., u(1/2) = 1.1868...


def _bratu_at(s, guess):
    """Bratu on [0, 1/2] (symmetric), amplitude u(1/2) = s fixed, lambda unknown."""
    if guess is None:
        x = np.linspace(0, 0.5, 21)
        Y = np.vstack([s * np.sin(np.pi * x), s * np.pi * np.cos(np.pi * x)])
        p0 = [s * np.pi**2 * math.exp(-s / 2)]
    else:
        x = np.linspace(0, 0.5, 41)
        Y, p0 = guess.raw.sol(x), guess.raw.p

    def fun(x, y, p):
        return np.vstack([y[1], -p[0] * np.exp(y[0])])

    def bc(ya, yb, p):
        return np.array([ya[0], yb[1], yb[0] - s])

    raw = solve_bvp(fun, bc, x, Y, p=p0, tol=1e-8, max_nodes=10000)
    return SimpleNamespace(converged=raw.success, message=raw.message, raw=raw, lam=raw.p[0])


def test_tracer_passes_the_bratu_fold():
    # natural continuation in lambda stops at the fold; continuation in the amplitude passes it
    s, lam, sols, msg = trace(_bratu_at, 0.1, 4.0, 0.05, lam_of=lambda x: x.lam)
    assert msg == "" and s[-1] == pytest.approx(4.0)
    assert len(find_folds(s, lam)) == 1
    folds = refined_folds(_bratu_at, s, lam, sols, lam_of=lambda x: x.lam)
    s_fold, lam_fold = folds[0]
    # golden section to 1e-7 in s, solves to 1e-8: lambda* to better than 1e-7
    assert lam_fold == pytest.approx(BRATU_FOLD, abs=1e-7)
    assert s_fold == pytest.approx(BRATU_FOLD_AMPLITUDE, abs=1e-3)  # sqrt of the lambda error
    assert lam[-1] < lam_fold  # the upper branch was reached


def test_continuous_model_has_no_fold():
    # gap = 0: R(w) - R_c grows from zero with no turning point (hydro/README.md, small-w
    # expansion); both MODEL.md closures
    for closure in ("enskog", "gzb"):
        b = plug_branch(0.5, closure, gap=0.0, w_stop=0.2)
        assert b.folds == []
        assert np.all(np.diff(b.lam) > 0) and np.all(b.stable)
        assert b.lam[0] == pytest.approx(border_point(0.5, closure).R, rel=1e-3)


def test_gap_gives_bistable_window_and_three_states():
    b = plug_branch(0.5, "enskog", gap=0.022, w_stop=0.1)
    R_c = border_point(0.5).R
    win = bistable_window(b, R_c)
    assert win is not None
    R_fold, _ = win
    assert 0.98 * R_c < R_fold < R_c
    R_mid = 0.5 * (R_fold + R_c)
    states = solve(R_mid, 0.5, gap=0.022, branch=b)
    assert [s.phases for s in states] == [1, 2, 2]
    assert [s.stable for s in states] == [True, False, True]
    assert all(s.converged for s in states)
    assert states[1].plug_width < states[2].plug_width
    for s in states[1:]:
        assert s.R == R_mid


def test_solve_far_above_border_gives_one_plug():
    states = solve(2000.0, 0.5)
    assert len(states) == 1 and states[0].phases == 2 and states[0].stable


def test_branch_end_is_explained():
    b = plug_branch(0.5, "gzb", gap=0.0)
    assert b.status == "converged" and "close packing" in b.message


def test_no_solution_is_said():
    # f >= n_eta: no one-phase state, and no border to trace the plug branch from
    [s] = solve(100.0, 0.8)
    assert s.status == "no_solution" and "n_eta" in s.message and not s.converged
    # far beyond the branch end (plug centre at close packing)
    [s] = solve(1e5, 0.5)
    assert s.status == "no_solution" and "close packing" in s.message
