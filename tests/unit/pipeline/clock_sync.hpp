// SPDX-License-Identifier: Apache-2.0
#pragma once
// Test helper: a two-way clock transfer between robots whose clocks agree.
#include <cstdint>

#include "boundloc/codec/coop.hpp"
#include "boundloc/pipeline/epoch_assembler.hpp"

namespace boundloc::test {

/// Gives a (robot self_id) a transfer with teammate_id stamped t_us on both clocks (all four
/// stamps equal: zero delays): the offset interval is then [-1, 1] µs (the stamps' reading
/// slack) plus the drift bound over the time from t_us. The message carries no samples.
inline void sync_clocks(pipeline::EpochAssembler& a, std::uint8_t teammate_id, std::uint8_t self_id,
                        std::uint64_t t_us) {
  codec::CoopMessage m;
  m.robot_id = teammate_id;
  m.t_epoch_us = t_us;
  m.t_send_us = t_us;
  (void)m.echoes.resize(1);
  m.echoes[0] = {self_id, 0, t_us, t_us};
  a.on_coop(m, t_us);
}

}  // namespace boundloc::test
