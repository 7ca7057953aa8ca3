// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <limits>

#include "boundloc/assert.hpp"
#include "boundloc/interval_angle.hpp"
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
  EXPECT_EQ(g_res.robots.size(), 2u);
  EXPECT_GT(g_res.stats.boxes_processed, 10u);
  EXPECT_GT(g_res.stats.contractor_calls, g_res.stats.boxes_processed);
  for (std::size_t r = 0; r < 2; ++r) {
    const RobotResult& rr = g_res.robots[r];
    EXPECT_EQ(rr.id, static_cast<std::int32_t>(r + 1));
    ASSERT_GT(rr.boxes.size(), 0u);
    for (std::size_t i = 0; i < rr.boxes.size(); ++i) {
      EXPECT_LT(rr.boxes[i][0].diam(), 0.03);
      EXPECT_LT(rr.boxes[i][1].diam(), 0.03);
      EXPECT_LT(rr.boxes[i][2].diam(), 0.03);
      EXPECT_TRUE(rr.boxes[i][0].is_subset(rr.hull[pose::kX]));
    }
    EXPECT_TRUE(contains_pose(rr.hull, t.pose[r]));
    EXPECT_TRUE(contains_pose(rr.hull, rr.center));
    EXPECT_TRUE(contains_pose(rr.hull, rr.refined));
    EXPECT_FALSE(rr.yaw_ambiguous);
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

TEST(SolverSeeds, MoreSeedsThanTheStackAreMergedAndEveryCoveredSolutionKept) {
  // GIVEN robot 1 seeded with kStackCapacity + 40 small boxes tiling a region around its
  // truth (yaw stated a whole turn away), in both searches and at every stop
  for (const SearchMode mode : {SearchMode::Decoupled, SearchMode::Joint})
    for (int seed = 0; seed < 6; ++seed) {
      test::ScenarioGen gen(400 + static_cast<std::uint64_t>(seed));
      Problem p;
      test::Truth t;
      ASSERT_TRUE(gen.make(test::Scenario::TwoFull, test::ErrorMode::OnBounds, 0.05, p, t));
      p.solver.mode = mode;
      p.solver.max_boxes = seed % 2 == 0 ? 0 : 5 + 40 * static_cast<std::uint64_t>(seed);
      static std::array<PoseBox, kStackCapacity + 40> boxes;
      const Pose& x = t.pose[0];
      for (std::size_t i = 0; i < boxes.size(); ++i) {
        const double dx = 0.02 * static_cast<double>(i % 20) - 0.2, dy = 0.02 * static_cast<double>(i / 20) - 0.1;
        boxes[i] = p.robots[0].prior;
        boxes[i][pose::kX] = Interval(x[0] + dx - 0.001, x[0] + dx + 0.021);
        boxes[i][pose::kY] = Interval(x[1] + dy - 0.001, x[1] + dy + 0.021);
        boxes[i][pose::kYaw] = shift_turns(Interval(x[5] - 0.3, x[5] + 0.3), 1.0);
      }
      const std::array<RobotSeed, 1> seeds{RobotSeed{true, std::span<const PoseBox>(boxes)}};
      Solver s;
      // WHEN it is solved from them
      ASSERT_TRUE(s.start(p, seeds, g_ws.view(), nullptr).ok());
      while (s.step(64)) {}
      s.finish(g_res);
      // THEN both truths are inside, and robot 1's domain inside the seeds' hull
      ASSERT_NE(g_res.status, SolveStatus::Infeasible) << "seed " << seed;
      EXPECT_TRUE(g_res.robots[0].contains(x)) << "seed " << seed;
      EXPECT_TRUE(g_res.robots[1].contains(t.pose[1])) << "seed " << seed;
      EXPECT_GE(g_res.robots[0].hull[pose::kX].lb(), x[0] - 0.2 - 0.001 - 1e-9);
      EXPECT_LE(g_res.robots[0].hull[pose::kY].ub(), x[1] + 0.02 * 14 - 0.1 + 0.021 + 1e-9);
    }
}

TEST(SolverSeeds, SeedsOutsideThePriorProveTheEpochEmpty) {
  test::ScenarioGen gen(410);
  Problem p;
  test::Truth t;
  ASSERT_TRUE(gen.make(test::Scenario::TwoFull, test::ErrorMode::Inside, 0.05, p, t));
  PoseBox far = p.robots[1].prior;
  far[pose::kX] = Interval(100.0, 101.0);
  const std::array<RobotSeed, 2> seeds{RobotSeed{}, RobotSeed{true, std::span<const PoseBox>(&far, 1)}};
  Solver s;
  ASSERT_TRUE(s.start(p, seeds, g_ws.view(), nullptr).ok());
  EXPECT_TRUE(s.done());
  EXPECT_EQ(s.status(), SolveStatus::Infeasible);
  const std::array<RobotSeed, 2> none{RobotSeed{}, RobotSeed{true, {}}};
  ASSERT_TRUE(s.start(p, none, g_ws.view(), nullptr).ok());
  EXPECT_EQ(s.status(), SolveStatus::Infeasible) << "a seeded robot without a seed keeps no pose";
  const std::array<RobotSeed, 2> filter{RobotSeed{}, RobotSeed{true, std::span<const PoseBox>(&far, 1), true}};
  ASSERT_TRUE(s.start(p, filter, g_ws.view(), nullptr).ok());
  EXPECT_EQ(s.status(), SolveStatus::Infeasible) << "a filter outside the prior";
  const std::array<RobotSeed, 2> no_filter{RobotSeed{}, RobotSeed{true, {}, true}};
  ASSERT_TRUE(s.start(p, no_filter, g_ws.view(), nullptr).ok());
  EXPECT_EQ(s.status(), SolveStatus::Infeasible) << "a filter without a box";
}

/// Four filter seeds around robot r's truth (a 2 x 2 grid, 0.3 m wide, not centred on
/// it), in the prior's other components, yaw stated a whole turn away.
std::array<PoseBox, 4> filter_seeds(const Problem& p, const test::Truth& t, std::size_t r, double shift) {
  std::array<PoseBox, 4> f{};
  const Pose& x = t.pose[r];
  for (std::size_t i = 0; i < 4; ++i) {
    f[i] = p.robots[r].prior;
    const double x0 = x[0] - 0.2 + shift + 0.15 * static_cast<double>(i % 2);
    const double y0 = x[1] - 0.1 - shift + 0.15 * static_cast<double>(i / 2);
    f[i][pose::kX] = Interval(x0, x0 + 0.15);
    f[i][pose::kY] = Interval(y0, y0 + 0.15);
    f[i][pose::kYaw] = shift_turns(Interval(x[5] - 0.25, x[5] + 0.25), 1.0);
  }
  return f;
}

TEST(SolverSeeds, FilterKeepsTheTruthInsideTheSeedsAtEveryStop) {
  // GIVEN every scenario, errors inside and exactly on the bounds, both searches, each
  // robot filtered by seeds holding its truth, and stops after any number of boxes
  int runs = 0;
  for (const test::Scenario sc : {test::Scenario::OneRobot, test::Scenario::TwoFull, test::Scenario::TwoOneLandmark,
                                  test::Scenario::ThreeOneBlind})
    for (const test::ErrorMode em : {test::ErrorMode::Inside, test::ErrorMode::OnBounds})
      for (const SearchMode mode : {SearchMode::Decoupled, SearchMode::Joint})
        for (int k = 0; k < 4; ++k) {
          test::ScenarioGen gen(500 + static_cast<std::uint64_t>(runs));
          Problem p;
          test::Truth t;
          ASSERT_TRUE(gen.make(sc, em, 0.05, p, t));
          p.solver.mode = mode;
          p.solver.max_boxes = k == 0 ? 0 : static_cast<std::uint64_t>(1 + 37 * k * k);
          static std::array<std::array<PoseBox, 4>, 3> boxes;
          std::array<RobotSeed, 3> seeds{};
          for (std::size_t r = 0; r < t.n; ++r) {
            boxes[r] = filter_seeds(p, t, r, 0.02 * static_cast<double>(k));
            seeds[r] = RobotSeed{true, std::span<const PoseBox>(boxes[r]), true};
          }
          Solver s;
          // WHEN it is solved with the filter
          ASSERT_TRUE(s.start(p, std::span<const RobotSeed>(seeds.data(), t.n), g_ws.view(), nullptr).ok());
          while (s.step(16)) {}
          s.finish(g_res);
          ++runs;
          // THEN every truth is inside, and every domain inside its seeds' hull
          ASSERT_NE(g_res.status, SolveStatus::Infeasible) << "run " << runs;
          for (std::size_t r = 0; r < t.n; ++r) {
            EXPECT_TRUE(g_res.robots[r].contains(t.pose[r])) << "run " << runs << " robot " << r;
            Box3 h;
            h.set_empty();
            for (const PoseBox& b : boxes[r]) h.unite(position_of(b));
            EXPECT_TRUE(g_res.robots[r].hull[pose::kX].is_subset(h[0])) << "run " << runs << " robot " << r;
            EXPECT_TRUE(g_res.robots[r].hull[pose::kY].is_subset(h[1])) << "run " << runs << " robot " << r;
          }
        }
  std::printf("filtered solves: %d\n", runs);
}

TEST(SolverSeeds, FilterOnOneRobotLiesInsideTheUnseededDomain) {
  // GIVEN one robot, errors inside and on the bounds, seeds holding its truth
  for (int k = 0; k < 16; ++k) {
    test::ScenarioGen gen(600 + static_cast<std::uint64_t>(k));
    Problem p;
    test::Truth t;
    ASSERT_TRUE(gen.make(test::Scenario::OneRobot, k % 2 == 0 ? test::ErrorMode::Inside : test::ErrorMode::OnBounds,
                         0.03, p, t));
    Solver s;
    (void)s.solve(p, g_ws.view(), nullptr, g_res);
    const PoseBox alone = g_res.robots[0].hull;
    const std::uint64_t alone_boxes = g_res.stats.boxes_processed;
    const std::array<PoseBox, 4> boxes = filter_seeds(p, t, 0, 0.01 * static_cast<double>(k % 5));
    const std::array<RobotSeed, 1> seeds{RobotSeed{true, std::span<const PoseBox>(boxes), true}};
    // WHEN it is solved with the filter
    ASSERT_TRUE(s.start(p, seeds, g_ws.view(), nullptr).ok());
    while (s.step(64)) {}
    s.finish(g_res);
    // THEN the domain holds the truth and lies inside the unseeded one, for fewer boxes
    EXPECT_TRUE(g_res.robots[0].contains(t.pose[0])) << k;
    EXPECT_TRUE(g_res.robots[0].hull[pose::kX].is_subset(alone[pose::kX])) << k;
    EXPECT_TRUE(g_res.robots[0].hull[pose::kY].is_subset(alone[pose::kY])) << k;
    EXPECT_LE(g_res.stats.boxes_processed, alone_boxes) << k;
  }
}

TEST(Solver, BoxBudgetStopsAndSaysSo) {
  test::ScenarioGen gen(4);
  Problem p;
  test::Truth t;
  ASSERT_TRUE(gen.make(test::Scenario::OneRobot, test::ErrorMode::Inside, 0.03, p, t));
  p.solver.max_boxes = 5;
  Solver s;
  EXPECT_EQ(s.solve(p, g_ws.view(), nullptr, g_res), SolveStatus::BudgetExhausted);
  EXPECT_TRUE(g_res.stats.box_budget_reached);
  EXPECT_FALSE(g_res.stats.deadline_reached);
  EXPECT_EQ(g_res.stats.boxes_processed, 5u);
  EXPECT_TRUE(g_res.robots[0].contains(t.pose[0]));
}

TEST(SolverEpsilonRel, OutsideZeroToOneIsABadSetting) {
  test::ScenarioGen gen(4);
  Problem p;
  test::Truth t;
  ASSERT_TRUE(gen.make(test::Scenario::OneRobot, test::ErrorMode::Inside, 0.03, p, t));
  for (const double bad : {-0.01, 1.0, std::numeric_limits<double>::quiet_NaN()}) {
    p.solver.epsilon_rel = bad;
    const ProblemCheck c = p.validate();
    EXPECT_EQ(c.error, ProblemError::BadSettings) << bad;
    EXPECT_EQ(c.field, ProblemField::Solver) << bad;
  }
}

TEST(SolverEpsilonRel, ARobotSeeingNoLandmarkStopsPavingItsRingAtTheRelativeSize) {
  // GIVEN one robot with no landmark in view (its base range alone: a ring 6-8 m wide)
  test::ScenarioGen gen(41);
  Problem p;
  test::Truth t;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(
        gen.make(test::Scenario::OneRobot, i % 2 ? test::ErrorMode::OnBounds : test::ErrorMode::Inside, 0.03, p, t));
    (void)p.robots[0].image_points.resize(0);
    // WHEN it is solved with epsilon_rel 0 and with the default
    p.solver.epsilon_rel = 0.0;
    Solver s;
    const SolveStatus st = s.solve(p, g_ws.view(), nullptr, g_res);
    ASSERT_TRUE(st == SolveStatus::Complete || st == SolveStatus::CapacityReached) << to_string(st);
    const std::uint64_t fine_boxes = g_res.stats.boxes_processed;
    const PoseBox fine = g_res.robots[0].hull;
    // The ring's frontier outgrows the stack: the depth-first dives keep every box bisectable.
    EXPECT_FALSE(g_ws.robots[0].kept_whole) << i;
    // Stopped inside those dives, the enclosure still holds the truth.
    Solver part;
    ASSERT_TRUE(part.start(p, g_ws.view(), nullptr).ok());
    for (std::uint64_t k = 0; k < fine_boxes / 2 + 7 * static_cast<std::uint64_t>(i); ++k) part.step(1);
    part.current_enclosure(g_res);
    EXPECT_TRUE(g_res.robots[0].contains(t.pose[0])) << i;
    p.solver.epsilon_rel = SolverSettings{}.epsilon_rel;
    (void)s.solve(p, g_ws.view(), nullptr, g_res);
    // THEN the default processes at most half the boxes, keeps the truth, and its hull is
    // no wider than the fine one by more than one relative box (1 % of the ring's extent)
    EXPECT_LT(2 * g_res.stats.boxes_processed, fine_boxes) << i;
    EXPECT_TRUE(g_res.robots[0].contains(t.pose[0])) << i;
    for (const std::size_t k : {pose::kX, pose::kY})
      EXPECT_LE(g_res.robots[0].hull[k].diam(), fine[k].diam() * 1.01 + 1e-9) << i << " side " << k;
    std::printf("no landmark, problem %d: %llu boxes with epsilon_rel 0, %llu with %.3f\n", i,
                static_cast<unsigned long long>(fine_boxes),
                static_cast<unsigned long long>(g_res.stats.boxes_processed), p.solver.epsilon_rel);
  }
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
  EXPECT_FALSE(g_res.stats.box_budget_reached);  // a deadline is not the box budget
  EXPECT_LE(g_res.stats.boxes_processed, 20u);
  EXPECT_GE(g_res.stats.solve_us, 2000u);
  for (std::size_t r = 0; r < 2; ++r) EXPECT_TRUE(g_res.robots[r].contains(t.pose[r]));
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
  EXPECT_EQ(g_res.robots[0].boxes.size(), kMaxSubpavingBoxes);
  EXPECT_TRUE(g_res.robots[0].contains(t.pose[0]));
}

