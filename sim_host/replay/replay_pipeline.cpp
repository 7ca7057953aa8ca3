// SPDX-License-Identifier: Apache-2.0
#include "replay_pipeline.hpp"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <fstream>
#include <iterator>
#include <numbers>

#include "boundloc/platform/assembler_keys.hpp"
#include "boundloc/sim/problem_json.hpp"

namespace boundloc::replay {
namespace {

nlohmann::json iv(const Interval& i) { return nlohmann::json::array({i.lb(), i.ub()}); }

const char* kind_name(hal::AltitudeKind k) {
  switch (k) {
    case hal::AltitudeKind::LocalUp: return "local_up";
    case hal::AltitudeKind::Relative: return "relative";
    case hal::AltitudeKind::GroundClearance: return "ground_clearance";
    case hal::AltitudeKind::RangeDown: return "range_down";
  }
  return "?";
}

const char* const kPoseNames[6] = {"x", "y", "z", "roll", "pitch", "yaw"};

/// The entry of robot id in a truth document, or null.
const nlohmann::json* truth_robot(const nlohmann::json& doc, int id) {
  if (!doc.is_object() || !doc.contains("robots") || !doc["robots"].is_array()) return nullptr;
  for (const auto& t : doc["robots"])
    if (t.is_object() && t.contains("id") && t["id"].is_number_integer() && t["id"].get<int>() == id) return &t;
  return nullptr;
}

nlohmann::json source_json(const hal::SourceId& s) {
  static const char* kinds[] = {"uwb", "autopilot", "rangefinder", "camera", "teammate", "simulator"};
  return {{"kind", kinds[static_cast<int>(s.kind)]}, {"device", s.device}};
}

}  // namespace

namespace {
/// The text of a JSON scalar for set_assembler_key(): numbers as written by the JSON
/// writer (shortest round trip), true/false as 1/0, strings as they are; false otherwise.
bool scalar_text(const nlohmann::json& v, std::string& out) {
  if (v.is_boolean()) out = v.get<bool>() ? "1" : "0";
  else if (v.is_string()) out = v.get<std::string>();
  else if (v.is_number()) out = v.dump();
  else return false;
  return true;
}

/// Sets the assembler key `key` of the JSON entry `where` (robot keys into robot).
bool set_key(const std::string& where, const std::string& key, const nlohmann::json& v, pipeline::AssemblerConfig& cfg,
             pipeline::RobotSensorConfig& robot, std::string& err) {
  std::string text, e;
  if (!scalar_text(v, text)) {
    err = where + key + ": expected a number, true/false or a name";
    return false;
  }
  switch (platform::set_assembler_key(key, text, cfg, robot, e)) {
    case platform::KeyStatus::Ok: return true;
    case platform::KeyStatus::Bad: err = where + e; return false;
    case platform::KeyStatus::Unknown: break;
  }
  err = where + key + ": unknown key";
  return false;
}
}  // namespace

bool parse_assembler_config(const std::string& text, const Problem& scene, pipeline::AssemblerConfig& cfg,
                            std::uint64_t& epoch_period_us, std::string& err) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const std::exception& e) {
    err = std::string("assembler: ") + e.what();
    return false;
  }
  try {
    if (!j.is_object()) {
      err = "assembler: expected a JSON object";
      return false;
    }
    cfg = pipeline::AssemblerConfig{};
    pipeline::RobotSensorConfig all;  // robot keys given at the top level: every robot's
    const int self = j.at("self_robot").get<int>();
    epoch_period_us = static_cast<std::uint64_t>(j.value("epoch_period_ms", 100.0) * 1000.0);
    for (const auto& [key, v] : j.items())
      if (key != "self_robot" && key != "epoch_period_ms" && key != "robots" &&
          !set_key("assembler.", key, v, cfg, all, err))
        return false;
    const auto& robots = j.at("robots");
    if (!robots.is_array() || robots.empty() || robots.size() > kMaxRobots) {
      err = "assembler.robots: 1.." + std::to_string(kMaxRobots) + " entries expected";
      return false;
    }
    bool found_self = false;
    for (const auto& r : robots) {
      pipeline::RobotSensorConfig rc = all;
      rc.robot_id = r.at("id").get<int>();
      rc.uwb_node = r.value("uwb_node", static_cast<unsigned>(rc.robot_id));
      const std::optional<std::size_t> k = scene.find_robot(rc.robot_id);
      if (!k) {
        err = "assembler.robots[].id: robot " + std::to_string(rc.robot_id) + " not in the scene";
        return false;
      }
      rc.prior = scene.robots[*k].prior;
      for (const auto& [key, v] : r.items()) {
        if (key == "id" || key == "uwb_node") continue;
        if (platform::assembler_key_scope(key) == platform::KeyScope::Team) {
          err = "assembler.robots[]." + key + ": a team key (give it at the top level)";
          return false;
        }
        if (!set_key("assembler.robots[].", key, v, cfg, rc, err)) return false;
      }
      if (rc.robot_id == self) {
        cfg.self_index = cfg.robots.size();
        found_self = true;
      }
      (void)cfg.robots.push_back(rc);  // fits: at most kMaxRobots entries (checked above)
    }
    if (!found_self) {
      err = "assembler.self_robot: not among assembler.robots";
      return false;
    }
  } catch (const std::exception& e) {
    err = std::string("assembler: ") + e.what();
    return false;
  }
  return true;
}

