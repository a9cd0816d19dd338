"""MD against hydrodynamics on a rough-walled EDMD channel: the comparison's keys (public
interface), its systematic error from the hydro's wall position, and the physics the kinetic
wall conditions must get right where the no-slip ones fail."""

import json

import pytest
import yaml

pytestmark = pytest.mark.slow  # a 300-time-unit EDMD run and the hydro with every variant
SCENE = {"N": 600, "f": 0.5, "L_over_H": 1.25, "r": 0.9, "gravity": 1.0, "walls": "rough",
         "t_end": 300.0, "sample_interval": 2.0, "seed": 3, "tc": 1e-4}


@pytest.fixture(scope="module")
def compared(tmp_path_factory):
    from conftest import run_cli as cli

    d = tmp_path_factory.mktemp("cmp")
    (d / "scene.yaml").write_text(yaml.safe_dump(SCENE))
    steps = [
        ("scene", "--r", 0.9, "--f", 0.5, "--N", 600, "--L-over-H", 1.25, "--walls", "rough",
         "--out", d / "scene.json"),
        ("edmd", "run", d / "scene.yaml", "--out", d / "run.h5", "--json", "--quiet"),
        ("profiles", d / "run.h5", "--out", d / "profiles.h5"),
        ("hydro", "scene", d / "scene.json", "--out", d / "hydro.h5", "--variants"),
    ]
    for args in steps:
        p = cli(*args)
        assert p.returncode == 0, (args, p.stderr)
        if args[0] == "edmd":
            (d / "run_summary.json").write_text(p.stdout)
    p = cli("compare", d / "profiles.h5", "--hydro", d / "hydro.h5", "--scene",
            d / "scene.json", "--run-summary", d / "run_summary.json", "--out", d / "cmp.json",
            "--plot", d / "cmp.png")
    assert p.returncode == 0, p.stderr
    return d, json.loads((d / "cmp.json").read_text())


def test_comparison_keys(compared):
    _, out = compared
    c = out["comparison"]
    for k in ("u_rms_relative", "T_rms_relative", "n_rms_relative", "flow_rate_md",
              "flow_rate_hydro", "u_center_md", "u_center_hydro", "boundary", "systematic"):
        assert k in c
    assert c["boundary"] == "kinetic"  # auto: the scene's rough wall
    # the three rough-wall conventions (H - d, H - sqrt(3) d, H - 2 d) all solved
    assert set(c["conventions"]) == {"H-d", "H-sqrt3d", "H-2d"}
    assert all(c["systematic"][k] is not None and c["systematic"][k] >= 0
               for k in ("u_center_hydro", "flow_rate_hydro", "u_rms_relative"))
    assert set(c["variants"]) == {"enskog_no-slip", "gzb_kinetic", "gzb_no-slip"}


def test_flow_rate_error_from_its_time_series(compared):
    # a trajectory's Q and u0 errors come from their per-frame series (autocorrelation
    # included, plugflow.steady.mean_error); the slab-block estimates are kept beside them
    _, out = compared
    c = out["comparison"]
    assert c["error_source"] == "time series"
    assert c["flow_rate_md_err"] > 0 and c["flow_rate_md_err_blocks"] > 0
    assert c["u_center_md_err"] > 0 and c["u_center_md_err_blocks"] > 0
    s = out["md"]["series"]
    assert s["flow_rate"]["samples"] == out["md"]["frames"]
    # Q of the series is the integral of n u of the profiles (all disks lie inside |y| < H/2)
    assert s["flow_rate"]["mean"] == pytest.approx(c["flow_rate_md"], rel=0.02)


def test_kinetic_walls_carry_the_flow_rate_no_slip_walls_miss(compared):
    # The rough wall lets the flow slip: the no-slip hydro misses the MD's flow rate by about
    # a factor of two on such channels, the kinetic conditions by a few per cent. The bound
    # 15 % is far above the statistical error (~1 %) and the width-convention spread, and
    # far below the no-slip miss (> 40 % on every rough-wall scene measured).
    _, out = compared
    c = out["comparison"]
    md = c["flow_rate_md"]
    assert abs(c["flow_rate_hydro"] - md) < 0.15 * md
    assert abs(c["variants"]["enskog_no-slip"]["flow_rate_hydro"] - md) > 0.3 * md


def test_wall_friction_measured(compared):
    d, out = compared
    w = out["wall"]
    # S is the weight each wall carries, exactly g N / (2 L); N the wall normal stress
    scene = json.loads((d / "scene.json").read_text())
    assert w["shear_stress"] == pytest.approx(600 / (2 * scene["L"]), rel=1e-12)
    assert w["friction_md"] == pytest.approx(w["shear_stress"] / w["normal_stress"])
    # the MD's friction ratio is below what a wall of touching disks can hold at all
    assert 0 < w["friction_md"] < 0.4115
    assert w["slip_md"] > 0 and w["slip_law"] > 0