TEST(Solver, BlindRobotYawIsNotBisected) {
  test::ScenarioGen gen(7);
  Problem p;
  test::Truth t;
  ASSERT_TRUE(gen.make(test::Scenario::ThreeOneBlind, test::ErrorMode::Inside, 0.06, p, t));
  Solver s;
  (void)s.solve(p, g_ws.view(), nullptr, g_res);  // status checked through g_res
  const RobotResult& blind = g_res.robots[2];
  ASSERT_GT(blind.boxes.size(), 0u);
  for (std::size_t i = 0; i < blind.boxes.size(); ++i) EXPECT_EQ(blind.boxes[i][2], p.robots[2].prior[pose::kYaw]);
  EXPECT_TRUE(blind.contains(t.pose[2]));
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
  EXPECT_TRUE(contains_pose(j0, t.pose[0]));
  EXPECT_TRUE(contains_pose(d0, t.pose[0]));
  // Same epsilon, same contractor: widths of the same order.
  EXPECT_LT(d0[pose::kX].diam(), 2.0 * j0[pose::kX].diam() + 0.06);
}

TEST(Solver, EverySearchEndsWithEachEnclosureTheHullOfItsAcceptedBoxes) {
  // GIVEN two robots linked by a range, solved by each search
  for (const SearchMode mode : {SearchMode::Decoupled, SearchMode::Joint}) {
    test::ScenarioGen gen(8);
    Problem p;
    test::Truth t;
    ASSERT_TRUE(gen.make(test::Scenario::TwoFull, test::ErrorMode::Inside, 0.06, p, t));
    p.solver.mode = mode;
    // WHEN solved to the end
    Solver s;
    const SolveStatus st = s.solve(p, g_ws.view(), nullptr, g_res);
    ASSERT_TRUE(st == SolveStatus::Complete || st == SolveStatus::CapacityReached) << to_string(st);
    // THEN nothing is pending and each robot's enclosure is the hull of its accepted
    // boxes (the joint search no longer leaves a tuple there)
    for (std::size_t r = 0; r < p.robots.size(); ++r) {
      const RobotWork& w = g_ws.robots[r];
      PoseBox h;
      h.set_empty();
      for (const PoseBox& a : w.accepted) h.unite(a);
      EXPECT_TRUE(w.stack.empty());
      EXPECT_EQ(w.enclosure, h) << (mode == SearchMode::Joint ? "joint" : "decoupled") << ", robot " << r;
    }
  }
}

