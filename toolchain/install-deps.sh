#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs the Debian packages boundloc needs on a fresh machine. Idempotent.
# Usage: bash toolchain/install-deps.sh [--main | --full | --slurm] [--no-cross]
#   --main       what the main job (sim_host/run_main.sh) builds and runs: the host tools'
#                packages only (host_pkgs); no test suite, no cross toolchain, no arm64.
#   --full       the default, for tests/run_all.sh: host_pkgs, the test suite's packages
#                (test_pkgs), the AArch64 cross toolchain and the arm64 multiarch libraries.
#   --no-cross   --full without the cross toolchain and arm64.
#   --slurm      only the one-node Slurm cluster of tests/ci.d/55-slurm.sh (slurm_pkgs).
set -euo pipefail
profile=full
cross=1
for a in "$@"; do
  case "$a" in
    --main) profile=main; cross=0 ;;
    --full) profile=full ;;
    --slurm) profile=slurm; cross=0 ;;
    --no-cross) cross=0 ;;
    *) echo "usage: bash toolchain/install-deps.sh [--main | --full | --slurm] [--no-cross]" >&2; exit 2 ;;
  esac
done
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive

# The host tools (--main and --full): compiler, build tools and the libraries of the
# core, platform/ and sim_host/.
host_pkgs=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev                       # the core's only dependency
  nlohmann-json3-dev                  # problem/result files in sim_host
  libcli11-dev                        # command lines of the node and the host tools
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev  # camera path (platform/)
  libapriltag-dev
)
# The test suite (--full only).
test_pkgs=(
  libopencv-dev                       # every module, with OpenCV's CMake files (camera tests)
  libgtest-dev libgmock-dev libbenchmark-dev  # tests and benchmarks
  libmpfi-dev libmpfr-dev libgmp-dev  # multiprecision oracle for the kernel
  libboost-dev                        # Boost.Interval, benchmark baseline only
  clang libclang-rt-14-dev            # libFuzzer targets
  doxygen                             # API reference
  nodejs npm                          # independent decoders for interop tests
  qemu-user                           # runs the aarch64 build
  python3                             # CI stages: fuzz seed corpus, pty feeder, tree rules
  clang-format-14                     # the layout check (toolchain/format.sh --check)
)
# A one-node Slurm cluster for the campaign stage (--full and --slurm).
slurm_pkgs=(slurmctld slurmd slurm-client munge)
cross_pkgs=(g++-aarch64-linux-gnu)
# The ARM64 node links Debian's arm64 OpenCV core/imgproc and AprilTag runtime
# (multiarch). Only these co-install with the host's OpenCV: imgcodecs:arm64
# needs libgdal32, which is not Multi-Arch, and libapriltag-dev:arm64 shares a
# CMake file with the amd64 one (the amd64 headers serve both).
cross_arch_pkgs=(libopencv-core-dev:arm64 libopencv-imgproc-dev:arm64 libapriltag3:arm64)

wanted=("${host_pkgs[@]}")
[ $profile = full ] && wanted+=("${test_pkgs[@]}" "${slurm_pkgs[@]}")
[ $profile = slurm ] && wanted=("${slurm_pkgs[@]}")
[ $profile = full ] && [ $cross = 1 ] && wanted+=("${cross_pkgs[@]}" "${cross_arch_pkgs[@]}")
missing=()
for p in "${wanted[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
# node/npm may come from outside Debian on some images; accept what is on PATH.
if command -v node >/dev/null && command -v npm >/dev/null; then
  missing=("${missing[@]/nodejs}"); missing=("${missing[@]/npm}")
fi
pkgs=()
for p in "${missing[@]}"; do [ -n "$p" ] && pkgs+=("$p"); done

if [ ${#pkgs[@]} -gt 0 ]; then
  if [ $profile = full ] && [ $cross = 1 ] && ! dpkg --print-foreign-architectures | grep -qx arm64; then
    echo "install-deps: adding the arm64 architecture (multiarch)"
    $SUDO dpkg --add-architecture arm64
  fi
  $SUDO apt-get update -qq
  echo "install-deps ($profile): installing ${pkgs[*]}"
  $SUDO apt-get install -y -qq --no-install-recommends "${pkgs[@]}"
fi
echo "install-deps ($profile): ok"
