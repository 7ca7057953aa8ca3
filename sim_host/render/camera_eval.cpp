// SPDX-License-Identifier: Apache-2.0
#include "boundloc/sim/camera_eval.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "boundloc/platform/camera/landmark_observer.hpp"

namespace boundloc::sim {

namespace bc = boundloc::camera;
namespace pc = boundloc::platform::camera;

namespace {

Mat3 matmul(const Mat3& A, const Mat3& B) {
  Mat3 C{};
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j)
      for (std::size_t k = 0; k < 3; ++k) C[i][j] += A[i][k] * B[k][j];
  return C;
}
Mat3 rot_x(double a) { return {{{1, 0, 0}, {0, std::cos(a), -std::sin(a)}, {0, std::sin(a), std::cos(a)}}}; }
Mat3 rot_y(double a) { return {{{std::cos(a), 0, std::sin(a)}, {0, 1, 0}, {-std::sin(a), 0, std::cos(a)}}}; }
Mat3 rot_z(double a) { return {{{std::cos(a), -std::sin(a), 0}, {std::sin(a), std::cos(a), 0}, {0, 0, 1}}}; }

double interval_excess(const boundloc::Interval& i, double x) {
  if (i.contains(x)) return 0.0;
  return x < i.lb() ? i.lb() - x : x - i.ub();
}

}  // namespace

