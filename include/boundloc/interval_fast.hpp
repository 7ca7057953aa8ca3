// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Cheap outward-rounded interval operations for the contractors' hot paths: the
/// nearest result, moved outward without computing its rounding error.
///
/// How rounding stays outward. + - * / and sqrt are correctly rounded (IEEE 754, the
/// default round-to-nearest mode that interval.hpp requires), so the exact value X of
/// one operation lies strictly between pred(c) and succ(c) of its nearest double c.
/// widen_up(c) = fl(c + fl(fl(|c| 2^-52) + eta)), eta the smallest subnormal: for a
/// finite c in a binade [2^k, 2^(k+1)), k >= -1022, fl(|c| 2^-52) >= 2^(k-52) = ulp(c)
/// by monotonicity of rounding, and below 2^-1022 the added eta is ulp(c); so the
/// step e >= ulp(c) >= succ(c) - c, and fl(c + e) >= fl(succ(c)) = succ(c) > X, again
/// by monotonicity. widen_down is the mirror image. The step is 1 or 2 ulp, 3 just above
/// the underflow threshold (the kernel's own operations, interval.hpp, are tight) and
/// needs no branch, no error-free transformation and no rounding-mode switch.
/// Sums need no eta: a sum that rounds below 2^-1022 in magnitude is exact (both terms
/// are multiples of eta, and so is the sum, which is then representable: Hauser), so
/// widen_sum_up(c) = fl(c + fl(|c| 2^-52)) steps only where the rounding could err, and a
/// zero sum stays 0 as in the kernel. A zero product or quotient (widen_down gives -eta
/// exactly when c is zero) is recomputed by the kernel: exact when an operand is 0.
/// An infinite or empty operand (or an overflow that would need the kernel's care) is
/// handed to the kernel's operation, so every function here encloses what the kernel's
/// does for every input, empty and unbounded ones included (tests/property/kernel).
#include <algorithm>
#include <cmath>
#include <limits>

#include "boundloc/interval.hpp"

