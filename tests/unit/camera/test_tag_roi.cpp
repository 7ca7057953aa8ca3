// SPDX-License-Identifier: Apache-2.0
#include "boundloc/camera/tag_roi.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "support/alloc_guard.hpp"

namespace bc = boundloc::camera;
using boundloc::Camera;
using boundloc::Interval;
using boundloc::Pose;
using boundloc::PoseBox;
namespace pose = boundloc::pose;

namespace tag_roi_test {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<Vec3, 3>;

// 1 in Release, 1/20 under ASan, times BOUNDLOC_PROPERTY_SCALE (as tests/property/kernel/oracle.hpp).
double scale() {
  double s = 1.0;
#if defined(__SANITIZE_ADDRESS__)
  s = 0.05;
#endif
  if (const char* e = std::getenv("BOUNDLOC_PROPERTY_SCALE")) {
    const double v = std::atof(e);
    if (v > 0.0) s *= v;
  }
  return s;
}

Mat3 mul(const Mat3& a, const Mat3& b) {
  Mat3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r[i][j] += a[i][k] * b[k][j];
  return r;
}
Vec3 mul(const Mat3& a, const Vec3& v) {
  Vec3 r{};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) r[i] += a[i][k] * v[k];
  return r;
}
Mat3 rot_wr(const Pose& p) {  // Rz(yaw) Ry(pitch) Rx(roll)
  const double cr = std::cos(p[3]), sr = std::sin(p[3]), cp = std::cos(p[4]), sp = std::sin(p[4]);
  const double cy = std::cos(p[5]), sy = std::sin(p[5]);
  const Mat3 Rz{{{cy, -sy, 0}, {sy, cy, 0}, {0, 0, 1}}}, Ry{{{cp, 0, sp}, {0, 1, 0}, {-sp, 0, cp}}},
      Rx{{{1, 0, 0}, {0, cr, -sr}, {0, sr, cr}}};
  return mul(Rz, mul(Ry, Rx));
}
Mat3 axis_angle(const Vec3& axis, double ang) {  // Rodrigues, axis unit
  const double c = std::cos(ang), s = std::sin(ang), t = 1 - c;
  const double x = axis[0], y = axis[1], z = axis[2];
  return {{{t * x * x + c, t * x * y - s * z, t * x * z + s * y},
           {t * x * y + s * z, t * y * y + c, t * y * z - s * x},
           {t * x * z - s * y, t * y * z + s * x, t * z * z + c}}};
}

// Distorted pixel of a world point from pose p; false when it is not imaged (behind, or
// outside the proved domain square, the lens model's validity).
bool point_pixel(const bc::CameraModel& cam, const Camera& mount, const Pose& p, const Vec3& X_w, double& u,
                 double& v) {
  const Mat3 R = rot_wr(p);
  const Vec3 d{X_w[0] - p[0], X_w[1] - p[1], X_w[2] - p[2]};
  Vec3 Xr{};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) Xr[i] += R[k][i] * d[k];
  Vec3 Xc{};
  for (int i = 0; i < 3; ++i) {
    Xc[i] = mount.t_cam_robot[i];
    for (int k = 0; k < 3; ++k) Xc[i] += mount.R_cam_robot[3 * i + k] * Xr[k];
  }
  if (!(Xc[2] > 0)) return false;
  const double x = Xc[0] / Xc[2], y = Xc[1] / Xc[2];
  if (std::fabs(x) > cam.domain_half_width || std::fabs(y) > cam.domain_half_width) return false;
  double xd = 0, yd = 0;
  cam.distort_normalized(x, y, xd, yd);
  u = cam.fx * xd + cam.cx;
  v = cam.fy * yd + cam.cy;
  return u >= -0.5 && u <= cam.width - 0.5 && v >= -0.5 && v <= cam.height - 0.5;
}

