"""The TC guard's chatter: the EDMD's pair collisions against the count's hydro state at
restitutions r = 0.8-0.95 and TC times tc = 1e-6-1e-3 (analysis.plan.EDMD_CHATTER).

Usage:
  .venv/bin/python benchmarks/plan_chatter.py --scan DIR [--jobs 2] [--json]  # run, then read
  .venv/bin/python benchmarks/plan_chatter.py --scan DIR --subset nodes-short|seed2-3300|...
  .venv/bin/python benchmarks/plan_chatter.py RUN.h5 [RUN.h5 ...] [--json]
  .venv/bin/python benchmarks/plan_chatter.py RUN.h5 [RUN.h5 ...] --rates 60  # rate against t
  .venv/bin/python benchmarks/plan_chatter.py RUN.h5 [RUN.h5 ...] --early  # factor against t_end
  .venv/bin/python benchmarks/plan_chatter.py RUN.h5 [RUN.h5 ...] --orientation  # plug crystal
  .venv/bin/python benchmarks/plan_chatter.py RUN.h5 ... --orientation --plot F.png  # and a figure
  .venv/bin/python benchmarks/plan_chatter.py RUN.h5 ... --levels  # start, crystal, rate, CPU

``--scan`` makes the measurement's runs in DIR (skipping those already there; ``--jobs`` at
once): the channels of f = 0.6, L/H = 1.25, rough walls, N = 1155, 2310, 3300 and 4620
(``--walls bounce-back``: those of :data:`SCAN_BOUNCE_BACK` between bounce-back walls), from a
random start to t = 600 (:data:`SCAN`: r, tc, seed and N), each `plugflow edmd make-scene`
and `plugflow edmd run`. Per run it prints the run's whole pair collisions over the plan's
count of the same run without the chatter factor (`analysis.plan.plan` on the run's scene and
settings, divided by its ``tc_chatter``): the measured factor, beside the plan's and the rough
walls' table's (the two differ between bounce-back walls by `analysis.plan.bounce_back_lean`,
whose data, `EDMD_BOUNCE_BACK_PLUGS`, are the measured over the rough table's); the wall
pressure and the temperature over the run's last half (the hydro state is the same at every
tc: both should barely move), the fraction of collisions the TC guard made elastic, and the
ratio of the MD's collisions per unit time in the central fifth of the channel (|y| < 0.1 H)
as a share of the channel's (where the extra collisions are).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

PLUGFLOW = str(Path(sys.executable).with_name("plugflow"))
SCENE = {"f": 0.6, "L_over_H": 1.25, "walls": "rough"}
#: (r, tc, seed, N): the measured points of analysis.plan.EDMD_CHATTER, the channel of
#: N = 1155 (H = 36.5 d) and, one seed and without tc = 1e-5, the one of N = 4620 (H = 73.0 d);
#: the row r = 0.825 added after the first 29 runs (the longest run first), the channel of
#: N = 2310 (H = 51.6 d, the middle depth) after the sixth batch, and a second seed of the wide
#: channel at tc = 1e-6 (r = 0.825, 0.85) after the seventh, to measure its scatter; then
#: more seeds at tc = 1e-6 of the wider two (N = 4620: r = 0.8 seed 2, r = 0.825 seed 3;
#: N = 2310: r = 0.8-0.85 seed 2) and their tc = 1e-5 column, measured instead of interpolated;
#: then a width between the middle and the wide one (N = 3300, H = 61.7 d), after the eighth
#: batch's plugs there had made 1.3-1.9 times fewer collisions than the table said
SCAN = ([(r, tc, 1, 1155) for r in (0.8, 0.85, 0.9) for tc in (1e-6, 1e-5, 1e-4, 1e-3)]
        + [(0.95, tc, 1, 1155) for tc in (1e-6, 1e-4, 1e-3)]
        + [(r, tc, 2, 1155) for r in (0.8, 0.85) for tc in (1e-5, 1e-4)]
        + [(0.9, 1e-4, 2, 1155)]
        + [(r, tc, 1, 4620) for r in (0.8, 0.85, 0.9) for tc in (1e-6, 1e-4, 1e-3)]
        + [(0.825, tc, 1, 4620) for tc in (1e-6, 1e-4, 1e-3)]
        + [(0.825, tc, 1, 1155) for tc in (1e-6, 1e-5, 1e-4, 1e-3)]
        + [(0.825, tc, 2, 1155) for tc in (1e-5, 1e-4)]
        + [(r, tc, 1, 2310) for r in (0.8, 0.825, 0.85, 0.9) for tc in (1e-6, 1e-4, 1e-3)]
        + [(r, 1e-6, 2, 4620) for r in (0.825, 0.85)]
        + [(0.8, 1e-6, 2, 4620), (0.825, 1e-6, 3, 4620)]
        + [(r, 1e-5, 1, 4620) for r in (0.8, 0.825, 0.85, 0.9)]
        + [(r, 1e-6, 2, 2310) for r in (0.8, 0.825, 0.85)]
        + [(r, 1e-5, 1, 2310) for r in (0.8, 0.825, 0.85, 0.9)]
        + [(r, tc, 1, 3300) for tc in (1e-6, 1e-5, 1e-4, 1e-3)
           for r in (0.8, 0.825, 0.85, 0.9)])
#: the same channels between bounce-back walls (``--walls bounce-back``), measured after the
#: batches' bounce-back channels at r = 0.8-0.85, tc = 1e-4 had made 1.16-1.44 times the
#: collisions the rough walls' table gave (batches 4, 6, 7 and 9): the middle width first
SCAN_BOUNCE_BACK = ([(r, 1e-4, 1, N) for N in (2310, 1155, 3300, 4620)
                     for r in (0.8, 0.85, 0.825, 0.9)]
                    # then, to t = 400 (the fifth entry), the seeds about the eleventh batch's
                    # r = 0.8, N = 2400 plug, which had made 2.06 times the table's factor
                    + [(0.8, 1e-4, s, N, 400.0) for N, s in ((2400, 2), (2400, 3), (2310, 2),
                                                             (2500, 1))])
#: the table's nodes at tc = 1e-6 of the two widest channels again, a new seed, to t = 200
#: (``--scan DIR --subset nodes-short``, rough walls): whether short runs at small tc are counted
#: right at the nodes, where the calibrated batch runs between them made 1.16 times fewer
#: collisions than the plan said (docs/plan.md, "The cost's range")
SCAN_NODES_SHORT = [(r, 1e-6, 7, N, 200.0) for r, N in ((0.8, 3300), (0.825, 3300),
                                                         (0.825, 4620), (0.85, 4620))]
#: scenes between those nodes at the table's own f, L/H and walls, tc = 1e-6, to t = 200
#: (``--scan DIR --subset between-short``): the form of that lean between the nodes in N and r
SCAN_BETWEEN_SHORT = [(r, 1e-6, 1, N, 200.0) for N in (2800, 3900) for r in (0.8125, 0.8375)]
#: r = 0.8125, between the table's rows, at two of its widths, tc = 1e-6, to t = 600 (``--scan
#: DIR --subset r-between``): whether the factor falls faster above r = 0.8 than the table's
#: interpolation in r (linear in ln K) allows, at widths where nothing else is interpolated
SCAN_R_BETWEEN = [(0.8125, 1e-6, 1, N) for N in (2310, 3300)]
#: a second seed of the table's width N = 3300 at tc = 1e-6, to t = 600 (``--scan DIR --subset
#: seed2-3300``): its four entries there were one seed each (5.846 at r = 0.8, the most of any
#: one-seed entry), and the calibrated short runs at tc = 1e-6 between N = 2310 and 4620 had
#: made 1.2-2.0 times fewer collisions than the plan said (the fourteenth batch's r = 0.81,
#: N = 2700 the fifth); chosen before it ran, to enter the table as the other seeds do (the
#: entry the seeds' mean)
SCAN_SEED2_3300 = [(r, 1e-6, 2, 3300) for r in (0.8, 0.825, 0.85, 0.9)]
#: the scenes of the table's r = 0.8, tc = 1e-6 entries at N = 2310 and 3300 from the hydro
#: start, its plug placed as one crystal with rows along x, the walls' direction (``--scan DIR
#: --subset hydro-start``, the factor over the count of a run without the random start's
#: deficit): whether the chatter's level follows the plug crystal's orientation, as the seeds
#: of the table suggest (docs/plan.md, "The seeds' levels and the plug's crystal"). Chosen
#: before it ran, with its prediction: if the level is the orientation's and the crystal stays
#: at rows along x, the factor lies at the seed nearest that orientation (2.72 at N = 2310,
#: angle -1.5 degrees; 4.40 at N = 3300, 0.1 degrees), below the entries' 3.22 and 5.12
SCAN_HYDRO_START = [(0.8, 1e-6, 1, N, 600.0, "hydro") for N in (2310, 3300)]
#: the hydro start of the r = 0.8, tc = 1e-6 scenes with its plug's crystal turned (``--scan
#: DIR --subset turned``; scene key plug_angle, degrees from rows along x): the factor against
#: the angle at one scene, the start otherwise the same, which separates the orientation from
#: the start's other differences. Chosen before it ran, with its prediction: if the level is
#: the orientation's and the crystal keeps its angle, ln(factor) grows with |angle| as the
#: table's seeds said (0.018 per degree) from the rows-along-x start's 2.261 at N = 2310: about
#: 2.7 at 10, 3.2 at +-20 and 3.9 at 30 degrees (6.7 at N = 3300, from 3.906); the -20 degree
#: run the +20's mirror image (the channel is symmetric under y -> -y, which turns the angle's
#: sign), at its level within the seeds' scatter. If it is the start's other differences, the
#: turned starts stay near 2.26: a 30 degree run below 1.15 times the 0 degree one (2.60)
#: contradicts the lead, one above 1.3 times (2.94) supports it
SCAN_TURNED = ([(0.8, 1e-6, 1, 2310, 600.0, "hydro", a) for a in (10.0, 20.0, -20.0, 30.0)]
               + [(0.8, 1e-6, 1, 3300, 600.0, "hydro", 30.0)])
#: a second seed (the placement's draw and the velocities) of the N = 2310 hydro starts at 0
#: and 30 degrees (``--scan DIR --subset turned-seed2``): whether a start of one angle comes
#: back to one level. Chosen after the turned starts had made 2.26-3.02 with no trend in the
#: angle (docs/plan.md, "A plug placed at chosen angles"), before it ran, with its prediction:
#: if the crystal's state sets the level, each within the windows' statistical error of the
#: seed 1 run of its angle (about 5 %: 2.26 and 2.61); if the run's history does, as far from
#: it as the turned starts are from one another (up to 1.3 times)
SCAN_TURNED_SEED2 = [(0.8, 1e-6, 2, 2310, 600.0, "hydro"),
                     (0.8, 1e-6, 2, 2310, 600.0, "hydro", 30.0)]
#: the hydro start (rows along x) of the r = 0.85, tc = 1e-6 entries' scenes at N = 2310 and
#: 3300 (``--scan DIR --subset hydro-start-085``): whether a placed plug chatters below the
#: table at another r, as the nine placed starts at r = 0.8 did (0.65-0.94 times the table).
#: Chosen before it ran, with its prediction: 0.65-0.95 times the entries' 2.212 and 2.653,
#: i.e. 1.44-2.10 and 1.72-2.52
SCAN_HYDRO_START_085 = [(0.85, 1e-6, 1, N, 600.0, "hydro") for N in (2310, 3300)]
#: the held-out check of a power on the table's factor for placed plugs (0.746, fitted to the
#: 11 placed starts at tc = 1e-6 before these ran; ``--scan DIR --subset placed-check``): the
#: hydro start at scenes and TC times the fit did not see. Chosen before it ran, with the
#: factors with the power (and the table's without it): r = 0.825 at N = 2310 and 3300,
#: tc = 1e-6: 2.035 and 2.364 (2.592, 3.169); r = 0.8, N = 2310 at tc = 1e-5 and 1e-4: 2.072
#: and 1.243 (2.655, 1.339); r = 0.85, N = 3300, tc = 1e-5: 1.304 (1.427); r = 0.8, N = 2800
#: (between the table's widths), tc = 3e-6: 2.488 (3.394). The power was to stay if all six
#: lay within 1.5 of its factor and the rms of ln(measured / plan's) was below that without
#: it. It failed (r = 0.85, N = 3300, tc = 1e-5 made 2.086, 1.60 times the power's factor) and
#: went (docs/plan.md, "A run started from the hydro profile")
SCAN_PLACED_CHECK = [(0.825, 1e-6, 1, 2310, 600.0, "hydro"), (0.825, 1e-6, 1, 3300, 600.0, "hydro"),
                     (0.8, 1e-5, 1, 2310, 600.0, "hydro"), (0.8, 1e-4, 1, 2310, 600.0, "hydro"),
                     (0.85, 1e-5, 1, 3300, 600.0, "hydro"), (0.8, 3e-6, 1, 2800, 600.0, "hydro")]
#: a second seed of the two placed starts of SCAN_PLACED_CHECK that chattered above the table
#: (``--scan DIR --subset placed-seed2``): whether a placed crystal's level comes back from
#: another draw there as at N = 2310 (within 2 %). Chosen before it ran, with its prediction:
#: within 5 % of seed 1 (3.344 and 2.086) if the placed crystal's state sets its level
SCAN_PLACED_SEED2 = [(0.825, 1e-6, 2, 3300, 600.0, "hydro"), (0.85, 1e-5, 2, 3300, 600.0, "hydro")]
#: the scans ``--subset`` runs instead of the table's (all between rough walls)
SUBSETS = {"nodes-short": SCAN_NODES_SHORT, "between-short": SCAN_BETWEEN_SHORT,
           "r-between": SCAN_R_BETWEEN, "seed2-3300": SCAN_SEED2_3300,
           "hydro-start": SCAN_HYDRO_START, "turned": SCAN_TURNED,
           "turned-seed2": SCAN_TURNED_SEED2, "hydro-start-085": SCAN_HYDRO_START_085,
           "placed-check": SCAN_PLACED_CHECK, "placed-seed2": SCAN_PLACED_SEED2}


def make(root: Path, r: float, tc: float, seed: int, N: int, t_end: float = 600.0,
         walls: str = SCENE["walls"], start: str = "random", angle: float | None = None) -> Path:
    tag = ("" if walls == "rough" else "_" + walls) + ("" if start == "random" else "_" + start)
    tag += "" if angle is None else f"_angle{angle:g}"
    work = root / f"N{N}_r{r:g}_tc{tc:g}_seed{seed}{tag}"
    traj = work / "traj.h5"
    if traj.exists():
        return traj
    work.mkdir(parents=True, exist_ok=True)
    geometry = ["--r", str(r), "--f", str(SCENE["f"]), "--N", str(N), "--L-over-H",
                str(SCENE["L_over_H"]), "--walls", walls]
    profile = []
    if start == "hydro":  # the scene's hydro profile, its plug placed as one crystal
        subprocess.run([PLUGFLOW, "scene", *geometry, "--out", str(work / "geometry.json")],
                       check=True, capture_output=True)
        subprocess.run([PLUGFLOW, "hydro", "scene", str(work / "geometry.json"), "--out",
                        str(work / "hydro.h5")], check=True, capture_output=True)
        profile = ["--profile", str(work / "hydro.h5")]
    subprocess.run([PLUGFLOW, "edmd", "make-scene", *geometry, "--t-end", str(t_end),
                    "--sample-interval", "10", "--seed", str(seed), "--tc", str(tc),
                    "--start", start, *([] if angle is None else ["--plug-angle", str(angle)]),
                    "--out", str(work / "scene.json")],
                   check=True, capture_output=True)
    part = work / "traj.part.h5"
    subprocess.run([PLUGFLOW, "edmd", "run", str(work / "scene.json"), "--out", str(part),
                    "--quiet", *profile], check=True, capture_output=True)
    part.rename(traj)  # a run cut short leaves no traj.h5 behind
    return traj


def measure(path) -> dict:
    import h5py

    from analysis.plan import bounce_back_lean, plan

    with h5py.File(path, "r") as h5:
        sc = json.loads(h5["parameters"].attrs["scene"])
        summ = json.loads(h5["parameters"].attrs["summary"])
        obs = h5["observables"]
        t = obs["pair_collisions/time"][()]
        i0 = len(t) // 2
        p = float(np.mean(obs["pressure/value"][()][i0 + 1:]))
        temp = float(np.mean(obs["temperature/value"][()][i0 + 1:]))
        bins = obs["bins_collisions/value"][()]
    per = bins[-1] - bins[i0]  # the last half's collisions per bin of y
    nb = len(per)
    lo, hi = round(0.4 * nb), nb - round(0.4 * nb)  # the central fifth, |y| < 0.1 H
    cfg = {"scenes": [{k: sc[k] for k in ("r", "f", "N", "L_over_H")}], "walls": sc["walls"],
           "engines": {"hydro": True, "edmd": True, "lammps": False},
           "edmd": {"t_end": sc["t_end"], "sample_interval": sc["sample_interval"],
                    "tc": sc["tc"], "start": sc.get("start", "random")}}
    e = plan(cfg)["scenes"][0]["edmd"]
    hydro = e["collisions"] / e["tc_chatter"]
    return {"run": str(path), "r": sc["r"], "tc": sc["tc"], "seed": sc["seed"],
            "N": sc["N"], "f": sc["f"], "t_end": sc["t_end"], "walls": sc["walls"],
            "collisions": summ["collisions"], "counted": hydro,
            "factor": summ["collisions"] / hydro, "table": e["tc_chatter"],
            "rough_table": e["tc_chatter"] / bounce_back_lean(sc["r"], sc["walls"]),
            "pressure": p, "temperature": temp,
            "tc_elastic_fraction": summ["tc_elastic_fraction"],
            "centre_share": float(per[lo:hi].sum() / max(per.sum(), 1e-300)),
            "start": sc.get("start", "random"), "plug_angle": sc.get("plug_angle", 0.0),
            "cpu_seconds": summ["cpu_seconds"]}


#: the run lengths of analysis.plan.EDMD_CHATTER_EARLY
EARLY_T = (100.0, 150.0, 200.0, 300.0, 400.0, 600.0)
_U_BAR = {}


def early_factors(path, counted: float) -> list:
    """The run's chatter factor had it ended at each t of :data:`EARLY_T` (its pair collisions
    by t over the plan's count of a run to t, ``counted`` being the count of the run's own
    length): the count of a run to t is ``counted`` times collisions_by(1, t) / collisions_by(1,
    t_end), the random start's deficit with the count state's mean velocity."""
    import h5py

    from analysis.errors import mean_velocity
    from analysis.plan import collisions_by, count_state
    from plugflow.scene import Scene

    with h5py.File(path, "r") as h5:
        sc = json.loads(h5["parameters"].attrs["scene"])
    t, c = pair_collisions(path)
    key = tuple(sc[k] for k in ("r", "f", "N", "L_over_H", "walls"))
    if key not in _U_BAR:
        _U_BAR[key] = mean_velocity(count_state(Scene(*key), "auto"))
    u_bar = _U_BAR[key]
    full = collisions_by(1.0, sc["t_end"], u_bar)
    return [float(np.interp(x, t, c)) / (counted * collisions_by(1.0, x, u_bar) / full)
            for x in EARLY_T]


def pair_collisions(path) -> tuple:
    """The run's recorded pair collisions by time, `observables/pair_collisions`: (t, count)."""
    import h5py

    with h5py.File(path, "r") as h5:
        return (h5["observables/pair_collisions/time"][()],
                h5["observables/pair_collisions/value"][()])


