import math

import numpy as np
import pytest

from hydro import closures
from plugflow.scene import N_ETA, NU_MAX

CLOSURES = [closures.get(n) for n in closures.available()]


@pytest.mark.parametrize("c", CLOSURES, ids=lambda c: c.name)
def test_dilute_limits(c):
    # n -> 0 recovers dilute Enskog-Boltzmann: every factor -> 1; O(n) corrections, so
    # n = 1e-8 must agree to ~1e-7
    n = np.array(1e-8)
    for fun in (c.Z, c.F_eta, c.F_k, c.G, c.D):
        assert float(fun(n)) == pytest.approx(1.0, abs=1e-7)


@pytest.mark.parametrize("c", CLOSURES, ids=lambda c: c.name)
def test_divergences(c):
    # eta diverges at n_eta (fluidity -> 0 linearly); Z, F_k, G at close packing
    assert float(c.fluidity(np.array(N_ETA))) == 0.0
    below, above = c.fluidity(np.array(N_ETA - 1e-6)), c.fluidity(np.array(N_ETA + 1e-6))
    assert below > 0 > above
    near = np.array(1 - 1e-9)
    for fun in (c.Z, c.F_k, c.G):
        assert float(fun(near)) > 1e3
        assert np.all(np.diff(fun(np.linspace(0.01, 0.99, 200))) > 0)  # monotone


@pytest.mark.parametrize("c", CLOSURES, ids=lambda c: c.name)
def test_dZ_matches_finite_difference(c):
    n = np.linspace(0.02, 0.95, 97)
    n = n[np.abs(NU_MAX * n - 0.70) > 1e-3]  # enskog's contact value has a kink at nu = 0.70
    h = 1e-6
    fd = (c.Z(n + h) - c.Z(n - h)) / (2 * h)
    # central difference error ~ h^2 Z''' (< 1e-6 relative here)
    np.testing.assert_allclose(c.dZ(n), fd, rtol=1e-6)


@pytest.mark.parametrize("c", CLOSURES, ids=lambda c: c.name)
def test_inverse_equation_of_state(c):
    n = np.concatenate([np.geomspace(1e-10, 0.5, 50), np.linspace(0.5, 1 - 1e-8, 50)])
    # two Newton steps from a 4001-point table: round-off level
    np.testing.assert_allclose(c.n_of_h(c.h(n)), n, rtol=1e-12)


def test_enskog_is_henderson_below_070():
    c = closures.get("enskog")
    nu = 0.5
    chi = (1 - 7 * nu / 16) / (1 - nu) ** 2
    assert float(c.Z(np.array(nu / NU_MAX))) == pytest.approx(1 + 2 * nu * chi, rel=1e-14)
    # the continuation above 0.70 is continuous there
    a, b = c.chi(np.array(0.70 / NU_MAX - 1e-12)), c.chi(np.array(0.70 / NU_MAX + 1e-12))
    assert float(a) == pytest.approx(float(b), rel=1e-9)


def test_gzb_constants():
    c = closures.get("gzb")
    assert c.a == pytest.approx(1 - math.sqrt(3 / 8))
    assert c.b == pytest.approx(math.sqrt(8) * 2 / math.sqrt(3))  # sqrt(8) n_max d^2


def test_new_closure_needs_no_solver_change():
    class Dilute(closures.Closure):
        name = "dilute-test"

        def Z(self, n):
            return 1 + 0 * n

        def dZ(self, n):
            return 0 * n

        def F_eta_base(self, n):
            return 1 + 0 * n

        def F_k(self, n):
            return 1 + 0 * n

        def G(self, n):
            return 1 + 0 * n

    from hydro import one_phase

    s = one_phase(1.0, 0.2, closure=Dilute())
    assert s.converged and s.closure == "dilute-test"


def test_unknown_closure():
    with pytest.raises(ValueError, match="unknown closure 'nope'"):
        closures.get("nope")
