# Scene geometry, written once per grid point; every later stage reads it.
import os
import shutil
import sys

# The plugflow console script of the environment running Snakemake, so that the rules work
# whether or not that environment is on PATH (e.g. `.venv/bin/snakemake`).
_beside = os.path.join(os.path.dirname(sys.executable), "plugflow")
PLUGFLOW = _beside if os.path.exists(_beside) else (shutil.which("plugflow") or "plugflow")


def scene_args(wildcards):
    p = paramspace.instance(wildcards)
    return f"--r {p['r']} --f {p['f']} --N {p['N']} --L-over-H {p['LH']} --walls {config['walls']}"


rule scene:
    output:
        "results/" + SCENE + "/scene.json",
    params:
        args=scene_args,
    log:
        "results/" + SCENE + "/logs/scene.log",
    shell:
        "{PLUGFLOW} scene {params.args} --out {output} > {log} 2>&1"
