# Analysis of every MD engine's runs: profiles, the comparison with hydro, the summary and
# the figures over scenes (engine-agnostic; the closures' tables are in closures.smk).
PROF = config["profiles"]


def md_engines():
    return [e for e in ("edmd", "lammps") if ENGINES[e]]


def compare_files():
    """Every MD run's compare.json: the EDMD on every scene, LAMMPS on its scenes."""
    out = expand(RESULTS + "/{scene}/edmd/compare.json", scene=SCENES) if ENGINES["edmd"] else []
    if ENGINES["lammps"]:
        out += expand(RESULTS + "/{scene}/lammps/compare.json", scene=LAMMPS_SCENES)
    return out


def md_targets():
    out = compare_files()
    if ENGINES["edmd"]:
        out += expand(RESULTS + "/{scene}/edmd/closures.json", scene=SCENES)
        if config["closures"]["fit"]:
            out.append(FIT_TABLE)  # workflow/rules/closures.smk
    if md_engines():
        out.append(RESULTS + "/summary.html")
        if ENGINES["hydro"]:
            out.append(RESULTS + "/md_phase_diagram.png")
    if ENGINES["edmd"] and ENGINES["hydro"] and config["figures"]["md_branches"]:
        out.append(RESULTS + "/md_branches.json")
    out += plug_compare_files()
    return out


def plug_compare_files():
    """compare.json of every scene's second run from a plug (hysteresis.plug_from_r)."""
    return expand(RESULTS + "/{scene}/edmd_plug/compare.json", scene=PLUG_SCENES)


def profile_args():
    if PROF["kernel_width"] is not None:
        a = f"--kernel-width {PROF['kernel_width']}"
    elif PROF["bins"] is not None:
        a = f"--bins {PROF['bins']}"
    else:
        a = ""
    return a + (" --symmetrize" if PROF["symmetrize"] else "")


#: the file each engine's profiles are made from
TRAJECTORY = {"edmd": "trajectory.h5", "edmd_plug": "trajectory.h5", "lammps": LMP_MAIN}


rule profiles:
    wildcard_constraints:
        engine="edmd|edmd_plug" if LMP_INSITU else "edmd|edmd_plug|lammps",
    input:
        lambda w: f"{RESULTS}/{paramspace.wildcard_pattern.format(**w)}/{w.engine}/"
        + TRAJECTORY[w.engine],
    output:
        h5=RESULTS + "/" + SCENE + "/{engine}/profiles.h5",
        snap=report(
            RESULTS + "/" + SCENE + "/{engine}/snapshot.png",
            caption="../report/snapshot.rst",
            category="MD",
            subcategory="Snapshots",
        ),
        map=report(
            RESULTS + "/" + SCENE + "/{engine}/maps.png",
            caption="../report/maps.rst",
            category="MD",
            subcategory="2D maps",
        ),
        kymo=report(
            RESULTS + "/" + SCENE + "/{engine}/kymograph.png",
            caption="../report/kymograph.rst",
            category="MD",
            subcategory="Kymographs",
        ),
    params:
        args=profile_args(),
        # the plug starts melt in their density only: averaged from hysteresis.t_start on
        t_start=lambda w: f"--t-start {HYST['t_start']}" if w.engine == "edmd_plug" else "",
    resources:
        **res("profiles"),
    log:
        RESULTS + "/" + SCENE + "/logs/{engine}_profiles.log",
    benchmark:
        RESULTS + "/" + SCENE + "/benchmarks/{engine}_profiles.tsv"
    shell:
        "{PLUGFLOW} profiles {input} --out {output.h5} {params.args} {params.t_start} "
        "--snapshot {output.snap} --map {output.map} --kymograph {output.kymo} --json "
        "> {log} 2>&1"


if LMP_INSITU:

    rule profiles_insitu:
        input:
            RESULTS + "/" + SCENE + "/lammps/profiles_insitu.txt",
        output:
            h5=RESULTS + "/" + SCENE + "/lammps/profiles.h5",
        params:
            sym="--symmetrize" if PROF["symmetrize"] else "",
        resources:
            **res("profiles"),
        log:
            RESULTS + "/" + SCENE + "/logs/lammps_profiles.log",
        shell:
            "{PLUGFLOW} profiles {input} --out {output.h5} {params.sym} --json > {log} 2>&1"


