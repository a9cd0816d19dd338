"""Trajectories from other writers: `plugflow profiles TRAJ --scene scene.json` coarse-grains
any file MDAnalysis reads with velocities, with the geometry from the scene file."""

import json
import warnings

import numpy as np
import pytest

SCENE = {"N": 300, "f": 0.5, "L_over_H": 1.25, "r": 0.9, "gravity": 1.0, "walls": "rough",
         "t_end": 60.0, "sample_interval": 2.0, "seed": 4, "tc": 1e-4}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    import MDAnalysis as mda

    from analysis.trajectory import open_trajectory
    from edmd.run import run_scene
    from plugflow.scene import Scene

    d = tmp_path_factory.mktemp("traj")
    run_scene(SCENE, d / "run.h5", progress=False)
    geo = Scene(r=0.9, f=0.5, N=300, L_over_H=1.25, walls="rough")
    (d / "scene.json").write_text(json.dumps(geo.as_dict()))
    u = open_trajectory(d / "run.h5")._universe
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        # H5MD written by MDAnalysis itself: no plugflow parameters group, y from the wall
        with mda.Writer(str(d / "mda.h5md"), n_atoms=300, velocities=True,
                        convert_units=False) as w:
            for _ in u.trajectory:
                w.write(u.atoms)
        with mda.Writer(str(d / "pos.xyz"), n_atoms=300) as w:  # positions only
            for _ in u.trajectory:
                w.write(u.atoms)
    return d


def test_mdanalysis_h5md_gives_the_same_profiles(runs, cli):
    from analysis.io import read_profiles

    d = runs
    a = cli("profiles", d / "run.h5", "--out", d / "native.h5", "--json")
    b = cli("profiles", d / "mda.h5md", "--scene", d / "scene.json", "--out", d / "mda.h5",
            "--json")
    assert a.returncode == 0 and b.returncode == 0, (a.stderr, b.stderr)
    pa, _ = read_profiles(d / "native.h5")
    pb, _ = read_profiles(d / "mda.h5")
    # the same float32 positions and velocities, the same frames and times: equal profiles
    # (to round-off of the y shift)
    np.testing.assert_allclose(pb.n, pa.n, atol=1e-9)
    np.testing.assert_allclose(pb.u, pa.u, atol=1e-6)
    np.testing.assert_allclose(pb.T, pa.T, rtol=1e-6)
    assert json.loads(b.stdout)["averaging_window"] == json.loads(a.stdout)["averaging_window"]


def test_without_the_scene_or_without_velocities_it_says_why(runs, cli):
    d = runs
    p = cli("profiles", d / "mda.h5md", "--out", d / "x.h5")
    assert p.returncode == 2 and "mda.h5md" in p.stderr and "plugflow H5MD" in p.stderr
    q = cli("profiles", d / "pos.xyz", "--scene", d / "scene.json", "--out", d / "x.h5")
    assert q.returncode == 2 and "no velocities" in q.stderr
    assert not (d / "x.h5").exists()