def plug_orientation(path) -> dict:
    """The orientation of the plug's crystal over the run's second half: per frame the mean of
    psi_6 (`analysis.order.psi6_local`) over the disks of the central 30 % of the channel
    (|y| < 0.15 H), its phase over 6 in degrees (0: a lattice row along x, the flow; +-30: a
    row across it) averaged over the frames as a direction (the phases' circular mean, so that
    +29 and -29 degrees, one orientation, average to 30, not 0), the frames' circular spread
    about it (sqrt(-2 ln R) / 6, R the mean resultant length), and the mean modulus |<psi_6>|
    (1: one crystal of one orientation)."""
    from analysis.order import psi6_local
    from analysis.trajectory import open_trajectory

    traj = open_trajectory(path, in_memory=True)
    first = int((traj.times < 0.5 * traj.times[-1] - 1e-9).sum())
    z = np.array([psi6_local(pos, traj.L, traj.H)[np.abs(pos[:, 1]) < 0.15 * traj.H].mean()
                  for _, pos, _ in traj.frames(start=first)])
    u = (z / np.abs(z)).mean()
    return {"angle": float(np.degrees(np.angle(u)) / 6.0),
            "angle_spread": float(np.degrees(np.sqrt(-2.0 * np.log(min(abs(u), 1.0)))) / 6.0),
            "psi6_global": float(np.abs(z).mean())}


