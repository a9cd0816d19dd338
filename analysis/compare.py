"""MD profiles against the hydrodynamic solution of the same scene.

The hydro solution (``plugflow hydro scene``) is scaled with the filled width H_hydro
(plugflow.scene); it is mapped to MD units (y H_hydro, n n_max, u sqrt(g H_hydro),
T g H_hydro) and interpolated onto the MD grid. Only MD points inside the filled width are
compared.
"""

from __future__ import annotations

import numpy as np

from .coarse import Profiles

#: The comparison's numbers whose spread over the width conventions is its systematic error
SYSTEMATIC_KEYS = ("n_rms_relative", "u_rms_relative", "T_rms_relative", "flow_rate_hydro",
                   "u_center_hydro", "T_center_hydro", "T_wall_hydro", "plug_width_hydro",
                   "P_hydro")


def _profiles_against(p: Profiles, hyd: dict, H_hydro: float) -> dict:
    """rms differences, flow rates, centre-line and wall values: MD against one hydro state."""
    inside = np.abs(p.y) <= 0.5 * H_hydro
    out = {"plug_width_hydro": hyd["plug_width"], "phases_hydro": hyd["phases"]}
    for k in ("n", "u", "T"):
        h = np.interp(p.y[inside], hyd["y"], hyd[k])
        m = getattr(p, k)[inside]
        d = m - h
        scale = max(np.max(np.abs(h)), 1e-300)
        out[f"{k}_rms"] = float(np.sqrt(np.mean(d * d)))
        out[f"{k}_max"] = float(np.max(np.abs(d)))
        out[f"{k}_rms_relative"] = float(np.sqrt(np.mean(d * d)) / scale)
    y = p.y[inside]
    out["flow_rate_md"] = float(np.trapezoid(p.n[inside] * p.u[inside], y))
    out["flow_rate_hydro"] = float(np.trapezoid(np.interp(y, hyd["y"], hyd["n"] * hyd["u"]), y))
    out["u_center_hydro"] = float(np.interp(0.0, hyd["y"], hyd["u"]))
    out["T_center_hydro"] = float(np.interp(0.0, hyd["y"], hyd["T"]))
    out["T_wall_hydro"] = float(hyd["T"][-1])
    out["P_hydro"] = float(hyd.get("P", float("nan")))
    return out


