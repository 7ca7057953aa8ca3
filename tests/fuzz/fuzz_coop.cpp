// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: CoopDecoder with the seeds' team key, unsigned frames allowed, so both
// paths run: signature check, timestamp rule (chunking invariance, no impossible value, no crash).
#include "boundloc/codec/coop.hpp"
#include "fuzz_common.hpp"

namespace {
boundloc::codec::CoopAuth auth() {
  boundloc::codec::CoopAuth a;
  a.has_key = true;
  a.require_signed = false;
  a.key = fuzz::seed_key();
  return a;
}
struct KeyedCoopDecoder : boundloc::codec::CoopDecoder {
  KeyedCoopDecoder() : CoopDecoder(auth()) {}
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::run<KeyedCoopDecoder>(data, size);
  return 0;
}
