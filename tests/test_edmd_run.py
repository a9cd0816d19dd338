"""The scene runner: H5MD output, checkpoints and resume, CLI."""

import json

import h5py
import numpy as np
import pytest
import yaml

from edmd import EDMDError
from edmd.run import load_scene, run_scene

SCENE = {"N": 300, "f": 0.5, "L_over_H": 1.25, "r": 0.9, "gravity": 1.0, "walls": "rough",
         "t_end": 8.0, "sample_interval": 1.0, "seed": 4, "tc": 1e-4,
         "checkpoint_interval": 2.0}


def frames(path):
    with h5py.File(path, "r") as h5:
        return (h5["particles/all/position/value"][()], h5["particles/all/velocity/value"][()],
                h5["particles/all/position/time"][()])


def test_resume_after_crash_is_bit_identical(tmp_path):
    ref = tmp_path / "ref.h5"
    run_scene(SCENE, ref, progress=False)
    out = tmp_path / "run.h5"
    with pytest.raises(Exception, match="aborted after 2"):
        run_scene(SCENE, out, progress=False, abort_after_checkpoints=2)
    assert not out.exists()  # a crashed run leaves nothing that looks complete
    assert (tmp_path / "run.h5.part").exists() and (tmp_path / "run.ckpt.h5").exists()
    summary = run_scene(SCENE, out, progress=False)
    assert not (tmp_path / "run.ckpt.h5").exists()
    pa, va, ta = frames(ref)
    pb, vb, tb = frames(out)
    assert np.array_equal(ta, tb) and len(ta) == 9
    assert np.array_equal(pa, pb) and np.array_equal(va, vb)  # bit for bit
    ref_summary = json.loads(h5py.File(ref, "r")["parameters"].attrs["summary"])
    assert summary["collisions"] == ref_summary["collisions"]
    # the events of both segments are counted: the resumed run's are the uninterrupted one's
    ea, eb = ref_summary["events_per_collision"], summary["events_per_collision"]
    assert eb == ea and ea["cell_crossing"] > 0 and ea["wall"] > 0
    # per-bin accumulators: the resumed sums are split at the checkpoint, so they agree to
    # round-off of the summation order, not bit for bit
    with h5py.File(ref, "r") as fa, h5py.File(out, "r") as fb:
        for name in ("bins_flux_xy", "bins_dissipation", "bins_collisions"):
            a, b = fa["observables"][name]["value"][()], fb["observables"][name]["value"][()]
            assert a.shape == (9, 20) and np.abs(a).max() > 0
            np.testing.assert_allclose(b, a, rtol=1e-12, atol=1e-12 * np.abs(a).max())
        # the column sums between frames: the resumed record is the uninterrupted one, no gap
        # at the checkpoint and none repeated (every 0.125 time units: the default interval)
        for name in ("columns_count", "columns_ysum", "columns_central"):
            ga, gb = fa["observables"][name], fb["observables"][name]
            assert np.array_equal(ga["time"][()], gb["time"][()])
            assert np.array_equal(ga["value"][()], gb["value"][()])
        np.testing.assert_allclose(fa["observables/columns_count/time"][()],
                                   0.125 * np.arange(1, 65), rtol=0, atol=1e-12)


def test_h5md_readable_by_mdanalysis(tmp_path):
    import MDAnalysis as mda

    out = tmp_path / "run.h5"
    run_scene(SCENE, out, progress=False)
    u = mda.Universe.empty(SCENE["N"], trajectory=True)
    u.load_new(str(out), format="H5MD", convert_units=False)
    assert len(u.trajectory) == 9
    u.trajectory[3]
    assert u.trajectory.ts.time == pytest.approx(3.0)
    assert "temperature" in u.trajectory.ts.data
    pos = u.atoms.positions
    assert pos[:, 1].min() > 0 and pos[:, 1].max() < u.dimensions[1]  # box coordinates


def test_existing_output_not_overwritten(tmp_path):
    out = tmp_path / "run.h5"
    run_scene(SCENE, out, progress=False)
    with pytest.raises(EDMDError, match="exists"):
        run_scene(SCENE, out, progress=False)


@pytest.mark.parametrize("change, message", [
    ({"r": 1.5}, "restitution"), ({"walls": "soft"}, "walls"), ({"t_end": -1}, "t_end"),
    ({"colour": 1}, "unknown key"), ({"N": 5}, "too small"), ({"sample_interval": 20},
                                                              "exceeds t_end"),
    ({"gravity": -1.0}, "gravity"),
])
def test_bad_scene_named(change, message):
    sc = dict(SCENE, **change)
    with pytest.raises(EDMDError, match=message):
        load_scene(sc)


