"""LAMMPS stage: restitution of the soft contact, generated inputs, runs and their errors."""

import json

import numpy as np
import pytest

from lammps_inputs.generate import LammpsSettings, derived, write_inputs
from lammps_inputs.run import LammpsError, finish_run, measure_restitution, run_lammps
from lammps_inputs.soft import Contact
from plugflow.scene import Scene


@pytest.mark.parametrize("r", [0.5, 0.9, 0.95, 0.99])
@pytest.mark.parametrize("wall", ["rough", "flat"])
def test_restitution_within_half_percent(r, wall):
    # dt = t_c/200: the integration error of the restitution is << 0.1 %; the spring-dashpot
    # formula of MODEL.md is exact for a linear contact, so 0.5 % is the bound asked of the inputs
    m = measure_restitution(r, 1e4, wall)
    assert m["measured_pair"] == pytest.approx(r, rel=0.005)
    assert m["measured_wall"] == pytest.approx(r, rel=0.005)
    # peak overlap v sqrt(m_eff/k) (undamped estimate; damping lowers it by up to ~30 %)
    est = Contact(r, 1e4).overlap_at(1.0)
    assert 0.6 * est < m["pair_overlap_over_d"] <= est * 1.01
    assert m["wall_overlap_over_d"] == pytest.approx(m["pair_overlap_over_d"], rel=0.02)


def test_elastic_wall_by_default_in_channel_inputs():
    m = measure_restitution(0.9, 1e4, "rough", wall_restitution=1.0)
    assert m["measured_wall"] == pytest.approx(1.0, abs=1e-4)


def test_cli_restitution_json(cli):
    p = cli("lammps", "restitution", "--r", 0.9, "--kn", 1e4, "--wall", "flat", "--json")
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    assert {"target", "measured_pair", "measured_wall", "max_overlap_over_d"} <= set(d)


def test_a_bounce_back_scene_is_refused(cli, tmp_path):
    # LAMMPS has no bounce-back wall: running it would make a rough channel and compare it with
    # the hydro of the bounce-back scene
    scene = tmp_path / "scene.json"
    assert cli("scene", "--r", 0.9, "--f", 0.5, "--N", 300, "--L-over-H", 1.25, "--walls",
               "bounce-back", "--out", scene).returncode == 0
    p = cli("lammps", "input", scene, "-o", tmp_path / "w")
    assert p.returncode == 2 and "bounce-back scene" in p.stderr and len(p.stderr) < 300
    assert not (tmp_path / "w").exists()


def test_input_lists_every_derived_number(tmp_path):
    sc = Scene(r=0.9, f=0.5, N=300, L_over_H=1.25)
    s = LammpsSettings(t_end=2.0, dump_interval=0.5)
    text = write_inputs(sc, s, tmp_path).read_text()
    d = derived(sc, s)
    for key in ("k_n (pair)", "gamma_n (pair)", "t_c (pair)", "dt = t_c/factor",
                "overlap/d at v_ref"):
        assert key in text
    assert f"{d['k_n']:.8g}" in text
    assert "dimension       2" in text and "comm_modify     vel yes" in text
    commands = [ln.split() for ln in text.splitlines() if ln and not ln.startswith("#")]
    fixes = {c[1]: c[3] for c in commands if c[0] == "fix"}
    # frictionless contacts: plain nve, no enforce2d, and no freeze with an elastic wall
    assert fixes["integrate"] == "nve" and "enforce2d" not in fixes.values()
    assert "freeze" not in fixes.values()
    damped = write_inputs(sc, LammpsSettings(t_end=2.0, dump_interval=0.5, wall_restitution=0.8),
                          tmp_path / "damped").read_text()
    assert "fix             frozen wall freeze" in damped  # full-mass damping needs the freeze
    assert "dump" in text and "x y z vx vy vz" in text
    meta = json.loads((tmp_path / "trajectory.dump.meta.json").read_text())
    assert meta["N"] == 300
    from plugflow.io import LAMMPS_META_KEYS, read_lammps_meta

    assert set(meta) == set(LAMMPS_META_KEYS)  # the layout every reader expects
    assert read_lammps_meta(tmp_path)["derived"]["dt"] == meta["derived"]["dt"]


