// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// The epoch assembler's settings as configuration keys: the one schema and reader of
/// the node's configuration file (`key = value`, boundloc/node/node.hpp), the replay's
/// "assembler" JSON entry (sim_host/replay/replay_pipeline.hpp) and so of the flight
/// tools. A key not given keeps its default: the field's initial value in
/// pipeline::AssemblerConfig or pipeline::RobotSensorConfig (boundloc/pipeline/epoch_assembler.hpp),
/// the only defaults.
///
/// Values are decimals read outward (formats/problem-v1.md, decimals): bounds, speeds,
/// rates and latencies up, the other numbers to nearest. Times in ms become whole µs
/// (latencies rounded up, max_age_ms and coop_domain_max_age_ms truncated) and are at most 86400000 (a day).
///
///     key                     scope  value                 field
///     base_node               team   node id 0..2^32-1     base_node
///     max_age_ms              team   > 0                   max_age_us
///     max_latency_ms          team   >= 0, up              max_latency_us
///     camera_latency_ms       team   >= 0, up              camera_latency_us
///     max_speed_mps           team   >= 0, up              max_speed_mps
///     max_vertical_speed_mps  team   >= 0, up              max_vertical_speed_mps
///     max_angular_rate_rps    team   >= 0, up              max_angular_rate_rps
///     coop_clock_drift_ppm    team   0..100000, up         clock_drift_ppm
///     track                   team   0 or 1                track
///     track_max_speed_h_mps   team   >= 0, up              track_max_speed_h_mps
///     track_max_speed_v_mps   team   >= 0, up              track_max_speed_v_mps
///     track_max_yaw_rate_dps  team   >= 0, up              track_max_yaw_rate_dps
///     coop_share_domain       team   0 or 1                share_domain
///     coop_domain_max_age_ms  team   > 0                   domain_max_age_us
///     attitude_bound_rad      robot  >= 0, up              attitude_bound_rad
///     use_yaw                 robot  0 or 1                use_yaw
///     yaw_bound_rad           robot  >= 0, up              yaw_bound_rad
///     altitude                robot  local_up | relative | ground_clearance | range_down
///                                                          altitude_kind
///     altitude_bound_m        robot  >= 0, up              altitude_bound_m
///     altitude_offset_m       robot  a number              altitude_offset_m
///     range_bound_m           robot  >= 0, up              range_bound_m
///
/// Team keys set the AssemblerConfig, robot keys a RobotSensorConfig (the node applies
/// them to every robot of the team; the replay's JSON per robot entry, or to all robots
/// when given at its top level).
#include <string>
#include <string_view>

#include "boundloc/pipeline/epoch_assembler.hpp"

namespace boundloc::platform {

/// Outcome of set_assembler_key().
enum class KeyStatus : unsigned char {
  Ok,       ///< the key is an assembler key and its value was set
  Unknown,  ///< not an assembler key (nothing changed)
  Bad,      ///< an assembler key with a bad value: error says why, prefixed by the key
};

/// Sets assembler key `key` from its text `value` (one token; JSON front ends give
/// numbers as their text, true/false as 1/0): team keys into `team`, robot keys into `robot`.
[[nodiscard]] KeyStatus set_assembler_key(std::string_view key, std::string_view value, pipeline::AssemblerConfig& team,
                                          pipeline::RobotSensorConfig& robot, std::string& error);

/// Scope of an assembler key.
enum class KeyScope : unsigned char { None /**< not an assembler key */, Team, Robot };
/// The scope of `key` in the table above.
[[nodiscard]] KeyScope assembler_key_scope(std::string_view key) noexcept;

}  // namespace boundloc::platform
