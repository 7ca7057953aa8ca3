#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Slurm stage (issue 16): a campaign sharded on a real one-node Slurm cluster gives the
# report of the unsharded run. Starts munged, slurmctld and slurmd as root with a key, a
# minimal slurm.conf (proctrack/linuxproc, task/none) and state dirs in a temporary folder;
# runs a small validation campaign as a 4-task job array with a dependent merge job
# (sim_host/slurm/submit_campaign.sh), compares the merged report with the single-process
# run byte for byte (--no-wallclock; the line with the command and wall time excepted);
# then cancels one task of a second submission on purpose, checks that the merge names the
# missing shard, re-runs that task alone (sbatch --array=K) and merges again. The daemons
# are stopped and the folder removed on every exit. Uses the host-release boundloc-sim.
# Prints the wall time of the single-process run (all cores) and of the array with its merge.
# Usage: bash tests/ci.d/55-slurm.sh [CAMPAIGN OPTIONS...] (as root; default the CI campaign,
#   e.g. validation --flights 8 --epochs 101 --no-wallclock to measure a larger one)
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
sim=${BOUNDLOC_SLURM_SIM:-$root/build/host-release/sim_host/sim/boundloc-sim}
[ "$(id -u)" -eq 0 ] || { echo "slurm: must run as root (the daemons run as root here)" >&2; exit 1; }
bash toolchain/install-deps.sh --slurm
if [ ! -x "$sim" ]; then
  cmake --preset host-release >/dev/null
  cmake --build --preset host-release -j "$(nproc)" --target boundloc-sim
fi
# The small version of the validation campaign (docs/campaigns.md).
campaign=(validation --flights 8 --epochs 21 --seed 7 --no-wallclock)
[ $# -gt 0 ] && campaign=("$@")

T=$(mktemp -d /tmp/boundloc-slurm.XXXXXX)
chmod 700 "$T"
pids=()
cleanup() {
  local rc=$?
  set +e
  [ -n "${SLURM_CONF:-}" ] && scancel --full --quiet -u root 2>/dev/null
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null
  done
  if [ $rc -ne 0 ]; then
    for f in "$T"/*.log "$T"/run*/logs/*.out; do [ -f "$f" ] && { echo "--- $f" >&2; tail -20 "$f" >&2; }; done
  fi
  rm -rf "$T"
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# munge: a fresh key, its own socket; --force: root and a folder under /tmp.
dd if=/dev/urandom of="$T/munge.key" bs=1024 count=1 status=none
chmod 400 "$T/munge.key"
munged --force --key-file="$T/munge.key" --socket="$T/munge.socket" --pid-file="$T/munged.pid" \
  --log-file="$T/munged.log" --seed-file="$T/munged.seed"
for _ in $(seq 50); do [ -s "$T/munged.pid" ] && break; sleep 0.1; done
pids+=("$(cat "$T/munged.pid")")

host=$(hostname -s)
port=$(( 20000 + RANDOM % 20000 ))
mkdir -p "$T/state" "$T/spool"
cat >"$T/slurm.conf" <<EOF
ClusterName=boundloc-ci
SlurmctldHost=$host
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$T/munge.socket
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
MinJobAge=600
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=ci Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$T/slurm.conf
slurmctld -c
for _ in $(seq 100); do [ -s "$T/slurmctld.pid" ] && break; sleep 0.1; done
pids+=("$(cat "$T/slurmctld.pid")")
slurmd
for _ in $(seq 100); do [ -s "$T/slurmd.pid" ] && break; sleep 0.1; done
pids+=("$(cat "$T/slurmd.pid")")
for _ in $(seq 150); do
  sinfo -h -N -o '%t' 2>/dev/null | grep -q '^idle' && break
  sleep 0.2
done
sinfo -h -N -o '%t' | grep -q '^idle' || { echo "slurm: the node did not come up" >&2; sinfo -N >&2 || true; exit 1; }
echo "slurm: one-node cluster up ($(sinfo -h -o '%D node, %c CPUs, partition %P'))"

# Every line but the header's (command and wall time) must be equal, and every figure.
same_report() {  # same_report DIR_A DIR_B
  local a b
  for a in "$1"/*; do
    b=$2/$(basename "$a")
    [ -f "$b" ] || { echo "slurm: $b missing" >&2; return 1; }
    if [[ "$a" == *.md ]]; then
      diff <(grep -v 'wall time' "$a") <(grep -v 'wall time' "$b") >&2 || return 1
    else
      cmp "$a" "$b" >&2 || return 1
    fi
  done
  [ "$(ls "$1" | wc -l)" -eq "$(ls "$2" | wc -l)" ]
}

elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b - a }'; }
t0=$(date +%s.%N)
"$sim" "${campaign[@]}" --threads "$(nproc)" --no-progress --out "$T/single" >/dev/null
t1=$(date +%s.%N)
echo "slurm: single process ($(nproc) threads): $(elapsed "$t0" "$t1") s"

# 1. The 4-task array and its merge, waited for.
bash sim_host/slurm/submit_campaign.sh --partition ci --time 10:00 --shards 4 --dir "$T/run1" --sim "$sim" \
  --wait "${campaign[@]}"
t2=$(date +%s.%N)
echo "slurm: 4-task array and merge through Slurm: $(elapsed "$t1" "$t2") s"
same_report "$T/single" "$T/run1/report"
echo "slurm: the merged report equals the single-process one"

# 2. One task cancelled on purpose, the merge refuses naming it, the task re-run alone.
bash sim_host/slurm/submit_campaign.sh --partition ci --time 10:00 --shards 4 --dir "$T/run2" --sim "$sim" \
  "${campaign[@]}" | tee "$T/submit2.txt"
array=$(sed -n 's/.*array job \([0-9]*\).*/\1/p' "$T/submit2.txt")
merge=$(sed -n 's/.*merge job \([0-9]*\).*/\1/p' "$T/submit2.txt")
scancel "${array}_3"
for _ in $(seq 600); do
  [ -z "$(squeue -h -j "$array" -o '%i' 2>/dev/null)" ] && break
  sleep 0.2
done
[ -z "$(squeue -h -j "$array" -o '%i')" ] || { echo "slurm: the array did not finish" >&2; exit 1; }
if [ -f "$T/run2/${campaign[0]}.part-3-of-4.txt" ]; then  # it ran before the cancel reached it
  echo "slurm: task 3 had finished before its cancel; its partial file removed instead"
  rm "$T/run2/${campaign[0]}.part-3-of-4.txt"
fi
state=$(squeue -h -j "$merge" -o '%T %r' || true)
echo "slurm: after the cancelled task the merge job is: ${state:-gone}"
[ ! -d "$T/run2/report" ] || { echo "slurm: the merge ran although a task was cancelled" >&2; exit 1; }
scancel "$merge" 2>/dev/null || true
set +e
"$sim" merge --out "$T/run2/report" "$T"/run2/"${campaign[0]}".part-*-of-4.txt 2>"$T/merge2.txt"
rc=$?
set -e
cat "$T/merge2.txt"
[ $rc -eq 2 ] && grep -q 'missing shard 3 of 4' "$T/merge2.txt" || { echo "slurm: merge should refuse, naming shard 3" >&2; exit 1; }
sbatch --wait --array=3 --partition=ci "$T/run2/shard.sbatch" >/dev/null
sbatch --wait --partition=ci "$T/run2/merge.sbatch" >/dev/null
same_report "$T/single" "$T/run2/report"
echo "slurm: task 3 re-run alone, merged again: equal to the single-process report"
echo "slurm: passed in $(elapsed "$t0" "$(date +%s.%N)") s"