// Yaw is periodic (issue 12, point 2): the room turned so that the robots face -x.

/// One robot facing yaw `truth_yaw` (near +-pi), exact measurements, the given yaw prior.
void facing_minus_x(std::uint64_t seed, double truth_yaw, const Interval& yaw_prior, Problem& p, test::Truth& t,
                    test::Scenario sc = test::Scenario::OneRobot) {
  test::ScenarioGen gen(seed);
  gen.quarter_turns = 1;
  gen.truth_yaw = truth_yaw;
  gen.yaw_prior = yaw_prior;
  ASSERT_TRUE(gen.make(sc, test::ErrorMode::Inside, 0.03, p, t));
  ASSERT_TRUE(p.validate().ok());
}

TEST(SolverOutliers, OneBiasedBaseRangeIsToleratedAndNamed) {
  // GIVEN one robot whose base range is 1 m long (every other bound holds)
  test::ScenarioGen gen(13);
  Problem p;
  test::Truth t;
  ASSERT_TRUE(gen.make(test::Scenario::OneRobot, test::ErrorMode::Inside, 0.03, p, t));
  p.robots[0].range_to_base_m = p.robots[0].range_to_base_m + Interval(1.0);
  // WHEN solved with every bound kept, THEN there is no domain (or one without the truth)
  Solver s;
  const SolveStatus st0 = s.solve(p, g_ws.view(), nullptr, g_res);
  EXPECT_TRUE(st0 == SolveStatus::Infeasible || !g_res.robots[0].contains(t.pose[0]));
  EXPECT_EQ(g_res.outliers.size(), 0u);
  // WHEN one outlier is allowed, THEN the truth is inside; the range may be named, nothing
  // else (here the biased range fits two of the image points: it is not named)
  p.solver.max_outliers = 1;
  const SolveStatus st1 = s.solve(p, g_ws.view(), nullptr, g_res);
  ASSERT_EQ(st1, SolveStatus::Complete);
  EXPECT_TRUE(g_res.robots[0].contains(t.pose[0]));
  ASSERT_LE(g_res.outliers.size(), 1u);
  for (std::size_t i = 0; i < g_res.outliers.size(); ++i) {
    EXPECT_EQ(g_res.outliers[i].kind, MeasurementId::Kind::RangeToBase);
    EXPECT_EQ(g_res.outliers[i].robot, 1);
  }
  EXPECT_LT(g_res.robots[0].hull[pose::kX].diam(), 2.0);
}

