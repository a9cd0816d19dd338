"""The cells' moving frame (edmd_set_frame): a bookkeeping change that leaves the physics alone.

The cells move along x with the median vx of the disks; positions, velocities, collisions and
the rough wall (fixed in the lab) must come out as with the cells fixed in the lab."""

import numpy as np
import pytest

from edmd import EDMDError, Simulation, load_checkpoint, save_checkpoint
from plugflow.placement import initial_state

L, H = 20.0, 30.0


def drifting_channel(N=400, drift=100.0, seed=5):
    """A rough channel whose disks all move at ``drift`` along x (a plug-like flow)."""
    pos, vel = initial_state(N, L, H, "rough", np.random.default_rng(seed), 1.0, None)
    vel[:, 0] += drift
    return pos, vel


def upper_median(v):
    return np.sort(v)[len(v) // 2]


@pytest.mark.parametrize("N", [399, 400])
def test_frame_velocity_is_the_median_vx(N):
    pos, vel = drifting_channel(N)
    sim = Simulation(pos, vel, L, H, 0.9, 1.0, "rough", 1e-4, frame_interval=10.0)
    assert sim.frame_velocity == upper_median(vel[:, 0])  # exact: a selection, no arithmetic
    assert 99 < sim.frame_velocity < 101


def test_frame_defaults():
    pos, vel = drifting_channel()
    assert Simulation(pos, vel, L, H, 0.9, 1.0, "rough").frame_interval > 0  # channel: on
    assert Simulation(pos, vel, L, H, 0.9, 1.0, "rough", frame_interval=0).frame_velocity == 0
    box = Simulation.random(200, 20.0, 20.0, 1.0, 0.0, "periodic", seed=1)
    assert box.frame_interval == 0 and box.frame_velocity == 0  # boxes: the lab frame
    for bad in (-1.0, float("inf"), float("nan")):
        with pytest.raises(EDMDError, match="frame_interval"):
            Simulation(pos, vel, L, H, 0.9, 1.0, "rough", frame_interval=bad)


def test_same_trajectory_in_the_moving_frame():
    """Cells at rest and cells moving at ~100: the same collisions, the same states to
    round-off, over a stretch with pair and wall-disk collisions (the wall disks are found
    in the lab: a wrong offset would miss or invent wall collisions at once)."""
    pos, vel = drifting_channel()
    a = Simulation(pos, vel, L, H, 0.9, 1.0, "rough", 1e-4, frame_interval=0)
    b = Simulation(pos, vel, L, H, 0.9, 1.0, "rough", 1e-4, frame_interval=10.0)
    assert b.frame_velocity > 99
    a.run(t_end=0.1)
    b.run(t_end=0.1)
    sa, sb = a.stats(), b.stats()
    assert sa["pair_collisions"] == sb["pair_collisions"] > 50
    assert sa["wall_collisions"] == sb["wall_collisions"] > 5
    (pa, va), (pb, vb) = a.state(), b.state()
    dx = pa - pb
    dx[:, 0] = (dx[:, 0] + L / 2) % L - L / 2
    # The two runs round differently (frame positions, the wall quartic's roots converged to
    # ~1e-15 in time): measured 6e-12 in position and 8e-11 in velocity (|v| ~ 100) at
    # t = 0.1, growing by chaos to 7e-5 at t = 0.5. The bounds leave a factor ~100.
    assert np.abs(dx).max() < 1e-9
    assert np.abs(va - vb).max() < 1e-8


def test_frame_chosen_afresh_at_each_multiple_of_the_interval():
    pos, vel = drifting_channel(N=300, drift=20.0)
    sim = Simulation(pos, vel, L, H, 0.9, 1.0, "rough", 1e-4, frame_interval=0.5)
    u0 = sim.frame_velocity
    sim.run(t_end=1.0)  # stops before the first event after t = 1: the frame of t = 0.5
    v1 = sim.state()[1][:, 0]
    sim.run(duration=1e-3)  # the first event after t = 1 makes the frame of t = 1
    assert sim.frame_velocity == upper_median(v1)
    assert sim.frame_velocity != u0  # gravity accelerated the disks by ~1 in between


def test_checkpoint_resume_is_bit_identical_across_frame_changes(tmp_path):
    """A checkpoint between two frame changes; the resumed run is the uninterrupted one."""
    pos, vel = drifting_channel(N=300, drift=20.0)
    a = Simulation(pos, vel, L, H, 0.9, 1.0, "rough", 1e-4, frame_interval=0.5)
    a.run(t_end=0.75)
    save_checkpoint(a, tmp_path / "c.h5")
    b, _ = load_checkpoint(tmp_path / "c.h5")
    assert b.frame_interval == 0.5 and b.frame_velocity == a.frame_velocity
    a.run(t_end=2.3)  # frames of t = 1.0, 1.5, 2.0 on the way
    b.run(t_end=2.3)
    (pa, va), (pb, vb) = a.state(), b.state()
    assert np.array_equal(pa, pb) and np.array_equal(va, vb)
    assert a.stats()["pair_collisions"] > 1000


def test_wall_contact_of_a_disk_at_rest_in_the_moving_frame():
    """A disk at rest in the moving frame passes the fixed wall disks at 100 d per time unit
    and bounces off one as it does with the cells fixed in the lab. (With all disks at one
    velocity the lab-frame run has ten equal event keys and one other: the case that made
    the ladder queue spread Top for ever before the mean's round-off was guarded.)"""
    pos = np.array([[2.0 * k + 0.5, 0.0] for k in range(10)] + [[5.0, -H / 2 + 1.6]])
    vel = np.zeros_like(pos)
    vel[:, 0] = 100.0
    vel[-1, 1] = -1.0  # reaches the wall disks (contact at y = -H/2 + 1) at t ~ 0.6
    runs = [Simulation(pos, vel, L, H, 0.9, 1.0, "rough", 1e-4, frame_interval=fi)
            for fi in (0.0, 10.0)]
    assert runs[1].frame_velocity == 100.0
    for sim in runs:
        sim.run(t_end=1.0)
    (pa, va), (pb, vb) = runs[0].state(), runs[1].state()
    assert runs[0].stats()["wall_collisions"] == runs[1].stats()["wall_collisions"] >= 1
    assert va[-1, 1] > 0  # bounced off the wall
    # (round-off of the quartic's root, see above)
    assert np.abs(va - vb).max() < 1e-8 and np.abs(pa - pb).max() < 1e-9
