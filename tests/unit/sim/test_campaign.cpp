// SPDX-License-Identifier: Apache-2.0
// Campaign machinery: error measures, connected parts, guarantee check, EKF, and
// results independent of the number of threads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "boundloc/sim/campaign.hpp"
#include "boundloc/sim/tracking.hpp"
#include "boundloc/sim/ekf.hpp"

namespace {

using namespace boundloc;
using namespace boundloc::sim;

constexpr double kPi = 3.14159265358979323846;

XyYawBox xy(double x0, double x1, double y0, double y1) {
  return XyYawBox(std::array<Interval, 3>{Interval(x0, x1), Interval(y0, y1), Interval(0, 1)});
}

TEST(Campaign, Errors) {
  Pose a{1, 2, 0, 0, 0, 3.1}, b{4, 6, 9, 0, 0, -3.1};
  EXPECT_DOUBLE_EQ(horizontal_error(a, b), 5.0);
  EXPECT_NEAR(heading_error(a, b), 2 * kPi - 6.2, 1e-12);  // wraps
  EXPECT_NEAR(heading_error(b, a), 2 * kPi - 6.2, 1e-12);
  EXPECT_EQ(heading_error(a, a), 0.0);
}

TEST(Campaign, ConnectedParts) {
  EXPECT_EQ(count_components({}), 0);
  EXPECT_EQ(count_components({xy(0, 1, 0, 1)}), 1);
  EXPECT_EQ(count_components({xy(0, 1, 0, 1), xy(1, 2, 0, 1)}), 1);                  // touching
  EXPECT_EQ(count_components({xy(0, 1, 0, 1), xy(1.5, 2, 0, 1)}), 2);                // gap in x
  EXPECT_EQ(count_components({xy(0, 1, 0, 1), xy(0, 1, 2, 3), xy(0, 1, 1, 2)}), 1);  // chained
  EXPECT_EQ(count_components({xy(0, 1, 0, 1), xy(3, 4, 3, 4), xy(6, 7, 6, 7)}), 3);
}

TEST(Campaign, GuaranteeCheckCountsOnlyWhenBoundsHold) {
  Outcome o;
  o.robots.resize(2);
  o.robots[0].contained = true;
  o.robots[1].contained = false;
  EXPECT_TRUE(o.guarantee_violated());
  o.bound_violations = 1;  // a bound was violated: no guarantee to break
  EXPECT_FALSE(o.guarantee_violated());
  o.bound_violations = 0;
  o.robots[1].contained = true;
  EXPECT_FALSE(o.guarantee_violated());
}

TEST(Campaign, SolveAndEvaluateContainsTheTruthAndDetectsAMiss) {
  CampaignOptions opt;
  opt.n_positions = 3;
  const auto cf = make_configs(CampaignKind::Coop, opt);
  Problem p;
  ASSERT_TRUE(make_problem(cf[0].scenario, cf[0].seed, p));
  const auto tr = truths(cf[0].scenario);
  const Outcome o = solve_and_evaluate(p, tr, true, true);
  ASSERT_EQ(o.robots.size(), 2u);
  EXPECT_EQ(o.bound_violations, 0);
  EXPECT_FALSE(o.guarantee_violated());
  for (const auto& r : o.robots) {
    EXPECT_TRUE(r.contained);
    EXPECT_GT(r.boxes.size(), 0u);
    EXPECT_GE(r.components, 1);
    EXPECT_LT(horizontal_error(r.center, r.truth), 0.5);
    EXPECT_LT(horizontal_error(r.lm_truth, r.truth), 0.5);
  }
  // a wrong "truth" (moved 1 m) is reported as not contained
  auto moved = tr;
  moved[1][pose::kX] += 1.0;
  const Outcome bad = solve_and_evaluate(p, moved, false, false);
  EXPECT_FALSE(bad.robots[1].contained);
  EXPECT_GT(bad.bound_violations, 0);  // and its measurements no longer hold for it
}

bool same_pose(const Pose& a, const Pose& b) { return std::memcmp(a.data(), b.data(), sizeof(Pose)) == 0; }

TEST(Campaign, ResultsDoNotDependOnTheThreadCount) {
  CampaignOptions opt;
  opt.n_positions = 4;
  opt.progress = false;
  const auto cf = make_configs(CampaignKind::Reduced, opt);
  std::vector<bool> keep(cf.size(), true);
  opt.threads = 1;
  const auto a = run_configs(cf, opt, "", true, keep);
  opt.threads = 3;
  const auto b = run_configs(cf, opt, "", true, keep);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].status, b[i].status);
    EXPECT_EQ(a[i].boxes_processed, b[i].boxes_processed);
    ASSERT_EQ(a[i].robots.size(), b[i].robots.size());
    for (std::size_t k = 0; k < a[i].robots.size(); ++k) {
      const auto &ra = a[i].robots[k], &rb = b[i].robots[k];
      for (std::size_t c = 0; c < 6; ++c) {
        EXPECT_EQ(ra.hull[c].lb(), rb.hull[c].lb());
        EXPECT_EQ(ra.hull[c].ub(), rb.hull[c].ub());
      }
      EXPECT_TRUE(same_pose(ra.center, rb.center));
      EXPECT_TRUE(same_pose(ra.interval_lm, rb.interval_lm));
      EXPECT_TRUE(same_pose(ra.lm_truth, rb.lm_truth));
      EXPECT_TRUE(same_pose(ra.lm_centre, rb.lm_centre));
      ASSERT_EQ(ra.boxes.size(), rb.boxes.size());
      for (std::size_t j = 0; j < ra.boxes.size(); ++j)
        for (std::size_t c = 0; c < 3; ++c) EXPECT_EQ(ra.boxes[j][c].lb(), rb.boxes[j][c].lb());
    }
  }
}

