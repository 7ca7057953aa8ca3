// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <string>

#include "boundloc/codec/checksum.hpp"
#include "boundloc/codec/sha256.hpp"
#include "codec_test_util.hpp"

namespace boundloc::codec {
namespace {

std::span<const std::uint8_t> bytes_of(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

std::string hexstr(std::span<const std::uint8_t> d) {
  static const char* k = "0123456789abcdef";
  std::string s;
  for (auto b : d) {
    s += k[b >> 4];
    s += k[b & 15];
  }
  return s;
}

TEST(Checksum, Crc16Mcrf4xxCheckValue) { EXPECT_EQ(crc16(bytes_of("123456789")), 0x6F91); }

TEST(Checksum, HeartbeatCrcBeforeAndAfterCrcExtra) {
  const auto f = test::hex("FD 09 00 00 00 01 01 00 00 00 00 00 00 00 02 0C 81 04 03 63 8C");
  const std::uint16_t c = crc16(std::span<const std::uint8_t>(f).subspan(1, 18));
  EXPECT_EQ(c, 0x2B3A);
  EXPECT_EQ(crc16_accumulate(50, c), 0x8C63);
}

TEST(Checksum, Sum8OfProtocolVectors) {
  const auto nf3 = test::hex(
      "55 05 24 00 02 01 40 E2 01 00 40 42 0F 00 00 00 00 00 88 13 02 01 00 B2 0C 00 AA A0 01 02 C4 09 00 B0 A2 FD");
  EXPECT_EQ(sum8(std::span<const std::uint8_t>(nf3).first(nf3.size() - 1)), 0xFD);
  const auto tf = test::hex("59 59 99 00 10 02 C8 08 2D");
  EXPECT_EQ(sum8(std::span<const std::uint8_t>(tf).first(8)), 0x2D);
  EXPECT_EQ(sum8({}), 0);
}

TEST(Sha256, KnownAnswers) {
  Sha256 h;
  h.update(bytes_of("abc"));
  EXPECT_EQ(hexstr(h.finish()), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  h.reset();
  EXPECT_EQ(hexstr(h.finish()), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  h.reset();
  h.update(bytes_of("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"));  // two blocks
  EXPECT_EQ(hexstr(h.finish()), "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  h.reset();
  h.update(bytes_of("boundloc-test"));  // the MAVLink signing key of PROTOCOLS.md 3.5
  EXPECT_EQ(hexstr(h.finish()), "44560669d254b3dbf9867770023b4ce5e154f36d6a55b411576d7a319cfe98ff");
}

TEST(Sha256, ChunkingDoesNotMatter) {
  std::string s(300, 'x');
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = static_cast<char>('a' + i % 26);
  Sha256 a;
  a.update(bytes_of(s));
  const auto da = a.finish();
  Sha256 b;
  for (std::size_t i = 0; i < s.size(); i += 7)
    b.update(bytes_of(s).subspan(i, std::min<std::size_t>(7, s.size() - i)));
  EXPECT_EQ(da, b.finish());
}

}  // namespace
}  // namespace boundloc::codec
