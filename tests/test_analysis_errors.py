"""The error model (analysis/errors.py): its local part against a Monte Carlo of independent
particles, the cheapest run it chooses, the reached errors, and the commands and JSON keys
around it (`plugflow settings`, `plugflow plan`'s `error`, `--run-settings`)."""

import json
import math

import numpy as np
import pytest

from analysis.errors import (
    MIN_WINDOW_TAU,
    QUANTITIES,
    TAU_MAX,
    achieved,
    choose,
    error_times,
    relative_errors,
    window,
)


def _state(H, n0, u0, T0):
    y = np.linspace(-H / 2, H / 2, 401)
    s = 2 * y / H
    return {"y": y, "n": n0 * (1 + 0.3 * np.cos(np.pi * s)), "u": u0 * (1.2 - s ** 2),
            "T": T0 * (1 + 0.5 * s ** 2)}


def test_local_part_against_independent_particles():
    # Frames of independent particles drawn from known n(y), u(y), T(y) (no collective
    # motion): the per-frame rms error of the symmetrised slab profiles, measured, against
    # sqrt(V_X) of the model, which has no fitted number. A dilute state (area fraction
    # 0.01), where the compressibility factor S is 1 within 4 %, so that the n part is the
    # binomial count noise. 1500 frames: each measured variance is within ~4 % (sd
    # sqrt(2/1500) per slab, averaged over 20 slabs), so 10 % is 2.5 times that plus the
    # model's neglect of the slab count's own spread in u and T (1/N_j, ~1 % here)
    rng = np.random.default_rng(7)
    H, N, n0 = 40.0, 4000, 0.0115
    st = _state(H, n0, 10.0, 4.0)
    L = N / np.trapezoid(st["n"], st["y"])
    model = error_times(st, N, L, H)
    nb = int(round(H))
    edges = np.linspace(-H / 2, H / 2, nb + 1)
    mirror = nb - 1 - np.arange(nb)
    half = nb // 2
    cdf = np.cumsum(st["n"])
    cdf /= cdf[-1]
    frames = {"n": [], "u": [], "T": []}
    for _ in range(1500):
        y = np.interp(rng.random(N), cdf, st["y"])
        u = np.interp(y, st["y"], st["u"])
        T = np.interp(y, st["y"], st["T"])
        v = np.column_stack([u, np.zeros(N)]) + rng.normal(size=(N, 2)) * np.sqrt(T)[:, None]
        j = np.clip(np.searchsorted(edges, y) - 1, 0, nb - 1)
        j = np.minimum(j, mirror[j])
        cnt = np.bincount(j, minlength=nb)[:half].astype(float)
        ux = np.bincount(j, v[:, 0], minlength=nb)[:half] / cnt
        uy = np.bincount(j, v[:, 1], minlength=nb)[:half] / cnt
        jj = np.minimum(j, half - 1)
        dv2 = (v[:, 0] - ux[jj]) ** 2 + (v[:, 1] - uy[jj]) ** 2
        frames["n"].append(cnt / (2 * L * (edges[1] - edges[0])))
        frames["u"].append(ux)
        frames["T"].append(0.5 * np.bincount(j, dv2, minlength=nb)[:half] / cnt)
    for X in ("n", "u", "T"):
        a = np.array(frames[X])
        measured = np.sqrt(np.mean(a.var(axis=0, ddof=1))) / np.max(np.abs(a.mean(axis=0)))
        assert measured == pytest.approx(math.sqrt(model[X][1]), rel=0.10), X


def _times(u_bar=40.0, K=0.003, V=0.004):
    return {X: (K, V * (5 if X == "T" else 1)) for X in QUANTITIES} | {"u_bar": u_bar}


