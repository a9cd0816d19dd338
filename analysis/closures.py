"""Constitutive relations measured in a steady EDMD channel, in the scaled form of MODEL.md.

Per slab across the channel (the run's accumulator slabs, one per d), over the steady part:

* density n, mean velocity u, temperature T from the frames (T with the local mean velocity
  subtracted at each disk), kinetic stresses sum (v_x - u) v_y / A and sum v_y^2 / A;
* collisional stresses from the run's Irving-Kirkwood accumulators, dissipation per area and
  time from its dissipation sums.

Then, with m = d = 1 (MODEL.md section 2, dilute limits eta0 = sqrt(T/pi)/2,
Gamma0 = sqrt(pi)(1 - r^2) n^2 T^{3/2}):

* p = sigma_yy (kinetic + collisional); the y-momentum balance makes it uniform, which is a
  check of the measurement; Z = p / (n T);
* sigma_xy is known exactly from the x-momentum balance (the weight of the disks between the
  centre and y) and compared with the measured one; eta = sigma_xy / |du/dy|,
  F_eta = eta / eta0;
* G = Gamma / Gamma0;
* the collisions per area and time, and what they split G into: the contact value they
  measure, chi_c = rate / rate0 with the dilute rate0 = sqrt(pi) n^2 sqrt(T), and the energy
  each dissipates against molecular chaos, T_c/T = Gamma / ((1 - r^2) T rate) (a collision of
  uncorrelated Maxwellian disks at temperature T dissipates (1 - r^2) T on average, so
  G = chi_c T_c/T; T_c/T < 1 where colliding disks approach more slowly than T says), and
  T_c/T_frame, the same against T_frame, the temperature about each frame's own local mean
  velocity (analysis.coarse.frame_fluctuation: without the motion of a plug as a body). The
  collisions the TC guard makes elastic are counted and dissipate nothing: both ratios
  include them (the run's `tc_elastic_fraction`);
* kappa from the energy balance (kappa T')' = Gamma - eta u'^2: the heat flux J = kappa T' is
  the integral of dissipation minus viscous heating from the centre (where J = 0), and
  F_k = kappa / kappa0 with kappa0 = 2 sqrt(T/pi).

Densities are reported relative to close packing, as the closures take them.
"""

from __future__ import annotations

import json
import math

import h5py
import numpy as np

from plugflow.scene import N_ETA, N_MAX

from .trajectory import open_trajectory


class NotSteady(ValueError):
    """The run has not reached a steady state: no closure is measured from it."""


