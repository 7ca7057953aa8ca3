// SPDX-License-Identifier: Apache-2.0
// decimal_enclosure(): the tightest interval of doubles around a decimal's real value.
#include <gtest/gtest.h>

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include "boundloc/decimal.hpp"

#ifdef BOUNDLOC_HAVE_MPFR
#include <mpfr.h>
#endif

using boundloc::DecimalError;
using boundloc::Interval;
namespace rnd = boundloc::rnd;

namespace {

Interval read(const std::string& s) {
  Interval out = Interval::empty();
  EXPECT_EQ(boundloc::decimal_enclosure(s, out), DecimalError::Ok) << s;
  return out;
}

bool is_point(const Interval& a) { return a.lb() == a.ub(); }

#if defined(__SANITIZE_ADDRESS__)
constexpr int kDraws = 4000;
#else
constexpr int kDraws = 40000;
#endif

}  // namespace

TEST(Decimal, OneTenthIsTheOneUlpIntervalAroundIt) {
  const Interval a = read("0.1");
  // The double 0.1 is 0.1000000000000000055511151231257827 > 1/10.
  EXPECT_EQ(a.ub(), 0.1);
  EXPECT_EQ(a.lb(), rnd::next_down(0.1));
  EXPECT_EQ(read("-0.1").lb(), -0.1);
  EXPECT_EQ(read("-0.1").ub(), -rnd::next_down(0.1));
  EXPECT_EQ(read("1e-1").lb(), a.lb());
  EXPECT_EQ(read("+.1").ub(), a.ub());
  EXPECT_EQ(read("0.10000").ub(), a.ub());
}

TEST(Decimal, ExactDecimalsStayPoints) {
  for (const char* s : {"0.5", "3", "-2.25", "1e22", "0.000244140625", "4503599627370497", "0", "-0", "0.0e99999999",
                        "5.", ".5", "1E+2"}) {
    const Interval a = read(s);
    EXPECT_TRUE(is_point(a)) << s;
    EXPECT_EQ(a.lb(), std::strtod(s, nullptr)) << s;
  }
  EXPECT_FALSE(is_point(read("1e23")));
  EXPECT_FALSE(is_point(read("9007199254740993")));  // 2^53 + 1
}

TEST(Decimal, EveryDoublePrintedExactlyIsAPointAndOneMoreDigitIsNot) {
  std::mt19937_64 gen(12);
  char buf[1100];
  int n = 0;
  for (int i = 0; i < kDraws / 10; ++i) {
    double x = std::bit_cast<double>(gen());
    if (!std::isfinite(x)) continue;
    std::snprintf(buf, sizeof buf, "%.800e", x);  // glibc prints the exact expansion
    const Interval a = read(buf);
    ASSERT_TRUE(is_point(a) && a.lb() == x) << buf;
    // Append a nonzero digit to the mantissa: strictly beyond x in magnitude.
    std::string s(buf);
    s.insert(s.find('e'), "1");
    const Interval b = read(s);
    ASSERT_EQ(b.ub() - b.lb() > 0.0, true) << s;
    if (x > 0) {
      ASSERT_TRUE(b.lb() == x && b.ub() == rnd::next_up(x)) << s;
    } else if (x < 0) {
      ASSERT_TRUE(b.ub() == x && b.lb() == rnd::next_down(x)) << s;
    }
    ++n;
  }
  std::printf("exact expansions checked: %d\n", n);
}

TEST(Decimal, UnderflowAndSubnormals) {
  const double tiny = std::numeric_limits<double>::denorm_min();
  Interval a = read("1e-400");
  EXPECT_EQ(a.lb(), 0.0);
  EXPECT_EQ(a.ub(), tiny);
  a = read("-1e-99999999999999999");
  EXPECT_EQ(a.lb(), -tiny);
  EXPECT_EQ(a.ub(), 0.0);
  a = read("4.9406564584124654e-324");  // not exactly 2^-1074
  EXPECT_FALSE(is_point(a));
  EXPECT_TRUE(a.lb() <= tiny && tiny <= a.ub());
  a = read("3e-324");  // between 0 and 2^-1074
  EXPECT_EQ(a.lb(), 0.0);
  EXPECT_EQ(a.ub(), tiny);
}

