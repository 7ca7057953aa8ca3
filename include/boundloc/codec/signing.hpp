// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Replay protection of signed links (MAVLink v2 signing, mavlink.io/en/guide/message_signing.html,
/// and the cooperative link's signature, coop.hpp): the last accepted 48-bit timestamp of each
/// stream, in a fixed table. A stream is named by three bytes (MAVLink: system id, component
/// id, link id; coop: robot id, 0, link id). A signed frame is accepted only when its
/// timestamp is greater than its stream's last accepted one, and a new stream's first
/// timestamp only when it is not more than one minute (6 000 000 units of 10 µs) behind the
/// local timestamp. The local timestamp is the largest of what the owner set and of every
/// accepted timestamp (the MAVLink rule). Check the signature first: only authentic frames
/// may touch the table.
#include <array>
#include <cstddef>
#include <cstdint>

namespace boundloc::codec {

/// Largest 48-bit signing timestamp.
inline constexpr std::uint64_t kSignTimestampMax = (std::uint64_t{1} << 48) - 1;
/// How far a new stream's first timestamp may be behind the local one: 1 minute in 10 µs units.
inline constexpr std::uint64_t kSignNewStreamWindow = 6'000'000;
/// Streams remembered (MAVLink keeps 16 per channel; a team has at most a few dozen).
inline constexpr std::size_t kMaxSignStreams = 32;
/// Unix time of the signing epoch 2015-01-01T00:00:00Z, seconds.
inline constexpr std::uint64_t kSignEpochUnixS = 1'420'070'400;

/// What SignStreams::accept() decided.
enum class StreamVerdict : std::uint8_t {
  Accepted,   ///< newer than the stream's last timestamp (or a new stream within the window): recorded
  Replayed,   ///< not greater than the stream's last accepted timestamp
  TooOld,     ///< a new stream more than kSignNewStreamWindow behind the local timestamp
  TableFull,  ///< a new stream, and kMaxSignStreams streams are known already
};

/// Last accepted timestamp per stream, fixed memory, work O(kMaxSignStreams) per call.
class SignStreams {
 public:
  /// Applies the timestamp rule to timestamp ts of stream (a, b, link) and records it when accepted.
  [[nodiscard]] StreamVerdict accept(std::uint8_t a, std::uint8_t b, std::uint8_t link, std::uint64_t ts) noexcept {
    for (std::size_t i = 0; i < n_; ++i) {
      Entry& e = e_[i];
      if (e.a != a || e.b != b || e.link != link) continue;
      if (ts <= e.ts) return StreamVerdict::Replayed;
      e.ts = ts;
      raise_local(ts);
      return StreamVerdict::Accepted;
    }
    if (ts + kSignNewStreamWindow < local_) return StreamVerdict::TooOld;
    if (n_ == kMaxSignStreams) return StreamVerdict::TableFull;
    e_[n_++] = Entry{a, b, link, ts};
    raise_local(ts);
    return StreamVerdict::Accepted;
  }
  /// Raises the local timestamp to ts (10 µs units since 2015-01-01; never lowers it).
  void raise_local(std::uint64_t ts) noexcept {
    if (ts > local_) local_ = ts;
  }
  /// The local timestamp: the largest set or accepted so far (0: none).
  [[nodiscard]] std::uint64_t local_timestamp() const noexcept { return local_; }
  /// Streams known.
  [[nodiscard]] std::size_t size() const noexcept { return n_; }

 private:
  struct Entry {
    std::uint8_t a = 0, b = 0, link = 0;
    std::uint64_t ts = 0;
  };
  std::array<Entry, kMaxSignStreams> e_{};
  std::size_t n_ = 0;
  std::uint64_t local_ = 0;
};

}  // namespace boundloc::codec
