"""The plug's crystal frame by frame (docs/fig4.md): one crystal of one orientation, or grains.

Per frame, psi_6 of every disk (analysis.order.psi6_local); the crystalline disks are those with
|psi_6| > 0.7 (a dense liquid has 0.3-0.4, a crystal near 1). Printed: the fraction of all
disks that are crystalline (and, with ``--core``, inside it), their global order |<psi_6>|
(1 for one crystal of one orientation, small for many grains), the crystal's orientation
arg(<psi_6>)/6 in degrees (0: close-packed rows along the flow, x), and the spread of that
orientation between the 16 columns along x that hold crystalline disks (the rms of each
column's angle about the mean; grains of other orientations raise it). ``--core W``: only the
disks with |y| < W (the plug, while it is straight; the dense fluid next to it has crystalline
patches too).

    .venv/bin/python docs/scripts/plug_grains.py traj.h5 --every 50
    .venv/bin/python docs/scripts/plug_grains.py a.h5 b.h5 --label A --label B --core 10 \
        --plot grains.png       # the S amplitude (wave_history.py), order and orientation
"""

import argparse
import json
import math

import numpy as np
from wave_history import history, labels_for  # docs/scripts, beside this script

from analysis.order import psi6_local
from analysis.trajectory import open_trajectory

CRYSTAL = 0.7  # |psi_6| of a crystalline disk (analysis/order.py: liquid 0.3-0.4)


def grains(pos, L, H, ncol=16, core=None):
    psi = psi6_local(pos, L, H)
    c = np.abs(psi) > CRYSTAL
    if core is not None:  # only the disks within ``core`` of the centre line y = 0
        c &= np.abs(pos[:, 1]) < core
    out = {"crystalline": float(c.mean())}
    if not c.any():
        return dict(out, order=0.0, angle=float("nan"), spread=float("nan"))
    pc = psi[c]
    g = pc.mean()
    out["order"] = float(abs(g))
    out["angle"] = float(math.degrees(np.angle(g)) / 6)
    col = np.floor((pos[c, 0] % L) / L * ncol).astype(int)
    # each column's orientation relative to the mean's: the phase of its mean psi_6 over g's
    rel = [np.angle(pc[col == j].mean() / g) / 6 for j in range(ncol) if np.any(col == j)]
    out["spread"] = float(math.degrees(math.sqrt(np.mean(np.square(rel)))))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("trajectory", nargs="+")
    ap.add_argument("--every", type=float, default=50.0, help="time between frames analysed")
    ap.add_argument("--core", type=float,
                    help="only disks with |y| below this (d): the plug of a straight channel")
    ap.add_argument("--label", action="append", help="one per trajectory, for the plot")
    ap.add_argument("--plot")
    ap.add_argument("--json")
    a = ap.parse_args()
    labels = labels_for(a.trajectory, a.label)
    out = {}
    for path in a.trajectory:
        traj = open_trajectory(path)
        rows, last = [], -math.inf
        for t, pos, _ in traj.frames():
            if t < last + a.every - 1e-9:
                continue
            last = t
            r = dict(grains(pos, traj.L, traj.H, core=a.core), t=float(t))
            rows.append(r)
            print(f"{path}  t {t:7.1f}  crystalline {r['crystalline']:.3f}  order "
                  f"{r['order']:.3f}  orientation {r['angle']:+6.1f} deg  spread "
                  f"{r['spread']:5.1f} deg")
        out[path] = rows
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(out, fh, indent=1)
    if a.plot:
        plot(a.trajectory, labels, out, a.plot)


def plot(paths, labels, out, png):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(3, 1, figsize=(6.4, 7.0), sharex=True, constrained_layout=True)
    for path, label in zip(paths, labels, strict=True):
        t, a1, _, _ = history(path)
        (line,) = ax[0].semilogy(t, a1, lw=0.9, label=label)
        rows = out[path]
        tt = [r["t"] for r in rows]
        ax[1].plot(tt, [r["order"] for r in rows], "o-", ms=3, lw=0.8, color=line.get_color())
        # the orientation is defined modulo 60 degrees: folded into [0, 30], 0 = rows along x
        ax[2].plot(tt, [abs(r["angle"]) for r in rows], "o-", ms=3, lw=0.8,
                   color=line.get_color())
    ax[0].set_ylabel("S amplitude (k = 1) / d")
    ax[0].legend(fontsize=8)
    ax[1].set_ylabel(r"plug order $|\langle\psi_6\rangle|$")
    ax[1].set_ylim(0, 1.02)
    ax[2].set_ylabel("crystal orientation / deg\n(0: rows along the flow)")
    ax[2].set_ylim(-1, 31)
    ax[2].set_xlabel(r"$t\ (d/g)^{1/2}$")
    fig.savefig(png, dpi=120)


if __name__ == "__main__":
    main()
