// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include "boundloc/codec/benewake.hpp"
#include "codec_test_util.hpp"

namespace boundloc::codec {
namespace {

TEST(Benewake, PlusVector) {
  BenewakeDecoder d;
  test::Collect c;
  d.feed(test::hex("59 59 99 00 10 02 C8 08 2D"), 5, c);
  const auto a = c.of<hal::AltitudeSample>();
  ASSERT_EQ(a.size(), 1u);
  EXPECT_DOUBLE_EQ(a[0].altitude_m, 1.53);
  EXPECT_EQ(a[0].kind, hal::AltitudeKind::RangeDown);
  EXPECT_EQ(a[0].quant_m, kBenewakeQuantM);
  EXPECT_EQ(d.last_frame().strength, 528);
  EXPECT_DOUBLE_EQ(d.last_temperature_c(), 25.0);
}

TEST(Benewake, OriginalTfminiVector) {
  BenewakeConfig cfg;
  cfg.model = BenewakeModel::TfMini;
  cfg.min_strength = 20;
  BenewakeDecoder d(cfg);
  test::Collect c;
  d.feed(test::hex("59 59 99 00 10 02 02 00 5F"), 5, c);
  ASSERT_EQ(c.of<hal::AltitudeSample>().size(), 1u);
  EXPECT_DOUBLE_EQ(c.of<hal::AltitudeSample>()[0].altitude_m, 1.53);
  EXPECT_EQ(d.last_frame().extra, 2);  // mode short
}

TEST(Benewake, InvalidReadingsAreCountedNotEmitted) {
  BenewakeDecoder d;
  test::Collect c;
  d.feed(test::hex("59 59 FF FF 32 00 C8 08 B2"), 5, c);  // invalid distance, strength 50
  std::uint8_t f[9];
  (void)encode_benewake({0, 500, 0}, f);  // zero distance
  d.feed(f, 6, c);
  (void)encode_benewake({1200, 500, 0}, f);  // clamped at max range
  d.feed(f, 7, c);
  (void)encode_benewake({300, 40, 0}, f);  // weak signal
  d.feed(f, 8, c);
  EXPECT_TRUE(c.all.empty());
  EXPECT_EQ(d.counters().frames_ok, 4u);
  EXPECT_EQ(d.counters().no_measurement, 4u);
}

TEST(Benewake, RoundTripAndBadChecksum) {
  std::uint8_t f[9];
  ASSERT_EQ(encode_benewake({153, 528, 0x08C8}, f), 9u);
  EXPECT_EQ(std::vector<std::uint8_t>(f, f + 9), test::hex("59 59 99 00 10 02 C8 08 2D"));
  f[3] ^= 0x10;
  BenewakeDecoder d;
  test::Collect c;
  d.feed(f, 1, c);
  EXPECT_TRUE(c.all.empty());
  EXPECT_EQ(d.counters().bad_checksum, 1u);
}

TEST(Benewake, FaultInjectionAndChunking) {
  std::vector<std::vector<std::uint8_t>> frames;
  std::mt19937 rng(11);
  for (int i = 0; i < 2000; ++i) {
    std::vector<std::uint8_t> f(9);
    (void)encode_benewake({static_cast<std::uint16_t>(10 + rng() % 1100),
                           static_cast<std::uint16_t>(200 + rng() % 3000), static_cast<std::uint16_t>(rng())},
                          f);
    frames.push_back(f);
  }
  std::size_t total_false = 0;
  for (std::uint32_t seed = 1; seed <= 8; ++seed) {
    const auto fs = test::make_faulty(frames, 0x59, seed);
    std::vector<hal::AltitudeSample> expect;
    std::uint32_t intact = 0;
    for (std::size_t i = 0; i < frames.size(); ++i)
      if (fs.frame_intact[i]) {
        BenewakeDecoder one;
        test::Collect c1;
        one.feed(frames[i], 0, c1);
        for (auto& s : c1.of<hal::AltitudeSample>()) expect.push_back(s);
        ++intact;
      }
    BenewakeDecoder d;
    test::Collect c;
    std::mt19937 crng(seed);
    test::feed_chunked(d, fs.bytes, c, crng, 1 + seed * 3);
    // An 8-bit sum accepts 1 in 256 random candidates: a truncated frame glued to the
    // next one (or noise) occasionally passes. Each such false frame may hide the one
    // real frame it overlaps; everything else must come out exactly.
    const auto m = test::match(c.of<hal::AltitudeSample>(), expect);
    const std::size_t false_frames = d.counters().frames_ok - intact + m.lost;
    EXPECT_LE(m.unexpected, false_frames) << "seed " << seed;
    EXPECT_LE(m.lost, false_frames);
    EXPECT_LE(false_frames, 2 * (frames.size() / 256 + 2)) << "seed " << seed;  // ~1/256 per fault, 1/8 of frames
    total_false += false_frames;
    if (m.unexpected == 0 && m.lost == 0) {
      EXPECT_EQ(d.counters().frames_ok, intact);
      EXPECT_EQ(d.counters().bytes_skipped + fs.intact_bytes + d.pending(), fs.bytes.size());
    }
  }
  RecordProperty("false_frames_in_16000", static_cast<int>(total_false));
}

}  // namespace
}  // namespace boundloc::codec
