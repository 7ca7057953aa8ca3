// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the problem-file reader (boundloc-solve, boundloc-replay). It never
// throws, an accepted problem validates and has no empty interval, and a refusal has a
// printable message whose error result serialises.
#include <memory>
#include <string>

#include "boundloc/sim/problem_json.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const auto p = std::make_unique<boundloc::Problem>();
  const std::string text(reinterpret_cast<const char*>(data), size);
  boundloc::sim::ReadError err;
  if (boundloc::sim::parse_problem(text, *p, err)) {
    FUZZ_CHECK(p->validate().ok());
    for (std::size_t r = 0; r < p->robots.size(); ++r)
      for (std::size_t k = 0; k < 6; ++k) FUZZ_CHECK(!p->robots[r].prior[k].is_empty());
    return 0;
  }
  const std::string m = err.text();
  FUZZ_CHECK(!m.empty());
  for (const char c : m) FUZZ_CHECK(c >= 0x20 && c < 0x7f);
  (void)boundloc::sim::error_result_json(m).dump();
  return 0;
}
