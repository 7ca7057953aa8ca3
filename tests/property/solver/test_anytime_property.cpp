// SPDX-License-Identifier: Apache-2.0
// The any-time guarantee under the decoupled search's order of work (issue 15: widest box
// first within the fixed stack, robots in turns): random problems of the paper's room,
// 1 to 3 robots, errors inside and exactly on the bounds, q = 0 and q = 1 (one measurement
// pushed outside its bounds); the solver is stopped at random steps and the truth must be
// inside every robot's enclosure each time. At a box budget every robot has had its share.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "boundloc/solver.hpp"
#include "property/solver/scenario.hpp"
#include "support/alloc_guard.hpp"

namespace boundloc {
namespace {
namespace anytime {  // names of its own in the test executable's unity build

using test::ErrorMode;
using test::Scenario;

constexpr int kProblems = test::kSlowBuild ? 2 : 6;  // per scenario, error mode and q
constexpr int kStops = 6;                            // random stops per problem
/// Relaxed (q = 1) full solves pave weak geometry finely: the reference solve stops here.
constexpr std::uint64_t kRelaxedBudget = 3000;

SolverWorkspace<kMaxRobots> g_ws;
Result g_res;

void expect_truth_inside(const Result& res, const test::Truth& truth, const std::string& what) {
  ASSERT_NE(res.status, SolveStatus::Infeasible) << what;
  ASSERT_EQ(res.robots.size(), truth.n) << what;
  for (std::size_t r = 0; r < truth.n; ++r) {
    EXPECT_TRUE(contains_pose(res.robots[r].hull, truth.pose[r])) << what << " robot " << r;
    EXPECT_TRUE(res.robots[r].contains(truth.pose[r])) << what << " robot " << r;
  }
}

/// A problem of the scenario; with q = 1 one measurement is pushed outside its bounds.
void make(test::ScenarioGen& gen, Scenario sc, ErrorMode mode, std::uint32_t q, Problem& p, test::Truth& truth) {
  ASSERT_TRUE(gen.make(sc, mode, 0.03, p, truth));
  p.solver.epsilon_yaw_rad = 0.015;
  p.solver.max_outliers = q;
  if (q == 0) return;
  std::array<MeasurementId, kMaxMeasurements> ids;
  (void)gen.corrupt(p, 1, test::Corrupt::Any, ids);
  p.solver.max_boxes = kRelaxedBudget;
  ASSERT_TRUE(p.validate().ok());
}

TEST(AnyTimeOrder, StoppedAtRandomStepsEveryRobotEnclosesItsTruth) {
  const Scenario scs[4] = {Scenario::OneRobot, Scenario::TwoFull, Scenario::TwoOneLandmark, Scenario::ThreeOneBlind};
  int n_checks = 0;
  for (const std::uint32_t q : {0u, 1u})
    for (const ErrorMode mode : {ErrorMode::Inside, ErrorMode::OnBounds})
      for (const Scenario sc : scs) {
        test::ScenarioGen gen(4000u + static_cast<unsigned>(sc) * 13u + static_cast<unsigned>(mode) * 5u + q);
        Problem p;
        test::Truth truth;
        for (int i = 0; i < kProblems; ++i) {
          const std::string what = "q " + std::to_string(q) + " mode " + std::to_string(static_cast<int>(mode)) +
                                   " scenario " + std::to_string(static_cast<int>(sc)) + " problem " +
                                   std::to_string(i);
          make(gen, sc, mode, q, p, truth);
          if (HasFailure()) return;
          Solver full;
          (void)full.solve(p, g_ws.view(), nullptr, g_res);
          expect_truth_inside(g_res, truth, what + " full");
          const std::uint64_t n = g_res.stats.boxes_processed;
          // Stops at random steps of one run (current_enclosure()), each followed by a
          // random number of single steps; no allocation on the way.
          Solver s;
          ASSERT_TRUE(s.start(p, g_ws.view(), nullptr).ok());
          for (int k = 0; k < kStops && !s.done(); ++k) {
            const auto more = static_cast<std::uint64_t>(gen.uni(1.0, 0.4 * static_cast<double>(n) + 2.0));
            test::AllocGuard guard;
            for (std::uint64_t j = 0; j < more && s.step(1); ++j) {}
            s.current_enclosure(g_res);
            EXPECT_EQ(guard.count(), 0u) << what;
            expect_truth_inside(g_res, truth, what + " stopped after " + std::to_string(s.stats().boxes_processed));
            ++n_checks;
          }
          // A box budget at a random fraction of the full solve: the final result (refined).
          p.solver.max_boxes = 1 + static_cast<std::uint64_t>(gen.uni(0.0, 1.0) * static_cast<double>(n));
          Solver b;
          (void)b.solve(p, g_ws.view(), nullptr, g_res);
          expect_truth_inside(g_res, truth, what + " budget " + std::to_string(p.solver.max_boxes));
          ++n_checks;
          if (HasFailure()) return;
        }
      }
  std::printf("any-time order: %d stops checked\n", n_checks);
}

/// True when robot r's work differs from its single start box (some box of it was processed).
bool has_been_searched(const RobotWork& w, const PoseBox& start_box) {
  return !(w.accepted.empty() && w.stack.size() == 1 && w.stack[0] == start_box);
}

TEST(AnyTimeOrder, AtABoxBudgetEveryRobotHasHadItsShare) {
  // GIVEN two- and three-robot problems and a box budget of 10 % of a full solve (the
  // integrator's 30 ms cut), or of one turn of each robot
  const Scenario scs[3] = {Scenario::TwoFull, Scenario::TwoOneLandmark, Scenario::ThreeOneBlind};
  test::ScenarioGen gen(4100);
  Problem p;
  test::Truth truth;
  for (int i = 0; i < 3 * kProblems; ++i) {
    ASSERT_TRUE(gen.make(scs[i % 3], i % 2 ? ErrorMode::OnBounds : ErrorMode::Inside, 0.03, p, truth));
    p.solver.epsilon_yaw_rad = 0.015;
    Solver full;
    (void)full.solve(p, g_ws.view(), nullptr, g_res);
    // One turn of every robot: 1 + its image points boxes each (DecoupledSearch).
    std::uint64_t round = 0;
    for (std::size_t r = 0; r < truth.n; ++r) round += 1 + p.robots[r].image_points.size();
    for (const std::uint64_t budget : {round, std::max(round, g_res.stats.boxes_processed / 10)}) {
      p.solver.max_boxes = budget;
      // WHEN the solver is stopped by the budget
      Solver s;
      ASSERT_TRUE(s.start(p, g_ws.view(), nullptr).ok());
      std::array<PoseBox, kMaxRobots> start_box{};
      for (std::size_t r = 0; r < truth.n; ++r) start_box[r] = g_ws.robots[r].stack[0];
      while (s.step(64)) {}
      ASSERT_EQ(s.status(), SolveStatus::BudgetExhausted) << "problem " << i << " budget " << budget;
      // THEN every robot has had boxes processed, and its enclosure holds its truth
      for (std::size_t r = 0; r < truth.n; ++r)
        EXPECT_TRUE(has_been_searched(g_ws.robots[r], start_box[r]))
            << "problem " << i << " budget " << budget << " of " << g_res.stats.boxes_processed << ": robot " << r
            << " still holds its start box only";
      s.current_enclosure(g_res);
      expect_truth_inside(g_res, truth, "share problem " + std::to_string(i));
      if (HasFailure()) return;
    }
  }
}

}  // namespace anytime
}  // namespace
}  // namespace boundloc
