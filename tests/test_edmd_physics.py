"""Physics validation of the event-driven engine (MODEL.md section 6)."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from edmd import EDMDError, Simulation
from plugflow.scene import Scene


def periodic_box(N, nu, r=1.0, seed=3, equilibrate=20.0):
    L = math.sqrt(N * math.pi / 4 / nu)
    s = Simulation.random(N, L, L, 1.0, 0.0, "periodic", 0.0, seed=seed)
    s.run(duration=equilibrate)  # melt the initial lattice (elastic)
    if r == 1.0:
        return s
    pos, vel = s.state()
    return Simulation(pos, vel, L, L, r, 0.0, "periodic", 0.0)


def test_energy_and_momentum_conserved_elastic():
    s = periodic_box(500, 0.4)
    e0, p0 = s.kinetic_energy(), s.momentum()
    s.run_collisions(200_000)
    # each collision is exact up to a few ulps: relative drift ~ sqrt(collisions) * 1e-16
    assert s.kinetic_energy() / e0 - 1 == pytest.approx(0, abs=1e-12)
    np.testing.assert_allclose(s.momentum(), p0, atol=1e-10)
    assert s.min_gap() > -1e-10


def test_momentum_conserved_inelastic():
    s = periodic_box(500, 0.4, r=0.8)
    p0 = s.momentum()
    s.run_collisions(100_000)
    np.testing.assert_allclose(s.momentum(), p0, atol=1e-10)  # round-off only
    st = s.stats()
    assert st["dissipated"] > 0


@pytest.mark.parametrize("nu", [0.3, 0.5])
def test_equation_of_state_henderson(nu):
    # Henderson Z = (1 + nu^2/8)/(1 - nu)^2 is within ~0.6 % of exact hard-disk values at
    # nu <= 0.5; the block-averaged statistical error must be < 0.3 % for a 1 % test.
    N = 1000
    s = periodic_box(N, nu)
    zs = []
    for _ in range(8):
        s.reset_stats()
        s.run(duration=40.0)
        T = s.kinetic_energy() / N
        zs.append(1 + s.stats()["virial"] / (2 * 40.0 * N * T))
    Z = np.mean(zs)
    assert np.std(zs, ddof=1) / math.sqrt(len(zs)) < 0.003 * Z
    assert Z == pytest.approx((1 + nu**2 / 8) / (1 - nu) ** 2, rel=0.01)


def test_haff_law():
    # dT/dt = -sqrt(pi)(1 - r^2) n chi T^{3/2} (MODEL.md Gamma0 with G = chi) gives
    # 1/sqrt(T) linear in t with slope sqrt(pi)(1 - r^2) n chi / 2. At nu = 0.05, r = 0.9
    # Enskog is accurate to < 1 % (velocity-distribution corrections ~0.2 %); the fit window
    # (7 collisions per disk) ends before clustering. Tolerance 2 %.
    N, nu, r = 4000, 0.05, 0.9
    s = periodic_box(N, nu, r=r, equilibrate=30.0)
    A = s.L * s.H
    chi = (1 - 7 * nu / 16) / (1 - nu) ** 2
    slope = math.sqrt(math.pi) * (1 - r * r) * (N / A) * chi / 2
    ts, y = [], []
    for _ in range(40):
        s.run(duration=2.0)
        ts.append(s.report_time)
        y.append(1 / math.sqrt(s.kinetic_energy() / N))
    fit, res, *_ = np.polyfit(ts, y, 1, full=True)
    assert fit[0] == pytest.approx(slope, rel=0.02)
    assert math.sqrt(res[0] / len(ts)) < 0.01 * y[-1]  # straight: no clustering yet


def test_head_on_and_oblique_pair_collision_exact():
    r = 0.7
    pos = np.array([[5.0, 5.0], [7.0, 5.0 + 0.6]])
    vel = np.array([[1.0, 0.3], [-1.0, -0.2]])
    s = Simulation(pos, vel, 20.0, 20.0, r, 0.0, "periodic", 0.0)
    s.run(duration=2.0)
    # contact: the relative motion is a straight line; find it and apply the collision rule
    dr, dv = pos[0] - pos[1], vel[0] - vel[1]
    b, c = dr @ dv, dr @ dr - 1
    t = (-b - math.sqrt(b * b - (dv @ dv) * c)) / (dv @ dv)
    n = (dr + dv * t) / np.linalg.norm(dr + dv * t)
    vn = dv @ n
    v0 = vel[0] - 0.5 * (1 + r) * vn * n
    v1 = vel[1] + 0.5 * (1 + r) * vn * n
    got = s.velocities
    np.testing.assert_allclose(got[0], v0, atol=1e-14)
    np.testing.assert_allclose(got[1], v1, atol=1e-14)
    assert s.stats()["pair_collisions"] == 1


def test_rough_wall_disk_collision_under_gravity_exact():
    # one disk falling along +x (g = 1) and drifting towards the upper wall: the contact with
    # a fixed wall disk is the root of a quartic; find it independently and compare
    L, H, g = 10.0, 10.0, 1.0
    x0, y0, vx, vy = 3.3, 3.4, -0.4, 0.9
    s = Simulation(np.array([[x0, y0]]), np.array([[vx, vy]]), L, H, 1.0, g, "rough", 0.0)
    s.run(duration=1.5)
    nw = math.ceil(L)
    sw = L / nw
    best = (math.inf, None)
    for k in range(nw):
        xk = (k + 0.5) * sw

        def f(t, xk=xk):
            return (x0 + vx * t + 0.5 * g * t * t - xk) ** 2 + (y0 + vy * t - H / 2) ** 2 - 1

        ts = np.linspace(0, 1.5, 3001)
        fs = f(ts)
        idx = np.nonzero((fs[:-1] > 0) & (fs[1:] <= 0))[0]
        if len(idx):
            t = brentq(f, ts[idx[0]], ts[idx[0] + 1], xtol=1e-15)
            if t < best[0]:
                best = (t, xk)
    t, xk = best
    assert t < 1.5
    p = np.array([x0 + vx * t + 0.5 * g * t * t, y0 + vy * t])
    v = np.array([vx + g * t, vy])
    n = (p - [xk, H / 2]) / np.linalg.norm(p - [xk, H / 2])
    v = v - 2 * (v @ n) * n
    v_end = v + [g * (1.5 - t), 0]
    np.testing.assert_allclose(s.velocities[0], v_end, atol=1e-9)  # brentq to 1e-15 in t
    assert s.stats()["wall_collisions"] == 1


def test_wall_disk_contact_found_when_the_approach_starts_tangential():
    # A disk 0.0088 d from a wall disk moving exactly at right angles to the line of centres
    # (the linear term of the contact quartic is exactly 0.0 in floating point), gravity
    # bending it in: f(t) = |D(t)|^2 - 1 has a maximum at t = 0 and is concave at the root, so
    # Newton approaches the root from the side where f < 0. This state came out of a Fig. 1
    # channel run (N = 1000, seed 119), which the engine then looped on at t = 0.316 forever:
    # the contact was put at the start of the bracket, the event found the disks apart and
    # changed nothing, and the same contact was predicted again.
    L, H, g = 10.0, 10.0, 1.0
    Dx, Dy = -0.43612706281430036, 0.90962544574724191
    v = np.array([0.17400251654547394, 0.083426872915735334])
    assert Dx * v[0] + Dy * v[1] == 0.0
    x0 = np.array([4.5 + Dx, -H / 2 + Dy])  # wall disk k = 4 of the lower wall: (4.5, -5)
    s = Simulation(x0[None, :], v[None, :], L, H, 1.0, g, "rough", 0.0)
    events = s.run(t_end=0.3, max_events=1000)
    assert events < 1000  # no endless loop of events at one time
    assert s.stats()["wall_collisions"] == 1
    c = [0.25 * g * g, g * v[0], v @ v + g * Dx, 0.0, Dx * Dx + Dy * Dy - 1]
    t = min(r.real for r in np.roots(c) if abs(r.imag) < 1e-12 and r.real > 0)
    p = x0 + v * t + [0.5 * g * t * t, 0.0]
    u = v + [g * t, 0.0]
    n = (p - [4.5, -H / 2]) / np.linalg.norm(p - [4.5, -H / 2])
    u = u - 2 * (u @ n) * n
    # np.roots is accurate to ~1e-13 in t here (a simple root of a well-scaled quartic)
    np.testing.assert_allclose(s.velocities[0], u + [g * (0.3 - t), 0.0], atol=1e-10)


def test_bounce_back_wall_reverses_velocity():
    s = Simulation(np.array([[2.0, 3.0]]), np.array([[0.5, 1.0]]), 10.0, 10.0, 1.0, 0.0,
                   "bounce-back", 0.0)
    s.run(duration=2.0)  # reaches y = 4.5 at t = 1.5
    np.testing.assert_allclose(s.velocities[0], [-0.5, -1.0], atol=1e-15)
    np.testing.assert_allclose(s.positions[0], [2.0 + 0.75 - 0.25, 4.5 - 0.5], atol=1e-13)


def test_gravity_flight_is_parabolic():
    s = Simulation(np.array([[1.0, 0.0]]), np.array([[0.2, 0.0]]), 1000.0, 10.0, 1.0, 1.0,
                   "rough", 0.0)
    s.run(duration=7.0)
    np.testing.assert_allclose(s.positions[0], [1.0 + 0.2 * 7 + 0.5 * 49, 0.0], atol=1e-12)
    np.testing.assert_allclose(s.velocities[0], [7.2, 0.0], atol=1e-14)


def test_deterministic():
    def final(seed):
        s = Simulation.random(300, 25.0, 20.0, 0.9, 1.0, "rough", 1e-4, seed=seed)
        s.run(duration=5.0)
        return s.state()

    a, b, c = final(1), final(1), final(2)
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
    assert not np.array_equal(a[0], c[0])


def test_dense_placement_is_fast_and_valid():
    sc = Scene(r=0.9, f=0.75, N=6480, L_over_H=1.25)
    s = Simulation.random(sc.N, sc.L, sc.H, 0.9, 1.0, "rough", 1e-4, seed=1)
    assert s.min_gap() >= 0


def test_bad_input_is_named():
    with pytest.raises(EDMDError, match="overlapping"):
        Simulation(np.array([[1.0, 0.0], [1.5, 0.0]]), np.zeros((2, 2)), 10.0, 10.0, 1.0)
    with pytest.raises(EDMDError, match="do not fit"):
        Simulation.random(500, 10.0, 10.0, 1.0)
    with pytest.raises(EDMDError, match="walls"):
        Simulation(np.array([[1.0, 0.0]]), np.zeros((1, 2)), 10.0, 10.0, 1.0, walls="soft")


@pytest.mark.slow
def test_no_overlap_after_1e7_collisions_dense_with_gravity():
    # f = 0.7, r = 0.9, gravity on, TC guard 1e-4: overlaps may only be round-off (1e-9 d)
    sc = Scene(r=0.9, f=0.7, N=1155, L_over_H=1.25)
    s = Simulation.random(sc.N, sc.L, sc.H, 0.9, 1.0, "rough", 1e-4, seed=5)
    worst = math.inf
    for _ in range(10):
        s.run_collisions(1_000_000)
        worst = min(worst, s.min_gap())
    assert s.stats()["pair_collisions"] >= 1e7
    assert worst > -1e-9
    # deepest a disk can sit: in the pocket between two wall disks at spacing sw <= 1
    sw = sc.L / math.ceil(sc.L)
    assert np.all(np.abs(s.positions[:, 1]) <= sc.H / 2 - math.sqrt(1 - sw * sw / 4) + 1e-9)
