"""Initial placement of the disks of a channel or box, shared by the EDMD and LAMMPS inputs.

Pure numpy: a scene's starting state can be made (and LAMMPS inputs written) without the
compiled event-driven engine. Positions are disk centres (d = 1), x in [0, L) periodic, y from
the channel centre.
"""

from __future__ import annotations

import math

import numpy as np

from .walls import wall


class PlacementError(ValueError):
    """The disks cannot be placed as asked (e.g. they do not fit)."""


def accessible_y(H: float, walls: str) -> tuple[float, float]:
    """Range of disk centres: rough walls keep them 1 d from the wall line, flat walls d/2.
    ``walls``: a wall model (its placement in :data:`plugflow.walls.WALLS`)."""
    kind = wall(walls).placement
    if kind == "rough":
        return -0.5 * H + 1.0, 0.5 * H - 1.0
    if kind == "bounce-back":
        return -0.5 * H + 0.5, 0.5 * H - 0.5
    return -0.5 * H, 0.5 * H


def _lattice(L, H, walls, a):
    """Sites of a triangular lattice with nearest distance >= a filling the accessible region."""
    y0, y1 = accessible_y(H, walls)
    nc = int(math.floor(L / a))
    dy = a * math.sqrt(3) / 2
    if wall(walls).placement == "periodic":
        nr = int(math.floor(H / dy))
        nr -= nr % 2  # an even number of rows keeps the shifted pattern periodic
        sy = H / max(nr, 1)
        ys = y0 + sy * (np.arange(nr) + 0.5)
    else:
        nr = int(math.floor((y1 - y0) / dy)) + 1
        sy = (y1 - y0) / (nr - 1) if nr > 1 else 0.0
        ys = y0 + sy * np.arange(nr) if nr > 1 else np.array([0.5 * (y0 + y1)])
    if nc < 1 or nr < 1:
        return np.empty((0, 2))
    sx = L / nc
    cols = np.arange(nc)
    sites = [np.column_stack([(cols + 0.5 * (r % 2)) * sx, np.full(nc, ys[r])])
             for r in range(nr)]
    return np.vstack(sites)


#: the largest plug angle a start takes, in degrees: a triangular lattice repeats itself every
#: 60 degrees, so -30 to 30 are all its orientations (0: rows along x; +-30: rows across x)
MAX_PLUG_ANGLE = 30.0


def _rotated_lattice(L, H, walls, a, angle):
    """Sites of a triangular lattice of spacing a, its rows at ``angle`` degrees to x, filling
    the accessible region of a channel periodic in x (a row through the channel's centre line).

    A rotated lattice is not periodic in L: where it meets its own image across x = 0 (the
    seam), each site nearer than a to a site on the other side is dropped (the one at larger
    x), so every distance, the periodic one across the seam included, is >= a. The seam is
    one line of vacancies, a defect of the start only (the turned plugs of docs/order.md, "The
    plug's crystal turned", were single crystals from t = 30-90 on).
    """
    from scipy.spatial import cKDTree

    y0, y1 = accessible_y(H, walls)
    th = math.radians(angle)
    a1 = a * np.array([math.cos(th), math.sin(th)])
    a2 = a * np.array([math.cos(th + math.pi / 3), math.sin(th + math.pi / 3)])
    m = int(math.ceil(2 * math.hypot(L, y1 - y0) / a)) + 2  # covers the rectangle at any angle
    i, j = np.meshgrid(np.arange(-m, m + 1), np.arange(-m, m + 1), indexing="ij")
    sites = i.reshape(-1, 1) * a1 + j.reshape(-1, 1) * a2 + np.array([0.0, 0.5 * (y0 + y1)])
    sites = sites[(sites[:, 0] >= 0) & (sites[:, 0] < L)
                  & (sites[:, 1] >= y0) & (sites[:, 1] <= y1)]
    # the seam's pairs: periodic in x, the y box wide enough never to wrap
    box = [L, (y1 - y0) + 4 * a]
    tree = cKDTree(np.column_stack([sites[:, 0], sites[:, 1] - y0]), boxsize=box)
    pairs = tree.query_pairs(a * (1 - 1e-9), output_type="ndarray")
    if len(pairs):
        drop = np.where(sites[pairs[:, 0], 0] > sites[pairs[:, 1], 0], pairs[:, 0], pairs[:, 1])
        sites = np.delete(sites, np.unique(drop), axis=0)
    return sites


