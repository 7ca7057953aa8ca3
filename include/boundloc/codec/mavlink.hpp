// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// MAVLink subset (PROTOCOLS.md §3): v2 and v1 framing with CRC-16/MCRF4XX + CRC_EXTRA,
/// payload truncation, v2 signatures (checked when a key is configured); decoders for
/// HEARTBEAT, ATTITUDE, DISTANCE_SENSOR, ALTITUDE, VISION_POSITION_ESTIMATE and encoders
/// for the same, with VISION_POSITION_ESTIMATE built from a pose domain.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "boundloc/codec/frame_scanner.hpp"
#include "boundloc/codec/signing.hpp"
#include "boundloc/hal/samples.hpp"
#include "boundloc/integrity.hpp"
#include "boundloc/interval.hpp"

namespace boundloc::codec {

/// Largest MAVLink payload, bytes.
inline constexpr std::size_t kMavMaxPayload = 255;
/// Largest v2 frame (header, payload, CRC, signature), bytes.
inline constexpr std::size_t kMavMaxFrame = 280;
/// Length of a v2 signature (link id, 48-bit timestamp, 48-bit signature), bytes.
inline constexpr std::size_t kMavSignatureLen = 13;

/// MAVLink message ids (common dialect).
namespace mavmsg {
inline constexpr std::uint32_t kHeartbeat = 0;                 ///< HEARTBEAT
inline constexpr std::uint32_t kSystemTime = 2;                ///< SYSTEM_TIME
inline constexpr std::uint32_t kAttitude = 30;                 ///< ATTITUDE
inline constexpr std::uint32_t kLocalPositionNed = 32;         ///< LOCAL_POSITION_NED
inline constexpr std::uint32_t kCommandLong = 76;              ///< COMMAND_LONG
inline constexpr std::uint32_t kCommandAck = 77;               ///< COMMAND_ACK
inline constexpr std::uint32_t kVisionPositionEstimate = 102;  ///< VISION_POSITION_ESTIMATE
inline constexpr std::uint32_t kTimesync = 111;                ///< TIMESYNC
inline constexpr std::uint32_t kDistanceSensor = 132;          ///< DISTANCE_SENSOR
inline constexpr std::uint32_t kAltitude = 141;                ///< ALTITUDE
inline constexpr std::uint32_t kOdometry = 331;                ///< ODOMETRY
}  // namespace mavmsg

/// What the framing layer knows about a message id.
struct MavMessageInfo {
  std::uint32_t msgid;     ///< message id
  std::uint8_t crc_extra;  ///< CRC_EXTRA seed byte of the message definition
  std::uint8_t min_len;    ///< length without extensions (the v1 length)
  std::uint8_t max_len;    ///< length with extensions
};

/// Info for a known message id, or nullptr for an id we cannot CRC-check.
[[nodiscard]] const MavMessageInfo* mav_message_info(std::uint32_t msgid) noexcept;

/// One CRC-valid frame; payload zero-filled to the message's full length.
struct MavFrame {
  std::uint8_t version = 2;         ///< 1 or 2
  bool is_signed = false;           ///< v2 frame carrying a signature (incompat flag 0x01)
  bool signature_verified = false;  ///< signed and its signature checked against the configured key
  std::uint8_t seq = 0 /**< sequence number */, sysid = 0 /**< sender system id */,
               compid = 0;                             ///< sender component id
  std::uint32_t msgid = 0;                             ///< message id
  std::uint8_t wire_len = 0;                           ///< payload bytes on the wire (after truncation)
  std::uint8_t link_id = 0;                            ///< signature link id (0 when unsigned)
  std::uint64_t sig_timestamp = 0;                     ///< 10 µs units since 2015-01-01
  std::array<std::uint8_t, kMavMaxPayload> payload{};  ///< payload, zero-filled past wire_len
};

/// HEARTBEAT (#0) fields, MAVLink wire units.
struct MavHeartbeat {
  std::uint32_t custom_mode = 0;  ///< autopilot-specific mode
  std::uint8_t type = 0 /**< MAV_TYPE */, autopilot = 0 /**< MAV_AUTOPILOT */, base_mode = 0 /**< MAV_MODE_FLAG bits */,
               system_status = 0 /**< MAV_STATE */, mavlink_version = 3;  ///< MAVLink protocol version (3)
  /// Member-wise equality.
  friend constexpr bool operator==(const MavHeartbeat&, const MavHeartbeat&) = default;
};
/// ATTITUDE (#30) fields: body frame in local NED (x North, y East, z Down).
struct MavAttitude {
  std::uint32_t time_boot_ms = 0;  ///< autopilot time since boot, ms
  float roll = 0 /**< roll, rad */, pitch = 0 /**< pitch, rad */, yaw = 0 /**< yaw from North, rad */,
        rollspeed = 0 /**< roll rate, rad/s */, pitchspeed = 0 /**< pitch rate, rad/s */,
        yawspeed = 0;  ///< yaw rate, rad/s
  /// Member-wise equality.
  friend constexpr bool operator==(const MavAttitude&, const MavAttitude&) = default;
};
/// DISTANCE_SENSOR (#132) fields, MAVLink wire units.
struct MavDistanceSensor {
  std::uint32_t time_boot_ms = 0;  ///< autopilot time since boot, ms
  std::uint16_t min_distance = 0 /**< minimum measurable distance, cm */,
                max_distance = 0 /**< maximum measurable distance, cm */, current_distance = 0;  ///< the reading, cm
  std::uint8_t type = 0 /**< MAV_DISTANCE_SENSOR */, id = 0 /**< sensor id */,
               orientation = 0 /**< MAV_SENSOR_ORIENTATION (25 = downward) */,
               covariance = 255;  ///< measurement variance, cm² (255 = unknown)
  float horizontal_fov = 0 /**< horizontal field of view, rad */, vertical_fov = 0;  ///< vertical field of view, rad
  std::array<float, 4> quaternion{};  ///< sensor orientation (w, x, y, z) when orientation is CUSTOM, else zero
  std::uint8_t signal_quality = 0;    ///< 0 = unknown, 1 = invalid .. 100 = perfect signal
  /// Member-wise equality.
  friend constexpr bool operator==(const MavDistanceSensor&, const MavDistanceSensor&) = default;
};
/// ALTITUDE (#141) fields, metres (up positive).
struct MavAltitude {
  std::uint64_t time_usec = 0;  ///< autopilot time stamp, µs
  float altitude_monotonic = 0 /**< monotonic altitude (may drift), m */,
        altitude_amsl = 0 /**< above mean sea level, m */, altitude_local = 0 /**< z up in the local frame, m */,
        altitude_relative = 0 /**< above the home position, m */, altitude_terrain = 0 /**< above terrain, m */,
        bottom_clearance = 0;  ///< distance to the ground below, m
  /// Member-wise equality.
  friend constexpr bool operator==(const MavAltitude&, const MavAltitude&) = default;
};
/// VISION_POSITION_ESTIMATE (#102) fields: pose in local NED (x North, y East, z Down).
struct MavVisionPositionEstimate {
  std::uint64_t usec = 0;  ///< time stamp, µs
  float x = 0 /**< North, m */, y = 0 /**< East, m */, z = 0 /**< Down, m */, roll = 0 /**< roll, rad */,
        pitch = 0 /**< pitch, rad */, yaw = 0;  ///< yaw from North, rad
  std::array<float, 21>
      covariance{};  ///< upper triangle of the 6x6 (x y z roll pitch yaw) covariance, row-major, m² / rad²; NaN first = unknown
  std::uint8_t reset_counter = 0;  ///< incremented when the estimate jumps (loop closure, reset)
};

/// ODOMETRY (#331) fields (common.xml; quality is the extension added after estimator_type).
struct MavOdometry {
  std::uint64_t time_usec = 0;                    ///< time stamp, µs
  float x = 0 /**< m */, y = 0 /**< m */, z = 0;  ///< position in frame_id, m
  std::array<float, 4> q{1, 0, 0, 0};             ///< attitude quaternion w, x, y, z
  float vx = 0 /**< m/s */, vy = 0 /**< m/s */, vz = 0 /**< m/s */, rollspeed = 0 /**< rad/s */,
        pitchspeed = 0 /**< rad/s */, yawspeed = 0;  ///< rad/s
  std::array<float, 21>
      pose_covariance{};  ///< upper triangle of the 6x6 pose covariance, row-major; NaN first = unknown
  std::array<float, 21> velocity_covariance{};  ///< same for the velocities; NaN first = unknown
  std::uint8_t frame_id = 20;                   ///< MAV_FRAME of the pose (20 = LOCAL_FRD)
  std::uint8_t child_frame_id = 12;             ///< MAV_FRAME of the velocities (12 = BODY_FRD)
  std::uint8_t reset_counter = 0;               ///< incremented when the estimate jumps
  std::uint8_t estimator_type = 2;              ///< MAV_ESTIMATOR_TYPE (2 = vision)
  std::int8_t quality = 0;                      ///< -1 failed, 0 unknown, 1..100 worst..best
};

// Payload packing (full length, zero-filled): return the message's max length.
/// Packs m into p (full length, zero-filled); returns the message's max length, bytes.
std::size_t pack(const MavHeartbeat& m, std::span<std::uint8_t, kMavMaxPayload> p) noexcept;
/// Packs m into p (full length, zero-filled); returns the message's max length, bytes.
std::size_t pack(const MavAttitude& m, std::span<std::uint8_t, kMavMaxPayload> p) noexcept;
/// Packs m into p (full length, zero-filled); returns the message's max length, bytes.
std::size_t pack(const MavDistanceSensor& m, std::span<std::uint8_t, kMavMaxPayload> p) noexcept;
/// Packs m into p (full length, zero-filled); returns the message's max length, bytes.
std::size_t pack(const MavAltitude& m, std::span<std::uint8_t, kMavMaxPayload> p) noexcept;
/// Packs m into p (full length, zero-filled); returns the message's max length, bytes.
std::size_t pack(const MavVisionPositionEstimate& m, std::span<std::uint8_t, kMavMaxPayload> p) noexcept;
/// Packs m into p (full length, zero-filled); returns the message's max length, bytes.
std::size_t pack(const MavOdometry& m, std::span<std::uint8_t, kMavMaxPayload> p) noexcept;
// Unpacking from a decoded frame's zero-filled payload.
/// HEARTBEAT fields of a decoded frame's zero-filled payload (msgid not checked).
[[nodiscard]] MavHeartbeat unpack_heartbeat(const MavFrame& f) noexcept;
/// ATTITUDE fields of a decoded frame's zero-filled payload (msgid not checked).
[[nodiscard]] MavAttitude unpack_attitude(const MavFrame& f) noexcept;
/// DISTANCE_SENSOR fields of a decoded frame's zero-filled payload (msgid not checked).
[[nodiscard]] MavDistanceSensor unpack_distance_sensor(const MavFrame& f) noexcept;
/// ALTITUDE fields of a decoded frame's zero-filled payload (msgid not checked).
[[nodiscard]] MavAltitude unpack_altitude(const MavFrame& f) noexcept;
/// VISION_POSITION_ESTIMATE fields of a decoded frame's zero-filled payload (msgid not checked).
[[nodiscard]] MavVisionPositionEstimate unpack_vision_position_estimate(const MavFrame& f) noexcept;
/// ODOMETRY fields of a decoded frame's zero-filled payload (msgid not checked).
[[nodiscard]] MavOdometry unpack_odometry(const MavFrame& f) noexcept;

/// Header fields of a frame to send.
struct MavHeader {
  std::uint8_t seq = 0 /**< sequence number */, sysid = 1 /**< our system id */,
               compid = 191;  ///< our component id (191 = MAV_COMP_ID_ONBOARD_COMPUTER)
};
/// Signing parameters of a frame to send.
struct MavSigning {
  std::array<std::uint8_t, 32> key{};  ///< 32-byte secret key
  std::uint8_t link_id = 0;            ///< link id written into the signature
  std::uint64_t timestamp = 0;         ///< 10 µs units since 2015-01-01T00:00:00Z
};

/// Encodes a v2 frame of a known message from its full payload (trailing zeros are
/// truncated, one byte kept). Returns the frame length, 0 for an unknown id or a too
/// small out (kMavMaxFrame is always enough).
[[nodiscard]] std::size_t encode_mav_v2(std::uint32_t msgid, std::span<const std::uint8_t> payload, const MavHeader& h,
                                        std::span<std::uint8_t> out) noexcept;
/// Same, signed (incompat flag 0x01 and a 13-byte signature).
[[nodiscard]] std::size_t encode_mav_v2_signed(std::uint32_t msgid, std::span<const std::uint8_t> payload,
                                               const MavHeader& h, const MavSigning& s,
                                               std::span<std::uint8_t> out) noexcept;
/// Encodes a v1 frame (no truncation, base length only).
[[nodiscard]] std::size_t encode_mav_v1(std::uint32_t msgid, std::span<const std::uint8_t> payload, const MavHeader& h,
                                        std::span<std::uint8_t> out) noexcept;

/// Pose domain hull in W (x North, y West, z Up; roll, pitch, yaw of R in W), order
/// x, y, z, roll, pitch, yaw. Converted to local NED (PROTOCOLS.md §6, heading offset
/// 0): the centre of each interval is the estimate, the variance of a uniform
/// distribution over the interval (width²/12) is the covariance diagonal; an empty or
/// unbounded component makes the covariance unknown (covariance[0] = NaN).
[[nodiscard]] MavVisionPositionEstimate vision_position_from_domain(std::span<const Interval, 6> hull_w,
                                                                    std::uint64_t usec,
                                                                    std::uint8_t reset_counter) noexcept;

/// VISION_POSITION_ESTIMATE of the published estimate est_w (a pose in W) with a covariance
/// whose 3-sigma ellipsoid holds the domain (containing_variances(), integrity.hpp; the
/// position and attitude blocks each), converted to local NED as vision_position_from_domain();
/// an empty domain gives an unknown covariance (covariance[0] = NaN).
[[nodiscard]] MavVisionPositionEstimate vision_position_from_integrity(const Pose& est_w, const Integrity& in,
                                                                       std::uint64_t usec,
                                                                       std::uint8_t reset_counter) noexcept;
/// ODOMETRY of the same estimate and covariance, pose in local FRD (frame_id 20; W's x axis
/// North with heading offset 0, as above), quaternion from roll, pitch, yaw (NED, ZYX),
/// velocities unknown (NaN, velocity_covariance[0] NaN), estimator vision, quality from
/// in.quality (-1 when flagged or empty).
[[nodiscard]] MavOdometry odometry_from_integrity(const Pose& est_w, const Integrity& in, std::uint64_t usec,
                                                  std::uint8_t reset_counter) noexcept;

/// Decoder configuration.
struct MavlinkConfig {
  hal::SourceId source{hal::SourceKind::Autopilot, 0};  ///< source written into every sample
  /// Samples are taken only from this system/component (0 = any).
  std::uint8_t autopilot_sysid = 0;
  std::uint8_t autopilot_compid = 0;  ///< samples only from this component id (0 = any)
  /// When has_key, signed frames must carry a valid signature and pass the timestamp rule
  /// of MAVLink signing (signing.hpp); when also require_signature, unsigned frames are rejected.
  bool has_key = false;
  bool require_signature = false;      ///< with has_key: reject unsigned v2 frames and every v1 frame
  std::array<std::uint8_t, 32> key{};  ///< 32-byte signing key (used when has_key)
  bool accept_v1 = true;               ///< also decode MAVLink v1 frames (0xFE)
  /// World heading offset h0 (rad): yaw_W = h0 - yaw_NED.
  double heading_offset_rad = 0.0;
};

/// Receiver of MAVLink output: samples (SampleSink) plus every CRC-valid frame.
class MavlinkSink : public hal::SampleSink {
 public:
  /// Every valid HEARTBEAT, from any system (frame and decoded fields); default ignores it.
  virtual void on_heartbeat(const MavFrame&, const MavHeartbeat&) noexcept {}
  /// Every valid frame of a known message (before conversion to samples).
  virtual void on_frame(const MavFrame&) noexcept {}
};

/// Byte-fed MAVLink decoder.
class MavlinkDecoder {
 public:
  /// A decoder for one link with configuration cfg (copied).
  explicit MavlinkDecoder(const MavlinkConfig& cfg = {}) noexcept : cfg_(cfg) {}
  /// Decodes bytes received at t_rx_us (µs, host clock); frames and samples go to sink. Work O(bytes.size()).
  void feed(std::span<const std::uint8_t> bytes, std::uint64_t t_rx_us, MavlinkSink& sink) noexcept {
    scanner_.feed(*this, bytes, t_rx_us, sink, counters_);
  }
  /// What was decoded and dropped so far.
  [[nodiscard]] const DecoderCounters& counters() const noexcept { return counters_; }
  /// Bytes buffered towards the next frame.
  [[nodiscard]] std::size_t pending() const noexcept { return scanner_.pending(); }
  /// Frames rejected for a wrong signature, or unsigned when a signature is required.
  [[nodiscard]] std::uint32_t bad_signature() const noexcept { return bad_signature_; }
  /// Correctly signed frames dropped by the timestamp rule (not newer than their stream's
  /// last, a new stream over a minute behind the local timestamp, or the stream table full).
  [[nodiscard]] std::uint32_t replayed() const noexcept { return replayed_; }
  /// Raises the local signing timestamp (10 µs units since 2015-01-01) that a new stream's
  /// first timestamp is checked against (signing.hpp; accepted timestamps raise it too).
  void set_local_timestamp(std::uint64_t ts) noexcept { streams_.raise_local(ts); }
  /// Frames of a message id we cannot CRC-check (skipped).
  [[nodiscard]] std::uint32_t unknown_msgid() const noexcept { return unknown_msgid_; }
  /// Valid MAVLink v1 frames decoded.
  [[nodiscard]] std::uint32_t v1_frames() const noexcept { return v1_frames_; }
  /// Valid signed v2 frames decoded.
  [[nodiscard]] std::uint32_t signed_frames() const noexcept { return signed_frames_; }

