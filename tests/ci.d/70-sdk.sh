#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# SDK stage (issue 7): installs boundloc into temporary prefixes (host static at
# non-default capacities, host shared, ARM64 sysroot-style), builds the onboard consumer
# in tests/consumer/ against each (CMake package, add_subdirectory, plain compiler +
# pkg-config) with aggressive flags of its own, runs it (ARM64 under qemu), checks that
# headers and libraries of different capacities do not link, two negative controls, the
# package version rules, that every public header compiles on its own, that the
# integration guide's example is the compiled source, and that Doxygen builds the
# API reference without a warning. Everything lives under build/sdk/.
# Usage: bash tests/ci.d/70-sdk.sh [--no-cross]
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
B=$root/build/sdk
jobs=$(nproc)
cross=1
[ "${1:-}" = "--no-cross" ] && cross=0
triple=aarch64-linux-gnu
qemu=(qemu-aarch64 -L "/usr/$triple")
# Same rule as toolchain/aarch64-linux-gnu.cmake: with multiarch libc6:arm64, no -L.
[ -e "/lib/$triple/libc.so.6" ] && [ -e /lib/ld-linux-aarch64.so.1 ] && qemu=(qemu-aarch64)
aggr_host="-O3 -ffast-math -march=native -funroll-loops"
aggr_a64="-O3 -ffast-math -mcpu=cortex-a76 -funroll-loops"
# The consumer's own standard and strict warnings (the .pc files carry no -std).
strict="-std=c++23 -Wall -Wextra -Wconversion -Wsign-conversion -Werror"
consumer_src="tests/consumer/main.cpp tests/consumer/rigour_checks.cpp tests/consumer/alloc_count.cpp tests/consumer/api_rules.cpp"
lib_opts=(-G Ninja -DCMAKE_BUILD_TYPE=Release -DBOUNDLOC_BUILD_TESTS=OFF -DBOUNDLOC_BUILD_SIM=OFF
          -DBOUNDLOC_BUILD_BENCH=OFF -DBOUNDLOC_WERROR=ON)
rm -rf "$B"
mkdir -p "$B"
log=$B/log.txt
t_all=$(date +%s)
n_pass=0
step() {  # step NAME: prints the time of the previous step, starts a new one
  local now; now=$(date +%s)
  [ -n "${cur_step:-}" ] && echo "sdk: $cur_step ok in $((now - t_step)) s" && n_pass=$((n_pass + 1))
  cur_step=${1:-}; t_step=$now
  [ -n "$cur_step" ] && echo "=== sdk: $cur_step"
  return 0
}
quiet() {  # runs a command, shows its output only when it fails
  if ! "$@" >"$log" 2>&1; then cat "$log"; echo "sdk: FAILED in step '$cur_step': $*" >&2; exit 1; fi
}
fail() { echo "sdk: FAILED in step '$cur_step': $*" >&2; exit 1; }
run_consumer() {  # run_consumer BINARY [qemu]: must exit 0 and report no failed check
  local out
  if [ "${2:-}" = qemu ]; then out=$("${qemu[@]}" "$1" 2>&1) || { echo "$out"; fail "$1 exited non-zero"; }
  else out=$("$1" 2>&1) || { echo "$out"; fail "$1 exited non-zero"; }; fi
  # shellcheck disable=SC2001
  sed 's/^/    /' <<<"$out"
  echo "$out" | grep -q ', 0 failed$' || fail "$1 reported failures"
}
check_flags() {  # check_flags BUILD_DIR TARGET: the exported FP options come after the consumer's
  local all cmd
  all=$(ninja -C "$1" -t commands "$2")
  cmd=$(grep -- ' -c .*rigour_checks\.cpp' <<<"$all" | head -n 1) || true
  [ -n "$cmd" ] || fail "no compile command for rigour_checks.cpp in $1"
  for f in -fno-fast-math -frounding-math -ffp-contract=off -ffast-math; do
    grep -q -- " $f " <<<"$cmd " || fail "compile command lacks $f: $cmd"
  done
  local pos_fast pos_no
  pos_fast=$(grep -bo -- ' -ffast-math ' <<<"$cmd" | tail -1 | cut -d: -f1)
  pos_no=$(grep -bo -- ' -fno-fast-math ' <<<"$cmd" | tail -1 | cut -d: -f1)
  [ "$pos_no" -gt "$pos_fast" ] || fail "-fno-fast-math does not follow -ffast-math: $cmd"
}

