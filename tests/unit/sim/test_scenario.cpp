// SPDX-License-Identifier: Apache-2.0
// Scenario generator: every constraint it writes holds for the truth (checked by an
// independent reprojection in long double), every landmark is in view, seeds reproduce.
#include <gtest/gtest.h>

#include <cmath>

#include "boundloc/sim/campaign.hpp"
#include "boundloc/sim/scenario.hpp"

namespace {

using namespace boundloc;
using namespace boundloc::sim;

using LD = long double;

/// u, v of world point l seen from pose t, written out from formats/problem-v1.md.
bool reproject(const Camera& cam, const Pose& t, const std::array<double, 3>& l, LD& u, LD& v) {
  const LD cr = std::cos(static_cast<LD>(t[3])), sr = std::sin(static_cast<LD>(t[3]));
  const LD cp = std::cos(static_cast<LD>(t[4])), sp = std::sin(static_cast<LD>(t[4]));
  const LD cy = std::cos(static_cast<LD>(t[5])), sy = std::sin(static_cast<LD>(t[5]));
  // R_w_r = Rz(yaw) Ry(pitch) Rx(roll)
  const LD R[3][3] = {{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr},
                      {sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr},
                      {-sp, cp * sr, cp * cr}};
  const LD d[3] = {static_cast<LD>(l[0]) - t[0], static_cast<LD>(l[1]) - t[1], static_cast<LD>(l[2]) - t[2]};
  LD xr[3], xc[3];
  for (int i = 0; i < 3; ++i) xr[i] = R[0][i] * d[0] + R[1][i] * d[1] + R[2][i] * d[2];
  for (int i = 0; i < 3; ++i)
    xc[i] = static_cast<LD>(cam.R_cam_robot[static_cast<std::size_t>(3 * i)]) * xr[0] +
            static_cast<LD>(cam.R_cam_robot[static_cast<std::size_t>(3 * i + 1)]) * xr[1] +
            static_cast<LD>(cam.R_cam_robot[static_cast<std::size_t>(3 * i + 2)]) * xr[2] +
            static_cast<LD>(cam.t_cam_robot[static_cast<std::size_t>(i)]);
  if (!(xc[2] > 0)) return false;
  u = static_cast<LD>(cam.fx) * xc[0] / xc[2] + static_cast<LD>(cam.cx);
  v = static_cast<LD>(cam.fy) * xc[1] / xc[2] + static_cast<LD>(cam.cy);
  return true;
}

bool inside(const Interval& i, LD x) { return static_cast<LD>(i.lb()) <= x && x <= static_cast<LD>(i.ub()); }

LD dist(const Pose& a, const std::array<double, 3>& b) {
  const LD dx = static_cast<LD>(a[0]) - b[0], dy = static_cast<LD>(a[1]) - b[1], dz = static_cast<LD>(a[2]) - b[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

/// Every constraint of p holds for the truths; returns the number checked.
int check_all_constraints(const Problem& p, const std::vector<Pose>& tr, const Room& room) {
  int checked = 0;
  EXPECT_TRUE(p.validate().ok());
  for (std::size_t k = 0; k < p.robots.size(); ++k) {
    const RobotInput& r = p.robots[k];
    const Pose& t = tr[k];
    for (std::size_t c = 0; c < 6; ++c, ++checked)
      EXPECT_TRUE(r.prior[c].contains(t[c])) << "robot " << k << " prior " << c;
    if (r.has_range_to_base) {
      EXPECT_TRUE(inside(r.range_to_base_m, dist(t, room.base)));
      ++checked;
    }
    for (std::size_t o = 0; o < r.image_points.size(); ++o) {
      const ImagePoint& ip = r.image_points[o];
      const auto li = *p.find_landmark(ip.landmark_id);
      EXPECT_LT(li, room.landmarks.size());
      if (li >= room.landmarks.size()) continue;
      LD u = 0, v = 0;
      const bool front = reproject(p.camera, t, room.landmarks[li], u, v);
      EXPECT_TRUE(front) << "landmark behind the camera";
      if (!front) continue;
      EXPECT_TRUE(inside(ip.u_px, u)) << "u " << static_cast<double>(u);
      EXPECT_TRUE(inside(ip.v_px, v)) << "v " << static_cast<double>(v);
      EXPECT_GE(u, 0);
      EXPECT_LE(u, p.camera.width);
      EXPECT_GE(v, 0);
      EXPECT_LE(v, p.camera.height);
      checked += 2;
    }
  }
  for (std::size_t i = 0; i < p.inter_ranges.size(); ++i, ++checked) {
    const InterRange& ir = p.inter_ranges[i];
    const auto a = *p.find_robot(ir.a), b = *p.find_robot(ir.b);
    const std::array<double, 3> pb{tr[b][0], tr[b][1], tr[b][2]};
    EXPECT_TRUE(inside(ir.range_m, dist(tr[a], pb)));
  }
  return checked;
}

TEST(Rng, SameSeedSameStreamDifferentSeedDifferentStream) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const std::uint64_t x = a.next();
    EXPECT_EQ(x, b.next());
    EXPECT_NE(x, c.next());
  }
  Rng u(7);
  for (int i = 0; i < 10000; ++i) {
    const double x = u.uniform();
    ASSERT_GE(x, 0.0);
    ASSERT_LT(x, 1.0);
  }
  EXPECT_NE(job_seed(1, 0), job_seed(1, 1));
  EXPECT_NE(job_seed(1, 0), job_seed(2, 0));
  EXPECT_EQ(job_seed(5, 9), job_seed(5, 9));
}

TEST(Scenario, PatternAndRoomAsDocumented) {
  const auto pos = test_positions();
  ASSERT_EQ(pos.size(), 50u);
  const Room room = paper_room();
  ASSERT_EQ(room.landmarks.size(), 3u);
  for (const auto& p : pos) {
    EXPECT_GT(p[0], room.x_min);
    EXPECT_LT(p[0], room.x_max);
    EXPECT_GT(p[1], room.y_min);
    EXPECT_LT(p[1], room.y_max);
  }
  for (const auto& l : room.landmarks) EXPECT_DOUBLE_EQ(l[1], room.y_max);  // far wall
  EXPECT_EQ(used_positions(50).size(), 50u);
  EXPECT_EQ(used_positions(5).size(), 5u);
}

TEST(Scenario, TruthSatisfiesEveryConstraintOfEveryCampaign) {
  CampaignOptions opt;
  int checked = 0, configs = 0;
  for (CampaignKind kind : {CampaignKind::Single, CampaignKind::Coop, CampaignKind::Reduced}) {
    opt.n_positions = kind == CampaignKind::Single ? 50 : 12;
    for (const Config& c : make_configs(kind, opt)) {
      Problem p;
      std::string why;
      ASSERT_TRUE(make_problem(c.scenario, c.seed, p, &why)) << why;
      checked += check_all_constraints(p, truths(c.scenario), c.scenario.room);
      EXPECT_EQ(count_bound_violations(p, truths(c.scenario)), 0);
      ++configs;
      if (kind == CampaignKind::Reduced) {
        EXPECT_EQ(p.robots[0].image_points.size(), 3u);
        EXPECT_EQ(p.robots[1].image_points.size(), 1u);
      }
    }
  }
  EXPECT_EQ(configs, 50 + 132 + 132);
  EXPECT_EQ(checked, 50 * 13 + 132 * 27 + 132 * 23);  // constraints: 6 prior + base + 2 per image point, + inter
}

TEST(Scenario, EveryPositionOfTheFullPatternSeesAllLandmarks) {
  const Room room = paper_room();
  for (std::uint64_t seed : {1ULL, 2ULL, 99ULL})
    for (int i = 0; i < 50; ++i) EXPECT_TRUE(sees_all_landmarks(room, position_truth(room, i, seed), 10.0)) << i;
}

TEST(Scenario, TrajectoryProblemsHoldTheirBoundsExceptAtTheFailureEpochs) {
  CampaignOptions opt;
  opt.trajectory_epochs = 301;
  std::vector<Problem> problems;
  std::vector<TrajectoryEpoch> ep;
  trajectory_problems(opt, problems, ep);
  ASSERT_EQ(problems.size(), 301u);
  int failing = 0;
  for (std::size_t e = 0; e < problems.size(); ++e) {
    const std::vector<Pose> tr{ep[e].truth[0], ep[e].truth[1]};
    const int bad = count_bound_violations(problems[e], tr);
    const double t = ep[e].t_s;
    const bool failure_window = (t >= 2.0 && t <= 2.25) || (t >= 15.9 && t <= 16.15) || (t >= 19.8 && t <= 20.45);
    EXPECT_EQ(bad > 0, failure_window) << "t = " << t;
    if (bad) ++failing;
    if (!bad) check_all_constraints(problems[e], tr, paper_room());
  }
  EXPECT_GT(failing, 5);
}

TEST(Scenario, SeedsReproduceAndDiffer) {
  CampaignOptions opt;
  opt.n_positions = 4;
  const auto a = make_configs(CampaignKind::Coop, opt);
  const auto b = make_configs(CampaignKind::Coop, opt);
  ASSERT_EQ(a.size(), b.size());
  Problem pa, pb, pc;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].seed, b[i].seed);
    ASSERT_TRUE(make_problem(a[i].scenario, a[i].seed, pa));
    ASSERT_TRUE(make_problem(b[i].scenario, b[i].seed, pb));
    ASSERT_TRUE(make_problem(a[i].scenario, a[i].seed + 1, pc));
    for (std::size_t k = 0; k < 2; ++k) {
      EXPECT_EQ(pa.robots[k].range_to_base_m.lb(), pb.robots[k].range_to_base_m.lb());
      EXPECT_NE(pa.robots[k].range_to_base_m.lb(), pc.robots[k].range_to_base_m.lb());
      for (std::size_t o = 0; o < pa.robots[k].image_points.size(); ++o) {
        EXPECT_EQ(pa.robots[k].image_points[o].u_px.lb(), pb.robots[k].image_points[o].u_px.lb());
        EXPECT_EQ(pa.robots[k].image_points[o].v_px.ub(), pb.robots[k].image_points[o].v_px.ub());
      }
      for (std::size_t c = 0; c < 6; ++c) EXPECT_EQ(a[i].scenario.robots[k].truth[c], b[i].scenario.robots[k].truth[c]);
    }
  }
  // another campaign seed moves the truths
  CampaignOptions other = opt;
  other.seed = 2;
  const auto c = make_configs(CampaignKind::Coop, other);
  EXPECT_NE(c[0].scenario.robots[0].truth[pose::kYaw], a[0].scenario.robots[0].truth[pose::kYaw]);
}