def test_short_run_end_to_end_and_profiles(tmp_path, cli):
    sc = Scene(r=0.9, f=0.5, N=300, L_over_H=1.25)
    s = LammpsSettings(t_end=4.0, dump_interval=0.5, overlap=0.05)
    write_inputs(sc, s, tmp_path)
    run_lammps(tmp_path)
    summary = finish_run(tmp_path)
    assert (tmp_path / "trajectory.dump").exists()
    assert not (tmp_path / "trajectory.dump.part").exists()
    assert 0 < summary["max_overlap_over_d"] < 0.2
    # 4 time units from rest under gravity: the flow is still accelerating (the mean velocity
    # grows by ~g t), so the run must not be called steady
    assert summary["steady_state_reached"] is False
    p = cli("profiles", tmp_path / "trajectory.dump", "--out", tmp_path / "p.h5", "--json")
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)["frames"] >= 2
    # the same dump as a foreign file: no meta file, the geometry from the scene JSON and the
    # time step given; y placed from the dump's own box (the channel in its middle)
    import shutil

    import numpy as np

    from analysis.io import read_profiles

    (tmp_path / "scene.json").write_text(json.dumps(sc.as_dict()))
    shutil.copy(tmp_path / "trajectory.dump", tmp_path / "other.dump")
    dt = json.loads((tmp_path / "trajectory.dump.meta.json").read_text())["derived"]["dt"]
    q = cli("profiles", tmp_path / "other.dump", "--scene", tmp_path / "scene.json", "--dt", dt,
            "--out", tmp_path / "q.h5", "--json")
    assert q.returncode == 0, q.stderr
    assert json.loads(q.stdout)["averaging_window"] == json.loads(p.stdout)["averaging_window"]
    a, _ = read_profiles(tmp_path / "p.h5")
    b, _ = read_profiles(tmp_path / "q.h5")
    for k in ("n", "u", "T"):  # the same float32 frames, the same y: equal profiles
        np.testing.assert_array_equal(getattr(a, k), getattr(b, k))
    r = cli("profiles", tmp_path / "other.dump", "--scene", tmp_path / "scene.json", "--out",
            tmp_path / "r.h5")
    assert r.returncode == 2 and "--dt" in r.stderr and not (tmp_path / "r.h5").exists()


@pytest.mark.parametrize("walls", ["rough", "flat"])
def test_cheap_fixes_are_the_same_dynamics(tmp_path, walls):
    # The input integrates with fix nve and writes neither enforce2d nor (elastic wall) freeze.
    # With frictionless contacts in a 2D box that must be the very dynamics of nve/sphere +
    # enforce2d + freeze: the same trajectory and in-situ profiles, byte for byte (serial
    # LAMMPS is deterministic). Any torque, z force or wall-mass effect would break it.
    sc = Scene(r=0.9, f=0.5, N=300, L_over_H=1.25)
    s = LammpsSettings(t_end=3.0, dump_interval=0.5, overlap=0.05, walls=walls)
    out = {}
    for name in ("now", "full"):
        work = tmp_path / name
        text = write_inputs(sc, s, work).read_text()
        if name == "full":
            extra = "fix             twod all enforce2d\n"
            if walls == "rough":
                extra += "fix             frozen wall freeze\n"
            text = text.replace("flow nve\n", "flow nve/sphere disc\n" + extra)
            assert "nve/sphere" in text
            (work / "in.lmp").write_text(text)
        run_lammps(work)
        out[name] = [(work / f).read_bytes() for f in ("trajectory.dump.part",
                                                         "profiles_insitu.txt")]
    assert out["now"] == out["full"]


def test_lammps_error_is_reported(tmp_path):
    sc = Scene(r=0.9, f=0.5, N=300, L_over_H=1.25)
    write_inputs(sc, LammpsSettings(t_end=1.0, dump_interval=0.5), tmp_path)
    inp = tmp_path / "in.lmp"
    inp.write_text(inp.read_text().replace("pair_style      granular", "pair_style      nosuch"))
    with pytest.raises(LammpsError, match="ERROR"):
        run_lammps(tmp_path)
    assert not (tmp_path / "trajectory.dump").exists()


