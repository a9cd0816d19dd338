"""Wall boundary conditions of the hydrodynamics (hydro/walls.py, docs/MODEL.md section 2a):
the friction law against an independent Monte Carlo of wall-disk collisions, the energy
balance every steady state must satisfy, and the no-slip limit of the kinetic conditions."""

import math

import numpy as np
import pytest

from hydro.branch import solve
from hydro.solver import one_phase
from hydro.walls import NO_SLIP, WallError, for_scene, kinetic


def _friction_monte_carlo(s, theta_max, samples, rng):
    """S/N of a Maxwellian gas (mean s along the wall, unit temperature) hitting fixed disks.

    Independent of the quadrature: contact angles drawn uniformly in [-theta_max, theta_max],
    velocities drawn from the Maxwellian, each approaching contact weighted by its rate
    (v.k) and giving the impulse 2 (v.k) k, summed.
    """
    t = rng.uniform(-theta_max, theta_max, samples)
    v = rng.normal(0.0, 1.0, (samples, 2))
    v[:, 0] += s
    k = np.stack([np.sin(t), -np.cos(t)], axis=1)  # towards the wall (lower wall)
    vk = np.sum(v * k, axis=1)
    hit = vk > 0
    imp = 2 * vk[hit, None] ** 2 * k[hit]
    return abs(imp[:, 0].sum()) / abs(imp[:, 1].sum())


@pytest.mark.parametrize("s", [0.3, 1.0, 3.0])
def test_friction_law_against_monte_carlo(s):
    rng = np.random.default_rng(3)
    w = kinetic(eps=0.01)
    mc = _friction_monte_carlo(s, w.theta_max, 2_000_000, rng)
    # 2e6 samples: the ratio's statistical error is ~0.3 % at s = 0.3 (the tangential sum
    # is a small difference) and less above; 2 % is ~6 sigma and far below any error in the
    # law itself (a missing factor or a wrong angle range moves it by > 10 %)
    assert float(w.friction(s)) == pytest.approx(mc, rel=0.02)


def test_friction_law_limits():
    w = kinetic(eps=0.01)
    # odd in the slip, linear at small slip with the closed-form slope, saturating at the
    # closed-form limit (hydro/walls.py); 1e-6 relative: quadrature error of 32-point
    # Gauss-Legendre on smooth integrands is far below
    tm = math.pi / 6
    slope = math.sqrt(2 / math.pi) * (tm - math.sin(2 * tm) / 2) / math.sin(tm)
    assert float(w.friction(1e-7)) / 1e-7 == pytest.approx(slope, rel=1e-6)
    assert float(w.friction(-0.7)) == pytest.approx(-float(w.friction(0.7)), rel=1e-12)
    assert float(w.friction(1e4)) == pytest.approx(w.max_friction, rel=1e-3)
    assert w.slip_for(float(w.friction(2.5))) == pytest.approx(2.5, rel=1e-9)
    assert math.isinf(w.slip_for(0.5))  # beyond what touching disks can hold


def _dissipation_and_flow(sol):
    """int_0^{1/2} R n^2 G tau^{3/2} dy and Q = int n v dy, from the solution's own mesh."""
    from hydro.closures import get

    c = get(sol.closure)
    half = sol.y >= 0
    y, n, tau, v = sol.y[half], sol.n[half], sol.tau[half], sol.v[half]
    # fine resampling of the piecewise profiles before the quadrature
    yy = np.linspace(0.0, 0.5, 20001)
    nn, tt, vv = (np.interp(yy, y, a) for a in (n, tau, v))
    D = np.trapezoid(sol.R * nn**2 * c.G(nn) * tt**1.5, yy)
    return D, 2 * np.trapezoid(nn * vv, yy)


@pytest.mark.parametrize("wall", [NO_SLIP, kinetic(0.005)], ids=["no-slip", "kinetic"])
@pytest.mark.parametrize("R,f", [(1020.7, 0.306), (502.05, 0.617)], ids=["one-phase", "plug"])
def test_energy_balance_gravity_work_is_dissipated(R, f, wall):
    # The walls are elastic, so all the work gravity does (Q, scaled: 1/8 of it per half
    # channel) is dissipated in the bulk: int_0^{1/2} R n^2 G tau^{3/2} = Q / 8. With slip this
    # holds only with the slip-heating condition q = v m / 4 at the wall (q = 0 would miss
    # f v_w / 8, 30-50 % of Q / 8 on these scenes). 5e-3: linear interpolation of a solution
    # of tolerance 1e-5 on a few hundred nodes; measured deviations are ~1e-4.
    sols = [s for s in solve(R, f, wall=wall) if s.converged]
    assert sols
    for s in sols:
        assert s.boundary == wall.kind
        D, Q = _dissipation_and_flow(s)
        assert D == pytest.approx(Q / 8, rel=5e-3)
        if wall.kind == "kinetic":
            assert s.v[-1] > 0.05 * s.v0  # it does slip


