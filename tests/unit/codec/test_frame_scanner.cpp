// SPDX-License-Identifier: Apache-2.0
// Receive times through resynchronisation (issue 12, point 8): a plausible header with a
// long length holds the real frames behind it until the scanner gives it up; each frame
// must still carry the time of the read that delivered its last byte.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "boundloc/codec/benewake.hpp"
#include "boundloc/codec/coop.hpp"
#include "boundloc/codec/dwm1001.hpp"
#include "boundloc/codec/mavlink.hpp"
#include "boundloc/codec/nlink.hpp"
#include "codec_test_util.hpp"

namespace boundloc::codec {
namespace {

using Bytes = std::vector<std::uint8_t>;

/// Receive and capture times of everything decoded, in order.
class Times : public MavlinkSink, public CoopSink {
 public:
  void on_attitude(const hal::AttitudeSample& s) noexcept override { add(s.t_rx_us, s.t_sample_us); }
  void on_altitude(const hal::AltitudeSample& s) noexcept override { add(s.t_rx_us, s.t_sample_us); }
  void on_range(const hal::RangeSample& s) noexcept override { add(s.t_rx_us, s.t_sample_us); }
  void on_position(const hal::PositionSample& s) noexcept override { add(s.t_rx_us, s.t_sample_us); }
  void on_coop(const CoopMessage&, std::uint64_t t_rx_us) noexcept override { add(t_rx_us, t_rx_us); }
  std::vector<std::uint64_t> t_rx, t_sample;

