// SPDX-License-Identifier: Apache-2.0
// The tracker's guarantee as properties: random trajectories in the paper's room with
// measurement errors inside and exactly on their bounds, motion inside and exactly at its
// bounds (speed norm, yaw rate across +-pi), any-time stops, robots without measurements,
// carried-set merging and a violated motion bound. The truth must lie in every tracked
// domain, each no wider than the epoch solved alone (up to epsilon).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <tuple>

#include "boundloc/tracker.hpp"
#include "property/solver/scenario.hpp"
#include "support/alloc_guard.hpp"

namespace boundloc {
namespace {

using test::ErrorMode;

/// Trajectories per test: 12, 2 where every instruction is slow (sanitizers, qemu), times
/// BOUNDLOC_PROPERTY_SCALE.
int trajectories() {
  double n = 12.0;
#if defined(__SANITIZE_ADDRESS__) || defined(__aarch64__)
  n = 2.0;
#endif
  if (const char* e = std::getenv("BOUNDLOC_PROPERTY_SCALE")) n *= std::atof(e);
  return std::max(1, static_cast<int>(n));
}
const int kTrajectories = trajectories();
constexpr int kEpochs = 12;
constexpr std::uint64_t kDtUs = 200'000;
constexpr double kVmax = 1.5, kVzMax = 0.5, kWmax = 0.8, kEps = 0.05;
constexpr double kPi = 3.14159265358979323846;

Tracker g_tracker;
SolverWorkspace<kMaxRobots> g_ws;
Result g_res, g_alone;
Solver g_solver;

struct Team {
  std::array<Pose, 2> pose{};
  std::size_t n = 2;
  std::array<bool, 2> blind{};  // no measurement at all this epoch
};

std::array<MotionBounds, 2> motion() {
  std::array<MotionBounds, 2> m{};
  for (std::size_t r = 0; r < 2; ++r) {
    m[r].id = static_cast<std::int32_t>(r + 1);
    m[r].max_speed_mps = kVmax;
    m[r].max_vertical_speed_mps = kVzMax;
    m[r].max_yaw_rate_rps = kWmax;
  }
  return m;
}

/// (x, y) turned by q quarter turns about z, exactly.
void turn(int q, double& x, double& y) {
  for (int i = 0; i < q; ++i) {
    const double x0 = x;
    x = -y;
    y = x0;
  }
}

/// The epoch of a team pose in the paper's room turned by q quarter turns; landmarks out
/// of view are not observed.
void build(test::ScenarioGen& g, ErrorMode mode, int q, const Team& team, Problem& p) {
  p = Problem{};
  std::array<std::array<double, 3>, 3> lms{{{-1.5, 8.0, 1.2}, {0.0, 8.0, 1.8}, {1.5, 8.0, 1.2}}};
  for (auto& l : lms) turn(q, l[0], l[1]);
  for (std::size_t i = 0; i < 3; ++i)
    (void)p.add_landmark(static_cast<std::int32_t>(10 + i),
                         Box3(std::array<Interval, 3>{g.meas(mode, lms[i][0], 0.001), g.meas(mode, lms[i][1], 0.001),
                                                      g.meas(mode, lms[i][2], 0.001)}));
  for (std::size_t r = 0; r < team.n; ++r) {
    const Pose& t = team.pose[r];
    PoseBox prior;
    double x0 = -4.0, x1 = 4.0, y0 = 0.0, y1 = 8.0;
    if (q == 1) {
      x0 = -8.0;
      x1 = 0.0;
      y0 = -4.0;
      y1 = 4.0;
    }
    prior[pose::kX] = Interval(x0, x1);
    prior[pose::kY] = Interval(y0, y1);
    prior[pose::kZ] = g.meas(mode, t[2], test::kZErr);
    prior[pose::kRoll] = g.meas(mode, t[3], test::kAttErr);
    prior[pose::kPitch] = g.meas(mode, t[4], test::kAttErr);
    prior[pose::kYaw] = g.meas(mode, t[5], test::kYawErr);
    RobotInput& ro = p.robots[*p.add_robot(static_cast<std::int32_t>(r + 1), prior)];
    if (team.blind[r]) continue;
    for (std::size_t li = 0; li < 3; ++li) {
      double u = 0, v = 0;
      if (!project_point(p.camera, t, lms[li], u, v) || u < 5 || u > 635 || v < 5 || v > 475) continue;
      (void)ro.add_image_point(static_cast<std::int32_t>(10 + li), g.meas(mode, u, test::kPixErr, true),
                               g.meas(mode, v, test::kPixErr, true));
    }
    ro.set_range_to_base(g.meas(mode, std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]), test::kRangeErr, true));
  }
  if (team.n == 2 && !team.blind[0] && !team.blind[1]) {
    const Pose &A = team.pose[0], &B = team.pose[1];
    const double d =
        std::sqrt((A[0] - B[0]) * (A[0] - B[0]) + (A[1] - B[1]) * (A[1] - B[1]) + (A[2] - B[2]) * (A[2] - B[2]));
    (void)p.add_inter_range(1, 2, g.meas(mode, d, test::kRangeErr, true));
  }
  p.solver.epsilon_m = kEps;
  p.solver.epsilon_yaw_rad = kEps;
  p.solver.max_boxes = 40000;
}