def test_markdown_table(compared, cli, tmp_path):
    d, _ = compared
    p = cli("summary", d / "cmp.json", "--out", tmp_path / "s.html", "--markdown",
            tmp_path / "s.md")
    assert p.returncode == 0, p.stderr
    text = (tmp_path / "s.md").read_text()
    assert "| MD ± stat. |" in text and "hydro (enskog, kinetic) ± sys." in text
    assert "hydro (gzb, no-slip)" in text


def test_md_branches_command(compared, cli, tmp_path):
    # one scene: its point on every branch of the hydro's w(R) at its own f and eps; no
    # border from a single scene
    d, out = compared
    # the branches are hydro jobs at the scene's f and eps (rule hydro_md_branch)
    from hydro.branch import md_geometry
    from plugflow.scene import Scene

    sc = out["scene"]
    g = md_geometry([Scene(r=sc["r"], f=sc["f"], N=sc["N"], L_over_H=sc["L_over_H"],
                           walls=sc["walls"])])
    assert g["f"] == sc["hydro"]["f"] and g["eps"] == sc["hydro"]["eps"]  # the same floats
    files = []
    for c in ("enskog", "gzb"):
        for b in ("no-slip", "kinetic"):
            files.append(tmp_path / f"{c}_{b}.json")
            q = cli("hydro", "branch", "--f", repr(g["f"]), "--eps", repr(g["eps"]),
                    "--wall-spacing", repr(g["spacing"]), "--boundary", b, "--closure", c,
                    "--R-max", repr(g["R_max"]), "--out", files[-1])
            assert q.returncode == 0, q.stderr
    p = cli("md-branches", d / "cmp.json", "--branches", *files, "--out", tmp_path / "b.json",
            "--plot", tmp_path / "b.png", "--json")
    assert p.returncode == 0, p.stderr
    data = json.loads((tmp_path / "b.json").read_text())
    assert set(data["branches"]) == {"enskog_no-slip", "enskog_kinetic", "gzb_no-slip",
                                     "gzb_kinetic"}
    assert data["md_border"] is None and len(data["md"]) == 1
    assert data["eps"] == pytest.approx(out["scene"]["hydro"]["eps"])
    # the kinetic walls lower the border at this eps, as at the Fig. 3 eps (335 against 366)
    b = data["branches"]
    assert b["enskog_kinetic"]["R_c"] < b["enskog_no-slip"]["R_c"]
    assert (tmp_path / "b.png").stat().st_size > 1000
    assert data["hysteresis"]["bistable"] is None  # no plug starts given
    # the test of bistability: the same run as its own plug start is the same state; one whose
    # centre area fraction lies 10 of its errors higher is apart
    c = out["comparison"]
    shifted = tmp_path / "plug.json"
    shifted.write_text(json.dumps(dict(out, comparison=dict(
        c, nu_center_md=c["nu_center_md"] + 10 * c["nu_center_md_err"]))))
    for plug, apart in ((d / "cmp.json", False), (shifted, True)):
        q = cli("md-branches", d / "cmp.json", "--plug-start", plug, "--branches", *files,
                "--out", tmp_path / "h.json", "--plot", tmp_path / f"h{apart}.png", "--json")
        assert q.returncode == 0, q.stderr
        assert (tmp_path / f"h{apart}.png").stat().st_size > 1000  # with the pairs' panel
        h = json.loads((tmp_path / "h.json").read_text())["hysteresis"]
        assert h["bistable"] is apart and json.loads(q.stdout)["bistable"] is apart
        assert h["pairs"][0]["z_nu_center"] == pytest.approx(10 / 2**0.5 if apart else 0.0)
    # a branch of another density is refused, naming its file
    other = tmp_path / "other.json"
    other.write_text(json.dumps(dict(json.loads(files[0].read_text()), f=0.3)))
    r = cli("md-branches", d / "cmp.json", "--branches", other, "--out", tmp_path / "c.json")
    assert r.returncode == 2 and "other.json" in r.stderr and not (tmp_path / "c.json").exists()


