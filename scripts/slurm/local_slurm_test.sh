#!/usr/bin/env bash
# A test against a real Slurm on this machine: installs Debian's slurm-wlm and munge (if
# missing), writes a one-node cluster on 127.0.0.1 in a temporary folder, starts munged,
# slurmctld and slurmd, submits scripts/slurm/full_grid.sbatch over experiments/smoke.yaml (one
# array with shards into one folder, one with shards into separate folders merged by the report
# job), waits, and compares both results byte for byte with a single-machine run. Then submits
# scripts/slurm/ensemble.sbatch for a tiny ensemble (K=4 sampled vocabularies, no paper ones,
# with the settings of experiments/ensemble_smoke.yaml: preparation, a 2-task stage-1 array, a
# 3-task stage-2 array, the report) and compares its cells and table2 with a single-machine run
# of experiments/ensemble_smoke.yaml (`runner compare`, every bit of every result). Stops the
# daemons and removes the folder however it ends; removes the packages it installed unless
# KEEP_PACKAGES=1. Needs root (or sudo without a password) for apt-get and the daemons.
#
#   scripts/slurm/local_slurm_test.sh        # from the repository root; see docs/cluster.md
set -euo pipefail
cd "$(dirname "$0")/../.."
t0=$(date +%s)
say() { echo "== [$(($(date +%s) - t0)) s] $*"; }

if [ "$(id -u)" = 0 ]; then
  SUDO=()
elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
  SUDO=(sudo -n)
else
  echo "error: this test needs root or password-less sudo (to install slurm-wlm and munge and" >&2
  echo "       to run slurmd); you are $(id -un) without either" >&2
  exit 2
fi

