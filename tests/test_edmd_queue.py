"""The EDMD event queue (a ladder queue with lazy deletion) against its definition.

The queue must hand out events in exactly the order a binary heap over (event time, disk
index) would: the trajectory then does not depend on how the queue spreads its keys. The core
checks this itself when asked (`check_event_order`: a scan of all disks at every event), so
these tests run scenes that exercise every path of the queue with the check on: keys spread
over many rungs, a falling event rate, many exactly equal keys, infinite keys, rebuilds.
Exact comparisons, no tolerance: the order is discrete.
"""

import math

import numpy as np

from edmd import Simulation


def checked_run(sim, events):
    sim.check_event_order(True)
    done = sim.run(max_events=events)  # raises EDMDError on an out-of-order event
    assert done == events
    return done


def test_channel_with_gravity_and_rough_walls_pops_in_heap_order():
    s = Simulation.random(400, 24.0, 19.2, 0.9, 1.0, "rough", 1e-4, seed=11)
    checked_run(s, 40_000)
    assert s.stats()["pair_collisions"] > 5_000
    assert s.stats()["cell_crossings"] > 5_000


def test_elastic_box_long_enough_to_refill_the_ladder_many_times():
    N = 1500
    L = math.sqrt(N * math.pi / 4 / 0.4)
    s = Simulation.random(N, L, L, 1.0, 0.0, "periodic", 0.0, seed=12)
    checked_run(s, 60_000)  # 40 events per disk: Top is respread into rung 0 many times


def test_cooling_gas_falling_event_rate():
    # r = 0.5: the temperature, hence the event rate, falls by orders of magnitude, so the
    # ladder's bucket widths made at the start become far too narrow
    N = 800
    L = math.sqrt(N * math.pi / 4 / 0.2)
    s = Simulation.random(N, L, L, 0.5, 0.0, "periodic", 1e-3, seed=13)
    checked_run(s, 40_000)
    assert s.temperature(None) < 0.05


def test_many_equal_keys_are_ordered_by_disk_index():
    # a square lattice moving as a block: every disk crosses a cell edge at exactly the same
    # times, so all keys tie (one bucket of N equal keys that no rung can split)
    n = 20
    a = 1.5
    L = n * a
    g = (np.arange(n) + 0.25) * a
    pos = np.array([(x, y - L / 2) for y in g for x in g])
    vel = np.tile([0.7, 0.0], (len(pos), 1))
    s = Simulation(pos, vel, L, L, 1.0, 0.0, "periodic", 0.0)
    checked_run(s, 5 * len(pos))
    assert s.stats()["pair_collisions"] == 0


def test_disks_at_rest_have_infinite_keys_until_hit():
    # no gravity, most disks at rest: their keys are infinite; a few moving disks hit them
    rng = np.random.default_rng(14)
    N = 600
    L = math.sqrt(N * math.pi / 4 / 0.3)
    s0 = Simulation.random(N, L, L, 1.0, 0.0, "periodic", 0.0, seed=14)
    pos, _ = s0.state()
    vel = np.zeros_like(pos)
    movers = rng.choice(N, size=10, replace=False)
    vel[movers] = rng.standard_normal((10, 2))
    s = Simulation(pos, vel, L, L, 1.0, 0.0, "periodic", 0.0)
    checked_run(s, 20_000)
    assert s.stats()["pair_collisions"] > 1_000


def test_all_keys_infinite_stops_the_run_cleanly():
    pos = np.array([[1.0, 0.0], [3.0, 0.0]])
    s = Simulation(pos, np.zeros_like(pos), 10.0, 10.0, 1.0, 0.0, "periodic", 0.0)
    assert s.run(t_end=5.0) == 0
    assert np.array_equal(s.state()[0], pos)


def test_order_holds_across_a_rebuild():
    s = Simulation.random(300, 20.0, 20.0, 0.95, 1.0, "bounce-back", 1e-4, seed=15)
    checked_run(s, 10_000)
    s.synchronize()  # every event rebuilt, disks renumbered
    checked_run(s, 10_000)


def test_the_callers_disk_order_is_kept():
    # the core stores disks in cell order; the API must give them back in the caller's order
    s = Simulation.random(1200, 40.0, 40.0, 0.9, 1.0, "rough", 1e-4, seed=16)
    pos, vel = s.state()
    t0 = s.time
    again = Simulation(pos, vel, 40.0, 40.0, 0.9, 1.0, "rough", 1e-4, time=t0)
    p2, v2 = again.state()
    assert np.array_equal(p2, pos) and np.array_equal(v2, vel)
    tl = np.linspace(-1.0, -2.0, 1200)
    again.set_last_collision_times(tl)
    assert np.array_equal(again.last_collision_times(), tl)
    # identity survives collisions: one moving disk among disks at rest far apart
    pos = np.array([[5.0, 0.0], [1.0, 0.0], [9.0, 3.0]])
    vel = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 0.0]])
    s = Simulation(pos, vel, 30.0, 30.0, 1.0, 0.0, "periodic", 0.0)
    s.run(t_end=10.0)
    v = s.velocities
    assert np.array_equal(v[1], [0.0, 0.0]) and np.array_equal(v[0], [1.0, 0.0])


def test_a_run_asked_for_k_events_does_k_events():
    # a bucket whose entries were all left behind must not look like an empty queue (in small
    # systems left-behind entries are dropped as they move, so a bucket can empty out)
    s = Simulation.random(900, 30.0, 30.0, 0.9, 1.0, "rough", 1e-4, seed=3)
    for _ in range(4):
        assert s.run(max_events=50_000) == 50_000
