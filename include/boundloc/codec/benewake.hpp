// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Benewake TF-family rangefinder 9-byte frame decoder (PROTOCOLS.md §4).
#include <cstddef>
#include <cstdint>
#include <span>

#include "boundloc/codec/frame_scanner.hpp"
#include "boundloc/hal/samples.hpp"

namespace boundloc::codec {

/// Length of one frame in bytes (0x59 0x59 header included).
inline constexpr std::size_t kBenewakeFrameLen = 9;
/// Centimetre resolution: half-width of the rounding in metres.
inline constexpr double kBenewakeQuantM = 0.005;

/// Which frame variant bytes 6-7 carry.
enum class BenewakeModel : std::uint8_t {
  TfMini,      ///< original TFmini: mode byte (02 short, 07 long) + spare
  TfMiniPlus,  ///< TFmini Plus / S / TF-Luna / TF02: temperature u16, °C = raw/8 - 256
};

/// Model and datasheet validity window.
struct BenewakeConfig {
  hal::SourceId source{hal::SourceKind::Rangefinder, 0};  ///< source written into each sample
  BenewakeModel model = BenewakeModel::TfMiniPlus;        ///< frame variant of the device
  /// Readings with strength outside [min_strength, max_strength] are "no measurement".
  ///@{
  std::uint16_t min_strength = 100;
  std::uint16_t max_strength = 65534;
  ///@}
  /// Readings at or above this distance (cm) are clamped by the device: no measurement.
  std::uint16_t max_distance_cm = 1200;
};

/// One decoded frame (also the encoder input).
struct BenewakeFrame {
  std::uint16_t distance_cm = 0;  ///< measured distance, centimetres
  std::uint16_t strength = 0;     ///< signal strength, device units
  std::uint16_t extra = 0;        ///< temperature raw (Plus) or mode byte (TFmini)
};

/// Byte-fed decoder; emits an AltitudeSample of kind RangeDown (raw distance) per valid reading.
class BenewakeDecoder {
 public:
  /// A decoder for one device stream.
  explicit BenewakeDecoder(const BenewakeConfig& cfg = {}) noexcept : cfg_(cfg) {}
  /// Decodes bytes received at t_rx_us (µs, host clock); samples go to sink. Work O(bytes.size()).
  void feed(std::span<const std::uint8_t> bytes, std::uint64_t t_rx_us, hal::SampleSink& sink) noexcept {
    scanner_.feed(*this, bytes, t_rx_us, sink, counters_);
  }
  /// What was decoded and dropped so far.
  [[nodiscard]] const DecoderCounters& counters() const noexcept { return counters_; }
  /// Bytes buffered towards the next frame.
  [[nodiscard]] std::size_t pending() const noexcept { return scanner_.pending(); }
  /// The last valid frame's raw fields (also for readings flagged invalid).
  [[nodiscard]] const BenewakeFrame& last_frame() const noexcept { return last_; }
  /// Temperature of the last frame in °C (Plus-family models only).
  [[nodiscard]] double last_temperature_c() const noexcept { return last_.extra / 8.0 - 256.0; }

  /// FrameScanner protocol: true for a byte that may start a frame (0x59).
  [[nodiscard]] bool is_sync(std::uint8_t b) const noexcept { return b == 0x59; }
  /// FrameScanner protocol: whether buf starts with a whole valid frame.
  [[nodiscard]] Verdict check(std::span<const std::uint8_t> buf) noexcept;
  /// FrameScanner protocol: decodes one checked frame received at t_rx_us.
  void on_frame(std::span<const std::uint8_t> frame, std::uint64_t t_rx_us, hal::SampleSink& sink) noexcept;

 private:
  BenewakeConfig cfg_;
  DecoderCounters counters_;
  BenewakeFrame last_;
  FrameScanner<kBenewakeFrameLen> scanner_;
};

/// Encodes one 9-byte frame; returns 9, or 0 if out is too small.
[[nodiscard]] std::size_t encode_benewake(const BenewakeFrame& f, std::span<std::uint8_t> out) noexcept;

}  // namespace boundloc::codec
