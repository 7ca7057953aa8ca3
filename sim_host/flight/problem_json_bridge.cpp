// SPDX-License-Identifier: Apache-2.0
#include "problem_json_bridge.hpp"

#include <nlohmann/json.hpp>

#include "boundloc/sim/problem_json.hpp"

namespace boundloc::flight {

std::string scene_json_text(const Problem& scene) { return sim::problem_to_json(scene).dump(); }

std::string assembler_json_text(const pipeline::AssemblerConfig& a, double epoch_period_s) {
  nlohmann::json j;
  j["self_robot"] = a.robots[a.self_index].robot_id;
  j["base_node"] = a.base_node;
  j["epoch_period_ms"] = epoch_period_s * 1000.0;
  j["max_age_ms"] = static_cast<double>(a.max_age_us) / 1000.0;
  j["max_latency_ms"] = static_cast<double>(a.max_latency_us) / 1000.0;
  j["max_speed_mps"] = a.max_speed_mps;
  j["max_vertical_speed_mps"] = a.max_vertical_speed_mps;
  j["max_angular_rate_rps"] = a.max_angular_rate_rps;
  j["coop_clock_drift_ppm"] = a.clock_drift_ppm;
  j["robots"] = nlohmann::json::array();
  for (std::size_t i = 0; i < a.robots.size(); ++i) {
    const auto& r = a.robots[i];
    j["robots"].push_back({{"id", r.robot_id},
                           {"uwb_node", r.uwb_node},
                           {"attitude_bound_rad", r.attitude_bound_rad},
                           {"altitude", "local_up"},
                           {"altitude_bound_m", r.altitude_bound_m},
                           {"range_bound_m", r.range_bound_m}});
  }
  return j.dump();
}

}  // namespace boundloc::flight