  /// FrameScanner protocol: true for a byte that may start a frame (0xFD; 0xFE when accept_v1).
  [[nodiscard]] bool is_sync(std::uint8_t b) const noexcept { return b == 0xFD || (cfg_.accept_v1 && b == 0xFE); }
  /// FrameScanner protocol: whether buf starts with a whole frame with valid CRC (and signature).
  [[nodiscard]] Verdict check(std::span<const std::uint8_t> buf) noexcept;
  /// FrameScanner protocol: decodes one checked frame received at t_rx_us.
  void on_frame(std::span<const std::uint8_t> frame, std::uint64_t t_rx_us, MavlinkSink& sink) noexcept;

 private:
  [[nodiscard]] bool known_header_at(std::span<const std::uint8_t> buf, std::size_t pos) const noexcept;
  void emit(const MavFrame& f, std::uint64_t t_rx_us, MavlinkSink& sink) noexcept;
  MavlinkConfig cfg_;
  DecoderCounters counters_;
  std::uint32_t bad_signature_ = 0, replayed_ = 0, unknown_msgid_ = 0, v1_frames_ = 0, signed_frames_ = 0;
  SignStreams streams_;
  MavFrame frame_;
  FrameScanner<kMavMaxFrame> scanner_;
};

}  // namespace boundloc::codec
