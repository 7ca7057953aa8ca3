// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Closed real intervals over double with outward rounding.
///
/// How rounding stays outward. The library never changes the FPU rounding mode;
/// every operation runs in the default round-to-nearest mode and each bound is
/// then moved outward on the bit pattern (next_down / next_up, no libm call, no
/// mode switch). IEEE 754 makes + - * / and sqrt correctly rounded, so the
/// rounded value is within half an ulp of the exact one and one step outward
/// encloses it; overflow to infinity and gradual underflow keep this property.
/// The rounding error is computed exactly first, so a bound is moved only when
/// the exact value lies beyond it: Knuth's TwoSum for + and - (exact in
/// round-to-nearest), the error-free product (fma where the hardware has it, else
/// Dekker's product with Veltkamp's split) for *, /, sqr, sqrt and the powers. The
/// result is then as tight as directed rounding would give (the tightest
/// enclosure for + - * / sqr sqrt); where the error cannot be had cheaply (products
/// beyond 2^1000 or below 2^-916) the bound is moved one ulp regardless.
/// Results that are exact by construction (a zero factor, a bound at infinity)
/// are not widened. Measured in tests/bench/kernel (CPU time, x86-64): one
/// interval add with the bit-pattern step 2.4 ns, with std::nextafter 11.5 ns,
/// with fesetround switching 34 ns (Boost.Interval 39 ns); see
/// docs/decisions/rounding.md in the source tree.
///
/// Elementary functions (exp, log, sin, cos, tan, asin, acos, atan, atan2) come
/// from the C library, which does not promise correct rounding. glibc's manual
/// ("Known Maximum Errors in Math Functions", generated from the per-target
/// libm-test-ulps files) lists, for double in round-to-nearest, at most 1 ulp for
/// exp, log, sin, cos, asin, acos and atan and 0 ulp for tan and atan2, on both
/// x86-64 (sysdeps/x86_64/fpu/libm-test-ulps) and AArch64
/// (sysdeps/aarch64/libm-test-ulps); the directed-rounding variants, which we do
/// not use, reach 2 ulp (asin_upward). These figures are the largest errors the
/// glibc test suite has exposed, not proofs, so we widen each libm result by
/// kLibmUlps = 4 ulp on each side, four times the listed bound, and clamp to the
/// function's mathematical range. glibc reduces the arguments of sin, cos and
/// tan with an exact multi-precision reduction for large |x| (__branred, above
/// about 1e8; a 136-bit reduction below), so the bound holds for large arguments
/// too; tests/property/kernel checks it against MPFI up to |x| = 1e308.
/// Integer powers x^n, n >= 3, are also intersected with libm's pow widened the
/// same way (glibc lists pow at 1 ulp on both targets), which bounds the error
/// growth of binary powering.
/// Extrema of sin and cos and poles of tan: near zero (|x| <= 3, or 4 for cos)
/// they are decided exactly, a double lies below pi/2 iff it is <= the double
/// just below pi/2; elsewhere they are located with an enclosure of pi, so a
/// nearby multiple of pi/2 is never missed, and when the enclosure cannot decide
/// (|x| beyond about 1e15) the extremum is assumed to be inside.
///
/// Needs IEEE semantics and the default round-to-nearest mode: the core target
/// exports -fno-fast-math, -frounding-math and -ffp-contract=off, and this header
/// refuses to compile under fast-math. The error-free transformations are written
/// to stay correct even if a consumer compiles with FMA contraction: TwoSum has no
/// products, and where fma exists the error terms are explicit std::fma calls.
///
/// Empty is [+inf, -inf]; that makes hull and intersection plain min/max. A NaN
/// bound or lo > hi given to the constructor makes the empty interval.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#if defined(__FAST_MATH__) || (defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__)
#error "boundloc: outward rounding needs IEEE semantics; do not compile with -ffast-math or -ffinite-math-only"
#endif

