"""Cluster execution: per-rule resources from the config, the SLURM profile, and the checks of
the real SLURM test (tests/slurm/test_slurm.sh, run by `./run.sh slurm-test`, not here)."""

import copy
import importlib.util
import os
import re
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest
import yaml

from plugflow import config as pc

REPO = Path(__file__).resolve().parent.parent
GOOD = {"grid": {"r": [0.9], "f": [0.5], "N": [1155], "L_over_H": [1.25]}}

spec = importlib.util.spec_from_file_location("slurm_measure", REPO / "tests/slurm/measure.py")
measure = importlib.util.module_from_spec(spec)
spec.loader.exec_module(measure)


@pytest.mark.parametrize("resources, expect", [
    ({"edmd_runs": {"runtime": 10}}, "'edmd_runs' is not allowed"),
    ({"edmd_run": {"runtime": 0}}, "resources.edmd_run.runtime"),
    ({"default": {"mem_mb": 1.5}}, "resources.default.mem_mb"),
    ({"default": {"threads": 4}}, "unknown key(s) 'threads'"),
])
def test_bad_resources_named(resources, expect):
    cfg = dict(copy.deepcopy(GOOD), resources=resources)
    with pytest.raises(pc.ConfigError) as err:
        pc.validate(cfg)
    assert expect in str(err.value)


def _dry_run(tmp_path, cfg, *extra):
    (tmp_path / "cfg.yaml").write_text(yaml.safe_dump(cfg))
    exe = Path(sys.executable).parent / "snakemake"
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}")
    p = subprocess.run([str(exe), "-n", "--configfile", str(tmp_path / "cfg.yaml"),
                        "--directory", str(tmp_path), "-s", str(REPO / "Snakefile"), *extra],
                       capture_output=True, text=True, env=env, timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    return p.stdout


def _resources_of(out, rule):
    """The `resources:` line of the first job of `rule` in a dry run."""
    block = out[out.index(f"rule {rule}:"):]
    return dict(kv.split("=", 1) for kv in
                re.search(r"resources: (.*)", block).group(1).split(", "))


def test_resources_reach_the_jobs(tmp_path):
    cfg = dict(copy.deepcopy(GOOD), resources={"default": {"runtime": 7},
                                               "edmd_run": {"runtime": 99, "mem_mb": 1234}},
               lammps={"ranks": 2, "threads": 1})
    out = _dry_run(tmp_path, cfg, "--cores", "2")
    edmd = _resources_of(out, "edmd_run")
    assert edmd["runtime"] == "99" and edmd["mem_mb"] == "1234"
    assert _resources_of(out, "hydro_branch")["runtime"] == "7"  # the default entry
    lmp = _resources_of(out, "lammps_run")
    # MPI ranks become SLURM tasks; the `mpi` resource keeps the job step from wrapping the
    # job in `srun -n1`, so that mpiexec inside gets both tasks
    assert lmp["tasks"] == "2" and lmp["cpus_per_task"] == "1" and lmp["mpi"] == "mpiexec"


@pytest.mark.skipif(importlib.util.find_spec("snakemake_executor_plugin_slurm") is None,
                    reason="the SLURM executor plugin is the [cluster] extra")
def test_slurm_profile_groups_short_jobs(tmp_path):
    cfg = {"grid": {"r": [0.9, 0.95], "f": [0.3, 0.5], "N": [400], "L_over_H": [1.25]}}
    out = _dry_run(tmp_path, cfg, "--workflow-profile", str(REPO / "workflow/profiles/slurm"),
                   "--slurm-no-account")
    log = tmp_path / "dry.log"
    log.write_text(out)
    g = measure.grouping(log)
    # 4 scenes: setup (scene + hydro_scene + edmd_scene) fits in one group job of 12 rule jobs
    assert g["groups"]["setup"]["rule_jobs"] == 12
    assert g["groups"]["setup"]["slurm_jobs"] == 1
    assert g["ungrouped"]["edmd_run"] == 4 and g["ungrouped"]["lammps_run"] == 4
    assert g["slurm_jobs"] < g["rule_jobs"]


def _tree(root, value):
    p = root / "results" / "a" / "profiles.h5"
    p.parent.mkdir(parents=True)
    with h5py.File(p, "w") as fh:
        fh["n"] = np.array([1.0, 2.0, value])
        fh["observables/events_per_second/value"] = np.array([value * 7])
    return root


def test_compare_finds_one_changed_bit(tmp_path):
    a = _tree(tmp_path / "a", 3.0)
    b = _tree(tmp_path / "b", 3.0)
    c = _tree(tmp_path / "c", np.nextafter(3.0, 4.0))
    assert measure.compare(a, b)["ok"]  # timing datasets are skipped, the rest is equal
    rep = measure.compare(a, c)
    assert not rep["ok"] and rep["differ"] == {"results/a/profiles.h5": ["n"]}
