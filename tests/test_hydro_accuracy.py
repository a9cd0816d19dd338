"""The solver-knob study of the accuracy target (hydro.accuracy, `plugflow hydro accuracy`)."""

import json

import pytest

from hydro.accuracy import study


@pytest.mark.slow
def test_error_falls_with_the_tolerance():
    rows = study(100.0, 0.3, tols=(1e-2, 1e-4, 1e-6), max_nodes=(), ref_tol=1e-9)
    err = [r["error"] for r in rows]
    assert all(r["status"] == "ok" for r in rows)
    # solve_bvp bounds the relative residual by tol; the profile error follows it down. A
    # factor 10 over four decades of tol is a loose floor (measured: about 1e3)
    assert err[0] > err[1] > err[2] and err[0] > 10 * err[2]
    assert err[0] < 1e-2  # and never exceeds the loosest tolerance asked for
    assert all(r["cost"] > 0 and r["noise"] == 0.0 for r in rows)


@pytest.mark.slow
def test_too_small_mesh_is_reported_not_hidden():
    rows = study(300.0, 0.5, tols=(), max_nodes=(12,), ref_tol=1e-8)
    (r,) = rows
    assert r["knob"] == "hydro_max_nodes" and r["value"] == 12
    assert r["status"].startswith("failed") and "mesh nodes" in r["status"]
    assert r["error"] != r["error"]  # NaN: no error figure for a failed solve


@pytest.mark.slow
def test_cli_writes_rows(cli, tmp_path):
    scene = tmp_path / "scene.json"
    assert cli("scene", "--r", "0.9", "--f", "0.3", "--N", "400", "--L-over-H", "1.25",
               "--out", scene).returncode == 0
    out = tmp_path / "rows.json"
    p = cli("hydro", "accuracy", scene, "--out", out, "--tols", "1e-3", "--max-nodes", "1000",
            "--ref-tol", "1e-8")
    assert p.returncode == 0, p.stderr
    rows = json.loads(out.read_text())["rows"]
    assert [r["knob"] for r in rows] == ["hydro_tol", "hydro_max_nodes"]
    assert {"error", "cost", "plug_width_error", "flow_rate_relative", "status"} <= set(rows[0])
    # a number, not null, and below the tolerance asked for (as in the study itself above)
    err = rows[0]["error"]
    assert isinstance(err, float) and 0 < err < 1e-3, err