# --- host: static library at non-default capacities (issue 17), installed
caps=(-DBOUNDLOC_MAX_ROBOTS=3 -DBOUNDLOC_MAX_SUBPAVING_BOXES=1024)
step "host: build and install the static libraries, ${caps[*]}"
quiet cmake -S . -B "$B/host-lib" "${lib_opts[@]}" "${caps[@]}" -DCMAKE_INSTALL_PREFIX="$B/host-prefix"
quiet cmake --build "$B/host-lib" -j "$jobs"
quiet cmake --install "$B/host-lib"
for f in include/boundloc/version.hpp include/boundloc/capacities_config.hpp include/boundloc/interval.hpp \
         include/boundloc/platform/posix_clock.hpp \
         lib/libboundloc_core.a lib/libboundloc_platform.a lib/cmake/boundloc/boundlocConfig.cmake \
         lib/cmake/boundloc/boundlocConfigVersion.cmake lib/cmake/boundloc/boundlocTargets.cmake \
         lib/pkgconfig/boundloc.pc lib/pkgconfig/boundloc-platform.pc; do
  [ -f "$B/host-prefix/$f" ] || fail "install lacks $f"
done
(cd "$B/host-prefix" && find . -type f | sort | sed 's/^\./    /')
# Relocatable: no path of this checkout or build in the package or pkg-config files.
if grep -rl "$root" "$B/host-prefix/lib/cmake" "$B/host-prefix/lib/pkgconfig"; then
  fail "the installed package files name the build tree"
fi

step "host: consumer via find_package, CMAKE_CXX_FLAGS=\"$aggr_host\""
quiet cmake -S tests/consumer -B "$B/consumer-host" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$B/host-prefix" "-DCMAKE_CXX_FLAGS=$aggr_host"
quiet cmake --build "$B/consumer-host" -j "$jobs"
check_flags "$B/consumer-host" boundloc_consumer
run_consumer "$B/consumer-host/boundloc_consumer"

step "host: consumer via pkg-config and a plain compiler command"
pc() { PKG_CONFIG_PATH="$1" PKG_CONFIG_SYSROOT_DIR='' pkg-config "${@:2}"; }
read -r -a pc_flags <<<"$(pc "$B/host-prefix/lib/pkgconfig" --cflags --libs boundloc-platform)"
# shellcheck disable=SC2086
quiet g++ $aggr_host $strict $consumer_src "${pc_flags[@]}" \
  -o "$B/consumer-pc-host"
run_consumer "$B/consumer-pc-host"

step "host: the installed headers carry the capacities the library was built with"
echo 'static_assert(boundloc::kMaxRobots == 3 && boundloc::kMaxSubpavingBoxes == 1024 &&
              boundloc::kMaxInterRanges == 3 && boundloc::kMaxLandmarks == 64);' >"$B/caps_probe.cpp"
sed -i '1i #include <boundloc/capacities.hpp>' "$B/caps_probe.cpp"
# shellcheck disable=SC2086
quiet g++ $aggr_host $strict -fsyntax-only "$B/caps_probe.cpp" "${pc_flags[@]}"
grep -q 'kMaxRobots = 3;' "$B/host-prefix/include/boundloc/capacities_config.hpp" || fail "installed header lacks kMaxRobots = 3"

if command -v clang++ >/dev/null; then
  step "host: consumer via pkg-config and clang++, same flags"
  # clang warns that -fno-fast-math overrides the -ffp-contract=fast of -ffast-math
  # (-Woverriding-t-option): that is the intended effect, so that warning alone is off.
  # shellcheck disable=SC2086
  # clang 14 spells C++23 as c++2b.
  quiet clang++ $aggr_host ${strict/-std=c++23/-std=c++2b} -Wno-overriding-t-option $consumer_src "${pc_flags[@]}" \
    -o "$B/consumer-pc-clang"
  run_consumer "$B/consumer-pc-clang"
fi

step "host: negative control, -ffast-math without the exported options must not compile"
# shellcheck disable=SC2086
if g++ -std=c++20 $aggr_host -I"$B/host-prefix/include" -I/usr/include/eigen3 -fsyntax-only \
     tests/consumer/rigour_checks.cpp >"$log" 2>&1; then
  fail "interval.hpp compiled under -ffast-math"
