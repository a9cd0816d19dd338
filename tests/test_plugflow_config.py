import copy
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from plugflow import config as pc

REPO = Path(__file__).resolve().parent.parent
GOOD = {"grid": {"r": [0.9], "f": [0.5], "N": [1155], "L_over_H": [1.25]}}


def with_change(path, value):
    cfg = copy.deepcopy(GOOD)
    node = cfg
    for k in path[:-1]:
        node = node.setdefault(k, {})
    node[path[-1]] = value
    return cfg


@pytest.mark.parametrize("path, value, expect", [
    (("grid", "r"), [1.2], "grid.r[0]"),
    (("grid", "r"), [0.0], "(0, 1]"),
    (("grid", "f"), [1.0], "grid.f[0]"),
    (("grid", "f"), [0.3, -0.1], "grid.f[1]"),
    (("grid", "N"), [10], "too small to form a channel"),
    (("grid", "N"), [100.5], "wrong type"),
    (("grid", "L_over_H"), [-1.0], "grid.L_over_H[0]"),
    (("grid", "r"), "0.9", "wrong type"),
    (("grid", "colour"), [1], "unknown key(s) 'colour'"),
    (("walls",), "sticky", "choose one of rough, bounce-back"),
    (("closure",), "magic", "choose one of enskog, gzb"),
    (("hydro", "gap"), -0.1, "hydro.gap"),
    (("hydro", "tol"), 0.5, "hydro.tol"),
    (("hydro", "border_f"), [0.5, 1.5], "hydro.border_f[1]"),
    (("engines", "hydro"), "yes", "engines.hydro"),
    (("bogus",), 1, "unknown key(s) 'bogus'"),
])
def test_bad_values_named(path, value, expect):
    with pytest.raises(pc.ConfigError) as err:
        pc.validate(with_change(path, value))
    msg = str(err.value)
    assert expect in msg
    assert "\n" not in msg  # one paragraph


def test_all_problems_reported_at_once():
    cfg = with_change(("grid", "r"), [2.0])
    cfg["closure"] = "magic"
    msg = str(pytest.raises(pc.ConfigError, pc.validate, cfg).value)
    assert "grid.r[0]" in msg and "closure" in msg


def test_shipped_configs_valid():
    for path in [REPO / "config.yaml", *sorted((REPO / "workflow" / "presets").glob("*.yaml"))]:
        cfg = pc.load(path)
        assert pc.scenes(cfg), path


def test_paths_are_readable():
    df = pc.grid_frame(pc.load(REPO / "config.yaml"))
    assert list(df.columns) == ["r", "f", "N", "LH", "walls"]


def test_a_listed_scene_keeps_its_own_walls():
    # the grid takes the top-level walls, a listed scene its own; a rough and a bounce-back
    # channel of the same r, f, N, L/H are two scenes (two result folders), not one
    cfg = {"grid": {"r": [0.9], "f": [0.6], "N": [1155], "L_over_H": [1.25]}, "walls": "rough",
           "scenes": [{"r": 0.9, "f": 0.6, "N": 1155, "L_over_H": 1.25, "walls": "bounce-back"},
                      {"r": 0.9, "f": 0.3, "N": 1155, "L_over_H": 1.25}]}
    got = [(s.f, s.walls) for s in pc.scenes(pc.validate(cfg))]
    assert got == [(0.6, "rough"), (0.6, "bounce-back"), (0.3, "rough")]
    assert list(pc.grid_frame(cfg)["walls"]) == ["rough", "bounce-back", "rough"]
    bad = dict(cfg, scenes=[{"r": 0.9, "f": 0.6, "N": 1155, "L_over_H": 1.25, "walls": "sticky"}])
    assert "scenes[0].walls" in str(pytest.raises(pc.ConfigError, pc.validate, bad).value)


