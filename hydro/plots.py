"""Figures of the hydrodynamic stage (matplotlib, Agg backend)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from plugflow.scene import N_ETA  # noqa: E402


def phase_diagram(curves: dict, path) -> None:
    """curves: {label: (f, R_c)}. (The MD scenes are placed by analysis.plots.)"""
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    for label, (f, R) in curves.items():
        f, R = np.asarray(f), np.asarray(R)
        ok = np.isfinite(R) & (R > 0)
        ax.semilogy(f[ok], R[ok], "-", lw=2, label=f"$R_c(f)$, {label}")
    ax.axvline(N_ETA, color="0.6", ls=":", lw=1)
    ax.text(0.97, 0.92, "A: plug (fluid-solid)", transform=ax.transAxes, ha="right")
    ax.text(0.03, 0.06, "B: one phase", transform=ax.transAxes)
    ax.set_xlabel("mean density $f = N/(L H n_{max})$")
    ax.set_ylabel("heat-loss parameter $R$")
    ax.set_xlim(0, 1)
    ax.legend(loc="lower left", bbox_to_anchor=(0.0, 0.12), fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def bifurcation(branch, R_c: float, path, title: str = "", md_points=None) -> None:
    """w(R): stable solid, unstable dashed, folds marked, inset around the border."""
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    R, w, st = branch.lam, branch.s, np.asarray(branch.stable)

    def draw(a):
        a.plot([0, R_c], [0, 0], "k-", lw=2)  # one-phase branch, w = 0
        for mask, ls in ((st, "-"), (~st, "--")):
            Rm = np.where(mask, R, np.nan)
            # include the neighbours so the two styles join
            a.plot(Rm, np.where(mask, w, np.nan), "k" + ls, lw=1.6)
        for i in range(len(R) - 1):
            if st[i] != st[i + 1]:
                a.plot(R[i:i + 2], w[i:i + 2], "k-", lw=1.6)
        for wf, Rf in branch.folds:
            a.plot(Rf, wf, "rv", ms=6)
        a.plot(R_c, 0, "bo", ms=5)
        if md_points:
            for Rm, wm, lab in md_points:
                a.plot(Rm, wm, "s", color="C1", ms=6, label=lab)

    draw(ax)
    ax.set_xlabel("$R$")
    ax.set_ylabel("plug width $w/H$")
    ax.set_xlim(0, min(np.nanmax(R), 8 * R_c) if len(R) else 2 * R_c)
    ax.set_title(title, fontsize=9)
    if branch.folds:
        ins = ax.inset_axes([0.55, 0.12, 0.4, 0.38])
        draw(ins)
        Rf = min(r for _, r in branch.folds)
        span = max(R_c - Rf, 1e-3 * R_c)
        ins.set_xlim(Rf - 1.5 * span, R_c + 1.5 * span)
        ins.set_ylim(-0.005, 3 * max(wf for wf, _ in branch.folds))
        ins.tick_params(labelsize=6)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def profiles(solutions, eps, path, title: str = "") -> None:
    """n, u, T across the channel for each steady state."""
    fig, axs = plt.subplots(1, 3, figsize=(10, 3.4))
    for s in solutions:
        lab = f"{s.phases}-phase, w={s.plug_width:.3f}" + ("" if s.stable in (None, True)
                                                            else " (unstable)")
        ls = "-" if s.stable in (None, True) else "--"
        axs[0].plot(s.y, s.n, ls, label=lab)
        axs[1].plot(s.y, s.u(eps), ls)
        axs[2].plot(s.y, s.T(eps), ls)
    axs[0].axhline(N_ETA, color="0.6", ls=":", lw=1)
    for a, lab in zip(axs, ("$n/n_{max}$", "$u/\\sqrt{gH}$", "$T/(gH)$"), strict=True):
        a.set_xlabel("$y/H$")
        a.set_ylabel(lab)
    axs[0].legend(fontsize=7)
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def dispersion(result: dict, path) -> None:
    """Growth rate against k of the least stable resolved mode of each symmetry, and the
    eigenfunctions of the least stable mode of the curve (``hydro stability`` result)."""
    fig, axs = plt.subplots(1, 2, figsize=(10, 3.8))
    ks = np.asarray(result["k"])
    for sym, mk in (("sinuous", "o-"), ("varicose", "s--")):
        g = [max((m["growth_rate"] for m in row if m["symmetry"] == sym and m["resolved"]),
                 default=np.nan) for row in result["modes"]]
        axs[0].plot(ks, g, mk, ms=3, label=sym)
    axs[0].axhline(0.0, color="0.5", lw=0.8)
    lead = [max((m["growth_rate"] for m in row if m["resolved"]), default=np.nan)
            for row in result["modes"]]
    if np.any(np.isfinite(lead)):
        if np.all(ks > 0) and len(ks) > 1:
            axs[0].set_xscale("log")
        top = np.nanmax(lead)  # the band near zero is what matters: the rest drops off steeply
        span = max(abs(top), 0.05 * np.nanmax(np.abs(lead)))
        axs[0].set_ylim(top - 6 * span, top + 2 * span)
    else:  # a log axis with no data point cannot be drawn
        axs[0].text(0.5, 0.5, "no resolved mode at any k", ha="center", va="center",
                    transform=axs[0].transAxes)
    axs[0].set_xlabel("$k H$")
    axs[0].set_ylabel(r"growth rate Re $s$ / $\sqrt{g/H}$")
    axs[0].legend(fontsize=8)
    axs[0].set_title(f"R = {result['R']:.4g}, f = {result['f']:.3g}, eps = {result['eps']:.3g}, "
                     f"{result['closure']}, {result['boundary']}", fontsize=8)
    lm = result.get("leading_mode")
    if lm:
        y = np.asarray(lm["y"])
        for key, lab in (("n", "$n_1$"), ("u", "$u_1$"), ("v", "$v_1$"), ("T", "$T_1$")):
            axs[1].plot(y, lm[f"{key}_real"], label=f"Re {lab}")
        axs[1].set_xlabel("$y/H$")
        axs[1].set_title(f"least stable mode: k H = {lm['k']:.3g}, s = {lm['growth_rate']:.3g} "
                         f"{lm['frequency']:+.3g} i ({lm['symmetry']}, {lm['kind']})", fontsize=8)
        axs[1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def stability_map(result: dict, path) -> None:
    """The (R, f) plane at one L/H: unstable (growth > 0), stable, plug (not analysed, or
    analysed as the result's ``plug_model`` says)."""
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    style = {"unstable": ("o", "C3"), "stable": ("o", "C0"), "plug": ("s", "0.6"),
             "failed": ("x", "k"), "unstable (plug)": ("s", "C3"),
             "stable (plug)": ("s", "C0"), "no resolved mode": ("x", "C1")}
    seen = set()
    for i, f in enumerate(result["f"]):
        for j, R in enumerate(result["R"]):
            state, g = result["state"][i][j], result["growth"][i][j]
            kind = state
            analysed = state == "one-phase" or state.startswith("plug-")  # plug-<model>
            if analysed and g is None:
                kind = "no resolved mode"
            elif analysed:
                kind = "unstable" if g > 0 else "stable"
                kind += " (plug)" if state != "one-phase" else ""
            mk, col = style[kind]
            ax.semilogy(f, R, mk, color=col, ms=7, label=None if kind in seen else kind)
            if g is not None:
                ax.annotate(f"{g:.2g}", (f, R), fontsize=6, xytext=(4, 3),
                            textcoords="offset points")
            seen.add(kind)
    ax.set_xlabel("mean density $f$")
    ax.set_ylabel("$R$")
    model = result.get("plug_model")
    ax.set_title(f"linear stability at L/H = {result['L_over_H']:g}, r = {result['r']:g} "
                 f"({result['boundary']} walls{', plug ' + model if model else ''})\n"
                 f"numbers: growth rate in $\\sqrt{{g/H}}$", fontsize=8)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=4)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def message_figure(message: str, path) -> None:
    """A figure that says, in words, why the figure it stands for was not computed."""
    import textwrap

    fig, ax = plt.subplots(figsize=(8, 2.2))
    ax.axis("off")
    ax.text(0.5, 0.5, textwrap.fill(message, 90), ha="center", va="center", fontsize=8,
            transform=ax.transAxes)
    fig.savefig(path, dpi=110)
    plt.close(fig)
