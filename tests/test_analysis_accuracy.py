"""The speed-accuracy bookkeeping: errors against a reference and the recommendation table."""

import numpy as np
import pytest

from analysis.accuracy import errors, recommendations
from analysis.coarse import Profiles


def profiles(scale_u=1.0, noise=0.0, seed=0):
    rng = np.random.default_rng(seed)
    y = np.linspace(-10, 10, 41)
    n = 0.5 + 0.3 * np.cos(np.pi * y / 20) + noise * rng.standard_normal(41)
    u = scale_u * 10 * (1 - (y / 10) ** 2)
    T = 1 + 0.1 * y**2
    z = np.full(41, 0.01)
    return Profiles(y, n, u, T, z, z, z, "bins=41", (0.0, 1.0), True, 10)


def test_identical_profiles_have_zero_error():
    e = errors(profiles(), profiles(), H_fill=20.0)
    assert e["error"] == 0 and e["flow_rate_relative"] == 0 and e["plug_width_error"] == 0


def test_velocity_error_is_measured():
    e = errors(profiles(scale_u=1.1), profiles(), H_fill=20.0)
    # u is 10 % larger everywhere: its rms error relative to max |u| is the rms of 0.1 u / max u
    ref = profiles()
    expect = np.sqrt(np.mean((0.1 * ref.u) ** 2)) / ref.u.max()
    assert e["u_rms_relative"] == pytest.approx(expect, rel=1e-9)
    assert e["flow_rate_relative"] == pytest.approx(0.1, rel=1e-9)
    assert e["error"] == e["u_rms_relative"]


def test_recommendation_is_cheapest_setting_meeting_target():
    rows = [{"knob": "k", "value": v, "cost": c, "error": err}
            for v, c, err in ((1, 1.0, 0.3), (2, 2.0, 0.08), (3, 4.0, 0.01))]
    table = recommendations(rows)
    line = [ln for ln in table.splitlines() if ln.startswith("| k ")][0]
    cells = [c.strip() for c in line.strip("|").split("|")]
    # targets 0.2, 0.1, 0.05, 0.02, 1e-3, 1e-5: none of these settings reaches the last two
    assert cells[1:] == ["2 (2 s)", "2 (2 s)", "3 (4 s)", "3 (4 s)", "-", "-"]
    rows.append({"knob": "j", "value": 1, "cost": 1.0, "error": 0.5})
    assert "| j | - | - | - | - | - | - |" in recommendations(rows)
