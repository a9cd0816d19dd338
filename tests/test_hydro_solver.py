import math

import numpy as np
import pytest
from scipy.integrate import solve_bvp

from hydro import HydroError, border_point, closures, one_phase, plug_at_width
from hydro.solver import uniform_guess
from plugflow.scene import N_ETA


def _dense(sol, m=2001):
    """Evaluate the collocation solution on a dense uniform grid of [0, 1/2]."""
    x = np.linspace(0, 0.5, m)
    return x, sol._raw.sol(x)


def _eps_form(R, f, eps, start, c):
    """The equations as MODEL.md writes them (u, T with eps explicit), solved independently.

    Unknowns: T, heat flux sqrt(T) F_k T', u, shear stress s = eps sqrt(T) F_eta u', mass M.
    """
    Pstart = start.Pi / eps

    def fun(x, Y, p):
        T, q, u, s, M = Y
        n = c.n_of_h(p[0] / T)
        phi = c.fluidity(n)
        du = s * phi / (eps * np.sqrt(T))
        return np.vstack([q / (np.sqrt(T) * c.F_k(n)),
                          R * n**2 * c.G(n) * T**1.5 - 0.25 * np.sqrt(T) * du**2 / phi,
                          du, -n, n])

    def bc(ya, yb, p):
        return np.array([ya[1], ya[3], ya[4], yb[1], yb[2], yb[4] - f / 2])

    x, raw = start._raw.x, start._raw.y
    Y = np.vstack([raw[0] / eps, raw[1] / eps**1.5, raw[3] / math.sqrt(eps), -raw[2],
                   raw[2]])
    return solve_bvp(fun, bc, x, Y, p=[Pstart], tol=1e-8, max_nodes=50000)


@pytest.mark.parametrize("eps", [1e-3, 2e-2])
def test_density_independent_of_eps(eps):
    # The eps-free form is a derivation: check it against the eps-explicit equations.
    c = closures.get("enskog")
    R, f = 200.0, 0.4
    s = one_phase(R, f, tol=1e-8)
    ref = _eps_form(R, f, eps, s, c)
    assert ref.success, ref.message
    x = np.linspace(0, 0.5, 201)
    n_eps = c.n_of_h(ref.p[0] / ref.sol(x)[0])
    n_free = c.n_of_h(s.Pi / s._raw.sol(x)[0])
    # both solved to 1e-8; profiles agree to that level times the conditioning (~10)
    np.testing.assert_allclose(n_eps, n_free, rtol=1e-6)
    u_free = s._raw.sol(x)[3] / math.sqrt(eps)
    np.testing.assert_allclose(ref.sol(x)[2], u_free, rtol=1e-6, atol=1e-9 * u_free.max())
    assert ref.p[0] == pytest.approx(s.Pi / eps, rel=1e-6)


def test_conditions_hold():
    s = one_phase(500.0, 0.4)
    x, Y = _dense(s)
    tau, q, m, v = Y
    n = closures.get("enskog").n_of_h(s.Pi / tau)
    # mass: Simpson-free check, trapezoid on 2001 points has error ~1e-7 for this smooth n
    assert 2 * np.trapezoid(n, x) == pytest.approx(0.4, abs=1e-6)
    assert abs(q[0]) < 1e-12 and abs(q[-1]) < 1e-10  # no flux (boundary conditions)
    assert abs(v[-1]) < 1e-12  # no slip
    assert np.all(np.diff(n) < 0)  # densest in the middle, where it is coldest


def test_dilute_elastic_limit():
    # R -> 0: conduction flattens T, n = f, u is the parabola of uniform viscosity, and
    # tau_0^2 = 1/(48 R G F_eta) (hydro.solver.uniform_guess). The first correction to T is
    # relative O(f^2 R) (heating ~ m^2 ~ f^2 y^2 against conduction ~ tau^2 ~ 1/R):
    # at f = 0.05, R = 1e-2 that is ~1e-5.
    R, f = 1e-2, 0.05
    s = one_phase(R, f)
    x, Y, Pi = uniform_guess(R, f)
    assert (s.tau.max() - s.tau.min()) / s.tau.mean() < 1e-5
    assert s.tau.mean() == pytest.approx(Y[0, 0], rel=1e-5)
    y = s.y
    parabola = Y[3, 0] * (1 - 4 * y**2)
    np.testing.assert_allclose(s.v, parabola, atol=1e-5 * Y[3, 0])


