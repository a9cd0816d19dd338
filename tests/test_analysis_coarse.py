"""Coarse-graining recovers known profiles; steady-state detection; bad trajectories."""

import math
import shutil

import numpy as np
import pytest

from analysis.coarse import Grid, coarse_grain, frame_fluctuation, plug_widths, steady_start
from analysis.trajectory import TrajectoryError, open_trajectory
from edmd.run import run_scene


class FakeTrajectory:
    """Frames drawn from known n(y), u(y), T(y)."""

    def __init__(self, N=800, L=50.0, H=40.0, frames=200, seed=0):
        self.N, self.L, self.H, self.walls = N, L, H, "rough"
        self.times = np.arange(frames, dtype=float)
        self.rng = np.random.default_rng(seed)
        self.T0, self.u0 = 0.5, 3.0

    def n_shape(self, y):
        return 1 + 0.5 * np.cos(np.pi * y / self.H)

    def u(self, y):
        return self.u0 * (1 - 4 * y**2 / self.H**2)

    def frames(self, start=0):
        rng = np.random.default_rng(123)
        for t in self.times[start:]:
            y = []
            while len(y) < self.N:  # rejection sampling of n(y)
                c = rng.uniform(-self.H / 2, self.H / 2, 2 * self.N)
                keep = rng.uniform(0, 1.5, len(c)) < self.n_shape(c)
                y.extend(c[keep])
            y = np.array(y[: self.N])
            x = rng.uniform(0, self.L, self.N)
            v = rng.standard_normal((self.N, 2)) * math.sqrt(self.T0)
            v[:, 0] += self.u(y)
            yield t, np.column_stack([x, y]), v


@pytest.mark.parametrize("grid", [dict(bins=20), dict(kernel_width=1.5)])
def test_recovers_known_profiles(grid):
    tr = FakeTrajectory()
    g = Grid(tr.H, **grid)
    p = coarse_grain(tr, g, t_start=0.0)
    y = p.y
    inside = np.abs(y) < 0.4 * tr.H  # the kernel loses its tail beyond the walls
    n_true = tr.N * tr.n_shape(y) / (tr.L * (tr.H + tr.H / np.pi))  # int n_shape = H + H/pi
    # each bin holds ~40 disks x 200 frames: relative noise ~1.1 %; 5 % is > 4 sigma, and the
    # kernel's bias w^2 n''/2 is ~0.3 %
    np.testing.assert_allclose(p.n[inside], n_true[inside], rtol=0.05)
    np.testing.assert_allclose(p.u[inside], tr.u(y[inside]), atol=0.05)
    # local mean velocity at each disk's own position: no shear contribution even in 2 d bins
    # (the slab mean would add (du/dy)^2 dy^2 / 24 ~ 0.005 at the walls)
    np.testing.assert_allclose(p.T[inside], tr.T0, rtol=0.05)
    assert np.all(p.n_err[inside] > 0)


def test_kernel_integrates_to_particle_count():
    rng = np.random.default_rng(1)
    pos = np.column_stack([rng.uniform(0, 10, 500), rng.uniform(-5, 5, 500)])
    g = Grid(60.0, kernel_width=1.0, points=6001)  # grid far wider than the particles
    acc = g.density_weights(pos[:, 1])
    n = acc() / 10.0
    total = np.trapezoid(n, g.y) * 10.0
    assert total == pytest.approx(500, rel=1e-9)  # Gaussians sampled at 0.01 w: exact


def test_steady_start_detects_transient():
    t = np.arange(400.0)
    rng = np.random.default_rng(2)
    x = 10 * (1 - np.exp(-t / 30)) + 0.2 * rng.standard_normal(len(t))
    t0, ok = steady_start(t, x)
    assert ok and 80 <= t0 <= 200  # 1 % of the level is reached at t ~ 140


