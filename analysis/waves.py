r"""Density waves along the channel: the plug's centre line and the central density, per frame.

The time-averaged 2D maps (:func:`analysis.coarse.density_map`) miss a wave that travels: its
average over many periods is flat. This module works frame by frame. The channel is cut into
``ncol`` columns along x; per frame and column:

* the centre line y_c(x, t): the mean y of the disks of the column (0 for a symmetric channel;
  an S-shaped, sinuous deformation of the plug moves it up and down along x);
* the central density n_c(x, t): the number of disks with |y| < H/4 in the column, relative to
  its mean (a varicose deformation, the plug thickening and thinning, modulates it).

Each is Fourier-transformed along x, A_k(t) for the modes k = 1 ... ncol/2 (wavelength L/k),
and the power P_k = <|A_k|^2> averaged over the frames of the steady window. Finite-N noise
is white along x: it puts the same power in every mode. The test statistic of mode k is its
power over the noise floor, the median power of the upper half of the modes (short waves, that
no hydrodynamic wave of the channel reaches); a wave is detected where that ratio exceeds
``threshold``. The threshold and the detection limit were measured on synthetic channels
(tests/test_analysis_waves.py, docs/fig4.md).

For the detected mode, the phase of A_k(t) drifts at the wave's angular frequency; the phase
velocity is its slope over k (unwrapped phases, least squares), reported only where the frames
resolve it: phase steps steady and below pi/4 (an eighth of a wavelength per frame), and, when
the fastest speed U of the flow is given (``max_speed``; the command line passes the largest
mean x-velocity over the frames of the disks within H/8 of the centre line), 2 U dt below the
wavelength. Speeds that differ by n L / (k dt) give the same phase steps, so a structure
carried by the flow between sparse frames aliases; only when the interval [-U, U] is shorter
than L / (k dt) does one speed in it fit the steps (without U a carried wave can be reported
at an alias: the Fig. 4 channels with frames 10 time units apart, docs/fig4.md).

The series comes from the frames (:func:`wave_test`, any trajectory) or, better, from the
column sums an EDMD run records between its frames, every 0.125 time units by default
(:func:`record_series`, :func:`series_test`; ``plugflow profiles`` uses that record where the
file has one): the S of the Fig. 4 channels, carried at 78-102 sqrt(gd) along wavelengths of
184-355 d, turns its phase by 0.2-0.45 rad per sample there, so its speed is resolved, where
frames 10 apart alias it.

What a detection means: the noise floor is that of independent disks. A sheared granular fluid
also has long-wave fluctuations of its own, stronger than white noise, and a dense core carried
by the flow keeps a long-wave shape for a while: the test finds long-wave structure, and
whether it is an instability shows in how it depends on L (docs/fig4.md), not in one run.

Example
-------
>>> rng = np.random.default_rng(0)
>>> L, H, N = 100.0, 40.0, 4000
>>> frames = []
>>> for t in range(40):
...     x = rng.uniform(0, L, N); y = rng.uniform(-H / 2, H / 2, N)
...     y = np.clip(y + 3.0 * np.sin(2 * np.pi * (x - 0.5 * t) / L), -H / 2, H / 2)
...     frames.append((float(t), np.column_stack([x, y])))
>>> res = wave_test(frames, L, H)
>>> res["sinuous"]["detected"], res["sinuous"]["k"], round(res["sinuous"]["speed"], 1)
(True, 1, 0.5)
"""

from __future__ import annotations

import math

import numpy as np

from plugflow.columns import coarsen, column_sums

#: power over the noise floor above which a mode counts as a wave (tests/test_analysis_waves.py)
THRESHOLD = 8.0


