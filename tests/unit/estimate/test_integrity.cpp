// SPDX-License-Identifier: Apache-2.0
// Protection levels, the integrity flag and quality, and the covariance sent to the
// autopilot: on random domains every sampled pose of every box (corners included) is within
// the protection levels of the estimate and inside the 3-sigma ellipsoids of the covariance
// as it goes on the wire (floats of VISION_POSITION_ESTIMATE and ODOMETRY).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "boundloc/codec/mavlink.hpp"
#include "boundloc/integrity.hpp"

namespace boundloc {
namespace {

int count(int n) {
  double s = 1.0;
#if defined(__SANITIZE_ADDRESS__)
  s = 0.05;
#endif
  if (const char* e = std::getenv("BOUNDLOC_PROPERTY_SCALE")) s *= std::max(0.0, std::atof(e));
  return std::max(1, static_cast<int>(n * s));
}

RobotResult domain(std::mt19937& rng, Pose& est) {
  std::uniform_real_distribution<double> U(-1.0, 1.0), W(0.0, 1.0);
  RobotResult r;
  const double cx = 5 * U(rng), cy = 5 * U(rng), cz = 1 + U(rng), cyaw = 3 * U(rng);
  const double w = std::pow(10.0, -3.0 + 3.5 * W(rng));  // widths from 1 mm to 3 m
  (void)r.boxes.resize(1 + rng() % kMaxSubpavingBoxes);
  r.hull =
      PoseBox(std::array<Interval, 6>{Interval::empty(), Interval::empty(), Interval(cz - w * W(rng), cz + w * W(rng)),
                                      Interval(-0.1 * W(rng), 0.1 * W(rng)), Interval(-0.1 * W(rng), 0.05),
                                      Interval(cyaw - w * W(rng), cyaw + w * W(rng))});
  for (std::size_t i = 0; i < r.boxes.size(); ++i) {
    const double x = cx + w * U(rng), y = cy + w * U(rng);
    r.boxes[i] = XyYawBox(
        std::array<Interval, 3>{Interval(x, x + w * W(rng) / 4), Interval(y, y + w * W(rng) / 4), r.hull[pose::kYaw]});
    r.hull[pose::kX] = hull(r.hull[pose::kX], r.boxes[i][0]);
    r.hull[pose::kY] = hull(r.hull[pose::kY], r.boxes[i][1]);
  }
  for (std::size_t k = 0; k < 6; ++k) est[k] = r.hull[k].mid() + (rng() % 3 == 0 ? 0.3 * w * U(rng) : 0.0);
  if (rng() % 5 == 0) est[pose::kYaw] += 2 * 3.141592653589793;  // the same heading, another turn
  return r;
}

double angle_dist(double a, double b) {
  const double d = std::remainder(a - b, 2 * 3.141592653589793);
  return std::fabs(d);
}

TEST(Integrity, ProtectionLevelsBoundEverySampledPoseOfEveryBox) {
  std::mt19937 rng(2026);
  const int n = count(1500);
  long samples = 0;
  for (int t = 0; t < n; ++t) {
    Pose est{};
    const RobotResult r = domain(rng, est);
    const Integrity in = integrity_of(r, est, AlertLimits{}, true);
    ASSERT_FALSE(in.empty);
    std::uniform_real_distribution<double> W(0.0, 1.0);
    for (std::size_t i = 0; i < r.boxes.size(); ++i) {
      for (int s = 0; s < 8; ++s) {  // 4 corners in (x, y) with the z and yaw ends, then random points
        const Interval& bx = r.boxes[i][0];
        const Interval& by = r.boxes[i][1];
        const double x = s < 4 ? (s & 1 ? bx.ub() : bx.lb()) : bx.lb() + W(rng) * bx.diam();
        const double y = s < 4 ? (s & 2 ? by.ub() : by.lb()) : by.lb() + W(rng) * by.diam();
        const Interval& hz = r.hull[pose::kZ];
        const Interval& hyaw = r.hull[pose::kYaw];
        const double z = s % 2 ? hz.ub() : (s < 4 ? hz.lb() : hz.lb() + W(rng) * hz.diam());
        const double yaw = s % 3 == 0 ? hyaw.ub() : (s % 3 == 1 ? hyaw.lb() : hyaw.lb() + W(rng) * hyaw.diam());
        const double dh = std::hypot(x - est[0], y - est[1]);
        ASSERT_LE(dh, in.hpl_m) << "trial " << t << " box " << i;
        ASSERT_LE(std::fabs(z - est[2]), in.vpl_m) << "trial " << t;
        ASSERT_LE(angle_dist(yaw, est[5]), in.yaw_bound_rad) << "trial " << t;
        ASSERT_LE(std::fabs(x - est[0]), in.radius[0]);
        ASSERT_LE(std::fabs(y - est[1]), in.radius[1]);
        ++samples;
      }
    }
  }
  std::printf("integrity: %d random domains, %ld sampled poses inside the protection levels\n", n, samples);
}

TEST(Integrity, ExactCornersAndYawWrap) {
  RobotResult r;
  r.hull = PoseBox(std::array<Interval, 6>{Interval(0, 3), Interval(0, 4), Interval(1, 2), Interval(-0.1, 0.1),
                                           Interval(-0.1, 0.1), Interval(3.0, 3.3)});
  (void)r.boxes.resize(1);
  r.boxes[0] = XyYawBox(std::array<Interval, 3>{Interval(0, 3), Interval(0, 4), Interval(3.0, 3.3)});
  const Pose est{0, 0, 1.5, 0, 0, 3.1};
  const Integrity in = integrity_of(r, est, AlertLimits{5.0, 1.0, 0.5}, true);
  EXPECT_GE(in.hpl_m, 5.0);  // the far corner (3, 4)
  EXPECT_LE(in.hpl_m, 5.0 + 1e-12);
  EXPECT_GE(in.vpl_m, 0.5);
  EXPECT_LE(in.vpl_m, 0.5 + 1e-12);
  EXPECT_NEAR(in.yaw_bound_rad, 0.2, 1e-12);
  EXPECT_FALSE(in.flag);  // 5 <= 5, 0.5 <= 1: at the limit, not beyond
  EXPECT_EQ(in.quality, 1);
  // An estimate's yaw on another turn gives the same bound.
  Pose e2 = est;
  e2[5] -= 2 * 3.141592653589793;
  EXPECT_NEAR(integrity_of(r, e2, AlertLimits{}, true).yaw_bound_rad, 0.2, 1e-9);
  // A yaw arc holding the opposite heading bounds nothing better than pi.
  RobotResult wide = r;
  wide.hull[pose::kYaw] = Interval(-2.0, 2.0);
  EXPECT_GE(integrity_of(wide, Pose{0, 0, 1.5, 0, 0, 3.0}, AlertLimits{}, true).yaw_bound_rad, 3.141592653589793);
}

TEST(Integrity, FlagAndQuality) {
  RobotResult r;
  r.hull = PoseBox(std::array<Interval, 6>{Interval(-1, 1), Interval(-1, 1), Interval(0, 0.2), Interval(0, 0),
                                           Interval(0, 0), Interval(0, 0.1)});
  const Pose est{0, 0, 0.1, 0, 0, 0.05};
  // HPL sqrt(2) against 10 m: quality near the top; no limits: 100.
  const Integrity ok = integrity_of(r, est, AlertLimits{10.0, 1.0, 1.0}, true);
  EXPECT_FALSE(ok.flag);
  EXPECT_EQ(ok.quality, 1 + static_cast<int>(std::floor(99 * (1 - std::sqrt(2.0) / 10))));
  EXPECT_EQ(integrity_of(r, est, AlertLimits{}, true).quality, 100);
  // HPL over the limit, VPL over, yaw over: flagged, quality -1.
  EXPECT_TRUE(integrity_of(r, est, AlertLimits{1.4, 1.0, 1.0}, true).flag);
  EXPECT_TRUE(integrity_of(r, est, AlertLimits{10.0, 0.05, 1.0}, true).flag);
  EXPECT_TRUE(integrity_of(r, est, AlertLimits{10.0, 1.0, 0.01}, true).flag);
  EXPECT_EQ(integrity_of(r, est, AlertLimits{1.4, 1.0, 1.0}, true).quality, -1);
  // No domain, an unbounded one, or a NaN estimate: empty and flagged.
  const Integrity none = integrity_of(r, est, AlertLimits{}, false);
  EXPECT_TRUE(none.empty && none.flag);
  EXPECT_EQ(none.quality, -1);
  RobotResult unb = r;
  unb.hull[pose::kX] = Interval(-kInf, 1);
  EXPECT_TRUE(integrity_of(unb, est, AlertLimits{}, true).flag);
  Pose bad = est;
  bad[0] = std::nan("");
  EXPECT_TRUE(integrity_of(r, bad, AlertLimits{}, true).empty);
  RobotResult emp = r;
  emp.hull[pose::kZ] = Interval::empty();
  EXPECT_TRUE(integrity_of(emp, est, AlertLimits{}, true).flag);
}

// d^T diag(var)^-1 d / 9 <= 1 over one block; a zero variance admits only d = 0 there.
bool in_3sigma(const std::array<double, 3>& d, const std::array<float, 3>& var) {
  double s = 0.0;
  for (int k = 0; k < 3; ++k) {
    if (var[k] == 0.0f) {
      if (d[k] != 0.0) return false;
      continue;
    }
    s += d[k] * d[k] / (9.0 * static_cast<double>(var[k]));
  }
  return s <= 1.0;
}

TEST(Integrity, WireCovarianceEllipsoidsHoldEveryBoxCorner) {
  std::mt19937 rng(99);
  const int n = count(1500);
  long corners = 0;
  for (int t = 0; t < n; ++t) {
    Pose est{};
    const RobotResult r = domain(rng, est);
    const Integrity in = integrity_of(r, est, AlertLimits{}, true);
    const codec::MavVisionPositionEstimate v = codec::vision_position_from_integrity(est, in, 0, 0);
    const codec::MavOdometry o = codec::odometry_from_integrity(est, in, 0, 0);
    ASSERT_EQ(v.covariance, o.pose_covariance);
    const std::array<float, 3> pv{v.covariance[0], v.covariance[6], v.covariance[11]};
    const std::array<float, 3> av{v.covariance[15], v.covariance[18], v.covariance[20]};
    for (std::size_t i = 0; i < r.boxes.size(); ++i)
      for (int c = 0; c < 8; ++c) {
        const double x = c & 1 ? r.boxes[i][0].ub() : r.boxes[i][0].lb();
        const double y = c & 2 ? r.boxes[i][1].ub() : r.boxes[i][1].lb();
        const double z = c & 4 ? r.hull[2].ub() : r.hull[2].lb();
        ASSERT_TRUE(in_3sigma({x - est[0], y - est[1], z - est[2]}, pv)) << "trial " << t << " box " << i;
        const double ro = c & 1 ? r.hull[3].ub() : r.hull[3].lb();
        const double pi = c & 2 ? r.hull[4].ub() : r.hull[4].lb();
        const double ya = c & 4 ? r.hull[5].ub() : r.hull[5].lb();
        ASSERT_TRUE(in_3sigma({ro - est[3], pi - est[4], angle_dist(ya, est[5])}, av)) << "trial " << t;
        ++corners;
      }
  }
  std::printf("covariance: %d random domains, %ld box corners inside the 3-sigma ellipsoids\n", n, corners);
}

}  // namespace
}  // namespace boundloc
