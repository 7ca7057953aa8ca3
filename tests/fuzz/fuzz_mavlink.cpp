// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: MavlinkDecoder with the seeds' signing key (unsigned frames allowed), so
// signatures and the timestamp rule run too (chunking invariance, no impossible value, no crash).
#include "boundloc/codec/mavlink.hpp"
#include "fuzz_common.hpp"

namespace {
boundloc::codec::MavlinkConfig config() {
  boundloc::codec::MavlinkConfig c;
  c.has_key = true;
  c.key = fuzz::seed_key();
  return c;
}
struct KeyedMavlinkDecoder : boundloc::codec::MavlinkDecoder {
  KeyedMavlinkDecoder() : MavlinkDecoder(config()) {}
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::run<KeyedMavlinkDecoder>(data, size);
  return 0;
}