/// Moves the team by one epoch: speed norm and yaw rate inside their bounds, or exactly
/// at them (at_bounds); the heading of the motion turns back at the room's edges.
void move(test::ScenarioGen& g, bool at_bounds, int q, Team& team, std::array<double, 2>& heading,
          std::array<double, 2>& yaw_rate) {
  const double dt = static_cast<double>(kDtUs) * 1e-6;
  for (std::size_t r = 0; r < team.n; ++r) {
    Pose& t = team.pose[r];
    const double s = at_bounds ? kVmax : g.uni(0.0, kVmax);
    if (!at_bounds) yaw_rate[r] = g.uni(-kWmax, kWmax);
    double x = t[0], y = t[1];
    turn((4 - q) % 4, x, y);  // to the unturned room
    double nx = x + s * dt * std::cos(heading[r]), ny = y + s * dt * std::sin(heading[r]);
    if (nx < -2.5 || nx > 2.5 || ny < 1.5 || ny > 5.5) {
      heading[r] += kPi;
      nx = x + s * dt * std::cos(heading[r]);
      ny = y + s * dt * std::sin(heading[r]);
    }
    turn(q, nx, ny);
    t[0] = nx;
    t[1] = ny;
    const double vz = at_bounds ? (t[2] > 1.55 ? -kVzMax : kVzMax) : g.uni(-kVzMax, kVzMax);
    t[2] = std::clamp(t[2] + vz * dt, 1.3, 1.7);
    const double centre = kPi / 2 + q * kPi / 2;
    if (std::fabs(yaw_distance(t[5] + yaw_rate[r] * dt, centre)) > 0.3) yaw_rate[r] = -yaw_rate[r];
    t[5] += yaw_rate[r] * dt;  // unwrapped: crosses +-pi in the turned room
  }
}

Team start_team(test::ScenarioGen& g, int q) {
  Team team;
  for (std::size_t r = 0; r < 2; ++r) {
    double x = r == 0 ? g.uni(-2.0, -0.5) : g.uni(0.5, 2.0), y = g.uni(2.0, 5.0);
    turn(q, x, y);
    team.pose[r] = {
        x, y, g.uni(1.4, 1.6), g.uni(-0.03, 0.03), g.uni(-0.03, 0.03), kPi / 2 + q * kPi / 2 + g.uni(-0.2, 0.2)};
  }
  return team;
}

void expect_contains(const Result& res, const Team& team, const char* what, int traj, int k) {
  ASSERT_NE(res.status, SolveStatus::Infeasible) << what << " trajectory " << traj << " epoch " << k;
  ASSERT_EQ(res.robots.size(), team.n);
  for (std::size_t r = 0; r < team.n; ++r) {
    EXPECT_TRUE(contains_pose(res.robots[r].hull, team.pose[r]))
        << what << " traj " << traj << " epoch " << k << " robot " << r;
    EXPECT_TRUE(res.robots[r].contains(team.pose[r])) << what << " traj " << traj << " epoch " << k << " robot " << r;
  }
}

/// A fresh tracker, the random source, the motion bounds and a team.
struct Fixture {
  explicit Fixture(std::uint64_t seed) : g(seed), m(motion()), team(start_team(g, 0)) { g_tracker.reset(); }
  test::ScenarioGen g;
  std::array<MotionBounds, 2> m;
  Team team;
  Problem& p = problem;
  static inline Problem problem;
};

