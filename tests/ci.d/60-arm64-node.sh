#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The ARM64 onboard node under qemu on the bundled flight (issue 6).
# boundloc-node is cross-built against Debian's arm64 OpenCV core/imgproc and AprilTag
# (multiarch, toolchain/install-deps.sh) in the aarch64 preset; the host's node test
# harness plays the bundled recording into pseudo-terminals at 1/6 of real time (qemu
# detects a frame in about 0.2-0.4 s), writes its frames as PGM (the arm64 build has no
# imgcodecs), runs the ARM64 node through qemu-aarch64 and checks that every frame epoch's
# domain of both robots contains the recorded truth in all six components.
# Usage: bash tests/ci.d/60-arm64-node.sh   (after the host-release and aarch64 stages;
# builds the two targets it needs if they are missing)
set -euo pipefail
cd "$(dirname "$0")/../.."
jobs=$(nproc)
for p in host-release aarch64; do
  [ -f "build/$p/CMakeCache.txt" ] || cmake --preset "$p" >/dev/null
done
cmake --build --preset host-release -j "$jobs" --target test_node_integration test_team_nodes_integration
cmake --build --preset aarch64 -j "$jobs" --target boundloc-node
node=build/aarch64/platform/node/boundloc-node
# ELF e_machine (bytes 18-19) of an AArch64 executable is 183 = 0xb7.
[ "$(od -An -tx1 -j18 -N2 "$node" | tr -d ' ')" = "b700" ] || { echo "60-arm64-node: $node is not an ARM64 executable" >&2; exit 1; }
# Same loader rule as toolchain/aarch64-linux-gnu.cmake.
emulator="qemu-aarch64 -L /usr/aarch64-linux-gnu"
[ -e /lib/aarch64-linux-gnu/libc.so.6 ] && [ -e /lib/ld-linux-aarch64.so.1 ] && emulator="qemu-aarch64"
echo "60-arm64-node: $node (AArch64 ELF), run with '$emulator'"
t0=$(date +%s)
BOUNDLOC_NODE_EXE=$node BOUNDLOC_NODE_EMULATOR="$emulator" BOUNDLOC_NODE_FRAMES=pgm \
BOUNDLOC_NODE_SLOWDOWN=${BOUNDLOC_NODE_SLOWDOWN:-6} BOUNDLOC_NODE_FLIGHT_S=12 \
  build/host-release/tests/integration/node/test_node_integration \
  --gtest_filter='NodeIntegration.WholeFlightDomainsContainTheTruthInAllComponents:NodeIntegration.CorruptFrameIsReportedAndTheNodeGoesOn'
echo "60-arm64-node: passed in $(( $(date +%s) - t0 )) s"
# The two-UAV team: two ARM64 node processes under qemu, their cooperative links bridged
# by the harness's radio model (tests/integration/team/test_team_nodes.cpp).
t1=$(date +%s)
BOUNDLOC_NODE_EXE=$node BOUNDLOC_NODE_EMULATOR="$emulator" BOUNDLOC_NODE_FRAMES=pgm \
BOUNDLOC_NODE_SLOWDOWN=${BOUNDLOC_TEAM_SLOWDOWN:-6} BOUNDLOC_TEAM_FLIGHT_S=${BOUNDLOC_TEAM_FLIGHT_S:-12} \
  build/host-release/tests/integration/team/test_team_nodes_integration
echo "60-arm64-node: two ARM64 nodes passed in $(( $(date +%s) - t1 )) s"
