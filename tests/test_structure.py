"""The import graph follows the data flow (docs/ARCHITECTURE.md).

Layers, earliest first: the core (``plugflow`` without its CLI: scene, config, placement,
steady-state detection, file helpers) -> ``hydro`` (steady states; an MD run may start from
one) -> the simulations ``edmd`` and ``lammps_inputs`` (independent of each other) ->
``analysis`` (profiles, comparison, closures) -> ``plugflow.cli``, the only top. A module may
import its own stage and earlier layers, never a later one or a sibling simulation engine.
"""

import ast
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
LAYER = {"plugflow": 0, "hydro": 1, "edmd": 2, "lammps_inputs": 2, "analysis": 3}
TOP = "plugflow.cli"


def _stage(module: str) -> str | None:
    head = module.split(".")[0]
    return head if head in LAYER else None


def _imports(path: Path, package: str):
    """(line, imported module) for every absolute or relative import in ``path``."""
    tree = ast.parse(path.read_text(), filename=str(path))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                yield node.lineno, a.name
        elif isinstance(node, ast.ImportFrom):
            if node.level:  # relative: inside the same package
                yield node.lineno, package
            elif node.module:
                yield node.lineno, node.module


def _modules():
    for stage in LAYER:
        for path in sorted((REPO / stage).rglob("*.py")):
            rel = path.relative_to(REPO).with_suffix("")
            yield ".".join(rel.parts), stage, path


def violations():
    out = []
    for module, stage, path in _modules():
        if module == TOP:
            continue
        for line, imported in _imports(path, stage):
            other = _stage(imported)
            if other is None or other == stage:
                continue
            if imported == TOP or imported.startswith(TOP + "."):
                out.append(f"{path.relative_to(REPO)}:{line} imports the CLI {imported}")
            elif LAYER[other] >= LAYER[stage]:
                out.append(f"{path.relative_to(REPO)}:{line} ({stage}) imports {imported} "
                           f"({other}: not earlier in the data flow)")
    return out


def test_imports_follow_the_data_flow():
    assert violations() == []


def test_the_check_sees_a_backward_import(tmp_path, monkeypatch):
    # the checker itself: a core module importing a stage is reported
    fake = tmp_path / "plugflow"
    fake.mkdir()
    (fake / "bad.py").write_text("from analysis.coarse import Grid\n")
    monkeypatch.setattr(__import__(__name__), "REPO", tmp_path)
    monkeypatch.setattr(__import__(__name__), "LAYER", {"plugflow": 0, "analysis": 3})
    assert any("bad.py:1" in v for v in violations())


@pytest.mark.parametrize("module", ["plugflow.placement", "plugflow.steady",
                                    "lammps_inputs.generate"])
def test_no_compiled_engine_needed(module):
    # LAMMPS inputs and placement must not load the EDMD's compiled core (a fresh
    # interpreter: modules imported by other tests do not count)
    import subprocess
    import sys

    code = (f"import sys, {module}; "
            "sys.exit(1 if any(m.startswith('edmd') for m in sys.modules) else 0)")
    assert subprocess.run([sys.executable, "-c", code], cwd=REPO).returncode == 0