TEST(Scenario, IntervalsAreCentredMeasurementsWithTheStatedHalfWidths) {
  Scenario sc;
  sc.room = paper_room();
  Rng rng(3);
  sc.robots.push_back(RobotSpec{1, pose_facing_landmarks(sc.room, 0.5, 2.0, rng), {0, 1, 2}, true});
  Measurements m;
  ASSERT_TRUE(exact_measurements(sc, m));
  const Problem p = build_problem(sc, m);  // no error: the truth is the centre
  const RobotInput& r = p.robots[0];
  EXPECT_NEAR(r.range_to_base_m.ub() - r.range_to_base_m.lb(), 2 * sc.bounds.range_m, 1e-12);
  EXPECT_NEAR(r.image_points[0].u_px.ub() - r.image_points[0].u_px.lb(), 2 * sc.bounds.pixel_px, 1e-9);
  EXPECT_NEAR(r.prior[pose::kYaw].ub() - r.prior[pose::kYaw].lb(), 2 * sc.bounds.yaw_rad, 1e-12);
  EXPECT_NEAR(r.prior[pose::kYaw].mid(), sc.robots[0].truth[pose::kYaw], 1e-12);
  EXPECT_EQ(r.prior[pose::kX].lb(), sc.room.x_min);
  EXPECT_EQ(r.prior[pose::kY].ub(), sc.room.y_max);
}

