#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runs a boundloc-sim campaign on a Slurm cluster: a job array of N tasks (task K runs
# `boundloc-sim CAMPAIGN --shard K/N` and writes DIR/CAMPAIGN.part-K-of-N.txt) and a merge
# job that starts when every task succeeded (--dependency=afterok) and writes the report of
# the unsharded run to DIR/report/ (docs/campaigns.md).
# Usage: bash sim_host/slurm/submit_campaign.sh [options] CAMPAIGN [boundloc-sim options...]
#   --partition P   Slurm partition (default: the cluster's default)
#   --time T        time limit of each task and of the merge, Slurm format (default 1:00:00)
#   --shards N      array tasks (default 4)
#   --cpus C        CPUs (and boundloc-sim threads) per task (default 1)
#   --dir D         campaign folder on a file system every node sees (default campaign-CAMPAIGN)
#   --sim PATH      boundloc-sim (default: build/host-release/sim_host/sim/boundloc-sim)
#   --wait          return when the merge job has ended (sbatch --wait)
# e.g. bash sim_host/slurm/submit_campaign.sh --partition cpu --time 2:00:00 --shards 500 \
#        --dir /scratch/$USER/validation validation --flights 40000 --epochs 101
# A failed or pre-empted task K is re-run alone, then the merge (the job scripts are in D):
#   sbatch --array=K D/shard.sbatch && sbatch D/merge.sbatch
# (or wait for it: sbatch --wait --array=K D/shard.sbatch && sbatch --wait D/merge.sbatch).
# The first merge job waits forever on a failed task (DependencyNeverSatisfied): scancel it.
set -euo pipefail
partition="" time_limit="1:00:00" shards=4 cpus=1 dir="" wait=()
sim="$(cd "$(dirname "$0")/../.." && pwd)/build/host-release/sim_host/sim/boundloc-sim"
usage() { sed -n '/^# Usage/,/^# (or wait/p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --partition) partition=$2; shift 2 ;;
    --time) time_limit=$2; shift 2 ;;
    --shards) shards=$2; shift 2 ;;
    --cpus) cpus=$2; shift 2 ;;
    --dir) dir=$2; shift 2 ;;
    --sim) sim=$2; shift 2 ;;
    --wait) wait=(--wait); shift ;;
    -h|--help) usage ;;
    -*) echo "submit_campaign: unknown option $1" >&2; usage ;;
    *) break ;;
  esac
done
[ $# -ge 1 ] || usage
campaign=$1; shift
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "submit_campaign: --shards must be a positive integer" >&2; exit 2; }
[[ "$cpus" =~ ^[1-9][0-9]*$ ]] || { echo "submit_campaign: --cpus must be a positive integer" >&2; exit 2; }
[ -x "$sim" ] || { echo "submit_campaign: $sim is not an executable (build boundloc-sim, or --sim)" >&2; exit 2; }
command -v sbatch >/dev/null || { echo "submit_campaign: sbatch not found (Debian: slurm-client)" >&2; exit 2; }
dir=$(mkdir -p "${dir:-campaign-$campaign}" && cd "${dir:-campaign-$campaign}" && pwd)
sim=$(cd "$(dirname "$sim")" && pwd)/$(basename "$sim")
mkdir -p "$dir/logs"
# The options exactly as given, quoted for the job scripts.
opts=""
for a in "$@"; do opts+=" $(printf '%q' "$a")"; done
common=("--time=$time_limit")
[ -n "$partition" ] && common+=("--partition=$partition")

cat >"$dir/shard.sbatch" <<EOF
#!/bin/sh
#SBATCH --job-name=bl-$campaign
#SBATCH --array=1-$shards
#SBATCH --cpus-per-task=$cpus
#SBATCH --output=$dir/logs/shard-%a.out
# Shard SLURM_ARRAY_TASK_ID of $shards; re-run one alone with: sbatch --array=K $dir/shard.sbatch
exec $(printf '%q' "$sim") $(printf '%q' "$campaign") --shard "\$SLURM_ARRAY_TASK_ID/$shards" --threads $cpus \\
  --no-progress --out $(printf '%q' "$dir")$opts
EOF
cat >"$dir/merge.sbatch" <<EOF
#!/bin/sh
#SBATCH --job-name=bl-$campaign-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=$dir/logs/merge.out
# The report of the unsharded run from the $shards partial files (names any missing shard).
exec $(printf '%q' "$sim") merge --no-progress --out $(printf '%q' "$dir/report") \\
  $(for k in $(seq 1 "$shards"); do printf '%q ' "$dir/$campaign.part-$k-of-$shards.txt"; done)
EOF
array=$(sbatch --parsable "${common[@]}" "$dir/shard.sbatch")
array=${array%%;*}
echo "submit_campaign: array job $array ($shards tasks), logs in $dir/logs"
echo "submit_campaign: re-run a failed task K alone with: sbatch --array=K $dir/shard.sbatch"
merge_id=$(sbatch --parsable "${common[@]}" --dependency="afterok:$array" "${wait[@]}" "$dir/merge.sbatch")
merge_id=${merge_id%%;*}
echo "submit_campaign: merge job $merge_id after the array; report in $dir/report/"