def measure(path, t_start: float | None = None, blocks: int = 8) -> dict:
    """Per-slab measurements with block errors from an EDMD trajectory with accumulators."""
    from plugflow.steady import steady_start, steady_state

    from .coarse import Grid, frame_fluctuation, frame_profiles, too_few_disks

    traj = open_trajectory(path)
    with h5py.File(path, "r") as h5:
        obs = h5["observables"]
        if "bins_flux_xy" not in obs:
            raise ValueError(f"{path} has no per-bin accumulators (run with this version)")
        times = obs["bins_flux_xy/time"][()]
        acc = {k: obs[f"bins_{k}/value"][()] for k in ("flux_xy", "flux_yy", "dissipation")}
        if "bins_collisions" in obs:
            acc["collisions"] = obs["bins_collisions/value"][()]
        mean_vx = obs["mean_vx/value"][()]
        temperature = obs["temperature/value"][()] if "temperature" in obs else None
        t_obs = obs["temperature/time"][()] if "temperature" in obs else None
    scene = traj.scene
    r, g = scene["r"], scene["gravity"]
    L, H = traj.L, traj.H
    nb = acc["flux_xy"].shape[1]
    grid = Grid(H, bins=nb)  # the run's accumulator slabs
    h = H / nb
    ys = grid.y
    if t_start is None:
        t_start, steady = steady_start(times, mean_vx)
        if temperature is not None:
            t_T, steady_T, detail = steady_state(t_obs, {"temperature": temperature})
            t_start, steady = max(t_start, t_T), steady and steady_T
        if not steady:
            raise NotSteady(
                f"{path}: the run has not reached a steady state (mean velocity or temperature "
                "still changing over the averaging window); closures are measured only in a "
                "steady state (pass --t-start to choose the window yourself)")
    first = int(np.searchsorted(times, t_start - 1e-9))
    idx_all = np.arange(first, len(times))
    if len(idx_all) < 2 * blocks:  # each block needs two frames (an interval) for its rates
        raise ValueError(
            f"{path}: the averaging window from t = {t_start:g} holds {len(idx_all)} frames, "
            f"too few for {blocks} blocks of at least 2 (need {2 * blocks}): run longer, sample "
            "more often, or start the window earlier (--t-start)")
    edges = np.array_split(idx_all, blocks)
    per = {k: [] for k in ("n", "u", "T", "sxy_kin", "syy_kin", "sxy_col", "syy_col", "gam",
                           "coll", "T_frame")}
    frames = list(traj.frames(start=first))
    offset = first
    for blk in edges:
        if len(blk) < 2:
            continue
        sel = [frames[i - offset] for i in blk]
        nf = len(sel)
        wts = [grid.weights(p[:, 1]) for _, p, _ in sel]  # once per frame for all three
        first_pass = [frame_profiles(grid, L, p, v, weights=w)
                      for (_, p, v), w in zip(sel, wts, strict=True)]
        n_sum = sum(fp["n"] for fp in first_pass)
        u = sum(fp["px"] for fp in first_pass) / np.maximum(n_sum, 1e-300)
        second = [frame_profiles(grid, L, p, v, u_prev=u, weights=w)
                  for (_, p, v), w in zip(sel, wts, strict=True)]
        area = L * h
        i0, i1 = blk[0], blk[-1]
        dt = times[i1] - times[i0]
        per["n"].append(n_sum / nf)
        per["u"].append(u)
        per["T"].append(0.5 * sum(fp["e"] for fp in second) / np.maximum(n_sum, 1e-300))
        fl = [frame_fluctuation(grid, L, p, v, u, weights=w)
              for (_, p, v), w in zip(sel, wts, strict=True)]
        dof = sum(d for _, d in fl)
        with np.errstate(invalid="ignore", divide="ignore"):
            per["T_frame"].append(np.where(dof > 0, 0.5 * sum(e for e, _ in fl) / dof, np.nan))
        per["sxy_kin"].append(sum(fp["sxy"] for fp in second) / nf)
        per["syy_kin"].append(sum(fp["syy"] for fp in second) / nf)
        per["sxy_col"].append((acc["flux_xy"][i1] - acc["flux_xy"][i0]) / (area * dt))
        per["syy_col"].append((acc["flux_yy"][i1] - acc["flux_yy"][i0]) / (area * dt))
        per["gam"].append((acc["dissipation"][i1] - acc["dissipation"][i0]) / (area * dt))
        if "collisions" in acc:
            per["coll"].append((acc["collisions"][i1] - acc["collisions"][i0]) / (area * dt))
    arr = {k: np.array(v) for k, v in per.items() if len(v)}
    # as in the profiles: no T_frame where the slabs hold too few disks per frame
    arr["T_frame"][:, too_few_disks(grid, L, arr["n"].mean(0))] = np.nan
    nbk = len(arr["n"])
    mean = {k: v.mean(0) for k, v in arr.items()}
    err = {k: v.std(0, ddof=1) / math.sqrt(nbk) for k, v in arr.items()}
    n = mean["n"]
    cum = np.cumsum(n * h)
    weight = g * (cum - 0.5 * n * h - 0.5 * cum[-1])
    sxy = mean["sxy_kin"] + mean["sxy_col"]
    syy = mean["syy_kin"] + mean["syy_col"]
    du, du_err = block_gradient(arr["u"], ys)
    T = mean["T"]
    out = {
        "y": ys, "n": n / N_MAX, "n_err": err["n"] / N_MAX, "T": T, "T_err": err["T"],
        "u": mean["u"], "shear_rate": du,
        "sigma_xy": sxy, "sigma_xy_err": np.hypot(err["sxy_kin"], err["sxy_col"]),
        "sigma_xy_weight": weight,
        "p": syy, "p_err": np.hypot(err["syy_kin"], err["syy_col"]),
        "Gamma": mean["gam"], "Gamma_err": err["gam"],
        "Z": syy / (n * T), "G": mean["gam"] / (math.sqrt(math.pi) * (1 - r * r) * n**2
                                                  * T**1.5) if r < 1 else np.full(nb, np.nan),
        "F_eta": np.abs(weight) / np.maximum(np.abs(du), 1e-300) / (0.5 * np.sqrt(T / math.pi)),
        "t_window": [float(times[first]), float(times[-1])], "blocks": nbk, "r": r,
    }
    # F_eta is a measurement only where the shear rate is resolved (|u'| > 3 sigma); elsewhere
    # (the plug, the centre) the data give a lower bound, eta >= |sigma_xy| / (|u'| + 3 sigma)
    out["shear_rate_err"] = du_err
    resolved = np.abs(du) > 3 * du_err
    eta0 = 0.5 * np.sqrt(T / math.pi)
    out["F_eta_lower_bound"] = np.where(resolved, np.nan,
                                        np.abs(weight) / (np.abs(du) + 3 * du_err) / eta0)
    out["F_eta"] = np.where(resolved, out["F_eta"], np.nan)
    # errors of the scaled functions from the block errors of what they are made of (the
    # weight is known exactly up to the density's error, which is far smaller than these)
    rel_T = err["T"] / np.maximum(T, 1e-300)
    # Z and G: the scatter of the per-block values (p, n, T and Gamma of one block are
    # correlated, which a propagation of their separate errors would miss)
    with np.errstate(divide="ignore", invalid="ignore"):
        Z_b = (arr["syy_kin"] + arr["syy_col"]) / (arr["n"] * arr["T"])
        G_b = (arr["gam"] / (math.sqrt(math.pi) * (1 - r * r) * arr["n"] ** 2 * arr["T"] ** 1.5)
               if r < 1 else np.full_like(Z_b, np.nan))
    out["Z_err"] = Z_b.std(0, ddof=1) / math.sqrt(nbk)
    out["G_err"] = G_b.std(0, ddof=1) / math.sqrt(nbk)
    out["F_eta_err"] = np.abs(out["F_eta"]) * np.sqrt(
        (du_err / np.maximum(np.abs(du), 1e-300)) ** 2 + (0.5 * rel_T) ** 2)
    out.update(_heat_conductivity(arr, ys, weight, h, T))
    out["T_frame"], out["T_frame_err"] = mean["T_frame"], err["T_frame"]
    out.update(_collisions(arr, mean, err, r, nb))
    return out


