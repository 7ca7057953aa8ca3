// SPDX-License-Identifier: Apache-2.0
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>

#include "boundloc/camera/image_point.hpp"
#include "boundloc/contractors.hpp"
#include "boundloc/decimal.hpp"
#include "boundloc/node/node.hpp"
#include "boundloc/platform/assembler_keys.hpp"
#include "boundloc/platform/camera/frame_source.hpp"

namespace boundloc::node {
namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return {};
  const auto b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

/// Decimal numbers: out to nearest, enc each one's outward enclosure (boundloc/decimal.hpp).
bool numbers(const std::string& v, std::vector<double>& out, std::vector<Interval>& enc) {
  out.clear();
  enc.clear();
  std::istringstream in(v);
  std::string tok;
  while (in >> tok) {
    Interval e;
    if (decimal_enclosure(tok, e) != DecimalError::Ok) return false;
    char* end = nullptr;
    const double d = std::strtod(tok.c_str(), &end);
    if (end == tok.c_str() || *end != '\0' || !std::isfinite(d)) return false;
    out.push_back(d);
    enc.push_back(e);
  }
  return true;
}

/// How a scalar is taken from its decimal: a bound the guarantee rests on is rounded
/// to its safe side (an upper bound up, a lower bound down); settings to nearest.
enum class Round { Nearest, Up, Down };

std::string resolve(const std::string& base, const std::string& p) {
  if (p.empty() || p[0] == '/' || base.empty() || p == "-") return p;
  const auto colon = p.find(':');
  if (colon != std::string::npos && colon < 8 && p.find('/') > colon) {  // scheme:path
    const std::string rest = p.substr(colon + 1);
    if (!rest.empty() && rest[0] != '/' && p.substr(0, colon) != "v4l2")
      return p.substr(0, colon + 1) + base + "/" + rest;
    return p;
  }
  return base + "/" + p;
}

// 64 hex digits (blanks around them allowed) into a 32-byte key.
bool parse_key(const std::string& text, std::array<std::uint8_t, 32>& key) {
  std::string h;
  for (char ch : text)
    if (ch != ' ' && ch != '\t' && ch != '\r' && ch != '\n') h += ch;
  if (h.size() != 64) return false;
  for (std::size_t i = 0; i < 32; ++i) {
    unsigned v = 0;
    for (std::size_t j = 0; j < 2; ++j) {
      const char ch = h[2 * i + j];
      const int d = ch >= '0' && ch <= '9'   ? ch - '0'
                    : ch >= 'a' && ch <= 'f' ? ch - 'a' + 10
                    : ch >= 'A' && ch <= 'F' ? ch - 'A' + 10
                                             : -1;
      if (d < 0) return false;
      v = v * 16 + static_cast<unsigned>(d);
    }
    key[i] = static_cast<std::uint8_t>(v);
  }
  return true;
}

}  // namespace

