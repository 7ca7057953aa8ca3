// SPDX-License-Identifier: Apache-2.0
#include "synth.hpp"

#include <cmath>
#include <map>
#include <random>
#include <vector>

#include <nlohmann/json.hpp>

#include "boundloc/codec/benewake.hpp"
#include "boundloc/codec/coop.hpp"
#include "boundloc/codec/mavlink.hpp"
#include "boundloc/codec/nlink.hpp"
#include "mcap.hpp"
#include "recording.hpp"

namespace boundloc::replay {

SynthTruth synth_robot1(double t) { return {2.0 + std::cos(0.2 * t), 3.0 + std::sin(0.2 * t), 1.5, 0.02, -0.01, 0.3}; }
SynthTruth synth_robot2() { return {-1.0, 2.0, 1.2, 0.0, 0.01, -0.5}; }

namespace {

double dist(double ax, double ay, double az, double bx, double by, double bz) {
  return std::sqrt((ax - bx) * (ax - bx) + (ay - by) * (ay - by) + (az - bz) * (az - bz));
}

const char* kScene = R"({
  "format": "boundloc-problem/1",
  "camera": {"fx": 550, "fy": 550, "cx": 320, "cy": 240, "width": 640, "height": 480,
             "R_cam_robot": [[0,-1,0],[0,0,-1],[1,0,0]], "t_cam_robot": [0,0,0]},
  "base_station": {"position": [[0,0],[0,0],[0,0]]},
  "landmarks": [{"id": 7, "position": [[-1.501,-1.499],[7.999,8.001],[1.199,1.201]]}],
  "robots": [
    {"id": 1, "prior": {"x": [-10,10], "y": [-10,10], "z": [0,5], "roll": [-0.5,0.5], "pitch": [-0.5,0.5], "yaw": [-3.2,3.2]}},
    {"id": 2, "prior": {"x": [-10,10], "y": [-10,10], "z": [0,5], "roll": [-0.5,0.5], "pitch": [-0.5,0.5], "yaw": [-3.2,3.2]}}
  ],
  "solver": {"epsilon": 0.05}
})";

const char* kAssembler = R"({
  "self_robot": 1, "base_node": 0, "epoch_period_ms": 100, "max_age_ms": 150, "max_latency_ms": 2,
  "max_speed_mps": 1.0, "max_vertical_speed_mps": 0.5, "max_angular_rate_rps": 0.5,
  "robots": [
    {"id": 1, "uwb_node": 1, "attitude_bound_rad": 0.01, "altitude": "range_down", "altitude_bound_m": 0.03, "range_bound_m": 0.05},
    {"id": 2, "uwb_node": 2, "attitude_bound_rad": 0.01, "altitude": "local_up", "altitude_bound_m": 0.03, "range_bound_m": 0.05}
  ]
})";

}  // namespace

