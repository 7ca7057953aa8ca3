// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "boundloc/contractors.hpp"

namespace boundloc {
namespace {

TEST(CtcRange, ContractsToTheCircleAndKeepsTheTruth) {
  Interval x(-4, 4), y(0, 8), z(1.5);
  Box3 base(std::array<Interval, 3>{Interval(0.0), Interval(0.0), Interval(1.5)});
  ASSERT_TRUE(ctc_range(x, y, z, base, Interval(2.0, 2.1)));
  EXPECT_TRUE(x.is_subset(Interval(-2.11, 2.11)));
  EXPECT_TRUE(y.is_subset(Interval(0.0, 2.11)));
  Interval x2(3, 4), y2(3, 4), z2(0.0);
  Box3 b2(std::array<Interval, 3>{Interval(0.0), Interval(0.0), Interval(0.0)});
  EXPECT_FALSE(ctc_range(x2, y2, z2, b2, Interval(1.0, 1.1)));
  EXPECT_TRUE(x2.is_empty());
  // Point case: exactly consistent values survive.
  Interval x3(3.0), y3(4.0), z3(0.0);
  Box3 b3(std::array<Interval, 3>{Interval(0.0), Interval(0.0), Interval(0.0)});
  EXPECT_TRUE(ctc_range(x3, y3, z3, b3, Interval(5.0)));
}

/// A point box.
Box3 point3(double x, double y, double z) {
  return Box3(std::array<Interval, 3>{Interval(x), Interval(y), Interval(z)});
}

/// x, y in [-10, 10] m, z 1.5 m +- 1 cm, roll and pitch +- 0.01 rad, yaw [-1, 1] rad.
PoseBox room_prior() {
  PoseBox prior;
  prior[pose::kX] = Interval(-10.0, 10.0);
  prior[pose::kY] = Interval(-10.0, 10.0);
  prior[pose::kZ] = Interval(1.49, 1.51);
  prior[pose::kRoll] = Interval(-0.01, 0.01);
  prior[pose::kPitch] = Interval(-0.01, 0.01);
  prior[pose::kYaw] = Interval(-1.0, 1.0);
  return prior;
}

TEST(CtcRobot, ContractsAgainstTheTeammatesItIsGiven) {
  // GIVEN robot 1 at (3, 4, 1.5) with only a range of 5 m +- 5 cm to robot 2 at (0, 0, 1.5)
  Problem p;
  const PoseBox prior = room_prior();
  ASSERT_EQ(p.add_robot(1, prior), 0u);
  ASSERT_EQ(p.add_robot(2, prior), 1u);
  ASSERT_TRUE(p.add_inter_range(1, 2, Interval(4.95, 5.05)));
  RobotModel m;
  build_robot_model(p, 0, m);
  ASSERT_EQ(m.links.size(), 1u);
  // Robot 1's own entry is empty: only the other ends of its links may be read.
  Box3 none;
  none.set_empty();
  std::array<Box3, 2> teammates{none, point3(0.0, 0.0, 1.5)};
  SolveStats stats;
  PoseBox b = prior;
  // WHEN contracted with the teammate where it is
  ASSERT_TRUE(ctc_robot(b, m, p.base_p_w, teammates, p.solver, stats));
  // THEN the box is narrowed to the range around the teammate and still holds the truth
  EXPECT_TRUE(b[pose::kX].is_subset(Interval(-5.06, 5.06)) && b[pose::kX].contains(3.0));
  EXPECT_TRUE(b[pose::kY].is_subset(Interval(-5.06, 5.06)) && b[pose::kY].contains(4.0));
  EXPECT_EQ(b[pose::kYaw], prior[pose::kYaw]);  // no image point: yaw untouched
  EXPECT_GT(stats.contractor_calls, 0u);
  EXPECT_GT(stats.propagation_rounds, 0u);
  EXPECT_EQ(teammates[1], point3(0.0, 0.0, 1.5));
  // WHEN the teammate is said to be 20 m away in x and y, THEN no pose of the prior fits
  teammates[1] = point3(20.0, 20.0, 1.5);
  b = prior;
  EXPECT_FALSE(ctc_robot(b, m, p.base_p_w, teammates, p.solver, stats));
  EXPECT_TRUE(b.is_empty());
}

TEST(CtcRobot, RelaxedKeepsEveryPoseViolatingAtMostQRanges) {
  // GIVEN robot 1 at (3, 4, 1.5): base range 5 m, range 5 m to robot 2 at (6, 0, 1.5), and a
  // range to robot 3 at (3, 10, 1.5) stated 8 m (true 6 m: violated)
  Problem p;
  const PoseBox prior = room_prior();
  for (std::int32_t id = 1; id <= 3; ++id) ASSERT_TRUE(p.add_robot(id, prior).has_value());
  p.base_p_w = point3(0.0, 0.0, 1.5);
  p.robots[0].set_range_to_base(Interval(4.95, 5.05));
  ASSERT_TRUE(p.add_inter_range(1, 2, Interval(4.95, 5.05)));
  ASSERT_TRUE(p.add_inter_range(3, 1, Interval(7.95, 8.05)));
  RobotModel m;
  build_robot_model(p, 0, m);
  ASSERT_EQ(m.n_measurements(), 3u);
  const std::array<Box3, 3> teammates{point3(3.0, 4.0, 1.5), point3(6.0, 0.0, 1.5), point3(3.0, 10.0, 1.5)};
  SolveStats stats;
  // WHEN every range must hold, THEN the truth may be lost: here no pose fits
  PoseBox b = prior;
  EXPECT_FALSE(ctc_robot(b, m, p.base_p_w, teammates, p.solver, stats));
  // WHEN one may be violated, THEN the box keeps the truth and is still contracted
  p.solver.max_outliers = 1;
  b = prior;
  ASSERT_TRUE(ctc_robot(b, m, p.base_p_w, teammates, p.solver, stats));
  EXPECT_TRUE(b[pose::kX].contains(3.0) && b[pose::kY].contains(4.0));
  // y: two of the three circles (base, robot 2) end at 5.05 m, so y <= 5.05 for every pose
  // violating at most one; x: only one circle ends below the prior's 10 m
  EXPECT_TRUE(b[pose::kY].is_subset(Interval(-5.06, 5.06)));
  EXPECT_TRUE(b[pose::kX].is_subset(Interval(-5.06, 10.0)));
  // and the violated range alone is proved violated near the truth
  PoseBox near = prior;
  near[pose::kX] = Interval(2.9, 3.1);
  near[pose::kY] = Interval(3.9, 4.1);
  PoseBox c = near;
  EXPECT_FALSE(ctc_measurement(c, m, 2, p.base_p_w, teammates, p.solver, stats));
  c = near;
  EXPECT_TRUE(ctc_measurement(c, m, 0, p.base_p_w, teammates, p.solver, stats));
  // WHEN two are violated (robot 2 moved away too) and q = 1, THEN the box near the truth goes
  const std::array<Box3, 3> moved{teammates[0], point3(9.0, 0.0, 1.5), teammates[2]};
  c = near;
  EXPECT_FALSE(ctc_robot(c, m, p.base_p_w, moved, p.solver, stats));
  // WHEN q is at least the number of measurements, THEN nothing is removed
  p.solver.max_outliers = 3;
  b = prior;
  ASSERT_TRUE(ctc_robot(b, m, p.base_p_w, moved, p.solver, stats));
  EXPECT_EQ(b, prior);
}

TEST(Atan2Corners, EnclosesEveryPointAndMatchesTheKernel) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(-3.0, 3.0), W(0.0, 1.5), T(0.0, 1.0);
  for (int i = 0; i < 20000; ++i) {
    const double xl = U(rng), yl = U(rng);
    const Interval x(xl, xl + (i % 7 == 0 ? 0.0 : W(rng))), y(yl, yl + (i % 5 == 0 ? 0.0 : W(rng)));
    const Interval a = atan2_corners(y, x), k = atan2(y, x);
    for (int j = 0; j < 8; ++j) {
      const double px = x.lb() + T(rng) * (x.ub() - x.lb()), py = y.lb() + T(rng) * (y.ub() - y.lb());
      if (px == 0.0 && py == 0.0) continue;
      ASSERT_TRUE(a.contains(std::atan2(py, px))) << i;
    }
    // Never wider than the kernel's (both widen the same libm values).
    EXPECT_TRUE(a.is_subset(k)) << i;
  }
}

TEST(CtcHalfplane, KeepsOnlyTheNonNegativeSide) {
  Interval p(-1, 1), q(-1, 1);
  ASSERT_TRUE(ctc_halfplane(Interval(1.0), p, Interval(0.0), q));  // p >= 0
  EXPECT_EQ(p.lb(), 0.0);
  Interval p2(-2, -1), q2(-1, 1);
  EXPECT_FALSE(ctc_halfplane(Interval(1.0), p2, Interval(0.0), q2));
}

// Random poses and landmarks: the exact measurement of the true pose, as intervals
// around it, never lets a contractor remove the truth; a shifted box is emptied.
class Projection : public ::testing::TestWithParam<ProjectionContractor> {};

TEST_P(Projection, NeverRemovesTheTruthAndContracts) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int contracted = 0;
  for (int i = 0; i < 400; ++i) {
    Problem p;
    if (i % 3 == 1) {  // an offset, tilted camera
      p.camera.R_cam_robot = {0, -1, 0, 0.0998334166, 0, -0.9950041653, 0.9950041653, 0, 0.0998334166};
      p.camera.t_cam_robot = {0.05, -0.02, 0.1};
    }
    const Pose t{2.0 * U(rng), 3.0 + U(rng), 1.5, 0.03 * U(rng), 0.03 * U(rng), 1.57 + 0.3 * U(rng)};
    const std::array<double, 3> l{1.5 * U(rng), 8.0, 1.2 + 0.5 * U(rng)};
    double u = 0, v = 0;
    if (!project_point(p.camera, t, l, u, v)) continue;
    (void)p.add_landmark(1, Box3(std::array<Interval, 3>{Interval(l[0] - 0.001, l[0] + 0.001),
                                                         Interval(l[1] - 0.001, l[1] + 0.001), Interval(l[2])}));
    PoseBox prior;
    prior[pose::kX] = Interval(-4, 4);
    prior[pose::kY] = Interval(0, 8);
    prior[pose::kZ] = Interval(t[2] - 0.01, t[2] + 0.01);
    prior[pose::kRoll] = Interval(t[3] - 0.01, t[3] + 0.01);
    prior[pose::kPitch] = Interval(t[4] - 0.01, t[4] + 0.01);
    prior[pose::kYaw] = Interval(t[5] - 0.3, t[5] + 0.3);
    (void)p.add_robot(1, prior);
    (void)p.robots[0].add_image_point(1, Interval(u - 0.5, u + 0.5), Interval(v - 0.5, v + 0.5));
    ASSERT_TRUE(p.validate().ok());
    RobotModel m;
    build_robot_model(p, 0, m);
    ASSERT_EQ(m.obs.size(), 1u);
    // A box around the truth.
    PoseBox b = prior;
    b[pose::kX] = Interval(t[0] - 0.3, t[0] + 0.3);
    b[pose::kY] = Interval(t[1] - 0.3, t[1] + 0.3);
    Box3 lb = m.obs[0].l_w;
    const PoseBox before = b;
    bool ok = true;
    if (GetParam() != ProjectionContractor::Chain) ok = ctc_projection_polar(b, lb, m.obs[0]);
    if (ok && GetParam() != ProjectionContractor::Polar) ok = ctc_projection_chain(b, lb, m.obs[0], m.rc, m.tc);
    ASSERT_TRUE(ok) << i;
    EXPECT_TRUE(b.contains(t)) << i;
    EXPECT_TRUE(b.is_subset(before));
    if (!(b == before)) ++contracted;
    // The true pose as a point box stays consistent.
    PoseBox pt;
    for (std::size_t k = 0; k < 6; ++k) pt[k] = Interval(t[k]);
    Box3 l2 = m.obs[0].l_w;
    ok = true;
    if (GetParam() != ProjectionContractor::Chain) ok = ctc_projection_polar(pt, l2, m.obs[0]);
    if (ok && GetParam() != ProjectionContractor::Polar) ok = ctc_projection_chain(pt, l2, m.obs[0], m.rc, m.tc);
    EXPECT_TRUE(ok) << i;
    // Yaw off by 0.2 rad (far beyond the pixel bound) is proved empty.
    PoseBox wrong = pt;
    wrong[pose::kYaw] = Interval(t[5] + 0.2);
    Box3 l3 = m.obs[0].l_w;
    ok = true;
    if (GetParam() != ProjectionContractor::Chain) ok = ctc_projection_polar(wrong, l3, m.obs[0]);
    if (ok && GetParam() != ProjectionContractor::Polar) ok = ctc_projection_chain(wrong, l3, m.obs[0], m.rc, m.tc);
    EXPECT_FALSE(ok) << i;
    EXPECT_TRUE(wrong.is_empty());
  }
  EXPECT_GT(contracted, 100);
}

