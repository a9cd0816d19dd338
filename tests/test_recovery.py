"""A pipeline killed with kill -9 in the middle of its EDMD run finishes with the README's own
recovery (plugflow unlock, then --rerun-incomplete, what ./run.sh pipeline does) and ends with
the same files as a run that was never interrupted: positions, velocities and profiles bit
for bit, the interval observables (pressure, accumulators) to round-off."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest
import yaml
from conftest import PIPELINE_CONFIG as CONFIG
from conftest import snakemake_cmd as _snakemake
from conftest import snakemake_run as _run

REPO = Path(__file__).resolve().parent.parent
BIN = Path(sys.executable).parent
SCENE = "results/r~0.9/f~0.5/N~600/LH~1.25/walls~rough"
#: whole pipeline runs (minutes); one worker runs them and the report test, which share the
#: finished pipeline of tests/conftest.py (pytest-xdist --dist loadgroup)
pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("pipeline")]


def _datasets(path):
    out = {}
    with h5py.File(path, "r") as h5:
        def visit(name, obj):
            # the engine's speed series (events per wall second) legitimately differ
            if isinstance(obj, h5py.Dataset) and "per_second" not in name:
                out[name] = obj[()]
        h5.visititems(visit)
    return out


@pytest.fixture(scope="module")
def reference(finished_pipeline):
    """The uninterrupted run (tests/conftest.py; the report test uses it too)."""
    d = finished_pipeline
    # the plan's line, printed when the run starts (Snakefile onstart; docs/plan.md)
    assert "plugflow plan: 1 scene(s), about" in (d / "stderr").read_text()
    return d


def test_kill_minus_nine_mid_run_recovers_to_identical_results(reference, tmp_path):
    d = tmp_path
    (d / "cfg.yaml").write_text(yaml.safe_dump(CONFIG))
    cmd, env = _snakemake(d)
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env,
                            start_new_session=True)
    ckpt = d / SCENE / "edmd" / "trajectory.ckpt.h5"
    t0 = time.time()
    while not ckpt.exists() and time.time() - t0 < 300 and proc.poll() is None:
        time.sleep(0.02)
    assert ckpt.exists(), "the EDMD run never checkpointed"
    time.sleep(0.3)  # into the next stretch of the run
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    # what is left must not look finished, and a plain rerun is refused (the stale lock)
    assert not (d / SCENE / "edmd" / "trajectory.h5").exists()
    plain = _run(d)
    assert plain.returncode != 0 and "lock" in (plain.stdout + plain.stderr).lower()
    # the recovery of ./run.sh pipeline
    u = subprocess.run([str(BIN / "plugflow"), "unlock", str(d)], capture_output=True,
                       text=True)
    assert u.returncode == 0 and "removed the stale lock" in u.stderr
    p = _run(d, "--rerun-incomplete")
    assert p.returncode == 0, p.stderr[-3000:]
    for rel in ("edmd/trajectory.h5", "edmd/profiles.h5"):
        a, b = _datasets(reference / SCENE / rel), _datasets(d / SCENE / rel)
        assert a.keys() == b.keys()
        for k in a:
            if k.startswith("observables/"):
                # interval sums (wall impulses, accumulators) split at the checkpoint: equal
                # to round-off of the summation order, not bit for bit (the positions and
                # velocities, and so the profiles, are)
                np.testing.assert_allclose(b[k], a[k], rtol=1e-10,
                                           atol=1e-10 * max(np.nanmax(np.abs(a[k])), 1e-300))
            else:
                assert np.array_equal(a[k], b[k], equal_nan=True), (rel, k)


#: what may differ between two runs of the same sweep: timings, and files that hold only them
_TIMING = ("cpu", "seconds", "per_second", "wall", "elapsed", "date", "time_")


def _results(root: Path) -> dict:
    """Every result the pipeline declares, as comparable data: HDF5 datasets, JSON values
    (timing keys dropped), text tables; logs, benchmarks and figures left out (figures carry
    the run's metadata; their inputs are compared)."""
    import json

    out = {}
    for f in sorted((root / "results").rglob("*")):
        rel = str(f.relative_to(root))
        if not f.is_file() or "/logs/" in rel or "/benchmarks/" in rel or f.suffix in (
                ".png", ".html", ".log", ".part") or ".ckpt" in f.name:
            continue
        if f.suffix == ".h5":
            out[rel] = {k: v for k, v in _datasets(f).items()}
        elif f.suffix == ".json":
            def strip(x):
                if isinstance(x, dict):
                    return {k: strip(v) for k, v in x.items()
                            if not any(t in k.lower() for t in _TIMING)}
                if isinstance(x, list):
                    return [strip(v) for v in x]
                return x
            out[rel] = strip(json.loads(f.read_text()))
        else:
            out[rel] = f.read_bytes()
    return out


def _same(a, b, where=""):
    if isinstance(a, dict):
        assert a.keys() == b.keys(), where
        for k in a:
            _same(a[k], b[k], f"{where}/{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _same(x, y, f"{where}[{i}]")
    elif isinstance(a, np.ndarray) and a.dtype.kind == "f":
        # interval sums (wall impulses, accumulators) split at a checkpoint: equal to the
        # round-off of the summation order; positions, velocities and profiles bit for bit
        tol = 1e-10 if "observables/" in where else 0.0
        np.testing.assert_allclose(b, a, rtol=tol, atol=tol * max(np.nanmax(np.abs(a)), 1e-300)
                                   if a.size else 0.0, err_msg=where)
    elif isinstance(a, float) and isinstance(b, float):
        # numbers derived from the interval sums (pressure, wall friction) carry their round-off
        assert b == pytest.approx(a, rel=1e-9, abs=1e-12, nan_ok=True), where
    elif isinstance(a, np.ndarray):
        assert np.array_equal(a, b), where
    else:
        assert a == b, where


#: kill moments, as fractions of the uninterrupted run's wall time: drawn once (seed 2026),
#: uniformly over the run, so that they fall in whatever job is running then (scene, hydro,
#: EDMD, profiles, comparison, figures), not only inside the EDMD run as the test above
KILL_AT = [round(float(x), 3) for x in np.random.default_rng(2026).uniform(0.03, 0.95, 3)]


@pytest.mark.parametrize("fraction", KILL_AT)
def test_kill_minus_nine_at_a_random_moment_recovers_every_result(reference, tmp_path,
                                                                   fraction):
    wall = float((reference / "wall_seconds").read_text())
    for attempt in range(2):
        d = tmp_path / f"attempt{attempt}"
        d.mkdir()
        (d / "cfg.yaml").write_text(yaml.safe_dump(CONFIG))
        cmd, env = _snakemake(d)
        t0 = time.monotonic()
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                env=env, start_new_session=True)
        try:
            proc.wait(timeout=fraction * wall)
            finished = True  # this run was faster than the reference: nothing to recover
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
            finished = False
            break
        # the machine's speed moved since the reference was timed (a loaded 2-core machine
        # runs the same sweep up to 2-3 times faster or slower from minute to minute): time
        # the kill once more against the run just made
        wall = time.monotonic() - t0
    # the recovery of ./run.sh pipeline: unlock if stale, then --rerun-incomplete
    u = subprocess.run([str(BIN / "plugflow"), "unlock", str(d)], capture_output=True,
                       text=True)
    assert u.returncode == 0, u.stderr
    p = _run(d, "--rerun-incomplete")
    assert p.returncode == 0, p.stderr[-3000:]
    got, want = _results(d), _results(reference)
    assert got.keys() == want.keys()
    _same(want, got)
    assert not finished or fraction > 0.5  # a kill early in the run must have landed
