// SPDX-License-Identifier: Apache-2.0
// The guarantee as properties: random problems of the paper's room, errors inside
// and exactly on the bounds; the truth must lie in the hull and in one box of the
// subpaving, every time, also when the solver is stopped early.
#include <gtest/gtest.h>

#include "boundloc/solver.hpp"
#include "property/solver/scenario.hpp"
#include "support/alloc_guard.hpp"

namespace boundloc {
namespace {

using test::ErrorMode;
using test::Scenario;

// Fewer problems where every instruction is slow (sanitizers, qemu).
#if defined(__SANITIZE_ADDRESS__) || defined(__aarch64__)
constexpr int kScale = 1;
#else
constexpr int kScale = 8;
#endif

SolverWorkspace<kMaxRobots> g_ws;
Result g_res;

bool in_some_box(const RobotResult& rr, const Pose& t) {
  for (std::size_t i = 0; i < rr.n_boxes; ++i)
    if (rr.boxes[i].contains({t[pose::kX], t[pose::kY], t[pose::kYaw]})) return true;
  return false;
}

void expect_contains(const Result& res, const test::Truth& truth, const char* what, int i) {
  ASSERT_NE(res.status, SolveStatus::Infeasible) << what << " problem " << i;
  ASSERT_EQ(res.n_robots, truth.n);
  for (std::size_t r = 0; r < truth.n; ++r) {
    EXPECT_TRUE(res.robots[r].hull.contains(truth.pose[r])) << what << " problem " << i << " robot " << r;
    EXPECT_TRUE(in_some_box(res.robots[r], truth.pose[r])) << what << " problem " << i << " robot " << r;
  }
}

struct Case {
  Scenario sc;
  ErrorMode mode;
  const char* name;
};

class Guarantee : public ::testing::TestWithParam<Case> {};

TEST_P(Guarantee, TruthInsideHullAndOneBox) {
  const Case c = GetParam();
  test::ScenarioGen gen(1000u + static_cast<unsigned>(c.sc) * 17u + static_cast<unsigned>(c.mode));
  Problem p;
  test::Truth truth;
  const int n = (c.sc == Scenario::OneRobot ? 40 : 20) * kScale;
  for (int i = 0; i < n; ++i) {
    ASSERT_TRUE(gen.make(c.sc, c.mode, i % 4 == 0 ? 0.03 : 0.06, p, truth));
    p.solver.epsilon_yaw_rad = p.solver.epsilon_m / 2.0;
    Solver s;
    (void)s.solve(p, g_ws.view(), nullptr, g_res);  // status checked through g_res
    expect_contains(g_res, truth, c.name, i);
    if (HasFailure()) return;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Scenarios, Guarantee,
    ::testing::Values(Case{Scenario::OneRobot, ErrorMode::Inside, "one_inside"},
                      Case{Scenario::OneRobot, ErrorMode::OnBounds, "one_bounds"},
                      Case{Scenario::TwoFull, ErrorMode::Inside, "two_inside"},
                      Case{Scenario::TwoFull, ErrorMode::OnBounds, "two_bounds"},
                      Case{Scenario::TwoOneLandmark, ErrorMode::Inside, "two1lm_inside"},
                      Case{Scenario::TwoOneLandmark, ErrorMode::OnBounds, "two1lm_bounds"},
                      Case{Scenario::ThreeOneBlind, ErrorMode::Inside, "three_inside"},
                      Case{Scenario::ThreeOneBlind, ErrorMode::OnBounds, "three_bounds"}),
    [](const ::testing::TestParamInfo<Case>& pi) { return std::string(pi.param.name); });

TEST(GuaranteeAnyTime, StoppedAfterKStepsStillEncloses) {
  test::ScenarioGen gen(77);
  Problem p;
  test::Truth truth;
  const Scenario scs[4] = {Scenario::OneRobot, Scenario::TwoFull, Scenario::TwoOneLandmark, Scenario::ThreeOneBlind};
  for (int i = 0; i < 6 * kScale; ++i) {
    ASSERT_TRUE(gen.make(scs[i % 4], ErrorMode::OnBounds, 0.03, p, truth));
    for (std::uint64_t k : {1u, 2u, 3u, 5u, 8u, 13u, 40u, 150u}) {
      Solver s;
      ASSERT_TRUE(s.start(p, g_ws.view(), nullptr).ok());
      for (std::uint64_t j = 0; j < k; ++j) s.step(1);
      s.current_enclosure(g_res);
      expect_contains(g_res, truth, "anytime", i);
      // The same through the box budget, with the final result.
      p.solver.max_boxes = k;
      Solver s2;
      const SolveStatus st = s2.solve(p, g_ws.view(), nullptr, g_res);
      EXPECT_TRUE(st == SolveStatus::BudgetExhausted || st == SolveStatus::Complete ||
                  st == SolveStatus::CapacityReached);
      expect_contains(g_res, truth, "budget", i);
      p.solver.max_boxes = 0;
      if (HasFailure()) return;
    }
  }
}

TEST(GuaranteeJoint, JointModeEncloses) {
  test::ScenarioGen gen(99);
  Problem p;
  test::Truth truth;
  for (int i = 0; i < 2 * kScale; ++i) {
    ASSERT_TRUE(gen.make(i % 2 ? Scenario::TwoFull : Scenario::OneRobot, ErrorMode::OnBounds, 0.06, p, truth));
    p.solver.mode = SearchMode::Joint;
    p.solver.projection = i % 4 < 2 ? ProjectionContractor::Polar : ProjectionContractor::Both;
    Solver s;
    (void)s.solve(p, g_ws.view(), nullptr, g_res);  // status checked through g_res
    expect_contains(g_res, truth, "joint", i);
  }
}

TEST(GuaranteeCameras, OffsetTiltedCameraAndWideYawPrior) {
  test::ScenarioGen gen(123);
  // Camera 10 cm ahead, 5 cm up, pitched down by 0.1 rad.
  gen.camera.R_cam_robot = {0, -1, 0, 0.09983341664682815, 0, -0.9950041652780258, 0.9950041652780258, 0,
                            0.09983341664682815};
  gen.camera.t_cam_robot = {0.0, 0.05, -0.1};
  Problem p;
  test::Truth truth;
  const Scenario scs[2] = {Scenario::OneRobot, Scenario::TwoOneLandmark};
  for (int i = 0; i < 6 * kScale; ++i) {
    gen.yaw_err = i % 3 == 0 ? 1.5 : test::kYawErr;  // sometimes +-86 deg
    ASSERT_TRUE(gen.make(scs[i % 2], i % 2 ? ErrorMode::OnBounds : ErrorMode::Inside, 0.06, p, truth));
    ASSERT_TRUE(p.validate().ok());
    Solver s;
    (void)s.solve(p, g_ws.view(), nullptr, g_res);  // status checked through g_res
    expect_contains(g_res, truth, "camera", i);
    EXPECT_LT(g_res.robots[0].hull[pose::kX].diam(), 3.0);
  }
}

TEST(GuaranteeCameras, RotationOrthonormalOnlyToTheValidateTolerance) {
  // validate() accepts R_cam_robot orthonormal to 1e-6: rows scaled by 1 +- 3e-7 (the model
  // X_c = R X_r + t holds with R as given; the polar form must use its exact inverse).
  test::ScenarioGen gen(321);
  const std::array<double, 9> tilted{0, -1, 0, 0.09983341664682815, 0, -0.9950041652780258, 0.9950041652780258, 0,
                                     0.09983341664682815};
  Problem p;
  test::Truth truth;
  const Scenario scs[4] = {Scenario::OneRobot, Scenario::TwoFull, Scenario::TwoOneLandmark, Scenario::ThreeOneBlind};
  for (int i = 0; i < 6 * kScale; ++i) {
    for (std::size_t r = 0; r < 3; ++r) {
      const double k = 1.0 + (gen.uni(0.0, 1.0) < 0.5 ? -3e-7 : 3e-7);
      for (std::size_t c = 0; c < 3; ++c) gen.camera.R_cam_robot[3 * r + c] = tilted[3 * r + c] * k;
    }
    gen.camera.t_cam_robot = {gen.uni(-0.1, 0.1), gen.uni(-0.1, 0.1), gen.uni(-0.1, 0.1)};
    ASSERT_TRUE(gen.make(scs[i % 4], ErrorMode::OnBounds, 0.03, p, truth));
    ASSERT_TRUE(p.validate().ok());
    p.solver.projection = i % 3 == 0 ? ProjectionContractor::Both : ProjectionContractor::Polar;
    Solver s;
    (void)s.solve(p, g_ws.view(), nullptr, g_res);  // status checked through g_res
    expect_contains(g_res, truth, "near-rotation", i);
    if (HasFailure()) return;
  }
}

class Infeasible : public ::testing::TestWithParam<ErrorMode> {};

TEST_P(Infeasible, GrossViolationGivesEmpty) {
  test::ScenarioGen gen(5);
  Problem p;
  test::Truth truth;
  for (int i = 0; i < 10 * kScale; ++i) {
    ASSERT_TRUE(gen.make(i % 2 ? Scenario::TwoFull : Scenario::OneRobot, GetParam(), 0.06, p, truth));
    Solver s;
    EXPECT_EQ(s.solve(p, g_ws.view(), nullptr, g_res), SolveStatus::Infeasible) << i;
    EXPECT_EQ(g_res.status, SolveStatus::Infeasible);
    EXPECT_TRUE(g_res.robots[0].hull.is_empty());
    EXPECT_EQ(g_res.robots[0].n_boxes, 0u);
  }
}

INSTANTIATE_TEST_SUITE_P(Violations, Infeasible, ::testing::Values(ErrorMode::Gross, ErrorMode::GrossShift));

TEST(NoHeap, SolvingAllocatesNothing) {
  test::ScenarioGen gen(3);
  Problem p;
  test::Truth truth;
  hal::ManualClock clock(0);
  const Scenario scs[4] = {Scenario::OneRobot, Scenario::TwoFull, Scenario::TwoOneLandmark, Scenario::ThreeOneBlind};
  for (int i = 0; i < 8; ++i) {
    ASSERT_TRUE(gen.make(scs[i % 4], ErrorMode::Inside, 0.03, p, truth));
    p.solver.mode = i == 5 ? SearchMode::Joint : SearchMode::Decoupled;
    p.solver.deadline_us = 1000000;
    Solver s;
    test::AllocGuard guard;
    (void)s.solve(p, g_ws.view(), &clock, g_res);  // status checked through g_res
    Solver s2;
    (void)s2.start(p, g_ws.view(), &clock);
    s2.step(3);
    s2.current_enclosure(g_res);
    EXPECT_EQ(guard.count(), 0u) << "scenario " << i;
  }
}

}  // namespace
}  // namespace boundloc
