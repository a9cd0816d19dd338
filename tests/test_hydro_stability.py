"""Linear stability of the x-independent states (hydro/stability.py) against known results.

Each test compares with a result obtained independently of the operator: closed-form modes of
the quiescent gas, the homogeneous cooling state's shear threshold from the physical
(dimensional) coefficients, the derivative of the steady solver's own family of states.
"""

import json
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from hydro import stability as S
from hydro.walls import kinetic
from plugflow.scene import N_MAX


def _sorted(values):
    return np.array(sorted(values, key=lambda z: (-z.real, z.imag)))


def test_chebyshev_differentiates_polynomials_exactly():
    y, D = S.chebyshev(12)
    assert np.allclose(y, -y[::-1], rtol=0, atol=0)  # exact mirror points
    for p in range(13):  # degree <= N: exact up to round-off (entries of D are O(N^2))
        assert np.allclose(D @ y**p, p * y ** max(p - 1, 0) * (p > 0), atol=1e-10)


# ------------------------------------------------------------------------------------------
# quiescent elastic gas between no-slip adiabatic walls (g = 0, r = 1): closed form at k = 0
# ------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def quiescent():
    return S.uniform_state(n=0.3, T=0.01, R=0.0, eps=0.005, points=32)


def test_quiescent_gas_modes_in_closed_form(quiescent):
    """At k = 0 the x-velocity decouples: n s u1 = eta u1'', u1(+-1/2) = 0, so
    s = -(eta/n)(j pi)^2. (n1, v1, T1) ~ (cos, sin, cos)(j pi (y + 1/2)) meet v1 = 0 and
    T1' = 0, and s is an eigenvalue of a 3 x 3 matrix per j (sound pair and heat mode)."""
    b = quiescent
    cf = S.coefficients(b)
    n, eta, zeta, kap = b.n[0], cf.eta[0], cf.zeta[0], cf.kap[0]
    p_n, p_T, p = cf.p_n[0], cf.p_T[0], b.p
    spec = S.spectrum(b, 0.0, gravity=0.0, vectors=True)
    found = np.concatenate([spec["varicose"][0], spec["sinuous"][0]])
    tails = np.array([S.tail(b, v) for cls in ("varicose", "sinuous") for v in spec[cls][1].T])
    for j in range(1, 5):
        q = j * math.pi
        expected = [-(eta / n) * q * q]
        M = np.array([[0, -n * q, 0],
                      [q * p_n / n, -(eta + zeta) * q * q / n, q * p_T / n],
                      [0, -p * q / n, -kap * q * q / n]])
        expected += list(np.linalg.eigvals(M))
        for s in expected:
            # 32 Chebyshev intervals resolve sin(4 pi y) to round-off; 1e-9 leaves room for
            # the O(N^4) conditioning of the second-derivative matrix
            assert np.min(np.abs(found - s)) < 1e-9 * abs(s), (j, s)
    # the two neutral modes: a uniform change of density, and of temperature (mass and
    # energy are conserved between elastic, impenetrable, adiabatic walls); the third neutral
    # eigenvalue is the collocation's saw-tooth density (module docstring), which the
    # spectral-tail test must flag
    neutral = np.abs(found) < 1e-10
    assert np.sum(neutral & (tails < S.TAIL)) == 2
    assert np.all(tails[neutral & (tails >= S.TAIL)] > 0.5)


def test_quiescent_gas_modes_come_in_both_symmetries(quiescent):
    """The shear mode j = 1 (u1 ~ cos(pi y)) is varicose, j = 2 (sin(2 pi y)) sinuous."""
    b = quiescent
    cf = S.coefficients(b)
    s1, s2 = (-(cf.eta[0] / b.n[0]) * (j * math.pi) ** 2 for j in (1, 2))
    spec = S.spectrum(b, 0.0, gravity=0.0)
    assert np.min(np.abs(spec["varicose"][0] - s1)) < 1e-9 * abs(s1)
    assert np.min(np.abs(spec["sinuous"][0] - s1)) > 1e-3 * abs(s1)
    assert np.min(np.abs(spec["sinuous"][0] - s2)) < 1e-9 * abs(s2)