bool write_synthetic_recording(const std::string& path, double seconds, std::uint32_t seed, std::string& err) {
  mcap::Writer w;
  if (!w.open(path, "boundloc", "boundloc-synth")) {
    err = "cannot create " + path;
    return false;
  }
  const std::uint16_t ch_uwb = w.add_channel(kSerialPrefix + "uwb", kSerialEncoding,
                                             {{"device", "uwb"}, {"protocol", "nlink"}, {"baud", "921600"}});
  const std::uint16_t ch_ap = w.add_channel(kSerialPrefix + "autopilot", kSerialEncoding,
                                            {{"device", "autopilot"}, {"protocol", "mavlink"}, {"baud", "921600"}});
  const std::uint16_t ch_tf = w.add_channel(kSerialPrefix + "lidar", kSerialEncoding,
                                            {{"device", "lidar"}, {"protocol", "benewake"}, {"baud", "115200"}});
  const std::uint16_t ch_coop = w.add_channel(kSerialPrefix + "coop", kSerialEncoding,
                                              {{"device", "coop"}, {"protocol", "coop"}, {"baud", "115200"}});
  (void)w.add_channel(kCameraPrefix + "front", kImageEncoding, {{"width", "640"}, {"height", "480"}});
  const std::uint16_t ch_truth = w.add_channel(kTruthTopic, "json");
  w.write_metadata(kConfigMetadata, {{"scene", kScene}, {"assembler", kAssembler}});

  // Events at their times; bytes of one device at one time are split into reads.
  std::multimap<std::uint64_t, std::pair<std::uint16_t, std::vector<std::uint8_t>>> ev;
  std::mt19937 rng(seed);
  auto put = [&](std::uint64_t t_us, std::uint16_t ch, const std::uint8_t* b, std::size_t n) {
    std::size_t i = 0;
    std::uint64_t dt = 0;
    while (i < n) {  // a UART read returns what arrived: random pieces, a few µs apart
      const std::size_t k = std::min<std::size_t>(n - i, 1 + rng() % 24);
      ev.emplace(t_us + dt, std::make_pair(ch, std::vector<std::uint8_t>(b + i, b + i + k)));
      i += k;
      dt += 50;
    }
  };
  const SynthTruth r2 = synth_robot2();
  const std::uint64_t end_us = kSynthStartUs + static_cast<std::uint64_t>(seconds * 1e6);
  std::uint8_t buf[512];
  std::array<std::uint8_t, codec::kMavMaxPayload> pl{};
  std::uint8_t seq = 0;
  for (std::uint64_t t = kSynthStartUs; t < end_us; t += 10'000) {  // 100 Hz tick
    const double ts = static_cast<double>(t - kSynthStartUs) * 1e-6;
    const SynthTruth r1 = synth_robot1(ts);
    const std::uint64_t tick = (t - kSynthStartUs) / 10'000;
    {  // rangefinder every tick
      const double d = r1.z / (std::cos(r1.roll) * std::cos(r1.pitch));
      codec::BenewakeFrame f{static_cast<std::uint16_t>(std::lround(d * 100.0)), 1500,
                             static_cast<std::uint16_t>((25 + 256) * 8)};
      put(t + 300, ch_tf, buf, codec::encode_benewake(f, buf));
    }
    if (tick % 2 == 0) {  // 50 Hz UWB and attitude
      const codec::NlinkNodeEntry e[2] = {
          {0, 0, static_cast<std::int32_t>(std::lround(dist(r1.x, r1.y, r1.z, 0, 0, 0) * 1000.0)), 170, 160},
          {2, 2, static_cast<std::int32_t>(std::lround(dist(r1.x, r1.y, r1.z, r2.x, r2.y, r2.z) * 1000.0)), 172, 161}};
      codec::NlinkNodeFrame3 nf;
      nf.role = 2;
      nf.id = 1;
      nf.local_time_ms = static_cast<std::uint32_t>(t / 1000);
      nf.system_time_ms = static_cast<std::uint32_t>(t / 1000);
      nf.voltage_mv = 5000;
      nf.entries = e;
      put(t + 1000, ch_uwb, buf, codec::encode_nlink_node_frame3(nf, buf));
      const codec::MavAttitude a{static_cast<std::uint32_t>(t / 1000),
                                 static_cast<float>(r1.roll),
                                 static_cast<float>(-r1.pitch),
                                 static_cast<float>(-r1.yaw),
                                 0,
                                 0,
                                 0};
      put(t + 500, ch_ap, buf,
          codec::encode_mav_v2(codec::mavmsg::kAttitude, std::span(pl).first(codec::pack(a, pl)), {seq++, 1, 1}, buf));
    }
    if (tick % 100 == 0) {
      const codec::MavHeartbeat hb{0, 2, 12, 0x81, 4, 3};
      put(t + 700, ch_ap, buf,
          codec::encode_mav_v2(codec::mavmsg::kHeartbeat, std::span(pl).first(codec::pack(hb, pl)), {seq++, 1, 1},
                               buf));
    }
    if (tick % 10 == 5) {  // teammate's message and the truth at 10 Hz
      codec::CoopMessage m;
      m.robot_id = 2;
      m.seq = static_cast<std::uint16_t>(tick / 10);
      m.t_epoch_us = t - 3000;
      m.has_attitude = true;
      m.roll_rad = Interval(r2.roll - 0.01, r2.roll + 0.01);
      m.pitch_rad = Interval(r2.pitch - 0.01, r2.pitch + 0.01);
      m.yaw_rad = Interval(r2.yaw - 0.2, r2.yaw + 0.2);
      m.has_altitude = true;
      m.z_m = Interval(r2.z - 0.03, r2.z + 0.03);
      m.has_base_range = true;
      const double db = dist(r2.x, r2.y, r2.z, 0, 0, 0);
      m.base_range_m = Interval(db - 0.05, db + 0.05);
      const double d12 = dist(r1.x, r1.y, r1.z, r2.x, r2.y, r2.z);
      (void)m.ranges.push_back({1, Interval(d12 - 0.05, d12 + 0.05), 0});
      // Sent 1 ms after its epoch, echoing robot 1's message sent 50 ms before (10 ms in transit).
      m.t_send_us = t - 2000;
      (void)m.echoes.push_back({1, static_cast<std::uint16_t>(tick / 10), t - 50'000, t - 40'000});
      put(t + 2000, ch_coop, buf, codec::encode_coop(m, buf));
      nlohmann::json tj;
      tj["robots"] = nlohmann::json::array();
      for (const auto& [id, r] : {std::pair<int, SynthTruth>{1, r1}, std::pair<int, SynthTruth>{2, r2}})
        tj["robots"].push_back(
            {{"id", id}, {"x", r.x}, {"y", r.y}, {"z", r.z}, {"roll", r.roll}, {"pitch", r.pitch}, {"yaw", r.yaw}});
      const std::string s = tj.dump();
      w.write_message(ch_truth, t * 1000u, reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
    }
  }
  for (const auto& [t, cb] : ev) w.write_message(cb.first, t * 1000u, cb.second.data(), cb.second.size());
  if (!w.close()) {
    err = "write error on " + path;
    return false;
  }
  return true;
}

}  // namespace boundloc::replay
