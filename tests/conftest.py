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