fi
grep -q 'outward rounding needs IEEE semantics' "$log" || { cat "$log"; fail "not the expected #error"; }

step "host: package version rules (0.1 and 0.1.0 found; 0.2, 1.0 and 0.0 refused)"
mkdir -p "$B/version-probe"
cat >"$B/version-probe/CMakeLists.txt" <<'CMK'
cmake_minimum_required(VERSION 3.22)
project(probe LANGUAGES CXX)
find_package(boundloc ${WANT} REQUIRED)
CMK
for v in 0.1 0.1.0; do
  quiet cmake -S "$B/version-probe" -B "$B/version-probe/b-$v" -DWANT=$v -DCMAKE_PREFIX_PATH="$B/host-prefix"
done
for v in 0.2 1.0 0.0; do
  if cmake -S "$B/version-probe" -B "$B/version-probe/b-$v" -DWANT=$v -DCMAKE_PREFIX_PATH="$B/host-prefix" \
       >"$log" 2>&1; then fail "find_package(boundloc $v) accepted version 0.1.x"; fi
done

step "host: every installed header compiles on its own (consumer flags, pkg-config Cflags)"
hdr_pc=boundloc-platform
[ -f "$B/host-prefix/lib/pkgconfig/boundloc-camera.pc" ] && hdr_pc=boundloc-camera  # adds OpenCV
read -r -a pc_cflags <<<"$(pc "$B/host-prefix/lib/pkgconfig" --cflags $hdr_pc)"
# Our headers must be clean under the strict warnings on their own; OpenCV's folders
# (boundloc-camera) are taken as system folders, as a consumer would.
for i in "${!pc_cflags[@]}"; do
  f=${pc_cflags[$i]}
  [[ $f == -I* && $f != "-I$B/host-prefix/include" ]] && pc_cflags[$i]="-isystem${f#-I}"
done
headers=$(cd "$B/host-prefix/include" && find boundloc -name '*.hpp' | sort)
n_hdr=0
for h in $headers; do
  grep -q 'do not include directly' "$B/host-prefix/include/$h" && continue
  echo "#include <$h>" >"$B/hdr_$n_hdr.cpp"
  n_hdr=$((n_hdr + 1))
done
# shellcheck disable=SC2086
printf '%s\n' "$B"/hdr_*.cpp | xargs -P "$jobs" -I{} sh -c \
  "g++ $aggr_host $strict ${pc_cflags[*]} -fsyntax-only {} 2>>'$log.hdr' || { echo {}; cat {}; exit 255; }" \
  || { cat "$log.hdr"; fail "a public header does not compile on its own"; }
echo "    $n_hdr headers"

if [ -f "$B/host-prefix/lib/pkgconfig/boundloc-camera.pc" ]; then
  step "host: camera component, find_package(boundloc COMPONENTS camera) and boundloc::camera"
  quiet cmake -S tests/consumer -B "$B/consumer-camera" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_PREFIX_PATH="$B/host-prefix" "-DCMAKE_CXX_FLAGS=$aggr_host" -DCONSUMER_WITH_CAMERA=ON
  quiet cmake --build "$B/consumer-camera" -j "$jobs" --target camera_probe
  run_consumer "$B/consumer-camera/camera_probe"
else
  echo "=== sdk: host: no boundloc::camera in the install (OpenCV/AprilTag or platform/camera absent), skipped"
fi

step "host: shared libraries (BOUNDLOC_BUILD_SHARED=ON), installed, consumer linked and run"
# The camera library is static in any case and was checked above: not built again here.
quiet cmake -S . -B "$B/host-shared-lib" "${lib_opts[@]}" -DBOUNDLOC_BUILD_SHARED=ON \
  -DCMAKE_DISABLE_FIND_PACKAGE_OpenCV=ON -DCMAKE_INSTALL_PREFIX="$B/host-shared-prefix"
quiet cmake --build "$B/host-shared-lib" -j "$jobs"
quiet cmake --install "$B/host-shared-lib"
quiet cmake -S tests/consumer -B "$B/consumer-shared" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$B/host-shared-prefix" "-DCMAKE_CXX_FLAGS=$aggr_host"
quiet cmake --build "$B/consumer-shared" -j "$jobs"
# The linker keeps only the libraries whose symbols are used (--as-needed).
needed=$(readelf -d "$B/consumer-shared/boundloc_consumer" | sed -n 's/.*NEEDED.*\[\(libboundloc_[a-z]*\.so\.[0-9.]*\)\]/\1/p')
[ -n "$needed" ] || fail "the consumer needs no libboundloc_*.so"
echo "    consumer needs: ${needed//$'\n'/ }"
run_consumer "$B/consumer-shared/boundloc_consumer"

