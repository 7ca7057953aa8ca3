// SPDX-License-Identifier: Apache-2.0
#include "boundloc/camera/tag_observation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "boundloc/camera/landmark_map.hpp"
#include "dense_count.hpp"
#include "support/alloc_guard.hpp"

namespace bc = boundloc::camera;
using boundloc::Interval;
using Vec3 = std::array<double, 3>;

namespace {

bc::CameraModel lens(bool distorted) {
  bc::CameraModel c;
  c.fx = 460.0;
  c.fy = 458.0;
  c.cx = 322.5;
  c.cy = 238.2;
  if (distorted) c.dist = {-0.28, 0.07, 0.0012, -0.0009, 0.0};
  c.width = 640;
  c.height = 480;
  EXPECT_EQ(c.check_injective(), bc::CameraError::Ok);
  return c;
}

}  // namespace

TEST(TagObservation, RejectsBadInput) {
  const bc::CameraModel c = lens(true);
  bc::TagCorners d;
  d.tag_id = 3;
  d.corners_px = {{{100, 200}, {150, 200}, {150, 150}, {100, 150}}};
  std::array<bc::ImagePoint, 5> out;
  std::size_t n = 9;
  EXPECT_EQ(bc::tag_image_points(d, NAN, c, true, out, n), bc::TagPointsStatus::BadInput);
  EXPECT_EQ(n, 0u);
  EXPECT_EQ(bc::tag_image_points(d, -1.0, c, true, out, n), bc::TagPointsStatus::BadInput);
  EXPECT_EQ(bc::tag_image_points(d, 1.0, c, true, std::span(out).first(4), n), bc::TagPointsStatus::CapacityFull);
  EXPECT_EQ(bc::tag_image_points(d, 1.0, c, false, std::span(out).first(4), n), bc::TagPointsStatus::Ok);
  EXPECT_EQ(n, 4u);
  d.corners_px[2][0] = INFINITY;
  EXPECT_EQ(bc::tag_image_points(d, 1.0, c, true, out, n), bc::TagPointsStatus::BadInput);
  d.corners_px = {{{1e7, 1e7 + 50}, {1e7 + 50, 1e7 + 50}, {1e7 + 50, 1e7}, {1e7, 1e7}}};  // far outside the lens domain
  EXPECT_EQ(bc::tag_image_points(d, 1.0, c, true, out, n), bc::TagPointsStatus::UndistortFailed);
  // Degenerate quad: all corners equal.
  d.corners_px = {{{100, 100}, {100, 100}, {100, 100}, {100, 100}}};
  EXPECT_EQ(bc::tag_image_points(d, 1.0, c, true, out, n), bc::TagPointsStatus::BadGeometry);
  // A sliver: corners of 10 degrees.
  d.corners_px = {{{100, 100}, {200, 100}, {300, 117.6}, {200, 117.6}}};
  EXPECT_EQ(bc::tag_image_points(d, 1.0, c, true, out, n), bc::TagPointsStatus::BadGeometry);
  d.corners_px = {{{100, 200}, {150, 200}, {150, 150}, {100, 150}}};
  EXPECT_EQ(bc::tag_image_points(d, 1.0, c, true, out, n), bc::TagPointsStatus::Ok);
  EXPECT_EQ(n, 5u);
  EXPECT_EQ(out[0].landmark_id, bc::landmark_id(3, 0));
  EXPECT_EQ(out[3].landmark_id, bc::landmark_id(3, 3));
  EXPECT_EQ(out[4].landmark_id, bc::landmark_id(3, bc::kCentre));
}

TEST(TagObservation, HalfWidthsGrowAtSharpCorners) {
  bc::CameraModel pin = lens(false);
  bc::TagCorners d;
  std::array<double, 4> hw{};
  // A square: the bound itself.
  d.corners_px = {{{100, 200}, {150, 200}, {150, 150}, {100, 150}}};
  ASSERT_EQ(bc::corner_half_widths(d, 1.5, pin, hw), bc::TagPointsStatus::Ok);
  for (double h : hw) EXPECT_NEAR(h, 1.5, 1e-12);
  // A parallelogram with 30 and 150 degree corners: 1.5 / sqrt(1 - cos 30).
  const double s = 50 * std::sin(M_PI / 6), co = 50 * std::cos(M_PI / 6);
  d.corners_px = {{{100, 200}, {150, 200}, {150 + co, 200 - s}, {100 + co, 200 - s}}};
  ASSERT_EQ(bc::corner_half_widths(d, 1.5, pin, hw), bc::TagPointsStatus::Ok);
  for (double h : hw) EXPECT_NEAR(h, 1.5 / std::sqrt(1 - std::cos(M_PI / 6)), 1e-9);
  // The barrel lens adds a curvature allowance, larger near the image edge.
  bc::CameraModel bar = lens(true);
  std::array<double, 4> centre{}, edge{};
  d.corners_px = {{{300, 260}, {340, 260}, {340, 220}, {300, 220}}};
  ASSERT_EQ(bc::corner_half_widths(d, 1.5, bar, centre), bc::TagPointsStatus::Ok);
  d.corners_px = {{{20, 470}, {80, 470}, {80, 410}, {20, 410}}};
  ASSERT_EQ(bc::corner_half_widths(d, 1.5, bar, edge), bc::TagPointsStatus::Ok);
  EXPECT_GT(edge[0], centre[0] + 0.1);
  EXPECT_LT(centre[0], 1.6);
}

