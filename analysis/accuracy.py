"""Speed against accuracy: errors of each knob's runs against a reference, and their cost.

Every run of the ``accuracy`` pipeline target is coarse-grained into profiles; this module
measures, for each run, the error of what users read (n, u, T profiles, plug width, flow rate)
against the reference (a long EDMD run of true hard disks on the same scene), and the cost
(CPU seconds). The figures put error against cost, log-log, one panel per knob, with the
default setting marked; the table recommends, per accuracy target, the cheapest setting of each
knob that reaches it.
"""

from __future__ import annotations

import json
import math

import numpy as np

from plugflow.io import atomic_path, read_json

from .coarse import Profiles, plug_widths
from .io import read_profiles

TARGETS = (0.2, 0.1, 0.05, 0.02, 1e-3, 1e-5)  # relative error targets of the table (the last
# two only the solver reaches)


def errors(p: Profiles, ref: Profiles, H_fill: float) -> dict:
    """Relative rms errors of n, u, T (ref grid), plug width and flow rate against ``ref``."""
    y = ref.y
    inside = np.abs(y) <= 0.5 * H_fill
    out = {}
    noise = []
    for k in ("n", "u", "T"):
        a = np.interp(y[inside], p.y, getattr(p, k))
        b = getattr(ref, k)[inside]
        scale = np.max(np.abs(b))
        out[f"{k}_rms_relative"] = float(np.sqrt(np.mean((a - b) ** 2)) / scale)
        # the statistical error of that difference, from both runs' block errors
        ea = np.interp(y[inside], p.y, getattr(p, k + "_err"))
        eb = getattr(ref, k + "_err")[inside]
        noise.append(float(np.sqrt(np.nanmean(ea**2 + eb**2)) / scale))
    wp, wr = plug_widths(p, H_fill), plug_widths(ref, H_fill)
    out["plug_width_error"] = abs(wp["area_fraction"] - wr["area_fraction"]) / H_fill
    q = np.trapezoid(np.interp(y[inside], p.y, p.n * p.u), y[inside])
    qr = np.trapezoid((ref.n * ref.u)[inside], y[inside])
    out["flow_rate_relative"] = float(abs(q - qr) / abs(qr))
    out["error"] = max(out["n_rms_relative"], out["u_rms_relative"], out["T_rms_relative"])
    out["noise"] = max(noise)  # differences below ~2x this are not resolved
    return out


def collect(runs: list[dict], ref_path, H_fill: float) -> list[dict]:
    """``runs``: dicts with knob, value, default (bool), profiles (path), cost (CPU s)."""
    ref, _ = read_profiles(ref_path)
    rows = []
    for r in runs:
        p, _ = read_profiles(r["profiles"])
        rows.append(dict(r, **errors(p, ref, H_fill)))
    return rows


def figures(rows: list[dict], path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    knobs = sorted({r["knob"] for r in rows})
    ncol = min(3, len(knobs))
    nrow = math.ceil(len(knobs) / ncol)
    fig, axs = plt.subplots(nrow, ncol, figsize=(4.2 * ncol, 3.4 * nrow), squeeze=False)
    for ax, knob in zip(axs.flat, knobs, strict=False):
        rs = sorted((r for r in rows if r["knob"] == knob), key=lambda r: r["cost"])
        c = [max(r["cost"], 1e-3) for r in rs]
        for key, mk, lab in (("error", "o-", "max rms (n, u, T)"),
                             ("plug_width_error", "s--", "plug width / H"),
                             ("flow_rate_relative", "^:", "flow rate")):
            # an error of exactly 0 (e.g. the same plug width to the bin) has no place on a
            # log axis and is left out
            ax.loglog(c, [r[key] if r[key] > 0 else np.nan for r in rs], mk, ms=4, label=lab)
        for r, cc in zip(rs, c, strict=True):
            ax.annotate(f"{r['value']:g}", (cc, max(r["error"], 1e-10)), fontsize=6,
                        textcoords="offset points", xytext=(3, 3))
            if r.get("default"):
                ax.plot(cc, max(r["error"], 1e-10), "r*", ms=12, zorder=5)
        nz = np.nanmedian([r["noise"] for r in rs])
        if np.isfinite(nz) and nz > 0:
            lo = min([r[k] for r in rs for k in ("error", "plug_width_error",
                                                  "flow_rate_relative")
                      if np.isfinite(r[k]) and r[k] > 0] + [2 * nz]) / 3
            ax.axhspan(lo, 2 * nz, color="0.85", zorder=0, label="2x statistical noise")
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        lo_c, hi_c = min(c), max(c)
        if hi_c < 10 * lo_c:  # at least a decade, so that a labelled tick shows
            mid = math.sqrt(lo_c * hi_c)
            ax.set_xlim(mid / 3.3, mid * 3.3)
        failed = [r for r in rs if not math.isfinite(r["error"])]
        if failed:
            ax.text(0.02, 0.02, "failed: " + ", ".join(f"{r['value']:g}" for r in failed),
                    transform=ax.transAxes, fontsize=7, color="C3")
        ax.set_title(knob, fontsize=9)
        ax.set_xlabel("cost (CPU s)")
        ax.set_ylabel("relative error vs reference")
    for ax in list(axs.flat)[len(knobs):]:
        ax.axis("off")
    axs.flat[0].legend(fontsize=6)
    fig.suptitle("error against cost; red star: default setting", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def recommendations(rows: list[dict]) -> str:
    """Markdown: per knob and accuracy target, the cheapest setting whose max profile error
    is below the target (``-`` if none of the measured settings reaches it). A cell marked
    ``*`` is noise-limited: the target is below twice the statistical error of the comparison,
    so the runs cannot tell the settings apart there."""
    knobs = sorted({r["knob"] for r in rows})
    head = "| knob | " + " | ".join(f"error <= {t:g}" for t in TARGETS) + " |"
    lines = [head, "|---|" + "---|" * len(TARGETS)]
    for knob in knobs:
        rs = [r for r in rows if r["knob"] == knob]
        cells = []
        for t in TARGETS:
            ok = [r for r in rs if r["error"] <= t]
            best = min(ok, key=lambda r: r["cost"]) if ok else None
            noisy = any(t < 2 * r.get("noise", 0.0) for r in rs)
            cell = f"{best['value']:g} ({best['cost']:.3g} s)" if best else "-"
            cells.append(cell + (" *" if noisy else ""))
        lines.append(f"| {knob} | " + " | ".join(cells) + " |")
    lines.append("")
    lines.append("`*`: below twice the statistical error of the comparison (noise-limited).")
    return "\n".join(lines) + "\n"


def write_report(rows, out_json, out_png, out_md) -> None:
    with atomic_path(out_json) as tmp:
        tmp.write_text(json.dumps(rows, indent=2, default=float))
    figures(rows, out_png)
    with atomic_path(out_md) as tmp:
        tmp.write_text(recommendations(rows))


def load_runs(spec_path) -> tuple[list[dict], str, float]:
    """The run list written by the pipeline: JSON with ``reference``, ``H_fill``, ``runs``."""
    spec = read_json(spec_path)
    return spec["runs"], spec["reference"], float(spec["H_fill"])