TEST(Scenario, ALandmarkOutOfViewIsReported) {
  Scenario sc;
  sc.room = paper_room();
  Pose backwards{0.0, 2.0, 1.5, 0.0, 0.0, -1.5707963};  // facing the base, away from the landmarks
  sc.robots.push_back(RobotSpec{1, backwards, {0}, true});
  Measurements m;
  std::string why;
  EXPECT_FALSE(exact_measurements(sc, m, &why));
  EXPECT_NE(why.find("behind the camera"), std::string::npos) << why;
  Problem p;
  EXPECT_FALSE(make_problem(sc, 1, p, &why));
}

TEST(Scenario, CountBoundViolationsSeesAMovedMeasurement) {
  CampaignOptions opt;
  opt.n_positions = 3;
  const auto cf = make_configs(CampaignKind::Coop, opt);
  Problem p;
  ASSERT_TRUE(make_problem(cf[0].scenario, cf[0].seed, p));
  const auto tr = truths(cf[0].scenario);
  EXPECT_EQ(count_bound_violations(p, tr), 0);
  p.robots[1].image_points[0].u_px = p.robots[1].image_points[0].u_px + Interval(1.2);
  EXPECT_EQ(count_bound_violations(p, tr), 1);
  p.inter_ranges[0].range_m = p.inter_ranges[0].range_m + Interval(0.2);
  EXPECT_EQ(count_bound_violations(p, tr), 2);
}

}  // namespace
