#!/usr/bin/env bash
# One entry point for a fresh machine (Python 3.11 and gcc are all it needs):
#   ./run.sh pipeline [snakemake args...]   set up .venv, run the default sweep, build report.html
#   ./run.sh test [pytest args...]          set up .venv, run ruff and the test suite
#   ./run.sh setup                          only create/refresh .venv
#   ./run.sh slurm-test                     single-node SLURM cluster test (root, ~5 min; README)
# The virtual environment is rebuilt whenever pyproject.toml or setup.py changes.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"
PYTHON=${PYTHON:-python3.11}
command -v "$PYTHON" >/dev/null 2>&1 || PYTHON=python3
VENV=${PLUGFLOW_VENV:-.venv}

setup() {
    local stamp="$VENV/.plugflow-installed"
    local want
    want=$( (cat pyproject.toml setup.py; echo "extras: test,cluster") | sha256sum | cut -d' ' -f1)
    if [[ -f "$stamp" && "$(cat "$stamp")" == "$want" ]]; then
        # sources of the C core may have changed: rebuild the extension in place (fast)
        "$VENV/bin/python" setup.py -q build_ext --inplace >/dev/null
        return
    fi
    echo "==> creating $VENV (one minute on a fresh machine)" >&2
    "$PYTHON" -m venv "$VENV"
    # the same setuptools as the isolated build (pyproject.toml), for the in-place rebuilds
    "$VENV/bin/python" -m pip install -q --upgrade pip setuptools==80.9.0 wheel==0.45.1
    # the cluster extra too: its SLURM-profile test runs in the default suite
    "$VENV/bin/python" -m pip install -q -e ".[test,cluster]"
    echo "$want" > "$stamp"
}

unlock_if_stale() {
    # A pipeline killed with kill -9 leaves Snakemake's lock behind; plugflow unlock removes it
    # only when no Snakemake process works in this folder (plugflow/recover.py).
    "$VENV/bin/plugflow" unlock .
}

cmd=${1:-}
shift || true
case "$VENV" in /*) ;; *) VENV="$PWD/$VENV" ;; esac
export PATH="$VENV/bin:$PATH"
case "$cmd" in
    setup) setup ;;
    pipeline)
        setup
        unlock_if_stale
        # --rerun-incomplete: jobs cut off by a kill are redone, not refused
        "$VENV/bin/snakemake" --cores 2 --rerun-incomplete "$@"
        "$VENV/bin/snakemake" --cores 2 --report report.html "$@"
        echo "==> report: $(pwd)/report.html" >&2
        ;;
    test)
        setup
        "$VENV/bin/ruff" check .
        # every test, slow ones included (-m ""), one worker per core; the tests that share
        # a finished pipeline run on one worker (--dist loadgroup, tests/conftest.py)
        "$VENV/bin/python" -m pytest -m "" -n "${PLUGFLOW_TEST_WORKERS:-auto}" --dist loadgroup "$@"
        ;;
    slurm-test)
        setup
        PYTHON="$VENV/bin/python" SNAKEMAKE="$VENV/bin/snakemake" bash tests/slurm/test_slurm.sh
        ;;
    *)
        echo "usage: ./run.sh pipeline|test|setup|slurm-test [args...]" >&2
        exit 2
        ;;
esac