def test_missing_key():
    sc = dict(SCENE)
    del sc["tc"]
    with pytest.raises(EDMDError, match="missing key"):
        load_scene(sc)


def test_cli_run_json(cli, tmp_path):
    path = tmp_path / "scene.yaml"
    path.write_text(yaml.safe_dump(dict(SCENE, t_end=4.0)))
    p = cli("edmd", "run", path, "--out", tmp_path / "run.h5", "--json")
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    for key in ("pressure", "temperature", "number_density", "collisions",
                "collisions_per_second", "events_per_collision"):
        assert key in d
    ev = d["events_per_collision"]
    assert ev["pair"] == 1.0 and ev["cell_crossing"] > 0 and ev["all"] > 1.0
    assert ev["cell_crossing"] == pytest.approx(ev["cell_crossing_x"] + ev["cell_crossing_y"])
    assert d["collisions"] > 0 and d["pressure"] > 0 and d["temperature"] > 0
    assert "edmd: t =" in p.stderr  # progress lines


def test_cli_bench_steady_state_is_made_once(cli, tmp_path, monkeypatch):
    """The steady state is run once and cached; the second bench times from the cache."""
    monkeypatch.setenv("PLUGFLOW_CACHE", str(tmp_path))
    args = ("edmd", "bench", "--N", 300, "--f", 0.4, "--collisions", 5000, "--t-steady", 3)
    first = cli(*args)
    assert first.returncode == 0, first.stderr
    assert "running to t = 3 once" in first.stderr and len(list(tmp_path.iterdir())) == 1
    second = cli(*args, "--json")
    assert second.returncode == 0 and "running to" not in second.stderr
    d = json.loads(second.stdout)
    assert d["state"] == "steady" and d["state_time"] == 3 and d["N"] == 300
    assert d["state_detail"] == "steady, from t = 3"
    # another scene is another steady state
    third = cli("edmd", "bench", "--N", 320, "--f", 0.4, "--collisions", 5000, "--t-steady", 3)
    assert third.returncode == 0 and len(list(tmp_path.iterdir())) == 2


def test_cli_bench_json(cli):
    p = cli("edmd", "bench", "--N", 500, "--f", 0.4, "--collisions", 20000, "--json",
            "--state", "lattice")
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    assert {"collisions_per_second", "events_per_second", "N", "f"} <= set(d)
    assert d["N"] == 500 and d["f"] == 0.4
    ev = d["events_per_collision"]
    assert set(ev) == {"pair", "wall", "cell_crossing", "cell_crossing_x", "cell_crossing_y",
                       "stale", "all"}
    # the crossings split by axis; both occur in a channel that flows (x) and shears (y)
    assert ev["cell_crossing"] == pytest.approx(ev["cell_crossing_x"] + ev["cell_crossing_y"])
    assert ev["cell_crossing_x"] > 0 and ev["cell_crossing_y"] > 0
    assert d["state"] == "lattice" and d["state_time"] == 2.0  # timed after the 2-unit warm-up
    # every event is one of the kinds (the pair events counted once per pair collision)
    assert ev["all"] == pytest.approx(ev["pair"] + ev["wall"] + ev["cell_crossing"]
                                      + ev["stale"], rel=0.01)


def test_cli_bad_scene_file(cli, tmp_path):
    p = cli("edmd", "run", tmp_path / "nope.yaml", "--out", tmp_path / "x.h5")
    assert p.returncode == 2 and "does not exist" in p.stderr


def test_start_from_hydro_profile(tmp_path):
    import numpy as np

    from edmd.profiles import hydro_profile
    from hydro import solve
    from hydro.io import write_solutions
    from plugflow.scene import Scene

    sc = dict(SCENE, f=0.3, N=600, t_end=1.0, sample_interval=0.5, start="hydro")
    geo = Scene(r=0.9, f=0.3, N=600, L_over_H=1.25)
    hp = geo.hydro()
    sols = solve(hp["R"], hp["f"])
    write_solutions(tmp_path / "hydro.h5", sols, eps=hp["eps"])
    prof = hydro_profile(tmp_path / "hydro.h5", sc)
    y, n, u, T = prof
    assert np.all(np.diff(y) > 0) and n.max() > n.min() and T.min() > 0
    out = tmp_path / "run.h5"
    run_scene(sc, out, progress=False, profile=prof)
    with h5py.File(out, "r") as h5:
        p0 = h5["particles/all/position/value"][0]
        v0 = h5["particles/all/velocity/value"][0]
    yc = p0[:, 1] - geo.H / 2
    centre = np.abs(yc) < 0.15 * geo.H
    # denser and faster in the middle, as the hydro profile is (the lattice placement follows
    # n(y) only as far as free sites allow, so only a clear excess over the uniform 30 % is
    # required)
    assert np.mean(centre) > 0.3 * 1.15
    assert v0[centre, 0].mean() > v0[~centre, 0].mean()
    with pytest.raises(EDMDError, match="needs a hydro profile"):
        run_scene(sc, tmp_path / "other.h5", progress=False)


