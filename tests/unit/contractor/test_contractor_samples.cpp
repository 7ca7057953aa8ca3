// SPDX-License-Identifier: Apache-2.0
// Sampled solutions against the contractors' fast paths (interval_fast.hpp, the skipped
// backward parts, the wedge normals from the yaw's sines): points drawn in a box that
// satisfy the constraint, many of them exactly on a face of the box or on a bound of the
// measurement, must stay in the contracted box. A lost solution fails the test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "boundloc/contractors.hpp"

namespace boundloc {
namespace {
namespace contractor_samples {

struct Rng {
  std::mt19937_64 g;
  explicit Rng(std::uint64_t s) : g(s) {}
  double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(g); }
  bool coin(double p) { return uni(0.0, 1.0) < p; }
  /// A point of [lo, hi]: often exactly an end.
  double in(const Interval& x) {
    const double r = uni(0.0, 1.0);
    if (r < 0.2) return x.lb();
    if (r < 0.4) return x.ub();
    return std::clamp(uni(x.lb(), x.ub()), x.lb(), x.ub());
  }
};

/// [c - w0, c + w1] with the widths drawn (sometimes 0, so c is a bound).
Interval around(Rng& r, double c, double w) {
  const double w0 = r.coin(0.3) ? 0.0 : r.uni(0.0, w), w1 = r.coin(0.3) ? 0.0 : r.uni(0.0, w);
  return Interval(c - w0, c + w1);
}

TEST(CtcRangeSamples, KeepsEveryPointAtAMeasuredRange) {
  Rng r(2026);
  long kept = 0, contracted = 0;
  for (int i = 0; i < 20000; ++i) {
    const double p[3] = {r.uni(-10, 10), r.uni(-10, 10), r.uni(-2, 2)};
    const double q[3] = {r.uni(-10, 10), r.uni(-10, 10), r.uni(-2, 2)};
    // The true range, enclosed by the kernel; a measurement with it on a bound or inside.
    const Interval dist = sqrt(sqr(Interval(p[0]) - Interval(q[0])) + sqr(Interval(p[1]) - Interval(q[1])) +
                               sqr(Interval(p[2]) - Interval(q[2])));
    const double w = r.coin(0.5) ? 0.05 : 1.0;
    const Interval d =
        r.coin(0.5) ? Interval(dist.lb(), dist.ub() + r.uni(0.0, w)) : Interval(dist.lb() - r.uni(0.0, w), dist.ub());
    const double bw = r.coin(0.5) ? 0.03 : 2.0;
    Interval x = around(r, p[0], bw), y = around(r, p[1], bw), z = around(r, p[2], 0.01);
    Box3 qb(std::array<Interval, 3>{around(r, q[0], 0.05), around(r, q[1], 0.05), Interval(q[2])});
    const Interval x0 = x, y0 = y;
    ASSERT_TRUE(ctc_range(x, y, z, qb, d)) << i;
    ASSERT_TRUE(x.contains(p[0]) && y.contains(p[1]) && z.contains(p[2])) << i;
    ASSERT_TRUE(qb[0].contains(q[0]) && qb[1].contains(q[1]) && qb[2].contains(q[2])) << i;
    ++kept;
    if (!(x == x0) || !(y == y0)) ++contracted;
  }
  EXPECT_GT(contracted, 2000);  // the backward part does run
  std::printf("[samples] range: %ld truths kept, %ld boxes contracted\n", kept, contracted);
}

TEST(CtcHalfplaneSamples, KeepsEveryPointOnTheNonNegativeSide) {
  Rng r(1788);
  long kept = 0, contracted = 0;
  for (int i = 0; i < 20000; ++i) {
    // Thin coefficient intervals (as the wedge's normals are), some containing 0.
    const double a0 = r.coin(0.1) ? 0.0 : r.uni(-1, 1), c0 = r.coin(0.1) ? 0.0 : r.uni(-1, 1);
    const Interval a(a0 - 1e-15, a0 + 1e-15), c(c0 - 1e-15, c0 + 1e-15);
    const double as = r.in(a), cs = r.in(c);
    double ps = r.uni(-5, 5), qs = r.uni(-5, 5);
    // Move q onto the line as * p + cs * q = 0 where possible, then nudge it to the
    // non-negative side until the kernel proves it there.
    if (cs != 0.0 && r.coin(0.7)) qs = -as * ps / cs;
    for (int k = 0; k < 64 && !((Interval(as) * Interval(ps) + Interval(cs) * Interval(qs)).lb() >= 0.0); ++k) {
      if (cs == 0.0) {
        ps = -ps;
        if (as * ps < 0.0 || as == 0.0) break;
      } else {
        qs = cs > 0.0 ? std::nextafter(qs, kInf) : std::nextafter(qs, -kInf);
      }
    }
    if (!((Interval(as) * Interval(ps) + Interval(cs) * Interval(qs)).lb() >= 0.0)) continue;
    Interval p = around(r, ps, 2.0), q = around(r, qs, 2.0);
    const Interval p0 = p, q0 = q;
    ASSERT_TRUE(ctc_halfplane(a, p, c, q)) << i;
    ASSERT_TRUE(p.contains(ps) && q.contains(qs)) << i << " a " << as << " c " << cs;
    ++kept;
    if (!(p == p0) || !(q == q0)) ++contracted;
  }
  EXPECT_GT(kept, 15000);
  EXPECT_GT(contracted, 2000);
  std::printf("[samples] half-plane: %ld points kept, %ld boxes contracted\n", kept, contracted);
}

/// One robot, three landmarks, a base range: the truth on pixel bounds, on the range's
/// bound and on faces of the box; ctc_robot (shared yaw sines over the image points,
/// rounds until the fixpoint) must keep it.
TEST(CtcRobotSamples, KeepsTheTruthOnEveryBound) {
  Rng r(15);
  long kept = 0, contracted = 0;
  const SolverSettings s;
  for (int i = 0; i < 3000; ++i) {
    Problem p;
    if (i % 3 == 1) {  // an offset, tilted camera
      p.camera.R_cam_robot = {0, -1, 0, 0.0998334166, 0, -0.9950041653, 0.9950041653, 0, 0.0998334166};
      p.camera.t_cam_robot = {0.05, -0.02, 0.1};
    }
    const Pose t{r.uni(-2, 2), r.uni(2, 4), 1.5, r.uni(-0.01, 0.01), r.uni(-0.01, 0.01), 1.57 + r.uni(-0.3, 0.3)};
    PoseBox prior;
    prior[pose::kX] = Interval(-4, 4);
    prior[pose::kY] = Interval(0, 8);
    prior[pose::kZ] = around(r, t[2], 0.01);
    prior[pose::kRoll] = around(r, t[3], 0.01);
    prior[pose::kPitch] = around(r, t[4], 0.01);
    prior[pose::kYaw] = Interval(t[5] - 0.35, t[5] + 0.35);
    ASSERT_TRUE(p.add_robot(1, prior).has_value());
    int n_obs = 0;
    for (int k = 0; k < 3; ++k) {
      const std::array<double, 3> l{-2.0 + 2.0 * k + r.uni(-0.3, 0.3), 8.0, 1.2 + r.uni(-0.5, 0.5)};
      double u = 0, v = 0;
      if (!project_point(p.camera, t, l, u, v)) continue;
      ASSERT_TRUE(
          p.add_landmark(10 + k, Box3(std::array<Interval, 3>{Interval(l[0]), Interval(l[1]), Interval(l[2])})));
      // The computed pixel is within a few ulps of the exact one: a 1e-9 px margin keeps
      // it inside while the bound stays as close as a sample can be.
      const Interval um = r.coin(0.5) ? Interval(u - 1e-9, u + 1.0) : Interval(u - 1.0, u + 1e-9);
      const Interval vm = r.coin(0.5) ? Interval(v - 1e-9, v + 1.0) : Interval(v - 1.0, v + 1e-9);
      ASSERT_TRUE(p.robots[0].add_image_point(10 + k, um, vm));
      ++n_obs;
    }
    if (n_obs == 0) continue;
    const Interval dist = sqrt(sqr(Interval(t[0])) + sqr(Interval(t[1])) + sqr(Interval(t[2])));
    p.robots[0].set_range_to_base(r.coin(0.5) ? Interval(dist.lb(), dist.ub() + 0.1)
                                              : Interval(dist.lb() - 0.1, dist.ub()));
    if (!p.validate().ok()) continue;
    RobotModel m;
    build_robot_model(p, 0, m);
    // A box with the truth on one of its faces (or inside).
    PoseBox b = prior;
    b[pose::kX] = around(r, t[0], 0.2);
    b[pose::kY] = around(r, t[1], 0.2);
    b[pose::kYaw] = around(r, t[5], 0.1);
    const PoseBox before = b;
    SolveStats st;
    ASSERT_TRUE(ctc_robot(b, m, p.base_p_w, {}, s, st)) << i;
    ASSERT_TRUE(b.contains(t)) << i;
    ++kept;
    if (!(b == before)) ++contracted;
  }
  EXPECT_GT(kept, 2000);
  EXPECT_GT(contracted, kept / 2);
  std::printf("[samples] robot: %ld truths kept, %ld boxes contracted\n", kept, contracted);
}

/// The pixel of landmark l seen from pose t, enclosed: project_point() in the kernel's
/// outward arithmetic (the exact pixel lies inside, a few 1e-13 px wide).
bool enclose_pixel(const Camera& cam, const Pose& t, const std::array<double, 3>& l, Interval& u, Interval& v) {
  // R_w_r = Rz(yaw) Ry(pitch) Rx(roll), as three interval matrices multiplied.
  const Interval c[3] = {cos(Interval(t[3])), cos(Interval(t[4])), cos(Interval(t[5]))};
  const Interval sn[3] = {sin(Interval(t[3])), sin(Interval(t[4])), sin(Interval(t[5]))};
  const Interval one(1.0), zero(0.0);
  const Interval rx[9] = {one, zero, zero, zero, c[0], -sn[0], zero, sn[0], c[0]};
  const Interval ry[9] = {c[1], zero, sn[1], zero, one, zero, -sn[1], zero, c[1]};
  const Interval rz[9] = {c[2], -sn[2], zero, sn[2], c[2], zero, zero, zero, one};
  auto mat_mul = [](const Interval* a, const Interval* b, Interval* out) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) out[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
  };
  Interval ryx[9], R[9];
  mat_mul(ry, rx, ryx);
  mat_mul(rz, ryx, R);
  const Interval d[3] = {Interval(l[0]) - Interval(t[0]), Interval(l[1]) - Interval(t[1]),
                         Interval(l[2]) - Interval(t[2])};
  Interval xr[3], xc[3];
  for (int i = 0; i < 3; ++i) xr[i] = R[i] * d[0] + R[3 + i] * d[1] + R[6 + i] * d[2];
  for (int i = 0; i < 3; ++i)
    xc[i] = Interval(cam.R_cam_robot[3 * i]) * xr[0] + Interval(cam.R_cam_robot[3 * i + 1]) * xr[1] +
            Interval(cam.R_cam_robot[3 * i + 2]) * xr[2] + Interval(cam.t_cam_robot[i]);
  if (!(xc[2].lb() > 0.0)) return false;
  u = Interval(cam.fx) * xc[0] / xc[2] + Interval(cam.cx);
  v = Interval(cam.fy) * xc[1] / xc[2] + Interval(cam.cy);
  return true;
}

/// The polar contractor alone (its yaw from the wedge's rays): random poses (yaw anywhere,
/// across pi too), the pixel's enclosure on a bound of the measurement (the truth within
/// 1e-13 px of it), roll and pitch exact or in a prior, the truth on faces and corners of
/// the box; the yaw must keep the truth, and is often raised or lowered right onto it.
TEST(CtcPolarSamples, KeepsTheTruthOnEveryBoundAndFace) {
  Rng r(1515);
  long kept = 0, yaw_moved = 0, yaw_tight = 0;
  for (int i = 0; i < 40000; ++i) {
    Problem p;
    if (i % 4 == 1) {  // an offset, tilted camera
      p.camera.R_cam_robot = {0, -1, 0, 0.0998334166, 0, -0.9950041653, 0.9950041653, 0, 0.0998334166};
      p.camera.t_cam_robot = {0.05, -0.02, 0.1};
    }
    const double yaw = r.coin(0.2) ? (r.coin(0.5) ? 1.0 : -1.0) * (kPi.lb() - r.uni(0.0, 0.05)) : r.uni(-3.2, 3.2);
    const bool level = i % 4 != 1 && r.coin(0.4);  // level and exactly known: alpha's ends are the pixel's
    const Pose t{r.uni(-10, 10),
                 r.uni(-10, 10),
                 r.uni(0.5, 3.0),
                 level ? 0.0 : r.uni(-0.05, 0.05),
                 level ? 0.0 : r.uni(-0.05, 0.05),
                 yaw};
    // A landmark in view: along the camera's forward axis turned by up to 0.45 rad, 1 to 15 m away.
    const double dist = r.uni(1.0, 15.0), bear = yaw + r.uni(-0.45, 0.45);
    const std::array<double, 3> l{t[0] + dist * std::cos(bear), t[1] + dist * std::sin(bear), t[2] + r.uni(-1.0, 1.0)};
    Interval ue, ve;
    if (!enclose_pixel(p.camera, t, l, ue, ve)) continue;
    PoseBox prior;
    prior[pose::kX] = Interval(-30, 30);
    prior[pose::kY] = Interval(-30, 30);
    prior[pose::kZ] = around(r, t[2], 0.05);
    const bool exact_tilt = level || r.coin(0.5);
    prior[pose::kRoll] = exact_tilt ? Interval(t[3]) : around(r, t[3], 0.01);
    prior[pose::kPitch] = exact_tilt ? Interval(t[4]) : around(r, t[4], 0.01);
    prior[pose::kYaw] = Interval(-4.0, 4.0);
    if (!p.add_robot(1, prior).has_value()) continue;
    if (!p.add_landmark(10, Box3(std::array<Interval, 3>{Interval(l[0]), Interval(l[1]), Interval(l[2])}))) continue;
    const double w = r.coin(0.5) ? 0.5 : 3.0;
    const Interval um =
        r.coin(0.5) ? Interval(ue.lb(), ue.ub() + r.uni(0.0, w)) : Interval(ue.lb() - r.uni(0.0, w), ue.ub());
    const Interval vm =
        r.coin(0.5) ? Interval(ve.lb(), ve.ub() + r.uni(0.0, w)) : Interval(ve.lb() - r.uni(0.0, w), ve.ub());
    if (!p.robots[0].add_image_point(10, um, vm) || !p.validate().ok()) continue;
    RobotModel m;
    build_robot_model(p, 0, m);
    if (m.obs.empty() || !m.obs[0].has_bearing) continue;
    PoseBox b = prior;
    const double bw = r.coin(0.5) ? 0.05 : 1.0;
    b[pose::kX] = around(r, t[0], bw);
    b[pose::kY] = around(r, t[1], bw);
    b[pose::kYaw] = around(r, t[5], r.coin(0.5) ? 0.02 : 0.4);
    const Interval yaw0 = b[pose::kYaw];
    Box3 lb = m.obs[0].l_w;
    ASSERT_TRUE(ctc_projection_polar(b, lb, m.obs[0])) << i;
    ASSERT_TRUE(b.contains(t)) << i << " yaw " << yaw << " in [" << yaw0.lb() << ", " << yaw0.ub() << "] -> ["
                               << b[pose::kYaw].lb() << ", " << b[pose::kYaw].ub() << "]";
    ASSERT_TRUE(lb.contains(l)) << i;
    ++kept;
    if (!(b[pose::kYaw] == yaw0)) ++yaw_moved;
    if (b[pose::kYaw].lb() > yaw - 1e-11 && yaw0.lb() < yaw - 1e-6) ++yaw_tight;
    if (b[pose::kYaw].ub() < yaw + 1e-11 && yaw0.ub() > yaw + 1e-6) ++yaw_tight;
  }
  EXPECT_GT(kept, 20000);
  EXPECT_GT(yaw_moved, kept / 4);  // the rays do narrow the yaw
  EXPECT_GT(yaw_tight, 100);       // and onto the truth (within 1e-11 rad) in the tight cases
  std::printf("[samples] polar: %ld truths kept, yaw narrowed in %ld, onto the truth in %ld\n", kept, yaw_moved,
              yaw_tight);
}

}  // namespace contractor_samples
}  // namespace
}  // namespace boundloc
