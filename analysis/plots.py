"""Figures of the analysis stage (matplotlib, Agg)."""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy.spatial import cKDTree  # noqa: E402

from plugflow.scene import NU_ETA  # noqa: E402


def overlay(p, hyd, path, title=""):
    """MD profiles with error bands against the hydro solution."""
    fig, axs = plt.subplots(1, 3, figsize=(11, 3.5))
    data = (("area_fraction", p.area_fraction, p.n_err * math.pi / 4, "area fraction"),
            ("u", p.u, p.u_err, "$u/\\sqrt{gd}$"), ("T", p.T, p.T_err, "$T/(gd)$"))
    frame_line = None
    for ax, (k, m, e, lab) in zip(axs, data, strict=True):
        ax.fill_between(p.y, m - 2 * e, m + 2 * e, color="C0", alpha=0.3, lw=0)
        ax.plot(p.y, m, "C0-", lw=1.2, label="MD (2$\\sigma$ band)")
        if k == "T" and p.T_frame is not None:
            frame_line, = ax.plot(p.y, p.T_frame, "C0:", lw=1.2,
                                  label="MD, about each frame's local mean")
        if hyd is not None:
            h = hyd["n"] * math.pi / 4 if k == "area_fraction" else hyd[k]
            walls = hyd.get("boundary", "no-slip")
            ax.plot(hyd["y"], h, "k--", lw=1.2, label=f"hydro ({hyd['closure']}, {walls} walls)")
            others = [c for c in (hyd.get("conventions") or {}).values()
                      if c is not None and abs(c["H"] - hyd["y"][-1] * 2) > 1e-6]
            for i, c in enumerate(others):  # the hydro's walls elsewhere: the systematic band
                hc = c["n"] * math.pi / 4 if k == "area_fraction" else c[k]
                ax.plot(c["y"], hc, color="0.55", lw=0.7, ls="-",
                        label="hydro, other wall positions" if i == 0 else None)
        ax.set_xlabel("$y/d$")
        ax.set_ylabel(lab)
    axs[0].axhline(NU_ETA, color="0.6", ls=":", lw=1)
    axs[0].legend(fontsize=7)
    if frame_line is not None:
        axs[2].legend(handles=[frame_line], fontsize=7)
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def psi6(pos, L, H, periodic_y=False, cutoff=1.35):
    """|psi_6| per disk from neighbours within ``cutoff`` (bond-orientational order)."""
    from .order import psi6_local

    return np.abs(psi6_local(pos, L, H, periodic_y=periodic_y, cutoff=cutoff))


def local_area_fraction(pos, L, H, radius=2.5):
    pts = pos.copy()
    pts[:, 1] += 0.5 * H + 5.0
    tree = cKDTree(pts, boxsize=[L, H + 10.0])
    counts = np.array([len(x) for x in tree.query_ball_point(pts, radius)])
    return counts * (math.pi / 4) / (math.pi * radius**2)