@pytest.mark.parametrize("target", [0.2, 0.05, 0.02, 0.01, 0.005])
def test_choose_meets_the_target_at_the_least_run_length(target):
    t = _times()
    ch = choose(t, target, frame_interval=10.0)
    assert all(e <= target * (1 + 1e-9) for e in ch["errors"].values())
    assert ch["window"] >= MIN_WINDOW_TAU * TAU_MAX * t["u_bar"] - 1e-9
    # one rounding step (10 time units, or a frame) shorter: the target or the window's
    # minimum length is missed, so nothing cheaper meets both
    step = max(ch["frame_interval"], 10.0)
    shorter = window(ch["t_end"] - step, t)
    errs = relative_errors(t, shorter, ch["frame_interval"]) if shorter > 0 else None
    assert (shorter < MIN_WINDOW_TAU * TAU_MAX * t["u_bar"]
            or max(errs.values()) > target)
    # the window holds enough frames for the steady-state test
    assert ch["window"] / ch["frame_interval"] >= 50 - 1e-9


def test_choose_keeps_a_fixed_run_length_and_predicts_its_errors():
    t = _times()
    ch = choose(t, 0.01, 10.0, t_end=900.0, fixed_frames=True)
    assert ch["t_end"] == 900.0 and ch["frame_interval"] == 10.0
    assert ch["errors"] == pytest.approx(relative_errors(t, window(900.0, t), 10.0))
    # a run shorter than the predicted transient has no window: no error is predicted
    short = choose(t, 0.01, 10.0, t_end=100.0, fixed_frames=True)
    assert short["window"] == 0 and all(v is None for v in short["errors"].values())


def test_errors_fall_as_one_over_root_window():
    t = _times()
    a, b = relative_errors(t, 100.0, 2.0), relative_errors(t, 400.0, 2.0)
    for X in QUANTITIES:
        assert a[X] / b[X] == pytest.approx(2.0)


def test_reached_errors_of_known_profiles():
    from analysis.coarse import Profiles

    y = np.linspace(-9.5, 9.5, 20)
    one = np.ones_like(y)
    p = Profiles(y=y, n=2 * one, u=np.linspace(1, 4, 20), T=one, n_err=0.02 * one,
                 u_err=0.1 * one, T_err=0.05 * one, grid="bins", t_window=(0.0, 100.0),
                 steady=True, frames=10)
    series = {"flow_rate": {"mean": 50.0, "err": 1.0}, "u_center": {"mean": 4.0, "err": None}}
    got = achieved(p, 20.0, series)
    assert got == pytest.approx({"Q": 0.02, "u0": None, "n": 0.01, "u": 0.025, "T": 0.05})


@pytest.fixture
def scene_json(cli, tmp_path):
    sc = tmp_path / "scene.json"
    assert cli("scene", "--r", 0.9, "--f", 0.6, "--N", 400, "--L-over-H", 1.25,
               "--out", sc).returncode == 0
    return sc


def test_settings_command_and_run_settings_flag(cli, tmp_path, scene_json):
    sc = scene_json
    out = tmp_path / "settings.json"
    p = cli("settings", sc, "--engine", "edmd", "--t-end", 600, "--frame-interval", 10,
            "--target", 0.02, "--out", out)
    assert p.returncode == 0, p.stderr
    d = json.loads(out.read_text())
    assert set(d) >= {"engine", "scene", "t_end", "frame_interval", "errors", "window",
                      "transient", "target", "chosen", "why"}
    assert set(d["errors"]) == set(QUANTITIES)
    assert max(d["errors"].values()) <= 0.02 * (1 + 1e-9)
    assert d["chosen"] == ["edmd.t_end", "edmd.sample_interval"]
    # the scene file the run reads takes the chosen length and frames
    y = tmp_path / "scene.yaml"
    q = cli("edmd", "make-scene", "--r", 0.9, "--f", 0.6, "--N", 400, "--L-over-H", 1.25,
            "--t-end", 600, "--sample-interval", 10, "--seed", 1, "--tc", 1e-4,
            "--run-settings", out, "--out", y)
    assert q.returncode == 0, q.stderr
    import yaml

    scene = yaml.safe_load(y.read_text())
    assert scene["t_end"] == d["t_end"] and scene["sample_interval"] == d["frame_interval"]
    # fixed: the configured run length kept, its errors predicted
    fx = tmp_path / "fixed.json"
    assert cli("settings", sc, "--engine", "edmd", "--t-end", 600, "--frame-interval", 10,
               "--target", 0.02, "--fixed-t-end", "--fixed-frames", "--out", fx).returncode == 0
    f = json.loads(fx.read_text())
    assert f["t_end"] == 600 and f["frame_interval"] == 10 and f["chosen"] == []
    # another engine's file, and a damaged value, are one-line refusals naming the file
    r = cli("lammps", "input", sc, "--run-settings", out, "-o", tmp_path / "in.lmp")
    assert r.returncode == 2 and "not 'lammps'" in r.stderr and str(out) in r.stderr
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(d | {"t_end": -5}))
    r = cli("edmd", "make-scene", "--r", 0.9, "--f", 0.6, "--N", 400, "--L-over-H", 1.25,
            "--t-end", 600, "--sample-interval", 10, "--seed", 1, "--tc", 1e-4,
            "--run-settings", bad, "--out", tmp_path / "b.yaml")
    assert r.returncode == 2 and "t_end" in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "b.yaml").exists()


