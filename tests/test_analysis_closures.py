"""Closures measured in a steady EDMD channel: the measurement checks itself by the momentum
balances before it is compared with any closure."""

import json

import numpy as np
import pytest

from analysis.closures import block_gradient, measure, verdict
from edmd.run import run_scene

SCENE = {"N": 600, "f": 0.5, "L_over_H": 1.25, "r": 0.9, "gravity": 1.0, "walls": "rough",
         "t_end": 300.0, "sample_interval": 1.0, "seed": 2, "tc": 1e-4}


@pytest.fixture(scope="module")
def measured(tmp_path_factory):
    path = tmp_path_factory.mktemp("cl") / "run.h5"
    run_scene(SCENE, path, progress=False)
    return path, measure(path, t_start=150.0)  # steady from t ~ 100 for this channel


def test_balances_close_in_the_bulk(measured):
    _, m = measured
    H = m["y"][-1] - m["y"][0] + (m["y"][1] - m["y"][0])
    bulk = np.abs(m["y"]) < H / 2 - 3.0
    # y-momentum: the normal stress (kinetic + collisional) is uniform across the channel;
    # 3 sigma of the block errors plus 2 % for the slab discretisation
    p = m["p"][bulk]
    p0 = np.average(p, weights=1 / m["p_err"][bulk] ** 2)
    assert np.all(np.abs(p - p0) < 3 * m["p_err"][bulk] + 0.02 * p0)
    # x-momentum: the measured shear stress carries the weight of the disks above the centre.
    # Each slab's error is the scatter of 8 block means (Student t, 7 degrees of freedom), so a
    # per-slab 3 sigma bound over ~23 slabs fails by chance in about one run in three (seen:
    # 3.8 sigma in one slab of one run, the other seven runs tried at most 2.5). Instead: the
    # mean of z^2 (1.4 expected for t_7, 0.5-1.7 in eight runs; 3 is ~2.7 standard deviations
    # of the mean over 23 independent slabs; a weight 10 % too small gives 4.0 on the run with
    # the 3.8 sigma slab) and no slab beyond the t_7 quantile at 0.1 % with a Bonferroni
    # factor (~9 sigma: a gross error); 1 % of the largest weight as a systematic part in
    # quadrature for the slab discretisation.
    from scipy.stats import t as student_t

    d = (m["sigma_xy"] - m["sigma_xy_weight"])[bulk]
    z = d / np.hypot(m["sigma_xy_err"][bulk], 0.01 * np.abs(m["sigma_xy_weight"]).max())
    assert np.mean(z**2) < 3.0
    assert np.abs(z).max() < student_t.ppf(1 - 0.001 / (2 * z.size), df=m["blocks"] - 1)


def test_gradient_error_is_the_scatter_of_the_gradient():
    # Synthetic blocks: u = 3 y plus independent noise of sigma 0.2 per slab and block. The
    # error block_gradient reports must be the standard deviation of the mean gradient over
    # many realisations (sigma / (sqrt(2) dy sqrt(blocks)) in the interior). The gradient of
    # the error of u, which is uniform here, would be ~0 and fail this by orders of magnitude.
    rng = np.random.default_rng(7)
    ys = np.arange(20.0)
    blocks, sigma = 8, 0.2
    means, errs = [], []
    for _ in range(4000):
        u = 3.0 * ys + rng.normal(0.0, sigma, (blocks, ys.size))
        du, err = block_gradient(u, ys)
        means.append(du)
        errs.append(err)
    spread = np.std(means, axis=0)
    typical = np.sqrt(np.mean(np.square(errs), axis=0))
    # 4000 realisations: the spread is known to ~1.1 %, the rms of the estimated error to
    # ~0.5 %; 5 % leaves room for both and fails on any factor-of-two slip
    np.testing.assert_allclose(typical, spread, rtol=0.05)
    np.testing.assert_allclose(spread[1:-1], sigma / (np.sqrt(2) * np.sqrt(blocks)), rtol=0.05)


def test_unresolved_shear_rates_are_bounds_not_values(measured):
    _, m = measured
    resolved = np.abs(m["shear_rate"]) > 3 * m["shear_rate_err"]
    # F_eta only where the shear rate is resolved, a lower bound everywhere else
    assert np.all(np.isfinite(m["F_eta"]) == resolved)
    assert np.all(np.isfinite(m["F_eta_lower_bound"]) == ~resolved)
    # the centre slab carries no shear (u' ~ 0 by symmetry): a bound there, never a value
    centre = int(np.argmin(np.abs(m["y"])))
    assert not resolved[centre]


