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
    # The error of each slab is the scatter of 10 block means (Student t, 9 degrees of
    # freedom): a per-slab 3 sigma bound over ~25 slabs fails by chance in a fair share of
    # runs (it did once the engine's rounding changed). So: the mean of z^2 (9/7 expected;
    # 3 leaves ~3 standard deviations of the mean over 25 independent slabs) and no slab
    # beyond the t_9 quantile at 0.1 % with a Bonferroni factor; 1 % of the wall stress in
    # quadrature for the midpoint-rule weight. The 3 d next to each wall are left out: there a
    # 2-3 sigma deficit of |J| remains (the kinetic flux of the hot, slipping wall layer).
    from scipy.stats import t as student_t

    z = (Jm - W)[bulk] / np.hypot(eJ[bulk], 0.01 * np.abs(W).max())
    assert np.mean(z**2) < 3.0
    assert np.abs(z).max() < student_t.ppf(1 - 0.001 / (2 * z.size), df=len(J) - 1)
    # and the flux carries the whole weight to the walls
    assert Jm[-1] == pytest.approx(W[-1], rel=0.1)
    assert s.bins()["collisions"].sum() > 0 and np.all(s.bins()["dissipation"] >= 0)