@pytest.mark.slow
def test_plan_predicts_errors_and_chooses_run_lengths(cli, tmp_path):
    from conftest import REPO

    p = cli("plan", REPO / "config.yaml", "--json")
    d = json.loads(p.stdout)
    for row in d["scenes"]:
        assert set(row["edmd"]["error"]) == set(QUANTITIES)
        assert row["edmd"]["settings"]["t_end"] == 600.0  # configured, no target
    # the plug scene's EDMD run: every error predicted, below 5 % at t_end = 600
    plug = [r for r in d["scenes"] if r["scene"]["f"] == 0.6][0]["edmd"]["error"]
    assert all(0 < v < 0.05 for v in plug.values())
    cfg = tmp_path / "t.yaml"
    cfg.write_text("accuracy:\n  target: 0.01\n  fixed: [lammps.t_end, lammps.dump_interval]\n")
    q = cli("plan", cfg, "--json")
    assert q.returncode == 0, q.stderr
    e = json.loads(q.stdout)
    for row, base in zip(e["scenes"], d["scenes"], strict=True):
        st = row["edmd"]["settings"]
        assert st["chosen"] and max(row["edmd"]["error"].values()) <= 0.01 * (1 + 1e-9)
        # a longer run costs more: the steady rate's collisions over its length, less the
        # random start's deficit, paid once (analysis.plan.collisions_by)
        from analysis.plan import collisions_by, count_state, mean_velocity
        from plugflow.scene import Scene

        ub = mean_velocity(count_state(Scene(**row["scene"]), "auto"))  # the count's state
        assert row["edmd"]["collisions"] / base["edmd"]["collisions"] == pytest.approx(
            collisions_by(1.0, st["t_end"], ub) / collisions_by(1.0, 600.0, ub), rel=1e-9)
        assert row["edmd"]["collisions"] / base["edmd"]["collisions"] > st["t_end"] / 600.0
        if "lammps" in row:
            # its run length and frames fixed; the stiffness still chosen, and said short of
            # a 1 % target (the stiffest measured overlap is 2.7 % off the hard disks)
            ls = row["lammps"]["settings"]
            assert ls["t_end"] == 200.0 and ls["chosen"] == ["lammps.overlap"]
            assert ls["overlap"] == 0.01 and "does not meet" in ls["why"]


@pytest.mark.parametrize("target, expect", [(0.5, 0.08), (0.4, 0.04), (0.2, 0.02),
                                            (0.1, 0.01), (0.06, 0.01), (0.05, 0.01),
                                            (0.01, 0.01)])
def test_lammps_stiffness_is_the_softest_within_half_the_target(target, expect):
    # the systematic error is 2.7 x the peak overlap (10.8 % at 0.04 on the default plug
    # scene); half the target is left to the statistical error; below 5.4 % nothing
    # measured qualifies and the stiffest measured is taken, said as short of the target
    from analysis.errors import lammps_overlap

    ov, why = lammps_overlap(target)
    assert ov == expect
    assert ("does not meet" in why) == (target < 0.054)