def snapshot(pos, L, H, path, title=""):
    """Disks coloured by local area fraction and by |psi_6| (seed Figs. 1 and 4)."""
    from matplotlib.collections import EllipseCollection

    nu = local_area_fraction(pos, L, H)
    p6 = psi6(pos, L, H)
    aspect = L / H
    fig, axs = plt.subplots(1, 2, figsize=(2 * min(5.5, 2.2 + 3 * aspect), 4.2))
    for ax, val, lab, cmap, vmin, vmax in ((axs[0], nu, "local area fraction", "viridis",
                                            0.2, 0.85),
                                           (axs[1], p6, "$|\\psi_6|$", "magma", 0, 1)):
        ec = EllipseCollection(np.ones(len(pos)), np.ones(len(pos)), np.zeros(len(pos)),
                               units="xy", offsets=pos, offset_transform=ax.transData,
                               cmap=cmap)
        ec.set_array(val)
        ec.set_clim(vmin, vmax)
        ax.add_collection(ec)
        ax.set_xlim(0, L)
        ax.set_ylim(-H / 2 - 1, H / 2 + 1)
        ax.set_aspect("equal")
        ax.set_xlabel("x/d (gravity along +x)")
        fig.colorbar(ec, ax=ax, label=lab, shrink=0.8)
    axs[0].set_ylabel("y/d")
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def density_map(dens, ux, L, H, path, title=""):
    fig, axs = plt.subplots(1, 2, figsize=(10, 3.8))
    for ax, val, lab in ((axs[0], dens * math.pi / 4, "area fraction"),
                         (axs[1], ux, "$u_x/\\sqrt{gd}$")):
        im = ax.imshow(val.T, origin="lower", extent=[0, L, -H / 2, H / 2], aspect="auto")
        fig.colorbar(im, ax=ax, label=lab)
        ax.set_xlabel("x/d")
    axs[0].set_ylabel("y/d")
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def borders_with_md(borders: dict, scenes, path):
    """Phase borders R_c(f), one per closure ({name: (f, R_c)}; None or NaN where none), with
    the MD scenes (dicts with engine, f, R, w_md; filled marker: the MD shows a plug)."""
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    for i, (name, (bf, bR)) in enumerate(borders.items()):
        f = np.asarray(bf, float)
        R = np.array([np.nan if x is None else x for x in bR], float)
        ok = np.isfinite(R) & (R > 0)
        style = dict(color="k", lw=2) if len(borders) == 1 else dict(
            color=f"C{i}", lw=2.2 if name == "fitted" else 1.3)
        ax.semilogy(f[ok], R[ok], "-", label=f"$R_c(f)$ ({name})", **style)
    names = list(borders)
    for sc in scenes:
        plug = sc["w_md"] > 0
        mk = {"edmd": "o", "lammps": "s"}.get(sc["engine"], "^")
        # with several borders (channel geometries), a scene in the colour of its own border
        own = sc.get("border")
        col = f"C{names.index(own)}" if len(names) > 1 and own in names else "C3"
        walls = f", {sc['walls']}" if len(names) > 1 and "walls" in sc else ""
        ax.plot(sc["f"], sc["R"], mk, ms=7, mfc=col if plug else "white", mec=col,
                label=f"{sc['engine']}{walls} ({'plug' if plug else 'no plug'})")
    h, lab = ax.get_legend_handles_labels()
    uniq = dict(zip(lab, h, strict=True))
    ax.legend(uniq.values(), uniq.keys(), fontsize=7, loc="lower left")
    ax.set_xlabel("mean density $f$ (filled width)")
    ax.set_ylabel("$R$ (filled width)")
    ax.text(0.97, 0.92, "A: plug", transform=ax.transAxes, ha="right")
    ax.text(0.55, 0.06, "B: one phase", transform=ax.transAxes)
    ax.set_xlim(0, 1)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def md_on_branch(branch, R_c, points, path, title=""):
    """w(R) of the hydro branch with the MD plug widths (both estimates), as seed Fig. 3."""
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    R, w, st = np.asarray(branch["R"]), np.asarray(branch["w"]), np.asarray(branch["stable"])
    ax.plot([0, R_c], [0, 0], "k-", lw=2)
    ax.plot(np.where(st, R, np.nan), np.where(st, w, np.nan), "k-", lw=1.6, label="hydro")
    ax.plot(np.where(~st, R, np.nan), np.where(~st, w, np.nan), "k--", lw=1.6)
    for p in points:
        ax.errorbar(p["R"], p["w_nu"], yerr=p["w_nu_err"], fmt="s", color="C1", ms=6,
                    label=f"{p['engine']}: area fraction >= 0.71")
        ax.errorbar(p["R"], p["w_shear"], yerr=p["w_shear_err"], fmt="o", mfc="white",
                    color="C0", ms=6, label=f"{p['engine']}: shear below noise")
    h, lab = ax.get_legend_handles_labels()
    uniq = dict(zip(lab, h, strict=True))
    ax.legend(uniq.values(), uniq.keys(), fontsize=7, loc="lower right")
    ax.set_xlabel("$R$")
    ax.set_ylabel("plug width $w/H$")
    if len(R):
        ax.set_xlim(0, min(np.nanmax(R), 6 * R_c))
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