def test_mesh_refinement_converges():
    # R_c at successive tolerances: the error must shrink, and 1e-5 (the default) is within
    # 1e-5 relative of the 1e-8 answer (hydro/README.md, tolerance study)
    Rs = [border_point(0.5, tol=t).R for t in (1e-3, 1e-5, 1e-8)]
    assert abs(Rs[1] - Rs[2]) < abs(Rs[0] - Rs[2])
    assert Rs[1] == pytest.approx(Rs[2], rel=1e-5)


def test_border_reaches_n_eta():
    b = border_point(0.5)
    assert b.converged
    assert b.n.max() == pytest.approx(N_ETA, abs=1e-9)
    assert one_phase(0.99 * b.R, 0.5).converged
    above = one_phase(1.05 * b.R, 0.5)
    assert not above.converged and "above the phase border" in above.message


def test_border_beyond_n_eta_says_so():
    b = border_point(0.8)
    assert b.status == "no_solution" and "plug" in b.message


@pytest.mark.parametrize("gap", [0.0, 0.022])
def test_plug_moves_as_block_and_matches(gap):
    s = plug_at_width(0.2, 0.5, gap=gap)
    assert s.converged
    yi = s.y_interface
    inside = np.abs(s.y) < yi
    assert np.ptp(s.v[inside]) == 0.0
    # the fluid's shear rate vanishes at the interface (fluidity -> 0), so u is C^1 there
    raw = s._raw
    slope_interface, slope_wall = raw.sol(0.0, 1)[6], raw.sol(1.0, 1)[6]
    # collocation residual 1e-5 bounds the slope error; the exact value is 0
    assert abs(slope_interface) < 1e-4 * abs(slope_wall)
    # density: n_eta on the fluid side, n_eta + gap on the solid side
    assert raw.y[3][0] == pytest.approx(s.Pi / closures.get("enskog").h(N_ETA), rel=1e-9)
    assert s.n[np.abs(s.y) <= yi].min() == pytest.approx(N_ETA + gap, abs=1e-6)
    assert s.mass == pytest.approx(0.5, abs=2e-4)  # trapezoid on the collocation mesh
    assert s.n.max() < 1


def test_bad_input():
    with pytest.raises(HydroError, match="f = 1.5"):
        one_phase(1.0, 1.5)
    with pytest.raises(HydroError, match="R = -1"):
        one_phase(-1.0, 0.5)
    with pytest.raises(HydroError, match="gap"):
        plug_at_width(0.1, 0.5, gap=0.5)


@pytest.mark.parametrize("R, f", [(1e-2, 0.02), (1e6, 0.02), (1e-2, 0.75), (50.0, 0.75),
                                  (1e3, 0.3)])
def test_extremes_converge_or_say_why(R, f):
    s = one_phase(R, f)
    assert s.status in ("converged", "failed")
    if s.converged:
        assert np.all(np.isfinite(s.n)) and s.n.max() <= N_ETA * (1 + 1e-6)
    else:
        assert s.message


@pytest.mark.slow
def test_a_failed_state_carries_null_numbers(tmp_path):
    # f = 0.001, R = 300: the border cannot be computed and the solve fails; its last iterate
    # (v0 ~ -1.7e141 before) must not reach the JSON or the HDF5 file as if it were a state
    import h5py

    from hydro import solve
    from hydro.io import write_solutions
    from hydro.solver import STATE_KEYS

    sols = solve(300.0, 0.001)
    assert sols and not any(s.converged for s in sols)
    summary = sols[0].summary(eps=0.01)
    assert summary["status"] == "failed" and summary["message"]
    assert all(summary[k] is None for k in STATE_KEYS if k in summary)
    assert {"v0", "flow_rate", "u0", "plug_width"} <= set(summary)
    write_solutions(tmp_path / "h.h5", sols, eps=0.01)
    with h5py.File(tmp_path / "h.h5", "r") as h5:
        g = h5["solutions/0000"]
        assert g.attrs["status"] == "failed" and g.attrs["v0"] == "none"
        assert "n" not in g and "u" not in g  # no arrays that look like a profile