bool parse_node_config(const std::string& text, const std::string& base_dir, NodeConfig& c, std::string& error) {
  c = NodeConfig{};
  std::istringstream in(text);
  std::string line;
  std::size_t no = 0;
  bool header = false;
  auto fail = [&](const std::string& what) {
    error = "line " + std::to_string(no) + ": " + what;
    return false;
  };
  std::vector<double> v;
  std::vector<Interval> enc;
  while (std::getline(in, line)) {
    ++no;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    line = trim(line);
    if (line.empty()) continue;
    if (!header) {
      if (line != "boundloc-node 1") return fail("expected the header 'boundloc-node 1'");
      header = true;
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string::npos) return fail("expected key = value");
    const std::string key = trim(line.substr(0, eq)), val = trim(line.substr(eq + 1));
    const platform::KeyStatus ks = platform::set_assembler_key(key, val, c.assembler, c.sensors, error);
    if (ks == platform::KeyStatus::Ok) continue;
    if (ks == platform::KeyStatus::Bad) return fail(std::string(error));
    auto num = [&](std::size_t n, const char* what) {
      if (!numbers(val, v, enc) || v.size() != n) {
        error = "line " + std::to_string(no) + ": " + key + ": expected " + what;
        return false;
      }
      return true;
    };
    auto port = [&](PortSpec& p) {
      std::istringstream ps(val);
      std::string path, baud;
      ps >> path >> baud;
      p.path = path;
      p.baud = 115200;
      if (!baud.empty()) {
        char* end = nullptr;
        const unsigned long b = std::strtoul(baud.c_str(), &end, 10);
        if (*end != '\0' || b < 1200 || b > 4000000) return fail(key + ": bad baud '" + baud + "'");
        p.baud = static_cast<std::uint32_t>(b);
      }
      return !path.empty() || fail(key + ": expected a device path");
    };
    auto rounded = [&](Round r) { return r == Round::Up ? enc[0].ub() : r == Round::Down ? enc[0].lb() : v[0]; };
    auto positive = [&](double& dst, Round r) {
      if (!num(1, "one number")) return false;
      if (!(v[0] > 0)) return fail(key + ": must be > 0");
      dst = rounded(r);
      return true;
    };
    auto nonneg = [&](double& dst, Round r) {
      if (!num(1, "one number")) return false;
      if (!(v[0] >= 0)) return fail(key + ": must be >= 0");
      dst = rounded(r);
      return true;
    };
    // A whole number in [lo, hi] (ids and node addresses), checked before any cast.
    auto whole = [&](double x, double lo, double hi) { return x >= lo && x <= hi && x == std::floor(x); };
    auto ids = [&](std::size_t n, const char* what, double hi) {
      if (!num(n, what)) return false;
      for (std::size_t i = 0; i < n; ++i)
        if (!whole(v[i], 0.0, hi))
          return fail(key + ": expected " + what + " as whole numbers 0.." +
                      std::to_string(static_cast<long long>(hi)));
      return true;
    };
    bool ok = true;
    if (key == "robot_id") {
      ok = num(1, "an integer") && v[0] >= 0 && v[0] < 256 && v[0] == std::floor(v[0]);
      if (!ok && error.empty()) return fail("robot_id: expected an integer 0..255");
      if (ok) {
        c.robot_id = static_cast<std::int32_t>(v[0]);
        c.robot_id_set = true;
      }
    } else if (key == "uwb_node") {
      ok = ids(1, "a node address", 4294967295.0);
      if (ok) c.uwb_node = static_cast<std::uint32_t>(v[0]), c.uwb_node_set = true;
    } else if (key == "teammate") {
      ok = num(2, "id uwb_node") && (whole(v[0], 0.0, 255.0) || fail(key + ": id: expected an integer 0..255")) &&
           (whole(v[1], 0.0, 4294967295.0) || fail(key + ": uwb_node: expected a node address 0..4294967295"));
      if (ok) c.teammates.push_back({static_cast<std::int32_t>(v[0]), static_cast<std::uint32_t>(v[1])});
    } else if (key == "base_position") {
      ok = num(3, "x y z");
      if (ok) c.base_position = {v[0], v[1], v[2]}, c.base_position_box = {enc[0], enc[1], enc[2]}, c.base_set = true;
    } else if (key == "base_bound_m") ok = nonneg(c.base_bound_m, Round::Up);
    else if (key == "uwb_port") ok = port(c.uwb_port);
    else if (key == "autopilot_port") ok = port(c.autopilot_port);
    else if (key == "coop_port") ok = port(c.coop_port);
    else if (key == "camera") c.camera = resolve(base_dir, val);
    else if (key == "camera_time") {
      if (val == "aligned") c.camera_time_aligned = true;
      else if (val == "source") c.camera_time_aligned = false;
      else return fail("camera_time: expected source or aligned");
    } else if (key == "calibration") c.calibration = resolve(base_dir, val);
    else if (key == "landmarks") c.landmarks = resolve(base_dir, val);
    else if (key == "log") c.log = resolve(base_dir, val);
    else if (key == "camera_rotation") {
      ok = num(9, "9 numbers (row-major)");
      if (ok)
        for (std::size_t i = 0; i < 9; ++i) c.camera_rotation[i] = v[i];
    } else if (key == "camera_translation") {
      ok = num(3, "x y z");
      if (ok) c.camera_translation = {v[0], v[1], v[2]};
    } else if (key == "pixel_bound_px") ok = positive(c.pixel_bound_px, Round::Up);
    else if (key == "refine_edges") {
      ok = num(1, "0 or 1") && (v[0] == 0 || v[0] == 1);
      if (!ok) return fail("refine_edges: expected 0 or 1");
      c.refine_edges = v[0] == 1;
    } else if (key == "roi_enabled") {
      ok = num(1, "0 or 1") && (v[0] == 0 || v[0] == 1);
      if (!ok) return fail("roi_enabled: expected 0 or 1");
      c.roi_enabled = v[0] == 1;
    } else if (key == "roi_full_frame_every") {
      ok = num(1, "frames") && whole(v[0], 0.0, 1000000.0);
      if (!ok) return fail("roi_full_frame_every: expected an integer 0..1000000 (frames)");
      c.roi_full_frame_every = static_cast<int>(v[0]);
    } else if (key == "detector_threads") {
      ok = num(1, "threads") && whole(v[0], 1.0, 8.0);
      if (!ok) return fail("detector_threads: expected an integer 1..8");
      c.detector_threads = static_cast<int>(v[0]);
    } else if (key == "prior") {
      ok = num(12, "12 numbers (lo hi of x y z roll pitch yaw)");
      if (ok) {
        for (std::size_t i = 0; i < 12; ++i) c.prior[i] = i % 2 == 0 ? enc[i].lb() : enc[i].ub();  // outward
        for (std::size_t i = 0; i < 6; ++i)
          if (!(c.prior[2 * i] <= c.prior[2 * i + 1])) return fail("prior: reversed interval");
        c.prior_set = true;
      }
    } else if (key == "min_landmark_depth_m") ok = positive(c.min_landmark_depth_m, Round::Down);
    else if (key == "image_rate_px_s") {
      ok = nonneg(c.image_rate_px_s, Round::Up);
      c.image_rate_set = ok;
    } else if (key == "frame_period_ms") ok = positive(c.frame_period_ms, Round::Nearest);
    else if (key == "budget_fraction") {
      ok = positive(c.budget_fraction, Round::Nearest);
      if (ok && c.budget_fraction > 1.0) return fail("budget_fraction: must be in (0, 1]");
    } else if (key == "epsilon_m") ok = positive(c.epsilon_m, Round::Nearest);
    else if (key == "epsilon_yaw_rad") ok = positive(c.epsilon_yaw_rad, Round::Nearest);
    else if (key == "max_outliers") {
      ok = num(1, "an integer") && whole(v[0], 0.0, 64.0);
      if (!ok) return fail("max_outliers: expected an integer 0..64");
      c.max_outliers = static_cast<std::uint32_t>(v[0]);
    } else if (key == "clock_offset_ms") {
      ok = num(1, "one number") && std::fabs(v[0]) <= 86'400'000.0;
      if (!ok) return fail("clock_offset_ms: expected a number of ms, at most a day either way");
      c.clock_offset_us = static_cast<std::int64_t>(std::llround(v[0] * 1000.0));
    } else if (key == "heading_offset_rad") {
      ok = num(1, "one number");
      if (ok) c.heading_offset_rad = v[0];
    } else if (key == "coop_key" || key == "mavlink_key") {
      auto& k = key == "coop_key" ? c.coop_key : c.mavlink_key;
      if (!parse_key(val, k)) return fail(key + ": expected 64 hex digits (32 bytes)");
      (key == "coop_key" ? c.coop_key_set : c.mavlink_key_set) = true;
    } else if (key == "coop_key_file" || key == "mavlink_key_file") {
      const std::string path = resolve(base_dir, val);
      std::ifstream kf(path);
      std::stringstream key_text;
      if (kf) key_text << kf.rdbuf();
      auto& k = key == "coop_key_file" ? c.coop_key : c.mavlink_key;
      if (!kf) return fail(key + ": " + path + ": cannot read");
      if (!parse_key(key_text.str(), k)) return fail(key + ": " + path + ": expected 64 hex digits (32 bytes)");
      (key == "coop_key_file" ? c.coop_key_set : c.mavlink_key_set) = true;
    } else if (key == "coop_require_signed" || key == "mavlink_require_signed") {
      if (!num(1, "0 or 1") || !(v[0] == 0 || v[0] == 1)) return fail(key + ": expected 0 or 1");
      (key == "coop_require_signed" ? c.coop_require_signed : c.mavlink_require_signed) = v[0] == 1;
    } else if (key == "coop_link_id" || key == "mavlink_link_id") {
      ok = ids(1, "a link id", 255.0);
      if (ok) (key == "coop_link_id" ? c.coop_link_id : c.mavlink_link_id) = static_cast<std::uint8_t>(v[0]);
    } else if (key == "horizontal_alert_limit_m") ok = positive(c.alert_limits.horizontal_m, Round::Down);
    else if (key == "vertical_alert_limit_m") ok = positive(c.alert_limits.vertical_m, Round::Down);
    else if (key == "yaw_alert_limit_rad") ok = positive(c.alert_limits.yaw_rad, Round::Down);
    else if (key == "autopilot_out") {
      if (val == "both") c.send_vision_position = c.send_odometry = true;
      else if (val == "vision_position_estimate") c.send_vision_position = true, c.send_odometry = false;
      else if (val == "odometry") c.send_vision_position = false, c.send_odometry = true;
      else return fail("autopilot_out: expected both, vision_position_estimate or odometry");
    } else return fail("unknown key '" + key + "'");
    if (!ok) return error.empty() ? fail(key + ": bad value") : false;
    // Times are held in whole microseconds: at most a day.
    if (key.size() > 3 && key.compare(key.size() - 3, 3, "_ms") == 0 && !(v[0] <= 86400000.0))
      return fail(key + ": at most 86400000 (a day)");
  }
  if (!header) {
    no = 0;
    return fail("empty file (expected the header 'boundloc-node 1')");
  }
  const char* missing = nullptr;
  if (!c.robot_id_set) missing = "robot_id";
  else if (!c.base_set) missing = "base_position";
  else if (!c.uwb_port.given()) missing = "uwb_port";
  else if (!c.autopilot_port.given()) missing = "autopilot_port";
  else if (c.calibration.empty()) missing = "calibration";
  else if (c.landmarks.empty()) missing = "landmarks";
  else if (!c.prior_set) missing = "prior";
  if (missing != nullptr) {
    error = std::string("missing key '") + missing + "'";
    return false;
  }
  if (!c.camera.empty() && platform::camera::is_live_source(c.camera) && c.assembler.camera_latency_us == 0) {
    // OpenCV gives neither the exposure time nor the driver's timestamp flags.
    error = "camera_latency_ms: required (> 0) with a live camera (camera = " + c.camera +
            "): its frames are stamped when read, after the exposure; give a bound in ms on the "
            "read time minus the start of exposure (exposure, readout, transfer and the driver's queue)";
    return false;
  }
  if (!c.uwb_node_set) c.uwb_node = static_cast<std::uint32_t>(c.robot_id);
  if (c.teammates.size() + 1 > kMaxRobots) {
    error = "too many teammates (at most " + std::to_string(kMaxRobots - 1) + ")";
    return false;
  }
  return true;
}

