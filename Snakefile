# plugflow: config -> simulations -> profiles -> comparison -> report.
# Rules are thin; the physics lives in the packages (plugflow, hydro, edmd, lammps_inputs, analysis).
import sys

from snakemake.exceptions import WorkflowError
from snakemake.utils import Paramspace, min_version, validate

from plugflow import config as pfconfig
from plugflow.walls import names as wall_names

min_version("9.0")


configfile: "config.yaml"


report: "workflow/report/workflow.rst"


# Named, one-paragraph errors before any job starts; then snakemake's own check fills defaults.
try:
    for _cf in workflow.configfiles:  # duplicate keys, which YAML itself lets by
        pfconfig.read_yaml(_cf)
    pfconfig.validate(config)
except pfconfig.ConfigError as exc:
    raise WorkflowError(str(exc)) from None
validate(config, pfconfig.SCHEMA_PATH)

# where this sweep's results go (a preset names its own folder: workflow/presets/*.yaml)
RESULTS = config["results"].rstrip("/")
paramspace = Paramspace(pfconfig.grid_frame(config), filename_params=None, param_sep="~")
SCENES = list(paramspace.instance_patterns)
SCENE = paramspace.wildcard_pattern  # r~{r}/f~{f}/N~{N}/LH~{LH}/walls~{walls}
# the scenes LAMMPS runs: not between bounce-back walls (it has no such wall), not where a
# listed scene says engines: {lammps: false}
LAMMPS_SCENES = [
    pat for pat, on in zip(SCENES, pfconfig.lammps_runs(config), strict=True) if on
]
ENGINES = config["engines"]
if config.get("preset"):
    _p = config["preset"]
    print(
        f"plugflow: preset {_p.get('name', '?')}: {len(SCENES)} scene(s) into {RESULTS}/"
        + (f", about {_p['expected_cpu_minutes']:g} CPU minutes as measured"
           if "expected_cpu_minutes" in _p else "")
        + (f"; {_p['note']}" if "note" in _p else ""),
        file=sys.stderr,
    )


wildcard_constraints:
    r="[0-9.e+-]+",
    f="[0-9.e+-]+",
    N="[0-9]+",
    LH="[0-9.e+-]+",
    walls="|".join(wall_names(sweep=True)),
    engine="edmd|edmd_plug|lammps",


include: "workflow/rules/common.smk"
include: "workflow/rules/hydro.smk"
include: "workflow/rules/closures.smk"
include: "workflow/rules/edmd.smk"
include: "workflow/rules/lammps.smk"
include: "workflow/rules/analysis.smk"
include: "workflow/rules/accuracy.smk"


onstart:
    # one line before the first job: what the sweep will cost (analysis/plan.py; the table:
    # plugflow plan CONFIG). An estimate must never stop a run, so a failure is only said.
    try:
        from analysis.plan import plan, plan_line

        _cores = workflow._cores or 1
        print(f"plugflow plan: {plan_line(plan(config, cores=_cores))}", file=sys.stderr)
    except Exception as _exc:
        print(f"plugflow plan: no estimate ({_exc})", file=sys.stderr)


# Targets that only collect: never submitted to a cluster.
localrules:
    all,
    accuracy,


rule all:
    input:
        expand(RESULTS + "/{scene}/scene.json", scene=SCENES),
        hydro_targets(),
        md_targets(),