def compare(p: Profiles, hyd: dict, H_hydro: float, plug: dict,
            wall_normal_stress: float | None = None, series: dict | None = None) -> dict:
    """MD against the hydro state ``hyd`` (:func:`hydro.io.load_hydro`).

    ``systematic``: for each of :data:`SYSTEMATIC_KEYS`, half the range of its values over the
    width conventions in ``hyd["conventions"]`` (where the hydro's walls lie), the
    comparison's systematic error; null where fewer than two conventions converged.
    """
    out = {"boundary": hyd.get("boundary", "no-slip"), "closure": hyd.get("closure"),
           "plug_width_md_area_fraction": plug["area_fraction"],
           "plug_width_md_shear": plug["shear"]}
    out.update(_profiles_against(p, hyd, H_hydro))
    # P: the MD's wall normal stress (the EDMD's wall impulses; null for other engines)
    out["P_md"] = wall_normal_stress
    out["u_center_md"] = float(np.interp(0.0, p.y, p.u))
    out["T_center_md"] = float(np.interp(0.0, p.y, p.T))
    out["nu_center_md"] = float(np.interp(0.0, p.y, p.area_fraction))
    out["nu_center_md_err"] = float(np.interp(0.0, p.y, p.n_err) * np.pi / 4)
    # statistical errors of the MD's numbers, from the block errors of the profiles (slabs
    # taken as independent: the block errors of neighbouring slabs are positively
    # correlated, so the flow rate's error is a lower estimate by up to sqrt(slabs per
    # correlation length), about 2 here)
    inside = np.abs(p.y) <= 0.5 * H_hydro
    dy = p.y[1] - p.y[0]
    out["flow_rate_md_err"] = float(dy * np.sqrt(np.sum((p.n * p.u_err) ** 2
                                                       + (p.u * p.n_err) ** 2, where=inside)))
    out["u_center_md_err"] = float(np.interp(0.0, p.y, p.u_err))
    # with the per-frame series of a trajectory (plugflow profiles: "series"), the errors of Q
    # and u0 come from them, autocorrelation included (plugflow.steady.mean_error): the slab
    # blocks above understate them (docs/errors.md); the block estimates are kept beside
    out["error_source"] = "slab blocks"
    if series:
        out["flow_rate_md_err_blocks"] = out["flow_rate_md_err"]
        out["u_center_md_err_blocks"] = out["u_center_md_err"]
        for key, name in (("flow_rate_md", "flow_rate"), ("u_center_md", "u_center")):
            s = series.get(name) or {}
            if s.get("err") is not None and np.isfinite(s["err"]) and s.get("mean"):
                out[key + "_err"] = float(abs(out[key]) * s["err"] / abs(s["mean"]))
        out["error_source"] = "time series"
    out["T_center_md_err"] = float(np.interp(0.0, p.y, p.T_err))
    # the MD's temperature in the slab next to each wall (its own width convention does not
    # matter here: the first slab holding disks)
    lo, hi = first_layers(p)
    out["T_wall_md"] = float(0.5 * (p.T[lo] + p.T[hi]))
    out["T_wall_md_err"] = float(0.5 * np.hypot(p.T_err[lo], p.T_err[hi]))
    per = {}
    for name, hc in (hyd.get("conventions") or {}).items():
        if hc is not None:
            per[name] = _profiles_against(p, hc, hc["H"])
    out["conventions"] = {name: {k: v[k] for k in SYSTEMATIC_KEYS} for name, v in per.items()}
    # other closures and wall conditions, against the same MD (statistical errors as above)
    out["variants"] = {name: (_profiles_against(p, hv, H_hydro) if hv is not None else None)
                       for name, hv in (hyd.get("variants") or {}).items()}
    out["systematic"] = {
        k: (0.5 * (max(v[k] for v in per.values()) - min(v[k] for v in per.values()))
            if len(per) >= 2 else None) for k in SYSTEMATIC_KEYS}
    return out


def first_layers(p: Profiles) -> tuple[int, int]:
    """Slab indices of the first layer of disks at each wall: the outermost slabs holding over
    5 % of the peak density."""
    held = np.flatnonzero(p.n > 0.05 * np.max(p.n))
    return int(held[0]), int(held[-1])


def gibbs_wall_position(p: Profiles, H: float, fit=(3.0, 8.0)) -> float:
    """Where a continuous density must end to hold the MD's mass: distance from the wall line.

    The MD density, layered and falling to zero at the wall, is replaced by the straight line
    fitted to it ``fit`` d from the wall (both walls averaged); the wall position z_w is where
    that line, integrated from z_w to fit[1], holds the same number of disks as the MD profile
    (a Gibbs dividing surface). Used to place the hydro's wall (docs/boundary_conditions.md).
    """
    z = p.y + 0.5 * H
    n = 0.5 * (p.n + p.n[::-1])  # both walls
    dz = z[1] - z[0]
    sel = (z > fit[0]) & (z < fit[1])
    c1, c0 = np.polyfit(z[sel], n[sel], 1)
    near = z + 0.5 * dz <= fit[1] + 1e-9
    mass = np.sum(n[near]) * dz
    top = float(z[near][-1] + 0.5 * dz)
    # int_zw^top (c0 + c1 z) dz = mass: a quadratic in zw
    A = c0 * top + 0.5 * c1 * top * top - mass
    if abs(c1) < 1e-12:
        return float(top - mass / c0)
    disc = c0 * c0 + 2 * c1 * A
    return float((-c0 + np.sqrt(max(disc, 0.0))) / c1)