def test_plug_width_from_area_fraction():
    tr = FakeTrajectory()
    p = coarse_grain(tr, Grid(tr.H, bins=40), t_start=0.0)
    w = plug_widths(p, tr.H)
    assert w["area_fraction"] == 0.0  # this fake flow is far below 0.71


class FakePlug(FakeTrajectory):
    """A plug of known width 12 d: area fraction 0.80 for |y| < 6 (0.27 outside), moving as a
    rigid body (u' = 0) inside, sheared at rate 0.2 outside."""

    half = 6.0

    def __init__(self):
        # N such that the slab's number density is 0.80 / (pi/4): 50 * (12 * n + 28 * n / 3)
        super().__init__(N=1086)

    def n_shape(self, y):
        return np.where(np.abs(y) < self.half, 1.5, 0.5)

    def u(self, y):
        return 6.0 - 0.2 * np.maximum(np.abs(y) - self.half, 0.0)


def test_a_real_plug_is_found_with_its_width():
    tr = FakePlug()
    p = coarse_grain(tr, Grid(tr.H, bins=40), t_start=0.0)
    w = plug_widths(p, tr.H)
    # bins of 1 d with edges at +-6: the area fraction is 0.80 +- 0.01 inside and 0.27
    # outside against the threshold 0.71, so the width is the slab's, exactly 12 bins
    assert w["area_fraction"] == pytest.approx(12.0)
    assert w["area_fraction_over_H"] == pytest.approx(12.0 / tr.H)
    # shear criterion: |u'| = 0.2 outside is 15-40 times the noise of the finite difference,
    # 0 inside; the central difference straddles the edge in one bin on each side (|u'| 0.05
    # there, ~8 sigma), so the width is 10 d, and a noisy inner bin may cut one more bin per
    # side: 12 noise realisations gave 10 d eleven times and 8 d once. The criterion at
    # 2 sigma (before) gave 6 d on this realisation.
    assert 8.0 <= w["shear"] <= 12.0, w


class FakeRattlingPlug(FakePlug):
    """FakePlug whose plug moves as a body: each frame adds one velocity, drawn with standard
    deviation ``s`` per component, to every disk of |y| < 6, on top of its thermal T0."""

    s = 0.8

    def __init__(self):
        super().__init__()
        self.shifts = np.random.default_rng(7).standard_normal((len(self.times), 2)) * self.s

    def frames(self, start=0):
        for k, (t, pos, v) in enumerate(super().frames(start), start=start):
            v[np.abs(pos[:, 1]) < self.half] += self.shifts[k]
            yield t, pos, v


@pytest.mark.parametrize("grid", [dict(bins=40), dict(kernel_width=1.0)])
def test_frame_temperature_leaves_out_the_plugs_motion_as_a_body(grid):
    tr = FakeRattlingPlug()
    p = coarse_grain(tr, Grid(tr.H, **grid), t_start=0.0)
    # 3 d from the plug's edge: there the kernel (w = 1) mixes moving and resting disks, whose
    # spread about their common mean is neither side's T (5 % high at 2.1 w, seen)
    inner = np.abs(p.y) < tr.half - 3.0
    outer = (np.abs(p.y) > tr.half + 3.0) & (np.abs(p.y) < 0.4 * tr.H)
    # T about the time-averaged u(y) holds the plug's motion: T0 plus the variance of the
    # frames' shifts about their mean (0.545 in this draw, s^2 = 0.64), to the disks' noise
    # (~1 % of the ~40 disks x 200 frames per bin)
    motion = 0.5 * tr.shifts.var(axis=0).sum()
    np.testing.assert_allclose(p.T[inner], tr.T0 + motion, rtol=0.03)
    # about each frame's own local mean, only the thermal T0: bins of ~40 disks (the n - 1
    # correction makes it unbiased; without it 2.5 % low) and kernels alike, ~1 % noise
    np.testing.assert_allclose(p.T_frame[inner], tr.T0, rtol=0.04)
    # outside, sheared (u' = 0.2) but not moving as a body, both are T0: the shear is taken
    # off at each disk's own position first (the bin mean alone would add u'^2 dy^2 / 24)
    np.testing.assert_allclose(p.T[outer], tr.T0, rtol=0.05)
    np.testing.assert_allclose(p.T_frame[outer], tr.T0, rtol=0.05)
    assert np.all(p.T_frame_err[inner] > 0)


