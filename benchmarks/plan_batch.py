"""The cost model of `plugflow plan` with the day's calibration, against a batch of runs of
scenes the model was not built on, each run alone on the machine.

Usage: .venv/bin/python benchmarks/plan_batch.py [--out batch.json] [--only NAME ...]
           [--set first|second|...|sixteenth]

For each run of :data:`BATCH` (EDMD and LAMMPS, N = 800-10044, f = 0.2-0.7, r = 0.8-0.99,
both wall kinds for the EDMD, L/H = 1-3): `plugflow plan --calibrate`'s measurement
(analysis.plan.calibrate, EDMD and LAMMPS) just before it, the run itself (EDMD: `plugflow
edmd make-scene` and `plugflow edmd run` as subprocesses; LAMMPS: the inputs the pipeline
writes, run by lammps_inputs.run), its CPU time as the children's user + sys (getrusage, so
other work on the machine does not count), and the plan's prediction at that calibration; for
the EDMD also the run's collisions, its events per collision and its collision count against
time. Prints a table and the spread of predicted/measured, and writes the rows (with each
run's calibration) as JSON, in the form of benchmarks/plan_runs.json's runs plus ``speed``.
Run it with nothing else on the machine: the calibration measures the machine as the run will
find it only if the load stays the same.
"""

from __future__ import annotations

import argparse
import json
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import h5py

from analysis.plan import calibrate, plan

ROOT = Path(__file__).resolve().parents[1]
PLUGFLOW = str(Path(sys.executable).with_name("plugflow"))

