"""The report's summary table: one row per (scene, engine)."""

from __future__ import annotations

import html
import json
from pathlib import Path

from plugflow.io import atomic_path

COLUMNS = ["engine", "r", "f", "N", "L/H", "R", "steady", "hydro walls", "phases (hydro)",
           "w hydro / d",
           "w MD (nu >= 0.71) / d", "w MD (shear) / d", "n rms rel.", "u rms rel.",
           "T rms rel.", "Q MD", "Q hydro", "MD CPU s", "peak overlap / d", "profiles from",
           "note"]


def _fmt(x, nd=3):
    if x is None:
        return "-"
    if isinstance(x, bool):
        return "yes" if x else "NO"
    if isinstance(x, float):
        return f"{x:.{nd}g}"
    return str(x)


def summary_table(paths, out) -> list:
    rows = []
    for p in paths:
        d = json.loads(Path(p).read_text())
        sc, md, cmp_ = d["scene"], d["md"], d.get("comparison") or {}
        pw = md["plug_width"]
        cost = md.get("md_cpu_seconds")
        rows.append([
            d["engine"], sc["r"], sc["f"], sc["N"], sc["L_over_H"], sc["hydro"]["R"],
            md["steady_state_reached"], cmp_.get("boundary"), cmp_.get("phases_hydro"),
            cmp_.get("plug_width_hydro"),
            f"{pw['area_fraction']:.3g} ± {pw['area_fraction_err']:.2g}",
            f"{pw['shear']:.3g} ± {pw['shear_err']:.2g}", cmp_.get("n_rms_relative"),
            cmp_.get("u_rms_relative"), cmp_.get("T_rms_relative"), cmp_.get("flow_rate_md"),
            cmp_.get("flow_rate_hydro"), cost, md.get("max_overlap_over_d"),
            # what the pipeline picked: post-hoc coarse-graining of a trajectory, or the
            # engine's in-situ slab averages (lammps.output: profiles)
            "in-situ slabs" if md.get("source") == "in-situ" else "trajectory",
            d.get("note", ""),
        ])
    head = "".join(f"<th>{html.escape(c)}</th>" for c in COLUMNS)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(_fmt(v))}</td>" for v in r) + "</tr>"
                   for r in rows)
    doc = (f"<html><head><meta charset='utf-8'><style>table{{border-collapse:collapse;"
           f"font:12px sans-serif}}td,th{{border:1px solid #999;padding:3px 6px}}</style>"
           f"</head><body><table><tr>{head}</tr>{body}</table></body></html>\n")
    with atomic_path(out) as tmp:
        tmp.write_text(doc)
    return rows


def _pm(x, err=None, nd=3):
    if x is None:
        return "-"
    return f"{x:.{nd}g}" + (f" ± {err:.2g}" if err is not None else "")


def comparison_markdown(paths) -> str:
    """Per scene and engine, MD against every hydro variant (closure x wall conditions).

    Columns: u0, flow rate Q, T at the wall, plug width (MD: area-fraction criterion) and the
    relative rms deviations of u and T. MD numbers carry their statistical errors; the scene's
    own hydro state (first row of a block) its systematic error from the hydro's wall
    position (``comparison.systematic``); the variants are solved at the primary width.
    """
    lines = []
    for p in paths:
        d = json.loads(Path(p).read_text())
        sc, md, c = d["scene"], d["md"], d.get("comparison")
        if not c:
            continue
        pw = md["plug_width"]
        sy = c.get("systematic") or {}
        lines += [f"**{d['engine']}: r = {sc['r']}, f = {sc['f']}, N = {sc['N']}, "
                  f"L/H = {sc['L_over_H']}, {sc['walls']} walls** (R = {sc['hydro']['R']:.4g}, "
                  f"hydro width {sc['hydro']['H']:.4g} d)", "",
                  "| | u0 | Q | T wall | w / d | u rms rel. | T rms rel. |",
                  "|---|---|---|---|---|---|---|",
                  f"| MD ± stat. | {_pm(c['u_center_md'], c.get('u_center_md_err'))} | "
                  f"{_pm(c['flow_rate_md'], c.get('flow_rate_md_err'), 4)} | "
                  f"{_pm(c.get('T_wall_md'), c.get('T_wall_md_err'))} | "
                  f"{_pm(pw['area_fraction'], pw['area_fraction_err'])} | | |"]
        rows = [(f"hydro ({c.get('closure', '?')}, {c['boundary']}) ± sys.", c, sy)]
        rows += [(f"hydro ({k.replace('_', ', ')})", v, {}) for k, v in
                 sorted((c.get("variants") or {}).items()) if v is not None]
        for label, v, e in rows:
            lines.append(
                f"| {label} | {_pm(v['u_center_hydro'], e.get('u_center_hydro'))} | "
                f"{_pm(v['flow_rate_hydro'], e.get('flow_rate_hydro'), 4)} | "
                f"{_pm(v.get('T_wall_hydro'), e.get('T_wall_hydro'))} | "
                f"{_pm(v['plug_width_hydro'], e.get('plug_width_hydro'))} | "
                f"{_pm(v['u_rms_relative'], e.get('u_rms_relative'), 2)} | "
                f"{_pm(v['T_rms_relative'], e.get('T_rms_relative'), 2)} |")
        lines.append("")
    return "\n".join(lines)