TEST(Decimal, RejectsWhatIsNotADecimalOrTooLarge) {
  Interval a;
  for (const char* s :
       {"", "+", "-", ".", "1e", "1e+", "inf", "nan", "0x1p3", " 1", "1 ", "1..2", "--1", "1e5.5", "e5", "1,5", "\xff"})
    EXPECT_EQ(boundloc::decimal_enclosure(s, a), DecimalError::Syntax) << s;
  for (const char* s : {"1e999", "-1e309", "1.8e308", "1e99999999999999999999"})
    EXPECT_EQ(boundloc::decimal_enclosure(s, a), DecimalError::OutOfRange) << s;
}

TEST(Decimal, Integers) {
  EXPECT_TRUE(is_point(boundloc::integer_enclosure(9007199254740992LL)));
  const Interval a = boundloc::integer_enclosure(9007199254740993LL);
  EXPECT_EQ(a.lb(), 9007199254740992.0);
  EXPECT_EQ(a.ub(), 9007199254740994.0);
  EXPECT_FALSE(is_point(boundloc::integer_enclosure(std::numeric_limits<unsigned long long>::max())));
  EXPECT_TRUE(is_point(boundloc::integer_enclosure(-42LL)));
}

#ifdef BOUNDLOC_HAVE_MPFR
namespace {
// lo and hi must be MPFR's correctly rounded down / up values at 53 bits (the
// tightest enclosure), checked in MPFR's normal range (subnormals above).
void check_against_mpfr(const std::string& s) {
  mpfr_t d, u;
  mpfr_inits2(53, d, u, static_cast<mpfr_ptr>(nullptr));
  ASSERT_EQ(mpfr_set_str(d, s.c_str(), 10, MPFR_RNDD), 0) << s;
  ASSERT_EQ(mpfr_set_str(u, s.c_str(), 10, MPFR_RNDU), 0) << s;
  const Interval a = read(s);
  EXPECT_EQ(a.lb(), mpfr_get_d(d, MPFR_RNDN)) << s;
  EXPECT_EQ(a.ub(), mpfr_get_d(u, MPFR_RNDN)) << s;
  EXPECT_TRUE(a.lb() == a.ub() || a.ub() == rnd::next_up(a.lb())) << s;  // at most one ulp
  mpfr_clears(d, u, static_cast<mpfr_ptr>(nullptr));
}
}  // namespace

TEST(Decimal, OneTenthContainsTheRealOneTenth) {
  mpfr_t tenth;
  mpfr_init2(tenth, 2000);
  mpfr_set_str(tenth, "0.1", 10, MPFR_RNDN);
  const Interval a = read("0.1");
  EXPECT_LT(mpfr_cmp_d(tenth, a.ub()), 0);
  EXPECT_GT(mpfr_cmp_d(tenth, a.lb()), 0);
  mpfr_clear(tenth);
  check_against_mpfr("0.1");
}

TEST(Decimal, RandomDecimalsMatchMpfrDirectedRounding) {
  const std::uint64_t seed = std::random_device{}();
  std::printf("seed %" PRIu64 " (replay: set it in this test), %d draws\n", seed, kDraws);
  std::mt19937_64 gen(seed);
  for (int i = 0; i < kDraws; ++i) {
    std::string s = gen() % 2 ? "-" : "";
    const int n = 1 + static_cast<int>(gen() % (i % 50 == 0 ? 900 : 25));
    const int point = static_cast<int>(gen() % static_cast<std::uint64_t>(n + 1));
    for (int k = 0; k < n; ++k) {
      if (k == point) s += '.';
      s += static_cast<char>('0' + gen() % 10);
    }
    const int e = static_cast<int>(gen() % 601) - 300 - point;  // magnitude about 10^-300 .. 10^300
    s += "e" + std::to_string(e);
    check_against_mpfr(s);
    if (::testing::Test::HasFailure()) {
      std::printf("failed on %s (seed %" PRIu64 ")\n", s.c_str(), seed);
      return;
    }
  }
}
#endif