#: name, engine, r, f, N, L/H, walls, t_end: scenes away from the Fig. 1 channel the EDMD rates
#: were measured on and from the default plug scene the LAMMPS rate was taken from
ROWS = [
    ("dilute wide", "edmd", 0.9, 0.2, 1500, 2.0, "rough", 2000.0),
    ("f = 0.3 bounce-back L/H = 2.5", "edmd", 0.9, 0.3, 2310, 2.5, "bounce-back", 1500.0),
    ("narrow r = 0.85", "edmd", 0.85, 0.4, 2000, 1.0, "rough", 600.0),
    ("r = 0.95 f = 0.5 small", "edmd", 0.95, 0.5, 1155, 1.25, "rough", 1200.0),
    ("f = 0.45 N = 6480", "edmd", 0.9, 0.45, 6480, 1.25, "rough", 100.0),
    ("f = 0.55 bounce-back L/H = 3", "edmd", 0.95, 0.55, 4000, 3.0, "bounce-back", 600.0),
    ("nearly elastic f = 0.6", "edmd", 0.99, 0.6, 3000, 1.25, "rough", 400.0),
    ("dense bounce-back f = 0.7", "edmd", 0.95, 0.7, 1155, 1.25, "bounce-back", 1200.0),
    ("r = 0.97 Fig. 3 width, L/H = 1.9375", "edmd", 0.97, 0.5, 10044, 1.9375, "rough", 100.0),
    ("strongly inelastic r = 0.8", "edmd", 0.8, 0.6, 1155, 1.25, "rough", 900.0),
    ("LAMMPS f = 0.45", "lammps", 0.9, 0.45, 1155, 1.25, "rough", 40.0),
    ("LAMMPS f = 0.3 L/H = 2", "lammps", 0.95, 0.3, 800, 2.0, "rough", 40.0),
]
#: a second batch (``--set second``), scenes chosen on 2026-12-24 after the collision count's
#: change to the crystal's measured G (analysis.plan.COUNT_G) and not seen by it: other N, f,
#: r and L/H again, a deep plug, both walls, a strongly inelastic dilute channel
ROWS_SECOND = [
    ("r = 0.92 f = 0.55 L/H = 1.5", "edmd", 0.92, 0.55, 2000, 1.5, "rough", 600.0),
    ("deep plug r = 0.96 f = 0.55 N = 8000", "edmd", 0.96, 0.55, 8000, 1.25, "rough", 300.0),
    ("bounce-back r = 0.9 f = 0.4 L/H = 2", "edmd", 0.9, 0.4, 3000, 2.0, "bounce-back", 600.0),
    ("r = 0.85 f = 0.6 L/H = 1.5", "edmd", 0.85, 0.6, 1500, 1.5, "rough", 600.0),
    ("r = 0.8 f = 0.45 N = 1000", "edmd", 0.8, 0.45, 1000, 1.25, "rough", 800.0),
    ("dilute r = 0.95 f = 0.15 L/H = 3", "edmd", 0.95, 0.15, 2000, 3.0, "rough", 1500.0),
    ("nearly elastic r = 0.98 f = 0.65", "edmd", 0.98, 0.65, 2500, 1.25, "rough", 400.0),
    ("wide r = 0.93 f = 0.5 L/H = 3", "edmd", 0.93, 0.5, 5000, 3.0, "rough", 300.0),
    ("narrow bounce-back r = 0.97 f = 0.6", "edmd", 0.97, 0.6, 800, 1.0, "bounce-back", 1200.0),
    ("LAMMPS r = 0.92 f = 0.55", "lammps", 0.92, 0.55, 1000, 1.25, "rough", 30.0),
]
#: a third batch (``--set third``), chosen on 2026-12-24 before the count's TC-chatter table
#: (analysis.plan.EDMD_CHATTER) was filled in from the r = 0.8-0.95 channels of N = 1155, and not
#: seen by it: strongly inelastic channels of other N, f, L/H and walls at four TC times (the
#: ninth entry), a deep r = 0.82 plug among them
ROWS_THIRD = [
    ("r = 0.82 f = 0.55 L/H = 1.5", "edmd", 0.82, 0.55, 2000, 1.5, "rough", 500.0, 1e-4),
    ("less dense r = 0.8 f = 0.35 L/H = 2", "edmd", 0.8, 0.35, 1500, 2.0, "rough", 800.0,
     1e-4),
    ("r = 0.85 f = 0.5 N = 4000 tc = 1e-5", "edmd", 0.85, 0.5, 4000, 1.25, "rough", 300.0,
     1e-5),
    ("bounce-back r = 0.88 f = 0.65 L/H = 1", "edmd", 0.88, 0.65, 1155, 1.0, "bounce-back",
     600.0, 1e-4),
    ("r = 0.8 f = 0.6 L/H = 2 tc = 1e-3", "edmd", 0.8, 0.6, 2500, 2.0, "rough", 500.0, 1e-3),
    ("r = 0.83 f = 0.6 N = 3000 tc = 1e-6", "edmd", 0.83, 0.6, 3000, 1.25, "rough", 300.0,
     1e-6),
    ("r = 0.9 f = 0.55 tc = 1e-5", "edmd", 0.9, 0.55, 2000, 1.25, "rough", 600.0, 1e-5),
    ("deep plug r = 0.82 f = 0.55 N = 8000", "edmd", 0.82, 0.55, 8000, 1.25, "rough", 200.0,
     1e-4),
]
#: a fourth batch (``--set fourth``), chosen on 2026-12-24 after the chatter table was complete
#: (its widths H = 36.5 and 73 d) and not seen by it: channels of H = 50-71 d between the
#: table's widths, r = 0.8-0.9, tc = 1e-6-1e-3, both walls
ROWS_FOURTH = [
    ("r = 0.85 f = 0.55 N = 2500 tc = 1e-5", "edmd", 0.85, 0.55, 2500, 1.25, "rough", 400.0,
     1e-5),
    ("bounce-back r = 0.8 f = 0.65 L/H = 1", "edmd", 0.8, 0.65, 2000, 1.0, "bounce-back",
     400.0, 1e-4),
    ("r = 0.87 f = 0.6 L/H = 1.5 tc = 1e-6", "edmd", 0.87, 0.6, 3500, 1.5, "rough", 300.0,
     1e-6),
    ("r = 0.9 f = 0.55 N = 4000 tc = 1e-3", "edmd", 0.9, 0.55, 4000, 1.25, "rough", 300.0,
     1e-3),
    ("r = 0.8 f = 0.5 N = 1800 tc = 1e-5", "edmd", 0.8, 0.5, 1800, 1.25, "rough", 500.0, 1e-5),
    ("r = 0.84 f = 0.6 N = 2200 tc = 3e-5", "edmd", 0.84, 0.6, 2200, 1.25, "rough", 500.0,
     3e-5),
]
#: a fifth batch (``--set fifth``), chosen on 2026-12-24 after the chatter table's depth became
#: the count state's plug width (analysis.plan.chatter_depth) and before any run of them:
#: plugs narrower than the table's or none (the edge the table holds), plugs of f != 0.6 between
#: its widths, r and tc between its nodes (r = 0.81-0.92, tc = 3e-4), a deeper plug, a dense
#: narrow channel, a long one, both walls
ROWS_FIFTH = [
    ("no plug r = 0.8 f = 0.25 L/H = 2", "edmd", 0.8, 0.25, 1500, 2.0, "rough", 1000.0, 1e-4),
    ("r = 0.82 f = 0.45 N = 3000 tc = 1e-6", "edmd", 0.82, 0.45, 3000, 1.25, "rough", 300.0,
     1e-6),
    ("bounce-back r = 0.87 f = 0.65 L/H = 1.5 tc = 1e-5", "edmd", 0.87, 0.65, 2000, 1.5,
     "bounce-back", 600.0, 1e-5),
    ("dense r = 0.8 f = 0.7 N = 1500", "edmd", 0.8, 0.7, 1500, 1.25, "rough", 500.0, 1e-4),
    ("r = 0.92 f = 0.55 N = 3500 tc = 1e-6", "edmd", 0.92, 0.55, 3500, 1.25, "rough", 300.0,
     1e-6),
    ("r = 0.83 f = 0.5 N = 5000 tc = 3e-4", "edmd", 0.83, 0.5, 5000, 1.25, "rough", 250.0,
     3e-4),
    ("long r = 0.86 f = 0.6 L/H = 3", "edmd", 0.86, 0.6, 3000, 3.0, "rough", 600.0, 1e-4),
    ("deeper r = 0.81 f = 0.55 N = 6000 tc = 1e-5", "edmd", 0.81, 0.55, 6000, 1.25, "rough",
     150.0, 1e-5),
]
#: a sixth batch (``--set sixth``), chosen on 2026-12-24 after the chatter table's row r = 0.825
#: and before any run of them: r = 0.8-0.94 between the table's rows, tc between its columns
#: (3e-6), plugs between its widths at f = 0.5-0.65, a narrow plug of f = 0.3, both walls
ROWS_SIXTH = [
    ("r = 0.84 f = 0.55 N = 3500 tc = 1e-6", "edmd", 0.84, 0.55, 3500, 1.25, "rough", 250.0,
     1e-6),
    ("bounce-back r = 0.815 f = 0.6 N = 2500", "edmd", 0.815, 0.6, 2500, 1.25, "bounce-back",
     400.0, 1e-4),
    ("narrow plug r = 0.85 f = 0.3 L/H = 1.5 tc = 1e-5", "edmd", 0.85, 0.3, 2000, 1.5, "rough",
     800.0, 1e-5),
    ("r = 0.83 f = 0.65 N = 4000 L/H = 2 tc = 1e-5", "edmd", 0.83, 0.65, 4000, 2.0, "rough",
     250.0, 1e-5),
    ("r = 0.88 f = 0.5 N = 5000 tc = 1e-6", "edmd", 0.88, 0.5, 5000, 1.25, "rough", 250.0,
     1e-6),
    ("r = 0.8 f = 0.55 N = 2000 tc = 3e-6", "edmd", 0.8, 0.55, 2000, 1.25, "rough", 400.0,
     3e-6),
    ("r = 0.94 f = 0.6 N = 2500 tc = 1e-5", "edmd", 0.94, 0.6, 2500, 1.25, "rough", 500.0,
     1e-5),
]
#: a seventh batch (``--set seventh``), chosen on 2026-12-24 after the chatter table's middle
#: width (N = 2310) and before any run of them: plugs on both sides of it at r = 0.8-0.9,
#: tc = 1e-6-1e-4, f = 0.5-0.62, a deeper plug than the table's, both walls
ROWS_SEVENTH = [
    ("r = 0.81 f = 0.6 N = 2800 tc = 1e-6", "edmd", 0.81, 0.6, 2800, 1.25, "rough", 250.0,
     1e-6),
    ("bounce-back r = 0.845 f = 0.5 N = 3000", "edmd", 0.845, 0.5, 3000, 1.25, "bounce-back",
     300.0, 1e-4),
    ("r = 0.87 f = 0.55 N = 2600 tc = 1e-6", "edmd", 0.87, 0.55, 2600, 1.25, "rough", 300.0,
     1e-6),
    ("r = 0.8 f = 0.62 N = 3600", "edmd", 0.8, 0.62, 3600, 1.25, "rough", 200.0, 1e-4),
    ("r = 0.83 f = 0.5 N = 2000 L/H = 1.5 tc = 1e-5", "edmd", 0.83, 0.5, 2000, 1.5, "rough",
     500.0, 1e-5),
    ("deep r = 0.9 f = 0.6 N = 6000 tc = 1e-5", "edmd", 0.9, 0.6, 6000, 1.25, "rough", 150.0,
     1e-5),
]
#: an eighth batch (``--set eighth``), chosen on 2026-12-24 before the chatter table's second
#: seeds of the wider channels and their measured tc = 1e-5 column, and before any run of them:
#: plugs between the middle and the wide width at r = 0.8-0.86 and tc = 1e-6-1e-5 (where the
#: sixth batch missed), L/H = 1.5 and 2, bounce-back walls at tc = 3e-6, and r = 0.9
ROWS_EIGHTH = [
    ("r = 0.82 f = 0.6 N = 3200 tc = 1e-6", "edmd", 0.82, 0.6, 3200, 1.25, "rough", 200.0,
     1e-6),
    ("r = 0.85 f = 0.55 N = 4200 tc = 1e-5", "edmd", 0.85, 0.55, 4200, 1.25, "rough", 200.0,
     1e-5),
    ("r = 0.8 f = 0.58 N = 4000 tc = 1e-5", "edmd", 0.8, 0.58, 4000, 1.25, "rough", 150.0,
     1e-5),
    ("r = 0.835 f = 0.6 N = 5000 L/H = 1.5 tc = 1e-6", "edmd", 0.835, 0.6, 5000, 1.5, "rough",
     150.0, 1e-6),
    ("bounce-back r = 0.86 f = 0.65 N = 3000 tc = 3e-6", "edmd", 0.86, 0.65, 3000, 1.25,
     "bounce-back", 250.0, 3e-6),
    ("r = 0.9 f = 0.5 N = 2500 tc = 1e-5", "edmd", 0.9, 0.5, 2500, 1.25, "rough", 600.0, 1e-5),
    ("r = 0.8 f = 0.6 N = 1600 L/H = 2 tc = 1e-6", "edmd", 0.8, 0.6, 1600, 2.0, "rough", 400.0,
     1e-6),
]
#: a ninth batch (``--set ninth``), chosen on 2026-12-24 after the chatter table's width of
#: N = 3300 and before any run of them: plugs about that width at r = 0.8-0.88, tc = 1e-6-1e-4,
#: f = 0.5-0.6, L/H = 1.5, bounce-back walls, tc between the columns (3e-5)
ROWS_NINTH = [
    ("r = 0.8 f = 0.6 N = 3000 tc = 1e-6", "edmd", 0.8, 0.6, 3000, 1.25, "rough", 200.0, 1e-6),
    ("r = 0.825 f = 0.55 N = 3800 tc = 1e-5", "edmd", 0.825, 0.55, 3800, 1.25, "rough", 200.0,
     1e-5),
    ("r = 0.85 f = 0.6 N = 3400 L/H = 1.5 tc = 1e-6", "edmd", 0.85, 0.6, 3400, 1.5, "rough",
     200.0, 1e-6),
    ("bounce-back r = 0.81 f = 0.6 N = 3300", "edmd", 0.81, 0.6, 3300, 1.25, "bounce-back",
     300.0, 1e-4),
    ("r = 0.88 f = 0.6 N = 4400 tc = 1e-6", "edmd", 0.88, 0.6, 4400, 1.25, "rough", 200.0, 1e-6),
    ("r = 0.84 f = 0.5 N = 2400 tc = 3e-5", "edmd", 0.84, 0.5, 2400, 1.25, "rough", 400.0, 3e-5),
]
#: a tenth batch (``--set tenth``), chosen on 2026-12-24 after the bounce-back scan
#: (benchmarks/plan_chatter.py --walls bounce-back) and before the cost's range was fitted
#: (analysis.plan.EDMD_COST_SCATTER): its check, on every kind of scene the range speaks for
#: (a deep crystal at tc = 1e-6, bounce-back plugs, tc between the nodes, the floor at
#: r >= 0.95 and a nearly elastic bounce-back channel)
ROWS_TENTH = [
    ("r = 0.8 f = 0.6 N = 4200 tc = 1e-6", "edmd", 0.8, 0.6, 4200, 1.25, "rough", 150.0, 1e-6),
    ("bounce-back r = 0.83 f = 0.6 N = 2800", "edmd", 0.83, 0.6, 2800, 1.25, "bounce-back",
     400.0, 1e-4),
    ("bounce-back r = 0.85 f = 0.55 N = 3600 tc = 1e-5", "edmd", 0.85, 0.55, 3600, 1.25,
     "bounce-back", 300.0, 1e-5),
    ("r = 0.86 f = 0.6 N = 4300 tc = 1e-6", "edmd", 0.86, 0.6, 4300, 1.25, "rough", 150.0, 1e-6),
    ("r = 0.9 f = 0.5 N = 3000", "edmd", 0.9, 0.5, 3000, 1.25, "rough", 800.0, 1e-4),
    ("r = 0.95 f = 0.6 N = 5000", "edmd", 0.95, 0.6, 5000, 1.25, "rough", 500.0, 1e-4),
    ("r = 0.82 f = 0.65 N = 2000 L/H = 2 tc = 3e-6", "edmd", 0.82, 0.65, 2000, 2.0, "rough",
     600.0, 3e-6),
    ("bounce-back r = 0.97 f = 0.5 N = 2000 L/H = 1.5", "edmd", 0.97, 0.5, 2000, 1.5,
     "bounce-back", 1200.0, 1e-4),
    ("r = 0.815 f = 0.62 N = 3900 tc = 1e-5", "edmd", 0.815, 0.62, 3900, 1.25, "rough", 200.0,
     1e-5),
]
#: an eleventh batch (``--set eleventh``), chosen on 2026-12-24 after the chatter's growth with
#: the run's length (analysis.plan.EDMD_CHATTER_EARLY) and the cost's range refitted with it,
#: and before any of them ran: short runs of deep crystals at tc = 1e-6 and 1e-5, where the
#: growth matters, bounce-back plugs, the default tc at r = 0.85, a nearly elastic bounce-back
#: channel
ROWS_ELEVENTH = [
    ("r = 0.8 f = 0.6 N = 4400 tc = 1e-6", "edmd", 0.8, 0.6, 4400, 1.25, "rough", 120.0, 1e-6),
    ("r = 0.825 f = 0.6 N = 3600 tc = 1e-6", "edmd", 0.825, 0.6, 3600, 1.25, "rough", 200.0,
     1e-6),
    ("r = 0.81 f = 0.58 N = 4600 tc = 1e-5", "edmd", 0.81, 0.58, 4600, 1.25, "rough", 150.0,
     1e-5),
    ("bounce-back r = 0.8 f = 0.6 N = 2400", "edmd", 0.8, 0.6, 2400, 1.25, "bounce-back",
     400.0, 1e-4),
    ("r = 0.85 f = 0.6 N = 2800", "edmd", 0.85, 0.6, 2800, 1.25, "rough", 300.0, 1e-4),
    ("r = 0.9 f = 0.6 N = 4000 tc = 1e-6", "edmd", 0.9, 0.6, 4000, 1.25, "rough", 200.0, 1e-6),
    ("r = 0.8 f = 0.6 N = 1800 tc = 1e-6", "edmd", 0.8, 0.6, 1800, 1.25, "rough", 400.0, 1e-6),
    ("bounce-back r = 0.93 f = 0.45 N = 3000", "edmd", 0.93, 0.45, 3000, 1.25, "bounce-back",
     1200.0, 1e-4),
]
#: a twelfth batch (``--set twelfth``), chosen on 2026-12-24 after the range's bounce-back term
#: was taken from the 23 bounce-back plugs measured (analysis.plan.EDMD_BOUNCE_BACK_SCATTER
#: b = 0.28) and before any of them ran: its check, bounce-back plugs of r = 0.8-0.85 at other
#: N, f and L/H, one at tc = 1e-5, and one at r = 0.875 where the term falls off
ROWS_TWELFTH = [
    ("bounce-back r = 0.8 f = 0.6 N = 1600", "edmd", 0.8, 0.6, 1600, 1.25, "bounce-back",
     500.0, 1e-4),
    ("bounce-back r = 0.82 f = 0.55 N = 3000", "edmd", 0.82, 0.55, 3000, 1.25, "bounce-back",
     300.0, 1e-4),
    ("bounce-back r = 0.84 f = 0.65 N = 2600 L/H = 1.5", "edmd", 0.84, 0.65, 2600, 1.5,
     "bounce-back", 300.0, 1e-4),
    ("bounce-back r = 0.81 f = 0.6 N = 4000 tc = 1e-5", "edmd", 0.81, 0.6, 4000, 1.25,
     "bounce-back", 200.0, 1e-5),
    ("bounce-back r = 0.85 f = 0.6 N = 2000", "edmd", 0.85, 0.6, 2000, 1.25, "bounce-back",
     500.0, 1e-4),
    ("bounce-back r = 0.875 f = 0.6 N = 3000", "edmd", 0.875, 0.6, 3000, 1.25, "bounce-back",
     400.0, 1e-4),
]
#: a thirteenth batch (``--set thirteenth``), chosen on 2026-12-24 after the bounce-back lean
#: (analysis.plan.EDMD_BOUNCE_BACK_LEAN: the plugs' chatter 1.15 times the rough table's, fitted
#: to the scan's plugs and the batches' of the fourth to twelfth) and before any of them ran:
#: its check, bounce-back plugs of r = 0.8-0.85 at other N, f and L/H, one at tc = 3e-5 and
#: one at r = 0.865 where the lean falls off
ROWS_THIRTEENTH = [
    ("bounce-back r = 0.8 f = 0.55 N = 2000", "edmd", 0.8, 0.55, 2000, 1.25, "bounce-back",
     400.0, 1e-4),
    ("bounce-back r = 0.83 f = 0.62 N = 1400", "edmd", 0.83, 0.62, 1400, 1.25, "bounce-back",
     500.0, 1e-4),
    ("bounce-back r = 0.805 f = 0.65 N = 2200 L/H = 2", "edmd", 0.805, 0.65, 2200, 2.0,
     "bounce-back", 300.0, 1e-4),
    ("bounce-back r = 0.84 f = 0.6 N = 3600", "edmd", 0.84, 0.6, 3600, 1.25, "bounce-back",
     300.0, 1e-4),
    ("bounce-back r = 0.815 f = 0.5 N = 2600 L/H = 1", "edmd", 0.815, 0.5, 2600, 1.0,
     "bounce-back", 400.0, 1e-4),
    ("bounce-back r = 0.825 f = 0.6 N = 2000 tc = 3e-5", "edmd", 0.825, 0.6, 2000, 1.25,
     "bounce-back", 400.0, 3e-5),
    ("bounce-back r = 0.865 f = 0.62 N = 2400", "edmd", 0.865, 0.62, 2400, 1.25, "bounce-back",
     400.0, 1e-4),
]
#: a fourteenth batch (``--set fourteenth``), chosen on 2026-12-24 after the cost's range was
#: refitted with the seeds at tc = 1e-6 (analysis.plan.EDMD_COST_SCATTER = (0.134, 0.211)) and
#: before any of them ran: the held-out check of that fit, on every kind of scene the range
#: speaks for (short plugs at tc = 1e-6 and 3e-6 between the table's nodes, tc = 1e-5 at
#: L/H = 1.5, a bounce-back plug, r = 0.9, the floor at r >= 0.95 and a bounce-back channel of
#: r = 0.92)
ROWS_FOURTEENTH = [
    ("r = 0.81 f = 0.6 N = 2700 tc = 1e-6", "edmd", 0.81, 0.6, 2700, 1.25, "rough", 200.0,
     1e-6),
    ("r = 0.84 f = 0.58 N = 3500 tc = 3e-6", "edmd", 0.84, 0.58, 3500, 1.25, "rough", 250.0,
     3e-6),
    ("r = 0.8 f = 0.62 N = 2500 L/H = 1.5 tc = 1e-5", "edmd", 0.8, 0.62, 2500, 1.5, "rough",
     300.0, 1e-5),
    ("r = 0.87 f = 0.6 N = 2000 tc = 1e-5", "edmd", 0.87, 0.6, 2000, 1.25, "rough", 300.0,
     1e-5),
    ("bounce-back r = 0.82 f = 0.6 N = 1800", "edmd", 0.82, 0.6, 1800, 1.25, "bounce-back",
     400.0, 1e-4),
    ("r = 0.9 f = 0.55 N = 3500", "edmd", 0.9, 0.55, 3500, 1.25, "rough", 500.0, 1e-4),
    ("r = 0.96 f = 0.45 N = 2500 L/H = 2", "edmd", 0.96, 0.45, 2500, 2.0, "rough", 600.0,
     1e-4),
    ("bounce-back r = 0.92 f = 0.55 N = 2500", "edmd", 0.92, 0.55, 2500, 1.25, "bounce-back",
     600.0, 1e-4),
]
#: a fifteenth batch (``--set fifteenth``), chosen on 2026-12-24 after the fourteenth and
#: before the chatter table's second seed at N = 3300, tc = 1e-6 (benchmarks/plan_chatter.py
#: --subset seed2-3300) had finished, and before any of them ran: short plugs at tc = 1e-6 and
#: 3e-6 about that width and between the rows r = 0.8-0.85 (where the misses lie), one at
#: r = 0.88, tc = 1e-5 at N = 4000, a bounce-back plug and r = 0.93
ROWS_FIFTEENTH = [
    ("r = 0.82 f = 0.6 N = 2500 tc = 1e-6", "edmd", 0.82, 0.6, 2500, 1.25, "rough", 200.0,
     1e-6),
    ("r = 0.805 f = 0.6 N = 3600 tc = 1e-6", "edmd", 0.805, 0.6, 3600, 1.25, "rough", 150.0,
     1e-6),
    ("r = 0.835 f = 0.6 N = 3000 tc = 1e-6", "edmd", 0.835, 0.6, 3000, 1.25, "rough", 250.0,
     1e-6),
    ("r = 0.85 f = 0.58 N = 2900 L/H = 1.5 tc = 3e-6", "edmd", 0.85, 0.58, 2900, 1.5, "rough",
     200.0, 3e-6),
    ("r = 0.83 f = 0.62 N = 4000 tc = 1e-5", "edmd", 0.83, 0.62, 4000, 1.25, "rough", 200.0,
     1e-5),
    ("r = 0.88 f = 0.55 N = 3000 tc = 1e-6", "edmd", 0.88, 0.55, 3000, 1.25, "rough", 300.0,
     1e-6),
    ("bounce-back r = 0.84 f = 0.58 N = 2500", "edmd", 0.84, 0.58, 2500, 1.25, "bounce-back",
     400.0, 1e-4),
    ("r = 0.93 f = 0.6 N = 3000", "edmd", 0.93, 0.6, 3000, 1.25, "rough", 400.0, 1e-4),
]
#: a sixteenth batch (``--set sixteenth``), chosen on 2026-12-24 after the fifteenth and before
#: the small-tc lean (analysis.plan.EDMD_SMALL_TC_LEAN, fitted to the 34 calibrated runs at
#: tc <= 3e-6 of the third to fifteenth batches) was in the code, and before any of them ran: its
#: held-out check, short and longer plugs at tc = 1e-6 and 3e-6 between the table's nodes and at
#: one of them (N = 2310, r = 0.825), a bounce-back plug at tc = 1e-6 and r = 0.9 at tc = 3e-6
ROWS_SIXTEENTH = [
    ("r = 0.815 f = 0.6 N = 3100 tc = 1e-6", "edmd", 0.815, 0.6, 3100, 1.25, "rough", 200.0,
     1e-6),
    ("r = 0.83 f = 0.58 N = 4000 tc = 1e-6", "edmd", 0.83, 0.58, 4000, 1.25, "rough", 150.0,
     1e-6),
    ("r = 0.8 f = 0.6 N = 2000 tc = 1e-6", "edmd", 0.8, 0.6, 2000, 1.25, "rough", 300.0, 1e-6),
    ("r = 0.845 f = 0.62 N = 2600 L/H = 1.5 tc = 3e-6", "edmd", 0.845, 0.62, 2600, 1.5, "rough",
     250.0, 3e-6),
    ("r = 0.86 f = 0.55 N = 3800 tc = 1e-6", "edmd", 0.86, 0.55, 3800, 1.25, "rough", 200.0,
     1e-6),
    ("bounce-back r = 0.83 f = 0.6 N = 2400 tc = 1e-6", "edmd", 0.83, 0.6, 2400, 1.25,
     "bounce-back", 200.0, 1e-6),
    ("node r = 0.825 f = 0.6 N = 2310 tc = 1e-6", "edmd", 0.825, 0.6, 2310, 1.25, "rough", 300.0,
     1e-6),
    ("r = 0.9 f = 0.6 N = 2500 tc = 3e-6", "edmd", 0.9, 0.6, 2500, 1.25, "rough", 300.0, 3e-6),
]
SETS = {"first": ROWS, "second": ROWS_SECOND, "third": ROWS_THIRD, "fourth": ROWS_FOURTH,
        "fifth": ROWS_FIFTH, "sixth": ROWS_SIXTH, "seventh": ROWS_SEVENTH,
        "eighth": ROWS_EIGHTH, "ninth": ROWS_NINTH, "tenth": ROWS_TENTH,
        "eleventh": ROWS_ELEVENTH, "twelfth": ROWS_TWELFTH, "thirteenth": ROWS_THIRTEENTH,
        "fourteenth": ROWS_FOURTEENTH,
        "fifteenth": ROWS_FIFTEENTH,
        "sixteenth": ROWS_SIXTEENTH}


