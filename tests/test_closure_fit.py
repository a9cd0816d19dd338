"""The fitted closure: the fit recovers known corrections, keeps the dilute limits, loads into the
hydro solver, and reduces to enskog when nothing is corrected."""

import json

import numpy as np
import pytest

from analysis import closure_fit as cf
from hydro.closures import Fitted, get, load_fitted
from hydro.solver import border_point
from plugflow.scene import N_ETA

TRUE = {"Z": {"a": -0.6, "k": 4.0}, "G": {"a": 0.3, "k": 2.0}, "F_eta": {"a": -1.2, "k": 2.0},
        "F_k": {"a": 0.8, "k": 3.0}}


def synthetic_channel(params, noise=0.02, seed=0, nslab=60):
    """A channel measurement in the format of analysis.closures.measure, drawn from a known
    closure with `noise` relative Gaussian errors."""
    rng = np.random.default_rng(seed)
    c = Fitted(params, source="synthetic")
    y = np.linspace(-30, 30, nslab)
    n = np.linspace(0.05, 0.95, nslab)
    m = {"y": y.tolist(), "n": n.tolist(), "r": 0.9}
    for key, fun in (("Z", c.Z), ("G", c.G), ("F_eta", c.F_eta), ("F_k", c.F_k)):
        x = fun(n)
        m[key] = (x * (1 + noise * rng.standard_normal(nslab))).tolist()
        m[key + "_err"] = (noise * x).tolist()
    return m


def write_fit(tmp_path, params):
    p = tmp_path / "fitted.json"
    p.write_text(json.dumps({"closure": "fitted", "params": params}))
    return p


def test_fit_recovers_known_corrections():
    data = cf.fit([synthetic_channel(TRUE)], bulk_margin=1.0)
    for key, true in TRUE.items():
        got = data["params"][key]
        assert got["k"] == true["k"]
        # 3 standard errors: a fails this by chance in 0.3 % of seeds; the seed is fixed
        assert abs(got["a"] - true["a"]) < 3 * got["a_err"], (key, got)
        # chi^2/dof near 1 when the form is right and the errors are the true ones
        assert 0.6 < got["chi2_dof"] < 1.5
        assert got["chi2_dof_enskog"] > 5 * got["chi2_dof"]  # enskog itself is rejected
    assert data["not_measured"] == []


def test_only_fluid_viscosity_points_are_fitted():
    data = cf.fit([synthetic_channel(TRUE)], bulk_margin=1.0)
    assert data["params"]["F_eta"]["n_range"][1] < cf.F_ETA_N_MAX < N_ETA  # fluid, away from D
    assert data["params"]["Z"]["n_range"][1] > N_ETA


def test_dilute_limits_are_exact(tmp_path):
    c = load_fitted(write_fit(tmp_path, TRUE))
    e = get("enskog")
    n = np.array([1e-9])
    for f in ("Z", "G", "F_eta", "F_k"):
        assert getattr(c, f)(n)[0] == pytest.approx(1.0, abs=1e-8), f
    nn = np.linspace(0.05, 0.95, 7)
    only_z = load_fitted(write_fit(tmp_path, {"Z": TRUE["Z"]}))
    assert np.array_equal(only_z.F_k(nn), e.F_k(nn))  # not corrected: enskog's
    assert float(c.fluidity(N_ETA)) == pytest.approx(0.0, abs=1e-12)  # plug at n_eta kept


def test_uncorrected_fit_is_enskog(tmp_path):
    zero = {k: {"a": 0.0, "k": 2.0} for k in TRUE}
    p = write_fit(tmp_path, zero)
    b_fit = border_point(0.5, f"fitted:{p}")
    b_ens = border_point(0.5, "enskog")
    assert b_fit.converged and b_ens.converged
    # the same functions up to the central-difference dZ: R_c to the solver tolerance 1e-5
    assert b_fit.R == pytest.approx(b_ens.R, rel=1e-4)


def test_lower_viscosity_raises_the_border(tmp_path):
    # the shear stress is fixed by the weight (sigma = eta u'), so viscous heating sigma^2/eta
    # grows as eta falls: a hotter, less dense centre needs more dissipation (larger R) to
    # reach n_eta, so R_c must rise when F_eta is lowered
    p = write_fit(tmp_path, {"F_eta": {"a": -1.0, "k": 2.0}})
    b = border_point(0.5, f"fitted:{p}")
    # measured: +3.4 % for this correction; 1 % is far above the solver tolerance (1e-5)
    assert b.converged and b.R > 1.01 * border_point(0.5, "enskog").R