bool load_node_config(const std::string& path, NodeConfig& out, std::string& error) {
  std::ifstream f(path);
  if (!f) {
    error = path + ": cannot read";
    return false;
  }
  std::stringstream ss;
  ss << f.rdbuf();
  const auto slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash);
  if (!parse_node_config(ss.str(), dir, out, error)) {
    error = path + ": " + error;
    return false;
  }
  return true;
}

bool scene_landmarks(const camera::LandmarkMap& map, Problem& scene, std::string& error) {
  scene.landmarks.clear();
  for (const camera::TagSurvey& t : map.tags()) {
    std::array<camera::LandmarkBox, camera::kLandmarksPerTag> lm{};
    camera::tag_landmarks(t, lm);
    for (std::int32_t k = 0; k < 4; ++k)
      if (!scene.add_landmark(lm[static_cast<std::size_t>(k)].id, lm[static_cast<std::size_t>(k)].p_w)) {
        error = "landmark map: more than " + std::to_string(kMaxLandmarks / 4) + " tags (" +
                std::to_string(kMaxLandmarks) + " corner landmarks)";
        return false;
      }
  }
  return true;
}

pipeline::ImageRateInput image_rate_inputs(const NodeConfig& c, const camera::CameraModel& cam) {
  pipeline::ImageRateInput in;
  in.fx_px = cam.fx;
  in.fy_px = cam.fy;
  // Unknown before check_injective(): no bound then.
  in.x_max = cam.domain_half_width > 0.0 ? cam.domain_half_width : kInf;
  in.y_max = in.x_max;
  in.angular_rate_rps = c.assembler.max_angular_rate_rps;
  // The optical centre -Rc^-1 t also moves by the rotation of its lever arm (Rc is
  // orthonormal only to the validate() tolerance: its exact inverse, enclosed).
  std::array<Interval, 9> ri;
  (void)enclose_inverse(c.camera_rotation, ri);
  Interval t2(0.0);
  for (std::size_t i = 0; i < 3; ++i)
    t2 += sqr(ri[3 * i] * Interval(c.camera_translation[0]) + ri[3 * i + 1] * Interval(c.camera_translation[1]) +
              ri[3 * i + 2] * Interval(c.camera_translation[2]));
  in.speed_mps = (Interval(c.assembler.max_speed_mps) + Interval(c.assembler.max_angular_rate_rps) * sqrt(t2)).ub();
  in.min_depth_m = c.min_landmark_depth_m;
  // The assembler uses points up to max_age_us.
  in.max_age_s = rnd::next_up(static_cast<double>(c.assembler.max_age_us) * 1e-6);
  return in;
}

