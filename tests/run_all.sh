#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The whole test suite, as CI runs it: installs the Debian packages, then builds
# and tests the host release (everything), the ASan+UBSan build (library, platform
# and their tests at -O1; sim_host's readers are fuzzed under the same sanitizers in
# tests/ci.d/50-fuzz.sh) and the AArch64 cross build (tests under qemu), then runs
# the extra stages in tests/ci.d/ in order.
# Usage: bash tests/run_all.sh [host-release|asan|aarch64|extras ...]
set -euo pipefail
cd "$(dirname "$0")/.."
stages=("$@")
[ ${#stages[@]} -eq 0 ] && stages=(host-release asan aarch64 extras)
jobs=$(nproc)

bash toolchain/install-deps.sh

t0=$(date +%s)
for s in "${stages[@]}"; do
  ts=$(date +%s)
  case "$s" in
    host-release|asan|aarch64|host-debug)
      echo "=== stage $s: configure, build, test"
      cmake --preset "$s" >/dev/null
      cmake --build --preset "$s" -j "$jobs"
      ctest --preset "$s" -j "$jobs"
      ;;
    extras)
      for f in tests/ci.d/*.sh; do
        [ -e "$f" ] || continue
        echo "=== stage extras: $f"
        bash "$f"
      done
      ;;
    *) echo "unknown stage: $s" >&2; exit 2 ;;
  esac
  echo "=== stage $s done in $(( $(date +%s) - ts )) s"
done
echo "=== all stages passed in $(( $(date +%s) - t0 )) s"
