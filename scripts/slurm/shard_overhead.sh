#!/usr/bin/env bash
# What sharding costs in simulation (docs/cluster.md, "What sharding costs"): runs an experiment
# once on this machine, then as N shards in whole groups (the default) and in two stages
# (--stage 1, then --stage 2), every shard one after the other into one folder per run, and
# prints the mj_step calls simulated summed over the shards (each run's timings/run*.json,
# `simulated_steps`) against the single run's, with the costliest shard's. Checks that every
# sharded folder's cells and summaries equal the single run's byte for byte.
#
#   scripts/slurm/shard_overhead.sh [EXPERIMENT [N ...]]
#
# Defaults: experiments/ensemble_smoke.yaml, N = 2 3 4. RUNNER (default target/release/runner)
# and JOBS (threads per run, default 2) are read from the environment.
set -euo pipefail
cd "$(dirname "$0")/../.."
runner=$(realpath "${RUNNER:-target/release/runner}")
jobs=${JOBS:-2}
exp=${1:-experiments/ensemble_smoke.yaml}
shift || true
counts=("$@")
[ ${#counts[@]} -gt 0 ] || counts=(2 3 4)
tmp=$(mktemp -d /tmp/minidog-overhead.XXXXXX)
trap 'rm -rf "$tmp"' EXIT

# simulated_steps of each timings/run*.json of a folder, one a line.
steps_of() { cat "$1"/timings/run*.json | tr -d ' \n' | grep -o '"simulated_steps":[0-9]*' | cut -d: -f2; }
sum() { awk '{ s += $1 } END { print s + 0 }'; }
max() { awk '$1 > m { m = $1 } END { print m + 0 }'; }
same() { # folder: its cells and summaries equal the single run's
  diff -r "$tmp/single/cells" "$1/cells" >/dev/null &&
    cmp -s "$tmp/single/summary.json" "$1/summary.json" &&
    cmp -s "$tmp/single/summary.csv" "$1/summary.csv" && echo yes || echo NO
}

"$runner" "$exp" --quiet --jobs "$jobs" --out "$tmp/single" >/dev/null
single=$(steps_of "$tmp/single" | sum)
printf '| %-12s | %6s | %14s | %8s | %17s | %9s |\n' mode shards "steps, all" "/ single" \
  "costliest shard" identical
printf '| %-12s | %6s | %14s | %8s | %17s | %9s |\n' ------------ ------ -------------- \
  -------- ----------------- ---------
printf '| %-12s | %6s | %14s | %8s | %17s | %9s |\n' "one machine" 1 "$single" 1.000 "$single" -
for n in "${counts[@]}"; do
  out="$tmp/groups_$n"
  for i in $(seq 1 "$n"); do
    "$runner" "$exp" --quiet --jobs "$jobs" --shard "$i/$n" --out "$out" >/dev/null
  done
  total=$(steps_of "$out" | sum)
  printf '| %-12s | %6s | %14s | %8.3f | %17s | %9s |\n' "whole groups" "$n" "$total" \
    "$(echo "$total $single" | awk '{ print $1 / $2 }')" "$(steps_of "$out" | max)" "$(same "$out")"
  out="$tmp/stages_$n"
  for stage in 1 2; do
    for i in $(seq 1 "$n"); do
      "$runner" "$exp" --quiet --jobs "$jobs" --shard "$i/$n" --stage "$stage" --out "$out" >/dev/null
    done
  done
  total=$(steps_of "$out" | sum)
  # The two-stage critical path: stage 1's costliest shard, then stage 2's.
  crit=$(($(cat "$out"/timings/run_stage_1_*.json | tr -d ' \n' | grep -o '"simulated_steps":[0-9]*' |
    cut -d: -f2 | max) + $(cat "$out"/timings/run_stage_2_*.json | tr -d ' \n' |
    grep -o '"simulated_steps":[0-9]*' | cut -d: -f2 | max)))
  printf '| %-12s | %6s | %14s | %8.3f | %17s | %9s |\n' "two stages" "$n" "$total" \
    "$(echo "$total $single" | awk '{ print $1 / $2 }')" "$crit" "$(same "$out")"
done
echo "(costliest shard, two stages: stage 1's plus stage 2's; shards without cells simulate nothing)"