TEST(SolverOutliers, BiasedInterRangeIsNamedByItsPairAndTheTruthKept) {
  // GIVEN two robots whose inter-robot range is 1.2 m short
  test::ScenarioGen gen(14);
  Problem p;
  test::Truth t;
  ASSERT_TRUE(gen.make(test::Scenario::TwoFull, test::ErrorMode::OnBounds, 0.03, p, t));
  ASSERT_EQ(p.inter_ranges.size(), 1u);
  p.inter_ranges[0].range_m = p.inter_ranges[0].range_m - Interval(1.2);
  p.solver.max_outliers = 1;
  for (const SearchMode mode : {SearchMode::Decoupled, SearchMode::Joint}) {
    p.solver.mode = mode;
    Solver s;
    (void)s.solve(p, g_ws.view(), nullptr, g_res);
    ASSERT_NE(g_res.status, SolveStatus::Infeasible);
    for (std::size_t r = 0; r < 2; ++r) EXPECT_TRUE(g_res.robots[r].contains(t.pose[r])) << r;
    for (std::size_t i = 0; i < g_res.outliers.size(); ++i) {
      EXPECT_EQ(g_res.outliers[i].kind, MeasurementId::Kind::InterRange);
      EXPECT_EQ(g_res.outliers[i].a, 1);
      EXPECT_EQ(g_res.outliers[i].b, 2);
    }
    EXPECT_LE(g_res.outliers.size(), 1u);
  }
}