def test_default_sweep_has_a_bounce_back_scene_lammps_skips(tmp_path):
    # the hydro's no-slip adiabatic conditions are exact for bounce-back walls; LAMMPS has no
    # such wall, so it runs the rough scenes only
    p = _snakemake(tmp_path, pc.read_yaml(REPO / "config.yaml"))
    assert p.returncode == 0, p.stderr
    bb = "r~0.9/f~0.6/N~1155/LH~1.25/walls~bounce-back"
    assert f"{bb}/edmd/trajectory.h5" in p.stdout and f"{bb}/hydro.h5" in p.stdout
    assert f"{bb}/lammps" not in p.stdout
    assert p.stdout.count("rule edmd_run:") == 3 and p.stdout.count("rule lammps_run:") == 1
    assert "r~0.9/f~0.6/N~1155/LH~1.25/walls~rough/lammps/compare.json" in p.stdout


def test_a_listed_scene_can_switch_lammps_off():
    # a listed scene that repeats a grid scene adds no scene, only its engines
    grid = {"r": [0.9], "f": [0.3, 0.6], "N": [1155], "L_over_H": [1.25]}
    off = {"r": 0.9, "f": 0.3, "N": 1155, "L_over_H": 1.25, "engines": {"lammps": False}}
    cfg = pc.validate({"grid": grid, "scenes": [off]})
    assert len(pc.scenes(cfg)) == 2 and pc.lammps_runs(cfg) == [False, True]
    assert pc.lammps_runs({"grid": grid}) == [True, True]
    assert pc.lammps_runs({"grid": grid, "engines": {"lammps": False}}) == [False, False]
    bb = dict(off, walls="bounce-back", engines={})  # a new scene: never LAMMPS
    assert pc.lammps_runs(pc.validate({"grid": grid, "scenes": [bb]})) == [True, True, False]
    bad = {"grid": grid, "scenes": [dict(off, engines={"lammps": "no"})]}
    assert "scenes[0].engines.lammps" in str(pytest.raises(pc.ConfigError, pc.validate,
                                                           bad).value)


def test_missing_file():
    with pytest.raises(pc.ConfigError, match="does not exist"):
        pc.load("/nonexistent/config.yaml")


def _snakemake(tmp_path, cfg, *extra):
    cfgfile = tmp_path / "cfg.yaml"
    cfgfile.write_text(yaml.safe_dump(cfg))
    exe = Path(sys.executable).parent / "snakemake"
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}")
    return subprocess.run([str(exe), "-n", "--cores", "2", "--configfile", str(cfgfile),
                           "--directory", str(tmp_path), "-s", str(REPO / "Snakefile"), *extra],
                          capture_output=True, text=True, env=env, timeout=300)


def test_snakemake_rejects_bad_config_before_any_job(tmp_path):
    p = _snakemake(tmp_path, with_change(("grid", "r"), [1.5]))
    out = p.stdout + p.stderr
    assert p.returncode != 0
    assert "grid.r[0]" in out and "(0, 1]" in out
    assert "Job stats" not in out  # nothing was scheduled
    assert not (tmp_path / "results").exists()


def test_snakemake_dry_run_lists_every_stage(tmp_path):
    p = _snakemake(tmp_path, GOOD)
    assert p.returncode == 0, p.stderr
    for rule in ("scene", "hydro_scene", "hydro_border", "hydro_branch"):
        assert rule in p.stdout
    assert "results/r~0.9/f~0.5/N~1155/LH~1.25/walls~rough/scene.json" in p.stdout


def test_accuracy_target_puts_the_chosen_settings_before_each_run(tmp_path):
    # accuracy.target: a settings job per scene and engine, read by the run (--run-settings)
    # and by the summary; a fixed setting is passed as such; none of it without a target
    cfg = dict(GOOD, accuracy={"target": 0.02, "fixed": ["lammps.t_end"]})
    p = _snakemake(tmp_path, cfg, "-p")
    assert p.returncode == 0, p.stderr
    assert p.stdout.count("rule run_settings:") == 2  # edmd and lammps on the one scene
    assert re.search(r"settings \S+scene\.json --engine edmd .*--target 0\.02  --closure",
                     p.stdout)  # nothing of the edmd's fixed
    assert re.search(r"settings \S+scene\.json --engine lammps .*--target 0\.02 --fixed-t-end",
                     p.stdout)
    assert re.search(r"make-scene .*--run-settings \S+/edmd/settings\.json", p.stdout)
    assert re.search(r"lammps run .*--run-settings \S+/lammps/settings\.json", p.stdout)
    assert re.search(r"summary .*--settings \S+settings\.json", p.stdout)
    q = _snakemake(tmp_path, GOOD, "-p")
    assert "run_settings" not in q.stdout and "--run-settings" not in q.stdout


