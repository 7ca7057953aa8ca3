// SPDX-License-Identifier: Apache-2.0
// The q-relaxed guarantee as properties (issue 13): random problems of the paper's room
// with q measurements pushed outside their bounds (a range 0.3-1.5 m off, a pixel
// 20-60 px off) and the others' errors inside or exactly on their bounds. Solved with
// solver.max_outliers = q, the truth must lie in the hull and in one box of every robot,
// also when the solver is stopped early, and every measurement the result names as an
// outlier must be one of the corrupted ones.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "boundloc/solver.hpp"
#include "property/solver/scenario.hpp"

namespace boundloc {
namespace {
namespace outlier {  // names of its own in the test executable's unity build

using test::Corrupt;
using test::ErrorMode;
using test::Scenario;

constexpr int kScale = test::kSlowBuild ? 1 : 4;  // problems per case, over the base count

SolverWorkspace<kMaxRobots> g_ws;
Result g_res;

struct Corrupted {
  std::array<MeasurementId, kMaxMeasurements> ids{};
  std::size_t n = 0;
  [[nodiscard]] bool has(const MeasurementId& m) const {
    for (std::size_t i = 0; i < n; ++i) {
      const MeasurementId& c = ids[i];
      if (c.kind != m.kind) continue;
      if (m.kind == MeasurementId::Kind::InterRange ? c.a == m.a && c.b == m.b
                                                    : c.robot == m.robot && c.landmark == m.landmark)
        return true;
    }
    return false;
  }
};

std::string name_of(const MeasurementId& m) {
  switch (m.kind) {
    case MeasurementId::Kind::ImagePoint:
      return "image_point robot " + std::to_string(m.robot) + " landmark " + std::to_string(m.landmark);
    case MeasurementId::Kind::RangeToBase: return "range_to_base robot " + std::to_string(m.robot);
    case MeasurementId::Kind::InterRange: return "inter_range " + std::to_string(m.a) + "-" + std::to_string(m.b);
  }
  return "?";
}

/// The truth in every robot's hull and in one of its boxes; every named outlier corrupted.
void expect_sound(const Result& res, const test::Truth& truth, const Corrupted& bad, const std::string& what) {
  ASSERT_NE(res.status, SolveStatus::Infeasible) << what;
  ASSERT_EQ(res.robots.size(), truth.n) << what;
  for (std::size_t r = 0; r < truth.n; ++r) {
    EXPECT_TRUE(contains_pose(res.robots[r].hull, truth.pose[r])) << what << " robot " << r;
    EXPECT_TRUE(res.robots[r].contains(truth.pose[r])) << what << " robot " << r;
  }
  for (std::size_t i = 0; i < res.outliers.size(); ++i)
    EXPECT_TRUE(bad.has(res.outliers[i])) << what << ": named " << name_of(res.outliers[i]) << ", not corrupted";
}

struct Case {
  Scenario sc;
  ErrorMode mode;
  std::uint32_t q;          // max_outliers
  std::size_t n_corrupted;  // at most q
  const char* name;
};

class OutlierGuarantee : public ::testing::TestWithParam<Case> {};

TEST_P(OutlierGuarantee, TruthInsideAndNamedOnesCorrupted) {
  const Case c = GetParam();
  test::ScenarioGen gen(3000u + static_cast<unsigned>(c.sc) * 31u + static_cast<unsigned>(c.mode) * 7u + c.q * 3u +
                        static_cast<unsigned>(c.n_corrupted));
  Problem p;
  test::Truth truth;
  const int n = (c.sc == Scenario::OneRobot ? 10 : 5) * kScale;
  int named = 0, named_all = 0;
  for (int i = 0; i < n; ++i) {
    ASSERT_TRUE(gen.make(c.sc, c.mode, 0.06, p, truth));
    p.solver.epsilon_yaw_rad = 0.03;
    Corrupted bad;
    const Corrupt kind = i % 3 == 0 ? Corrupt::Range : i % 3 == 1 ? Corrupt::Pixel : Corrupt::Any;
    bad.n = gen.corrupt(p, c.n_corrupted, kind, bad.ids);
    p.solver.max_outliers = c.q;
    Solver s;
    (void)s.solve(p, g_ws.view(), nullptr, g_res);  // status checked through g_res
    expect_sound(g_res, truth, bad, std::string(c.name) + " problem " + std::to_string(i));
    if (HasFailure()) return;
    named += static_cast<int>(g_res.outliers.size());
    named_all += g_res.outliers.size() == bad.n && bad.n > 0 ? 1 : 0;
  }
  std::printf("%s: %d problems, %zu corrupted each, q %u: %d outliers named, %d problems with all named\n", c.name, n,
              c.n_corrupted, c.q, named, named_all);
}

INSTANTIATE_TEST_SUITE_P(Scenarios, OutlierGuarantee,
                         ::testing::Values(Case{Scenario::OneRobot, ErrorMode::Inside, 1, 1, "one_inside_q1"},
                                           Case{Scenario::OneRobot, ErrorMode::OnBounds, 1, 1, "one_bounds_q1"},
                                           Case{Scenario::OneRobot, ErrorMode::OnBounds, 2, 2, "one_bounds_q2"},
                                           Case{Scenario::OneRobot, ErrorMode::Inside, 2, 1, "one_inside_q2_one_bad"},
                                           Case{Scenario::OneRobot, ErrorMode::Inside, 1, 0, "one_inside_q1_clean"},
                                           Case{Scenario::TwoFull, ErrorMode::Inside, 1, 1, "two_inside_q1"},
                                           Case{Scenario::TwoFull, ErrorMode::OnBounds, 1, 1, "two_bounds_q1"},
                                           Case{Scenario::TwoFull, ErrorMode::OnBounds, 2, 2, "two_bounds_q2"},
                                           Case{Scenario::TwoOneLandmark, ErrorMode::OnBounds, 1, 1,
                                                "two1lm_bounds_q1"},
                                           Case{Scenario::ThreeOneBlind, ErrorMode::Inside, 1, 1, "three_inside_q1"},
                                           Case{Scenario::ThreeOneBlind, ErrorMode::OnBounds, 1, 1, "three_bounds_q1"}),
                         [](const ::testing::TestParamInfo<Case>& pi) { return std::string(pi.param.name); });

TEST(OutlierAnyTime, StoppedAfterKStepsStillEncloses) {
  const Scenario scs[4] = {Scenario::OneRobot, Scenario::TwoFull, Scenario::TwoOneLandmark, Scenario::ThreeOneBlind};
  test::ScenarioGen gen(4000);
  Problem p;
  test::Truth truth;
  for (int i = 0; i < 2 * kScale; ++i) {
    ASSERT_TRUE(gen.make(scs[i % 4], i % 2 ? ErrorMode::OnBounds : ErrorMode::Inside, 0.06, p, truth));
    const std::uint32_t q = i % 3 == 2 ? 2u : 1u;
    Corrupted bad;
    bad.n = gen.corrupt(p, q, Corrupt::Any, bad.ids);
    p.solver.max_outliers = q;
    for (std::uint64_t k : {1u, 2u, 3u, 5u, 8u, 13u, 40u, 150u, 377u}) {
      const std::string what = "anytime problem " + std::to_string(i) + " k " + std::to_string(k);
      Solver s;
      ASSERT_TRUE(s.start(p, g_ws.view(), nullptr).ok());
      for (std::uint64_t j = 0; j < k; ++j) s.step(1);
      s.current_enclosure(g_res);
      expect_sound(g_res, truth, bad, what + " (stepped)");
      p.solver.max_boxes = k;
      Solver s2;
      const SolveStatus st = s2.solve(p, g_ws.view(), nullptr, g_res);
      p.solver.max_boxes = 0;
      EXPECT_TRUE(st == SolveStatus::BudgetExhausted || st == SolveStatus::Complete ||
                  st == SolveStatus::CapacityReached)
          << what;
      expect_sound(g_res, truth, bad, what + " (budget)");
      if (HasFailure()) return;
    }
  }
}

TEST(OutlierJoint, JointModeEncloses) {
  test::ScenarioGen gen(4100);
  Problem p;
  test::Truth truth;
  for (int i = 0; i < 2 * kScale; ++i) {
    ASSERT_TRUE(gen.make(i % 2 ? Scenario::TwoFull : Scenario::OneRobot, ErrorMode::OnBounds, 0.06, p, truth));
    Corrupted bad;
    bad.n = gen.corrupt(p, 1, i % 2 ? Corrupt::Range : Corrupt::Pixel, bad.ids);
    p.solver.max_outliers = 1;
    p.solver.mode = SearchMode::Joint;
    Solver s;
    (void)s.solve(p, g_ws.view(), nullptr, g_res);  // status checked through g_res
    expect_sound(g_res, truth, bad, "joint problem " + std::to_string(i));
    if (HasFailure()) return;
  }
}

TEST(OutlierManyMeasurements, OrderStatisticsFormKeepsTheTruth) {
  // One robot seeing 12 landmarks, with its base range: 13 measurements, q = 3. C(13, 3) =
  // 286 sets exceed the subset form's bound, so the relaxed contractor takes the order
  // statistics of the 13 single contractions.
  test::ScenarioGen gen(4300);
  Problem p;
  test::Truth truth;
  const int n = 3 * kScale;
  int named = 0;
  for (int i = 0; i < n; ++i) {
    const ErrorMode mode = i % 2 ? ErrorMode::OnBounds : ErrorMode::Inside;
    ASSERT_TRUE(gen.make(Scenario::OneRobot, mode, 0.1, p, truth));
    RobotInput& ro = p.robots[0];
    for (int j = 0; ro.image_points.size() < 12 && j < 40; ++j) {
      const std::array<double, 3> l{gen.uni(-2.5, 2.5), 8.0, gen.uni(0.6, 2.2)};
      double u = 0, v = 0;
      if (!project_point(p.camera, truth.pose[0], l, u, v) || u < 5 || u > 635 || v < 5 || v > 475) continue;
      const std::int32_t id = 20 + j;
      ASSERT_TRUE(
          p.add_landmark(id, Box3(std::array<Interval, 3>{gen.meas(mode, l[0], 0.001), gen.meas(mode, l[1], 0.001),
                                                          gen.meas(mode, l[2], 0.001)})));
      ASSERT_TRUE(
          ro.add_image_point(id, gen.meas(mode, u, test::kPixErr, true), gen.meas(mode, v, test::kPixErr, true)));
    }
    ASSERT_EQ(ro.image_points.size(), 12u);
    Corrupted bad;
    bad.n = gen.corrupt(p, 3, Corrupt::Any, bad.ids);
    p.solver.max_outliers = 3;
    p.solver.epsilon_yaw_rad = 0.05;
    Solver s;
    (void)s.solve(p, g_ws.view(), nullptr, g_res);  // status checked through g_res
    expect_sound(g_res, truth, bad, "many problem " + std::to_string(i));
    if (HasFailure()) return;
    named += static_cast<int>(g_res.outliers.size());
  }
  std::printf("many measurements: %d problems, 13 measurements, 3 corrupted, q 3: %d named\n", n, named);
}

TEST(OutlierQ0, CorruptedMeasurementWithoutRelaxationIsNotTrusted) {
  // The same problems with q = 0: the truth is not enclosed (or the result is empty), which
  // is what max_outliers is for; a reminder that q = 0 keeps every bound.
  test::ScenarioGen gen(4200);
  Problem p;
  test::Truth truth;
  int lost = 0;
  const int n = 5 * kScale;
  for (int i = 0; i < n; ++i) {
    ASSERT_TRUE(gen.make(Scenario::OneRobot, ErrorMode::Inside, 0.06, p, truth));
    Corrupted bad;
    bad.n = gen.corrupt(p, 1, Corrupt::Range, bad.ids);
    Solver s;
    (void)s.solve(p, g_ws.view(), nullptr, g_res);  // status checked through g_res
    lost += g_res.status == SolveStatus::Infeasible || !g_res.robots[0].contains(truth.pose[0]) ? 1 : 0;
    EXPECT_EQ(g_res.outliers.size(), 0u);
  }
  EXPECT_EQ(lost, n);
}

}  // namespace outlier
}  // namespace
}  // namespace boundloc