TEST(SolverOutliers, MoreViolationsThanQIsAProofOfEmpty) {
  // GIVEN one robot with two image points 40 px off and a 1 m long base range, q = 1
  test::ScenarioGen gen(15);
  Problem p;
  test::Truth t;
  ASSERT_TRUE(gen.make(test::Scenario::OneRobot, test::ErrorMode::Inside, 0.06, p, t));
  RobotInput& ro = p.robots[0];
  ro.image_points[0].u_px = ro.image_points[0].u_px + Interval(40.0);
  ro.image_points[2].u_px = ro.image_points[2].u_px - Interval(40.0);
  ro.range_to_base_m = ro.range_to_base_m + Interval(1.0);
  p.solver.max_outliers = 1;
  Solver s;
  // THEN no pose violates at most one of them: empty
  EXPECT_EQ(s.solve(p, g_ws.view(), nullptr, g_res), SolveStatus::Infeasible);
  EXPECT_EQ(g_res.outliers.size(), 0u);
}

TEST(SolverYaw, HeadingNearPiWithAWholeCirclePriorIsNotAValid180DegreeError) {
  // GIVEN the case: true heading 3.13 rad, prior [-pi, pi]
  Problem p;
  test::Truth t;
  facing_minus_x(41, 3.13, Interval(-3.141592653589793, 3.141592653589793), p, t);
  // WHEN solved
  Solver s;
  (void)s.solve(p, g_ws.view(), nullptr, g_res);  // status checked through g_res
  const RobotResult& rr = g_res.robots[0];
  // THEN the domain holds the truth, its hull is the short arc round pi, not [-pi, pi]
  ASSERT_TRUE(rr.contains(t.pose[0]));
  const Interval yaw = rr.hull[pose::kYaw];
  EXPECT_LT(yaw.diam(), 0.2) << "yaw hull [" << yaw.lb() << ", " << yaw.ub() << "]";
  // AND the centre and refinement point at the truth, not 180 degrees away
  EXPECT_LT(yaw_distance(rr.center[pose::kYaw], 3.13), 0.1) << "centre yaw " << rr.center[pose::kYaw];
  EXPECT_FALSE(rr.yaw_ambiguous);
  EXPECT_LT(yaw_distance(rr.refined[pose::kYaw], 3.13), 0.02) << "refined yaw " << rr.refined[pose::kYaw];
  EXPECT_TRUE(rr.refined_valid);
  EXPECT_TRUE(contains_pose(rr.hull, rr.refined));
  std::printf("heading 3.13, prior [-pi, pi]: yaw hull [%.4f, %.4f], centre %.4f, refined %.4f (valid %d)\n", yaw.lb(),
              yaw.ub(), rr.center[pose::kYaw], rr.refined[pose::kYaw], rr.refined_valid ? 1 : 0);
}