step "host: headers of one build and libraries of another (capacities 3 vs 8) do not link"
read -r -a caps3_cflags <<<"$(pc "$B/host-prefix/lib/pkgconfig" --cflags boundloc-platform)"
read -r -a caps8_libs <<<"$(pc "$B/host-shared-prefix/lib/pkgconfig" --libs boundloc-platform)"
read -r -a caps8_cflags <<<"$(pc "$B/host-shared-prefix/lib/pkgconfig" --cflags boundloc-platform)"
read -r -a caps3_libs <<<"$(pc "$B/host-prefix/lib/pkgconfig" --libs boundloc-platform)"
for mix in "3:8" "8:3"; do
  if [ "$mix" = "3:8" ]; then fl=("${caps3_cflags[@]}" "${caps8_libs[@]}"); want=capacities_robots_3_
  else fl=("${caps8_cflags[@]}" "${caps3_libs[@]}"); want=capacities_robots_8_; fi
  # shellcheck disable=SC2086
  if g++ $aggr_host $strict $consumer_src "${fl[@]}" -o "$B/consumer-mismatch" >"$log" 2>&1; then
    fail "the consumer linked with headers and libraries of different capacities ($mix)"
  fi
  grep -q "undefined reference to .*boundloc::detail::$want" "$log" || { cat "$log"; fail "not the capacity check ($mix)"; }
  echo "    headers:libraries $mix refused: $(grep -m1 -o "undefined reference to .*$want[a-z0-9_]*" "$log")"
done

step "host: consumer with boundloc as a subdirectory (add_subdirectory), same flags"
quiet cmake -S tests/consumer -B "$B/consumer-subdir" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DBOUNDLOC_SOURCE_DIR="$root" "-DCMAKE_CXX_FLAGS=$aggr_host"
quiet cmake --build "$B/consumer-subdir" -j "$jobs"
check_flags "$B/consumer-subdir" boundloc_consumer
run_consumer "$B/consumer-subdir/boundloc_consumer"

if [ $cross = 1 ]; then
  sysroot=$B/a64-sysroot
  step "arm64: cross build, DESTDIR install into a sysroot-style prefix ($sysroot/usr)"
  quiet cmake -S . -B "$B/a64-lib" "${lib_opts[@]}" --toolchain toolchain/$triple.cmake -DCMAKE_INSTALL_PREFIX=/usr \
    -DCMAKE_INSTALL_LIBDIR=lib/$triple
  quiet cmake --build "$B/a64-lib" -j "$jobs"
  quiet env DESTDIR="$sysroot" cmake --install "$B/a64-lib"
  a64_libdir=$sysroot/usr/lib/$triple
  for f in "$a64_libdir/libboundloc_core.a" "$a64_libdir/cmake/boundloc/boundlocConfig.cmake" \
           "$a64_libdir/pkgconfig/boundloc.pc" "$sysroot/usr/include/boundloc/version.hpp"; do
    [ -f "$f" ] || fail "sysroot install lacks $f"
  done

  step "arm64: consumer via find_package and the toolchain file, CMAKE_CXX_FLAGS=\"$aggr_a64\", run under qemu"
  quiet cmake -S tests/consumer -B "$B/consumer-a64" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    --toolchain "$root/toolchain/$triple.cmake" -DCMAKE_PREFIX_PATH="$sysroot/usr" "-DCMAKE_CXX_FLAGS=$aggr_a64"
  quiet cmake --build "$B/consumer-a64" -j "$jobs"
  check_flags "$B/consumer-a64" boundloc_consumer
  readelf -h "$B/consumer-a64/boundloc_consumer" | grep -q 'Machine:.*AArch64' || fail "not an AArch64 binary"
  run_consumer "$B/consumer-a64/boundloc_consumer" qemu

  step "arm64: consumer via pkg-config and $triple-g++, run under qemu"
  read -r -a pc_flags <<<"$(pc "$a64_libdir/pkgconfig" --cflags --libs boundloc-platform)"
  # shellcheck disable=SC2086
  quiet $triple-g++ $aggr_a64 $strict $consumer_src "${pc_flags[@]}" \
    -o "$B/consumer-pc-a64"
  run_consumer "$B/consumer-pc-a64" qemu

  step "arm64: negative control, without the exported options the consumer detects fused multiply-adds"
  # shellcheck disable=SC2086
  quiet $triple-g++ -std=c++20 -O2 -ffp-contract=fast $consumer_src \
    -I"$sysroot/usr/include" -I/usr/include/eigen3 -L"$a64_libdir" -lboundloc_platform -lboundloc_core \
    -o "$B/consumer-a64-noflags"
  if "${qemu[@]}" "$B/consumer-a64-noflags" >"$log" 2>&1; then
    cat "$log"; fail "the consumer did not notice missing -ffp-contract=off"
  fi
  grep -q 'FAILED a\*a - b not contracted' "$log" || { cat "$log"; fail "not the expected failure"; }
