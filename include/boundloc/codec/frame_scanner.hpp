// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// The byte-fed framing state machine shared by every decoder.
///
/// Bytes are appended one at a time to a fixed buffer that always starts at a sync
/// byte. After each byte the protocol's `check()` looks at the buffer and answers:
/// need more bytes, a complete frame of some length, or bad. A bad buffer loses one
/// byte (its sync byte) and is rescanned from the next sync byte, so a corrupt length
/// never makes the decoder skip good data. Decisions depend on buffer contents only,
/// hence any chunking of the input gives the same frames. Each held byte keeps the
/// time of the read that delivered it, so a frame is stamped with the arrival of its
/// last byte even when a false header held it back. Work per fed byte is bounded by
/// the buffer capacity; there is no heap.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

namespace boundloc::codec {

/// Why a frame or a value was dropped; the counters below count each reason.
enum class DropReason : std::uint8_t { None, BadChecksum, BadLength, BadHeader, Unsupported, BadValue, Timeout };

/// Counters every decoder keeps (part of the interface; never reset by the decoder).
struct DecoderCounters {
  std::uint32_t frames_ok = 0;       ///< frames with a valid checksum and structure
  std::uint32_t frames_ignored = 0;  ///< valid frames of types we do not decode (skipped whole)
  std::uint32_t bad_checksum = 0;    ///< candidate frames rejected on checksum (or signature)
  std::uint32_t bad_length = 0;      ///< candidate frames rejected on an impossible length
  std::uint32_t bad_header = 0;      ///< candidate frames rejected on an impossible header field
  std::uint32_t bad_value = 0;       ///< values rejected inside valid frames (NaN, negative, out of range)
  std::uint32_t no_measurement = 0;  ///< values the device itself flags as invalid
  std::uint32_t timeouts = 0;        ///< partial frames discarded after silence
  std::uint64_t bytes_skipped = 0;   ///< bytes that were not part of any valid frame
  std::uint64_t bytes_fed = 0;       ///< every byte given to feed()
  std::uint32_t samples = 0;         ///< samples (or messages) delivered to the sink
  /// Member-wise equality.
  friend constexpr bool operator==(const DecoderCounters&, const DecoderCounters&) = default;
};

/// Result of a protocol's look at the buffer.
struct Verdict {
  /// What check() found: need more bytes, a whole frame, or a bad buffer; and the answer.
  ///@{
  enum class Kind : std::uint8_t { NeedMore, Frame, Bad } kind = Kind::NeedMore;
  ///@}
  std::size_t length = 0;                ///< frame length when kind == Frame
  DropReason reason = DropReason::None;  ///< when kind == Bad
  /// The buffer is a valid prefix: wait for more bytes.
  [[nodiscard]] static constexpr Verdict need_more() noexcept { return {}; }
  /// The buffer starts with a valid frame of n bytes.
  [[nodiscard]] static constexpr Verdict frame(std::size_t n) noexcept { return {Kind::Frame, n, DropReason::None}; }
  /// The buffer cannot start a valid frame, for reason r.
  [[nodiscard]] static constexpr Verdict bad(DropReason r) noexcept { return {Kind::Bad, 0, r}; }
};

/// Adds one to the counter of c that matches the reason r (None: nothing).
inline void count_drop(DecoderCounters& c, DropReason r) noexcept {
  switch (r) {
    case DropReason::BadChecksum: ++c.bad_checksum; break;
    case DropReason::BadLength: ++c.bad_length; break;
    case DropReason::BadHeader: ++c.bad_header; break;
    case DropReason::Unsupported: ++c.frames_ignored; break;
    case DropReason::BadValue: ++c.bad_value; break;
    case DropReason::Timeout: ++c.timeouts; break;
    case DropReason::None: break;
  }
}

/// Fixed-capacity framing buffer. `Protocol` provides
///   `bool is_sync(std::uint8_t) const noexcept`,
///   `Verdict check(std::span<const std::uint8_t>) noexcept` (never answers NeedMore
///   for a buffer of kCapacity bytes), and
///   `void on_frame(std::span<const std::uint8_t>, std::uint64_t t_rx_us, Sink&) noexcept`,
///   t_rx_us being the receive time of the frame's last byte.
template <std::size_t kCapacity>
class FrameScanner {
 public:
  /// Feeds bytes received at t_rx_us; frames found are passed to proto.on_frame() with the
  /// receive time of their last byte (this or an earlier read).
  template <class Protocol, class Sink>
  void feed(Protocol& proto, std::span<const std::uint8_t> bytes, std::uint64_t t_rx_us, Sink& sink,
            DecoderCounters& c) noexcept {
    c.bytes_fed += bytes.size();
    for (std::uint8_t b : bytes) {
      if (n_ == 0 && !proto.is_sync(b)) {
        ++c.bytes_skipped;
        continue;
      }
      buf_[n_] = b;
      t_rx_us_[n_] = t_rx_us;
      ++n_;
      process(proto, sink, c);
    }
  }

  /// Discards a partial frame (e.g. after a timeout); its bytes count as skipped.
  void discard(DecoderCounters& c) noexcept {
    c.bytes_skipped += n_;
    n_ = 0;
  }

  /// Bytes held while waiting for the rest of a frame.
  [[nodiscard]] std::size_t pending() const noexcept { return n_; }

 private:
  template <class Protocol, class Sink>
  void process(Protocol& proto, Sink& sink, DecoderCounters& c) noexcept {
    // Each pass removes at least one byte or stops: at most n_ passes.
    while (n_ > 0) {
      if (!proto.is_sync(buf_[0])) {
        drop(1);
        ++c.bytes_skipped;
        continue;
      }
      const Verdict v = proto.check(std::span<const std::uint8_t>(buf_, n_));
      if (v.kind == Verdict::Kind::NeedMore) {
        if (n_ < kCapacity) return;
        // A protocol must bound its lengths by kCapacity; treat a full buffer as bad.
        drop(1);
        ++c.bytes_skipped;
        ++c.bad_length;
        continue;
      }
      if (v.kind == Verdict::Kind::Bad || v.length == 0 || v.length > n_) {
        drop(1);
        ++c.bytes_skipped;
        count_drop(c, v.kind == Verdict::Kind::Bad ? v.reason : DropReason::BadLength);
        continue;
      }
      proto.on_frame(std::span<const std::uint8_t>(buf_, v.length), t_rx_us_[v.length - 1], sink);
      drop(v.length);
    }
  }

  void drop(std::size_t k) noexcept {
    std::memmove(buf_, buf_ + k, n_ - k);
    std::memmove(t_rx_us_, t_rx_us_ + k, (n_ - k) * sizeof(std::uint64_t));
    n_ -= k;
  }

  std::uint8_t buf_[kCapacity] = {};
  std::uint64_t t_rx_us_[kCapacity] = {};  // receive time of each held byte, µs
  std::size_t n_ = 0;
};

}  // namespace boundloc::codec
