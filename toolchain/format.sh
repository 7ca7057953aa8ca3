#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Formats the C++ sources with clang-format 14 and .clang-format.
# Usage: bash toolchain/format.sh           rewrites the files in place
#        bash toolchain/format.sh --check   lists the files that differ, exit 1 if any
set -euo pipefail
cd "$(dirname "$0")/.."
cf=$(command -v clang-format-14 || command -v clang-format || true)
[ -n "$cf" ] || { echo "format: clang-format not found (apt-get install clang-format-14)" >&2; exit 2; }
mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h' | grep -v '^tests/data/')
if [ "${1:-}" = "--check" ]; then
  bad=0
  for f in "${files[@]}"; do
    if ! "$cf" --style=file "$f" | cmp -s "$f" -; then
      echo "format: $f differs from .clang-format (bash toolchain/format.sh rewrites it):"
      "$cf" --style=file "$f" | diff -u "$f" - | head -20 || true
      bad=$((bad + 1))
    fi
  done
  echo "format: ${#files[@]} files checked, $bad differ"
  [ "$bad" -eq 0 ]
else
  "$cf" --style=file -i "${files[@]}"
  echo "format: ${#files[@]} files formatted"
fi
