r"""Wall boundary conditions of the steady hydrodynamics (MODEL.md section 2a).

Two conditions, each exact or derived for one wall model of the scenes:

* ``no-slip``: u = 0 and no heat flux, T' = 0. Exact on average for the ``bounce-back`` wall
  (v -> -v conserves every disk's energy and leaves no mean velocity at the wall).
* ``kinetic``: the conditions of a wall of fixed, elastic disks (the ``rough`` wall), derived
  as Jenkins and Richman (J. Fluid Mech. 171, 53, 1986) derive theirs for a bumpy wall, from the
  collisions of a locally Maxwellian gas (mean velocity u_s along the wall, temperature T) with
  the wall disks:

  - energy: the wall disks are fixed and elastic, so a wall collision changes no disk's energy
    and the total energy flux through the wall vanishes. With the mean flow's work this gives
    kappa T' = -u_s eta u' at the wall: the slip work u_s |sigma_xy| enters the fluid as heat.
    Scaled (solver variables, wall at y = +1/2 with m = int_0^y n the shear stress)::

        q(1/2) = v_s m(1/2) / 4                       q = sqrt(tau) F_k tau'

  - momentum: a flowing disk touching a wall disk at angle theta from the wall normal
    (|theta| <= theta_max, sin theta_max = spacing / (2 d): the flowing disk cannot go deeper
    than the gap between two neighbouring wall disks) receives an impulse along the line of
    centres k = (sin theta, cos theta). Averaged over a Maxwellian and over theta (contacts
    uniform in theta, as Jenkins and Richman assume), the ratio of the tangential to the normal
    force on the wall is a function of s = u_s / sqrt(T) alone::

        S/N = Phi(s) = int sin(t) J(s sin t) dt / int cos(t) J(s sin t) dt,   |t| <= theta_max
        J(mu) = (1 + mu^2) Phi_N(mu) + mu phi_N(mu)      (= <w^2; w > 0> of a unit Gaussian
                                                          of mean mu)

    S is the weight the wall carries (the shear stress at the wall, m(1/2) in units of
    n_max g H) and N the normal stress, which the y-momentum balance makes equal to the
    pressure P = Pi / eps. So the slip condition is Phi(v_s / sqrt(tau_s)) Pi = eps m(1/2):
    the only place eps enters the steady problem (the wall's roughness is a length, d, which
    the eps-free scaling of the bulk equations does not have).

  Phi is odd, linear for small slip, Phi(s) = sqrt(2/pi) (theta_max - sin(2 theta_max)/2)
  / sin(theta_max) s (0.1446 s for touching wall disks), and saturates at
  Phi(inf) = int_0^tm sin^3 / int_0^tm cos sin^2 (0.4115 for touching disks): a wall of
  touching elastic disks cannot hold a shear stress above 0.41 times the pressure, and a
  flow that would need more has no steady state.

A frictionless flat wall (LAMMPS ``wall/gran`` with no tangential force) transmits no shear
stress at all (Phi = 0): the weight of the disks is never balanced, the flow accelerates without
end and no steady state exists. :func:`for_scene` refuses it with that reason.

Example
-------
>>> w = kinetic(eps=0.01)
>>> round(float(w.friction(1e-6) / 1e-6), 4), round(float(w.friction(1e6)), 4)
(0.1446, 0.4115)
>>> round(float(w.slip_for(0.1446 * 0.5)), 3)  # near-linear for small slip
0.508
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.special import ndtr

from plugflow.walls import WALLS

#: How the hydro stage chooses the conditions (config ``hydro.boundary``)
BOUNDARY_CHOICES = ("auto", "no-slip", "kinetic")
#: Wall models whose conditions ``auto`` knows (from the table of wall models)
AUTO = {name: w.hydro for name, w in WALLS.items() if w.hydro}

_GL_X, _GL_W = np.polynomial.legendre.leggauss(32)


class WallError(ValueError):
    """A boundary condition that does not exist for the scene's wall."""


def _J(mu):
    """<w^2 ; w > 0> for w ~ Normal(mu, 1)."""
    return (1.0 + mu * mu) * ndtr(mu) + mu * np.exp(-0.5 * mu * mu) / math.sqrt(2 * math.pi)


