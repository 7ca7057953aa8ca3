// SPDX-License-Identifier: Apache-2.0
#include "boundloc/estimate.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "boundloc/interval_elem.hpp"

namespace boundloc {

namespace {

using Mat3 = std::array<std::array<double, 3>, 3>;

/// Relative decrease of the cost below which the refinement stops.
constexpr double kConvergedCost = 1e-12;

double half_width(const Interval& a) noexcept { return std::max(0.5 * (a.ub() - a.lb()), 1e-6); }

/// The measurements of robot r as centres and half-widths, looked up once per refinement.
struct Terms {
  std::size_t n_obs = 0;
  std::array<std::array<double, 3>, kMaxObservationsPerRobot> l_w{};  ///< landmark box centre in W
  std::array<double, kMaxObservationsPerRobot> u_mid{}, u_hw{}, v_mid{}, v_hw{};
  std::size_t n_ranges = 0;                             ///< the base range first (when measured), then the links
  std::array<std::array<double, 3>, kMaxRobots> q_w{};  ///< the other antenna in W
  std::array<double, kMaxRobots> d_mid{}, d_hw{};
  Pose prior_mid{}, prior_hw{};
  bool yaw_prior = false;  ///< false for a yaw prior of (nearly) the whole circle
};

Terms terms_of(const Problem& pb, std::size_t r, const std::array<Pose, kMaxRobots>& others) noexcept {
  const RobotInput& ro = pb.robots[r];
  Terms t;
  for (std::size_t o = 0; o < ro.image_points.size() && o < kMaxObservationsPerRobot; ++o) {
    const ImagePoint& ip = ro.image_points[o];
    const std::optional<std::size_t> li = pb.find_landmark(ip.landmark_id);
    if (!li) continue;
    const Box3& l = pb.landmarks[*li].p_w;
    t.l_w[t.n_obs] = {l[0].mid(), l[1].mid(), l[2].mid()};
    t.u_mid[t.n_obs] = ip.u_px.mid();
    t.u_hw[t.n_obs] = half_width(ip.u_px);
    t.v_mid[t.n_obs] = ip.v_px.mid();
    t.v_hw[t.n_obs] = half_width(ip.v_px);
    ++t.n_obs;
  }
  if (ro.has_range_to_base) {
    t.q_w[0] = {pb.base_p_w[0].mid(), pb.base_p_w[1].mid(), pb.base_p_w[2].mid()};
    t.d_mid[0] = ro.range_to_base_m.mid();
    t.d_hw[0] = half_width(ro.range_to_base_m);
    t.n_ranges = 1;
  }
  for (std::size_t i = 0; i < pb.inter_ranges.size() && i < kMaxInterRanges && t.n_ranges < kMaxRobots; ++i) {
    const InterRange& ir = pb.inter_ranges[i];
    std::optional<std::size_t> other;
    if (ir.a == ro.id) other = pb.find_robot(ir.b);
    else if (ir.b == ro.id) other = pb.find_robot(ir.a);
    if (!other) continue;
    const Pose& q = others[*other];
    t.q_w[t.n_ranges] = {q[0], q[1], q[2]};
    t.d_mid[t.n_ranges] = ir.range_m.mid();
    t.d_hw[t.n_ranges] = half_width(ir.range_m);
    ++t.n_ranges;
  }
  for (std::size_t k = 0; k < 6; ++k) {
    t.prior_mid[k] = ro.prior[k].mid();
    t.prior_hw[k] = half_width(ro.prior[k]);
  }
  t.yaw_prior = t.prior_hw[pose::kYaw] < kHalfPi.lb();
  return t;
}

/// a * b^T for row-major 3x3 matrices.
Mat3 mul_transposed(const std::array<double, 9>& a, const Mat3& b) noexcept {
  Mat3 m{};
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) m[i][j] = a[3 * i] * b[j][0] + a[3 * i + 1] * b[j][1] + a[3 * i + 2] * b[j][2];
  return m;
}

/// Residuals at p (rows of res) and, when kJac, their Jacobian. With R = R_w_r(p) and
/// d = l_w - p_w, the camera point is X_c = C R^T d + t (C = R_cam_robot), so
/// dX_c/dp_w = -C R^T and dX_c/d(angle) = C (dR/d angle)^T d; u = fx X/Z + cx gives
/// du = fx (dX - (X / Z) dZ) / Z, likewise v.
template <bool kJac>
std::size_t evaluate(const Camera& cam, const Terms& t, const Pose& p, PoseResiduals& res, PoseJacobian& jac) noexcept {
  const double cr = std::cos(p[pose::kRoll]), sr = std::sin(p[pose::kRoll]);
  const double cp = std::cos(p[pose::kPitch]), sp = std::sin(p[pose::kPitch]);
  const double cy = std::cos(p[pose::kYaw]), sy = std::sin(p[pose::kYaw]);
  // R = Rz(yaw) Ry(pitch) Rx(roll), as rotation_w_r(), and its derivatives by roll, pitch, yaw.
  const Mat3 rot{{{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr},
                  {sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr},
                  {-sp, cp * sr, cp * cr}}};
  const Mat3 a = mul_transposed(cam.R_cam_robot, rot);  // X_c = a d + t
  std::array<Mat3, 3> b{};                              // dX_c / d(roll, pitch, yaw) = b[k] d
  if constexpr (kJac) {
    const Mat3 d_roll{{{0.0, cy * sp * cr + sy * sr, -cy * sp * sr + sy * cr},
                       {0.0, sy * sp * cr - cy * sr, -sy * sp * sr - cy * cr},
                       {0.0, cp * cr, -cp * sr}}};
    const Mat3 d_pitch{
        {{-cy * sp, cy * cp * sr, cy * cp * cr}, {-sy * sp, sy * cp * sr, sy * cp * cr}, {-cp, -sp * sr, -sp * cr}}};
    const Mat3 d_yaw{{{-sy * cp, -sy * sp * sr - cy * cr, -sy * sp * cr + cy * sr},
                      {cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr},
                      {0.0, 0.0, 0.0}}};
    b = {mul_transposed(cam.R_cam_robot, d_roll), mul_transposed(cam.R_cam_robot, d_pitch),
         mul_transposed(cam.R_cam_robot, d_yaw)};
  }
  std::size_t n = 0;
  for (std::size_t o = 0; o < t.n_obs; ++o) {
    const double d[3] = {t.l_w[o][0] - p[0], t.l_w[o][1] - p[1], t.l_w[o][2] - p[2]};
    double xc[3];
    for (std::size_t i = 0; i < 3; ++i) xc[i] = a[i][0] * d[0] + a[i][1] * d[1] + a[i][2] * d[2] + cam.t_cam_robot[i];
    if (!(xc[2] > 0.0)) {  // behind the camera: a large, finite residual
      res[n] = (t.u_mid[o] + 1e3 * t.u_hw[o] - t.u_mid[o]) / t.u_hw[o];
      res[n + 1] = 0.0;
      if constexpr (kJac) jac[n] = jac[n + 1] = {};
      n += 2;
      continue;
    }
    const double u = cam.fx * xc[0] / xc[2] + cam.cx, v = cam.fy * xc[1] / xc[2] + cam.cy;
    res[n] = (u - t.u_mid[o]) / t.u_hw[o];
    res[n + 1] = (v - t.v_mid[o]) / t.v_hw[o];
    if constexpr (kJac) {
      const double x_z = xc[0] / xc[2], y_z = xc[1] / xc[2];
      const double su = cam.fx / (xc[2] * t.u_hw[o]), sv = cam.fy / (xc[2] * t.v_hw[o]);
      for (std::size_t j = 0; j < 6; ++j) {
        double dx[3];
        for (std::size_t i = 0; i < 3; ++i)
          dx[i] = j < 3 ? -a[i][j] : b[j - 3][i][0] * d[0] + b[j - 3][i][1] * d[1] + b[j - 3][i][2] * d[2];
        jac[n][j] = su * (dx[0] - x_z * dx[2]);
        jac[n + 1][j] = sv * (dx[1] - y_z * dx[2]);
      }
    }
    n += 2;
  }
  for (std::size_t k = 0; k < t.n_ranges; ++k) {
    const double e[3] = {p[0] - t.q_w[k][0], p[1] - t.q_w[k][1], p[2] - t.q_w[k][2]};
    const double norm = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    res[n] = (norm - t.d_mid[k]) / t.d_hw[k];
    if constexpr (kJac) {
      jac[n] = {};
      if (norm > 0.0)  // at the other antenna the range has no derivative: zero, a subgradient
        for (std::size_t i = 0; i < 3; ++i) jac[n][i] = e[i] / (norm * t.d_hw[k]);
    }
    ++n;
  }
  for (std::size_t k = 0; k < 6; ++k) {
    // Yaw is periodic: the prior pulls along the shorter way round the circle.
    if (k < pose::kYaw) res[n] = (p[k] - t.prior_mid[k]) / t.prior_hw[k];
    else res[n] = t.yaw_prior ? std::remainder(p[k] - t.prior_mid[k], kTwoPi.lb()) / t.prior_hw[k] : 0.0;
    if constexpr (kJac) {
      jac[n] = {};
      if (k < pose::kYaw || t.yaw_prior) jac[n][k] = 1.0 / t.prior_hw[k];
    }
    ++n;
  }
  return n;
}

double cost(const PoseResiduals& res, std::size_t n) noexcept {
  double c = 0.0;
  for (std::size_t i = 0; i < n; ++i) c += res[i] * res[i];
  return c;
}

void clamp_to(const PoseBox& hull, Pose& p) noexcept {
  if (hull.is_empty()) return;
  for (std::size_t k = 0; k < 6; ++k) p[k] = std::clamp(p[k], hull[k].lb(), hull[k].ub());
}

}  // namespace

