// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the sequence-file reader (boundloc-solve). It never throws; an
// accepted sequence has strictly increasing times, motion bounds that are finite and
// >= 0, and epochs that validate; a refusal has a printable message.
#include <cmath>
#include <string>

#include "boundloc/sim/problem_json.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static boundloc::sim::Sequence seq;
  const std::string text(reinterpret_cast<const char*>(data), size);
  (void)boundloc::sim::is_sequence_text(text);
  boundloc::sim::ReadError err;
  if (boundloc::sim::parse_sequence(text, seq, err)) {
    FUZZ_CHECK(seq.epochs.size() == seq.t_s.size() && seq.truth.size() == seq.t_s.size());
    for (std::size_t k = 0; k < seq.epochs.size(); ++k) {
      FUZZ_CHECK(seq.epochs[k].validate().ok());
      FUZZ_CHECK(k == 0 || (seq.t_s[k] > seq.t_s[k - 1] && seq.t_us(k) >= seq.t_us(k - 1)));
    }
    for (const boundloc::MotionBounds& m : seq.motion)
      FUZZ_CHECK(std::isfinite(m.max_speed_mps) && m.max_speed_mps >= 0.0 && std::isfinite(m.max_yaw_rate_rps) &&
                 m.max_yaw_rate_rps >= 0.0 && std::isfinite(m.max_vertical_speed_mps) &&
                 m.max_vertical_speed_mps >= 0.0);
    return 0;
  }
  const std::string m = err.text();
  FUZZ_CHECK(!m.empty());
  for (const char c : m) FUZZ_CHECK(c >= 0x20 && c < 0x7f);
  (void)boundloc::sim::sequence_result_json(nlohmann::json::array()).dump();
  return 0;
}
