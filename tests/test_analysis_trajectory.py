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
    ja, jb = json.loads(a.stdout), json.loads(b.stdout)
    assert jb["averaging_window"] == ja["averaging_window"]
    # the wave test reads the EDMD's column record (every 0.125) where the file has one, and
    # the frames (every 2) of a file from another writer
    assert (ja["waves"]["source"], ja["waves"]["interval"]) == ("column record", 0.125)
    assert (jb["waves"]["source"], jb["waves"]["interval"]) == ("frames", 2.0)


def test_the_column_record_from_a_time_on(runs):
    from analysis.trajectory import open_trajectory

    traj = open_trajectory(runs / "run.h5")
    t, count, ysum, central = traj.column_record(10.0)
    assert t[0] == pytest.approx(10.0) and t[-1] == pytest.approx(60.0) and len(t) == 401
    assert count.shape == ysum.shape == central.shape == (401, 64)
    assert np.all(count.sum(axis=1) == 300)
    assert open_trajectory(runs / "mda.h5md", scene=json.loads(
        (runs / "scene.json").read_text())).column_record() is None


def test_without_the_scene_or_without_velocities_it_says_why(runs, cli):
    d = runs
    p = cli("profiles", d / "mda.h5md", "--out", d / "x.h5")
    assert p.returncode == 2 and "mda.h5md" in p.stderr and "plugflow H5MD" in p.stderr
    q = cli("profiles", d / "pos.xyz", "--scene", d / "scene.json", "--out", d / "x.h5")
    assert q.returncode == 2 and "no velocities" in q.stderr
    assert not (d / "x.h5").exists()


def _all_frames(traj):
    return [(t, p, v) for t, p, v in traj.frames()]


@pytest.mark.parametrize("name, scene", [("run.h5", False), ("mda.h5md", True)])
def test_held_frames_equal_the_frames_read_from_disk(runs, name, scene):
    from analysis.trajectory import open_trajectory

    sc = json.loads((runs / "scene.json").read_text()) if scene else None
    disk = open_trajectory(runs / name, scene=sc)
    held = open_trajectory(runs / name, scene=sc, in_memory=True)
    assert held.in_memory and not disk.in_memory
    a, b = _all_frames(disk), _all_frames(held)
    assert len(a) == len(b) == len(disk) == len(held)
    np.testing.assert_array_equal(disk.times, held.times)
    for (ta, pa, va), (tb, pb, vb) in zip(a, b, strict=True):
        # the same float32 arrays through the same arithmetic: equal bit for bit
        assert ta == tb
        np.testing.assert_array_equal(pa, pb)
        np.testing.assert_array_equal(va, vb)
    # slices as frames(start, stop, step) gives them
    sl = [t for t, _, _ in held.frames(start=3, stop=20, step=4)]
    assert sl == [t for t, _, _ in disk.frames(start=3, stop=20, step=4)] and len(sl) == 5


def test_a_trajectory_too_large_for_memory_stays_on_disk(runs):
    from analysis.trajectory import open_trajectory

    traj = open_trajectory(runs / "run.h5")
    assert traj.load(max_fraction=1e-12) is False and not traj.in_memory
    assert len(_all_frames(traj)) == len(traj)  # still read, from the file


def test_profiles_read_each_frame_of_the_file_once(runs, monkeypatch):
    """`plugflow profiles` makes five passes over the frames (steady start, density and
    momentum, temperature, 2D maps, waves): from memory, one read of the file."""
    import analysis.trajectory as tr
    from plugflow.cli import main

    reads = []
    real = tr._read

    def counting(path, steps):
        for ts in real(path, steps):
            reads.append(ts.frame)
            yield ts

    monkeypatch.setattr(tr, "_read", counting)
    n = len(tr.open_trajectory(runs / "run.h5"))
    args = ["profiles", str(runs / "run.h5"), "--out", str(runs / "once.h5"),
            "--kymograph", str(runs / "k.png")]
    assert main(args) == 0
    assert sorted(reads) == list(range(n))
    reads.clear()
    assert main(args[:3] + [str(runs / "twice.h5"), "--low-memory"]) == 0
    assert len(reads) > 3 * n  # the premise: the passes are real, each reads the file