TEST(SolverYaw, PriorsCrossingPiGiveTheSameDomainUpToTwoPi) {
  // [2.8, 3.6] and [-3.48, -2.68] say the same (formats/problem-v1.md, angles); truth -3.0.
  const Interval priors[4] = {Interval(2.8, 3.6), Interval(-3.48, -2.68),
                              Interval(2.8 + 4 * 6.283185307179586, 3.6 + 4 * 6.283185307179586),
                              Interval(-3.48 - 6.283185307179586, -2.68 - 6.283185307179586)};
  PoseBox hull[4];
  for (int i = 0; i < 4; ++i) {
    Problem p;
    test::Truth t;
    facing_minus_x(42, -3.0, priors[i], p, t);
    Solver s;
    (void)s.solve(p, g_ws.view(), nullptr, g_res);  // status checked through g_res
    ASSERT_NE(g_res.status, SolveStatus::Infeasible) << i;
    EXPECT_TRUE(g_res.robots[0].contains(t.pose[0])) << i;
    hull[i] = g_res.robots[0].hull;
  }
  for (int i = 1; i < 4; ++i) {
    for (std::size_t k = 0; k < 5; ++k) {
      EXPECT_NEAR(hull[i][k].lb(), hull[0][k].lb(), 1e-6) << i << " " << k;
      EXPECT_NEAR(hull[i][k].ub(), hull[0][k].ub(), 1e-6) << i << " " << k;
    }
    EXPECT_NEAR(yaw_distance(hull[i][pose::kYaw].lb(), hull[0][pose::kYaw].lb()), 0.0, 1e-6) << i;
    EXPECT_NEAR(hull[i][pose::kYaw].diam(), hull[0][pose::kYaw].diam(), 1e-6) << i;
  }
}

