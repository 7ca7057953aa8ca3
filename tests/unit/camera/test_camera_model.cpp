// SPDX-License-Identifier: Apache-2.0
#include "boundloc/camera/camera_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "dense_count.hpp"
#include "support/alloc_guard.hpp"

namespace bc = boundloc::camera;
using boundloc::Interval;

namespace {

// The MILUV RealSense infra1 calibration (radtan, nearly pinhole).
bc::CameraModel miluv() {
  bc::CameraModel c;
  c.fx = 426.8825036040236;
  c.fy = 429.4438220039055;
  c.cx = 424.9969624435153;
  c.cy = 245.6695137338236;
  c.dist = {5.48324010490589e-05, -4.385406935558303e-05, -0.00020332907329503183, 0.00016572677706572472, 0.0};
  c.width = 848;
  c.height = 480;
  return c;
}

// A strong barrel lens (the k1 = -0.28 case of PROTOCOLS.md 5.4), with tangential terms.
bc::CameraModel barrel() {
  bc::CameraModel c;
  c.fx = 460.0;
  c.fy = 458.0;
  c.cx = 322.5;
  c.cy = 238.2;
  c.dist = {-0.28, 0.07, 0.0012, -0.0009, 0.0};
  c.width = 640;
  c.height = 480;
  return c;
}

struct Coverage {
  int n = 0, covered = 0, failed = 0;
  double mean_growth = 0;  // output width / input width, in pixels
  int naive_n = 0, naive_missed = 0;
};

// Truth drawn over the image; the detected corner is truth + error within +-b; the
// detector's interval is detected +-b; undistort_box must contain the truth's undistorted pixel.
Coverage run_coverage(const bc::CameraModel& cam, double b, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> Uu(-0.5, cam.width - 0.5), Uv(-0.5, cam.height - 0.5), E(-b, b);
  Coverage cov;
  double growth = 0;
  for (int i = 0; i < n; ++i) {
    const double ud = Uu(rng), vd = Uv(rng);  // true distorted pixel
    double x = 0, y = 0;
    if (!cam.undistort_normalized(ud, vd, x, y)) continue;
    // Truth on the bound for a quarter of the draws.
    double eu = E(rng), ev = E(rng);
    if (i % 4 == 0) {
      eu = (rng() % 2) ? b : -b;
      ev = (rng() % 2) ? b : -b;
    }
    const Interval U(ud + eu - b, ud + eu + b), V(vd + ev - b, vd + ev + b);
    Interval uu, vv;
    ++cov.n;
    if (!cam.undistort_box(U, V, uu, vv)) {
      ++cov.failed;
      continue;
    }
    const double u_true = cam.fx * x + cam.cx, v_true = cam.fy * y + cam.cy;
    // The numerical inverse has a residual near 1e-15 normalised: allow 1e-9 px.
    if (Interval(uu.lb() - 1e-9, uu.ub() + 1e-9).contains(u_true) &&
        Interval(vv.lb() - 1e-9, vv.ub() + 1e-9).contains(v_true))
      ++cov.covered;
    growth += 0.5 * (uu.diam() + vv.diam()) / (2 * b);
    // Naive method for comparison: undistort the box's 4 corners and take their hull.
    double lo_u = 1e300, hi_u = -1e300, lo_v = 1e300, hi_v = -1e300;
    bool ok = true;
    for (double cu : {U.lb(), U.ub()})
      for (double cv : {V.lb(), V.ub()}) {
        double xx = 0, yy = 0;
        ok = ok && cam.undistort_normalized(cu, cv, xx, yy);
        lo_u = std::min(lo_u, cam.fx * xx + cam.cx);
        hi_u = std::max(hi_u, cam.fx * xx + cam.cx);
        lo_v = std::min(lo_v, cam.fy * yy + cam.cy);
        hi_v = std::max(hi_v, cam.fy * yy + cam.cy);
      }
    if (ok) {
      ++cov.naive_n;
      if (!(lo_u <= u_true && u_true <= hi_u && lo_v <= v_true && v_true <= hi_v)) ++cov.naive_missed;
    }
  }
  cov.mean_growth = cov.covered ? growth / cov.covered : 0;
  return cov;
}

}  // namespace

