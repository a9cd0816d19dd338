"""The rigid-plug linear stability (hydro/rigid_plug.py, MODEL.md section 2b) against the
divergence-form operator, its own interface conditions and an independent limit: a plug of
finite viscosity whose bulk viscosity is made as large as its shear viscosity."""

import json
import math

import numpy as np
import pytest

from hydro import rigid_plug as RP
from hydro import stability as S
from hydro.closures import Regularised
from hydro.walls import kinetic

# the seed's Fig. 1 state in the hydro's convention (docs/stability.md): width 93.757 d,
# kinetic walls of the rough wall's spacing
FIG1 = dict(R=1795.03, f=0.50533, eps=0.0026057)
WALL = kinetic(FIG1["eps"], 0.99535)
K = 1.676  # the fundamental of L/H = 3.75


@pytest.fixture(scope="module")
def fig1():
    return RP.plug_state(FIG1["R"], FIG1["f"], wall=WALL)


@pytest.mark.parametrize("boundary", ["no-slip", "kinetic"])
def test_expanded_operator_has_the_spectrum_of_the_divergence_form(boundary):
    """The rigid plug's fluid rows take the coefficients' derivatives in closed form
    (coefficient_profiles) where the one-fluid operator applies D to them. On a one-phase
    state, with the same wall rows, the two must have the same spectrum: a wrong or missing
    term in the closed-form derivatives moves an eigenvalue by O(1)."""
    eps = 0.005
    wall = kinetic(eps) if boundary == "kinetic" else S.NO_SLIP
    sol = S.steady_state(100.0, 0.3, eps, wall=wall)
    b = S.base_state(sol, eps, 48, wall)
    fine = S.base_state(sol, eps, 72, wall)
    for k in (0.0, 5.0):
        A, Bd, _ = RP.expanded_operator(b, k)
        S._wall_rows(A, Bd, b, S.coefficients(b), k)
        B = np.diag(Bd)
        bases = S._symmetric_bases(len(b.y))
        expanded = np.concatenate([S._finite(Q.T @ A @ Q, Q.T @ B @ Q) for Q in bases.values()])
        ref = [m for m in S.modes(b, k, 8, check=fine) if m["resolved"]]
        assert len(ref) >= 6
        for m in ref:
            s = complex(m["growth_rate"], m["frequency"])
            # the two differ by D applied to smooth coefficients against their exact derivative
            # (spectrally small) and the closures' central differences (1e-8 at k = 0):
            # measured below 1e-7 relative; 1e-6 leaves room, an error in a term is O(1)
            assert np.min(np.abs(expanded - s)) < 1e-6 * max(abs(s), 1.0)


def test_rigid_plug_operator_commutes_with_the_reflection(fig1):
    b = RP.state(fig1, FIG1["eps"], 24, WALL)
    A, B = S.operator(b, K)
    P = S.reflection(len(b.y))
    for M in (A, B):
        assert np.max(np.abs(P @ M @ P - M)) < 1e-12 * np.max(np.abs(M))


def test_rigid_plug_interface_conditions_and_the_fixed_interface(fig1):
    """The least stable mode satisfies the conditions the rows impose (u1 = v1 = 0 at the
    interface, nothing moves in the plug, T1 continuous) to round-off, and those the
    equations impose at the singular point without a row (MODEL.md 2b: v1' -> i k u1 = 0 and
    so n1 -> 0: the phase boundary does not move) ever better as the inner domain resolves
    the thin layer there."""
    ratios = []
    for N in (32, 48):
        b = RP.state(fig1, FIG1["eps"], N, WALL)
        m = S.modes(b, K, 1, shapes=True)[0]
        n1, u1, v1, T1 = (np.asarray(m[x]) for x in "nuvT")
        mid = len(b.blocks) // 2
        F, Pp = b.blocks[mid - 1][0].stop - 1, b.blocks[mid][0].start
        for j in (F, len(b.y) - 1 - F):
            assert abs(u1[j]) < 1e-12 and abs(v1[j]) < 1e-12  # eigenvectors of size 1
        assert abs(T1[F] - T1[Pp]) < 1e-12
        assert max(np.max(np.abs(x[b.plug])) for x in (n1, u1, v1)) < 1e-12
        dv = b.D @ v1
        ratios.append((abs(n1[F]) / np.max(np.abs(n1)), abs(dv[F]) / np.max(np.abs(dv))))
    # measured 0.51 -> 0.25 (n1) and 0.041 -> 0.020 (v1') from 32 to 48 intervals: the
    # layer is resolved better, not a fixed jump; a condition that held only at one mesh
    # would not fall
    assert ratios[1][0] < 0.7 * ratios[0][0] and ratios[1][1] < 0.7 * ratios[0][1]


def test_rigid_plug_eigenvalues_converge(fig1):
    """Collocation at a singular point converges algebraically, not spectrally: the least
    stable mode at 32 and 48 intervals per domain (measured 7e-6 relative)."""
    s = []
    for N in (32, 48):
        m = S.modes(RP.state(fig1, FIG1["eps"], N, WALL), K, 1)[0]
        s.append(complex(m["growth_rate"], m["frequency"]))
    assert abs(s[0] - s[1]) < 3e-5 * abs(s[1])
    # and the Fig. 1 plug flow is damped at this k (the result, docs/stability.md)
    assert s[1].real < -0.3


