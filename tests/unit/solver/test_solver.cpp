// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include "boundloc/solver.hpp"
#include "property/solver/scenario.hpp"

namespace boundloc {
namespace {

SolverWorkspace<3> g_ws;
Result g_res;

/// A clock that moves 100 us each time it is read.
class TickingClock final : public hal::Clock {
 public:
  [[nodiscard]] std::uint64_t now_us() const noexcept override { return t_ += 100; }

 private:
  mutable std::uint64_t t_ = 0;
};

TEST(Solver, InvalidProblemIsRefusedWithItsError) {
  Problem p;
  Solver s;
  EXPECT_EQ(s.solve(p, g_ws.view(), nullptr, g_res), SolveStatus::InvalidProblem);
  EXPECT_EQ(g_res.check.error, ProblemError::NoRobot);
  EXPECT_TRUE(s.done());
}

TEST(Solver, WorkspaceTooSmallIsAnError) {
  test::ScenarioGen gen(1);
  Problem p;
  test::Truth t;
  ASSERT_TRUE(gen.make(test::Scenario::ThreeOneBlind, test::ErrorMode::Inside, 0.06, p, t));
  static SolverWorkspace<2> small;
  Solver s;
  const ProblemCheck c = s.start(p, small.view(), nullptr);
  EXPECT_EQ(c.error, ProblemError::TooMany);
  EXPECT_EQ(c.field, ProblemField::RobotCount);
}

TEST(Solver, CompleteSolveMeetsEpsilonAndReportsCounters) {
  test::ScenarioGen gen(2);
  Problem p;
  test::Truth t;
  ASSERT_TRUE(gen.make(test::Scenario::TwoFull, test::ErrorMode::Inside, 0.03, p, t));
  Solver s;
  const SolveStatus st = s.solve(p, g_ws.view(), nullptr, g_res);
  ASSERT_TRUE(st == SolveStatus::Complete) << to_string(st);
  EXPECT_EQ(g_res.n_robots, 2u);
  EXPECT_GT(g_res.stats.boxes_processed, 10u);
  EXPECT_GT(g_res.stats.contractor_calls, g_res.stats.boxes_processed);
  for (std::size_t r = 0; r < 2; ++r) {
    const RobotResult& rr = g_res.robots[r];
    EXPECT_EQ(rr.id, static_cast<std::int32_t>(r + 1));
    ASSERT_GT(rr.n_boxes, 0u);
    for (std::size_t i = 0; i < rr.n_boxes; ++i) {
      EXPECT_LT(rr.boxes[i][0].diam(), 0.03);
      EXPECT_LT(rr.boxes[i][1].diam(), 0.03);
      EXPECT_LT(rr.boxes[i][2].diam(), 0.03);
      EXPECT_TRUE(rr.boxes[i][0].is_subset(rr.hull[pose::kX]));
    }
    EXPECT_TRUE(rr.hull.contains(t.pose[r]));
    EXPECT_TRUE(rr.hull.contains(rr.center));
    EXPECT_TRUE(rr.hull.contains(rr.refined));
    EXPECT_TRUE(rr.refined_valid);
    // The hull is much smaller than the 8 m room.
    EXPECT_LT(rr.hull[pose::kX].diam(), 2.0);
  }
}

TEST(Solver, StepByStepEndsLikeSolve) {
  test::ScenarioGen gen(3);
  Problem p;
  test::Truth t;
  ASSERT_TRUE(gen.make(test::Scenario::TwoOneLandmark, test::ErrorMode::Inside, 0.06, p, t));
  Solver a;
  (void)a.solve(p, g_ws.view(), nullptr, g_res);  // status checked through g_res
  const PoseBox h1 = g_res.robots[1].hull;
  const auto n1 = g_res.stats.boxes_processed;
  Solver b;
  ASSERT_TRUE(b.start(p, g_ws.view(), nullptr).ok());
  int calls = 0;
  while (b.step(1)) ++calls;
  b.finish(g_res);
  EXPECT_EQ(g_res.robots[1].hull, h1);
  EXPECT_EQ(g_res.stats.boxes_processed, n1);
  EXPECT_GT(calls, 10);
}

TEST(Solver, BoxBudgetStopsAndSaysSo) {
  test::ScenarioGen gen(4);
  Problem p;
  test::Truth t;
  ASSERT_TRUE(gen.make(test::Scenario::OneRobot, test::ErrorMode::Inside, 0.03, p, t));
  p.solver.max_boxes = 5;
  Solver s;
  EXPECT_EQ(s.solve(p, g_ws.view(), nullptr, g_res), SolveStatus::BudgetExhausted);
  EXPECT_TRUE(g_res.stats.budget_exhausted);
  EXPECT_EQ(g_res.stats.boxes_processed, 5u);
  EXPECT_TRUE(g_res.robots[0].hull.contains(t.pose[0]));
}

TEST(Solver, DeadlineFromTheInjectedClock) {
  test::ScenarioGen gen(5);
  Problem p;
  test::Truth t;
  ASSERT_TRUE(gen.make(test::Scenario::TwoFull, test::ErrorMode::Inside, 0.03, p, t));
  p.solver.deadline_us = 2000;  // 20 clock reads
  TickingClock clock;
  Solver s;
  EXPECT_EQ(s.solve(p, g_ws.view(), &clock, g_res), SolveStatus::DeadlineReached);
  EXPECT_TRUE(g_res.stats.deadline_reached);
  EXPECT_LE(g_res.stats.boxes_processed, 20u);
  EXPECT_GE(g_res.stats.solve_us, 2000u);
  for (std::size_t r = 0; r < 2; ++r) EXPECT_TRUE(g_res.robots[r].hull.contains(t.pose[r]));
}

TEST(Solver, TinyEpsilonMergesBoxesInsteadOfDropping) {
  test::ScenarioGen gen(6);
  Problem p;
  test::Truth t;
  ASSERT_TRUE(gen.make(test::Scenario::OneRobot, test::ErrorMode::Inside, 0.004, p, t));
  Solver s;
  EXPECT_EQ(s.solve(p, g_ws.view(), nullptr, g_res), SolveStatus::CapacityReached);
  EXPECT_TRUE(g_res.stats.capacity_reached);
  EXPECT_TRUE(g_res.robots[0].boxes_merged);
  EXPECT_EQ(g_res.robots[0].n_boxes, kMaxSubpavingBoxes);
  bool found = false;
  const Pose& tp = t.pose[0];
  for (std::size_t i = 0; i < g_res.robots[0].n_boxes; ++i)
    found = found || g_res.robots[0].boxes[i].contains({tp[0], tp[1], tp[5]});
  EXPECT_TRUE(found);
}

TEST(Solver, BlindRobotYawIsNotBisected) {
  test::ScenarioGen gen(7);
  Problem p;
  test::Truth t;
  ASSERT_TRUE(gen.make(test::Scenario::ThreeOneBlind, test::ErrorMode::Inside, 0.06, p, t));
  Solver s;
  (void)s.solve(p, g_ws.view(), nullptr, g_res);  // status checked through g_res
  const RobotResult& blind = g_res.robots[2];
  ASSERT_GT(blind.n_boxes, 0u);
  for (std::size_t i = 0; i < blind.n_boxes; ++i)
    EXPECT_EQ(blind.boxes[i][2], p.robots[2].prior[pose::kYaw]);
  EXPECT_TRUE(blind.hull.contains(t.pose[2]));
}

TEST(Solver, JointAndDecoupledAgreeOnAnEasyProblem) {
  test::ScenarioGen gen(8);
  Problem p;
  test::Truth t;
  ASSERT_TRUE(gen.make(test::Scenario::TwoFull, test::ErrorMode::Zero, 0.06, p, t));
  Solver a;
  (void)a.solve(p, g_ws.view(), nullptr, g_res);  // status checked through g_res
  const PoseBox d0 = g_res.robots[0].hull;
  p.solver.mode = SearchMode::Joint;
  Solver b;
  (void)b.solve(p, g_ws.view(), nullptr, g_res);  // status checked through g_res
  const PoseBox j0 = g_res.robots[0].hull;
  EXPECT_TRUE(j0.contains(t.pose[0]));
  EXPECT_TRUE(d0.contains(t.pose[0]));
  // Same epsilon, same contractor: widths of the same order.
  EXPECT_LT(d0[pose::kX].diam(), 2.0 * j0[pose::kX].diam() + 0.06);
}

}  // namespace
}  // namespace boundloc