namespace {
/// Adds to each robot of the problem document j the truth entry with its id.
void add_truth(nlohmann::json& j, const nlohmann::json& truth) {
  for (auto& rj : j["robots"])
    if (const nlohmann::json* t = truth_robot(truth, rj["id"].get<int>())) {
      nlohmann::json tj;  // the recorded values as they are (by robot id, present components only)
      for (const char* n : kPoseNames)
        if (t->contains(n)) tj[n] = (*t)[n];
      rj["truth"] = tj;
    }
}
}  // namespace

nlohmann::json problem_to_json(const Problem& p, const nlohmann::json* truth) {
  nlohmann::json j = sim::problem_to_json(p);
  if (truth != nullptr) add_truth(j, *truth);
  return j;
}

std::optional<nlohmann::json> truth_at(const std::deque<std::pair<std::uint64_t, nlohmann::json>>& samples,
                                       std::uint64_t t_us) {
  const auto b = std::lower_bound(samples.begin(), samples.end(), t_us,
                                  [](const auto& s, std::uint64_t t) { return s.first < t; });
  if (b == samples.end()) return std::nullopt;
  if (b->first == t_us) return b->second;
  if (b == samples.begin()) return std::nullopt;
  const auto a = std::prev(b);
  const double f = static_cast<double>(t_us - a->first) / static_cast<double>(b->first - a->first);
  constexpr double k2Pi = 2.0 * std::numbers::pi;
  nlohmann::json out = {{"robots", nlohmann::json::array()}};
  if (!a->second.is_object() || !a->second.contains("robots") || !a->second["robots"].is_array()) return out;
  for (const auto& ra : a->second["robots"]) {
    if (!ra.is_object() || !ra.contains("id") || !ra["id"].is_number_integer()) continue;
    const nlohmann::json* rb = truth_robot(b->second, ra["id"].get<int>());
    if (rb == nullptr) continue;
    nlohmann::json r = {{"id", ra["id"]}};
    for (int k = 0; k < 6; ++k) {
      const char* n = kPoseNames[k];
      if (!ra.contains(n) || !rb->contains(n) || !ra[n].is_number() || !(*rb)[n].is_number()) continue;
      const double va = ra[n].get<double>(), vb = (*rb)[n].get<double>();
      if (k < 3) {
        r[n] = va + f * (vb - va);
      } else {  // along the shorter arc
        const double v = va + f * std::remainder(vb - va, k2Pi);
        r[n] = k == 5 ? std::remainder(v, k2Pi) : v;
      }
    }
    out["robots"].push_back(r);
  }
  return out;
}

nlohmann::json sample_json(const hal::AttitudeSample& s) {
  return {{"type", "attitude"},
          {"t_rx_us", s.t_rx_us},
          {"t_sample_us", s.t_sample_us},
          {"device_time_us", s.device_time_us},
          {"source", source_json(s.source)},
          {"roll_rad", s.roll_rad},
          {"pitch_rad", s.pitch_rad},
          {"yaw_rad", s.yaw_rad},
          {"quant_rad", s.quant_rad}};
}
nlohmann::json sample_json(const hal::AltitudeSample& s) {
  return {{"type", "altitude"},
          {"t_rx_us", s.t_rx_us},
          {"t_sample_us", s.t_sample_us},
          {"device_time_us", s.device_time_us},
          {"source", source_json(s.source)},
          {"kind", kind_name(s.kind)},
          {"altitude_m", s.altitude_m},
          {"quant_m", s.quant_m}};
}
nlohmann::json sample_json(const hal::RangeSample& s) {
  return {{"type", "range"},
          {"t_rx_us", s.t_rx_us},
          {"t_sample_us", s.t_sample_us},
          {"device_time_us", s.device_time_us},
          {"source", source_json(s.source)},
          {"from", s.from_node},
          {"to", s.to_node},
          {"range_m", s.range_m},
          {"quant_m", s.quant_m},
          {"fp_rssi_dbm", s.fp_rssi_dbm},
          {"rx_rssi_dbm", s.rx_rssi_dbm}};
}
nlohmann::json sample_json(const hal::PositionSample& s) {
  return {{"type", "position"}, {"t_rx_us", s.t_rx_us}, {"source", source_json(s.source)}, {"x_m", s.x_m},
          {"y_m", s.y_m},       {"z_m", s.z_m},         {"quality_pct", s.quality_pct}};
}

