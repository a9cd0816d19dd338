# Scene geometry, written once per grid point; every later stage reads it.
PLUGFLOW = "plugflow"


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