 private:
  void add(std::uint64_t rx, std::uint64_t sample) {
    t_rx.push_back(rx);
    t_sample.push_back(sample);
  }
};

/// One read: bytes that arrived by t_us, and how many samples the frame ending in it gives.
struct Read {
  Bytes bytes;
  std::uint64_t t_us;
  std::size_t samples;
};

/// A frame and the number of samples it gives.
struct Frame {
  Bytes bytes;
  std::size_t samples;
};

/// Reads in order: the false header, each frame split into two reads (its last byte in
/// the second), then filler (non-sync bytes) that completes the false length.
std::vector<Read> script(const Bytes& false_header, std::size_t false_total, const std::vector<Frame>& frames,
                         std::uint8_t filler = 0x00) {
  std::vector<Read> reads{{false_header, 1'000, 0}};
  std::size_t held = false_header.size();
  std::uint64_t t = 1'000;
  for (const Frame& f : frames) {
    const auto half = static_cast<std::ptrdiff_t>(f.bytes.size() / 2);
    reads.push_back({Bytes(f.bytes.begin(), f.bytes.begin() + half), t += 1'000, 0});
    reads.push_back({Bytes(f.bytes.begin() + half, f.bytes.end()), t += 1'000, f.samples});
    held += f.bytes.size();
  }
  EXPECT_LT(held, false_total) << "the frames must fit inside the false length";
  reads.push_back({Bytes(false_total - held, filler), t + 50'000, 0});
  return reads;
}

template <class Decoder>
void expect_times(Decoder& d, const std::vector<Read>& reads, const std::string& what) {
  Times sink;
  std::vector<std::uint64_t> expect;
  for (const Read& r : reads) {
    d.feed(r.bytes, r.t_us, sink);
    expect.insert(expect.end(), r.samples, r.t_us);
  }
  ASSERT_EQ(sink.t_rx.size(), expect.size()) << what;
  for (std::size_t k = 0; k < expect.size(); ++k) {
    EXPECT_EQ(sink.t_rx[k], expect[k]) << what << ": sample " << k << " stamped " << sink.t_rx[k]
                                       << " us, its last byte arrived at " << expect[k] << " us";
    EXPECT_EQ(sink.t_sample[k], expect[k]) << what << ": sample " << k;
  }
}

Bytes nlink_frame(std::uint8_t id, std::int32_t dis_mm) {
  const NlinkNodeEntry e[1] = {{1, 0, dis_mm, 170, 160}};
  NlinkNodeFrame3 f;
  f.id = id;
  f.entries = e;
  std::uint8_t out[64];
  const std::size_t n = encode_nlink_node_frame3(f, out);
  return Bytes(out, out + n);
}

TEST(FrameScannerTime, NlinkFramesBehindALongFalseHeaderKeepTheirReadTimes) {
  // Frame type 0x07 claiming 1000 bytes: plausible until its checksum fails.
  const Bytes fh = test::hex("55 07 E8 03 02 01");
  NlinkDecoder d;
  expect_times(d, script(fh, 1000, {{nlink_frame(1, 2500), 1}, {nlink_frame(1, 2600), 1}, {nlink_frame(1, 2700), 1}}),
               "nlink");
  EXPECT_EQ(d.counters().frames_ok, 3u);
}

TEST(FrameScannerTime, MavlinkFramesBehindALongFalseHeaderKeepTheirReadTimes) {
  // A v2 header of an unknown message claiming 255 payload bytes (269 in all).
  const Bytes fh = test::hex("FD FF 00 00 00 01 01 33 33 00");
  const Bytes att = test::hex("FD 10 00 00 01 01 01 1E 00 00 40 E2 01 00 CD CC CC 3D CD CC 4C BD 00 00 C0 3F 4B D8");
  MavlinkDecoder d;
  expect_times(d, script(fh, 12 + 255 + 2, {{att, 1}, {att, 1}, {att, 1}}), "mavlink");
  EXPECT_EQ(d.counters().frames_ok, 3u);
}

TEST(FrameScannerTime, CoopFramesBehindALongFalseHeaderKeepTheirReadTimes) {
  // The header of a message with every section and full counts (the largest frame).
  CoopMessage big;
  big.has_attitude = big.has_altitude = big.has_base_range = true;
  big.roll_rad = big.pitch_rad = big.yaw_rad = Interval(0.0, 0.1);
  big.z_m = big.base_range_m = Interval(1.0, 1.1);
  (void)big.image_points.resize(kCoopMaxImagePoints);
  for (auto& ip : big.image_points) ip.u_px = ip.v_px = Interval(10.0, 11.0);
  (void)big.ranges.resize(kCoopMaxRanges);
  for (auto& r : big.ranges) r.range_m = Interval(2.0, 2.1);
  (void)big.echoes.resize(kCoopMaxEchoes);
  big.has_domain = true;
  for (std::size_t k = 0; k < 6; ++k) big.domain.hull[k] = Interval(0.0, 0.1);
  (void)big.domain.boxes.resize(kCoopMaxDomainBoxes);
  for (auto& b : big.domain.boxes)
    b = XyYawBox(std::array<Interval, 3>{Interval(0.0, 0.1), Interval(0.0, 0.1), Interval(0.0, 0.1)});
  std::uint8_t buf[kCoopMaxFrame];
  ASSERT_EQ(encode_coop(big, buf), kCoopMaxFrame);
  const Bytes fh(buf, buf + kCoopHeaderLen);
  std::vector<Frame> frames;
  for (std::uint16_t seq = 1; seq <= 3; ++seq) {
    CoopMessage m;
    m.robot_id = 2;
    m.seq = seq;
    m.has_altitude = true;
    m.z_m = Interval(1.0, 1.1);
    const std::size_t n = encode_coop(m, buf);
    frames.push_back({Bytes(buf, buf + n), 1});
  }
  CoopDecoder d;
  // The filler's byte at the domain's box count says kCoopMaxDomainBoxes: the false length holds.
  expect_times(d, script(fh, kCoopMaxFrame, frames, kCoopMaxDomainBoxes), "coop");
  EXPECT_EQ(d.counters().frames_ok, 3u);
}

TEST(FrameScannerTime, Dwm1001FramesBehindALongFalseHeaderKeepTheirReadTimes) {
  // After status and position, a ranges TLV claiming four anchors (81 bytes) whose entries
  // are checked only once all are in; behind it the real ranges, then the next response.
  const Bytes head = test::hex("40 01 00 41 0D D2 04 00 00 29 09 00 00 C2 01 00 00 55");
  const Bytes fh = test::hex("49 51 04");
  const DwmAnchorEntry a[2] = {{0x1A2B, 3210, 100, 0, 0, 2000, 100}, {0x3C4D, 4567, 95, 5000, 0, 2000, 100}};
  std::uint8_t out[128];
  const std::size_t n = encode_dwm_loc_get_response(1234, 2345, 450, 85, a, out);
  const Bytes full(out, out + n);
  const auto at = [&](std::size_t from, std::size_t to) {
    return Bytes(full.begin() + static_cast<std::ptrdiff_t>(from), full.begin() + static_cast<std::ptrdiff_t>(to));
  };
  Dwm1001Decoder d;
  d.request_sent(DwmRequest::LocGet);
  Times first;
  d.feed(head, 500, first);
  ASSERT_EQ(first.t_rx.size(), 1u);
  // Filler 0xFF fails the quality check of the fourth claimed entry.
  expect_times(d, script(fh, 2 + 81, {{at(18, n), 2}, {at(0, 3), 0}, {at(3, 18), 1}}, 0xFF), "dwm1001");
  EXPECT_EQ(d.counters().frames_ok, 2u + 3);  // status, position; ranges, status, position
}

TEST(FrameScannerTime, BenewakeFramesSplitAcrossReadsCarryTheLastReadTime) {
  // Fixed 9-byte frames: nothing can be held back, but a false 59 59 and split frames
  // still give each frame the time of its last byte.
  BenewakeDecoder d;
  Times sink;
  d.feed(test::hex("59 59 99"), 100, sink);
  d.feed(test::hex("59 59 99 00 10"), 200, sink);
  d.feed(test::hex("02 C8 08 2D 59 59 99 00"), 300, sink);
  d.feed(test::hex("10 02 C8 08 2D"), 400, sink);
  ASSERT_EQ(sink.t_rx.size(), 2u);
  EXPECT_EQ(sink.t_rx[0], 300u);
  EXPECT_EQ(sink.t_rx[1], 400u);
}

}  // namespace
}  // namespace boundloc::codec