// Property: squares seen from random poses; detected corners = truth + error within the bound;
// every corner and centre interval contains the true undistorted projection.
TEST(TagObservation, PointsContainTruth) {
  for (bool distorted : {false, true}) {
    const bc::CameraModel c = lens(distorted);
    std::mt19937_64 rng(distorted ? 11 : 12);
    std::uniform_real_distribution<double> U(-1, 1);
    int tags = 0, points = 0, covered = 0, no_centre = 0;
    double centre_w = 0, corner_w = 0;
    for (int trial = 0; trial < 3000; ++trial) {
      bc::TagSurvey t;
      t.id = 9;
      t.size_m = 0.1 + 0.2 * (U(rng) + 1);
      // Centre in front of the camera, normal within ~60 degrees of the optical axis (facing the camera).
      t.p_w = {0.6 * U(rng), 0.45 * U(rng), 1.0 + 1.5 * (U(rng) + 1)};
      const Vec3 facing{0.8 * U(rng), 0.8 * U(rng), -1.0};
      if (!bc::rotation_from_facing_up(facing, {U(rng), U(rng), U(rng)}, t.R_w_tag)) continue;
      bc::TagCorners d;
      d.tag_id = 9;
      std::array<std::array<double, 2>, 5> truth{};
      bool ok = true;
      for (std::int32_t k = 0; k < 5; ++k) {
        const Vec3 o = bc::tag_point_t(t.size_m, k);
        Vec3 X{};
        for (std::size_t i = 0; i < 3; ++i)
          X[i] = t.p_w[i] + t.R_w_tag[i][0] * o[0] + t.R_w_tag[i][1] * o[1] + t.R_w_tag[i][2] * o[2];
        truth[static_cast<std::size_t>(k)] = {c.fx * X[0] / X[2] + c.cx, c.fy * X[1] / X[2] + c.cy};
        double ud = 0, vd = 0;
        ok = ok && c.project_distorted(X, ud, vd) && ud > 0 && ud < 639 && vd > 0 && vd < 479;
        if (k < 4) {
          const double b = 1.0;
          const bool on_bound = trial % 3 == 0;
          d.corners_px[static_cast<std::size_t>(k)] = {ud + (on_bound ? b * (rng() % 2 ? 1 : -1) : b * U(rng)),
                                                       vd + (on_bound ? b * (rng() % 2 ? 1 : -1) : b * U(rng))};
        }
      }
      if (!ok) continue;
      std::array<bc::ImagePoint, 5> out;
      std::size_t n = 0;
      bc::TagPointsStatus st;
      {
        boundloc::test::AllocGuard g;
        st = bc::tag_image_points(d, 1.0, c, true, out, n);
        EXPECT_EQ(g.count(), 0u);
      }
      ASSERT_TRUE(st == bc::TagPointsStatus::Ok || st == bc::TagPointsStatus::NoCentre ||
                  st == bc::TagPointsStatus::BadGeometry);
      if (st == bc::TagPointsStatus::BadGeometry) continue;
      if (st == bc::TagPointsStatus::NoCentre) ++no_centre;
      ++tags;
      for (std::size_t k = 0; k < n; ++k) {
        ++points;
        EXPECT_EQ(out[k].landmark_id, bc::landmark_id(9, static_cast<std::int32_t>(k)));
        const double tol = 1e-9;
        const bool in = Interval(out[k].u_px.lb() - tol, out[k].u_px.ub() + tol).contains(truth[k][0]) &&
                        Interval(out[k].v_px.lb() - tol, out[k].v_px.ub() + tol).contains(truth[k][1]);
        EXPECT_TRUE(in) << "trial " << trial << " k " << k;
        covered += in;
        (k == 4 ? centre_w : corner_w) += out[k].u_px.diam();
      }
    }
    std::printf("%s: tags=%d points=%d covered=%d no_centre=%d mean u width corner=%.3f centre=%.3f px\n",
                distorted ? "barrel" : "pinhole", tags, points, covered, no_centre, corner_w / (4.0 * tags),
                centre_w / std::max(1, tags - no_centre));
    EXPECT_GT(tags, 1000);
    EXPECT_EQ(covered, points);
    EXPECT_LT(no_centre, tags / 100);
  }
}