namespace boundloc::fast {

/// Inlined into the contractors (each is a handful of instructions).
#if defined(__GNUC__)
#define BOUNDLOC_FAST_INLINE [[gnu::always_inline]] inline
#else
#define BOUNDLOC_FAST_INLINE inline
#endif

/// Largest finite double.
inline constexpr double kMaxFinite = std::numeric_limits<double>::max();
/// The smallest subnormal double.
inline constexpr double kEta = std::numeric_limits<double>::denorm_min();

/// A double >= succ(c) for finite c (+inf for c = +inf; NaN for c = -inf or NaN).
[[nodiscard]] BOUNDLOC_FAST_INLINE constexpr double widen_up(double c) noexcept {
  return c + (std::fabs(c) * 0x1p-52 + kEta);
}
/// A double <= pred(c) for finite c (-inf for c = -inf; NaN for c = +inf or NaN).
[[nodiscard]] BOUNDLOC_FAST_INLINE constexpr double widen_down(double c) noexcept {
  return c - (std::fabs(c) * 0x1p-52 + kEta);
}

/// A double >= the exact sum whose nearest double is c (finite): succ(c) for |c| >= 2^-1022
/// (as widen_up, without eta), c itself below, where the sum was exact.
[[nodiscard]] BOUNDLOC_FAST_INLINE constexpr double widen_sum_up(double c) noexcept {
  return c + std::fabs(c) * 0x1p-52;
}
/// A double <= the exact sum whose nearest double is c (the mirror image of widen_sum_up).
[[nodiscard]] BOUNDLOC_FAST_INLINE constexpr double widen_sum_down(double c) noexcept {
  return c - std::fabs(c) * 0x1p-52;
}

/// True when both bounds of a are finite (false for the empty interval).
[[nodiscard]] constexpr bool finite(const Interval& a) noexcept { return a.mag() <= kMaxFinite; }

/// a + b, outward (the kernel's a + b where an end is infinite or a lower end overflows).
[[nodiscard]] BOUNDLOC_FAST_INLINE constexpr Interval add(const Interval& a, const Interval& b) noexcept {
  const double lo = widen_sum_down(a.lb() + b.lb()), hi = widen_sum_up(a.ub() + b.ub());
  if (!(lo <= hi)) return a + b;  // NaN: an empty operand or an overflow
  return Interval::raw(lo, hi);
}
/// a - b, outward.
[[nodiscard]] BOUNDLOC_FAST_INLINE constexpr Interval sub(const Interval& a, const Interval& b) noexcept {
  const double lo = widen_sum_down(a.lb() - b.ub()), hi = widen_sum_up(a.ub() - b.lb());
  if (!(lo <= hi)) return a - b;
  return Interval::raw(lo, hi);
}
/// a * b, outward: the hull of the four end products (the kernel's a * b unless both are finite).
[[nodiscard]] BOUNDLOC_FAST_INLINE constexpr Interval mul(const Interval& a, const Interval& b) noexcept {
  const double p1 = a.lb() * b.lb(), p2 = a.lb() * b.ub(), p3 = a.ub() * b.lb(), p4 = a.ub() * b.ub();
  // An infinite end (the empty set included) or an overflow makes the sum inf or NaN.
  const double all = (p1 + p2) + (p3 + p4);
  if (!(all - all == 0.0)) return a * b;
  const double lo = widen_down(std::min(std::min(p1, p2), std::min(p3, p4)));
  const double hi = widen_up(std::max(std::max(p1, p2), std::max(p3, p4)));
  // -eta or eta: a zero product, exact or not (the kernel decides).
  if (!(lo <= hi) || lo == -kEta || hi == kEta) return a * b;
  return Interval::raw(lo, hi);
}
/// a * k for a point k (a double), outward.
[[nodiscard]] BOUNDLOC_FAST_INLINE constexpr Interval mul(const Interval& a, double k) noexcept {
  const double p1 = a.lb() * k, p2 = a.ub() * k;
  if (!((p1 + p2) - (p1 + p2) == 0.0)) return a * Interval(k);  // as in mul(a, b)
  const double lo = widen_down(std::min(p1, p2)), hi = widen_up(std::max(p1, p2));
  if (!(lo <= hi) || lo == -kEta || hi == kEta) return a * Interval(k);
  return Interval::raw(lo, hi);
}
/// a / b, outward; the kernel's a / b (extended rules) when 0 ∈ b or an end is infinite.
[[nodiscard]] BOUNDLOC_FAST_INLINE constexpr Interval div(const Interval& a, const Interval& b) noexcept {
  if (!(finite(a) && finite(b) && (b.lb() > 0.0 || b.ub() < 0.0))) return a / b;
  const double q1 = a.lb() / b.lb(), q2 = a.lb() / b.ub(), q3 = a.ub() / b.lb(), q4 = a.ub() / b.ub();
  const double lo = widen_down(std::min(std::min(q1, q2), std::min(q3, q4)));
  const double hi = widen_up(std::max(std::max(q1, q2), std::max(q3, q4)));
  if (!(lo <= hi) || lo == -kEta || hi == kEta) return a / b;
  return Interval::raw(lo, hi);
}
/// x², outward (lower bound clamped to 0).
[[nodiscard]] BOUNDLOC_FAST_INLINE constexpr Interval sqr(const Interval& a) noexcept {
  if (a.is_empty()) return a;
  const double m = a.mig(), mm = a.mag();
  if (!(m * m <= kMaxFinite)) return boundloc::sqr(a);  // the lower end overflows
  return Interval::raw(std::max(0.0, widen_down(m * m)), mm == 0.0 ? 0.0 : widen_up(mm * mm));
}
/// Square root of a ∩ [0, +inf), outward.
[[nodiscard]] BOUNDLOC_FAST_INLINE Interval sqrt(const Interval& a) noexcept {
  if (!(a.ub() >= 0.0) || a.is_empty()) return Interval::empty();
  const double lo = std::max(0.0, widen_down(std::sqrt(std::max(a.lb(), 0.0))));
  return Interval::raw(lo, a.ub() == 0.0 ? 0.0 : widen_up(std::sqrt(a.ub())));
}
/// bwd_sqr with the operations above: narrows x to {x : x² ∈ z}; false when empty.
[[nodiscard]] BOUNDLOC_FAST_INLINE bool bwd_sqr(const Interval& z, Interval& x) noexcept {
  const Interval r = fast::sqrt(z);
  x = hull(intersect(x, r), intersect(x, -r));
  return !x.is_empty();
}

/// Error bound of cos_sin_of_sum(): above 2^-47 (see there).
inline constexpr double kAngleSumErr = 2e-14;

/// Enclosures c, s of cos(a + b) and sin(a + b) (a + b the real sum of two doubles) from
/// ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b), with one error
/// bound for the whole evaluation instead of an outward step on each operation. Each libm
/// value is within rnd::kLibmUlps = 4 ulp <= 2^-50 of the exact one (|value| <= 1, the
/// kernel's libm assumption, interval.hpp); a product of two such values is then within
/// 2^-49 + 2^-100 of the exact product, plus 2^-53 for its rounding; the sum of two
/// products, at most 2 in magnitude, rounds by 2^-52 more: in all below 2^-47 (7.2e-15).
/// kAngleSumErr covers that and the rounding of the bounds themselves (at most 2^-52).
BOUNDLOC_FAST_INLINE void cos_sin_of_sum(double ca, double sa, double cb, double sb, Interval& c,
                                         Interval& s) noexcept {
  static_assert(rnd::kLibmUlps == 4, "kAngleSumErr assumes libm within 4 ulp");
  const double cv = ca * cb - sa * sb, sv = sa * cb + ca * sb;
  c = Interval::raw(std::max(-1.0, cv - kAngleSumErr), std::min(1.0, cv + kAngleSumErr));
  s = Interval::raw(std::max(-1.0, sv - kAngleSumErr), std::min(1.0, sv + kAngleSumErr));
}

/// atan_lower() uses its series up to this argument, libm's atan above.
inline constexpr double kAtanSeriesMax = 0.125;

/// A double <= atan(t) for t >= 0 (0 for t <= 0 or NaN). Up to kAtanSeriesMax the series'
/// first four terms p(t) = t - t^3/3 + t^5/5 - t^7/7: for 0 <= t <= 1 the series alternates
/// with decreasing terms, so a partial sum ending on a subtracted term is <= atan(t) (short
/// by t^9/9 < 2e-9). Its plain-double Horner value r = t (1 - t^2 (1/3 - t^2 (1/5 - t^2/7)))
/// is within 2^-51 of p(t) relatively (the bracket lies in [0.994, 1] and its inner part,
/// below 0.0053, carries every rounding but the last two), so r - (r 2^-49 + eta), rounded to
/// nearest, is at most r (1 - 2^-50) < p(t) for a normal r, and at most pred(t) < atan(t)
/// when t is so small that r = t. Above, libm's atan moved rnd::kLibmUlps doubles down (the
/// kernel's libm assumption, interval.hpp).
[[nodiscard]] inline double atan_lower(double t) noexcept {
  if (!(t > 0.0)) return 0.0;
  if (t > kAtanSeriesMax) return std::max(0.0, rnd::libm_down(std::atan(t)));
  constexpr double k3 = 1.0 / 3.0, k5 = 1.0 / 5.0, k7 = 1.0 / 7.0;  // the nearest doubles, at compile time
  const double x2 = t * t;
  const double r = t * (1.0 - x2 * (k3 - x2 * (k5 - x2 * k7)));
  return std::max(0.0, r - (r * 0x1p-49 + kEta));
}

}  // namespace boundloc::fast
