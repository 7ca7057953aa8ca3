// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Shared pieces of the kernel property tests: random doubles and intervals,
/// MPFI/MPFR oracle helpers, containment checks with tightness statistics.
#include <gtest/gtest.h>
#include <mpfi.h>
#include <mpfr.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "boundloc/interval.hpp"

namespace boundloc::prop {

inline constexpr mpfr_prec_t kPrec = 256;      ///< oracle precision for direct MPFI calls
inline constexpr mpfr_prec_t kPoolPrec = 128;  ///< precision of per-point pool enclosures
inline constexpr double kMax = std::numeric_limits<double>::max();
inline constexpr double kDenorm = std::numeric_limits<double>::denorm_min();

/// Scale of the random counts: 1 in Release, 1/20 under ASan, times BOUNDLOC_PROPERTY_SCALE.
inline double scale() {
  double s = 1.0;
#if defined(__SANITIZE_ADDRESS__)
  s = 0.05;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  s = 0.05;
#endif
#endif
  if (const char* e = std::getenv("BOUNDLOC_PROPERTY_SCALE")) {
    const double v = std::atof(e);
    if (v > 0.0) s *= v;
  }
  return s;
}
inline long count(long base) { return std::max(1L, static_cast<long>(static_cast<double>(base) * scale())); }

/// Seed: fixed (deterministic) unless BOUNDLOC_PROPERTY_SEED is set.
inline std::uint64_t seed() {
  if (const char* e = std::getenv("BOUNDLOC_PROPERTY_SEED")) return std::strtoull(e, nullptr, 10);
  return 0x1788'2026ULL;
}

/// Seed of the fresh points: BOUNDLOC_PROPERTY_SEED when set, else new each run; printed
/// by the caller so a failure can be replayed.
inline std::uint64_t fresh_seed() {
  if (const char* e = std::getenv("BOUNDLOC_PROPERTY_SEED")) return std::strtoull(e, nullptr, 10);
  static const std::uint64_t s = [] {
    std::random_device rd;
    return (static_cast<std::uint64_t>(rd()) << 32 | rd()) % 1'000'000'000'000ULL;
  }();
  return s;
}

/// Ordinal of a double: consecutive doubles have consecutive ordinals (+0 and -0 share 0).
inline std::int64_t ordinal(double x) {
  const auto b = std::bit_cast<std::int64_t>(x);
  return b < 0 ? -(b & 0x7fff'ffff'ffff'ffffLL) : b;
}

/// Kinds of random doubles; each profile mixes them.
enum class Profile { General, Unit, Exp, Positive, Trig };

class Gen {
 public:
  explicit Gen(std::uint64_t s) : rng_(s) {}
  std::mt19937_64& rng() { return rng_; }
  double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }
  int irange(int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng_); }
  bool coin(double p) { return uni(0.0, 1.0) < p; }
  /// Any finite double, log-uniform in magnitude over [2^lo, 2^hi] (lo >= -1074).
  double logu(int lo, int hi) {
    const int e = irange(lo, hi);
    const double m = uni(1.0, 2.0);
    const double v = std::ldexp(m, e);
    return coin(0.5) ? -v : v;
  }
  /// A double that is not NaN (may be infinite when allow_inf).
  double value(Profile p, bool allow_inf) {
    const int k = irange(0, 99);
    if (k < 6) return special(allow_inf);
    if (k < 12) return near_half_pi_multiple();
    switch (p) {
      case Profile::General:
        if (k < 45) return uni(-10.0, 10.0);
        if (k < 75) return logu(-1074, 1023);
        return logu(-40, 40);
      case Profile::Unit:  // asin, acos
        if (k < 60) return uni(-1.25, 1.25);
        if (k < 75) return (coin(0.5) ? 1.0 : -1.0) * (1.0 - std::ldexp(1.0, -irange(1, 53)));
        return logu(-1074, 10);
      case Profile::Exp:
        if (k < 60) return uni(-760.0, 760.0);
        if (k < 80) return uni(-2.0, 2.0);
        return logu(-1074, 1023);
      case Profile::Positive:  // log, sqrt
        if (k < 40) return std::fabs(logu(-1074, 1023));
        if (k < 70) return uni(0.0, 10.0);
        if (k < 80) return 1.0 + uni(-1e-8, 1e-8);
        return uni(-5.0, 5.0);
      case Profile::Trig:
        if (k < 50) return uni(-20.0, 20.0);
        if (k < 70) return uni(-1e6, 1e6);
        if (k < 85) return logu(-60, 1023);
        return logu(-1074, 60);
    }
    return 0.0;
  }
  double special(bool allow_inf) {
    static constexpr double s[] = {0.0,         -0.0,  kDenorm, -kDenorm, 0x1p-1022, -0x1p-1022,
                                   0x1.8p-1050, 1.0,   -1.0,    0.5,      2.0,       kMax,
                                   -kMax,       1e300, -1e-300, 1e22,     0x1p1023,  0x1.fffffffffffffp-1};
    if (allow_inf && coin(0.25)) return coin(0.5) ? kInf : -kInf;
    return s[irange(0, static_cast<int>(std::size(s)) - 1)];
  }
  /// The double nearest k * pi/2 (k up to 2^40, sometimes huge), moved a few ulp.
  double near_half_pi_multiple() {
    double k;
    const int c = irange(0, 3);
    if (c == 0) k = irange(-8, 8);
    else if (c == 1) k = irange(-1000000, 1000000);
    else if (c == 2) k = std::ldexp(uni(1.0, 2.0), irange(20, 40));
    else k = std::floor(std::ldexp(uni(1.0, 2.0), irange(40, 1000)));
    double x = k * 1.5707963267948966;
    for (int i = irange(-3, 3); i != 0; i += (i > 0 ? -1 : 1))
      x = i > 0 ? std::nextafter(x, kInf) : std::nextafter(x, -kInf);
    return x;
  }
  /// A random non-empty interval: points, ulp-thin, moderate, wide, unbounded ends.
  Interval interval(Profile p, bool allow_inf = true) {
    const int k = irange(0, 99);
    double a = value(p, false);
    if (k < 10) return Interval(a);
    if (k < 25) {
      double b = a;
      for (int i = irange(1, 4); i > 0; --i) b = std::nextafter(b, kInf);
      return Interval(a, b);
    }
    if (k < 45) {
      const double w = std::fabs(a) * std::ldexp(1.0, -irange(1, 50)) + std::ldexp(1.0, -irange(1, 60));
      double b = a + w;
      if (b < a) std::swap(a, b);
      return Interval(a, b);
    }
    double b = value(p, false);
    if (allow_inf && k >= 92) {
      if (k < 96) a = -kInf;
      else b = kInf;
    }
    if (b < a) std::swap(a, b);
    if (a == kInf || b == -kInf) return Interval(0.0, 1.0);
    return Interval(a, b);
  }

