#!/usr/bin/env bash
# The experiment grid as a Slurm job array (one shard per task) and the report as a job that
# runs once every shard has succeeded. See docs/cluster.md.
#
# Submit from the repository root on a login node, after `cargo build --release`:
#
#   scripts/slurm/full_grid.sbatch
#
# Run directly (not through sbatch), the script submits itself twice: the array, then the
# report step with --dependency=afterok on the array. Settings (environment variables):
#
#   SHARDS       array tasks = shards (default 16; the full grid has 18 groups, so at most 18
#                shards get work)
#   EXPERIMENT   experiment file (default experiments/full_grid.yaml)
#   OUT          results folder on storage every node sees (default results/<experiment name>)
#   SEPARATE     1: each shard writes its own folder OUT.shards/<i>, merged by the report step;
#                for shared file systems without file locks (default 0: all shards write OUT)
#   RUNNER       the runner binary (default target/release/runner)
#   AFTER        the report's dependency type (default afterok; afterany reports a grid with
#                failed shards too, listing the missing cells)
#   SBATCH_ARGS  more sbatch options for both jobs, e.g. "--partition=cpu --account=lab"
#
# The #SBATCH lines below are defaults for the array tasks; options given at submission win.
#SBATCH --job-name=minidog-grid
#SBATCH --cpus-per-task=4
#SBATCH --time=24:00:00
# SIGTERM to the runner (exec'd below) 120 s before the time limit: it stops handing out cells,
# exits 143 within its grace period (--grace-s 100 below) and the resubmitted task resumes
# (docs/cluster.md).
#SBATCH --signal=B:TERM@120
#SBATCH --output=slurm-%x-%A_%a.out
set -euo pipefail

step=${MINIDOG_STEP:-submit}

case "$step" in
submit)
  if [ -n "${SLURM_JOB_ID:-}" ]; then
    echo "error: run this script directly to submit it (it calls sbatch itself)" >&2
    exit 2
  fi
  root=$(pwd)
  shards=${SHARDS:-16}
  experiment=$(realpath "${EXPERIMENT:-experiments/full_grid.yaml}")
  runner=$(realpath "${RUNNER:-target/release/runner}")
  [ -x "$runner" ] || { echo "error: no runner at $runner; cargo build --release first" >&2; exit 2; }
  # The results folder defaults to what the runner would choose: results/<name>.
  name=$(sed -n 's/^name:[[:space:]]*\([^[:space:]#]*\).*/\1/p' "$experiment" | head -n 1)
  out=$(realpath -m "${OUT:-results/$name}")
  "$runner" check "$experiment" --out "$out" >/dev/null
  export MINIDOG_EXPERIMENT="$experiment" MINIDOG_OUT="$out" MINIDOG_RUNNER="$runner" \
    MINIDOG_SEPARATE="${SEPARATE:-0}" MINIDOG_SHARDS="$shards"
  # shellcheck disable=SC2086
  array=$(sbatch --parsable --chdir="$root" --array="1-$shards" ${SBATCH_ARGS:-} \
    --export=ALL,MINIDOG_STEP=shard "$0")
  array=${array%%;*}
  # shellcheck disable=SC2086
  report=$(sbatch --parsable --chdir="$root" --dependency="${AFTER:-afterok}:$array" \
    --job-name=minidog-report --cpus-per-task=1 --output="slurm-%x-%j.out" ${SBATCH_ARGS:-} \
    --export=ALL,MINIDOG_STEP=report "$0")
  report=${report%%;*}
  echo "array job $array ($shards shards of $experiment into $out)"
  echo "report job $report (after $array)"
  echo "watch: squeue -j $array,$report"
  ;;
shard)
  if [ "$MINIDOG_SEPARATE" = 1 ]; then
    out="$MINIDOG_OUT.shards/${SLURM_ARRAY_TASK_ID}"
  else
    out="$MINIDOG_OUT"
  fi
  # The shard comes from SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT.
  exec "$MINIDOG_RUNNER" "$MINIDOG_EXPERIMENT" --out "$out" \
    --jobs "${SLURM_CPUS_PER_TASK:-2}" --quiet --grace-s 100
  ;;
report)
  if [ "$MINIDOG_SEPARATE" = 1 ]; then
    inputs=()
    for i in $(seq 1 "$MINIDOG_SHARDS"); do
      [ -d "$MINIDOG_OUT.shards/$i" ] && inputs+=("$MINIDOG_OUT.shards/$i")
    done
  else
    inputs=("$MINIDOG_OUT")
  fi
  # Checks every cell is there, rewrites the summaries and writes the report.
  exec "$MINIDOG_RUNNER" merge "${inputs[@]}" --out "$MINIDOG_OUT"
  ;;
*)
  echo "error: unknown MINIDOG_STEP '$step'" >&2
  exit 2
  ;;
esac
