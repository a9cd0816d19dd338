# LAMMPS soft disks per scene (MODEL.md section 7); profiles and comparison in analysis.smk.
LMP = config["lammps"]
# lammps.output auto: when the EDMD runs the same scenes, it already gives the snapshots, the
# maps and the x-dependence test, so LAMMPS keeps no trajectory; without the EDMD it does.
LMP_INSITU = config["lammps"]["output"] == "profiles" or (
    config["lammps"]["output"] == "auto" and ENGINES["edmd"]
)
if config["lammps"]["output"] == "auto" and ENGINES["lammps"]:
    print(
        "plugflow: lammps.output auto -> "
        + ("in-situ profiles (the EDMD gives snapshots, maps, x-test)" if LMP_INSITU else
           "trajectory (no EDMD in this sweep)"),
        file=sys.stderr,
    )
LMP_MAIN = "profiles_insitu.txt" if LMP_INSITU else "trajectory.dump"
# MPI ranks become SLURM tasks and OpenMP threads cpus per task; with more than one rank the
# `mpi` resource tells the SLURM job step not to wrap the job in `srun -n1`, because
# `plugflow lammps run --ranks` starts its own mpiexec inside the allocation.
LMP_RESOURCES = res("lammps_run") | {"tasks": LMP["ranks"], "cpus_per_task": LMP["threads"]}
if LMP["ranks"] > 1:
    LMP_RESOURCES["mpi"] = "mpiexec"


rule lammps_run:
    input:
        scene=RESULTS + "/" + SCENE + "/scene.json",
        hydro=lambda w: (
            f"{RESULTS}/{paramspace.wildcard_pattern.format(**w)}/hydro.h5"
            if LMP["start"] == "hydro"
            else []
        ),
        settings=run_settings_file("lammps"),
    output:
        # lammps.output: trajectory (dump, for snapshots, maps, the x-dependence test) or
        # profiles (only LAMMPS' in-situ slab averages: no dump written at all)
        traj=RESULTS + "/" + SCENE + "/lammps/" + LMP_MAIN,
        summary=RESULTS + "/" + SCENE + "/lammps/run_summary.json",
        meta=RESULTS + "/" + SCENE + "/lammps/trajectory.dump.meta.json",
    params:
        workdir=lambda w: f"{RESULTS}/{paramspace.wildcard_pattern.format(**w)}/lammps",
        s=LMP,
        nodump="--no-dump" if LMP_INSITU else "",
        profile=lambda w, input: f"--profile {input.hydro}" if LMP["start"] == "hydro" else "",
        settings=lambda w, input: f"--run-settings {input.settings}" if input.settings else "",
    threads: LMP["ranks"] * LMP["threads"]
    # the longest job of a sweep (minutes, against seconds for most others): started first,
    # so that the other jobs fill the remaining cores beside it rather than before it
    priority: 10
    resources:
        **LMP_RESOURCES,
    log:
        RESULTS + "/" + SCENE + "/logs/lammps_run.log",
    benchmark:
        RESULTS + "/" + SCENE + "/benchmarks/lammps_run.tsv"
    shell:
        "{PLUGFLOW} lammps run {input.scene} {params.profile} --workdir {params.workdir} --force "
        "--overlap {params.s[overlap]} --v-ref {params.s[v_ref]} "
        "--dt-factor {params.s[dt_factor]} --t-end {params.s[t_end]} "
        "--dump-interval {params.s[dump_interval]} --walls {params.s[walls]} "
        "--seed {params.s[seed]} --ranks {params.s[ranks]} --threads {params.s[threads]} "
        "{params.nodump} {params.settings} --log {log}.lammps > {log} 2>&1"