def test_cli_check(cli, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(with_change(("grid", "f"), [1.5])))
    p = cli("check", bad)
    assert p.returncode == 2 and "grid.f[0]" in p.stderr
    good = tmp_path / "good.yaml"
    shutil.copy(REPO / "config.yaml", good)
    assert cli("check", good).returncode == 0


def test_engines_can_be_switched_off(tmp_path):
    cfg = dict(GOOD, engines={"hydro": True, "edmd": False, "lammps": False})
    p = _snakemake(tmp_path, cfg)
    assert p.returncode == 0, p.stderr
    assert "hydro_scene" in p.stdout and "edmd_run" not in p.stdout
    assert "lammps_run" not in p.stdout


def test_the_hydro_stage_switched_off_solves_nothing(tmp_path):
    # engines.hydro: false: no hydro job at all, the comparisons run without it (they say so)
    cfg = dict(GOOD, engines={"hydro": False, "edmd": True, "lammps": False})
    p = _snakemake(tmp_path, cfg, "-p")
    assert p.returncode == 0, p.stderr
    assert "rule edmd_run:" in p.stdout and "rule compare:" in p.stdout
    for rule in ("hydro_scene", "hydro_border", "hydro_branch", "stability", "md_figures"):
        assert f"rule {rule}:" not in p.stdout
    assert "--hydro" not in p.stdout and "hydro.h5" not in p.stdout
    on = _snakemake(tmp_path, dict(cfg, engines={"hydro": True, "edmd": True, "lammps": False}),
                    "-p")
    assert "rule hydro_scene:" in on.stdout and "--hydro" in on.stdout  # the premise
    # a run started from the hydro solution needs the stage
    with pytest.raises(pc.ConfigError, match="edmd.start: hydro .* engines.hydro is false"):
        pc.validate(dict(cfg, edmd={"start": "hydro"}))


@pytest.mark.parametrize("edmd, insitu", [(True, True), (False, False)])
def test_lammps_output_auto_picks_per_sweep(tmp_path, edmd, insitu):
    # auto: with the EDMD on the same scenes (snapshots, maps, x-test from it) LAMMPS keeps
    # no trajectory and its profiles come from the in-situ slabs; without the EDMD it dumps
    cfg = dict(GOOD, engines={"hydro": True, "edmd": edmd, "lammps": True},
               lammps={"output": "auto"})
    p = _snakemake(tmp_path, cfg)
    assert p.returncode == 0, p.stderr
    assert ("rule profiles_insitu:" in p.stdout) == insitu
    dump = re.search(r"lammps/trajectory\.dump(?!\.meta)", p.stdout) is not None
    assert dump != insitu
    assert "lammps.output auto -> " + ("in-situ" if insitu else "trajectory") in p.stderr


def test_a_preset_runs_its_own_scenes_only(tmp_path):
    # merged over config.yaml by Snakemake, a preset's `grid: null` drops the default grid,
    # and its results go to its own folder
    cfg = yaml.safe_load((REPO / "workflow" / "presets" / "fig3.yaml").read_text())
    p = _snakemake(tmp_path, cfg)
    assert p.returncode == 0, p.stderr
    assert p.stdout.count("rule edmd_run:") == 9
    assert "results/fig3/r~0.994831/f~0.5/N~6480/LH~1.25/walls~rough/edmd/trajectory.h5" in p.stdout
    assert "r~0.9/f~0.3" not in p.stdout  # nothing of the default sweep
    assert "rule md_branches:" in p.stdout
    assert "preset fig3: 9 scene(s) into results/fig3/" in p.stderr