def test_frame_temperature_absent_where_frames_hold_few_disks():
    # 400 bins of 800 disks: about 2 per bin and frame, below MIN_FRAME_DISKS = 5 (frames of
    # one disk have no fluctuation and drop out): no T_frame there, T as before
    tr = FakeTrajectory(frames=20)
    p = coarse_grain(tr, Grid(tr.H, bins=400), t_start=0.0)
    assert np.all(np.isnan(p.T_frame)) and np.all(np.isfinite(p.T))
    q = coarse_grain(tr, Grid(tr.H, bins=20), t_start=0.0)  # 40 per bin
    assert np.all(np.isfinite(q.T_frame))


def test_frame_fluctuation_is_the_per_bin_variance():
    # bins: exactly the sum of squares about each bin's own mean of what the profile leaves,
    # and n - 1 per component
    rng = np.random.default_rng(3)
    pos = np.column_stack([rng.uniform(0, 5, 300), rng.uniform(-5, 5, 300)])
    vel = rng.standard_normal((300, 2)) + [2.0, -1.0]
    vel[:, 0] += 3.0 * pos[:, 1]  # a shear, taken off at each disk by the given profile
    g = Grid(10.0, bins=5)
    e, dof = frame_fluctuation(g, 5.0, pos, vel, 3.0 * g.y)
    idx = np.clip(((pos[:, 1] + 5) / 2).astype(int), 0, 4)
    rest = vel - np.column_stack([np.interp(pos[:, 1], g.y, 3.0 * g.y), np.zeros(300)])
    for k in range(5):
        v = rest[idx == k]
        ref = ((v - v.mean(0)) ** 2).sum()
        assert e[k] * 5.0 * 2.0 == pytest.approx(ref, rel=1e-12)  # per area: / (L dy)
        assert dof[k] * 5.0 * 2.0 == pytest.approx(len(v) - 1, rel=1e-12)


SCENE = {"N": 200, "f": 0.5, "L_over_H": 1.25, "r": 0.9, "gravity": 1.0, "walls": "rough",
         "t_end": 4.0, "sample_interval": 0.5, "seed": 1, "tc": 1e-4}


