// SPDX-License-Identifier: Apache-2.0
#include "fault_labels.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "boundloc/camera/image_point.hpp"

namespace boundloc::flight {

EpochInputs inputs_of(const Problem& p) {
  EpochInputs in;
  for (const RobotInput& r : p.robots) {
    if (r.has_range_to_base) in.base_ranges.push_back(r.id);
    for (const ImagePoint& ip : r.image_points) in.image_points.emplace_back(r.id, ip.landmark_id);
  }
  for (const InterRange& l : p.inter_ranges) in.inter_ranges.emplace_back(l.a, l.b);
  return in;
}

bool covers(const FaultLabel& f, std::uint64_t t_us, std::uint64_t hold_us) {
  const auto s = kFlightStartUs + static_cast<std::uint64_t>(std::llround(f.start_s * 1e6));
  const auto e = kFlightStartUs + static_cast<std::uint64_t>(std::llround(f.end_s * 1e6)) + hold_us;
  return t_us >= s && t_us < e;
}

LinkFate radio_fate(const std::vector<FaultLabel>& faults, std::int32_t from, std::int32_t to, std::uint64_t t_us,
                    double latency_ms, double jitter_ms, double loss, std::mt19937& rng, double& delay_ms) {
  bool window = false;
  for (const FaultLabel& f : faults)
    window |= f.kind == "coop_link_loss" && (f.robot == 0 || f.robot == from || f.robot == to) && covers(f, t_us, 0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double draw = u(rng), jit = u(rng);
  delay_ms = latency_ms + jitter_ms * jit;
  if (window) return LinkFate::LostInWindow;
  return draw < loss ? LinkFate::LostAtRandom : LinkFate::Delivered;
}

std::size_t labelled_bounds(const std::vector<FaultLabel>& faults, const EpochInputs& in, std::uint64_t t_us,
                            std::uint64_t hold_us) {
  std::size_t n = 0;
  for (const FaultLabel& f : faults) {
    if (!covers(f, t_us, hold_us)) continue;
    if (f.kind == "uwb_nlos" && f.measurement == "base_range") {
      for (const std::int32_t r : in.base_ranges)
        if (r == f.robot) ++n;
    } else if (f.kind == "uwb_nlos" && f.measurement == "inter_range") {
      bool any = false;
      for (const auto& [a, b] : in.inter_ranges)
        any |= (a == f.robot && b == f.other) || (a == f.other && b == f.robot);
      if (any) ++n;
    } else if (f.kind == "tag_survey") {
      for (const auto& ip : in.image_points)
        if (static_cast<std::int32_t>(camera::tag_of_landmark(ip.second)) == f.other) ++n;
    }
  }
  return n;
}

std::size_t labelled_bounds(const std::vector<FaultLabel>& faults, const Problem& p, std::uint64_t t_us,
                            std::uint64_t hold_us) {
  return labelled_bounds(faults, inputs_of(p), t_us, hold_us);
}

/// True when a label active at t_us covers the named outlier.
bool label_covers(const std::vector<FaultLabel>& faults, const MeasurementId& m, std::uint64_t t_us,
                  std::uint64_t hold_us) {
  for (const FaultLabel& f : faults) {
    if (!covers(f, t_us, hold_us)) continue;
    if (m.kind == MeasurementId::Kind::RangeToBase && f.kind == "uwb_nlos" && f.measurement == "base_range" &&
        f.robot == m.robot)
      return true;
    if (m.kind == MeasurementId::Kind::InterRange && f.kind == "uwb_nlos" && f.measurement == "inter_range" &&
        ((m.a == f.robot && m.b == f.other) || (m.a == f.other && m.b == f.robot)))
      return true;
    if (m.kind == MeasurementId::Kind::ImagePoint && f.kind == "tag_survey" &&
        static_cast<std::int32_t>(camera::tag_of_landmark(m.landmark)) == f.other)
      return true;
  }
  return false;
}

bool parse_faults(const char* text, std::vector<FaultLabel>& out, std::string& err) {
  out.clear();
  if (text == nullptr) return true;
  try {
    for (const auto& j : nlohmann::json::parse(text)) {
      FaultLabel f;
      f.kind = j.at("kind").get<std::string>();
      f.robot = j.at("robot").get<std::int32_t>();
      f.measurement = j.at("measurement").get<std::string>();
      f.other = j.value("other", 0);
      f.start_s = j.at("start_s").get<double>();
      f.end_s = j.at("end_s").get<double>();
      f.magnitude = j.at("magnitude").get<double>();
      f.unit = j.value("unit", "");
      out.push_back(f);
    }
  } catch (const std::exception& e) {
    err = std::string("boundloc.faults: faults: ") + e.what();
    return false;
  }
  return true;
}

}  // namespace boundloc::flight