std::size_t pose_residuals(const Problem& pb, std::size_t r, const std::array<Pose, kMaxRobots>& others,
                           const Pose& pose, PoseResiduals& res, PoseJacobian& jac) noexcept {
  if (r >= pb.robots.size()) return 0;
  return evaluate<true>(pb.camera, terms_of(pb, r, others), pose, res, jac);
}

bool refine_pose(const Problem& pb, std::size_t r, const std::array<Pose, kMaxRobots>& others, const PoseBox& hull,
                 Pose& pose) noexcept {
  if (r >= pb.robots.size() || hull.is_empty()) return false;
  const Terms t = terms_of(pb, r, others);
  PoseResiduals r0{}, r1{};
  PoseJacobian jac{};
  std::size_t n = evaluate<true>(pb.camera, t, pose, r0, jac);
  double c0 = cost(r0, n);
  double lambda = 1e-3;
  bool moved = false;
  for (int it = 0; it < kMaxLmIterations; ++it) {
    if (it > 0) (void)evaluate<true>(pb.camera, t, pose, r0, jac);  // r0 unchanged; the Jacobian at pose
    Eigen::Matrix<double, 6, 6> jtj = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> jtr = Eigen::Matrix<double, 6, 1>::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      const std::array<double, 6>& row = jac[i];
      for (Eigen::Index a = 0; a < 6; ++a) {
        const double ja = row[static_cast<std::size_t>(a)];
        if (ja == 0.0) continue;
        jtr(a) += ja * r0[i];
        for (Eigen::Index b = a; b < 6; ++b) jtj(a, b) += ja * row[static_cast<std::size_t>(b)];
      }
    }
    for (Eigen::Index a = 0; a < 6; ++a)
      for (Eigen::Index b = 0; b < a; ++b) jtj(a, b) = jtj(b, a);
    bool improved = false;
    for (int tries = 0; tries < 8 && !improved; ++tries) {
      Eigen::Matrix<double, 6, 6> A = jtj;
      for (Eigen::Index k = 0; k < 6; ++k) A(k, k) += lambda * std::max(jtj(k, k), 1e-12);
      const Eigen::Matrix<double, 6, 1> delta = A.ldlt().solve(-jtr);
      // Converged: the model's decrease, 2 delta.J^T r + delta.J^T J delta, is below the cost's
      // rounding (larger lambdas only shorten the step), so no try could gain but by noise.
      if (tries == 0 && -(2.0 * delta.dot(jtr) + delta.dot(jtj * delta)) <= kConvergedCost * c0) break;
      Pose q = pose;
      for (std::size_t k = 0; k < 6; ++k) q[k] += delta(static_cast<Eigen::Index>(k));
      clamp_to(hull, q);
      const std::size_t n1 = evaluate<false>(pb.camera, t, q, r1, jac);
      const double c1 = cost(r1, n1);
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

}  // namespace boundloc
