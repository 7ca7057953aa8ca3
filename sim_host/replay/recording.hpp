// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// How boundloc recordings use MCAP (shared by boundloc-record, boundloc-replay and
/// the tests):
/// - one channel per serial device, topic "/serial/<name>", message encoding
///   "boundloc.serial.raw", channel metadata {device, protocol, baud}; each message is
///   the bytes of one read(), log_time = receive time (host monotonic clock, ns);
///   protocol is one of nlink, mavlink, benewake, dwm1001, coop; a dwm1001 channel may
///   add self_node (the tag's UWB node id, the measuring node of its ranges; default 0);
/// - camera frames on "/camera/<name>", encoding "boundloc.image.jpeg" (one compressed
///   image per message, log_time = exposure time);
/// - the truth (simulator recordings) on "/truth", encoding "json":
///   {"robots":[{"id":1,"x":..,"y":..,"z":..,"roll":..,"pitch":..,"yaw":..}]};
/// - the configuration as MCAP metadata "boundloc.config" with entries "scene" (a
///   problem-v1 JSON document: camera, base station, landmarks, robots with priors,
///   solver) and "assembler" (JSON, see replay.hpp).
#include <string>

namespace boundloc::replay {

inline const std::string kSerialEncoding = "boundloc.serial.raw";
inline const std::string kImageEncoding = "boundloc.image.jpeg";
inline const std::string kTruthTopic = "/truth";
inline const std::string kConfigMetadata = "boundloc.config";
inline const std::string kSerialPrefix = "/serial/";
inline const std::string kCameraPrefix = "/camera/";

/// True for the protocol names a recording may give a serial channel.
[[nodiscard]] inline bool known_protocol(const std::string& p) {
  return p == "nlink" || p == "mavlink" || p == "benewake" || p == "dwm1001" || p == "coop";
}

}  // namespace boundloc::replay