# ------------------------------------------------------------------------------------------
# homogeneous cooling state (no walls): the shear-mode threshold
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("r", [0.9, 0.6])
def test_homogeneous_cooling_shear_threshold(r):
    """Transverse shear mode of the HCS. With velocities scaled by sqrt(T(t)) it grows at
    zeta_c / 2 - (eta / n) k^2, zeta_c = Gamma / (n T) the cooling rate: unstable below
    k_c^2 d^2 = pi (1 - r^2) n^2 d^4 G / F_eta (MODEL.md 2b), computed here from the physical
    coefficients in units of d, independently of the operator's eps, R scaling."""
    H, nrel, Tscaled = 60.0, 0.25, 0.02
    eps = math.sqrt(3) / (4 * math.sqrt(math.pi) * H)
    R = (2 * math.pi / 3) * (1 - r * r) * H * H
    from hydro.closures import get

    c = get("enskog")
    n_d = nrel * N_MAX  # number density in 1/d^2
    G, F_eta = float(c.G(nrel)), float(c.F_eta(nrel))
    k_c_d = math.sqrt(math.pi * (1 - r * r) * G / F_eta) * n_d
    T_d = Tscaled * H  # g = d = 1
    zeta_c = math.sqrt(math.pi) * (1 - r * r) * n_d * math.sqrt(T_d) * G  # per unit MD time
    zeta_scaled = zeta_c * math.sqrt(H)  # time unit sqrt(H / g)

    def growth(k):
        b = S.periodic_state(nrel, Tscaled, R, eps, q=0.0)
        s, V = S.spectrum(b, k, gravity=0.0, vectors=True)["none"]
        transverse = [si for si, v in zip(s, V.T, strict=True)
                      if abs(v[2]) > 0.999 * np.linalg.norm(v)]  # v1 only
        assert len(transverse) == 1
        return transverse[0].real + zeta_scaled / 2

    k_c = brentq(growth, 1e-3, 1e3, xtol=1e-12)
    # the only error is brentq's and the closure's central-difference derivative (none enters
    # the transverse mode): 1e-9 relative
    assert k_c == pytest.approx(k_c_d * H, rel=1e-9)
    # and the uniform temperature perturbation cools at (3/2) zeta_c (Gamma ~ T^{3/2})
    b = S.periodic_state(nrel, Tscaled, R, eps, q=0.0)
    s, V = S.spectrum(b, 0.0, gravity=0.0, vectors=True)["none"]
    heat = [si for si, v in zip(s, V.T, strict=True) if abs(v[3]) > 0.999 * np.linalg.norm(v)]
    assert heat[0].real == pytest.approx(-1.5 * zeta_scaled, rel=1e-9)


# ------------------------------------------------------------------------------------------
# channel states: consistency with the steady solver, symmetry, convergence
# ------------------------------------------------------------------------------------------
EPS = 0.005  # H = 49 d


@pytest.fixture(scope="module", params=["no-slip", "kinetic"])
def channel(request):
    wall = kinetic(EPS) if request.param == "kinetic" else S.NO_SLIP
    R, f = 100.0, 0.3
    sol = S.steady_state(R, f, EPS, wall=wall)
    assert sol.converged
    return R, f, wall, sol


def test_neutral_mode_is_the_neighbouring_steady_state(channel):
    """At k = 0 the steady states at fixed R form a family in f (mass), so s = 0 is an
    eigenvalue and its eigenfunction is d(n, u, T)/df of the steady solver, wall conditions
    included. An error in any linearised term or in the wall rows breaks the match."""
    R, f, wall, sol = channel
    b = S.base_state(sol, EPS, 64, wall)
    m = S.modes(b, 0.0, 1, shapes=True)[0]
    assert abs(m["growth_rate"]) < 1e-8 and abs(m["frequency"]) < 1e-8
    assert m["symmetry"] == "varicose"
    d = 1e-4
    plus, minus = (S.base_state(S.steady_state(R, f + sg * d, EPS, wall=wall), EPS, 64, wall)
                   for sg in (1, -1))
    ref = np.concatenate([(plus.n - minus.n), (plus.u - minus.u), 0 * plus.n,
                          (plus.T - minus.T)]) / (2 * d)
    vec = np.concatenate([m["n"], m["u"], m["v"], m["T"]])
    c = np.vdot(ref, vec) / np.vdot(ref, ref)
    # central difference in f: error O(d^2) ~ 1e-8, plus the steady solves' tolerance 1e-8
    assert np.max(np.abs(vec - c * ref)) < 1e-6 * np.max(np.abs(vec))


def test_operator_commutes_with_the_reflection(channel):
    R, f, wall, sol = channel
    b = S.base_state(sol, EPS, 32, wall)
    A, _ = S.operator(b, 3.0)
    P = S.reflection(len(b.y))
    # entries of A reach ~ N^4 eps ~ 1e4; the base state is symmetric to round-off
    assert np.max(np.abs(P @ A @ P - A)) < 1e-9 * np.max(np.abs(A))


