import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
BIN = Path(sys.executable).parent


def run_cli(*args, cwd=None, check=False, timeout=600):
    """Run the installed `plugflow` console script; return the CompletedProcess."""
    env = dict(os.environ)
    env["PATH"] = f"{BIN}{os.pathsep}{env.get('PATH', '')}"
    return subprocess.run([str(BIN / "plugflow"), *map(str, args)], capture_output=True,
                          text=True, cwd=cwd, env=env, check=check, timeout=timeout)


@pytest.fixture
def cli():
    return run_cli


#: a one-scene pipeline (EDMD and hydro, no LAMMPS): the recovery tests run it whole and
#: interrupted, the report test opens its report in a browser
PIPELINE_CONFIG = {
    "grid": {"r": [0.9], "f": [0.5], "N": [600], "L_over_H": [1.25]},
    "engines": {"hydro": True, "edmd": True, "lammps": False},
    "hydro": {"border_f": [0.3, 0.5], "branch_f": [0.5]},
    "edmd": {"t_end": 400.0, "sample_interval": 4.0, "checkpoint_interval": 20.0},
    "closures": {"fit": False},
}


def snakemake_cmd(workdir, *extra):
    """The pipeline in ``workdir`` (its cfg.yaml laid over config.yaml), one core."""
    env = dict(os.environ, PATH=f"{BIN}{os.pathsep}{os.environ['PATH']}")
    return [str(BIN / "snakemake"), "--cores", "1", "--configfile", str(workdir / "cfg.yaml"),
            "--directory", str(workdir), "-s", str(REPO / "Snakefile"), *extra], env


def snakemake_run(workdir, *extra, timeout=600):
    cmd, env = snakemake_cmd(workdir, *extra)
    return subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=timeout)


@pytest.fixture(scope="session")
def finished_pipeline(tmp_path_factory):
    """A finished run of PIPELINE_CONFIG: its folder, with ``wall_seconds`` and ``stderr``."""
    import time

    import yaml

    d = tmp_path_factory.mktemp("pipeline")
    (d / "cfg.yaml").write_text(yaml.safe_dump(PIPELINE_CONFIG))
    t0 = time.time()
    p = snakemake_run(d)
    (d / "wall_seconds").write_text(repr(time.time() - t0))
    (d / "stderr").write_text(p.stderr)
    assert p.returncode == 0, p.stderr[-3000:]
    return d