INSTANTIATE_TEST_SUITE_P(Forms, Projection,
                         ::testing::Values(ProjectionContractor::Polar, ProjectionContractor::Chain,
                                           ProjectionContractor::Both));

TEST(ProjectionChain, FrontConstraintRejectsALandmarkBehind) {
  Problem p;
  (void)p.add_landmark(1, Box3(std::array<Interval, 3>{Interval(0.0), Interval(-5.0), Interval(1.5)}));
  PoseBox prior;
  for (std::size_t k = 0; k < 6; ++k) prior[k] = Interval(0.0);
  prior[pose::kZ] = Interval(1.5);
  prior[pose::kYaw] = Interval(1.5707963267948966);  // looking along +y, landmark at -y
  (void)p.add_robot(1, prior);
  (void)p.robots[0].add_image_point(1, Interval(319.5, 320.5), Interval(239.5, 240.5));
  RobotModel m;
  build_robot_model(p, 0, m);
  PoseBox b = prior;
  Box3 l = m.obs[0].l_w;
  EXPECT_FALSE(ctc_projection_chain(b, l, m.obs[0], m.rc, m.tc));
  PoseBox b2 = prior;
  Box3 l2 = m.obs[0].l_w;
  EXPECT_FALSE(ctc_projection_polar(b2, l2, m.obs[0]));
}
// Camera rotations that validate() accepts but that are not exactly orthonormal. The
// model is X_c = Rc X_r + t as given, so the ray and the camera centre need the true
// inverse of Rc, not its transpose.
namespace near_rotation {

/// Draws scaled by BOUNDLOC_PROPERTY_SCALE, 1/20 under ASan, 1/5 on AArch64 (qemu).
long draws(long base) {
  double s = 1.0;
#if defined(__SANITIZE_ADDRESS__)
  s = 0.05;
#elif defined(__aarch64__)
  s = 0.2;
#endif
  if (const char* e = std::getenv("BOUNDLOC_PROPERTY_SCALE"); e != nullptr && std::atof(e) > 0.0) s *= std::atof(e);
  return std::max(1L, static_cast<long>(static_cast<double>(base) * s));
}

using Mat = std::array<double, 9>;

Mat mul(const Mat& a, const Mat& b) {
  Mat c{};
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j)
      for (std::size_t k = 0; k < 3; ++k) c[3 * i + j] += a[3 * i + k] * b[3 * k + j];
  return c;
}