TEST(Campaign, JointSearchResultsDoNotDependOnTheThreadCount) {
  CampaignOptions opt;
  opt.n_positions = 3;
  opt.progress = false;
  opt.mode = SearchMode::Joint;
  const auto cf = make_configs(CampaignKind::Reduced, opt);
  opt.threads = 1;
  const auto a = run_configs(cf, opt, "", false);
  opt.threads = 2;
  const auto b = run_configs(cf, opt, "", false);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].boxes_processed, b[i].boxes_processed);
    for (std::size_t k = 0; k < a[i].robots.size(); ++k)
      for (std::size_t c = 0; c < 6; ++c) {
        EXPECT_EQ(a[i].robots[k].hull[c].lb(), b[i].robots[k].hull[c].lb());
        EXPECT_EQ(a[i].robots[k].hull[c].ub(), b[i].robots[k].hull[c].ub());
      }
    EXPECT_TRUE(a[i].robots[1].contained);
  }
}

TEST(Ekf, TracksAStaticPairFromExactMeasurements) {
  CampaignOptions opt;
  opt.n_positions = 3;
  const auto cf = make_configs(CampaignKind::Coop, opt);
  const auto tr = truths(cf[0].scenario);
  Measurements m;
  ASSERT_TRUE(exact_measurements(cf[0].scenario, m));
  const Problem p = build_problem(cf[0].scenario, m);
  auto start = tr;  // start 10 cm and 2 degrees off
  start[0][pose::kX] += 0.1;
  start[1][pose::kYaw] += 0.035;
  EkfSettings s;
  s.init_pos_sigma = 0.2;
  s.init_yaw_sigma = 0.1;
  TeamEkf ekf(start, s);
  for (int e = 0; e < 30; ++e) {
    ekf.predict(0.1);
    ekf.update(p);
  }
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_LT(horizontal_error(ekf.pose(k), tr[k]), 0.01) << k;
    EXPECT_LT(heading_error(ekf.pose(k), tr[k]), 0.2 * kPi / 180) << k;
  }
}

}  // namespace

