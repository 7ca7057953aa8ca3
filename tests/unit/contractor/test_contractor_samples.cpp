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

}  // namespace contractor_samples
}  // namespace
}  // namespace boundloc
