# Hydrodynamic stage: per-scene steady states, the phase border, the bifurcation diagrams.
HYDRO = config["hydro"]
BORDER_F = " ".join(str(x) for x in HYDRO["border_f"])
# The phase border and the branches are drawn per channel geometry of the sweep (N, L/H, walls):
# with the rough wall's kinetic conditions R_c depends on eps = sqrt(3)/(4 sqrt(pi)) d/H, which
# each density takes from the channel of N disks (hydro.boundary applies as to the scenes).
GEOMETRY = "N~{N}_LH~{LH}_walls~{walls}"
GEOMETRIES = [
    GEOMETRY.format(N=int(N), LH=LH, walls=w)
    for N, LH, w in dict.fromkeys(
        zip(paramspace.dataframe["N"], paramspace.dataframe["LH"],
            paramspace.dataframe["walls"], strict=True)
    )
]


def border_files():
    return [f"{RESULTS}/hydro/border_{config['closure']}_{g}.json" for g in GEOMETRIES]


def branch_files():
    return expand(
        RESULTS + "/hydro/branch_{closure}_f~{f}_gap~{gap}_{g}.json",
        closure=config["closure"], f=HYDRO["branch_f"], gap=HYDRO["gap"], g=GEOMETRIES,
    )


def hydro_targets():
    if not ENGINES["hydro"]:
        return []
    extra = []
    if config["figures"]["stability"]:
        extra = expand(RESULTS + "/{scene}/stability.json", scene=SCENES)
    return extra + expand(RESULTS + "/{scene}/hydro.h5", scene=SCENES) + border_files() + (
        branch_files()
    )


rule hydro_scene:
    input:
        RESULTS + "/" + SCENE + "/scene.json",
    output:
        h5=RESULTS + "/" + SCENE + "/hydro.h5",
        png=report(
            RESULTS + "/" + SCENE + "/hydro_profiles.png",
            caption="../report/hydro_profiles.rst",
            category="Hydrodynamics",
            subcategory="Profiles",
        ),
    params:
        closure=config["closure"],
        gap=HYDRO["gap"],
        tol=HYDRO["tol"],
        boundary=HYDRO["boundary"],
    resources:
        **res("hydro_scene"),
    log:
        RESULTS + "/" + SCENE + "/logs/hydro.log",
    benchmark:
        RESULTS + "/" + SCENE + "/benchmarks/hydro.tsv"
    shell:
        "{PLUGFLOW} hydro scene {input} --out {output.h5} --plot {output.png} "
        "--closure {params.closure} --gap {params.gap} --tol {params.tol} "
        "--boundary {params.boundary} --variants --json > {log} 2>&1"


rule hydro_stability:
    input:
        RESULTS + "/" + SCENE + "/scene.json",
    output:
        json=RESULTS + "/" + SCENE + "/stability.json",
        png=report(
            RESULTS + "/" + SCENE + "/stability.png",
            caption="../report/stability.rst",
            category="Hydrodynamics",
            subcategory="Linear stability",
        ),
    params:
        closure=config["closure"],
        regularise=config["figures"]["stability_regularise"],
    resources:
        **res("hydro_stability"),
    log:
        RESULTS + "/" + SCENE + "/logs/stability.log",
    benchmark:
        RESULTS + "/" + SCENE + "/benchmarks/stability.tsv"
    shell:
        "{PLUGFLOW} hydro stability --scene {input} --closure {params.closure} "
        "--regularise {params.regularise} --record-refusal --out {output.json} "
        "--plot {output.png} > {log} 2>&1"


rule hydro_border:
    output:
        json=RESULTS + "/hydro/border_{closure}_" + GEOMETRY + ".json",
        png=report(
            RESULTS + "/hydro/phase_diagram_{closure}_" + GEOMETRY + ".png",
            caption="../report/phase_diagram.rst",
            category="Hydrodynamics",
            subcategory="Phase diagram",
        ),
    params:
        f=BORDER_F,
        tol=HYDRO["tol"],
        boundary=HYDRO["boundary"],
    resources:
        **res("hydro_border"),
    log:
        RESULTS + "/hydro/logs/border_{closure}_" + GEOMETRY + ".log",
    benchmark:
        RESULTS + "/hydro/benchmarks/border_{closure}_" + GEOMETRY + ".tsv"
    shell:
        "{PLUGFLOW} hydro border --f {params.f} --closure {wildcards.closure} "
        "--N {wildcards.N} --L-over-H {wildcards.LH} --walls {wildcards.walls} "
        "--boundary {params.boundary} --tol {params.tol} --out {output.json} "
        "--plot {output.png} > {log} 2>&1"


rule hydro_branch:
    output:
        json=RESULTS + "/hydro/branch_{closure}_f~{f}_gap~{gap}_" + GEOMETRY + ".json",
        png=report(
            RESULTS + "/hydro/bifurcation_{closure}_f~{f}_gap~{gap}_" + GEOMETRY + ".png",
            caption="../report/bifurcation.rst",
            category="Hydrodynamics",
            subcategory="Bifurcation diagram",
        ),
    params:
        tol=HYDRO["tol"],
        boundary=HYDRO["boundary"],
    resources:
        **res("hydro_branch"),
    log:
        RESULTS + "/hydro/logs/branch_{closure}_f~{f}_gap~{gap}_" + GEOMETRY + ".log",
    benchmark:
        RESULTS + "/hydro/benchmarks/branch_{closure}_f~{f}_gap~{gap}_" + GEOMETRY + ".tsv"
    shell:
        "{PLUGFLOW} hydro branch --f {wildcards.f} --gap {wildcards.gap} "
        "--closure {wildcards.closure} --N {wildcards.N} --L-over-H {wildcards.LH} "
        "--walls {wildcards.walls} --boundary {params.boundary} --tol {params.tol} "
        "--out {output.json} --plot {output.png} > {log} 2>&1"


# The hydro's w(R) of the MD scenes' one geometry (figures.md_branches, the seed's Fig. 3): a
# branch per closure and wall condition at the scenes' f and eps, read by md_branches.
MD_BRANCHES = [f"{RESULTS}/hydro/md_branch_{c}_{b}.json"
               for c in ("enskog", "gzb") for b in ("no-slip", "kinetic")]


def md_branch_geometry():
    from hydro.branch import md_geometry

    return md_geometry(pfconfig.scenes(config))


rule hydro_md_branch:
    wildcard_constraints:
        closure="enskog|gzb",
        boundary="no-slip|kinetic",
    output:
        RESULTS + "/hydro/md_branch_{closure}_{boundary}.json",
    params:
        # repr: the same floats as each scene.json's hydro numbers
        g=lambda w: {k: repr(float(v)) for k, v in md_branch_geometry().items()},
        tol=HYDRO["tol"],
    resources:
        **res("hydro_md_branch"),
    log:
        RESULTS + "/hydro/logs/md_branch_{closure}_{boundary}.log",
    benchmark:
        RESULTS + "/hydro/benchmarks/md_branch_{closure}_{boundary}.tsv"
    shell:
        "{PLUGFLOW} hydro branch --f {params.g[f]} --eps {params.g[eps]} "
        "--wall-spacing {params.g[spacing]} --boundary {wildcards.boundary} "
        "--closure {wildcards.closure} --R-max {params.g[R_max]} --tol {params.tol} "
        "--out {output} > {log} 2>&1"
