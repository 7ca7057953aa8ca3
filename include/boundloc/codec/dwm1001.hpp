// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Qorvo/Decawave DWM1001 (PANS firmware) TLV API decoder (PROTOCOLS.md §2.1): the
/// status TLV, the position TLV and the tag's ranges (0x49) of a loc_get response.
///
/// The TLV API has no checksum, so the decoder tracks the response it expects: a status
/// TLV `40 01 err` first, then the data TLVs of the request that was sent (loc_get by
/// default). A TLV outside that sequence, or one whose length or fields are impossible,
/// is bad: one byte is dropped and the stream rescanned. A partial response is dropped
/// after `timeout_us` of silence.
#include <cstddef>
#include <cstdint>
#include <span>

#include "boundloc/codec/frame_scanner.hpp"
#include "boundloc/hal/samples.hpp"

namespace boundloc::codec {

/// TLV value length bound, bytes (the scan buffer holds this plus type and length).
inline constexpr std::size_t kDwmMaxTlv = 255;
/// Most anchor entries accepted in one 0x49 ranges TLV.
inline constexpr std::size_t kDwmMaxAnchors = 4;
/// Half-width of the millimetre wire rounding of distances and positions, metres.
inline constexpr double kDwmQuantM = 0.0005;

/// TLV request types (first byte of a request).
enum class DwmRequest : std::uint8_t {
  PosGet = 0x02,      ///< dwm_pos_get: own position
  UpdRateSet = 0x03,  ///< dwm_upd_rate_set: set the update rates
  UpdRateGet = 0x04,  ///< dwm_upd_rate_get: read the update rates
  CfgGet = 0x08,      ///< dwm_cfg_get: node configuration
  LocGet = 0x0C,      ///< dwm_loc_get: own position and the ranges to anchors
  Reset = 0x14,       ///< dwm_reset: reboot the module
};

/// Decoder configuration.
struct DwmConfig {
  hal::SourceId source{hal::SourceKind::Uwb, 1};  ///< source written into every sample
  /// Node id reported as RangeSample::from_node: the tag's own node id (the TLVs do not carry
  /// it; the epoch assembler keeps only ranges measured by the robot's own uwb_node).
  std::uint32_t self_node = 0;
  double max_range_m = 500.0;          ///< longer distances are dropped as bad values, metres
  std::uint64_t timeout_us = 100'000;  ///< silence after which poll() drops a partial response, µs
};

/// Byte-fed DWM1001 TLV decoder: PositionSample for the own position, one RangeSample per
/// anchor entry.
class Dwm1001Decoder {
 public:
  /// A decoder for one module with configuration cfg (copied); expects a loc_get response first.
  explicit Dwm1001Decoder(const DwmConfig& cfg = {}) noexcept : cfg_(cfg) {}
  /// Tells the decoder which request was just sent; the next response is parsed for it.
  void request_sent(DwmRequest r) noexcept {
    expected_ = r;
    phase_ = Phase::Status;
  }
  /// Decodes bytes received at t_rx_us (µs, host clock); samples go to sink. Work O(bytes.size()).
  void feed(std::span<const std::uint8_t> bytes, std::uint64_t t_rx_us, hal::SampleSink& sink) noexcept;
  /// Drops a partial response if the line has been silent for timeout_us at now_us.
  void poll(std::uint64_t now_us) noexcept;
  /// What was decoded and dropped so far.
  [[nodiscard]] const DecoderCounters& counters() const noexcept { return counters_; }
  /// Bytes buffered towards the next TLV.
  [[nodiscard]] std::size_t pending() const noexcept { return scanner_.pending(); }
  /// Responses whose status TLV reported an error (value = the last error code).
  [[nodiscard]] std::uint32_t status_errors() const noexcept { return status_errors_; }
  /// Error code of the last status TLV (0 = ok).
  [[nodiscard]] std::uint8_t last_status() const noexcept { return last_status_; }
  /// Last update rates from upd_rate_get (units of 100 ms).
  [[nodiscard]] std::uint16_t update_rate() const noexcept { return upd_rate_; }

  /// FrameScanner protocol: true for a type byte that may come next (status, or the expected data TLV).
  [[nodiscard]] bool is_sync(std::uint8_t b) const noexcept;
  /// FrameScanner protocol: whether buf starts with a whole TLV of possible length and fields.
  [[nodiscard]] Verdict check(std::span<const std::uint8_t> buf) noexcept;
  /// FrameScanner protocol: decodes one checked TLV received at t_rx_us.
  void on_frame(std::span<const std::uint8_t> frame, std::uint64_t t_rx_us, hal::SampleSink& sink) noexcept;

 private:
  enum class Phase : std::uint8_t { Status, Data, Ranges };
  [[nodiscard]] std::uint8_t expected_data_type() const noexcept;
  DwmConfig cfg_;
  DecoderCounters counters_;
  DwmRequest expected_ = DwmRequest::LocGet;
  Phase phase_ = Phase::Status;
  std::uint64_t last_rx_us_ = 0;
  std::uint32_t status_errors_ = 0;
  std::uint8_t last_status_ = 0;
  std::uint16_t upd_rate_ = 0;
  FrameScanner<kDwmMaxTlv + 2> scanner_;
};

/// One anchor entry of a 0x49 TLV (encoder input).
struct DwmAnchorEntry {
  std::uint16_t address = 0;            ///< anchor's 16-bit UWB address
  std::uint32_t distance_mm = 0;        ///< tag-to-anchor distance, mm (0 = no measurement)
  std::uint8_t distance_quality = 100;  ///< distance quality factor, 0..100
  std::int32_t x_mm = 0 /**< anchor x in the DWM network frame, mm */, y_mm = 0 /**< anchor y, mm */,
               z_mm = 0;                ///< anchor z, mm
  std::uint8_t position_quality = 100;  ///< anchor position quality factor, 0..100
};

/// Encodes a tag's loc_get response (status ok, own position, anchor list); returns its
/// length or 0 (too many anchors, out too small).
[[nodiscard]] std::size_t encode_dwm_loc_get_response(std::int32_t x_mm, std::int32_t y_mm, std::int32_t z_mm,
                                                      std::uint8_t quality, std::span<const DwmAnchorEntry> anchors,
                                                      std::span<std::uint8_t> out) noexcept;

}  // namespace boundloc::codec
