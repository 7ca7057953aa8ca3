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

}  // namespace
}  // namespace boundloc::sim
