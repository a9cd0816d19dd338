r"""Bond-orientational order of the disks: across the channel, and in equilibrium boxes.

psi_6 of disk j: the mean of exp(6 i theta_jk) over its neighbours k within 1.35 d (theta: the
bond angle); |psi_6| = 1 on a perfect triangular lattice, ~0.3-0.4 in a dense liquid. Two
measures:

* local order, the mean of |psi_6| over the disks of a slab (or of a box);
* global order of a region, |<psi_6>| averaged over the frames: 1 for one crystal of one
  orientation, small for a liquid or a polycrystal.

The seed's question: is the plug's crystalline order a consequence of its density (n_eta lies
near the hard-disk melting density, area fractions 0.700-0.716 between liquid and solid,
Bernard and Krauth, PRL 107, 155704, 2011) or of the inelasticity? The test: the channel's
slabs, at each local area fraction, against elastic hard disks in equilibrium at the same
area fraction (:func:`boxes`). The same local order at the same density says density; more
order in the plug than in equilibrium at equal density says the flow (inelastic cooling,
shear) orders it further.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial import cKDTree

CUTOFF = 1.35  # d: first neighbour shell of a dense disk packing (first minimum of g(r))


def psi6_local(pos, L: float, H: float, periodic_y: bool = False, cutoff: float = CUTOFF):
    """Complex psi_6 of every disk (neighbours within ``cutoff``; x periodic, y periodic
    only for boxes); disks without neighbours get 0."""
    box = [L, H + 10.0] if not periodic_y else [L, H]
    pts = np.array(pos, dtype=float)
    pts[:, 0] %= L
    pts[:, 1] += 0.5 * H + (5.0 if not periodic_y else 0.0)
    if periodic_y:
        pts[:, 1] %= H
    tree = cKDTree(pts, boxsize=box)
    pairs = tree.query_pairs(cutoff, output_type="ndarray")
    d = pts[pairs[:, 1]] - pts[pairs[:, 0]]
    d[:, 0] -= L * np.round(d[:, 0] / L)
    if periodic_y:
        d[:, 1] -= H * np.round(d[:, 1] / H)
    z = np.exp(6j * np.arctan2(d[:, 1], d[:, 0]))
    acc = np.zeros(len(pts), complex)
    cnt = np.zeros(len(pts))
    np.add.at(acc, pairs[:, 0], z)
    np.add.at(acc, pairs[:, 1], z)  # the reversed bond has the same 6-fold phase
    np.add.at(cnt, pairs[:, 0], 1)
    np.add.at(cnt, pairs[:, 1], 1)
    return acc / np.maximum(cnt, 1)


def channel_profile(traj, t_start: float, bin_width: float = 2.0, blocks: int = 8) -> dict:
    """Per slab across the channel: mean |psi_6| and area fraction, with block errors; and
    the global order |<psi_6>| of the central slabs whose area fraction exceeds 0.71 (the
    plug), frame-averaged, with its block error."""
    H, L = traj.H, traj.L
    nb = max(2, int(round(H / bin_width)))
    edges = np.linspace(-H / 2, H / 2, nb + 1)
    first = int((traj.times < t_start - 1e-9).sum())
    frames = list(traj.frames(start=first))
    area = (H / nb) * L
    psi_f, nu_f, plug_f = [], [], []
    for _, pos, _ in frames:
        p6 = psi6_local(pos, L, H)
        ib = np.clip(np.searchsorted(edges, pos[:, 1]) - 1, 0, nb - 1)
        cnt = np.bincount(ib, minlength=nb).astype(float)
        psi_f.append(np.bincount(ib, np.abs(p6), minlength=nb) / np.maximum(cnt, 1))
        nu = cnt * (math.pi / 4) / area
        nu_f.append(nu)
        # the plug: the contiguous run of slabs around the centre above 0.71
        c = nb // 2
        lo = hi = c
        while lo > 0 and nu[lo - 1] >= 0.71:
            lo -= 1
        while hi < nb - 1 and nu[hi + 1] >= 0.71:
            hi += 1
        sel = (ib >= lo) & (ib <= hi) if nu[c] >= 0.71 else np.zeros(len(ib), bool)
        plug_f.append(abs(p6[sel].mean()) if np.count_nonzero(sel) > 20 else np.nan)

    def mean_err(a):
        import warnings

        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN columns: no plug
        a = np.asarray(a, dtype=float)
        bl = np.array([np.nanmean(b, axis=0) for b in np.array_split(a, min(blocks, len(a)))])
        k = len(bl)
        return np.nanmean(a, axis=0), (np.nanstd(bl, axis=0, ddof=1) / math.sqrt(k)
                                       if k > 1 else np.full(bl.shape[1:], np.nan))

    psi, psi_err = mean_err(psi_f)
    nu, nu_err = mean_err(nu_f)
    g, g_err = mean_err(np.array(plug_f)[:, None])
    return {"y": 0.5 * (edges[1:] + edges[:-1]), "psi6": psi, "psi6_err": psi_err,
            "area_fraction": nu, "area_fraction_err": nu_err,
            "plug_global_psi6": float(g[0]), "plug_global_psi6_err": float(g_err[0]),
            "frames": len(frames), "t_window": [float(frames[0][0]), float(frames[-1][0])]}


def boxes(area_fractions, N: int = 2000, duration: float = 100.0, samples: int = 20,
          seed: int = 1) -> dict:
    """Elastic hard disks in periodic square boxes: mean |psi_6| and global |<psi_6>| after
    ``duration`` of equilibration, averaged over ``samples`` frames one time unit apart.

    The start is the engine's: random sites of a lattice, so dense boxes start ordered; at
    area fractions where the liquid is stable they melt within the equilibration (tested
    below 0.70 by the local order falling to the liquid's)."""
    from edmd import Simulation

    out = {"area_fraction": [], "psi6": [], "psi6_err": [], "global_psi6": [],
           "global_psi6_err": [], "N": N, "duration": duration}
    for nu in area_fractions:
        L = math.sqrt(N * math.pi / 4 / nu)
        s = Simulation.random(N, L, L, 1.0, 0.0, "periodic", 0.0, seed=seed)
        s.run(duration=duration)
        loc, glob = [], []
        for _ in range(samples):
            s.run(duration=1.0)
            pos, _ = s.state()
            p6 = psi6_local(pos, L, L, periodic_y=True)
            loc.append(np.abs(p6).mean())
            glob.append(abs(p6.mean()))
        out["area_fraction"].append(float(nu))
        out["psi6"].append(float(np.mean(loc)))
        out["psi6_err"].append(float(np.std(loc, ddof=1) / math.sqrt(samples)))
        out["global_psi6"].append(float(np.mean(glob)))
        out["global_psi6_err"].append(float(np.std(glob, ddof=1) / math.sqrt(samples)))
    return out


def plot(channels: list, box: dict | None, path) -> None:
    """|psi_6| against the local area fraction: channel slabs (one colour per run) and boxes."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axs = plt.subplots(1, 2, figsize=(11, 4.2))
    for i, (label, c) in enumerate(channels):
        col = f"C{i}"
        axs[0].errorbar(c["y"], c["psi6"], yerr=c["psi6_err"], fmt="-o", ms=3, color=col,
                        label=label)
        inner = np.abs(np.asarray(c["y"])) < 0.5 * (c["y"][-1] - c["y"][0]) - 3.0
        axs[1].errorbar(np.asarray(c["area_fraction"])[inner], np.asarray(c["psi6"])[inner],
                        xerr=np.asarray(c["area_fraction_err"])[inner],
                        yerr=np.asarray(c["psi6_err"])[inner], fmt="o", ms=3, color=col,
                        label=label)
    if box is not None:
        axs[1].errorbar(box["area_fraction"], box["psi6"], yerr=box["psi6_err"], fmt="s-",
                        ms=6, color="k", mfc="white", label="elastic hard disks, equilibrium")
    for x in (0.700, 0.716):
        axs[1].axvline(x, color="0.6", ls=":", lw=1)
    axs[0].set_xlabel("$y/d$")
    axs[0].set_ylabel(r"mean $|\psi_6|$ of the slab")
    axs[1].set_xlabel("local area fraction")
    axs[1].set_ylabel(r"mean $|\psi_6|$")
    axs[1].set_xlim(0.3, 0.9)
    axs[0].legend(fontsize=7)
    axs[1].legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