TEST(SolverYaw, WidePriorsStatedBeyondPi) {
  for (const Interval prior : {Interval(-10.0, 10.0), Interval(0.0, 6.3), Interval(-3.1416, 3.1416),
                               Interval(1e6, 1e6 + 7.0), shift_turns(Interval(-3.3, -2.9), 1000.0)}) {
    Problem p;
    test::Truth t;
    facing_minus_x(43, -3.12, prior, p, t);
    Solver s;
    (void)s.solve(p, g_ws.view(), nullptr, g_res);  // status checked through g_res
    const RobotResult& rr = g_res.robots[0];
    ASSERT_TRUE(rr.contains(t.pose[0])) << prior.lb();
    EXPECT_LT(rr.hull[pose::kYaw].diam(), 0.2) << prior.lb();
    EXPECT_LT(yaw_distance(rr.center[pose::kYaw], -3.12), 0.1) << prior.lb();
  }
}

TEST(SolverYaw, UnconstrainedYawIsFlaggedAmbiguousAndNotValid) {
  // A robot without image points and a prior of the whole circle: x, y from ranges,
  // heading unknown.
  Problem p;
  test::Truth t;
  facing_minus_x(44, 3.0, Interval(-3.1416, 3.1416), p, t, test::Scenario::ThreeOneBlind);
  Solver s;
  (void)s.solve(p, g_ws.view(), nullptr, g_res);  // status checked through g_res
  const RobotResult& blind = g_res.robots[2];
  EXPECT_TRUE(blind.contains(t.pose[2]));
  EXPECT_TRUE(blind.yaw_ambiguous);
  EXPECT_FALSE(blind.refined_valid);
  EXPECT_FALSE(g_res.robots[0].yaw_ambiguous);
}

}  // namespace
}  // namespace boundloc

