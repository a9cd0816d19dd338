"""Homogeneous periodic boxes: Z and G measured without walls, gravity or shear.

The second, independent measurement of the closures (``plugflow edmd box``; the pipeline's
rule ``edmd_box``), read by ``plugflow closures --box-file`` and ``plugflow closure-fit
--box-file``. The JSON file holds lists ``area_fraction``, ``n`` (relative to close packing),
``Z``, ``G``, ``G_err`` and the scalars ``r``, ``N``.
"""

from __future__ import annotations

import math

import numpy as np

from .sim import Simulation


def box_measurements(area_fractions, N: int = 1000, r: float = 0.9, seed: int = 1,
                     equilibrate: float = 20.0, collisions: int = 200_000,
                     energy_loss: float = 0.02, steps: int = 10) -> dict:
    """Z and G in homogeneous periodic boxes, the second, independent measurement.

    Z: elastic box, virial pressure, ``collisions`` pair collisions after ``equilibrate``.
    G: the same state with restitution r, cooled in ``steps`` steps that each lose
    ``energy_loss`` of the kinetic energy (short enough that T barely changes within a step;
    all of them together end long before clustering); per step Gamma = energy dissipated per
    area and time over Gamma0 at the step's mean temperature; G is the mean over the steps,
    ``G_err`` its standard error.
    """
    out = {"area_fraction": [], "n": [], "Z": [], "G": [], "G_err": [], "r": r, "N": N}
    for nu in area_fractions:
        L = math.sqrt(N * math.pi / 4 / nu)
        s = Simulation.random(N, L, L, 1.0, 0.0, "periodic", 0.0, seed=seed)
        s.run(duration=equilibrate)
        s.reset_stats()
        t0 = s.report_time
        s.run_collisions(collisions)
        s.synchronize(s.time)
        T = s.kinetic_energy() / N
        Z = 1 + s.stats()["virial"] / (2 * (s.report_time - t0) * N * T)
        pos, vel = s.state()
        c = Simulation(pos, vel, L, L, r, 0.0, "periodic", 0.0, time=s.report_time)
        n_num = N / (L * L)
        Gs = []
        for _ in range(steps if r < 1 else 0):  # elastic disks do not cool: no G
            c.reset_stats()
            e0, t1 = c.kinetic_energy(), c.report_time
            while c.kinetic_energy() > (1 - energy_loss) * e0:
                c.run_collisions(max(200, N // 10))
            c.synchronize(c.time)
            e1, dt = c.kinetic_energy(), c.report_time - t1
            gam = c.stats()["dissipated"] / (L * L * dt)
            T_mid = 0.5 * (e0 + e1) / N
            Gs.append(gam / (math.sqrt(math.pi) * (1 - r * r) * n_num**2 * T_mid**1.5))
        out["area_fraction"].append(nu)
        out["n"].append(nu / (math.pi / (2 * math.sqrt(3))))
        out["Z"].append(Z)
        out["G"].append(float(np.mean(Gs)) if Gs else math.nan)
        out["G_err"].append(float(np.std(Gs, ddof=1) / math.sqrt(len(Gs))) if len(Gs) > 1
                            else math.nan)
    return out
