// SPDX-License-Identifier: Apache-2.0
// The contractors' fast outward operations (boundloc/interval_fast.hpp) against MPFI:
// each result must contain the oracle's enclosure of the exact range, and the kernel's
// own (tight) result, and be at most 3 ulp wider than the kernel's on each finite side
// (so a wrong fallback to the entire line or a missing widening both show). The
// widening step itself is checked against next_up / next_down on every binade's edges, and
// so is the kernel's libm widening (rnd::libm_up / libm_down, stepped on the bit pattern).
#include <algorithm>
#include <functional>

#include "boundloc/interval_fast.hpp"
#include "oracle.hpp"

namespace {
namespace fast_property {

using namespace boundloc;
using namespace boundloc::prop;

/// Ordinal distance of two doubles (capped), for the width checks.
std::int64_t ulps_between(double a, double b) {
  const __int128 d = static_cast<__int128>(ordinal(a)) - ordinal(b);
  const __int128 m = d < 0 ? -d : d;
  return m > 1000000 ? 1000000 : static_cast<std::int64_t>(m);
}

/// Edge intervals: zeros, subnormals, powers of two, the largest doubles, infinities.
std::vector<Interval> edges() {
  const double v[] = {0.0,  -0.0,    kDenorm,  -kDenorm,  0x1p-1022, -0x1p-1022, 0x1p-1021, 1.0,
                      -1.0, 0x1p-53, 0.5,      2.0,       3.0,       -3.0,       1e-300,    1e300,
                      kMax, -kMax,   0x1p1023, -0x1p1023, kInf,      -kInf};
  std::vector<Interval> e;
  for (double a : v)
    for (double b : v)
      if (a <= b && a != kInf && b != -kInf) e.push_back(Interval(a, b));
  e.push_back(Interval::empty());
  return e;
}

using BinF = std::function<Interval(const Interval&, const Interval&)>;
using BinO = std::function<Oracle(const Interval&, const Interval&)>;

/// Checks fast(a, b) against the oracle and the kernel for random and edge inputs.
void run(const char* name, const BinF& fast_op, const BinF& kernel_op, const BinO& oracle, long n) {
  Gen g(seed() ^ std::hash<std::string>{}(std::string("fast-") + name));
  Stats st(std::string("fast-") + name);
  long wider = 0, not_kernel = 0;
  auto one = [&](const Interval& a, const Interval& b) {
    const Interval f = fast_op(a, b), k = kernel_op(a, b);
    if (a.is_empty() || b.is_empty()) {  // the oracle's intervals cannot be empty: the kernel's rule
      EXPECT_EQ(f.is_empty(), k.is_empty()) << name << " " << str(a) << ", " << str(b);
      return true;
    }
    const bool ok = st.check(f, oracle(a, b), [&] { return str(a) + " , " + str(b); });
    if (!k.is_subset(f)) {
      if (++not_kernel <= 10)
        ADD_FAILURE() << name << ": fast " << str(f) << " misses kernel " << str(k) << " for " << str(a) << ", "
                      << str(b);
    } else if (!k.is_empty()) {
      const bool lo_far = std::isfinite(k.lb()) && ulps_between(f.lb(), k.lb()) > 3;
      const bool hi_far = std::isfinite(k.ub()) && ulps_between(f.ub(), k.ub()) > 3;
      if ((lo_far || hi_far) && ++wider <= 10)
        ADD_FAILURE() << name << ": fast " << str(f) << " more than 3 ulp wider than kernel " << str(k) << " for "
                      << str(a) << ", " << str(b);
    }
    return ok;
  };
  for (long i = 0; i < n; ++i)
    if (!one(g.interval(Profile::General), g.interval(Profile::General)) && st.failures() > 50) break;
  const std::vector<Interval> e = edges();
  for (const Interval& a : e)
    for (const Interval& b : e) one(a, b);
  EXPECT_EQ(st.failures(), 0);
  EXPECT_EQ(not_kernel, 0);
  EXPECT_EQ(wider, 0);
  std::printf("[fast] %s: %ld random inputs and %zu edge pairs checked\n", name, n, e.size() * e.size());
}

template <int (*F)(mpfi_ptr, mpfi_srcptr, mpfi_srcptr)>
Oracle mpfi_bin(const Interval& a, const Interval& b) {
  Mi x(a), y(b), r;
  F(r.v, x.v, y.v);
  return Oracle::of(r);
}

/// MPFI's division where the divisor has a sign; else the kernel's own result, which is
/// what fast::div hands out there (the extended rules are the kernel's, checked elsewhere).
Oracle div_signed(const Interval& a, const Interval& b) {
  if (!(b.lb() > 0.0 || b.ub() < 0.0) || a.is_empty()) {
    const Interval k = a / b;
    return k.is_empty() ? Oracle::none() : Oracle::of(k.lb(), k.ub());
  }
  return mpfi_bin<mpfi_div>(a, b);
}

TEST(FastKernelProperty, WideningStepsPastTheNeighbour) {
  Gen g(seed() ^ 0xfa57);
  std::vector<double> xs = {0.0, -0.0, kDenorm, -kDenorm, 0x1p-1022, -0x1p-1022, 0x1p-1021, kMax, -kMax};
  for (int e = -1074; e <= 1023; ++e) {
    const double p = std::ldexp(1.0, e);
    for (double v : {p, -p, std::nextafter(p, 0.0), std::nextafter(p, kInf), -std::nextafter(p, 0.0)}) xs.push_back(v);
  }
  for (long i = 0; i < count(1000000); ++i) xs.push_back(g.value(Profile::General, false));
  long bad = 0;
  for (double x : xs) {
    const double u = fast::widen_up(x), d = fast::widen_down(x);
    // At least one step out, at most three (infinite beyond the largest double).
    auto up3 = [](double v) { return rnd::next_up(rnd::next_up(rnd::next_up(v))); };
    auto down3 = [](double v) { return rnd::next_down(rnd::next_down(rnd::next_down(v))); };
    const bool up_ok = u >= rnd::next_up(x) && (x == kMax || u <= up3(x));
    const bool down_ok = d <= rnd::next_down(x) && (x == -kMax || d >= down3(x));
    if (!(up_ok && down_ok) && ++bad <= 10)
      ADD_FAILURE() << "widen of " << Stats::hex(x) << ": up " << Stats::hex(u) << ", down " << Stats::hex(d);
    // The kernel's libm widening: exactly kLibmUlps steps of next_up / next_down.
    double lu = x, ld = x;
    for (int k = 0; k < rnd::kLibmUlps; ++k) {
      lu = rnd::next_up(lu);
      ld = rnd::next_down(ld);
    }
    if (!(rnd::libm_up(x) == lu && rnd::libm_down(x) == ld) && ++bad <= 10)
      ADD_FAILURE() << "libm widening of " << Stats::hex(x) << ": up " << Stats::hex(rnd::libm_up(x)) << ", down "
                    << Stats::hex(rnd::libm_down(x));
  }
  EXPECT_EQ(bad, 0);
  EXPECT_EQ(fast::widen_up(kInf), kInf);
  EXPECT_EQ(fast::widen_down(-kInf), -kInf);
  std::printf("[fast] widening: %zu doubles checked\n", xs.size());
}

TEST(FastKernelProperty, Add) {
  run(
      "add", [](const Interval& a, const Interval& b) { return fast::add(a, b); },
      [](const Interval& a, const Interval& b) { return a + b; }, mpfi_bin<mpfi_add>, count(1000000));
}
TEST(FastKernelProperty, Sub) {
  run(
      "sub", [](const Interval& a, const Interval& b) { return fast::sub(a, b); },
      [](const Interval& a, const Interval& b) { return a - b; }, mpfi_bin<mpfi_sub>, count(1000000));
}
TEST(FastKernelProperty, Mul) {
  run(
      "mul", [](const Interval& a, const Interval& b) { return fast::mul(a, b); },
      [](const Interval& a, const Interval& b) { return a * b; }, mpfi_bin<mpfi_mul>, count(1000000));
}
TEST(FastKernelProperty, MulByPoint) {
  run(
      "mul-point", [](const Interval& a, const Interval& b) { return fast::mul(a, b.lb()); },
      [](const Interval& a, const Interval& b) { return a * Interval(b.lb()); },
      [](const Interval& a, const Interval& b) {
        const Interval k(b.lb());
        return k.is_empty() ? Oracle::none() : mpfi_bin<mpfi_mul>(a, k);
      },
      count(1000000));
}
TEST(FastKernelProperty, Div) {
  run(
      "div", [](const Interval& a, const Interval& b) { return fast::div(a, b); },
      [](const Interval& a, const Interval& b) { return a / b; }, div_signed, count(1000000));
}
TEST(FastKernelProperty, SqrAndSqrt) {
  run(
      "sqr", [](const Interval& a, const Interval&) { return fast::sqr(a); },
      [](const Interval& a, const Interval&) { return sqr(a); },
      [](const Interval& a, const Interval&) {
        Mi x(a), r;
        if (a.is_empty()) return Oracle::none();
        mpfi_sqr(r.v, x.v);
        return Oracle::of(r);
      },
      count(300000));
  run(
      "sqrt", [](const Interval& a, const Interval&) { return fast::sqrt(a); },
      [](const Interval& a, const Interval&) { return sqrt(a); },
      [](const Interval& a, const Interval&) {
        const Interval d = intersect(a, Interval(0.0, kInf));
        if (d.is_empty()) return Oracle::none();
        Mi x(d), r;
        mpfi_sqrt(r.v, x.v);
        return Oracle::of(r);
      },
      count(300000));
}
TEST(FastKernelProperty, BwdSqrKeepsEveryRoot) {
  // x ∩ {v : v² ∈ z} must hold the kernel's bwd_sqr (which the backward tests check).
  Gen g(seed() ^ 0xb5);
  long bad = 0;
  for (long i = 0; i < count(300000); ++i) {
    const Interval z = g.interval(Profile::General), x0 = g.interval(Profile::General);
    Interval xk = x0, xf = x0;
    (void)bwd_sqr(z, xk);
    const bool okf = fast::bwd_sqr(z, xf);
    if ((!xk.is_subset(xf) || okf == xf.is_empty()) && ++bad <= 10)
      ADD_FAILURE() << "bwd_sqr " << str(z) << " on " << str(x0) << ": fast " << str(xf) << ", kernel " << str(xk);
  }
  EXPECT_EQ(bad, 0);
}

TEST(FastKernelProperty, CosSinOfSumHoldsTheExactValues) {
  // cos(a + b), sin(a + b) in 2200-bit MPFR (a + b exact there, whatever the exponents)
  // must lie in the enclosures, for yaw-like angles, angles near multiples of pi/2 and large ones.
  Gen g(seed() ^ 0x5a5a);
  mpfr_t x, y, r;
  mpfr_inits2(2200, x, y, r, static_cast<mpfr_ptr>(nullptr));
  long bad = 0;
  const long n = count(20000);  // about 5 s: the huge angles need all 2200 bits
  for (long i = 0; i < n; ++i) {
    const int k = g.irange(0, 9);
    const double a = k < 5 ? g.uni(-7.0, 7.0) : (k < 8 ? g.near_half_pi_multiple() : g.value(Profile::Trig, false));
    const double b = k % 2 == 0 ? g.uni(-1.6, 1.6) : g.near_half_pi_multiple();
    Interval c, s;
    fast::cos_sin_of_sum(std::cos(a), std::sin(a), std::cos(b), std::sin(b), c, s);
    mpfr_set_d(x, a, MPFR_RNDN);
    mpfr_set_d(y, b, MPFR_RNDN);
    mpfr_add(x, x, y, MPFR_RNDN);  // exact: 2200 bits span every pair of exponents
    mpfr_cos(r, x, MPFR_RNDN);
    const bool c_ok = mpfr_cmp_d(r, c.lb()) >= 0 && mpfr_cmp_d(r, c.ub()) <= 0;
    mpfr_sin(r, x, MPFR_RNDN);
    const bool s_ok = mpfr_cmp_d(r, s.lb()) >= 0 && mpfr_cmp_d(r, s.ub()) <= 0;
    if (!(c_ok && s_ok) && ++bad <= 10)
      ADD_FAILURE() << "cos_sin_of_sum(" << Stats::hex(a) << ", " << Stats::hex(b) << "): cos " << str(c) << ", sin "
                    << str(s);
    // Not loose either: the bound is 2e-14 per side.
    if ((c.diam() > 4.1e-14 || s.diam() > 4.1e-14) && ++bad <= 10) ADD_FAILURE() << "too wide";
  }
  mpfr_clears(x, y, r, static_cast<mpfr_ptr>(nullptr));
  EXPECT_EQ(bad, 0);
  std::printf("[fast] cos_sin_of_sum: %ld angle pairs checked\n", n);
}

}  // namespace fast_property
}  // namespace