namespace boundloc::sim {
namespace {

TEST(Tracking, TrajectoryTrackedHoldsTheTruthAndStaysAvailableThroughDropouts) {
  // GIVEN the trajectory campaign, shortened, with camera dropouts
  CampaignOptions opt;
  opt.trajectory_epochs = 61;
  opt.epsilon_m = opt.epsilon_yaw_rad = 0.05;
  opt.progress = false;
  // THEN its motion bounds hold for the truth
  const auto rates = trajectory_truth_rates(opt);
  const auto m = trajectory_motion(opt);
  EXPECT_LT(rates[0], m[0].max_speed_mps);
  EXPECT_LT(rates[1], m[0].max_vertical_speed_mps);
  EXPECT_LT(rates[2], m[0].max_yaw_rate_rps);
  // WHEN tracked
  const auto ep = run_tracking(opt, true);
  ASSERT_EQ(ep.size(), 61u);
  std::size_t lost = 0, alone_ok = 0, tracked_ok = 0;
  for (const auto& e : ep)
    for (std::size_t k = 0; k < 2; ++k) {
      // THEN no guaranteed domain misses the truth
      if (e.premise_tracked) {
        EXPECT_TRUE(e.tracked[k].nonempty && e.tracked[k].contained) << e.t_s << " " << k;
      }
      if (e.premise_alone) {
        EXPECT_TRUE(e.alone[k].nonempty && e.alone[k].contained) << e.t_s << " " << k;
      }
      if (!e.camera_lost[k]) continue;
      ++lost;
      alone_ok += e.alone[k].wx <= 1.0 && e.alone[k].wy <= 1.0;
      tracked_ok += e.tracked[k].nonempty && e.tracked[k].wx <= 1.0 && e.tracked[k].wy <= 1.0;
    }
  // AND without a camera the tracked domain stays usable more often than the epoch alone
  EXPECT_GT(lost, 0u);
  EXPECT_GT(tracked_ok, alone_ok);
  std::printf("%zu robot-epochs without camera: %zu usable alone, %zu tracked\n", lost, alone_ok, tracked_ok);
}

TEST(Visibility, LandmarksInViewCountDistinctLandmarksOfTheRobot) {
  Problem p;
  ASSERT_TRUE(p.robots.resize(2));
  EXPECT_EQ(landmarks_in_view(p, 0), 0u);
  (void)p.robots[0].add_image_point(2, Interval(1, 2), Interval(1, 2));
  (void)p.robots[0].add_image_point(2, Interval(3, 4), Interval(1, 2));  // the same landmark twice
  (void)p.robots[0].add_image_point(3, Interval(5, 6), Interval(1, 2));
  EXPECT_EQ(landmarks_in_view(p, 0), 2u);
  EXPECT_EQ(landmarks_in_view(p, 1), 0u);
  EXPECT_EQ(landmarks_in_view(p, 7), 0u);  // not a robot of the problem
}

TEST(Visibility, ScriptedVisibilityGivesTheKnownCountsPerClass) {
  // GIVEN campaign 6's first 12 epochs with robot 1 keeping the first e % 4 landmarks' image
  // points and robot 2 the last 3 - e % 4 (scripted: 3 robot-epochs per robot and class)
  CampaignOptions opt;
  opt.trajectory_epochs = 12;
  opt.epsilon_m = opt.epsilon_yaw_rad = 0.05;
  opt.progress = false;
  std::vector<Problem> problems;
  std::vector<TrajectoryEpoch> ep;
  std::vector<std::array<bool, 2>> lost;
  trajectory_sequence(opt, false, problems, ep, lost, false);
  ASSERT_EQ(problems.size(), 12u);
  std::array<std::size_t, kVisibilityClasses> want{};
  for (std::size_t e = 0; e < problems.size(); ++e) {
    ASSERT_EQ(problems[e].landmarks.size(), 3u);
    for (std::size_t k = 0; k < 2; ++k) {
      const std::size_t keep = k == 0 ? e % 4 : 3 - e % 4;
      auto& pts = problems[e].robots[k].image_points;
      ASSERT_EQ(landmarks_in_view(problems[e], k), 3u) << e;  // campaign 6 sees all three
      StaticVector<ImagePoint, kMaxObservationsPerRobot> kept;
      for (const ImagePoint& ip : pts) {
        const bool first = ip.landmark_id == problems[e].landmarks[0].id;
        const bool last = ip.landmark_id == problems[e].landmarks[2].id;
        const bool on = k == 0 ? (keep == 3 || (keep >= 1 && first) || (keep == 2 && !last))
                               : (keep == 3 || (keep >= 1 && last) || (keep == 2 && !first));
        if (on) {
          ASSERT_TRUE(kept.push_back(ip));
        }
      }
      pts = kept;
      lost[e][k] = keep == 0;
      ++want[keep];
    }
  }
  // WHEN the flight is solved alone and tracked
  const std::vector<TrackingEpoch> out = track_flight(opt, problems, ep, lost);
  // THEN each robot-epoch has its scripted class, and the classes count them
  for (std::size_t e = 0; e < out.size(); ++e) {
    EXPECT_EQ(out[e].landmarks[0], e % 4) << e;
    EXPECT_EQ(out[e].landmarks[1], 3 - e % 4) << e;
  }
  for (const bool tracked : {false, true}) {
    const auto by = visibility_classes(out, tracked);
    double processed = 0;
    for (std::size_t c = 0; c < kVisibilityClasses; ++c) {
      EXPECT_EQ(by[c].robot_epochs, want[c]) << c;
      EXPECT_EQ(by[c].robot_epochs, 6u) << c;
      EXPECT_EQ(by[c].epoch_ms.n, 6u) << c;
      EXPECT_EQ(by[c].with_domain, by[c].wx_m.n) << c;
      EXPECT_EQ(by[c].outside_premise, 0u) << c;
      processed += by[c].processed_mean * static_cast<double>(by[c].robot_epochs);
    }
    // every epoch's boxes processed counted once per robot-epoch: twice in all
    double sum = 0;
    for (const TrackingEpoch& e : out) sum += static_cast<double>(tracked ? e.tracked_boxes : e.alone_boxes);
    EXPECT_NEAR(processed, 2 * sum, 1e-6 * sum);
    // a robot that sees no landmark is wider than one that sees three (same flight)
    EXPECT_GT(by[0].wx_m.mean, by[3].wx_m.mean);
  }
}

TEST(Visibility, TheCampaignsEpsilonRelReachesEveryProblem) {
  CampaignOptions opt;
  opt.trajectory_epochs = 3;
  EXPECT_EQ(opt.epsilon_rel, SolverSettings{}.epsilon_rel);
  opt.epsilon_rel = 0.05;
  std::vector<Problem> problems;
  std::vector<TrajectoryEpoch> ep;
  std::vector<std::array<bool, 2>> lost;
  trajectory_sequence(opt, true, problems, ep, lost);
  for (const Problem& p : problems) EXPECT_EQ(p.solver.epsilon_rel, 0.05);
  opt.n_positions = 2;
  for (const Config& c : make_configs(CampaignKind::Coop, opt)) EXPECT_EQ(c.scenario.epsilon_rel, 0.05);
}

TEST(Visibility, ClassesAverageTheirOwnRobotEpochsAndPutFourAndMoreWithThree) {
  // GIVEN two hand-made epochs: robot 1 sees 0 then 5 landmarks, robot 2 sees 1 then 3
  std::vector<TrackingEpoch> f(2);
  f[0].landmarks = {0, 1};
  f[1].landmarks = {5, 3};
  f[0].alone_ms = 4;
  f[1].alone_ms = 2;
  f[0].alone_boxes = 1000;
  f[1].alone_boxes = 100;
  f[0].alone[0] = TrackedRobot{true, true, 40, 4.0, 2.0, 0.7};
  f[0].alone[1] = TrackedRobot{true, false, 20, 1.0, 0.5, 0.2};  // truth outside
  f[1].alone[0] = TrackedRobot{true, true, 10, 0.2, 0.1, 0.05};
  f[1].alone[1] = TrackedRobot{};  // no domain
  f[1].premise_alone = false;
  // WHEN classed
  const auto by = visibility_classes(f, false);
  // THEN class 3 holds the 5-landmark and the 3-landmark robot-epochs
  EXPECT_EQ(by[0].robot_epochs, 1u);
  EXPECT_EQ(by[1].robot_epochs, 1u);
  EXPECT_EQ(by[2].robot_epochs, 0u);
  EXPECT_EQ(by[3].robot_epochs, 2u);
  EXPECT_EQ(by[3].with_domain, 1u);
  EXPECT_DOUBLE_EQ(by[0].wx_m.mean, 4.0);
  EXPECT_DOUBLE_EQ(by[0].processed_mean, 1000);
  EXPECT_DOUBLE_EQ(by[0].epoch_ms.mean, 4);
  EXPECT_DOUBLE_EQ(by[1].boxes_mean, 20);
  EXPECT_EQ(by[1].outside_premise, 1u);
  EXPECT_DOUBLE_EQ(by[3].processed_mean, 100);
  EXPECT_DOUBLE_EQ(by[3].boxes_mean, 10);
  EXPECT_DOUBLE_EQ(by[3].wyaw_rad.mean, 0.05);
  EXPECT_EQ(by[3].outside_all, 1u);      // the empty domain
  EXPECT_EQ(by[3].outside_premise, 0u);  // its premise does not hold
  EXPECT_EQ(by[2].epoch_ms.n, 0u);
}

TEST(Visibility, OcclusionsHideSingleLandmarksSoEveryClassIsFlown) {
  CampaignOptions opt;
  opt.trajectory_epochs = 301;
  std::vector<Problem> problems;
  std::vector<TrajectoryEpoch> ep;
  std::vector<std::array<bool, 2>> lost;
  trajectory_sequence(opt, false, problems, ep, lost);
  const std::vector<Problem> before = problems;
  occlude_landmarks(opt, problems, ep, lost);
  std::array<std::size_t, 4> n{};
  for (std::size_t e = 0; e < problems.size(); ++e)
    for (std::size_t k = 0; k < 2; ++k) {
      const std::size_t c = landmarks_in_view(problems[e], k);
      ASSERT_LE(c, 3u);
      ++n[c];
      EXPECT_EQ(lost[e][k], c == 0);
      // ranges are kept
      EXPECT_EQ(problems[e].robots[k].has_range_to_base, before[e].robots[k].has_range_to_base);
    }
  for (std::size_t c = 0; c < 4; ++c) EXPECT_GT(n[c], 10u) << c;
  std::printf("robot-epochs seeing 0, 1, 2, 3 landmarks: %zu %zu %zu %zu\n", n[0], n[1], n[2], n[3]);
}

}  // namespace
}  // namespace boundloc::sim