def _collisions(arr, mean, err, r, nb) -> dict:
    """The collision rate per area and time, chi_c, T_c/T and T_c/T_frame (module docstring)
    with block errors (the scatter of the per-block values); NaN for a run without collision
    sums."""
    if "coll" not in arr:
        nan = np.full(nb, np.nan)
        return {k: nan for k in ("collision_rate", "collision_rate_err", "chi_c", "chi_c_err",
                                 "T_c_over_T", "T_c_over_T_err", "T_c_over_T_frame",
                                 "T_c_over_T_frame_err")}
    nbk = arr["coll"].shape[0]
    with np.errstate(divide="ignore", invalid="ignore"):
        chi_b = arr["coll"] / (math.sqrt(math.pi) * arr["n"] ** 2 * np.sqrt(arr["T"]))
        tc_b = (arr["gam"] / ((1 - r * r) * arr["T"] * arr["coll"]) if r < 1
                else np.full_like(chi_b, np.nan))
        tf_b = tc_b * arr["T"] / arr["T_frame"]
    out = {"collision_rate": mean["coll"], "collision_rate_err": err["coll"]}
    for key, b in (("chi_c", chi_b), ("T_c_over_T", tc_b), ("T_c_over_T_frame", tf_b)):
        b = np.where(np.isfinite(b), b, np.nan)  # a block with an empty slab
        out[key], out[key + "_err"] = b.mean(0), b.std(0, ddof=1) / math.sqrt(nbk)
    return out


def block_gradient(u_blocks, ys):
    """du/dy (or any profile's gradient) and its standard error, from the block scatter.

    ``u_blocks`` holds one velocity profile per block (rows). The error is that of the
    derived quantity itself, the block-to-block scatter of the finite-difference gradient
    over sqrt(blocks), not the gradient of the error of u (which vanishes wherever the error
    of u is uniform).

    >>> ys = np.arange(5.0)
    >>> du, err = block_gradient(np.array([2 * ys, 2 * ys + [0, 1, 0, 1, 0]]), ys)
    >>> du.round(3).tolist(), err.round(3).tolist()
    ([2.5, 2.0, 2.0, 2.0, 1.5], [0.5, 0.0, 0.0, 0.0, 0.5])
    """
    u_blocks = np.atleast_2d(np.asarray(u_blocks, dtype=float))
    du_b = np.gradient(u_blocks, ys, axis=1)
    nbk = du_b.shape[0]
    return du_b.mean(0), du_b.std(0, ddof=1) / math.sqrt(nbk)


def _centre_cumulative(src, ys, h):
    """int_0^y src dy' at the slab centres (midpoint rule from the left wall, minus y = 0)."""
    c = np.cumsum(src * h, axis=-1) - 0.5 * src * h
    c0 = np.array([np.interp(0.0, ys, row) for row in np.atleast_2d(c)])
    return c - (c0[:, None] if c.ndim == 2 else c0[0])


