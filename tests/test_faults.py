"""Fault injection: bad configuration values and damaged files, each refused cleanly.

Counts (docs/reliability.md): every case below is one test, so ``pytest tests/test_faults.py``
reports them. A clean refusal is exit code 2 with one line on stderr that names the problem
(the config key, or the file), no traceback, and no output that looks like a result. Together
with the kill -9 recovery (tests/test_recovery.py), the full-disk runs and the damaged
checkpoints (tests/test_edmd_run.py) this is the fault-injection suite of docs/reliability.md.
"""

import copy
import json
import math
import shutil

import pytest
import yaml
from conftest import REPO, run_cli

from plugflow import config as pc

BASE = yaml.safe_load((REPO / "config.yaml").read_text())
INF, NAN = math.inf, math.nan

# (dotted key, bad value): non-finite, out of range, of the wrong kind, inconsistent with
# another setting, or unknown. Each must be refused by the one validator that the Snakefile,
# `plugflow check` and the CLI share, with a message that names the key.
BAD_CONFIG = [
    ("grid.r", [1.2]), ("grid.r", [0.0]), ("grid.r", [-0.5]), ("grid.r", [NAN]),
    ("grid.r", []), ("grid.r", "0.9"), ("grid.r", [True]), ("grid.f", [1.0]), ("grid.f", [0.0]),
    ("grid.f", [INF]), ("grid.f", [0.99]), ("grid.N", [10]), ("grid.N", [100.5]),
    ("grid.N", [10**10]), ("grid.N", [-5]), ("grid.N", ["many"]), ("grid.L_over_H", [-1.0]),
    ("grid.L_over_H", [0.0]), ("grid.L_over_H", [NAN]), ("grid.colour", [1]),
    ("walls", "sticky"), ("walls", 3), ("closure", "magic"), ("closure", None),
    ("engines.hydro", "yes"), ("engines.edmd", 2), ("engines.gpu", True),
    ("hydro.gap", -0.1), ("hydro.gap", NAN), ("hydro.gap", 0.9), ("hydro.tol", 0.5),
    ("hydro.tol", 0.0), ("hydro.tol", NAN), ("hydro.tol", -1e-5), ("hydro.boundary", "sticky"),
    ("hydro.branch_f", [1.5]), ("hydro.branch_f", "0.5"),
    ("edmd.t_end", INF), ("edmd.t_end", -1.0), ("edmd.t_end", 0.0), ("edmd.t_end", "long"),
    ("edmd.sample_interval", NAN), ("edmd.sample_interval", 700.0),
    ("edmd.sample_interval", 0.0), ("edmd.checkpoint_interval", -5.0),
    ("edmd.checkpoint_interval", NAN), ("edmd.tc", -1e-4), ("edmd.tc", NAN), ("edmd.seed", 1.5),
    ("edmd.seed", -1), ("edmd.start", "lattice"),
    ("profiles.bins", 0), ("profiles.bins", -3), ("profiles.kernel_width", -1.0),
    ("profiles.kernel_width", NAN), ("profiles.symmetrize", "maybe"),
    ("lammps.overlap", NAN), ("lammps.overlap", 0.0), ("lammps.overlap", 0.6),
    ("lammps.v_ref", -40.0), ("lammps.dt_factor", 2), ("lammps.dt_factor", NAN),
    ("lammps.t_end", INF), ("lammps.dump_interval", 500.0), ("lammps.dump_interval", 0.0),
    ("lammps.walls", "soft"), ("lammps.seed", "one"), ("lammps.ranks", 0), ("lammps.ranks", 1.5),
    ("lammps.threads", 0), ("lammps.output", "both"), ("lammps.start", "lattice"),
    ("closures.fit", "yes"), ("closures.box", [0.5, 1.2]), ("closures.box", [-0.1]),
    ("closures.box_N", 5), ("figures.stability", "sure"),
    ("resources.edmd_run", {"runtime": -1, "mem_mb": 2000}),
    ("resources.edmd_run", {"runtime": 20, "mem_mb": NAN}),
    ("accuracy.reference_t_end", -1.0), ("accuracy.edmd_tc", [NAN]), ("accuracy.bins", [0]),
    ("accuracy.target", 1.5), ("accuracy.target", 0.0), ("accuracy.target", NAN),
    ("accuracy.target", "tight"), ("accuracy.fixed", ["edmd.tc"]), ("accuracy.fixed", "all"),
    ("bogus", 1),
]


def _with(path, value):
    cfg = copy.deepcopy(BASE)
    node, keys = cfg, path.split(".")
    for k in keys[:-1]:
        node = node.setdefault(k, {})
    node[keys[-1]] = value
    return cfg


@pytest.mark.parametrize("path, value", BAD_CONFIG, ids=[f"{p}={v!r}" for p, v in BAD_CONFIG])
def test_bad_config_value_is_refused_naming_the_key(path, value):
    with pytest.raises(pc.ConfigError) as err:
        pc.validate(_with(path, value))
    msg = str(err.value)
    assert "\n" not in msg and path.split(".")[-1] in msg, msg


def test_the_list_is_long_enough_and_the_base_is_good():
    # the suite's own premise: the base configuration passes (else every case above passes
    # for the wrong reason) and there are at least 50 distinct edits
    pc.validate(copy.deepcopy(BASE))
    assert len({(p, repr(v)) for p, v in BAD_CONFIG}) == len(BAD_CONFIG) >= 50


# -- damaged files -----------------------------------------------------------------------------

