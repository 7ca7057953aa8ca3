// SPDX-License-Identifier: Apache-2.0
// Rigour of the installed kernel under the consumer's flags. Every reference
// value is exact (rational arithmetic on decimal inputs, error-free
// transformations on doubles) except the elementary functions, whose reference
// is the long double libm value (64- or 113-bit significand), far inside the
// kernel's 4-ulp widening.
#include "rigour_checks.hpp"

#include <boundloc/interval.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

namespace consumer {
namespace {

using boundloc::Interval;
using i128 = __int128;

CheckCounts g_counts;

void expect(bool ok, const char* what, double a, double b) noexcept {
  if (ok) {
    ++g_counts.passed;
    return;
  }
  ++g_counts.failed;
  std::fprintf(stderr, "consumer: FAILED %s (%.17g, %.17g)\n", what, a, b);
}

/// A decimal read from text, value num / 10^scale, exactly.
struct Decimal {
  const char* text;
  std::int64_t num;
  int scale;
};

constexpr Decimal kDecimals[] = {
    {"0.1", 1, 1},   {"0.2", 2, 1},  {"0.3", 3, 1},   {"1.7", 17, 1},   {"-3.3", -33, 1},        {"123.456", 123456, 3},
    {"0.001", 1, 3}, {"2.5", 25, 1}, {"-0.7", -7, 1}, {"9.99", 999, 2}, {"0.123456", 123456, 6}, {"-42.42", -4242, 2},
};

i128 pow10(int k) noexcept {
  i128 r = 1;
  for (int i = 0; i < k; ++i) r *= 10;
  return r;
}

int bit_length(i128 v) noexcept {
  if (v < 0) v = -v;
  int n = 0;
  while (v != 0 && n < 128) {
    v >>= 1;
    ++n;
  }
  return n;
}

/// Exact sign of d - p/q for finite d and q > 0; aborts when an operand is too
/// large for 128-bit arithmetic (never for the decimals below).
int cmp_exact(double d, i128 p, i128 q) noexcept {
  if (d == 0.0) return p > 0 ? -1 : (p < 0 ? 1 : 0);
  int e = 0;
  const double m = std::frexp(d, &e);  // d = m 2^e, 0.5 <= |m| < 1
  const auto mant = static_cast<std::int64_t>(std::ldexp(m, 53));
  e -= 53;  // d = mant 2^e exactly
  i128 lhs = static_cast<i128>(mant) * q;
  i128 rhs = p;
  i128& shifted = e >= 0 ? lhs : rhs;
  const int shift = e >= 0 ? e : -e;
  if (shifted != 0 && bit_length(shifted) + shift > 125) std::abort();  // outside what this check handles
  shifted <<= shift;
  return lhs < rhs ? -1 : (lhs > rhs ? 1 : 0);
}

/// True when p/q lies in x (exactly).
bool encloses(const Interval& x, i128 p, i128 q) noexcept {
  return !x.is_empty() && cmp_exact(x.lb(), p, q) <= 0 && cmp_exact(x.ub(), p, q) >= 0;
}

/// The tightest enclosure of a decimal written in text that the consumer can make:
/// the parsed double widened by one ulp on each side.
Interval from_text(const char* text) noexcept {
  const double x = std::strtod(text, nullptr);
  return Interval(boundloc::rnd::next_down(x), boundloc::rnd::next_up(x));
}

void check_decimals() noexcept {
  constexpr int n = sizeof(kDecimals) / sizeof(kDecimals[0]);
  Interval total(0.0);
  i128 total_num = 0;
  const i128 total_den = pow10(6);
  for (int i = 0; i < n; ++i) {
    const Decimal& a = kDecimals[i];
    const Interval x = from_text(a.text);
    const i128 qa = pow10(a.scale);
    expect(encloses(x, a.num, qa), "decimal enclosure contains the decimal", x.lb(), x.ub());
    total = total + x;
    total_num += a.num * (total_den / qa);
    for (int j = 0; j < n; ++j) {
      const Decimal& b = kDecimals[j];
      const Interval y = from_text(b.text);
      const i128 qb = pow10(b.scale);
      const Interval s = x + y, d = x - y, p = x * y;
      expect(encloses(s, a.num * qb + b.num * qa, qa * qb), "sum of decimals", s.lb(), s.ub());
      expect(encloses(d, a.num * qb - b.num * qa, qa * qb), "difference of decimals", d.lb(), d.ub());
      expect(encloses(p, a.num * b.num, qa * qb), "product of decimals", p.lb(), p.ub());
      const Interval back = (x + y) - y;  // cancellation: must still contain a
      expect(encloses(back, a.num, qa), "(a + b) - b contains a", back.lb(), back.ub());
      if (b.num != 0) {
        const Interval q = x / y;  // a/b = (num_a qb) / (qa num_b), sign into the numerator
        const i128 qn = b.num < 0 ? -(a.num * qb) : a.num * qb;
        const i128 qd = b.num < 0 ? -(qa * b.num) : qa * b.num;
        expect(encloses(q, qn, qd), "quotient of decimals", q.lb(), q.ub());
      }
    }
  }
  expect(encloses(total, total_num, total_den), "running sum of all decimals", total.lb(), total.ub());
  const Interval s = sqrt(from_text("2.25"));  // sqrt(9/4) = 3/2
  expect(encloses(s, 3, 2), "sqrt(2.25) contains 1.5", s.lb(), s.ub());
}

/// Pseudo-random doubles, deterministic (64-bit LCG), spread over many binades.
double next_double(std::uint64_t& state) noexcept {
  state = state * 6364136223846793005ull + 1442695040888963407ull;
  const double m = static_cast<double>(state >> 11) * 0x1p-53;  // [0, 1)
  const int e = static_cast<int>((state >> 3) % 41u) - 20;      // 2^-20 .. 2^20
  return ((state & 1u) ? -1.0 : 1.0) * std::ldexp(0.5 + 0.5 * m, e);
}

/// lb <= s + t <= ub exactly, where s = fl(exact) and t the exact error (|t| <= ulp(s)/2).
bool encloses_pair(const Interval& x, double s, double t) noexcept {
  const bool lo_ok = x.lb() < s || (x.lb() == s && t >= 0.0);
  const bool hi_ok = x.ub() > s || (x.ub() == s && t <= 0.0);
  return lo_ok && hi_ok;
}

void check_error_free() noexcept {
  std::uint64_t state = 20261212u;
  int bad_sum = 0, bad_mul = 0;
  double bad_a = 0.0, bad_b = 0.0;
  constexpr int kSamples = 20000;
  for (int i = 0; i < kSamples; ++i) {
    const double a = next_double(state), b = next_double(state);
    // TwoSum (Knuth): s + t == a + b exactly under IEEE round to nearest.
    const double s = a + b;
    const double bb = s - a;
    const double t = (a - (s - bb)) + (b - bb);
    if (!encloses_pair(Interval(a) + Interval(b), s, t)) {
      ++bad_sum;
      bad_a = a;
      bad_b = b;
    }
    // Product error by an explicit fused multiply-add: p + e == a * b exactly.
    const double p = a * b;
    const double e = std::fma(a, b, -p);
    if (!encloses_pair(Interval(a) * Interval(b), p, e)) {
      ++bad_mul;
      bad_a = a;
      bad_b = b;
    }
  }
  expect(bad_sum == 0, "point sums enclose the exact sum (20000 pairs)", bad_a, bad_b);
  expect(bad_mul == 0, "point products enclose the exact product (20000 pairs)", bad_a, bad_b);
}

void check_elementary() noexcept {
  const char* inputs[] = {"0.1",   "0.5",     "1",     "1.5707963267948966", "3.14159", "-2.7", "10.25",
                          "100.1", "-1000.5", "0.001", "6.283185307179586",  "25"};
  for (const char* text : inputs) {
    const double x = std::strtod(text, nullptr);
    const auto xl = static_cast<long double>(x);
    const Interval xi(x);
    const Interval s = sin(xi), c = cos(xi), ex = exp(Interval(x / 100.0)), at = atan(xi);
    const long double rs = std::sin(xl), rc = std::cos(xl), rex = std::exp(static_cast<long double>(x / 100.0)),
                      rat = std::atan(xl);
    expect(s.lb() <= rs && rs <= s.ub(), "sin encloses sinl", x, s.diam());
    expect(c.lb() <= rc && rc <= c.ub(), "cos encloses cosl", x, c.diam());
    expect(ex.lb() <= rex && rex <= ex.ub(), "exp encloses expl", x, ex.diam());
    expect(at.lb() <= rat && rat <= at.ub(), "atan encloses atanl", x, at.diam());
    if (x > 0.0) {
      const Interval lg = log(xi);
      const long double rlg = std::log(xl);
      expect(lg.lb() <= rlg && rlg <= lg.ub(), "log encloses logl", x, lg.diam());
    }
    // A decimal input as an interval: sin over it must contain sin of both ends.
    const Interval xd = from_text(text), sd = sin(xd);
    const long double r_lo = std::sin(static_cast<long double>(xd.lb()));
    const long double r_hi = std::sin(static_cast<long double>(xd.ub()));
    expect(sd.lb() <= r_lo && r_lo <= sd.ub() && sd.lb() <= r_hi && r_hi <= sd.ub(), "sin of a decimal enclosure", x,
           sd.diam());
  }
  const Interval sp = sin(boundloc::kPi), cp = cos(boundloc::kPi), s2 = sin(Interval(0.0, 7.0));
  expect(sp.contains(0.0), "sin(pi) contains 0", sp.lb(), sp.ub());
  expect(cp.contains(-1.0), "cos(pi) contains -1", cp.lb(), cp.ub());
  expect(s2.lb() == -1.0 && s2.ub() == 1.0, "sin([0, 7]) is [-1, 1]", s2.lb(), s2.ub());
}

/// Special values: these are what -ffinite-math-only would silently remove.
void check_special_values() noexcept {
  const double nan = std::strtod("nan", nullptr);
  const double inf = std::strtod("inf", nullptr);
  expect(std::isnan(nan), "isnan(NaN) still works", nan, 0.0);
  expect(Interval(nan).is_empty(), "Interval(NaN) is empty", nan, 0.0);
  expect(Interval(2.0, nan).is_empty(), "Interval(2, NaN) is empty", 2.0, nan);
  expect(Interval(3.0, 1.0).is_empty(), "reversed interval is empty", 3.0, 1.0);
  const Interval q = Interval(1.0, 2.0) / Interval(0.0, 1.0);
  expect(q.lb() <= 1.0 && q.ub() == inf, "[1,2] / [0,1] is [1, +inf]", q.lb(), q.ub());
  const Interval big = Interval(0x1.fffffffffffffp+1023) + Interval(0x1.fffffffffffffp+1023);
  expect(big.ub() == inf && big.lb() > 1e308, "overflow keeps the enclosure", big.lb(), big.ub());
  const Interval tiny = Interval(0x1p-1074) * Interval(0.5);  // exact 2^-1075, underflows
  expect(tiny.lb() <= 0.0 && tiny.ub() >= 0x1p-1074, "underflow keeps the enclosure", tiny.lb(), tiny.ub());
}

/// The exported -ffp-contract=off reached this translation unit: a*a - b is not
/// fused into one fma (which would keep the 2^-60 that separate roundings lose).
void check_no_contraction() noexcept {
  const double a = std::strtod("1.000000000931322574615478515625", nullptr);  // 1 + 2^-30
  const double b = std::strtod("1.00000000186264514923095703125", nullptr);   // 1 + 2^-29
  const double r = a * a - b;
  expect(r == 0.0, "a*a - b not contracted (exported -ffp-contract=off applies)", r, 0x1p-60);
}

}  // namespace

CheckCounts run_rigour_checks() noexcept {
  g_counts = CheckCounts{};
  check_decimals();
  check_error_free();
  check_elementary();
  check_special_values();
  check_no_contraction();
  return g_counts;
}

}  // namespace consumer
