// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include "boundloc/codec/checksum.hpp"
#include "boundloc/codec/coop.hpp"
#include "codec_test_util.hpp"

namespace boundloc::codec {
namespace {

CoopMessage sample_message(std::mt19937& rng) {
  auto u = [&](double lo, double hi) { return lo + (hi - lo) * static_cast<double>(rng() % 100000) / 100000.0; };
  CoopMessage m;
  m.robot_id = static_cast<std::uint8_t>(1 + rng() % 5);
  m.seq = static_cast<std::uint16_t>(rng());
  m.t_epoch_us = 1'000'000'000ull + rng();
  m.has_attitude = rng() % 4 != 0;
  const double r = u(-0.2, 0.2);
  m.roll_rad = Interval(r - 0.01, r + 0.01);
  m.pitch_rad = Interval(-0.011, 0.013);
  m.yaw_rad = Interval(1.0, 1.0 + u(0, 0.3));
  m.attitude_dt_us = -static_cast<std::int32_t>(rng() % 20000);
  m.has_altitude = rng() % 3 != 0;
  m.z_m = Interval(1.49, 1.51);
  m.has_base_range = rng() % 2 != 0;
  const double d = u(0.5, 30);
  m.base_range_m = Interval(d - 0.1, d + 0.1);
  (void)m.image_points.resize(static_cast<std::uint8_t>(rng() % (kCoopMaxImagePoints + 1)));
  for (std::size_t k = 0; k < m.image_points.size(); ++k) {
    const double x = u(0, 640), y = u(0, 480);
    m.image_points[k] = {static_cast<std::uint16_t>(rng() % 600), Interval(x - 1, x + 1), Interval(y - 1, y + 1),
                         static_cast<std::int32_t>(rng() % 1000)};
  }
  (void)m.ranges.resize(static_cast<std::uint8_t>(rng() % (kCoopMaxRanges + 1)));
  for (std::size_t k = 0; k < m.ranges.size(); ++k) {
    const double x = u(0.3, 50);
    m.ranges[k] = {static_cast<std::uint8_t>(rng() % 8), Interval(x - 0.1, x + 0.1), -3};
  }
  m.t_send_us = m.t_epoch_us + rng() % 50'000;
  (void)m.echoes.resize(static_cast<std::uint8_t>(rng() % (kCoopMaxEchoes + 1)));
  for (std::size_t k = 0; k < m.echoes.size(); ++k)
    m.echoes[k] = {static_cast<std::uint8_t>(rng() % 8), static_cast<std::uint16_t>(rng()),
                   (std::uint64_t{rng()} << 32) | rng(), (std::uint64_t{rng()} << 32) | rng()};
  return m;
}

void expect_encloses(const CoopMessage& got, const CoopMessage& sent) {
  EXPECT_EQ(got.robot_id, sent.robot_id);
  EXPECT_EQ(got.seq, sent.seq);
  EXPECT_EQ(got.t_epoch_us, sent.t_epoch_us);
  EXPECT_EQ(got.t_send_us, sent.t_send_us);
  ASSERT_EQ(got.echoes.size(), sent.echoes.size());
  for (std::size_t k = 0; k < sent.echoes.size(); ++k) EXPECT_EQ(got.echoes[k], sent.echoes[k]);
  ASSERT_EQ(got.has_attitude, sent.has_attitude);
  if (sent.has_attitude) {
    EXPECT_TRUE(sent.roll_rad.is_subset(got.roll_rad));
    EXPECT_TRUE(sent.pitch_rad.is_subset(got.pitch_rad));
    EXPECT_TRUE(sent.yaw_rad.is_subset(got.yaw_rad));
    EXPECT_LT(got.yaw_rad.diam() - sent.yaw_rad.diam(), 1e-6);
    EXPECT_EQ(got.attitude_dt_us, sent.attitude_dt_us);
  }
  ASSERT_EQ(got.has_altitude, sent.has_altitude);
  if (sent.has_altitude) {
    EXPECT_TRUE(sent.z_m.is_subset(got.z_m));
  }
  ASSERT_EQ(got.has_base_range, sent.has_base_range);
  if (sent.has_base_range) {
    EXPECT_TRUE(sent.base_range_m.is_subset(got.base_range_m));
  }
  ASSERT_EQ(got.image_points.size(), sent.image_points.size());
  for (std::size_t k = 0; k < sent.image_points.size(); ++k) {
    EXPECT_EQ(got.image_points[k].landmark_id, sent.image_points[k].landmark_id);
    EXPECT_TRUE(sent.image_points[k].u_px.is_subset(got.image_points[k].u_px));
    EXPECT_TRUE(sent.image_points[k].v_px.is_subset(got.image_points[k].v_px));
    EXPECT_EQ(got.image_points[k].dt_us, sent.image_points[k].dt_us);
  }
  ASSERT_EQ(got.ranges.size(), sent.ranges.size());
  for (std::size_t k = 0; k < sent.ranges.size(); ++k) {
    EXPECT_EQ(got.ranges[k].peer_robot, sent.ranges[k].peer_robot);
    EXPECT_TRUE(sent.ranges[k].range_m.is_subset(got.ranges[k].range_m));
  }
}

TEST(Coop, RoundTripEnclosesWhatWasSent) {
  std::mt19937 rng(1);
  for (int i = 0; i < 300; ++i) {
    const CoopMessage m = sample_message(rng);
    std::uint8_t buf[kCoopMaxFrame];
    const std::size_t n = encode_coop(m, buf);
    ASSERT_GT(n, 0u);
    ASSERT_LE(n, kCoopMaxFrame);
    CoopDecoder d;
    test::Collect c;
    d.feed(std::span<const std::uint8_t>(buf, n), 1, c);
    ASSERT_EQ(c.coops.size(), 1u) << "bad_value " << d.counters().bad_value << " crc " << d.counters().bad_checksum
                                  << " len " << d.counters().bad_length << " hdr " << d.counters().bad_header;
    expect_encloses(c.coops[0], m);
  }
}

TEST(Coop, MinimalMessageIsSmall) {
  CoopMessage m;
  m.robot_id = 2;
  m.has_attitude = true;
  m.roll_rad = m.pitch_rad = m.yaw_rad = Interval(0, 0.1);
  m.has_altitude = true;
  m.z_m = Interval(1, 1.1);
  m.has_base_range = true;
  m.base_range_m = Interval(3, 3.2);
  (void)m.ranges.resize(1);
  m.ranges[0].range_m = Interval(2, 2.1);
  std::uint8_t buf[kCoopMaxFrame];
  EXPECT_EQ(encode_coop(m, buf), 30u + 28 + 12 + 12 + 13);
  (void)m.echoes.resize(1);  // one teammate heard
  EXPECT_EQ(encode_coop(m, buf), 30u + 28 + 12 + 12 + 13 + 19);
}

using Bytes = std::vector<std::uint8_t>;

/// A version-1 frame (20-byte header, no send time, no echoes) with one altitude section.
Bytes v1_frame(std::uint16_t seq) {
  Bytes f = {0xB1, 0x0C, 1, 2, static_cast<std::uint8_t>(seq), static_cast<std::uint8_t>(seq >> 8), 24, 0};
  for (int i = 0; i < 8; ++i) f.push_back(static_cast<std::uint8_t>(0x10 + i));  // t_epoch_us
  const Bytes rest = {0x02, 0,    0,    0,                             // flags altitude, no points, no ranges, reserved
                      0x00, 0x00, 0xC0, 0x3F, 0x9A, 0x99, 0xD9, 0x3F,  // z [1.5, 1.7] f32
                      0xF0, 0xD8, 0xFF, 0xFF};                         // dt -10000
  f.insert(f.end(), rest.begin(), rest.end());
  const std::uint16_t crc = crc16(std::span<const std::uint8_t>(f.data() + 2, f.size() - 2));
  f.push_back(static_cast<std::uint8_t>(crc));
  f.push_back(static_cast<std::uint8_t>(crc >> 8));
  return f;
}

TEST(Coop, OldVersionIsRejectedAndCounted) {
  // GIVEN a stream of a version-1 frame, a version-2 frame, another version-1 frame, one
  // with a broken checksum and one claiming version 3
  CoopMessage m;
  m.robot_id = 2;
  m.has_altitude = true;
  m.z_m = Interval(1.5, 1.7);
  std::uint8_t buf[kCoopMaxFrame];
  const std::size_t n = encode_coop(m, buf);
  ASSERT_GT(n, 0u);
  EXPECT_EQ(buf[2], 2);
  const Bytes v1 = v1_frame(7);
  ASSERT_EQ(v1.size(), 8u + 24 + 2);
  Bytes bad_crc = v1;
  bad_crc.back() ^= 0x5A;
  Bytes v3(buf, buf + n);
  v3[2] = 3;
  Bytes stream = v1;
  stream.insert(stream.end(), buf, buf + n);
  for (const Bytes* b : {&v1, static_cast<const Bytes*>(&bad_crc), static_cast<const Bytes*>(&v3)})
    stream.insert(stream.end(), b->begin(), b->end());
  // WHEN it is decoded
  CoopDecoder d;
  test::Collect c;
  d.feed(std::span<const std::uint8_t>(stream.data(), stream.size()), 5, c);
  // THEN only the version-2 message is delivered; the whole old frames are counted as such
  ASSERT_EQ(c.coops.size(), 1u);
  EXPECT_EQ(c.coops[0].z_m.lb(), 1.5);
  EXPECT_EQ(d.old_versions(), 2u);
  EXPECT_EQ(d.counters().frames_ignored, 2u);
  EXPECT_EQ(d.counters().frames_ok, 1u);
  EXPECT_GE(d.counters().bad_checksum, 1u);  // the broken old frame: not counted as an old version
  EXPECT_GE(d.counters().bad_header, 1u);    // version 3
}

TEST(Coop, EncoderRefusesInvalidInput) {
  CoopMessage m;
  m.has_altitude = true;
  m.z_m = Interval::empty();
  std::uint8_t buf[kCoopMaxFrame];
  EXPECT_EQ(encode_coop(m, buf), 0u);
  m.z_m = Interval::entire();
  EXPECT_EQ(encode_coop(m, buf), 0u);
  m.z_m = Interval(1, 2);
  EXPECT_FALSE(m.ranges.resize(kCoopMaxRanges + 1));  // a count over capacity cannot be stated
  EXPECT_EQ(encode_coop(m, std::span<std::uint8_t>(buf, 10)), 0u);
}

TEST(Coop, ImpossibleValuesWithAValidCrcAreRejected) {
  CoopMessage m;
  m.has_base_range = true;
  m.base_range_m = Interval(-1.0, 2.0);  // negative range: the encoder carries it, the decoder refuses it
  std::uint8_t buf[kCoopMaxFrame];
  const std::size_t n = encode_coop(m, buf);
  ASSERT_GT(n, 0u);
  CoopDecoder d;
  test::Collect c;
  d.feed(std::span<const std::uint8_t>(buf, n), 1, c);
  EXPECT_TRUE(c.coops.empty());
  EXPECT_EQ(d.counters().bad_value, 1u);
}

TEST(Coop, FaultInjectionAndChunking) {
  std::mt19937 rng(2);
  std::vector<std::vector<std::uint8_t>> frames;
  std::vector<CoopMessage> msgs;
  for (int i = 0; i < 300; ++i) {
    msgs.push_back(sample_message(rng));
    std::vector<std::uint8_t> b(kCoopMaxFrame);
    b.resize(encode_coop(msgs.back(), b));
    frames.push_back(b);
  }
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    const auto fs = test::make_faulty(frames, 0xB1, seed);
    CoopDecoder d;
    test::Collect c;
    std::mt19937 crng(seed);
    test::feed_chunked(d, fs.bytes, c, crng, 50);
    std::size_t j = 0;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      if (!fs.frame_intact[i]) continue;
      ASSERT_LT(j, c.coops.size());
      expect_encloses(c.coops[j++], msgs[i]);
    }
    EXPECT_EQ(j, c.coops.size());
    EXPECT_EQ(d.counters().bytes_skipped + fs.intact_bytes + d.pending(), fs.bytes.size());
  }
}

}  // namespace
}  // namespace boundloc::codec