rule compare:
    input:
        prof=RESULTS + "/" + SCENE + "/{engine}/profiles.h5",
        # engines.hydro: false: no hydro stage, compare.json says what it cannot compare
        hydro=RESULTS + "/" + SCENE + "/hydro.h5" if ENGINES["hydro"] else [],
        scene=RESULTS + "/" + SCENE + "/scene.json",
        run=RESULTS + "/" + SCENE + "/{engine}/run_summary.json",
    output:
        json=RESULTS + "/" + SCENE + "/{engine}/compare.json",
        png=report(
            RESULTS + "/" + SCENE + "/{engine}/overlay.png",
            caption="../report/overlay.rst",
            category="MD",
            subcategory="MD vs hydro",
        ),
    params:
        hydro=lambda w, input: f"--hydro {input.hydro}" if input.hydro else "",
        insitu=lambda w, input: (
            f"--insitu {os.path.dirname(input.prof)}/profiles_insitu.txt"
            if w.engine == "lammps" and not LMP_INSITU
            else ""
        ),
    resources:
        **res("compare"),
    log:
        RESULTS + "/" + SCENE + "/logs/{engine}_compare.log",
    shell:
        "{PLUGFLOW} compare {input.prof} {params.hydro} --scene {input.scene} "
        "--run-summary {input.run} {params.insitu} --out {output.json} --plot {output.png} "
        "> {log} 2>&1"


rule summary:
    input:
        cmp=compare_files(),
        # the fitted closure's rows (in sample) beside the built-in closures'
        fitted=FIT_TABLE if ENGINES["edmd"] and config["closures"]["fit"] else [],
        # accuracy.target: the errors predicted before each run, beside those it reached
        settings=[c.replace("compare.json", "settings.json") for c in compare_files()]
        if TARGET is not None
        else [],
    output:
        html=report(
            RESULTS + "/summary.html",
            caption="../report/summary.rst",
            category="Summary",
        ),
        md=RESULTS + "/comparison.md",
    params:
        fitted=lambda w, input: f"--fitted {input.fitted}" if input.fitted else "",
        settings=lambda w, input: f"--settings {' '.join(input.settings)}" if input.settings else "",
    resources:
        **res("summary"),
    log:
        RESULTS + "/logs/summary.log",
    shell:
        "{PLUGFLOW} summary {input.cmp} --out {output.html} --markdown {output.md} "
        "{params.fitted} {params.settings} > {log} 2>&1"


rule md_figures:
    input:
        cmp=compare_files(),
        border=border_files(),
        branch=branch_files(),
    output:
        phase=report(
            RESULTS + "/md_phase_diagram.png",
            caption="../report/md_phase_diagram.rst",
            category="Summary",
        ),
        branch=report(
            [b.replace(".json", "_with_md.png") for b in branch_files()],
            caption="../report/md_on_branch.rst",
            category="Summary",
        ),
    resources:
        **res("md_figures"),
    log:
        RESULTS + "/logs/md_figures.log",
    shell:
        "{PLUGFLOW} figures {input.cmp} --border {input.border} --branch {input.branch} "
        "--phase-plot {output.phase} --branch-plot-dir {RESULTS}/hydro > {log} 2>&1"


rule md_branches:
    input:
        cmp=expand(RESULTS + "/{scene}/edmd/compare.json", scene=SCENES),
        branches=MD_BRANCHES,
        plug=plug_compare_files(),
    output:
        json=RESULTS + "/md_branches.json",
        png=report(
            RESULTS + "/md_branches.png",
            caption="../report/md_branches.rst",
            category="Studies",
        ),
    params:
        plug=lambda w, input: f"--plug-start {' '.join(input.plug)}" if input.plug else "",
    resources:
        **res("md_branches"),
    log:
        RESULTS + "/logs/md_branches.log",
    shell:
        "{PLUGFLOW} md-branches {input.cmp} --branches {input.branches} {params.plug} "
        "--out {output.json} --plot {output.png} --json > {log} 2>&1"
