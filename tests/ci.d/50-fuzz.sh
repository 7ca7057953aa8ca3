#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Fuzz stage: the libFuzzer targets of tests/fuzz/ (every decoder and every file or stream
# reader: problem files, node configuration, landmark maps, calibration, MCAP) built as
# CMake targets with clang -fsanitize=fuzzer,address,undefined (preset `fuzz`), each run
# for a bounded time from its regression corpus tests/fuzz/corpus/<target>/ (plus the
# bundled problem files for `problem`), two at a time. New inputs go to build/fuzz/work/,
# never into the repository; a crash leaves build/fuzz/crash-<target>-*: fix the reader,
# then add the input to tests/fuzz/corpus/<target>/ (the release build replays that
# corpus as the ctest tests fuzz_corpus.<target>).
# Usage: bash tests/ci.d/50-fuzz.sh [seconds per target, default 6]
set -euo pipefail
cd "$(dirname "$0")/../.."
secs="${1:-6}"
command -v clang++ >/dev/null || { echo "fuzz: clang++ not found (apt-get install clang libclang-rt-14-dev)" >&2; exit 1; }
targets=(nlink benewake dwm1001 dwm1001_shell mavlink coop mcap landmark_map problem node_config calibration)
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)" --target "${targets[@]/#/fuzz_}"
out=build/fuzz
run_one() {
  local t=$1
  local work="$out/work/$t" log="$out/fuzz_$t.log" extra=()
  mkdir -p "$work"
  [ "$t" = problem ] && extra=(tests/data/problems)
  if ! "$out/tests/fuzz/fuzz_$t" "$work" "tests/fuzz/corpus/$t" "${extra[@]}" -max_total_time="$secs" -seed=1 \
        -max_len=4096 -timeout=10 -rss_limit_mb=1024 -print_final_stats=1 -artifact_prefix="$out/crash-$t-" \
        >"$log" 2>&1; then
    echo "fuzz_$t: FAILED (log: $log)" >&2
    tail -40 "$log" >&2
    return 1
  fi
  local execs cov
  execs=$(grep -ao 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  cov=$(grep -ao 'cov: [0-9]*' "$log" | tail -1 || true)
  echo "fuzz_$t: ok, $execs executions in ${secs}s, $cov"
}
export -f run_one
export out secs
# Two at a time (the CI machine has 2 cores).
printf '%s\n' "${targets[@]}" | xargs -P 2 -I{} bash -c 'run_one {}' || { echo "fuzz: a target failed" >&2; exit 1; }
echo "fuzz: ${#targets[@]} targets passed"
