"""The sinuous mode's amplitude frame by frame over a whole run (docs/fig4.md): when the S grows.

Per frame, the plug's centre line y_c(x) in 32 columns (analysis.waves.column_series) and the
amplitude 2 |A_k| of its longest modes k = 1, 2 (d), against the noise level of independent
disks (the median amplitude of the upper half of the modes, frame by frame). Printed as one
row per frame, or as the rms over windows of ``--window`` time units; ``--fit T0 T1``: the
growth rate of the k = 1 amplitude over t = T0-T1 (least squares of its logarithm, with the
standard error of the slope); ``--landau T0 T1``: the local growth rate frame by frame
against the amplitude and its fit to s + c a^2 (whether the growth speeds up as the S grows);
``--plot``: the k = 1 amplitude of every trajectory given.

    .venv/bin/python docs/scripts/wave_history.py traj.h5 --window 50 --fit 130 230
    .venv/bin/python docs/scripts/wave_history.py a.h5 b.h5 --label A --label B --plot g.png
"""

import argparse
import json
import math

import numpy as np

from analysis.trajectory import open_trajectory
from analysis.waves import _modes, column_series


def history(path, ncol: int = 32):
    """(times, k = 1 amplitude, k = 2 amplitude, noise amplitude), lengths in d."""
    traj = open_trajectory(path)
    frames = [(t, pos) for t, pos, _ in traj.frames()]
    times, yc, _ = column_series(frames, traj.L, traj.H, ncol)
    A = np.abs(_modes(yc))
    noise = np.median(A[:, A.shape[1] // 2:], axis=1)
    return times, 2 * A[:, 0], 2 * A[:, 1], 2 * noise


def labels_for(paths, labels):
    """The plot labels of ``paths``: ``labels`` (one per path) or the paths themselves."""
    labels = labels or paths
    if len(labels) != len(paths):
        raise SystemExit("give one --label per trajectory")
    return labels


def growth(t, a, t0, t1):
    """Growth rate of a(t) over [t0, t1] (per time unit) and its standard error."""
    m = (t >= t0) & (t <= t1)
    if m.sum() < 3:
        raise SystemExit(f"fewer than 3 frames in t = {t0}-{t1}")
    (slope, _), cov = np.polyfit(t[m], np.log(a[m]), 1, cov=True)
    return float(slope), float(math.sqrt(cov[0, 0]))


def local_rates(t, a, t0, t1):
    """(amplitude, local growth rate) per frame inside [t0, t1]: the centred difference of
    ln a between the two neighbouring frames, at the frame's own amplitude."""
    la = np.log(a)
    i = np.arange(1, len(t) - 1)
    i = i[(t[i] >= t0) & (t[i] <= t1)]
    return a[i], (la[i + 1] - la[i - 1]) / (t[i + 1] - t[i - 1])


def landau(amp, rate):
    """Fit of the local growth rates (:func:`local_rates`) to s + c a^2 (the cubic Landau
    equation da/dt = s a + c a^3): s, c and their standard errors from the residual scatter
    (c > 0: the growth speeds up with the amplitude, a subcritical onset; c < 0: it
    saturates)."""
    if len(amp) < 4:
        raise SystemExit(f"fewer than 4 frames with a local rate (found {len(amp)})")
    (c, s), cov = np.polyfit(amp ** 2, rate, 1, cov=True)
    return {"s": float(s), "s_err": float(math.sqrt(cov[1, 1])), "c": float(c),
            "c_err": float(math.sqrt(cov[0, 0])), "frames": int(len(amp)),
            "amplitude": [float(amp.min()), float(amp.max())]}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("trajectory", nargs="+")
    ap.add_argument("--label", action="append", help="one per trajectory, for the plot")
    ap.add_argument("--window", type=float, default=0.0,
                    help="rms of the amplitudes over windows of this length (time units)")
    ap.add_argument("--fit", type=float, nargs=2, metavar=("T0", "T1"))
    ap.add_argument("--landau", type=float, nargs=2, metavar=("T0", "T1"),
                    help="local growth rates of k = 1 over t = T0-T1 and their fit to s + c a^2")
    ap.add_argument("--plot")
    ap.add_argument("--line", type=float, nargs=3, action="append", default=[],
                    metavar=("RATE", "T0", "A0"),
                    help="with --plot: draw A0 exp(RATE (t - T0)) over 150 time units (e.g. "
                    "a linear theory's growth rate)")
    ap.add_argument("--json")
    a = ap.parse_args()
    labels = labels_for(a.trajectory, a.label)
    out = {}
    for path, label in zip(a.trajectory, labels, strict=True):
        t, a1, a2, nz = history(path)
        rows = []
        if a.window > 0:
            edges = np.arange(t[0], t[-1] + a.window, a.window)
            for lo, hi in zip(edges[:-1], edges[1:], strict=True):
                m = (t >= lo) & (t < hi)
                if m.any():
                    rows.append({"t": [float(lo), float(hi)],
                                 "k1": float(np.sqrt(np.mean(a1[m] ** 2))),
                                 "k2": float(np.sqrt(np.mean(a2[m] ** 2))),
                                 "noise": float(np.sqrt(np.mean(nz[m] ** 2)))})
        else:
            rows = [{"t": float(x), "k1": float(p), "k2": float(q), "noise": float(z)}
                    for x, p, q, z in zip(t, a1, a2, nz, strict=True)]
        print(f"# {label}")
        for r in rows:
            print(f"t {r['t']}  k=1 {r['k1']:6.2f} d  k=2 {r['k2']:6.2f} d  "
                  f"noise {r['noise']:5.2f} d")
        out[label] = {"rows": rows, "t": t.tolist(), "k1": a1.tolist(),
                      "noise": float(np.mean(nz))}
        if a.fit:
            s, e = growth(t, a1, *a.fit)
            out[label]["growth"] = {"window": a.fit, "rate": s, "err": e}
            print(f"growth of k = 1 over t = {a.fit[0]:g}-{a.fit[1]:g}: {s:+.4f} +- {e:.4f} "
                  "per time unit")
        if a.landau:
            amp, rate = local_rates(t, a1, *a.landau)
            for x, y in zip(amp, rate, strict=True):
                print(f"  amplitude {x:6.2f} d  local rate {y:+.4f} per time unit")
            fit = landau(amp, rate)
            out[label]["landau"] = dict(fit, window=a.landau)
            print(f"local rate = s + c a^2 over t = {a.landau[0]:g}-{a.landau[1]:g} "
                  f"({fit['frames']} frames, a = {fit['amplitude'][0]:.2f}-"
                  f"{fit['amplitude'][1]:.2f} d): s = {fit['s']:+.4f} +- {fit['s_err']:.4f}, "
                  f"c = {fit['c']:+.2e} +- {fit['c_err']:.1e} per time unit per d^2")
    if a.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6.4, 4.0), constrained_layout=True)
        for label, d in out.items():
            ax.semilogy(d["t"], d["k1"], ".-", ms=3, lw=0.8, label=label)
        # the mean over every trajectory given (each run's own level is in the JSON)
        ax.axhline(float(np.mean([d["noise"] for d in out.values()])), color="0.5", lw=0.8,
                   ls=":", label="noise level (independent disks)")
        for rate, t0, a0 in a.line:
            tt = np.linspace(t0, t0 + 150.0, 50)
            ax.semilogy(tt, a0 * np.exp(rate * (tt - t0)), "k--", lw=1,
                        label=f"exp({rate:+.4f} t)")
        ax.set_ylim(bottom=0.05)
        ax.set_xlabel(r"$t\ (d/g)^{1/2}$")
        ax.set_ylabel("S amplitude (centre line, k = 1) / d")
        ax.legend(fontsize=8)
        fig.savefig(a.plot, dpi=120)
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(out, fh, indent=1)


if __name__ == "__main__":
    main()