def test_rigid_plug_layers_couple_only_through_the_plug_s_heat(fig1):
    """A rigid plug transmits no motion at k != 0, only heat: each sinuous mode has a
    varicose twin, split by the heat the plug conducts between the layers (measured
    2e-6 relative for the least stable pair; 1e-4 leaves room, a plug that moved would split
    them by O(1))."""
    b = RP.state(fig1, FIG1["eps"], 32, WALL)
    sp = S.spectrum(b, K)
    sin, var = sp["sinuous"][0], sp["varicose"][0]
    splits = []
    for s in sorted(var, key=lambda z: -z.real):
        if abs(s.imag + K * b.u[b.plug][0]) < 0.5:
            continue  # the interface continuum at s ~ -i k U0 (unresolved by design)
        splits.append(np.min(np.abs(sin - s)) / abs(s))
        if len(splits) == 4:
            break
    assert len(splits) == 4 and max(splits) < 1e-4
    # but they do couple: with the plug passing no heat (its flux row made adiabatic, tried
    # by hand) the twins agree to round-off, 1e-12
    assert splits[0] > 1e-8


class _StiffPlug(Regularised):
    """The regularised plug with a bulk viscosity `weight` times its shear viscosity in the
    plug (smoothly switched on across the edge): as delta -> 0 the plug can neither shear nor
    compress, i.e. it becomes rigid."""

    def __init__(self, delta, weight):
        super().__init__("enskog", delta)
        self.weight = weight

    def F_zeta(self, n):
        phi = self.base.fluidity(n)
        on = 0.5 * (1.0 - np.tanh(phi / self.delta))  # 1 in the plug, 0 in the fluid
        return self.base.F_zeta(n) + self.weight * on / self.fluidity(n)