bool build_scene(const NodeConfig& c, const camera::CameraModel& cam, const camera::LandmarkMap& map, Problem& scene,
                 pipeline::AssemblerConfig& a, std::string& error) {
  scene = Problem{};
  scene.camera.fx = cam.fx;
  scene.camera.fy = cam.fy;
  scene.camera.cx = cam.cx;
  scene.camera.cy = cam.cy;
  scene.camera.width = static_cast<std::int32_t>(cam.width);
  scene.camera.height = static_cast<std::int32_t>(cam.height);
  scene.camera.R_cam_robot = c.camera_rotation;
  scene.camera.t_cam_robot = c.camera_translation;
  for (std::size_t i = 0; i < 3; ++i)
    scene.base_p_w[i] = c.base_position_box[i] + Interval(-c.base_bound_m, c.base_bound_m);  // rounded outward
  if (!scene_landmarks(map, scene, error)) return false;
  PoseBox prior;
  for (std::size_t i = 0; i < 6; ++i) prior[i] = Interval(c.prior[2 * i], c.prior[2 * i + 1]);
  scene.solver.epsilon_m = c.epsilon_m;
  scene.solver.epsilon_yaw_rad = c.epsilon_yaw_rad;
  scene.solver.max_outliers = c.max_outliers;
  scene.solver.deadline_us = c.deadline_us();
  a = c.assembler;
  a.robots.clear();
  if (c.image_rate_set) {
    a.image_rate_px_per_s = c.image_rate_px_s;
  } else {
    const std::optional<pipeline::ImageRateBound> rate = pipeline::image_rate_bound(image_rate_inputs(c, cam));
    a.image_rate_px_per_s = rate ? rate->rate_px_per_s : 0.0;
  }
  auto add = [&](std::int32_t id, std::uint32_t node) {
    if (!scene.add_robot(id, prior)) return false;
    pipeline::RobotSensorConfig* added = a.robots.emplace_back();
    if (added == nullptr) return false;
    pipeline::RobotSensorConfig& r = *added;
    r = c.sensors;
    r.robot_id = id;
    r.uwb_node = node;
    r.prior = prior;
    return true;
  };
  a.self_index = 0;
  if (!add(c.robot_id, c.uwb_node)) {
    error = "too many robots";
    return false;
  }
  for (const Teammate& t : c.teammates) {
    if (t.id == c.robot_id) {
      error = "teammate " + std::to_string(t.id) + " has this robot's id";
      return false;
    }
    if (!add(t.id, t.uwb_node)) {
      error = "too many robots";
      return false;
    }
  }
  const ProblemCheck chk = scene.validate();
  if (!chk.ok()) {
    error = "scene does not validate";
    return false;
  }
  return true;
}

}  // namespace boundloc::node
