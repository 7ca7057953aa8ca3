// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "boundloc/estimate.hpp"
#include "boundloc/interval_elem.hpp"
#include "boundloc/solver.hpp"
#include "property/solver/scenario.hpp"
#include "support/alloc_guard.hpp"

namespace boundloc {
namespace {

TEST(RefinePose, ConvergesToTheTruthWithExactMeasurements) {
  test::ScenarioGen gen(21);
  Problem p;
  test::Truth t;
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(gen.make(test::Scenario::OneRobot, test::ErrorMode::Zero, 0.03, p, t));
    PoseBox hull = p.robots[0].prior;
    hull[pose::kX] = Interval(t.pose[0][0] - 0.2, t.pose[0][0] + 0.2);
    hull[pose::kY] = Interval(t.pose[0][1] - 0.2, t.pose[0][1] + 0.2);
    hull[pose::kYaw] = Interval(t.pose[0][5] - 0.05, t.pose[0][5] + 0.05);
    Pose start = t.pose[0];
    start[0] += 0.15;
    start[1] -= 0.1;
    start[5] += 0.04;
    std::array<Pose, kMaxRobots> others{};
    ASSERT_TRUE(refine_pose(p, 0, others, hull, start));
    EXPECT_NEAR(start[0], t.pose[0][0], 2e-3) << i;
    EXPECT_NEAR(start[1], t.pose[0][1], 2e-3) << i;
    EXPECT_NEAR(start[5], t.pose[0][5], 1e-3) << i;
    EXPECT_TRUE(hull.contains(start));
  }
}

TEST(RefinePose, StaysInsideTheHull) {
  test::ScenarioGen gen(22);
  Problem p;
  test::Truth t;
  ASSERT_TRUE(gen.make(test::Scenario::OneRobot, test::ErrorMode::Zero, 0.03, p, t));
  PoseBox hull = p.robots[0].prior;
  hull[pose::kX] = Interval(t.pose[0][0] + 0.1, t.pose[0][0] + 0.2);  // truth outside on purpose
  Pose start = t.pose[0];
  start[0] += 0.15;
  std::array<Pose, kMaxRobots> others{};
  refine_pose(p, 0, others, hull, start);
  EXPECT_TRUE(hull.contains(start));
}

TEST(RefinePose, YawPriorIsMetOnTheCircle) {
  // Heading near pi; the prior stated in the other representation than the hull
  // ([-3.48, -2.68] and the hull round +3.1), or as the whole circle: the prior's
  // pseudo-measurement must pull towards the truth modulo 2 pi, not 2 pi away.
  const Interval priors[3] = {Interval(-3.48, -2.68), Interval(2.8 + 6.283185307179586, 3.6 + 6.283185307179586),
                              Interval(-3.1416, 3.1416)};
  for (int k = 0; k < 3; ++k) {
    test::ScenarioGen gen(23);
    gen.quarter_turns = 1;
    gen.truth_yaw = 3.1;
    gen.yaw_prior = priors[k];
    Problem p;
    test::Truth t;
    ASSERT_TRUE(gen.make(test::Scenario::OneRobot, test::ErrorMode::Zero, 0.03, p, t));
    PoseBox hull = p.robots[0].prior;
    hull[pose::kX] = Interval(t.pose[0][0] - 0.2, t.pose[0][0] + 0.2);
    hull[pose::kY] = Interval(t.pose[0][1] - 0.2, t.pose[0][1] + 0.2);
    hull[pose::kYaw] = Interval(3.05, 3.15);
    Pose start = t.pose[0];
    start[0] += 0.1;
    start[5] = 3.12;
    std::array<Pose, kMaxRobots> others{};
    ASSERT_TRUE(refine_pose(p, 0, others, hull, start)) << k;
    EXPECT_NEAR(start[5], 3.1, 1e-3) << k;
    EXPECT_NEAR(start[0], t.pose[0][0], 2e-3) << k;
  }
}

}  // namespace
}  // namespace boundloc