CameraPose random_view_of(const bc::TagSurvey& tag, const bc::CameraModel& cam, double d_min, double d_max,
                          double max_angle_rad, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const Vec3 xt{tag.R_w_tag[0][0], tag.R_w_tag[1][0], tag.R_w_tag[2][0]};
  const Vec3 yt{tag.R_w_tag[0][1], tag.R_w_tag[1][1], tag.R_w_tag[2][1]};
  const Vec3 f{-tag.R_w_tag[0][2], -tag.R_w_tag[1][2], -tag.R_w_tag[2][2]};
  const double th = max_angle_rad * std::sqrt(U(rng));
  const double ph = 2.0 * M_PI * U(rng);
  Vec3 dir{};
  for (std::size_t i = 0; i < 3; ++i)
    dir[i] = std::cos(th) * f[i] + std::sin(th) * (std::cos(ph) * xt[i] + std::sin(ph) * yt[i]);
  const double d = d_min + (d_max - d_min) * U(rng);
  const Vec3 eye{tag.p_w[0] + d * dir[0], tag.p_w[1] + d * dir[1], tag.p_w[2] + d * dir[2]};
  const Vec3 up = std::fabs(dir[2]) < 0.95 ? Vec3{0, 0, 1} : Vec3{1, 0, 0};
  CameraPose p = look_at(eye, tag.p_w, up);
  // Keep the whole tag within ~70 % of the half field of view.
  const double tag_ang = std::atan(0.9 * tag.size_m / d);
  const double fov_x = std::atan(0.5 * cam.width / cam.fx), fov_y = std::atan(0.5 * cam.height / cam.fy);
  const double ax = std::max(0.0, 0.7 * fov_x - tag_ang), ay = std::max(0.0, 0.7 * fov_y - tag_ang);
  const double yaw = ax * (2 * U(rng) - 1), pitch = ay * (2 * U(rng) - 1), roll = M_PI * (2 * U(rng) - 1);
  const Mat3 pert = matmul(rot_z(roll), matmul(rot_y(yaw), rot_x(pitch)));
  p.R_cam_w = matmul(pert, p.R_cam_w);
  for (std::size_t i = 0; i < 3; ++i)
    p.t_cam_w[i] = -(p.R_cam_w[i][0] * eye[0] + p.R_cam_w[i][1] * eye[1] + p.R_cam_w[i][2] * eye[2]);
  return p;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = std::clamp(p, 0.0, 100.0) / 100.0 * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

EvalResult evaluate_rendered(const bc::CameraModel& cam, const bc::LandmarkMap& map, const pc::DetectorConfig& config,
                             const EvalSettings& s) {
  EvalResult r;
  std::string err;
  auto detector = pc::TagDetector::create(config, err);
  if (!detector) {
    r.failures.push_back("detector: " + err);
    return r;
  }
  FrameRenderer renderer(cam, map.family());
  if (!renderer.ok()) {
    r.failures.push_back(renderer.error());
    return r;
  }
  pc::LandmarkObserver observer(*detector, cam, map, true);
  const bool bounded = config.validate_bound().empty();
  std::mt19937_64 rng(s.seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const auto tags = map.tags();
  if (tags.empty()) return r;
  cv::Mat img;
  std::vector<TagTruth> truth;
  std::vector<bc::ImagePoint> points;
  std::vector<pc::TagDetection> dets;
  for (int fi = 0; fi < s.frames; ++fi) {
    const bc::TagSurvey& target = tags[static_cast<std::size_t>(rng() % tags.size())];
    const CameraPose pose = random_view_of(target, cam, s.d_min_m, s.d_max_m, s.max_angle_rad, rng);
    RenderSettings rs;
    rs.blur_sigma_px = s.blur_max_px * U(rng);
    rs.noise_sigma = s.noise_max * U(rng);
    rs.gain = s.gain_min + (s.gain_max - s.gain_min) * U(rng);
    rs.offset = 20.0 * (U(rng) - 0.5);
    rs.gradient = s.gradient_max * U(rng);
    rs.gradient_angle_rad = 2 * M_PI * U(rng);
    rs.seed = rng();
    const auto t0 = std::chrono::steady_clock::now();
    renderer.render(pose, tags, rs, img, truth);
    const auto t1 = std::chrono::steady_clock::now();
    pc::ObserveStats st;
    // Unvalidated settings (measurements of the raw detector): detections only, no points.
    const bool ok = bounded ? observer.observe(img, {}, points, st, err, &dets) : detector->detect(img, dets, err);
    const auto t2 = std::chrono::steady_clock::now();
    r.render_ms_total += std::chrono::duration<double, std::milli>(t1 - t0).count();
    r.detect_ms_total += std::chrono::duration<double, std::milli>(t2 - t1).count();
    ++r.frames;
    if (!ok) {
      if (r.failures.size() < 8) r.failures.push_back("frame " + std::to_string(fi) + ": " + err);
      continue;
    }
    const std::size_t failures_before = r.failures.size();
    std::map<std::uint32_t, const TagTruth*> by_id;
    for (const TagTruth& t : truth) by_id[t.id] = &t;
    for (const TagTruth& t : truth) {
      if (!t.in_view || t.border_px < s.must_border_px || t.min_side_px < s.must_min_side_px ||
          t.view_angle_rad > s.must_max_angle_rad)
        continue;
      ++r.must_detect;
      const bool found = std::any_of(dets.begin(), dets.end(), [&](const auto& d) { return d.id == t.id; });
      r.must_detected += found;
      if (!found && r.failures.size() < 8) {
        std::ostringstream m;
        m << "frame " << fi << ": tag " << t.id << " not detected (side " << t.min_side_px << " px, angle "
          << t.view_angle_rad << " rad, blur " << rs.blur_sigma_px << ", noise " << rs.noise_sigma << ")";
        r.failures.push_back(m.str());
      }
    }
    for (const auto& d : dets) {
      ++r.detected;
      const auto it = by_id.find(d.id);
      if (it == by_id.end()) {
        ++r.wrong_id;
        continue;
      }
      for (std::size_t k = 0; k < 4; ++k)
        r.corner_err_px.push_back(std::hypot(d.corners_px[k][0] - it->second->corners_px[k][0],
                                             d.corners_px[k][1] - it->second->corners_px[k][1]));
    }
    for (const bc::ImagePoint& p : points) {
      const auto it = by_id.find(bc::tag_of_landmark(p.landmark_id));
      if (it == by_id.end()) continue;  // counted as wrong_id above
      const std::int32_t k = bc::point_of_landmark(p.landmark_id);
      const auto& tu =
          k == bc::kCentre ? it->second->centre_und_px : it->second->corners_und_px[static_cast<std::size_t>(k)];
      const double ex = std::max(interval_excess(p.u_px, tu[0]), interval_excess(p.v_px, tu[1]));
      const bool in = ex == 0.0;
      ++r.points;
      r.points_covered += in;
      if (k == bc::kCentre) {
        r.centre_width_sum += p.u_px.diam();
        ++r.centre_points;
        r.centre_covered += in;
      } else {
        r.corner_width_sum += p.u_px.diam();
        ++r.corner_points;
        r.corner_covered += in;
      }
      if (!in) {
        r.worst_excess_px.push_back(ex);
        if (r.failures.size() < 8) {
          std::ostringstream m;
          m << "frame " << fi << ": landmark " << p.landmark_id << " truth outside its interval by " << ex << " px";
          r.failures.push_back(m.str());
        }
      }
    }
    if (!s.dump_dir.empty() && r.failures.size() != failures_before) {
      const std::string base = s.dump_dir + "/frame_" + std::to_string(fi);
      cv::imwrite(base + ".png", img);
      std::ostringstream m;
      m.precision(10);
      for (const TagTruth& t : truth) {
        m << "truth " << t.id << " in_view " << t.in_view << " side " << t.min_side_px;
        for (const auto& c : t.corners_px) m << " (" << c[0] << " " << c[1] << ")";
        m << "\n";
      }
      for (const auto& d : dets) {
        m << "det " << d.id << " ham " << d.hamming << " margin " << d.decision_margin;
        for (const auto& c : d.corners_px) m << " (" << c[0] << " " << c[1] << ")";
        m << "\n";
      }
      r.failures.push_back(m.str());
    }
  }
  return r;
}

}  // namespace boundloc::sim
