// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <cstdint>

namespace boundloc::hal {

/// Monotonic clock; the flight code reads time only through this interface.
class Clock {
 public:
  virtual ~Clock() = default;
  /// Microseconds since an arbitrary fixed origin; never decreases.
  [[nodiscard]] virtual std::uint64_t now_us() const noexcept = 0;
};

/// A clock the caller moves by hand (tests, simulation, replay).
class ManualClock final : public Clock {
 public:
  /// Starts at t_us microseconds.
  explicit ManualClock(std::uint64_t t_us = 0) noexcept : t_us_(t_us) {}
  [[nodiscard]] std::uint64_t now_us() const noexcept override { return t_us_; }
  /// Sets the time; a value earlier than the current one is ignored (monotonic).
  void set_us(std::uint64_t t_us) noexcept {
    if (t_us > t_us_) t_us_ = t_us;
  }
  /// Moves the time forward by dt_us.
  void advance_us(std::uint64_t dt_us) noexcept { t_us_ += dt_us; }

 private:
  std::uint64_t t_us_;
};

}  // namespace boundloc::hal
