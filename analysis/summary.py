"""The report's summary table: one row per (scene, engine)."""

from __future__ import annotations

import html
import json

from plugflow.io import atomic_path, read_json

COLUMNS = ["engine", "r", "f", "N", "L/H", "R", "steady", "hydro walls", "phases (hydro)",
           "w hydro / d", "sinuous wave (power / noise)",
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


def _wave(md: dict) -> str:
    """The frame-by-frame sinuous-mode test of the run (analysis/waves.py)."""
    w = (md.get("waves") or {}).get("sinuous")
    if not w:
        return "-"
    if not w["detected"]:
        return f"{w['power_ratio']:.3g} (none)"
    speed = (f", speed {w['speed']:.3g} (gd)^1/2" if w.get("speed_resolved") and
             w.get("speed") is not None else "")
    return f"{w['power_ratio']:.3g} (k = {w['k']}, amplitude {w['amplitude']:.2g} d{speed})"


def _fitted_rows(fitted) -> dict:
    """{(engine, scene key): variants} from ``plugflow closure-table``'s ``comparisons``."""
    if not fitted:
        return {}
    d = read_json(fitted, "fitted-closure table (plugflow closure-table --profiles --out)",
                  needs=("params", "comparisons"))
    return {(c["engine"], json.dumps(c["scene"], sort_keys=True)): c["variants"]
            for c in d.get("comparisons", [])}


def _pct(x) -> str:
    return "-" if x is None else f"{100 * x:.2g} %"


def errors_table(paths, settings) -> str:
    """HTML: per run, the errors the error model predicted before it (``plugflow settings``
    files, beside each compare.json) and those the run reached (compare.json's
    ``md.errors_reached``); empty without settings files."""
    from pathlib import Path

    from .errors import QUANTITIES

    by_dir = {Path(s).resolve().parent: read_json(s, "run settings",
                                                  needs=("engine", "t_end", "errors"))
              for s in settings or []}
    rows = []
    for p in paths:
        st = by_dir.get(Path(p).resolve().parent)
        if st is None:
            continue
        d = read_json(p, "comparison", needs=("scene", "md", "engine"))
        sc, got = d["scene"], d["md"].get("errors_reached") or {}
        cells = [d["engine"], f"r = {sc['r']:g}, f = {sc['f']:g}, N = {sc['N']}, "
                 f"L/H = {sc['L_over_H']:g}, {sc['walls']}",
                 "-" if st.get("target") is None else f"{st['target']:.3g}",
                 f"{st['t_end']:g} / {st['frame_interval']:g}"]
        diff = _against_edmd(p, d, paths)
        for X in QUANTITIES:
            a, b = st["errors"].get(X), got.get(X)
            mark = " (over)" if a is not None and b is not None and b > a else ""
            cells.append(f"{_pct(a)} / {_pct(b)}{mark}" + (f" / {_pct(diff[X])}" if diff else ""))
        cells.append(st.get("why", ""))
        rows.append(cells)
    if not rows:
        return ""
    head = ["engine", "scene", "target", "t_end / frames"] + [
        f"{X} predicted / reached (/ from EDMD)" for X in QUANTITIES] + ["chosen because"]
    return ("<h2>Errors: predicted before the run against reached</h2><p>Relative errors "
            "(docs/errors.md): Q and u0 from their per-frame series, the n, u, T profiles as "
            "the rms of the slabs' block errors over the profile's maximum. The prediction "
            "is an upper envelope (one run in ten may exceed it); it is statistical only "
            "(no systematic error of an engine's settings). For a LAMMPS run beside an EDMD "
            "run of the same scene, the third number is their difference in the same "
            "measure: both runs' statistical errors and the soft disks' systematic one.</p>"
            "<table><tr>"
            + "".join(f"<th>{html.escape(h)}</th>" for h in head) + "</tr>"
            + "".join("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in r) + "</tr>"
                      for r in rows) + "</table>")


def _against_edmd(path, d: dict, paths) -> dict | None:
    """A LAMMPS run's differences from the EDMD run of the same scene (in ``paths``), from
    the profiles beside each compare.json; None for an EDMD run or without one."""
    from pathlib import Path

    from plugflow.scene import filled_width

    from .errors import difference
    from .io import read_profiles

    if d["engine"] != "lammps":
        return None
    scene_dir = Path(path).resolve().parent.parent
    ref = next((q for q in paths if Path(q).resolve().parent == scene_dir / "edmd"), None)
    if ref is None:
        return None
    e = read_json(ref, "comparison", needs=("scene", "md", "engine"))
    prof = [Path(x).with_name("profiles.h5") for x in (path, ref)]
    if not all(x.exists() for x in prof):
        return None
    (pa, _), (pb, _) = (read_profiles(x) for x in prof)

    def q(c):
        c = c.get("comparison") or {}
        return c.get("flow_rate_md"), c.get("u_center_md")

    sc = d["scene"]
    return difference(pa, pb, filled_width(sc["H"], sc["walls"]), q(d), q(e))


def summary_table(paths, out, fitted=None, settings=None) -> list:
    rows = []
    for p in paths:
        d = read_json(p, "comparison", needs=("scene", "md", "engine"))
        sc, md, cmp_ = d["scene"], d["md"], d.get("comparison") or {}
        pw = md["plug_width"]
        cost = md.get("md_cpu_seconds")
        rows.append([
            d["engine"], sc["r"], sc["f"], sc["N"], sc["L_over_H"], sc["hydro"]["R"],
            md["steady_state_reached"], cmp_.get("boundary"), cmp_.get("phases_hydro"),
            cmp_.get("plug_width_hydro"), _wave(md),
            f"{pw['area_fraction']:.3g} ± {pw['area_fraction_err']:.2g}",
            f"{pw['shear']:.3g} ± {pw['shear_err']:.2g}", cmp_.get("n_rms_relative"),
            cmp_.get("u_rms_relative"), cmp_.get("T_rms_relative"), cmp_.get("flow_rate_md"),
            cmp_.get("flow_rate_hydro"), cost, md.get("max_overlap_over_d"),
            # what the pipeline picked: post-hoc coarse-graining of a trajectory, or the
            # engine's in-situ slab averages (lammps.output: profiles)
            "in-situ slabs" if md.get("source") == "in-situ" else "trajectory",
            "; ".join(x for x in (d.get("note", ""), *md.get("warnings", [])) if x),
        ])
    head = "".join(f"<th>{html.escape(c)}</th>" for c in COLUMNS)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(_fmt(v))}</td>" for v in r) + "</tr>"
                   for r in rows)
    detail = comparison_html(paths, fitted)
    if detail:
        detail = ("<h2>MD against every closure and wall condition</h2><p>MD: statistical "
                  "errors (block errors); the scene's own hydro state: systematic errors "
                  "(half the spread over the hydro's wall positions); the other rows are "
                  "solved at the primary width; the fitted closure's rows are in sample (it "
                  "was fitted to these runs).</p>" + detail)
    detail = errors_table(paths, settings) + detail
    doc = (f"<html><head><meta charset='utf-8'><style>table{{border-collapse:collapse;"
           f"font:12px sans-serif}}td,th{{border:1px solid #999;padding:3px 6px}}</style>"
           f"</head><body><table><tr>{head}</tr>{body}</table>{detail}</body></html>\n")
    with atomic_path(out) as tmp:
        tmp.write_text(doc)
    return rows