namespace {

// Distance of the distorted image of the straight undistorted edge a-b from its
// chord, at n - 1 interior points (double; the dense reference of the tests).
double dense_sagitta(const bc::CameraModel& cam, const std::array<double, 2>& a, const std::array<double, 2>& b,
                     int n) {
  double xa = 0, ya = 0, xb = 0, yb = 0;
  EXPECT_TRUE(cam.undistort_normalized(a[0], a[1], xa, ya) && cam.undistort_normalized(b[0], b[1], xb, yb));
  const double cu = b[0] - a[0], cv = b[1] - a[1], len = std::sqrt(cu * cu + cv * cv);
  double s = 0;
  for (int i = 1; i < n; ++i) {
    const double t = static_cast<double>(i) / n;
    double xd = 0, yd = 0;
    cam.distort_normalized(xa + t * (xb - xa), ya + t * (yb - ya), xd, yd);
    const double du = cam.fx * xd + cam.cx - a[0], dv = cam.fy * yd + cam.cy - a[1];
    s = std::max(s, std::fabs(du * cv - dv * cu) / len);
  }
  return s;
}

// The allowance of curvature_allowance() computed from dense sagittas.
std::array<double, 4> dense_allowance(const bc::TagCorners& d, const bc::CameraModel& cam, int n) {
  std::array<double, 4> sag{}, out{};
  for (std::size_t k = 0; k < 4; ++k) sag[k] = dense_sagitta(cam, d.corners_px[k], d.corners_px[(k + 1) % 4], n);
  for (std::size_t k = 0; k < 4; ++k) {
    const auto& p = d.corners_px[k];
    const auto& q = d.corners_px[(k + 1) % 4];
    const auto& r = d.corners_px[(k + 3) % 4];
    const double ax = q[0] - p[0], ay = q[1] - p[1], bx = r[0] - p[0], by = r[1] - p[1];
    const double sin_angle = std::fabs(ax * by - ay * bx) / (std::hypot(ax, ay) * std::hypot(bx, by));
    out[k] = (sag[k] + sag[(k + 3) % 4]) / sin_angle;
  }
  return out;
}

}  // namespace

// A wide-angle lens and a large tag whose edges bend asymmetrically: the
// extreme of an edge's sagitta falls between 8 samples. The allowance must
// cover the dense (10^5 points per edge) allowance.
TEST(TagObservation, CurvatureAllowanceCoversDenseSamples) {
  bc::CameraModel c;
  c.fx = c.fy = 219.16389119210106;
  c.cx = 326.41163081563803;
  c.cy = 205.95883741853208;
  c.dist = {-0.23871504539565971, 0.071185121885002367, 0.0027832154775190134, 0.0024809430939110311,
            0.010539495065144134};
  c.width = 640;
  c.height = 480;
  ASSERT_EQ(c.check_injective(), bc::CameraError::Ok);
  bc::TagCorners d;
  d.corners_px = {{{550.33771931521733, 260.35277123624951},
                   {327.07185420447826, 285.23960975429651},
                   {302.1850156864312, 61.973744643557367},
                   {525.45088079717038, 37.086906125510296}}};
  std::array<double, 4> al{};
  ASSERT_TRUE(bc::curvature_allowance(d, c, al));
  const std::array<double, 4> dense = dense_allowance(d, c, boundloc::test::dense_count());
  for (std::size_t k = 0; k < 4; ++k) {
    std::printf("corner %zu: allowance %.4f px, dense %.4f px (ratio %.4f)\n", k, al[k], dense[k], al[k] / dense[k]);
    EXPECT_GE(al[k], dense[k]) << "corner " << k;
  }
}