@pytest.fixture(scope="module")
def good(tmp_path_factory):
    """One good file of each kind the CLI reads, from a tiny scene."""
    d = tmp_path_factory.mktemp("good")

    def ok(p):
        assert p.returncode == 0, p.stderr[-2000:]

    ok(run_cli("scene", "--r", 0.9, "--f", 0.5, "--N", 200, "--L-over-H", 1.25,
               "--out", d / "scene.json"))
    ok(run_cli("hydro", "scene", d / "scene.json", "--out", d / "hydro.h5"))
    (d / "run.yaml").write_text(yaml.safe_dump(
        {"N": 200, "f": 0.5, "L_over_H": 1.25, "r": 0.9, "gravity": 1.0, "walls": "rough",
         "t_end": 4.0, "sample_interval": 0.2, "seed": 1, "tc": 1e-4}))
    ok(run_cli("edmd", "run", d / "run.yaml", "--out", d / "trajectory.h5", "--quiet"))
    ok(run_cli("profiles", d / "trajectory.h5", "--out", d / "profiles.h5"))
    ok(run_cli("compare", d / "profiles.h5", "--hydro", d / "hydro.h5", "--scene",
               d / "scene.json", "--out", d / "compare.json"))
    ok(run_cli("closures", d / "trajectory.h5", "--out", d / "closures.json", "--t-start", 0.0))
    ok(run_cli("settings", d / "scene.json", "--engine", "edmd", "--t-end", 300,
               "--frame-interval", 5, "--target", 0.05, "--out", d / "settings.json"))
    (d / "config.yaml").write_text((REPO / "config.yaml").read_text())
    return d


# kind: (the file, the command that reads it, with {f} the file and {d} the folder)
READERS = {
    "scene.json": "hydro scene {f} --out {d}/o.h5",
    "hydro.h5": "compare {d}/profiles.h5 --hydro {f} --scene {d}/scene.json --out {d}/o.json",
    "profiles.h5": "compare {f} --hydro {d}/hydro.h5 --scene {d}/scene.json --out {d}/o.json",
    "trajectory.h5": "profiles {f} --out {d}/o.h5",
    "compare.json": "summary {f} --out {d}/o.html",
    "run.yaml": "edmd run {f} --out {d}/o.h5 --quiet",
    "closures.json": "closure-fit {f} --out {d}/o.json",
    "config.yaml": "check {f} --alone",
    "settings.json": "edmd make-scene --r 0.9 --f 0.5 --N 200 --L-over-H 1.25 --t-end 10 "
                     "--sample-interval 1 --seed 1 --tc 1e-4 --run-settings {f} --out {d}/o.yaml",
}
DAMAGE = ["missing", "empty", "truncated", "corrupt", "foreign"]
FILE_CASES = [(k, dmg) for k in READERS for dmg in DAMAGE]


def _damage(src, dst, how, good_dir):
    data = src.read_bytes()
    if how == "empty":
        dst.write_bytes(b"")
    elif how == "truncated":
        cut = len(data) // 3
        if src.name == "config.yaml":
            # a config cut at a line end, or inside a comment, is a shorter valid config
            # (nothing can tell); cut inside the next flow list, as a write cut off would
            cut = data.index(b"[", cut) + 1
        dst.write_bytes(data[:cut])
    elif how == "corrupt":  # the middle third overwritten with bytes that are no format's
        a, b = len(data) // 3, 2 * len(data) // 3
        dst.write_bytes(data[:a] + bytes((x * 7 + 13) % 256 for x in range(b - a)) + data[b:])
    elif how == "foreign":  # a complete file of the project, of another kind
        other = {".json": "closures.json" if src.name != "closures.json" else "scene.json",
                 ".h5": "hydro.h5" if src.name != "hydro.h5" else "trajectory.h5",
                 ".yaml": "scene.json"}[src.suffix]
        shutil.copy(good_dir / other, dst)


@pytest.mark.parametrize("kind, how", FILE_CASES, ids=[f"{k}:{h}" for k, h in FILE_CASES])
def test_damaged_file_is_one_line_error_naming_it(good, tmp_path, kind, how):
    for f in good.iterdir():
        if f.is_file() and f.name != kind:
            shutil.copy(f, tmp_path / f.name)
    victim = tmp_path / ("bad_" + kind)
    if how != "missing":
        _damage(good / kind, victim, how, good)
    p = run_cli(*READERS[kind].format(f=victim, d=tmp_path).split())
    lines = p.stderr.strip().splitlines()
    assert p.returncode == 2, (p.returncode, p.stderr[-1500:])
    assert "Traceback" not in p.stderr and len(lines) == 1, p.stderr[-1500:]
    assert victim.name in lines[0], lines[0]
    assert not list(tmp_path.glob("o.*"))  # nothing written that looks like a result


@pytest.mark.slow
def test_good_files_pass_the_same_commands(good, tmp_path):
    # the premise of the damage cases: with the good file each command succeeds (the run.yaml
    # and config.yaml readers aside: one would run the MD, the other checks the default sweep)
    for kind in ("scene.json", "hydro.h5", "profiles.h5", "compare.json", "settings.json"):
        for f in good.iterdir():
            if f.is_file():
                shutil.copy(f, tmp_path / f.name)
        p = run_cli(*READERS[kind].format(f=tmp_path / kind, d=tmp_path).split())
        assert p.returncode == 0, (kind, p.stderr[-1500:])
        for o in tmp_path.glob("o.*"):
            o.unlink()
    assert run_cli("check", good / "config.yaml", "--alone").returncode == 0
    assert json.loads((good / "compare.json").read_text())