def test_leading_eigenvalues_converge(channel):
    """Six digits at 48 Chebyshev intervals (the default, 64, has margin): docs/stability.md."""
    R, f, wall, sol = channel
    lead = {}
    for N in (48, 96):
        b = S.base_state(sol, EPS, N, wall)
        lead[N] = [complex(m["growth_rate"], m["frequency"]) for m in S.modes(b, 5.0, 4)]
    for a, z in zip(lead[48], lead[96], strict=True):
        assert abs(a - z) < 1e-6 * abs(z)


def test_modes_are_those_of_the_full_spectra(channel):
    """modes() takes eigenvectors and the check grid's eigenvalue by shift-invert; the full QZ
    of both grids with every eigenvector (spectrum) must give the same modes: eigenvalues
    bit for bit (both from the same QZ), the check grid's nearest eigenvalue to 1e-9 of |s|
    (two algorithms on one matrix pair), eigenvectors to 1e-6 after fixing their phase (the
    leading modes here are well separated; a cluster's vectors are only defined to its
    conditioning)."""
    R, f, wall, sol = channel
    b, fine = S.base_state(sol, EPS, 48, wall), S.base_state(sol, EPS, 72, wall)
    k = 5.0
    got = S.modes(b, k, 4, check=fine, shapes=True)
    full, full_fine = S.spectrum(b, k, vectors=True), S.spectrum(fine, k)
    for m in got:
        s = complex(m["growth_rate"], m["frequency"])
        vals, vecs = full[m["symmetry"]]
        i = int(np.argmin(np.abs(vals - s)))
        assert vals[i] == s
        near = full_fine[m["symmetry"]][0]
        assert np.min(np.abs(near - s)) == pytest.approx(
            m["resolution_error"] * max(abs(s), 1e-3 * max(
                np.max(np.abs(v)) for v, _ in full.values())), abs=1e-9 * abs(s))
        ref = vecs[:, i]
        vec = np.concatenate([m[c] for c in "nuvT"])
        c = np.vdot(ref, vec) / np.vdot(ref, ref)
        assert np.max(np.abs(vec - c * ref)) < 1e-6 * np.max(np.abs(vec))


def test_k_to_zero_is_continuous(channel):
    R, f, wall, sol = channel
    b = S.base_state(sol, EPS, 48, wall)
    s0 = _sorted(S.spectrum(b, 0.0)["sinuous"][0])[:3]
    s1 = S.spectrum(b, 1e-4)["sinuous"][0]
    for z in s0:  # s(k) - s(0) = O(k) (advection, i k u); 1e-4 * |u| ~ 1e-2 here
        assert np.min(np.abs(s1 - z)) < 1e-4 * 10 * np.max(np.abs(b.u)) + 1e-9


def test_one_phase_default_scene_is_stable(channel):
    R, f, wall, sol = channel
    res = S.analyse(R, f, EPS, [0.5, 2 * math.pi / 1.25, 20.0], wall=wall, count=3, points=48)
    assert res["status"] == "stable" and res["critical_L_over_H"] is None
    for row in res["modes"]:
        assert all(m["resolved"] for m in row)
        assert {m["symmetry"] for m in row} <= {"sinuous", "varicose"}


def test_plug_states_and_the_border_are_refused():
    from hydro.branch import solve

    sol = [s for s in solve(1833.5, 0.5) if s.phases == 2][0]
    with pytest.raises(S.StabilityError, match="plug"):
        S.base_state(sol, 0.0025)
    res = S.analyse(1833.5, 0.5, 0.0025, [1.0])
    assert res["status"] == "refused" and "plug" in res["message"]


def test_critical_length():
    # growth positive for k < 2 (zero crossing at k = 2 by linear interpolation)
    assert S.critical_length([1, 1.5, 2.5, 3], [0.2, 0.1, -0.1, -0.3]) == pytest.approx(
        2 * math.pi / 2.0)
    assert S.critical_length([1, 2], [-1, -2]) is None
    assert S.critical_length([1, 2], [1, 2]) == pytest.approx(math.pi)  # a bound
    # an unresolved k (growth -inf) is no crossing: the resolved largest k grows, a bound
    # (the interpolation towards -inf once returned 2 pi / k_i as if it were the crossing)
    assert S.critical_length([2, 3], [0.2, -math.inf]) == pytest.approx(math.pi)
    assert S._largest_k_grows([2, 3], [0.2, -math.inf])
    assert S.critical_length([1, 2, 3], [0.2, -0.2, -math.inf]) == pytest.approx(
        2 * math.pi / 1.5)
    assert not S._largest_k_grows([1, 2, 3], [0.2, -0.2, -math.inf])