def series_from_sums(count, ysum, central):
    """(y_c, n_c) (frames x columns) from the column sums of plugflow.columns: the mean y of
    each column's disks (0 in an empty one), and its central count over the frame's mean."""
    count, ysum, central = (np.atleast_2d(np.asarray(a, dtype=float))
                            for a in (count, ysum, central))
    yc = np.where(count > 0, ysum / np.maximum(count, 1), 0.0)
    nc = central / np.maximum(central.mean(axis=1, keepdims=True), 1e-300) - 1.0
    return yc, nc


def column_series(frames, L: float, H: float, ncol: int = 32):
    """(times, y_c (frames x ncol), n_c (frames x ncol, relative)) from (t, positions) frames."""
    ts, sums = [], []
    for t, pos in frames:
        ts.append(t)
        sums.append(column_sums(pos, L, H, ncol))
    if not sums:
        return np.array([]), np.zeros((0, ncol)), np.zeros((0, ncol))
    yc, nc = series_from_sums(*(np.array([s[i] for s in sums]) for i in range(3)))
    return np.array(ts), yc, nc


def record_series(record, ncol: int = 32):
    """(times, y_c, n_c) with ``ncol`` columns from a run's column record (times, count,
    ysum, central: :meth:`analysis.trajectory.Trajectory.column_record`)."""
    times, *sums = record
    yc, nc = series_from_sums(*coarsen(sums, ncol))
    return np.asarray(times, dtype=float), yc, nc