namespace {
namespace fast_atan_property {

using namespace boundloc;
using namespace boundloc::prop;

TEST(FastKernelProperty, AtanLowerIsBelowTheExactAtan) {
  // atan(t) in 256-bit MPFR must be >= atan_lower(t), for t in the series' range (both
  // sides of kAtanSeriesMax), tiny and subnormal t, large t and the special values; and
  // within 2e-9 (the series' truncation) plus 8 ulp of it (a lost bound would show).
  Gen g(seed() ^ 0xa7a2);
  mpfr_t r;
  mpfr_init2(r, kPrec);
  long bad = 0;
  const long n = count(200000);
  const double specials[] = {0.0,
                             -0.0,
                             kDenorm,
                             0x1p-1022,
                             1e-300,
                             fast::kAtanSeriesMax,
                             std::nextafter(fast::kAtanSeriesMax, 0.0),
                             std::nextafter(fast::kAtanSeriesMax, 1.0),
                             1.0,
                             1e300,
                             kMax,
                             kInf};
  for (long i = 0; i < n; ++i) {
    double t;
    const int k = g.irange(0, 9);
    if (i < static_cast<long>(std::size(specials))) t = specials[i];
    else if (k < 5) t = g.uni(0.0, fast::kAtanSeriesMax);
    else if (k < 7) t = std::ldexp(g.uni(0.5, 1.0), g.irange(-1074, -3));  // tiny ones, subnormals too
    else if (k < 8) t = fast::kAtanSeriesMax * (1.0 + g.uni(-1e-12, 1e-12));
    else t = std::ldexp(g.uni(0.5, 1.0), g.irange(-3, 1023));
    const double lo = fast::atan_lower(t);
    mpfr_set_d(r, t, MPFR_RNDN);
    mpfr_atan(r, r, MPFR_RNDD);  // rounded down at 256 bits: below the exact atan by < 2^-256
    const bool below = mpfr_cmp_d(r, lo) > 0 || (t == 0.0 && lo == 0.0);
    const double exact = mpfr_get_d(r, MPFR_RNDN);
    const bool tight = exact - lo <= 2e-9 + 8.0 * (std::nextafter(exact, kInf) - exact);
    if (!(below && tight && lo >= 0.0) && ++bad <= 10)
      ADD_FAILURE() << "atan_lower(" << Stats::hex(t) << ") = " << Stats::hex(lo) << ", atan " << Stats::hex(exact)
                    << (below ? " (too loose)" : " (above the exact atan)");
  }
  for (double t : {-1.0, -kInf, std::numeric_limits<double>::quiet_NaN()}) EXPECT_EQ(fast::atan_lower(t), 0.0) << t;
  mpfr_clear(r);
  EXPECT_EQ(bad, 0);
  std::printf("[fast] atan_lower: %ld arguments checked\n", n);
}

}  // namespace fast_atan_property
}  // namespace
