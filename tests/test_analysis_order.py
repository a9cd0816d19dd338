"""Bond-orientational order (analysis/order.py): exact on a lattice, low in a dilute gas, and
the equilibrium boxes on the known side of hard-disk melting."""

import math

import numpy as np

from analysis.order import boxes, psi6_local


def test_triangular_lattice_has_perfect_order_and_a_gas_has_little():
    # a triangular lattice of spacing 1.02 d in a periodic box that fits it exactly: every
    # disk has six neighbours at 60 degrees, |psi_6| = 1 to round-off; the global order too
    nx, ny, a = 20, 20, 1.02
    L, H = nx * a, ny * a * math.sqrt(3) / 2
    pos = np.array([[(i + 0.5 * (j % 2)) * a, j * a * math.sqrt(3) / 2 - H / 2]
                    for j in range(ny) for i in range(nx)])
    p6 = psi6_local(pos, L, H, periodic_y=True)
    np.testing.assert_allclose(np.abs(p6), 1.0, atol=1e-12)
    assert abs(p6.mean()) > 1 - 1e-12
    # random points at area fraction 0.2 (overlaps allowed: only the bond angles matter): the
    # global order of 2000 random phases is ~1/sqrt(2000 * neighbours), far below 0.1
    rng = np.random.default_rng(0)
    Lg = math.sqrt(2000 * math.pi / 4 / 0.2)
    g = psi6_local(rng.uniform(-Lg / 2, Lg / 2, (2000, 2)), Lg, Lg, periodic_y=True)
    assert abs(g.mean()) < 0.1


def test_equilibrium_boxes_either_side_of_melting():
    # elastic hard disks: liquid below area fraction 0.700, solid above 0.716 (Bernard and
    # Krauth 2011). 1000 disks after 40 time units: the liquid at 0.60 has lost the lattice
    # start's global order (< 0.15; measured 0.04 with 2000 disks), the solid at 0.76 keeps
    # it (> 0.7; measured 0.80-0.90 at 0.74-0.78)
    b = boxes([0.60, 0.76], N=1000, duration=40.0, samples=5)
    assert b["global_psi6"][0] < 0.15
    assert b["global_psi6"][1] > 0.7
    assert b["psi6"][1] > b["psi6"][0]