/// Largest |Rc Rc^T - I| entry and |det - 1|, as validate() measures them.
double defect(const Mat& m) {
  double d = 0.0;
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) {
      double dot = 0.0;
      for (std::size_t k = 0; k < 3; ++k) dot += m[3 * i + k] * m[3 * j + k];
      d = std::max(d, std::fabs(dot - (i == j ? 1.0 : 0.0)));
    }
  const double det =
      m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) + m[2] * (m[3] * m[7] - m[4] * m[6]);
  return std::max(d, std::fabs(det - 1.0));
}

enum class Perturb { Exact, RowsScaled, AtTolerance };

/// A camera looking along the robot's x axis (aligned: exactly; else times a rotation of
/// up to 0.4 rad), perturbed as asked; AtTolerance puts the defect in [0.5e-6, 1e-6].
Mat camera_rotation(std::mt19937_64& rng, Perturb p, bool aligned) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const Mat fwd{0, -1, 0, 0, 0, -1, 1, 0, 0};
  const double w = aligned ? 0.0 : 0.4;
  const double a = w * U(rng), b = w * U(rng), c = w * U(rng);
  const Mat rx{1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a)};
  const Mat ry{std::cos(b), 0, std::sin(b), 0, 1, 0, -std::sin(b), 0, std::cos(b)};
  const Mat rz{std::cos(c), -std::sin(c), 0, std::sin(c), std::cos(c), 0, 0, 0, 1};
  Mat r = mul(mul(mul(rz, ry), rx), fwd);
  if (p == Perturb::RowsScaled)
    for (double& v : r) v *= 1.0 + 1e-7;
  if (p == Perturb::AtTolerance) {
    Mat e{};
    for (double& v : e) v = U(rng);
    const double target = 1e-6 * (0.5 + 0.5 * std::fabs(U(rng)));
    double s = 1e-7;
    Mat q = r;
    for (int it = 0; it < 60; ++it) {  // secant-free: rescale, then back off into the tolerance
      for (std::size_t k = 0; k < 9; ++k) q[k] = r[k] + s * e[k];
      const double d = defect(q);
      if (d <= 1e-6 && d >= 0.5 * target) break;
      s *= d > 1e-6 ? 0.9 * 1e-6 / d : target / std::max(d, 1e-12);
    }
    r = q;
  }
  return r;
}