namespace boundloc {
namespace {

// Status and statistics agree at every kind of stop: a merged result subpaving is a
// capacity reached, whatever stopped the search.
TEST(Solver, CapacityFlagAgreesWithMergedBoxesAtEveryStop) {
  test::ScenarioGen gen(17);
  Problem p;
  test::Truth t;
  ASSERT_TRUE(gen.make(test::Scenario::ThreeOneBlind, test::ErrorMode::Inside, 0.004, p, t));
  int merged_stops = 0;
  for (std::uint64_t budget : {50u, 400u, 1500u, 4000u, 12000u, 0u}) {
    p.solver.max_boxes = budget;
    Solver s;
    const SolveStatus st = s.solve(p, g_ws.view(), nullptr, g_res);
    bool any_merged = false;
    for (std::size_t r = 0; r < g_res.robots.size(); ++r) any_merged = any_merged || g_res.robots[r].boxes_merged;
    if (any_merged) ++merged_stops;
    EXPECT_TRUE(!any_merged || g_res.stats.capacity_reached) << "budget " << budget;
    EXPECT_EQ(g_res.stats.box_budget_reached, st == SolveStatus::BudgetExhausted) << "budget " << budget;
    EXPECT_FALSE(g_res.stats.deadline_reached);
    for (std::size_t r = 0; r < g_res.robots.size(); ++r) EXPECT_TRUE(g_res.robots[r].contains(t.pose[r])) << budget;
  }
  EXPECT_GT(merged_stops, 0) << "no stop merged boxes: the test checks nothing";
}

}  // namespace
}  // namespace boundloc

// A broken precondition goes to the installed handler, then the process aborts.
namespace {
void print_and_return(const char* expr, const char* file, int line) noexcept {
  std::fprintf(stderr, "precondition %s broken at %s:%d\n", expr, file, line);
}
}  // namespace

TEST(SolverPreconditions, ARobotIndexBeyondTheProblemGoesToTheHandlerThenAborts) {
  EXPECT_DEATH(
      {
        boundloc::set_assert_handler(&print_and_return);
        static boundloc::SolverWorkspace<2> ws;
        boundloc::SearchContext c;
        c.ws = ws.view();
        c.n_robots = 1;
        c.update_enclosure(1);  // robot 1 of a one-robot problem
      },
      "precondition r < n_robots && n_robots <= ws.robots.size\\(\\) broken at .*solver.cpp");
  // Without a handler the abort is immediate.
  EXPECT_DEATH(
      {
        boundloc::set_assert_handler(nullptr);
        static boundloc::SolverWorkspace<2> ws;
        boundloc::SearchContext c;
        c.ws = ws.view();
        c.n_robots = 3;
        c.update_enclosure(0);  // a workspace of 2 for 3 robots
      },
      "");
}
