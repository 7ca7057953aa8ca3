// SPDX-License-Identifier: Apache-2.0
// Angle intervals modulo 2 pi (interval_angle.hpp): intersection, canonical form,
// containment; exhaustive checks against a dense sampling of the circle.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "boundloc/interval_angle.hpp"
#include "boundloc/problem.hpp"
#include "boundloc/result.hpp"

namespace boundloc {
namespace {

constexpr double kTau = 6.283185307179586;

TEST(IntersectYaw, WrapsRoundPiInsteadOfCuttingTheArc) {
  // The case: a prior of the whole circle met with 3.10 +- 0.2; truth -3.10.
  const Interval prior(-3.1416, 3.1416), autopilot(2.9, 3.3);
  const Interval r = intersect_yaw(prior, autopilot);
  EXPECT_TRUE(contains_yaw(r, -3.10)) << "[" << r.lb() << ", " << r.ub() << "]";
  EXPECT_TRUE(contains_yaw(r, 3.10));
  EXPECT_LE(r.diam(), autopilot.diam());
  // The plain intersection loses the truth.
  EXPECT_FALSE(contains_yaw(intersect(prior, autopilot), -3.10));
}

TEST(IntersectYaw, TwoArcsKeepBoth) {
  // [-3, 3] and [2.5, 3.9] share [2.5, 3] and [3.9 - 2pi, -3] = [-2.383, -3]... as arcs:
  // [2.5, 3] and [-3, -2.383] (i.e. [3.283, 3.9]). Every common angle must survive.
  const Interval a(-3.0, 3.0), b(2.5, 3.9);
  const Interval r = intersect_yaw(a, b);
  for (double t : {2.5, 2.8, 3.0, 3.3, 3.9, -2.4, -3.0}) EXPECT_TRUE(contains_yaw(r, t)) << t;
  EXPECT_FALSE(contains_yaw(r, 0.0));
  EXPECT_FALSE(contains_yaw(r, -1.0));
}

TEST(IntersectYaw, EmptyWhenDisjointOnTheCircle) {
  EXPECT_TRUE(intersect_yaw(Interval(0.1, 0.2), Interval(0.3 + kTau, 0.4 + kTau)).is_empty());
  EXPECT_TRUE(intersect_yaw(Interval(0.1, 0.2), Interval::empty()).is_empty());
  Interval a(1.0, 2.0);
  EXPECT_FALSE(narrow_yaw(a, Interval(-2.0, -1.5)));
  EXPECT_TRUE(a.is_empty());
}

TEST(IntersectYaw, AnyRepresentationGivesTheSameArc) {
  // [2.8, 3.6] and [-3.48, -2.68] say (nearly) the same; so do shifts by whole turns.
  const Interval r1 = intersect_yaw(Interval(2.8, 3.6), Interval(-3.0, -2.9));
  const Interval r2 = intersect_yaw(Interval(-3.48, -2.68), Interval(-3.0, -2.9));
  const Interval r3 = intersect_yaw(Interval(2.8 + 100 * kTau, 3.6 + 100 * kTau), Interval(-3.0, -2.9));
  for (double t : {-3.0, -2.95, -2.9}) {
    EXPECT_TRUE(contains_yaw(r1, t));
    EXPECT_TRUE(contains_yaw(r2, t));
    EXPECT_TRUE(contains_yaw(r3, t));
  }
  EXPECT_NEAR(r1.diam(), 0.1, 1e-9);
  EXPECT_NEAR(r2.diam(), 0.1, 1e-9);
  EXPECT_NEAR(r3.diam(), 0.1, 1e-9);
}

TEST(IntersectYaw, WholeCircleAndUnboundedLeaveTheOther) {
  EXPECT_EQ(intersect_yaw(Interval(-10.0, 10.0), Interval(1.0, 2.0)), Interval(1.0, 2.0));
  EXPECT_EQ(intersect_yaw(Interval(1.0, 2.0), Interval::entire()), Interval(1.0, 2.0));
  // Bounds beyond 1e15: a turn is below the spacing of doubles, nothing is cut.
  EXPECT_TRUE(contains_yaw(intersect_yaw(Interval(1e16, 1e16 + 4.0), Interval(0.0, 0.1)), 0.05));
}

/// Membership of an angle on a sampled circle: t in a (mod 2 pi), with a margin.
bool in_arc(const Interval& a, double t, double margin) {
  if (a.diam() >= kTau - margin) return true;
  const double d = std::remainder(t - a.lb(), kTau);
  const double u = d < -margin ? d + kTau : d;
  return u <= a.diam() + margin;
}

TEST(IntersectYaw, RandomArcsAgainstADenseCircle) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> pos(-20.0, 20.0), wid(0.0, 7.0), ang(-3.2, 3.2);
  int checked = 0;
  for (int i = 0; i < 3000; ++i) {
    const double la = pos(rng), lb = pos(rng);
    const Interval a(la, la + wid(rng)), b(lb, lb + wid(rng));
    const Interval r = intersect_yaw(a, b);
    EXPECT_LE(r.diam(), std::min(a.diam(), b.diam()) + 1e-12);
    for (int j = 0; j < 200; ++j) {
      const double t = ang(rng);
      // Every angle surely in both (1e-9 inside) must be kept.
      if (in_arc(a, t, -1e-9) && in_arc(b, t, -1e-9)) {
        ++checked;
        ASSERT_TRUE(contains_yaw(r, t)) << "a [" << a.lb() << ", " << a.ub() << "] b [" << b.lb() << ", " << b.ub()
                                        << "] r [" << r.lb() << ", " << r.ub() << "] t " << t;
      }
    }
  }
  std::printf("checked %d common angles\n", checked);
  EXPECT_GT(checked, 10000);
}

TEST(IntersectYaw, EndPointsOnTheBoundsSurvive) {
  // A truth exactly on a bound of both, in different representations.
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> ang(-3.14, 3.14), wid(0.01, 3.0);
  std::uniform_int_distribution<int> turns(-3, 3);
  for (int i = 0; i < 20000; ++i) {
    const double t = ang(rng);
    const Interval a = shift_turns(Interval(t, t + wid(rng)), turns(rng));
    const Interval b = shift_turns(Interval(t - wid(rng), t), turns(rng));
    ASSERT_TRUE(contains_yaw(a, t));
    ASSERT_TRUE(contains_yaw(b, t));
    ASSERT_TRUE(contains_yaw(intersect_yaw(a, b), t)) << i;
  }
}

TEST(CanonicalYaw, ShiftsByWholeTurnsOutward) {
  const Interval c = canonical_yaw(Interval(2.8, 3.6));
  EXPECT_LT(c.mid(), 0.0);
  EXPECT_TRUE(contains_yaw(c, 2.8));
  EXPECT_TRUE(contains_yaw(c, 3.6));
  EXPECT_TRUE(c.contains(2.8 - kTau));
  EXPECT_EQ(canonical_yaw(Interval(-1.0, 1.0)), Interval(-1.0, 1.0));
  EXPECT_EQ(canonical_yaw(Interval(-10.0, 10.0)), Interval::raw(-kPi.ub(), kPi.ub()));
  EXPECT_EQ(canonical_yaw(Interval(1e300, 1e300)), Interval::raw(-kPi.ub(), kPi.ub()));
  const Interval far = canonical_yaw(Interval(100.0, 100.5));
  EXPECT_LE(std::fabs(far.mid()), 3.2);
  EXPECT_TRUE(contains_yaw(far, 100.25));
}

TEST(ContainsYaw, ModuloTwoPi) {
  EXPECT_TRUE(contains_yaw(Interval(2.8, 3.6), -3.0));
  EXPECT_TRUE(contains_yaw(Interval(-3.48, -2.68), 3.0));
  EXPECT_FALSE(contains_yaw(Interval(2.8, 3.6), 0.0));
  EXPECT_FALSE(contains_yaw(Interval(2.8, 3.6), -2.0));
  EXPECT_TRUE(contains_yaw(Interval(-10, 10), 123.0));
  EXPECT_FALSE(contains_yaw(Interval::empty(), 0.0));
  EXPECT_FALSE(contains_yaw(Interval(0.0, 1.0), std::nan("")));
  EXPECT_TRUE(contains_yaw(Interval(1.0), 1.0));
  EXPECT_TRUE(contains_yaw(Interval(1.0 + 7 * kTau, 1.1 + 7 * kTau), 1.05));
}

TEST(ContainsPose, PoseBoxAndSubpavingBoxModuloTwoPi) {
  PoseBox b(std::array<Interval, 6>{Interval(0, 1), Interval(0, 1), Interval(0, 1), Interval(-0.1, 0.1),
                                    Interval(-0.1, 0.1), Interval(3.0, 3.3)});
  const Pose p{0.5, 0.5, 0.5, 0.0, 0.0, -3.0};
  EXPECT_FALSE(b.contains(p));
  EXPECT_TRUE(contains_pose(b, p));
  Pose q = p;
  q[pose::kRoll] = 0.2;
  EXPECT_FALSE(contains_pose(b, q));
  const XyYawBox xy(std::array<Interval, 3>{Interval(0, 1), Interval(0, 1), Interval(3.0, 3.3)});
  EXPECT_TRUE(contains_pose(xy, p));
  RobotResult rr;
  rr.hull = b;
  ASSERT_TRUE(rr.boxes.push_back(xy));
  EXPECT_TRUE(rr.contains(p));
  rr.boxes.clear();
  EXPECT_FALSE(rr.contains(p));
}

TEST(YawDistance, OnTheCircle) {
  EXPECT_NEAR(yaw_distance(3.13, -3.13), kTau - 6.26, 1e-12);
  EXPECT_NEAR(yaw_distance(0.0, 3.13), 3.13, 1e-12);
  EXPECT_NEAR(yaw_distance(1.0, 1.0 + 3 * kTau), 0.0, 1e-12);
}

}  // namespace
}  // namespace boundloc
