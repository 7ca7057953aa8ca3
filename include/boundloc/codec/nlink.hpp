// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Nooploop LinkTrack (NLink protocol) decoder: NodeFrame3 (0x05), NodeFrame2 (0x04) and
/// TagFrame0 (0x01) ranges; every other frame type is checked and skipped
/// (PROTOCOLS.md §1). In distributed-ranging mode one module reports its ranges to every
/// other node, so the same parser gives the base-station and the UAV-to-UAV ranges.
#include <cstddef>
#include <cstdint>
#include <span>

#include "boundloc/codec/frame_scanner.hpp"
#include "boundloc/hal/samples.hpp"

namespace boundloc::codec {

/// Largest NLink frame we hold (AnchorFrame0 is 896 bytes); longer claimed lengths are bad.
inline constexpr std::size_t kNlinkMaxFrame = 1024;
/// Range resolution of the wire (mm): half-width of the rounding.
inline constexpr double kNlinkRangeQuantM = 0.0005;

/// Decoder limits and identity.
struct NlinkConfig {
  hal::SourceId source{hal::SourceKind::Uwb, 0};  ///< source written into each sample
  /// Ranges above this are impossible for the module and rejected (m).
  double max_range_m = 500.0;
};

/// Byte-fed LinkTrack decoder. Emits one RangeSample per node entry with a valid distance.
class NlinkDecoder {
 public:
  /// A decoder for one module stream.
  explicit NlinkDecoder(const NlinkConfig& cfg = {}) noexcept : cfg_(cfg) {}
  /// Feeds bytes that had all arrived by t_rx_us. Work: O(bytes.size() · kNlinkMaxFrame).
  void feed(std::span<const std::uint8_t> bytes, std::uint64_t t_rx_us, hal::SampleSink& sink) noexcept {
    scanner_.feed(*this, bytes, t_rx_us, sink, counters_);
  }
  /// What was decoded and dropped so far.
  [[nodiscard]] const DecoderCounters& counters() const noexcept { return counters_; }
  /// Bytes buffered towards the next frame.
  [[nodiscard]] std::size_t pending() const noexcept { return scanner_.pending(); }

  // Protocol interface for FrameScanner.
  /// FrameScanner protocol: true for a byte that may start a frame (0x55).
  [[nodiscard]] bool is_sync(std::uint8_t b) const noexcept { return b == 0x55; }
  /// FrameScanner protocol: whether buf starts with a whole valid frame.
  [[nodiscard]] Verdict check(std::span<const std::uint8_t> buf) noexcept;
  /// FrameScanner protocol: decodes one checked frame received at t_rx_us.
  void on_frame(std::span<const std::uint8_t> frame, std::uint64_t t_rx_us, hal::SampleSink& sink) noexcept;

 private:
  void emit_range(std::uint32_t from, std::uint32_t to, std::int32_t dis_mm, std::uint8_t fp, std::uint8_t rx,
                  std::uint64_t device_time_us, std::uint64_t t_rx_us, hal::SampleSink& sink) noexcept;
  NlinkConfig cfg_;
  DecoderCounters counters_;
  FrameScanner<kNlinkMaxFrame> scanner_;
};

/// One node entry of a NodeFrame3 (for the encoder).
struct NlinkNodeEntry {
  std::uint8_t role = 1;         ///< role code of the remote node (0 node, 1 anchor, 2 tag, ...)
  std::uint8_t id = 0;           ///< node id of the remote node
  std::int32_t dis_mm = 0;       ///< distance, millimetres (24-bit signed on the wire)
  std::uint8_t fp_rssi_raw = 0;  ///< dBm = raw / -2
  std::uint8_t rx_rssi_raw = 0;  ///< dBm = raw / -2
};

/// NodeFrame3 header fields (for the encoder).
struct NlinkNodeFrame3 {
  std::uint8_t role = 2;                    ///< role code of this node (0 node, 1 anchor, 2 tag, ...)
  std::uint8_t id = 0;                      ///< node id of this node
  std::uint32_t local_time_ms = 0;          ///< module time, milliseconds
  std::uint32_t system_time_ms = 0;         ///< network-synchronised time, milliseconds
  std::uint16_t voltage_mv = 0;             ///< supply voltage, millivolts
  std::span<const NlinkNodeEntry> entries;  ///< node entries (at most 255)
};

/// Encodes a NodeFrame3 into out; returns its length (22 + 7 n), or 0 if out is too small
/// or n > 255.
[[nodiscard]] std::size_t encode_nlink_node_frame3(const NlinkNodeFrame3& f, std::span<std::uint8_t> out) noexcept;

}  // namespace boundloc::codec
