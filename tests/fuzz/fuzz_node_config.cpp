// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the node configuration reader. No crash; an accepted configuration
// has ordered prior bounds and non-negative bounds; a refusal says why.
#include <string>

#include "boundloc/node/node.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  boundloc::node::NodeConfig c;
  std::string err;
  if (!boundloc::node::parse_node_config(text, "", c, err)) {
    FUZZ_CHECK(!err.empty());
    return 0;
  }
  for (std::size_t i = 0; i < 6; ++i) FUZZ_CHECK(c.prior[2 * i] <= c.prior[2 * i + 1]);
  for (const auto& b : c.base_position_box) FUZZ_CHECK(!b.is_empty());
  FUZZ_CHECK(c.base_bound_m >= 0 && c.sensors.range_bound_m >= 0 && c.sensors.attitude_bound_rad >= 0 &&
             c.pixel_bound_px > 0);
  return 0;
}