struct Widths {
  double extra_max = 0.0;  // largest tracked width minus alone width, x, y
  double side_max = 0.0;   // largest bound of the tracked hull outside the alone hull
  double ratio_sum = 0.0;
  int n = 0;
};

/// Runs trajectories of n robots (2: linked by a range); checks containment every epoch and
/// the width against the epoch alone.
void run(ErrorMode mode, bool at_bounds, int q, std::uint64_t seed, const char* what, Widths& w, std::size_t n = 2) {
  test::ScenarioGen g(seed);
  const auto m = motion();
  static Problem p;
  for (int traj = 0; traj < kTrajectories; ++traj) {
    g_tracker.reset();
    Team team = start_team(g, q);
    team.n = n;
    std::array<double, 2> heading{g.uni(-kPi, kPi), g.uni(-kPi, kPi)};
    std::array<double, 2> yaw_rate{kWmax, -kWmax};
    for (int k = 0; k < kEpochs; ++k) {
      if (k > 0) move(g, at_bounds, q, team, heading, yaw_rate);
      build(g, mode, q, team, p);
      if (n == 1) p.solver.epsilon_rel = 0.0;  // the exact case: epsilon_rel reads the (smaller) tracked enclosure
      const TrackPath path = g_tracker.solve(static_cast<std::uint64_t>(k) * kDtUs, p, m, g_ws.view(), nullptr, g_res);
      ASSERT_EQ(path, k == 0 ? TrackPath::Alone : TrackPath::Tracked) << what << " traj " << traj << " epoch " << k;
      expect_contains(g_res, team, what, traj, k);
      (void)g_solver.solve(p, g_ws.view(), nullptr, g_alone);
      // One robot: the tracked search is the alone search with boxes outside the carried
      // set dropped (RobotSeed::filter), so its x, y hull lies inside the alone hull
      // exactly; the yaw hull is stated on an arc chosen to within two of YawArc's 256
      // bins. Two robots linked by a range: each searches against the other's enclosure,
      // which is tighter when tracked, and the contractors' stopping is not monotone, so
      // only up to a box of the search: each bound within epsilon of the alone hull's,
      // allowed twice over (measured: at most 1.37 epsilon).
      const double tol = n == 1 ? 0.0 : 2 * kEps;
      const double yaw_tol = n == 1 ? 2 * 6.2832 / 256 : 2 * kEps;
      for (std::size_t r = 0; r < team.n; ++r)
        for (std::size_t c : {pose::kX, pose::kY, pose::kYaw}) {
          const Interval& ht = g_res.robots[r].hull[c];
          const Interval& ha = g_alone.robots[r].hull[c];
          const double wt = ht.diam(), wa = ha.diam();
          if (c == pose::kYaw) {
            EXPECT_LE(wt, wa + yaw_tol) << what << " traj " << traj << " epoch " << k << " robot " << r;
            continue;
          }
          EXPECT_GE(ht.lb(), ha.lb() - tol)
              << what << " traj " << traj << " epoch " << k << " robot " << r << " c " << c;
          EXPECT_LE(ht.ub(), ha.ub() + tol)
              << what << " traj " << traj << " epoch " << k << " robot " << r << " c " << c;
          w.extra_max = std::max(w.extra_max, wt - wa);
          w.side_max = std::max({w.side_max, ha.lb() - ht.lb(), ht.ub() - ha.ub()});
          w.ratio_sum += wa > 0 ? wt / wa : 1.0;
          ++w.n;
        }
    }
  }
}

TEST(Tracker, TruthInsideEveryTrackedDomainErrorsInsideBounds) {
  Widths w;
  run(ErrorMode::Inside, false, 0, 1301, "inside", w);
  std::printf(
      "inside: %d trajectories x %d epochs; tracked/alone width mean %.3f, max excess %.4f m, per side %.4f m\n",
      kTrajectories, kEpochs, w.ratio_sum / w.n, w.extra_max, w.side_max);
}

TEST(Tracker, TruthInsideEveryTrackedDomainErrorsOnBounds) {
  Widths w;
  run(ErrorMode::OnBounds, false, 0, 1302, "on bounds", w);
  std::printf("on bounds: tracked/alone width mean %.3f, max excess %.4f m, per side %.4f m\n", w.ratio_sum / w.n,
              w.extra_max, w.side_max);
}