def test_truncated_trajectory_gives_clear_error(tmp_path):
    good = tmp_path / "run.h5"
    run_scene(SCENE, good, progress=False)
    assert len(open_trajectory(good)) == 9
    cut = tmp_path / "cut.h5"
    shutil.copy(good, cut)
    with open(cut, "r+b") as fh:
        fh.truncate(good.stat().st_size // 2)
    with pytest.raises(TrajectoryError, match="truncated|not a complete"):
        open_trajectory(cut)


def test_missing_and_unknown_files(tmp_path):
    with pytest.raises(TrajectoryError, match="does not exist"):
        open_trajectory(tmp_path / "nope.h5")
    other = tmp_path / "data.dump"
    other.write_text("ITEM: TIMESTEP\n0\n")
    with pytest.raises(TrajectoryError, match="unknown trajectory kind"):
        open_trajectory(other)


def test_profiles_cli(cli, tmp_path):
    traj = tmp_path / "run.h5"
    run_scene(SCENE, traj, progress=False)
    p = cli("profiles", traj, "--out", tmp_path / "p.h5", "--bins", 10, "--json")
    assert p.returncode == 0, p.stderr
    import json

    d = json.loads(p.stdout)
    assert {"steady_state_reached", "plug_width", "x_dependent", "asymmetry"} <= set(d)
    # the frame temperature: in the file, read back, and its centre in the summary. A sum of
    # squares about each frame's own mean is at most the one about u, and the n - 1 correction
    # raises it by n / (n - 1): at most 1.1 T for slabs of 11 disks or more (20 on average)
    from analysis.io import read_profiles

    prof, _ = read_profiles(tmp_path / "p.h5")
    ft = d["frame_temperature"]
    assert ft["T_frame_center"] == pytest.approx(np.interp(0.0, prof.y, prof.T_frame))
    assert ft["T_center"] == pytest.approx(np.interp(0.0, prof.y, prof.T))
    assert 0 < ft["T_frame_center"] <= 1.1 * ft["T_center"]
    assert ft["collective_share_center"] == pytest.approx(
        1 - ft["T_frame_center"] / ft["T_center"])
    assert prof.T_frame_err.shape == prof.T.shape
    bad = cli("profiles", traj, "--out", tmp_path / "q.h5", "--bins", 1)
    assert bad.returncode == 2 and "bins" in bad.stderr
    # --t-start: the window starts no earlier than it (a plug start's averaging, docs/fig3.md)
    t0, t1 = d["averaging_window"]
    late = t0 + 0.5 * (t1 - t0)
    q = cli("profiles", traj, "--out", tmp_path / "r.h5", "--bins", 10, "--t-start", late,
            "--json")
    assert q.returncode == 0, q.stderr
    e = json.loads(q.stdout)
    assert late <= e["averaging_window"][0] < late + 2 * d["frame_interval"]
    assert e["frames"] < d["frames"]
    assert e["steady_state_detail"]["detected_start"] == t0
    early = cli("profiles", traj, "--out", tmp_path / "s.h5", "--bins", 10, "--t-start", 0,
                "--json")  # earlier than the detected start: the detection's window is kept
    assert early.returncode == 0 and json.loads(early.stdout)["averaging_window"][0] == t0
    after = cli("profiles", traj, "--out", tmp_path / "u.h5", "--t-start", 10 * t1)
    assert after.returncode == 2 and "after the trajectory's last frame" in after.stderr
    assert not (tmp_path / "u.h5").exists()


def test_figures_cli(cli, tmp_path):
    import json

    cmp_ = {"engine": "edmd", "scene": {"hydro": {"H": 30.0, "f": 0.6, "R": 500.0}},
            "md": {"plug_width": {"area_fraction": 9.0, "area_fraction_err": 0.5, "shear": 8.0,
                                  "shear_err": 0.5}}}
    (tmp_path / "c.json").write_text(json.dumps(cmp_))
    (tmp_path / "border.json").write_text(json.dumps({"f": [0.3, 0.6], "R_c": [1700.0, 180.0],
                                                      "closure": "enskog"}))
    (tmp_path / "b.json").write_text(json.dumps({"f": 0.6, "R": [180.0, 300.0, 600.0],
                                                 "w": [0.0, 0.2, 0.3],
                                                 "stable": [True, True, True], "R_c": 180.0,
                                                 "closure": "enskog", "gap": 0.0}))
    p = cli("figures", tmp_path / "c.json", "--border", tmp_path / "border.json", "--branch",
            tmp_path / "b.json", "--phase-plot", tmp_path / "pd.png", "--branch-plot-dir",
            tmp_path)
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "pd.png").stat().st_size > 1000
    assert (tmp_path / "b_with_md.png").stat().st_size > 1000
    # one border per channel geometry: each scene is drawn with its own
    geo = {"N": 1155, "L_over_H": 1.25, "walls": "rough"}
    for walls in ("rough", "bounce-back"):
        (tmp_path / f"{walls}.json").write_text(json.dumps(
            {"f": [0.3, 0.6], "R_c": [1700.0, 180.0], "closure": "enskog",
             "geometry": dict(geo, walls=walls)}))
    cmp_["scene"].update(geo)
    (tmp_path / "c.json").write_text(json.dumps(cmp_))
    p = cli("figures", tmp_path / "c.json", "--border", tmp_path / "rough.json",
            tmp_path / "bounce-back.json", "--phase-plot", tmp_path / "pd2.png")
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "pd2.png").stat().st_size > 1000


