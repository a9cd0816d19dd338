"""Bad files on the command line: a one-line error that names the file, exit 2, no traceback,
no output written (a sample of missing, empty, truncated, corrupt and foreign inputs)."""

import json
import shutil

import pytest


@pytest.fixture(scope="module")
def files(tmp_path_factory, request):
    d = tmp_path_factory.mktemp("bad")
    run = request.getfixturevalue("cli_module")
    (d / "scene.json").write_text(json.dumps({"N": 5}))  # a JSON object lacking keys
    good_scene = d / "good_scene.json"
    p = run("scene", "--r", 0.9, "--f", 0.5, "--N", 300, "--L-over-H", 1.25, "--out", good_scene)
    assert p.returncode == 0
    p = run("hydro", "scene", good_scene, "--out", d / "hydro.h5")
    assert p.returncode == 0, p.stderr
    data = (d / "hydro.h5").read_bytes()
    (d / "trunc.h5").write_bytes(data[: len(data) // 10])
    (d / "empty.h5").write_bytes(b"")
    (d / "bad.json").write_text("{not json")
    (d / "list.json").write_text("[1, 2]")
    shutil.copy(d / "hydro.h5", d / "foreign.h5")  # an HDF5 file of the wrong kind
    return d


@pytest.fixture(scope="module")
def cli_module():
    from conftest import run_cli

    return run_cli


CASES = [
    ("compare {d}/trunc.h5 --hydro {d}/hydro.h5 --scene {d}/good_scene.json --out {d}/o.json",
     "trunc.h5 is not a complete profiles file"),
    ("compare {d}/empty.h5 --hydro {d}/hydro.h5 --scene {d}/good_scene.json --out {d}/o.json",
     "empty.h5 is not a complete profiles file"),
    ("compare {d}/foreign.h5 --hydro {d}/hydro.h5 --scene {d}/good_scene.json --out {d}/o.json",
     "foreign.h5 is not a complete profiles file"),
    ("hydro scene {d}/scene.json --out {d}/o.h5", "scene.json is not a scene file"),
    ("hydro scene {d}/bad.json --out {d}/o.h5", "bad.json is not valid JSON (line 1"),
    ("hydro scene {d}/list.json --out {d}/o.h5", "list.json is not a scene file"),
    ("hydro scene {d}/nonexistent.json --out {d}/o.h5", "nonexistent.json does not exist"),
    ("summary {d}/scene.json --out {d}/o.html", "scene.json is not a comparison file"),
    ("md-branches {d}/bad.json --branches {d}/bad.json --out {d}/o.json",
     "bad.json is not valid JSON"),
    ("md-branches {d}/scene.json --branches {d}/scene.json --out {d}/o.json",
     "scene.json is not a comparison file"),
    ("closure-table {d}/scene.json --out {d}/o.json", "scene.json is not a fitted closure"),
    ("lammps input {d}/scene.json -o {d}/w/in.lmp", "scene.json is not a scene file"),
    ("profiles {d}/empty.h5 --out {d}/o.h5", "empty.h5 is not a complete plugflow H5MD"),
    ("closures {d}/trunc.h5 --out {d}/o.json", "trunc.h5 is not a complete plugflow H5MD"),
    ("edmd run {d}/bad.json --out {d}/o.h5", "bad.json is not valid YAML"),
    ("closure-fit {d}/bad.json --out {d}/o.json", "bad.json"),
    ("plan {d}/bad.json", "bad.json"),
]


@pytest.mark.parametrize("cmd, message", CASES,
                         ids=[f"{c.split()[0]}:{m.split()[0]}" for c, m in CASES])
def test_bad_file_is_a_one_line_error(files, cli, cmd, message):
    p = cli(*cmd.format(d=files).split())
    assert p.returncode == 2, (p.returncode, p.stderr)
    assert message in p.stderr and "Traceback" not in p.stderr
    assert not list(files.glob("o.*"))  # nothing written that looks like a result
