// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// A guaranteed interval of a teammate's clock offset, from two-way time transfers on the
/// cooperative link (codec/coop.hpp), as NTP and MAVLink TIMESYNC measure it.
///
/// One transfer: this robot stamps t1 on its clock before sending a message; the teammate
/// stamps t2 on its clock after that message has arrived, and t3 before sending a reply
/// that echoes (t1, t2); this robot stamps t4 after the reply has arrived. Stamps are
/// whole µs read from the clocks (a reading is at most 1 µs below the clock's value). With
/// theta(t) = teammate clock − own clock at own time t, causality alone gives, whatever
/// the delays in each direction:
///   theta(arrival of the message) < t2 + 1 − t1,
///   theta(departure of the reply)  > t3 − t4 − 1,
/// and both events happen at own times in [t1, t4 + 1].
/// Drift. The teammate's clock runs at (1 ± rho) times this robot's (rho = drift_ppm
/// 1e-6, the configured bound), so |theta(t) − theta(u)| <= rho |t − u|: each bound is
/// widened by rho times the distance from t to the farther end of its transfer.
/// The echoed t1 is trusted to be a stamp of this robot's current clock (a clock restarts
/// at a reboot: EpochAssembler::set_clock_start() rejects echoes from before the start).
/// Of two transfers each bound keeps the one that is tighter from then on (both hold);
/// a transfer that contradicts the kept bounds (a clock jumped, or a bound was violated)
/// replaces them. Fixed size, no heap; all arithmetic is integer µs or rounded up.
#include <cstdint>

namespace boundloc::pipeline {

/// The four stamps of one two-way transfer (see the file comment), µs.
struct ClockTransfer {
  std::uint64_t t1_us = 0;  ///< own clock, before the own message left
  std::uint64_t t2_us = 0;  ///< teammate's clock, after that message had arrived
  std::uint64_t t3_us = 0;  ///< teammate's clock, before its reply left
  std::uint64_t t4_us = 0;  ///< own clock, after the reply had arrived
};

/// What ClockOffset::add() did with a transfer.
enum class ClockUpdate : std::uint8_t {
  Taken,     ///< the transfer tightened or confirmed the interval
  Rejected,  ///< impossible stamps (t1 > t4, t2 > t3, or an empty interval): ignored
  Reset,     ///< it contradicted the kept bounds: they were replaced by this transfer's
};

/// Interval of one teammate's clock offset, widened by the drift bound with time.
class ClockOffset {
 public:
  /// Drift bound between the two clocks, parts per million; a value that is not a finite
  /// number in [0, 1e5] makes the offset never known.
  explicit ClockOffset(double drift_ppm) noexcept;
  /// Drift bound 0.
  ClockOffset() noexcept = default;

  /// Adds one transfer (see ClockUpdate).
  ClockUpdate add(const ClockTransfer& x) noexcept;
  /// Whether a transfer has been taken.
  [[nodiscard]] bool known() const noexcept { return known_; }
  /// Bounds on theta (teammate − own clock, µs) at own time t_us; false when not known.
  [[nodiscard]] bool offset_at(std::uint64_t t_us, std::int64_t& lo_us, std::int64_t& hi_us) const noexcept;
  /// Own-clock window [own_lo, own_hi] holding every instant at which the teammate's
  /// clock read a value in [s_lo_us, s_hi_us] (a reading s stands for [s, s + 1)); false
  /// when not known, or the window would start before 0.
  [[nodiscard]] bool to_own(std::uint64_t s_lo_us, std::uint64_t s_hi_us, std::uint64_t& own_lo_us,
                            std::uint64_t& own_hi_us) const noexcept;
  /// The drift bound as a rate, per µs, rounded up (infinite when unusable).
  [[nodiscard]] double rate() const noexcept { return rho_; }

 private:
  /// One side: a bound at anchor times [a_us, b_us] of its transfer (own clock).
  struct Side {
    std::int64_t v_us = 0;
    std::uint64_t a_us = 0, b_us = 0;
  };
  /// Widening of a side at own time t: ceil(rho max(|t - a|, |t - b|)); false on overflow.
  [[nodiscard]] bool widen(const Side& s, std::uint64_t t_us, double rho, std::int64_t& w_us) const noexcept;

  bool known_ = false;
  double rho_ = 0.0;      ///< drift bound per µs, rounded up
  double rho_map_ = 0.0;  ///< rho / (1 - rho), rounded up (to_own(): the own instant is itself uncertain)
  Side lo_, hi_;
};

}  // namespace boundloc::pipeline
