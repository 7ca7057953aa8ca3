// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cstring>
#include <limits>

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
  m.has_domain = rng() % 3 != 0;
  if (m.has_domain) {
    const double x = u(-50, 50), y = u(-50, 50), yaw = u(-3.1, 3.1);
    m.domain.dt_us = -static_cast<std::int32_t>(rng() % 40'000);
    m.domain.span_us = static_cast<std::uint32_t>(rng() % 30'000);
    m.domain.status = static_cast<SolveStatus>(rng() % 5);
    m.domain.hull = PoseBox(std::array<Interval, 6>{Interval(x, x + u(0, 2)), Interval(y, y + u(0, 2)),
                                                    Interval(1.1, 1.1 + u(0, 0.3)), Interval(-0.1, 0.1 + u(0, 0.1)),
                                                    Interval(-0.07, 0.05), Interval(yaw, yaw + u(0, 1))});
    (void)m.domain.boxes.resize(rng() % (kCoopMaxDomainBoxes + 1));
    for (std::size_t b = 0; b < m.domain.boxes.size(); ++b) {
      const double bx = x + u(0, 1.5), by = y + u(0, 1.5), byaw = yaw + u(0, 0.8);
      m.domain.boxes[b] = XyYawBox(std::array<Interval, 3>{Interval(bx, bx + u(0, 0.5)), Interval(by, by + u(0, 0.5)),
                                                           Interval(byaw, byaw + u(0, 0.2))});
    }
  }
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
  ASSERT_EQ(got.has_domain, sent.has_domain);
  if (sent.has_domain) {
    const CoopDomain &g = got.domain, &s = sent.domain;
    EXPECT_EQ(g.dt_us, s.dt_us);
    EXPECT_EQ(g.span_us, s.span_us);
    EXPECT_EQ(g.status, s.status);
    for (std::size_t k = 0; k < 6; ++k) {
      EXPECT_TRUE(s.hull[k].is_subset(g.hull[k])) << k;  // rounded outward
      EXPECT_LT(g.hull[k].diam() - s.hull[k].diam(), 1e-4) << k;
    }
    ASSERT_EQ(g.boxes.size(), s.boxes.size());
    for (std::size_t b = 0; b < s.boxes.size(); ++b)
      for (std::size_t k = 0; k < 3; ++k) EXPECT_TRUE(s.boxes[b][k].is_subset(g.boxes[b][k])) << b << " " << k;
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

/// A message with a full domain section (kCoopMaxDomainBoxes boxes) and an altitude.
CoopMessage domain_message() {
  CoopMessage m;
  m.robot_id = 3;
  m.seq = 9;
  m.t_epoch_us = 5'000'000;
  m.t_send_us = 5'001'000;
  m.has_altitude = true;
  m.z_m = Interval(1.0, 1.2);
  m.has_domain = true;
  m.domain.dt_us = -33'000;
  m.domain.span_us = 33'000;
  m.domain.status = SolveStatus::DeadlineReached;
  m.domain.hull = PoseBox(std::array<Interval, 6>{Interval(1.0, 2.0), Interval(-3.0, -2.5), Interval(1.0, 1.2),
                                                  Interval(-0.1, 0.1), Interval(-0.05, 0.05), Interval(2.9, 3.5)});
  (void)m.domain.boxes.resize(kCoopMaxDomainBoxes);
  for (std::size_t b = 0; b < m.domain.boxes.size(); ++b) {
    const double x = 1.0 + 0.1 * static_cast<double>(b);
    m.domain.boxes[b] =
        XyYawBox(std::array<Interval, 3>{Interval(x, x + 0.2), Interval(-3.0, -2.5), Interval(2.9, 3.5)});
  }
  return m;
}

TEST(Coop, DomainRoundTripContainsTheSentBoxes) {
  // GIVEN a message with a full domain section whose yaw crosses +pi
  const CoopMessage m = domain_message();
  std::uint8_t buf[kCoopMaxFrame];
  const std::size_t n = encode_coop(m, buf);
  // THEN its size is the header's, the largest domain section included
  ASSERT_EQ(n, 30u + 12 + kCoopDomainLen + kCoopDomainBoxLen * kCoopMaxDomainBoxes);
  EXPECT_LE(n, kCoopMaxFrame);
  EXPECT_EQ(buf[16], 0x0A);  // altitude and domain
  // WHEN decoded THEN every sent box lies in its decoded box, and nothing is counted as dropped
  CoopDecoder d;
  test::Collect c;
  d.feed(std::span<const std::uint8_t>(buf, n), 1, c);
  ASSERT_EQ(c.coops.size(), 1u);
  expect_encloses(c.coops[0], m);
  EXPECT_EQ(d.bad_domains(), 0u);
  EXPECT_EQ(d.counters().bad_value, 0u);
  // AND signed frames carry it too
  const CoopSigning sg{{}, 1, 1234};
  std::uint8_t sbuf[kCoopMaxSignedFrame];
  const std::size_t sn = encode_coop_signed(m, sg, sbuf);
  ASSERT_EQ(sn, n + kCoopSignatureLen);
  CoopAuth auth;
  auth.has_key = true;
  CoopDecoder ds(auth);
  test::Collect cs;
  ds.feed(std::span<const std::uint8_t>(sbuf, sn), 1, cs);
  ASSERT_EQ(cs.coops.size(), 1u);
  expect_encloses(cs.coops[0], m);
}

TEST(Coop, FramesWithoutADomainAreAsBefore) {
  // The fuzz seed v2-echo (after its chunking byte): a frame of before the domain section.
  const std::vector<std::uint8_t> before = test::hex(
      "b1 0c 02 02 2a 00 4c 00 38 90 9b 00 00 00 00 00 06 00 01 01 20 94 9b 00 00 00 00 00 00 00 a0 3f "
      "00 00 c0 3f e0 b1 ff ff 00 00 40 40 00 00 50 40 e0 b1 ff ff 01 00 00 00 40 00 00 10 40 d0 8a ff "
      "ff 01 07 00 e0 80 99 00 00 00 00 00 10 f6 99 00 00 00 00 00 d1 62");
  CoopDecoder d;
  test::Collect c;
  d.feed(before, 1, c);
  ASSERT_EQ(c.coops.size(), 1u);
  EXPECT_FALSE(c.coops[0].has_domain);
  std::uint8_t buf[kCoopMaxFrame];
  const std::size_t n = encode_coop(c.coops[0], buf);
  EXPECT_EQ(std::vector<std::uint8_t>(buf, buf + n), before);
}

/// Rewrites body_len and the CRC of an unsigned frame f (its last two bytes) after a change.
void reseal(std::vector<std::uint8_t>& f) {
  const std::size_t blen = f.size() - 10;
  f[6] = static_cast<std::uint8_t>(blen);
  f[7] = static_cast<std::uint8_t>(blen >> 8);
  const std::uint16_t crc = crc16(std::span<const std::uint8_t>(f.data() + 2, 6 + blen));
  f[8 + blen] = static_cast<std::uint8_t>(crc);
  f[8 + blen + 1] = static_cast<std::uint8_t>(crc >> 8);
}

/// Messages a fresh decoder d delivers from bytes.
std::size_t decoded(CoopDecoder& d, const std::vector<std::uint8_t>& bytes) {
  test::Collect c;
  d.feed(bytes, 1, c);
  return c.coops.size();
}

void put_f32(std::vector<std::uint8_t>& f, std::size_t at, float v) {
  std::uint32_t u = 0;
  std::memcpy(&u, &v, 4);
  for (std::size_t i = 0; i < 4; ++i) f[at + i] = static_cast<std::uint8_t>(u >> (8 * i));
}

TEST(Coop, EveryTruncatedOrImpossibleDomainIsRefused) {
  const CoopMessage m = domain_message();
  std::uint8_t buf[kCoopMaxFrame];
  const std::size_t n = encode_coop(m, buf);
  ASSERT_GT(n, 0u);
  const std::vector<std::uint8_t> good(buf, buf + n);
  const std::size_t dom = n - 2 - (kCoopDomainLen + kCoopDomainBoxLen * kCoopMaxDomainBoxes);  // section start
  // Truncation: no prefix is delivered; each is followed by a good frame, which is.
  for (std::size_t len = 0; len < n; ++len) {
    std::vector<std::uint8_t> s(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(len));
    s.insert(s.end(), good.begin(), good.end());
    CoopDecoder d;
    test::Collect c;
    d.feed(s, 1, c);
    ASSERT_EQ(c.coops.size(), 1u) << "prefix of " << len << " bytes";
    expect_encloses(c.coops[0], m);
  }
  // A section cut short with a consistent length and CRC: a bad length.
  {
    std::vector<std::uint8_t> f(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(dom + 20));
    f.resize(f.size() + 2);
    reseal(f);
    CoopDecoder d;
    EXPECT_EQ(decoded(d, f), 0u);
    EXPECT_GE(d.counters().bad_length, 1u);
  }
  // More boxes than the capacity (length consistent with the count): a bad length.
  {
    std::vector<std::uint8_t> f = good;
    f[dom + 9] = kCoopMaxDomainBoxes + 1;
    f.insert(f.end() - 2, kCoopDomainBoxLen, 0);
    reseal(f);
    CoopDecoder d;
    EXPECT_EQ(decoded(d, f), 0u);
    EXPECT_GE(d.counters().bad_length, 1u);
    EXPECT_EQ(d.bad_domains(), 0u);
  }
  // Impossible values with a good CRC: refused whole, counted as bad domains.
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  struct Case {
    const char* what;
    std::size_t at;  // offset in the section
    float v;
  };
  const Case cases[] = {
      {"hull x lo NaN", 10, nan},
      {"hull x hi inf", 14, inf},
      {"hull y lo > hi", 18, 0.0f},
      {"hull z beyond 1e6 m", 30, 2e6f},
      {"hull roll beyond 4 rad", 38, 5.0f},
      {"hull pitch -inf", 42, -inf},
      {"hull yaw beyond 16 rad", 54, 17.f},
      {"box 0 x NaN", 58, nan},
      {"box 3 y lo > hi", 58 + 72 + 8, 9.f},
      {"box 7 yaw hi inf", 58 + 168 + 20, inf},
  };
  for (const Case& k : cases) {
    std::vector<std::uint8_t> f = good;
    put_f32(f, dom + k.at, k.v);
    reseal(f);
    CoopDecoder d;
    EXPECT_EQ(decoded(d, f), 0u) << k.what;
    EXPECT_EQ(d.bad_domains(), 1u) << k.what;
    EXPECT_EQ(d.counters().bad_value, 1u) << k.what;
  }
  for (std::uint8_t status : {std::uint8_t{5}, std::uint8_t{6}, std::uint8_t{7}, std::uint8_t{255}}) {
    std::vector<std::uint8_t> f = good;
    f[dom + 8] = status;  // Infeasible, InvalidProblem, unknown
    reseal(f);
    CoopDecoder d;
    EXPECT_EQ(decoded(d, f), 0u) << int{status};
    EXPECT_EQ(d.bad_domains(), 1u) << int{status};
  }
  // Garbage: every single-byte change of the section is refused (the CRC), and the next frame is read.
  std::mt19937 rng(7);
  for (std::size_t at = dom; at < n; ++at) {
    std::vector<std::uint8_t> f = good;
    f[at] ^= static_cast<std::uint8_t>(1 + rng() % 255);
    f.insert(f.end(), good.begin(), good.end());
    CoopDecoder d;
    ASSERT_EQ(decoded(d, f), 1u) << "byte " << at;
  }
}

TEST(Coop, EncoderRefusesADomainTheDecoderWouldRefuse) {
  std::uint8_t buf[kCoopMaxFrame];
  CoopMessage m = domain_message();
  ASSERT_GT(encode_coop(m, buf), 0u);
  m.domain.hull[pose::kX] = Interval::empty();
  EXPECT_EQ(encode_coop(m, buf), 0u);
  m = domain_message();
  m.domain.hull[pose::kYaw] = Interval(0.0, 20.0);
  EXPECT_EQ(encode_coop(m, buf), 0u);
  m = domain_message();
  m.domain.boxes[2][1] = Interval(-kInf, 0.0);
  EXPECT_EQ(encode_coop(m, buf), 0u);
  m = domain_message();
  m.domain.status = SolveStatus::Infeasible;
  EXPECT_EQ(encode_coop(m, buf), 0u);
  m = domain_message();
  m.domain.hull[pose::kY] = Interval(-1e6, 1e6);  // at the limits: carried
  EXPECT_GT(encode_coop(m, buf), 0u);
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
