// SPDX-License-Identifier: Apache-2.0
#include "recording_check.hpp"

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <map>
#include <numbers>
#include <span>
#include <utility>

#include <nlohmann/json.hpp>

#include "boundloc/codec/mavlink.hpp"
#include "recording.hpp"

namespace boundloc::replay {
namespace {

/// The MAVLink frames completed by each message of one channel.
struct FrameLog : codec::MavlinkSink {
  std::size_t message = 0;  // index of the message being fed
  std::vector<std::pair<std::size_t, codec::MavFrame>> frames;
  void on_frame(const codec::MavFrame& f) noexcept override { frames.emplace_back(message, f); }
};

struct TruthAngles {
  std::uint64_t t_us;
  double pitch, yaw;
};

double arc(double a) { return std::fabs(std::remainder(a, 2.0 * std::numbers::pi)); }

/// Truth (pitch, yaw) of robot id per truth message, by time.
std::vector<TruthAngles> truth_angles(const mcap::Reader& rec, int id) {
  std::vector<TruthAngles> out;
  for (const mcap::Message& m : rec.messages()) {
    if (rec.channels().at(m.channel_id).topic != kTruthTopic) continue;
    const nlohmann::json j = nlohmann::json::parse(m.data.begin(), m.data.end(), nullptr, false);
    if (!j.is_object() || !j.contains("robots") || !j["robots"].is_array()) continue;
    for (const auto& r : j["robots"])
      if (r.is_object() && r.value("id", -1) == id && r.contains("pitch") && r["pitch"].is_number() &&
          r.contains("yaw") && r["yaw"].is_number())
        out.push_back({m.log_time_ns / 1000u, r["pitch"].get<double>(), r["yaw"].get<double>()});
  }
  std::stable_sort(out.begin(), out.end(), [](const TruthAngles& a, const TruthAngles& b) { return a.t_us < b.t_us; });
  return out;
}

/// The truth sample nearest t_us, if one is within 100 ms.
const TruthAngles* nearest(const std::vector<TruthAngles>& v, std::uint64_t t_us) {
  const auto b =
      std::lower_bound(v.begin(), v.end(), t_us, [](const TruthAngles& a, std::uint64_t t) { return a.t_us < t; });
  const TruthAngles* best = nullptr;
  auto dist = [&](const TruthAngles& a) { return a.t_us > t_us ? a.t_us - t_us : t_us - a.t_us; };
  if (b != v.end()) best = &*b;
  if (b != v.begin() && (best == nullptr || dist(*std::prev(b)) < dist(*best))) best = &*std::prev(b);
  return best != nullptr && dist(*best) <= 100000u ? best : nullptr;
}

}  // namespace

RecordingCheck check_recording(const mcap::Reader& rec, std::uint64_t epoch_period_us, int self_robot) {
  RecordingCheck out;
  // Rule 3: a boundloc.config with both entries.
  for (const mcap::Metadata& md : rec.metadata()) {
    if (md.name != kConfigMetadata) continue;
    for (const char* e : {"scene", "assembler"})
      if (md.entries.find(e) == md.entries.end()) {
        out.error =
            "metadata " + kConfigMetadata + ": no \"" + e +
            "\" entry (rule 3 of recording.hpp: both \"scene\" and \"assembler\" are needed to assemble epochs)";
        return out;
      }
  }
  // Rule 1: per serial channel, log times in file order never decrease.
  std::map<std::uint16_t, std::vector<const mcap::Message*>> serial;
  for (const mcap::Message& m : rec.messages()) {
    const mcap::Channel& ch = rec.channels().at(m.channel_id);
    if (ch.message_encoding != kSerialEncoding) continue;
    auto& v = serial[m.channel_id];
    if (!v.empty() && m.log_time_ns < v.back()->log_time_ns) {
      out.error = "channel " + ch.topic + ": message " + std::to_string(v.size()) + " has log_time " +
                  std::to_string(m.log_time_ns) + " ns, before message " + std::to_string(v.size() - 1) + "'s " +
                  std::to_string(v.back()->log_time_ns) +
                  " ns (rule 1 of recording.hpp: log times never decrease within a serial channel; the replay "
                  "would reorder its bytes)";
      return out;
    }
    v.push_back(&m);
  }
  // Rule 2: epochs before the first serial message.
  if (epoch_period_us > 0 && !rec.messages().empty()) {
    const mcap::Message* first = &rec.messages().front();
    std::size_t first_index = 0;
    std::map<std::uint16_t, std::size_t> index;
    for (const mcap::Message& m : rec.messages()) {
      const std::size_t i = index[m.channel_id]++;
      if (m.log_time_ns < first->log_time_ns) first = &m, first_index = i;
    }
    std::uint64_t t_serial_ns = ~std::uint64_t{0};
    for (const auto& [id, v] : serial) t_serial_ns = std::min(t_serial_ns, v.front()->log_time_ns);
    const std::uint64_t t0_us = first->log_time_ns / 1000u;
    const std::string origin = rec.channels().at(first->channel_id).topic + " message " + std::to_string(first_index);
    if (serial.empty()) {
      out.warnings.push_back("no serial channel: every epoch is without measurements (rule 2 of recording.hpp)");
    } else if (const std::uint64_t n = (t_serial_ns / 1000u - t0_us) / epoch_period_us; n > 0) {
      out.warnings.push_back(std::to_string(n) + " epochs before the first serial message, at " +
                             std::to_string(t_serial_ns) +
                             " ns (rule 2 of recording.hpp: epochs count from the first "
                             "message of any topic, here " +
                             origin + " at " + std::to_string(first->log_time_ns) + " ns)");
    }
  }
  // Rules 4 and 5, on the MAVLink channels.
  const std::vector<TruthAngles> self_truth =
      self_robot >= 0 ? truth_angles(rec, self_robot) : std::vector<TruthAngles>{};
  for (const auto& [id, msgs] : serial) {
    const mcap::Channel& ch = rec.channels().at(id);
    const auto p = ch.metadata.find("protocol");
    if (p == ch.metadata.end() || p->second != "mavlink") continue;
    // A channel's "robot" metadata names whose autopilot it is (team recordings).
    const auto rb = ch.metadata.find("robot");
    const int robot = rb == ch.metadata.end() ? self_robot : std::atoi(rb->second.c_str());
    const std::vector<TruthAngles> own_truth =
        robot == self_robot || self_robot < 0 ? std::vector<TruthAngles>{} : truth_angles(rec, robot);
    const std::vector<TruthAngles>& truth = robot == self_robot || self_robot < 0 ? self_truth : own_truth;
    codec::MavlinkDecoder dec;
    FrameLog log;
    for (std::size_t i = 0; i < msgs.size(); ++i) {
      log.message = i;
      dec.feed(std::span<const std::uint8_t>(msgs[i]->data), msgs[i]->log_time_ns / 1000u, log);
    }
    std::size_t n_side = 0, first_side = 0, n_compared = 0, n_unconverted = 0, first_unconverted = 0;
    int side_orientation = 0;
    for (const auto& [i, f] : log.frames) {
      if (f.msgid == codec::mavmsg::kDistanceSensor) {
        const codec::MavDistanceSensor d = codec::unpack_distance_sensor(f);
        if (d.orientation != 25 && n_side++ == 0) first_side = i, side_orientation = d.orientation;
      } else if (f.msgid == codec::mavmsg::kAttitude && !truth.empty()) {
        const TruthAngles* t = nearest(truth, msgs[i]->log_time_ns / 1000u);
        if (t == nullptr) continue;
        const codec::MavAttitude a = codec::unpack_attitude(f);
        // NED as the replay reads it: pitch_W = -pitch, yaw_W = -yaw (heading offset 0).
        const double pitch = static_cast<double>(a.pitch), yaw = static_cast<double>(a.yaw);
        const double e_ned = std::fabs(-pitch - t->pitch) + arc(-yaw - t->yaw);
        const double e_raw = std::fabs(pitch - t->pitch) + arc(yaw - t->yaw);
        ++n_compared;
        if (e_raw + 0.02 < e_ned && n_unconverted++ == 0) first_unconverted = i;
      }
    }
    if (n_side > 0)
      out.warnings.push_back("channel " + ch.topic + ": " + std::to_string(n_side) +
                             " DISTANCE_SENSOR messages ignored, first in message " + std::to_string(first_side) +
                             " with orientation " + std::to_string(side_orientation) +
                             " (rule 5 of recording.hpp: only orientation 25, downward, is an altitude)");
    if (n_unconverted * 2 > n_compared)
      out.warnings.push_back("channel " + ch.topic + ": " + std::to_string(n_unconverted) + " of " +
                             std::to_string(n_compared) + " ATTITUDE messages match robot " + std::to_string(robot) +
                             "'s truth better without the NED conversion, first in "
                             "message " +
                             std::to_string(first_unconverted) +
                             " (rule 4 of recording.hpp: ATTITUDE is NED; write (roll, -pitch, -yaw) of W)");
  }
  return out;
}

}  // namespace boundloc::replay