def test_a_border_belongs_to_its_channel():
    from analysis.cli import same_geometry

    geo = {"N": 1155, "L_over_H": 1.25, "walls": "rough"}
    assert same_geometry(None, geo)  # eps-free no-slip: every channel
    assert same_geometry(dict(geo), geo)
    for k, v in (("N", 6480), ("L_over_H", 2.5), ("walls", "bounce-back")):
        assert not same_geometry(dict(geo, **{k: v}), geo), k
    assert not same_geometry(geo, {"N": 1155})  # a scene that does not say


class ChangingShape(FakeTrajectory):
    """A plug flow (u = 3 everywhere, T fixed) whose density profile turns from peaked at the
    walls to peaked at the centre over the run: the mean velocity and the kinetic energy per
    disk stay exactly constant, only the shape of n(y) changes."""

    def frames(self, start=0):
        rng = np.random.default_rng(5)
        for t in self.times[start:]:
            a = 0.5 * (2 * t / self.times[-1] - 1)  # -0.5 ... 0.5
            y = []
            while len(y) < self.N:
                c = rng.uniform(-self.H / 2, self.H / 2, 2 * self.N)
                keep = rng.uniform(0, 1.5, len(c)) < 1 + a * np.cos(np.pi * c / self.H)
                y.extend(c[keep])
            y = np.array(y[: self.N])
            x = rng.uniform(0, self.L, self.N)
            v = rng.standard_normal((self.N, 2)) * math.sqrt(self.T0)
            v -= v.mean(axis=0)
            v *= math.sqrt(2 * self.T0 * self.N / np.sum(v * v))  # the same energy every frame
            v[:, 0] += self.u0
            yield t, np.column_stack([x, y]), v


def test_a_changing_profile_shape_is_not_steady():
    # the mean velocity and kinetic energy are exactly constant, so only the shape test can
    # tell; the density's halves differ by several sigma in most slabs (measured mean z^2
    # 10.3, against 1.5 for a steady state and the limit 4)
    tr = ChangingShape()
    p = coarse_grain(tr, Grid(tr.H, bins=20))
    detail = p.meta["steady"]
    shapes = detail["profile_shapes"]
    for series in ("mean_velocity", "kinetic_energy"):  # the old criterion alone: steady
        assert detail[series]["reached"] and not detail[series]["drift"]["drifts"]
    assert not p.steady and not shapes["hold"]
    assert shapes["n"]["mean_z2"] > 2 * shapes["limit"]
    assert shapes["u"]["mean_z2"] < shapes["limit"]  # u did not change


def test_t_min_moves_an_earlier_start_only():
    # a steady fake flow is detected steady from its first frames: t_min = 50 moves the
    # window's start there (150 of 200 frames left); a t_min before the detected start
    # changes nothing
    tr = FakeTrajectory(N=200)
    g = Grid(tr.H, bins=10)
    free = coarse_grain(tr, g)
    assert free.t_window[0] < 50
    p = coarse_grain(tr, g, t_min=50.0)
    assert p.t_window[0] == 50.0 and p.frames == 150
    assert p.meta["steady"]["detected_start"] == free.t_window[0]
    q = coarse_grain(tr, g, t_min=free.t_window[0] - 1)
    assert q.t_window == free.t_window and q.frames == free.frames
    with pytest.raises(ValueError, match="after the trajectory's last frame"):
        coarse_grain(tr, g, t_min=500.0)


def test_a_steady_fake_flow_keeps_its_shapes():
    # the same statistics with a fixed shape: the test must not fire (the limit's premise)
    tr = FakeTrajectory()
    p = coarse_grain(tr, Grid(tr.H, bins=20))
    shapes = p.meta["steady"]["profile_shapes"]
    assert p.steady and shapes["hold"]
    assert all(shapes[k]["mean_z2"] < 2.5 for k in ("n", "u", "T"))