def batch(name: str = "first"):
    """The set's runs as (name, engine, scene, settings)."""
    out = []
    for n, engine, r, f, N, lh, walls, t_end, *tc in SETS[name]:
        settings = {"t_end": t_end} | ({"tc": tc[0]} if tc else {})
        out.append((n, engine, {"r": r, "f": f, "N": N, "L_over_H": lh, "walls": walls},
                    settings))
    return out


def children_cpu() -> float:
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def run_edmd(scene: dict, settings: dict, work: Path, seed: int = 1) -> float:
    cmd = [PLUGFLOW, "edmd", "make-scene", "--r", str(scene["r"]), "--f", str(scene["f"]),
           "--N", str(scene["N"]), "--L-over-H", str(scene["L_over_H"]),
           "--walls", scene["walls"], "--t-end", str(settings["t_end"]),
           "--sample-interval", str(settings.get("sample_interval", 10.0)), "--seed", str(seed),
           "--tc", str(settings.get("tc", 1e-4)), "--out", str(work / "scene.json")]
    subprocess.run(cmd, check=True, capture_output=True)
    before = children_cpu()
    out = subprocess.run([PLUGFLOW, "edmd", "run", str(work / "scene.json"), "--out",
                          str(work / "traj.h5"), "--quiet", "--json"], check=True,
                         capture_output=True, text=True)
    cpu = children_cpu() - before
    summary = json.loads(out.stdout)
    with h5py.File(work / "traj.h5", "r") as h5:
        obs = h5["observables/pair_collisions"]
        series = [[float(t), float(c)] for t, c in zip(obs["time"][()], obs["value"][()],
                                                          strict=True)]
    return cpu, {"collisions": summary["collisions"],
                 "events_per_collision": summary["events_per_collision"],
                 "collision_series": series}