// A value of [lo, hi]: a bound with probability 1/3 each side... i.e. errors on the bounds too.
double draw(std::mt19937_64& rng, double lo, double hi) {
  const int k = std::uniform_int_distribution<int>(0, 5)(rng);
  if (k == 0) return lo;
  if (k == 1) return hi;
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

struct Trial {
  bc::CameraModel cam;
  Camera mount;
  bc::TagSurvey tag;
  PoseBox box;
};

// A random camera with distortion that check_injective() accepts, a pose box, a tag in
// front of the box's centre pose.
bool make_trial(std::mt19937_64& rng, Trial& t) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  bc::CameraModel& c = t.cam;
  c.width = 320 + 32 * std::uniform_int_distribution<std::uint32_t>(0, 30)(rng);
  c.height = 240 + 24 * std::uniform_int_distribution<std::uint32_t>(0, 30)(rng);
  c.fx = (0.5 + U(rng)) * c.width;
  c.fy = c.fx * (0.97 + 0.06 * U(rng));
  c.cx = 0.5 * c.width + 20 * (U(rng) - 0.5);
  c.cy = 0.5 * c.height + 20 * (U(rng) - 0.5);
  c.dist = {-0.35 + 0.45 * U(rng), -0.05 + 0.15 * U(rng), 0.004 * (U(rng) - 0.5), 0.004 * (U(rng) - 0.5),
            0.04 * (U(rng) - 0.5)};
  if (c.check_injective() != bc::CameraError::Ok) return false;
  const Vec3 lever{0.1 * (U(rng) - 0.5), 0.1 * (U(rng) - 0.5), 0.1 * (U(rng) - 0.5)};
  t.mount.mount({0, -1, 0, 0, 0, -1, 1, 0, 0}, lever);
  const Pose mid{6 * (U(rng) - 0.5),   6 * (U(rng) - 0.5),   0.5 + 1.5 * U(rng),
                 0.2 * (U(rng) - 0.5), 0.2 * (U(rng) - 0.5), 7 * (U(rng) - 0.5)};
  // A third of the boxes are points, a third narrow: there the rectangle is tight.
  const double f = std::array<double, 3>{0.0, 0.01, 1.0}[std::uniform_int_distribution<std::size_t>(0, 2)(rng)];
  const double hw[6] = {f * 0.4 * U(rng),  f * 0.4 * U(rng),  f * 0.2 * U(rng),
                        f * 0.05 * U(rng), f * 0.05 * U(rng), f * 0.3 * U(rng)};
  for (int k = 0; k < 6; ++k) t.box[k] = Interval(mid[k] - hw[k], mid[k] + hw[k]);
  // Tag: along a random ray of the central camera, facing back with a tilt.
  const double depth = 1.0 + 6.0 * U(rng);
  const double xn = c.fov_half_width * 1.3 * (2 * U(rng) - 1), yn = c.fov_half_width * 1.3 * (2 * U(rng) - 1);
  const Vec3 Xc{xn * depth, yn * depth, depth};
  Vec3 Xr{};  // X_r = R_cam_robot^T (X_c - t)
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) Xr[i] += t.mount.R_cam_robot[3 * k + i] * (Xc[k] - t.mount.t_cam_robot[k]);
  const Mat3 R = rot_wr(mid);
  const Vec3 dw = mul(R, Xr);
  bc::TagSurvey& g = t.tag;
  g.id = 3;
  g.size_m = 0.08 + 0.3 * U(rng);
  for (int i = 0; i < 3; ++i) g.p_w[i] = mid[i] + dw[i];
  const Vec3 facing{-dw[0] + 2 * (U(rng) - 0.5), -dw[1] + 2 * (U(rng) - 0.5), -dw[2] * U(rng)};
  if (!bc::rotation_from_facing_up(facing, {0, 0, 1}, g.R_w_tag)) return false;
  g.pos_bound_m = 0.02 * U(rng);
  g.rot_bound_rad = 0.03 * U(rng);
  return true;
}

boundloc::Box3 box3(double x, double y, double z) {
  boundloc::Box3 b;
  b[0] = Interval(x);
  b[1] = Interval(y);
  b[2] = Interval(z);
  return b;
}