def plot_orientation(rows: list, path) -> None:
    """The measured factor over the table's against the plug crystal's |angle|, one panel per
    (N, r): random starts as filled circles, placed (hydro) starts as open squares, each
    placed start's arrow from its start angle to where its crystal settled. ``rows``: (the
    run's :func:`measure`, its :func:`plug_orientation`)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    scenes = sorted({(m["N"], m["r"]) for m, *_ in rows})
    fig, axs = plt.subplots(1, len(scenes), figsize=(3.6 * len(scenes), 3.4), sharey=True,
                            squeeze=False)
    for ax, (N, r) in zip(axs[0], scenes, strict=True):
        for m, o in rows:
            if (m["N"], m["r"]) != (N, r):
                continue
            y, x, a0 = m["factor"] / m["table"], abs(o["angle"]), m["plug_angle"]
            if m["start"] == "random":
                ax.plot(x, y, "o", color="C0", ms=7)
            else:
                ax.plot(x, y, "s", color="C3", mfc="white", ms=7)
                if abs(abs(a0) - x) > 1.0:
                    ax.annotate("", xy=(x, y), xytext=(abs(a0), y),
                                arrowprops={"arrowstyle": "->", "color": "C3", "lw": 0.8})
        ax.axhline(1.0, color="0.6", ls=":", lw=1)
        ax.set_title(f"N = {N}, r = {r:g}", fontsize=10)
        ax.set_xlabel("plug crystal's |angle| to the walls (deg)")
        ax.set_xlim(-1, 31)
    axs[0][0].set_ylabel("measured factor / table's")
    axs[0][0].plot([], [], "o", color="C0", label="random start")
    axs[0][0].plot([], [], "s", color="C3", mfc="white", label="placed crystal (arrow: start)")
    axs[0][0].legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def level_row(path) -> str:
    """One run's row of the ``--levels`` table: N, start, seed, start angle, the plug crystal's
    angle and order over the second half (:func:`plug_orientation`), the measured factor, the
    pair collisions per unit time (millions) over windows of 60 from t = 60, their mean and its
    error as if the windows were independent, the wall pressure over the second half and the
    run's CPU seconds (its summary)."""
    m, o = measure(path), plug_orientation(path)
    w = np.array(window_rates(path, 60.0))[1:]
    a0 = "" if m["start"] == "random" else f"{m['plug_angle']:+g}"
    return (f"| {m['N']} | {m['start']} | {m['seed']} | {a0} | {o['angle']:+.1f} "
            f"| {o['psi6_global']:.3f} | {m['factor']:.3f} | {w.mean():.3f} +- "
            f"{w.std(ddof=1) / np.sqrt(len(w)):.3f} | {m['pressure']:.2f} "
            f"| {m['cpu_seconds']:.0f} |")