TEST(Tracker, OneRobotTrackedHullLiesInsideTheAloneHull) {
  // GIVEN one robot (no range link), errors inside and exactly on the bounds, motion
  // inside and at its bounds
  Widths w;
  run(ErrorMode::Inside, false, 0, 1311, "one robot, inside", w, 1);
  run(ErrorMode::OnBounds, true, 1, 1312, "one robot, on bounds, wrap", w, 1);
  // THEN (in run) every tracked x, y hull lies inside the alone hull
  std::printf("one robot: tracked/alone width mean %.3f, max excess %.4f m, per side %.4f m\n", w.ratio_sum / w.n,
              w.extra_max, w.side_max);
  EXPECT_LE(w.side_max, 0.0);
}

TEST(Tracker, MotionExactlyAtItsBoundsAcrossTheYawWrap) {
  // GIVEN speed norm = max, |yaw rate| = max and |vertical speed| = max every epoch, in
  // the room turned a quarter turn, so the headings cross +-pi
  Widths w;
  run(ErrorMode::OnBounds, true, 1, 1303, "at bounds, wrap", w);
  run(ErrorMode::Inside, true, 0, 1304, "at bounds", w);
}

TEST(Tracker, AnyTimeStopsKeepTheTruth) {
  test::ScenarioGen g(1305);
  const auto m = motion();
  static Problem p;
  for (int traj = 0; traj < kTrajectories; ++traj) {
    g_tracker.reset();
    Team team = start_team(g, 0);
    std::array<double, 2> heading{g.uni(-kPi, kPi), 0.3};
    std::array<double, 2> yaw_rate{kWmax, -kWmax};
    for (int k = 0; k < kEpochs; ++k) {
      if (k > 0) move(g, traj % 2 == 0, 0, team, heading, yaw_rate);
      build(g, traj % 3 == 0 ? ErrorMode::OnBounds : ErrorMode::Inside, 0, team, p);
      // WHEN the search is stopped after a random number of steps of random size
      ASSERT_TRUE(g_tracker.start(static_cast<std::uint64_t>(k) * kDtUs, p, m, g_ws.view(), nullptr).ok());
      const int steps = static_cast<int>(g.uni(0.0, 30.0));
      for (int s = 0; s < steps && g_tracker.step(static_cast<std::uint64_t>(g.uni(1.0, 40.0))); ++s) {
        if (s % 7 == 3) {
          g_tracker.current_enclosure(g_res);
          for (std::size_t r = 0; r < team.n; ++r)
            EXPECT_TRUE(g_res.robots[r].contains(team.pose[r])) << "current, traj " << traj << " epoch " << k;
        }
      }
      // THEN the result, and every later epoch carried from it, holds the truth
      (void)g_tracker.finish(g_res);
      expect_contains(g_res, team, "any-time", traj, k);
    }
  }
}

TEST(Tracker, DomainExistsInEpochsWithoutMeasurements) {
  // GIVEN robot 2 loses every measurement (camera, base range, inter-range) for 1.2 s
  test::ScenarioGen g(1306);
  const auto m = motion();
  static Problem p;
  for (int traj = 0; traj < kTrajectories / 2 + 1; ++traj) {
    g_tracker.reset();
    Team team = start_team(g, 0);
    std::array<double, 2> heading{g.uni(-kPi, kPi), g.uni(-kPi, kPi)};
    std::array<double, 2> yaw_rate{kWmax, -kWmax};
    double last_width = 0.0;
    for (int k = 0; k < kEpochs; ++k) {
      if (k > 0) move(g, false, 0, team, heading, yaw_rate);
      team.blind[1] = k >= 3 && k < 9;
      build(g, ErrorMode::Inside, 0, team, p);
      // WHEN it is tracked
      const TrackPath path = g_tracker.solve(static_cast<std::uint64_t>(k) * kDtUs, p, m, g_ws.view(), nullptr, g_res);
      // THEN its domain exists, holds the truth, and grows by at most the motion bound
      ASSERT_NE(path, TrackPath::Violation);
      expect_contains(g_res, team, "blind", traj, k);
      const RobotResult& rr = g_res.robots[1];
      ASSERT_GT(rr.boxes.size(), 0u);
      const double wx = rr.hull[pose::kX].diam();
      if (team.blind[1]) {
        EXPECT_LE(wx, last_width + 2 * kVmax * 0.2 + 2 * kEps) << "traj " << traj << " epoch " << k;
        EXPECT_LT(wx, 8.0) << "the carried set bounds it, not the room";
      }
      last_width = wx;
    }
  }
}

