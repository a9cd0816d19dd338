"""A closure fitted to the EDMD measurements, and the plug widths it predicts.

The measurements of :mod:`analysis.closures` (per slab of steady channel runs, with block
errors; and homogeneous periodic boxes) are fitted, function by function, with the form of
:class:`hydro.closures.Fitted`: ``enskog``'s Z - 1, G, F_eta_base and F_k times exp(a nu^k).
For each function the fit is a weighted linear least-squares problem in log space,

    log(X_measured / X_enskog) = a nu^k,   weights 1 / (relative error)^2,

solved for a at each k of ``KS``; the k with the smallest chi^2 is kept. The error of a is the
least-squares one, inflated by sqrt(chi^2/dof) where that exceeds 1 (the form does not capture
everything the data resolve, and saying so beats a too-small error bar). A function with fewer
than 3 usable points stays ``enskog``'s; the file lists it under ``not_measured``.

Which points enter: bulk slabs (more than ``bulk_margin`` d from the walls, where the local
closures do not describe the wall layering), finite positive values, n < 0.99; F_eta only where
the shear rate is resolved and n < ``F_ETA_N_MAX`` (below n_eta, see there). Boxes: Z (error:
``BOX_Z_ERROR``) and G (its own error).

The verdict compares enskog, gzb and the fit on the same points (the fit on the data it was
fitted to: its deviation is a floor, not an independent test); the plug-width table sets the
widths of each MD scene's hydro states under each closure (solved by the hydro stage,
``plugflow hydro closure-states``) beside the MD's. Nothing here solves the hydrodynamics.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from plugflow.io import atomic_path, read_json, require_keys
from plugflow.scene import N_ETA, NU_MAX

from .closures import FUNCTIONS, draw_closure, finish_panel

KS = (1.0, 2.0, 3.0, 4.0, 6.0, 8.0)  # exponents tried for each correction exp(a nu^k)
#: F_eta is fitted below this density only. Every closure of the model diverges at n_eta
#: (the shared factor D), while the measured viscosity stays finite there (the plug creeps);
#: points near n_eta would make exp(a nu^k) cancel D and distort the whole fluid range.
F_ETA_N_MAX = 0.72
BOX_Z_ERROR = 0.01  # relative: the box virial Z matches Henderson's EOS to ~1 % (EDMD tests)


def _points(channel: list[dict], box: dict | None, bulk_margin: float = 3.0) -> dict:
    """(n, X, X_err, source) per function, from the channel slabs and the boxes."""
    pts = {k: [] for k, _ in FUNCTIONS}
    for m in channel:
        y = np.asarray(m["y"], float)
        H = y[-1] - y[0] + (y[1] - y[0])
        bulk = np.abs(y) < H / 2 - bulk_margin
        n = np.asarray(m["n"], float)
        for key in pts:
            if key not in m:  # measurements written before F_k was measured
                continue
            x = np.asarray(m[key], float)
            e = np.asarray(m.get(key + "_err", np.full_like(x, np.nan)), float)
            ok = bulk & np.isfinite(x) & (x > 0) & np.isfinite(e) & (e > 0) & (n < 0.99)
            if key == "F_eta":
                ok &= n < F_ETA_N_MAX
            pts[key] += [(float(a), float(b), float(c), "channel")
                         for a, b, c in zip(n[ok], x[ok], e[ok], strict=True)]
    if box is not None:
        for i, n in enumerate(box["n"]):
            pts["Z"].append((float(n), float(box["Z"][i]), BOX_Z_ERROR * float(box["Z"][i]),
                             "box"))
            if np.isfinite(box["G"][i]) and box["G_err"][i] > 0:
                pts["G"].append((float(n), float(box["G"][i]), float(box["G_err"][i]), "box"))
    return pts


def _target(key: str, n, x, e):
    """log(measured / enskog) and its error, for the part the correction multiplies."""
    from hydro.closures import get

    ens = get("enskog")
    if key == "Z":  # the correction multiplies the collisional part Z - 1
        base, meas = ens.Z(n) - 1, x - 1
    elif key == "G":
        base, meas = ens.G(n), x
    elif key == "F_k":
        base, meas = ens.F_k(n), x
    else:  # the measured F_eta includes D; the correction multiplies F_eta_base
        base, meas = ens.F_eta(n), x
    ok = meas > 0
    return ok, np.log(np.where(ok, meas, 1.0) / base), e / np.where(ok, meas, 1.0)


def fit_function(key: str, points: list, ks=KS) -> dict | None:
    """The correction exp(a nu^k) of one function; None without enough points."""
    if len(points) < 3:
        return None
    n, x, e, src = (np.array(v) for v in zip(*points, strict=True))
    ok, y, s = _target(key, n, x, e)
    n, y, s, src = n[ok], y[ok], s[ok], src[ok]
    if len(n) < 3:
        return None
    w = 1.0 / s**2
    nu = NU_MAX * n
    best = None
    for k in ks:
        xk = nu**k
        a = float(np.sum(w * xk * y) / np.sum(w * xk * xk))
        chi2 = float(np.sum(w * (y - a * xk) ** 2))
        if best is None or chi2 < best["chi2"]:
            best = {"a": a, "k": float(k), "chi2": chi2,
                    "a_err_stat": float(1.0 / math.sqrt(np.sum(w * xk * xk)))}
    dof = max(len(n) - 1, 1)
    chi2_dof = best["chi2"] / dof
    chi2_0 = float(np.sum(w * y**2)) / len(n)  # enskog itself (a = 0)
    return {"a": best["a"], "k": best["k"],
            "a_err": best["a_err_stat"] * max(1.0, math.sqrt(chi2_dof)),
            "chi2_dof": chi2_dof, "chi2_dof_enskog": chi2_0, "points": int(len(n)),
            "points_by_source": {str(u): int(np.sum(src == u)) for u in np.unique(src)},
            "n_range": [float(n.min()), float(n.max())]}


def fit(channel: list[dict], box: dict | None = None, bulk_margin: float = 3.0,
        sources: list[str] | None = None) -> dict:
    """The fitted-closure file's content (see :func:`hydro.closures.load_fitted`)."""
    pts = _points(channel, box, bulk_margin)
    params = {key: fit_function(key, pts[key]) for key in pts}
    return {
        "closure": "fitted",
        "form": "X = X_enskog * exp(a nu^k) for X = Z - 1, G, F_eta_base, F_k; a function "
                "without enough points stays enskog's; D(n) kept (eta diverges at n_eta)",
        "params": params,
        "not_measured": [k for k, v in params.items() if v is None],
        "bulk_margin": bulk_margin,
        "box_Z_relative_error": BOX_Z_ERROR,
        "sources": sources or [],
        "box": box,
    }


