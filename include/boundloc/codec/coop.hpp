// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// The cooperative message: one robot's bounded measurements for one epoch, for
/// teammates (over the UWB data channel or any byte link).
///
/// Wire format, version 2 (little-endian):
/// ```
///  0  magic  B1 0C
///  2  version u8 (2)
///  3  robot_id u8
///  4  seq u16
///  6  body_len u16 (bytes from offset 8 up to, not including, the CRC)
///  8  t_epoch_us u64
/// 16  flags u8 (bit0 attitude, bit1 altitude, bit2 base range, bit3 domain, bit7 signed)
/// 17  n_image_points u8 (<= kCoopMaxImagePoints)
/// 18  n_ranges u8 (<= kCoopMaxRanges)
/// 19  n_echoes u8 (<= kCoopMaxEchoes)
/// 20  t_send_us u64: the sender's clock when it built the frame, before sending it
///     [attitude]   roll, pitch, yaw as f32 lo, hi (24) · dt_us i32
///     [altitude]   z f32 lo, hi · dt_us i32
///     [base range] f32 lo, hi · dt_us i32
///     image point × n: landmark u16 · u f32 lo, hi · v f32 lo, hi · dt_us i32
///     range × n: peer robot u8 · f32 lo, hi · dt_us i32
///     echo × n: robot u8 · seq u16 · t_send_us u64 · t_rx_us u64
///     [domain]     dt_us i32 · span_us u32 · status u8 · n_boxes u8 (<= kCoopMaxDomainBoxes) ·
///                  hull x, y, z, roll, pitch, yaw f32 lo, hi (48) · box × n_boxes: x, y, yaw f32 lo, hi (24)
///  .. crc u16: CRC-16/MCRF4XX over bytes 2 .. end of body
///  [signed] link_id u8 · timestamp u48 · sig 6 bytes
/// ```
/// A signed frame (flag bit 7, covered by the CRC) ends with a MAVLink-v2-style signature:
/// `sig` is the first 6 bytes of HMAC-SHA-256(team key, frame bytes from the magic through
/// the CRC ‖ link_id ‖ timestamp) (RFC 2104; MAVLink's own construction is the plain
/// SHA-256 of key ‖ bytes). The timestamp is the sender's choice of a strictly increasing
/// count of 10 µs (boundloc-node: 10 µs since 2015-01-01 of its real-time clock, as MAVLink);
/// a receiver with the key accepts a (robot_id, link_id) stream's frame only when its
/// timestamp is greater than the stream's last one (signing.hpp), so a replayed frame is
/// dropped. Receivers without a key read signed frames unchecked; unsigned frames stay
/// valid for receivers that do not require signatures, so signing is opt-in.
/// Times are µs of the sender's monotonic clock, except an echo's t_send_us (the echoed
/// robot's clock). dt_us is the sample time minus t_epoch_us. An echo repeats the last
/// message the sender received from that robot: its seq and t_send_us as received, and
/// t_rx_us, the sender's clock when its last byte had arrived (stamped after the read).
/// With the echoing frame's own t_send_us and its receive time, the echoed robot has a
/// two-way time transfer (as in NTP and MAVLink TIMESYNC; pipeline/clock_offset.hpp).
/// Intervals travel as float32 rounded outward (lo down, hi up), so a decoded interval
/// contains the sent one. Size: 30 bytes + 28 + 12 + 12 + 22 per image point + 13 per
/// range + 19 per echo + 58 + 24 per domain box, at most kCoopMaxFrame bytes.
///
/// The domain section (flag bit 3, optional; a frame without it is byte for byte the frame
/// of before): the sender's guaranteed domain of ITSELF (its solver's result for its own
/// robot), holding the true pose at one instant in [t_epoch_us + dt_us, t_epoch_us + dt_us
/// + span_us] of the sender's clock, as the hull of all six components and up to
/// kCoopMaxDomainBoxes boxes of (x, y, yaw) whose union holds the pose (the subpaving,
/// merged into hulls when larger: never dropped). status is the SolveStatus of that epoch,
/// one with an enclosure (Running .. CapacityReached); an empty domain is not sent. The
/// decoder refuses the whole frame (bad_value, bad_domains()) when a bound is not finite, a
/// lo exceeds its hi, |x|, |y|, |z| > kCoopMaxDomainCoordM, |roll|, |pitch| > 4 or |yaw| >
/// 16 rad, or the status is another; n_boxes over the capacity is a bad length. A decoder
/// of before the section drops such frames whole (an unknown flag): a team mixing both
/// versions runs with coop_share_domain = 0.
///
/// Version 1 (no t_send_us and no echoes; byte 19 reserved, header 20 bytes) is not
/// accepted: a whole, checksum-valid version-1 frame is skipped and counted
/// (CoopDecoder::old_versions()), since its times cannot be related to the receiver's clock.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "boundloc/codec/frame_scanner.hpp"
#include "boundloc/codec/signing.hpp"
#include "boundloc/interval.hpp"
#include "boundloc/problem.hpp"
#include "boundloc/result.hpp"
#include "boundloc/static_vector.hpp"

