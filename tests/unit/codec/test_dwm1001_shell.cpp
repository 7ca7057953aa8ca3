// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <string>

#include "boundloc/codec/dwm1001_shell.hpp"
#include "codec_test_util.hpp"

namespace boundloc::codec {
namespace {

std::vector<std::uint8_t> text(const std::string& s) { return {s.begin(), s.end()}; }

TEST(Dwm1001Shell, LecLineOfTheProtocolDocument) {
  Dwm1001ShellDecoder d;
  test::Collect c;
  d.feed(text("DIST,2,AN0,1A2B,0.00,0.00,2.00,3.21,AN1,3C4D,5.00,0.00,2.00,4.57,POS,1.23,2.35,0.45,85\r\n"), 1, c);
  const auto r = c.of<hal::RangeSample>();
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].to_node, 0x1A2Bu);
  EXPECT_DOUBLE_EQ(r[0].range_m, 3.21);
  EXPECT_EQ(r[1].to_node, 0x3C4Du);
  EXPECT_DOUBLE_EQ(r[1].range_m, 4.57);
  EXPECT_EQ(r[0].quant_m, 0.005);
  // The TLV response of the same measurement said 3.210 and 4.567 m: inside ±0.005.
  EXPECT_LE(std::fabs(r[1].range_m - 4.567), r[1].quant_m);
  const auto p = c.of<hal::PositionSample>();
  ASSERT_EQ(p.size(), 1u);
  EXPECT_DOUBLE_EQ(p[0].x_m, 1.23);
  EXPECT_DOUBLE_EQ(p[0].y_m, 2.35);
  EXPECT_DOUBLE_EQ(p[0].z_m, 0.45);
  EXPECT_EQ(p[0].quality_pct, 85);
  EXPECT_EQ(d.counters().frames_ok, 1u);
}

TEST(Dwm1001Shell, LepAndOtherLines) {
  Dwm1001ShellDecoder d;
  test::Collect c;
  d.feed(text("dwm> lep\r\nPOS,1.23,2.35,0.45,85\r\n"
              "1A2B[0.00,0.00,2.00]=3.21 3C4D[5.00,0.00,2.00]=4.57 le_us=2345 est[1.23,2.35,0.45,85]\r\n"),
         1, c);
  EXPECT_EQ(c.of<hal::PositionSample>().size(), 1u);
  EXPECT_TRUE(c.of<hal::RangeSample>().empty());
  EXPECT_EQ(d.counters().frames_ignored, 2u);  // the prompt echo and the les line
}

TEST(Dwm1001Shell, GarbledGroupsAreDroppedOneByOne) {
  Dwm1001ShellDecoder d;
  test::Collect c;
  // Group AN0 lost its distance, AN1 has a broken id, AN2 is fine; no POS.
  d.feed(text("DIST,3,AN0,1A2B,0.00,0.00,2.00,AN1,3CZZ,5.00,0.00,2.00,4.57,AN2,0042,1.00,1.00,1.00,-1.00,AN3,0043,1,1,"
              "1,7.5\n"),
         1, c);
  const auto r = c.of<hal::RangeSample>();
  ASSERT_EQ(r.size(), 1u);  // AN3 only: AN2 has a negative distance
  EXPECT_EQ(r[0].to_node, 0x43u);
  EXPECT_DOUBLE_EQ(r[0].range_m, 7.5);
  EXPECT_GE(d.counters().bad_value, 3u);
}

TEST(Dwm1001Shell, ChunkingDoesNotMatterAndLongLinesAreDropped) {
  std::string s;
  for (int i = 0; i < 20; ++i)
    s += "DIST,1,AN0,00" + std::to_string(10 + i) + ",0.00,0.00,2.00," + std::to_string(i + 1) + ".25\r\n";
  s += std::string(1000, 'x') + "\r\n";
  s += "POS,1,2,3,50\n";
  const auto b = text(s);
  Dwm1001ShellDecoder whole;
  test::Collect cw;
  whole.feed(b, 1, cw);
  EXPECT_EQ(cw.of<hal::RangeSample>().size(), 20u);
  EXPECT_EQ(cw.of<hal::PositionSample>().size(), 1u);
  EXPECT_EQ(whole.counters().bad_length, 1u);
  std::mt19937 rng(2);
  for (int t = 0; t < 20; ++t) {
    Dwm1001ShellDecoder d;
    test::Collect c;
    test::feed_chunked(d, b, c, rng, 1 + t);
    EXPECT_EQ(c.all, cw.all);
    EXPECT_EQ(d.counters(), whole.counters());
  }
}

TEST(Dwm1001Shell, OverlongNumbersAreRejected) {
  // Found by fuzz_dwm1001_shell: 20 integer digits overflowed the accumulator.
  Dwm1001ShellDecoder d;
  test::Collect c;
  d.feed(text("DIST,1,AN0,1A2B,0.00,0.00,20222222222022222222.45,3.21\r\nDIST,1,AN0,1A2B,0,0,2,1.2345\r\n"), 1, c);
  EXPECT_TRUE(c.all.empty());
  EXPECT_EQ(d.counters().bad_value, 2u);
}

}  // namespace
}  // namespace boundloc::codec