def test_kinetic_conditions_tend_to_no_slip():
    # the slip condition Phi(s) Pi = eps f / 2 forces s -> 0 as eps -> 0: the kinetic state
    # approaches the no-slip one, and the velocity difference falls in proportion to eps
    R, f = 1020.7, 0.306
    ref = one_phase(R, f)
    dv = []
    for eps in (1e-3, 1e-4):
        s = one_phase(R, f, wall=kinetic(eps))
        assert s.converged
        dv.append(abs(s.v0 - ref.v0) / ref.v0)
    # linear in eps: ratio 0.1 between the two (0.05-0.15 leaves room for the next order;
    # an O(1) slip that does not vanish, or one of higher order, falls outside)
    assert 0.05 * dv[0] < dv[1] < 0.15 * dv[0]


def test_wall_choice_follows_the_scene():
    assert for_scene("bounce-back", "auto", 0.005).kind == "no-slip"
    assert for_scene("rough", "auto", 0.005, L=45.6).kind == "kinetic"
    assert for_scene("rough", "no-slip", 0.005).kind == "no-slip"
    with pytest.raises(WallError, match="no shear stress"):
        for_scene("flat", "auto", 0.005)
    with pytest.raises(WallError, match="boundary"):
        for_scene("rough", "sticky", 0.005)


@pytest.mark.slow
def test_cli_records_the_conditions(cli, tmp_path):
    import json

    scene = tmp_path / "scene.json"
    p = cli("scene", "--r", 0.9, "--f", 0.3, "--N", 1155, "--L-over-H", 1.25, "--walls",
            "rough", "--out", scene)
    assert p.returncode == 0, p.stderr
    p = cli("hydro", "scene", scene, "--out", tmp_path / "h.h5", "--json")
    assert p.returncode == 0, p.stderr
    data = json.loads(p.stdout)
    assert data["boundary"] == "kinetic"
    assert data["solutions"][0]["u_wall"] > 0
    p = cli("hydro", "solve", "--f", 0.3, "--R", 100, "--boundary", "kinetic")
    assert p.returncode == 2 and "--eps" in p.stderr


@pytest.mark.slow
def test_border_and_branch_of_a_sweeps_geometry(cli, tmp_path):
    # --N --L-over-H --walls: each f takes eps and the wall spacing of the channel of N disks
    # whose filled-width density is f. Checked against the other path: the scene file's own
    # eps and L, given by hand as --eps and --wall-spacing (the same solve, so to the
    # solver's tolerance 1e-5); bounce-back walls give the eps-free no-slip border exactly.
    import json

    from hydro.walls import rough_wall_spacing

    scene = tmp_path / "scene.json"
    assert cli("scene", "--r", 0.9, "--f", 0.6, "--N", 1155, "--L-over-H", 1.25, "--walls",
               "rough", "--out", scene).returncode == 0
    sc = json.loads(scene.read_text())
    hf, eps = sc["hydro"]["f"], sc["hydro"]["eps"]
    p = cli("hydro", "border", "--f", hf, "--N", 1155, "--L-over-H", 1.25, "--walls", "rough",
            "--boundary", "auto", "--json")
    assert p.returncode == 0, p.stderr
    geo = json.loads(p.stdout)
    assert geo["boundary"] == "kinetic" and geo["eps"][0] == pytest.approx(eps, rel=1e-9)
    q = cli("hydro", "border", "--f", hf, "--boundary", "kinetic", "--eps", eps,
            "--wall-spacing", rough_wall_spacing(sc["L"]), "--json")
    assert q.returncode == 0, q.stderr
    assert geo["R_c"][0] == pytest.approx(json.loads(q.stdout)["R_c"][0], rel=1e-5)
    bb = cli("hydro", "border", "--f", 0.5, "--N", 1155, "--L-over-H", 1.25, "--walls",
             "bounce-back", "--boundary", "auto", "--json")
    free = cli("hydro", "border", "--f", 0.5, "--json")
    assert json.loads(bb.stdout)["boundary"] == "no-slip"
    assert json.loads(bb.stdout)["R_c"] == json.loads(free.stdout)["R_c"]
    br = cli("hydro", "branch", "--f", hf, "--N", 1155, "--L-over-H", 1.25, "--walls", "rough",
             "--boundary", "auto", "--R-max", 400, "--json")
    assert br.returncode == 0, br.stderr
    # the branch starts at the same border
    assert json.loads(br.stdout)["R_c"] == pytest.approx(geo["R_c"][0], rel=1e-5)
    for bad in (("--N", 1155), ("--N", 1155, "--L-over-H", 1.25, "--walls", "rough", "--eps",
                                0.01), ("--boundary", "auto")):
        r = cli("hydro", "border", "--f", 0.5, *bad)
        assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, (bad, r.stderr)
