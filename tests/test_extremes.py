"""Extreme scenes (the speed-accuracy study's list): each ends in a result or a clear,
specific error; none hangs or produces NaN silently. What happens is written beside each."""

import math

import numpy as np
import pytest

from edmd import Simulation
from hydro import border_point, solve
from plugflow.scene import Scene, SceneError


@pytest.mark.parametrize("r", [0.999, 0.5])
def test_hydro_restitution_extremes(r):
    # r = 0.999 at H = 40: R = 6.4, nearly elastic, one phase with T uniform to 7.5 %;
    # r = 0.5: R = 2513 at f = 0.5, far above R_c = 380: a plug (or no_solution beyond the
    # branch end, which then says so)
    sc = Scene(r=r, f=0.5, N=1155, L_over_H=1.25)
    hp = sc.hydro()
    states = solve(hp["R"], hp["f"])
    assert states and all(s.status in ("converged", "no_solution") for s in states)
    for s in states:
        if s.converged:
            assert np.all(np.isfinite(s.n)) and np.all(np.isfinite(s.tau))
    if r == 0.999:
        [s] = states
        assert s.phases == 1 and np.ptp(s.tau) / s.tau.mean() < 0.1
    else:
        assert states[-1].phases == 2


@pytest.mark.slow
def test_hydro_around_the_border_and_far_above():
    R_c = border_point(0.3).R
    below = solve(0.99 * R_c, 0.3)
    above = solve(1.01 * R_c, 0.3)
    assert [s.phases for s in below] == [1]
    assert [s.phases for s in above] == [2] and above[0].plug_width < 0.05
    # R = 1e5 at f = 0.1 (R_c = 26219): a plug of finite width
    [far] = solve(1e5, 0.1)
    assert far.converged and far.phases == 2 and 0 < far.plug_width < 0.5


@pytest.mark.parametrize("N, f, L_over_H", [(200, 0.5, 1.25), (600, 0.05, 1.25)])
def test_edmd_small_and_dilute_channels_run(N, f, L_over_H):
    # N = 200 gives H = 16.6 d; f = 0.05 with 600 disks gives H = 91 d, a dilute gas
    sc = Scene(r=0.9, f=f, N=N, L_over_H=L_over_H)
    s = Simulation.random(N, sc.L, sc.H, 0.9, 1.0, "rough", 1e-4, seed=1)
    s.run(duration=20.0)
    assert s.min_gap() > -1e-9 and np.all(np.isfinite(s.velocities))
    assert s.velocities[:, 0].mean() > 0  # gravity drives the flow


def test_edmd_wide_channel_h300():
    # H = 300 d (65 000 disks): placement and a short run; the run to steady state is hours
    sc = Scene(r=0.95, f=0.5, N=65000, L_over_H=1.25)
    assert sc.H == pytest.approx(300, rel=0.01)
    s = Simulation.random(sc.N, sc.L, sc.H, 0.95, 1.0, "rough", 1e-4, seed=1)
    s.run_collisions(200_000)
    assert s.min_gap() > -1e-9


def test_too_narrow_channel_is_refused():
    # H/d = 8 is the smallest channel accepted; below that a named error
    with pytest.raises(SceneError, match="too small to form a channel"):
        Scene(r=0.9, f=0.5, N=30, L_over_H=1.25)
    assert Scene(r=0.9, f=0.5, N=300, L_over_H=1.25).H > 8


def test_densest_flowing_f():
    # f = 0.75 (area fraction 0.68) still places and flows; f = 0.99 does not fit
    sc = Scene(r=0.9, f=0.75, N=1155, L_over_H=1.25)
    s = Simulation.random(sc.N, sc.L, sc.H, 0.9, 1.0, "rough", 1e-4, seed=1)
    s.run(duration=5.0)
    assert s.min_gap() > -1e-9
    from edmd import EDMDError

    dense = Scene(r=0.9, f=0.99, N=1155, L_over_H=1.25)
    with pytest.raises(EDMDError, match="do not fit"):
        Simulation.random(dense.N, dense.L, dense.H, 0.9, 1.0, "rough", 1e-4, seed=1)
    assert math.isfinite(dense.R)
