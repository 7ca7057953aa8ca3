#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The main job: installs the host tools' packages (toolchain/install-deps.sh --main: no
# test suite, no cross toolchain), builds the replay alone (preset "main", build/main,
# apart from the test command's build/host-release), then replays the bundled two-UAV
# flight end to end (rendered frames -> AprilTag -> drivers -> epoch assembly -> solver),
# prints each epoch's domain and point estimate, checks them against the recorded truth
# and writes a figure of the domains.
# Exit 0: the truth was inside every domain.
set -euo pipefail
cd "$(dirname "$0")/.."
bash toolchain/install-deps.sh --main
cmake --preset main >/dev/null
cmake --build --preset main -j "$(nproc)"
out=build/main/flight-domains.svg
./build/main/sim_host/flight/boundloc-flight-replay tests/data/flight/flight.mcap --svg "$out"
echo "figure of the domains along the trajectory: $out"
