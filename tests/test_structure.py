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


def test_the_schema_and_the_engines_take_their_wall_models_from_the_one_table():
    """plugflow/walls.py is the one table of wall models: the config schema's choices, the
    compiled EDMD core's names, the LAMMPS settings and the hydro's ``auto`` all agree with
    it (a model added to the table but not to the schema, or renamed in C, fails here)."""
    import yaml

    from edmd import _core
    from hydro.walls import AUTO
    from lammps_inputs.generate import LammpsSettings
    from plugflow.walls import WALLS, names

    schema = yaml.safe_load((REPO / "workflow/schemas/config.schema.yaml").read_text())
    props = schema["properties"]
    assert props["walls"]["enum"] == list(names(sweep=True))
    listed = props["scenes"]["items"]["properties"]["walls"]["enum"]
    assert listed == list(names(sweep=True))
    assert props["lammps"]["properties"]["walls"]["enum"] == list(names("lammps"))
    # every sweep wall is one some engine runs and the hydro has conditions for
    for n in names(sweep=True):
        assert WALLS[n].edmd or WALLS[n].lammps
        assert AUTO[n] == WALLS[n].hydro
    # the core's codes: one per EDMD wall, distinct, known to the C side by the table's names
    assert set(_core.WALLS) == set(names("edmd"))
    assert len(set(_core.WALLS.values())) == len(_core.WALLS)
    assert all(c >= 0 for c in _core.WALLS.values())
    assert _core.lib.edmd_wall_model(b"no-such-wall") < 0  # the premise: unknown is refused
    for n in names("lammps"):
        LammpsSettings(walls=n)
    with pytest.raises(ValueError, match="bounce-back"):
        LammpsSettings(walls="bounce-back")


def test_json_is_printed_one_way_and_strictly(capsys):
    """Every command prints its --json through plugflow.io.print_json (NaN and infinities as
    null: strict JSON any reader takes), and nothing else writes JSON to stdout."""
    import json

    import numpy as np

    from plugflow.io import print_json

    others = []
    for module, _, path in _modules():
        if module == "plugflow.io":
            continue
        chunks = path.read_text().split("json.dump(")[1:]
        # a json.dump( whose call names sys.stdout (the call's text up to its end of statement)
        if any("sys.stdout" in c.split(")\n", 1)[0] for c in chunks):
            others.append(str(path.relative_to(REPO)))
    assert not others, others
    print_json({"a": float("nan"), "b": np.float64(1.5), "c": np.array([1.0, np.inf])})

    def refuse(name):
        raise ValueError(f"non-standard JSON constant {name}")

    assert json.loads(capsys.readouterr().out, parse_constant=refuse) == {
        "a": None, "b": 1.5, "c": [1.0, None]}