// Hardware fma: the error terms below then use std::fma, which no compiler
// contraction can disturb. Without it the compiler cannot contract either, so
// Dekker's product (whose Veltkamp split must not be contracted) is safe.
/// 1 when the target has a hardware fma (the error terms then use std::fma), else 0.
#if defined(__FP_FAST_FMA) || defined(__FMA__) || defined(__aarch64__) || defined(__ARM_FEATURE_FMA)
#define BOUNDLOC_KERNEL_FMA 1
#else
#define BOUNDLOC_KERNEL_FMA 0
#endif

namespace boundloc {

/// +infinity (double).
inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// Directed rounding helpers, exact bit arithmetic.
namespace rnd {

/// Smallest double greater than x (x itself for +inf and NaN).
[[nodiscard]] constexpr double next_up(double x) noexcept {
  if (!(x < kInf)) return x;  // +inf or NaN
  if (x == 0.0) return std::numeric_limits<double>::denorm_min();
  auto b = std::bit_cast<std::uint64_t>(x);
  b = x > 0.0 ? b + 1u : b - 1u;
  return std::bit_cast<double>(b);
}

/// Largest double smaller than x (x itself for -inf and NaN).
[[nodiscard]] constexpr double next_down(double x) noexcept { return -next_up(-x); }

/// Maximum libm error, in ulp, that the elementary functions are widened by.
inline constexpr int kLibmUlps = 4;

/// y moved kLibmUlps doubles down: a lower bound of a libm result y. Away from zero and
/// the largest doubles the k-th double below is k steps on the bit pattern (the ordering
/// of doubles of one sign is that of their patterns); elsewhere next_down is applied k times.
[[nodiscard]] constexpr double libm_down(double y) noexcept {
  constexpr auto k = static_cast<std::uint64_t>(kLibmUlps);
  if (y >= 0x1p-1000 && y < kInf) return std::bit_cast<double>(std::bit_cast<std::uint64_t>(y) - k);
  if (y <= -0x1p-1000 && y >= -0x1p1023) return std::bit_cast<double>(std::bit_cast<std::uint64_t>(y) + k);
  for (int i = 0; i < kLibmUlps; ++i) y = next_down(y);
  return y;
}
/// y moved kLibmUlps doubles up: an upper bound of a libm result y.
[[nodiscard]] constexpr double libm_up(double y) noexcept { return -libm_down(-y); }

/// a + b rounded down (needs the default round-to-nearest mode, like everything
/// here): the nearest sum, moved one ulp down only when the exact
/// sum is below it (TwoSum error term, exact in round-to-nearest without overflow).
[[nodiscard]] constexpr double add_down(double a, double b) noexcept {
  const double s = a + b;
  if (!(s - s == 0.0)) return next_down(s);  // overflow or an infinite operand
  const double bv = s - a;
  const double err = (a - (s - bv)) + (b - bv);
  if (!(err - err == 0.0)) return next_down(s);  // an intermediate overflowed: no claim
  return err < 0.0 ? next_down(s) : s;
}
/// a + b rounded up.
[[nodiscard]] constexpr double add_up(double a, double b) noexcept {
  const double s = a + b;
  if (!(s - s == 0.0)) return next_up(s);
  const double bv = s - a;
  const double err = (a - (s - bv)) + (b - bv);
  if (!(err - err == 0.0)) return next_up(s);
  return err > 0.0 ? next_up(s) : s;
}
/// a - b rounded down.
[[nodiscard]] constexpr double sub_down(double a, double b) noexcept { return add_down(a, -b); }
/// a - b rounded up.
[[nodiscard]] constexpr double sub_up(double a, double b) noexcept { return add_up(a, -b); }

// Rounded products and quotients; a zero operand (or a zero limit) is exact.
[[nodiscard]] constexpr double mul_down(double a, double b) noexcept;
[[nodiscard]] constexpr double mul_up(double a, double b) noexcept;
[[nodiscard]] constexpr int quot_err_sign(double a, double b, double q) noexcept;
/// a / b rounded down (0 when a = 0, or b infinite and a finite).
[[nodiscard]] constexpr double div_down(double a, double b) noexcept {
  if (a == 0.0 || (std::isinf(b) && !std::isinf(a))) return 0.0;
  const double q = a / b;
  const int s = quot_err_sign(a, b, q);
  return (s == 0 || s == 1) ? q : next_down(q);
}
/// a / b rounded up (0 when a = 0, or b infinite and a finite).
[[nodiscard]] constexpr double div_up(double a, double b) noexcept {
  if (a == 0.0 || (std::isinf(b) && !std::isinf(a))) return 0.0;
  const double q = a / b;
  const int s = quot_err_sign(a, b, q);
  return (s == 0 || s == -1) ? q : next_up(q);
}

/// The exact rounding error e = a * b - p of p = fl(a * b); false when it cannot be
/// had cheaply (|p| outside [2^-916, 2^1000), |a| or |b| >= 2^995). fma where the hardware
/// has it, else Dekker's product with Veltkamp's split (exact under those limits,
/// and unaffected by FMA contraction since every partial product is exact).
[[nodiscard]] constexpr bool prod_err(double a, double b, double p, double& e) noexcept {
  const double ap = std::fabs(p);
  if (!(ap >= 0x1p-916 && ap < 0x1p1000) || !(std::fabs(a) < 0x1p995) || !(std::fabs(b) < 0x1p995)) return false;
#if BOUNDLOC_KERNEL_FMA
  e = std::fma(a, b, -p);
#else
  constexpr double kSplit = 134217729.0;  // 2^27 + 1
  const double ca = kSplit * a, ah = ca - (ca - a), al = a - ah;
  const double cb = kSplit * b, bh = cb - (cb - b), bl = b - bh;
  e = ((ah * bh - p) + ah * bl + al * bh) + al * bl;
#endif
  return true;
}
/// Sign of a * b - fl(a * b): -1, 0 (exact) or +1; 2 when unknown (see prod_err).
[[nodiscard]] constexpr int prod_err_sign(double a, double b, double p) noexcept {
  double e = 0.0;
  if (!prod_err(a, b, p, e)) return 2;
  return e > 0.0 ? 1 : (e < 0.0 ? -1 : 0);
}
/// a * b rounded down, exact products kept (used by pow; a zero or unit operand is exact).
[[nodiscard]] constexpr double mul_down_tight(double a, double b) noexcept {
  if (a == 0.0 || b == 0.0) return 0.0;
  if (a == 1.0) return b;
  if (b == 1.0) return a;
  const double p = a * b;
  const int s = prod_err_sign(a, b, p);
  return (s == 0 || s == 1) ? p : next_down(p);
}
/// a * b rounded up, exact products kept.
[[nodiscard]] constexpr double mul_up_tight(double a, double b) noexcept {
  if (a == 0.0 || b == 0.0) return 0.0;
  if (a == 1.0) return b;
  if (b == 1.0) return a;
  const double p = a * b;
  const int s = prod_err_sign(a, b, p);
  return (s == 0 || s == -1) ? p : next_up(p);
}

/// Sign of a / b - q for q = fl(a / b): -1, 0 (exact) or +1; 2 when unknown.
/// The remainder a - q b is exactly representable when |a| >= 2^-968 and q is a
/// normal number; with fma it is computed in one rounding (which keeps its sign);
/// without, q b = p + e exactly (prod_err), p is within a factor 2 of a, so a - p
/// is exact (Sterbenz) and fl((a - p) - e) has the sign of the remainder.
[[nodiscard]] constexpr int quot_err_sign(double a, double b, double q) noexcept {
  const double fq = std::fabs(q);
  if (!(std::fabs(a) >= 0x1p-968 && fq >= 0x1p-1000 && fq < kInf && std::fabs(b) < kInf)) return 2;
#if BOUNDLOC_KERNEL_FMA
  const double r = std::fma(-q, b, a);
#else
  const double p = q * b;
  double e = 0.0;
  if (!prod_err(q, b, p, e)) return 2;
  const double fa = std::fabs(a), fp = std::fabs(p);
  if (!((a > 0.0) == (p > 0.0) && fp <= 2.0 * fa && fa <= 2.0 * fp)) return 2;
  const double r = (a - p) - e;  // the exact remainder a - q b, correctly signed
#endif
  const int sr = r > 0.0 ? 1 : (r < 0.0 ? -1 : 0);
  return b > 0.0 ? sr : -sr;
}

/// a * b rounded down / up (a zero operand is exact): the nearest product, kept
/// when exact or on the right side, else moved one ulp (tight, like a directed mode).
[[nodiscard]] constexpr double mul_down(double a, double b) noexcept {
  if (a == 0.0 || b == 0.0) return 0.0;
  const double p = a * b;
  const int s = prod_err_sign(a, b, p);
  return (s == 0 || s == 1) ? p : next_down(p);
}
/// a * b rounded up (0 when an operand is 0).
[[nodiscard]] constexpr double mul_up(double a, double b) noexcept {
  if (a == 0.0 || b == 0.0) return 0.0;
  const double p = a * b;
  const int s = prod_err_sign(a, b, p);
  return (s == 0 || s == -1) ? p : next_up(p);
}

/// Sign of r * r - x for r = fl(sqrt(x)), x > 0: -1, 0, +1, or 2 when unknown.
/// With fma, fl(r * r - x) in one rounding keeps the sign (x >= 2^-900 keeps the
/// difference above the subnormal range). Without, r * r = p + e exactly, p - x
/// is exact (x/2 <= p <= 2x, Sterbenz), and fl((p - x) + e) has the right sign.
[[nodiscard]] inline int sqrt_err_sign(double x, double r) noexcept {
  if (!(x >= 0x1p-900 && x < kInf)) return 2;
#if BOUNDLOC_KERNEL_FMA
  const double d = std::fma(r, r, -x);
#else
  const double p = r * r;
  double e = 0.0;
  if (!prod_err(r, r, p, e) || !(p <= 2.0 * x && x <= 2.0 * p)) return 2;
  const double d = (p - x) + e;
#endif
  return d > 0.0 ? 1 : (d < 0.0 ? -1 : 0);
}
/// sqrt(x) rounded down / up for x > 0: fl(sqrt(x)) is kept when exact or on the
/// right side, else moved one ulp.
[[nodiscard]] inline double sqrt_down(double x) noexcept {
  const double r = std::sqrt(x);
  const int s = sqrt_err_sign(x, r);
  return (s == 0 || s == -1) ? r : std::max(0.0, next_down(r));
}
/// sqrt(x) rounded up, for x > 0.
[[nodiscard]] inline double sqrt_up(double x) noexcept {
  const double r = std::sqrt(x);
  const int s = sqrt_err_sign(x, r);
  return (s == 0 || s == 1) ? r : next_up(r);
}

/// base^n for base >= 0 and n >= 0, rounded down: binary powering with each
/// partial product rounded down (all are >= 0, so the result is a lower bound);
/// its error grows with n, so for n >= 3 it is intersected with libm's pow
/// widened by kLibmUlps (glibc lists pow at 1 ulp on both targets).
[[nodiscard]] constexpr double pow_down(double base, unsigned n) noexcept {
  const double b0 = base;
  const unsigned n0 = n;
  double r = 1.0;
  while (n != 0u) {                                          // at most 32 rounds
    if (n & 1u) r = std::max(0.0, mul_down_tight(r, base));  // clamp: an underflow must not go negative
    n >>= 1u;
    if (n != 0u) base = std::max(0.0, mul_down_tight(base, base));
  }
  if (n0 >= 3u) r = std::max(r, libm_down(std::pow(b0, static_cast<double>(n0))));
  return r;
}
/// base^n for base >= 0 and n >= 0, rounded up.
[[nodiscard]] constexpr double pow_up(double base, unsigned n) noexcept {
  const double b0 = base;
  const unsigned n0 = n;
  double r = 1.0;
  while (n != 0u) {
    if (n & 1u) r = mul_up_tight(r, base);
    n >>= 1u;
    if (n != 0u) base = mul_up_tight(base, base);
  }
  if (n0 >= 3u) r = std::min(r, libm_up(std::pow(b0, static_cast<double>(n0))));
  return r;
}

}  // namespace rnd

/// A closed interval [lb, ub] of reals, possibly empty or unbounded.
class Interval {
 public:
  /// The entire real line (the safe default: it contains every value).
  constexpr Interval() noexcept : lo_(-kInf), hi_(kInf) {}
  /// The point [x, x]; NaN gives the empty interval. Note that a literal such
  /// as 0.1 is the double nearest to 0.1, not the real one tenth.
  constexpr Interval(double x) noexcept  // NOLINT(google-explicit-constructor): Eigen scalar
      : Interval(x, x) {}
  /// [lo, hi]; a NaN bound, lo > hi, lo = +inf or hi = -inf give the empty interval.
  constexpr Interval(double lo, double hi) noexcept : lo_(lo), hi_(hi) {
    if (!(lo <= hi) || lo == kInf || hi == -kInf) {
      lo_ = kInf;
      hi_ = -kInf;
    }
  }