TEST(Tracker, MergeKeepsEveryPointAndRespectsTheCapacity) {
  // GIVEN more boxes than the capacity
  test::ScenarioGen g(1307);
  static std::array<XyYawBox, kMaxSubpavingBoxes> boxes, orig;
  for (const std::size_t n : {std::size_t{65}, std::size_t{100}, std::size_t{200}, kMaxSubpavingBoxes}) {
    for (std::size_t i = 0; i < n; ++i) {
      const double x = g.uni(-3, 3), y = g.uni(0, 6), a = g.uni(2.5, 3.8);
      boxes[i] = XyYawBox(std::array<Interval, 3>{Interval(x, x + 0.05), Interval(y, y + 0.05), Interval(a, a + 0.05)});
      orig[i] = boxes[i];
    }
    // WHEN merged to the tracker's capacity
    const std::size_t m = merge_boxes(boxes, n, kMaxTrackBoxes);
    // THEN at most that many, and every original box lies in one of them
    EXPECT_EQ(m, kMaxTrackBoxes);
    for (std::size_t i = 0; i < n; ++i) {
      bool inside = false;
      for (std::size_t j = 0; j < m && !inside; ++j) inside = orig[i].is_subset(boxes[j]);
      EXPECT_TRUE(inside) << "box " << i << " of " << n;
    }
  }
  EXPECT_EQ(merge_boxes(boxes, 10, kMaxTrackBoxes), 10u);
}

TEST(Tracker, CarriedSetOverflowMergesAndKeepsTheTruth) {
  // GIVEN a tight epsilon, so results have more boxes than kMaxTrackBoxes
  Fixture f(1308);
  auto [g, m, team] = std::tie(f.g, f.m, f.team);
  Problem& p = f.p;
  const std::uint64_t merged_before = g_tracker.stats().boxes_merged;
  std::array<double, 2> heading{0.2, 2.0};
  std::array<double, 2> yaw_rate{kWmax, -kWmax};
  for (int k = 0; k < 6; ++k) {
    if (k > 0) move(g, true, 0, team, heading, yaw_rate);
    build(g, ErrorMode::Inside, 0, team, p);
    p.solver.epsilon_m = 0.01;
    p.solver.epsilon_yaw_rad = 0.01;
    (void)g_tracker.solve(static_cast<std::uint64_t>(k) * kDtUs, p, m, g_ws.view(), nullptr, g_res);
    expect_contains(g_res, team, "overflow", 0, k);
    for (std::size_t r = 0; r < 2; ++r)
      ASSERT_LE(g_tracker.track(static_cast<std::int32_t>(r + 1))->boxes.size(), kMaxTrackBoxes);
  }
  EXPECT_GT(g_tracker.stats().boxes_merged, merged_before) << "the test should overflow the carried set";
}

TEST(Tracker, ViolatedMotionBoundIsReportedThenReinitialises) {
  // GIVEN a robot that jumps 2 m in 0.2 s (10 m/s against a 1.5 m/s bound)
  Fixture f(1309);
  auto [g, m, team] = std::tie(f.g, f.m, f.team);
  Problem& p = f.p;
  const std::uint64_t v0 = g_tracker.stats().violations;
  team.pose[0][0] = -2.0;
  team.pose[1][0] = 1.5;
  build(g, ErrorMode::Inside, 0, team, p);
  ASSERT_EQ(g_tracker.solve(0, p, m, g_ws.view(), nullptr, g_res), TrackPath::Alone);
  team.pose[0][0] += 2.0;
  team.pose[1][0] += 0.1;
  build(g, ErrorMode::Inside, 0, team, p);
  // WHEN the next epoch is tracked
  const TrackPath path = g_tracker.solve(kDtUs, p, m, g_ws.view(), nullptr, g_res);
  // THEN the contradiction is reported, the epoch is empty, the tracks are dropped
  EXPECT_EQ(path, TrackPath::Violation);
  EXPECT_EQ(g_res.status, SolveStatus::Infeasible);
  EXPECT_EQ(g_tracker.stats().violations, v0 + 1);
  EXPECT_EQ(g_tracker.track(1), nullptr);
  // AND the next epoch starts again from its own measurements and holds the truth
  build(g, ErrorMode::Inside, 0, team, p);
  EXPECT_EQ(g_tracker.solve(2 * kDtUs, p, m, g_ws.view(), nullptr, g_res), TrackPath::Alone);
  expect_contains(g_res, team, "reinitialised", 0, 2);
  EXPECT_EQ(g_tracker.solve(3 * kDtUs, p, m, g_ws.view(), nullptr, g_res), TrackPath::Tracked);
  expect_contains(g_res, team, "tracked again", 0, 3);
}