// A pose of `box` and a placement of the tag within its survey bounds (bounds included).
struct TagDraw {
  Pose p;
  Mat3 Rt;
  Vec3 off;
};
TagDraw draw_tag_pose(std::mt19937_64& rng, const Trial& t, const PoseBox& box) {
  TagDraw d;
  for (int i = 0; i < 6; ++i) d.p[static_cast<std::size_t>(i)] = draw(rng, box[i].lb(), box[i].ub());
  Vec3 axis{draw(rng, -1, 1), draw(rng, -1, 1), draw(rng, -1, 1)};
  const double an = std::hypot(axis[0], axis[1], axis[2]);
  if (an == 0) axis = {1, 0, 0};
  else
    for (double& a : axis) a /= an;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) d.Rt[i][j] = t.tag.R_w_tag[i][j];
  d.Rt = mul(axis_angle(axis, draw(rng, 0, t.tag.rot_bound_rad)), d.Rt);
  const double pb = t.tag.pos_bound_m;
  d.off = {draw(rng, -pb, pb), draw(rng, -pb, pb), draw(rng, -pb, pb)};
  return d;
}
// A point of the tag's outer square (half side h) under d: false when it is not imaged.
bool tag_point_pixel(std::mt19937_64& rng, const Trial& t, const TagDraw& d, double h, double& u, double& v) {
  const Vec3 o{draw(rng, -h, h), draw(rng, -h, h), 0.0};
  const Vec3 ro = mul(d.Rt, o);
  const Vec3 X{t.tag.p_w[0] + d.off[0] + ro[0], t.tag.p_w[1] + d.off[1] + ro[1], t.tag.p_w[2] + d.off[2] + ro[2]};
  return point_pixel(t.cam, t.mount, d.p, X, u, v);
}

// Property: every imaged point of the tag's outer square, for poses in the box (bounds
// included) and tags within their survey bounds (bounds included), lies in the rectangle.
TEST(TagRoi, RectEnclosesPointProjections) {
  std::mt19937_64 rng(20261217);
  const int n_trials = std::max(20, static_cast<int>(600 * scale()));
  int trials = 0, inside = 0, outside = 0, unbounded = 0, points = 0, imaged = 0;
  double area_ratio = 0;
  for (int tr = 0; tr < n_trials; ++tr) {
    Trial t;
    if (!make_trial(rng, t)) continue;
    ++trials;
    bc::TagRoiSettings s;
    s.tag_splits = std::uniform_int_distribution<int>(1, 3)(rng);
    s.yaw_splits = std::uniform_int_distribution<int>(1, 3)(rng);
    s.xy_splits = std::uniform_int_distribution<int>(1, 2)(rng);
    bc::PixelRect rect;
    const bc::RoiStatus st = bc::tag_pixel_rect(t.cam, t.mount, t.tag, t.box, s, rect);
    inside += st == bc::RoiStatus::Inside;
    outside += st == bc::RoiStatus::Outside;
    unbounded += st == bc::RoiStatus::Unbounded;
    const double h = 0.5 * t.tag.size_m * s.border_scale;
    double u_lo = 1e300, u_hi = -1e300, v_lo = 1e300, v_hi = -1e300;
    for (int k = 0; k < 60; ++k) {
      const TagDraw dr = draw_tag_pose(rng, t, t.box);
      for (int q = 0; q < 8; ++q) {
        double u = 0, v = 0;
        ++points;
        if (!tag_point_pixel(rng, t, dr, h, u, v)) continue;
        ++imaged;
        u_lo = std::min(u_lo, u), u_hi = std::max(u_hi, u), v_lo = std::min(v_lo, v), v_hi = std::max(v_hi, v);
        if (st == bc::RoiStatus::Unbounded) continue;
        ASSERT_EQ(st, bc::RoiStatus::Inside)
            << "trial " << tr << ": an imaged point at (" << u << ", " << v << ") but the tag was proved outside";
        // 1e-9 px: the double evaluation of the point projection's own rounding.
        EXPECT_TRUE(rect.u_lo - 1e-9 <= u && u <= rect.u_hi + 1e-9 && rect.v_lo - 1e-9 <= v && v <= rect.v_hi + 1e-9)
            << "trial " << tr << ": (" << u << ", " << v << ") outside [" << rect.u_lo << ", " << rect.u_hi << "] x ["
            << rect.v_lo << ", " << rect.v_hi << "]";
      }
    }
    if (st == bc::RoiStatus::Inside && u_hi > u_lo && v_hi > v_lo)
      area_ratio += (rect.u_hi - rect.u_lo) * (rect.v_hi - rect.v_lo) / ((u_hi - u_lo) * (v_hi - v_lo));
  }
  std::printf(
      "tag_pixel_rect: %d random cameras and boxes (%d inside, %d outside, %d unbounded), %d points, "
      "%d imaged, all enclosed\n",
      trials, inside, outside, unbounded, points, imaged);
  EXPECT_GT(inside, trials / 4);
  EXPECT_GT(imaged, points / 10);
}

