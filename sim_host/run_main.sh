#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The main job: installs the host tools' packages (toolchain/install-deps.sh --main: no
# test suite, no cross toolchain), builds the replay and the node alone (preset "main",
# build/main, apart from the test command's build/host-release), then replays the bundled
# two-UAV team flight end to end: one boundloc-node process per UAV (its rendered frames
# -> AprilTag, its UWB and autopilot bytes -> its ptys -> the real drivers -> epoch
# assembly -> solver with q = 1 and its deadline, on its own clock: clock_offset_ms), the
# nodes' cooperative messages over a radio link model between their radio ptys, the
# scripted faults labelled in the recording. It prints per robot: the truth check in every
# epoch whose labelled faults stay within q (and the epochs beyond q), availability,
# widths, protection levels, the outliers named against the labels, the teammates' clock
# offsets and the cooperation gain (the node processes run again without teammates), and
# writes the figure (build/main/team-domains.svg). BOUNDLOC_MAIN_SLOWDOWN=S plays the
# flight S times slower (a loaded machine).
#   bash sim_host/run_main.sh            the bundled two-UAV team (tests/data/flight)
#   bash sim_host/run_main.sh --three    a three-UAV team, generated first (build/main/flight3.mcap)
# Exit 0: the truth was inside every domain of every epoch the labels put within q.
set -euo pipefail
cd "$(dirname "$0")/.."
three=0
case "${1:-}" in
  "") ;;
  --three) three=1 ;;
  *) echo "usage: bash sim_host/run_main.sh [--three]" >&2; exit 2 ;;
esac
bash toolchain/install-deps.sh --main
cmake --preset main >/dev/null
cmake --build --preset main -j "$(nproc)"
bin=build/main/sim_host/flight
rec=tests/data/flight/flight.mcap
out=build/main/team-domains.svg
if [ "$three" = 1 ]; then
  rec=build/main/flight3.mcap
  out=build/main/team3-domains.svg
  "$bin/boundloc-flight-gen" "$rec" --robots 3 --seed 1
fi
"$bin/boundloc-team-replay" "$rec" --svg "$out" --epochs "${out%.svg}-epochs.jsonl" \
  --node build/main/platform/node/boundloc-node --slowdown "${BOUNDLOC_MAIN_SLOWDOWN:-1}"
echo "figure of the domains along the trajectory and the protection levels: $out"