def random_positions(N, L, H, walls, rng, weight=None, spacing=None, angle=0.0):
    """N non-overlapping disk centres, uniformly random or with density ~ ``weight(x, y)``.

    Random sequential addition jams near area fraction 0.55, so the disks are put on random
    sites of a triangular lattice with the largest spacing a >= 1 that has room for N, each
    jittered inside a disk of radius (a - 1)/2 (which keeps every distance >= 1). This works up
    to the lattice's close packing; the dynamics then melts the lattice. With ``weight`` the
    lattice is nearly close-packed and sites are drawn with probability ~ weight(y): the
    density follows weight(y) only as far as free sites allow, so in dense scenes the start is
    closer to uniform than the profile. ``angle`` (degrees, with ``weight`` in a channel): the
    lattice's rows at that angle to x (:func:`_rotated_lattice`) instead of along it.
    """
    if weight is not None:
        a = spacing or 1.02
    else:
        lo, hi = 1.0, max(L, H)
        for _ in range(60):  # bisect the largest spacing with room for N
            mid = 0.5 * (lo + hi)
            if len(_lattice(L, H, walls, mid)) >= N:
                lo = mid
            else:
                hi = mid
        a = lo * (1 - 1e-9)
    if angle:
        if weight is None or wall(walls).placement == "periodic":
            raise PlacementError("a lattice angle needs a density profile and walls in y")
        sites = _rotated_lattice(L, H, walls, a, angle)
    else:
        sites = _lattice(L, H, walls, a)
    if len(sites) < N:
        raise PlacementError(f"{N} disks do not fit in the channel L = {L:.3f}, H = {H:.3f} "
                        f"({walls} walls): at most {len(sites)} at spacing {a:.3f}")
    p = None
    if weight is not None:
        p = np.maximum(np.asarray(weight(sites[:, 0], sites[:, 1]), dtype=float), 0.0)
        if not np.any(p > 0):
            raise PlacementError("the density profile is zero everywhere")
        p = p / p.sum()
        if np.count_nonzero(p) < N:
            p = 0.9 * p + 0.1 / len(p)
    pick = rng.choice(len(sites), size=N, replace=False, p=p)
    pos = sites[pick].copy()
    jit = 0.5 * (a - 1.0) * (1 - 1e-9)
    if jit > 0:
        rad = jit * np.sqrt(rng.random(N))
        ang = 2 * np.pi * rng.random(N)
        pos[:, 0] += rad * np.cos(ang)
        pos[:, 1] += rad * np.sin(ang)
        y0, y1 = accessible_y(H, walls)
        if walls != "periodic":
            pos[:, 1] = np.clip(pos[:, 1], y0, y1)
    pos[:, 0] %= L
    return pos


def initial_state(N, L, H, walls, rng, temperature=1.0, profile=None, wave_amplitude=0.0,
                  plug_angle=0.0):
    """Positions and velocities for a new run (shared by the EDMD and the LAMMPS inputs).

    Without ``profile``: uniform random placement (:func:`random_positions`) and Maxwell
    velocities at ``temperature`` with zero total momentum. With ``profile`` = (y, n, u, T) in
    MD units: density ~ n(y) (as far as free lattice sites allow), velocities u(y) plus
    sqrt(T(y)) times normal noise. ``wave_amplitude`` A (with a profile): the profile displaced
    across the channel by A sin(2 pi x / L), i.e. n(y - A sin(2 pi x / L)) and so on, an
    S-shaped plug of one wavelength per channel length (the sinuous wave of the seed's Fig. 4);
    beyond the profile's ends its end values hold. ``plug_angle`` (degrees, with a profile,
    at most :data:`MAX_PLUG_ANGLE` either way): the placement's lattice, and so the crystal of
    a dense plug, turned by that angle from rows along x (the seam where it meets its periodic
    image is one grain boundary, :func:`_rotated_lattice`).
    """
    if profile is None:
        pos = random_positions(N, L, H, walls, rng)
        vel = rng.standard_normal((N, 2)) * math.sqrt(temperature)
        return pos, vel - vel.mean(axis=0)
    py, pn, pu, pT = (np.asarray(a, dtype=float) for a in profile)
    if not (math.isfinite(wave_amplitude) and wave_amplitude >= 0):
        raise PlacementError(f"wave amplitude {wave_amplitude} must be finite and >= 0")
    if not (math.isfinite(plug_angle) and abs(plug_angle) <= MAX_PLUG_ANGLE):
        raise PlacementError(f"plug angle {plug_angle} must be between -{MAX_PLUG_ANGLE:g} and "
                             f"{MAX_PLUG_ANGLE:g} degrees (a triangular lattice repeats every 60)")

    def rel(x, y):  # y relative to the (displaced) profile
        return y - wave_amplitude * np.sin(2 * np.pi * x / L) if wave_amplitude else y

    pos = random_positions(N, L, H, walls, rng,
                           weight=lambda x, y: np.interp(rel(x, y), py, pn),
                           angle=plug_angle)
    yr = rel(pos[:, 0], pos[:, 1])
    T = np.maximum(np.interp(yr, py, pT), 1e-12)
    vel = rng.standard_normal((N, 2)) * np.sqrt(T)[:, None]
    vel[:, 0] += np.interp(yr, py, pu)
    return pos, vel
