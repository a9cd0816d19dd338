# Event-driven MD per scene, the closure measurements of its runs and the periodic boxes.
EDMD = config["edmd"]


_MAKE_SCENE = (
    "{PLUGFLOW} edmd make-scene {params.args} --t-end {params.e[t_end]} "
    "--sample-interval {params.e[sample_interval]} --seed {params.e[seed]} "
    "--tc {params.e[tc]} --checkpoint-interval {params.e[checkpoint_interval]} "
    "--start {params.e[start]} {params.settings} --out {output} > {log} 2>&1"
)


rule edmd_scene:
    input:
        settings=run_settings_file("edmd"),
    output:
        RESULTS + "/" + SCENE + "/edmd/scene.yaml",
    params:
        args=scene_args,
        e=EDMD,
        settings=lambda w, input: f"--run-settings {input.settings}" if input.settings else "",
    # the run's own priority: Snakemake does not pass a job's priority to the jobs it waits
    # for, so without it the largest run's scene file could be made after smaller runs began
    priority: md_priority
    resources:
        **res("edmd_scene"),
    log:
        RESULTS + "/" + SCENE + "/logs/edmd_scene.log",
    shell:
        _MAKE_SCENE


rule edmd_run:
    input:
        scene=RESULTS + "/" + SCENE + "/edmd/scene.yaml",
        hydro=lambda w: (
            f"{RESULTS}/{paramspace.wildcard_pattern.format(**w)}/hydro.h5"
            if EDMD["start"] == "hydro"
            else []
        ),
    output:
        traj=RESULTS + "/" + SCENE + "/edmd/trajectory.h5",
        summary=RESULTS + "/" + SCENE + "/edmd/run_summary.json",
    params:
        profile=lambda w, input: f"--profile {input.hydro}" if EDMD["start"] == "hydro" else "",
    priority: md_priority
    resources:
        **res("edmd_run"),
    log:
        RESULTS + "/" + SCENE + "/logs/edmd_run.log",
    benchmark:
        RESULTS + "/" + SCENE + "/benchmarks/edmd_run.tsv"
    shell:
        "{PLUGFLOW} edmd run {input.scene} --out {output.traj} --force {params.profile} "
        "--json > {output.summary}.part 2> {log} && mv {output.summary}.part {output.summary}"


rule edmd_closures:
    input:
        RESULTS + "/" + SCENE + "/edmd/trajectory.h5",
    output:
        json=RESULTS + "/" + SCENE + "/edmd/closures.json",
        png=report(
            RESULTS + "/" + SCENE + "/edmd/closures.png",
            caption="../report/closures.rst",
            category="MD",
            subcategory="Measured closures",
        ),
    resources:
        **res("edmd_closures"),
    log:
        RESULTS + "/" + SCENE + "/logs/edmd_closures.log",
    shell:
        "{PLUGFLOW} closures {input} --out {output.json} --plot {output.png} --json "
        "--if-unsteady record > {log} 2>&1"


rule edmd_box:
    output:
        RESULTS + "/closures/box.json",
    params:
        box=" ".join(str(x) for x in config["closures"]["box"]),
        box_N=config["closures"]["box_N"],
        # the restitution of the cooling runs: the first scene's, as the fit's channel data
        r=pfconfig.scenes(config)[0].r,
    resources:
        **res("edmd_box"),
    log:
        RESULTS + "/closures/logs/box.log",
    benchmark:
        RESULTS + "/closures/benchmarks/box.tsv"
    shell:
        "{PLUGFLOW} edmd box --area-fractions {params.box} --N {params.box_N} --r {params.r} "
        "--out {output} > {log} 2>&1"


# hysteresis.plug_from_r: every scene runs a second time (edmd_plug/), with the same settings
# and seed, started from the hydro plug state of the scene of the same geometry at
# r = plug_from_r; its profiles and comparison are made by the engine-agnostic rules, and
# md_branches judges each pair (docs/fig3.md: the test of bistability).
HYST = config["hysteresis"]
PLUG_SCENES = SCENES if HYST["plug_from_r"] is not None and ENGINES["edmd"] else []


def plug_source(w):
    """hydro.h5 of the plug the second run starts from: w's geometry at r = plug_from_r."""
    geo = dict(w, r=str(float(HYST["plug_from_r"])))
    return f"{RESULTS}/{paramspace.wildcard_pattern.format(**geo)}/hydro.h5"


rule edmd_plug_scene:
    input:
        settings=run_settings_file("edmd"),
    output:
        RESULTS + "/" + SCENE + "/edmd_plug/scene.yaml",
    params:
        args=scene_args,
        e=dict(EDMD, start="hydro"),  # the same settings, started from the plug
        settings=lambda w, input: f"--run-settings {input.settings}" if input.settings else "",
    # the run's own priority: Snakemake does not pass a job's priority to the jobs it waits
    # for, so without it the largest run's scene file could be made after smaller runs began
    priority: md_priority
    resources:
        **res("edmd_scene"),
    log:
        RESULTS + "/" + SCENE + "/logs/edmd_plug_scene.log",
    shell:
        _MAKE_SCENE


rule edmd_plug_run:
    input:
        scene=RESULTS + "/" + SCENE + "/edmd_plug/scene.yaml",
        plug=plug_source,
    output:
        traj=RESULTS + "/" + SCENE + "/edmd_plug/trajectory.h5",
        summary=RESULTS + "/" + SCENE + "/edmd_plug/run_summary.json",
    priority: md_priority
    resources:
        **res("edmd_run"),
    log:
        RESULTS + "/" + SCENE + "/logs/edmd_plug_run.log",
    benchmark:
        RESULTS + "/" + SCENE + "/benchmarks/edmd_plug_run.tsv"
    shell:
        "{PLUGFLOW} edmd run {input.scene} --out {output.traj} --force --profile {input.plug} "
        "--json > {output.summary}.part 2> {log} && mv {output.summary}.part {output.summary}"
