// SPDX-License-Identifier: Apache-2.0
// Authenticated links: HMAC-SHA-256 against RFC 4231, the cooperative link's signature
// (sign, verify, every byte tampered, replayed and out-of-order frames, unsigned frames
// when a key is required) and the MAVLink signing timestamp rule.
#include <gtest/gtest.h>

#include <string>

#include "boundloc/codec/checksum.hpp"
#include "boundloc/codec/coop.hpp"
#include "boundloc/codec/mavlink.hpp"
#include "boundloc/codec/sha256.hpp"
#include "boundloc/codec/signing.hpp"
#include "boundloc/codec/wire.hpp"
#include "codec_test_util.hpp"

namespace boundloc::codec {
namespace {

std::vector<std::uint8_t> bytes(const std::string& s) { return {s.begin(), s.end()}; }
std::string hex_of(std::span<const std::uint8_t> b) {
  std::string s;
  char t[3];
  for (std::uint8_t x : b) std::snprintf(t, sizeof t, "%02x", x), s += t;
  return s;
}
std::string hmac_hex(const std::vector<std::uint8_t>& key, const std::vector<std::uint8_t>& msg) {
  HmacSha256 h(key);
  h.update(msg);
  const auto d = h.finish();
  return hex_of(d);
}

TEST(HmacSha256, Rfc4231TestCases) {
  EXPECT_EQ(hmac_hex(std::vector<std::uint8_t>(20, 0x0b), bytes("Hi There")),
            "b0344c61d8db38535ca8afceaf0bf12b881dc200c9833da726e9376c2e32cff7");
  EXPECT_EQ(hmac_hex(bytes("Jefe"), bytes("what do ya want for nothing?")),
            "5bdcc146bf60754e6a042426089575c75a003f089d2739839dec58b964ec3843");
  EXPECT_EQ(hmac_hex(std::vector<std::uint8_t>(20, 0xaa), std::vector<std::uint8_t>(50, 0xdd)),
            "773ea91e36800e46854db8ebd09181a72959098b3ef8c122d9635514ced565fe");
  std::vector<std::uint8_t> k4;
  for (std::uint8_t i = 1; i <= 25; ++i) k4.push_back(i);
  EXPECT_EQ(hmac_hex(k4, std::vector<std::uint8_t>(50, 0xcd)),
            "82558a389a443c0ea4cc819899f2083a85f0faa3e578f8077a2e3ff46729665b");
  EXPECT_EQ(hmac_hex(std::vector<std::uint8_t>(20, 0x0c), bytes("Test With Truncation")).substr(0, 32),
            "a3b6167473100ee06e0c796c2955552b");
  EXPECT_EQ(
      hmac_hex(std::vector<std::uint8_t>(131, 0xaa), bytes("Test Using Larger Than Block-Size Key - Hash Key First")),
      "60e431591ee0b67f0d8a26aacbf5b77f8e0bc6213728c5140546040f0ee37f54");
  EXPECT_EQ(
      hmac_hex(std::vector<std::uint8_t>(131, 0xaa),
               bytes("This is a test using a larger than block-size key and a larger than block-size data. The key "
                     "needs to be hashed before being used by the HMAC algorithm.")),
      "9b09ffa71b942fcb27635fbcd5b0e944bfdc63644f0713938a7f51535c3a35e2");
  // Split updates give the same MAC.
  HmacSha256 h(bytes("Jefe"));
  h.update(bytes("what do ya want "));
  h.update(bytes("for nothing?"));
  const auto d = h.finish();
  EXPECT_EQ(hex_of(d), "5bdcc146bf60754e6a042426089575c75a003f089d2739839dec58b964ec3843");
}

std::array<std::uint8_t, 32> team_key() {
  std::array<std::uint8_t, 32> k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(0x40 + 7 * i);
  return k;
}

CoopMessage message(std::uint8_t robot, double z) {
  CoopMessage m;
  m.robot_id = robot;
  m.seq = 9;
  m.t_epoch_us = 5'000'000;
  m.t_send_us = 5'001'000;
  m.has_altitude = true;
  m.z_m = Interval(z - 0.02, z + 0.02);
  (void)m.ranges.resize(1);
  m.ranges[0] = {1, Interval(2.0, 2.1), -5};
  return m;
}

std::vector<std::uint8_t> signed_frame(const CoopMessage& m, std::uint64_t ts, std::uint8_t link = 3,
                                       const std::array<std::uint8_t, 32>& key = team_key()) {
  std::vector<std::uint8_t> f(kCoopMaxSignedFrame);
  f.resize(encode_coop_signed(m, CoopSigning{key, link, ts}, f));
  return f;
}

CoopAuth auth(bool require = true) {
  CoopAuth a;
  a.has_key = true;
  a.require_signed = require;
  a.key = team_key();
  return a;
}

test::Collect feed(CoopDecoder& d, const std::vector<std::uint8_t>& b) {
  test::Collect c;
  d.feed(b, 1, c);
  return c;
}

TEST(CoopSigning, SignedFrameRoundTripsAndCarriesItsSignature) {
  const CoopMessage m = message(2, 1.5);
  const auto f = signed_frame(m, 0x123456789ABCull, 3);
  std::vector<std::uint8_t> plain(kCoopMaxFrame);
  plain.resize(encode_coop(m, plain));
  ASSERT_EQ(f.size(), plain.size() + kCoopSignatureLen);
  EXPECT_EQ(f[16] & 0x80, 0x80);
  const std::size_t s = plain.size();
  EXPECT_EQ(f[s], 3);
  EXPECT_EQ(wire::u32(&f[s + 1]) | (static_cast<std::uint64_t>(wire::u16(&f[s + 5])) << 32), 0x123456789ABCull);
  HmacSha256 h(team_key());
  h.update(std::span<const std::uint8_t>(f.data(), f.size() - 6));
  const auto mac = h.finish();
  EXPECT_TRUE(std::equal(mac.begin(), mac.begin() + 6, f.end() - 6));

  CoopDecoder d(auth());
  auto c = feed(d, f);
  ASSERT_EQ(c.coops.size(), 1u);
  EXPECT_LE(c.coops[0].z_m.lb(), m.z_m.lb());
  EXPECT_GE(c.coops[0].z_m.ub(), m.z_m.ub());
  EXPECT_EQ(c.coops[0].robot_id, 2);
  EXPECT_EQ(d.signed_frames(), 1u);
  // A receiver without a key reads the signed frame unchecked.
  CoopDecoder open;
  EXPECT_EQ(feed(open, f).coops.size(), 1u);
  EXPECT_EQ(encode_coop_signed(m, CoopSigning{team_key(), 0, kSignTimestampMax + 1}, std::span(plain)), 0u);
}

// docs/link-signing.md: robot 2, seq 5, epoch 1 s, sent 1.002 s, altitude [1.5, 1.75] m at
// -3 ms; key SHA-256("boundloc-test"), link 7, timestamp 31561920000000. The MAC was
// recomputed with Python's hmac module.
const char* kSignedCoop =
    "B1 0C 02 02 05 00 20 00 40 42 0F 00 00 00 00 00 82 00 00 00 10 4A 0F 00 00 00 00 00 00 00 C0 3F 00 00 E0 3F 48 "
    "F4 FF FF 5C 12 07 00 B0 07 95 B4 1C F5 27 45 5A 89 08";

TEST(CoopSigning, DocumentedVectorEncodesByteForByte) {
  CoopMessage m;
  m.robot_id = 2, m.seq = 5, m.t_epoch_us = 1'000'000, m.t_send_us = 1'002'000;
  m.has_altitude = true, m.z_m = Interval(1.5, 1.75), m.altitude_dt_us = -3000;
  Sha256 h;
  h.update(bytes("boundloc-test"));
  const auto key = h.finish();
  std::vector<std::uint8_t> f(kCoopMaxSignedFrame);
  f.resize(encode_coop_signed(m, CoopSigning{key, 7, 31561920000000ull}, f));
  EXPECT_EQ(f, test::hex(kSignedCoop));
  CoopAuth a;
  a.has_key = true;
  a.key = key;
  CoopDecoder d(a);
  EXPECT_EQ(feed(d, f).coops.size(), 1u);
}

TEST(CoopSigning, EveryTamperedByteIsRejected) {
  const CoopMessage m = message(2, 1.5);
  const auto good = signed_frame(m, 1000);
  const std::size_t crc_at = good.size() - kCoopSignatureLen - 2;
  std::size_t forged = 0;
  for (std::size_t i = 0; i < good.size(); ++i) {
    for (int fix_crc = 0; fix_crc < 2; ++fix_crc) {
      auto f = good;
      f[i] ^= 0x01;
      // An attacker can recompute the CRC: then only the signature stands in the way.
      if (fix_crc && i >= 2 && i < crc_at)
        wire::put_u16(&f[crc_at], crc16(std::span<const std::uint8_t>(f).subspan(2, crc_at - 2)));
      CoopDecoder d(auth());
      const auto c = feed(d, f);
      EXPECT_TRUE(c.coops.empty()) << "byte " << i << (fix_crc ? " (CRC fixed)" : "");
      forged += d.forged();
    }
  }
  // Every body byte with its CRC fixed, and every signature byte, is caught by the MAC.
  EXPECT_GE(forged, (crc_at - 20) + 2 * kCoopSignatureLen);
  // The wrong key is a forgery too.
  auto other = team_key();
  other[5] ^= 0x80;
  CoopDecoder d(auth());
  EXPECT_TRUE(feed(d, signed_frame(m, 1000, 3, other)).coops.empty());
  EXPECT_EQ(d.forged(), 1u);
  EXPECT_EQ(d.counters().bad_checksum, 1u);
}

TEST(CoopSigning, ReplayedAndOutOfOrderFramesAreRejectedPerStream) {
  CoopDecoder d(auth());
  const auto f10 = signed_frame(message(2, 1.0), 10), f30 = signed_frame(message(2, 3.0), 30),
             f20 = signed_frame(message(2, 2.0), 20);
  EXPECT_EQ(feed(d, f10).coops.size(), 1u);
  EXPECT_EQ(feed(d, f10).coops.size(), 0u);  // replayed
  EXPECT_EQ(feed(d, f30).coops.size(), 1u);
  EXPECT_EQ(feed(d, f20).coops.size(), 0u);  // older than the last accepted
  EXPECT_EQ(feed(d, f30).coops.size(), 0u);  // equal: not newer
  EXPECT_EQ(d.replayed(), 3u);
  EXPECT_EQ(d.counters().frames_ignored, 3u);
  EXPECT_EQ(d.forged(), 0u);
  // Another link id or another robot is its own stream.
  EXPECT_EQ(feed(d, signed_frame(message(2, 2.0), 20, 4)).coops.size(), 1u);
  EXPECT_EQ(feed(d, signed_frame(message(3, 2.0), 20)).coops.size(), 1u);
  EXPECT_EQ(feed(d, signed_frame(message(2, 2.0), 31)).coops.size(), 1u);
  EXPECT_EQ(d.replayed(), 3u);
}

TEST(CoopSigning, NewStreamMoreThanAMinuteBehindIsRejected) {
  CoopDecoder d(auth());
  const std::uint64_t now = 1'000'000'000;
  d.set_local_timestamp(now);
  EXPECT_TRUE(feed(d, signed_frame(message(2, 1.0), now - kSignNewStreamWindow - 1)).coops.empty());
  EXPECT_EQ(d.replayed(), 1u);
  EXPECT_EQ(feed(d, signed_frame(message(2, 1.0), now - kSignNewStreamWindow)).coops.size(), 1u);
}

TEST(CoopSigning, UnsignedFramesAreRejectedWhenAKeyIsRequired) {
  std::vector<std::uint8_t> plain(kCoopMaxFrame);
  plain.resize(encode_coop(message(2, 1.0), plain));
  CoopDecoder strict(auth(true));
  EXPECT_TRUE(feed(strict, plain).coops.empty());
  EXPECT_EQ(strict.unsigned_rejected(), 1u);
  EXPECT_EQ(strict.counters().frames_ignored, 1u);
  EXPECT_EQ(strict.forged() + strict.replayed(), 0u);
  CoopDecoder lax(auth(false));
  EXPECT_EQ(feed(lax, plain).coops.size(), 1u);
  EXPECT_EQ(lax.unsigned_rejected(), 0u);
  // Stripping the signature and its flag (with a fixed CRC) gives an unsigned frame: rejected.
  auto stripped = signed_frame(message(2, 1.0), 50);
  stripped.resize(stripped.size() - kCoopSignatureLen);
  stripped[16] &= 0x7F;
  wire::put_u16(&stripped[stripped.size() - 2],
                crc16(std::span<const std::uint8_t>(stripped).subspan(2, stripped.size() - 4)));
  EXPECT_TRUE(feed(strict, stripped).coops.empty());
  EXPECT_EQ(strict.unsigned_rejected(), 2u);
}

TEST(CoopSigning, SignedFramesResyncInAStreamWithGarbage) {
  CoopDecoder d(auth());
  std::vector<std::uint8_t> s = {0xB1, 0x0C, 0x02, 0x00, 0x13};
  for (std::uint64_t ts = 1; ts <= 5; ++ts) {
    const auto f = signed_frame(message(2, 1.0), ts);
    s.insert(s.end(), f.begin(), f.end());
    s.push_back(0xB1);
  }
  test::Collect c;
  for (std::size_t i = 0; i < s.size(); i += 7)
    d.feed(std::span(s).subspan(i, std::min<std::size_t>(7, s.size() - i)), 1, c);
  EXPECT_EQ(c.coops.size(), 5u);
  EXPECT_EQ(d.forged() + d.replayed(), 0u);
}

// ---- MAVLink: the timestamp rule of the signing specification.

std::array<std::uint8_t, 32> mav_key() {
  Sha256 h;
  h.update(bytes("boundloc-test"));
  return h.finish();
}
std::vector<std::uint8_t> signed_heartbeat(std::uint64_t ts, std::uint8_t link = 7, std::uint8_t sysid = 1,
                                           std::uint8_t compid = 1) {
  std::array<std::uint8_t, kMavMaxPayload> p{};
  const std::size_t n = pack(MavHeartbeat{0, 2, 12, 0x81, 4, 3}, p);
  std::vector<std::uint8_t> out(kMavMaxFrame);
  out.resize(encode_mav_v2_signed(mavmsg::kHeartbeat, std::span(p).first(n), {5, sysid, compid},
                                  MavSigning{mav_key(), link, ts}, out));
  return out;
}
MavlinkDecoder keyed() {
  MavlinkConfig c;
  c.has_key = true;
  c.key = mav_key();
  return MavlinkDecoder(c);
}
std::size_t frames(MavlinkDecoder& d, const std::vector<std::uint8_t>& b) {
  test::Collect c;
  d.feed(b, 1, c);
  return c.frames.size();
}

TEST(MavlinkSigning, ReplayedAndOutOfOrderFramesAreRejectedPerStream) {
  MavlinkDecoder d = keyed();
  const std::uint64_t t = 31561920000000ull;
  EXPECT_EQ(frames(d, signed_heartbeat(t)), 1u);
  EXPECT_EQ(frames(d, signed_heartbeat(t)), 0u);  // the same frame again
  EXPECT_EQ(frames(d, signed_heartbeat(t + 5)), 1u);
  EXPECT_EQ(frames(d, signed_heartbeat(t + 2)), 0u);  // out of order
  EXPECT_EQ(d.replayed(), 2u);
  EXPECT_EQ(d.bad_signature(), 0u);
  // (system, component, link) name a stream.
  EXPECT_EQ(frames(d, signed_heartbeat(t + 2, 8)), 1u);
  EXPECT_EQ(frames(d, signed_heartbeat(t + 2, 7, 2)), 1u);
  EXPECT_EQ(frames(d, signed_heartbeat(t + 2, 7, 1, 2)), 1u);
  EXPECT_EQ(d.replayed(), 2u);
  // Without a key nothing is checked, so nothing is replay-checked either.
  MavlinkDecoder open;
  EXPECT_EQ(frames(open, signed_heartbeat(t)), 1u);
  EXPECT_EQ(frames(open, signed_heartbeat(t)), 1u);
}

TEST(MavlinkSigning, NewStreamMoreThanAMinuteBehindTheLocalTimestampIsRejected) {
  MavlinkDecoder d = keyed();
  const std::uint64_t now = 31561920000000ull;
  d.set_local_timestamp(now);
  EXPECT_EQ(frames(d, signed_heartbeat(now - 6'000'001)), 0u);
  EXPECT_EQ(d.replayed(), 1u);
  EXPECT_EQ(frames(d, signed_heartbeat(now - 6'000'000)), 1u);
  // An accepted timestamp raises the local one: a new stream is then checked against it.
  EXPECT_EQ(frames(d, signed_heartbeat(now + 100'000'000, 9)), 1u);
  EXPECT_EQ(frames(d, signed_heartbeat(now, 10)), 0u);
  EXPECT_EQ(d.replayed(), 2u);
}

TEST(MavlinkSigning, Version1FramesAreUnsignedFramesWhenASignatureIsRequired) {
  std::array<std::uint8_t, kMavMaxPayload> p{};
  const std::size_t n = pack(MavHeartbeat{0, 2, 12, 0x81, 4, 3}, p);
  std::vector<std::uint8_t> v1(kMavMaxFrame);
  v1.resize(encode_mav_v1(mavmsg::kHeartbeat, std::span(p).first(n), {5, 1, 1}, v1));
  MavlinkConfig c;
  c.has_key = true;
  c.key = mav_key();
  c.require_signature = true;
  MavlinkDecoder strict(c);
  EXPECT_EQ(frames(strict, v1), 0u);  // MAVLink 1 cannot carry a signature
  EXPECT_EQ(strict.bad_signature(), 1u);
  c.require_signature = false;
  MavlinkDecoder lax(c);
  EXPECT_EQ(frames(lax, v1), 1u);
}

TEST(MavlinkSigning, EveryTamperedByteIsRejected) {
  const auto good = signed_heartbeat(31561920000000ull);
  for (std::size_t i = 0; i < good.size(); ++i) {
    auto f = good;
    f[i] ^= 0x04;
    MavlinkDecoder d = keyed();
    EXPECT_EQ(frames(d, f), 0u) << "byte " << i;
  }
}

TEST(SignStreams, FullTableRefusesNewStreamsAndKeepsOldOnes) {
  SignStreams s;
  for (std::size_t i = 0; i < kMaxSignStreams; ++i)
    EXPECT_EQ(s.accept(static_cast<std::uint8_t>(i), 0, 0, 100), StreamVerdict::Accepted);
  EXPECT_EQ(s.accept(200, 0, 0, 100), StreamVerdict::TableFull);
  EXPECT_EQ(s.accept(3, 0, 0, 100), StreamVerdict::Replayed);
  EXPECT_EQ(s.accept(3, 0, 0, 101), StreamVerdict::Accepted);
  EXPECT_EQ(s.size(), kMaxSignStreams);
}

}  // namespace
}  // namespace boundloc::codec
