// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// DWM1001 shell-mode stream decoder (PROTOCOLS.md §2.3): `lec` lines
/// `DIST,<n>,AN0,<id>,<x>,<y>,<z>,<dist>,...[,POS,<x>,<y>,<z>,<q>]` and `lep` lines
/// `POS,<x>,<y>,<z>,<q>`. Each anchor group is parsed on its own and a malformed one
/// is dropped (lines arrive garbled at high rates); numbers are metres with two
/// decimals, so the wire rounding is ±0.005 m. Other lines (prompt, echo, `les`) are
/// counted as ignored. Byte-fed, no heap, lines bounded by kDwmShellMaxLine.
#include <cstddef>
#include <cstdint>
#include <span>

#include "boundloc/codec/frame_scanner.hpp"
#include "boundloc/hal/samples.hpp"

namespace boundloc::codec {

/// Longest line held, bytes; a longer line is dropped whole.
inline constexpr std::size_t kDwmShellMaxLine = 256;
/// Half-width of the wire rounding of distances and positions, metres (two decimals).
inline constexpr double kDwmShellQuantM = 0.005;

/// Decoder identity and limits.
struct DwmShellConfig {
  hal::SourceId source{hal::SourceKind::Uwb, 1};  ///< source written into each sample
  std::uint32_t self_node = 0;                    ///< node id written as from_node of each range (the tag itself)
  double max_range_m = 500.0;                     ///< distances above this (metres) are rejected as bad values
};

/// Byte-fed shell-mode decoder; emits a RangeSample per anchor group and a PositionSample per POS.
class Dwm1001ShellDecoder {
 public:
  /// A decoder for one module stream.
  explicit Dwm1001ShellDecoder(const DwmShellConfig& cfg = {}) noexcept : cfg_(cfg) {}
  /// Decodes bytes received at t_rx_us (µs, host clock); samples go to sink. Work O(bytes.size()).
  void feed(std::span<const std::uint8_t> bytes, std::uint64_t t_rx_us, hal::SampleSink& sink) noexcept;
  /// What was decoded and dropped so far.
  [[nodiscard]] const DecoderCounters& counters() const noexcept { return counters_; }
  /// Bytes buffered towards the next line.
  [[nodiscard]] std::size_t pending() const noexcept { return n_; }

 private:
  void line(std::uint64_t t_rx_us, hal::SampleSink& sink) noexcept;
  DwmShellConfig cfg_;
  DecoderCounters counters_;
  char buf_[kDwmShellMaxLine] = {};
  std::size_t n_ = 0;
  bool overflow_ = false;
};

}  // namespace boundloc::codec