/// The true pixel of landmark l seen from pose t, enclosed by the interval kernel.
void true_pixel(const Camera& cam, const Pose& t, const std::array<double, 3>& l, Interval& u, Interval& v) {
  const Interval cr = cos(Interval(t[3])), sr = sin(Interval(t[3])), cp = cos(Interval(t[4])), sp = sin(Interval(t[4])),
                 cy = cos(Interval(t[5])), sy = sin(Interval(t[5]));
  // R_W_R = Rz Ry Rx (an exact rotation: its transpose is its inverse).
  const Interval R[9] = {cy * cp,
                         cy * sp * sr - sy * cr,
                         cy * sp * cr + sy * sr,
                         sy * cp,
                         sy * sp * sr + cy * cr,
                         sy * sp * cr - cy * sr,
                         -sp,
                         cp * sr,
                         cp * cr};
  const Interval d[3] = {Interval(l[0]) - Interval(t[0]), Interval(l[1]) - Interval(t[1]),
                         Interval(l[2]) - Interval(t[2])};
  Interval xr[3], xc[3];
  for (std::size_t i = 0; i < 3; ++i) xr[i] = R[i] * d[0] + R[3 + i] * d[1] + R[6 + i] * d[2];
  for (std::size_t i = 0; i < 3; ++i)
    xc[i] = Interval(cam.R_cam_robot[3 * i]) * xr[0] + Interval(cam.R_cam_robot[3 * i + 1]) * xr[1] +
            Interval(cam.R_cam_robot[3 * i + 2]) * xr[2] + Interval(cam.t_cam_robot[i]);
  u = Interval(cam.fx) * xc[0] / xc[2] + Interval(cam.cx);
  v = Interval(cam.fy) * xc[1] / xc[2] + Interval(cam.cy);
}

