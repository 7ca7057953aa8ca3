#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs every Debian package boundloc needs on a fresh machine. Idempotent.
# Usage: bash toolchain/install-deps.sh [--no-cross]
set -euo pipefail
cross=1
[ "${1:-}" = "--no-cross" ] && cross=0
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive

host_pkgs=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev                       # the core's only dependency
  libgtest-dev libgmock-dev libbenchmark-dev  # tests and benchmarks
  libmpfi-dev libmpfr-dev libgmp-dev  # multiprecision oracle for the kernel
  libboost-dev                        # Boost.Interval, benchmark baseline only
  nlohmann-json3-dev                  # problem/result files in sim_host
  libcli11-dev                        # command lines of the node and the host tools
  libopencv-dev libapriltag-dev       # camera path (platform/)
  clang libclang-rt-14-dev            # libFuzzer targets
  doxygen                             # API reference
  nodejs npm                          # independent decoders for interop tests
  qemu-user                           # runs the aarch64 build
  python3                             # issue-5 CI stages: fuzz seed corpus, pty feeder
)
cross_pkgs=(g++-aarch64-linux-gnu)
# The ARM64 node links Debian's arm64 OpenCV core/imgproc and AprilTag runtime
# (multiarch). Only these co-install with the host's OpenCV: imgcodecs:arm64
# needs libgdal32, which is not Multi-Arch, and libapriltag-dev:arm64 shares a
# CMake file with the amd64 one (the amd64 headers serve both).
cross_arch_pkgs=(libopencv-core-dev:arm64 libopencv-imgproc-dev:arm64 libapriltag3:arm64)
if [ $cross = 1 ] && ! dpkg --print-foreign-architectures | grep -qx arm64; then
  echo "install-deps: adding the arm64 architecture (multiarch)"
  $SUDO dpkg --add-architecture arm64
fi

missing=()
for p in "${host_pkgs[@]}" $([ $cross = 1 ] && echo "${cross_pkgs[@]}" "${cross_arch_pkgs[@]}"); do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
# node/npm may come from outside Debian on some images; accept what is on PATH.
if command -v node >/dev/null && command -v npm >/dev/null; then
  missing=("${missing[@]/nodejs}"); missing=("${missing[@]/npm}")
fi
pkgs=()
for p in "${missing[@]}"; do [ -n "$p" ] && pkgs+=("$p"); done

$SUDO apt-get update -qq
if [ ${#pkgs[@]} -gt 0 ]; then
  echo "install-deps: installing ${pkgs[*]}"
  $SUDO apt-get install -y -qq --no-install-recommends "${pkgs[@]}"
fi
echo "install-deps: ok"
