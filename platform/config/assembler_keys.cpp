// SPDX-License-Identifier: Apache-2.0
#include "boundloc/platform/assembler_keys.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "boundloc/decimal.hpp"

namespace boundloc::platform {
namespace {

using pipeline::AssemblerConfig;
using pipeline::RobotSensorConfig;

/// What a value must be.
enum class Value : unsigned char { Positive, NonNeg, Ppm, Any, NodeId, Flag, Altitude };
/// How a number is taken from its decimal: a bound the guarantee rests on to its safe side.
enum class Round : unsigned char { Nearest, Up };

std::uint64_t us_up(double ms) { return static_cast<std::uint64_t>(std::ceil(ms * 1000.0)); }
std::uint64_t us_truncated(double ms) { return static_cast<std::uint64_t>(ms * 1000.0); }

struct Key {
  std::string_view name;
  bool robot;  ///< a RobotSensorConfig field (else AssemblerConfig)
  Value value;
  Round round;
  void (*set)(AssemblerConfig&, RobotSensorConfig&, double);
};

// One line per key; the table in assembler_keys.hpp documents them.
constexpr Key kKeys[] = {
    {"base_node", false, Value::NodeId, Round::Nearest,
     [](AssemblerConfig& a, RobotSensorConfig&, double v) { a.base_node = static_cast<std::uint32_t>(v); }},
    {"max_age_ms", false, Value::Positive, Round::Nearest,
     [](AssemblerConfig& a, RobotSensorConfig&, double v) { a.max_age_us = us_truncated(v); }},
    {"max_latency_ms", false, Value::NonNeg, Round::Up,
     [](AssemblerConfig& a, RobotSensorConfig&, double v) { a.max_latency_us = us_up(v); }},
    {"camera_latency_ms", false, Value::NonNeg, Round::Up,
     [](AssemblerConfig& a, RobotSensorConfig&, double v) { a.camera_latency_us = us_up(v); }},
    {"max_speed_mps", false, Value::NonNeg, Round::Up,
     [](AssemblerConfig& a, RobotSensorConfig&, double v) { a.max_speed_mps = v; }},
    {"max_vertical_speed_mps", false, Value::NonNeg, Round::Up,
     [](AssemblerConfig& a, RobotSensorConfig&, double v) { a.max_vertical_speed_mps = v; }},
    {"max_angular_rate_rps", false, Value::NonNeg, Round::Up,
     [](AssemblerConfig& a, RobotSensorConfig&, double v) { a.max_angular_rate_rps = v; }},
    {"coop_clock_drift_ppm", false, Value::Ppm, Round::Up,
     [](AssemblerConfig& a, RobotSensorConfig&, double v) { a.clock_drift_ppm = v; }},
    {"track", false, Value::Flag, Round::Nearest,
     [](AssemblerConfig& a, RobotSensorConfig&, double v) { a.track = v == 1.0; }},
    {"track_max_speed_h_mps", false, Value::NonNeg, Round::Up,
     [](AssemblerConfig& a, RobotSensorConfig&, double v) { a.track_max_speed_h_mps = v; }},
    {"track_max_speed_v_mps", false, Value::NonNeg, Round::Up,
     [](AssemblerConfig& a, RobotSensorConfig&, double v) { a.track_max_speed_v_mps = v; }},
    {"track_max_yaw_rate_dps", false, Value::NonNeg, Round::Up,
     [](AssemblerConfig& a, RobotSensorConfig&, double v) { a.track_max_yaw_rate_dps = v; }},
    {"coop_share_domain", false, Value::Flag, Round::Nearest,
     [](AssemblerConfig& a, RobotSensorConfig&, double v) { a.share_domain = v == 1.0; }},
    {"coop_domain_max_age_ms", false, Value::Positive, Round::Nearest,
     [](AssemblerConfig& a, RobotSensorConfig&, double v) { a.domain_max_age_us = us_truncated(v); }},
    {"attitude_bound_rad", true, Value::NonNeg, Round::Up,
     [](AssemblerConfig&, RobotSensorConfig& r, double v) { r.attitude_bound_rad = v; }},
    {"use_yaw", true, Value::Flag, Round::Nearest,
     [](AssemblerConfig&, RobotSensorConfig& r, double v) { r.use_yaw = v == 1.0; }},
    {"yaw_bound_rad", true, Value::NonNeg, Round::Up,
     [](AssemblerConfig&, RobotSensorConfig& r, double v) { r.yaw_bound_rad = v; }},
    {"altitude", true, Value::Altitude, Round::Nearest,
     [](AssemblerConfig&, RobotSensorConfig& r, double v) {
       r.altitude_kind = static_cast<hal::AltitudeKind>(static_cast<int>(v));
     }},
    {"altitude_bound_m", true, Value::NonNeg, Round::Up,
     [](AssemblerConfig&, RobotSensorConfig& r, double v) { r.altitude_bound_m = v; }},
    {"altitude_offset_m", true, Value::Any, Round::Nearest,
     [](AssemblerConfig&, RobotSensorConfig& r, double v) { r.altitude_offset_m = v; }},
    {"range_bound_m", true, Value::NonNeg, Round::Up,
     [](AssemblerConfig&, RobotSensorConfig& r, double v) { r.range_bound_m = v; }},
};

const Key* find(std::string_view name) noexcept {
  for (const Key& k : kKeys)
    if (k.name == name) return &k;
  return nullptr;
}

bool altitude_kind(std::string_view s, hal::AltitudeKind& out) noexcept {
  constexpr std::pair<std::string_view, hal::AltitudeKind> kKinds[] = {
      {"local_up", hal::AltitudeKind::LocalUp},
      {"relative", hal::AltitudeKind::Relative},
      {"ground_clearance", hal::AltitudeKind::GroundClearance},
      {"range_down", hal::AltitudeKind::RangeDown}};
  for (const auto& [name, kind] : kKinds)
    if (s == name) {
      out = kind;
      return true;
    }
  return false;
}

}  // namespace

KeyStatus set_assembler_key(std::string_view key, std::string_view value, AssemblerConfig& team,
                            RobotSensorConfig& robot, std::string& error) {
  const Key* k = find(key);
  if (k == nullptr) return KeyStatus::Unknown;
  const std::string name(key);
  auto bad = [&](const std::string& why) {
    error = name + ": " + why;
    return KeyStatus::Bad;
  };
  double v = 0.0;
  if (k->value == Value::Altitude) {
    hal::AltitudeKind kind{};
    if (!altitude_kind(value, kind)) return bad("unknown kind '" + std::string(value) + "'");
    v = static_cast<double>(static_cast<int>(kind));
  } else {
    Interval e;
    const std::string tok(value);
    char* end = nullptr;
    const double d = std::strtod(tok.c_str(), &end);
    if (decimal_enclosure(tok, e) != DecimalError::Ok || end == tok.c_str() || *end != '\0' || !std::isfinite(d))
      return bad(k->value == Value::Flag ? "expected 0 or 1" : "expected one number");
    switch (k->value) {
      case Value::Positive:
        if (!(d > 0)) return bad("must be > 0");
        break;
      case Value::NonNeg:
        if (!(d >= 0)) return bad("must be >= 0");
        break;
      case Value::Ppm:
        if (!(d >= 0 && d <= 1e5)) return bad("must be from 0 to 100000");
        break;
      case Value::NodeId:
        if (!(d >= 0 && d <= 4294967295.0 && d == std::floor(d)))
          return bad("expected a node address as whole numbers 0..4294967295");
        break;
      case Value::Flag:
        if (d != 0 && d != 1) return bad("expected 0 or 1");
        break;
      case Value::Any:
      case Value::Altitude: break;
    }
    if (name.size() > 3 && name.compare(name.size() - 3, 3, "_ms") == 0 && !(d <= 86400000.0))
      return bad("at most 86400000 (a day)");
    v = k->round == Round::Up ? e.ub() : d;
  }
  k->set(team, robot, v);
  return KeyStatus::Ok;
}

KeyScope assembler_key_scope(std::string_view key) noexcept {
  const Key* k = find(key);
  return k == nullptr ? KeyScope::None : k->robot ? KeyScope::Robot : KeyScope::Team;
}

}  // namespace boundloc::platform
