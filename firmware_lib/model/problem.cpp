// SPDX-License-Identifier: Apache-2.0
#include "boundloc/problem.hpp"

#include <cmath>

namespace boundloc {

const char* to_string(ProblemError e) noexcept {
  switch (e) {
    case ProblemError::Ok: return "ok";
    case ProblemError::BadCamera: return "bad camera parameter";
    case ProblemError::NonRotationExtrinsic: return "R_cam_robot is not a rotation";
    case ProblemError::BadInterval: return "empty, reversed, NaN or infinite interval";
    case ProblemError::UnboundedPrior: return "prior component empty or not finite";
    case ProblemError::DuplicateLandmark: return "duplicate landmark id";
    case ProblemError::DuplicateRobot: return "duplicate robot id";
    case ProblemError::UnknownLandmark: return "unknown landmark id";
    case ProblemError::UnknownRobot: return "unknown robot id";
    case ProblemError::SelfRange: return "range from a robot to itself";
    case ProblemError::DuplicateRange: return "duplicate inter-robot range";
    case ProblemError::TooMany: return "count over capacity";
    case ProblemError::NoRobot: return "no robot";
    case ProblemError::BadSettings: return "bad solver setting";
  }
  return "?";
}

const char* to_string(ProblemField f) noexcept {
  switch (f) {
    case ProblemField::None: return "";
    case ProblemField::Camera: return "camera";
    case ProblemField::CameraRotation: return "camera.R_cam_robot";
    case ProblemField::BaseStation: return "base_station.position";
    case ProblemField::LandmarkPosition: return "landmarks[].position";
    case ProblemField::LandmarkCount: return "landmarks";
    case ProblemField::RobotPrior: return "robots[].prior";
    case ProblemField::RobotCount: return "robots";
    case ProblemField::ImagePoint: return "robots[].image_points";
    case ProblemField::ImagePointCount: return "robots[].image_points";
    case ProblemField::RangeToBase: return "robots[].range_to_base";
    case ProblemField::InterRange: return "inter_ranges";
    case ProblemField::InterRangeCount: return "inter_ranges";
    case ProblemField::Solver: return "solver";
  }
  return "?";
}

bool Problem::add_landmark(std::int32_t id, const Box3& p_w) noexcept { return landmarks.push_back(Landmark{id, p_w}); }

std::optional<std::size_t> Problem::add_robot(std::int32_t id, const PoseBox& prior) noexcept {
  RobotInput* r = robots.emplace_back();
  if (r == nullptr) return std::nullopt;
  r->id = id;
  r->prior = prior;
  return robots.size() - 1;
}

bool Problem::add_inter_range(std::int32_t a, std::int32_t b, Interval range_m) noexcept {
  return inter_ranges.push_back(InterRange{a, b, range_m});
}

std::optional<std::size_t> Problem::find_landmark(std::int32_t id) const noexcept {
  for (std::size_t i = 0; i < landmarks.size(); ++i)
    if (landmarks[i].id == id) return i;
  return std::nullopt;
}

std::optional<std::size_t> Problem::find_robot(std::int32_t id) const noexcept {
  for (std::size_t i = 0; i < robots.size(); ++i)
    if (robots[i].id == id) return i;
  return std::nullopt;
}

namespace {

bool finite_interval(const Interval& a) noexcept {
  return !a.is_empty() && std::isfinite(a.lb()) && std::isfinite(a.ub());
}

template <std::size_t N>
std::optional<std::size_t> first_bad(const Box<N>& b) noexcept {
  for (std::size_t i = 0; i < N; ++i)
    if (!finite_interval(b[i])) return i;
  return std::nullopt;
}

ProblemCheck fail(ProblemError e, ProblemField f, std::optional<std::size_t> index = std::nullopt,
                  std::optional<std::size_t> sub = std::nullopt) noexcept {
  ProblemCheck c;
  c.error = e;
  c.field = f;
  c.index = index;
  c.sub_index = sub;
  return c;
}

bool is_rotation(const std::array<double, 9>& m) noexcept {
  for (double v : m)
    if (!std::isfinite(v)) return false;
  constexpr double kTol = 1e-6;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double dot = 0.0;  // rows i and j
      for (int k = 0; k < 3; ++k)
        dot += m[static_cast<std::size_t>(3 * i + k)] * m[static_cast<std::size_t>(3 * j + k)];
      if (std::fabs(dot - (i == j ? 1.0 : 0.0)) > kTol) return false;
    }
  const double det =
      m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) + m[2] * (m[3] * m[7] - m[4] * m[6]);
  return std::fabs(det - 1.0) <= kTol;
}

}  // namespace

