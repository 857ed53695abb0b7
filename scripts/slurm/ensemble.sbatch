#!/usr/bin/env bash
# The vocabulary ensemble on Slurm in two stages (docs/cluster.md, "Two stages"): a preparation
# job samples K vocabularies and writes the experiment file, a stage-1 array computes the cells
# with no prerequisite (flat cells), a stage-2 array the slope cells once every stage-1 task has
# succeeded, and a report job the report once every stage-2 task has. All tasks share one
# results folder (its locks, docs/cluster.md), so no merge is needed.
#
# Submit from the repository root on a login node, after `cargo build --release`:
#
#   scripts/slurm/ensemble.sbatch [K]
#
# Run directly (not through sbatch), the script submits itself four times: the preparation,
# then the two arrays and the report, each with --dependency on the one before. Settings
# (environment variables):
#
#   ENSEMBLE_COUNT  K, the vocabularies sampled (default 500; the first argument wins)
#   SEED            the sampler's seed (default 1, the pre-registered one)
#   INCLUDE_PAPER   1: the paper's V1-V6 first, as experiments/ensemble.yaml has them (default 1;
#                   0 samples K vocabularies only)
#   TEMPLATE        the experiment file whose settings the ensemble takes (default
#                   experiments/ensemble.yaml); its grid.vocabularies must be `all`
#   DIR             folder for the generated files, on storage every node sees (default
#                   results/<name>_<K>.input): ensemble_vocabularies.yaml and <name>_<K>.yaml,
#                   the template with name: <name>_<K> and vocabularies: ensemble_vocabularies.yaml
#   OUT             results folder, on storage every node sees (default results/<name>_<K>)
#   SHARDS          array tasks of each stage (default 64); SHARDS1, SHARDS2 set them apart
#   RUNNER          the runner binary (default target/release/runner)
#   AFTER           the dependency type between the steps (default afterok)
#   SBATCH_ARGS     more sbatch options for every job, e.g. "--partition=cpu --account=lab"
#
# The #SBATCH lines below are defaults for the array tasks; options given at submission win.
#SBATCH --job-name=minidog-ensemble
#SBATCH --cpus-per-task=4
#SBATCH --time=24:00:00
# SIGTERM to the runner (exec'd below) 120 s before the time limit: it stops handing out cells,
# exits 143 within its grace period (--grace-s 100 below) and the resubmitted task resumes
# (docs/cluster.md).
#SBATCH --signal=B:TERM@120
#SBATCH --output=slurm-%x-%A_%a.out
set -euo pipefail

step=${MINIDOG_STEP:-submit}

# The value of a top-level `key:` of a YAML file (first match, comment and quotes removed).
yaml_value() {
  sed -n "s/^$1:[[:space:]]*\\([^#]*\\).*/\\1/p" "$2" | head -n 1 | sed 's/[[:space:]]*$//; s/^["'\'']//; s/["'\'']$//'
}

case "$step" in
submit)
  if [ -n "${SLURM_JOB_ID:-}" ]; then
    echo "error: run this script directly to submit it (it calls sbatch itself)" >&2
    exit 2
  fi
  root=$(pwd)
  count=${1:-${ENSEMBLE_COUNT:-500}}
  case "$count" in
  '' | *[!0-9]* | 0) echo "error: K must be a whole number from 1 (got '$count')" >&2; exit 2 ;;
  esac
  template=$(realpath "${TEMPLATE:-experiments/ensemble.yaml}")
  runner=$(realpath "${RUNNER:-target/release/runner}")
  [ -x "$runner" ] || { echo "error: no runner at $runner; cargo build --release first" >&2; exit 2; }
  [ -f "$template" ] || { echo "error: no experiment file $template" >&2; exit 2; }
  if ! grep -Eq '^[[:space:]]+vocabularies:[[:space:]]*all([[:space:]]|#|$)' "$template"; then
    echo "error: $template: grid.vocabularies must be 'all' (the ensemble is every sampled" >&2
    echo "       vocabulary)" >&2
    exit 2
  fi
  name="$(yaml_value name "$template")_$count"
  dir=$(realpath -m "${DIR:-results/$name.input}")
  out=$(realpath -m "${OUT:-results/$name}")
  shards1=${SHARDS1:-${SHARDS:-64}}
  shards2=${SHARDS2:-${SHARDS:-64}}
  after=${AFTER:-afterok}
  export MINIDOG_TEMPLATE="$template" MINIDOG_COUNT="$count" MINIDOG_SEED="${SEED:-1}" \
    MINIDOG_INCLUDE_PAPER="${INCLUDE_PAPER:-1}" MINIDOG_NAME="$name" MINIDOG_DIR="$dir" \
    MINIDOG_EXPERIMENT="$dir/$name.yaml" MINIDOG_OUT="$out" MINIDOG_RUNNER="$runner" \
    MINIDOG_SHARDS1="$shards1" MINIDOG_SHARDS2="$shards2"
  submit() { # dependency, sbatch options... ; prints the job id
    local dep=$1
    shift
    local id
    # shellcheck disable=SC2086
    id=$(sbatch --parsable --chdir="$root" ${dep:+--dependency=$dep} "$@" ${SBATCH_ARGS:-} "$0")
    echo "${id%%;*}"
  }
  prepare=$(submit "" --job-name=minidog-ensemble-prepare --cpus-per-task=1 \
    --output="slurm-%x-%j.out" --export=ALL,MINIDOG_STEP=prepare)
  stage1=$(submit "$after:$prepare" --array="1-$shards1" --job-name=minidog-ensemble-stage1 \
    --export=ALL,MINIDOG_STEP=stage,MINIDOG_STAGE=1)
  stage2=$(submit "$after:$stage1" --array="1-$shards2" --job-name=minidog-ensemble-stage2 \
    --export=ALL,MINIDOG_STEP=stage,MINIDOG_STAGE=2)
  report=$(submit "$after:$stage2" --job-name=minidog-ensemble-report --cpus-per-task=1 \
    --output="slurm-%x-%j.out" --export=ALL,MINIDOG_STEP=report)
  echo "prepare job $prepare (K=$count vocabularies into $dir/$name.yaml)"
  echo "stage 1 job $stage1 ($shards1 shards, after $prepare)"
  echo "stage 2 job $stage2 ($shards2 shards, after $stage1)"
  echo "report job $report (after $stage2; results in $out)"
  echo "watch: squeue -j $prepare,$stage1,$stage2,$report"
  ;;
