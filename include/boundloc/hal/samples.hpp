// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Timestamped measurement samples produced by the codecs and consumed by the epoch
/// assembler. Units: metres, radians, pixels; time: µs of the host monotonic clock.
///
/// Two times per sample: `t_rx_us` is when the last byte (or the frame) reached the
/// host; `t_sample_us` is the capture time on the host clock. A codec knows only the
/// arrival, so it sets t_sample_us = t_rx_us, an upper bound (the capture happened no
/// later); the assembler subtracts the configured transport latency bound. The
/// device's own time field is kept apart in `device_time_us` (0 when the protocol has
/// none).
///
/// Error bounds: `quant_*` is the half-width of the codec's rounding (the wire
/// resolution), known exactly by the codec. The sensor's accuracy is not on the wire:
/// it comes from the sensor configuration and is added by the assembler.
#include <cstdint>

#include "boundloc/interval.hpp"

namespace boundloc::hal {

/// Kind of device a sample came from.
enum class SourceKind : std::uint8_t {
  Uwb,          ///< UWB ranging module (LinkTrack, DWM1001)
  Autopilot,    ///< flight controller over MAVLink
  Rangefinder,  ///< serial lidar altimeter
  Camera,       ///< camera + landmark detector
  Teammate,     ///< decoded cooperative message of another robot
  Simulator,    ///< synthetic
};

/// Which device produced a sample: its kind and an index among devices of that kind.
struct SourceId {
  SourceKind kind = SourceKind::Simulator;  ///< kind of device
  std::uint8_t device = 0;                  ///< index among the devices of that kind
  /// Member-wise equality.
  friend constexpr bool operator==(const SourceId&, const SourceId&) = default;
};

/// The fields every sample carries: its two times and its source. The sample types
/// below derive from it (`s.t_rx_us` as a member of each).
struct SampleHeader {
  std::uint64_t t_sample_us = 0;  ///< capture time, µs host clock (codecs set t_rx_us: an upper bound)
  std::uint64_t t_rx_us = 0;      ///< arrival time of the frame, µs of the host clock
  SourceId source{};              ///< the device that produced it
  /// Member-wise equality.
  friend constexpr bool operator==(const SampleHeader&, const SampleHeader&) = default;
};

/// Attitude of the robot frame R in the world frame W (z up, R = x forward, y left,
/// z up; R_WR = Rz(yaw) Ry(pitch) Rx(roll)). Angles in radians.
struct AttitudeSample : SampleHeader {
  std::uint64_t device_time_us = 0;  ///< the device's own time stamp, µs (0 when the protocol has none)
  double roll_rad = 0.0;             ///< roll of R in W, radians
  double pitch_rad = 0.0;            ///< pitch of R in W, radians
  double yaw_rad = 0.0;              ///< yaw of R in W, radians
  /// Half-width of the wire rounding of each angle (float32: a few ulp).
  double quant_rad = 0.0;
  /// Member-wise equality.
  friend constexpr bool operator==(const AttitudeSample&, const AttitudeSample&) = default;
};

/// What an altitude sample measures.
enum class AltitudeKind : std::uint8_t {
  LocalUp,          ///< z of R in a local world frame, up positive (autopilot altitude_local)
  Relative,         ///< above the home position (autopilot altitude_relative)
  GroundClearance,  ///< distance to the ground below, vertical (autopilot bottom_clearance)
  RangeDown,        ///< raw slant distance of a downward rangefinder (needs roll, pitch)
};

/// One altitude reading in metres.
struct AltitudeSample : SampleHeader {
  std::uint64_t device_time_us = 0;           ///< the device's own time stamp, µs (0 when the protocol has none)
  AltitudeKind kind = AltitudeKind::LocalUp;  ///< what altitude_m measures
  double altitude_m = 0.0;                    ///< the reading, metres (meaning per kind)
  /// Half-width of the wire rounding (e.g. 0.005 m for a centimetre field).
  double quant_m = 0.0;
  /// Member-wise equality.
  friend constexpr bool operator==(const AltitudeSample&, const AltitudeSample&) = default;
};

/// One UWB range between two antennas, identified by their module node ids
/// (LinkTrack node id, DWM1001 anchor address); the assembler maps ids to robots and
/// to the base station through its configuration.
struct RangeSample : SampleHeader {
  std::uint64_t device_time_us = 0;  ///< the device's own time stamp, µs (0 when the protocol has none)
  std::uint32_t from_node = 0;  ///< id of the measuring module (from the wire, else the decoder's configured own id)
  std::uint32_t to_node = 0;    ///< id of the other module
  double range_m = 0.0;         ///< antenna-to-antenna distance, metres
  double quant_m = 0.0;         ///< half-width of the wire rounding of range_m, metres
  /// Signal levels in dBm (first path and total received power); 0 when not reported.
  ///@{
  float fp_rssi_dbm = 0.0f;
  float rx_rssi_dbm = 0.0f;
  ///@}
  /// Member-wise equality.
  friend constexpr bool operator==(const RangeSample&, const RangeSample&) = default;
};

/// One landmark corner/centre seen by the camera: undistorted pixel intervals that
/// contain the true projection (the camera path sizes them). Header: t_sample_us is the
/// frame exposure time, t_rx_us when the detection became available (host clock).
struct ImagePointSample : SampleHeader {
  std::uint16_t landmark_id = 0;  ///< which landmark (id in the scene)
  Interval u_px;                  ///< undistorted column, pixels
  Interval v_px;                  ///< undistorted row, pixels
  /// Member-wise equality.
  friend constexpr bool operator==(const ImagePointSample&, const ImagePointSample&) = default;
};

/// Position reported by a positioning device itself (DWM1001 tag), metres in the
/// device's frame; quality 0..100 %.
struct PositionSample : SampleHeader {
  /// Position in the device's frame, metres.
  ///@{
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;
  ///@}
  double quant_m = 0.0;          ///< half-width of the wire rounding of each coordinate, metres
  std::uint8_t quality_pct = 0;  ///< the device's quality figure, 0..100 %
  /// Member-wise equality.
  friend constexpr bool operator==(const PositionSample&, const PositionSample&) = default;
};

/// Receiver of decoded samples. Every method has an empty default, so a consumer
/// overrides what it needs. Called synchronously from inside a codec's feed().
class SampleSink {
 public:
  virtual ~SampleSink() = default;
  /// An attitude was decoded.
  virtual void on_attitude(const AttitudeSample&) noexcept {}
  /// An altitude was decoded.
  virtual void on_altitude(const AltitudeSample&) noexcept {}
  /// A UWB range was decoded.
  virtual void on_range(const RangeSample&) noexcept {}
  /// An image point was produced by the camera path.
  virtual void on_image_point(const ImagePointSample&) noexcept {}
  /// A device-computed position was decoded.
  virtual void on_position(const PositionSample&) noexcept {}
};

}  // namespace boundloc::hal
