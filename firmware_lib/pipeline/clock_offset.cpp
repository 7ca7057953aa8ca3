// SPDX-License-Identifier: Apache-2.0
#include "boundloc/pipeline/clock_offset.hpp"

#include <algorithm>
#include <cmath>

#include "boundloc/interval.hpp"

namespace boundloc::pipeline {
namespace {

// Stamps and distances stay far below 2^53 µs (285 years), so they convert to double exactly.
constexpr std::uint64_t kMaxStamp = std::uint64_t{1} << 52;

/// ceil(rho * d) for d >= 0 µs, rounded up; false when it does not fit.
bool scaled(std::int64_t d, double rho, std::int64_t& w) noexcept {
  if (d < 0 || static_cast<std::uint64_t>(d) > kMaxStamp) return false;
  const double prod = static_cast<double>(d) * rho;
  const double x = prod > 0.0 ? rnd::next_up(prod) : prod;  // 0 only when d or rho is 0: exact
  if (!(x < 0x1p52)) return false;
  w = static_cast<std::int64_t>(std::ceil(x));
  return true;
}

std::int64_t dist(std::int64_t t, std::int64_t a) noexcept { return t > a ? t - a : a - t; }

}  // namespace

ClockOffset::ClockOffset(double drift_ppm) noexcept {
  if (!(drift_ppm >= 0.0 && drift_ppm <= 1e5)) {
    rho_ = rho_map_ = kInf;
    return;
  }
  const Interval rho = Interval(drift_ppm) / Interval(1e6);
  rho_ = rho.ub();
  rho_map_ = (Interval(rho_) / (Interval(1.0) - Interval(rho_))).ub();
}

bool ClockOffset::widen(const Side& s, std::uint64_t t_us, double rho, std::int64_t& w_us) const noexcept {
  if (t_us > kMaxStamp) return false;
  const std::int64_t t = static_cast<std::int64_t>(t_us);
  return scaled(std::max(dist(t, static_cast<std::int64_t>(s.a_us)), dist(t, static_cast<std::int64_t>(s.b_us))), rho,
                w_us);
}

ClockUpdate ClockOffset::add(const ClockTransfer& x) noexcept {
  if (!(rho_ < kInf) || x.t1_us > x.t4_us || x.t2_us > x.t3_us || x.t3_us > kMaxStamp || x.t4_us >= kMaxStamp)
    return ClockUpdate::Rejected;
  const auto i = [](std::uint64_t v) { return static_cast<std::int64_t>(v); };
  // theta < t2 + 1 - t1 at the message's arrival, > t3 - t4 - 1 at the reply's departure.
  const Side lo{i(x.t3_us) - i(x.t4_us) - 1, x.t1_us, x.t4_us + 1};
  const Side hi{i(x.t2_us) - i(x.t1_us) + 1, x.t1_us, x.t4_us + 1};
  std::int64_t w = 0;
  if (!widen(lo, lo.b_us, rho_, w) || lo.v_us - w > hi.v_us + w) return ClockUpdate::Rejected;
  if (!known_) {
    lo_ = lo, hi_ = hi, known_ = true;
    return ClockUpdate::Taken;
  }
  // From now on a lower bound is v - rho (t - a): the larger v + rho a is the tighter one.
  const auto later = [&](const Side& s, double sign) {
    return static_cast<double>(s.v_us) + sign * rho_ * static_cast<double>(s.a_us);
  };
  const Side new_lo = later(lo, 1.0) > later(lo_, 1.0) ? lo : lo_;
  const Side new_hi = later(hi, -1.0) < later(hi_, -1.0) ? hi : hi_;
  std::int64_t wl = 0, wh = 0;
  if (!widen(new_lo, lo.b_us, rho_, wl) || !widen(new_hi, lo.b_us, rho_, wh) || new_lo.v_us - wl > new_hi.v_us + wh) {
    lo_ = lo, hi_ = hi;
    return ClockUpdate::Reset;
  }
  lo_ = new_lo, hi_ = new_hi;
  return ClockUpdate::Taken;
}

bool ClockOffset::offset_at(std::uint64_t t_us, std::int64_t& lo_us, std::int64_t& hi_us) const noexcept {
  std::int64_t wl = 0, wh = 0;
  if (!known_ || !widen(lo_, t_us, rho_, wl) || !widen(hi_, t_us, rho_, wh)) return false;
  lo_us = lo_.v_us - wl;
  hi_us = hi_.v_us + wh;
  return true;
}

bool ClockOffset::to_own(std::uint64_t s_lo_us, std::uint64_t s_hi_us, std::uint64_t& own_lo_us,
                         std::uint64_t& own_hi_us) const noexcept {
  if (!known_ || s_lo_us > s_hi_us || s_hi_us > kMaxStamp) return false;
  // The own instant t of a teammate reading s solves s = t + theta(t). With t0 in
  // [s - hi, s - lo] (bounds at their anchors) and d(t) the distance from t to the
  // farthest anchor, |t - t0| <= rho d(t) and d(t) <= d(t0) + rho d(t), so
  // d(t) <= D0 / (1 - rho), D0 the largest d over the ends of [s - hi, s - lo].
  const std::int64_t anchors[4] = {static_cast<std::int64_t>(lo_.a_us), static_cast<std::int64_t>(lo_.b_us),
                                   static_cast<std::int64_t>(hi_.a_us), static_cast<std::int64_t>(hi_.b_us)};
  const std::int64_t v_lo = std::min(lo_.v_us, hi_.v_us), v_hi = std::max(lo_.v_us, hi_.v_us);
  auto reach = [&](std::int64_t s, std::int64_t& w) {
    std::int64_t d = 0;
    for (const std::int64_t a : anchors) d = std::max({d, dist(s - v_hi, a), dist(s - v_lo, a)});
    return scaled(d, rho_map_, w);
  };
  const std::int64_t s_lo = static_cast<std::int64_t>(s_lo_us), s_hi = static_cast<std::int64_t>(s_hi_us);
  std::int64_t w_lo = 0, w_hi = 0;
  if (!reach(s_lo, w_lo) || !reach(s_hi, w_hi)) return false;
  // A reading s stands for clock values in [s, s + 1): one more µs at the top.
  const std::int64_t lo = s_lo - hi_.v_us - w_lo, hi = s_hi + 1 - lo_.v_us + w_hi;
  if (lo < 0 || hi < lo) return false;
  own_lo_us = static_cast<std::uint64_t>(lo);
  own_hi_us = static_cast<std::uint64_t>(hi);
  return true;
}

}  // namespace boundloc::pipeline
