"""Coarse-graining frames into profiles across the channel: n(y), u(y), T(y).

Two estimators, one interface (:class:`Grid`):

* binned: slabs of width H/B; n = count / (L dy), u = mean v_x of the slab.
* kernel: Gaussian of width w (standard deviation, in d), the MercuryCG way: each disk
  contributes K(y - y_i) = exp(-(y - y_i)^2 / (2 w^2)) / (sqrt(2 pi) w) per unit length, so
  integrating n(y) L over all y gives N exactly.

Temperature is T = <|v - u(y_i)|^2>/2 with u evaluated at each disk's own position by linear
interpolation of the mean-velocity profile (Artoni & Richard, PRE 91, 032202), not the slab
mean: with a wide slab in a sheared flow, the slab mean would add (du/dy)^2 dy^2/12 of
spurious "temperature". That needs u first, so frames are read twice.

Time averages use only the steady part (:func:`steady_start`); errors come from block
averages over the steady frames.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from plugflow.scene import NU_ETA
from plugflow.steady import (  # noqa: F401 (steady_start re-exported)
    mean_error,
    steady_start,
    steady_state,
)


@dataclass
class Grid:
    """Where profiles are evaluated, and how (bins or kernel)."""

    H: float
    bins: int | None = None
    kernel_width: float | None = None
    points: int = 200  # kernel evaluation points

    def __post_init__(self):
        if (self.bins is None) == (self.kernel_width is None):
            raise ValueError("give exactly one of bins or kernel_width")
        if self.bins is not None and self.bins < 2:
            raise ValueError(f"bins = {self.bins} must be >= 2")
        if self.kernel_width is not None and not self.kernel_width > 0:
            raise ValueError(f"kernel width = {self.kernel_width} must be positive")

    @property
    def y(self) -> np.ndarray:
        if self.bins:
            dy = self.H / self.bins
            return -0.5 * self.H + dy * (np.arange(self.bins) + 0.5)
        return np.linspace(-0.5 * self.H, 0.5 * self.H, self.points)

    @property
    def label(self) -> str:
        return f"bins={self.bins}" if self.bins else f"gaussian w={self.kernel_width:g}"

    @property
    def reach(self) -> float:
        """The width across y whose disks make one point's profile: a bin's height, or for
        the kernel its effective width 2 sqrt(pi) w ((sum w)^2 / sum w^2 disks at uniform
        density fill that width)."""
        return self.H / self.bins if self.bins else 2.0 * math.sqrt(math.pi) * self.kernel_width

    def weights(self, yi: np.ndarray):
        """Sparse weights: (rows, cols, w) with sum over rows of w * dy = 1 per disk."""
        if self.bins:
            dy = self.H / self.bins
            idx = np.clip(((yi + 0.5 * self.H) / dy).astype(int), 0, self.bins - 1)
            return idx, np.arange(len(yi)), np.full(len(yi), 1.0 / dy)
        w = self.kernel_width
        y = self.y
        d = y[:, None] - yi[None, :]
        K = np.exp(-0.5 * (d / w) ** 2) / (math.sqrt(2 * math.pi) * w)
        r, c = np.nonzero(K > 1e-12)
        return r, c, K[r, c]

    def density_weights(self, yi, weights=None):
        """Dense matrix-free accumulation helper: returns a function f(values) -> profile
        (``weights``: those of :meth:`weights` for these positions, if already made)."""
        rows, cols, w = self.weights(yi) if weights is None else weights
        n_out = len(self.y)

        def acc(values=None):
            v = w if values is None else w * values[cols]
            return np.bincount(rows, v, minlength=n_out)

        return acc


def frame_profiles(grid: Grid, L: float, pos, vel, u_prev=None, weights=None):
    """Per-frame density (per unit area), momentum density and, given the mean velocity
    profile u_prev, the thermal energy sum |v - u|^2 and the kinetic stresses
    sum (v_x - u) v_y and sum v_y^2, all per unit area."""
    acc = grid.density_weights(pos[:, 1], weights)
    n = acc() / L
    px = acc(vel[:, 0]) / L
    out = {"n": n, "px": px}
    if u_prev is not None:
        ux = np.interp(pos[:, 1], grid.y, u_prev)
        dv2 = (vel[:, 0] - ux) ** 2 + vel[:, 1] ** 2
        out["e"] = acc(dv2) / L  # sum |v - u|^2 per unit area
        out["sxy"] = acc((vel[:, 0] - ux) * vel[:, 1]) / L
        out["syy"] = acc(vel[:, 1] ** 2) / L
    return out


def frame_fluctuation(grid: Grid, L: float, pos, vel, u_prev, weights=None):
    """One frame's velocity fluctuation about that frame's own local mean.

    The time-averaged profile u_prev is taken off at each disk's own position first (as for T:
    no shear contribution within a bin), then, per grid point, the frame's weighted mean of
    what is left (both components), v_f: returns the weighted sum of |v - u - v_f|^2 and its
    degrees of freedom per component, W - W2 / W (W, W2: the sums of the weights and of their
    squares; n - 1 for a bin of n disks), both per unit area. Summed over frames, 0.5 e / dof
    is the temperature without the local mean's own motion from frame to frame (a plug moving
    as a body, a wave), unbiased for a bin of a few disks; 0 where a bin holds at most one.
    ``weights``: the grid's weights of these positions, if already made (:meth:`Grid.weights`).
    """
    rows, cols, w = grid.weights(pos[:, 1]) if weights is None else weights
    m = len(grid.y)

    def acc(v):
        return np.bincount(rows, v, minlength=m)

    ux = np.interp(pos[:, 1], grid.y, u_prev)
    W, W2 = acc(w), acc(w * w)
    vx, vy = (vel[:, 0] - ux)[cols], vel[cols, 1]
    sx, sy, ss = acc(w * vx), acc(w * vy), acc(w * (vx * vx + vy * vy))
    with np.errstate(invalid="ignore", divide="ignore"):
        e = np.where(W > 0, ss - (sx * sx + sy * sy) / W, 0.0)
        dof = np.where(W > 0, W - W2 / W, 0.0)
    # one disk: no fluctuation (W - W2 / W is 0 but for round-off, and e with it)
    one = dof <= 1e-9 * W
    return np.where(one, 0.0, np.maximum(e, 0.0)) / L, np.where(one, 0.0, dof) / L


@dataclass
class Profiles:
    """Time-averaged profiles with block errors (MD units: d, sqrt(g d), g d)."""

    y: np.ndarray
    n: np.ndarray
    u: np.ndarray
    T: np.ndarray
    n_err: np.ndarray
    u_err: np.ndarray
    T_err: np.ndarray
    grid: str
    t_window: tuple
    steady: bool
    frames: int
    meta: dict = field(default_factory=dict)
    #: the temperature about each frame's own local mean velocity (:func:`frame_fluctuation`),
    #: where T takes the time-averaged u(y): T - T_frame is the local mean's motion between
    #: frames (a plug moving as a body, a wave); None where not measured (in-situ profiles)
    T_frame: np.ndarray | None = None
    T_frame_err: np.ndarray | None = None

    @property
    def area_fraction(self):
        return self.n * math.pi / 4

    def symmetrized(self) -> Profiles:
        """Even part of n, u, T about y = 0 (the grid is symmetric)."""
        def even(a):
            return 0.5 * (a + a[::-1])
        tf = None if self.T_frame is None else even(self.T_frame)
        tfe = None if self.T_frame_err is None else self.T_frame_err / math.sqrt(2)
        return Profiles(self.y, even(self.n), even(self.u), even(self.T),
                        self.n_err / math.sqrt(2), self.u_err / math.sqrt(2),
                        self.T_err / math.sqrt(2), self.grid, self.t_window, self.steady,
                        self.frames, dict(self.meta), tf, tfe)

    def asymmetry(self) -> dict:
        """rms of the odd part of each profile, in units of its statistical error."""
        out = {}
        for k in ("n", "u", "T"):
            a, e = getattr(self, k), getattr(self, k + "_err")
            odd = 0.5 * (a - a[::-1])
            out[k] = float(np.sqrt(np.mean(odd**2)) / max(np.mean(e), 1e-300))
        return out


#: T_frame is given where the frames hold at least this many disks per bin on average
#: (fewer: NaN). The wall slabs of the default channels hold 0.4 per frame; there the
#: frames with two or more are a biased choice, and T_frame came out a fifth of T
MIN_FRAME_DISKS = 5.0


def too_few_disks(grid: Grid, L: float, n) -> np.ndarray:
    """Where the frames hold fewer than :data:`MIN_FRAME_DISKS` disks per grid point on
    average (``n``: the mean number density there): no T_frame."""
    return np.asarray(n) * L * grid.reach < MIN_FRAME_DISKS


def coarse_grain(traj, grid: Grid, blocks: int = 8, t_start: float | None = None,
                 observable=None, t_min: float | None = None) -> Profiles:
    """Time-average ``traj`` over its steady part into :class:`Profiles`.

    The steady part starts at ``t_start`` or, if None, where both the mean velocity and the
    kinetic energy per disk of the frames reach their late-time levels, and it is steady only
    if neither drifts over the window (:func:`plugflow.steady.steady_state`; the detail is in
    ``Profiles.meta["steady"]``). ``observable`` replaces the frames' mean velocity. ``t_min``:
    the detected start is moved to ``t_min`` if it lies earlier (a transient the two series do
    not see, e.g. a plug start melting in its density only at an unchanged mean velocity and
    kinetic energy); the steady test is the detection's.
    """
    times = traj.times
    detail = None
    if t_start is None:
        frames = [vel for _, _, vel in traj.frames()]
        mean_vx = np.array([v[:, 0].mean() for v in frames]) if observable is None \
            else observable
        ke = np.array([0.5 * np.mean(np.sum(v * v, axis=1)) for v in frames])
        t_start, steady, detail = steady_state(times, {"mean_velocity": mean_vx,
                                                       "kinetic_energy": ke})
        if t_min is not None and t_start < t_min:
            if t_min > times[-1]:
                raise ValueError(f"averaging start {t_min:g} lies after the trajectory's last "
                                 f"frame (t = {times[-1]:g})")
            detail = dict(detail or {}, detected_start=float(t_start), t_min=float(t_min))
            t_start = float(t_min)
    else:
        steady = True
    first = int(np.searchsorted(times, t_start - 1e-9))
    idx = np.arange(first, len(times))
    if len(idx) < blocks:
        blocks = max(1, len(idx))
    # pass 1: density and momentum per block
    nb = np.zeros((blocks, len(grid.y)))
    pb = np.zeros_like(nb)
    cnt = np.zeros(blocks)
    block_of = np.minimum((np.arange(len(idx)) * blocks) // len(idx), blocks - 1)
    flow, core = [], []  # per frame: flow rate and centre-line velocity (their error below)
    for k, (_, pos, vel) in enumerate(traj.frames(start=first)):
        fp = frame_profiles(grid, traj.L, pos, vel)
        b = block_of[k]
        nb[b] += fp["n"]
        pb[b] += fp["px"]
        cnt[b] += 1
        flow.append(float(vel[:, 0].sum()) / traj.L)
        c = np.abs(pos[:, 1]) < 1.0
        core.append(float(vel[c, 0].mean()) if c.any() else np.nan)
    nb /= cnt[:, None]
    pb /= cnt[:, None]
    n = nb.mean(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.where(n > 0, pb.mean(axis=0) / n, 0.0)
    # pass 2: temperature with the local mean velocity at each disk's position
    # and about each frame's own local mean (frame_fluctuation), in the same pass
    eb = np.zeros_like(nb)
    fb, db = np.zeros_like(nb), np.zeros_like(nb)
    for k, (_, pos, vel) in enumerate(traj.frames(start=first)):
        wts = grid.weights(pos[:, 1])  # once for both (a kernel's are most of the work)
        eb[block_of[k]] += frame_profiles(grid, traj.L, pos, vel, u_prev=u, weights=wts)["e"]
        e_f, dof_f = frame_fluctuation(grid, traj.L, pos, vel, u, weights=wts)
        fb[block_of[k]] += e_f
        db[block_of[k]] += dof_f
    eb /= cnt[:, None]
    with np.errstate(invalid="ignore", divide="ignore"):
        ub = np.where(nb > 0, pb / nb, 0.0)
        Tb = np.where(nb > 0, 0.5 * eb / nb, 0.0)
        T = np.where(n > 0, 0.5 * eb.mean(axis=0) / n, 0.0)
        # T_frame only where a frame holds several disks per point (MIN_FRAME_DISKS on
        # average): with about one, the frames of a single disk have no fluctuation and
        # drop out, and those left are a biased choice
        few = too_few_disks(grid, traj.L, n)
        Tfb = np.where((db > 0) & ~few, 0.5 * fb / db, np.nan)
        dsum = db.sum(axis=0)
        T_frame = np.where((dsum > 0) & ~few, 0.5 * fb.sum(axis=0) / dsum, np.nan)
    sq = math.sqrt(max(blocks - 1, 1) * blocks) if blocks > 1 else float("inf")
    err = (lambda a: a.std(axis=0, ddof=1) * math.sqrt(blocks) / sq) if blocks > 1 else \
        (lambda a: np.full(a.shape[1], np.nan))
    if detail is not None:  # the window was found, not given: the shapes must hold too
        shapes = profile_shapes_hold({"n": nb, "u": ub, "T": Tb})
        detail = dict(detail, profile_shapes=shapes)
        steady = steady and shapes["hold"]
    # the errors of the flow rate and of the centre-line velocity from their own time series
    # (autocorrelation included): the slab blocks, added as independent, understate them by
    # 1.6-2.1 and 1.25-1.45 on the default scenes (docs/errors.md)
    dt = float(times[1] - times[0]) if len(times) > 1 else float("nan")
    core_ok = [x for x in core if np.isfinite(x)]
    series = {"flow_rate": mean_error(flow, dt), "u_center": mean_error(core_ok, dt),
              "frame_interval": dt}
    return Profiles(grid.y, n, u, T, err(nb), err(ub), err(Tb), grid.label,
                    (float(times[first]), float(times[-1])), bool(steady), len(idx),
                    {"blocks": blocks, "steady": detail, "series": series},
                    T_frame, err(Tfb))


#: mean z^2 over the slabs above which a profile's two halves differ (profile_shapes_hold)
SHAPE_LIMIT = 4.0


def profile_shapes_hold(per_block: dict) -> dict:
    """Do the profiles keep their shape over the averaging window?

    For each profile (blocks x slabs), the mean A of the first half of the blocks against the
    mean B of the second half, slab by slab: z = (A - B) / (s sqrt(2 / h)), s the scatter of
    the block values within the halves (pooled; h blocks per half), so that a change between
    the halves does not inflate its own error. In a steady state z is Student-t like (6 dof
    for 8 blocks: E z^2 = 1.5; the mean over ~40 slabs scatters by ~0.5 for independent
    blocks). The four runs of the default sweep (EDMD and LAMMPS, f = 0.3 and 0.6) give 0.5 to
    2.5 for n, u and T: the blocks of a run are not quite independent (slow fluctuations of
    the flow), so the limit is SHAPE_LIMIT = 4, about 5 standard deviations above a steady
    state's expectation. A profile whose mean z^2 exceeds it has changed its shape: the run is
    not steady even if its mean velocity and kinetic energy are. Returns {"hold", "limit",
    name: {"mean_z2", "max_z"}}.
    """
    out = {"limit": SHAPE_LIMIT, "hold": True}
    for name, a in per_block.items():
        a = np.asarray(a, dtype=float)
        nblk = a.shape[0]
        if nblk < 4:  # no halves to compare
            out[name] = {"mean_z2": None, "max_z": None}
            continue
        h = nblk // 2
        A, B = a[:h], a[h: 2 * h]
        # the scatter within each half (pooled), so that a change between the halves does not
        # inflate its own error
        s = np.sqrt(0.5 * (A.var(axis=0, ddof=1) + B.var(axis=0, ddof=1)))
        ok = s > 0
        if not ok.any():
            out[name] = {"mean_z2": None, "max_z": None}
            continue
        z = (A.mean(axis=0) - B.mean(axis=0))[ok] / (s[ok] * math.sqrt(2.0 / h))
        out[name] = {"mean_z2": float(np.mean(z * z)), "max_z": float(np.max(np.abs(z)))}
        if out[name]["mean_z2"] > SHAPE_LIMIT:
            out["hold"] = False
    return out


def plug_widths(p: Profiles, H_fill: float) -> dict:
    """Plug width from MD: (a) where the area fraction >= 0.71, (b) where |du/dy| is
    consistent with 0 (below 3 sigma of the central difference's error, propagated from the
    block errors of the two neighbouring bins), each the contiguous region around the
    centre; in units of d and of the filled width H_fill. Errors: (a) from the area fraction
    moved by its error, (b) from the thresholds 2 and 4 sigma, each plus half a bin.

    Why 3 sigma: the walk outward stops at the first bin above the threshold, so the
    threshold must be one that a bin inside a rigid plug rarely exceeds by chance. With 8
    blocks (Student t, 7 dof) a bin exceeds 2 sigma with probability 0.09 and 3 sigma with
    0.02: at 2 sigma a synthetic plug of 12 d was found 6 d wide (tests/test_analysis_coarse.py).
    """
    y = p.y
    dy = y[1] - y[0]
    nu = p.area_fraction
    nu_err = p.n_err * math.pi / 4
    centre = int(np.argmin(np.abs(y)))

    def run_width(mask):
        if not mask[centre]:
            return 0.0
        lo = hi = centre
        while lo > 0 and mask[lo - 1]:
            lo -= 1
        while hi < len(mask) - 1 and mask[hi + 1]:
            hi += 1
        return (hi - lo + 1) * dy

    w_nu = run_width(nu >= NU_ETA)
    w_nu_lo, w_nu_hi = run_width(nu - nu_err >= NU_ETA), run_width(nu + nu_err >= NU_ETA)
    du = np.gradient(p.u, y)
    # the central difference (u[i+1] - u[i-1]) / (2 dy) has the error of its two bins; at the
    # ends np.gradient takes a one-sided difference of the end bin and its neighbour
    ue = np.asarray(p.u_err, dtype=float)
    du_err = np.empty_like(ue)
    du_err[1:-1] = np.hypot(ue[2:], ue[:-2]) / (2 * dy)
    du_err[0], du_err[-1] = np.hypot(ue[0], ue[1]) / dy, np.hypot(ue[-1], ue[-2]) / dy
    w_sh = run_width(np.abs(du) < 3 * du_err)
    w_sh_lo, w_sh_hi = run_width(np.abs(du) < 2 * du_err), run_width(np.abs(du) < 4 * du_err)
    return {
        "area_fraction": w_nu, "area_fraction_err": 0.5 * (w_nu_hi - w_nu_lo) + 0.5 * dy,
        "shear": w_sh, "shear_err": 0.5 * (w_sh_hi - w_sh_lo) + 0.5 * dy,
        "area_fraction_over_H": w_nu / H_fill, "shear_over_H": w_sh / H_fill,
        "bin_width": dy,
    }


def density_map(traj, nx: int, ny: int, t_start: float):
    """Time-averaged 2D density n(x, y) and velocity u_x(x, y) on an nx x ny grid, and the
    x-dependence test: chi^2 per degree of freedom of the rows' variation along x against
    the frame-to-frame noise (x-independent flow: ~1)."""
    first = int(np.searchsorted(traj.times, t_start - 1e-9))
    H, L = traj.H, traj.L
    acc_n = []
    acc_p = np.zeros((nx, ny))
    for _, pos, vel in traj.frames(start=first):
        ix = np.clip((pos[:, 0] / L * nx).astype(int), 0, nx - 1)
        iy = np.clip(((pos[:, 1] + H / 2) / H * ny).astype(int), 0, ny - 1)
        flat = ix * ny + iy
        c = np.bincount(flat, minlength=nx * ny).reshape(nx, ny)
        acc_n.append(c)
        acc_p += np.bincount(flat, vel[:, 0], minlength=nx * ny).reshape(nx, ny)
    counts = np.array(acc_n, dtype=float)  # frames x nx x ny
    mean = counts.mean(axis=0)
    cell = (L / nx) * (H / ny)
    with np.errstate(invalid="ignore", divide="ignore"):
        ux = np.where(mean > 0, acc_p / np.maximum(counts.sum(axis=0), 1), 0.0)
    # blocks of frames to estimate the noise of the time-averaged cell counts
    nblk = max(2, min(8, len(counts) // 2))
    blocks = np.array_split(counts, nblk)
    bm = np.array([b.mean(axis=0) for b in blocks])
    var_mean = bm.var(axis=0, ddof=1) / nblk
    row_mean = mean.mean(axis=0, keepdims=True)
    dev2 = (mean - row_mean) ** 2
    good = var_mean > 0
    chi2 = float(np.mean(dev2[good] / var_mean[good])) if np.any(good) else float("nan")
    return mean / cell, ux, chi2
