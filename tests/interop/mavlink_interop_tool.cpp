// SPDX-License-Identifier: Apache-2.0
// Helper for the node-mavlink interoperability check (tests/ci.d/51-npm-interop.sh):
//   mavlink_interop_tool encode OUT.bin OUT.json [SEED]  frames we encode + their field values
//   mavlink_interop_tool decode IN.bin OUT.json          what our decoder makes of frames
//   mavlink_interop_tool coop OUT.bin OUT.json           signed cooperative frames, their offsets and key
// Field names follow node-mavlink (camelCase); 64-bit integers are strings.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "boundloc/codec/coop.hpp"
#include "boundloc/codec/mavlink.hpp"
#include "boundloc/codec/sha256.hpp"
#include "boundloc/integrity.hpp"

using namespace boundloc;
using namespace boundloc::codec;
using nlohmann::json;

namespace {

std::array<std::uint8_t, 32> key() {
  Sha256 h;
  const std::string s = "boundloc-test";
  h.update(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()));
  return h.finish();
}

json fl(float f) { return std::isnan(f) ? json("NaN") : json(static_cast<double>(f)); }

json fields(std::uint32_t msgid, const MavFrame& f) {
  json j;
  switch (msgid) {
    case mavmsg::kHeartbeat: {
      const auto m = unpack_heartbeat(f);
      j = {{"customMode", m.custom_mode},     {"type", m.type},
           {"autopilot", m.autopilot},        {"baseMode", m.base_mode},
           {"systemStatus", m.system_status}, {"mavlinkVersion", m.mavlink_version}};
      break;
    }
    case mavmsg::kAttitude: {
      const auto m = unpack_attitude(f);
      j = {{"timeBootMs", m.time_boot_ms}, {"roll", fl(m.roll)},
           {"pitch", fl(m.pitch)},         {"yaw", fl(m.yaw)},
           {"rollspeed", fl(m.rollspeed)}, {"pitchspeed", fl(m.pitchspeed)},
           {"yawspeed", fl(m.yawspeed)}};
      break;
    }
    case mavmsg::kDistanceSensor: {
      const auto m = unpack_distance_sensor(f);
      j = {{"timeBootMs", m.time_boot_ms},
           {"minDistance", m.min_distance},
           {"maxDistance", m.max_distance},
           {"currentDistance", m.current_distance},
           {"type", m.type},
           {"id", m.id},
           {"orientation", m.orientation},
           {"covariance", m.covariance},
           {"horizontalFov", fl(m.horizontal_fov)},
           {"verticalFov", fl(m.vertical_fov)},
           {"quaternion", {fl(m.quaternion[0]), fl(m.quaternion[1]), fl(m.quaternion[2]), fl(m.quaternion[3])}},
           {"signalQuality", m.signal_quality}};
      break;
    }
    case mavmsg::kAltitude: {
      const auto m = unpack_altitude(f);
      j = {{"timeUsec", std::to_string(m.time_usec)},     {"altitudeMonotonic", fl(m.altitude_monotonic)},
           {"altitudeAmsl", fl(m.altitude_amsl)},         {"altitudeLocal", fl(m.altitude_local)},
           {"altitudeRelative", fl(m.altitude_relative)}, {"altitudeTerrain", fl(m.altitude_terrain)},
           {"bottomClearance", fl(m.bottom_clearance)}};
      break;
    }
    case mavmsg::kVisionPositionEstimate: {
      const auto m = unpack_vision_position_estimate(f);
      json cov = json::array();
      for (float c : m.covariance) cov.push_back(fl(c));
      j = {{"usec", std::to_string(m.usec)},
           {"x", fl(m.x)},
           {"y", fl(m.y)},
           {"z", fl(m.z)},
           {"roll", fl(m.roll)},
           {"pitch", fl(m.pitch)},
           {"yaw", fl(m.yaw)},
           {"covariance", cov},
           {"resetCounter", m.reset_counter}};
      break;
    }
    case mavmsg::kOdometry: {
      const auto m = unpack_odometry(f);
      json pc = json::array(), vc = json::array();
      for (float c : m.pose_covariance) pc.push_back(fl(c));
      for (float c : m.velocity_covariance) vc.push_back(fl(c));
      j = {{"timeUsec", std::to_string(m.time_usec)},
           {"x", fl(m.x)},
           {"y", fl(m.y)},
           {"z", fl(m.z)},
           {"q", {fl(m.q[0]), fl(m.q[1]), fl(m.q[2]), fl(m.q[3])}},
           {"vx", fl(m.vx)},
           {"yawspeed", fl(m.yawspeed)},
           {"poseCovariance", pc},
           {"velocityCovariance", vc},
           {"frameId", m.frame_id},
           {"childFrameId", m.child_frame_id},
           {"resetCounter", m.reset_counter},
           {"estimatorType", m.estimator_type},
           {"quality", m.quality}};
      break;
    }
    default: break;
  }
  return j;
}

