// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>

#include "boundloc/estimate.hpp"
#include "property/solver/scenario.hpp"

namespace boundloc {
namespace {

TEST(RefinePose, ConvergesToTheTruthWithExactMeasurements) {
  test::ScenarioGen gen(21);
  Problem p;
  test::Truth t;
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(gen.make(test::Scenario::OneRobot, test::ErrorMode::Zero, 0.03, p, t));
    PoseBox hull = p.robots[0].prior;
    hull[pose::kX] = Interval(t.pose[0][0] - 0.2, t.pose[0][0] + 0.2);
    hull[pose::kY] = Interval(t.pose[0][1] - 0.2, t.pose[0][1] + 0.2);
    hull[pose::kYaw] = Interval(t.pose[0][5] - 0.05, t.pose[0][5] + 0.05);
    Pose start = t.pose[0];
    start[0] += 0.15;
    start[1] -= 0.1;
    start[5] += 0.04;
    std::array<Pose, kMaxRobots> others{};
    ASSERT_TRUE(refine_pose(p, 0, others, hull, start));
    EXPECT_NEAR(start[0], t.pose[0][0], 2e-3) << i;
    EXPECT_NEAR(start[1], t.pose[0][1], 2e-3) << i;
    EXPECT_NEAR(start[5], t.pose[0][5], 1e-3) << i;
    EXPECT_TRUE(hull.contains(start));
  }
}

TEST(RefinePose, StaysInsideTheHull) {
  test::ScenarioGen gen(22);
  Problem p;
  test::Truth t;
  ASSERT_TRUE(gen.make(test::Scenario::OneRobot, test::ErrorMode::Zero, 0.03, p, t));
  PoseBox hull = p.robots[0].prior;
  hull[pose::kX] = Interval(t.pose[0][0] + 0.1, t.pose[0][0] + 0.2);  // truth outside on purpose
  Pose start = t.pose[0];
  start[0] += 0.15;
  std::array<Pose, kMaxRobots> others{};
  refine_pose(p, 0, others, hull, start);
  EXPECT_TRUE(hull.contains(start));
}

TEST(RefinePose, YawPriorIsMetOnTheCircle) {
  // Heading near pi; the prior stated in the other representation than the hull
  // ([-3.48, -2.68] and the hull round +3.1), or as the whole circle: the prior's
  // pseudo-measurement must pull towards the truth modulo 2 pi, not 2 pi away.
  const Interval priors[3] = {Interval(-3.48, -2.68), Interval(2.8 + 6.283185307179586, 3.6 + 6.283185307179586),
                              Interval(-3.1416, 3.1416)};
  for (int k = 0; k < 3; ++k) {
    test::ScenarioGen gen(23);
    gen.quarter_turns = 1;
    gen.truth_yaw = 3.1;
    gen.yaw_prior = priors[k];
    Problem p;
    test::Truth t;
    ASSERT_TRUE(gen.make(test::Scenario::OneRobot, test::ErrorMode::Zero, 0.03, p, t));
    PoseBox hull = p.robots[0].prior;
    hull[pose::kX] = Interval(t.pose[0][0] - 0.2, t.pose[0][0] + 0.2);
    hull[pose::kY] = Interval(t.pose[0][1] - 0.2, t.pose[0][1] + 0.2);
    hull[pose::kYaw] = Interval(3.05, 3.15);
    Pose start = t.pose[0];
    start[0] += 0.1;
    start[5] = 3.12;
    std::array<Pose, kMaxRobots> others{};
    ASSERT_TRUE(refine_pose(p, 0, others, hull, start)) << k;
    EXPECT_NEAR(start[5], 3.1, 1e-3) << k;
    EXPECT_NEAR(start[0], t.pose[0][0], 2e-3) << k;
  }
}

}  // namespace
}  // namespace boundloc