def test_bad_files_named(tmp_path):
    with pytest.raises(ValueError, match="does not exist"):
        get(f"fitted:{tmp_path / 'missing.json'}")
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"closure": "enskog"}))
    with pytest.raises(ValueError, match="not a fitted-closure file"):
        load_fitted(bad)
    with pytest.raises(ValueError, match="not increasing"):
        load_fitted(write_fit(tmp_path, {"Z": {"a": -20.0, "k": 4.0}}))  # Z collapses
    with pytest.raises(ValueError, match="unknown function"):
        load_fitted(write_fit(tmp_path, {"kappa": {"a": 0.1, "k": 1.0}}))


def test_cli_fit_then_hydro_with_it(cli, tmp_path):
    meas = tmp_path / "closures.json"
    meas.write_text(json.dumps(synthetic_channel(TRUE)))
    out = tmp_path / "fit.json"
    p = cli("closure-fit", meas, "--out", out, "--json")
    assert p.returncode == 0, p.stderr
    # the phase borders are hydro jobs (plugflow hydro border), the tables read them
    borders = []
    for c in ("enskog", "gzb", f"fitted:{out}"):
        borders.append(tmp_path / f"border_{c.split(':')[0]}.json")
        q = cli("hydro", "border", "--f", *cf.BORDER_F, "--closure", c, "--out", borders[-1])
        assert q.returncode == 0, q.stderr
    t = cli("closure-table", out, "--borders", *borders, "--out", tmp_path / "table.json",
            "--table", tmp_path / "fit.md", "--html", tmp_path / "fit.html", "--phase-plot",
            tmp_path / "borders.png")
    assert t.returncode == 0, t.stderr
    page = (tmp_path / "fit.html").read_text()
    assert page.count("<table>") == 2 and "<td>enskog</td>" in page
    data = json.loads(out.read_text())
    assert set(data["params"]) == {"Z", "G", "F_eta", "F_k"}
    data = json.loads((tmp_path / "table.json").read_text())
    assert {"enskog", "gzb", "fitted"} == set(data["deviations"]) == set(data["borders"])
    # every closure has a finite border at these densities (all below n_eta), falling with f
    for name in ("enskog", "gzb", "fitted"):
        rc = data["borders"][name]["R_c"]
        assert all(r is not None and r > 0 for r in rc), (name, rc)
        assert all(np.diff(rc) < 0), (name, rc)
    assert (tmp_path / "borders.png").stat().st_size > 1000
    # a phase plot without its borders is refused before anything is written
    r = cli("closure-table", out, "--out", tmp_path / "t2.json", "--phase-plot",
            tmp_path / "b2.png")
    assert r.returncode == 2 and "--borders" in r.stderr
    assert not (tmp_path / "t2.json").exists() and not (tmp_path / "b2.png").exists()
    r = cli("hydro", "border", "--f", "0.5", "--closure", "fitted:/nonexistent.json")
    assert r.returncode == 2 and "does not exist" in r.stderr


def test_elastic_boxes_have_no_G_and_the_file_stays_json(tmp_path):
    # r = 1: no dissipation, so no G to measure: null in the file, not a crash or a NaN
    from edmd.box import box_measurements

    box = box_measurements([0.3, 0.5, 0.6], N=300, r=1.0, collisions=20_000)
    assert all(g != g for g in box["G"])  # NaN
    data = cf.fit([synthetic_channel(TRUE)], box, bulk_margin=1.0)
    assert data["params"]["Z"]["points_by_source"]["box"] == 3
    assert "box" not in data["params"]["G"]["points_by_source"]
    out = tmp_path / "fit.json"
    cf.write(data, out)
    assert json.loads(out.read_text())["box"]["G"] == [None, None, None]


def test_box_measurements_are_their_own_command(cli, tmp_path):
    # the boxes are a simulation (plugflow edmd box, the pipeline's edmd_box rule); the fit
    # only reads their file, and refuses a file that is not one, naming it
    box = tmp_path / "box.json"
    p = cli("edmd", "box", "--area-fractions", 0.3, 0.5, "--N", 300, "--r", 0.9, "--out", box,
            "--quiet")
    assert p.returncode == 0, p.stderr
    data = json.loads(box.read_text())
    assert data["area_fraction"] == [0.3, 0.5] and data["N"] == 300 and data["r"] == 0.9
    # Henderson-Enskog Z within 5 % at these area fractions (a short run of 300 disks: the
    # virial average over 2e5 collisions is good to ~1 %)
    np.testing.assert_allclose(data["Z"], get("enskog").Z(np.array(data["n"])), rtol=0.05)
    channel = tmp_path / "closures.json"
    channel.write_text(json.dumps(synthetic_channel(TRUE)))
    foreign = tmp_path / "foreign.json"
    foreign.write_text(json.dumps({"hello": 1}))
    q = cli("closure-fit", channel, "--box-file", foreign, "--out", tmp_path / "fit.json")
    assert q.returncode == 2 and "foreign.json" in q.stderr and "edmd box" in q.stderr