// The analytic Jacobian of pose_residuals() against central differences, and refine_pose()
// against the forward-difference implementation it replaced (issue 15), kept here as the reference.
namespace boundloc::lm_jacobian_test {
namespace {

constexpr std::size_t kRefResiduals = 2 * kMaxObservationsPerRobot + 1 + kMaxRobots + 6;
using RefResiduals = std::array<double, kRefResiduals>;

double ref_half_width(const Interval& a) { return std::max(0.5 * (a.ub() - a.lb()), 1e-6); }

std::size_t ref_residuals(const Problem& pb, std::size_t r, const std::array<Pose, kMaxRobots>& others, const Pose& p,
                          RefResiduals& res) {
  const RobotInput& ro = pb.robots[r];
  std::size_t n = 0;
  for (std::size_t o = 0; o < ro.image_points.size() && o < kMaxObservationsPerRobot; ++o) {
    const ImagePoint& ip = ro.image_points[o];
    const std::optional<std::size_t> li = pb.find_landmark(ip.landmark_id);
    if (!li) continue;
    const Box3& l = pb.landmarks[*li].p_w;
    double u = 0.0, v = 0.0;
    if (!project_point(pb.camera, p, {l[0].mid(), l[1].mid(), l[2].mid()}, u, v)) {
      u = ip.u_px.mid() + 1e3 * ref_half_width(ip.u_px);
      v = ip.v_px.mid();
    }
    res[n++] = (u - ip.u_px.mid()) / ref_half_width(ip.u_px);
    res[n++] = (v - ip.v_px.mid()) / ref_half_width(ip.v_px);
  }
  auto range_res = [&](const double q[3], const Interval& d) {
    const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
    res[n++] = (std::sqrt(dx * dx + dy * dy + dz * dz) - d.mid()) / ref_half_width(d);
  };
  if (ro.has_range_to_base) {
    const double q[3] = {pb.base_p_w[0].mid(), pb.base_p_w[1].mid(), pb.base_p_w[2].mid()};
    range_res(q, ro.range_to_base_m);
  }
  for (std::size_t i = 0; i < pb.inter_ranges.size() && i < kMaxInterRanges; ++i) {
    const InterRange& ir = pb.inter_ranges[i];
    std::optional<std::size_t> other;
    if (ir.a == ro.id) other = pb.find_robot(ir.b);
    else if (ir.b == ro.id) other = pb.find_robot(ir.a);
    if (!other || n >= kRefResiduals - 6) continue;
    const Pose& q = others[*other];
    const double qp[3] = {q[0], q[1], q[2]};
    range_res(qp, ir.range_m);
  }
  for (std::size_t k = 0; k < pose::kYaw; ++k) res[n++] = (p[k] - ro.prior[k].mid()) / ref_half_width(ro.prior[k]);
  const Interval& yaw = ro.prior[pose::kYaw];
  const double hw = ref_half_width(yaw);
  res[n++] = hw < kHalfPi.lb() ? std::remainder(p[pose::kYaw] - yaw.mid(), kTwoPi.lb()) / hw : 0.0;
  return n;
}

double ref_cost(const RefResiduals& res, std::size_t n) {
  double c = 0.0;
  for (std::size_t i = 0; i < n; ++i) c += res[i] * res[i];
  return c;
}

/// refine_pose() as it was before the analytic Jacobian (forward differences).
bool ref_refine_pose(const Problem& pb, std::size_t r, const std::array<Pose, kMaxRobots>& others, const PoseBox& hull,
                     Pose& pose) {
  if (r >= pb.robots.size() || hull.is_empty()) return false;
  RefResiduals r0{}, r1{};
  std::size_t n = ref_residuals(pb, r, others, pose, r0);
  double c0 = ref_cost(r0, n);
  double lambda = 1e-3;
  bool moved = false;
  for (int it = 0; it < kMaxLmIterations; ++it) {
    Eigen::Matrix<double, 6, 6> jtj = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> jtr = Eigen::Matrix<double, 6, 1>::Zero();
    std::array<RefResiduals, 6> jac{};
    for (std::size_t j = 0; j < 6; ++j) {
      Pose q = pose;
      const double h = 1e-6 * std::max(1.0, std::fabs(q[j]));
      q[j] += h;
      ref_residuals(pb, r, others, q, r1);
      for (std::size_t i = 0; i < n; ++i) jac[j][i] = (r1[i] - r0[i]) / h;
    }
    for (std::size_t a = 0; a < 6; ++a) {
      for (std::size_t i = 0; i < n; ++i) jtr(static_cast<Eigen::Index>(a)) += jac[a][i] * r0[i];
      for (std::size_t b = 0; b < 6; ++b) {
        double s = 0.0;
        for (std::size_t i = 0; i < n; ++i) s += jac[a][i] * jac[b][i];
        jtj(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = s;
      }
    }
    bool improved = false;
    for (int tries = 0; tries < 8 && !improved; ++tries) {
      Eigen::Matrix<double, 6, 6> A = jtj;
      for (Eigen::Index k = 0; k < 6; ++k) A(k, k) += lambda * std::max(jtj(k, k), 1e-12);
      const Eigen::Matrix<double, 6, 1> delta = A.ldlt().solve(-jtr);
      Pose q = pose;
      for (std::size_t k = 0; k < 6; ++k) q[k] += delta(static_cast<Eigen::Index>(k));
      for (std::size_t k = 0; k < 6; ++k) q[k] = std::clamp(q[k], hull[k].lb(), hull[k].ub());
      const std::size_t n1 = ref_residuals(pb, r, others, q, r1);
      const double c1 = ref_cost(r1, n1);
      if (std::isfinite(c1) && c1 < c0) {
        improved = true;
        moved = true;
        const double step = delta.norm();
        pose = q;
        r0 = r1;
        n = n1;
        c0 = c1;
        lambda = std::max(lambda / 3.0, 1e-9);
        if (step < 1e-9) return true;
      } else {
        lambda *= 4.0;
      }
    }
    if (!improved) break;
  }
  return moved || c0 == 0.0;
}

/// A camera turned at random about the forward-looking one, off-centre, fx != fy, with a
/// lever arm: every term of the extrinsics and intrinsics non-trivial.
Camera random_camera(test::ScenarioGen& gen) {
  Camera c;
  const std::array<double, 9> turn = rotation_w_r(gen.uni(-0.1, 0.1), gen.uni(-0.1, 0.1), gen.uni(-0.1, 0.1));
  std::array<double, 9> rot{};
  const Camera forward;
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j)
      for (std::size_t k = 0; k < 3; ++k) rot[3 * i + j] += forward.R_cam_robot[3 * i + k] * turn[3 * k + j];
  c.mount(rot, {gen.uni(-0.1, 0.1), gen.uni(-0.1, 0.1), gen.uni(-0.1, 0.1)});
  c.fx = gen.uni(400.0, 700.0);
  c.fy = c.fx * gen.uni(0.95, 1.05);
  c.cx = gen.uni(300.0, 340.0);
  c.cy = gen.uni(220.0, 260.0);
  return c;
}

/// A random problem (scenario i % 4) and the teammates' positions as refine_pose() sees them.
struct Case {
  Problem p;
  test::Truth t;
  std::array<Pose, kMaxRobots> others{};  ///< the truth moved by up to 10 cm
};

/// Problem i: every third one with a random camera, every fourth near the yaw wrap (headings
/// round +-pi, the prior stated in either representation), every fifth with errors on the bounds.
bool random_case(test::ScenarioGen& gen, int i, Case& c) {
  gen.camera = i % 3 == 1 ? random_camera(gen) : Camera{};
  gen.quarter_turns = i % 4 == 3 ? 1 : 0;
  gen.yaw_prior_turns = i % 8 == 7 ? 1 : 0;
  const auto mode = i % 5 == 4 ? test::ErrorMode::OnBounds : test::ErrorMode::Inside;
  if (!gen.make(static_cast<test::Scenario>(i % 4), mode, 0.03, c.p, c.t)) return false;
  c.others = c.t.pose;
  for (std::size_t r = 0; r < c.t.n; ++r)
    for (std::size_t k = 0; k < 3; ++k) c.others[r][k] += gen.uni(-0.1, 0.1);
  return true;
}

int problems(int n) { return test::kSlowBuild ? n / 5 : n; }

TEST(PoseResiduals, AnalyticJacobianMatchesCentralDifferences) {
  test::ScenarioGen gen(151);
  const int n_problems = problems(400);
  std::size_t rows = 0, skipped = 0, wrap_poses = 0;
  for (int i = 0; i < n_problems; ++i) {
    static Case c;
    ASSERT_TRUE(random_case(gen, i, c)) << i;
    for (std::size_t r = 0; r < c.t.n; ++r) {
      Pose x = c.t.pose[r];  // a pose anywhere the solver's hull might put a centre
      x[0] += gen.uni(-0.5, 0.5);
      x[1] += gen.uni(-0.5, 0.5);
      x[2] += gen.uni(-0.02, 0.02);
      x[3] += gen.uni(-0.02, 0.02);
      x[4] += gen.uni(-0.02, 0.02);
      x[5] += gen.uni(-0.3, 0.3);
      if (std::fabs(std::fabs(x[5]) - 3.141592653589793) < 0.35) ++wrap_poses;
      PoseResiduals res{};
      PoseJacobian jac{};
      const std::size_t n = pose_residuals(c.p, r, c.others, x, res, jac);
      ASSERT_EQ(n, 2 * c.p.robots[r].image_points.size() + 1 + (c.t.n - 1) + 6) << i;
      for (std::size_t j = 0; j < 6; ++j) {
        const double h = 1e-6 * std::max(1.0, std::fabs(x[j]));
        Pose lo = x, hi = x;
        lo[j] -= h;
        hi[j] += h;
        PoseResiduals r_lo{}, r_hi{};
        PoseJacobian unused{};
        ASSERT_EQ(pose_residuals(c.p, r, c.others, lo, r_lo, unused), n);
        ASSERT_EQ(pose_residuals(c.p, r, c.others, hi, r_hi, unused), n);
        for (std::size_t k = 0; k < n; ++k) {
          // A point crossing behind the camera between the two samples has no derivative.
          if ((std::fabs(r_lo[k] - 1e3) < 1e-6) != (std::fabs(r_hi[k] - 1e3) < 1e-6)) {
            ++skipped;
            continue;
          }
          const double numeric = (r_hi[k] - r_lo[k]) / (2.0 * h);
          const double scale = std::max({1.0, std::fabs(numeric), std::fabs(res[k])});
          ASSERT_NEAR(jac[k][j], numeric, 2e-5 * scale)
              << "problem " << i << " robot " << r << " row " << k << " column " << j;
          ++rows;
        }
      }
    }
  }
  std::printf(
      "[ checked ] %d problems, %zu Jacobian entries (%zu at a camera crossing skipped), %zu poses near "
      "the yaw wrap\n",
      n_problems, rows, skipped, wrap_poses);
  EXPECT_GT(wrap_poses, static_cast<std::size_t>(n_problems / 10));
}

TEST(PoseResiduals, BehindTheCameraAndAWholeCircleYawPriorHaveZeroDerivatives) {
  test::ScenarioGen gen(152);
  gen.yaw_prior = Interval(-3.2, 3.2);
  Problem p;
  test::Truth t;
  ASSERT_TRUE(gen.make(test::Scenario::OneRobot, test::ErrorMode::Inside, 0.03, p, t));
  Pose x = t.pose[0];
  x[pose::kYaw] += 3.141592653589793;  // facing away from the wall
  PoseResiduals res{};
  PoseJacobian jac{};
  const std::array<Pose, kMaxRobots> others{};
  const std::size_t n = pose_residuals(p, 0, others, x, res, jac);
  ASSERT_EQ(n, 2u * 3u + 1u + 6u);
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_NEAR(res[k], k % 2 == 0 ? 1e3 : 0.0, 1e-9) << k;
    for (std::size_t j = 0; j < 6; ++j) EXPECT_EQ(jac[k][j], 0.0) << k << " " << j;
  }
  EXPECT_EQ(res[n - 1], 0.0);
  for (std::size_t j = 0; j < 6; ++j) EXPECT_EQ(jac[n - 1][j], 0.0) << j;
}

TEST(RefinePose, MakesNoHeapAllocation) {
  test::ScenarioGen gen(154);
  static Case c;
  ASSERT_TRUE(random_case(gen, 2, c));  // two robots, one of them seeing one landmark
  PoseBox hull = c.p.robots[0].prior;
  hull[pose::kX] = Interval(c.t.pose[0][0] - 0.2, c.t.pose[0][0] + 0.2);
  hull[pose::kY] = Interval(c.t.pose[0][1] - 0.2, c.t.pose[0][1] + 0.2);
  Pose x = c.t.pose[0];
  x[0] += 0.1;
  static PoseResiduals res;
  static PoseJacobian jac;
  const test::AllocGuard guard;
  const bool ok = refine_pose(c.p, 0, c.others, hull, x);
  const std::size_t n = pose_residuals(c.p, 1, c.others, x, res, jac);
  EXPECT_EQ(guard.count(), 0u);
  EXPECT_TRUE(ok);
  EXPECT_EQ(n, 2u * 1u + 2u + 6u);
}

/// Largest difference between two poses, yaw modulo 2 pi.
double pose_distance(const Pose& a, const Pose& b) {
  double d = 0.0;
  for (std::size_t k = 0; k < pose::kYaw; ++k) d = std::max(d, std::fabs(a[k] - b[k]));
  return std::max(d, std::fabs(std::remainder(a[pose::kYaw] - b[pose::kYaw], 6.283185307179586)));
}

TEST(RefinePose, MatchesTheForwardDifferenceReferenceOnTheBenchScenarios) {
  // The solver's refined estimates (hull centres, then Gauss-Seidel sweeps as Solver::finish())
  // on the first problems of bench_solver's seeded sets, against the reference refinement.
  static SolverWorkspace<kMaxRobots> ws;
  static Result res;
  double worst = 0.0;
  int n_robots = 0;
  for (int sc = 0; sc < 4; ++sc) {
    test::ScenarioGen gen(2024u + static_cast<unsigned>(sc));
    for (int i = 0; i < problems(16); ++i) {
      Problem p;
      test::Truth t;
      ASSERT_TRUE(gen.make(static_cast<test::Scenario>(sc), test::ErrorMode::Inside, 0.03, p, t));
      p.solver.epsilon_yaw_rad = 0.015;
      Solver s;
      if (s.solve(p, ws.view(), nullptr, res) == SolveStatus::Infeasible) continue;
      std::array<Pose, kMaxRobots> ref{};
      for (std::size_t r = 0; r < t.n; ++r) ref[r] = res.robots[r].center;
      const int sweeps = p.inter_ranges.size() > 0 ? 2 : 1;
      for (int sweep = 0; sweep < sweeps; ++sweep)
        for (std::size_t r = 0; r < t.n; ++r) {
          Pose q = ref[r];
          EXPECT_EQ(ref_refine_pose(p, r, ref, res.robots[r].hull, q), res.robots[r].refined_valid) << sc << " " << i;
          ref[r] = q;
        }
      for (std::size_t r = 0; r < t.n; ++r) {
        const double d = pose_distance(res.robots[r].refined, ref[r]);
        worst = std::max(worst, d);
        EXPECT_LT(d, 1e-4) << "scenario " << sc << " problem " << i << " robot " << r;
        EXPECT_TRUE(res.robots[r].hull.contains(res.robots[r].refined)) << sc << " " << i << " " << r;
        ++n_robots;
      }
    }
  }
  std::printf("[ checked ] %d robots of the bench scenarios, largest difference %.3g (m or rad)\n", n_robots, worst);
}

TEST(RefinePose, MatchesTheReferenceAndStaysInsideTheHullOnRandomProblems) {
  test::ScenarioGen gen(153);
  const int n_problems = problems(1000);
  double worst = 0.0, worst_cost = -1.0;
  int n_refined = 0, n_lower = 0;
  for (int i = 0; i < n_problems; ++i) {
    static Case c;
    ASSERT_TRUE(random_case(gen, i, c)) << i;
    for (std::size_t r = 0; r < c.t.n; ++r) {
      // A hull round the truth, sometimes missing it (a violated bound), a start inside it. The
      // two refinements stop in flat valleys (a blind robot's ring) a few 1e-5 apart, the new
      // one more often lower (its Jacobian has no forward-difference error).
      PoseBox hull = c.p.robots[r].prior;
      const double miss = i % 7 == 6 ? 0.3 : 0.0;
      const double wx = gen.uni(0.02, 0.5), wy = gen.uni(0.02, 0.5), wyaw = gen.uni(0.01, 0.2);
      hull[pose::kX] = Interval(c.t.pose[r][0] + miss - wx, c.t.pose[r][0] + miss + wx);
      hull[pose::kY] = Interval(c.t.pose[r][1] - wy, c.t.pose[r][1] + wy);
      hull[pose::kYaw] = Interval(c.t.pose[r][5] - wyaw, c.t.pose[r][5] + wyaw);
      Pose start{};
      for (std::size_t k = 0; k < 6; ++k) start[k] = hull[k].lb() + gen.uni(0.0, 1.0) * hull[k].diam();
      Pose mine = start, ref = start;
      const bool ok = refine_pose(c.p, r, c.others, hull, mine);
      EXPECT_EQ(ok, ref_refine_pose(c.p, r, c.others, hull, ref)) << i << " " << r;
      EXPECT_TRUE(hull.contains(mine)) << "problem " << i << " robot " << r;
      const double d = pose_distance(mine, ref);
      worst = std::max(worst, d);
      EXPECT_LT(d, 1e-4) << "problem " << i << " robot " << r;
      {
        RefResiduals a{}, b{};
        const double ca = ref_cost(a, ref_residuals(c.p, r, c.others, mine, a));
        const double cb = ref_cost(b, ref_residuals(c.p, r, c.others, ref, b));
        worst_cost = std::max(worst_cost, (ca - cb) / std::max(cb, 1e-12));
        if (ca < cb) ++n_lower;
        EXPECT_LE(ca, cb * (1.0 + 1e-4)) << "problem " << i << " robot " << r;
      }
      ++n_refined;
    }
  }
  std::printf(
      "[ checked ] %d refinements: largest difference to the reference %.3g (m or rad), cost at most %.3g "
      "above it (relative), lower in %d\n",
      n_refined, worst, worst_cost, n_lower);
}

}  // namespace
}  // namespace boundloc::lm_jacobian_test
