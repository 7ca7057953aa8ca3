// SPDX-License-Identifier: Apache-2.0
#include "boundloc/sim/scenario.hpp"

#include <algorithm>
#include <numbers>
#include <cmath>
#include <limits>

namespace boundloc::sim {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kInside = 0.999;  // errors are drawn strictly inside their bounds

Interval outward(double centre, double half) {
  return Interval(std::nextafter(centre - half, -std::numeric_limits<double>::infinity()),
                  std::nextafter(centre + half, std::numeric_limits<double>::infinity()));
}
double dist3(const double* a, const double* b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}
}  // namespace

std::uint64_t Rng::next() noexcept {
  std::uint64_t z = (s_ += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double Rng::uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

double Rng::normal() noexcept {
  const double u1 = 1.0 - uniform();  // (0, 1]
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

std::uint64_t job_seed(std::uint64_t seed, std::uint64_t index) noexcept {
  Rng r(seed ^ (0xD1B54A32D192ED03ULL * (index + 1)));
  r.next();
  return r.next();
}

Room paper_room() {
  Room room;
  room.landmarks = {{-1.25, 8.0, 1.2}, {0.0, 8.0, 1.9}, {1.25, 8.0, 1.2}};
  return room;
}

std::vector<std::array<double, 2>> test_positions() {
  std::vector<std::array<double, 2>> p;
  for (int row = 0; row < 10; ++row)
    for (int col = 0; col < 5; ++col) p.push_back({-3.0 + 1.5 * col, 1.0 + 0.5 * row});
  return p;
}

Pose pose_facing_landmarks(const Room& room, double x, double y, Rng& rng, double yaw_jitter_rad) {
  // aim at the middle of the landmarks' bearing range
  double lo = 1e9, hi = -1e9;
  for (const auto& l : room.landmarks) {
    const double b = std::atan2(l[1] - y, l[0] - x);
    lo = std::min(lo, b);
    hi = std::max(hi, b);
  }
  Pose p{};
  p[pose::kX] = x;
  p[pose::kY] = y;
  p[pose::kZ] = room.flight_z_m + rng.uniform(-0.25, 0.25);
  p[pose::kRoll] = rng.uniform(-2.0, 2.0) * kDeg;
  p[pose::kPitch] = rng.uniform(-2.0, 2.0) * kDeg;
  p[pose::kYaw] = 0.5 * (lo + hi) + rng.uniform(-yaw_jitter_rad, yaw_jitter_rad);
  return p;
}

bool sees_all_landmarks(const Room& room, const Pose& pose, double margin_px) {
  for (const auto& l : room.landmarks) {
    double u = 0, v = 0;
    if (!project_point(room.camera, pose, l, u, v)) return false;
    if (u < margin_px || u > room.camera.width - margin_px || v < margin_px || v > room.camera.height - margin_px)
      return false;
  }
  return true;
}

std::vector<Pose> truths(const Scenario& sc) {
  std::vector<Pose> t;
  for (const auto& r : sc.robots) t.push_back(r.truth);
  return t;
}

bool exact_measurements(const Scenario& sc, Measurements& m, std::string* why) {
  m.robots.clear();
  m.inter_range_m.clear();
  for (std::size_t k = 0; k < sc.robots.size(); ++k) {
    const RobotSpec& r = sc.robots[k];
    RobotMeasurements rm;
    rm.z_m = r.truth[pose::kZ];
    rm.roll_rad = r.truth[pose::kRoll];
    rm.pitch_rad = r.truth[pose::kPitch];
    rm.yaw_rad = r.truth[pose::kYaw];
    rm.range_to_base_m = dist3(r.truth.data(), sc.room.base.data());
    for (int li : r.visible) {
      double u = 0, v = 0;
      const bool front = project_point(sc.room.camera, r.truth, sc.room.landmarks[static_cast<std::size_t>(li)], u, v);
      const bool in_image = front && u >= 0 && u <= sc.room.camera.width && v >= 0 && v <= sc.room.camera.height;
      if (!in_image) {
        if (why)
          *why = "robot " + std::to_string(r.id) + ": landmark " + std::to_string(li) +
                 (front ? " outside the image" : " behind the camera");
        return false;
      }
      rm.uv_px.push_back({u, v});
    }
    m.robots.push_back(rm);
  }
  if (sc.inter_ranges)
    for (std::size_t a = 0; a < sc.robots.size(); ++a)
      for (std::size_t b = a + 1; b < sc.robots.size(); ++b)
        m.inter_range_m.push_back(dist3(sc.robots[a].truth.data(), sc.robots[b].truth.data()));
  return true;
}

void add_uniform_errors(const SensorBounds& b, Rng& rng, Measurements& m) {
  auto e = [&](double bound) { return kInside * bound * rng.uniform(-1.0, 1.0); };
  for (auto& r : m.robots) {
    r.z_m += e(b.z_m);
    r.roll_rad += e(b.roll_pitch_rad);
    r.pitch_rad += e(b.roll_pitch_rad);
    r.yaw_rad += e(b.yaw_rad);
    r.range_to_base_m += e(b.range_m);
    for (auto& uv : r.uv_px) {
      uv[0] += e(b.pixel_px);
      uv[1] += e(b.pixel_px);
    }
  }
  for (double& d : m.inter_range_m) d += e(b.range_m);
}

Problem build_problem(const Scenario& sc, const Measurements& m) {
  Problem p;
  p.camera = sc.room.camera;
  p.base_p_w =
      Box3(std::array<Interval, 3>{Interval(sc.room.base[0]), Interval(sc.room.base[1]), Interval(sc.room.base[2])});
  for (std::size_t i = 0; i < sc.room.landmarks.size(); ++i) {
    const auto& l = sc.room.landmarks[i];
    (void)p.add_landmark(static_cast<std::int32_t>(i + 1),
                         Box3(std::array<Interval, 3>{Interval(l[0]), Interval(l[1]), Interval(l[2])}));
  }
  const SensorBounds& b = sc.bounds;
  for (std::size_t k = 0; k < sc.robots.size() && k < m.robots.size(); ++k) {
    const RobotSpec& r = sc.robots[k];
    const RobotMeasurements& rm = m.robots[k];
    PoseBox prior;
    prior[pose::kX] = Interval(sc.room.x_min, sc.room.x_max);
    prior[pose::kY] = Interval(sc.room.y_min, sc.room.y_max);
    prior[pose::kZ] = outward(rm.z_m, b.z_m);
    prior[pose::kRoll] = outward(rm.roll_rad, b.roll_pitch_rad);
    prior[pose::kPitch] = outward(rm.pitch_rad, b.roll_pitch_rad);
    prior[pose::kYaw] = outward(rm.yaw_rad, b.yaw_rad);
    const std::optional<std::size_t> idx = p.add_robot(r.id, prior);
    if (!idx) break;
    RobotInput& ri = p.robots[*idx];
    for (std::size_t o = 0; o < r.visible.size() && o < rm.uv_px.size(); ++o)
      (void)ri.add_image_point(r.visible[o] + 1, outward(rm.uv_px[o][0], b.pixel_px),
                               outward(rm.uv_px[o][1], b.pixel_px));
    if (r.range_to_base) ri.set_range_to_base(outward(rm.range_to_base_m, b.range_m));
  }
  if (sc.inter_ranges) {
    std::size_t i = 0;
    for (std::size_t a = 0; a < sc.robots.size(); ++a)
      for (std::size_t c = a + 1; c < sc.robots.size(); ++c, ++i)
        if (i < m.inter_range_m.size())
          (void)p.add_inter_range(sc.robots[a].id, sc.robots[c].id, outward(m.inter_range_m[i], b.range_m));
  }
  p.solver.epsilon_m = sc.epsilon_m;
  p.solver.epsilon_yaw_rad = sc.epsilon_yaw_rad;
  p.solver.epsilon_rel = sc.epsilon_rel;
  p.solver.mode = sc.mode;
  return p;
}

bool make_problem(const Scenario& sc, std::uint64_t seed, Problem& out, std::string* why) {
  Measurements m;
  if (!exact_measurements(sc, m, why)) return false;
  Rng rng(seed);
  add_uniform_errors(sc.bounds, rng, m);
  out = build_problem(sc, m);
  return true;
}

int count_bound_violations(const Problem& p, const std::vector<Pose>& tr) {
  int bad = 0;
  auto check = [&](const Interval& iv, double x) {
    if (!iv.contains(x)) ++bad;
  };
  const double base[3] = {p.base_p_w[0].mid(), p.base_p_w[1].mid(), p.base_p_w[2].mid()};
  for (std::size_t k = 0; k < p.robots.size() && k < tr.size(); ++k) {
    const RobotInput& r = p.robots[k];
    const Pose& t = tr[k];
    for (std::size_t c = 0; c < 6; ++c) check(r.prior[c], t[c]);
    if (r.has_range_to_base) check(r.range_to_base_m, dist3(t.data(), base));
    for (std::size_t o = 0; o < r.image_points.size(); ++o) {
      const ImagePoint& ip = r.image_points[o];
      const std::optional<std::size_t> li = p.find_landmark(ip.landmark_id);
      if (!li) {
        ++bad;
        continue;
      }
      const Box3& l = p.landmarks[*li].p_w;
      double u = 0, v = 0;
      if (!project_point(p.camera, t, {l[0].mid(), l[1].mid(), l[2].mid()}, u, v)) {
        bad += 2;
        continue;
      }
      check(ip.u_px, u);
      check(ip.v_px, v);
    }
  }
  for (std::size_t i = 0; i < p.inter_ranges.size(); ++i) {
    const InterRange& ir = p.inter_ranges[i];
    const std::optional<std::size_t> a = p.find_robot(ir.a), b = p.find_robot(ir.b);
    if (!a || !b || *a >= tr.size() || *b >= tr.size()) {
      ++bad;
      continue;
    }
    check(ir.range_m, dist3(tr[*a].data(), tr[*b].data()));
  }
  return bad;
}

}  // namespace boundloc::sim