// Corner half-widths are upper bounds, rounding included: against a long double
// evaluation of b / sqrt(1 - |cos theta|) (pinhole: no curvature term).
TEST(TagObservation, HalfWidthsRoundUp) {
  const bc::CameraModel pin = lens(false);
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> U(-1, 1);
  int n = 0, below = 0;
  double worst = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    bc::TagCorners d;
    const double cu = 320 + 100 * U(rng), cv = 240 + 80 * U(rng);
    for (std::size_t k = 0; k < 4; ++k) {
      const double a = 0.5 * M_PI * static_cast<double>(k) + 0.4 * U(rng), r = 40 + 20 * U(rng);
      d.corners_px[k] = {cu + r * std::cos(a), cv + r * std::sin(a)};
    }
    const double b = 1.0 + 0.5 * (U(rng) + 1);
    std::array<double, 4> hw{};
    if (bc::corner_half_widths(d, b, pin, hw) != bc::TagPointsStatus::Ok) continue;
    for (std::size_t k = 0; k < 4; ++k) {
      const auto& p = d.corners_px[k];
      const auto& q = d.corners_px[(k + 1) % 4];
      const auto& r = d.corners_px[(k + 3) % 4];
      const long double ax = (long double)q[0] - p[0], ay = (long double)q[1] - p[1];
      const long double bx = (long double)r[0] - p[0], by = (long double)r[1] - p[1];
      const long double c = std::fabs(ax * bx + ay * by) / std::sqrt((ax * ax + ay * ay) * (bx * bx + by * by));
      const long double ref = (long double)b / std::sqrt(1.0L - c);
      ++n;
      if ((long double)hw[k] < ref * (1.0L - 1e-18L)) {
        ++below;
        worst = std::max(worst, static_cast<double>((ref - hw[k]) / ref));
      }
    }
  }
  std::printf("%d corners, %d half-widths below the long double value (worst relative %.3g)\n", n, below, worst);
  EXPECT_GT(n, 4000);
  EXPECT_EQ(below, 0);
}

// Property: random tags under three lenses; every edge's sagitta bound covers
// the dense sagitta (10^5 points per edge), and is close to it.
TEST(TagObservation, SagittaBoundCoversDenseSamples) {
  std::vector<bc::CameraModel> cams;
  cams.push_back(lens(true));
  bc::CameraModel wide = lens(true);
  wide.fx = wide.fy = 219.16389119210106;
  wide.cx = 326.41163081563803;
  wide.cy = 205.95883741853208;
  wide.dist = {-0.23871504539565971, 0.071185121885002367, 0.0027832154775190134, 0.0024809430939110311,
               0.010539495065144134};
  ASSERT_EQ(wide.check_injective(), bc::CameraError::Ok);
  cams.push_back(wide);
  bc::CameraModel pin = lens(true);
  pin.dist = {0.12, 0.02, 0.003, -0.002, 0.0};
  ASSERT_EQ(pin.check_injective(), bc::CameraError::Ok);
  cams.push_back(pin);
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> U(0, 1);
  const int n_dense = boundloc::test::dense_count();
  int edges = 0, missed = 0;
  double worst_ratio = 0, sum_ratio = 0, worst_vs_old = 0, sum_vs_old = 0, worst_abs = 0;
  for (std::size_t ci = 0; ci < cams.size(); ++ci) {
    const bc::CameraModel& c = cams[ci];
    for (int trial = 0; trial < 40; ++trial) {
      bc::TagCorners d;
      const double cu = 640 * U(rng), cv = 480 * U(rng), r = 20 + 150 * U(rng), a0 = 6.3 * U(rng);
      bool inside = true;
      for (std::size_t k = 0; k < 4; ++k) {
        const double a = a0 + 0.5 * M_PI * static_cast<double>(k) + 0.3 * (U(rng) - 0.5);
        d.corners_px[k] = {cu + r * std::cos(a), cv + r * std::sin(a)};
        inside &=
            d.corners_px[k][0] > 0 && d.corners_px[k][0] < 639 && d.corners_px[k][1] > 0 && d.corners_px[k][1] < 479;
      }
      if (!inside) continue;
      for (std::size_t k = 0; k < 4; ++k) {
        const auto& a = d.corners_px[k];
        const auto& b = d.corners_px[(k + 1) % 4];
        double s = 0;
        ASSERT_TRUE(bc::edge_sagitta_bound(c, a, b, s));
        const double dense = dense_sagitta(c, a, b, n_dense), old = dense_sagitta(c, a, b, 8);
        ++edges;
        if (!(s >= dense)) {
          ++missed;
          ADD_FAILURE() << "lens " << ci << " trial " << trial << " edge " << k << ": bound " << s << " < dense "
                        << dense;
        }
        const double ratio = (s + 1e-3) / (dense + 1e-3), vs_old = (s + 1e-3) / (old + 1e-3);  // 1e-3 px: no 0/0
        worst_ratio = std::max(worst_ratio, ratio);
        worst_vs_old = std::max(worst_vs_old, vs_old);
        worst_abs = std::max(worst_abs, s - dense);
        sum_ratio += ratio;
        sum_vs_old += vs_old;
      }
    }
  }
  std::printf(
      "%d edges, %d points each: %d bounds below the dense sagitta; bound / dense mean %.4f worst %.4f "
      "(worst excess %.4f px); bound / 8-sample value mean %.4f worst %.4f\n",
      edges, n_dense, missed, sum_ratio / edges, worst_ratio, worst_abs, sum_vs_old / edges, worst_vs_old);
  EXPECT_GT(edges, 200);
  EXPECT_EQ(missed, 0);
  EXPECT_LT(worst_ratio, 1.5);
}
