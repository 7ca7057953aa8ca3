// SPDX-License-Identifier: Apache-2.0
#include "boundloc/sim/ekf.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <numbers>

namespace boundloc::sim {

namespace {
constexpr int kS = 5;  // x, y, yaw, vx, vy
double half(const Interval& a) { return 0.5 * (a.ub() - a.lb()); }
double wrap(double a) {
  while (a > std::numbers::pi) a -= 2 * std::numbers::pi;
  while (a < -std::numbers::pi) a += 2 * std::numbers::pi;
  return a;
}
}  // namespace

TeamEkf::TeamEkf(const std::vector<Pose>& initial, const EkfSettings& s)
    : s_(s),
      n_(initial.size()),
      x_(Eigen::VectorXd::Zero(kS * static_cast<Eigen::Index>(initial.size()))),
      P_(Eigen::MatrixXd::Zero(x_.size(), x_.size())),
      zrp_(initial.size()) {
  for (std::size_t k = 0; k < n_; ++k) {
    const Eigen::Index o = kS * static_cast<Eigen::Index>(k);
    x_(o) = initial[k][pose::kX];
    x_(o + 1) = initial[k][pose::kY];
    x_(o + 2) = initial[k][pose::kYaw];
    P_(o, o) = P_(o + 1, o + 1) = s.init_pos_sigma * s.init_pos_sigma;
    P_(o + 2, o + 2) = s.init_yaw_sigma * s.init_yaw_sigma;
    P_(o + 3, o + 3) = P_(o + 4, o + 4) = s.init_vel_sigma * s.init_vel_sigma;
    zrp_[k] = {initial[k][pose::kZ], initial[k][pose::kRoll], initial[k][pose::kPitch]};
  }
}

void TeamEkf::predict(double dt) {
  Eigen::MatrixXd F = Eigen::MatrixXd::Identity(x_.size(), x_.size());
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(x_.size(), x_.size());
  const double qa = s_.accel_sigma * s_.accel_sigma, qy = s_.yaw_rate_sigma * s_.yaw_rate_sigma;
  for (std::size_t k = 0; k < n_; ++k) {
    const Eigen::Index o = kS * static_cast<Eigen::Index>(k);
    F(o, o + 3) = dt;
    F(o + 1, o + 4) = dt;
    for (int a = 0; a < 2; ++a) {  // white-acceleration model per axis
      const Eigen::Index p = o + a, v = o + 3 + a;
      Q(p, p) = qa * dt * dt * dt / 3.0;
      Q(p, v) = Q(v, p) = qa * dt * dt / 2.0;
      Q(v, v) = qa * dt;
    }
    Q(o + 2, o + 2) = qy * dt;
  }
  x_ = F * x_;
  P_ = F * P_ * F.transpose() + Q;
}

Eigen::VectorXd TeamEkf::predict_measurements(const Problem& p, const Eigen::VectorXd& x) const {
  std::vector<double> h;
  auto pose_of = [&](std::size_t k) {
    const Eigen::Index o = kS * static_cast<Eigen::Index>(k);
    Pose q{x(o), x(o + 1), zrp_[k][0], zrp_[k][1], zrp_[k][2], x(o + 2)};
    return q;
  };
  const double b[3] = {p.base_p_w[0].mid(), p.base_p_w[1].mid(), p.base_p_w[2].mid()};
  for (std::size_t k = 0; k < p.robots.size() && k < n_; ++k) {
    const RobotInput& r = p.robots[k];
    const Pose q = pose_of(k);
    for (std::size_t o = 0; o < r.image_points.size(); ++o) {
      const std::optional<std::size_t> li = p.find_landmark(r.image_points[o].landmark_id);
      const Box3& l = p.landmarks[*li].p_w;
      double u = 0, v = 0;
      if (!project_point(p.camera, q, {l[0].mid(), l[1].mid(), l[2].mid()}, u, v)) {
        u = r.image_points[o].u_px.mid();  // behind the camera: no information
        v = r.image_points[o].v_px.mid();
      }
      h.push_back(u);
      h.push_back(v);
    }
    if (r.has_range_to_base)
      h.push_back(
          std::sqrt((q[0] - b[0]) * (q[0] - b[0]) + (q[1] - b[1]) * (q[1] - b[1]) + (q[2] - b[2]) * (q[2] - b[2])));
    h.push_back(q[pose::kYaw]);
  }
  for (std::size_t i = 0; i < p.inter_ranges.size(); ++i) {
    const auto a = *p.find_robot(p.inter_ranges[i].a);
    const auto c = *p.find_robot(p.inter_ranges[i].b);
    const Pose qa = pose_of(a), qc = pose_of(c);
    h.push_back(std::sqrt((qa[0] - qc[0]) * (qa[0] - qc[0]) + (qa[1] - qc[1]) * (qa[1] - qc[1]) +
                          (qa[2] - qc[2]) * (qa[2] - qc[2])));
  }
  return Eigen::Map<Eigen::VectorXd>(h.data(), static_cast<Eigen::Index>(h.size()));
}

void TeamEkf::update(const Problem& p) {
  std::vector<double> z, sig;
  for (std::size_t k = 0; k < p.robots.size() && k < n_; ++k) {
    const RobotInput& r = p.robots[k];
    zrp_[k] = {r.prior[pose::kZ].mid(), r.prior[pose::kRoll].mid(), r.prior[pose::kPitch].mid()};
    for (std::size_t o = 0; o < r.image_points.size(); ++o) {
      z.push_back(r.image_points[o].u_px.mid());
      sig.push_back(half(r.image_points[o].u_px));
      z.push_back(r.image_points[o].v_px.mid());
      sig.push_back(half(r.image_points[o].v_px));
    }
    if (r.has_range_to_base) {
      z.push_back(r.range_to_base_m.mid());
      sig.push_back(half(r.range_to_base_m));
    }
    z.push_back(r.prior[pose::kYaw].mid());
    sig.push_back(half(r.prior[pose::kYaw]));
  }
  for (std::size_t i = 0; i < p.inter_ranges.size(); ++i) {
    z.push_back(p.inter_ranges[i].range_m.mid());
    sig.push_back(half(p.inter_ranges[i].range_m));
  }
  const auto m = static_cast<Eigen::Index>(z.size());
  const Eigen::VectorXd h0 = predict_measurements(p, x_);
  if (h0.size() != m) return;
  Eigen::MatrixXd H(m, x_.size());
  for (Eigen::Index j = 0; j < x_.size(); ++j) {  // central differences
    const double e = 1e-6;
    Eigen::VectorXd xp = x_, xm = x_;
    xp(j) += e;
    xm(j) -= e;
    H.col(j) = (predict_measurements(p, xp) - predict_measurements(p, xm)) / (2 * e);
  }
  Eigen::VectorXd y(m);
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(m, m);
  for (Eigen::Index i = 0; i < m; ++i) {
    y(i) = z[static_cast<std::size_t>(i)] - h0(i);
    const double s = std::max(sig[static_cast<std::size_t>(i)], 1e-9) / std::sqrt(3.0);
    R(i, i) = s * s;
  }
  // heading residuals wrap
  {
    Eigen::Index i = 0;
    for (std::size_t k = 0; k < p.robots.size() && k < n_; ++k) {
      i += 2 * static_cast<Eigen::Index>(p.robots[k].image_points.size()) + (p.robots[k].has_range_to_base ? 1 : 0);
      y(i) = wrap(y(i));
      ++i;
    }
  }
  const Eigen::MatrixXd S = H * P_ * H.transpose() + R;
  const Eigen::MatrixXd K = P_ * H.transpose() * S.ldlt().solve(Eigen::MatrixXd::Identity(m, m));
  x_ += K * y;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(x_.size(), x_.size());
  const Eigen::MatrixXd IKH = I - K * H;
  P_ = IKH * P_ * IKH.transpose() + K * R * K.transpose();  // Joseph form
}

Pose TeamEkf::pose(std::size_t k) const {
  const Eigen::Index o = kS * static_cast<Eigen::Index>(k);
  return Pose{x_(o), x_(o + 1), zrp_[k][0], zrp_[k][1], zrp_[k][2], x_(o + 2)};
}

}  // namespace boundloc::sim
