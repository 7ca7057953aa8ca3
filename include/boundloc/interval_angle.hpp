// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Angles modulo 2 pi (yaw): an interval [lo, hi] of the real line stands for the arc
/// {lo + t : 0 <= t <= hi - lo} of the circle, in any representation (formats/problem-v1.md,
/// conventions: angles). Shifts by whole turns are computed in interval arithmetic with the
/// kernel's enclosure kTwoPi, so every result holds, up to a multiple of 2 pi, every
/// angle it must. Header only, no heap, bounded work.
#include <cmath>

#include "boundloc/interval.hpp"
#include "boundloc/interval_elem.hpp"

namespace boundloc {

/// True when a surely covers the whole circle (its width, rounded down, is at least 2 pi).
[[nodiscard]] constexpr bool covers_circle(const Interval& a) noexcept {
  return !a.is_empty() && rnd::sub_down(a.ub(), a.lb()) >= kTwoPi.ub();
}

/// a + 2 pi k for an integer-valued k (|k| < 2^53), rounded outward.
[[nodiscard]] constexpr Interval shift_turns(const Interval& a, double k) noexcept {
  if (k == 0.0 || a.is_empty()) return a;
  return a + Interval(k) * kTwoPi;
}

/// Whole turns k (an integer-valued double) that bring x + 2 pi k nearest to [-pi, pi]
/// (plain double: the choice needs no rigour, the shift itself is outward).
[[nodiscard]] inline double turns_to_centre(double x) noexcept {
  if (!std::isfinite(x)) return 0.0;
  return -std::nearbyint(x / kTwoPi.lb());
}

namespace detail {

/// a ∩ ∪_k (b + 2 pi k) as one interval inside a (the hull of the pieces), for a and b
/// not covering the circle; a unchanged when more than kMaxPieces shifts would be needed
/// (only for bounds beyond about 1e15, where a turn is below the spacing of doubles).
[[nodiscard]] inline Interval intersect_in(const Interval& a, const Interval& b) noexcept {
  constexpr double kMaxPieces = 6.0;
  const double kmin = std::floor((a.lb() - b.ub()) / kTwoPi.lb()) - 1.0;
  const double kmax = std::ceil((a.ub() - b.lb()) / kTwoPi.lb()) + 1.0;
  if (!(kmax - kmin <= kMaxPieces)) return a;
  Interval r = Interval::empty();
  const int n = static_cast<int>(kmax - kmin);
  for (int i = 0; i <= n; ++i) r.unite(intersect(a, shift_turns(b, kmin + i)));  // at most 7 rounds
  return r;
}

}  // namespace detail

/// The intersection of two angle intervals modulo 2 pi, as one interval of the real line
/// that holds every common angle up to a multiple of 2 pi. When the common set is two
/// arcs (each interval reaches round into the other's far end), the hull is taken in the
/// representation (a's or b's) that gives the narrower interval: both hold both arcs.
/// Empty when a and b share no angle. When one covers the circle the other is returned
/// (the narrower when both do).
[[nodiscard]] inline Interval intersect_yaw(const Interval& a, const Interval& b) noexcept {
  if (a.is_empty() || b.is_empty()) return Interval::empty();
  const bool ca = covers_circle(a), cb = covers_circle(b);  // unbounded ones do
  if (ca && cb) return b.diam() < a.diam() ? b : a;
  if (ca) return b;
  if (cb) return a;
  const Interval in_a = detail::intersect_in(a, b);
  const Interval in_b = detail::intersect_in(b, a);
  if (in_a.is_empty() || in_b.is_empty()) return Interval::empty();
  return in_b.diam() < in_a.diam() ? in_b : in_a;
}

/// Sets a to intersect_yaw(a, b); returns false when that is empty.
inline bool narrow_yaw(Interval& a, const Interval& b) noexcept {
  a = intersect_yaw(a, b);
  return !a.is_empty();
}

/// The same arc, shifted by whole turns so that its midpoint is within about pi of 0;
/// an interval that covers the circle (or would, once shifted) becomes [-pi, pi]
/// (outward). Unbounded or empty intervals are returned unchanged.
[[nodiscard]] inline Interval canonical_yaw(const Interval& a) noexcept {
  if (a.is_empty() || a.is_unbounded()) return a;
  const Interval whole = Interval::raw(-kPi.ub(), kPi.ub());
  if (covers_circle(a)) return whole;
  // Far from 0 the shift's own rounding can widen the arc past a turn: then say so.
  const Interval r = shift_turns(a, turns_to_centre(a.mid()));
  return covers_circle(r) ? whole : r;
}

/// True when yaw + 2 pi k lies in a for some integer k. Decided with the enclosure
/// kTwoPi: when yaw + 2 pi k (k != 0) is within about |k| 1e-15 rad of a bound the test
/// cannot tell and says true; false is always a proof that yaw is outside a.
[[nodiscard]] inline bool contains_yaw(const Interval& a, double yaw) noexcept {
  if (a.is_empty() || !std::isfinite(yaw)) return false;
  if (a.contains(yaw) || covers_circle(a) || a.is_unbounded()) return true;
  // The k with yaw + 2 pi k nearest to a's lower bound, and its neighbours.
  const double k0 = std::floor((a.lb() - yaw) / kTwoPi.lb());
  for (int i = -1; i <= 2; ++i)
    if (shift_turns(Interval(yaw), k0 + i).intersects(a)) return true;
  return false;
}

/// Angular distance |a - b| modulo 2 pi, in [0, pi] (plain double, for estimates).
[[nodiscard]] inline double yaw_distance(double a, double b) noexcept {
  return std::fabs(std::remainder(a - b, 2.0 * 3.14159265358979323846));
}

}  // namespace boundloc