namespace boundloc::codec {

/// Wire format version written and accepted.
inline constexpr std::uint8_t kCoopVersion = 2;
/// Capacity of image points in one message.
inline constexpr std::size_t kCoopMaxImagePoints = 16;
/// Capacity of inter-robot ranges in one message.
inline constexpr std::size_t kCoopMaxRanges = 8;
/// Capacity of echoes (one per teammate) in one message.
inline constexpr std::size_t kCoopMaxEchoes = 8;
/// Capacity of (x, y, yaw) boxes of a shared domain.
inline constexpr std::size_t kCoopMaxDomainBoxes = 8;
/// Largest |x|, |y|, |z| bound of a shared domain, metres.
inline constexpr double kCoopMaxDomainCoordM = 1e6;
/// Fixed header length (magic to t_send_us), bytes.
inline constexpr std::size_t kCoopHeaderLen = 28;
/// Length of a domain section without its boxes, bytes.
inline constexpr std::size_t kCoopDomainLen = 58;
/// Length of one box of a domain section, bytes.
inline constexpr std::size_t kCoopDomainBoxLen = 24;
/// Largest frame (all sections, full counts, CRC), bytes.
inline constexpr std::size_t kCoopMaxFrame = kCoopHeaderLen + 28 + 12 + 12 + 22 * kCoopMaxImagePoints +
                                             13 * kCoopMaxRanges + 19 * kCoopMaxEchoes + kCoopDomainLen +
                                             kCoopDomainBoxLen * kCoopMaxDomainBoxes + 2;

/// Length of the signature of a signed frame (link id, 48-bit timestamp, 48-bit signature), bytes.
inline constexpr std::size_t kCoopSignatureLen = 13;
/// Largest signed frame, bytes.
inline constexpr std::size_t kCoopMaxSignedFrame = kCoopMaxFrame + kCoopSignatureLen;

/// Signing parameters of a frame to send.
struct CoopSigning {
  std::array<std::uint8_t, 32> key{};  ///< the team key
  std::uint8_t link_id = 0;            ///< link id written into the signature
  std::uint64_t timestamp = 0;         ///< 48 bits, 10 µs units, strictly increasing per link
};

/// A receiver's authentication settings.
struct CoopAuth {
  bool has_key = false;                ///< signatures are checked (and timestamps) with key
  bool require_signed = true;          ///< with has_key: unsigned frames are dropped (counted)
  std::array<std::uint8_t, 32> key{};  ///< the team key (used when has_key)
};

/// One landmark seen in the robot's image: pixel intervals containing the true projection.
struct CoopImagePoint {
  std::uint16_t landmark_id = 0;                     ///< landmark id in the shared scene
  Interval u_px /**< image column, pixels */, v_px;  ///< image row, pixels
  std::int32_t dt_us = 0;                            ///< earliest possible capture time minus t_epoch_us, µs
  /// Member-wise equality.
  friend constexpr bool operator==(const CoopImagePoint&, const CoopImagePoint&) = default;
};
/// One UWB range from this robot to a teammate, as an interval containing the truth.
struct CoopRange {
  std::uint8_t peer_robot = 0;  ///< robot id of the teammate
  Interval range_m;             ///< antenna-to-antenna distance, metres
  std::int32_t dt_us = 0;       ///< earliest possible capture time minus t_epoch_us, µs
  /// Member-wise equality.
  friend constexpr bool operator==(const CoopRange&, const CoopRange&) = default;
};

/// The last message received from one robot, repeated for its two-way time transfer.
struct CoopEcho {
  std::uint8_t robot_id = 0;    ///< the robot whose message is echoed
  std::uint16_t seq = 0;        ///< that message's seq
  std::uint64_t t_send_us = 0;  ///< that message's t_send_us (the echoed robot's clock)
  std::uint64_t t_rx_us = 0;    ///< when its last byte had arrived, µs of the echoing robot's clock
  /// Member-wise equality.
  friend constexpr bool operator==(const CoopEcho&, const CoopEcho&) = default;
};

/// The sender's own pose domain at one instant (the domain section of the file comment).
struct CoopDomain {
  /// Earliest possible instant at which the domain holds minus t_epoch_us, µs (sender's clock).
  std::int32_t dt_us = 0;
  std::uint32_t span_us = 0;                   ///< the instant lies in [T + dt_us, T + dt_us + span_us], µs
  SolveStatus status = SolveStatus::Complete;  ///< the sender's solve status of that epoch (one with an enclosure)
  PoseBox hull;                                ///< x, y, z (m), roll, pitch, yaw (rad) in W; yaw an arc
  /// (x, y, yaw) boxes whose union holds the pose (with the hull); none: the hull alone.
  StaticVector<XyYawBox, kCoopMaxDomainBoxes> boxes;
};

/// One robot's measurements for one epoch, as intervals that contain the truth.
struct CoopMessage {
  std::uint8_t robot_id = 0;     ///< sender's robot id
  std::uint16_t seq = 0;         ///< sender's message counter (wraps)
  std::uint64_t t_epoch_us = 0;  ///< epoch time, µs of the sender's host clock
  /// The sender's clock no later than the frame left it (set just before encoding), µs.
  std::uint64_t t_send_us = 0;
  bool has_attitude = false /**< roll_rad, pitch_rad, yaw_rad are set */, has_altitude = false /**< z_m is set */,
       has_base_range = false;  ///< base_range_m is set
  Interval roll_rad /**< roll of R in W, rad */, pitch_rad /**< pitch of R in W, rad */,
      yaw_rad;                        ///< yaw of R in W, rad
  std::int32_t attitude_dt_us = 0;    ///< earliest possible attitude capture minus t_epoch_us, µs
  Interval z_m;                       ///< z of R in W (up), metres
  std::int32_t altitude_dt_us = 0;    ///< earliest possible altitude capture minus t_epoch_us, µs
  Interval base_range_m;              ///< UWB range to the base station, metres
  std::int32_t base_range_dt_us = 0;  ///< earliest possible base range capture minus t_epoch_us, µs
  StaticVector<CoopImagePoint, kCoopMaxImagePoints> image_points;  ///< landmarks seen
  StaticVector<CoopRange, kCoopMaxRanges> ranges;                  ///< ranges to teammates
  StaticVector<CoopEcho, kCoopMaxEchoes> echoes;                   ///< last message heard from each teammate
  bool has_domain = false;                                         ///< domain is set (the domain section)
  CoopDomain domain;                                               ///< the sender's own domain
};

/// True when a decoder accepts the domain section of d (the limits of the file comment).
[[nodiscard]] bool coop_domain_ok(const CoopDomain& d) noexcept;

/// Encodes m; returns the frame length, or 0 when out is too small or a count exceeds
/// its capacity, or an interval is empty/NaN, or the domain is one the decoder refuses.
[[nodiscard]] std::size_t encode_coop(const CoopMessage& m, std::span<std::uint8_t> out) noexcept;
/// Same, signed with s (flag bit 7 and a 13-byte signature); 0 also when s.timestamp exceeds 48 bits.
[[nodiscard]] std::size_t encode_coop_signed(const CoopMessage& m, const CoopSigning& s,
                                             std::span<std::uint8_t> out) noexcept;

/// Receiver of decoded cooperative messages.
class CoopSink {
 public:
  virtual ~CoopSink() = default;
  /// One valid message m whose last byte arrived at t_rx_us (µs, host clock).
  virtual void on_coop(const CoopMessage& m, std::uint64_t t_rx_us) noexcept = 0;
};

/// Byte-fed decoder. Rejects bad CRC, unknown versions, impossible lengths and values
/// (NaN or reversed intervals, negative ranges, angles beyond ±2π, counts over capacity);
/// skips and counts whole version-1 frames (old_versions(), also in frames_ignored). With a
/// key it rejects forged frames (bad signature: forged(), also in bad_checksum, rescanned
/// like a bad CRC), replayed ones (replayed(), whole) and, when required, unsigned ones
/// (unsigned_rejected(), whole); the last two also count in frames_ignored.
class CoopDecoder {
 public:
  /// A decoder with authentication settings auth (copied; default: no key, nothing checked).
  explicit CoopDecoder(const CoopAuth& auth = {}) noexcept : auth_(auth) {}
  /// Raises the local signing timestamp (10 µs units since 2015-01-01; see signing.hpp) that a
  /// new stream's first timestamp is checked against.
  void set_local_timestamp(std::uint64_t ts) noexcept { streams_.raise_local(ts); }
  /// Decodes bytes received at t_rx_us (µs, host clock); messages go to sink. Work O(bytes.size()).
  void feed(std::span<const std::uint8_t> bytes, std::uint64_t t_rx_us, CoopSink& sink) noexcept {
    scanner_.feed(*this, bytes, t_rx_us, sink, counters_);
  }
  /// What was decoded and dropped so far.
  [[nodiscard]] const DecoderCounters& counters() const noexcept { return counters_; }
  /// Checksum-valid frames of an older version (1), skipped whole.
  [[nodiscard]] std::uint32_t old_versions() const noexcept { return old_versions_; }
  /// Unsigned frames dropped because a signature is required.
  [[nodiscard]] std::uint32_t unsigned_rejected() const noexcept { return unsigned_rejected_; }
  /// Signed frames whose signature did not match the key.
  [[nodiscard]] std::uint32_t forged() const noexcept { return forged_; }
  /// Authentic frames dropped by the timestamp rule (replayed, or a new stream too old, or the stream table full).
  [[nodiscard]] std::uint32_t replayed() const noexcept { return replayed_; }
  /// Frames refused for an impossible domain section (also in bad_value).
  [[nodiscard]] std::uint32_t bad_domains() const noexcept { return bad_domains_; }
  /// Signed frames delivered (verified when a key is set).
  [[nodiscard]] std::uint32_t signed_frames() const noexcept { return signed_frames_; }
  /// Bytes buffered towards the next frame.
  [[nodiscard]] std::size_t pending() const noexcept { return scanner_.pending(); }

  /// FrameScanner protocol: true for a byte that may start a frame (0xB1).
  [[nodiscard]] bool is_sync(std::uint8_t b) const noexcept { return b == 0xB1; }
  /// FrameScanner protocol: whether buf starts with a whole frame with valid magic, version, lengths and CRC.
  [[nodiscard]] Verdict check(std::span<const std::uint8_t> buf) noexcept;
  /// FrameScanner protocol: decodes one checked frame received at t_rx_us.
  void on_frame(std::span<const std::uint8_t> frame, std::uint64_t t_rx_us, CoopSink& sink) noexcept;

 private:
  CoopAuth auth_;
  DecoderCounters counters_;
  std::uint32_t old_versions_ = 0, unsigned_rejected_ = 0, forged_ = 0, replayed_ = 0, signed_frames_ = 0,
                bad_domains_ = 0;
  SignStreams streams_;
  CoopMessage msg_;
  FrameScanner<kCoopMaxSignedFrame> scanner_;
};

}  // namespace boundloc::codec