def test_the_hysteresis_preset_runs_each_scene_from_both_starts(tmp_path):
    # six scenes, each run from the random start and from the hydro plug of the same geometry
    # at r = plug_from_r (its hydro state made though it is no scene of the sweep); the plug
    # starts averaged from hysteresis.t_start; md_branches judges the pairs
    cfg = yaml.safe_load((REPO / "workflow" / "presets" / "hysteresis.yaml").read_text())
    p = _snakemake(tmp_path, cfg, "-p")
    assert p.returncode == 0, p.stderr
    assert p.stdout.count("rule edmd_run:") == 6 and p.stdout.count("rule edmd_plug_run:") == 6
    src = "results/hysteresis/r~0.987027/f~0.5/N~6480/LH~1.25/walls~rough/hydro.h5"
    run = re.search(r"edmd run \S*r~0\.989791\S*/edmd_plug/scene\.yaml.*", p.stdout).group(0)
    assert f"--profile {src}" in run
    assert re.search(r"edmd make-scene .*--start hydro .*edmd_plug/scene\.yaml", p.stdout)
    assert re.search(r"profiles \S*edmd_plug/trajectory\.h5 .*--t-start 100\.0", p.stdout)
    assert not re.search(r"profiles \S*/edmd/trajectory\.h5 .*--t-start", p.stdout)
    branches = re.search(r"md-branches .*", p.stdout).group(0)
    assert branches.count("edmd_plug/compare.json") == 6
    # without the key, no second run
    q = _snakemake(tmp_path, dict(cfg, hysteresis={"plug_from_r": None}))
    assert q.returncode == 0 and "edmd_plug" not in q.stdout


@pytest.mark.parametrize("change, expect", [
    ({"hysteresis": {"plug_from_r": 1.5}}, "hysteresis.plug_from_r"),
    ({"hysteresis": {"plug_from_r": 0.98}, "engines": {"edmd": True, "hydro": False,
                                                       "lammps": True}},
     "hysteresis.plug_from_r: the plug starts are EDMD runs from a hydro state, but "
     "engines.hydro is false"),
    ({"hysteresis": {"plug_from_r": 0.98, "t_start": -1}}, "hysteresis.t_start"),
])
def test_bad_hysteresis_settings_are_named(change, expect):
    msg = str(pytest.raises(pc.ConfigError, pc.validate, dict(GOOD, **change)).value)
    assert expect in msg


def test_neither_grid_nor_scenes_is_one_sentence():
    msg = str(pytest.raises(pc.ConfigError, pc.validate, {"walls": "rough"}).value)
    assert "needs a grid or a list of scenes" in msg and len(msg) < 200


@pytest.mark.parametrize("value", ["/tmp/elsewhere", "../up", ""])
def test_results_folder_stays_inside(value):
    msg = str(pytest.raises(pc.ConfigError, pc.validate, dict(GOOD, results=value)).value)
    assert "config key results" in msg


@pytest.mark.parametrize("path, value, expect", [
    (("edmd", "t_end"), float("inf"), "edmd.t_end: inf is not a finite number"),
    (("lammps", "t_end"), float("inf"), "lammps.t_end: inf is not a finite number"),
    (("hydro", "tol"), float("nan"), "hydro.tol: nan is not a finite number"),
    (("hydro", "gap"), float("nan"), "hydro.gap: nan"),
    (("lammps", "overlap"), float("nan"), "lammps.overlap: nan"),
    (("edmd", "sample_interval"), float("nan"), "edmd.sample_interval: nan"),
    (("edmd", "sample_interval"), 700.0, "longer than edmd.t_end"),
    (("lammps", "dump_interval"), 500.0, "longer than lammps.t_end"),
    (("profiles", "bins"), 10, "both set"),
    (("grid", "f"), [0.99], "do not fit"),
    (("grid", "N"), [10**10], "more than this machine's"),
])
def test_inconsistent_or_non_finite_values_named(path, value, expect):
    cfg = with_change(path, value)
    if path == ("profiles", "bins"):
        cfg["profiles"]["kernel_width"] = 1.0
    msg = str(pytest.raises(pc.ConfigError, pc.validate, cfg).value)
    assert expect in msg and "\n" not in msg