fi

step "docs: the integration guide's example is tests/consumer/main.cpp, verbatim"
awk '/<!-- example: tests\/consumer\/main.cpp -->/{f=1; next} f && /^```cpp$/{g=1; next} g && /^```$/{exit} g' \
  docs/integration-guide.md >"$B/guide-example.cpp"
[ -s "$B/guide-example.cpp" ] || fail "no example block in docs/integration-guide.md"
diff -u tests/consumer/main.cpp "$B/guide-example.cpp" >"$log" || { cat "$log"; fail "guide example differs"; }

step "docs: Doxygen API reference of include/ and platform/include/ (any warning fails)"
# Doxygen warns on every undocumented public declaration (WARN_IF_UNDOCUMENTED). Every
# public header is documented (issue 7), so by default any warning fails: Doxygen's own
# WARN_AS_ERROR=FAIL_ON_WARNINGS plus the count below. BOUNDLOC_DOXYGEN_STRICT_ALL=0
# (for local work only) falls back to failing on the headers of docs/doxygen-strict.txt
# and on configuration warnings, reporting the count for the others.
mkdir -p "$B/docs"
strict_all=${BOUNDLOC_DOXYGEN_STRICT_ALL:-1}
warn_as_error=NO
[ "$strict_all" = 1 ] && warn_as_error=FAIL_ON_WARNINGS
bash docs/doxygen.sh "$B/docs" "$B/host-lib/generated/include" $warn_as_error >"$log" 2>&1 \
  || { cat "$log" "$B/docs/warnings.log" | head -100; fail "Doxygen failed"; }
[ -f "$B/docs/html/index.html" ] || fail "no HTML reference"
# Paths relative to include/ or platform/include/ (the generated version.hpp too).
sed -e "s|^$root/platform/include/||" -e "s|^$root/include/||" -e "s|^$B/host-lib/generated/include/||" \
  "$B/docs/warnings.log" >"$B/docs/warnings.rel"
n_warn=$(grep -c ': warning: ' "$B/docs/warnings.rel" || true)
echo "    $n_warn Doxygen warnings; per header:"
{ grep ': warning: ' "$B/docs/warnings.rel" || true; } | sed 's/:[0-9]*: warning: .*//' | sort | uniq -c | sort -rn \
  | sed 's/^/      /' | head -40  # (grep finds nothing when clean: no pipefail exit)
strict_hits=$(grep -v '^#' docs/doxygen-strict.txt | grep -v '^$' | while read -r h; do
  grep -F "$h:" "$B/docs/warnings.rel" | grep -F ': warning: ' | grep "^$h:" || true
done)
other=$(grep ': warning: ' "$B/docs/warnings.rel" | grep -v '^boundloc/' || true)  # not about a header
if [ "$strict_all" = 1 ] && [ "$n_warn" -ne 0 ]; then
  grep ': warning: ' "$B/docs/warnings.rel" | head -60
  fail "$n_warn Doxygen warnings: every public declaration must be documented"
fi
if [ -n "$strict_hits$other" ]; then
  printf '%s\n' "$strict_hits" "$other" | head -60
  fail "Doxygen warnings in strict headers (docs/doxygen-strict.txt) or in the configuration"
fi
step
echo "sdk: $n_pass passed, 0 failed in $(( $(date +%s) - t_all )) s"