json describe(const MavFrame& f) {
  return {{"msgid", f.msgid}, {"version", f.version}, {"signed", f.is_signed},       {"seq", f.seq},
          {"sysid", f.sysid}, {"compid", f.compid},   {"fields", fields(f.msgid, f)}};
}

struct Sink : MavlinkSink {
  json out = json::array();
  void on_frame(const MavFrame& f) noexcept override {
    json d = describe(f);
    d["signatureVerified"] = f.signature_verified;
    out.push_back(d);
  }
};

int encode(const std::string& bin, const std::string& js, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f);
  std::vector<std::uint8_t> bytes;
  json exp = json::array();
  std::array<std::uint8_t, kMavMaxPayload> p{};
  std::uint8_t out[kMavMaxFrame];
  std::uint8_t seq = 0;
  MavSigning sg;
  sg.key = key();
  sg.link_id = 3;
  auto emit = [&](std::uint32_t id, std::size_t n, int kind) {
    sg.timestamp += 1 + rng() % 1000;  // strictly increasing, as signing requires
    const MavHeader h{seq++, 1, 197};
    std::size_t len = kind == 1   ? encode_mav_v1(id, std::span(p).first(n), h, out)
                      : kind == 2 ? encode_mav_v2_signed(id, std::span(p).first(n), h, sg, out)
                                  : encode_mav_v2(id, std::span(p).first(n), h, out);
    MavlinkConfig cfg;
    MavlinkDecoder d(cfg);
    Sink s;
    d.feed(std::span<const std::uint8_t>(out, len), 0, s);  // our own view of what we sent
    exp.push_back(s.out.at(0));
    bytes.insert(bytes.end(), out, out + len);
  };
  for (int i = 0; i < 40; ++i) {
    emit(mavmsg::kHeartbeat,
         pack(MavHeartbeat{static_cast<std::uint32_t>(rng()), 18, 8, static_cast<std::uint8_t>(rng()), 4, 3}, p),
         i % 5 == 0 ? 2 : 0);
    emit(mavmsg::kAttitude,
         pack(MavAttitude{static_cast<std::uint32_t>(rng()), u(rng), u(rng), u(rng), i % 2 ? 0.0f : u(rng), 0, 0}, p),
         i % 4 == 0 ? 1 : 0);
    MavDistanceSensor ds;
    ds.time_boot_ms = static_cast<std::uint32_t>(rng());
    ds.min_distance = 10;
    ds.max_distance = 1200;
    ds.current_distance = static_cast<std::uint16_t>(rng() % 1200);
    ds.orientation = 25;
    ds.covariance = 255;
    ds.horizontal_fov = i % 3 ? 0.0f : u(rng);
    ds.quaternion = {1, 0, 0, 0};
    ds.signal_quality = static_cast<std::uint8_t>(i % 3 ? 0 : 90);
    emit(mavmsg::kDistanceSensor, pack(ds, p), 0);
    emit(mavmsg::kAltitude,
         pack(MavAltitude{static_cast<std::uint64_t>(rng()) * 1000u, u(rng), u(rng), u(rng), u(rng), -1001.0f, u(rng)},
              p),
         0);
    const double c = u(rng);
    const std::array<Interval, 6> hull = {Interval(c, c + 0.3),  Interval(-c, -c + 0.1), Interval(1.4, 1.6),
                                          Interval(-0.02, 0.02), Interval(-0.01, 0.03),  Interval(0.5, 0.9)};
    auto v =
        vision_position_from_domain(hull, 1'000'000u + static_cast<std::uint64_t>(i), static_cast<std::uint8_t>(i));
    if (i % 7 == 0) v.covariance[0] = std::nanf("");
    emit(mavmsg::kVisionPositionEstimate, pack(v, p), 0);
    // ODOMETRY from a domain's integrity: quality 1..100, -1 when flagged or empty.
    RobotResult rr;
    rr.hull = PoseBox(hull);
    const Pose est{c + 0.1, -c + 0.05, 1.5, 0.0, 0.01, 0.7};
    const AlertLimits lim{i % 3 == 0 ? 0.1 : 2.0, 1.0, 1.0};
    const Integrity in = integrity_of(rr, est, lim, i % 11 != 5);
    emit(mavmsg::kOdometry, pack(odometry_from_integrity(est, in, 3'000'000u + static_cast<std::uint64_t>(i), 0), p),
         i % 2 == 0 ? 2 : 0);
  }
  std::ofstream(bin, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  std::ofstream(js) << exp.dump(1) << "\n";
  return 0;
}