 private:
  std::mt19937_64 rng_;
};

/// RAII mpfi_t.
struct Mi {
  mpfi_t v;
  explicit Mi(mpfr_prec_t p = kPrec) { mpfi_init2(v, p); }
  Mi(const Interval& x, mpfr_prec_t p = kPrec) {
    mpfi_init2(v, p);
    set(x);
  }
  ~Mi() { mpfi_clear(v); }
  Mi(const Mi&) = delete;
  Mi& operator=(const Mi&) = delete;
  void set(const Interval& x) {
    mpfr_set_d(&v->left, x.lb(), MPFR_RNDD);
    mpfr_set_d(&v->right, x.ub(), MPFR_RNDU);
    if (mpfr_zero_p(&v->left)) mpfr_set_zero(&v->left, 1);     // MPFI wants [+0, ...]
    if (mpfr_zero_p(&v->right)) mpfr_set_zero(&v->right, -1);  // and [..., -0]
  }
  mpfr_ptr lo() { return &v->left; }
  mpfr_ptr hi() { return &v->right; }
  bool has_nan() const { return mpfr_nan_p(&v->left) || mpfr_nan_p(&v->right); }
};

/// Oracle result: an enclosure of the exact range given by double bounds already
/// rounded outward from the MPFR endpoints (RNDD / RNDU), or empty. For a double k,
/// k <= mpfr_left  <=>  k <= RNDD(mpfr_left), so comparing doubles is exact.
struct Oracle {
  bool empty = false;
  double lo = 0.0, hi = 0.0;
  static Oracle none() { return {true, kInf, -kInf}; }
  static Oracle of(const Mi& m) {
    Oracle o;
    o.lo = mpfr_get_d(&m.v->left, MPFR_RNDD);
    o.hi = mpfr_get_d(&m.v->right, MPFR_RNDU);
    return o;
  }
  static Oracle of(double lo, double hi) { return {false, lo, hi}; }
};

