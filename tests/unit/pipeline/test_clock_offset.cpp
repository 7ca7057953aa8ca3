// SPDX-License-Identifier: Apache-2.0
// The clock offset interval of two-way time transfers: the true offset stays inside for
// any delays (asymmetric, zero, long holds) and any drift up to the bound, exactly at it
// included; a drift beyond the bound can escape, and the interval widens as configured.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "boundloc/pipeline/clock_offset.hpp"
#include "support/alloc_guard.hpp"

namespace boundloc::pipeline {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr int kDraws = 200;
#else
constexpr int kDraws = 2000;
#endif

/// A teammate's clock: B(t) = b0 + (1 + drift) (t - t0) at own (real) time t, in µs.
struct Teammate {
  double b0, t0, drift;
  [[nodiscard]] double at(double t) const { return b0 + (1.0 + drift) * (t - t0); }
  /// Own time at which B reads b.
  [[nodiscard]] double own(double b) const { return t0 + (b - b0) / (1.0 + drift); }
};
std::uint64_t reading(double v) { return static_cast<std::uint64_t>(std::floor(v)); }

/// One transfer starting at own time a1 with the given delays (µs): stamps as the node takes
/// them (t1 before sending, t2 and t4 after arrival, t3 before sending the reply).
ClockTransfer transfer(const Teammate& b, double a1, double d_out, double hold, double d_back, double read_lag) {
  ClockTransfer x;
  x.t1_us = reading(a1);
  const double a2 = a1 + d_out;
  x.t2_us = reading(b.at(a2 + read_lag));
  const double a3 = a2 + read_lag + hold;
  x.t3_us = reading(b.at(a3));
  x.t4_us = reading(a3 + d_back + read_lag);
  return x;
}

TEST(ClockOffset, TrueOffsetInsideForAsymmetricDelaysAndDriftAtTheBound) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const double ppm = 100.0;
  int checks = 0, at_bound = 0;
  double max_width_us = 0;
  for (int k = 0; k < kDraws; ++k) {
    // GIVEN a teammate with an offset of up to +-0.5 s and a drift within, or exactly at, the bound
    const int kind = k % 3;
    const double drift = kind == 0 ? ppm * 1e-6 : kind == 1 ? -ppm * 1e-6 : (2 * U(rng) - 1) * ppm * 1e-6;
    at_bound += kind < 2;
    const Teammate b{1e9 + (2 * U(rng) - 1) * 5e5 + U(rng), 1e9, drift};
    ClockOffset off(ppm);
    double a = 1e9 + 1e6 * U(rng);
    for (int n = 0; n < 20; ++n) {
      // WHEN transfers with one-way delays from 0 to 80 ms (each way drawn apart), holds up
      // to 2 s and reads up to 3 ms late are added, some far apart in time
      const double d_out = U(rng) < 0.2 ? 0.0 : 80'000 * U(rng), d_back = U(rng) < 0.2 ? 0.0 : 80'000 * U(rng);
      const ClockTransfer x = transfer(b, a, d_out, 2e6 * U(rng), d_back, 3'000 * U(rng));
      ASSERT_NE(off.add(x), ClockUpdate::Rejected);
      // THEN the offset at own times before, at and long after the transfer is inside,
      // and the own time of a teammate reading is inside its mapped window
      for (const double dt : {-1e6, 0.0, 5e4, 1e6, 3e7, 1e9}) {
        const double t = std::floor(static_cast<double>(x.t4_us) + dt);
        std::int64_t lo = 0, hi = 0;
        ASSERT_TRUE(off.offset_at(static_cast<std::uint64_t>(t), lo, hi));
        const double theta = b.at(t) - t;
        ASSERT_LE(static_cast<double>(lo), theta) << "draw " << k << " transfer " << n << " dt " << dt;
        ASSERT_GE(static_cast<double>(hi), theta) << "draw " << k << " transfer " << n << " dt " << dt;
        if (dt == 0.0) max_width_us = std::max(max_width_us, static_cast<double>(hi - lo));
        const double t_true = t + 0.37;  // the teammate reads s at a non-integer own instant
        const std::uint64_t s = reading(b.at(t_true));
        std::uint64_t own_lo = 0, own_hi = 0;
        ASSERT_TRUE(off.to_own(s, s + 10, own_lo, own_hi));
        ASSERT_LE(static_cast<double>(own_lo), t_true);
        ASSERT_GE(static_cast<double>(own_hi), t_true);
        ++checks;
      }
      a = static_cast<double>(x.t4_us) + (U(rng) < 0.3 ? 1e8 * U(rng) : 1e5 * U(rng));
    }
  }
  std::printf(
      "clock offset: %d draws (%d with the drift exactly at +-%.0f ppm), %d checks, widest interval at a "
      "transfer %.0f us\n",
      kDraws, at_bound, ppm, checks, max_width_us);
}

TEST(ClockOffset, IntervalIsTheRoundTripLessTheHold) {
  // GIVEN a teammate exactly 0.5 s ahead, no drift, 3 ms out, 40 ms hold, 9 ms back
  ClockOffset off(0.0);
  const ClockTransfer x{1'000'000, 1'503'000, 1'543'000, 1'052'000};
  // WHEN the transfer is added
  ASSERT_EQ(off.add(x), ClockUpdate::Taken);
  // THEN theta lies in [t3 - t4 - 1, t2 - t1 + 1] = [490'999, 503'001] at any time
  std::int64_t lo = 0, hi = 0;
  ASSERT_TRUE(off.offset_at(5'000'000'000, lo, hi));
  EXPECT_EQ(lo, 490'999);
  EXPECT_EQ(hi, 503'001);
}

TEST(ClockOffset, WidensByTheDriftBoundTimesTheTimeSince) {
  // GIVEN a transfer at own time 1 s with a 100 ppm bound
  ClockOffset off(100.0);
  ASSERT_EQ(off.add({1'000'000, 1'503'000, 1'543'000, 1'052'000}), ClockUpdate::Taken);
  std::int64_t lo0 = 0, hi0 = 0, lo = 0, hi = 0;
  ASSERT_TRUE(off.offset_at(1'052'001, lo0, hi0));
  // WHEN 1000 s pass THEN each side moves out by 100 ppm of the time since the transfer's start
  ASSERT_TRUE(off.offset_at(1'001'000'000, lo, hi));
  EXPECT_GE(hi - 503'001, 100'000);  // ceil(1e-4 * 1'000'000'000), the rate rounded up
  EXPECT_LE(hi - 503'001, 100'001);
  EXPECT_GE(490'999 - lo, 100'000);
  EXPECT_LE(490'999 - lo, 100'001);
  EXPECT_GT(lo0, 490'999 - 10);
  // AND a teammate drifting 300 ppm (beyond the bound) leaves the interval
  const Teammate b{1e6 + 0.5e6, 1e6, 300e-6};
  ClockOffset tight(100.0);
  ASSERT_NE(tight.add(transfer(b, 1e6, 1'000, 10'000, 1'000, 0)), ClockUpdate::Rejected);
  const double t = 1e6 + 1e9;
  ASSERT_TRUE(tight.offset_at(static_cast<std::uint64_t>(t), lo, hi));
  const double theta = b.at(t) - t;
  EXPECT_GT(theta, static_cast<double>(hi)) << "300 ppm for 1000 s is 0.3 s; the bound allows 0.1 s";
  // while with the bound at 300 ppm it is inside
  ClockOffset wide(300.0);
  ASSERT_NE(wide.add(transfer(b, 1e6, 1'000, 10'000, 1'000, 0)), ClockUpdate::Rejected);
  ASSERT_TRUE(wide.offset_at(static_cast<std::uint64_t>(t), lo, hi));
  EXPECT_LE(static_cast<double>(lo), theta);
  EXPECT_GE(static_cast<double>(hi), theta);
}

TEST(ClockOffset, KeepsTheTighterSideAndResetsOnAJump) {
  ClockOffset off(100.0);
  // GIVEN a loose transfer (wide round trip) then a tight one, a second later
  ASSERT_EQ(off.add({1'000'000, 1'560'000, 1'580'000, 1'100'000}), ClockUpdate::Taken);
  ASSERT_EQ(off.add({2'000'000, 2'501'000, 2'502'000, 2'003'000}), ClockUpdate::Taken);
  std::int64_t lo = 0, hi = 0;
  ASSERT_TRUE(off.offset_at(2'003'001, lo, hi));
  // THEN the interval is the tight one's, widened only by its own span
  EXPECT_EQ(lo, 2'502'000 - 2'003'000 - 1 - 1);  // ceil(1e-4 * 3001)
  EXPECT_EQ(hi, 2'501'000 - 2'000'000 + 1 + 1);
  // WHEN a later loose transfer comes THEN the tight bounds stay (they are still tighter)
  ASSERT_EQ(off.add({3'000'000, 3'550'000, 3'560'000, 3'100'000}), ClockUpdate::Taken);
  ASSERT_TRUE(off.offset_at(3'100'001, lo, hi));
  EXPECT_EQ(hi, 501'001 + 111);  // ceil(1e-4 * 1'100'001)
  // WHEN the teammate's clock jumps by 10 s THEN the transfer replaces the contradicted bounds
  EXPECT_EQ(off.add({4'000'000, 14'501'000, 14'502'000, 4'003'000}), ClockUpdate::Reset);
  ASSERT_TRUE(off.offset_at(4'003'001, lo, hi));
  EXPECT_EQ(lo, 10'498'999 - 1);
  // AND impossible stamps are rejected
  EXPECT_EQ(off.add({5'000'000, 1, 2, 4'999'999}), ClockUpdate::Rejected);  // t1 > t4
  EXPECT_EQ(off.add({5'000'000, 3, 2, 5'000'100}), ClockUpdate::Rejected);  // t2 > t3
}

TEST(ClockOffset, UnknownUntilATransferAndUnusableBound) {
  ClockOffset off(100.0);
  std::int64_t lo = 0, hi = 0;
  std::uint64_t a = 0, b = 0;
  EXPECT_FALSE(off.known());
  EXPECT_FALSE(off.offset_at(1'000, lo, hi));
  EXPECT_FALSE(off.to_own(1'000, 2'000, a, b));
  for (const double bad : {-1.0, std::nan(""), std::numeric_limits<double>::infinity(), 2e5}) {
    ClockOffset x(bad);
    EXPECT_EQ(x.add({1'000'000, 1'503'000, 1'543'000, 1'052'000}), ClockUpdate::Rejected) << bad;
    EXPECT_FALSE(x.known());
  }
  // A window that would start before the own clock's origin is not mapped.
  ASSERT_EQ(off.add({1'000'000, 5'000'000, 5'001'000, 1'002'000}), ClockUpdate::Taken);
  EXPECT_FALSE(off.to_own(1'000'000, 1'001'000, a, b));
  EXPECT_TRUE(off.to_own(5'000'000, 5'001'000, a, b));
}

TEST(ClockOffset, NeedsNoHeap) {
  test::AllocGuard g;
  ClockOffset off(50.0);
  std::uint64_t a = 0, b = 0;
  for (std::uint64_t k = 0; k < 100; ++k) {
    (void)off.add({1'000'000 + k * 100'000, 1'503'000 + k * 100'000, 1'513'000 + k * 100'000, 1'020'000 + k * 100'000});
    (void)off.to_own(1'600'000 + k * 100'000, 1'605'000 + k * 100'000, a, b);
  }
  EXPECT_EQ(g.count(), 0u);
}

}  // namespace
}  // namespace boundloc::pipeline
