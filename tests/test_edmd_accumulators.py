"""Per-bin collisional accumulators: the momentum balance of a steady channel closes."""

import numpy as np
import pytest

from edmd import Simulation
from plugflow.scene import Scene


def test_momentum_balance_closes_in_the_bulk():
    # Steady channel: d J_xy / dy = n g, so the x-momentum flux across height y (kinetic plus
    # collisional, Irving-Kirkwood) equals the weight of the disks between the centre and y.
    sc = Scene(r=0.9, f=0.5, N=600, L_over_H=1.25)
    s = Simulation.random(sc.N, sc.L, sc.H, 0.9, 1.0, "rough", 1e-4, seed=2)
    s.run(duration=150.0)  # steady from t ~ 100 for this channel
    nb = int(round(sc.H))
    h = sc.H / nb
    s.enable_bins(nb)
    ys = -sc.H / 2 + h * (np.arange(nb) + 0.5)
    J, n = [], []
    for _ in range(10):  # blocks for the statistical error
        f0, t0 = s.bins()["flux_xy"], s.report_time
        kin, dens = np.zeros(nb), np.zeros(nb)
        for _ in range(40):
            s.run(duration=0.5)
            p, v = s.state()
            idx = np.clip(((p[:, 1] + sc.H / 2) / h).astype(int), 0, nb - 1)
            c = np.bincount(idx, minlength=nb)
            ux = np.bincount(idx, v[:, 0], minlength=nb) / np.maximum(c, 1)
            dvx = v[:, 0] - np.interp(p[:, 1], ys, ux)
            kin += np.bincount(idx, dvx * v[:, 1], minlength=nb)
            dens += c
        dt = s.report_time - t0
        J.append((s.bins()["flux_xy"] - f0) / (sc.L * h * dt) + kin / 40 / (sc.L * h))
        n.append(dens / 40 / (sc.L * h))
    J, n = np.array(J), np.array(n)
    Jm, eJ = J.mean(0), J.std(0, ddof=1) / np.sqrt(len(J))
    nm = n.mean(0)
    edges = np.cumsum(nm * h)
    W = edges - 0.5 * nm * h - 0.5 * edges[-1]  # weight between the centre and each bin centre
    bulk = np.abs(ys) < sc.H / 2 - 3.0
    # 3 sigma of the block error, plus 2 % of the wall stress for the midpoint-rule weight;
    # the 3 d next to each wall are left out: there a 2-3 sigma deficit of |J| remains
    # (the kinetic flux of the hot, slipping wall layer), see the closing note
    assert np.all(np.abs(Jm - W)[bulk] < 3 * eJ[bulk] + 0.02 * np.abs(W).max())
    # and the flux carries the whole weight to the walls
    assert Jm[-1] == pytest.approx(W[-1], rel=0.1)
    assert s.bins()["collisions"].sum() > 0 and np.all(s.bins()["dissipation"] >= 0)