def _heat_conductivity(arr, ys, weight, h, T) -> dict:
    """kappa from the energy balance (kappa T')' = Gamma - eta u'^2 of the steady channel.

    The heat flux J = kappa T' vanishes at the centre by symmetry, so J(y) is the integral from
    0 to y of the dissipation minus the viscous heating, the latter |sigma_xy u'| with sigma_xy
    the weight the slab carries (exact). Per block: J and T'; their block means and errors give
    kappa = J / T' and F_k = kappa / kappa0, kappa0 = 2 sqrt(T/pi). Slabs where T' is not
    resolved (within 3 errors of 0: the centre) or kappa <= 0 are NaN.
    """
    nbk = arr["u"].shape[0]
    du_b = np.gradient(arr["u"], ys, axis=1)
    dT_b = np.gradient(arr["T"], ys, axis=1)
    J_b = _centre_cumulative(arr["gam"] - np.abs(weight[None, :] * du_b), ys, h)
    J, J_err = J_b.mean(0), J_b.std(0, ddof=1) / math.sqrt(nbk)
    dT, dT_err = dT_b.mean(0), dT_b.std(0, ddof=1) / math.sqrt(nbk)
    kappa = J / np.where(dT == 0, np.nan, dT)
    ok = (np.abs(dT) > 3 * dT_err) & (kappa > 0)
    F_k = np.where(ok, kappa / (2 * np.sqrt(T / math.pi)), np.nan)
    F_k_err = np.abs(F_k) * np.sqrt((J_err / np.maximum(np.abs(J), 1e-300)) ** 2
                                    + (dT_err / np.maximum(np.abs(dT), 1e-300)) ** 2)
    return {"heat_flux": J, "heat_flux_err": J_err, "dT_dy": dT, "dT_dy_err": dT_err,
            "kappa": np.where(ok, kappa, np.nan), "F_k": F_k, "F_k_err": F_k_err}


def verdict(m: dict, bulk_margin: float = 3.0) -> dict:
    """rms log-deviation of measured Z, G, F_eta from each closure over the bulk slabs."""
    from hydro.closures import available, get

    H = m["y"][-1] - m["y"][0] + (m["y"][1] - m["y"][0])
    bulk = np.abs(m["y"]) < H / 2 - bulk_margin
    res = {}
    for name in available():
        c = get(name)
        n = np.clip(m["n"], 1e-6, 0.999)
        row = {}
        for key, _ in FUNCTIONS:
            if key not in m:
                continue
            fun = getattr(c, key)
            meas = np.asarray(m[key], dtype=float)
            ok = bulk & np.isfinite(meas) & (meas > 0) & (n < 0.99)
            if key == "F_eta":
                ok &= n < 0.78  # diverges at n_eta
            if np.count_nonzero(ok) < 2:
                row[key] = None
                continue
            row[key] = float(np.sqrt(np.mean(np.log(meas[ok] / fun(n[ok])) ** 2)))
        res[name] = row
    return res


#: The scaled functions of MODEL.md section 2 that are measured, with their axis labels.
FUNCTIONS = (("Z", "Z = p/(nT)"), ("G", "G = Gamma/Gamma0"), ("F_eta", "F_eta = eta/eta0"),
             ("F_k", "F_k = kappa/kappa0"))


def draw_closure(ax, closure, key: str, nn, **style) -> None:
    """One closure's scaled function ``key`` against n (F_eta only below n_eta: it diverges)."""
    x = nn[nn < N_ETA] if key == "F_eta" else nn
    ax.plot(x, getattr(closure, key)(x), **style)


def finish_panel(ax, label: str) -> None:
    ax.set_yscale("log")
    ax.set_xlabel("$n/n_{max}$")
    ax.set_ylabel(label)
    ax.set_xlim(0, 1)


def plot_absent(message: str, path) -> None:
    """The figure of a run whose closures were not measured: the reason, in words."""
    from hydro.plots import message_figure

    message_figure("closures not measured: " + message, path)


def plot(m: dict, path, box: dict | None = None) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from hydro.closures import available, get

    fig, axs = plt.subplots(1, len(FUNCTIONS), figsize=(15, 3.6))
    nn = np.linspace(0.01, 0.97, 300)
    for ax, (key, lab) in zip(axs, FUNCTIONS, strict=True):
        if m is not None and key in m:
            ax.errorbar(m["n"], m[key], yerr=m.get(key + "_err"), fmt="o", ms=4, color="C3",
                        elinewidth=0.8, label="EDMD channel (block errors)")
            if key + "_lower_bound" in m:
                ax.plot(m["n"], m[key + "_lower_bound"], "^", ms=4, color="C3", mfc="white",
                        label="lower bound (|u'| < 3 sigma)")
        if box is not None and key in box:
            ax.errorbar(box["n"], box[key], yerr=box.get(key + "_err"), fmt="s", ms=5,
                        color="k", mfc="white", label="EDMD periodic box")
        for i, name in enumerate(available()):
            draw_closure(ax, get(name), key, nn, color=f"C{i}", label=name)
        finish_panel(ax, lab)
    axs[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def to_json(m: dict) -> str:
    return json.dumps({k: (v.tolist() if isinstance(v, np.ndarray) else v)
                       for k, v in m.items()}, allow_nan=True)