/// Containment check plus tightness statistics for one operation.
class Stats {
 public:
  explicit Stats(std::string name) : name_(std::move(name)) {}
  ~Stats() { report(); }
  Stats(const Stats&) = delete;
  Stats& operator=(const Stats&) = delete;

  /// True when k contains the oracle's enclosure; records a failure otherwise.
  /// what() describes the input (only called on failure).
  template <class What>
  bool check(const Interval& k, const Oracle& o, What&& what) {
    ++n_;
    if (o.empty) {
      ++empty_;
      return true;  // every interval contains the empty set
    }
    const bool ok = !k.is_empty() && k.lb() <= o.lo && k.ub() >= o.hi;
    if (!ok) {
      ++fail_;
      if (fail_ <= 10)
        ADD_FAILURE() << name_ << ": kernel [" << hex(k.lb()) << ", " << hex(k.ub()) << "] misses oracle [" << hex(o.lo)
                      << ", " << hex(o.hi) << "] for " << what();
      return false;
    }
    side(k.lb(), o.lo, -1);
    side(k.ub(), o.hi, +1);
    return true;
  }
  long failures() const { return fail_; }
  long checked() const { return n_; }

  void report() const {
    if (n_ == 0) return;
    const long sides = finite_sides_ + inf_sides_;
    auto frac = [sides](long v) { return sides ? static_cast<double>(v) / static_cast<double>(sides) : 0.0; };
    const long near = finite_sides_ - loose_;
    const double mean = near ? static_cast<double>(sum_ulps_) / static_cast<double>(near) : 0.0;
    std::printf(
        "[tightness] %-6s n=%8ld fail=%ld oracle-empty=%ld | bound sides: tight %.4f, <=1ulp %.4f, <=4ulp %.4f, "
        "<=16ulp %.4f, >16ulp %.2e, unbounded-for-finite %.2e | mean %.3f ulp, max %lld ulp (over <=16ulp)\n",
        name_.c_str(), n_, fail_, empty_, frac(tight_), frac(le1_), frac(le4_), frac(le16_), frac(loose_),
        frac(inf_sides_), mean, static_cast<long long>(max_ulps_));
  }

  static std::string hex(double x) {
    char b[64];
    std::snprintf(b, sizeof b, "%a", x);
    return b;
  }

 private:
  void side(double k, double o, int dir) {
    if (std::isinf(o)) {  // the oracle itself is unbounded there: the kernel must be too (checked)
      ++finite_sides_;
      ++tight_, ++le1_, ++le4_, ++le16_;
      return;
    }
    if (std::isinf(k)) {
      ++inf_sides_;
      return;
    }
    const __int128 d128 =
        dir < 0 ? static_cast<__int128>(ordinal(o)) - ordinal(k) : static_cast<__int128>(ordinal(k)) - ordinal(o);
    const std::int64_t d = d128 > 1000000 ? 1000000 : static_cast<std::int64_t>(d128);
    ++finite_sides_;
    if (d > 16) {
      ++loose_;
      return;
    }
    sum_ulps_ += d;
    if (d == 0) ++tight_;
    if (d <= 1) ++le1_;
    if (d <= 4) ++le4_;
    ++le16_;
    max_ulps_ = std::max<std::int64_t>(max_ulps_, d);
  }
  std::string name_;
  long n_ = 0, fail_ = 0, empty_ = 0, tight_ = 0, le1_ = 0, le4_ = 0, le16_ = 0, loose_ = 0, finite_sides_ = 0,
       inf_sides_ = 0;
  std::int64_t sum_ulps_ = 0, max_ulps_ = 0;
};

inline std::string str(const Interval& x) { return "[" + Stats::hex(x.lb()) + ", " + Stats::hex(x.ub()) + "]"; }

}  // namespace boundloc::prop
