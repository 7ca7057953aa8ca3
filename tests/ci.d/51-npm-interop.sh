#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Interoperability with implementations nobody here wrote (issue 5), installed from
# the npm registry into build/ and run with the machine's Node.js:
#  - node-mavlink: frames we encode (ODOMETRY with its quality and signed frames included)
#    decode to the same values and our signatures match; frames it encodes (v2 with
#    truncation, v1, signed, one broken CRC in ten, one replayed signed frame) decode with
#    ours, the replay rejected; our MAVLink signatures and the cooperative link's
#    HMAC-SHA-256 are recomputed with Node's own crypto module;
#  - @mcap/core: every recording we write reads back (synthetic recording, a capture
#    by boundloc-record from a pty, and the files of our own MCAP tests).
# Also: a boundloc-record capture replayed by boundloc-replay gives every frame back.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
command -v node >/dev/null && command -v npm >/dev/null || { echo "interop: node/npm missing" >&2; exit 1; }

# Binaries: the host-release build if CI made one, else our own minimal build.
bin=${BOUNDLOC_INTEROP_BIN:-build/host-release}
need=(tests/interop/mavlink_interop_tool tests/interop/mcap_summary sim_host/replay/boundloc-synth-recording
      sim_host/record/boundloc-record sim_host/replay/boundloc-replay)
have=1
for b in "${need[@]}"; do [ -x "$bin/$b" ] || have=0; done
if [ $have = 0 ]; then
  bin=build/interop
  cmake -S . -B "$bin" -G Ninja -DCMAKE_BUILD_TYPE=Release -DBOUNDLOC_BUILD_BENCH=OFF >/dev/null
  cmake --build "$bin" -j "$(nproc)" --target mavlink_interop_tool mcap_summary boundloc-synth-recording \
    boundloc-record boundloc-replay
fi

npmdir=build/npm-interop
mkdir -p "$npmdir"
cp tests/interop/package.json tests/interop/package-lock.json tests/interop/*.mjs "$npmdir"/
(cd "$npmdir" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0

node "$npmdir/mavlink_interop.mjs" "$root/$bin/tests/interop/mavlink_interop_tool" "$work"
passed=$((passed + 1))

check_mcap() {
  "$bin/tests/interop/mcap_summary" "$1" >"$work/expect.json"
  node "$npmdir/mcap_interop.mjs" "$1" "$work/expect.json"
  passed=$((passed + 1))
}

"$bin/sim_host/replay/boundloc-synth-recording" "$work/synth.mcap" --seconds 3 --seed 2
check_mcap "$work/synth.mcap"

# A real capture: boundloc-record on a pty fed with the captured LinkTrack frame.
python3 - "$bin/sim_host/record/boundloc-record" "$work/capture.mcap" <<'PY'
import os, pty, subprocess, sys, time, tty
rec, out = sys.argv[1], sys.argv[2]
frame = bytes.fromhex("55 05 32 00 02 01 F8 11 07 00 6F D0 6E 00 00 00 01 02 5A 13 04 01 00 22 0B 00 B5 9F 01 01 "
                      "A3 17 00 B6 A0 01 02 88 1C 00 AA 9F 01 03 E6 14 00 B8 A0 9A")
m, s = pty.openpty()
tty.setraw(s)
p = subprocess.Popen([rec, "-o", out, "--device", "uwb=%s:921600:nlink" % os.ttyname(s), "--duration", "2.5"])
time.sleep(0.5)
for i in range(50):
    os.write(m, frame)
    time.sleep(0.02)
time.sleep(0.3)
sys.exit(p.wait())
PY
check_mcap "$work/capture.mcap"
"$bin/sim_host/replay/boundloc-replay" "$work/capture.mcap" --samples "$work/capture.jsonl" 2>"$work/replay.log"
n=$(grep -c '"type":"range"' "$work/capture.jsonl" || true)
if [ "$n" != 200 ]; then
  echo "record -> replay: $n range samples, expected 200" >&2
  cat "$work/replay.log" >&2
  exit 1
fi
echo "record -> replay: 50 captured frames, 200 range samples"
passed=$((passed + 1))
echo "npm interop: $passed passed, 0 failed"