def _pm(x, err=None, nd=3):
    if x is None:
        return "-"
    return f"{x:.{nd}g}" + (f" ± {err:.2g}" if err is not None else "")


def comparison_blocks(paths, fitted=None) -> list:
    """Per run: (title, header, rows) of MD against every hydro variant (closure x walls).

    Columns: u0, flow rate Q, T at the wall, P (wall normal stress), plug width (MD: the
    area-fraction criterion) and the relative rms deviations of u and T. MD numbers carry their
    statistical errors; the scene's own hydro state (first hydro row) its systematic error from
    the hydro's wall position (``comparison.systematic``); the variants are solved at the
    primary width. ``fitted``: ``plugflow closure-fit``'s JSON; its ``comparisons`` add the
    fitted closure's rows (in sample) to the runs it was fitted to.
    """
    from .closure_fit import run_key

    head = ["", "u0", "Q", "T wall", "P", "w / d", "u rms rel.", "T rms rel."]
    extra = _fitted_rows(fitted)
    blocks = []
    for p in paths:
        d = read_json(p, "comparison", needs=("scene", "md", "engine"))
        sc, md, c = d["scene"], d["md"], d.get("comparison")
        if not c:
            continue
        pw = md["plug_width"]
        sy = c.get("systematic") or {}
        title = (f"{d['engine']}: r = {sc['r']}, f = {sc['f']}, N = {sc['N']}, "
                 f"L/H = {sc['L_over_H']}, {sc['walls']} walls (R = {sc['hydro']['R']:.4g}, "
                 f"hydro width {sc['hydro']['H']:.4g} d)")
        rows = [["MD ± stat.", _pm(c["u_center_md"], c.get("u_center_md_err")),
                 _pm(c["flow_rate_md"], c.get("flow_rate_md_err"), 4),
                 _pm(c.get("T_wall_md"), c.get("T_wall_md_err")), _pm(c.get("P_md")),
                 _pm(pw["area_fraction"], pw["area_fraction_err"]), "", ""]]
        hydro = [(f"hydro ({c.get('closure', '?')}, {c['boundary']}) ± sys.", c, sy)]
        hydro += [(f"hydro ({k.replace('_', ', ')})", v, {}) for k, v in
                  sorted((c.get("variants") or {}).items()) if v is not None]
        fit = extra.get((d["engine"], json.dumps(run_key(d), sort_keys=True)), {})
        hydro += [(f"hydro ({k.replace('_', ', ')}; in sample)", v, {}) for k, v in
                  sorted(fit.items()) if v is not None]
        for label, v, e in hydro:
            rows.append([label, _pm(v["u_center_hydro"], e.get("u_center_hydro")),
                         _pm(v["flow_rate_hydro"], e.get("flow_rate_hydro"), 4),
                         _pm(v.get("T_wall_hydro"), e.get("T_wall_hydro")),
                         _pm(v.get("P_hydro"), e.get("P_hydro")),
                         _pm(v["plug_width_hydro"], e.get("plug_width_hydro")),
                         _pm(v["u_rms_relative"], e.get("u_rms_relative"), 2),
                         _pm(v["T_rms_relative"], e.get("T_rms_relative"), 2)])
        blocks.append((title, head, rows))
    return blocks


def comparison_markdown(paths, fitted=None) -> str:
    """:func:`comparison_blocks` as Markdown tables."""
    lines = []
    for title, head, rows in comparison_blocks(paths, fitted):
        lines += [f"**{title}**", "", "| " + " | ".join(head) + " |",
                  "|" + "---|" * len(head)]
        lines += ["| " + " | ".join(r) + " |" for r in rows]
        lines.append("")
    return "\n".join(lines)


def comparison_html(paths, fitted=None) -> str:
    """:func:`comparison_blocks` as HTML tables (below the summary table of the report)."""
    out = []
    for title, head, rows in comparison_blocks(paths, fitted):
        out.append(f"<h3>{html.escape(title)}</h3><table><tr>"
                   + "".join(f"<th>{html.escape(h)}</th>" for h in head) + "</tr>"
                   + "".join("<tr>" + "".join(f"<td>{html.escape(x)}</td>" for x in r)
                             + "</tr>" for r in rows) + "</table>")
    return "".join(out)