def test_cli_stability_json(cli, tmp_path):
    png = tmp_path / "s.png"
    p = cli("hydro", "stability", "--f", "0.3", "--R", "100", "--eps", str(EPS), "--k", "1",
            "4", "--modes", "2", "--points", "32", "--json", "--plot", png)
    assert p.returncode == 0, p.stderr
    data = json.loads(p.stdout)
    assert data["k"] == [1.0, 4.0] and data["status"] == "stable"
    assert data["critical_L_over_H"] is None
    assert len(data["modes"]) == 2 and len(data["modes"][0]) == 2
    for m in data["modes"][0]:
        assert set(m) >= {"growth_rate", "frequency", "symmetry", "kind"}
        assert m["symmetry"] in ("sinuous", "varicose")
        assert m["kind"] in ("shear", "sound", "heat")
    assert png.stat().st_size > 1000


def test_nothing_resolved_is_not_called_stable():
    """On 6 Chebyshev intervals no mode passes the tail and resolution tests: the result makes
    no claim (status unresolved, the k values named), where it used to say stable."""
    res = S.analyse(100.0, 0.3, EPS, [2.0, 5.0], count=3, points=6)
    assert not any(m["resolved"] for row in res["modes"] for m in row)
    assert res["status"] == "unresolved" and res["critical_L_over_H"] is None
    assert res["message"] == "no resolved mode at k = 2, 5"


def test_dispersion_figure_without_a_resolved_mode(tmp_path):
    """A result whose modes are all unresolved still gets its figure (matplotlib refuses a log
    k axis with no data point: the plot once raised there and lost the printed JSON)."""
    from hydro.plots import dispersion

    res = {"k": [1.0, 2.0], "R": 1.0, "f": 0.5, "eps": 0.01, "closure": "enskog",
           "boundary": "kinetic",
           "modes": [[{"growth_rate": -0.1, "symmetry": "sinuous", "resolved": False}],
                     [{"growth_rate": -0.2, "symmetry": "varicose", "resolved": False}]]}
    dispersion(res, tmp_path / "d.png")
    assert (tmp_path / "d.png").stat().st_size > 1000


def test_cli_stability_needs_eps(cli):
    p = cli("hydro", "stability", "--f", "0.3", "--R", "100", "--k", "1")
    assert p.returncode != 0 and "--eps" in p.stderr


def test_cli_stability_map(cli, tmp_path):
    """A stable and a plug point: the map says which, and the plug is not analysed."""
    p = cli("hydro", "stability-map", "--r", "0.9", "--f", "0.3", "--R", "100", "3000",
            "--L-over-H", "1.25", "--harmonics", "1", "--points", "32", "--json",
            "--plot", tmp_path / "m.png")
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    assert d["state"] == [["one-phase", "plug"]]
    assert d["growth"][0][0] < 0 and d["growth"][0][1] is None
    assert (tmp_path / "m.png").stat().st_size > 1000


# ------------------------------------------------------------------------------------------
# plugs of finite viscosity (regularised closure) on three Chebyshev domains
# ------------------------------------------------------------------------------------------
def test_three_domains_reproduce_the_quiescent_gas(quiescent):
    """The interface rows (continuity of the fields and of the slopes) must not change the
    closed-form modes of a uniform gas; a wrong interface row would."""
    from dataclasses import replace

    y, D, blocks = S.domains(24, 0.2)
    one = np.ones_like(y)
    b = replace(quiescent, y=y, D=D, n=0.3 * one, u=0 * one, T=0.01 * one, du=0 * one,
                dT=0 * one, blocks=blocks)
    A, _ = S.operator(b, 0.0, gravity=0.0)
    P = S.reflection(len(y))
    assert np.max(np.abs(P @ A @ P - A)) < 1e-9 * np.max(np.abs(A))
    cf = S.coefficients(quiescent)
    n, eta = 0.3, cf.eta[0]
    spec = S.spectrum(b, 0.0, gravity=0.0, vectors=True)
    found = np.concatenate([spec["varicose"][0], spec["sinuous"][0]])
    for j in range(1, 4):
        s = -(eta / n) * (j * math.pi) ** 2
        assert np.min(np.abs(found - s)) < 1e-9 * abs(s)
    # exactly the two physical neutral modes have a converged Chebyshev tail (no extra
    # spurious mode from the interfaces)
    tails = [S.tail(b, v) for v in spec["varicose"][1].T]
    neutral = np.abs(spec["varicose"][0]) < 1e-10
    assert np.sum(neutral) == 2
    assert all(t < S.TAIL for t, z in zip(tails, neutral, strict=True) if z)


