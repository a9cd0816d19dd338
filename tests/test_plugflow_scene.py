import json
import math

import pytest

from plugflow.scene import N_ETA, NU_MAX, Scene, SceneError


def test_seed_figure1_geometry():
    # MODEL.md section 1 quotes these to the digits given
    s = Scene(r=0.95, f=0.5, N=6480, L_over_H=1.25)
    assert s.H == pytest.approx(94.757, abs=5e-4)
    assert s.L == pytest.approx(118.447, abs=5e-4)
    assert s.area_fraction == pytest.approx(0.45345, abs=5e-6)
    assert s.R == pytest.approx(1833.5, abs=0.05)
    assert NU_MAX == pytest.approx(0.906900, abs=5e-7)
    assert N_ETA == pytest.approx(0.782887, abs=5e-7)


def test_eps_definition_and_wall_convention():
    s = Scene(r=0.95, f=0.5, N=6480, L_over_H=1.25)
    assert s.eps == pytest.approx(math.sqrt(3) / (4 * math.sqrt(math.pi)) / s.H, rel=1e-12)
    h = s.hydro()
    assert h["H"] == pytest.approx(s.H - 1.0)  # rough walls: wall disks take d/2 on each side
    # the number of disks is the same, so f scales inversely with the width
    assert h["f"] * h["H"] == pytest.approx(s.f * s.H, rel=1e-12)
    bb = Scene(r=0.95, f=0.5, N=6480, L_over_H=1.25, walls="bounce-back").hydro()
    assert bb["H"] == pytest.approx(s.H)


@pytest.mark.parametrize("kw, word", [
    (dict(r=0.0), "restitution"), (dict(r=1.2), "restitution"), (dict(f=1.0), "density"),
    (dict(f=-0.1), "density"), (dict(N=10), "too small"), (dict(L_over_H=-1), "L_over_H"),
    (dict(walls="sticky"), "walls"),
])
def test_bad_scene_named(kw, word):
    base = dict(r=0.9, f=0.5, N=1000, L_over_H=1.0)
    base.update(kw)
    with pytest.raises(SceneError, match=word):
        Scene(**base)


def test_cli_scene_json(cli):
    p = cli("scene", "--r", 0.95, "--f", 0.5, "--N", 6480, "--L-over-H", 1.25, "--json")
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    for key in ("H", "L", "area_fraction", "R", "eps"):
        assert key in d
    assert d["H"] == pytest.approx(94.757, abs=5e-4)
    assert d["R"] == pytest.approx(1833.5, abs=0.05)


def test_cli_help_lists_subcommands(cli):
    p = cli("--help")
    assert p.returncode == 0
    for sub in ("scene", "check", "hydro"):
        assert sub in p.stdout


def test_cli_bad_value_is_one_line_error(cli):
    p = cli("scene", "--r", 1.5, "--f", 0.5, "--N", 6480, "--L-over-H", 1.25)
    assert p.returncode == 2
    assert "restitution r = 1.5 is outside (0, 1]" in p.stderr and "Traceback" not in p.stderr
