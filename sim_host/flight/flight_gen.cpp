// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include <opencv2/imgcodecs.hpp>

#include "boundloc/camera/landmark_map.hpp"
#include "boundloc/codec/coop.hpp"
#include "boundloc/codec/mavlink.hpp"
#include "boundloc/codec/nlink.hpp"
#include "boundloc/node/node.hpp"
#include "boundloc/platform/camera/camera_files.hpp"
#include "boundloc/sim/arena.hpp"
#include "boundloc/sim/frame_renderer.hpp"
#include "flight.hpp"
#include "mcap.hpp"
#include "problem_json_bridge.hpp"
#include "recording.hpp"

namespace boundloc::flight {

namespace bc = boundloc::camera;

Pose6 robot1_pose(double t) {
  // In front of the +x wall (tags 3, 7, 5, 11), sweeping along y, looking at the wall.
  return {1.0 + 0.25 * std::sin(0.35 * t), -0.6 + 1.1 * std::sin(0.45 * t), 1.0 + 0.1 * std::sin(0.6 * t),
          0.03 * std::sin(0.9 * t),        0.02 * std::cos(0.7 * t),        0.12 * std::sin(0.3 * t)};
}
namespace {
/// 0 before a, 1 after b, a cosine step between (speed at most pi/2 / (b - a) per unit).
double step(double t, double a, double b) {
  if (t <= a) return 0.0;
  if (t >= b) return 1.0;
  return 0.5 - 0.5 * std::cos(M_PI * (t - a) / (b - a));
}
}  // namespace

Pose6 robot2_pose(double t) {
  // Facing the -y wall (tags 13, 12) from 2.7 m, then close to it where only tag 13 is in
  // view (the paper's reduced-visibility case), then back, turning right at the end so
  // that tag 9 comes into view: 1.4 m in 3 s each way.
  const double s = step(t, 2.5, 5.5) - step(t, 8.5, 11.5);
  return {-0.8 + 0.3 * std::sin(0.3 * t), -1.0 - 1.4 * s,
          1.3 + 0.05 * std::sin(0.5 * t), 0.02 * std::sin(0.8 * t),
          -0.02 * std::sin(0.6 * t),      -M_PI / 2 + 0.17 + 0.05 * std::sin(0.5 * t) - 0.4 * step(t, 9.5, 11.5)};
}
Pose6 robot3_pose(double t) {
  // Facing the +y wall between tags 2 and 10, about 3 m from each.
  return {-1.0 + 0.3 * std::sin(0.4 * t), 1.2 + 0.3 * std::cos(0.3 * t), 1.1 + 0.05 * std::sin(0.7 * t),
          0.02 * std::sin(0.7 * t),       0.02 * std::cos(0.5 * t),      M_PI / 2 + 0.08 + 0.1 * std::sin(0.35 * t)};
}
Pose6 robot_pose(std::int32_t id, double t_s) {
  return id == 1 ? robot1_pose(t_s) : id == 2 ? robot2_pose(t_s) : robot3_pose(t_s);
}

std::vector<FaultLabel> scripted_faults(const FlightOptions& opt) {
  std::vector<FaultLabel> f;
  if (!opt.faults) return f;
  f.push_back({"uwb_nlos", 1, "base_range", 0, 1.5, 2.5, 0.6, "m"});
  f.push_back({"uwb_nlos", 2, "base_range", 0, 3.5, 5.0, 1.2, "m"});
  // Robot 1's module ranges robot 2 0.9 m long (robot 2's own range stays true: the two
  // ends' measurements are disjoint, and with q > 0 the assembler uses their hull).
  f.push_back({"uwb_nlos", 1, "inter_range", 2, 6.5, 7.7, 0.9, "m"});
  f.push_back({"camera_dropout", 2, "camera", 0, 6.0, 8.0, 2.0, "s"});
  f.push_back({"coop_link_loss", 0, "coop", 0, 8.5, 9.5, 1.0, "s"});
  f.push_back({"uwb_nlos", 1, "base_range", 0, 10.0, 10.8, 0.4, "m"});
  f.push_back({"tag_survey", 0, "tag", kSurveyFaultTag, 0.0, opt.seconds, 0.3, "m"});
  f.push_back({"clock_offset", 2, "clock", 0, 0.0, opt.seconds, 0.4, "s"});
  return f;
}

std::string faults_json(const std::vector<FaultLabel>& faults, std::uint64_t start_us) {
  std::string s = "[";
  for (const FaultLabel& f : faults) {
    char b[512];
    std::snprintf(b, sizeof b,
                  "%s{\"kind\":\"%s\",\"robot\":%d,\"measurement\":\"%s\",\"other\":%d,\"start_s\":%.6g,"
                  "\"end_s\":%.6g,\"start_us\":%llu,\"end_us\":%llu,\"magnitude\":%.6g,\"unit\":\"%s\"}",
                  s.size() > 1 ? "," : "", f.kind.c_str(), f.robot, f.measurement.c_str(), f.other, f.start_s, f.end_s,
                  static_cast<unsigned long long>(start_us + static_cast<std::uint64_t>(std::llround(f.start_s * 1e6))),
                  static_cast<unsigned long long>(start_us + static_cast<std::uint64_t>(std::llround(f.end_s * 1e6))),
                  f.magnitude, f.unit.c_str());
    s += b;
  }
  return s + "]";
}

namespace {

constexpr std::uint64_t kStartUs = 10'000'000;
constexpr double kRangeNoise = 0.03, kRangeBound = 0.05;
constexpr double kAttNoise = 0.005, kAttBound = 0.01;
constexpr double kAltNoise = 0.01, kAltBound = 0.03;
// Robot 1's cooperative message (not recorded: the replay is robot 1) leaves this long
// after its frame (detection and solving) and takes this long to reach robot 2 (about 350
// bytes at 115200 baud); robot 2 echoes the last one it heard (coop version 2).
constexpr std::uint64_t kR1SendAfterFrameUs = 60'000, kR1TransitUs = 30'000;

double dist(const Pose6& a, double x, double y, double z) {
  return std::sqrt((a.x - x) * (a.x - x) + (a.y - y) * (a.y - y) + (a.z - z) * (a.z - z));
}
double wrap(double a) { return std::remainder(a, 2.0 * M_PI); }

using M3 = std::array<std::array<double, 3>, 3>;
M3 mul(const M3& a, const M3& b) {
  M3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r[i][j] += a[i][k] * b[k][j];
  return r;
}
/// R_w_r = Rz(yaw) Ry(pitch) Rx(roll) (the solver's convention).
M3 rot_w_r(const Pose6& p) {
  const double cr = std::cos(p.roll), sr = std::sin(p.roll), cp = std::cos(p.pitch), sp = std::sin(p.pitch),
               cy = std::cos(p.yaw), sy = std::sin(p.yaw);
  const M3 rz{{{cy, -sy, 0}, {sy, cy, 0}, {0, 0, 1}}}, ry{{{cp, 0, sp}, {0, 1, 0}, {-sp, 0, cp}}},
      rx{{{1, 0, 0}, {0, cr, -sr}, {0, sr, cr}}};
  return mul(rz, mul(ry, rx));
}

const char* kRcam = "0 -1 0 0 0 -1 1 0 0";

constexpr int kMaxOutliers = 1;
constexpr double kHorizontalAlertM = 1.0, kVerticalAlertM = 0.5;

std::string robot_node_config(std::int32_t id, int n_robots, const std::array<double, 3>& base,
                              const FlightOptions& opt) {
  std::string mates;
  for (std::int32_t k = 1; k <= n_robots; ++k)
    if (k != id) mates += "teammate = " + std::to_string(k) + " " + std::to_string(k) + "\n";
  char conf[4096];
  std::snprintf(
      conf, sizeof conf,
      "boundloc-node 1\n"
      "# bundled flight, robot %d of %d (generated by boundloc-flight-gen --seed %u --robots %d%s)\n"
      "robot_id = %d\nuwb_node = %d\n%sbase_node = 0\n"
      "base_position = %.9g %.9g %.9g\nbase_bound_m = 0.005\n"
      "uwb_port = /dev/ttyUSB0 921600\nautopilot_port = /dev/ttyACM0 921600\ncoop_port = /dev/ttyUSB1 115200\n"
      "coop_clock_drift_ppm = 100\n"
      "camera = folder:frames\ncamera_time = source\n"
      "calibration = calibration.yaml\nlandmarks = landmarks.txt\n"
      "camera_rotation = %s\ncamera_translation = 0 0 0\n"
      "pixel_bound_px = 1.5\nrefine_edges = 0\n"
      "range_bound_m = %.3g\nattitude_bound_rad = %.3g\naltitude_bound_m = %.3g\naltitude = local_up\n"
      "prior = -3.6 3.6 -4 4 0 2.5 -0.3 0.3 -0.3 0.3 -3.1416 3.1416\n"
      "max_speed_mps = 1.0\nmax_vertical_speed_mps = 0.5\nmax_angular_rate_rps = 0.5\n"
      "track = 1\ntrack_max_speed_h_mps = 1.0\ntrack_max_speed_v_mps = 0.5\ntrack_max_yaw_rate_dps = 35\n"
      "max_age_ms = 300\nmax_latency_ms = 30\n"
      "frame_period_ms = %.6g\nbudget_fraction = 0.5\nepsilon_m = 0.05\nepsilon_yaw_rad = 0.02\n"
      "max_outliers = %d\n"
      "horizontal_alert_limit_m = %.3g\nvertical_alert_limit_m = %.3g\n"
      "log = -\n",
      id, n_robots, opt.seed, n_robots, opt.faults ? "" : " --no-faults", id, id, mates.c_str(), base[0], base[1],
      base[2], kRcam, kRangeBound, kAttBound, kAltBound, opt.frame_period_s * 1000.0, kMaxOutliers, kHorizontalAlertM,
      kVerticalAlertM);
  return conf;
}

/// Topic of robot id's device ("uwb", "autopilot", "front"): robot 1 keeps the one-node names.
std::string robot_topic(std::int32_t id, const std::string& prefix, const std::string& dev) {
  return id == 1 ? prefix + dev : prefix + "robot" + std::to_string(id) + "/" + dev;
}

bool active(const std::vector<FaultLabel>& faults, const char* kind, std::int32_t robot, const char* meas,
            std::int32_t other, double t_s, double* mag = nullptr) {
  for (const FaultLabel& f : faults)
    if (f.kind == kind && (f.robot == robot || f.robot == 0) && (meas == nullptr || f.measurement == meas) &&
        (other < 0 || f.other == other) && t_s >= f.start_s && t_s < f.end_s) {
      if (mag != nullptr) *mag = f.magnitude;
      return true;
    }
  return false;
}

}  // namespace

std::string frame_period_error(double frame_period_s) {
  // Any other period would put a frame only where the two grids meet (0.033 s gave one
  // frame in 0.33 s).
  const double ticks = frame_period_s * 100.0;
  if (std::isfinite(ticks) && ticks >= 1.0 && std::fabs(ticks - std::round(ticks)) <= 1e-9) return {};
  return std::to_string(frame_period_s) + " s is not a multiple of 0.01 s (frames are on the 100 Hz sample tick)";
}

bool write_flight(const std::string& mcap_path, const std::string& data_dir, const FlightOptions& opt,
                  std::string& err) {
  if (opt.robots < 2 || opt.robots > 3) {
    err = "robots: 2 or 3";
    return false;
  }
  if (const std::string why = frame_period_error(opt.frame_period_s); !why.empty()) {
    err = "frame period: " + why;
    return false;
  }
  const int n_robots = opt.robots;
  const std::vector<FaultLabel> faults = scripted_faults(opt);
  sim::ArenaConfig arena;
  if (!sim::load_miluv_arena(opt.arena_dir, arena, err)) return false;
  bc::LandmarkMap all, map, surveyed;
  if (!sim::arena_landmark_map(arena, "0", 0.16, 0.005, 0.02, all, err)) return false;
  for (const bc::TagSurvey& t : all.tags())
    if (t.p_w[2] > 0.5) {  // wall tags only (13 tags, 52 corner landmarks)
      (void)map.add(t);
      bc::TagSurvey s = t;
      double off = 0;
      if (active(faults, "tag_survey", 0, nullptr, static_cast<std::int32_t>(t.id), 0.0, &off))
        for (int i = 0; i < 3; ++i)
          s.p_w[static_cast<std::size_t>(i)] += off * t.R_w_tag[static_cast<std::size_t>(i)][0];
      (void)surveyed.add(s);
    }
  map.set_family(all.family());
  surveyed.set_family(all.family());
  const bc::CameraModel cam = arena.camera;
  const auto& anchors = arena.anchor_constellations.at("0");
  const std::array<double, 3> base = anchors.at(0);
  auto clock_off_us = [&](std::int32_t id) {
    double m = 0;
    return active(faults, "clock_offset", id, nullptr, -1, 0.0, &m) ? static_cast<std::int64_t>(std::llround(m * 1e6))
                                                                    : std::int64_t{0};
  };

  // The nodes' files (texts kept in the recording too). The map is the surveyed one.
  const std::string calib_text = platform::camera::format_calibration(cam);
  const std::string map_head =
      "# MILUV arena wall tags (constellation 0, ../shared/data/miluv-config, MIT licence), 0.16 m tags\n";
  const std::string map_text = map_head + sim::format_landmark_map(surveyed);
  const std::string truth_map_text = map_head + sim::format_landmark_map(map);
  std::vector<std::string> confs;
  for (std::int32_t id = 1; id <= n_robots; ++id) confs.push_back(robot_node_config(id, n_robots, base, opt));
  const std::string& conf = confs[0];
  if (!data_dir.empty()) {
    std::filesystem::create_directories(data_dir);
    std::ofstream(data_dir + "/calibration.yaml") << calib_text;
    std::ofstream(data_dir + "/landmarks.txt") << map_text;
    std::ofstream(data_dir + "/node.conf") << conf;
    for (int k = 1; k < n_robots; ++k)
      std::ofstream(data_dir + "/node" + std::to_string(k + 1) + ".conf") << confs[static_cast<std::size_t>(k)];
  }
  // The scene/assembler entries for the generic boundloc-replay (problem files).
  node::NodeConfig nc;
  if (!node::parse_node_config(conf, "", nc, err)) return false;
  Problem scene;
  pipeline::AssemblerConfig acfg;
  if (!node::build_scene(nc, cam, surveyed, scene, acfg, err)) return false;

  mcap::Writer w;
  if (!w.open(mcap_path, "boundloc", "boundloc-flight-gen")) {
    err = "cannot create " + mcap_path;
    return false;
  }
  struct Chans {
    std::uint16_t uwb = 0, ap = 0, cam = 0;
  };
  std::vector<Chans> ch(static_cast<std::size_t>(n_robots));
  for (std::int32_t id = 1; id <= n_robots; ++id) {
    const std::string rid = std::to_string(id);
    Chans& c = ch[static_cast<std::size_t>(id - 1)];
    c.uwb = w.add_channel(
        robot_topic(id, replay::kSerialPrefix, "uwb"), replay::kSerialEncoding,
        {{"device", id == 1 ? "uwb" : "uwb" + rid}, {"protocol", "nlink"}, {"baud", "921600"}, {"robot", rid}});
    c.ap = w.add_channel(robot_topic(id, replay::kSerialPrefix, "autopilot"), replay::kSerialEncoding,
                         {{"device", id == 1 ? "autopilot" : "autopilot" + rid},
                          {"protocol", "mavlink"},
                          {"baud", "921600"},
                          {"robot", rid}});
    c.cam =
        w.add_channel(robot_topic(id, replay::kCameraPrefix, "front"), replay::kImageEncoding,
                      {{"width", std::to_string(cam.width)}, {"height", std::to_string(cam.height)}, {"robot", rid}});
  }
  // Robot 2's messages as robot 1's radio receives them: robot 1's node replayed alone
  // (boundloc-node on the recording, tests/integration/node). The team replay ignores it:
  // there the nodes send their own messages to each other.
  const std::uint16_t ch_coop = w.add_channel(
      replay::kSerialPrefix + "coop", replay::kSerialEncoding,
      {{"device", "coop"}, {"protocol", "coop"}, {"baud", "115200"}, {"robot", "1"}, {"role", "recorded_teammates"}});
  const std::uint16_t ch_truth = w.add_channel(replay::kTruthTopic, "json");
  w.write_metadata(replay::kConfigMetadata,
                   {{"scene", scene_json_text(scene)}, {"assembler", assembler_json_text(acfg, opt.frame_period_s)}});
  std::string ids;
  for (std::int32_t id = 1; id <= n_robots; ++id) ids += (id > 1 ? " " : "") + std::to_string(id);
  w.write_metadata("boundloc.flight", {{"node_config", conf},
                                       {"calibration", calib_text},
                                       {"landmarks", map_text},
                                       {"seed", std::to_string(opt.seed)},
                                       {"robots", ids}});
  for (std::int32_t id = 1; id <= n_robots; ++id)
    w.write_metadata("boundloc.flight.robot" + std::to_string(id),
                     {{"node_config", confs[static_cast<std::size_t>(id - 1)]},
                      {"uwb_topic", robot_topic(id, replay::kSerialPrefix, "uwb")},
                      {"autopilot_topic", robot_topic(id, replay::kSerialPrefix, "autopilot")},
                      {"camera_topic", robot_topic(id, replay::kCameraPrefix, "front")},
                      {"clock_offset_us", std::to_string(clock_off_us(id))}});
  w.write_metadata("boundloc.faults", {{"faults", faults_json(faults, kStartUs)}, {"landmarks_truth", truth_map_text}});

  std::mt19937 rng(opt.seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::multimap<std::uint64_t, std::pair<std::uint16_t, std::vector<std::uint8_t>>> ev;
  std::map<std::uint16_t, std::uint64_t> busy_until;  // a UART carries one frame after the other
  auto put = [&](std::uint64_t t_us, std::uint16_t c, const std::uint8_t* b, std::size_t n) {
    std::size_t i = 0;
    std::uint64_t dt = 0;
    if (busy_until[c] >= t_us) t_us = busy_until[c] + 10;
    while (i < n) {  // a UART read returns what arrived: pieces a few tens of µs apart
      const std::size_t k = std::min<std::size_t>(n - i, 1 + rng() % 32);
      ev.emplace(t_us + dt, std::make_pair(c, std::vector<std::uint8_t>(b + i, b + i + k)));
      i += k;
      dt += 40;
    }
    busy_until[c] = t_us + dt;
  };
  sim::FrameRenderer renderer(cam, map.family());
  if (!renderer.ok()) {
    err = "renderer: " + renderer.error();
    return false;
  }
  const Camera& pc = scene.camera;
  std::uint8_t buf[std::max<std::size_t>(600, codec::kCoopMaxFrame)];
  std::array<std::uint8_t, codec::kMavMaxPayload> pl{};
  std::array<std::uint8_t, 3> seq{};
  const std::uint64_t end_us = kStartUs + static_cast<std::uint64_t>(opt.seconds * 1e6);
  const std::uint64_t frame_us = static_cast<std::uint64_t>(std::llround(opt.frame_period_s * 1e6));
  auto rclock = [&](std::int32_t id, std::uint64_t t) {  // robot id's clock at log time t
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(t) + clock_off_us(id));
  };
  for (std::uint64_t t = kStartUs; t < end_us; t += 10'000) {  // 100 Hz tick
    const double ts = static_cast<double>(t - kStartUs) * 1e-6;
    const std::uint64_t tick = (t - kStartUs) / 10'000;
    for (std::int32_t id = 1; id <= n_robots; ++id) {
      const Chans& c = ch[static_cast<std::size_t>(id - 1)];
      const Pose6 r = robot_pose(id, ts);
      const std::uint64_t tr = rclock(id, t);
      std::uint8_t& sq = seq[static_cast<std::size_t>(id - 1)];
      const std::uint8_t sys = static_cast<std::uint8_t>(id);
      const std::uint64_t dphase = static_cast<std::uint64_t>(id - 1) * 130;  // the robots' UARTs are not in step
      if (tick % 2 == 0) {  // ATTITUDE 50 Hz (NED: roll, -pitch, -yaw with h0 = 0)
        const codec::MavAttitude a{static_cast<std::uint32_t>(tr / 1000),
                                   static_cast<float>(r.roll + kAttNoise * U(rng)),
                                   static_cast<float>(-(r.pitch + kAttNoise * U(rng))),
                                   static_cast<float>(-wrap(r.yaw + 0.05 * U(rng))),
                                   0,
                                   0,
                                   0};
        put(t + 800 + dphase, c.ap, buf,
            codec::encode_mav_v2(codec::mavmsg::kAttitude, std::span(pl).first(codec::pack(a, pl)), {sq++, sys, 1},
                                 buf));
      }
      if (tick % 5 == 1) {  // ALTITUDE 20 Hz, altitude_local = z (up)
        codec::MavAltitude al;
        al.time_usec = tr;
        al.altitude_local = static_cast<float>(r.z + kAltNoise * U(rng));
        al.altitude_relative = al.altitude_local;
        al.altitude_monotonic = al.altitude_local;
        al.altitude_amsl = al.altitude_local + 100.0f;
        al.bottom_clearance = -1.0f;
        put(t + 900 + dphase, c.ap, buf,
            codec::encode_mav_v2(codec::mavmsg::kAltitude, std::span(pl).first(codec::pack(al, pl)), {sq++, sys, 1},
                                 buf));
      }
      if (tick % 100 == 3) {
        const codec::MavHeartbeat hb{0, 2, 12, 0x81, 4, 3};
        put(t + 700 + dphase, c.ap, buf,
            codec::encode_mav_v2(codec::mavmsg::kHeartbeat, std::span(pl).first(codec::pack(hb, pl)), {sq++, sys, 1},
                                 buf));
      }
      if (tick % 5 == 2) {  // LinkTrack NodeFrame3 20 Hz: the base and every teammate
        std::array<codec::NlinkNodeEntry, 3> e{};
        std::size_t n = 0;
        double nlos = 0;
        const double db = dist(r, base[0], base[1], base[2]) + kRangeNoise * U(rng) +
                          (active(faults, "uwb_nlos", id, "base_range", -1, ts, &nlos) ? nlos : 0.0);
        e[n++] = {0, 0, static_cast<std::int32_t>(std::lround(db * 1000.0)), 170, 160};
        for (std::int32_t k = 1; k <= n_robots; ++k) {
          if (k == id) continue;
          const Pose6 o = robot_pose(k, ts);
          nlos = 0;
          const double d = dist(r, o.x, o.y, o.z) + kRangeNoise * U(rng) +
                           (active(faults, "uwb_nlos", id, "inter_range", k, ts, &nlos) ? nlos : 0.0);
          e[n++] = {2, static_cast<std::uint8_t>(k), static_cast<std::int32_t>(std::lround(d * 1000.0)), 172, 161};
        }
        codec::NlinkNodeFrame3 nf;
        nf.role = 2;
        nf.id = static_cast<std::uint8_t>(id);
        nf.local_time_ms = static_cast<std::uint32_t>(tr / 1000);
        nf.system_time_ms = nf.local_time_ms;
        nf.voltage_mv = 5000;
        nf.entries = std::span<const codec::NlinkNodeEntry>(e.data(), n);
        put(t + 1000 + dphase, c.uwb, buf, codec::encode_nlink_node_frame3(nf, buf));
      }
    }
    if ((t - kStartUs) % frame_us == 0) {
      // Truth of every robot, then each camera's frame rendered from its true pose at its exposure time.
      std::string s = "{\"robots\":[";
      for (std::int32_t id = 1; id <= n_robots; ++id) {
        const Pose6 r = robot_pose(id, ts);
        char tj[256];
        std::snprintf(tj, sizeof tj,
                      "%s{\"id\":%d,\"x\":%.9g,\"y\":%.9g,\"z\":%.9g,\"roll\":%.9g,\"pitch\":%.9g,\"yaw\":%.9g}",
                      id > 1 ? "," : "", id, r.x, r.y, r.z, r.roll, r.pitch, wrap(r.yaw));
        s += tj;
      }
      s += "]}";
      ev.emplace(t, std::make_pair(ch_truth, std::vector<std::uint8_t>(s.begin(), s.end())));
      for (std::int32_t id = 1; id <= n_robots; ++id) {
        if (active(faults, "camera_dropout", id, nullptr, -1, ts)) continue;
        const Pose6 r = robot_pose(id, ts);
        const M3 Rwr = rot_w_r(r);
        sim::CameraPose cp;
        M3 Rc{};
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) Rc[i][j] = pc.R_cam_robot[static_cast<std::size_t>(3 * i + j)];
        M3 RwrT{};
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) RwrT[i][j] = Rwr[j][i];
        cp.R_cam_w = mul(Rc, RwrT);
        const double p[3] = {r.x, r.y, r.z};
        for (int i = 0; i < 3; ++i)
          cp.t_cam_w[i] = pc.t_cam_robot[static_cast<std::size_t>(i)] -
                          (cp.R_cam_w[i][0] * p[0] + cp.R_cam_w[i][1] * p[1] + cp.R_cam_w[i][2] * p[2]);
        sim::RenderSettings rs;
        rs.supersample = opt.supersample;
        rs.gain = 0.9 + 0.2 * (0.5 + 0.5 * std::sin(0.7 * ts + id));
        rs.gradient = 0.2;
        rs.gradient_angle_rad = 0.3 * ts + id;
        rs.blur_sigma_px = 0.6;
        rs.noise_sigma = 1.5;
        rs.seed = opt.seed * 100000u + static_cast<std::uint32_t>(tick) + 7919u * static_cast<std::uint32_t>(id - 1);
        cv::Mat img;
        std::vector<sim::TagTruth> truth;
        renderer.render(cp, map.tags(), rs, img, truth);  // the true tag positions
        std::vector<std::uint8_t> jpg;
        if (!cv::imencode(".jpg", img, jpg, {cv::IMWRITE_JPEG_QUALITY, opt.jpeg_quality})) {
          err = "JPEG encoding failed";
          return false;
        }
        ev.emplace(t, std::make_pair(ch[static_cast<std::size_t>(id - 1)].cam, std::move(jpg)));
      }
    }
    if ((t - kStartUs + 10'000) % frame_us == 0 && !active(faults, "coop_link_loss", 1, nullptr, -1, ts)) {
      // Robot 2's cooperative message for robot 1's node alone: measured 5 ms before the
      // next frame, sent 1 ms later, received 3 ms before the frame, on robot 2's clock; it
      // echoes robot 1's message of the previous frame.
      const std::uint64_t te = t + 5'000;
      const double tes = static_cast<double>(te - kStartUs) * 1e-6;
      const Pose6 q = robot2_pose(tes);
      const Pose6 q1 = robot1_pose(tes);
      codec::CoopMessage m;
      m.robot_id = 2;
      m.seq = static_cast<std::uint16_t>(tick);
      m.t_epoch_us = rclock(2, te);
      m.has_attitude = true;
      const double er = kAttNoise * U(rng), ep = kAttNoise * U(rng);
      m.roll_rad = Interval(q.roll + er - kAttBound, q.roll + er + kAttBound);
      m.pitch_rad = Interval(q.pitch + ep - kAttBound, q.pitch + ep + kAttBound);
      m.yaw_rad = Interval(-M_PI, M_PI);
      m.has_altitude = true;
      const double ez = kAltNoise * U(rng);
      m.z_m = Interval(q.z + ez - kAltBound, q.z + ez + kAltBound);
      m.has_base_range = true;
      double nlos = 0;
      const double db = dist(q, base[0], base[1], base[2]) + kRangeNoise * U(rng) +
                        (active(faults, "uwb_nlos", 2, "base_range", -1, tes, &nlos) ? nlos : 0.0);
      m.base_range_m = Interval(db - kRangeBound, db + kRangeBound);
      nlos = 0;
      const double d12 = dist(q, q1.x, q1.y, q1.z) + kRangeNoise * U(rng) +
                         (active(faults, "uwb_nlos", 2, "inter_range", 1, tes, &nlos) ? nlos : 0.0);
      (void)m.ranges.push_back({1, Interval(d12 - kRangeBound, d12 + kRangeBound), 0});
      m.t_send_us = rclock(2, te + 1'000);
      const std::uint64_t f1 = t + 10'000 - frame_us;  // robot 1's previous frame
      (void)m.echoes.push_back({1, static_cast<std::uint16_t>((f1 - kStartUs) / frame_us), f1 + kR1SendAfterFrameUs,
                                rclock(2, f1 + kR1SendAfterFrameUs + kR1TransitUs)});
      put(t + 7000, ch_coop, buf, codec::encode_coop(m, buf));
    }
  }
  for (const auto& [t, cb] : ev) w.write_message(cb.first, t * 1000u, cb.second.data(), cb.second.size());
  if (!w.close()) {
    err = "write error on " + mcap_path;
    return false;
  }
  return true;
}

}  // namespace boundloc::flight
