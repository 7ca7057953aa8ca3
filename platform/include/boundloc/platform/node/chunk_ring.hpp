// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// A fixed ring of byte chunks between one producer thread and one consumer thread:
/// storage is allocated once at construction, push() and drain() never allocate.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <span>
#include <vector>

namespace boundloc::node {

/// Up to `capacity` chunks of at most kBytes bytes, each with a port index and a time.
template <std::size_t kBytes>
class ChunkRing {
 public:
  /// One queued chunk: `n` bytes of `bytes` from (or to) port `port`, at time t_us.
  struct Chunk {
    std::uint8_t port = 0;                     ///< which port (the caller's numbering)
    std::uint64_t t_us = 0;                    ///< receive (or send) time, µs
    std::size_t n = 0;                         ///< bytes used in `bytes`
    std::array<std::uint8_t, kBytes> bytes{};  ///< the chunk's bytes, first n valid
    /// The n bytes of the chunk.
    [[nodiscard]] std::span<const std::uint8_t> view() const noexcept { return {bytes.data(), n}; }
  };

  /// Allocates the `capacity` chunks (at least one).
  explicit ChunkRing(std::size_t capacity) : slots_(capacity > 0 ? capacity : 1) {}

  /// Copies b (at most kBytes of it) as the newest chunk; false when the ring is full
  /// (the chunk is dropped and counted) or b is longer than kBytes (also counted).
  bool push(std::uint8_t port, std::uint64_t t_us, std::span<const std::uint8_t> b) noexcept {
    std::lock_guard<std::mutex> g(m_);
    if (head_ - tail_ == slots_.size() || b.size() > kBytes) {
      ++dropped_;
      return false;
    }
    Chunk& c = slots_[head_ % slots_.size()];
    c.port = port;
    c.t_us = t_us;
    c.n = b.size();
    if (!b.empty()) std::memcpy(c.bytes.data(), b.data(), b.size());
    ++head_;
    return true;
  }

  /// Calls f(chunk) on every chunk queued when it starts, oldest first, then frees them;
  /// f runs without the lock (the producer only writes free slots). At most capacity calls.
  template <class F>
  std::size_t drain(F&& f) {
    std::uint64_t head = 0, tail = 0;
    {
      std::lock_guard<std::mutex> g(m_);
      head = head_;
      tail = tail_;
    }
    for (std::uint64_t i = tail; i < head; ++i) f(static_cast<const Chunk&>(slots_[i % slots_.size()]));
    std::lock_guard<std::mutex> g(m_);
    tail_ = head;
    return static_cast<std::size_t>(head - tail);
  }

  /// True when no chunk is queued.
  [[nodiscard]] bool empty() const noexcept {
    std::lock_guard<std::mutex> g(m_);
    return head_ == tail_;
  }
  /// Chunks refused so far (ring full or too long).
  [[nodiscard]] std::uint64_t dropped() const noexcept {
    std::lock_guard<std::mutex> g(m_);
    return dropped_;
  }
  /// Number of chunks the ring holds at most.
  [[nodiscard]] std::size_t capacity() const noexcept { return slots_.size(); }

 private:
  mutable std::mutex m_;
  std::vector<Chunk> slots_;
  std::uint64_t head_ = 0, tail_ = 0;  ///< chunks pushed / freed so far; queued: [tail_, head_)
  std::uint64_t dropped_ = 0;
};

}  // namespace boundloc::node
