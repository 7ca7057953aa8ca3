// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// The rules of recording.hpp, checked on a parsed recording before it is replayed.
#include <cstdint>
#include <string>
#include <vector>

#include "mcap.hpp"

namespace boundloc::replay {

/// What check_recording() found.
struct RecordingCheck {
  /// Empty, or why the recording is refused (rules 1 and 3), naming the channel or
  /// metadata entry and the message index.
  std::string error;
  /// Breaches that are replayed anyway (rules 2, 4, 5), each with its count.
  std::vector<std::string> warnings;
};

/// Checks rec against the rules of recording.hpp. epoch_period_us: the replay's epoch
/// period (0: no epoch check); self_robot: the robot id whose truth the attitudes of the
/// MAVLink channels are compared with (-1: no attitude check).
[[nodiscard]] RecordingCheck check_recording(const mcap::Reader& rec, std::uint64_t epoch_period_us = 0,
                                             int self_robot = -1);

}  // namespace boundloc::replay