def deviations(data: dict, channel: list[dict], box: dict | None, path: str) -> dict:
    """rms log-deviation of each closure from the fitted points, per function."""
    from hydro.closures import get

    pts = _points(channel, box, data["bulk_margin"])
    out = {}
    for name in ("enskog", "gzb", "fitted"):
        c = get(f"fitted:{path}") if name == "fitted" else get(name)
        row = {}
        for key, p in pts.items():
            if len(p) < 2:
                row[key] = None
                continue
            n = np.array([q[0] for q in p])
            x = np.array([q[1] for q in p])
            model = getattr(c, key)(n)
            row[key] = float(np.sqrt(np.mean(np.log(x / model) ** 2)))
        out[name] = row
    return out


def read_states(path) -> dict:
    """One scene's ``plugflow hydro closure-states`` file: its summary (boundary, and per
    closure label R_c and the plug widths w) and its compared states (``variants``)."""
    import h5py

    from hydro.io import load_variants
    from plugflow.io import InputError

    try:
        with h5py.File(path, "r") as h5:
            summary = json.loads(h5.attrs["summary"])
    except (OSError, KeyError, ValueError) as exc:
        raise InputError(f"{path} is not a plugflow hydro closure-states file: {exc}") from None
    return {**summary, "variants": load_variants(path)}


def _states_for(compare: dict, states: dict, path) -> dict:
    """The states of ``compare``'s scene (a states file of another scene is refused)."""
    if states["scene"] != run_key(compare):
        raise ValueError(f"{path} holds the hydro states of {states['scene']}, not of "
                         f"{run_key(compare)}: give one states file per --compare, in order")
    return states


