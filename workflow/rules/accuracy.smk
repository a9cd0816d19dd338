# Speed against accuracy (`snakemake accuracy --cores 2`): each knob's runs on one scene,
# against a long EDMD reference of true hard disks. Not part of `all`.
ACC = config["accuracy"]
ACC_SCENE = ACC["scene"]
ACC_DIR = RESULTS + "/accuracy"
#: the study's wall: the first sweep wall model both engines run (plugflow/walls.py: rough)
ACC_WALLS = next(n for n in wall_names(sweep=True) if n in wall_names("lammps")
                 and n in wall_names("edmd"))
ACC_EDMD_ARGS = (
    f"--r {ACC_SCENE['r']} --f {ACC_SCENE['f']} --N {ACC_SCENE['N']} "
    f"--L-over-H {ACC_SCENE['L_over_H']} --walls {ACC_WALLS} "
    f"--sample-interval {ACC['frame_interval']} --seed {ACC['seed']}"
)
ACC_RUNS = (
    [("edmd_t_end", v, v == config["edmd"]["t_end"], f"edmd_tend~{v}") for v in ACC["edmd_t_end"]]
    + [("edmd_tc", v, v == config["edmd"]["tc"], f"edmd_tc~{v}") for v in ACC["edmd_tc"]]
    + [
        ("lammps_overlap", v, v == config["lammps"]["overlap"], f"lammps_overlap~{v}")
        for v in ACC["lammps_overlap"]
    ]
    + [
        ("lammps_dt_factor", v, v == config["lammps"]["dt_factor"], f"lammps_dt~{v}")
        for v in ACC["lammps_dt_factor"]
    ]
)
ACC_CG = [("bins", v, f"bins~{v}") for v in ACC["bins"]] + [
    ("kernel_width", v, f"kernel~{v}") for v in ACC["kernel_width"]
]


rule accuracy:
    input:
        f"{ACC_DIR}/error_vs_cost.png",
        f"{ACC_DIR}/recommendations.md",


rule accuracy_scene:
    output:
        f"{ACC_DIR}/scene.json",
    resources:
        **res("scene"),
    shell:
        "{PLUGFLOW} scene --r {ACC_SCENE[r]} --f {ACC_SCENE[f]} --N {ACC_SCENE[N]} "
        "--L-over-H {ACC_SCENE[L_over_H]} --out {output}"


def acc_edmd_params(w):
    t_end = ACC["reference_t_end"] if w.knob == "ref" else ACC["edmd_tc_t_end"]
    tc = ACC["reference_tc"] if w.knob == "ref" else config["edmd"]["tc"]
    if w.knob == "edmd_tend":
        t_end = float(w.value)
    if w.knob == "edmd_tc":
        tc = float(w.value)
    return f"--t-end {t_end} --tc {tc}"


rule accuracy_edmd:
    output:
        traj=f"{ACC_DIR}/{{knob}}~{{value}}/trajectory.h5",
        summary=f"{ACC_DIR}/{{knob}}~{{value}}/run_summary.json",
    wildcard_constraints:
        knob="ref|edmd_tend|edmd_tc",
        value="edmd|[0-9.e+-]+",
    params:
        args=acc_edmd_params,
    resources:
        **res("edmd_run"),
    log:
        f"{ACC_DIR}/logs/{{knob}}~{{value}}.log",
    shell:
        "{PLUGFLOW} edmd make-scene {ACC_EDMD_ARGS} {params.args} "
        "--out {ACC_DIR}/{wildcards.knob}~{wildcards.value}/scene.yaml > {log} 2>&1 && "
        "{PLUGFLOW} edmd run {ACC_DIR}/{wildcards.knob}~{wildcards.value}/scene.yaml "
        "--out {output.traj} --force "
        "--quiet --json > {output.summary}.part 2>> {log} && "
        "mv {output.summary}.part {output.summary}"


def acc_lammps_params(w):
    overlap, dtf = config["lammps"]["overlap"], config["lammps"]["dt_factor"]
    if w.knob == "lammps_overlap":
        overlap = float(w.value)
    else:
        dtf = float(w.value)
    return f"--overlap {overlap} --dt-factor {dtf}"