def test_lammps_run_settings_carry_the_stiffness(cli, tmp_path, scene_json):
    sc = scene_json
    out = tmp_path / "settings.json"
    p = cli("settings", sc, "--engine", "lammps", "--t-end", 200, "--frame-interval", 10,
            "--overlap", 0.02, "--target", 0.4, "--out", out)
    assert p.returncode == 0, p.stderr
    d = json.loads(out.read_text())
    assert d["overlap"] == 0.04 and "lammps.overlap" in d["chosen"]
    # the input written from them has the softer springs and the chosen run length: LAMMPS'
    # k_n scales as 1 / overlap^2 at fixed v_ref
    inputs = {}
    for name, extra in (("soft", ["--run-settings", out]), ("stiff", [])):
        q = cli("lammps", "input", sc, "--t-end", 200, "--overlap", 0.02, *extra,
                "-o", tmp_path / f"{name}.lmp")
        assert q.returncode == 0, q.stderr
        inputs[name] = (tmp_path / f"{name}.lmp").read_text()
    import re

    kn = {k: float(re.search(r"pair_coeff\s+1 1 hooke (\S+)", v).group(1))
          for k, v in inputs.items()}
    assert kn["stiff"] / kn["soft"] == pytest.approx(4.0, rel=1e-6)
    f = cli("settings", sc, "--engine", "edmd", "--t-end", 200, "--frame-interval", 10,
            "--overlap", 0.02, "--out", tmp_path / "e.json")
    assert f.returncode == 2 and "LAMMPS settings" in f.stderr


def test_difference_from_a_reference_run():
    # LAMMPS against the EDMD of the same scene, in the measures of the reached errors: a
    # profile 3 % above everywhere differs by 3 % of the maximum; Q by its relative offset
    from analysis.coarse import Profiles
    from analysis.errors import difference

    y = np.linspace(-9.5, 9.5, 20)
    one = np.ones_like(y)
    u = np.linspace(1, 4, 20)

    def prof(scale):
        return Profiles(y=y, n=2 * one, u=u * scale, T=one, n_err=0.02 * one, u_err=0.1 * one,
                        T_err=0.05 * one, grid="bins", t_window=(0.0, 100.0), steady=True,
                        frames=10)

    d = difference(prof(1.03), prof(1.0), 20.0, (103.0, 4.12), (100.0, 4.0))
    assert d == pytest.approx({"Q": 0.03, "u0": 0.03, "n": 0.0, "T": 0.0,
                               "u": 0.03 * np.sqrt(np.mean(u ** 2)) / 4.0})


def test_a_scene_outside_the_measured_range_is_said():
    # the plan and settings say where the model was not measured (docs/errors.md: f 0.3-0.7,
    # N 600-3000, r 0.8-0.95); a scene inside says nothing
    from analysis.errors import outside_range
    from plugflow.scene import Scene

    assert outside_range(Scene(0.9, 0.6, 1155, 1.25)) == []
    got = outside_range(Scene(0.9, 0.2, 400, 1.25))
    assert len(got) == 2 and "dilute" in got[0] and "N = 400" in got[1]


def test_a_closed_pipe_is_no_error(tmp_path):
    # `plugflow plan ... | head`: the reader closes the pipe before the plan is written (here
    # a reader that reads nothing, so that the pipe is closed for certain); quiet, exit 141
    import subprocess
    import sys
    from pathlib import Path

    from conftest import REPO

    exe = Path(sys.executable).with_name("plugflow")
    p = subprocess.run(f"'{exe}' plan '{REPO / 'config.yaml'}' | true; "
                       "echo ${PIPESTATUS[0]}", shell=True, executable="/bin/bash",
                       capture_output=True, text=True, timeout=300)
    assert p.stdout.strip() == "141" and "error" not in p.stderr, (p.stdout, p.stderr)
