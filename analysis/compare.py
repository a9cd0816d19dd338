"""MD profiles against the hydrodynamic solution of the same scene.

The hydro solution (``plugflow hydro scene``) is scaled with the filled width H_hydro
(plugflow.scene); it is mapped to MD units (y H_hydro, n n_max, u sqrt(g H_hydro),
T g H_hydro) and interpolated onto the MD grid. Only MD points inside the filled width are
compared.
"""

from __future__ import annotations

import numpy as np

from .coarse import Profiles


def compare(p: Profiles, hyd: dict, H_hydro: float, plug: dict) -> dict:
    inside = np.abs(p.y) <= 0.5 * H_hydro
    out = {"boundary": hyd.get("boundary", "no-slip"),
           "phases_hydro": hyd["phases"], "plug_width_hydro": hyd["plug_width"],
           "plug_width_md_area_fraction": plug["area_fraction"],
           "plug_width_md_shear": plug["shear"]}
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
    out["u_center_md"] = float(np.interp(0.0, p.y, p.u))
    out["u_center_hydro"] = float(np.interp(0.0, hyd["y"], hyd["u"]))
    out["T_center_md"] = float(np.interp(0.0, p.y, p.T))
    out["T_center_hydro"] = float(np.interp(0.0, hyd["y"], hyd["T"]))
    return out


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
