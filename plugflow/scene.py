"""Scene geometry: the one place where (r, f, N, L/H) become lengths and hydro parameters.

Units are those of hard-disk MD: disk diameter d = 1, mass m = 1, gravity g = 1.

Definitions (MODEL.md sections 1 and 2)::

    n_max = 2 / (sqrt(3) d^2)                 hexagonal close packing
    f     = N / (L H n_max)                   mean density relative to close packing
    H     = sqrt(N / (f n_max (L/H))),  L = (L/H) H
    eps   = (sqrt(3) / (4 sqrt(pi))) d / H    Knudsen-like parameter
    R     = (2 pi / 3) (1 - r^2) (H / d)^2    heat-loss parameter

``H`` is the distance between the two wall lines. The hydrodynamics needs the width that the
material actually fills, which depends on the wall model:

* ``rough``: wall disks of diameter d are centred on the wall lines, so half of each wall disk
  sticks into the channel; the flowing disks fill ``H_hydro = H - d``.
* ``bounce-back`` and ``flat``: the wall is the line itself and a disk touches it with its
  surface, so the disks fill ``H_hydro = H``.

:func:`Scene.hydro` returns ``f``, ``R`` and ``eps`` evaluated with ``H_hydro``; this is the
convention used everywhere MD is compared with hydrodynamics.

Example
-------
>>> s = Scene(r=0.95, f=0.5, N=6480, L_over_H=1.25)
>>> round(s.H, 3), round(s.R, 1)
(94.757, 1833.5)
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from .walls import WALLS, wall

N_MAX = 2.0 / math.sqrt(3.0)  # close-packed number density, d = 1
NU_MAX = math.pi / (2.0 * math.sqrt(3.0))  # close-packed area fraction, 0.906900
NU_ETA = 0.71  # area fraction where the shear viscosity diverges (seed, ref. [17])
N_ETA = NU_ETA / NU_MAX  # the same, relative to close packing: 0.782887

WALL_MODELS = tuple(WALLS)  # plugflow/walls.py: the one table of wall models

#: The smallest channel a scene may have, in disk diameters. Below this the "channel" is a
#: few disks wide, there is no room for a fluid layer and a plug, and no hydrodynamics applies.
MIN_WIDTH = 8.0


class SceneError(ValueError):
    """An unphysical or inconsistent scene parameter."""


#: Other reasonable places for the hydrodynamics' walls, as the width each leaves between the
#: wall lines (d subtracted from H), per wall model; their spread is the comparison's systematic
#: error (docs/boundary_conditions.md). The first entry is the primary convention
#: (:func:`filled_width`). From the table of wall models (:data:`plugflow.walls.WALLS`).
WIDTH_CONVENTIONS = {n: dict(w.widths) for n, w in WALLS.items() if w.widths}


def filled_width(H: float, walls: str) -> float:
    """Width the flowing disks fill between wall lines H apart (see the module docstring)."""
    return H - wall(walls).filled_offset


def heat_loss_parameter(r: float, H: float, exact: bool = True) -> float:
    """R = (2 pi/3)(1 - r^2) (H/d)^2; with ``exact=False`` the seed's 1 - r^2 -> 2(1 - r)."""
    loss = (1.0 - r * r) if exact else 2.0 * (1.0 - r)
    return 2.0 * math.pi / 3.0 * loss * H * H


def knudsen_parameter(H: float) -> float:
    """eps = 1 / (2 sqrt(pi) n_max d H) = (sqrt(3) / (4 sqrt(pi))) d / H."""
    return 1.0 / (2.0 * math.sqrt(math.pi) * N_MAX * H)


@dataclass(frozen=True)
class Scene:
    """One point of the sweep.

    Parameters
    ----------
    r : normal restitution coefficient, 0 < r <= 1
    f : mean density relative to close packing, 0 < f < 1
    N : number of flowing disks
    L_over_H : aspect ratio of the periodic channel
    walls : wall model, one of ``rough``, ``bounce-back``, ``flat``, ``periodic``
    """

    r: float
    f: float
    N: int
    L_over_H: float
    walls: str = "rough"

    def __post_init__(self):
        if not (0.0 < self.r <= 1.0):
            raise SceneError(f"restitution r = {self.r} is outside the allowed range (0, 1]")
        if not (0.0 < self.f < 1.0):
            raise SceneError(f"density f = {self.f} is outside the allowed range (0, 1)")
        if int(self.N) != self.N or self.N < 2:
            raise SceneError(f"N = {self.N} must be an integer >= 2")
        if not (self.L_over_H > 0.0):
            raise SceneError(f"L_over_H = {self.L_over_H} must be positive")
        if self.walls not in WALL_MODELS:
            raise SceneError(f"walls = {self.walls!r} is not one of {', '.join(WALL_MODELS)}")
        if self.H < MIN_WIDTH or self.L < MIN_WIDTH:
            raise SceneError(
                f"N = {self.N} is too small to form a channel at f = {self.f}, "
                f"L_over_H = {self.L_over_H}: it gives H = {self.H:.2f} d and L = {self.L:.2f} d, "
                f"both must be at least {MIN_WIDTH:g} d"
            )

    @property
    def H(self) -> float:
        """Distance between the wall lines, in d."""
        return math.sqrt(self.N / (self.f * N_MAX * self.L_over_H))

    @property
    def L(self) -> float:
        """Channel length (periodic, along gravity), in d."""
        return self.L_over_H * self.H

    @property
    def area_fraction(self) -> float:
        """Mean area fraction N (pi d^2 / 4) / (L H) = f nu_max."""
        return self.f * NU_MAX

    @property
    def R(self) -> float:
        return heat_loss_parameter(self.r, self.H)

    @property
    def eps(self) -> float:
        return knudsen_parameter(self.H)

    @property
    def H_hydro(self) -> float:
        """Width filled by the flowing disks (see module docstring), in d."""
        return filled_width(self.H, self.walls)

    def hydro(self, H_hydro: float | None = None) -> dict:
        """(f, R, eps, H) in the wall convention used for comparison with hydrodynamics
        (or with the hydro's walls ``H_hydro`` apart)."""
        Hh = self.H_hydro if H_hydro is None else H_hydro
        return {
            "H": Hh,
            "f": self.N / (self.L * Hh * N_MAX),
            "R": heat_loss_parameter(self.r, Hh),
            "eps": knudsen_parameter(Hh),
        }

    @classmethod
    def from_dict(cls, d: dict) -> Scene:
        """The scene of a ``plugflow scene`` JSON (or any mapping with its five parameters)."""
        return cls(r=d["r"], f=d["f"], N=d["N"], L_over_H=d["L_over_H"],
                   walls=d.get("walls", "rough"))

    def as_dict(self) -> dict:
        """All parameters and derived numbers, JSON-ready."""
        out = asdict(self)
        out.update(
            H=self.H,
            L=self.L,
            area_fraction=self.area_fraction,
            R=self.R,
            eps=self.eps,
            n_max=N_MAX,
            n_eta=N_ETA,
            hydro=self.hydro(),
        )
        conv = WIDTH_CONVENTIONS.get(self.walls)
        if conv:
            out["hydro_conventions"] = {name: self.hydro(self.H - sub)
                                        for name, sub in conv.items()}
        return out
