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

// Yaw is compared modulo 2 pi (the public contains_pose / RobotResult::contains).
void expect_contains(const Result& res, const test::Truth& truth, const char* what, int i) {
  ASSERT_NE(res.status, SolveStatus::Infeasible) << what << " problem " << i;
  ASSERT_EQ(res.robots.size(), truth.n);
  for (std::size_t r = 0; r < truth.n; ++r) {
    EXPECT_TRUE(contains_pose(res.robots[r].hull, truth.pose[r])) << what << " problem " << i << " robot " << r;
    EXPECT_TRUE(res.robots[r].contains(truth.pose[r])) << what << " problem " << i << " robot " << r;
  }
}

/// The estimates of a final result: a valid refinement only on a yaw arc of at most
/// kYawAmbiguousRad (so within 90 degrees of the truth), a non-ambiguous centre within
/// half the arc of the truth (so within 45 degrees).
void expect_estimates_on_the_circle(const Result& res, const test::Truth& truth, const char* what, int i) {
  for (std::size_t r = 0; r < truth.n; ++r) {
    const RobotResult& rr = res.robots[r];
    const double w = rr.hull[pose::kYaw].diam(), ty = truth.pose[r][pose::kYaw];
    if (rr.refined_valid) {
      EXPECT_LE(w, kYawAmbiguousRad) << what << " problem " << i << " robot " << r << ": valid with yaw hull " << w;
      EXPECT_LE(yaw_distance(rr.refined[pose::kYaw], ty), w + 1e-9)
          << what << " problem " << i << " robot " << r << ": refined yaw " << rr.refined[pose::kYaw] << " truth "
          << ty;
    }
    EXPECT_EQ(rr.yaw_ambiguous, !(w <= kYawAmbiguousRad)) << what << " problem " << i << " robot " << r;
    if (!rr.yaw_ambiguous) {
      EXPECT_LE(yaw_distance(rr.center[pose::kYaw], ty), 0.5 * w + 1e-9)
          << what << " problem " << i << " robot " << r << ": centre yaw " << rr.center[pose::kYaw] << " truth " << ty;
    }
  }
}

// Issue 12, point 2: true headings near +-pi (the room turned a quarter turn), yaw priors
// stated in any representation: crossing +-pi, whole turns away, the whole circle.
struct YawCase {
  ErrorMode mode;
  int prior_kind;  // 0 measured +-20 deg, 1 the same 1 turn up, 2 the same 2 turns down, 3 whole circle
  const char* name;
};

Interval whole_circle(int i) {
  switch (i % 3) {
    case 0: return Interval(-3.1416, 3.1416);
    case 1: return Interval(-3.141592653589793, 3.141592653589793);  // [-pi, pi] as doubles, truths in it
    default: return Interval(-1.0, 6.0);
  }
}

void yaw_gen(test::ScenarioGen& gen, int kind, int i) {
  gen.quarter_turns = 1;
  gen.yaw_prior = kind == 3 ? whole_circle(i) : Interval::empty();
  gen.yaw_prior_turns = kind == 1 ? 1 : kind == 2 ? -2 : 0;
}

