// SPDX-License-Identifier: Apache-2.0
#pragma once
// Shared by the libFuzzer targets: every decoder is fed the input whole and in
// chunks chosen by the input itself; both runs must give the same samples and the
// same counters, and no decoded value may be impossible.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <vector>

#include "boundloc/codec/coop.hpp"
#include "boundloc/codec/mavlink.hpp"
#include "boundloc/codec/sha256.hpp"
#include "boundloc/hal/samples.hpp"

#define FUZZ_CHECK(c)       \
  do {                      \
    if (!(c)) std::abort(); \
  } while (0)

namespace fuzz {

/// The key of the signed seeds (corpus/*/signed-replay): SHA-256("boundloc-test"), PROTOCOLS.md 3.5.
inline std::array<std::uint8_t, 32> seed_key() {
  boundloc::codec::Sha256 h;
  h.update(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>("boundloc-test"), 13));
  return h.finish();
}

struct Record : boundloc::codec::MavlinkSink, boundloc::codec::CoopSink {
  std::vector<double> v;  // a flat trace of every value delivered
  void on_attitude(const boundloc::hal::AttitudeSample& s) noexcept override {
    FUZZ_CHECK(std::isfinite(s.roll_rad) && std::fabs(s.roll_rad) <= 3.1416 && std::fabs(s.pitch_rad) <= 1.5709 &&
               std::fabs(s.yaw_rad) <= 3.1416);
    v.insert(v.end(), {1, s.roll_rad, s.pitch_rad, s.yaw_rad, static_cast<double>(s.device_time_us)});
  }
  void on_altitude(const boundloc::hal::AltitudeSample& s) noexcept override {
    FUZZ_CHECK(std::isfinite(s.altitude_m) && s.quant_m >= 0);
    v.insert(v.end(), {2, s.altitude_m, static_cast<double>(s.kind)});
  }
  void on_range(const boundloc::hal::RangeSample& s) noexcept override {
    FUZZ_CHECK(std::isfinite(s.range_m) && s.range_m > 0.0 && s.range_m <= 500.0);
    v.insert(v.end(), {3, s.range_m, static_cast<double>(s.from_node), static_cast<double>(s.to_node)});
  }
  void on_position(const boundloc::hal::PositionSample& s) noexcept override {
    FUZZ_CHECK(s.quality_pct <= 100);
    v.insert(v.end(), {4, s.x_m, s.y_m, s.z_m});
  }
  void on_heartbeat(const boundloc::codec::MavFrame&, const boundloc::codec::MavHeartbeat& h) noexcept override {
    v.insert(v.end(), {5, static_cast<double>(h.custom_mode), static_cast<double>(h.type)});
  }
  void on_frame(const boundloc::codec::MavFrame& f) noexcept override {
    FUZZ_CHECK(boundloc::codec::mav_message_info(f.msgid) != nullptr);
    v.insert(v.end(), {6, static_cast<double>(f.msgid), static_cast<double>(f.wire_len)});
  }
  void on_coop(const boundloc::codec::CoopMessage& m, std::uint64_t) noexcept override {
    FUZZ_CHECK(m.ranges.size() <= boundloc::codec::kCoopMaxRanges &&
               m.image_points.size() <= boundloc::codec::kCoopMaxImagePoints);
    if (m.has_base_range) FUZZ_CHECK(m.base_range_m.lb() >= 0 && !m.base_range_m.is_empty());
    if (m.has_domain) {  // every bound finite and ordered, the counts within capacity
      const auto ok = [](const boundloc::Interval& i) {
        return !i.is_empty() && std::isfinite(i.lb()) && std::isfinite(i.ub()) && i.lb() <= i.ub();
      };
      FUZZ_CHECK(m.domain.boxes.size() <= boundloc::codec::kCoopMaxDomainBoxes);
      FUZZ_CHECK(m.domain.status <= boundloc::SolveStatus::CapacityReached);
      for (std::size_t k = 0; k < 6; ++k) FUZZ_CHECK(ok(m.domain.hull[k]));
      for (const auto& b : m.domain.boxes) FUZZ_CHECK(ok(b[0]) && ok(b[1]) && ok(b[2]));
      v.insert(v.end(), {8, m.domain.hull[0].lb(), static_cast<double>(m.domain.boxes.size())});
    }
    v.insert(v.end(), {7, static_cast<double>(m.robot_id), static_cast<double>(m.ranges.size())});
  }
};

/// Feeds data whole and in input-chosen chunks; checks both runs agree.
template <class Decoder, class Sink = Record>
void run(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return;
  const std::size_t step = 1 + data[0] % 37;
  const std::span<const std::uint8_t> in(data + 1, size - 1);
  Decoder a, b;
  Sink ra, rb;
  a.feed(in, 1000, ra);
  for (std::size_t i = 0; i < in.size(); i += step) b.feed(in.subspan(i, std::min(step, in.size() - i)), 1000, rb);
  FUZZ_CHECK(ra.v.size() == rb.v.size());
  for (std::size_t i = 0; i < ra.v.size(); ++i)
    FUZZ_CHECK(ra.v[i] == rb.v[i] || (std::isnan(ra.v[i]) && std::isnan(rb.v[i])));
  FUZZ_CHECK(a.counters() == b.counters());
  const auto& c = a.counters();
  FUZZ_CHECK(c.bytes_fed == in.size());
  FUZZ_CHECK(c.bytes_skipped + a.pending() <= in.size());
}

}  // namespace fuzz