@pytest.mark.parametrize("kw, msg", [(dict(walls="soft"), "walls"), (dict(dt_factor=2), "dt"),
                                     (dict(t_end=-1), "t_end")])
def test_bad_settings(kw, msg):
    with pytest.raises(ValueError, match=msg):
        LammpsSettings(**kw)


def test_extend_continues_a_finished_run(tmp_path, cli):
    import yaml

    scene = tmp_path / "scene.yaml"
    scene.write_text(yaml.safe_dump({"r": 0.9, "f": 0.5, "N": 200, "L_over_H": 1.25}))
    work = tmp_path / "w"
    common = ["--workdir", work, "--t-end", 1.0, "--dump-interval", 0.5, "--overlap", 0.05]
    p = cli("lammps", "run", scene, *common, "--json")
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)["t_end"] == pytest.approx(1.0, abs=1e-3)
    again = cli("lammps", "run", scene, *common)
    assert again.returncode == 2 and "exists" in again.stderr  # nothing overwritten
    p = cli("lammps", "run", scene, *common, "--extend", 2.0, "--json")
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)["t_end"] == pytest.approx(2.0, abs=1e-3)
    from analysis.trajectory import open_trajectory

    tr = open_trajectory(work / "trajectory.dump")
    assert tr.times[-1] == pytest.approx(2.0, abs=1e-3) and len(tr) == 5
    # held in memory (read in the pass that finds the times), the seam frame dropped the same
    import numpy as np

    held = open_trajectory(work / "trajectory.dump", in_memory=True)
    assert held.in_memory and list(held.times) == list(tr.times)
    for (ta, pa, va), (tb, pb, vb) in zip(tr.frames(), held.frames(), strict=True):
        assert ta == tb
        np.testing.assert_array_equal(pa, pb)
        np.testing.assert_array_equal(va, vb)


def test_start_from_hydro_profile(tmp_path):
    import numpy as np

    sc = Scene(r=0.9, f=0.5, N=300, L_over_H=1.25)
    y = np.linspace(-sc.H_hydro / 2, sc.H_hydro / 2, 51)
    n = 0.3 + 0.5 * (np.abs(y) < 3)  # a dense slab in the middle
    prof = (y, n, 5.0 * (1 - (2 * y / sc.H_hydro) ** 2), 0.2 + 0 * y)
    write_inputs(sc, LammpsSettings(t_end=1.0, dump_interval=0.5), tmp_path, profile=prof)
    rows = [ln.split() for ln in (tmp_path / "init.data").read_text().splitlines()]
    atoms = [r for r in rows if len(r) == 7 and r[1] == "1"]
    ys = np.array([float(r[5]) for r in atoms])
    # the middle 6 d hold clearly more than their uniform share (6/H of the disks): sampling
    # without replacement on a nearly full lattice caps the contrast (expected ~50 %, not 59 %)
    assert np.mean(np.abs(ys) < 3) > 1.4 * 6 / sc.H


