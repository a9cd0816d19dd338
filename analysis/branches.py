"""MD plug widths on the hydro's w(R) for every closure and wall condition (the seed's Fig. 3).

The MD scenes of one study share the geometry (N, f, L/H: so H, the filled width, f_hydro and
eps are fixed) and differ in r, hence in R. For each closure and wall condition the hydro's
plug branch w(R) and the phase border R_c at that f and eps are traced by the hydro stage
(``plugflow hydro branch``; the kinetic wall conditions depend on eps, MODEL.md section 2a)
and read here; the MD points are the plug widths of the scenes' ``compare.json`` files.

The MD's own border: the R where the centre area fraction, interpolated linearly in R between
the scenes around it, reaches 0.71; its error from the centre values' statistical errors.

The test of bistability (:func:`pairs`): a scene run twice, from the random start and from a
plug, is bistable at its R if the two runs end apart: their centre area fractions or their
centre-line velocities differ by more than :data:`APART_SIGMA` standard errors of the
difference.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from plugflow.io import read_json
from plugflow.scene import NU_ETA

#: two runs of one scene are apart beyond this many standard errors of their difference: with
#: Gaussian errors a same-state pair exceeds it with probability 0.0027 per quantity, i.e.
#: about 3 % over a study of six pairs and two quantities (the errors are the series errors
#: of ``plugflow compare``, which do not understate: docs/errors.md)
APART_SIGMA = 3.0


def load_points(paths, start: str = "random") -> list[dict]:
    """MD points (R, w over the filled width with errors, centre area fraction) per file."""
    pts = []
    for p in paths:
        d = read_json(p, "comparison", needs=("scene", "md"))
        sc, md, c = d["scene"], d["md"], d.get("comparison") or {}
        hp = sc["hydro"]
        pw = md["plug_width"]
        pts.append({
            "source": str(p), "start": start, "engine": d["engine"], "r": sc["r"],
            "R": hp["R"], "f": hp["f"], "eps": hp["eps"], "N": sc["N"],
            "L_over_H": sc["L_over_H"], "walls": sc["walls"], "H": hp["H"], "L": sc["L"],
            "w_nu": pw["area_fraction"] / hp["H"], "w_nu_err": pw["area_fraction_err"] / hp["H"],
            "w_shear": pw["shear"] / hp["H"], "w_shear_err": pw["shear_err"] / hp["H"],
            "nu_center": c.get("nu_center_md"), "nu_center_err": c.get("nu_center_md_err"),
            "u0": c.get("u_center_md"), "u0_err": c.get("u_center_md_err"),
            "window": md.get("averaging_window"),
            "steady": bool(md.get("steady_state_reached")),
        })
    return sorted(pts, key=lambda x: x["R"])


def md_border(points: list[dict]) -> dict | None:
    """R where the MD centre area fraction reaches 0.71 (linear in R between scenes)."""
    pts = [p for p in points if p["nu_center"] is not None]
    for a, b in zip(pts, pts[1:], strict=False):
        if a["nu_center"] < NU_ETA <= b["nu_center"]:
            t = (NU_ETA - a["nu_center"]) / (b["nu_center"] - a["nu_center"])
            R = a["R"] + t * (b["R"] - a["R"])
            # error: both centre values' errors moved through the interpolation
            slope = (b["nu_center"] - a["nu_center"]) / (b["R"] - a["R"])
            err = math.hypot((1 - t) * (a["nu_center_err"] or 0.0),
                             t * (b["nu_center_err"] or 0.0)) / slope
            return {"R_c": R, "R_c_err": err, "between": [a["R"], b["R"]]}
    return None


def pairs(random: list[dict], plug: list[dict]) -> dict:
    """Each scene run from both starts (paired by r): the two ends side by side, the difference
    of each quantity in standard errors (``z_nu_center``, ``z_u0``), ``apart`` if either exceeds
    :data:`APART_SIGMA`; ``bistable`` if any pair is apart, None without pairs; the R range
    of the apart pairs (``window``). A plug start with no random start of its r is refused."""
    by_r = {p["r"]: p for p in random}
    out = []
    for q in plug:
        a = by_r.get(q["r"])
        if a is None:
            raise ValueError(f"{q['source']}: a plug start at r = {q['r']} with no random "
                             "start of the same r to compare it with")
        row = {"r": q["r"], "R": q["R"]}
        for key in ("nu_center", "u0"):
            x, y, ex, ey = a[key], q[key], a[f"{key}_err"], q[f"{key}_err"]
            row[key] = {"random": x, "random_err": ex, "plug": y, "plug_err": ey}
            err = math.hypot(ex or 0.0, ey or 0.0)
            row[f"z_{key}"] = (None if x is None or y is None or err == 0
                               else (y - x) / err)
        row["w_nu"] = {"random": a["w_nu"], "random_err": a["w_nu_err"], "plug": q["w_nu"],
                       "plug_err": q["w_nu_err"]}
        row["apart"] = any(z is not None and abs(z) > APART_SIGMA
                           for z in (row["z_nu_center"], row["z_u0"]))
        out.append(row)
    out.sort(key=lambda x: x["R"])
    apart = [x["R"] for x in out if x["apart"]]
    zs = [abs(z) for x in out for z in (x["z_nu_center"], x["z_u0"]) if z is not None]
    return {"pairs": out, "threshold_sigma": APART_SIGMA,
            "bistable": bool(apart) if out else None,
            "window": [min(apart), max(apart)] if apart else None,
            "max_abs_z": max(zs) if zs else None}


def read_branches(paths, f: float, eps: float) -> dict:
    """{"{closure}_{boundary}": {closure, boundary, R, w, stable, R_c, status}} from
    ``plugflow hydro branch --out`` files, each traced at the scenes' f (and, for kinetic
    walls, their eps); a branch of another channel is refused, naming its file."""
    out = {}
    for p in paths:
        b = read_json(p, "plug branch (plugflow hydro branch --out)",
                      needs=("R", "w", "stable", "R_c", "status", "closure", "boundary", "f"))
        if not math.isclose(b["f"], f, rel_tol=1e-9):
            raise ValueError(f"{p}: a branch at f = {b['f']}, the scenes' f is {f}")
        if b["boundary"] == "kinetic" and not math.isclose(b.get("boundary_eps") or 0.0, eps,
                                                           rel_tol=1e-9):
            raise ValueError(f"{p}: kinetic walls at eps = {b.get('boundary_eps')}, the "
                             f"scenes' eps is {eps}")
        c = b["closure"]
        name = f"{Path(c.split(':', 1)[1]).stem if c.startswith('fitted:') else c}_{b['boundary']}"
        out[name] = {"closure": c, "boundary": b["boundary"], "R": list(b["R"]),
                     "w": list(b["w"]), "stable": [bool(x) for x in b["stable"]],
                     "R_c": b["R_c"], "status": b["status"]}
    return out


def study(paths, branch_files, plug_start=()) -> dict:
    """The whole figure's data: MD points (random and plug starts), the MD border, and the
    hydro's branches (``plugflow hydro branch`` files at the scenes' f and eps: the hydro
    stage traces them; `workflow/rules/hydro.smk` rule hydro_md_branch)."""
    pts = load_points(paths)
    plug = load_points(plug_start, start="plug")
    every = pts + plug
    if not every:
        raise ValueError("no compare.json files given")
    geo = {(p["N"], round(p["f"], 9), p["L_over_H"], p["walls"]) for p in every}
    if len(geo) != 1:
        raise ValueError("the scenes of one w(R) figure must share N, f, L/H and walls "
                         f"(got {len(geo)} different geometries)")
    f, eps = every[0]["f"], every[0]["eps"]
    return {"f": f, "eps": eps, "md": pts, "md_plug_start": plug, "md_border": md_border(pts),
            "hysteresis": pairs(pts, plug),
            "branches": read_branches(branch_files, f, eps)}


def plot(data: dict, path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    h = data.get("hysteresis") or {}
    if h.get("pairs"):  # the test of bistability beside the widths: both starts' centre density
        fig, (ax, bx) = plt.subplots(1, 2, figsize=(12.5, 4.8),
                                     gridspec_kw={"width_ratios": [1.5, 1]})
        _pairs_panel(bx, h)
    else:
        fig, ax = plt.subplots(figsize=(7.5, 4.8))
    styles = {"kinetic": "-", "no-slip": "--"}
    for i, (name, b) in enumerate(sorted(data["branches"].items())):
        col = f"C{i // 2 + 2}"
        R = np.asarray(b["R"])
        w = np.asarray(b["w"])
        st = np.asarray(b["stable"], dtype=bool)
        if b["R_c"] is not None:
            ax.plot([0, b["R_c"]], [0, 0], color=col, lw=1.4, ls=styles[b["boundary"]])
        ax.plot(np.where(st, R, np.nan), np.where(st, w, np.nan), color=col, lw=1.4,
                ls=styles[b["boundary"]], label=f"hydro {name.replace('_', ', ')}")
        ax.plot(np.where(~st, R, np.nan), np.where(~st, w, np.nan), color=col, lw=0.8, ls=":")
    for pts, mk, lab in ((data["md"], "s", "random start"),
                         (data["md_plug_start"], "D", "plug start")):
        if not pts:
            continue
        R = [p["R"] for p in pts]
        ax.errorbar(R, [p["w_nu"] for p in pts], yerr=[p["w_nu_err"] for p in pts], fmt=mk,
                    color="C1" if mk == "s" else "C3", ms=6, mfc="white" if mk == "D" else None,
                    label=f"MD ({lab}): area fraction >= 0.71")
        if mk == "s":
            ax.errorbar(R, [p["w_shear"] for p in pts], yerr=[p["w_shear_err"] for p in pts],
                        fmt="o", color="C0", ms=4, mfc="white",
                        label="MD (random start): shear below noise")
    b = data.get("md_border")
    if b:
        ax.axvspan(b["R_c"] - b["R_c_err"], b["R_c"] + b["R_c_err"], color="0.85",
                   label="MD border (centre area fraction 0.71)")
    ax.set_xlabel("$R$ (filled width)")
    ax.set_ylabel("plug width $w/H$")
    Rs = [p["R"] for p in data["md"] + data["md_plug_start"]]
    # from R = 0 unless the scenes crowd near one R (a study of the border alone)
    ax.set_xlim(0 if min(Rs) < 0.5 * max(Rs) else 0.8 * min(Rs), 1.05 * max(Rs))
    ax.set_ylim(bottom=-0.01)
    ax.legend(fontsize=7, loc="upper left")
    title = f"f = {data['f']:.4g}, eps = {data['eps']:.4g}: MD plug widths on the hydro's w(R)"
    if h.get("pairs"):
        n = len(h["pairs"])
        title += (f"\nplug against random start at {n} R: "
                  + (f"apart (> {h['threshold_sigma']:g} sigma) at R = "
                     f"{h['window'][0]:.4g}-{h['window'][1]:.4g}" if h["bistable"]
                     else f"the same state at every R (largest |z| {h['max_abs_z']:.2g})"))
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def _pairs_panel(ax, h: dict) -> None:
    """Centre area fraction against R of the random and the plug start of each scene."""
    R = np.array([p["R"] for p in h["pairs"]])
    span = max(float(np.ptp(R)), 1.0)
    for key, dx, mk, col, lab in (("random", -0.006, "s", "C1", "random start"),
                                  ("plug", 0.006, "D", "C3", "plug start")):
        nan = float("nan")  # a run without a centre value is left out of the panel
        ax.errorbar(R + dx * span, [_or(p["nu_center"][key], nan) for p in h["pairs"]],
                    yerr=[_or(p["nu_center"][f"{key}_err"], 0.0) for p in h["pairs"]], fmt=mk,
                    color=col, ms=6, mfc="white" if key == "plug" else None, capsize=2,
                    label=lab)
    for p in h["pairs"]:
        if p["apart"]:
            ys = [y for y in (p["nu_center"]["random"], p["nu_center"]["plug"]) if y is not None]
            ax.annotate("apart", (p["R"], max(ys) if ys else NU_ETA),
                        textcoords="offset points", xytext=(0, 8), ha="center", fontsize=7)
    ax.axhline(NU_ETA, color="0.5", lw=0.8, ls=":", label=f"area fraction {NU_ETA:g}")
    ax.set_xlabel("$R$ (filled width)")
    ax.set_ylabel("centre area fraction")
    ax.legend(fontsize=7, loc="upper left")
    ax.set_title(f"both starts of each scene (apart: > {h['threshold_sigma']:g} sigma in this "
                 "or in u0)", fontsize=9)


def _or(x, default):
    return default if x is None else x