  /// The empty interval (stored as [+inf, -inf]).
  [[nodiscard]] static constexpr Interval empty() noexcept { return Interval(kInf, -kInf, Raw{}); }
  /// The entire real line [-inf, +inf].
  [[nodiscard]] static constexpr Interval entire() noexcept { return Interval(); }
  /// [lo, hi] taken as given: the caller promises lo <= hi or the empty pattern.
  [[nodiscard]] static constexpr Interval raw(double lo, double hi) noexcept { return Interval(lo, hi, Raw{}); }
  /// A bounded-error measurement: every real within bound_abs of value,
  /// [value - bound_abs, value + bound_abs] rounded outward. A NaN, infinite or
  /// negative bound, or a non-finite value, gives the empty interval.
  [[nodiscard]] static constexpr Interval measurement(double value, double bound_abs) noexcept;

  /// Lower bound (+inf when empty).
  [[nodiscard]] constexpr double lb() const noexcept { return lo_; }
  /// Upper bound (-inf when empty).
  [[nodiscard]] constexpr double ub() const noexcept { return hi_; }
  /// True for the empty interval.
  [[nodiscard]] constexpr bool is_empty() const noexcept { return lo_ > hi_; }
  /// True when a bound is infinite.
  [[nodiscard]] constexpr bool is_unbounded() const noexcept { return lo_ == -kInf || hi_ == kInf; }
  /// True for a point [x, x].
  [[nodiscard]] constexpr bool is_degenerated() const noexcept { return lo_ == hi_; }
  /// True when lb <= x <= ub (false for NaN and for the empty interval).
  [[nodiscard]] constexpr bool contains(double x) const noexcept { return lo_ <= x && x <= hi_; }
  /// True when this interval is a subset of b (the empty set is a subset of all).
  [[nodiscard]] constexpr bool is_subset(const Interval& b) const noexcept {
    return is_empty() || (b.lo_ <= lo_ && hi_ <= b.hi_);
  }
  /// True when this ∩ b is not empty.
  [[nodiscard]] constexpr bool intersects(const Interval& b) const noexcept {
    return std::max(lo_, b.lo_) <= std::min(hi_, b.hi_);
  }
  /// Width hi - lo rounded up (exact when representable, so 0 for a point);
  /// 0 for empty, +inf when unbounded.
  [[nodiscard]] constexpr double diam() const noexcept {
    if (is_empty()) return 0.0;
    return rnd::sub_up(hi_, lo_);
  }
  /// Midpoint, finite for every non-empty interval (0 for the entire line).
  [[nodiscard]] constexpr double mid() const noexcept {
    if (lo_ == -kInf) return hi_ == kInf ? 0.0 : -std::numeric_limits<double>::max();
    if (hi_ == kInf) return std::numeric_limits<double>::max();
    const double m = 0.5 * lo_ + 0.5 * hi_;
    return std::clamp(m, lo_, hi_);
  }
  /// Largest absolute value of a member.
  [[nodiscard]] constexpr double mag() const noexcept { return std::max(std::fabs(lo_), std::fabs(hi_)); }
  /// Smallest absolute value of a member.
  [[nodiscard]] constexpr double mig() const noexcept {
    if (lo_ > 0.0) return lo_;
    if (hi_ < 0.0) return -hi_;
    return 0.0;
  }
  /// Makes this the empty interval.
  constexpr void set_empty() noexcept {
    lo_ = kInf;
    hi_ = -kInf;
  }
  /// Sets this to this ∩ b; returns false when the result is empty.
  constexpr bool narrow(const Interval& b) noexcept {
    lo_ = std::max(lo_, b.lo_);
    hi_ = std::min(hi_, b.hi_);
    if (lo_ > hi_) {
      set_empty();
      return false;
    }
    return true;
  }
  /// Sets this to the hull of this and b.
  constexpr void unite(const Interval& b) noexcept {
    lo_ = std::min(lo_, b.lo_);
    hi_ = std::max(hi_, b.hi_);
  }
  /// Exact equality of the sets.
  [[nodiscard]] friend constexpr bool operator==(const Interval& a, const Interval& b) noexcept {
    return (a.is_empty() && b.is_empty()) || (a.lo_ == b.lo_ && a.hi_ == b.hi_);
  }