def test_profiles_only_run_writes_no_dump_and_the_same_profiles(tmp_path, cli):
    # lammps.output: profiles. A dump does not change the dynamics, so the run without it
    # must write the very same in-situ profiles as the run with it (serial LAMMPS is
    # deterministic), and they must hold every flowing disk.
    sc = Scene(r=0.9, f=0.5, N=300, L_over_H=1.25)
    runs = {}
    for dump in (True, False):
        work = tmp_path / ("dump" if dump else "nodump")
        write_inputs(sc, LammpsSettings(t_end=4.0, dump_interval=0.5, overlap=0.05, dump=dump),
                     work)
        run_lammps(work)
        runs[dump] = (work, finish_run(work))
    work, summary = runs[False]
    assert summary["output"] == "profiles" and runs[True][1]["output"] == "trajectory"
    assert not (work / "trajectory.dump").exists() and not (work / "trajectory.dump.part").exists()
    assert not any(ln.startswith("dump") for ln in (work / "in.lmp").read_text().splitlines())
    assert ((work / "profiles_insitu.txt").read_bytes()
            == (runs[True][0] / "profiles_insitu.txt").read_bytes())
    from analysis.insitu import insitu_profiles

    p = insitu_profiles(work / "profiles_insitu.txt", t_start=0.0)
    # number of flowing disks per unit length of channel: the slabs of 1 d sum to N / L;
    # 1e-6 for the printed precision of the LAMMPS averages
    assert p.n.sum() * 1.0 == pytest.approx(sc.N / sc.L, rel=1e-6)
    assert p.y[0] == pytest.approx(-p.y[-1])  # slabs centred on y = 0: symmetric grid
    # the CLI refuses what needs positions, and says why
    q = cli("profiles", work / "profiles_insitu.txt", "--out", tmp_path / "p.h5", "--map",
            tmp_path / "m.png")
    assert q.returncode == 2 and "need a trajectory" in q.stderr
    with pytest.raises(ValueError, match="--extend needs the trajectory"):
        write_inputs(sc, LammpsSettings(t_end=8.0, dump_interval=0.5, dump=False), work,
                     extend_to=8.0)


def _insitu_run(work, shape_change: float, seed=0):
    """A finished LAMMPS run directory with synthetic in-situ blocks (the ave/chunk layout):
    20 blocks of 40 slabs, t = 10-200, steady from t = 40; the density's shape turns by
    ``shape_change`` (a fraction of its mean) from the walls to the centre at a constant
    number of disks, the velocity and temperature stay constant; noise of 1 % per block."""
    import json

    rng = np.random.default_rng(seed)
    work.mkdir()
    y = np.arange(-19.5, 20.0)
    (work / "trajectory.dump.meta.json").write_text(json.dumps(
        {"H": 40.0, "derived": {"dt": 0.01}}))
    (work / "run_summary.json").write_text(json.dumps(
        {"t_steady": 40.0, "steady_state_reached": True}))
    lines = ["# Chunk-averaged data", "# Timestep Number-of-chunks", "# Chunk Coord1 Ncount ..."]
    shape = np.cos(np.pi * y / 40.0) - 2 / np.pi  # zero mean over the channel
    for b in range(20):  # blocks at t = 10 ... 200, steady from t = 40
        frac = max(0.0, (b - 4) / 15.0)
        n = 0.8 * (1 + shape_change * (frac - 0.5) * shape) * (1 + 0.01 * rng.standard_normal(40))
        lines.append(f"{(b + 1) * 1000} 40 {n.sum():.6g}")
        vx = 3.0 * (1 + 0.01 * rng.standard_normal(40))
        for i in range(40):
            lines.append(f"{i + 1} {y[i]} 10 {n[i]:.8g} {vx[i]:.8g} 10.0 1.0")
    (work / "profiles_insitu.txt").write_text("\n".join(lines) + "\n")
    return work / "profiles_insitu.txt"


def test_insitu_profiles_judge_their_shapes(tmp_path):
    # the thermo test of the run sees only means; the in-situ blocks must keep their shape too
    # (the limit of analysis.coarse.SHAPE_LIMIT; measured on the default sweep's in-situ
    # profiles: mean z^2 3.3 / 2.4 / 3.1 (f = 0.3) and 0.8 / 0.4 / 1.1 (f = 0.6), all below 4)
    from analysis.insitu import insitu_profiles

    steady = insitu_profiles(_insitu_run(tmp_path / "a", 0.0))
    assert steady.steady and steady.meta["steady"]["profile_shapes"]["hold"]
    # 10 % of the mean density moved across the channel over the window: 10 times the noise
    moving = insitu_profiles(_insitu_run(tmp_path / "b", 0.10))
    shapes = moving.meta["steady"]["profile_shapes"]
    assert not moving.steady and not shapes["hold"] and shapes["n"]["mean_z2"] > 4
    assert shapes["u"]["mean_z2"] < 4  # the velocity did not change
    # a window given by hand is the user's choice: the shapes are not judged
    assert insitu_profiles(tmp_path / "b" / "profiles_insitu.txt", t_start=40.0).steady
