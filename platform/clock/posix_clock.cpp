// SPDX-License-Identifier: Apache-2.0
#include "boundloc/platform/posix_clock.hpp"

#include <time.h>

namespace boundloc::platform {

std::uint64_t PosixClock::now_us() const noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  const std::uint64_t t =
      static_cast<std::uint64_t>(ts.tv_sec) * 1000000u + static_cast<std::uint64_t>(ts.tv_nsec) / 1000u;
  const std::int64_t s = static_cast<std::int64_t>(t) + offset_us_;
  return s < 0 ? 0 : static_cast<std::uint64_t>(s);  // a negative offset soon after boot: 0, not a wrap
}

}  // namespace boundloc::platform