rule accuracy_lammps:
    input:
        f"{ACC_DIR}/scene.json",
    output:
        traj=f"{ACC_DIR}/{{knob}}~{{value}}/trajectory.dump",
        summary=f"{ACC_DIR}/{{knob}}~{{value}}/run_summary.json",
    wildcard_constraints:
        knob="lammps_overlap|lammps_dt",
        value="[0-9.e+-]+",
    params:
        args=acc_lammps_params,
    resources:
        **res("lammps_run"),
    log:
        f"{ACC_DIR}/logs/{{knob}}~{{value}}.log",
    shell:
        "{PLUGFLOW} lammps run {input} --workdir {ACC_DIR}/{wildcards.knob}~{wildcards.value} "
        "--force {params.args} --v-ref {config[lammps][v_ref]} --t-end {ACC[lammps_t_end]} "
        "--dump-interval {ACC[frame_interval]} --seed {ACC[seed]} > {log} 2>&1"


def acc_traj(w):
    ext = "dump" if w.run.startswith("lammps") else "h5"
    return f"{ACC_DIR}/{w.run}/trajectory.{ext}"


rule accuracy_profiles:
    input:
        acc_traj,
    output:
        f"{ACC_DIR}/{{run}}/profiles_{{cg}}.h5",
    wildcard_constraints:
        cg="default|bins~[0-9]+|kernel~[0-9.e+-]+",
    params:
        args=lambda w: (
            ""
            if w.cg == "default"
            else (
                f"--bins {w.cg.split('~')[1]}"
                if w.cg.startswith("bins")
                else f"--kernel-width {w.cg.split('~')[1]}"
            )
        ),
    resources:
        **res("profiles"),
    log:
        f"{ACC_DIR}/logs/{{run}}_profiles_{{cg}}.log",
    shell:
        "{PLUGFLOW} profiles {input} --out {output} {params.args} --symmetrize > {log} 2>&1"


rule accuracy_hydro:
    input:
        f"{ACC_DIR}/scene.json",
    output:
        f"{ACC_DIR}/hydro_knobs.json",
    params:
        closure=config["closure"],
        gap=config["hydro"]["gap"],
        tol=config["hydro"]["tol"],
        tols=" ".join(str(t) for t in ACC["hydro_tol"]),
        nodes=" ".join(str(m) for m in ACC["hydro_max_nodes"]),
    resources:
        **res("hydro_scene"),
    log:
        f"{ACC_DIR}/logs/hydro_knobs.log",
    shell:
        "{PLUGFLOW} hydro accuracy {input} --out {output} --closure {params.closure} "
        "--gap {params.gap} --tol {params.tol} --tols {params.tols} "
        "--max-nodes {params.nodes} > {log} 2>&1"


rule accuracy_collect:
    input:
        hydro=f"{ACC_DIR}/hydro_knobs.json",
        ref=f"{ACC_DIR}/ref~edmd/profiles_default.h5",
        scene=f"{ACC_DIR}/scene.json",
        runs=[f"{ACC_DIR}/{d}/profiles_default.h5" for _, _, _, d in ACC_RUNS],
        costs=[f"{ACC_DIR}/{d}/run_summary.json" for _, _, _, d in ACC_RUNS],
        cg=[f"{ACC_DIR}/ref~edmd/profiles_{d}.h5" for _, _, d in ACC_CG],
    output:
        json=f"{ACC_DIR}/errors.json",
        png=report(
            f"{ACC_DIR}/error_vs_cost.png",
            caption="../report/accuracy.rst",
            category="Speed against accuracy",
        ),
        md=f"{ACC_DIR}/recommendations.md",
    params:
        runs=" ".join(
            f"--run {k} {v} {int(bool(dflt))} {ACC_DIR}/{d}/profiles_default.h5 "
            f"{ACC_DIR}/{d}/run_summary.json"
            for k, v, dflt, d in ACC_RUNS
        )
        + " "
        + " ".join(
            f"--run {k} {v} 0 {ACC_DIR}/ref~edmd/profiles_{d}.h5 "
            f"{ACC_DIR}/ref~edmd/profiles_{d}.h5"
            for k, v, d in ACC_CG
        ),
    resources:
        **res("default"),
    log:
        f"{ACC_DIR}/logs/collect.log",
    shell:
        "{PLUGFLOW} accuracy --reference {input.ref} --scene {input.scene} {params.runs} "
        "--hydro-rows {input.hydro} "
        "--out-json {output.json} --out-png {output.png} --out-md {output.md} > {log} 2>&1"
