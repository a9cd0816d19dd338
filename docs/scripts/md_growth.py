"""Growth of the sinuous mode in the EDMD from a flat start (docs/stability.md).

Takes the last frame of a steady EDMD channel (an x-independent flow), puts `copies` of it end
to end (a channel `copies` times longer, the same flat flow), adds a small velocity noise to
break the exact periodicity, runs the EDMD and prints, every `--every` time units, the
amplitude of the centre line's mode j = 1 of the long channel (centre line: mean y of the
disks in each of 32 columns; the same estimator as analysis/waves.py). The log of the
amplitude against time, fitted over a window, is the growth rate to hold against the linear
stability's.

    .venv/bin/python docs/scripts/md_growth.py TRAJ.h5 --copies 2 --t-end 250 --seeds 1 2 3
"""

import argparse
import json
import time

import h5py
import numpy as np

from edmd.sim import Simulation


def centre_line_mode(pos, L, j=1, columns=32):
    col = np.minimum((pos[:, 0] % L) / L * columns, columns - 1).astype(int)
    yc = np.array([pos[col == c, 1].mean() for c in range(columns)])
    x = (np.arange(columns) + 0.5) / columns * L
    return 2.0 * abs(np.mean(yc * np.exp(-2j * np.pi * j * x / L)))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("trajectory")
    ap.add_argument("--copies", type=int, default=2)
    ap.add_argument("--t-end", type=float, default=250.0)
    ap.add_argument("--every", type=float, default=2.0)
    ap.add_argument("--noise", type=float, default=1e-3, help="relative velocity noise")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1])
    ap.add_argument("--json", help="write the series here")
    args = ap.parse_args()
    with h5py.File(args.trajectory, "r") as h5:  # H5MD of plugflow edmd run
        attrs = h5["parameters"].attrs
        L, H = float(attrs["L"]), float(attrs["H"])
        scene = json.loads(attrs["scene"])
        pos = h5["particles/all/position/value"][-1][:, :2] - [0.0, 0.5 * H]  # y_box = y + H/2
        vel = h5["particles/all/velocity/value"][-1][:, :2]
    r, tc = float(scene["r"]), float(scene["tc"])
    n = args.copies
    P = np.concatenate([pos + [i * L, 0.0] for i in range(n)])
    out = {}
    for seed in args.seeds:
        rng = np.random.default_rng(seed)
        V = np.concatenate([vel] * n)
        V = V * (1.0 + args.noise * rng.standard_normal(V.shape))
        sim = Simulation(P, V, n * L, H, r, walls=scene.get("walls", "rough"), tc=tc)
        ts, amp = [], []
        t0 = time.process_time()
        t = 0.0
        while t <= args.t_end + 1e-9:
            sim.run(t_end=t)
            ts.append(t)
            amp.append(centre_line_mode(sim.positions, n * L))
            t += args.every
        out[seed] = {"t": ts, "amplitude": amp, "cpu_seconds": time.process_time() - t0}
        print(f"seed {seed}: " + " ".join(f"{a:.2f}" for a in amp[::5]), flush=True)
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"L": n * L, "H": H, "series": out}, fh)


if __name__ == "__main__":
    main()
