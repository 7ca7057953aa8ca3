// SPDX-License-Identifier: Apache-2.0
#pragma once
#include "boundloc/hal/clock.hpp"

namespace boundloc::platform {

/// CLOCK_MONOTONIC in microseconds, plus a fixed offset (0 but in replays that give a
/// node its own clock: NodeConfig::clock_offset_us).
class PosixClock final : public hal::Clock {
 public:
  PosixClock() noexcept = default;
  /// The monotonic clock shifted by offset_us (may be negative; the sum is clamped at 0).
  explicit PosixClock(std::int64_t offset_us) noexcept : offset_us_(offset_us) {}
  [[nodiscard]] std::uint64_t now_us() const noexcept override;

 private:
  std::int64_t offset_us_ = 0;
};

}  // namespace boundloc::platform