TEST(Tracker, BadMotionBoundsAreRejectedAndTracksKept) {
  Fixture f(1310);
  auto [g, m, team] = std::tie(f.g, f.m, f.team);
  Problem& p = f.p;
  build(g, ErrorMode::Inside, 0, team, p);
  ASSERT_EQ(g_tracker.solve(0, p, m, g_ws.view(), nullptr, g_res), TrackPath::Alone);
  for (const double bad : {-1.0, std::nan(""), double{INFINITY}}) {
    auto mb = m;
    mb[1].max_yaw_rate_rps = bad;
    const ProblemCheck c = g_tracker.start(kDtUs, p, mb, g_ws.view(), nullptr);
    EXPECT_EQ(c.error, ProblemError::BadSettings);
    EXPECT_EQ(c.index, 1u);
    EXPECT_FALSE(c.sub_index.has_value());  // "at solver[1]", no second index
    EXPECT_EQ(g_tracker.finish(g_res), TrackPath::InvalidProblem);
    EXPECT_NE(g_tracker.track(2), nullptr);
  }
  EXPECT_EQ(g_tracker.solve(kDtUs, p, m, g_ws.view(), nullptr, g_res), TrackPath::Tracked);
}

TEST(Tracker, VelocityIntervalsNarrowTheCarriedSet) {
  // GIVEN the autopilot's velocity intervals around the true velocity
  Fixture f(1311);
  auto [g, m, team] = std::tie(f.g, f.m, f.team);
  Problem& p = f.p;
  team.blind[0] = false;
  build(g, ErrorMode::Inside, 0, team, p);
  ASSERT_EQ(g_tracker.solve(0, p, m, g_ws.view(), nullptr, g_res), TrackPath::Alone);
  const double w0 = g_res.robots[0].hull[pose::kX].diam();
  m[0].has_velocity = true;
  m[0].velocity_w_mps =
      Box3(std::array<Interval, 3>{Interval(0.45, 0.55), Interval(-0.05, 0.05), Interval(-0.05, 0.05)});
  team.pose[0][0] += 0.5 * 0.2;
  team.blind[0] = true;  // the carried set alone bounds it
  build(g, ErrorMode::Inside, 0, team, p);
  ASSERT_EQ(g_tracker.solve(kDtUs, p, m, g_ws.view(), nullptr, g_res), TrackPath::Tracked);
  expect_contains(g_res, team, "velocity", 0, 1);
  // THEN robot 1's x grows by the velocity interval's width times dt, not 2 vmax dt
  EXPECT_LE(g_res.robots[0].hull[pose::kX].diam(), w0 + 0.1 * 0.2 + 2 * kEps);
}

/// Paths and truth of Recover runs with one corrupted measurement in some epochs.
struct RecoverCounts {
  int epochs = 0, corrupted = 0, tracked = 0, relaxed = 0, reinit = 0, tracked_corrupted_outside = 0;
};