def run_lammps_scene(scene: dict, settings: dict, work: Path) -> float:
    from lammps_inputs.generate import LammpsSettings, write_inputs
    from lammps_inputs.run import run_lammps
    from plugflow.scene import Scene

    sc = Scene(**{k: scene[k] for k in ("r", "f", "N", "L_over_H")}, walls=scene["walls"])
    write_inputs(sc, LammpsSettings(t_end=settings["t_end"],
                                    walls="rough"), work)
    before = children_cpu()
    run_lammps(work)
    return children_cpu() - before, {}


def predicted(engine, scene, settings, cal) -> float:
    cfg = {"scenes": [{k: scene[k] for k in ("r", "f", "N", "L_over_H")}],
           "walls": scene["walls"],
           "engines": {"hydro": True, "edmd": engine == "edmd", "lammps": engine == "lammps"},
           engine: settings}
    p = plan(cfg, edmd_speed=cal["edmd_speed"], lammps_speed=cal.get("lammps_speed", 1.0))
    return p["scenes"][0][engine]["cpu_seconds"]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("plan_batch.json"))
    ap.add_argument("--only", nargs="*", help="run only the named rows")
    ap.add_argument("--seed", type=int, default=1,
                    help="the EDMD runs' seed (1: the batches'; another: the same scenes "
                    "again, rows named '... seed N')")
    ap.add_argument("--set", choices=tuple(SETS), default="first",
                    help="the batch: the first (2026-12-22), the second to sixteenth "
                    "(2026-12-24)")
    a = ap.parse_args(argv)
    rows, ratios = [], []
    print("| run | engine | N | speed | predicted CPU s | measured CPU s | ratio |")
    print("|---|---|---|---|---|---|---|")
    k = list(SETS).index(a.set)  # the rows' names in plan_runs.json: "batch", "batch 2", ...
    prefix = "batch" if k == 0 else f"batch {k + 1}"
    for name, engine, scene, settings in batch(a.set):
        if a.only and name not in a.only:
            continue
        cal = calibrate(lammps=engine == "lammps")
        speed = cal["edmd_speed"] if engine == "edmd" else cal["lammps_speed"]
        work = Path(tempfile.mkdtemp(prefix="plan-batch-"))
        try:
            t0 = time.time()
            if engine == "edmd":
                cpu, measured = run_edmd(scene, settings, work, seed=a.seed)
            else:
                cpu, measured = run_lammps_scene(scene, settings, work)
            wall = time.time() - t0
        finally:
            shutil.rmtree(work, ignore_errors=True)
        pred = predicted(engine, scene, settings, cal)
        ratios.append(pred / cpu)
        tag = f" seed {a.seed}" if engine == "edmd" and a.seed != 1 else ""
        rows.append({"name": f"{prefix}: {name}{tag}", "engine": engine, "scene": scene,
                     "settings": settings, "cpu_seconds": round(cpu, 2), "speed": speed,
                     "wall_seconds": round(wall, 1), **measured,
                     "measured_by": "getrusage (children's user + sys), "
                                    f"benchmarks/plan_batch.py, {time.strftime('%Y-%m-%d')}, "
                                    "alone, after plugflow plan --calibrate's measurement"})
        print(f"| {name} | {engine} | {scene['N']} | {speed:.3f} | {pred:.4g} | {cpu:.4g} "
              f"| {pred / cpu:.3f} |", flush=True)
        a.out.write_text(json.dumps({"runs": rows}, indent=1) + "\n")
    ratios.sort()
    if ratios:
        print(f"\n{len(ratios)} runs: ratio {ratios[0]:.3f} ... {ratios[-1]:.3f}, "
              f"median {ratios[len(ratios) // 2]:.3f}")


if __name__ == "__main__":
    main()