def test_yaml_problems_named_with_their_line(tmp_path):
    dup = tmp_path / "dup.yaml"
    dup.write_text("walls: rough\nclosure: enskog\nwalls: bounce-back\n")
    with pytest.raises(pc.ConfigError, match=r"duplicate key 'walls' at line 3 \(first at "
                                             r"line 1\)"):
        pc.load(dup)
    bad = tmp_path / "bad.yaml"
    bad.write_text("edmd: {t_end: 100\n")
    with pytest.raises(pc.ConfigError, match="not valid YAML at line 2"):
        pc.load(bad)


def test_check_lays_an_override_over_config_yaml(cli, tmp_path):
    over = tmp_path / "over.yaml"
    over.write_text("edmd: {t_end: 300.0}\n")  # no grid of its own
    p = cli("check", over)
    assert p.returncode == 0 and "valid (over" in p.stdout, p.stderr
    q = cli("check", over, "--alone")
    assert q.returncode == 2 and "needs a grid or a list of scenes" in q.stderr


@pytest.mark.parametrize("args, expect", [
    (("hydro", "solve", "--f", "0.5", "--R", "100", "--tol", "5"), "--tol: 5 is outside"),
    (("hydro", "solve", "--f", "0.5", "--R", "100", "--tol", "0"), "--tol: 0 is outside"),
    (("hydro", "solve", "--f", "0.5", "--R", "nan"), "--R: nan is not a finite number"),
    (("hydro", "solve", "--f", "0.5", "--R", "100", "--eps", "-1"), "--eps: -1 must be > 0"),
    (("lammps", "run", "scene.json", "--workdir", "w", "--ranks", "0"), "--ranks: 0"),
    (("lammps", "run", "scene.json", "--workdir", "w", "--threads", "0"), "--threads: 0"),
    (("scene", "--r", "0.9", "--f", "1.5", "--N", "100", "--L-over-H", "1"),
     "--f: density f = 1.5 is outside (0, 1)"),
])
def test_cli_flags_share_the_config_limits(cli, args, expect):
    p = cli(*args)
    assert p.returncode == 2 and expect in p.stderr


def _job_priorities(stdout, rule):
    """{N: priority} of the dry run's jobs of ``rule`` (Snakemake prints `priority: P` for a
    job whose priority is not 0)."""
    out = {}
    for block in re.split(r"\n(?=(?:local)?rule )", stdout):
        if re.match(rf"(?:local)?rule {rule}:", block):
            n = int(re.search(r"wildcards:.*\bN=(\d+)", block).group(1))
            m = re.search(r"priority: ([0-9.]+)", block)
            out[n] = float(m.group(1)) if m else 0.0
    return out


def test_the_largest_md_run_of_a_sweep_starts_first(tmp_path):
    # Snakemake starts the ready job of highest priority: the EDMD runs are ranked by N (the
    # fig4 preset's N = 25920 run, 43 CPU minutes, otherwise started after smaller ones and
    # ran alone at the end), every one below the LAMMPS run (minutes against seconds)
    cfg = {"grid": {"r": [0.9], "f": [0.5], "N": [1600, 400, 800], "L_over_H": [1.25]},
           "closures": {"fit": False}}
    p = _snakemake(tmp_path, cfg)
    assert p.returncode == 0, p.stderr
    edmd = _job_priorities(p.stdout, "edmd_run")
    lammps = _job_priorities(p.stdout, "lammps_run")
    assert sorted(edmd) == [400, 800, 1600] and sorted(lammps) == [400, 800, 1600]
    assert edmd[1600] > edmd[800] > edmd[400] > 0
    assert min(lammps.values()) > max(edmd.values())
    # and the jobs they wait for carry the same priority (Snakemake does not pass one
    # upstream: the fig4 preset made its N = 19440 scene file first and started that run,
    # then N = 6480's, before the N = 25920 one)
    assert _job_priorities(p.stdout, "edmd_scene") == edmd
    assert set(_job_priorities(p.stdout, "scene").values()) == {max(lammps.values())}
