// SPDX-License-Identifier: Apache-2.0
#pragma once
// Helpers for codec tests: hex parsing, a collecting sink, fault-injected streams.
#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "boundloc/codec/coop.hpp"
#include "boundloc/codec/mavlink.hpp"
#include "boundloc/hal/samples.hpp"

namespace boundloc::test {

inline std::vector<std::uint8_t> hex(const std::string& s) {
  std::vector<std::uint8_t> out;
  std::istringstream in(s);
  std::string tok;
  while (in >> tok) out.push_back(static_cast<std::uint8_t>(std::stoul(tok, nullptr, 16)));
  return out;
}

using AnySample =
    std::variant<hal::AttitudeSample, hal::AltitudeSample, hal::RangeSample, hal::PositionSample, codec::MavHeartbeat>;

/// Collects every sample, ignoring t_rx (chunking changes arrival times, not values).
class Collect : public codec::MavlinkSink, public codec::CoopSink {
 public:
  void on_attitude(const hal::AttitudeSample& s) noexcept override { push(s); }
  void on_altitude(const hal::AltitudeSample& s) noexcept override { push(s); }
  void on_range(const hal::RangeSample& s) noexcept override { push(s); }
  void on_position(const hal::PositionSample& s) noexcept override { push(s); }
  void on_heartbeat(const codec::MavFrame&, const codec::MavHeartbeat& h) noexcept override { all.emplace_back(h); }
  void on_frame(const codec::MavFrame& f) noexcept override { frames.push_back(f); }
  void on_coop(const codec::CoopMessage& m, std::uint64_t) noexcept override { coops.push_back(m); }
  std::vector<AnySample> all;
  std::vector<codec::MavFrame> frames;
  std::vector<codec::CoopMessage> coops;
  template <class T>
  std::vector<T> of() const {
    std::vector<T> v;
    for (const auto& a : all)
      if (const T* p = std::get_if<T>(&a)) v.push_back(*p);
    return v;
  }

 private:
  template <class T>
  void push(T s) {
    s.t_rx_us = 0;
    s.t_sample_us = 0;
    all.emplace_back(s);
  }
};

/// Where two sample lists first differ (for readable failures).
template <class T>
std::string first_diff(const std::vector<T>& a, const std::vector<T>& b) {
  std::size_t i = 0;
  while (i < a.size() && i < b.size() && a[i] == b[i]) ++i;
  if (i == a.size() && i == b.size()) return "equal";
  return "sizes " + std::to_string(a.size()) + " vs " + std::to_string(b.size()) + ", first difference at " +
         std::to_string(i);
}

/// Greedy in-order match of decoded samples against the expected ones: `unexpected`
/// samples match nothing (false samples), `lost` expected ones were never produced.
struct MatchStats {
  std::size_t matched = 0, unexpected = 0, lost = 0;
};
template <class T>
MatchStats match(const std::vector<T>& got, const std::vector<T>& expect) {
  MatchStats m;
  std::size_t j = 0;
  for (const T& g : got) {
    std::size_t k = j;
    while (k < expect.size() && k < j + 64 && !(expect[k] == g)) ++k;
    if (k < expect.size() && expect[k] == g) {
      m.lost += k - j;
      ++m.matched;
      j = k + 1;
    } else {
      ++m.unexpected;
    }
  }
  m.lost += expect.size() - j;
  return m;
}

/// Feeds bytes in random chunks (1..max_chunk) with increasing times.
template <class Decoder, class Sink>
void feed_chunked(Decoder& d, const std::vector<std::uint8_t>& bytes, Sink& sink, std::mt19937& rng,
                  std::size_t max_chunk) {
  std::size_t i = 0;
  std::uint64_t t = 1000;
  while (i < bytes.size()) {
    const std::size_t n = std::min<std::size_t>(bytes.size() - i, 1 + rng() % max_chunk);
    d.feed(std::span<const std::uint8_t>(bytes.data() + i, n), t, sink);
    i += n;
    t += 10;
  }
}

/// A stream built from valid frames with faults between and inside them.
struct FaultyStream {
  std::vector<std::uint8_t> bytes;
  std::vector<bool> frame_intact;         // per input frame: true if it was sent unmodified
  std::vector<std::size_t> frame_offset;  // per input frame: where it starts in bytes
  std::size_t intact_bytes = 0;
};

/// Garbage, truncated copies, flipped bits and bursts around the frames. Bursts are
/// uniform noise or stuck lines; noise dense in sync bytes is not used: an 8-bit sum
/// (LinkTrack, Benewake) accepts 1 in 256 random candidate frames, a limit of those
/// protocols that no decoder can remove.
/// `sync` is the protocol's first byte (bursts of it are adversarial); `flip_ok`
/// says whether a bit flip inside a frame is detectable (false for protocols without
/// checksum: then no frame is flipped).
inline FaultyStream make_faulty(const std::vector<std::vector<std::uint8_t>>& frames, std::uint8_t sync,
                                std::uint32_t seed, bool flip_ok = true, bool truncate = true) {
  std::mt19937 rng(seed);
  FaultyStream s;
  for (const auto& f : frames) {
    const unsigned what = rng() % 8;
    if (what == 0) {  // random garbage
      const std::size_t n = 1 + rng() % 40;
      for (std::size_t i = 0; i < n; ++i) s.bytes.push_back(static_cast<std::uint8_t>(rng()));
    } else if (what == 1 && truncate) {  // truncated copy of this frame
      const std::size_t n = 1 + rng() % (f.size() - 1);
      s.bytes.insert(s.bytes.end(), f.begin(), f.begin() + static_cast<std::ptrdiff_t>(n));
    } else if (what == 2) {  // burst: a long noise run, or a stuck line (00, FF, or the sync byte)
      const std::size_t n = 50 + rng() % 400;
      const unsigned kind = rng() % 4;
      const std::uint8_t stuck = kind == 1 ? 0x00 : kind == 2 ? 0xFF : sync;
      for (std::size_t i = 0; i < n; ++i) s.bytes.push_back(kind == 0 ? static_cast<std::uint8_t>(rng()) : stuck);
    }
    s.frame_offset.push_back(s.bytes.size());
    if (flip_ok && rng() % 6 == 0) {  // this frame arrives with one flipped bit
      auto g = f;
      g[rng() % g.size()] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
      s.bytes.insert(s.bytes.end(), g.begin(), g.end());
      s.frame_intact.push_back(false);
    } else {
      s.bytes.insert(s.bytes.end(), f.begin(), f.end());
      s.frame_intact.push_back(true);
      s.intact_bytes += f.size();
    }
  }
  return s;
}

}  // namespace boundloc::test
