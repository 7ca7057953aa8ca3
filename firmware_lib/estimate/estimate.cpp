// SPDX-License-Identifier: Apache-2.0
#include "boundloc/estimate.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>

#include "boundloc/interval_elem.hpp"

namespace boundloc {

namespace {

constexpr std::size_t kMaxResiduals = 2 * kMaxObservationsPerRobot + 1 + kMaxRobots + 6;
using Residuals = std::array<double, kMaxResiduals>;

double half_width(const Interval& a) noexcept { return std::max(0.5 * (a.ub() - a.lb()), 1e-6); }

/// Weighted residuals of robot r at pose p; returns their count.
std::size_t residuals(const Problem& pb, std::size_t r, const std::array<Pose, kMaxRobots>& others, const Pose& p,
                      Residuals& res) noexcept {
  const RobotInput& ro = pb.robots[r];
  std::size_t n = 0;
  for (std::size_t o = 0; o < ro.image_points.size() && o < kMaxObservationsPerRobot; ++o) {
    const ImagePoint& ip = ro.image_points[o];
    const std::optional<std::size_t> li = pb.find_landmark(ip.landmark_id);
    if (!li) continue;
    const Box3& l = pb.landmarks[*li].p_w;
    double u = 0.0, v = 0.0;
    if (!project_point(pb.camera, p, {l[0].mid(), l[1].mid(), l[2].mid()}, u, v)) {
      u = ip.u_px.mid() + 1e3 * half_width(ip.u_px);  // behind the camera: a large, finite residual
      v = ip.v_px.mid();
    }
    res[n++] = (u - ip.u_px.mid()) / half_width(ip.u_px);
    res[n++] = (v - ip.v_px.mid()) / half_width(ip.v_px);
  }
  auto range_res = [&](const double q[3], const Interval& d) {
    const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
    res[n++] = (std::sqrt(dx * dx + dy * dy + dz * dz) - d.mid()) / half_width(d);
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
    if (!other || n >= kMaxResiduals - 6) continue;
    const Pose& q = others[*other];
    const double qp[3] = {q[0], q[1], q[2]};
    range_res(qp, ir.range_m);
  }
  for (std::size_t k = 0; k < pose::kYaw; ++k) res[n++] = (p[k] - ro.prior[k].mid()) / half_width(ro.prior[k]);
  // Yaw is periodic: the prior pulls along the shorter way round the circle, and a prior
  // of (nearly) the whole circle says nothing.
  const Interval& yaw = ro.prior[pose::kYaw];
  const double hw = half_width(yaw);
  res[n++] = hw < kHalfPi.lb() ? std::remainder(p[pose::kYaw] - yaw.mid(), kTwoPi.lb()) / hw : 0.0;
  return n;
}

double cost(const Residuals& res, std::size_t n) noexcept {
  double c = 0.0;
  for (std::size_t i = 0; i < n; ++i) c += res[i] * res[i];
  return c;
}

void clamp_to(const PoseBox& hull, Pose& p) noexcept {
  if (hull.is_empty()) return;
  for (std::size_t k = 0; k < 6; ++k) p[k] = std::clamp(p[k], hull[k].lb(), hull[k].ub());
}

}  // namespace

bool refine_pose(const Problem& pb, std::size_t r, const std::array<Pose, kMaxRobots>& others, const PoseBox& hull,
                 Pose& pose) noexcept {
  if (r >= pb.robots.size() || hull.is_empty()) return false;
  Residuals r0{}, r1{};
  std::size_t n = residuals(pb, r, others, pose, r0);
  double c0 = cost(r0, n);
  double lambda = 1e-3;
  bool moved = false;
  for (int it = 0; it < kMaxLmIterations; ++it) {
    Eigen::Matrix<double, 6, 6> jtj = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> jtr = Eigen::Matrix<double, 6, 1>::Zero();
    std::array<Residuals, 6> jac{};
    for (std::size_t j = 0; j < 6; ++j) {  // forward differences
      Pose q = pose;
      const double h = 1e-6 * std::max(1.0, std::fabs(q[j]));
      q[j] += h;
      residuals(pb, r, others, q, r1);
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
      clamp_to(hull, q);
      const std::size_t n1 = residuals(pb, r, others, q, r1);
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
