#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Fuzz stage: the libFuzzer targets of tests/fuzz/ (every decoder and every file or stream
# reader: problem and sequence files, node configuration, landmark maps, calibration, MCAP) built as
# CMake targets with clang -fsanitize=fuzzer,address,undefined (preset `fuzz`), each run
# for a bounded time from its regression corpus tests/fuzz/corpus/<target>/ (plus the
# bundled problem files for `problem`), two at a time. New inputs go to build/fuzz/work/,
# never into the repository; a crash leaves build/fuzz/crash-<target>-*: fix the reader,
# then add the input to tests/fuzz/corpus/<target>/ (the release build replays that
# corpus as the ctest tests fuzz_corpus.<target>).
# Each target runs a fixed number of inputs from seed 1 (about 6 s per target here, so a
# slower machine fuzzes as much, only longer), capped at 60 s. libFuzzer's exploration is
# not reproducible run to run (coverage differs by a few per cent), so a new crash can
# still appear: then fix the reader and add the input to the corpus.
# Usage: bash tests/ci.d/50-fuzz.sh [runs multiplier, default 1]
set -euo pipefail
cd "$(dirname "$0")/../.."
mult="${1:-1}"
secs=60
command -v clang++ >/dev/null || { echo "fuzz: clang++ not found (apt-get install clang libclang-rt-14-dev)" >&2; exit 1; }
targets=(nlink benewake dwm1001 dwm1001_shell mavlink coop mcap landmark_map problem sequence node_config calibration)
# Inputs per target: about 6 s of each target's speed on this machine (measured with
# 15 s runs, which found nothing beyond the corpus).
declare -A runs=([nlink]=95000 [benewake]=120000 [dwm1001]=130000 [dwm1001_shell]=170000 [mavlink]=85000
                 [coop]=90000 [mcap]=350000 [landmark_map]=330000 [problem]=15000 [sequence]=5000 [node_config]=120000
                 [calibration]=30000)
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)" --target "${targets[@]/#/fuzz_}"
out=build/fuzz
run_one() {
  local t=$1
  local work="$out/work/$t" log="$out/fuzz_$t.log" extra=()
  mkdir -p "$work"
  [ "$t" = problem ] && extra=(tests/data/problems)
  local n
  n=$(( $(sed -n "s/^$t=//p" <<<"$runs_list") * mult ))
  if ! "$out/tests/fuzz/fuzz_$t" "$work" "tests/fuzz/corpus/$t" "${extra[@]}" -runs="$n" -max_total_time="$secs" -seed=1 \
        -max_len=4096 -timeout=10 -rss_limit_mb=1024 -print_final_stats=1 -artifact_prefix="$out/crash-$t-" \
        >"$log" 2>&1; then
    echo "fuzz_$t: FAILED (log: $log)" >&2
    tail -40 "$log" >&2
    return 1
  fi
  local execs cov
  execs=$(grep -ao 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  cov=$(grep -ao 'cov: [0-9]*' "$log" | tail -1 || true)
  echo "fuzz_$t: ok, $execs executions, $cov"
}
export -f run_one
export out secs mult
export runs_list="$(for t in "${targets[@]}"; do echo "$t=${runs[$t]}"; done)"
# Two at a time (the CI machine has 2 cores).
printf '%s\n' "${targets[@]}" | xargs -P 2 -I{} bash -c 'run_one {}' || { echo "fuzz: a target failed" >&2; exit 1; }
echo "fuzz: ${#targets[@]} targets passed"