  /// Sets this to this + b (outward rounded).
  constexpr Interval& operator+=(const Interval& b) noexcept;
  /// Sets this to this - b (outward rounded).
  constexpr Interval& operator-=(const Interval& b) noexcept;
  /// Sets this to this * b (outward rounded).
  constexpr Interval& operator*=(const Interval& b) noexcept;
  /// Sets this to this / b (outward rounded, rules of operator/).
  constexpr Interval& operator/=(const Interval& b) noexcept;

 private:
  struct Raw {};
  constexpr Interval(double lo, double hi, Raw) noexcept : lo_(lo), hi_(hi) {}
  double lo_;
  double hi_;
};

/// a ∩ b.
[[nodiscard]] constexpr Interval intersect(const Interval& a, const Interval& b) noexcept {
  Interval r = a;
  r.narrow(b);
  return r;
}
/// Smallest interval containing a and b.
[[nodiscard]] constexpr Interval hull(const Interval& a, const Interval& b) noexcept {
  Interval r = a;
  r.unite(b);
  return r;
}
/// Sets x to x ∩ y; returns false when that is empty (the notation of the contractors).
constexpr bool narrow(Interval& x, const Interval& y) noexcept { return x.narrow(y); }

// ---------------------------------------------------------------- arithmetic

/// Negation [-ub, -lb] (exact).
[[nodiscard]] constexpr Interval operator-(const Interval& a) noexcept {
  return a.is_empty() ? a : Interval::raw(-a.ub(), -a.lb());
}
/// a + b, bounds rounded outward (empty if an operand is empty).
[[nodiscard]] constexpr Interval operator+(const Interval& a, const Interval& b) noexcept {
  if (a.is_empty() || b.is_empty()) return Interval::empty();
  return Interval::raw(rnd::add_down(a.lb(), b.lb()), rnd::add_up(a.ub(), b.ub()));
}
/// a - b, bounds rounded outward (empty if an operand is empty).
[[nodiscard]] constexpr Interval operator-(const Interval& a, const Interval& b) noexcept {
  if (a.is_empty() || b.is_empty()) return Interval::empty();
  return Interval::raw(rnd::sub_down(a.lb(), b.ub()), rnd::sub_up(a.ub(), b.lb()));
}

constexpr Interval Interval::measurement(double value, double bound_abs) noexcept {
  if (!(bound_abs >= 0.0) || bound_abs == kInf || !(value - value == 0.0)) return empty();
  return raw(rnd::sub_down(value, bound_abs), rnd::add_up(value, bound_abs));
}
/// a * b, bounds rounded outward (empty if an operand is empty).
[[nodiscard]] constexpr Interval operator*(const Interval& a, const Interval& b) noexcept {
  if (a.is_empty() || b.is_empty()) return Interval::empty();
  const double al = a.lb(), ah = a.ub(), bl = b.lb(), bh = b.ub();
  using rnd::mul_down, rnd::mul_up;
  if (al >= 0.0) {
    if (bl >= 0.0) return Interval::raw(mul_down(al, bl), mul_up(ah, bh));
    if (bh <= 0.0) return Interval::raw(mul_down(ah, bl), mul_up(al, bh));
    return Interval::raw(mul_down(ah, bl), mul_up(ah, bh));
  }
  if (ah <= 0.0) {
    if (bl >= 0.0) return Interval::raw(mul_down(al, bh), mul_up(ah, bl));
    if (bh <= 0.0) return Interval::raw(mul_down(ah, bh), mul_up(al, bl));
    return Interval::raw(mul_down(al, bh), mul_up(al, bl));
  }
  if (bl >= 0.0) return Interval::raw(mul_down(al, bh), mul_up(ah, bh));
  if (bh <= 0.0) return Interval::raw(mul_down(ah, bl), mul_up(al, bl));
  return Interval::raw(std::min(mul_down(al, bh), mul_down(ah, bl)), std::max(mul_up(al, bl), mul_up(ah, bh)));
}
/// Division; a divisor containing zero gives the hull of the extended result
/// ([1,2]/[0,1] = [1,+inf], [1,2]/[-1,1] = entire, x/[0,0] = empty).
[[nodiscard]] constexpr Interval operator/(const Interval& a, const Interval& b) noexcept {
  if (a.is_empty() || b.is_empty()) return Interval::empty();
  const double al = a.lb(), ah = a.ub(), bl = b.lb(), bh = b.ub();
  using rnd::div_down, rnd::div_up;
  if (bl > 0.0) {
    if (al >= 0.0) return Interval::raw(div_down(al, bh), div_up(ah, bl));
    if (ah <= 0.0) return Interval::raw(div_down(al, bl), div_up(ah, bh));
    return Interval::raw(div_down(al, bl), div_up(ah, bl));
  }
  if (bh < 0.0) {
    if (al >= 0.0) return Interval::raw(div_down(ah, bh), div_up(al, bl));
    if (ah <= 0.0) return Interval::raw(div_down(ah, bl), div_up(al, bh));
    return Interval::raw(div_down(ah, bh), div_up(al, bh));
  }
  // 0 ∈ b
  if (bl == 0.0 && bh == 0.0) return Interval::empty();
  if (al == 0.0 && ah == 0.0) return Interval(0.0);
  if (al <= 0.0 && ah >= 0.0) {  // 0 ∈ a too: half lines when a and b each touch 0 from one side
    if (bl < 0.0 && bh > 0.0) return Interval::entire();
    const bool a_pos = al == 0.0, a_neg = ah == 0.0;  // a = [0, ah] or a = [al, 0]
    if (a_pos) return bl == 0.0 ? Interval::raw(0.0, kInf) : Interval::raw(-kInf, 0.0);
    if (a_neg) return bl == 0.0 ? Interval::raw(-kInf, 0.0) : Interval::raw(0.0, kInf);
    return Interval::entire();
  }
  if (bl == 0.0) {  // b = [0, bh], bh > 0
    if (al > 0.0) return Interval::raw(div_down(al, bh), kInf);
    return Interval::raw(-kInf, div_up(ah, bh));
  }
  if (bh == 0.0) {  // b = [bl, 0], bl < 0
    if (al > 0.0) return Interval::raw(-kInf, div_up(al, bl));
    return Interval::raw(div_down(ah, bl), kInf);
  }
  return Interval::entire();
}

constexpr Interval& Interval::operator+=(const Interval& b) noexcept { return *this = *this + b; }
constexpr Interval& Interval::operator-=(const Interval& b) noexcept { return *this = *this - b; }
constexpr Interval& Interval::operator*=(const Interval& b) noexcept { return *this = *this * b; }
constexpr Interval& Interval::operator/=(const Interval& b) noexcept { return *this = *this / b; }

/// The division a / b as at most two disjoint intervals (b may contain zero):
/// r1 ∪ r2 ⊇ {x / y : x ∈ a, y ∈ b, y ≠ 0}; r2 is empty when one piece suffices.
constexpr void div_to_pair(const Interval& a, const Interval& b, Interval& r1, Interval& r2) noexcept {
  r2 = Interval::empty();
  const double al = a.lb(), ah = a.ub(), bl = b.lb(), bh = b.ub();
  if (!a.is_empty() && !b.is_empty() && bl < 0.0 && bh > 0.0 && (al > 0.0 || ah < 0.0)) {
    using rnd::div_down, rnd::div_up;
    if (al > 0.0) {
      r1 = Interval::raw(-kInf, div_up(al, bl));
      r2 = Interval::raw(div_down(al, bh), kInf);
    } else {
      r1 = Interval::raw(-kInf, div_up(ah, bh));
      r2 = Interval::raw(div_down(ah, bl), kInf);
    }
    return;
  }
  r1 = a / b;
}

/// 1 / a, with the extended rules of operator/.
[[nodiscard]] constexpr Interval recip(const Interval& a) noexcept { return Interval(1.0) / a; }

/// {|x| : x in a} = [mig, mag] (exact).
[[nodiscard]] constexpr Interval abs(const Interval& a) noexcept {
  if (a.is_empty()) return a;
  return Interval::raw(a.mig(), a.mag());
}
/// {min(x, y) : x in a, y in b} (exact; empty if an operand is empty).
[[nodiscard]] constexpr Interval min(const Interval& a, const Interval& b) noexcept {
  if (a.is_empty() || b.is_empty()) return Interval::empty();
  return Interval::raw(std::min(a.lb(), b.lb()), std::min(a.ub(), b.ub()));
}
/// {max(x, y) : x in a, y in b} (exact; empty if an operand is empty).
[[nodiscard]] constexpr Interval max(const Interval& a, const Interval& b) noexcept {
  if (a.is_empty() || b.is_empty()) return Interval::empty();
  return Interval::raw(std::max(a.lb(), b.lb()), std::max(a.ub(), b.ub()));
}
/// x², tighter than x * x when x contains zero.
[[nodiscard]] constexpr Interval sqr(const Interval& a) noexcept {
  if (a.is_empty()) return a;
  const double m = a.mig(), M = a.mag();
  return Interval::raw(std::max(0.0, rnd::mul_down(m, m)), rnd::mul_up(M, M));
}
/// Square root of a ∩ [0, +inf).
[[nodiscard]] inline Interval sqrt(const Interval& a) noexcept {
  const double lo = std::max(a.lb(), 0.0);
  if (a.is_empty() || a.ub() < 0.0) return Interval::empty();
  return Interval::raw(lo == 0.0 ? 0.0 : rnd::sqrt_down(lo), a.ub() == 0.0 ? 0.0 : rnd::sqrt_up(a.ub()));
}
namespace detail {
/// x^n for n >= 0.
[[nodiscard]] constexpr Interval pow_unsigned(const Interval& a, unsigned n) noexcept {
  if (a.is_empty()) return a;
  if (n == 0u) return Interval(1.0);
  if ((n & 1u) == 0u) return Interval::raw(rnd::pow_down(a.mig(), n), rnd::pow_up(a.mag(), n));
  const double lo = a.lb() >= 0.0 ? rnd::pow_down(a.lb(), n) : -rnd::pow_up(-a.lb(), n);
  const double hi = a.ub() >= 0.0 ? rnd::pow_up(a.ub(), n) : -rnd::pow_down(-a.ub(), n);
  return Interval::raw(lo, hi);
}
}  // namespace detail

/// x^n for an integer n (x^0 = 1; negative n divides, with the extended rules).
[[nodiscard]] constexpr Interval pow(const Interval& a, int n) noexcept {
  if (n >= 0) return detail::pow_unsigned(a, static_cast<unsigned>(n));
  return Interval(1.0) / detail::pow_unsigned(a, 0u - static_cast<unsigned>(n));
}

}  // namespace boundloc

#include "boundloc/interval_elem.hpp"
#include "boundloc/interval_bwd.hpp"