int decode(const std::string& bin, const std::string& js) {
  std::ifstream f(bin, std::ios::binary);
  const std::vector<std::uint8_t> b{std::istreambuf_iterator<char>(f), {}};
  MavlinkConfig cfg;
  cfg.has_key = true;
  cfg.key = key();
  MavlinkDecoder d(cfg);
  Sink s;
  for (std::size_t i = 0; i < b.size(); i += 17)  // arbitrary chunking
    d.feed(std::span<const std::uint8_t>(b.data() + i, std::min<std::size_t>(17, b.size() - i)), 0, s);
  json out = {{"frames", s.out},
              {"counters",
               {{"frames_ok", d.counters().frames_ok},
                {"bad_checksum", d.counters().bad_checksum},
                {"bad_signature", d.bad_signature()},
                {"replayed", d.replayed()},
                {"bytes_skipped", d.counters().bytes_skipped}}}};
  std::ofstream(js) << out.dump(1) << "\n";
  return 0;
}

// Signed cooperative frames (team key = the MAVLink test key) for an independent HMAC check.
int coop(const std::string& bin, const std::string& js) {
  std::mt19937 rng(5);
  std::vector<std::uint8_t> bytes;
  json frames = json::array();
  CoopSigning sg;
  sg.key = key();
  sg.link_id = 2;
  sg.timestamp = 31561920000000ull;
  std::uint8_t out[kCoopMaxSignedFrame];
  for (int i = 0; i < 20; ++i) {
    CoopMessage m;
    m.robot_id = static_cast<std::uint8_t>(1 + i % 3);
    m.seq = static_cast<std::uint16_t>(i);
    m.t_epoch_us = 1'000'000u * static_cast<std::uint64_t>(i);
    m.has_altitude = true;
    m.z_m = Interval(1.0, 1.0 + 0.01 * (rng() % 10));
    (void)m.ranges.resize(static_cast<std::uint8_t>(rng() % 3));
    for (std::size_t k = 0; k < m.ranges.size(); ++k)
      m.ranges[k] = {static_cast<std::uint8_t>(k), Interval(2.0, 2.2), -1};
    sg.timestamp += 1 + rng() % 5000;
    const std::size_t n = encode_coop_signed(m, sg, out);
    frames.push_back({{"offset", bytes.size()}, {"length", n}, {"timestamp", std::to_string(sg.timestamp)}});
    bytes.insert(bytes.end(), out, out + n);
  }
  std::ofstream(bin, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  json k = json::array();
  for (std::uint8_t b : key()) k.push_back(b);
  std::ofstream(js) << json{{"key", k}, {"frames", frames}}.dump(1) << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 4 && std::string(argv[1]) == "encode")
    return encode(argv[2], argv[3], argc > 4 ? static_cast<unsigned>(std::atoi(argv[4])) : 1);
  if (argc == 4 && std::string(argv[1]) == "decode") return decode(argv[2], argv[3]);
  if (argc == 4 && std::string(argv[1]) == "coop") return coop(argv[2], argv[3]);
  std::fprintf(
      stderr,
      "usage: mavlink_interop_tool encode OUT.bin OUT.json [SEED] | decode IN.bin OUT.json | coop OUT.bin OUT.json\n");
  return 2;
}
