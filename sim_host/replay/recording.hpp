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
///   in a team recording any channel may add robot (the robot id whose device it is);
/// - camera frames on "/camera/<name>", encoding "boundloc.image.jpeg" (one compressed
///   image per message, log_time = exposure time);
/// - the truth (simulator recordings) on "/truth", encoding "json":
///   {"robots":[{"id":1,"x":..,"y":..,"z":..,"roll":..,"pitch":..,"yaw":..}]};
/// - the configuration as MCAP metadata "boundloc.config" with entries "scene" (a
///   problem-v1 JSON document: camera, base station, landmarks, robots with priors,
///   solver) and "assembler" (JSON, see replay_pipeline.hpp).
///
/// Rules a recording must meet (a writer that is not boundloc-record or the
/// simulators must follow them; check_recording() in recording_check.hpp checks them,
/// and boundloc-replay and boundloc-flight-replay refuse or warn):
/// 1. Log times never decrease within a serial channel, in file order. The replay
///    orders all messages by log_time (ties keep file order), so an earlier log_time
///    after a later one feeds that message's bytes before its predecessors': frames
///    split and are counted as skipped bytes or bad CRCs. Refused, naming the channel
///    and the message index (0-based, in file order within the channel). Other
///    channels (camera, truth) are simply delivered in log_time order.
/// 2. Epochs (boundloc-replay, with an assembler entry) fall at t0 + k * epoch_period
///    for k = 1, 2, ..., with t0 the log_time of the first message of any topic
///    (serial, camera or truth), plus one epoch after the last message. A truth or
///    camera message long before the first serial message therefore makes epochs
///    without measurements: warned, with their count.
/// 3. Nothing is assembled without the "boundloc.config" metadata holding both
///    "scene" and "assembler"; boundloc-replay writes problem files only with
///    --problems DIR and solves nothing itself (boundloc-solve solves the files;
///    boundloc-flight-replay solves, from its own "boundloc.flight" metadata). Without
///    --samples or --problems it prints the samples only. A "boundloc.config" lacking
///    one of the two entries is refused.
/// 4. MAVLink ATTITUDE is in NED (body FRD relative to North-East-Down, yaw from
///    North, clockwise), as an autopilot sends it; the replay turns it into W (x North,
///    y West, z up) as (roll, -pitch, -yaw). With truth for the self robot in the
///    recording, attitudes that match the truth better without that conversion (pitch
///    and yaw signs) are warned, with their count.
/// 5. A MAVLink DISTANCE_SENSOR is an altitude only with orientation 25
///    (MAV_SENSOR_ROTATION_PITCH_270, downward); others are ignored by the codec.
///    Warned per channel, with the count and the index of the first such message.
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