@pytest.mark.slow
def test_rigid_plug_is_the_limit_of_a_stiff_regularised_plug(fig1):
    """An independent method: the one-fluid operator on three domains, without a singular
    point, for a plug of finite viscosity that also resists compression. Its spectrum tends to
    the rigid plug's; without the bulk stiffness it has the regularised model's unstable
    sinuous mode instead (+0.29 at this k), which a plug that cannot compress does not."""
    delta = 1e-4
    sol, _ = S.regularised_state(FIG1["R"], FIG1["f"], "enskog", delta, WALL)
    rigid = RP.state(fig1, FIG1["eps"], 40, WALL)
    stiff = S.base_state(sol, FIG1["eps"], 64, WALL, closure=_StiffPlug(delta, 10.0),
                         interface=True)
    red_r, red_s = S._reduced(rigid, K), S._reduced(stiff, K)
    for target in (-0.4663 - 22.9975j, -4.3441 - 7.3551j, -6.0726 - 14.4233j):
        Ar, Br, _ = red_r["varicose"]
        s_r = S.nearest_eigenpair(Ar, Br, target, vector=False)[0]
        As, Bs, _ = red_s["varicose"]
        s_s = S.nearest_eigenpair(As, Bs, s_r, vector=False)[0]
        # measured 7e-4, 2e-4 and 2e-3 relative at delta = 1e-4 (2e-3 to 5e-3 at 1e-3): the
        # regularisation's own error, falling with delta; 5e-3 holds it, a different spectrum
        # is O(1) away
        assert abs(s_s - s_r) < 5e-3 * abs(s_r)
    # the regularised plug's unstable sinuous mode (+0.30 - 16.8i at delta = 1e-4, travelling
    # at 0.74 of the plug's speed) is gone once the plug resists compression: the stiff
    # spectrum's nearest eigenvalue is a near-neutral one advected with the plug (s ~ -i k U0,
    # the almost frozen density of an almost rigid plug; measured 0.03 - 22.5i)
    soft = S.base_state(sol, FIG1["eps"], 64, WALL, closure=Regularised("enskog", delta),
                        interface=True)
    target = 0.30 - 16.8j
    near = {}
    for name, b in (("soft", soft), ("stiff", stiff)):
        Ar, Br, _ = S._reduced(b, K)["sinuous"]
        near[name] = S.nearest_eigenpair(Ar, Br, target, vector=False)[0]
    assert abs(near["soft"] - target) < 0.05  # measured 0.004
    assert abs(near["stiff"] - target) > 2.0  # measured 5.7
    assert abs(near["stiff"].imag + K * stiff.u[len(stiff.y) // 2]) < 0.2


def test_cli_rigid_plug(cli, tmp_path):
    out = tmp_path / "s.json"
    p = cli("hydro", "stability", "--f", str(FIG1["f"]), "--R", str(FIG1["R"]), "--eps",
            str(FIG1["eps"]), "--boundary", "kinetic", "--wall-spacing", "0.99535", "--k",
            "2.5", "--points", "24", "--modes", "2", "--rigid-plug", "--json", "--out", out)
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    assert d == json.loads(out.read_text())
    assert d["plug_model"] == "rigid" and d["regularise"] is None
    assert d["plug_width"] == pytest.approx(0.3152, abs=1e-3)
    assert d["status"] in ("stable", "unresolved")
    assert d["modes"][0] and all(m["growth_rate"] < 0 for m in d["modes"][0])
    q = cli("hydro", "stability", "--f", "0.5", "--R", "1795", "--eps", "0.0026", "--k", "0",
            "1", "--rigid-plug")
    assert q.returncode != 0 and "k > 0" in q.stderr
    q = cli("hydro", "stability", "--f", "0.5", "--R", "1795", "--eps", "0.0026", "--k", "1",
            "--rigid-plug", "--regularise", "1e-3")
    assert q.returncode != 0 and "give one" in q.stderr


def test_rigid_plug_option_leaves_one_phase_states_alone():
    """--rigid-plug only changes plug states: a one-phase state is analysed as without it."""
    eps = 0.005
    a = S.analyse(100.0, 0.3, eps, [2.0], points=24, count=2)
    b = S.analyse(100.0, 0.3, eps, [2.0], points=24, count=2, rigid=True)
    assert b["plug_model"] is None and a["modes"] == b["modes"]


def test_rigid_plug_refuses_k_zero():
    res = S.analyse(FIG1["R"], FIG1["f"], FIG1["eps"], [0.0, 1.0], wall=WALL, points=16,
                    rigid=True)
    assert res["status"] == "refused" and "k = 0" in res["message"]
    assert math.isfinite(res["plug_width"])


def test_stability_map_figure_with_rigid_plugs(tmp_path):
    """The map's figure takes every analysed plug model (a state ``plug-<model>``)."""
    from hydro.plots import stability_map

    res = {"f": [0.3, 0.5], "R": [100.0, 3000.0], "L_over_H": 2.5, "r": 0.9,
           "boundary": "kinetic", "plug_model": "rigid",
           "state": [["one-phase", "plug-rigid"], ["one-phase", "plug-rigid"]],
           "growth": [[-0.9, 0.2], [-1.0, None]]}
    stability_map(res, tmp_path / "m.png")
    assert (tmp_path / "m.png").stat().st_size > 1000


def test_plug_rows_are_the_linearised_heat_equation_of_the_solid(fig1):
    """Inside the plug the rows must be the first variation of the solid's energy equation
    n dT/dt = div(kappa grad T) - Gamma at frozen density: compared with a central
    difference of that nonlinear operator (collocation on the plug's domain) for a smooth
    perturbation. The fluid-dominated modes above hardly see the plug's temperature, so this
    is the test that pins its rows."""
    b = RP.state(fig1, FIG1["eps"], 32, WALL)
    A, _ = RP.operator(b, K, scaled=False)
    P = len(b.y)
    sl = b.blocks[len(b.blocks) // 2][0]
    y, D = b.y[sl], b.D[sl, sl]
    c, eps, R, n = b.closure, b.eps, b.R, b.n[sl]

    def heat(T):  # div(kappa grad T) - Gamma along y (the x-dependence is added below)
        kap = 4.0 * eps * np.sqrt(T) * c.F_k(n)
        return D @ (kap * (D @ T)) - 4.0 * eps * R * n * n * c.G(n) * T**1.5

    T0 = b.T[sl]
    phi = T0 * (0.3 + np.cos(2.0 * y / (y[-1] - y[0])))  # smooth, of the base's own size
    h = 1e-6
    lin = (heat(T0 + h * phi) - heat(T0 - h * phi)) / (2 * h)
    kap0 = 4.0 * eps * np.sqrt(T0) * c.F_k(n)
    lin = lin - K * K * kap0 * phi - 1j * K * n * b.u[sl] * phi
    rows = A[3 * P + sl.start + 1:3 * P + sl.stop - 1, 3 * P + sl.start:3 * P + sl.stop]
    got = rows @ phi
    # the central difference is exact to ~1e-10 relative here; the rows use the base state's
    # analytic T0' where the difference differentiates T0 by collocation (spectrally close):
    # measured 5e-6 of the largest (at the points next to the plug's edges; 1e-7 inside), so
    # 2e-5; dropping either T0' term of the rows moves it by half the largest (by hand)
    assert np.max(np.abs(got - lin[1:-1])) < 2e-5 * np.max(np.abs(lin))


def test_stability_map_with_rigid_plugs():
    """With rigid, a plug point of the map is analysed with its plug rigid and labelled so;
    the map looks past the interface continuum for a resolved mode (with one candidate mode,
    as for fluid points, this point had none)."""
    d = S.stability_map(0.9, [0.5], [1000.0], 2.5, harmonics=1, points=24, rigid=True)
    assert d["state"] == [["plug-rigid"]] and d["plug_model"] == "rigid"
    # measured -1.02 at 40 intervals (docs/stability.md, the rigid map): damped
    assert d["growth"][0][0] is not None and d["growth"][0][0] < 0