def plug_widths(compares: list[dict], states: list[dict], paths=None) -> list[dict]:
    """Per MD scene: the MD plug width and, per closure, R_c(f) and the plug widths of its
    states at the scene's R (units of H), with the scene's own wall conditions (kinetic for
    rough, no-slip for bounce-back walls), as the pipeline's comparison uses them; the hydro
    numbers come from each scene's ``plugflow hydro closure-states`` file (``states``)."""
    rows = []
    for i, (d, st) in enumerate(zip(compares, states, strict=True)):
        st = _states_for(d, st, paths[i] if paths else f"states file {i + 1}")
        sc = d["scene"]
        hp = sc["hydro"]
        pw = d["md"]["plug_width"]
        row = {"engine": d["engine"], "f": hp["f"], "R": hp["R"], "r": sc["r"],
               "N": sc["N"], "w_md": pw["area_fraction"] / hp["H"],
               "w_md_err": pw["area_fraction_err"] / hp["H"], "boundary": st["boundary"]}
        for name in ("enskog", "gzb", "fitted"):
            c = st["closures"].get(name) or {}
            row[f"R_c_{name}"] = c.get("R_c")
            row[f"w_{name}"] = c.get("w")
        rows.append(row)
    return rows


def fitted_comparisons(compares: list[dict], profiles: list, states: list[dict],
                       paths=None) -> list[dict]:
    """Per MD run: its profiles against the fitted closure's hydro state, with each wall
    condition its wall admits (no-slip; and kinetic for rough walls), the numbers of
    ``compare.json`` ``comparison.variants`` (:func:`analysis.compare._profiles_against`).
    The states are those of each scene's ``plugflow hydro closure-states`` file (``fitted``
    among its closures).

    The runs are those the closure was fitted to (their local measurements are its data), so
    these rows are in sample: a floor on the closure's error, not a test of it.
    """
    from .compare import _profiles_against
    from .io import read_profiles

    rows = []
    for i, (d, prof, st) in enumerate(zip(compares, profiles, states, strict=True)):
        where = paths[i] if paths else f"states file {i + 1}"
        st = _states_for(d, st, where)
        sc, hp = d["scene"], d["scene"]["hydro"]
        p, _ = read_profiles(prof)
        variants = {}
        for kind in ["no-slip"] + (["kinetic"] if sc["walls"] == "rough" else []):
            name = f"fitted_{kind}"
            if name not in st["variants"]:
                raise ValueError(f"{where} has no fitted closure's state with {kind} walls "
                                 "(plugflow hydro closure-states --closure ... "
                                 "fitted:FITTED.json)")
            hv = st["variants"][name]
            variants[name] = None if hv is None else _profiles_against(p, hv, hp["H"])
        rows.append({"engine": d["engine"], "scene": run_key(d), "in_sample": True,
                     "variants": variants})
    return rows


def run_key(compare: dict) -> dict:
    """What names a run across files: engine-independent scene numbers and walls."""
    sc = compare["scene"]
    return {k: sc[k] for k in ("r", "f", "N", "L_over_H", "walls")}


BORDER_F = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7)  # densities of the phase borders drawn


def borders(paths) -> dict:
    """The phase borders R_c(f) of ``plugflow hydro border`` JSON files, by closure label."""
    from hydro.closures import closure_label

    out = {}
    for p in paths:
        b = read_json(p, "phase border", needs=("f", "R_c", "closure"))
        out[closure_label(b["closure"])] = {"f": list(b["f"]), "R_c": list(b["R_c"])}
    return out


def phase_plot(bords: dict, rows: list[dict], path: str) -> None:
    """The three phase borders with the MD scenes (filled: the MD shows a plug)."""
    from .plots import borders_with_md

    borders_with_md({k: (b["f"], b["R_c"]) for k, b in bords.items()}, rows, path)


def table(rows: list[dict], dev: dict) -> str:
    """Markdown: the verdict per function, then the plug widths per scene."""
    lines = ["| rms log-deviation | Z | G | F_eta | F_k |", "|---|---|---|---|---|"]
    for name, r in dev.items():
        lab = name + (" (fitted to these points)" if name == "fitted" else "")
        lines.append(f"| {lab} | " + " | ".join("-" if r[k] is None else f"{r[k]:.3f}"
                                               for k in ("Z", "G", "F_eta", "F_k")) + " |")
    lines += ["", "| scene | R | w MD | w enskog | w gzb | w fitted | R_c enskog | R_c gzb | "
              "R_c fitted |", "|---|---|---|---|---|---|---|---|---|"]

    def ws(v):
        return "-" if not v else ", ".join(f"{x:.3f}" for x in v)

    def rc(v):
        return "-" if v is None else f"{v:.4g}"

    for r in rows:
        walls = f" ({r['boundary']} walls)" if r.get("boundary") else ""
        lines.append(f"| {r['engine']} r={r['r']:g} f={r['f']:.3g} N={r['N']}{walls} | "
                     f"{r['R']:.4g} | "
                     f"{r['w_md']:.3f} +- {r['w_md_err']:.3f} | {ws(r['w_enskog'])} | "
                     f"{ws(r['w_gzb'])} | {ws(r['w_fitted'])} | {rc(r['R_c_enskog'])} | "
                     f"{rc(r['R_c_gzb'])} | {rc(r['R_c_fitted'])} |")
    lines += ["", "w: plug width over the filled width H (MD: area fraction >= 0.71); "
              "several values: several steady states."]
    return "\n".join(lines) + "\n"