struct Counts {
  long draws = 0, lost_point = 0, lost_box = 0, lost_chain = 0;
};

/// Point pose box and point landmark at the truth, pixels with the truth on a bound
/// (+-0.5 px), roll and pitch prior exactly the truth; also a box around the truth.
/// Every other draw is level with an aligned camera, where the bearing wedge is tight.
Counts run(Perturb p, long n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Counts c;
  for (long i = 0; i < n; ++i) {
    Problem pr;
    const bool aligned = i % 2 == 0;
    pr.camera.R_cam_robot = camera_rotation(rng, p, aligned);
    pr.camera.t_cam_robot = {0.1 * U(rng), 0.1 * U(rng), 0.1 * U(rng)};
    const double tilt = aligned ? 0.0 : 0.3;
    const Pose t{2.0 * U(rng), 3.0 + U(rng), 1.5 + 0.2 * U(rng), tilt * U(rng), tilt * U(rng), 1.57 + 0.4 * U(rng)};
    const std::array<double, 3> l{1.5 * U(rng), 8.0, 1.2 + 0.5 * U(rng)};
    Interval ut, vt;
    true_pixel(pr.camera, t, l, ut, vt);
    if (!(std::isfinite(ut.diam()) && std::isfinite(vt.diam()) && ut.diam() < 1e-6 && vt.diam() < 1e-6)) continue;
    const bool u_low = U(rng) < 0.0, v_low = U(rng) < 0.0;  // which bound the truth is on
    const Interval um = u_low ? Interval(ut.lb(), ut.lb() + 1.0) : Interval(ut.ub() - 1.0, ut.ub());
    const Interval vm = v_low ? Interval(vt.lb(), vt.lb() + 1.0) : Interval(vt.ub() - 1.0, vt.ub());
    (void)pr.add_landmark(1, Box3(std::array<Interval, 3>{Interval(l[0]), Interval(l[1]), Interval(l[2])}));
    PoseBox prior;
    prior[pose::kX] = Interval(-4, 4);
    prior[pose::kY] = Interval(0, 8);
    prior[pose::kZ] = Interval(0, 3);
    prior[pose::kRoll] = Interval(t[3]);
    prior[pose::kPitch] = Interval(t[4]);
    prior[pose::kYaw] = Interval(t[5] - 0.5, t[5] + 0.5);
    (void)pr.add_robot(1, prior);
    (void)pr.robots[0].add_image_point(1, um, vm);
    EXPECT_TRUE(pr.validate().ok()) << "draw " << i << ": defect " << defect(pr.camera.R_cam_robot);
    RobotModel m;
    build_robot_model(pr, 0, m);
    if (m.obs.size() != 1) continue;
    ++c.draws;
    PoseBox pt;
    for (std::size_t k = 0; k < 6; ++k) pt[k] = Interval(t[k]);
    Box3 l1 = m.obs[0].l_w;
    PoseBox pt2 = pt;
    Box3 l2 = m.obs[0].l_w;
    if (!ctc_projection_polar(pt, l1, m.obs[0])) ++c.lost_point;
    if (!ctc_projection_chain(pt2, l2, m.obs[0], m.rc, m.tc)) ++c.lost_chain;
    PoseBox b = prior;
    b[pose::kX] = Interval(t[0] - 0.3, t[0] + 0.3);
    b[pose::kY] = Interval(t[1] - 0.3, t[1] + 0.3);
    b[pose::kZ] = Interval(t[2] - 0.3, t[2] + 0.3);
    Box3 l3 = m.obs[0].l_w;
    for (int rep = 0; rep < 3; ++rep) (void)ctc_projection_polar(b, l3, m.obs[0]);
    if (!b.contains(t)) ++c.lost_box;
  }
  return c;
}

}  // namespace near_rotation

