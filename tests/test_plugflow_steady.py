"""Steady-state detection (plugflow/steady.py): a run whose temperature still climbs is not
steady even if its mean velocity is; stationary noise is not called a drift."""

import math

import numpy as np
import pytest
import yaml

from plugflow.steady import drift, steady_start, steady_state


def _ar1(rng, n, phi=0.6, sigma=1.0):
    x = np.empty(n)
    x[0] = rng.normal(0, sigma)
    for i in range(1, n):
        x[i] = phi * x[i - 1] + rng.normal(0, sigma * np.sqrt(1 - phi * phi))
    return x


def test_stationary_noise_is_rarely_a_drift():
    # 1000 stationary correlated series (AR(1), correlation time ~2 samples, 80 samples) about
    # a mean of 0, so that the 2 % margin is nil and only the error estimate decides. The
    # t-distribution of 6 degrees of freedom puts 2.4 % beyond 3 sigma; measured over 2000
    # series: 3.7 % (neighbouring blocks are slightly correlated). A broken error estimate,
    # the raw samples taken as independent, flags 14 % of the same series; 6 % separates them.
    rng = np.random.default_rng(11)
    t = np.arange(80.0)
    flagged = sum(drift(t, _ar1(rng, 80), 0.0)["drifts"] for _ in range(1000))
    assert flagged / 1000 < 0.06


def test_a_ramp_is_a_drift():
    # T climbing 20 % over the window with the same noise: always found
    rng = np.random.default_rng(12)
    t = np.arange(80.0)
    for _ in range(50):
        x = 10.0 * (1 + 0.2 * t / 80) + _ar1(rng, 80, sigma=0.3)
        assert drift(t, x, 0.0)["drifts"]


def test_steady_state_needs_every_series():
    rng = np.random.default_rng(13)
    t = np.arange(100.0)
    flat = 5.0 + 0.05 * rng.standard_normal(100)
    ramp = 50.0 + 0.5 * t + rng.standard_normal(100)
    _, ok, detail = steady_state(t, {"mean_velocity": flat})
    assert ok
    _, ok, detail = steady_state(t, {"mean_velocity": flat, "temperature": ramp})
    # a ramp from start to end never reaches a level (or, if a late window looks level, it
    # drifts across it): either way not steady
    T = detail["temperature"]
    assert not ok and (not T["reached"] or T["drift"]["drifts"])
    assert not detail["mean_velocity"]["drift"]["drifts"]


def test_densely_sampled_stationary_series_reaches_its_level():
    # LAMMPS' thermo: many samples per correlation time (here 1000 samples, tau ~ 30, mean 0
    # so the 1 % margin is nil). Taken as independent, the block means' tolerance is 3.3
    # times too narrow: 97 % of 400 stationary series measured "never reached" (the old
    # thermo check, which called a steady 680-unit LAMMPS run of the plug scene unsteady).
    # Held to their correlation time: 0 of 400; with the drift test on top 3.5 %. 10 %
    # separates the right tolerance from the wrong one by a wide margin both ways.
    rng = np.random.default_rng(21)
    t = np.arange(1000.0)
    phi = math.exp(-1 / 30)
    series = [_ar1(rng, 1000, phi) for _ in range(100)]
    assert sum(not steady_start(t, x)[1] for x in series) > 50
    assert sum(not steady_start(t, x, correlated=True)[1] for x in series) < 10
    assert sum(not steady_state(t, {"x": x}, correlated=True)[1] for x in series) < 10


def test_correlated_start_still_sees_a_ramp():
    # The correlated tolerance widens with the series' own correlation, which a ramp raises:
    # the drift test must then catch it. A 20 % climb over the run under 3 % noise of the
    # same correlation time: called steady in 9.5 % of 200 series measured (4.5 % with the
    # independent-sample start); one in five would mean the drift test no longer decides.
    rng = np.random.default_rng(22)
    t = np.arange(1000.0)
    phi = math.exp(-1 / 30)
    called = sum(steady_state(t, {"x": 10 * (1 + 0.2 * t / 1000) + _ar1(rng, 1000, phi, 0.3)},
                              correlated=True)[1] for _ in range(100))
    assert called < 20


@pytest.fixture(scope="module")
def heating_run(tmp_path_factory):
    # elastic disks (r = 1) driven by gravity between elastic walls: nothing removes the work
    # gravity does, so the temperature climbs for ever (516 g d at t = 150, from 1)
    from edmd.run import run_scene

    d = tmp_path_factory.mktemp("heat")
    scene = {"N": 300, "f": 0.3, "L_over_H": 1.25, "r": 1.0, "gravity": 1.0, "walls": "rough",
             "t_end": 150.0, "sample_interval": 2.0, "seed": 1, "tc": 1e-4}
    (d / "s.yaml").write_text(yaml.safe_dump(scene))
    run_scene(scene, d / "run.h5", progress=False)
    return d


def test_a_heating_run_is_not_steady(heating_run, cli):
    import json

    d = heating_run
    p = cli("profiles", d / "run.h5", "--out", d / "p.h5", "--json")
    assert p.returncode == 0, p.stderr
    info = json.loads(p.stdout)
    assert info["steady_state_reached"] is False
    assert info["steady_state_detail"]["kinetic_energy"]["drift"]["drifts"]
    q = cli("closures", d / "run.h5", "--out", d / "c.json")
    assert q.returncode == 2 and "steady state" in q.stderr
    assert not (d / "c.json").exists()
    # the pipeline's way: the run is recorded as not steady (a result), and the fit leaves it out
    q = cli("closures", d / "run.h5", "--out", d / "c.json", "--plot", d / "c.png",
            "--if-unsteady", "record")
    assert q.returncode == 0, q.stderr
    rec = json.loads((d / "c.json").read_text())
    assert rec["status"] == "not_steady" and "steady state" in rec["message"]
    assert (d / "c.png").stat().st_size > 1000
    q = cli("closure-fit", d / "c.json", "--out", d / "fit.json")
    assert q.returncode == 2 and "none of the 1 closure measurements" in q.stderr
    assert not (d / "fit.json").exists()


def test_mean_error_of_a_correlated_series():
    # AR(1), x_i = a x_(i-1) + noise: tau_int = 1/2 + a/(1 - a) = 4.5 and the error of the
    # mean sqrt(var 2 tau / n) exactly; the estimate from 20 000 samples within 10 % (its own
    # scatter is ~3 % at this length; the positive-sequence cut biases it by ~2 % low)
    from plugflow.steady import mean_error

    rng = np.random.default_rng(1)
    a, n = 0.8, 20000
    x = np.zeros(n)
    for i in range(1, n):
        x[i] = a * x[i - 1] + rng.standard_normal()
    e = mean_error(x, 1.0)
    true_err = math.sqrt(1 / (1 - a * a)) * math.sqrt(2 * (0.5 + a / (1 - a)) / n)
    assert e["tau"] == pytest.approx(4.5, rel=0.1)
    assert e["err"] == pytest.approx(true_err, rel=0.1)
    # white noise: the naive error; and too short a series has none
    w = mean_error(rng.standard_normal(4000), 2.0)
    assert w["err"] == pytest.approx(1 / math.sqrt(4000), rel=0.1)
    assert mean_error([1.0, 2.0, 3.0], 1.0)["err"] is None