def wall_conditions(p: Profiles, scene: dict, wall_normal_stress: float, g: float = 1.0):
    """The rough wall's slip law measured in the MD (docs/boundary_conditions.md).

    S, the shear stress on each wall, is the weight it carries, g N / (2 L) (exact in a steady
    state); N is the MD's wall normal stress. The slip u_s and temperature T_s are those of the
    first layer of disks (the first slab, from each wall, holding over 5 % of the peak
    density; both walls averaged). Returned: the measured S/N against the friction law's
    Phi(u_s / sqrt(T_s)), and the measured u_s against the slip the law gives for the measured
    S/N, sqrt(T_s) Phi^-1(S/N).
    """
    from hydro.walls import kinetic, rough_wall_spacing

    if scene.get("walls") != "rough" or not np.isfinite(wall_normal_stress):
        return None
    law = kinetic(scene["hydro"]["eps"], rough_wall_spacing(scene["L"]))
    S = g * scene["N"] / (2.0 * scene["L"])
    lo, hi = first_layers(p)
    u_s = 0.5 * (p.u[lo] + p.u[hi])
    T_s = 0.5 * (p.T[lo] + p.T[hi])
    s = u_s / np.sqrt(T_s)
    ratio = S / wall_normal_stress
    return {"shear_stress": S, "normal_stress": wall_normal_stress,
            "wall_position_md": gibbs_wall_position(p, scene["H"]),
            "friction_md": ratio, "friction_law": float(law.friction(s)),
            "slip_md": float(u_s), "slip_law": float(np.sqrt(T_s) * law.slip_for(ratio)),
            "T_layer": float(T_s), "layer_distance_from_wall_line": float(0.5 * scene["H"]
                                                                      + p.y[lo])}


def read_insitu(path, dt: float):
    """Blocks of a LAMMPS ``fix ave/chunk`` file: (times, coords, columns per block)."""
    times, blocks, coord = [], [], None
    lines = [ln for ln in open(path) if not ln.startswith("#")]
    i = 0
    while i < len(lines):
        head = lines[i].split()
        if len(head) < 2:
            i += 1
            continue
        step, nchunk = int(head[0]), int(head[1])
        rows = np.array([[float(x) for x in ln.split()] for ln in lines[i + 1:i + 1 + nchunk]])
        i += 1 + nchunk
        if rows.shape[0] != nchunk:
            break  # a cut last block
        times.append(step * dt)
        coord = rows[:, 1]
        blocks.append(rows[:, 3:])
    return np.array(times), coord, np.array(blocks)


def insitu_crosscheck(p: Profiles, path, dt: float) -> dict:
    """LAMMPS' in-situ slab profiles (1 d bins, bin-mean velocity subtracted) against the
    post-hoc coarse-graining, over the same steady window: rms differences of n and u."""
    t, y, blk = read_insitu(path, dt)
    sel = (t >= p.t_window[0] - 1e-9) & (t <= p.t_window[1] + 1e-9)
    if not np.any(sel):
        return {"insitu_blocks": 0}
    m = blk[sel].mean(axis=0)  # columns: density/number, vx, vx^2, vy^2
    n_in, u_in = m[:, 0], m[:, 1]
    inside = (p.y >= y.min()) & (p.y <= y.max())
    n_i = np.interp(p.y[inside], y, n_in)
    u_i = np.interp(p.y[inside], y, u_in)
    return {"insitu_blocks": int(sel.sum()),
            "insitu_n_rms_relative": float(np.sqrt(np.mean((n_i - p.n[inside]) ** 2))
                                           / max(p.n.max(), 1e-300)),
            "insitu_u_rms_relative": float(np.sqrt(np.mean((u_i - p.u[inside]) ** 2))
                                           / max(np.abs(p.u).max(), 1e-300))}