def plot(data: dict, channel: list[dict], path: str, fitted_path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from hydro.closures import get

    pts = _points(channel, data.get("box"), data["bulk_margin"])
    fig, axs = plt.subplots(1, len(FUNCTIONS), figsize=(15, 3.8))
    nn = np.linspace(0.01, 0.97, 300)
    curves = {"enskog": get("enskog"), "gzb": get("gzb"), "fitted": get(f"fitted:{fitted_path}")}
    for ax, (key, lab) in zip(axs, FUNCTIONS, strict=True):
        for src, fmt, col in (("channel", "o", "C3"), ("box", "s", "k")):
            p = [q for q in pts[key] if q[3] == src]
            if p:
                n, x, e, _ = zip(*p, strict=True)
                ax.errorbar(n, x, yerr=e, fmt=fmt, ms=3.5, color=col, mfc="white",
                            elinewidth=0.7, label=f"EDMD {src} (fitted points)")
        for (name, c), ls in zip(curves.items(), ("-", "--", "-"), strict=True):
            draw_closure(ax, c, key, nn, ls=ls, lw=2.2 if name == "fitted" else 1.2,
                         color={"enskog": "C0", "gzb": "C1", "fitted": "C2"}[name], label=name)
        par = data["params"].get(key)
        if par:
            ax.set_title(f"{key}: a = {par['a']:.3g} +- {par['a_err']:.2g}, k = {par['k']:g}, "
                         f"chi2/dof {par['chi2_dof']:.2g}", fontsize=8)
        ax.axvline(N_ETA, color="0.6", lw=0.8, ls=":")
        finish_panel(ax, lab)
    axs[0].legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _finite(x):
    """JSON has no NaN: a value that is not a finite number (e.g. G of an elastic box) is null."""
    if isinstance(x, dict):
        return {k: _finite(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_finite(v) for v in x]
    if isinstance(x, (float, np.floating)):
        return float(x) if math.isfinite(x) else None
    return x


def write(data: dict, path) -> None:
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(_finite(data), indent=1, default=float, allow_nan=False)
                       + "\n")


def load_measurements(paths) -> list[dict]:
    """The measurements of steady runs; files recorded as ``not_steady`` by
    ``plugflow closures --if-unsteady record`` are left out, with a note on stderr."""
    import sys

    out, skipped = [], []
    for p in paths:
        p = Path(p)
        if not p.is_file():
            raise ValueError(f"closure measurement {p} does not exist")
        data = read_json(p, "closure measurement")
        if data.get("status") == "not_steady":
            skipped.append(p)
            print(f"closure-fit: {p} left out: {data.get('message', 'not steady')}",
                  file=sys.stderr)
            continue
        out.append(require_keys(data, p, "closure measurement", ("n", "r")))
    if not out:
        raise ValueError(f"none of the {len(skipped)} closure measurements comes from a steady "
                         "run; nothing to fit")
    return out


def table_html(md: str, title: str) -> str:
    """The Markdown tables of :func:`table` as one HTML page (for the Snakemake report)."""
    import html

    parts, rows = [f"<h3>{html.escape(title)}</h3>"], []

    def flush():
        if rows:
            head, *body = rows
            parts.append("<table><tr>" + "".join(f"<th>{html.escape(c)}</th>" for c in head)
                         + "</tr>" + "".join("<tr>" + "".join(f"<td>{html.escape(c)}</td>"
                                                               for c in r) + "</tr>"
                                             for r in body) + "</table>")
            rows.clear()

    for line in md.splitlines():
        if line.startswith("|"):
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if not all(set(c) <= set("-") for c in cells):
                rows.append(cells)
        else:
            flush()
            if line.strip():
                parts.append(f"<p>{html.escape(line)}</p>")
    flush()
    return ("<html><head><meta charset='utf-8'><style>table{border-collapse:collapse;"
            "font:12px sans-serif;margin-bottom:12px}td,th{border:1px solid #999;"
            "padding:3px 6px}</style></head><body>" + "".join(parts) + "</body></html>\n")

