// SPDX-License-Identifier: Apache-2.0
// No heap on the flight path: decoders and encoders allocate nothing after construction.
#include <gtest/gtest.h>

#include "boundloc/codec/benewake.hpp"
#include "boundloc/codec/coop.hpp"
#include "boundloc/codec/dwm1001.hpp"
#include "boundloc/codec/mavlink.hpp"
#include "boundloc/codec/nlink.hpp"
#include "codec_test_util.hpp"
#include "support/alloc_guard.hpp"

namespace boundloc::codec {
namespace {

class CountingSink : public MavlinkSink, public CoopSink {
 public:
  void on_attitude(const hal::AttitudeSample&) noexcept override { ++n; }
  void on_altitude(const hal::AltitudeSample&) noexcept override { ++n; }
  void on_range(const hal::RangeSample&) noexcept override { ++n; }
  void on_position(const hal::PositionSample&) noexcept override { ++n; }
  void on_heartbeat(const MavFrame&, const MavHeartbeat&) noexcept override { ++n; }
  void on_coop(const CoopMessage&, std::uint64_t) noexcept override { ++n; }
  int n = 0;
};

TEST(CodecAlloc, NoHeapInDecodersAndEncoders) {
  // Input prepared before the guard (the test harness may allocate).
  std::mt19937 rng(1);
  std::vector<std::uint8_t> garbage(20000);
  for (auto& b : garbage) b = static_cast<std::uint8_t>(rng());
  const auto nlink = test::hex(
      "55 05 32 00 02 01 F8 11 07 00 6F D0 6E 00 00 00 01 02 5A 13 04 01 00 22 0B 00 B5 9F 01 01 A3 17 00 B6 A0 01 02 "
      "88 1C 00 AA 9F 01 03 E6 14 00 B8 A0 9A");
  const auto mav = test::hex(
      "FD 09 01 00 05 01 01 00 00 00 00 00 00 00 02 0C 81 04 03 F6 D2 07 00 B0 07 95 B4 1C EE CB C5 C8 91 AA");
  const auto tf = test::hex("59 59 99 00 10 02 C8 08 2D");
  const auto dwm = test::hex("40 01 00 41 0D D2 04 00 00 29 09 00 00 C2 01 00 00 55");
  NlinkDecoder nd;
  MavlinkConfig mcfg;
  mcfg.has_key = true;  // exercises SHA-256 too
  MavlinkDecoder md(mcfg);
  BenewakeDecoder bd;
  Dwm1001Decoder dd;
  CoopDecoder cd;
  CountingSink sink;
  std::array<std::uint8_t, kMavMaxPayload> p{};
  std::uint8_t out[kMavMaxFrame];
  std::uint8_t cbuf[kCoopMaxFrame];
  CoopMessage cm;
  cm.has_altitude = true;
  cm.z_m = Interval(1, 2);
  cm.has_domain = true;  // with a shared domain of two boxes
  for (std::size_t k = 0; k < 6; ++k) cm.domain.hull[k] = Interval(-0.5, 0.5);
  (void)cm.domain.boxes.resize(2);
  cm.domain.boxes[0] = cm.domain.boxes[1] =
      XyYawBox(std::array<Interval, 3>{Interval(0, 0.5), Interval(0, 0.5), Interval(0, 0.5)});

  test::AllocGuard g;
  for (int i = 0; i < 20; ++i) {
    nd.feed(nlink, 1, sink);
    nd.feed(garbage, 2, sink);
    md.feed(mav, 3, sink);
    md.feed(garbage, 4, sink);
    bd.feed(tf, 5, sink);
    bd.feed(garbage, 6, sink);
    dd.request_sent(DwmRequest::PosGet);
    dd.feed(dwm, 7, sink);
    dd.feed(garbage, 8, sink);
    cd.feed(garbage, 9, sink);
    const std::size_t n = encode_mav_v2(mavmsg::kHeartbeat, std::span(p).first(pack(MavHeartbeat{}, p)), {}, out);
    md.feed(std::span<const std::uint8_t>(out, n), 10, sink);
    const std::size_t m = encode_coop(cm, cbuf);
    cd.feed(std::span<const std::uint8_t>(cbuf, m), 11, sink);
  }
  EXPECT_EQ(g.count(), 0u);
  EXPECT_GT(sink.n, 20 * 5);  // samples flowed (some frames wait behind garbage candidates)
}

}  // namespace
}  // namespace boundloc::codec