FIG1 = dict(R=(2 * math.pi / 3) * (1 - 0.95**2) * 93.757**2, f=0.5 * 94.757 / 93.757)


def test_regularised_plug_tends_to_the_sharp_plug():
    """The fluidity floor delta changes the plug state by O(delta): at delta = 1e-3 the
    centre-line velocity and the plug width of the seed's Fig. 1 state are within 1e-3 of the
    sharp-interface solver's (measured 2e-4 and 1e-3 of w)."""
    from hydro.branch import solve
    from plugflow.scene import N_ETA

    sharp = [s for s in solve(FIG1["R"], FIG1["f"]) if s.phases == 2 and s.stable][0]
    sol, c = S.regularised_state(FIG1["R"], FIG1["f"], "enskog", 1e-3)
    assert sol.v0 == pytest.approx(sharp.v0, rel=1e-3)
    b = S.base_state(sol, 0.0026, 48, closure=c, interface=True)
    y_i = -b.y[b.blocks[0][0].stop - 1]
    assert 2 * y_i == pytest.approx(sharp.plug_width, abs=3e-3)
    assert np.interp(y_i, b.y, b.n) == pytest.approx(N_ETA, abs=1e-6)


@pytest.mark.slow
def test_regularised_plug_neutral_mode_is_the_neighbouring_state():
    """The k = 0 neutral mode of a plug state of finite viscosity is d(n, u, T)/df of the
    regularised steady states: the three-domain operator is consistent with the steady
    solver across the plug's edge."""
    eps, delta, N = 0.0026, 3e-3, 48
    sol, c = S.regularised_state(FIG1["R"], FIG1["f"], "enskog", delta)
    b = S.base_state(sol, eps, N, closure=c, interface=True)
    first, second = S.modes(b, 0.0, 2, shapes=True)
    m = first
    assert abs(m["growth_rate"]) < 1e-7 and m["symmetry"] == "varicose"
    # every other k = 0 mode decays: the sign the steady solver's criterion gives this state
    # (on the plug branch with dR/dw > 0, marked stable; hydro/branch.py). Measured -0.199
    # sqrt(g/H); -0.05 asks for a clear sign, not the value
    from hydro.branch import solve

    sharp = [s for s in solve(FIG1["R"], FIG1["f"]) if s.phases == 2]
    assert len(sharp) == 1 and sharp[0].stable
    assert second["growth_rate"] < -0.05
    d = 1e-4
    st = [S.regularised_state(FIG1["R"], FIG1["f"] + sg * d, "enskog", delta)[0]
          for sg in (1, -1)]
    from dataclasses import replace

    # the neighbours on the same points (their plug edges move by O(d))
    ev = []
    for s_ in st:
        tau, q, mm, v = s_._raw.sol(np.abs(b.y))
        n = c.n_of_h(s_._raw.p[0] / tau)
        ev.append(replace(b, n=n, u=v / math.sqrt(eps), T=tau / eps))
    ref = np.concatenate([(ev[0].n - ev[1].n), (ev[0].u - ev[1].u), 0 * b.n,
                          (ev[0].T - ev[1].T)]) / (2 * d)
    vec = np.concatenate([m["n"], m["u"], m["v"], m["T"]])
    cc = np.vdot(ref, vec) / np.vdot(ref, ref)
    # measured 3.8e-3 of the maximum at 48 intervals (4.0e-3 at 32, 2.0e-3 at 96; the same
    # for d = 2e-5, so not the finite difference): the profiles turn over the plug's edge
    # layer (1.7e-3 H at delta = 3e-3), which the steady solver's piecewise-cubic interpolant
    # carries to about this accuracy. 1e-2 holds that with margin; a dropped or wrong term of
    # the operator moves the eigenfunction by O(1)
    assert np.max(np.abs(vec - cc * ref)) < 1e-2 * np.max(np.abs(vec))


