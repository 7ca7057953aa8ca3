// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the MCAP reader on arbitrary bytes (after a valid magic, to go deep).
#include <cstdint>
#include <cstring>
#include <vector>

#include "mcap.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
  std::vector<std::uint8_t> b(size + 16);
  std::memcpy(b.data(), kMagic, 8);
  if (size > 0) std::memcpy(b.data() + 8, data, size);
  std::memcpy(b.data() + 8 + size, kMagic, 8);
  boundloc::mcap::Reader r;
  (void)r.parse(b);
  return 0;
}