/// Trajectories under ViolationPolicy::Recover with q = 1: every third epoch from the
/// fourth has one measurement of kind pushed outside its bound (a range biased 0.3-1.5 m,
/// a pixel moved 20-60 px); errors inside or on the bounds, motion at its bounds on odd
/// trajectories, any-time stops on every fifth epoch.
void run_recover(test::Corrupt kind, ErrorMode mode, std::uint64_t seed, RecoverCounts& c) {
  test::ScenarioGen g(seed);
  const auto m = motion();
  static Problem p;
  g_tracker.set_policy(ViolationPolicy::Recover);
  for (int traj = 0; traj < kTrajectories; ++traj) {
    g_tracker.reset();
    Team team = start_team(g, traj % 2);
    std::array<double, 2> heading{g.uni(-kPi, kPi), g.uni(-kPi, kPi)};
    std::array<double, 2> yaw_rate{kWmax, -kWmax};
    for (int k = 0; k < kEpochs; ++k) {
      if (k > 0) move(g, traj % 2 == 1, traj % 2, team, heading, yaw_rate);
      build(g, mode, traj % 2, team, p);
      p.solver.max_outliers = 1;
      std::array<MeasurementId, kMaxMeasurements> ids{};
      const bool bad = k >= 3 && k % 3 == 0 && g.corrupt(p, 1, kind, ids) == 1;
      const std::uint64_t t_us = static_cast<std::uint64_t>(k) * kDtUs;
      TrackPath path;
      if (k % 5 == 4) {  // stopped after a random number of steps
        ASSERT_TRUE(g_tracker.start(t_us, p, m, g_ws.view(), nullptr).ok());
        const int steps = static_cast<int>(g.uni(1.0, 30.0));
        for (int st = 0; st < steps && g_tracker.step(static_cast<std::uint64_t>(g.uni(1.0, 40.0))); ++st) {}
        path = g_tracker.finish(g_res);
      } else {
        path = g_tracker.solve(t_us, p, m, g_ws.view(), nullptr, g_res);
      }
      ++c.epochs;
      c.corrupted += bad;
      c.tracked += path == TrackPath::Tracked;
      c.relaxed += path == TrackPath::Relaxed;
      c.reinit += path == TrackPath::Reinit;
      ASSERT_NE(path, TrackPath::InvalidProblem) << to_string(g_res.check.error) << " traj " << traj << " epoch " << k;
      ASSERT_NE(path, TrackPath::Violation) << "Recover never reports an empty epoch";
      ASSERT_NE(path, TrackPath::Infeasible) << "at most q = 1 bound is violated";
      bool inside = true;
      for (std::size_t r = 0; r < team.n; ++r) inside = inside && g_res.robots[r].contains(team.pose[r]);
      // At most q = 1 bound violated and the motion within its bounds: every path holds the truth.
      c.tracked_corrupted_outside += bad && !inside;
      EXPECT_TRUE(inside) << to_string(path) << " traj " << traj << " epoch " << k << (bad ? " (corrupted)" : "");
    }
  }
  g_tracker.set_policy(ViolationPolicy::ReportEmpty);
}

TEST(Tracker, RecoverSolvesCarriedEpochsRelaxedAndKeepsTheTruth) {
  RecoverCounts c;
  run_recover(test::Corrupt::Range, ErrorMode::Inside, 1313, c);
  run_recover(test::Corrupt::Pixel, ErrorMode::OnBounds, 1314, c);
  std::printf(
      "recover q=1: %d epochs, %d with a corrupted measurement; tracked %d, relaxed %d, reinit %d; corrupted epochs "
      "with the truth outside: %d\n",
      c.epochs, c.corrupted, c.tracked, c.relaxed, c.reinit, c.tracked_corrupted_outside);
  // q > 0: every carried epoch is solved q-relaxed inside the carried set, and with at most
  // q bounds violated and the motion held that set is never proved empty.
  EXPECT_EQ(c.tracked, 0);
  EXPECT_GT(c.relaxed, 0);
  EXPECT_EQ(c.reinit, 0) << "a reinit is a proof that more than q bounds were violated";
  EXPECT_EQ(c.tracked_corrupted_outside, 0);
}

TEST(Tracker, RecoverOnAViolatedMotionBoundReinitialisesInTheSameEpoch) {
  // GIVEN a robot that jumps 2 m in 0.2 s (10 m/s against a 1.5 m/s bound), Recover, q = 0
  // (with q = 1 the relaxed attempt may find poses inside the wrong carried set: the
  // Relaxed guarantee needs the history to hold)
  Fixture f(1315);
  auto [g, m, team] = std::tie(f.g, f.m, f.team);
  Problem& p = f.p;
  g_tracker.set_policy(ViolationPolicy::Recover);
  const std::uint64_t v0 = g_tracker.stats().violations;
  team.pose[0][0] = -2.0;
  team.pose[1][0] = 1.5;
  build(g, ErrorMode::Inside, 0, team, p);
  ASSERT_EQ(g_tracker.solve(0, p, m, g_ws.view(), nullptr, g_res), TrackPath::Alone);
  team.pose[0][0] += 2.0;
  team.pose[1][0] += 0.1;
  build(g, ErrorMode::Inside, 0, team, p);
  // WHEN the next epoch is tracked
  const TrackPath path = g_tracker.solve(kDtUs, p, m, g_ws.view(), nullptr, g_res);
  g_tracker.set_policy(ViolationPolicy::ReportEmpty);
  // THEN the tracked attempt is proved empty, and the epoch alone holds the truth
  EXPECT_EQ(path, TrackPath::Reinit);
  EXPECT_EQ(g_tracker.stats().violations, v0 + 1);
  expect_contains(g_res, team, "reinit", 0, 1);
}