TEST(CameraModel, ChecksValues) {
  bc::CameraModel c = miluv();
  EXPECT_EQ(c.check_injective(), bc::CameraError::Ok);
  EXPECT_GT(c.domain_half_width, 0.9);
  c.fx = -1;
  EXPECT_EQ(c.check_injective(), bc::CameraError::BadIntrinsics);
  EXPECT_EQ(c.domain_half_width, 0.0);
  c = miluv();
  c.cy = NAN;
  EXPECT_EQ(c.check_injective(), bc::CameraError::BadIntrinsics);
  c = miluv();
  c.dist[1] = INFINITY;
  EXPECT_EQ(c.check_injective(), bc::CameraError::BadDistortion);
  c = miluv();
  c.width = 0;
  EXPECT_EQ(c.check_injective(), bc::CameraError::BadSize);
  // A lens whose radial map folds over inside the field of view (r L(r) has its maximum at r ~ 1).
  c = barrel();
  c.fx = c.fy = 250.0;
  c.dist = {-0.35, 0.0, 0, 0, 0};
  const bc::CameraError e = c.check_injective();
  EXPECT_TRUE(e == bc::CameraError::NotInjective || e == bc::CameraError::BadDistortion) << bc::camera_error_text(e);
  c = barrel();
  EXPECT_EQ(c.check_injective(), bc::CameraError::Ok);
}

TEST(CameraModel, UndistortRoundTrip) {
  const bc::CameraModel c = barrel();
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> U(-0.6, 0.6);
  for (int i = 0; i < 1000; ++i) {
    const double x = U(rng), y = 0.75 * U(rng);
    double u = 0, v = 0, xx = 0, yy = 0;
    ASSERT_TRUE(c.project_distorted({x, y, 1.0}, u, v));
    ASSERT_TRUE(c.undistort_normalized(u, v, xx, yy));
    EXPECT_NEAR(xx, x, 1e-12);
    EXPECT_NEAR(yy, y, 1e-12);
  }
  double u = 0, v = 0;
  EXPECT_FALSE(c.project_distorted({0.1, 0.1, 0.0}, u, v));
  EXPECT_FALSE(c.project_distorted({0.1, 0.1, -1.0}, u, v));
}

TEST(CameraModel, UndistortBoxRejectsBadInput) {
  bc::CameraModel c = barrel();
  Interval uu, vv;
  EXPECT_FALSE(c.undistort_box(Interval(10, 11), Interval(10, 11), uu, vv));  // not checked yet
  ASSERT_EQ(c.check_injective(), bc::CameraError::Ok);
  EXPECT_FALSE(c.undistort_box(Interval::empty(), Interval(10, 11), uu, vv));
  EXPECT_FALSE(c.undistort_box(Interval(10, 11), Interval::entire(), uu, vv));
  EXPECT_FALSE(c.undistort_box(Interval(1e6, 1e6 + 1), Interval(10, 11), uu, vv));  // far outside the domain
  EXPECT_TRUE(c.undistort_box(Interval(10, 11), Interval(10, 11), uu, vv));
  // Pinhole: identity.
  bc::CameraModel p = barrel();
  p.dist = {};
  ASSERT_EQ(p.check_injective(), bc::CameraError::Ok);
  ASSERT_TRUE(p.undistort_box(Interval(10, 11), Interval(20, 21), uu, vv));
  EXPECT_EQ(uu, Interval(10, 11));
  EXPECT_EQ(vv, Interval(20, 21));
  // Outside the domain square (1.1 x the field of view): refused, as for a lens.
  EXPECT_FALSE(p.undistort_box(Interval(-200, -199), Interval(20, 21), uu, vv));
  EXPECT_FALSE(p.undistort_box(Interval(100, 101), Interval(700, 701), uu, vv));
}

TEST(CameraModel, UndistortBoxMakesNoHeapAllocation) {
  bc::CameraModel c = barrel();
  ASSERT_EQ(c.check_injective(), bc::CameraError::Ok);
  Interval uu, vv;
  boundloc::test::AllocGuard g;
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(c.undistort_box(Interval(100 + i, 102 + i), Interval(50, 52), uu, vv));
  EXPECT_EQ(g.count(), 0u);
}