ProblemCheck Problem::validate() const noexcept {
  const Camera& c = camera;
  if (!(std::isfinite(c.fx) && c.fx > 0.0 && std::isfinite(c.fy) && c.fy > 0.0 && std::isfinite(c.cx) &&
        std::isfinite(c.cy) && std::isfinite(c.t_cam_robot[0]) && std::isfinite(c.t_cam_robot[1]) &&
        std::isfinite(c.t_cam_robot[2])))
    return fail(ProblemError::BadCamera, ProblemField::Camera);
  if (!is_rotation(c.R_cam_robot)) return fail(ProblemError::NonRotationExtrinsic, ProblemField::CameraRotation);
  if (const auto k = first_bad(base_p_w)) return fail(ProblemError::BadInterval, ProblemField::BaseStation, 0, k);
  if (robots.empty()) return fail(ProblemError::NoRobot, ProblemField::RobotCount);
  for (std::size_t i = 0; i < landmarks.size(); ++i) {
    if (const auto k = first_bad(landmarks[i].p_w))
      return fail(ProblemError::BadInterval, ProblemField::LandmarkPosition, i, k);
    for (std::size_t j = 0; j < i; ++j)
      if (landmarks[j].id == landmarks[i].id)
        return fail(ProblemError::DuplicateLandmark, ProblemField::LandmarkPosition, i);
  }
  for (std::size_t r = 0; r < robots.size(); ++r) {
    const RobotInput& ro = robots[r];
    for (std::size_t j = 0; j < r; ++j)
      if (robots[j].id == ro.id) return fail(ProblemError::DuplicateRobot, ProblemField::RobotPrior, r);
    if (const auto k = first_bad(ro.prior)) return fail(ProblemError::UnboundedPrior, ProblemField::RobotPrior, r, k);
    for (std::size_t o = 0; o < ro.image_points.size(); ++o) {
      const ImagePoint& ip = ro.image_points[o];
      if (!finite_interval(ip.u_px) || !finite_interval(ip.v_px))
        return fail(ProblemError::BadInterval, ProblemField::ImagePoint, r, o);
      if (!find_landmark(ip.landmark_id)) return fail(ProblemError::UnknownLandmark, ProblemField::ImagePoint, r, o);
    }
    if (ro.has_range_to_base && (!finite_interval(ro.range_to_base_m) || ro.range_to_base_m.ub() < 0.0))
      return fail(ProblemError::BadInterval, ProblemField::RangeToBase, r);
  }
  for (std::size_t i = 0; i < inter_ranges.size(); ++i) {
    const InterRange& ir = inter_ranges[i];
    if (!finite_interval(ir.range_m) || ir.range_m.ub() < 0.0)
      return fail(ProblemError::BadInterval, ProblemField::InterRange, i);
    if (!find_robot(ir.a) || !find_robot(ir.b)) return fail(ProblemError::UnknownRobot, ProblemField::InterRange, i);
    if (ir.a == ir.b) return fail(ProblemError::SelfRange, ProblemField::InterRange, i);
    for (std::size_t j = 0; j < i; ++j) {
      const InterRange& o = inter_ranges[j];
      if ((o.a == ir.a && o.b == ir.b) || (o.a == ir.b && o.b == ir.a))
        return fail(ProblemError::DuplicateRange, ProblemField::InterRange, i);
    }
  }
  const SolverSettings& s = solver;
  if (!(std::isfinite(s.epsilon_m) && s.epsilon_m > 0.0 && std::isfinite(s.epsilon_yaw_rad) &&
        s.epsilon_yaw_rad > 0.0 && s.stop_ratio >= 0.0 && s.stop_ratio < 1.0 && s.epsilon_rel >= 0.0 &&
        s.epsilon_rel < 1.0))
    return fail(ProblemError::BadSettings, ProblemField::Solver);
  return ProblemCheck{};
}

std::array<double, 9> rotation_w_r(double roll, double pitch, double yaw) noexcept {
  const double cr = std::cos(roll), sr = std::sin(roll), cp = std::cos(pitch), sp = std::sin(pitch);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  // Rz(yaw) * Ry(pitch) * Rx(roll)
  return {cy * cp,
          cy * sp * sr - sy * cr,
          cy * sp * cr + sy * sr,
          sy * cp,
          sy * sp * sr + cy * cr,
          sy * sp * cr - cy * sr,
          -sp,
          cp * sr,
          cp * cr};
}

bool project_point(const Camera& cam, const Pose& pose, const std::array<double, 3>& p_w, double& u_px,
                   double& v_px) noexcept {
  const auto R = rotation_w_r(pose[pose::kRoll], pose[pose::kPitch], pose[pose::kYaw]);
  const double d[3] = {p_w[0] - pose[pose::kX], p_w[1] - pose[pose::kY], p_w[2] - pose[pose::kZ]};
  double xr[3];
  for (int i = 0; i < 3; ++i)  // X_r = R^T d
    xr[i] = R[static_cast<std::size_t>(i)] * d[0] + R[static_cast<std::size_t>(3 + i)] * d[1] +
            R[static_cast<std::size_t>(6 + i)] * d[2];
  double xc[3];
  for (int i = 0; i < 3; ++i) {
    const auto row = static_cast<std::size_t>(3 * i);
    xc[i] = cam.R_cam_robot[row] * xr[0] + cam.R_cam_robot[row + 1] * xr[1] + cam.R_cam_robot[row + 2] * xr[2] +
            cam.t_cam_robot[static_cast<std::size_t>(i)];
  }
  if (!(xc[2] > 0.0)) return false;
  u_px = cam.fx * xc[0] / xc[2] + cam.cx;
  v_px = cam.fy * xc[1] / xc[2] + cam.cy;
  return true;
}

}  // namespace boundloc