/// Stops the solver after k single steps (current_enclosure()) and through a box budget
/// of k (the final result, estimates included): both must hold the truth.
void expect_contains_when_stopped(Problem& p, const test::Truth& truth, std::uint64_t k, const char* what, int i) {
  Solver s;
  ASSERT_TRUE(s.start(p, g_ws.view(), nullptr).ok());
  for (std::uint64_t j = 0; j < k; ++j) s.step(1);
  s.current_enclosure(g_res);
  expect_contains(g_res, truth, what, i);
  p.solver.max_boxes = k;
  Solver s2;
  const SolveStatus st = s2.solve(p, g_ws.view(), nullptr, g_res);
  p.solver.max_boxes = 0;
  EXPECT_TRUE(st == SolveStatus::BudgetExhausted || st == SolveStatus::Complete || st == SolveStatus::CapacityReached);
  expect_contains(g_res, truth, what, i);
  expect_estimates_on_the_circle(g_res, truth, what, i);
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

INSTANTIATE_TEST_SUITE_P(Scenarios, Guarantee,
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
  // The paper's room (errors on the bounds), then the room turned so that headings are
  // near +-pi, with yaw priors in each representation of yaw_gen() (errors inside, on bounds).
  const Scenario scs[4] = {Scenario::OneRobot, Scenario::TwoFull, Scenario::TwoOneLandmark, Scenario::ThreeOneBlind};
  for (const bool turned : {false, true}) {
    test::ScenarioGen gen(turned ? 78 : 77);
    Problem p;
    test::Truth truth;
    for (int i = 0; i < (turned ? 4 : 6) * kScale; ++i) {
      if (turned) yaw_gen(gen, i % 4, i);
      const ErrorMode mode = turned && i % 2 == 0 ? ErrorMode::Inside : ErrorMode::OnBounds;
      ASSERT_TRUE(gen.make(scs[i % 4], mode, 0.03, p, truth));
      for (std::uint64_t k : {1u, 2u, 3u, 5u, 8u, 13u, 40u, 150u, 233u}) {
        expect_contains_when_stopped(p, truth, k, turned ? "anytime_turned" : "anytime", i);
        if (HasFailure()) return;
      }
    }
  }
}

TEST(GuaranteeJoint, JointModeEncloses) {
  // The paper's room, then the room turned so that headings are near +-pi (yaw priors
  // measured, a turn up, two turns down: see yaw_gen()).
  for (const bool turned : {false, true}) {
    test::ScenarioGen gen(turned ? 100 : 99);
    Problem p;
    test::Truth truth;
    for (int i = 0; i < 2 * kScale; ++i) {
      if (turned) yaw_gen(gen, i % 3, i);
      ASSERT_TRUE(gen.make(i % 2 ? Scenario::TwoFull : Scenario::OneRobot, ErrorMode::OnBounds, 0.06, p, truth));
      p.solver.mode = SearchMode::Joint;
      p.solver.projection = i % 4 < 2 ? ProjectionContractor::Polar : ProjectionContractor::Both;
      Solver s;
      (void)s.solve(p, g_ws.view(), nullptr, g_res);  // status checked through g_res
      expect_contains(g_res, truth, turned ? "joint_turned" : "joint", i);
      expect_estimates_on_the_circle(g_res, truth, turned ? "joint_turned" : "joint", i);
    }
  }
}

TEST(GuaranteeCameras, OffsetTiltedCameraAndWideYawPrior) {
  test::ScenarioGen gen(123);
  // Camera 10 cm ahead, 5 cm up, pitched down by 0.1 rad.
  gen.camera.R_cam_robot = {
      0, -1, 0, 0.09983341664682815, 0, -0.9950041652780258, 0.9950041652780258, 0, 0.09983341664682815};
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
  const std::array<double, 9> tilted{
      0, -1, 0, 0.09983341664682815, 0, -0.9950041652780258, 0.9950041652780258, 0, 0.09983341664682815};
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

class GuaranteeYaw : public ::testing::TestWithParam<YawCase> {};

TEST_P(GuaranteeYaw, TruthNearPiInsideHullAndOneBox) {
  const YawCase c = GetParam();
  test::ScenarioGen gen(2000u + static_cast<unsigned>(c.prior_kind) * 7u + static_cast<unsigned>(c.mode));
  yaw_gen(gen, c.prior_kind, 0);
  Problem p;
  test::Truth truth;
  const Scenario scs[4] = {Scenario::OneRobot, Scenario::TwoFull, Scenario::TwoOneLandmark, Scenario::ThreeOneBlind};
  const int n = (c.prior_kind == 3 ? 4 : 8) * kScale;
  int crossing = 0;
  for (int i = 0; i < n; ++i) {
    if (c.prior_kind == 3) gen.yaw_prior = whole_circle(i);
    ASSERT_TRUE(gen.make(scs[i % 4], c.mode, i % 4 == 0 ? 0.03 : 0.06, p, truth));
    ASSERT_TRUE(p.validate().ok());
    for (std::size_t r = 0; r < p.robots.size(); ++r) {
      const Interval y = p.robots[r].prior[pose::kYaw];
      crossing += y.contains(kPi.mid()) || y.contains(-kPi.mid()) ? 1 : 0;
    }
    Solver s;
    (void)s.solve(p, g_ws.view(), nullptr, g_res);  // status checked through g_res
    expect_contains(g_res, truth, c.name, i);
    expect_estimates_on_the_circle(g_res, truth, c.name, i);
    if (HasFailure()) return;
  }
  std::printf("%s: %d problems, %d yaw priors crossing +-pi as stated, all true headings within 0.3 rad of +-pi\n",
              c.name, n, crossing);
}

INSTANTIATE_TEST_SUITE_P(NearPi, GuaranteeYaw,
                         ::testing::Values(YawCase{ErrorMode::Inside, 0, "measured_inside"},
                                           YawCase{ErrorMode::OnBounds, 0, "measured_bounds"},
                                           YawCase{ErrorMode::Inside, 1, "turn_up_inside"},
                                           YawCase{ErrorMode::OnBounds, 1, "turn_up_bounds"},
                                           YawCase{ErrorMode::Inside, 2, "turns_down_inside"},
                                           YawCase{ErrorMode::OnBounds, 2, "turns_down_bounds"},
                                           YawCase{ErrorMode::Inside, 3, "circle_inside"},
                                           YawCase{ErrorMode::OnBounds, 3, "circle_bounds"}),
                         [](const ::testing::TestParamInfo<YawCase>& pi) { return std::string(pi.param.name); });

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
    EXPECT_EQ(g_res.robots[0].boxes.size(), 0u);
  }
}

INSTANTIATE_TEST_SUITE_P(Violations, Infeasible, ::testing::Values(ErrorMode::Gross, ErrorMode::GrossShift));

TEST(NoHeap, SolvingAllocatesNothing) {
  // Relaxed solves stop after this many boxes (scenarios 9 and 10 reach it, 8 completes,
  // 11 fills the capacity): every relaxed step runs thousands of times, and the test takes
  // about 1 s of CPU instead of 18 s (108 s under qemu).
  constexpr std::uint64_t kRelaxedBudget = 20000;
  test::ScenarioGen gen(3);
  Problem p;
  test::Truth truth;
  hal::ManualClock clock(0);
  const Scenario scs[4] = {Scenario::OneRobot, Scenario::TwoFull, Scenario::TwoOneLandmark, Scenario::ThreeOneBlind};
  // Scenarios 8 to 11: q-relaxed (issue 13), one or two measurements corrupted.
  for (int i = 0; i < 12; ++i) {
    ASSERT_TRUE(gen.make(scs[i % 4], ErrorMode::Inside, i < 8 ? 0.03 : 0.06, p, truth));
    p.solver.mode = i == 5 || i == 9 ? SearchMode::Joint : SearchMode::Decoupled;
    if (i >= 8) {
      std::array<MeasurementId, kMaxMeasurements> ids;
      p.solver.max_outliers = i % 2 ? 2u : 1u;
      (void)gen.corrupt(p, p.solver.max_outliers, test::Corrupt::Any, ids);
      p.solver.max_boxes = kRelaxedBudget;  // the relaxed paths, not a full weak-geometry solve
    }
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