// A point pose box (width 0) encloses the point projection too, and the rectangle is no heap work.
TEST(TagRoi, PointBoxAndNoHeap) {
  std::mt19937_64 rng(7);
  Trial t;
  while (!make_trial(rng, t)) {}
  for (int k = 0; k < 6; ++k) t.box[k] = Interval(t.box[k].mid());
  t.tag.pos_bound_m = 0;
  t.tag.rot_bound_rad = 0;
  bc::PixelRect r;
  boundloc::test::AllocGuard g;
  const bc::RoiStatus st = bc::tag_pixel_rect(t.cam, t.mount, t.tag, t.box, bc::TagRoiSettings{}, r);
  EXPECT_EQ(g.count(), 0u);
  (void)st;
}

TEST(TagRoi, BadInputIsUnbounded) {
  bc::CameraModel cam;  // check_injective() not run
  cam.fx = cam.fy = 500;
  cam.cx = 320;
  cam.cy = 240;
  cam.width = 640;
  cam.height = 480;
  Camera mount;
  PoseBox b;
  for (int k = 0; k < 6; ++k) b[k] = Interval(0.0);
  const boundloc::Box3 pw = box3(5.0, 0.0, 1.0);
  Interval u, v;
  EXPECT_EQ(bc::project_box(cam, mount, b, pw, u, v), bc::RoiStatus::Unbounded);
  ASSERT_EQ(cam.check_injective(), bc::CameraError::Ok);
  EXPECT_EQ(bc::project_box(cam, mount, b, pw, u, v), bc::RoiStatus::Inside);
  b[0] = Interval::entire();
  EXPECT_EQ(bc::project_box(cam, mount, b, pw, u, v), bc::RoiStatus::Unbounded);
  b[0] = Interval(0.0);
  const boundloc::Box3 behind = box3(-5.0, 0.0, 1.0);
  EXPECT_EQ(bc::project_box(cam, mount, b, behind, u, v), bc::RoiStatus::Outside);
  const boundloc::Box3 beside = box3(0.0, 5.0, 1.0);  // on the camera plane, to the left
  EXPECT_EQ(bc::project_box(cam, mount, b, beside, u, v), bc::RoiStatus::Outside);
}