def test_fitted_closure_rows(compared, cli, tmp_path):
    # A fitted closure with no correction (a = 0) is enskog: its comparison row must repeat
    # the enskog kinetic numbers of compare.json (1e-3: the fitted form's central-difference
    # dZ against enskog's analytic one moves the state by ~1e-5, the solver tolerance); the
    # summary shows the row, labelled in sample, in that run's table only.
    from analysis.closure_fit import fitted_comparisons, plug_widths, read_states

    d, out = compared
    fit = tmp_path / "fitted.json"
    fit.write_text(json.dumps({"closure": "fitted", "params": {
        k: {"a": 0.0, "k": 2.0} for k in ("Z", "G", "F_eta", "F_k")}}))
    # the fitted closure's states are solved by the hydro stage; the analysis reads them
    states = tmp_path / "states.h5"
    p = cli("hydro", "closure-states", d / "scene.json", "--closure", "enskog",
            f"fitted:{fit}", "--out", states, "--json")
    assert p.returncode == 0, p.stderr
    st = read_states(states)
    assert st["boundary"] == "kinetic" and set(st["closures"]) == {"enskog", "fitted"}
    # an uncorrected fit has enskog's border and plug widths (the same 1e-3 as below)
    assert st["closures"]["fitted"]["R_c"] == pytest.approx(st["closures"]["enskog"]["R_c"],
                                                            rel=1e-3)
    [row] = plug_widths([out], [st])
    assert row["boundary"] == "kinetic" and row["R_c_gzb"] is None  # gzb was not asked for
    rows = fitted_comparisons([out], [d / "profiles.h5"], [st])
    v = rows[0]["variants"]
    assert set(v) == {"fitted_no-slip", "fitted_kinetic"}  # a rough wall admits both
    c = out["comparison"]
    for k in ("u_center_hydro", "flow_rate_hydro", "u_rms_relative", "T_rms_relative"):
        assert v["fitted_kinetic"][k] == pytest.approx(c[k], rel=1e-3), k
        assert v["fitted_no-slip"][k] == pytest.approx(c["variants"]["enskog_no-slip"][k],
                                                       rel=1e-3), k
    # a states file of another scene is refused, naming it
    other_scene = dict(st, scene=dict(st["scene"], f=0.123))
    with pytest.raises(ValueError, match="not of"):
        fitted_comparisons([out], [d / "profiles.h5"], [other_scene], ["other.h5"])
    fit.write_text(json.dumps({**json.loads(fit.read_text()), "comparisons": rows}))
    p = cli("summary", d / "cmp.json", "--out", tmp_path / "s.html", "--markdown",
            tmp_path / "s.md", "--fitted", fit)
    assert p.returncode == 0, p.stderr
    text = (tmp_path / "s.md").read_text()
    assert text.count("hydro (fitted, kinetic; in sample)") == 1
    assert "in sample" in (tmp_path / "s.html").read_text()
    other = dict(rows[0], scene=dict(rows[0]["scene"], f=0.123))  # another scene: no row
    fit.write_text(json.dumps({**json.loads(fit.read_text()), "comparisons": [other]}))
    assert cli("summary", d / "cmp.json", "--out", tmp_path / "s.html", "--markdown",
               tmp_path / "s.md", "--fitted", fit).returncode == 0
    assert "fitted" not in (tmp_path / "s.md").read_text()


def test_reached_errors_and_the_predicted_ones_in_the_summary(compared, cli, tmp_path):
    # compare.json carries the errors the run reached in the error model's measures; with a
    # settings.json beside it (accuracy.target) the summary sets them beside the prediction
    d, out = compared
    got = out["md"]["errors_reached"]
    assert set(got) == {"Q", "u0", "n", "u", "T"}
    c = out["comparison"]
    assert got["Q"] == pytest.approx(c["flow_rate_md_err"] / c["flow_rate_md"], rel=0.02)
    assert all(0 < v < 0.2 for v in got.values())
    p = cli("settings", d / "scene.json", "--engine", "edmd", "--t-end", 300,
            "--frame-interval", 2, "--target", 0.05, "--out", d / "settings.json")
    assert p.returncode == 0, p.stderr
    q = cli("summary", d / "cmp.json", "--out", tmp_path / "s.html",
            "--settings", d / "settings.json")
    assert q.returncode == 0, q.stderr
    html = (tmp_path / "s.html").read_text()
    assert "predicted before the run against reached" in html
    assert "Q predicted / reached" in html
    # without settings files, no such table
    assert cli("summary", d / "cmp.json", "--out", tmp_path / "t.html").returncode == 0
    assert "predicted before the run" not in (tmp_path / "t.html").read_text()


def test_without_the_hydro_stage_the_md_stands_alone(compared, cli):
    # engines.hydro: false: compare gets no --hydro and says what it cannot do; the MD's own
    # numbers and the wall's friction law (from the EDMD alone) are still there
    d, full = compared
    p = cli("compare", d / "profiles.h5", "--scene", d / "scene.json", "--run-summary",
            d / "run_summary.json", "--out", d / "alone.json", "--plot", d / "alone.png")
    assert p.returncode == 0, p.stderr
    out = json.loads((d / "alone.json").read_text())
    assert out["comparison"] is None and "engines.hydro: false" in out["note"]
    assert out["md"]["plug_width"] == full["md"]["plug_width"]
    assert out["wall"] == full["wall"]
    assert (d / "alone.png").stat().st_size > 0
