"""The contact-time roots of the EDMD core (edmd_cubic_roots, edmd_quartic_first_root: the
very functions the engine calls) against independent methods: numpy's companion-matrix
eigenvalues for the cubic, and dense sampling plus Brent's method (scipy) on the quartic
f(t) = |D + v t + g t^2 e_x / 2|^2 - 1 of a disk falling past a fixed wall disk."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from edmd._core import lib


def cubic(a, b, c):
    r = np.zeros(3)
    k = lib.edmd_cubic_roots(float(a), float(b), float(c), r)
    return list(r[:k])


def from_roots(*roots):
    """(a, b, c) of the monic cubic with these roots."""
    p = np.poly(roots)
    return p[1], p[2], p[3]


@pytest.mark.parametrize("roots", [(1.0, 2.0, 3.0), (-5.0, 0.1, 7.0), (-1e-3, 1.0, 1e3),
                                   (-2.5, -2.4, 40.0), (0.0, 0.5, -0.5)])
def test_three_simple_roots(roots):
    got = cubic(*from_roots(*roots))
    ref = np.sort(np.roots(np.poly(roots)).real)
    assert len(got) == 3
    # simple roots after two Newton steps: to round-off of the coefficients, which np.poly
    # rounds at ~1e-16 of the largest (up to 1e6 here); 1e-10 of the largest root is that
    # with margin
    scale = max(1.0, max(abs(x) for x in roots))
    assert np.allclose(got, ref, rtol=0, atol=1e-10 * scale)


@pytest.mark.parametrize("a, b, c", [(0.0, 1.0, 1.0), (-1.0, 4.0, -4.0), (3.0, 10.0, 5.0)])
def test_one_real_root_and_a_complex_pair(a, b, c):
    ref = [z.real for z in np.roots([1.0, a, b, c]) if abs(z.imag) < 1e-12]
    got = cubic(a, b, c)
    assert len(got) == 1 and len(ref) == 1
    assert got[0] == pytest.approx(ref[0], rel=1e-13, abs=1e-13)  # a simple root, polished


def test_multiple_roots_are_found_to_their_conditioning():
    # a double root is determined only to ~sqrt(eps) and a triple one to ~eps^(1/3): the
    # engine uses these roots as the extrema of the quartic, where a double root of the
    # derivative is an inflection point, so what matters is that the simple root is exact
    got = cubic(*from_roots(1.0, 1.0, 3.0))
    assert min(abs(x - 3.0) for x in got) < 1e-12
    assert all(min(abs(x - 1.0), abs(x - 3.0)) < 1e-6 for x in got)
    got = cubic(*from_roots(2.0, 2.0, 2.0))
    assert len(got) >= 1 and all(abs(x - 2.0) < 1e-4 for x in got)


def quartic(Dx, Dy, vx, vy, g, T):
    return lib.edmd_quartic_first_root(float(Dx), float(Dy), float(vx), float(vy), float(g),
                                       float(T))


def f(t, Dx, Dy, vx, vy, g):
    return (Dx + vx * t + 0.5 * g * t * t) ** 2 + (Dy + vy * t) ** 2 - 1.0


def first_root_by_sampling(Dx, Dy, vx, vy, g, T, samples=200_001):
    t = np.linspace(0.0, T, samples)
    v = f(t, Dx, Dy, vx, vy, g)
    down = np.nonzero((v[:-1] > 0) & (v[1:] <= 0))[0]
    if not len(down):
        return math.inf
    k = down[0]
    if v[k + 1] == 0.0:
        return t[k + 1]
    return brentq(f, t[k], t[k + 1], args=(Dx, Dy, vx, vy, g), xtol=1e-15, rtol=1e-15)


def test_first_contact_with_a_wall_disk_matches_sampling_and_brent():
    # 400 random approaches of a disk falling (g = 1) past a fixed disk: start 1.001-3 d away,
    # speeds up to 5, horizon T = 3. The sampling grid (1.5e-5) resolves every crossing whose
    # dip below 0 lasts longer than that; a shallower graze may be missed by the reference
    # (then the engine's root must still be a real crossing, checked on f itself).
    rng = np.random.default_rng(7)
    found = agree = 0
    for _ in range(400):
        r, phi = rng.uniform(1.001, 3.0), rng.uniform(0, 2 * math.pi)
        Dx, Dy = r * math.cos(phi), r * math.sin(phi)
        vx, vy = rng.uniform(-5, 5, 2)
        T = 3.0
        got = quartic(Dx, Dy, vx, vy, 1.0, T)
        ref = first_root_by_sampling(Dx, Dy, vx, vy, 1.0, T)
        if math.isfinite(ref):
            found += 1
            # the core closes its bracket to 1e-14 (1 + t); 1e-10 leaves room for the
            # reference's own rounding of f near the root
            assert got == pytest.approx(ref, abs=1e-10 * (1 + ref)), (Dx, Dy, vx, vy)
            agree += 1
        elif math.isfinite(got):
            assert f(got, Dx, Dy, vx, vy, 1.0) > 0 >= f(got + 1e-9, Dx, Dy, vx, vy, 1.0)
        # never after the contact: the state at the returned time is not yet overlapping
        if math.isfinite(got):
            assert f(got, Dx, Dy, vx, vy, 1.0) > -1e-12
    assert found > 50 and agree == found  # the sample holds many contacts, all matched


def test_quartic_special_cases():
    # no gravity: a straight line, |D + v t| = 1 solved in closed form
    Dx, Dy, vx, vy = 0.3, -2.0, 0.1, 1.5
    b, v2, c = Dx * vx + Dy * vy, vx * vx + vy * vy, Dx * Dx + Dy * Dy - 1.0
    exact = (-b - math.sqrt(b * b - v2 * c)) / v2
    assert quartic(Dx, Dy, vx, vy, 0.0, 10.0) == pytest.approx(exact, rel=1e-13)
    # beyond the horizon, or moving away: no contact
    assert quartic(Dx, Dy, vx, vy, 0.0, 0.5 * exact) == math.inf
    assert quartic(0.0, -2.0, 0.0, -1.0, 0.0, 10.0) == math.inf
    # overlapping by round-off: collide now if approaching, never if separating
    assert quartic(0.0, -0.999999, 0.0, 1.0, 1.0, 1.0) == 0.0
    assert quartic(0.0, -0.999999, 0.0, -1.0, 0.0, 1.0) == math.inf
    # at rest below a wall disk's side, gravity carries the disk into it along x
    t = quartic(-2.0, 0.5, 0.0, 0.0, 1.0, 10.0)
    assert t == pytest.approx(math.sqrt(2 * (2.0 - math.sqrt(1 - 0.25))), rel=1e-12)