@pytest.mark.parametrize("change, message", [({"N": 300.7}, "whole number"),
                                             ({"t_end": float("inf")}, "not finite"),
                                             ({"sample_interval": float("nan")}, "not finite")])
def test_non_whole_or_non_finite_scene_values(change, message):
    with pytest.raises(EDMDError, match=message):
        load_scene({**SCENE, **change})


@pytest.mark.parametrize("damage", ["checkpoint", "part"])
def test_a_damaged_checkpoint_or_trajectory_restarts_the_run(tmp_path, damage, capsys):
    # a kill while a file is written, or a full disk, leaves it cut: the rerun says so and
    # starts afresh, and ends with the same trajectory as an undisturbed run
    ref = tmp_path / "ref.h5"
    run_scene(SCENE, ref, progress=False)
    out = tmp_path / "run.h5"
    with pytest.raises(Exception, match="aborted after 2"):
        run_scene(SCENE, out, progress=False, abort_after_checkpoints=2)
    victim = tmp_path / ("run.ckpt.h5" if damage == "checkpoint" else "run.h5.part")
    data = victim.read_bytes()
    victim.write_bytes(data[: len(data) // 3])
    run_scene(SCENE, out, progress=False)
    assert "damaged" in capsys.readouterr().err
    pa, va, ta = frames(ref)
    pb, vb, tb = frames(out)
    assert np.array_equal(ta, tb) and np.array_equal(pa, pb) and np.array_equal(va, vb)


def test_a_checkpoint_of_another_scene_needs_force(tmp_path, capsys):
    out = tmp_path / "run.h5"
    with pytest.raises(Exception, match="aborted after 1"):
        run_scene(SCENE, out, progress=False, abort_after_checkpoints=1)
    changed = {**SCENE, "seed": 5}
    with pytest.raises(EDMDError, match="different scene; rerun with --force"):
        run_scene(changed, out, progress=False)
    run_scene(changed, out, progress=False, force=True)  # what the pipeline does
    assert "another scene" in capsys.readouterr().err
    assert out.exists() and not (tmp_path / "run.ckpt.h5").exists()


FULL_DISK_SCENE = {**SCENE, "t_end": 30.0, "sample_interval": 0.5, "checkpoint_interval": 5.0}


@pytest.fixture(scope="module")
def full_disk_reference(tmp_path_factory):
    ref = tmp_path_factory.mktemp("ref") / "ref.h5"
    run_scene(FULL_DISK_SCENE, ref, progress=False)
    return frames(ref)


@pytest.mark.parametrize("limit_kb, says", [(100, "it starts afresh"),
                                             (1000, "resumes from the last checkpoint")])
def test_a_full_disk_is_one_clean_error_and_the_rerun_finishes(tmp_path, limit_kb, says,
                                                              full_disk_reference):
    # A write that finds no space, simulated by a file-size limit (ulimit -f: the writes fail
    # with EFBIG, the same path as ENOSPC): exit 2 with one line that says what a rerun does,
    # no traceback and no crash (it used to flood h5py tracebacks and end in a segfault), no
    # output that looks complete; the plain rerun then ends with the trajectory of an
    # undisturbed run. 100 kB fails at the first frame, 1000 kB after the first checkpoints
    # (the whole trajectory is 1.5 MB: 61 frames of 300 disks).
    import os
    import resource
    import subprocess
    import sys
    from pathlib import Path

    (tmp_path / "s.yaml").write_text(yaml.safe_dump(FULL_DISK_SCENE))
    plugflow = str(Path(sys.executable).parent / "plugflow")

    def limited():
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit_kb * 1024, resource.RLIM_INFINITY))

    p = subprocess.run([plugflow, "edmd", "run", "s.yaml", "--out", "run.h5", "--quiet"],
                       cwd=tmp_path, capture_output=True, text=True, preexec_fn=limited,
                       env=dict(os.environ), timeout=300)
    assert p.returncode == 2, (p.returncode, p.stderr[-2000:])
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "File too large" in lines[0] and says in lines[0], lines[:5]
    assert not (tmp_path / "run.h5").exists()
    again = subprocess.run([plugflow, "edmd", "run", "s.yaml", "--out", "run.h5", "--quiet"],
                           cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert again.returncode == 0, again.stderr[-2000:]
    pa, va, ta = full_disk_reference
    pb, vb, tb = frames(tmp_path / "run.h5")
    assert np.array_equal(ta, tb) and np.array_equal(pa, pb) and np.array_equal(va, vb)


def test_inelastic_collapse_and_the_tc_guard_are_named(tmp_path, cli):
    # without the TC model (tc = 0) strongly inelastic disks collapse: the error says so and
    # how to avoid it (it used to call it an internal error); with the guard at work on most
    # collisions the run finishes and warns (JSON "warnings" and stderr)
    import json

    import yaml

    scene = {"N": 300, "f": 0.5, "L_over_H": 1.25, "r": 0.3, "gravity": 1.0, "walls": "rough",
             "t_end": 20.0, "sample_interval": 2.0, "seed": 1, "tc": 0.0}
    (tmp_path / "s.yaml").write_text(yaml.safe_dump(scene))
    p = cli("edmd", "run", tmp_path / "s.yaml", "--out", tmp_path / "a.h5", "--quiet")
    assert p.returncode == 2 and "inelastic collapse" in p.stderr and "tc > 0" in p.stderr
    assert "internal error" not in p.stderr
    (tmp_path / "s.yaml").write_text(yaml.safe_dump(dict(scene, tc=1e-4)))
    q = cli("edmd", "run", tmp_path / "s.yaml", "--out", tmp_path / "b.h5", "--quiet", "--json")
    assert q.returncode == 0, q.stderr
    d = json.loads(q.stdout)
    assert d["tc_elastic_fraction"] > 0.10 and len(d["warnings"]) == 1
    assert "TC guard" in q.stderr


def _sinuous_mode(pos, L, H):
    """Complex amplitude of the longest wave of the columns' mean y (analysis/waves.py):
    for y_c(x) = a sin(2 pi x / L) it is -i a / 2."""
    from analysis.waves import column_series

    _, yc, _ = column_series([(0.0, pos)], L, H, ncol=32)
    return np.fft.rfft(yc[0])[1] / 32


def test_a_wave_start_places_an_s_shaped_plug():
    from plugflow.placement import initial_state

    L, H, N, A = 120.0, 60.0, 4000, 8.0
    y = np.linspace(-H / 2, H / 2, 121)
    profile = (y, np.where(np.abs(y) < H / 6, 0.85, 0.35), 1 + 0 * y, 1 + 0 * y)
    straight, _ = initial_state(N, L, H, "rough", np.random.default_rng(3), profile=profile)
    wavy, _ = initial_state(N, L, H, "rough", np.random.default_rng(3), profile=profile,
                            wave_amplitude=A)
    m0, m1 = _sinuous_mode(straight, L, H), _sinuous_mode(wavy, L, H)
    # The columns' mean y moves with the band by A times the band's excess share of the disks
    # (its share of them, 0.85/3 / (0.85/3 + 0.35 * 2/3) = 0.55, less its share of the area,
    # 1/3): 0.21 A. The lattice placement follows n only as far as free sites allow (the band
    # nearly fills its sites), so half to 1.5 times that is asked (measured: 0.75 times), with
    # the phase of a sine (y_c = a sin: amplitude -i a / 2, a > 0)
    share = 0.85 / 3 / (0.85 / 3 + 0.35 * 2 / 3) - 1 / 3
    assert 0.5 * share * A < -2 * m1.imag < 1.5 * share * A
    assert abs(m1.real) < 0.2 * abs(m1.imag)
    # the straight start's meander is the placement's noise: 125 disks per column spread over
    # ~H/sqrt(12) = 17 make each column's mean y uncertain by 1.5, the mode (a mean over 32
    # columns) by 1.5 / sqrt(2 * 32) = 0.19; the S's 0.2 * 8 / 2 = 0.8 is 4 of those
    assert abs(m0) < 0.4 and abs(m1) > 3 * 0.19


def test_wave_amplitude_is_checked_and_belongs_to_the_wave_start():
    from plugflow.scene import Scene

    H = Scene(r=0.9, f=0.5, N=300, L_over_H=1.25).H
    sc = load_scene(dict(SCENE, start="hydro-wave"))
    assert sc["wave_amplitude"] == pytest.approx(0.1 * H)  # the default, H/10
    assert "wave_amplitude" not in load_scene(SCENE)  # other scenes as they were
    assert load_scene(dict(SCENE, start="hydro-wave", wave_amplitude=2))["wave_amplitude"] == 2.0
    for bad, message in ((0.5 * H, "below H/2"), (-1.0, "below H/2"), (float("nan"), "below"),
                         ("big", "must be a number")):
        with pytest.raises(EDMDError, match=message):
            load_scene(dict(SCENE, start="hydro-wave", wave_amplitude=bad))
    with pytest.raises(EDMDError, match="for start: hydro-wave only"):
        load_scene(dict(SCENE, wave_amplitude=2.0))
    with pytest.raises(EDMDError, match="needs a hydro profile"):
        run_scene(dict(SCENE, start="hydro-wave"), "/nonexistent/run.h5", progress=False)


def test_column_sums_between_frames_are_the_frames_own_and_change_no_trajectory(tmp_path):
    """The wave tests' record (``columns_*``, plugflow.columns) taken every 0.125 time units
    between frames 1 apart: the extra stops leave the trajectory bit for bit as a run that
    stops only at its frames, and at each frame time the record is the frame's own sums."""
    from plugflow.columns import NCOL, column_sums

    sparse, dense = tmp_path / "sparse.h5", tmp_path / "dense.h5"
    run_scene(dict(SCENE, column_interval=1.0), sparse, progress=False)
    run_scene(dict(SCENE, column_interval=0.125), dense, progress=False)
    pa, va, ta = frames(sparse)
    pb, vb, tb = frames(dense)
    assert np.array_equal(pa, pb) and np.array_equal(va, vb) and np.array_equal(ta, tb)
    with h5py.File(dense, "r") as h5:
        obs, H, L = h5["observables"], h5["parameters"].attrs["H"], h5["parameters"].attrs["L"]
        t = obs["columns_count/time"][()]
        assert obs.attrs["columns"] == NCOL and obs.attrs["column_interval"] == 0.125
        np.testing.assert_allclose(t, 0.125 * np.arange(1, 65), rtol=0, atol=1e-12)
        count, ysum, central = (obs[f"columns_{k}/value"][()] for k in
                                ("count", "ysum", "central"))
    assert count.shape == (64, NCOL) and np.all(count.sum(axis=1) == SCENE["N"])
    assert tb[0] == 0.0 and len(tb) == 9  # the record starts after the first frame
    for j, tf in enumerate(tb[1:], start=1):
        row = int(np.argmin(np.abs(t - tf)))
        assert abs(t[row] - tf) < 1e-12
        pos = pb[j][:, :2] - np.array([0.0, 0.5 * H])  # box y back to y from the centre
        c, ys, ce = column_sums(pos, L, H)
        assert np.array_equal(count[row], c) and np.array_equal(central[row], ce)
        np.testing.assert_allclose(ysum[row], ys, rtol=0, atol=1e-9)  # y + H/2 - H/2
    # and between frames the record moves: the disks are not frozen between samples
    assert np.abs(ysum[1:] - ysum[:-1]).max() > 1.0


def test_column_interval_is_checked_and_kept_only_where_set(cli, tmp_path):
    assert "column_interval" not in load_scene(SCENE)  # other scenes as they were
    args = ("edmd", "make-scene", "--r", 0.9, "--f", 0.5, "--N", 300, "--L-over-H", 1.25,
            "--t-end", 8, "--sample-interval", 1, "--seed", 4, "--tc", 1e-4)
    assert cli(*args, "--column-interval", 0.5, "--out", tmp_path / "a.yaml").returncode == 0
    assert yaml.safe_load((tmp_path / "a.yaml").read_text())["column_interval"] == 0.5
    r = cli(*args, "--column-interval", 2, "--out", tmp_path / "b.yaml")
    assert r.returncode == 2 and "column_interval = 2.0" in r.stderr
    assert not (tmp_path / "b.yaml").exists()
    assert load_scene(dict(SCENE, column_interval=0.5))["column_interval"] == 0.5
    for bad, message in ((2.0, "at most sample_interval"), (0.0, "positive"),
                         (float("inf"), "positive"), ("often", "must be a number")):
        with pytest.raises(EDMDError, match=message):
            load_scene(dict(SCENE, column_interval=bad))
    with pytest.raises(EDMDError, match="for channels"):
        load_scene(dict(SCENE, walls="periodic", column_interval=0.5))


@pytest.mark.parametrize("angle", [-25.0, 12.0, 30.0])
def test_a_turned_plug_start_places_one_crystal_at_its_angle(angle):
    """``plug_angle``: the profile's lattice turned from rows along x. The dense band's crystal
    has that orientation, every distance (across the periodic seam too) stays >= d, and the
    engine takes the state."""
    from scipy.spatial import cKDTree

    from analysis.order import psi6_local
    from edmd.sim import Simulation
    from plugflow.placement import _lattice, _rotated_lattice, accessible_y, initial_state

    L, H, N = 60.0, 50.0, 2000
    y = np.linspace(-H / 2, H / 2, 101)
    profile = (y, np.where(np.abs(y) < H / 4, 0.85, 0.4), 0 * y, 1 + 0 * y)
    pos, _ = initial_state(N, L, H, "rough", np.random.default_rng(1), profile=profile,
                           plug_angle=angle)
    y0, y1 = accessible_y(H, "rough")
    assert pos[:, 0].min() >= 0 and pos[:, 0].max() < L
    assert y0 <= pos[:, 1].min() and pos[:, 1].max() <= y1
    tree = cKDTree(np.column_stack([pos[:, 0], pos[:, 1] - y0 + 1]), boxsize=[L, 2 * H])
    # hard disks: none overlap, across the seam neither (where the turned lattice meets its
    # periodic image; without the seam's mend disks there overlap at each of these angles)
    assert tree.query(tree.data, k=2)[0][:, 1].min() >= 1.0
    raw = _rotated_lattice(L, H, "rough", 1.02, angle)
    assert len(raw) > 0.97 * len(_lattice(L, H, "rough", 1.02))  # the seam: one column at most
    # the band |y| < H/4 is near close-packed sites of one lattice: its mean psi_6 has the
    # lattice's phase, 6 times the angle (the jitter, 0.01 d, turns a bond by under 0.6 degree,
    # so 0.5 degree on the mean of ~800 disks is wide), and modulus near 1 (one crystal; 0.95
    # leaves the band's few vacancies and edges)
    z = psi6_local(pos, L, H)[np.abs(pos[:, 1]) < 0.15 * H].mean()
    turned = np.degrees(np.angle(z)) / 6
    assert min(abs(turned - angle), abs(abs(turned - angle) - 60)) < 0.5
    assert abs(z) > 0.95
    sim = Simulation.random(N, L, H, 0.9, 1.0, "rough", 1e-4, seed=1, profile=profile,
                            plug_angle=angle)
    assert sim.run(duration=0.05) > 0


def test_plug_angle_is_checked_and_belongs_to_the_profile_starts(cli, tmp_path):
    args = ("edmd", "make-scene", "--r", 0.9, "--f", 0.5, "--N", 300, "--L-over-H", 1.25,
            "--t-end", 8, "--sample-interval", 1, "--seed", 4, "--tc", 1e-4)
    q = cli(*args, "--start", "hydro", "--plug-angle", 15, "--out", tmp_path / "a.yaml")
    assert q.returncode == 0 and yaml.safe_load((tmp_path / "a.yaml").read_text())[
        "plug_angle"] == 15.0
    q = cli(*args, "--plug-angle", 15, "--out", tmp_path / "b.yaml")  # a random start
    assert q.returncode == 2 and "for the profile starts" in q.stderr
    assert not (tmp_path / "b.yaml").exists()
    sc = load_scene(dict(SCENE, start="hydro", plug_angle=20))
    assert sc["plug_angle"] == 20.0
    assert load_scene(dict(SCENE, start="hydro-wave", plug_angle=-30))["plug_angle"] == -30.0
    assert "plug_angle" not in load_scene(dict(SCENE, start="hydro"))  # others as they were
    for bad, message in ((31.0, "between -30 and 30"), (float("nan"), "between"),
                         ("steep", "must be a number")):
        with pytest.raises(EDMDError, match=message):
            load_scene(dict(SCENE, start="hydro", plug_angle=bad))
    with pytest.raises(EDMDError, match="for the profile starts"):
        load_scene(dict(SCENE, plug_angle=10.0))
    with pytest.raises(EDMDError, match="for channels"):
        load_scene(dict(SCENE, start="hydro", walls="periodic", plug_angle=10.0))
