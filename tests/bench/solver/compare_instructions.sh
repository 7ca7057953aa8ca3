#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Instructions per solve (callgrind, deterministic) of two builds on bench_solver's scenarios:
#   bash tests/bench/solver/compare_instructions.sh REF_BUILD NEW_BUILD [N=16] [EPS...=0.03 0.06]
# REF_BUILD, NEW_BUILD: build directories holding tests/bench/solver/solve_once (e.g. a
# worktree of the reference commit's build/host-release and this tree's). Counts only
# boundloc::Solver::solve* over the first N problems of each scenario's seeded set.
set -euo pipefail
if [[ $# -lt 2 ]]; then
  echo "usage: $0 REF_BUILD NEW_BUILD [N] [EPS...]" >&2
  exit 2
fi
ref=$1 new=$2 n=${3:-16}
shift $(($# < 3 ? $# : 3))
eps_list=("$@")
[[ ${#eps_list[@]} -gt 0 ]] || eps_list=(0.03 0.06)
for b in "$ref" "$new"; do
  [[ -x $b/tests/bench/solver/solve_once ]] || { echo "no $b/tests/bench/solver/solve_once" >&2; exit 2; }
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
count() {  # build sc eps -> instructions per solve
  valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.out" --toggle-collect='boundloc::Solver::solve*' \
    "$1/tests/bench/solver/solve_once" "$2" "$3" x "$n" >/dev/null 2>"$tmp/vg.log"
  sed -n 's/^==[0-9]*== Collected : \([0-9]*\)/\1/p' "$tmp/vg.log" | awk -v n="$n" '{printf "%.0f", $1 / n}'
}
printf '%-4s %-5s %14s %14s %7s\n' sc eps ref_instr new_instr ratio
for eps in "${eps_list[@]}"; do
  for sc in 0 1 2 3; do
    r=$(count "$ref" "$sc" "$eps")
    m=$(count "$new" "$sc" "$eps")
    awk -v sc="$sc" -v e="$eps" -v r="$r" -v m="$m" 'BEGIN { printf "%-4s %-5s %14.0f %14.0f %6.2fx\n", sc, e, r, m, r / m }'
  done
done