// Property, many random points: the undistorted interval always contains the truth.
TEST(CameraModel, UndistortBoxContainsTruthBarrel) {
  bc::CameraModel c = barrel();
  ASSERT_EQ(c.check_injective(), bc::CameraError::Ok);
  for (double b : {0.5, 1.0, 2.0}) {
    const Coverage cov = run_coverage(c, b, 20000, 7);
    std::printf("barrel b=%.1f: n=%d covered=%d failed=%d mean width growth=%.4f naive-corner-hull missed %d/%d\n", b,
                cov.n, cov.covered, cov.failed, cov.mean_growth, cov.naive_missed, cov.naive_n);
    EXPECT_GT(cov.n, 19000);
    EXPECT_EQ(cov.failed, 0);
    EXPECT_EQ(cov.covered, cov.n);
  }
}

TEST(CameraModel, UndistortBoxContainsTruthMiluv) {
  bc::CameraModel c = miluv();
  ASSERT_EQ(c.check_injective(), bc::CameraError::Ok);
  const Coverage cov = run_coverage(c, 1.0, 20000, 9);
  std::printf("miluv b=1.0: n=%d covered=%d failed=%d mean width growth=%.4f naive missed %d/%d\n", cov.n, cov.covered,
              cov.failed, cov.mean_growth, cov.naive_missed, cov.naive_n);
  EXPECT_EQ(cov.failed, 0);
  EXPECT_EQ(cov.covered, cov.n);
  EXPECT_LT(cov.mean_growth, 1.01);
}

namespace {

// Largest |x|, |y| of the numerically undistorted image border, 10^5 points per side.
double dense_border_extent(const bc::CameraModel& c, int n, int& failed) {
  const double u0 = -0.5, u1 = c.width - 0.5, v0 = -0.5, v1 = c.height - 0.5;
  double h = 0.0;
  failed = 0;
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    const double pts[4][2] = {
        {u0 + t * (u1 - u0), v0}, {u0 + t * (u1 - u0), v1}, {u0, v0 + t * (v1 - v0)}, {u1, v0 + t * (v1 - v0)}};
    for (const auto& p : pts) {
      double x = 0, y = 0;
      if (!c.undistort_normalized(p[0], p[1], x, y)) {
        ++failed;
        continue;
      }
      h = std::max(h, std::max(std::fabs(x), std::fabs(y)));
    }
  }
  return h;
}

// The field-of-view half-width the model claims (before the injectivity margin).
double fov_extent(const bc::CameraModel& c) { return c.fov_half_width; }

}  // namespace

// Dense check of the field-of-view box: every one of 4 x 10^5 undistorted border
// points lies in it. A lens with an off-centre principal point puts the extreme
// border point between the 65 samples per side of a sampled bound.
TEST(CameraModel, FovBoxCoversDenseBorder) {
  std::vector<std::pair<const char*, bc::CameraModel>> lenses;
  lenses.emplace_back("miluv", miluv());
  lenses.emplace_back("barrel", barrel());
  bc::CameraModel off = barrel();
  off.fx = off.fy = 497.0;
  off.cx = 333.6;
  off.cy = 249.8;
  off.dist = {-0.373419, -0.00654087, -0.000748231, -2.6273e-05, 0.0497421};
  lenses.emplace_back("off-centre barrel", off);
  bc::CameraModel pin = barrel();
  pin.cx = 301.3;
  pin.dist = {0.12, 0.02, 0.003, -0.002, 0.0};
  lenses.emplace_back("pincushion", pin);
  bc::CameraModel hole = barrel();
  hole.dist = {};
  lenses.emplace_back("pinhole", hole);
  const int n_dense = boundloc::test::dense_count();
  for (auto& [name, c] : lenses) {
    ASSERT_EQ(c.check_injective(), bc::CameraError::Ok) << name;
    int failed = 0;
    const double dense = dense_border_extent(c, n_dense, failed);
    EXPECT_EQ(failed, 0) << name;
    const double fov = fov_extent(c);
    std::printf("%s: dense border extent %.9f, FOV box %.9f (ratio %.6f), domain %.6f, %d points per side\n", name,
                dense, fov, fov / dense, c.domain_half_width, n_dense);
    EXPECT_GE(fov, dense) << name << ": a dense border point lies " << (dense / fov - 1) << " (relative) outside";
    EXPECT_LT(fov, dense * 1.01) << name;
  }
}