TEST(EncloseInverse, HoldsTheExactInverse) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const near_rotation::Mat a =
        i % 2 == 0 ? near_rotation::camera_rotation(rng, near_rotation::Perturb::AtTolerance, false)
                   : near_rotation::Mat{U(rng), U(rng), U(rng), U(rng), U(rng), U(rng), U(rng), U(rng), U(rng)};
    std::array<Interval, 9> inv;
    if (!enclose_inverse(a, inv)) continue;
    // a * inv contains the identity (it holds a * a^-1 = I exactly).
    for (std::size_t r = 0; r < 3; ++r)
      for (std::size_t c = 0; c < 3; ++c) {
        Interval s(0.0);
        for (std::size_t k = 0; k < 3; ++k) s += Interval(a[3 * r + k]) * inv[3 * k + c];
        ASSERT_TRUE(s.contains(r == c ? 1.0 : 0.0)) << i;
      }
    if (i % 2 == 0) {
      for (const Interval& v : inv) EXPECT_LT(v.diam(), 1e-14) << i;
    }
  }
  std::array<Interval, 9> inv;
  EXPECT_FALSE(enclose_inverse({1, 2, 3, 2, 4, 6, 0, 0, 1}, inv));  // singular
  EXPECT_TRUE(inv[0].is_unbounded());
  EXPECT_FALSE(enclose_inverse({kInf, 0, 0, 0, 1, 0, 0, 0, 1}, inv));
  // A rotation matrix with exact entries: the inverse is its transpose, to a few ulps.
  ASSERT_TRUE(enclose_inverse({0, -1, 0, 0, 0, -1, 1, 0, 0}, inv));
  EXPECT_TRUE(inv[2].contains(1.0) && inv[3].contains(-1.0) && inv[7].contains(-1.0) && inv[0].contains(0.0));
}

TEST(ProjectionPolar, NearOrthonormalRotationsKeepTruthsOnPixelBounds) {
  using namespace near_rotation;
  const long n = draws(20000);
  const Counts exact = run(Perturb::Exact, n, 21), scaled = run(Perturb::RowsScaled, n, 22),
               tol = run(Perturb::AtTolerance, n, 23);
  std::printf("polar, truth on pixel bounds, %ld draws each: lost point box / box / chain point box\n", n);
  std::printf("  exact rotation        %ld / %ld / %ld of %ld\n", exact.lost_point, exact.lost_box, exact.lost_chain,
              exact.draws);
  std::printf("  rows scaled 1+1e-7    %ld / %ld / %ld of %ld\n", scaled.lost_point, scaled.lost_box, scaled.lost_chain,
              scaled.draws);
  std::printf("  defect 0.5e-6..1e-6   %ld / %ld / %ld of %ld\n", tol.lost_point, tol.lost_box, tol.lost_chain,
              tol.draws);
  for (const Counts* k : {&exact, &scaled, &tol}) {
    EXPECT_GT(k->draws, n * 9 / 10);
    EXPECT_EQ(k->lost_point, 0);
    EXPECT_EQ(k->lost_box, 0);
    EXPECT_EQ(k->lost_chain, 0);
  }
}

}  // namespace
}  // namespace boundloc