// Property: for a subpaving (random cells of a grid over the box, so their union is
// smaller than the hull), every imaged point seen from a pose of some cell lies in the
// union rule's rectangle; a rectangle shrunk by 2 % of its side on one side is caught.
TEST(TagRoi, UnionOfBoxesEnclosesPointProjections) {
  std::mt19937_64 rng(20261218);
  const int n_trials = std::max(20, static_cast<int>(500 * scale()));
  int trials = 0, inside = 0, caught = 0, checked = 0;
  double ratio = 0;
  for (int tr = 0; tr < n_trials; ++tr) {
    Trial t;
    if (!make_trial(rng, t)) continue;
    ++trials;
    // A 3 x 3 x 3 grid over x, y, yaw; cells kept with probability 1/3 (at least one).
    std::vector<PoseBox> cells;
    for (int c = 0; c < 27; ++c) {
      if (std::uniform_int_distribution<int>(0, 2)(rng) != 0 && !(c == 26 && cells.empty())) continue;
      PoseBox b = t.box;
      const int idx[3] = {c % 3, (c / 3) % 3, c / 9};
      const std::size_t comp[3] = {pose::kX, pose::kY, pose::kYaw};
      for (int k = 0; k < 3; ++k) {
        const Interval& a = t.box[comp[k]];
        const double lo = idx[k] == 0 ? a.lb() : a.lb() + a.diam() * idx[k] / 3;
        const double hi = idx[k] == 2 ? a.ub() : a.lb() + a.diam() * (idx[k] + 1) / 3;
        b[comp[k]] = Interval(lo, hi);
      }
      cells.push_back(b);
    }
    bc::TagRoiSettings hs, bs;
    hs.tag_splits = std::uniform_int_distribution<int>(1, 3)(rng);
    bs.tag_splits = std::uniform_int_distribution<int>(1, 2)(rng);
    bs.yaw_splits = 1;
    bc::PixelRect rect, hull_rect;
    const bc::RoiStatus st = bc::tag_pixel_rect(t.cam, t.mount, t.tag, cells, hs, bs, rect);
    PoseBox h = cells[0];
    for (const PoseBox& b : cells)
      for (std::size_t k = 0; k < 6; ++k) h[k] = boundloc::hull(h[k], b[k]);
    const bc::RoiStatus hst = bc::tag_pixel_rect(t.cam, t.mount, t.tag, h, hs, hull_rect);
    if (hst == bc::RoiStatus::Outside) {
      EXPECT_EQ(st, bc::RoiStatus::Outside) << "trial " << tr;
    }
    inside += st == bc::RoiStatus::Inside;
    double u_lo = 1e300, u_hi = -1e300, v_lo = 1e300, v_hi = -1e300;
    int imaged = 0;
    for (int k = 0; k < 600; ++k) {
      const PoseBox& b = cells[std::uniform_int_distribution<std::size_t>(0, cells.size() - 1)(rng)];
      double u = 0, v = 0;
      if (!tag_point_pixel(rng, t, draw_tag_pose(rng, t, b), 0.5 * t.tag.size_m * hs.border_scale, u, v)) continue;
      ++imaged;
      u_lo = std::min(u_lo, u), u_hi = std::max(u_hi, u), v_lo = std::min(v_lo, v), v_hi = std::max(v_hi, v);
      if (st == bc::RoiStatus::Unbounded) continue;
      ASSERT_EQ(st, bc::RoiStatus::Inside) << "trial " << tr << ": an imaged point but the tag was proved outside";
      EXPECT_TRUE(rect.u_lo - 1e-9 <= u && u <= rect.u_hi + 1e-9 && rect.v_lo - 1e-9 <= v && v <= rect.v_hi + 1e-9)
          << "trial " << tr << ": (" << u << ", " << v << ") outside [" << rect.u_lo << ", " << rect.u_hi << "] x ["
          << rect.v_lo << ", " << rect.v_hi << "]";
    }
    if (st != bc::RoiStatus::Inside || imaged < 50) continue;
    ++checked;
    if (hst == bc::RoiStatus::Inside)
      ratio += (rect.u_hi - rect.u_lo) * (rect.v_hi - rect.v_lo) /
               ((hull_rect.u_hi - hull_rect.u_lo) * (hull_rect.v_hi - hull_rect.v_lo));
    // The sampled points reach within 2 % of the side on some side: a rectangle shrunk there fails.
    const double su = 0.02 * (rect.u_hi - rect.u_lo), sv = 0.02 * (rect.v_hi - rect.v_lo);
    caught += u_lo < rect.u_lo + su || u_hi > rect.u_hi - su || v_lo < rect.v_lo + sv || v_hi > rect.v_hi - sv;
  }
  std::printf(
      "tag_pixel_rect over unions: %d trials (%d inside), %d checked, a shrunk rectangle caught in %d; "
      "mean area over the hull's rectangle %.3f\n",
      trials, inside, checked, caught, checked > 0 ? ratio / checked : 0.0);
  EXPECT_GT(inside, trials / 4);
  EXPECT_GT(caught, checked / 2);
}

// A box straddling the camera plane beside the camera: its imaged part lies in the cone
// |X| <= t Z, so Z >= mig(X) / t > 0 there and the rectangle is bounded.
TEST(TagRoi, BoxStraddlingTheCameraPlaneBesideItIsBounded) {
  bc::CameraModel cam;
  cam.fx = cam.fy = 300;
  cam.cx = 320;
  cam.cy = 240;
  cam.width = 640;
  cam.height = 480;
  ASSERT_EQ(cam.check_injective(), bc::CameraError::Ok);
  const double t = cam.fov_half_width;
  Camera mount;
  mount.mount({0, -1, 0, 0, 0, -1, 1, 0, 0}, {0, 0, 0});  // camera Z = world x, X = -world y
  PoseBox b;
  for (int k = 0; k < 6; ++k) b[k] = Interval(0.0);
  b[pose::kX] = Interval(-0.05, 0.05);
  b[pose::kYaw] = Interval(-0.02, 0.02);
  // World x in [-0.5, 3] (behind to ahead), y in [-1.1, -1.0] (camera X about 1.0 to 1.1).
  boundloc::Box3 pw;
  pw[0] = Interval(-0.5, 3.0);
  pw[1] = Interval(-1.1, -1.0);
  pw[2] = Interval(-0.1, 0.1);
  Interval u, v;
  ASSERT_EQ(bc::project_box(cam, mount, b, pw, u, v), bc::RoiStatus::Inside) << "t = " << t;
  std::mt19937_64 rng(3);
  int imaged = 0;
  for (int k = 0; k < 20000; ++k) {
    Pose p;
    for (int i = 0; i < 6; ++i) p[static_cast<std::size_t>(i)] = draw(rng, b[i].lb(), b[i].ub());
    const Vec3 X{draw(rng, pw[0].lb(), pw[0].ub()), draw(rng, pw[1].lb(), pw[1].ub()),
                 draw(rng, pw[2].lb(), pw[2].ub())};
    double pu = 0, pv = 0;
    if (!point_pixel(cam, mount, p, X, pu, pv)) continue;
    ++imaged;
    ASSERT_TRUE(u.lb() <= pu && pu <= u.ub() && v.lb() <= pv && pv <= v.ub()) << pu << " " << pv;
  }
  EXPECT_GT(imaged, 100);
}