def _modes(series):
    """A_k(t) for k = 1 ... ncol/2 (rows: frames)."""
    ncol = series.shape[1]
    return np.fft.rfft(series, axis=1)[:, 1:ncol // 2 + 1] / ncol


def _analyse(A, times, L: float, threshold: float, max_speed: float | None = None) -> dict:
    P = np.mean(np.abs(A) ** 2, axis=0)
    nk = len(P)
    floor = float(np.median(P[nk // 2:]))
    ratio = P / max(floor, 1e-300)
    k = int(np.argmax(ratio[: max(1, nk // 2)])) + 1  # long waves only
    out = {"k": k, "wavelength": L / k, "power_ratio": float(ratio[k - 1]),
           "power_ratios": [float(x) for x in ratio], "noise_floor": floor,
           "detected": bool(ratio[k - 1] > threshold), "speed": None, "amplitude": None,
           "speed_resolved": None}
    if out["detected"]:
        out["amplitude"] = float(2 * math.sqrt(max(P[k - 1] - floor, 0.0)))
    if out["detected"] and len(times) > 2:
        # the speed only where the frames resolve the phase: steady increments well under pi
        # per frame (a structure carried by a fast flow between sparse frames aliases)
        step = np.angle(A[1:, k - 1] / A[:-1, k - 1])
        # an eighth of a wavelength per frame at most: beyond, c and c + n L / (k dt) alias
        resolved = bool(np.std(step) < 0.3 and abs(np.mean(step)) < 0.25 * math.pi)
        if max_speed is not None:
            # one speed in [-U, U] per phase step only if 2 U dt < L / k
            dt = float(np.median(np.diff(times)))
            resolved = resolved and 2.0 * abs(max_speed) * dt < L / k
        out["speed_resolved"] = resolved
        if out["speed_resolved"]:
            phase = np.unwrap(np.angle(A[:, k - 1]))
            omega = float(np.polyfit(times, phase, 1)[0])
            out["speed"] = -omega / (2 * math.pi * k / L)  # A ~ exp(-i k (x - c t))
    return out


def wave_test(frames, L: float, H: float, ncol: int = 32,
              threshold: float = THRESHOLD, max_speed: float | None = None) -> dict:
    """The sinuous (centre line) and varicose (central density) wave tests of a trajectory.

    ``frames``: iterable of (time, positions (N, 2)) with y from the channel centre. Returns
    {"sinuous": {...}, "varicose": {...}, "ncol", "frames"}; per kind: the strongest long mode
    ``k`` (wavelength L/k), its ``power_ratio`` over the noise floor, ``detected``, and for a
    detected wave its ``speed`` (along +x, the direction of gravity, positive) and
    ``amplitude`` (of y_c in d, of n_c relative). ``max_speed``: the fastest speed of the flow,
    which bounds how fast it can carry a structure; without it the speed is reported whenever
    the phase steps are small and steady, which an aliased wave's can be too.
    """
    return series_test(column_series(frames, L, H, ncol), L, threshold, max_speed)


def series_test(series, L: float, threshold: float = THRESHOLD,
                max_speed: float | None = None) -> dict:
    """:func:`wave_test` of a (times, y_c, n_c) series: from frames (:func:`column_series`) or
    from a run's column record between frames (:func:`record_series`), whose short interval
    resolves the speed of a wave the flow carries."""
    times, yc, nc = series
    return {"sinuous": _analyse(_modes(yc), times, L, threshold, max_speed),
            "varicose": _analyse(_modes(nc), times, L, threshold, max_speed),
            "ncol": yc.shape[1], "frames": len(times), "threshold": threshold,
            "interval": float(np.median(np.diff(times))) if len(times) > 1 else None}


def _panel(fig, ax, times, values, L, cmap, label):
    lim = max(float(np.max(np.abs(values))), 1e-9)
    im = ax.imshow(values, aspect="auto", origin="lower", extent=[0, L, times[0], times[-1]],
                   cmap=cmap, vmin=-lim, vmax=lim, interpolation="nearest")
    fig.colorbar(im, ax=ax, label=label)
    ax.set_xlabel("$x/d$ (gravity along +x)")


def kymograph(frames, L: float, H: float, path, ncol: int = 64, title: str = "",
              series=None, speed: float | None = None) -> None:
    """Space-time plot of the centre line y_c(x, t) (colour) and of n_c(x, t) from the frames.

    With a (times, y_c, n_c) ``series`` (:func:`record_series`, the run's column record) a
    third and fourth panel show the record's last stretch, where a carried wave's stripes are
    resolved: four wave periods L/|speed| when the wave's ``speed`` is known (drawn as a
    dashed line x = speed t, modulo L, over the centre line), else the last 40 time units."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    times, yc, nc = column_series(frames, L, H, ncol)
    rows = 1 if series is None else 2
    fig, axs = plt.subplots(rows, 2, figsize=(10, 4.2 * rows), squeeze=False)
    axs = axs.ravel()  # frames above, the record's last stretch below
    _panel(fig, axs[0], times, yc, L, "RdBu_r", "centre line $y_c/d$")
    _panel(fig, axs[1], times, nc, L, "PuOr_r", "central density, relative")
    axs[0].set_ylabel("$t$ $(d/g)^{1/2}$")
    axs[0].set_title("frames", fontsize=9)
    axs[1].set_title("frames", fontsize=9)
    if series is not None:
        ts, ycs, ncs = series
        span = 4 * L / abs(speed) if speed else 40.0
        keep = ts >= ts[-1] - span - 1e-9
        ts, ycs, ncs = ts[keep], ycs[keep], ncs[keep]
        _panel(fig, axs[2], ts, ycs, L, "RdBu_r", "centre line $y_c/d$")
        _panel(fig, axs[3], ts, ncs, L, "PuOr_r", "central density, relative")
        dt = float(np.median(np.diff(ts))) if len(ts) > 1 else 0.0
        for ax in axs[2:]:
            ax.set_title(f"column record, every {dt:g}: the last {ts[-1] - ts[0]:.3g}",
                         fontsize=9)
        axs[2].set_ylabel("$t$ $(d/g)^{1/2}$")
        if speed:
            t = np.linspace(ts[0], ts[-1], 2000)
            x = np.mod(speed * (t - ts[0]), L)
            x[1:][np.abs(np.diff(x)) > L / 2] = np.nan  # no line across the wrap
            axs[2].plot(x, t, "k--", lw=0.8, label=f"x = {speed:.3g} t (mod L)")
            axs[2].legend(loc="upper right", fontsize=7)
            axs[2].set_xlim(0, L)
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