def test_measured_functions_and_verdict(measured, cli, tmp_path):
    path, m = measured
    v = verdict(m)
    assert set(v) >= {"enskog", "gzb"}
    # dilute-ish bulk slabs: Z from the channel within 15 % of Henderson-Enskog (the flow is
    # sheared and inelastic, r = 0.9, so not an equilibrium EOS; measured here: ~5 %)
    H = m["y"][-1] - m["y"][0] + (m["y"][1] - m["y"][0])
    sel = (np.abs(m["y"]) < H / 2 - 3.0) & (m["n"] < 0.6)
    from hydro.closures import get

    np.testing.assert_allclose(m["Z"][sel], get("enskog").Z(m["n"][sel]), rtol=0.15)
    out = tmp_path / "cl.json"
    p = cli("closures", path, "--out", out, "--plot", tmp_path / "cl.png", "--json",
            "--t-start", 150)
    assert p.returncode == 0, p.stderr
    assert "enskog" in json.loads(p.stdout)["verdict"]
    assert (tmp_path / "cl.png").stat().st_size > 1000


def test_homogeneous_boxes_against_enskog():
    # Elastic virial Z: Henderson-Enskog within 1 % at these area fractions (as in the EOS
    # test). Dissipation rate of the cooling box: G = chi at these densities for nearly
    # elastic disks (r = 0.9); 3 standard errors of the step average plus 2 % for the
    # velocity correlations Enskog neglects.
    from edmd.box import box_measurements
    from hydro.closures import get

    b = box_measurements([0.05, 0.2, 0.5], N=2000)
    c = get("enskog")
    n = np.array(b["n"])
    np.testing.assert_allclose(b["Z"], c.Z(n), rtol=0.01)
    assert np.all(np.abs(np.array(b["G"]) - c.G(n)) < 3 * np.array(b["G_err"]) + 0.02 * c.G(n))


def test_heat_conductivity_from_the_energy_balance(measured):
    _, m = measured
    from hydro.closures import get

    H = m["y"][-1] - m["y"][0] + (m["y"][1] - m["y"][0])
    bulk = np.abs(m["y"]) < H / 2 - 3.0
    # the heat flux integrates a symmetric source from the centre: antisymmetric in y, to
    # 3 block errors (both halves are measured independently)
    J, Je = m["heat_flux"], m["heat_flux_err"]
    assert np.all(np.abs(J + J[::-1]) < 3 * np.hypot(Je, Je[::-1]) + 1e-9)
    fluid = bulk & (m["n"] < 0.75)
    Fk = m["F_k"][fluid]
    assert np.count_nonzero(np.isfinite(Fk)) >= 0.8 * np.count_nonzero(fluid)
    # Enskog's kappa of elastic disks: at r = 0.9 the inelastic corrections and the
    # density-gradient heat flux the model leaves out are 10-30 %; measured 0.84-1.2 here
    ratio = Fk / get("enskog").F_k(m["n"][fluid])
    ok = np.isfinite(ratio)
    assert np.all((ratio[ok] > 0.7) & (ratio[ok] < 1.4))


def test_collisions_split_G_into_contact_value_and_chaos(measured):
    _, m = measured
    from hydro.closures import get

    H = m["y"][-1] - m["y"][0] + (m["y"][1] - m["y"][0])
    bulk = np.abs(m["y"]) < H / 2 - 3.0
    n = m["n"][bulk]
    # The collision rate of disks at contact value chi is sqrt(pi) n^2 sqrt(T) chi per area,
    # exactly for uncorrelated Maxwellian velocities; this fluid (r = 0.9, n <= 0.8) is near
    # that, and Henderson's chi holds to a few % below freezing: measured 0.92-1.08 of it.
    # 12 % allows for the shear and the gradients; a missing sqrt(pi) (1.77) or n for n^2
    # (1.25-4) fails.
    np.testing.assert_allclose(m["chi_c"][bulk], get("enskog").chi(n), rtol=0.12)
    # Energy per collision against molecular chaos, (1 - r^2) T: within a third of it in a
    # fluid (measured 0.94-1.24 here: the sheared layers' velocities are not Maxwellian); a
    # dissipation per collision written with (1 - r) for (1 - r^2) (0.53 of it) fails.
    tc = m["T_c_over_T"][bulk]
    assert np.all((tc > 0.85) & (tc < 1.35)), tc
    assert np.all(m["collision_rate_err"][bulk] > 0)
    # a fluid without a plug moving as a body: T about each frame's own mean is T (slabs of
    # ~25 disks; measured within 4.5 %), and T_c/T_frame follows T_c/T
    np.testing.assert_allclose(m["T_frame"][bulk], m["T"][bulk], rtol=0.06)
    np.testing.assert_allclose(m["T_c_over_T_frame"][bulk], tc, rtol=0.06)
    # the two factors make G (per-block ratios against ratios of the means: within 2 %)
    np.testing.assert_allclose(m["chi_c"][bulk] * tc, m["G"][bulk], rtol=0.02)