@pytest.mark.slow
def test_cli_stability_of_a_pipeline_scene(cli, tmp_path):
    """--scene takes R, f, eps and the wall conditions (auto: kinetic for rough walls) from a
    scene.json; a refused state is recorded with --record-refusal (the pipeline's way)."""
    p = cli("scene", "--r", "0.9", "--f", "0.3", "--N", "300", "--L-over-H", "1.25",
            "--out", tmp_path / "scene.json")
    assert p.returncode == 0, p.stderr
    q = cli("hydro", "stability", "--scene", tmp_path / "scene.json", "--k", "5.0",
            "--points", "32", "--modes", "2", "--json")
    assert q.returncode == 0, q.stderr
    d = json.loads(q.stdout)
    scene = json.loads((tmp_path / "scene.json").read_text())
    assert d["R"] == scene["hydro"]["R"] and d["boundary"] == "kinetic"
    assert d["status"] in ("stable", "unstable") and len(d["modes"][0]) == 2
    # f = 0.8 > n_eta: every state has a plug; without --regularise it is refused
    p = cli("scene", "--r", "0.9", "--f", "0.8", "--N", "300", "--L-over-H", "1.25",
            "--out", tmp_path / "dense.json")
    assert p.returncode == 0, p.stderr
    q = cli("hydro", "stability", "--scene", tmp_path / "dense.json", "--k", "5.0",
            "--points", "32", "--json", "--record-refusal", "--plot", tmp_path / "r.png")
    assert q.returncode == 0, q.stderr
    assert json.loads(q.stdout)["status"] == "refused"
    assert (tmp_path / "r.png").stat().st_size > 1000
    q = cli("hydro", "stability", "--scene", tmp_path / "dense.json", "--k", "5.0")
    assert q.returncode == 1 and "plug" in q.stderr


def test_stability_map_with_regularised_plugs():
    """With regularise, the plug point is analysed too, and labelled so."""
    d = S.stability_map(0.9, [0.3], [100.0, 3000.0], 1.25, harmonics=1, points=24,
                        regularise=3e-3)
    assert d["state"] == [["one-phase", "plug-regularised"]]
    assert all(g is not None for g in d["growth"][0])


@pytest.mark.slow
def test_plug_oscillates_at_k_zero_on_isothermal_gas_springs():
    """At k = 0 the regularised plug state has a damped oscillating sinuous mode: the plug
    moving across the channel as a body on its two gas layers (docs/stability.md, "k = 0").
    An independent estimate from the steady state alone: a mass M (the plug, n >= n_eta, per
    unit length) on the two layers as springs in series through their depth, each slab of
    stiffness K / dy, K = n (dp/dn)_T = n T (Z + n Z') the isothermal bulk modulus of the
    closure's equation of state; omega0^2 = (k_upper + k_lower) / M. Measured on the default
    plug scene: 1.249 against the mode's undamped omega0 = |s| = 1.334 sqrt(g/d) (6.4 %: the
    estimate leaves out the layers' own inertia and the plug's compressibility); 10 % holds
    that. The adiabatic modulus n T (Z + n Z' + Z^2) gives 1.847 (38 % high): the layers'
    temperature is held by their heat balance, not by the compression; more than 25 % off is
    asserted, so an operator whose pressure perturbation followed the adiabat would fail."""
    from analysis.plan import hydro_state
    from hydro.walls import for_scene
    from plugflow.scene import N_MAX, Scene

    sc = Scene(r=0.9, f=0.6, N=1155, L_over_H=1.25, walls="rough")
    st = hydro_state(sc, "enskog", "auto")  # MD units: d, g d
    est = S.plug_on_gas_springs(st["y"], st["n"] / N_MAX, st["T"], "enskog")
    iso, adiabatic = est["isothermal"], est["adiabatic"]  # sqrt(g/d)
    hp = sc.hydro()
    wall = for_scene(sc.walls, "auto", hp["eps"], sc.L)
    res = S.analyse(hp["R"], hp["f"], hp["eps"], [0.0], "enskog", wall, count=12, points=64,
                    regularise=3e-4)
    osc = [m for m in res["modes"][0] if m["resolved"] and m["symmetry"] == "sinuous"
           and abs(m["frequency"]) > 0.1]
    m = max(osc, key=lambda m: m["growth_rate"])
    assert m["growth_rate"] < 0  # damped
    mode = math.hypot(m["frequency"], m["growth_rate"]) / math.sqrt(hp["H"])  # sqrt(g/d)
    assert iso == pytest.approx(mode, rel=0.10)
    assert abs(adiabatic / mode - 1) > 0.25