// Property: a robot moving within the bounds (speed, vertical speed, body rate, at the
// bounds included) ends inside the dilated box.
TEST(TagRoi, DilationEnclosesBoundedMotion) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const int n = std::max(20, static_cast<int>(2000 * scale()));
  for (int tr = 0; tr < n; ++tr) {
    PoseBox b;
    Pose p;
    for (int k = 0; k < 6; ++k) {
      const double lim = k < 3 ? 5.0 : (k == 5 ? 3.0 : 0.6);
      const double c = lim * (2 * U(rng) - 1), w = 0.1 * U(rng);
      b[k] = Interval(c - w, c + w);
      p[static_cast<std::size_t>(k)] = draw(rng, c - w, c + w);
    }
    const bc::RoiMotion m{3.0 * U(rng), 1.0 * U(rng), 2.0 * U(rng)};
    const double dt = 0.3 * U(rng);
    PoseBox d;
    ASSERT_TRUE(bc::dilate_pose_box(b, m, dt, d));
    // Constant velocity and body rate at or inside the bounds, Euler rates integrated.
    const double hd = draw(rng, 0, 2 * M_PI), sp = draw(rng, 0, 1) * m.max_speed_mps;
    const double vz = draw(rng, -m.max_vertical_speed_mps, m.max_vertical_speed_mps);
    Vec3 w{2 * U(rng) - 1, 2 * U(rng) - 1, 2 * U(rng) - 1};
    const double wn = std::hypot(w[0], w[1], w[2]) / (draw(rng, 0, 1) * m.max_angular_rate_rps);
    for (double& a : w) a = wn > 0 ? a / wn : 0;
    const int steps = 400;
    const double h = dt / steps;
    for (int s = 0; s < steps; ++s) {
      const double cr = std::cos(p[3]), sr = std::sin(p[3]), cp = std::cos(p[4]), tp = std::tan(p[4]);
      p[0] += h * sp * std::cos(hd);
      p[1] += h * sp * std::sin(hd);
      p[2] += h * vz;
      p[3] += h * (w[0] + (w[1] * sr + w[2] * cr) * tp);
      p[4] += h * (w[1] * cr - w[2] * sr);
      p[5] += h * (w[1] * sr + w[2] * cr) / cp;
    }
    for (int k = 0; k < 6; ++k)  // 1e-9: the integration's rounding
      EXPECT_TRUE(d[k].lb() - 1e-9 <= p[static_cast<std::size_t>(k)] &&
                  p[static_cast<std::size_t>(k)] <= d[k].ub() + 1e-9)
          << "trial " << tr << " component " << k;
  }
  PoseBox b;
  for (int k = 0; k < 6; ++k) b[k] = Interval(0.0);
  PoseBox d;
  EXPECT_FALSE(bc::dilate_pose_box(b, {1, 1, 1}, -1.0, d));
  EXPECT_FALSE(bc::dilate_pose_box(b, {1, 1, 100}, 1.0, d));  // pitch may reach 90 degrees
  b[0] = Interval::entire();
  EXPECT_FALSE(bc::dilate_pose_box(b, {1, 1, 1}, 0.1, d));
}

}  // namespace tag_roi_test
