"""The frame-by-frame wave test (analysis/waves.py) on synthetic channels of known amplitude:
its false-positive rate on flat channels, the smallest amplitude it detects, the wave speed."""

import math

import numpy as np
import pytest

from analysis.waves import THRESHOLD, wave_test

L, H, N, FRAMES = 100.0, 40.0, 4000, 40


def synthetic(rng, sinuous=0.0, varicose=0.0, k=1, speed=0.5):
    """Disks uniform in the channel; the centre line shifted by ``sinuous`` sin(k (x - c t))
    (S-shaped), or the central band thickened and thinned by the factor
    1 + ``varicose`` cos(k (x - c t)) (varicose)."""
    frames = []
    for t in range(FRAMES):
        x = rng.uniform(0, L, N)
        y = rng.uniform(-H / 2, H / 2, N)
        phase = 2 * math.pi * k * (x - speed * t) / L
        if varicose:
            y = y * (1 + varicose * np.cos(phase))
        y = np.clip(y + sinuous * np.sin(phase), -H / 2, H / 2)
        frames.append((float(t), np.column_stack([x, y])))
    return frames


def test_flat_channels_give_no_wave():
    # 200 flat channels: the strongest of the 8 long modes over the noise floor. Each mode's
    # power averaged over 40 frames scatters by ~1/sqrt(40) about the floor; a ratio of 8 is
    # then out of reach (measured: the largest ratio over the 200 channels below is 1.65, the
    # 95th percentile 1.5)
    rng = np.random.default_rng(1)
    ratios = [max(wave_test(synthetic(rng), L, H)["sinuous"]["power_ratios"][:8])
              for _ in range(200)]
    assert max(ratios) < 0.5 * THRESHOLD
    flagged = sum(r > THRESHOLD for r in ratios)
    assert flagged == 0


@pytest.mark.parametrize("amp, found", [(0.5, False), (2.0, True)])
def test_detection_limit_of_an_s_shaped_wave(amp, found):
    # noise floor per mode: var(y)/N = (H^2/12)/N = 0.033 d^2; a wave of amplitude A puts
    # (A/2)^2 in its mode, so the ratio is 1 + 7.5 A^2 / d^2: A = 0.5 d gives ~2.9 (below 8),
    # A = 2 d ~31; detection needs A > 1.0 d here (it scales as sqrt(H^2 / N))
    rng = np.random.default_rng(2)
    res = [wave_test(synthetic(rng, sinuous=amp), L, H)["sinuous"] for _ in range(20)]
    assert all(r["detected"] == found for r in res)
    if found:
        assert all(r["k"] == 1 for r in res)
        # the amplitude from the power, within 10 % (the clip at the walls and the noise)
        assert np.median([r["amplitude"] for r in res]) == pytest.approx(amp, rel=0.1)


def test_varicose_wave_and_its_speed():
    rng = np.random.default_rng(3)
    r = wave_test(synthetic(rng, varicose=0.2, k=2, speed=-0.8), L, H)
    assert r["varicose"]["detected"] and r["varicose"]["k"] == 2
    # the phase drifts 2 pi k c / L = 0.1 rad per frame; the mode's noise (relative ~0.1 of
    # its amplitude) scatters each phase by ~0.1-0.2 rad, so the fitted slope over 40 frames
    # is good to ~3 %: 10 % (measured: -0.77)
    assert r["varicose"]["speed"] == pytest.approx(-0.8, rel=0.1)
    assert not r["sinuous"]["detected"]  # a varicose wave does not move the centre line


def test_a_wave_carried_faster_than_the_frames_resolve_is_not_given_a_speed():
    """A wave travelling one wavelength plus 0.5 d per frame makes the same phase steps as one
    at 0.5 d per frame: the steps alone report the alias. Given the flow's fastest speed U
    (here 120 d per frame, above the wave's 100.5), 2 U dt > L: no speed is reported; with
    U = 1 (a slow flow, which cannot carry the fast wave) the slow speed is the only one."""
    rng = np.random.default_rng(4)
    fast = synthetic(rng, sinuous=2.0, speed=L + 0.5)
    alias = wave_test(fast, L, H)["sinuous"]
    assert alias["speed_resolved"] and alias["speed"] == pytest.approx(0.5, rel=0.1)
    r = wave_test(fast, L, H, max_speed=L + 20.0)["sinuous"]
    assert r["detected"] and r["speed_resolved"] is False and r["speed"] is None
    slow = wave_test(synthetic(rng, sinuous=2.0, speed=0.5), L, H, max_speed=1.0)["sinuous"]
    assert slow["speed_resolved"] and slow["speed"] == pytest.approx(0.5, rel=0.1)


def test_the_column_record_between_frames_resolves_what_the_frames_alias(tmp_path):
    """The EDMD's column record (plugflow.columns, every 0.1 here) against frames every 1 of
    the same channel: a wave carried at 0.8 L per time unit turns its phase by 5.0 rad per
    frame, which no frame series tells from its aliases (given U = L, 2 U dt > L); the record
    turns it by 0.5 rad per sample, under the test's pi/4, and gives the speed."""
    from analysis.waves import record_series, series_test
    from plugflow.columns import NCOL, column_sums

    rng = np.random.default_rng(5)
    c, dt = 0.8 * L, 0.1
    times = dt * np.arange(1, 201)
    sums, positions = [], []
    for t in times:
        x = rng.uniform(0, L, N)
        y = np.clip(rng.uniform(-H / 2, H / 2, N) + 2.0 * np.sin(2 * math.pi * (x - c * t) / L),
                    -H / 2, H / 2)
        positions.append(np.column_stack([x, y]))
        sums.append(column_sums(positions[-1], L, H))
    record = (times,) + tuple(np.array([s[i] for s in sums]) for i in range(3))
    assert record[1].shape == (200, NCOL)
    every = slice(9, None, 10)  # the samples at t = 1, 2, ...: the frames
    frames = series_test(record_series(tuple(a[every] for a in record)), L, max_speed=L)
    assert frames["sinuous"]["detected"] and frames["sinuous"]["speed"] is None
    fine = series_test(record_series(record), L, max_speed=L)
    assert fine["interval"] == pytest.approx(dt) and fine["ncol"] == 32
    # the phase slope over 200 samples of a mode ~30 times its noise: good to ~1 %; 5 %
    assert fine["sinuous"]["speed_resolved"]
    assert fine["sinuous"]["speed"] == pytest.approx(c, rel=0.05)
    # the kymograph of frames and record, with the speed's line (it draws, and says where)
    from analysis.waves import kymograph

    out = tmp_path / "k.png"
    kymograph([(t, positions[j]) for j, t in enumerate(times) if j % 10 == 9], L, H, out,
              series=record_series(record, 64), speed=fine["sinuous"]["speed"])
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_summary_states_a_resolved_speed_only():
    from analysis.summary import _wave

    w = {"power_ratio": 2040.0, "k": 1, "amplitude": 10.6, "detected": True, "speed": 89.2,
         "speed_resolved": True}
    assert (_wave({"waves": {"sinuous": w}})
            == "2.04e+03 (k = 1, amplitude 11 d, speed 89.2 (gd)^1/2)")
    alias = w | {"speed": None, "speed_resolved": False}
    assert _wave({"waves": {"sinuous": alias}}) == "2.04e+03 (k = 1, amplitude 11 d)"
    assert _wave({"waves": {"sinuous": w | {"detected": False}}}) == "2.04e+03 (none)"
