# Scene geometry, written once per grid point; every later stage reads it.
import os
import shutil
import sys

# The plugflow console script of the environment running Snakemake, so that the rules work
# whether or not that environment is on PATH (e.g. `.venv/bin/snakemake`).
_beside = os.path.join(os.path.dirname(sys.executable), "plugflow")
PLUGFLOW = _beside if os.path.exists(_beside) else (shutil.which("plugflow") or "plugflow")


def res(rule):
    """Cluster resources of `rule` from config `resources`: built-in, then `default`, then the
    rule's own entry. Executors that schedule jobs (workflow/profiles/slurm) read them; a local
    run only uses threads."""
    out = {"runtime": 30, "mem_mb": 1000}
    out.update(config["resources"].get("default", {}))
    out.update(config["resources"].get(rule, {}))
    return out


# The largest scene of the sweep, for md_priority.
_N_MAX = int(paramspace.dataframe["N"].max()) if len(SCENES) else 1


def md_priority(wildcards):
    """Snakemake priority of an EDMD run: 1 + 8 N / N_max, i.e. (1, 9], the largest scene's
    highest (the LAMMPS run, minutes against seconds for an EDMD run of the same scene, keeps
    10). The longest run of a sweep then starts first and the shorter ones fill the other
    cores beside it (longest first), instead of the longest starting last and running alone
    (the fig4 preset: 43 CPU minutes at N = 25920 against 7-30 for the others). N stands for
    the cost: the scenes of a sweep share edmd.t_end; with accuracy.target each scene's own
    run length is chosen later, in its settings file, and not weighed here."""
    return 1.0 + 8.0 * int(wildcards.N) / _N_MAX


def scene_args(wildcards):
    p = paramspace.instance(wildcards)
    return f"--r {p['r']} --f {p['f']} --N {p['N']} --L-over-H {p['LH']} --walls {p['walls']}"


rule scene:
    output:
        RESULTS + "/" + SCENE + "/scene.json",
    params:
        args=scene_args,
    # the LAMMPS run's priority (it waits for this file; a priority is not passed upstream)
    priority: 10
    resources:
        **res("scene"),
    log:
        RESULTS + "/" + SCENE + "/logs/scene.log",
    shell:
        "{PLUGFLOW} scene {params.args} --out {output} > {log} 2>&1"


# accuracy.target: each MD run's length and frame interval chosen per scene by the error model
# (analysis/errors.py, docs/errors.md), with its predicted errors, before the run starts; the
# runs read them (--run-settings) and the summary sets them beside the errors reached.
TARGET = config["accuracy"]["target"]
FIXED = set(config["accuracy"]["fixed"])
_FRAME_KEY = {"edmd": "sample_interval", "lammps": "dump_interval"}


def run_settings_file(engine):
    """The settings.json an engine's run reads (none without accuracy.target)."""
    if TARGET is None:
        return lambda w: []
    return lambda w: f"{RESULTS}/{paramspace.wildcard_pattern.format(**w)}/{engine}/settings.json"


rule run_settings:
    input:
        RESULTS + "/" + SCENE + "/scene.json",
    output:
        RESULTS + "/" + SCENE + "/{engine}/settings.json",
    params:
        t_end=lambda w: config[w.engine]["t_end"],
        frames=lambda w: config[w.engine][_FRAME_KEY[w.engine]],
        fixed=lambda w: " ".join(
            flag
            for key, flag in (
                ("t_end", "--fixed-t-end"),
                (_FRAME_KEY[w.engine], "--fixed-frames"),
                ("overlap", "--fixed-overlap"),
            )
            if f"{w.engine}.{key}" in FIXED
        ),
        overlap=lambda w: f"--overlap {config['lammps']['overlap']}" if w.engine == "lammps" else "",
        target=f"--target {TARGET}" if TARGET is not None else "",
    resources:
        **res("run_settings"),
    log:
        RESULTS + "/" + SCENE + "/logs/{engine}_settings.log",
    shell:
        "{PLUGFLOW} settings {input} --engine {wildcards.engine} --t-end {params.t_end} "
        "--frame-interval {params.frames} {params.overlap} {params.target} {params.fixed} "
        "--closure {config[closure]} --boundary {config[hydro][boundary]} --out {output} "
        "> {log} 2>&1"