PipelineObserver::PipelineObserver(std::FILE* samples_out, std::string problem_dir, const Problem* scene,
                                   const pipeline::AssemblerConfig* cfg)
    : out_(samples_out), dir_(std::move(problem_dir)) {
  if (scene != nullptr && cfg != nullptr) {
    assembler_ = std::make_unique<pipeline::EpochAssembler>(*cfg, *scene);
    work_ = std::make_unique<Problem>();
  }
}

void PipelineObserver::line(const nlohmann::json& j) noexcept {
  ++n_samples_;
  if (out_ == nullptr) return;
  const std::string s = j.dump();
  std::fprintf(out_, "%s\n", s.c_str());
}

void PipelineObserver::on_attitude(const hal::AttitudeSample& s) noexcept {
  line(sample_json(s));
  if (assembler_) assembler_->on_attitude(s);
}
void PipelineObserver::on_altitude(const hal::AltitudeSample& s) noexcept {
  line(sample_json(s));
  if (assembler_) assembler_->on_altitude(s);
}
void PipelineObserver::on_range(const hal::RangeSample& s) noexcept {
  line(sample_json(s));
  if (assembler_) assembler_->on_range(s);
}
void PipelineObserver::on_position(const hal::PositionSample& s) noexcept { line(sample_json(s)); }
void PipelineObserver::on_image_point(const hal::ImagePointSample& s) noexcept {
  line({{"type", "image_point"},
        {"t_sample_us", s.t_sample_us},
        {"landmark", s.landmark_id},
        {"u", iv(s.u_px)},
        {"v", iv(s.v_px)}});
  if (assembler_) assembler_->on_image_point(s);
}
void PipelineObserver::on_coop(const codec::CoopMessage& m, std::uint64_t t_rx_us) noexcept {
  line({{"type", "coop"}, {"t_rx_us", t_rx_us}, {"robot", m.robot_id}, {"seq", m.seq}, {"t_epoch_us", m.t_epoch_us}});
  if (assembler_) assembler_->on_coop(m, t_rx_us);
}
void PipelineObserver::on_truth(std::uint64_t t_us, const std::string& json) {
  if (dir_.empty()) return;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(json);
  } catch (...) {
    return;  // an unreadable truth message: interpolate across it
  }
  if (!truths_.empty() && truths_.back().first >= t_us) {
    if (truths_.back().first > t_us) return;  // the replay delivers in time order
    truths_.back().second = std::move(j);     // the later of two at one time
  } else {
    truths_.emplace_back(t_us, std::move(j));
  }
  flush(false);
}
void PipelineObserver::on_epoch(std::uint64_t t_epoch_us) {
  ++n_epochs_;
  if (!assembler_) return;
  const pipeline::AssembleStatus st = assembler_->assemble(t_epoch_us, *work_);
  on_problem(t_epoch_us, *work_, st);
}
void PipelineObserver::on_end() { flush(true); }
void PipelineObserver::on_problem(std::uint64_t t_epoch_us, const Problem& p, pipeline::AssembleStatus st) {
  if (dir_.empty()) return;
  nlohmann::json j = problem_to_json(p);
  j["epoch"] = {{"t_us", t_epoch_us}, {"status", st == pipeline::AssembleStatus::Ok ? "ok" : "inconsistent"}};
  pending_.emplace_back(t_epoch_us, std::move(j));
  flush(false);
}
void PipelineObserver::flush(bool at_end) {
  while (!pending_.empty()) {
    const std::uint64_t t = pending_.front().first;
    const bool known = !truths_.empty() && truths_.back().first >= t;
    if (!known && !at_end && pending_.size() <= kMaxPendingEpochs) break;
    nlohmann::json& j = pending_.front().second;
    if (const auto truth = truth_at(truths_, t)) add_truth(j, *truth);
    char name[64];
    std::snprintf(name, sizeof name, "/problem-%06" PRIu64 ".json", n_problems_);
    std::ofstream f(dir_ + name);
    f << j.dump(2) << "\n";
    if (f) ++n_problems_;
    last_written_us_ = t;
    pending_.pop_front();
  }
  // Keep the last sample at or before the next epoch to come, and every later one.
  const std::uint64_t t_ref = pending_.empty() ? last_written_us_ : pending_.front().first;
  while (truths_.size() >= 2 && truths_[1].first <= t_ref) truths_.pop_front();
}

}  // namespace boundloc::replay
