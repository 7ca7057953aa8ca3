// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Backward (projection) operators, the building blocks of forward-backward
/// (HC4) contraction. For z = f(x, y), bwd_f(z, x, y) narrows x and y to an
/// enclosure of {x ∈ [x] : ∃ y ∈ [y], f(x, y) ∈ [z]} (and likewise for y), so no
/// point satisfying the relation is removed. Each returns false when a narrowed
/// argument became empty. Included by interval.hpp; do not include directly.

namespace boundloc {

/// Hull of {v ∈ x : ∃ bv ∈ b, v * bv ∈ c} (IEEE 1788 mulRev).
[[nodiscard]] constexpr Interval mul_rev(const Interval& b, const Interval& c, const Interval& x) noexcept {
  if (b.is_empty() || c.is_empty() || x.is_empty()) return Interval::empty();
  if (b.contains(0.0) && c.contains(0.0)) return x;
  Interval r1, r2;
  div_to_pair(c, b, r1, r2);
  return hull(intersect(x, r1), intersect(x, r2));
}

/// {v : ∃ bv ∈ b, v * bv ∈ c} as at most two disjoint intervals r1 ∪ r2
/// (IEEE 1788 mulRevToPair; r2 empty when one piece suffices). Unlike
/// div_to_pair(c, b) it keeps every v when 0 ∈ b and 0 ∈ c (v * 0 = 0 ∈ c).
constexpr void mul_rev_to_pair(const Interval& b, const Interval& c, Interval& r1, Interval& r2) noexcept {
  if (!b.is_empty() && !c.is_empty() && b.contains(0.0) && c.contains(0.0)) {
    r1 = Interval::entire();
    r2 = Interval::empty();
    return;
  }
  div_to_pair(c, b, r1, r2);
}

/// z = -x.
constexpr bool bwd_neg(const Interval& z, Interval& x) noexcept { return x.narrow(-z); }

/// z = x + y.
constexpr bool bwd_add(const Interval& z, Interval& x, Interval& y) noexcept {
  return x.narrow(z - y) && y.narrow(z - x);
}

/// z = x - y.
constexpr bool bwd_sub(const Interval& z, Interval& x, Interval& y) noexcept {
  return x.narrow(z + y) && y.narrow(x - z);
}

/// z = x * y.
constexpr bool bwd_mul(const Interval& z, Interval& x, Interval& y) noexcept {
  x = mul_rev(y, z, x);
  if (x.is_empty()) return false;
  y = mul_rev(x, z, y);
  return !y.is_empty();
}

/// z = x / y (y ≠ 0).
constexpr bool bwd_div(const Interval& z, Interval& x, Interval& y) noexcept {
  if (!x.narrow(z * y)) return false;
  y = mul_rev(z, x, y);
  return !y.is_empty();
}

/// z = x².
inline bool bwd_sqr(const Interval& z, Interval& x) noexcept {
  const Interval r = sqrt(z);
  x = hull(intersect(x, r), intersect(x, -r));
  return !x.is_empty();
}

/// z = sqrt(x).
constexpr bool bwd_sqrt(const Interval& z, Interval& x) noexcept {
  const Interval zz = intersect(z, Interval(0.0, kInf));
  return x.narrow(sqr(zz));
}

/// z = |x|.
constexpr bool bwd_abs(const Interval& z, Interval& x) noexcept {
  const Interval zz = intersect(z, Interval(0.0, kInf));
  x = hull(intersect(x, zz), intersect(x, -zz));
  return !x.is_empty();
}

namespace detail {

/// Approximate v^(1/n): pow with the rounded exponent 1/n (off by up to ~100 ulp
/// for large v), then one Newton step, which brings it within a few ulp.
[[nodiscard]] inline double root_guess(double v, unsigned n) noexcept {
  const double dn = static_cast<double>(n);
  double r = std::pow(v, 1.0 / dn);
  if (r > 0.0 && r < kInf) {
    const double p = std::pow(r, dn);
    if (p > 0.0 && p < kInf) {
      const double r1 = r + r * ((v / p - 1.0) / dn);
      if (r1 > 0.0 && r1 < kInf) r = r1;
    }
  }
  return r;
}

/// Lower bound on v^(1/n) for v >= 0, checked by raising back with directed rounding.
[[nodiscard]] inline double root_down(double v, unsigned n) noexcept {
  if (v == 0.0 || v == kInf) return v;
  double r = root_guess(v, n);
  for (int i = 0; i < 16 && rnd::pow_up(r, n) > v; ++i) r = rnd::next_down(r);
  return rnd::pow_up(r, n) <= v ? r : 0.0;
}
/// Upper bound on v^(1/n) for v >= 0.
[[nodiscard]] inline double root_up(double v, unsigned n) noexcept {
  if (v == 0.0 || v == kInf) return v;
  double r = root_guess(v, n);
  for (int i = 0; i < 16 && rnd::pow_down(r, n) < v; ++i) r = rnd::next_up(r);
  return rnd::pow_down(r, n) >= v ? r : std::max(1.0, v);
}

}  // namespace detail

/// z = x^n for an integer n.
inline bool bwd_pow(const Interval& z, Interval& x, int n) noexcept {
  if (z.is_empty() || x.is_empty()) {
    x.set_empty();
    return false;
  }
  if (n == 0) {
    if (!z.contains(1.0)) x.set_empty();
    return !x.is_empty();
  }
  if (n < 0) {                                              // x^|n| = 1 / z
    if (n == std::numeric_limits<int>::min()) return true;  // no contraction
    Interval r1, r2;
    div_to_pair(Interval(1.0), z, r1, r2);
    Interval x1 = x, x2 = x;
    const bool ok1 = bwd_pow(r1, x1, -n);
    const bool ok2 = !r2.is_empty() && bwd_pow(r2, x2, -n);
    x = hull(ok1 ? x1 : Interval::empty(), ok2 ? x2 : Interval::empty());
    return !x.is_empty();
  }
  const auto un = static_cast<unsigned>(n);
  if (un == 1u) return x.narrow(z);
  if ((un & 1u) == 0u) {
    const Interval zz = intersect(z, Interval(0.0, kInf));
    if (zz.is_empty()) {
      x.set_empty();
      return false;
    }
    const Interval r = Interval::raw(detail::root_down(zz.lb(), un), detail::root_up(zz.ub(), un));
    x = hull(intersect(x, r), intersect(x, -r));
    return !x.is_empty();
  }
  const double lo = z.lb() >= 0.0 ? detail::root_down(z.lb(), un) : -detail::root_up(-z.lb(), un);
  const double hi = z.ub() >= 0.0 ? detail::root_up(z.ub(), un) : -detail::root_down(-z.ub(), un);
  return x.narrow(Interval::raw(lo, hi));
}

/// z = exp(x).
inline bool bwd_exp(const Interval& z, Interval& x) noexcept { return x.narrow(log(z)); }

/// z = log(x).
inline bool bwd_log(const Interval& z, Interval& x) noexcept {
  return x.narrow(exp(z)) && x.narrow(Interval(0.0, kInf));
}

namespace detail {

/// Periodic inverse: x ∩ ∪_k (shift + k * period + branch) for the branches given,
/// each an enclosure of one inverse branch's values. Leaves x unchanged when it is
/// too wide or too far from zero for the enumeration of k to stay short.
template <std::size_t NB>
inline bool periodic_rev(Interval& x, const Interval (&branch)[NB], const Interval& period) noexcept {
  if (x.is_empty()) return false;
  if (x.is_unbounded() || x.diam() > 8.0 * period.ub() || x.mag() > 1e9) return true;
  const auto kmin = static_cast<long long>(std::floor(x.lb() / period.lb())) - 2;
  const auto kmax = static_cast<long long>(std::ceil(x.ub() / period.lb())) + 2;
  Interval r = Interval::empty();
  for (long long k = kmin; k <= kmax; ++k) {  // at most 14 values of k
    const Interval shift = Interval(static_cast<double>(k)) * period;
    for (std::size_t b = 0; b < NB; ++b) r.unite(intersect(x, branch[b] + shift));
  }
  x = r;
  return !x.is_empty();
}

}  // namespace detail

/// z = sin(x).
inline bool bwd_sin(const Interval& z, Interval& x) noexcept {
  const Interval a = asin(z);  // empty when z misses [-1, 1]
  if (a.is_empty()) {
    x.set_empty();
    return false;
  }
  const Interval branch[2] = {a, kPi - a};
  return detail::periodic_rev(x, branch, kTwoPi);
}

/// z = cos(x).
inline bool bwd_cos(const Interval& z, Interval& x) noexcept {
  const Interval a = acos(z);
  if (a.is_empty()) {
    x.set_empty();
    return false;
  }
  const Interval branch[2] = {a, -a};
  return detail::periodic_rev(x, branch, kTwoPi);
}

/// z = tan(x).
inline bool bwd_tan(const Interval& z, Interval& x) noexcept {
  const Interval a = atan(z);
  if (a.is_empty()) {
    x.set_empty();
    return false;
  }
  const Interval branch[1] = {a};
  return detail::periodic_rev(x, branch, kPi);
}

/// z = atan(x).
inline bool bwd_atan(const Interval& z, Interval& x) noexcept {
  const Interval zz = intersect(z, Interval(-kHalfPi.ub(), kHalfPi.ub()));
  if (zz.is_empty()) {
    x.set_empty();
    return false;
  }
  const double lo = zz.lb() <= -kHalfPi.lb() ? -kInf : tan(Interval(zz.lb())).lb();
  const double hi = zz.ub() >= kHalfPi.lb() ? kInf : tan(Interval(zz.ub())).ub();
  return x.narrow(Interval(lo, hi));
}

/// theta = atan2(y, x). Contracts theta always, and y and x where x > 0 (through
/// theta = atan(y / x)); elsewhere y and x are left unchanged.
inline bool bwd_atan2(Interval& theta, Interval& y, Interval& x) noexcept {
  if (!theta.narrow(atan2(y, x))) {
    y.set_empty();
    x.set_empty();
    return false;
  }
  if (x.lb() > 0.0) {
    Interval q = y / x;
    if (!bwd_atan(theta, q) || !bwd_div(q, y, x)) {
      y.set_empty();
      x.set_empty();
      return false;
    }
  }
  return true;
}

}  // namespace boundloc