prepare)
  mkdir -p "$MINIDOG_DIR"
  vocabularies="$MINIDOG_DIR/ensemble_vocabularies.yaml"
  paper=()
  [ "$MINIDOG_INCLUDE_PAPER" = 1 ] && paper=(--include-paper)
  # --force: a resubmission writes the same bytes (the same K, seed and grammar).
  "$MINIDOG_RUNNER" ensemble sample --count "$MINIDOG_COUNT" --seed "$MINIDOG_SEED" \
    "${paper[@]}" --out "$vocabularies" --force
  # The template with its name suffixed, its vocabularies (a file name or an inline list, which
  # may span lines) replaced by the file beside it, and its other included files (gait:,
  # mjcf:) made absolute, since they were relative to the template.
  tdir=$(dirname "$MINIDOG_TEMPLATE")
  tmp="$MINIDOG_EXPERIMENT.tmp.$$"
  awk -v name="$MINIDOG_NAME" -v tdir="$tdir" -v from="$MINIDOG_TEMPLATE" -v k="$MINIDOG_COUNT" '
    BEGIN {
      print "# Written by scripts/slurm/ensemble.sbatch from " from " for K=" k " vocabularies"
      print "# (ensemble_vocabularies.yaml beside it); the template follows."
    }
    skipping && (/^[[:space:]]/ || /^-/ || /^#/ || /^$/) { next }
    { skipping = 0 }
    /^name:/ { print "name: " name; next }
    /^vocabularies:/ { print "vocabularies: ensemble_vocabularies.yaml"; skipping = 1; next }
    /^(gait|mjcf):/ {
      key = $0; sub(/:.*/, "", key)
      value = $0; sub(/^[a-z]+:[[:space:]]*/, "", value); sub(/[[:space:]]+#.*$/, "", value)
      gsub(/^["'\'']|["'\'']$/, "", value)
      if (value !~ /^\//) value = tdir "/" value
      print key ": \"" value "\""
      next
    }
    { print }
  ' "$MINIDOG_TEMPLATE" >"$tmp"
  mv "$tmp" "$MINIDOG_EXPERIMENT"
  echo "wrote $vocabularies and $MINIDOG_EXPERIMENT"
  # Validates the file and its models, prints the estimate (and one for as many one-core shards
  # as the arrays have tasks); runs nothing.
  "$MINIDOG_RUNNER" check "$MINIDOG_EXPERIMENT" --out "$MINIDOG_OUT" \
    --cores "$MINIDOG_SHARDS1,$MINIDOG_SHARDS2"
  ;;
stage)
  # The shard comes from SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT; stage 2 reads the flat
  # cells stage 1 stored in the same folder.
  exec "$MINIDOG_RUNNER" "$MINIDOG_EXPERIMENT" --stage "$MINIDOG_STAGE" --out "$MINIDOG_OUT" \
    --jobs "${SLURM_CPUS_PER_TASK:-2}" --quiet --grace-s 100
  ;;
report)
  exec "$MINIDOG_RUNNER" report "$MINIDOG_OUT"
  ;;
*)
  echo "error: unknown MINIDOG_STEP '$step'" >&2
  exit 2
  ;;
esac