def window_rates(path, dt: float) -> list:
    """The run's pair collisions per unit time, in millions, over windows of ``dt`` from t = 0
    (from its recorded count, :func:`pair_collisions`)."""
    t, c = pair_collisions(path)
    edges = np.arange(0.0, t[-1] + 1e-9, dt)
    counts = np.interp(edges, t, c)
    return list(np.diff(counts) / np.diff(edges) / 1e6)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="*", type=Path)
    ap.add_argument("--scan", type=Path, help="make the scan's runs in this directory first")
    ap.add_argument("--jobs", type=int, default=1, help="runs at once with --scan")
    ap.add_argument("--walls", choices=("rough", "bounce-back"), default="rough",
                    help="the scan's walls with --scan (bounce-back: SCAN_BOUNCE_BACK)")
    ap.add_argument("--subset", choices=tuple(SUBSETS),
                    help="with --scan: that scan of SUBSETS instead (rough walls)")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--rates", type=float, metavar="DT",
                    help="print instead each run's pair collisions per unit time (millions) in "
                    "windows of DT time units (where the chatter settles, and on which level)")
    ap.add_argument("--orientation", action="store_true",
                    help="print instead each run's measured and table factor beside its plug "
                    "crystal's orientation and order over the second half (plug_orientation)")
    ap.add_argument("--levels", action="store_true",
                    help="print instead each run's start, plug crystal, factor, collision rate "
                    "and CPU seconds (level_row)")
    ap.add_argument("--plot", type=Path, metavar="PNG",
                    help="with --orientation: also the factor against the angle as a figure "
                    "(plot_orientation)")
    ap.add_argument("--early", action="store_true",
                    help="print instead, per (N, r, tc), the seeds' mean factor had the runs "
                    "ended at t = 100-600, over the mean at t = 600 (analysis.plan."
                    "EDMD_CHATTER_EARLY)")
    a = ap.parse_args(argv)
    paths = list(a.runs)
    if a.scan is not None:
        from concurrent.futures import ThreadPoolExecutor

        scan = SCAN if a.walls == "rough" else SCAN_BOUNCE_BACK
        if a.subset:
            scan, a.walls = SUBSETS[a.subset], "rough"

        def one(i):
            r, tc, seed, N, *rest = scan[i]
            t_end = rest[0] if rest else 600.0
            start = rest[1] if len(rest) > 1 else "random"
            angle = rest[2] if len(rest) > 2 else None
            turned = "" if angle is None else f" turned {angle:g} degrees"
            print(f"run {i + 1}/{len(scan)}: N = {N}, r = {r:g}, tc = {tc:g}, seed {seed}, "
                  f"t = {t_end:g}, {a.walls} walls, {start} start{turned}", file=sys.stderr,
                  flush=True)
            return make(a.scan, r, tc, seed, N, t_end=t_end, walls=a.walls, start=start,
                        angle=angle)

        with ThreadPoolExecutor(max(a.jobs, 1)) as pool:
            paths += list(pool.map(one, range(len(scan))))
    if not paths:
        ap.error("give trajectories or --scan DIR")
    if a.early:
        # per (N, r, tc) the seeds' mean factor at each t over their mean at the last t (the
        # table's, t = 600): analysis.plan.EDMD_CHATTER_EARLY
        groups = {}
        for p in paths:
            m = measure(p)
            groups.setdefault((m["N"], m["r"], m["tc"], m["walls"]), []).append(
                early_factors(p, m["counted"]))
        print("| N | r | tc | walls | seeds | " + " | ".join(f"t = {x:g}" for x in EARLY_T)
              + " |")
        print("|---" * (5 + len(EARLY_T)) + "|")
        for (N, r, tc, walls), ks in sorted(groups.items()):
            mean = np.mean(ks, axis=0)
            print(f"| {N} | {r:g} | {tc:g} | {walls} | {len(ks)} | "
                  + " | ".join(f"{v / mean[-1]:.3f}" for v in mean) + " |")
        return
    if a.levels:
        print("| N | start | seed | start angle | plug angle, 2nd half (deg) | abs(<psi_6>) "
              "| measured factor | rate t = 60-600 (10^6 per unit time) | p | CPU s |")
        print("|---" * 10 + "|")
        for p in paths:
            print(level_row(p), flush=True)
        return
    if a.orientation:
        print("| N | r | tc | seed | measured factor | table | measured / table | plug angle (deg) "
              "| frames' spread | plug abs(<psi_6>) |")
        print("|---" * 10 + "|")
        rows = []
        for p in paths:
            m, o = measure(p), plug_orientation(p)
            print(f"| {m['N']} | {m['r']:g} | {m['tc']:g} | {m['seed']} | {m['factor']:.3f} "
                  f"| {m['table']:.3f} | {m['factor'] / m['table']:.3f} | {o['angle']:+.1f} "
                  f"| {o['angle_spread']:.1f} | {o['psi6_global']:.3f} |", flush=True)
            rows.append((m, o))
        if a.plot:
            plot_orientation(rows, a.plot)
        return
    if a.rates:
        for p in paths:
            print(p.parent.name, " ".join(f"{x:.2f}" for x in window_rates(p, a.rates)))
        return
    rows = sorted((measure(p) for p in paths), key=lambda m: (m["r"], m["tc"], m["seed"]))
    if a.json:
        print(json.dumps({"runs": rows}, indent=1))
        return
    print("| r | tc | seed | N | f | walls | t_end | collisions | measured factor | table "
          "| rough table | p | T | TC-elastic | centre share |")
    print("|---" * 15 + "|")
    for m in rows:
        print(f"| {m['r']:g} | {m['tc']:g} | {m['seed']} | {m['N']} | {m['f']:g} | {m['walls']} "
              f"| {m['t_end']:g} | {m['collisions']:.4g} | {m['factor']:.3f} "
              f"| {m['table']:.3f} | {m['rough_table']:.3f} | {m['pressure']:.2f} "
              f"| {m['temperature']:.2f} | {m['tc_elastic_fraction']:.4f} "
              f"| {m['centre_share']:.3f} |")


if __name__ == "__main__":
    main()