TEST(Tracker, EpochWindowsWidenTheCarriedSet) {
  // GIVEN epochs whose instants lie in windows before their stamps (a camera's exposure
  // before the frame is stamped): epoch 0 stamped 0.5 s after its instant, epoch 1 at its
  // stamp 0.2 s later, so 0.7 s pass while the stamps say 0.2 s; both robots move at the
  // speed bound the whole time
  for (int trial = 0; trial < 6; ++trial) {
    Fixture f(1320 + static_cast<std::uint64_t>(trial));
    auto [g, m, team] = std::tie(f.g, f.m, f.team);
    Problem& p = f.p;
    constexpr std::uint64_t kWindowUs = 500'000, kStampGapUs = 200'000;
    build(g, ErrorMode::OnBounds, 0, team, p);
    ASSERT_EQ(g_tracker.solve(kWindowUs, p, m, g_ws.view(), nullptr, g_res, kWindowUs), TrackPath::Alone);
    const double dt = 1e-6 * static_cast<double>(kWindowUs + kStampGapUs);
    for (std::size_t r = 0; r < team.n; ++r) {
      const double h = g.uni(-kPi, kPi);
      team.pose[r][0] += kVmax * dt * std::cos(h);
      team.pose[r][1] = std::clamp(team.pose[r][1] + kVmax * dt * std::sin(h), 1.0, 6.0);
    }
    build(g, ErrorMode::OnBounds, 0, team, p);
    // WHEN epoch 1 is tracked with its window
    const TrackPath path = g_tracker.solve(kWindowUs + kStampGapUs, p, m, g_ws.view(), nullptr, g_res, kWindowUs);
    // THEN the carried set was dilated over 0.7 s, not 0.2 s: tracked, truth inside
    EXPECT_EQ(path, TrackPath::Tracked) << "trial " << trial;
    expect_contains(g_res, team, "windows", trial, 1);
    ASSERT_NE(g_tracker.track(1), nullptr);
    EXPECT_EQ(g_tracker.track(1)->window_us, kWindowUs);
  }
}

TEST(Tracker, NoHeapPerEpoch) {
  for (const ViolationPolicy policy : {ViolationPolicy::ReportEmpty, ViolationPolicy::Recover}) {
    Fixture f(1312);
    auto [g, m, team] = std::tie(f.g, f.m, f.team);
    Problem& p = f.p;
    g_tracker.set_policy(policy);
    const std::uint8_t q = policy == ViolationPolicy::Recover ? 1 : 0;
    std::array<double, 2> heading{0.5, 2.5};
    std::array<double, 2> yaw_rate{kWmax, -kWmax};
    build(g, ErrorMode::Inside, 0, team, p);
    p.solver.max_outliers = q;
    (void)g_tracker.solve(0, p, m, g_ws.view(), nullptr, g_res);  // warm-up
    for (int k = 1; k < 5; ++k) {
      move(g, true, 0, team, heading, yaw_rate);
      team.blind[1] = k == 3;
      build(g, ErrorMode::Inside, 0, team, p);
      p.solver.max_outliers = q;
      std::array<MeasurementId, kMaxMeasurements> ids{};
      if (k == 2) (void)g.corrupt(p, 1, test::Corrupt::Range, ids);  // Recover: the relaxed attempt
      test::AllocGuard guard;  // the flight path: start, steps, current enclosure, finish
      ASSERT_TRUE(g_tracker.start(static_cast<std::uint64_t>(k) * kDtUs, p, m, g_ws.view(), nullptr).ok());
      while (g_tracker.step(64)) g_tracker.current_enclosure(g_res);
      (void)g_tracker.finish(g_res);
      EXPECT_EQ(guard.count(), 0u) << "epoch " << k;
    }
  }
  g_tracker.set_policy(ViolationPolicy::ReportEmpty);
}

}  // namespace
}  // namespace boundloc