installed=()
missing=()
for pkg in slurm-wlm munge; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
done
before=$(mktemp)
dpkg-query -W -f='${Package}\n' | sort >"$before"
if [ ${#missing[@]} -gt 0 ]; then
  say "installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  "${SUDO[@]}" apt-get update -qq
  "${SUDO[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  mapfile -t installed < <(dpkg-query -W -f='${Package}\n' | sort | comm -13 "$before" -)
fi
rm -f "$before"

say "building the runner (release)"
cargo build --release --quiet
runner=$(pwd)/target/release/runner

tmp=$(mktemp -d /tmp/minidog-slurm.XXXXXX)
chmod 755 "$tmp"
pids=()
cleanup() {
  local rc=$?
  set +e
  if [ -f "$tmp/slurm.conf" ] && [ -n "${SLURM_CONF:-}" ]; then
    scancel --quiet --user="$(id -un)" 2>/dev/null
  fi
  # Our daemons only, by the ids we started them with; newest first.
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    kill "${pids[i]}" 2>/dev/null
  done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null
  done
  if [ "$rc" != 0 ] && [ -d "$tmp" ]; then
    for log in "$tmp"/*.log "$tmp"/*.out "$tmp"/work/slurm-*.out; do
      [ -f "$log" ] && { echo "--- $log"; tail -n 20 "$log"; }
    done
  fi
  rm -rf "$tmp"
  if [ ${#installed[@]} -gt 0 ] && [ "${KEEP_PACKAGES:-0}" != 1 ]; then
    say "removing the packages this test installed (${#installed[@]})"
    "${SUDO[@]}" apt-get purge -y -qq "${installed[@]}" >/dev/null 2>&1
  fi
  say "done, exit $rc"
  exit "$rc"
}
trap cleanup EXIT INT TERM

# Ports above the usual ones, so a real cluster's daemons (6817, 6818) are not disturbed.
port=$((20000 + RANDOM % 20000))
mkdir -p "$tmp"/{munge,state,spool,work}
chmod 700 "$tmp/munge"
head -c 1024 /dev/urandom >"$tmp/munge/munge.key"
chmod 400 "$tmp/munge/munge.key"
socket="$tmp/munge/munge.socket"
cpus=$(nproc)
user=$(id -un)
cat >"$tmp/slurm.conf" <<CONF
ClusterName=minidog-test
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
CommunicationParameters=NoInAddrAny,NoCtldInAddrAny
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
SlurmUser=$user
SlurmdUser=root
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
SchedulerParameters=kill_invalid_depend
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
MinJobAge=600
NodeName=localhost NodeAddr=127.0.0.1 NodeHostname=localhost CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$tmp/slurm.conf"

say "starting munged, slurmctld, slurmd (127.0.0.1:$port, $((port + 1)))"
"${SUDO[@]}" munged --foreground --force --key-file="$tmp/munge/munge.key" --socket="$socket" \
  --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/munged.log" \
  --seed-file="$tmp/munge/munge.seed" >"$tmp/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$socket" ] && break; sleep 0.1; done
munge --socket="$socket" -n | unmunge --socket="$socket" >/dev/null
"${SUDO[@]}" env SLURM_CONF="$SLURM_CONF" slurmctld -D -i -f "$SLURM_CONF" >"$tmp/slurmctld.out" 2>&1 &
pids+=($!)
"${SUDO[@]}" env SLURM_CONF="$SLURM_CONF" slurmd -D -N localhost -f "$SLURM_CONF" >"$tmp/slurmd.out" 2>&1 &
pids+=($!)
for i in $(seq 120); do
  state=$(sinfo -h -n localhost -o %T 2>/dev/null || true)
  [ "$state" = idle ] && break
  [ "$i" = 120 ] && { echo "error: the node did not come up (state '$state')" >&2; exit 1; }
  sleep 0.5
done
say "node localhost is idle"
# Every daemon listens on the loopback address only.
if command -v ss >/dev/null 2>&1; then
  if ss -ltnp | grep -E '"(slurmctld|slurmd)"' | awk '{print $4}' | grep -v '^127\.0\.0\.1:'; then
    echo "error: a Slurm daemon listens beyond 127.0.0.1" >&2
    exit 1
  fi
fi

# Waits for a job to leave the queue; fails unless it completed.
wait_job() {
  local id=$1 waited=0
  while squeue -h -j "$id" 2>/dev/null | grep -q .; do
    sleep 1
    waited=$((waited + 1))
    [ "$waited" -lt 600 ] || { echo "error: job $id still queued after 600 s" >&2; return 1; }
  done
  local state
  state=$(scontrol show job "$id" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -n 1)
  [ "$state" = COMPLETED ] || { echo "error: job $id ended $state" >&2; return 1; }
}

smoke=$(pwd)/experiments/smoke.yaml
run_array() { # name SEPARATE
  local out="$tmp/work/$1"
  local ids
  ids=$(cd "$tmp/work" && EXPERIMENT="$smoke" RUNNER="$runner" OUT="$out" SHARDS=2 SEPARATE=$2 \
    SBATCH_ARGS="--cpus-per-task=1 --time=10" "$OLDPWD/scripts/slurm/full_grid.sbatch")
  echo "$ids"
  local array report
  array=$(echo "$ids" | sed -n 's/^array job \([0-9]*\).*/\1/p')
  report=$(echo "$ids" | sed -n 's/^report job \([0-9]*\).*/\1/p')
  wait_job "$report"
  for task in 1 2; do wait_job "${array}_$task"; done
}
say "array over the smoke grid, shards into one folder"
run_array shared 0
say "array over the smoke grid, shards into separate folders, merged by the report job"
run_array separate 1

say "single-machine run"
"$runner" "$smoke" --quiet --out "$tmp/work/single" >/dev/null
for out in shared separate; do
  # timings/ holds what each run cost (wall seconds, steps simulated after sharing): not results.
  diff -r -x '.lock*' -x timings "$tmp/work/single" "$tmp/work/$out"
  say "$out: identical to the single-machine run"
done
cat "$tmp"/work/slurm-minidog-report-*.out

say "ensemble in two stages (ensemble.sbatch, K=4, stage 1: 2 shards, stage 2: 3 shards)"
repo=$(pwd)
ids=$(cd "$tmp/work" && TEMPLATE="$repo/experiments/ensemble_smoke.yaml" RUNNER="$runner" \
  ENSEMBLE_COUNT=4 INCLUDE_PAPER=0 DIR="$tmp/work/ensemble_input" OUT="$tmp/work/ensemble" \
  SHARDS1=2 SHARDS2=3 SBATCH_ARGS="--cpus-per-task=1 --time=10" \
  "$repo/scripts/slurm/ensemble.sbatch")
echo "$ids"
job() { echo "$ids" | sed -n "s/^$1 job \([0-9]*\).*/\1/p"; }
wait_job "$(job report)"
wait_job "$(job prepare)"
for task in 1 2; do wait_job "$(job 'stage 1')_$task"; done
for task in 1 2 3; do wait_job "$(job 'stage 2')_$task"; done
cat "$tmp"/work/slurm-minidog-ensemble-prepare-*.out
grep -h "cells ok" "$tmp"/work/slurm-minidog-ensemble-stage*.out
say "single-machine run of experiments/ensemble_smoke.yaml"
"$runner" experiments/ensemble_smoke.yaml --quiet --out "$tmp/work/ensemble_single"
# The Slurm run's experiment is named ensemble_smoke_4 (ensemble.sbatch suffixes K), which its
# records, config hash and table2 carry; everything else must be the same. `runner compare`
# compares every bit of every result, and table2 when the reference has it: give it the cells.
single="$tmp/work/ensemble_single"
mkdir "$tmp/work/ensemble_cells"
cp -r "$single/experiment.json" "$single/cells" "$tmp/work/ensemble_cells/"
"$runner" compare "$tmp/work/ensemble_cells" "$tmp/work/ensemble"
# Byte for byte, apart from the name and the hash.
diff <(ls "$single/cells") <(ls "$tmp/work/ensemble/cells")
norm() { sed -e 's/^  "experiment": .*/  "experiment": X,/' -e 's/^  "config_hash": .*/  "config_hash": X,/' "$1"; }
for f in "$single"/cells/*.json; do
  cmp <(norm "$f") <(norm "$tmp/work/ensemble/cells/${f##*/}")
done
say "ensemble: $(ls "$single/cells" | wc -l) cells identical to the single-machine run (byte for byte but the name and hash)"
say "PASS"