@dataclass(frozen=True)
class Wall:
    """Boundary conditions at y = +-1/2 of the scaled problem.

    ``kind`` is ``"no-slip"`` or ``"kinetic"``; a kinetic wall needs ``eps`` (the scene's
    Knudsen parameter, MODEL.md section 2) and ``theta_max`` (from the wall-disk spacing).
    """

    kind: str = "no-slip"
    eps: float = float("nan")
    theta_max: float = math.pi / 6

    def __post_init__(self):
        if self.kind not in ("no-slip", "kinetic"):
            raise WallError(f"boundary = {self.kind!r}: expected one of no-slip, kinetic")
        if self.kind == "kinetic":
            if not (math.isfinite(self.eps) and self.eps > 0):
                raise WallError(f"kinetic wall conditions need eps > 0 (got {self.eps})")
            if not (0.0 < self.theta_max <= math.pi / 2):
                raise WallError(f"theta_max = {self.theta_max} is outside (0, pi/2]")

    # the wall's friction law --------------------------------------------------------------
    def friction(self, s):
        """S/N as a function of the slip s = u_s / sqrt(T) (vectorised; 0 for no-slip)."""
        s = np.asarray(s, dtype=float)
        if self.kind == "no-slip":
            return np.zeros_like(s)
        t = self.theta_max * _GL_X
        mu = s[..., None] * np.sin(t)
        Jv = _J(mu)
        return (np.sum(_GL_W * np.sin(t) * Jv, axis=-1)
                / np.sum(_GL_W * np.cos(t) * Jv, axis=-1))

    @property
    def max_friction(self) -> float:
        """The largest S/N the wall holds (infinite slip); 0 for a frictionless wall."""
        if self.kind == "no-slip":
            return math.inf
        tm = self.theta_max
        return ((2.0 / 3.0 - math.cos(tm) + math.cos(tm) ** 3 / 3.0)
                / (math.sin(tm) ** 3 / 3.0))

    def slip_for(self, ratio: float) -> float:
        """The slip s with friction(s) = ratio (S/N), by bisection; inf above max_friction."""
        if self.kind == "no-slip":
            return 0.0
        if ratio >= self.max_friction:
            return math.inf
        lo, hi = 0.0, 1.0
        while float(self.friction(hi)) < ratio:
            hi *= 2.0
        for _ in range(80):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if float(self.friction(mid)) < ratio else (lo, mid)
        return 0.5 * (lo + hi)

    # the solver's two wall residuals -----------------------------------------------------
    def residuals(self, tau, q, m, v, Pi):
        """Residuals at the wall y = +1/2 (eps-free variables; m = shear stress there).

        no-slip: (q, v); kinetic: (q - v m / 4, Phi(v / sqrt(tau)) Pi - eps m).
        """
        if self.kind == "no-slip":
            return q, v
        s = v / math.sqrt(max(float(tau), 1e-300))
        return q - 0.25 * v * m, float(self.friction(s)) * Pi - self.eps * m

    def scaled(self, lam: float) -> Wall:
        """The same wall with eps -> lam eps (lam = 0 is no-slip: the continuation start)."""
        if self.kind == "no-slip" or lam == 1.0:
            return self
        if lam == 0.0:
            return NO_SLIP
        return Wall("kinetic", self.eps * lam, self.theta_max)

    def describe(self) -> dict:
        out = {"boundary": self.kind}
        if self.kind == "kinetic":
            out.update(boundary_eps=self.eps, boundary_theta_max=self.theta_max,
                       boundary_max_friction=self.max_friction)
        return out


NO_SLIP = Wall("no-slip")


def kinetic(eps: float, spacing: float = 1.0) -> Wall:
    """Kinetic conditions of a wall of fixed disks of diameter d = 1 at this centre spacing."""
    if not (0.0 < spacing <= 2.0):
        raise WallError(f"wall-disk spacing {spacing} is outside (0, 2] d")
    return Wall("kinetic", eps, math.asin(0.5 * spacing))


def rough_wall_spacing(L: float) -> float:
    """Centre spacing of the rough wall's disks in a channel of length L: L / ceil(L) <= d."""
    return L / math.ceil(L - 1e-9)


def for_scene(walls: str, boundary: str, eps: float, L: float | None = None) -> Wall:
    """The conditions for one scene's wall model: ``boundary`` is auto, no-slip or kinetic.

    ``auto`` takes no-slip for bounce-back walls and kinetic for rough walls; a flat
    frictionless wall has no steady state (module docstring) and is refused.
    """
    if boundary not in BOUNDARY_CHOICES:
        raise WallError(f"boundary = {boundary!r}: expected one of {', '.join(BOUNDARY_CHOICES)}")
    if walls == "flat":
        raise WallError("a frictionless flat wall (wall/gran) transmits no shear stress: the "
                        "weight of the disks is never balanced and no steady state exists")
    kind = AUTO.get(walls) if boundary == "auto" else boundary
    if kind is None:
        raise WallError(f"no boundary conditions are known for walls = {walls!r}")
    if kind == "no-slip":
        return NO_SLIP
    return kinetic(eps, rough_wall_spacing(L) if L is not None else 1.0)
