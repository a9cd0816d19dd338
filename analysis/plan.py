r"""What a sweep will cost, before any job runs (``plugflow plan CONFIG``).

**EDMD.** The CPU time of a run is its number of pair collisions over the engine's rate. The
collisions come from the scene's steady hydro state with the scene's wall conditions and
`enskog`'s closure with the dissipation the EDMD measures in the crystal (:func:`count_state`,
:data:`COUNT_G`): per unit time

    Gamma = (L/2) int n(y) omega(y) dy,   omega = 2 sqrt(pi) n d chi(n) sqrt(T / m),

the Enskog collision frequency of 2D hard disks (checked against elastic EDMD boxes within
0.5-2.5 % at area fractions 0.1-0.65), chi `enskog`'s, times the TC guard's chatter below
r = 0.95 (:func:`chatter_factor`: the collisions of an inelastic crystal grow as the guard's
time shrinks, measured), over the run less a random start's deficit (:func:`collisions_by`).
The rate, collisions per CPU second, is :data:`EDMD_RATE`: the engine's equal-state channel
benchmark (benchmarks/README.md) at each N, times 0.9, the ratio of a steady channel's
production rate to that benchmark (1.19-1.26 M/s against 1.38 M/s at N = 6480, measured on the
Fig. 3 and Fig. 1 runs), for the events per collision of the steady Fig. 1 channel; a state
with more cell crossings, wall collisions or neighbours per collision (:func:`event_rates`:
Rice's formula, the wall theorem) costs more per collision (:func:`edmd_cost_factor`). Plus the
frames written (:data:`EDMD_FRAME_SECONDS` each) and the column record
(:data:`EDMD_COLUMN_SECONDS` per sample).

**LAMMPS.** Steps = t_end / dt (dt from the stiffness and ``dt_factor``, as the inputs are
written), times the atoms (flowing disks and wall disks), over :data:`LAMMPS_RATE`
particle-steps per CPU second (the median of eight default-scene runs at the f = 0.6 scene;
one rank), times :func:`lammps_cost_factor` (the pair forces' share scaled by the neighbours).

**Other jobs.** The hydro solve, linear stability, borders, branches, coarse-graining and the
small jobs at their measured costs (:data:`JOB_SECONDS`).

Memory: a base plus a cost per disk, from the runs' peak resident sizes.

The predictions are checked against measured runs in docs/plan.md (ratio predicted/measured).
Errors: the statistical error each run will reach, from the same hydro state
(analysis/errors.py); with ``accuracy.target`` set, the run lengths it needs (:func:`run_settings`).
Not modelled: queue waits on a cluster; the other jobs' costs at settings other than the
defaults they were measured at.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from plugflow.columns import column_interval
from plugflow.scene import N_MAX, NU_MAX
from plugflow.walls import WALLS

from .errors import mean_velocity

#: EDMD pair collisions per CPU second against N (log-linear between the points)
EDMD_RATE = ((1_000, 1.23e6), (6_480, 1.24e6), (30_000, 0.81e6), (100_000, 0.81e6),
             (300_000, 0.72e6), (1_000_000, 0.65e6))
#: ``plugflow plan --calibrate``: the engine's rate on a short run made on the spot
#: (:func:`edmd.bench.bench` at N = 1620, lattice start, 10^6 collisions after t = 2, 0.7 CPU s)
#: over its production rate on the steady Fig. 1 channel, the two measured in alternation on
#: 2026-12-19 (5 rounds: 0.88-0.97, median 0.907). The short run's rate now over this ratio is
#: today's production rate; over EDMD_RATE at N = 6480, the speed the EDMD's predictions are
#: divided by (the machine's speed of the day and the engine's since the rates were measured).
EDMD_CALIBRATION_RATIO = 0.907
EDMD_CALIBRATION_RUN = {"N": 1620, "state": "lattice", "collisions": 1_000_000}
#: EDMD CPU seconds per trajectory frame (the observables, the HDF5 write: default plug scene,
#: N = 1155, t = 200, frames every 2 against every 10, two A/B pairs on 2026-12-17: 0.023 and
#: 0.036 s; taken as a cost per frame, since at N = 12960 a disk-proportional cost would
#: overpredict the run with frames every time unit by 1.8). Divided, with the column record and
#: the start-up, by the day's speed (``--calibrate``): on 2026-12-24 (speed 2.2) a dilute
#: channel of 2000 disks to t = 1500 cost 8.5 ms per frame and 0.066 ms per column sample
#: (runs with and without each, two pairs: benchmarks/README.md), 3.5 and 3 times these
EDMD_FRAME_SECONDS = 0.03
#: EDMD CPU seconds per sample of the column record a channel keeps between frames (every
#: plugflow.columns.COLUMN_INTERVAL = 0.125 by default): 0.15 ms at N = 6480 and 0.22 ms at
#: N = 1155 (benchmarks/column_record_cost.py, A/B against no record, 2026-12-22); 9600
#: samples in a run to t = 1200, 2 CPU s, a tenth of a run of 1155 disks
EDMD_COLUMN_SECONDS = 2.0e-4
#: LAMMPS particle-steps per CPU second on one rank at the default plug scene (f = 0.6,
#: rough walls; other states by lammps_cost_factor): the median of the eight default-scene
#: runs of benchmarks/plan_runs.json (f = 0.3 and 0.6, each converted to the f = 0.6 scene by
#: lammps_cost_factor), 0.91e7-2.84e7 (the same run cost 279 CPU s alone on 2026-12-15 and
#: 604-869 in the pipelines of 2026-12-16/17); 1.5e7 over the eight unconverted before
LAMMPS_RATE = 1.25e7
#: ``plugflow plan --calibrate`` on a sweep with LAMMPS runs: a short LAMMPS run made on the spot
#: (the default plug scene from its random start to t = 1, default stiffness and step, about
#: 3 CPU s; particle-steps over the LAMMPS process's own CPU time) over a production run's rate
#: (the same scene to t = 200 as the pipeline runs it), the two measured in alternation
#: (benchmarks/lammps_calibration.py, 2 rounds on 2026-12-22: 1.041 and 1.108, the production
#: runs 362-369 CPU s; docs/plan.md). Today's production rate is the short run's over this
#: ratio; over :data:`LAMMPS_RATE`, the speed the LAMMPS predictions are divided by.
LAMMPS_CALIBRATION_RATIO = 1.074
#: the pair forces' and neighbour builds' share of a LAMMPS particle-step on the dense
#: channel (Pair 60 % and Neigh 5 % of the run, N = 1155 serial, bench_lammps.py 2026-12-16):
#: that share scales with the neighbours a disk has, the rest (integration, gravity, output)
#: does not. Checked: the default f = 0.3 scene costs 0.65-0.70 of the f = 0.6 one per
#: particle-step in three pipelines (ratios predicted/measured 2.694 / 1.897, 1.294 / 0.876,
#: 1.121 / 0.735 with one rate for both), and this share with lammps_neighbours gives 0.676
LAMMPS_PAIR_SHARE = 0.65
#: the neighbour list's reach: the contact distance d plus the skin 0.3 d of the inputs
LAMMPS_NEIGHBOUR_CUTOFF = 1.3
#: lammps_neighbours of the default plug scene (r = 0.9, f = 0.6, N = 1155, L/H = 1.25,
#: rough walls; its enskog hydro state at PLAN_TOL), the state LAMMPS_RATE and the calibration
#: refer to
LAMMPS_REF_NEIGHBOURS = 3.45
LAMMPS_CALIBRATION_RUN = {"r": 0.9, "f": 0.6, "N": 1155, "L_over_H": 1.25, "t_end": 1.0}
#: peak memory: MB base + bytes per disk (EDMD: 117 MB at 6480; LAMMPS: 161 MB at 1250 atoms)
EDMD_MEMORY = (100.0, 2500.0)
LAMMPS_MEMORY = (150.0, 9000.0)


def edmd_rate(N: int) -> float:
    """Collisions per CPU second at N (:data:`EDMD_RATE`)."""
    lx = np.log([n for n, _ in EDMD_RATE])
    return float(np.interp(math.log(N), lx, [r for _, r in EDMD_RATE]))


def _chi_cost(n):
    """The contact value the collision count uses: ``enskog``'s, the one of the state's own
    equation of state, so that the count is the virial's at the state's pressure (by the
    virial the collisions per unit area are 4 p_c / ((1 + r) <v_n>); docs/plan.md, "The count
    split by the virial")."""
    from hydro.closures import get

    return get("enskog").chi(np.minimum(np.asarray(n) / N_MAX, 0.999))


#: The collision count's closure: `enskog` with G, the energy the collisions dissipate, times
#: exp(a nu^k), the fitted closure's correction of the default sweep (docs/closures.md, "A
#: fitted closure": a = -0.90 +- 0.08, k = 6; 0.66 at the Fig. 1 plug's nu = 0.88, 0.99 below
#: nu = 0.5), measured in the EDMD's slabs and boxes, not fitted to costs. With `enskog`'s G the
#: hydro's deep plug is too cold (the Fig. 1 channel: 0.60 g d against the MD's 1.00 +- 0.065
#: over |y| < 0.1 H; 1.15 with this G) and its count 1.32-1.37 times the MD's (docs/plan.md,
#: "The count split by the virial"), since at the hydro's pressure, which is the MD's within
#: 6 %, a colder plug collides more. It replaced (2026-12-24) the hard-disk crystal's
#: free-volume contact value above area fraction 0.70, chosen after seeing those deep plugs'
#: ratios, which undercounted the shallow plugs of H ~ 37 d by 1.2-1.8. a's error, +- 0.08, moves
#: the count by 2.3 % in the Fig. 1 channel, 0.3-2.2 % in the plug scenes of N = 1155
COUNT_G = {"a": -0.90, "k": 6.0}


def count_closure():
    """The closure of the collision count's hydro state (:data:`COUNT_G`)."""
    from hydro.closures import Fitted

    return Fitted({"G": COUNT_G}, source="analysis.plan.COUNT_G")


def collision_rate(hyd: dict, L: float) -> float:
    """Pair collisions per unit time of the steady state ``hyd`` (MD units, load_hydro)."""
    n, T = np.asarray(hyd["n"]), np.maximum(np.asarray(hyd["T"]), 0.0)
    omega = 2.0 * math.sqrt(math.pi) * n * _chi_cost(n) * np.sqrt(T)
    return 0.5 * L * float(np.trapezoid(n * omega, hyd["y"]))


#: EDMD cost of the other events, each relative to a pair collision's (the collision, its two
#: predictions, its share of pops and of stale events): from the event timers on the steady
#: Fig. 1 state (benchmarks/README.md, 2026-12-19): a cell crossing 198 ns (142 + its pop 56)
#: against 583 ns per pair collision (438 + 56 + 0.304 stale events of 237 + 56), a rough-wall
#: collision 552 ns (497 + 56); a flat-wall bounce is one prediction and a pop, as a stale
#: event is (293 ns; not timed apart)
EDMD_EVENT_WEIGHTS = {"cross": 0.340, "rough": 0.947, "bounce-back": 0.502}
#: events per pair collision of the state EDMD_RATE was measured on (the steady Fig. 1
#: channel, `plugflow edmd bench --json`): its rate per collision already counts these
EDMD_REF_EVENTS = {"cross": 0.230, "wall": 0.0009, "neighbours": 8.66}
#: the pair tests' share of a pair collision's cost at the reference state: perf puts 42 % of
#: the run in the scan, i.e. 264 of the 629 ns per collision, of the 583 ns a pair collision
#: costs with its predictions (the reference's 8.66 disks per prediction: event_rates on the
#: steady Fig. 1 state's hydro, as the README's ~8.6 of the 3 x 3 cells)
EDMD_SCAN_SHARE = 0.45
#: The TC guard's chatter: the run's pair collisions over the count's (:func:`count_state`,
#: :func:`collisions_by`), whole runs from a random start, against the depth of the crystal (the
#: count state's plug width; the table's channels of width :data:`EDMD_CHATTER_H`, whose plugs are
#: :data:`EDMD_CHATTER_PLUG`), r (:data:`EDMD_CHATTER_R`) and the TC time (:data:`EDMD_CHATTER_TC`).
#: Measured on 2026-12-24 (`benchmarks/plan_chatter.py --scan`, 85 runs, 19 862 CPU s; the row
#: r = 0.825 added after the third to fifth batches, whose r = 0.82-0.83 channels at tc = 1e-6 lay
#: at 1.34-1.51, the width of N = 2310 after the sixth, whose mid-depth plugs lay at 1.37-1.75, the
#: second seeds of N = 2310 and 4620 at tc = 1e-6 and their tc = 1e-5 column after the seventh, and
#: the width of N = 3300 after the eighth, whose plugs between 2310's and 4620's made 1.3-1.9 times
#: fewer collisions than the table said, and its second seed at tc = 1e-6 after the fourteenth,
#: `--subset seed2-3300`) in the channels of f = 0.6, L/H = 1.25, rough walls, N = 1155, 2310, 3300
#: and 4620 (:data:`EDMD_CHATTER_N`, H = 36.5, 51.6, 61.7 and 73.0 d), to t = 600; each entry the
#: mean of the seeds run there (two at seven points of N = 1155, at r = 0.8-0.85, tc = 1e-6 of
#: N = 2310 and 4620 and at tc = 1e-6 of N = 3300, three at r = 0.825 of N = 4620; one elsewhere;
#: :data:`EDMD_CHATTER_SEEDS`). The deep crystal's count is not one number: its collision rate
#: settles on one of several levels, and two seeds of the r = 0.8, tc = 1e-6 channel of H = 73 d
#: made 16.9 and 6.9 times the hydro count at the same pressure (the band of
#: :data:`EDMD_CHATTER_SCATTER`). Below r = 0.9 the inelastic crystal makes sequences of ever closer
#: collisions (inelastic collapse) that only the guard ends: at the same pressure and temperature
#: (within 2 % and 11 %) the r = 0.8 channel of H = 36.5 d makes 2.3 times as many collisions at
#: tc = 1e-6 as at 1e-3, slow ones (the virial: p fixed, the count over <v_n>), in the plug; at
#: tc = 1e-3 its count is the hydro state's (1.01). The deeper crystal chatters far more at small tc
#: and, where the guard makes half its collisions elastic (tc = 1e-3), collides less than the hydro
#: state (0.56-0.71). At r = 0.95 the runs give 0.96-0.98, the count's own error there (the deep
#: plugs of r = 0.95 give 1.01-1.05 at tc = 1e-4), and the table takes 1. log K is interpolated
#: linearly in the depth coordinate, r and log10 tc, and held at the edges; outside them (r < 0.8,
#: tc < 1e-6, a plug narrower or deeper than the table's at that r) the estimate says so (``note``;
#: docs/plan.md, "The TC guard's chatter")
#: the table's channels: N disks of f = 0.6, L/H = 1.25, rough walls, and their widths H (d)
EDMD_CHATTER_N = (1155, 2310, 3300, 4620)
EDMD_CHATTER_H = (36.52, 51.65, 61.73, 73.04)
EDMD_CHATTER_R = (0.80, 0.825, 0.85, 0.90, 0.95)
EDMD_CHATTER_TC = (1e-6, 1e-5, 1e-4, 1e-3)
EDMD_CHATTER = (((2.330, 1.903, 1.625, 1.011),
                 (1.732, 1.629, 1.550, 0.999),
                 (1.416, 1.405, 1.411, 1.009),
                 (1.110, 1.076, 1.097, 0.958),
                 (1.0, 1.0, 1.0, 1.0)),
                ((3.217, 2.655, 1.339, 0.737),
                 (2.592, 2.314, 1.260, 0.653),
                 (2.212, 1.874, 1.221, 0.763),
                 (1.247, 1.347, 1.232, 0.891),
                 (1.0, 1.0, 1.0, 1.0)),
                ((5.121, 2.793, 1.463, 0.552),
                 (3.169, 2.088, 1.250, 0.485),
                 (2.653, 1.427, 1.187, 0.566),
                 (1.509, 1.460, 1.288, 0.736),
                 (1.0, 1.0, 1.0, 1.0)),
                ((11.93, 4.427, 1.922, 0.714),
                 (5.100, 3.840, 1.794, 0.599),
                 (3.421, 2.390, 1.433, 0.561),
                 (1.866, 1.438, 1.185, 0.577),
                 (1.0, 1.0, 1.0, 1.0)))
#: the factors of each seed where the table's entry is the mean of more than one:
#: {(N, r, tc): (seed 1, seed 2, ...)} (`benchmarks/plan_chatter.py --scan`, 2026-12-24)
EDMD_CHATTER_SEEDS = {
    (1155, 0.8, 1e-5): (1.775, 2.031), (1155, 0.8, 1e-4): (1.690, 1.561),
    (1155, 0.825, 1e-5): (1.493, 1.766), (1155, 0.825, 1e-4): (1.661, 1.439),
    (1155, 0.85, 1e-5): (1.453, 1.357), (1155, 0.85, 1e-4): (1.533, 1.289),
    (1155, 0.9, 1e-4): (1.129, 1.065),
    (2310, 0.8, 1e-6): (2.716, 3.717), (2310, 0.825, 1e-6): (2.984, 2.200),
    (2310, 0.85, 1e-6): (2.264, 2.159),
    (3300, 0.8, 1e-6): (5.846, 4.396), (3300, 0.825, 1e-6): (2.861, 3.477),
    (3300, 0.85, 1e-6): (2.498, 2.807), (3300, 0.9, 1e-6): (1.602, 1.416),
    (4620, 0.8, 1e-6): (16.951, 6.911), (4620, 0.825, 1e-6): (6.900, 3.767, 4.634),
    (4620, 0.85, 1e-6): (3.458, 3.385),
}
#: (a, s): one run's chatter lies within K / b to K b of the table's K, ln b = max(a, s |ln K|):
#: the smallest band of that form that holds every seed of :data:`EDMD_CHATTER_SEEDS` about its
#: mean (a from the r = 0.85, tc = 1e-4 seeds of N = 1155, s from the r = 0.8, tc = 1e-6 ones of
#: N = 4620: 6.91 against their mean 11.93). An envelope of 13 entries of two or three seeds,
#: so a lower bound on the scatter of more seeds; at tc = 1e-3 and r = 0.9 it is not measured
EDMD_CHATTER_SCATTER = (0.09, 0.22)
#: the plug widths (d) of the table's channels (:data:`EDMD_CHATTER_H`) at each r of
#: :data:`EDMD_CHATTER_R`: the count state's (`count_state(Scene(r, 0.6, N, 1.25), "auto")
#: ["plug_width"]`, N of :data:`EDMD_CHATTER_N`; tests/test_analysis_plan.py recomputes them).
#: The chatter is the plug's, so its depth is the plug's, not the channel's: a channel of
#: f = 0.5 has a narrower plug than one of f = 0.6 at the same H (the fourth batch's r = 0.8,
#: f = 0.5, N = 1800 run made 2.06 times the hydro count; the width H gave 3.12, its plug 2.18)
EDMD_CHATTER_PLUG = ((14.515, 14.204, 13.825, 12.679, 9.558),
                     (22.531, 22.142, 21.674, 20.350, 17.627),
                     (28.058, 27.623, 27.096, 25.603, 22.694),
                     (34.350, 33.871, 33.287, 31.620, 28.402))


#: The chatter sets in after the flow: the crystal forms, then its collapsing chains grow, so a
#: run that ends early has made a smaller share of its chatter than the table's runs to t = 600
#: (:data:`EDMD_CHATTER`). The table's factor had its runs ended at each t of
#: :data:`EDMD_CHATTER_T` (their collisions by t over the count of a run to t), over the factor
#: at t = 600: per N of :data:`EDMD_CHATTER_N`, r of :data:`EDMD_CHATTER_R` below 0.95 and tc of
#: :data:`EDMD_CHATTER_TC`, the seeds' means at t = 100, 150, 200, 300 and 400 (1 at 600;
#: `benchmarks/plan_chatter.py RUN.h5 ... --early` on the table's 85 runs, 2026-12-24). The
#: median is 0.92 at t = 100, 0.97 at 150 and 1.00 from 300; 14 of the 64 lie more than 10 %
#: from 1 at t = 150 and none at 400. The deepest, r = 0.8 at tc = 1e-6 of H = 73 d, has made
#: 0.51 of its factor by t = 100 and 0.61 by 150 (its seed that reached 16.9 was at 7.2). From
#: a random start only; held at t = 600 beyond it (the chatter may still grow: unmeasured) and
#: at t = 100 before it, and the t = 600 value for runs from a hydro or plug start
EDMD_CHATTER_T = (100.0, 150.0, 200.0, 300.0, 400.0, 600.0)
EDMD_CHATTER_EARLY = ((  # N = 1155: r, then tc = 1e-6-1e-3
                       ((0.769, 0.878, 0.944, 0.989, 1.031), (0.774, 0.903, 0.956, 1.014, 1.024),
                        (0.892, 0.932, 0.971, 0.997, 1.022), (0.957, 1.021, 1.031, 1.022, 1.005)),
                       ((0.799, 0.823, 0.842, 0.908, 0.974), (0.803, 0.840, 0.874, 0.898, 0.959),
                        (0.869, 0.991, 1.011, 1.012, 1.002), (1.016, 1.010, 1.011, 1.009, 1.014)),
                       ((1.004, 1.011, 0.981, 0.977, 0.975), (0.985, 1.017, 1.037, 1.029, 1.013),
                        (0.925, 0.960, 0.976, 0.992, 1.000), (1.020, 0.994, 0.972, 0.989, 0.999)),
                       ((0.986, 1.002, 1.008, 0.993, 1.013), (1.021, 1.013, 1.007, 1.005, 1.004),
                        (0.964, 0.974, 0.976, 0.992, 0.989), (0.999, 0.999, 0.994, 0.990, 1.003))),
                      (  # N = 2310: r, then tc = 1e-6-1e-3
                       ((0.932, 0.962, 0.935, 0.930, 1.035), (0.829, 0.851, 0.913, 0.979, 0.991),
                        (0.777, 0.863, 0.917, 0.974, 0.989), (0.845, 0.917, 0.949, 0.977, 0.990)),
                       ((0.952, 0.968, 0.948, 0.966, 0.999), (0.817, 0.959, 0.979, 1.010, 0.978),
                        (0.987, 1.042, 1.086, 1.038, 1.020), (0.995, 1.019, 1.004, 0.995, 0.998)),
                       ((0.805, 0.889, 0.940, 0.981, 0.991), (0.855, 0.880, 0.913, 1.021, 1.040),
                        (1.066, 1.116, 1.156, 1.135, 1.067), (0.979, 0.976, 0.976, 0.978, 0.990)),
                       ((1.001, 1.060, 1.092, 1.102, 1.058), (0.898, 0.947, 0.978, 1.006, 1.002),
                        (0.958, 0.982, 0.986, 0.976, 1.002), (1.016, 1.013, 1.010, 1.005, 1.002))),
                      (  # N = 3300: r, then tc = 1e-6-1e-3
                       ((0.666, 0.802, 0.870, 0.947, 0.988), (0.771, 0.879, 0.905, 0.961, 0.999),
                        (0.808, 0.919, 0.928, 0.968, 0.985), (0.917, 0.953, 0.983, 1.004, 0.998)),
                       ((0.755, 0.906, 0.915, 0.958, 0.966), (0.811, 0.906, 0.949, 0.991, 1.012),
                        (0.813, 0.940, 1.002, 1.014, 1.004), (1.015, 1.074, 1.047, 1.023, 1.009)),
                       ((0.851, 0.902, 0.939, 0.980, 0.954), (0.897, 0.942, 0.959, 0.987, 1.000),
                        (0.955, 0.968, 0.988, 0.987, 0.995), (0.989, 1.000, 1.012, 1.007, 1.001)),
                       ((0.855, 0.907, 0.935, 0.980, 0.990), (1.029, 1.067, 1.049, 1.036, 1.013),
                        (0.938, 1.004, 1.040, 1.062, 1.021), (1.069, 1.078, 1.065, 1.044, 1.032))),
                      (  # N = 4620: r, then tc = 1e-6-1e-3
                       ((0.506, 0.612, 0.708, 0.858, 0.913), (0.861, 0.913, 0.975, 1.042, 1.018),
                        (0.831, 0.883, 0.933, 0.939, 0.952), (0.938, 0.981, 1.003, 1.007, 1.001)),
                       ((1.012, 1.149, 1.140, 1.069, 1.041), (0.805, 0.903, 0.947, 0.957, 0.978),
                        (0.831, 0.915, 0.949, 0.981, 0.990), (0.998, 1.032, 1.045, 1.054, 1.033)),
                       ((0.887, 1.037, 1.107, 1.179, 1.087), (0.921, 0.984, 0.977, 1.031, 1.014),
                        (0.836, 0.879, 0.903, 0.941, 1.015), (1.041, 1.046, 1.034, 1.042, 1.026)),
                       ((0.770, 0.901, 0.976, 0.999, 0.976), (0.970, 1.065, 1.116, 1.106, 1.063),
                        (0.877, 0.931, 0.952, 1.007, 0.991), (1.061, 1.077, 1.064, 1.077, 1.064))))


def chatter_plugs(r: float) -> list:
    """The plug widths (d) of the chatter table's channels at restitution ``r``
    (:data:`EDMD_CHATTER_PLUG`, interpolated linearly in r, held at the table's r)."""
    rr = min(max(r, EDMD_CHATTER_R[0]), EDMD_CHATTER_R[-1])
    return [float(np.interp(rr, EDMD_CHATTER_R, row)) for row in EDMD_CHATTER_PLUG]


def chatter_depth(r: float, plug_width: float) -> float:
    """The chatter table's depth coordinate of a plug of ``plug_width`` (d) at restitution
    ``r``: k at the plug of the table's k-th channel (:func:`chatter_plugs`), linear in log
    plug_width between them and beyond the end ones; not held (-inf without a plug)."""
    if plug_width <= 0:
        return -math.inf
    w = np.log(chatter_plugs(r))
    x = math.log(plug_width)
    k = int(np.clip(np.searchsorted(w, x) - 1, 0, len(w) - 2))
    return k + (x - w[k]) / (w[k + 1] - w[k])


def chatter_factor(r: float, tc: float, plug_width: float = EDMD_CHATTER_PLUG[0][0],
                   t_end: float = EDMD_CHATTER_T[-1]) -> float:
    """The run's collisions over the count's hydro state's at restitution ``r``, TC time
    ``tc``, the count state's plug width ``plug_width`` (d) and, from a random start, the run's
    length ``t_end`` (:data:`EDMD_CHATTER`, :data:`EDMD_CHATTER_EARLY`; at the depth
    :func:`chatter_depth`, held at the table's edges; 1 at r >= 0.95)."""
    from scipy.interpolate import RegularGridInterpolator

    if r >= EDMD_CHATTER_R[-1]:
        return 1.0

    def held(v, edges):
        return min(max(v, edges[0]), edges[-1])

    depths = tuple(float(k) for k in range(len(EDMD_CHATTER_PLUG)))
    x = (held(chatter_depth(r, plug_width), depths), held(r, EDMD_CHATTER_R),
         math.log10(held(tc, EDMD_CHATTER_TC)), held(t_end, EDMD_CHATTER_T))
    early = np.ones(np.shape(EDMD_CHATTER) + (len(EDMD_CHATTER_T),))
    early[:, :-1, :, :-1] = EDMD_CHATTER_EARLY  # r = 0.95: no chatter at any length
    grid = RegularGridInterpolator(
        (depths, EDMD_CHATTER_R, np.log10(EDMD_CHATTER_TC), EDMD_CHATTER_T),
        np.log(EDMD_CHATTER)[..., None] + np.log(early))
    return float(np.exp(grid(x)))


#: the TC time of the EDMD runs where the config gives none (workflow/schemas: edmd.tc)
EDMD_TC_DEFAULT = 1.0e-4
#: from a random start (at rest) the collision rate grows as 1 - exp(-t / tau), tau = this
#: times u_bar / g: the two random starts at L/H = 1.9375 (N = 10044, docs/fig4.md) made by
#: t = 300-600 (t - D) times their late rate with D = 82-87, i.e. 0.68-0.72 u_bar / g
#: (u_bar = 121, the hydro's)
TRANSIENT_TAU = 0.7


def _mean_abs_normal(mu, var):
    """E|mu + sqrt(var) Z| for a standard normal Z (the folded normal's mean)."""
    from scipy.special import erf

    sig = np.sqrt(np.maximum(var, 1e-300))
    return (sig * math.sqrt(2.0 / math.pi) * np.exp(-0.5 * (mu / sig) ** 2)
            + mu * erf(mu / (sig * math.sqrt(2.0))))


def event_rates(hyd: dict, L: float, H: float) -> dict:
    r"""Events per unit time of the steady state ``hyd`` (MD units): ``pair`` collisions
    (:func:`collision_rate`), ``cross`` (cell crossings) and ``wall`` (disk-wall collisions).

    Cell crossings by Rice's formula (crossings of a line = the density at it times the mean
    |velocity| across it, for any motion, caged or free): cells of side L / floor(L) along x
    that move with the median velocity U of the disks (edmd_set_frame), rows of side about 1
    across y,

        Gamma_x = (L / c_x) int n E|u - U + xi| dy,   Gamma_y = (L / c_y) int n sqrt(2 T / pi) dy,

    with xi ~ N(0, T). Wall collisions: the flux of centres onto each wall, L n_c sqrt(T / 2 pi),
    with the contact density n_c = n (1 + 2 nu chi) of the wall theorem (p = n_c T).
    """
    from hydro.closures import get

    y, n = np.asarray(hyd["y"]), np.asarray(hyd["n"])
    u, T = np.asarray(hyd["u"]), np.maximum(np.asarray(hyd["T"]), 0.0)
    # the frame: the median of the disks' mean velocities (weighted by the density)
    order = np.argsort(u)
    # each point's share of the disks (its trapezoid weight n dy)
    share = n * np.gradient(y)
    cum = np.cumsum(share[order])
    U = float(u[order][np.searchsorted(cum, 0.5 * cum[-1])]) if cum[-1] > 0 else 0.0
    cx = L / max(math.floor(L), 1)
    cy = H / max(math.floor(H), 1)
    gx = L / cx * float(np.trapezoid(n * _mean_abs_normal(u - U, T), y))
    gy = L / cy * float(np.trapezoid(n * np.sqrt(2.0 * T / math.pi), y))
    rel = np.minimum(n[[0, -1]] / N_MAX, 0.999)
    chi = get("enskog").chi(rel)
    nc = n[[0, -1]] * (1.0 + 2.0 * NU_MAX * rel * chi)
    gw = L * float(np.sum(nc * np.sqrt(T[[0, -1]] / (2.0 * math.pi))))
    # the disks a prediction tests: the others in the 3 x 3 cells, where the collisions are
    dens = n * n * _chi_cost(n) * np.sqrt(T)
    m = (float(np.trapezoid(dens * (9.0 * cx * cy * n - 1.0), y))
         / max(float(np.trapezoid(dens, y)), 1e-300))
    return {"pair": collision_rate(hyd, L), "cross": gx + gy, "cross_x": gx, "cross_y": gy,
            "wall": gw, "frame_velocity": U, "neighbours": m}


def edmd_cost_factor(ev: dict, walls: str) -> float:
    """CPU time per pair collision of a state with events ``ev`` (:func:`event_rates`) over that
    of the state EDMD_RATE was measured on: its crossings and wall collisions per pair
    collision at their :data:`EDMD_EVENT_WEIGHTS`, and the pair tests of each prediction, a
    share :data:`EDMD_SCAN_SHARE` of a pair collision's cost, in proportion to the disks
    tested (:data:`EDMD_REF_EVENTS` ``neighbours`` at the reference)."""
    pc = max(ev["pair"], 1e-300)
    ref = EDMD_REF_EVENTS
    ww = EDMD_EVENT_WEIGHTS.get(walls, EDMD_EVENT_WEIGHTS["rough"])
    this = (1.0 - EDMD_SCAN_SHARE + EDMD_SCAN_SHARE * ev["neighbours"] / ref["neighbours"]
            + EDMD_EVENT_WEIGHTS["cross"] * ev["cross"] / pc + ww * ev["wall"] / pc)
    return this / (1.0 + EDMD_EVENT_WEIGHTS["cross"] * ref["cross"]
                   + EDMD_EVENT_WEIGHTS["rough"] * ref["wall"])


def lammps_neighbours(hyd: dict, cutoff: float = LAMMPS_NEIGHBOUR_CUTOFF) -> float:
    """The mean number of other disks within ``cutoff`` of a disk (the neighbour list's reach),
    weighted by the disks: int n (pi cutoff^2 n - 1) dy / int n dy."""
    n, y = np.asarray(hyd["n"]), np.asarray(hyd["y"])
    return float(np.trapezoid(n * (math.pi * cutoff ** 2 * n - 1.0), y) / np.trapezoid(n, y))


def lammps_cost_factor(hyd: dict | None) -> float:
    """CPU time per particle-step of the state ``hyd`` over that of the default plug scene
    (LAMMPS_RATE's): the pair forces and neighbour builds, a share :data:`LAMMPS_PAIR_SHARE`,
    in proportion to the neighbours (:func:`lammps_neighbours`), the rest per particle;
    1 without a state."""
    if hyd is None:
        return 1.0
    m = lammps_neighbours(hyd)
    return 1.0 - LAMMPS_PAIR_SHARE + LAMMPS_PAIR_SHARE * m / LAMMPS_REF_NEIGHBOURS


def collisions_by(rate: float, t_end: float, u_bar: float, start: str = "random") -> float:
    """Pair collisions of a run to ``t_end`` at the steady ``rate``: from a random start (at
    rest) the rate grows as 1 - exp(-t / tau), tau = :data:`TRANSIENT_TAU` u_bar / g, so the
    run makes rate (t_end - tau (1 - exp(-t_end / tau))); from a hydro start, rate t_end."""
    if start != "random" or not u_bar > 0:
        return rate * t_end
    tau = TRANSIENT_TAU * u_bar
    return rate * (t_end - tau * (1.0 - math.exp(-t_end / tau)))


#: CPU seconds of the pipeline's other jobs at the default settings: medians of four fresh-clone
#: pipelines of the default sweep (2026-12-16, their Snakemake benchmark files): the scene's
#: hydro solve (with the variants and wall positions), its linear stability (one-phase: 9-15 s;
#: a plug state: 73.2-74.2 s over the six plug scenes of the default sweep and the fig4 preset
#: on 2026-12-22, since the job's shift-invert speed-up; 159-217 s before), a phase border (per
#: channel geometry, at the default 11 densities of hydro.border_f), a branch (per geometry and
#: density), coarse-graining one MD run (:data:`PROFILES_SECONDS`), the closures' periodic
#: boxes, and about 3 s (Python start, imports) for each small job: scene, EDMD scene, compare,
#: closures, summary, figures. On 2026-12-22, a fast day, the borders, branches, closure states
#: and boxes took 0.4-0.6 of these (the default sweep's fresh-clone pipeline). The fitted
#: closure's hydro jobs (fresh-clone pipeline of 2026-12-17, their benchmark files' CPU time):
#: a scene's closure states, 38.3 s with both wall conditions (rough walls) and 18.8 s with one
#: (bounce-back); a closure's phase border at the 7 densities of its figure, 2.7-4.6 s
JOB_SECONDS = {"hydro_scene": 14.8, "stability_plug": 74.0, "stability_one_phase": 11.0,
               "border": 12.0, "branch": 11.0, "box": 7.0, "small": 3.0,
               "closure_states_two_walls": 38.3, "closure_states_one_wall": 18.8,
               "closure_border": 3.4}
#: coarse-graining one MD run: (fixed, per disk and frame) CPU seconds, the least-squares line
#: through eight jobs of 2026-12-22 (the default sweep's three EDMD runs and its LAMMPS dump,
#: 2.4e4-7.0e4 disk-frames, 3.39-3.54 s; the fig4 preset's four, 0.78-3.1e6, 3.41-4.99 s;
#: residuals within 0.4 s): mostly the start-up, the frames read once into memory
PROFILES_SECONDS = (3.4, 5.0e-7)
BORDER_F_REF = 11

#: solve_bvp tolerance of the plan's hydro states: the collision rate it needs moves by 0.05 %
#: between 1e-5 and 1e-3 on the default scenes (13116 against 13113 and 27936 against 27951
#: collisions per time), far below the cost model's own spread, at less than half the solve time
PLAN_TOL = 1e-3


def hydro_state(scene, closure: str, boundary: str, tol: float = PLAN_TOL):
    """The compared hydro state of a scene in MD units (d, sqrt(g d), g d): y, n, u, T
    (None if none converged)."""
    from hydro.branch import solve
    from hydro.io import compared_state
    from hydro.walls import for_scene

    hp = scene.hydro()
    # a wall the hydro has no conditions for (flat: no steady state) is estimated as no-slip
    walls = scene.walls if WALLS[scene.walls].hydro else "bounce-back"
    wall = for_scene(walls, boundary, hp["eps"], scene.L)
    s = compared_state(solve(hp["R"], hp["f"], closure, 0.0, tol, wall=wall))
    if s is None:
        return None
    Hh = hp["H"]
    return {"y": s.y * Hh, "n": s.n * N_MAX, "u": s.u(hp["eps"]) * math.sqrt(Hh),
            "T": s.T(hp["eps"]) * Hh, "plug": bool(s.plug_width > 0),
            "plug_width": float(s.plug_width) * Hh}


def count_state(scene, boundary: str, fallback=None, tol: float = PLAN_TOL):
    """The hydro state the EDMD's collisions are counted from (:func:`count_closure`), with
    the scene's wall conditions; ``fallback`` (the scene's own state) where it has none."""
    st = hydro_state(scene, count_closure(), boundary, tol)
    return st if st is not None else fallback


#: each engine's config key of its time between frames
FRAME_KEY = {"edmd": "sample_interval", "lammps": "dump_interval"}


def run_settings(config: dict, scene, engine: str, state=None) -> dict:
    """Run length and frame interval of one engine on one scene, and their predicted errors
    (analysis/errors.py): the configured ones, or with ``accuracy.target`` set the cheapest the
    error model says meet it (keys of ``accuracy.fixed`` keep their configured values).

    Returns {"t_end", "frame_interval", "errors" {X: relative error or None}, "window",
    "transient", "target", "chosen" (the keys the model set), "why"} and for LAMMPS "overlap"
    (the stiffness: with a target the softest whose measured systematic error is at most half
    of it, :func:`analysis.errors.lammps_overlap`); errors are None where no hydro state
    converged to predict them from.
    """
    from .errors import QUANTITIES, choose, error_times, lammps_overlap, outside_range

    sec = config.get(engine, {})
    t_key, f_key = "t_end", FRAME_KEY[engine]
    defaults = {"edmd": (600.0, 10.0), "lammps": (200.0, 10.0)}[engine]
    t_end = float(sec.get(t_key, defaults[0]))
    frames = float(sec.get(f_key, defaults[1]))
    acc = config.get("accuracy", {}) or {}
    target = acc.get("target")
    fixed = set(acc.get("fixed") or [])
    if state is None:
        state = hydro_state(scene, config.get("closure", "enskog"),
                            config.get("hydro", {}).get("boundary", "auto"))
    out = {"t_end": t_end, "frame_interval": frames, "target": target, "chosen": [],
           "errors": {X: None for X in QUANTITIES}, "window": None, "transient": None}
    if engine == "lammps":
        out["overlap"] = float(sec.get("overlap", 0.02))
    if state is None:
        out["why"] = "no hydro state converged to predict the errors from"
        return out
    times = error_times(state, scene.N, scene.L, scene.H)
    out["outside_range"] = outside_range(scene)
    keep_t = target is None or f"{engine}.{t_key}" in fixed
    keep_f = target is None or f"{engine}.{f_key}" in fixed
    ch = choose(times, target if target is not None else 1.0, frames,
                t_end=t_end if keep_t else None, fixed_frames=keep_f)
    out.update({"t_end": ch["t_end"], "frame_interval": ch["frame_interval"],
                "errors": ch["errors"], "window": ch["window"], "transient": ch["transient"],
                "chosen": [k for k, keep in ((f"{engine}.{t_key}", keep_t),
                                             (f"{engine}.{f_key}", keep_f)) if not keep]})
    if ch["window"] <= 0:
        out["why"] = (f"{engine}.{t_key} = {t_end:g} leaves no steady window after the "
                      f"predicted transient ({ch['transient']:.0f}, an upper envelope)")
    elif target is None:
        out["why"] = "configured settings (no accuracy.target)"
    else:
        worst = max(ch["errors"], key=ch["errors"].get)
        out["why"] = (f"window {ch['window']:.0f} after a transient of {ch['transient']:.0f} "
                      f"(limited by {ch['limited_by']}); largest predicted error "
                      f"{ch['errors'][worst]:.2%} ({worst})")
    if out["outside_range"]:
        out["why"] += "; " + "; ".join(out["outside_range"])
    if engine == "lammps" and target is not None and "lammps.overlap" not in fixed:
        out["overlap"], why = lammps_overlap(target)
        out["chosen"].append("lammps.overlap")
        out["why"] += "; " + why
    return out


def lammps_short_run(t_end: float | None = None) -> dict:
    """One run of :data:`LAMMPS_CALIBRATION_RUN` (or to ``t_end``) in a temporary directory:
    ``particle_steps_per_second`` over the LAMMPS process's CPU time (user + sys, so other
    jobs on the machine do not count), ``cpu_seconds``, ``steps``, ``atoms``."""
    import resource
    import shutil
    import tempfile

    from lammps_inputs.generate import LammpsSettings, derived, wall_disks, write_inputs
    from lammps_inputs.run import run_lammps
    from plugflow.scene import Scene

    c = LAMMPS_CALIBRATION_RUN
    sc = Scene(r=c["r"], f=c["f"], N=c["N"], L_over_H=c["L_over_H"], walls="rough")
    t = float(t_end if t_end is not None else c["t_end"])
    s = LammpsSettings(t_end=t, dump_interval=min(10.0, t / 2))
    d = derived(sc, s)
    atoms = sc.N + len(wall_disks(sc.L, sc.H))
    work = Path(tempfile.mkdtemp(prefix="plugflow-calibrate-"))
    try:
        write_inputs(sc, s, work)
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        run_lammps(work)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    cpu = (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)
    return {"particle_steps_per_second": d["steps"] * atoms / max(cpu, 1e-9),
            "cpu_seconds": cpu, "steps": d["steps"], "atoms": atoms}


def calibrate(rounds: int = 3, lammps: bool = False, lammps_rounds: int = 2) -> dict:
    """The EDMD's speed on this machine now, relative to :data:`EDMD_RATE`: the median of
    ``rounds`` short runs (:data:`EDMD_CALIBRATION_RUN`, about 1 CPU s each) over
    :data:`EDMD_CALIBRATION_RATIO` times the table's rate at N = 6480. Keys ``edmd_speed``,
    ``edmd_rate_now`` (production collisions per CPU second), ``runs``, ``cpu_seconds`` (of
    all the timing runs). With ``lammps``, LAMMPS' too: the median of ``lammps_rounds`` short
    runs (:func:`lammps_short_run`, about 3 CPU s each) over
    :data:`LAMMPS_CALIBRATION_RATIO` and :data:`LAMMPS_RATE`: keys ``lammps_speed``,
    ``lammps_rate_now`` (production particle-steps per CPU second), ``lammps_runs``."""
    import statistics

    from edmd.bench import bench

    rates, cpu = [], 0.0
    for _ in range(rounds):
        r = bench(**EDMD_CALIBRATION_RUN, progress=False)
        rates.append(r["collisions_per_second"])
        cpu += r["cpu_seconds"]
    now = statistics.median(rates) / EDMD_CALIBRATION_RATIO
    out = {"edmd_speed": now / edmd_rate(6480), "edmd_rate_now": now, "runs": rates}
    if lammps:
        lrates = []
        for _ in range(lammps_rounds):
            r = lammps_short_run()
            lrates.append(r["particle_steps_per_second"])
            cpu += r["cpu_seconds"]
        lnow = statistics.median(lrates) / LAMMPS_CALIBRATION_RATIO
        out.update({"lammps_speed": lnow / LAMMPS_RATE, "lammps_rate_now": lnow,
                    "lammps_runs": lrates})
    out["cpu_seconds"] = cpu
    return out


def plan(config: dict, cores: int = 2, edmd_speed: float = 1.0,
         lammps_speed: float = 1.0) -> dict:
    """Per scene and engine: predicted CPU seconds, peak memory and relative errors
    (analysis/errors.py); totals (the keys of ``plugflow plan --json``). ``edmd_speed``: the
    engine's speed relative to :data:`EDMD_RATE` (:func:`calibrate`), dividing the EDMD runs'
    predicted CPU time (not their fixed start-up second, nor the frames); ``lammps_speed``
    likewise relative to :data:`LAMMPS_RATE`, dividing the LAMMPS runs'."""
    for name, v in (("edmd_speed", edmd_speed), ("lammps_speed", lammps_speed)):
        if not (v > 0 and math.isfinite(v)):
            raise ValueError(f"{name} = {v} must be positive and finite")
    from lammps_inputs.generate import LammpsSettings, derived, wall_disks
    from plugflow.config import lammps_runs, scenes

    engines = config.get("engines", {})
    lmp = config.get("lammps", {})
    edmd_cfg = config.get("edmd") or {}
    hyd_cfg = config.get("hydro", {})
    rows = []
    for sc, with_lammps in zip(scenes(config), lammps_runs(config), strict=True):
        row = {"scene": {"r": sc.r, "f": sc.f, "N": sc.N, "L_over_H": sc.L_over_H,
                         "walls": sc.walls}}
        st = hydro_state(sc, config.get("closure", "enskog"), hyd_cfg.get("boundary", "auto"))
        if engines.get("edmd", True):
            rs = run_settings(config, sc, "edmd", state=st)
            cst = count_state(sc, hyd_cfg.get("boundary", "auto"), fallback=st)
            if cst is None:
                row["edmd"] = {"cpu_seconds": None, "memory_mb": None,
                               "note": "no hydro state to predict the collisions from"}
            else:
                row["edmd"] = _edmd_run(sc, cst, rs, edmd_cfg, edmd_speed,
                                        edmd_cfg.get("start", "random"))
            row["edmd"].update({"error": rs["errors"], "settings": rs})
            if (config.get("hysteresis") or {}).get("plug_from_r") is not None:
                # the second run from a plug: the same scene, settings and length, started
                # moving (no start deficit)
                row["edmd_plug"] = dict(row["edmd"])
                if cst is not None:
                    row["edmd_plug"].update(_edmd_run(sc, cst, rs, edmd_cfg, edmd_speed,
                                                      "hydro"))
        if with_lammps:  # not between bounce-back walls, nor where a scene switches it off
            rs = run_settings(config, sc, "lammps", state=st)
            s = LammpsSettings(**({k: lmp[k] for k in ("v_ref", "dt_factor", "walls", "seed")
                                   if k in lmp}
                                  | {"t_end": rs["t_end"], "dump_interval": rs["frame_interval"],
                                     "overlap": rs["overlap"]}))
            d = derived(sc, s)
            atoms = sc.N + (len(wall_disks(sc.L, sc.H)) if s.walls == "rough" else 0)
            ranks = int(lmp.get("ranks", 1))
            per = lammps_cost_factor(st) / (LAMMPS_RATE * lammps_speed)
            row["lammps"] = {"cpu_seconds": d["steps"] * atoms * per,
                             "steps": d["steps"], "atoms": atoms,
                             "memory_mb": ranks * (LAMMPS_MEMORY[0]
                                                   + LAMMPS_MEMORY[1] * atoms / 1e6),
                             "error": rs["errors"], "settings": rs}
        row["other"] = {"cpu_seconds": _other_jobs(config, sc, st, row)}
        rows.append(row)
    geometries = len({(r["scene"]["N"], r["scene"]["L_over_H"], r["scene"]["walls"])
                      for r in rows})
    sweep = 0.0
    if engines.get("hydro", True):
        nf = len(hyd_cfg.get("border_f", [0] * BORDER_F_REF))
        sweep += geometries * (JOB_SECONDS["border"] * nf / BORDER_F_REF
                               + JOB_SECONDS["branch"] * len(hyd_cfg.get("branch_f", [0.5])))
    fit = engines.get("edmd", True) and config.get("closures", {}).get("fit", True)
    if fit:  # the boxes, the fit, the table; a phase border per closure (enskog, gzb, fitted)
        sweep += JOB_SECONDS["box"] + 2 * JOB_SECONDS["small"] + 3 * JOB_SECONDS["closure_border"]
    if (engines.get("edmd", True) and engines.get("hydro", True)
            and config.get("figures", {}).get("md_branches", False)):
        sweep += 4 * JOB_SECONDS["branch"] + JOB_SECONDS["small"]  # the w(R) figure's branches
    sweep += 2 * JOB_SECONDS["small"]  # summary and figures
    if any("edmd_plug" in r for r in rows):  # the plug's own hydro state, per geometry
        sweep += geometries * (JOB_SECONDS["small"] + JOB_SECONDS["hydro_scene"])
    jobs = [r[e]["cpu_seconds"] for r in rows for e in ("edmd", "edmd_plug", "lammps", "other")
            if e in r and r[e]["cpu_seconds"] is not None] + [sweep]
    total = sum(jobs)
    # wall time on the given cores: the jobs are independent; the longest bounds it below
    wall = max(total / max(cores, 1), max(jobs) if jobs else 0.0)
    return {"scenes": rows, "sweep_jobs": {"cpu_seconds": sweep},
            "total_cpu_hours": total / 3600.0, "wall_hours": wall / 3600.0, "cores": cores,
            "edmd_speed": edmd_speed, "lammps_speed": lammps_speed}


#: The cost model's own scatter, measured: ln(predicted / measured CPU s) of one EDMD run is
#: taken normal about 0 with the standard deviation sigma = sqrt(s0^2 + (s ln K)^2 + b^2)
#: (:func:`cost_sigma`), K the run's chatter factor (:func:`chatter_factor`): s0 the scatter
#: of the cost per collision and of the count, s the chatter's, which grows with it, b the
#: bounce-back plug's (:data:`EDMD_BOUNCE_BACK_SCATTER`). (s0, s) is the maximum-likelihood fit
#: to the calibrated EDMD runs of benchmarks/plan_runs.json (`benchmarks/plan_check.py --fit`:
#: the 103 of the first to thirteenth batches and the seeds 2 and 3 of two of their scenes at
#: tc = 1e-6, 2026-12-24, with the chatter's growth of :data:`EDMD_CHATTER_EARLY` and the
#: bounce-back lean), scenes the model was not built on but whose misses moved the chatter
#: table (docs/plan.md, "The cost's range"), so a batch run after the fit is its check. It was
#: (0.137, 0.188) over the first 78; the seeds at tc = 1e-6, below the plan's factor for
#: every seed, moved s
EDMD_COST_SCATTER = (0.134, 0.211)
#: (b, r1, r2): the chatter's extra scatter between bounce-back walls, b at r <= r1, falling
#: linearly to 0 at r2. The 28 bounce-back plugs measured at r = 0.8-0.85
#: (:data:`EDMD_BOUNCE_BACK_PLUGS`) lie at ln(measured / table factor) = 0.140 on average
#: (:data:`EDMD_BOUNCE_BACK_LEAN`) with standard deviation 0.239 (docs/plan.md, "The cost's
#: range"); b is that deviation less the rough walls' seed scatter there (0.09) in quadrature,
#: sqrt(0.239^2 - 0.09^2) = 0.222. At r = 0.9 the table's channels lie within 0.95-1.05 (rms
#: 0.037). Seeds of one scene span 1.42-2.82 (r = 0.8, N = 2400, tc = 1e-4, t = 400). Their
#: collision rate jumps between levels (at N = 3300, r = 0.85 from 0.42 to 0.80 million per
#: unit time at t = 240) while the flow's mean velocity and temperature stay (78 and 21-25):
#: the plug's chatter, not a change of the flow
EDMD_BOUNCE_BACK_SCATTER = (0.222, 0.85, 0.90)
#: the measurements of :data:`EDMD_BOUNCE_BACK_SCATTER` and :data:`EDMD_BOUNCE_BACK_LEAN`, as
#: (where, r, the run's chatter factor over the rough table's at the run's t_end): bounce-back
#: plugs at r = 0.8-0.85, f = 0.6, L/H = 1.25, tc = 1e-4 and t = 600 unless said
EDMD_BOUNCE_BACK_PLUGS = (
    # the table's channels and seeds, `benchmarks/plan_chatter.py --scan DIR --walls
    # bounce-back`, then `plan_chatter.py DIR/*/traj.h5` (2026-12-24)
    ("scan N = 1155", 0.8, 1.126), ("scan N = 2310", 0.8, 1.056),
    ("scan N = 2310 seed 2, t = 400", 0.8, 1.310), ("scan N = 2400 seed 2, t = 400", 0.8, 1.034),
    ("scan N = 2400 seed 3, t = 400", 0.8, 1.284), ("scan N = 2500, t = 400", 0.8, 1.049),
    ("scan N = 3300", 0.8, 0.695), ("scan N = 4620", 0.8, 1.207),
    ("scan N = 1155", 0.825, 0.995), ("scan N = 2310", 0.825, 1.043),
    ("scan N = 3300", 0.825, 0.852), ("scan N = 4620", 0.825, 0.974),
    ("scan N = 1155", 0.85, 0.895), ("scan N = 2310", 0.85, 1.223),
    ("scan N = 3300", 0.85, 1.865), ("scan N = 4620", 0.85, 0.926),
    # the batches' (benchmarks/plan_batch_2026-12-24_*.json; L/H, f, tc and t their own)
    ("batch 4", 0.8, 1.172), ("batch 6", 0.815, 1.352), ("batch 7", 0.845, 1.114),
    ("batch 9", 0.81, 1.461), ("batch 10", 0.83, 1.852), ("batch 10, tc = 1e-5", 0.85, 0.915),
    ("batch 11", 0.8, 2.054), ("batch 12, N = 1600", 0.8, 1.115),
    ("batch 12, N = 3000", 0.82, 1.172), ("batch 12, L/H = 1.5", 0.84, 1.239),
    ("batch 12, tc = 1e-5", 0.81, 1.229), ("batch 12, N = 2000", 0.85, 0.965))
#: ln of the bounce-back plug's chatter over the rough table's at r <= r1 of
#: :data:`EDMD_BOUNCE_BACK_SCATTER`, falling linearly to 0 at its r2: the mean of
#: :data:`EDMD_BOUNCE_BACK_PLUGS`, 0.140 +- 0.045 (a factor 1.15, 95 % 1.05-1.26; Student's t
#: against no lean p = 0.004). A fit to those plugs, the batches' among them: the scan's 16
#: alone give 0.068 +- 0.055, the 12 batch plugs 0.237 +- 0.069 (Welch's test of the two:
#: p = 0.07). Its cause is not known. The four batch plugs at r = 0.86-0.88 lie at ln -0.08 to
#: 0.12 (mean 0.006) where the taper says 0.06-0.11
EDMD_BOUNCE_BACK_LEAN = 0.140
#: ``cpu_seconds_range`` is the estimate times exp(-+ z sigma): z = 2, the normal's 95 % range
EDMD_COST_Z = 2.0


def _bounce_back_taper(r: float, walls: str) -> float:
    """1 between bounce-back walls at r <= r1 of :data:`EDMD_BOUNCE_BACK_SCATTER`, falling
    linearly to 0 at its r2; 0 between other walls."""
    if walls != "bounce-back":
        return 0.0
    _, r1, r2 = EDMD_BOUNCE_BACK_SCATTER
    return min(max((r2 - r) / (r2 - r1), 0.0), 1.0)


def bounce_back_scatter(r: float, walls: str) -> float:
    """The term b of :func:`cost_sigma`: :data:`EDMD_BOUNCE_BACK_SCATTER` between bounce-back
    walls at restitution ``r``, 0 between other walls."""
    return EDMD_BOUNCE_BACK_SCATTER[0] * _bounce_back_taper(r, walls)


def bounce_back_lean(r: float, walls: str) -> float:
    """The factor on the chatter table's :func:`chatter_factor` between ``walls`` at
    restitution ``r``: exp(:data:`EDMD_BOUNCE_BACK_LEAN`) between bounce-back walls at r <= r1,
    tapered as :func:`bounce_back_scatter`, 1 between other walls."""
    return math.exp(EDMD_BOUNCE_BACK_LEAN * _bounce_back_taper(r, walls))


def cost_sigma(chatter: float, r: float = 1.0, walls: str = "rough") -> float:
    """The standard deviation of ln(predicted / measured CPU s) of one EDMD run whose chatter
    factor is ``chatter``, at restitution ``r`` between ``walls`` (:data:`EDMD_COST_SCATTER`,
    :func:`bounce_back_scatter`)."""
    s0, s = EDMD_COST_SCATTER
    return math.sqrt(s0 ** 2 + (s * math.log(chatter)) ** 2 + bounce_back_scatter(r, walls) ** 2)


def chatter_band(chatter: float) -> tuple:
    """The range one run's chatter factor may take about the table's ``chatter``
    (:data:`EDMD_CHATTER_SCATTER`): (chatter / b, chatter b), ln b = max(a, s |ln chatter|)."""
    a, s = EDMD_CHATTER_SCATTER
    b = math.exp(max(a, s * abs(math.log(chatter))))
    return chatter / b, chatter * b


def _edmd_run(sc, st: dict, rs: dict, edmd_cfg: dict, speed: float, start: str) -> dict:
    """One EDMD run's predicted cost (the module's docstring): its collisions from the state
    ``st`` over ``rs["t_end"]`` from ``start``, each at the state's cost per collision, plus
    its start-up, frames and column record; the TC guard's chatter (:func:`chatter_factor`,
    between bounce-back walls times :func:`bounce_back_lean`) multiplies the pair collisions,
    ``tc_chatter_range`` is the band of its seeds (:func:`chatter_band`),
    ``cpu_seconds_range`` the cost model's measured 95 % range (:func:`cost_sigma`), and
    ``note`` says where the table is left."""
    tc = float(edmd_cfg.get("tc", EDMD_TC_DEFAULT))
    plug = float(st.get("plug_width", 0.0))
    # the chatter's growth counts from a random start; from a hydro or plug start the table's
    # factor at t = 600 (EDMD_CHATTER_EARLY)
    chatter = chatter_factor(sc.r, tc, plug,
                             rs["t_end"] if start == "random" else EDMD_CHATTER_T[-1])
    chatter *= bounce_back_lean(sc.r, sc.walls)  # the table is of rough walls
    frames = rs["t_end"] / rs["frame_interval"]
    samples = rs["t_end"] / column_interval({"walls": sc.walls,
                                             "sample_interval": rs["frame_interval"],
                                             "column_interval": edmd_cfg.get("column_interval")})
    # the chatter adds pair collisions, not crossings nor wall collisions
    ev = event_rates(st, sc.L, sc.H)
    ev["pair"] *= chatter
    coll = collisions_by(ev["pair"], rs["t_end"], mean_velocity(st), start)
    per = edmd_cost_factor(ev, sc.walls) / edmd_rate(sc.N)
    # the start-up, frames and column record are the same process's work on the same machine:
    # the day's speed divides them too (EDMD_FRAME_SECONDS)
    cpu = (coll * per + 1.0 + EDMD_FRAME_SECONDS * frames
           + EDMD_COLUMN_SECONDS * samples) / speed
    out = {"cpu_seconds": cpu,
           "collisions": coll,
           "events_per_collision": {"cell_crossing": ev["cross"] / ev["pair"],
                                    "wall": ev["wall"] / ev["pair"]},
           "memory_mb": EDMD_MEMORY[0] + EDMD_MEMORY[1] * sc.N / 1e6}
    out["tc_chatter"] = chatter
    sigma = cost_sigma(chatter, sc.r, sc.walls)
    out["cpu_seconds_range"] = [cpu * math.exp(-EDMD_COST_Z * sigma),
                                cpu * math.exp(EDMD_COST_Z * sigma)]
    if sc.r < EDMD_CHATTER_R[-1]:
        out["tc_chatter_range"] = list(chatter_band(chatter))
        out.update(_chatter_note(sc.r, tc, plug, chatter))
    return out


def _chatter_note(r: float, tc: float, plug: float, chatter: float) -> dict:
    """``{"note": ...}`` where the chatter table is left (r < 0.8, tc < 1e-6, a plug narrower
    or deeper than the table's at that r), saying which way its edge value likely errs: a more
    inelastic crystal, a smaller tc or a deeper crystal at tc <= 1e-4 chatters more, a
    narrower one less; at tc = 1e-3, where the guard makes half the deep crystal's collisions
    elastic, the deeper crystal collides less and the narrow one as its hydro state
    (docs/plan.md, "The TC guard's chatter")."""
    depth = chatter_depth(r, plug)
    small_tc = tc <= 3e-4
    outside = []
    if r < EDMD_CHATTER_R[0]:
        outside.append((f"r = {r:g} < {EDMD_CHATTER_R[0]:g}", +1))
    if tc < EDMD_CHATTER_TC[0]:
        outside.append((f"tc = {tc:g} < {EDMD_CHATTER_TC[0]:g}", +1))
    if depth > len(EDMD_CHATTER_PLUG) - 1 + 0.01:
        outside.append((f"a plug of {plug:.0f} d, deeper than the table's", +1 if small_tc else -1))
    elif depth < -0.01:
        outside.append(("no plug" if plug <= 0 else f"a plug of {plug:.0f} d, narrower than "
                        "the table's", -1 if small_tc else 0))
    if not outside:
        return {}
    # a cause that leaves the edge value close does not tip the others' direction
    signs = {s for _, s in outside if s != 0} or {0}
    bound = ("likely a lower bound" if signs == {+1} else "likely an upper bound"
             if signs == {-1} else "likely close" if signs == {0}
             else "no bound (its causes pull both ways)")
    plugs = chatter_plugs(r)
    w0, w1 = plugs[0], plugs[-1]
    return {"note": f"{' and '.join(w for w, _ in outside)}: outside the TC chatter table "
                    f"(r = 0.8-0.95, tc = 1e-6-1e-3, plugs of {w0:.0f}-{w1:.0f} d at this r); "
                    f"its edge value {chatter:.2f} is {bound}"}


def _other_jobs(config: dict, scene, state, row: dict) -> float:
    """CPU seconds of a scene's jobs besides the MD runs (:data:`JOB_SECONDS`)."""
    engines = config.get("engines", {})
    md = [e for e in ("edmd", "edmd_plug", "lammps") if e in row]
    t = JOB_SECONDS["small"]  # the scene file
    if md or engines.get("hydro", True):
        t += JOB_SECONDS["hydro_scene"]
    if engines.get("hydro", True) and config.get("figures", {}).get("stability", True):
        plug = state is not None and state["plug"]
        t += JOB_SECONDS["stability_plug" if plug else "stability_one_phase"]
    for e in md:
        st = row[e].get("settings") or {}
        frames = st.get("t_end", 0.0) / max(st.get("frame_interval", 10.0), 1e-9)
        t += PROFILES_SECONDS[0] + PROFILES_SECONDS[1] * (frames + 1) * scene.N
        t += 2 * JOB_SECONDS["small"]  # its scene file or settings, and the comparison
    if "edmd" in row:
        t += JOB_SECONDS["small"]  # the closures measured from the run
        if config.get("closures", {}).get("fit", True):  # its states under each closure
            two = WALLS[scene.walls].hydro == "kinetic"
            t += JOB_SECONDS["closure_states_two_walls" if two else "closure_states_one_wall"]
    return t


def plan_line(data: dict) -> str:
    """The plan in one line (``plugflow plan``'s last line; printed when the pipeline starts)."""
    per = {e: sum(r[e]["cpu_seconds"] for r in data["scenes"]
                  if e in r and r[e]["cpu_seconds"] is not None)
           for e in ("edmd", "edmd_plug", "lammps")}
    label = {"edmd_plug": "edmd plug starts"}
    parts = ", ".join(f"{label.get(e, e)} {v / 60:.3g}" for e, v in per.items()
                      if any(e in r for r in data["scenes"]))
    other = (sum(r["other"]["cpu_seconds"] for r in data["scenes"])
             + data["sweep_jobs"]["cpu_seconds"])
    parts += f", other jobs {other / 60:.3g}"
    errs = [(v, X) for r in data["scenes"] for e in ("edmd", "lammps") if e in r
            for X, v in (r[e].get("error") or {}).items() if v is not None]
    worst = (f"; largest predicted statistical error {max(errs)[0]:.2%} ({max(errs)[1]})"
             if errs else "")
    return (f"{len(data['scenes'])} scene(s), about {data['total_cpu_hours']:.3g} CPU hours "
            f"({parts} CPU min), {data['wall_hours']:.3g} hours on {data['cores']} cores"
            + worst)
