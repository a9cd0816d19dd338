"""Soft-disk ("hard-ish") contact parameters, MODEL.md section 7.

Frictionless linear spring-dashpot with restitution e and stiffness k_n, effective mass
m_eff = m/2 for two disks (m for a disk on a fixed wall disk):

    omega0^2 = k_n / m_eff
    gamma_n  = 2 omega0 (-ln e) / sqrt(pi^2 + ln^2 e)
    t_c      = pi / sqrt(omega0^2 - gamma_n^2 / 4)          contact duration
    delta/d  ~ v sqrt(m_eff / k_n) / d                       peak overlap at normal speed v

The accuracy knob is the peak overlap at a reference speed: k_n = m_eff (v_ref / delta)^2.
The hard-disk limit is k_n -> infinity at fixed e, at a cost growing as sqrt(k_n) (dt ~ t_c).

>>> c = Contact.from_overlap(restitution=0.9, overlap=0.01, v_ref=1.0)
>>> round(c.k_n), round(c.t_c, 6)
(5000, 0.031434)
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Contact:
    restitution: float
    k_n: float
    m_eff: float = 0.5

    def __post_init__(self):
        if not (0 < self.restitution <= 1):
            raise ValueError(f"restitution {self.restitution} is outside (0, 1]")
        if not self.k_n > 0:
            raise ValueError(f"stiffness k_n = {self.k_n} must be positive")

    @classmethod
    def from_overlap(cls, restitution: float, overlap: float, v_ref: float, m_eff=0.5):
        if not (0 < overlap < 0.5):
            raise ValueError(f"overlap {overlap} (in d) must be in (0, 0.5)")
        if not v_ref > 0:
            raise ValueError(f"reference speed {v_ref} must be positive")
        return cls(restitution, m_eff * (v_ref / overlap) ** 2, m_eff)

    @property
    def omega0(self) -> float:
        return math.sqrt(self.k_n / self.m_eff)

    @property
    def gamma_n(self) -> float:
        le = math.log(self.restitution)
        return 2 * self.omega0 * (-le) / math.sqrt(math.pi**2 + le**2)

    @property
    def t_c(self) -> float:
        return math.pi / math.sqrt(self.omega0**2 - self.gamma_n**2 / 4)

    def overlap_at(self, v: float) -> float:
        """Peak overlap (in d) of a head-on contact at normal speed v (undamped estimate)."""
        return v * math.sqrt(self.m_eff / self.k_n)

    def timestep(self, dt_factor: float = 50.0) -> float:
        return self.t_c / dt_factor
