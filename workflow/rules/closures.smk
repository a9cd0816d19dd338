# The closure fitted to the EDMD's local measurements, and its tables. The fit is analysis
# (closure_fit); every hydro solve with the fitted closure is a hydro job (closure-states per
# scene, the phase borders per closure); closure_table then only reads their files.
from analysis.closure_fit import BORDER_F

FIT = RESULTS + "/closures/fitted.json"
FIT_TABLE = RESULTS + "/closures/fitted_table.json"
#: the closures of the tables: the built-in ones beside the fit
CLOSURE_SPECS = {"enskog": "enskog", "gzb": "gzb", "fitted": "fitted:" + FIT}
#: densities of the phase borders drawn
CLOSURE_BORDER_F = " ".join(str(f) for f in BORDER_F)


rule closure_fit:
    input:
        meas=expand(RESULTS + "/{scene}/edmd/closures.json", scene=SCENES),
        box=RESULTS + "/closures/box.json",
    output:
        json=FIT,
        png=report(
            RESULTS + "/closures/fitted.png",
            caption="../report/closure_fit.rst",
            category="Closures",
        ),
    resources:
        **res("closure_fit"),
    log:
        RESULTS + "/closures/logs/fit.log",
    shell:
        "{PLUGFLOW} closure-fit {input.meas} --box-file {input.box} --out {output.json} "
        "--plot {output.png} --json > {log} 2>&1"


rule hydro_closure_states:
    input:
        scene=RESULTS + "/" + SCENE + "/scene.json",
        fitted=FIT,
    output:
        RESULTS + "/" + SCENE + "/closure_states.h5",
    params:
        closures=" ".join(CLOSURE_SPECS.values()),
        tol=HYDRO["tol"],
    resources:
        **res("hydro_closure_states"),
    log:
        RESULTS + "/" + SCENE + "/logs/closure_states.log",
    benchmark:
        RESULTS + "/" + SCENE + "/benchmarks/closure_states.tsv"
    shell:
        "{PLUGFLOW} hydro closure-states {input.scene} --closure {params.closures} "
        "--tol {params.tol} --out {output} --json > {log} 2>&1"


rule hydro_closure_border:
    wildcard_constraints:
        closure="|".join(CLOSURE_SPECS),
    input:
        lambda w: FIT if w.closure == "fitted" else [],
    output:
        RESULTS + "/closures/border_{closure}.json",
    params:
        spec=lambda w: CLOSURE_SPECS[w.closure],
        f=CLOSURE_BORDER_F,
        tol=HYDRO["tol"],
    resources:
        **res("hydro_closure_border"),
    log:
        RESULTS + "/closures/logs/border_{closure}.log",
    benchmark:
        RESULTS + "/closures/benchmarks/border_{closure}.tsv"
    shell:
        "{PLUGFLOW} hydro border --f {params.f} --closure {params.spec} --tol {params.tol} "
        "--out {output} > {log} 2>&1"


rule closure_table:
    input:
        fitted=FIT,
        cmp=expand(RESULTS + "/{scene}/edmd/compare.json", scene=SCENES),
        states=expand(RESULTS + "/{scene}/closure_states.h5", scene=SCENES),
        prof=expand(RESULTS + "/{scene}/edmd/profiles.h5", scene=SCENES),
        borders=expand(RESULTS + "/closures/border_{closure}.json", closure=CLOSURE_SPECS),
    output:
        json=FIT_TABLE,
        md=RESULTS + "/closures/fitted.md",
        html=report(
            RESULTS + "/closures/fitted.html",
            caption="../report/closure_table.rst",
            category="Closures",
        ),
        phase=report(
            RESULTS + "/closures/phase_borders.png",
            caption="../report/closure_borders.rst",
            category="Closures",
        ),
    resources:
        **res("closure_table"),
    log:
        RESULTS + "/closures/logs/table.log",
    shell:
        "{PLUGFLOW} closure-table {input.fitted} --compare {input.cmp} --states {input.states} "
        "--profiles {input.prof} --borders {input.borders} --out {output.json} "
        "--table {output.md} --html {output.html} --phase-plot {output.phase} --json "
        "> {log} 2>&1"
