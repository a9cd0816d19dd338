#!/usr/bin/env bash
# The cluster test: a real single-node SLURM cluster on this machine runs a small sweep through
# the Snakemake executor plugin, and its outputs must equal a local run's bit for bit.
#   ./run.sh slurm-test            (sets up .venv with the [cluster] extra, then runs this)
# Needs root for apt-get (slurm-wlm, munge) the first time; takes about 5 minutes.
# Writes $WORK/slurm_test.json (default WORK=/tmp/plugflow-slurm-test) with the comparison, the
# per-job overhead, the sbatch round trip and the grouping of a 100-scene sweep; exit 1 if the
# outputs differ.
set -euo pipefail
REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
WORK=${WORK:-/tmp/plugflow-slurm-test}
PY=${PYTHON:-python}
SNAKEMAKE=${SNAKEMAKE:-snakemake}
MEASURE="$PY $REPO/tests/slurm/measure.py"
SWEEP="$REPO/tests/slurm/sweep.yaml"

"$PY" -c "import snakemake_executor_plugin_slurm" 2>/dev/null || {
    echo "snakemake-executor-plugin-slurm is missing: pip install -e '.[cluster]'" >&2; exit 1; }

"$REPO/tests/slurm/cluster.sh" install
"$REPO/tests/slurm/cluster.sh" start
trap '"$REPO/tests/slurm/cluster.sh" stop' EXIT

rm -rf "$WORK"
mkdir -p "$WORK/local" "$WORK/slurm" "$WORK/sweep100"
cp "$SWEEP" "$WORK/local/config.yaml"
cp "$SWEEP" "$WORK/slurm/config.yaml"

echo "==> local run (snakemake --cores 2)" >&2
t0=$(date +%s.%N)
"$SNAKEMAKE" -s "$REPO/Snakefile" -d "$WORK/local" --cores 2 -q > "$WORK/local.log" 2>&1 \
    || { tail -30 "$WORK/local.log" >&2; exit 1; }
t_local=$(echo "$(date +%s.%N) - $t0" | bc)

echo "==> SLURM run (--workflow-profile workflow/profiles/slurm)" >&2
# On this test cluster: no accounts and no accounting database (status from squeue, see
# cluster.sh), and a short first status check so that the small sweep is not dominated by it.
t0=$(date +%s.%N)
"$SNAKEMAKE" -s "$REPO/Snakefile" -d "$WORK/slurm" --workflow-profile "$REPO/workflow/profiles/slurm" \
    --jobs 4 --slurm-no-account --slurm-status-command squeue \
    --slurm-init-seconds-before-status-checks 2 > "$WORK/slurm.log" 2>&1 \
    || { tail -40 "$WORK/slurm.log" >&2; exit 1; }
t_slurm=$(echo "$(date +%s.%N) - $t0" | bc)

echo "==> a 100-scene sweep through the profile (dry run)" >&2
cat > "$WORK/sweep100/config.yaml" <<'EOF'
grid:
  r: [0.8, 0.85, 0.9, 0.95, 0.99]
  f: [0.3, 0.4, 0.5, 0.6]
  N: [400, 600, 800, 1000, 1155]
  L_over_H: [1.25]
EOF
"$SNAKEMAKE" -s "$REPO/Snakefile" -d "$WORK/sweep100" --workflow-profile "$REPO/workflow/profiles/slurm" \
    --slurm-no-account -n > "$WORK/sweep100/dryrun.log" 2>&1

set +e
$MEASURE compare "$WORK/local" "$WORK/slurm" > "$WORK/compare.json"
same=$?
set -e
$MEASURE overhead "$WORK/slurm" > "$WORK/overhead.json"
$MEASURE roundtrip 10 > "$WORK/roundtrip.json"
$MEASURE grouping "$WORK/sweep100/dryrun.log" > "$WORK/grouping.json"

"$PY" - "$WORK" "$t_local" "$t_slurm" <<'EOF'
import json, sys
from pathlib import Path
w = Path(sys.argv[1])
out = {"local_wall_s": float(sys.argv[2]), "slurm_wall_s": float(sys.argv[3])}
for k in ("compare", "overhead", "roundtrip", "grouping"):
    out[k] = json.loads((w / f"{k}.json").read_text())
(w / "slurm_test.json").write_text(json.dumps(out, indent=1))
c = out["compare"]
print(f"identical outputs: {c['ok']} ({len(c['identical'])}/{c['files']} files)")
print(f"wall time: local {out['local_wall_s']:.0f} s, through SLURM {out['slurm_wall_s']:.0f} s")
print(f"per SLURM job: sbatch->COMPLETED of `true` {out['roundtrip']['median_s']:.2f} s, "
      f"Snakemake job step {out['overhead']['median_step_overhead_s']:.1f} s (median)")
g = out["grouping"]
print(f"100 scenes: {g['rule_jobs']} rule jobs -> {g['slurm_jobs']} SLURM jobs "
      + ", ".join(f"{k}: {v['slurm_jobs']} jobs of {min(v['sizes'])}-{max(v['sizes'])}"
                  for k, v in g["groups"].items()))
print(f"results: {w / 'slurm_test.json'}")
EOF
exit $same
