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


def scene_args(wildcards):
    p = paramspace.instance(wildcards)
    return f"--r {p['r']} --f {p['f']} --N {p['N']} --L-over-H {p['LH']} --walls {p['walls']}"


rule scene:
    output:
        RESULTS + "/" + SCENE + "/scene.json",
    params:
        args=scene_args,
    resources:
        **res("scene"),
    log:
        RESULTS + "/" + SCENE + "/logs/scene.log",
    shell:
        "{PLUGFLOW} scene {params.args} --out {output} > {log} 2>&1"
