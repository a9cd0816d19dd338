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

REPO = Path(__file__).resolve().parent.parent
BIN = Path(sys.executable).parent
CONFIG = {
    "grid": {"r": [0.9], "f": [0.5], "N": [600], "L_over_H": [1.25]},
    "engines": {"hydro": True, "edmd": True, "lammps": False},
    "hydro": {"border_f": [0.3, 0.5], "branch_f": [0.5]},
    "edmd": {"t_end": 400.0, "sample_interval": 4.0, "checkpoint_interval": 20.0},
    "closures": {"fit": False},
}
SCENE = "results/r~0.9/f~0.5/N~600/LH~1.25/walls~rough"


def _snakemake(workdir, *extra, **kw):
    env = dict(os.environ, PATH=f"{BIN}{os.pathsep}{os.environ['PATH']}")
    return [str(BIN / "snakemake"), "--cores", "1", "--configfile", str(workdir / "cfg.yaml"),
            "--directory", str(workdir), "-s", str(REPO / "Snakefile"), *extra], env


def _run(workdir, *extra):
    cmd, env = _snakemake(workdir, *extra)
    return subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=600)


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
def reference(tmp_path_factory):
    d = tmp_path_factory.mktemp("ref")
    (d / "cfg.yaml").write_text(yaml.safe_dump(CONFIG))
    p = _run(d)
    assert p.returncode == 0, p.stderr[-3000:]
    # the plan's line, printed when the run starts (Snakefile onstart; docs/plan.md)
    assert "plugflow plan: 1 scene(s), about" in p.stderr, p.stderr[:2000]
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
