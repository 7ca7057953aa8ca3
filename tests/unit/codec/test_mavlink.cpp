// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "boundloc/codec/mavlink.hpp"
#include "boundloc/codec/sha256.hpp"
#include "boundloc/codec/wire.hpp"
#include "codec_test_util.hpp"

namespace boundloc::codec {
namespace {

const char* kHeartbeat = "FD 09 00 00 00 01 01 00 00 00 00 00 00 00 02 0C 81 04 03 63 8C";
const char* kAttitude = "FD 10 00 00 01 01 01 1E 00 00 40 E2 01 00 CD CC CC 3D CD CC 4C BD 00 00 C0 3F 4B D8";
const char* kDistance = "FD 0E 00 00 02 01 01 84 00 00 88 13 00 00 0A 00 B0 04 99 00 00 00 19 FF 57 7A";
const char* kAltitude =
    "FD 20 00 00 03 01 01 8D 00 00 80 96 98 00 00 00 00 00 00 80 CA 42 00 80 16 43 00 00 C0 3F 00 00 C0 3F 00 40 7A C4 "
    "0A D7 C3 3F C4 0F";
const char* kLocalPos = "FD 10 00 00 04 01 01 20 00 00 E8 03 00 00 00 00 80 3F 00 00 00 40 00 00 40 C0 EC 95";
const char* kVision =
    "FD 24 00 00 00 01 C5 66 00 00 40 42 0F 00 00 00 00 00 00 00 80 3F 00 00 00 40 00 00 C0 BF 00 00 00 00 00 00 00 00 "
    "00 00 00 3F 00 00 C0 7F 55 58";
const char* kCommandLong =
    "FD 20 00 00 07 01 BF 4C 00 00 00 00 F0 41 00 40 9C 46 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 "
    "FF 01 01 01 45 A9";
const char* kTimesync = "FD 0C 00 00 08 01 BF 6F 00 00 00 00 00 00 00 00 00 00 00 CA 9A 3B 6D 64";
const char* kOdometry =
    "FD E8 00 00 09 01 C5 4B 01 00 80 84 1E 00 00 00 00 00 00 00 80 3F 00 00 00 40 00 00 C0 BF "
    "00 00 80 3F 00 00 00 00 00 00 00 00 00 00 00 00 00 00 C0 7F 00 00 C0 7F 00 00 C0 7F 00 00 "
    "C0 7F 00 00 C0 7F 00 00 C0 7F 0A D7 23 3C 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 "
    "00 00 00 00 0A D7 23 3C 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 0A D7 23 3C 00 00 "
    "00 00 00 00 00 00 00 00 00 00 6F 12 83 3A 00 00 00 00 00 00 00 00 6F 12 83 3A 00 00 00 00 "
    "6F 12 83 3B 00 00 C0 7F 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 "
    "00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 "
    "00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 14 0C "
    "00 02 CB E4";
const char* kSignedHeartbeat =
    "FD 09 01 00 05 01 01 00 00 00 00 00 00 00 02 0C 81 04 03 F6 D2 07 00 B0 07 95 B4 1C EE CB C5 C8 91 AA";

std::array<std::uint8_t, 32> test_key() {
  Sha256 h;
  const char* s = "boundloc-test";
  h.update(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(s), 13));
  return h.finish();
}

test::Collect decode(const std::vector<std::uint8_t>& b, MavlinkDecoder& d) {
  test::Collect c;
  d.feed(b, 77, c);
  return c;
}

TEST(Mavlink, EveryProtocolVectorPassesItsCrc) {
  for (const char* v :
       {kHeartbeat, kAttitude, kDistance, kAltitude, kLocalPos, kVision, kCommandLong, kTimesync, kOdometry}) {
    MavlinkDecoder d;
    const auto c = decode(test::hex(v), d);
    ASSERT_EQ(c.frames.size(), 1u) << v;
    EXPECT_EQ(d.counters().frames_ok, 1u);
    EXPECT_EQ(d.counters().bytes_skipped, 0u);
  }
}

TEST(Mavlink, HeartbeatVector) {
  MavlinkDecoder d;
  const auto c = decode(test::hex(kHeartbeat), d);
  const auto h = c.of<MavHeartbeat>();
  ASSERT_EQ(h.size(), 1u);
  EXPECT_EQ(h[0], (MavHeartbeat{0, 2, 12, 0x81, 4, 3}));
  EXPECT_EQ(c.frames[0].sysid, 1);
  EXPECT_EQ(c.frames[0].compid, 1);
  EXPECT_EQ(c.frames[0].seq, 0);
}

TEST(Mavlink, AttitudeVectorTruncatedAndConvertedToOurFrames) {
  MavlinkDecoder d;
  const auto c = decode(test::hex(kAttitude), d);
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(c.frames[0].wire_len, 16);  // rates 0 were truncated
  const MavAttitude a = unpack_attitude(c.frames[0]);
  EXPECT_EQ(a.time_boot_ms, 123456u);
  EXPECT_EQ(a.roll, 0.1f);
  EXPECT_EQ(a.pitch, -0.05f);
  EXPECT_EQ(a.yaw, 1.5f);
  EXPECT_EQ(a.yawspeed, 0.0f);
  const auto s = c.of<hal::AttitudeSample>();
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].roll_rad, static_cast<double>(0.1f));
  EXPECT_EQ(s[0].pitch_rad, static_cast<double>(0.05f));  // FRD -> FLU flips pitch and yaw
  EXPECT_EQ(s[0].yaw_rad, -1.5);
  EXPECT_EQ(s[0].device_time_us, 123456000u);
}

TEST(Mavlink, DistanceSensorVector) {
  MavlinkDecoder d;
  const auto c = decode(test::hex(kDistance), d);
  const MavDistanceSensor m = unpack_distance_sensor(c.frames.at(0));
  EXPECT_EQ(m.time_boot_ms, 5000u);
  EXPECT_EQ(m.min_distance, 10);
  EXPECT_EQ(m.max_distance, 1200);
  EXPECT_EQ(m.current_distance, 153);
  EXPECT_EQ(m.type, 0);
  EXPECT_EQ(m.orientation, 25);
  EXPECT_EQ(m.covariance, 255);
  const auto a = c.of<hal::AltitudeSample>();
  ASSERT_EQ(a.size(), 1u);
  EXPECT_DOUBLE_EQ(a[0].altitude_m, 1.53);
  EXPECT_EQ(a[0].kind, hal::AltitudeKind::RangeDown);
}

TEST(Mavlink, AltitudeVector) {
  MavlinkDecoder d;
  const auto c = decode(test::hex(kAltitude), d);
  const MavAltitude m = unpack_altitude(c.frames.at(0));
  EXPECT_EQ(m.time_usec, 10'000'000u);
  EXPECT_EQ(m.altitude_monotonic, 101.25f);
  EXPECT_EQ(m.altitude_amsl, 150.5f);
  EXPECT_EQ(m.altitude_local, 1.5f);
  EXPECT_EQ(m.altitude_relative, 1.5f);
  EXPECT_EQ(m.altitude_terrain, -1001.0f);
  EXPECT_EQ(m.bottom_clearance, 1.53f);
  const auto a = c.of<hal::AltitudeSample>();
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a[0].kind, hal::AltitudeKind::LocalUp);
  EXPECT_EQ(a[0].altitude_m, 1.5);
  EXPECT_EQ(a[2].kind, hal::AltitudeKind::GroundClearance);
  EXPECT_EQ(a[2].altitude_m, static_cast<double>(1.53f));
  EXPECT_GE(a[2].quant_m, std::fabs(1.53 - static_cast<double>(1.53f)));
}

TEST(Mavlink, OtherVectorsFields) {
  MavlinkDecoder d;
  auto c = decode(test::hex(kLocalPos), d);
  EXPECT_EQ(wire::u32(&c.frames.at(0).payload[0]), 1000u);
  EXPECT_EQ(wire::f32(&c.frames[0].payload[12]), -3.0f);
  c = decode(test::hex(kCommandLong), d);
  EXPECT_EQ(wire::f32(&c.frames.at(0).payload[0]), 30.0f);
  EXPECT_EQ(wire::f32(&c.frames[0].payload[4]), 20000.0f);
  EXPECT_EQ(wire::u16(&c.frames[0].payload[28]), 511);
  c = decode(test::hex(kTimesync), d);
  EXPECT_EQ(wire::u64(&c.frames.at(0).payload[8]), 1'000'000'000u);
  c = decode(test::hex(kOdometry), d);
  EXPECT_EQ(c.frames.at(0).msgid, mavmsg::kOdometry);
  EXPECT_EQ(c.frames[0].payload[228], 20);
  EXPECT_EQ(c.frames[0].payload[229], 12);
  EXPECT_EQ(c.frames[0].payload[231], 2);
}

TEST(Mavlink, VisionPositionEstimateVectorEncodesByteForByte) {
  MavVisionPositionEstimate v;
  v.usec = 1'000'000;
  v.x = 1;
  v.y = 2;
  v.z = -1.5f;
  v.yaw = 0.5f;
  v.covariance[0] = std::numeric_limits<float>::quiet_NaN();
  std::array<std::uint8_t, kMavMaxPayload> p{};
  const std::size_t n = pack(v, p);
  EXPECT_EQ(n, 117u);
  std::uint8_t out[kMavMaxFrame];
  const std::size_t len = encode_mav_v2(mavmsg::kVisionPositionEstimate, std::span(p).first(n), {0, 1, 197}, out);
  EXPECT_EQ(std::vector<std::uint8_t>(out, out + len), test::hex(kVision));
  MavlinkDecoder d;
  const auto c = decode(test::hex(kVision), d);
  const auto u = unpack_vision_position_estimate(c.frames.at(0));
  EXPECT_EQ(u.usec, v.usec);
  EXPECT_EQ(u.z, -1.5f);
  EXPECT_TRUE(std::isnan(u.covariance[0]));
  EXPECT_EQ(u.covariance[1], 0.0f);
}

TEST(Mavlink, OdometryVectorEncodesByteForByteAndRoundTrips) {
  MavOdometry o;
  o.time_usec = 2'000'000;
  o.x = 1, o.y = 2, o.z = -1.5f;
  o.q = {1, 0, 0, 0};
  const float nan = std::nanf("");
  o.vx = o.vy = o.vz = o.rollspeed = o.pitchspeed = o.yawspeed = nan;
  o.pose_covariance.fill(0.0f);
  o.pose_covariance[0] = o.pose_covariance[6] = o.pose_covariance[11] = 0.01f;
  o.pose_covariance[15] = o.pose_covariance[18] = 0.001f;
  o.pose_covariance[20] = 0.004f;
  o.velocity_covariance.fill(0.0f);
  o.velocity_covariance[0] = nan;
  o.frame_id = 20, o.child_frame_id = 12, o.reset_counter = 0, o.estimator_type = 2, o.quality = 0;
  std::array<std::uint8_t, kMavMaxPayload> p{};
  ASSERT_EQ(pack(o, p), 233u);
  std::uint8_t out[kMavMaxFrame];
  const std::size_t n = encode_mav_v2(mavmsg::kOdometry, std::span(p).first(233), {9, 1, 197}, out);
  EXPECT_EQ(std::vector<std::uint8_t>(out, out + n), test::hex(kOdometry));  // quality 0 truncated: len 232
  // quality -1 is sent (0xFF), and decodes back with every field.
  o.quality = -1;
  o.reset_counter = 3;
  const std::size_t n2 = encode_mav_v2(mavmsg::kOdometry, std::span(p).first(pack(o, p)), {10, 1, 197}, out);
  EXPECT_EQ(out[1], 233);
  MavlinkDecoder d;
  auto c = decode(std::vector<std::uint8_t>(out, out + n2), d);
  ASSERT_EQ(c.frames.size(), 1u);
  const MavOdometry b = unpack_odometry(c.frames[0]);
  EXPECT_EQ(b.quality, -1);
  EXPECT_EQ(b.reset_counter, 3);
  EXPECT_EQ(b.frame_id, 20);
  EXPECT_EQ(b.child_frame_id, 12);
  EXPECT_EQ(b.pose_covariance[20], 0.004f);
  EXPECT_TRUE(std::isnan(b.vx) && std::isnan(b.velocity_covariance[0]));
  EXPECT_EQ(b.z, -1.5f);
}

TEST(Mavlink, OdometryFromIntegrityCarriesQualityAndConvertsFrames) {
  RobotResult r;
  r.hull = PoseBox(std::array<Interval, 6>{Interval(0.9, 1.1), Interval(1.8, 2.2), Interval(1.4, 1.6),
                                           Interval(-0.01, 0.01), Interval(-0.02, 0.02), Interval(0.4, 0.6)});
  const Pose est{1, 2, 1.5, 0, 0, 0.5};
  Integrity in = integrity_of(r, est, AlertLimits{1.0, 1.0, 1.0}, true);
  MavOdometry o = odometry_from_integrity(est, in, 7, 1);
  EXPECT_EQ(o.x, 1.0f);
  EXPECT_EQ(o.y, -2.0f);                      // W y West -> NED East
  EXPECT_EQ(o.z, -1.5f);                      // up -> down
  EXPECT_NEAR(o.q[0], std::cos(0.25), 1e-6);  // yaw_NED = -0.5
  EXPECT_NEAR(o.q[3], -std::sin(0.25), 1e-6);
  EXPECT_GT(o.quality, 50);
  EXPECT_GE(static_cast<double>(o.pose_covariance[0]), in.radius[0] * in.radius[0] / 3.0);
  in = integrity_of(r, est, AlertLimits{0.1, 1.0, 1.0}, true);  // HPL ~0.22 > 0.1
  o = odometry_from_integrity(est, in, 7, 1);
  EXPECT_EQ(o.quality, -1);
  in = integrity_of(r, est, AlertLimits{}, false);
  o = odometry_from_integrity(est, in, 7, 1);
  EXPECT_EQ(o.quality, -1);
  EXPECT_TRUE(std::isnan(o.pose_covariance[0]));
}

TEST(Mavlink, HeartbeatEncodesByteForByte) {
  std::array<std::uint8_t, kMavMaxPayload> p{};
  const std::size_t n = pack(MavHeartbeat{0, 2, 12, 0x81, 4, 3}, p);
  std::uint8_t out[kMavMaxFrame];
  const std::size_t len = encode_mav_v2(mavmsg::kHeartbeat, std::span(p).first(n), {0, 1, 1}, out);
  EXPECT_EQ(std::vector<std::uint8_t>(out, out + len), test::hex(kHeartbeat));
}

TEST(Mavlink, SignedHeartbeatVector) {
  MavSigning s;
  s.key = test_key();
  s.link_id = 7;
  s.timestamp = 31561920000000ull;
  std::array<std::uint8_t, kMavMaxPayload> p{};
  const std::size_t n = pack(MavHeartbeat{0, 2, 12, 0x81, 4, 3}, p);
  std::uint8_t out[kMavMaxFrame];
  const std::size_t len = encode_mav_v2_signed(mavmsg::kHeartbeat, std::span(p).first(n), {5, 1, 1}, s, out);
  EXPECT_EQ(std::vector<std::uint8_t>(out, out + len), test::hex(kSignedHeartbeat));

  // Without a key: accepted (recognised, signature not checked).
  MavlinkDecoder open;
  auto c = decode(test::hex(kSignedHeartbeat), open);
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_TRUE(c.frames[0].is_signed);
  EXPECT_FALSE(c.frames[0].signature_verified);
  EXPECT_EQ(c.frames[0].link_id, 7);
  EXPECT_EQ(c.frames[0].sig_timestamp, 31561920000000ull);
  // With the key: verified; with another key: rejected and counted.
  MavlinkConfig cfg;
  cfg.has_key = true;
  cfg.key = test_key();
  MavlinkDecoder good(cfg);
  c = decode(test::hex(kSignedHeartbeat), good);
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_TRUE(c.frames[0].signature_verified);
  cfg.key[0] ^= 1;
  MavlinkDecoder bad(cfg);
  c = decode(test::hex(kSignedHeartbeat), bad);
  EXPECT_TRUE(c.frames.empty());
  EXPECT_EQ(bad.bad_signature(), 1u);
  // require_signature rejects unsigned frames.
  cfg.key = test_key();
  cfg.require_signature = true;
  MavlinkDecoder strict(cfg);
  c = decode(test::hex(kHeartbeat), strict);
  EXPECT_TRUE(c.frames.empty());
  c = decode(test::hex(kSignedHeartbeat), strict);
  EXPECT_EQ(c.frames.size(), 1u);
}

TEST(Mavlink, V1FramesDecodeAndRoundTrip) {
  MavAttitude a{1000, 0.2f, -0.1f, 0.3f, 0, 0, 0};
  std::array<std::uint8_t, kMavMaxPayload> p{};
  (void)pack(a, p);
  std::uint8_t out[kMavMaxFrame];
  const std::size_t len = encode_mav_v1(mavmsg::kAttitude, std::span(p).first(28), {3, 1, 1}, out);
  ASSERT_EQ(len, 36u);
  MavlinkDecoder d;
  const auto c = decode(std::vector<std::uint8_t>(out, out + len), d);
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(c.frames[0].version, 1);
  EXPECT_EQ(unpack_attitude(c.frames[0]), a);
  EXPECT_EQ(d.v1_frames(), 1u);
  MavlinkConfig cfg;
  cfg.accept_v1 = false;
  MavlinkDecoder no_v1(cfg);
  EXPECT_TRUE(decode(std::vector<std::uint8_t>(out, out + len), no_v1).frames.empty());
  EXPECT_EQ(no_v1.counters().bytes_skipped, len);
}

TEST(Mavlink, RoundTripEveryDecodedType) {
  std::vector<std::uint8_t> stream;
  std::uint8_t out[kMavMaxFrame];
  std::array<std::uint8_t, kMavMaxPayload> p{};
  const MavHeartbeat hb{7, 18, 8, 0, 4, 3};
  const MavAttitude at{42, -0.3f, 0.2f, -2.5f, 0.01f, 0.02f, 0.03f};
  MavDistanceSensor ds;
  ds.time_boot_ms = 9;
  ds.min_distance = 5;
  ds.max_distance = 800;
  ds.current_distance = 321;
  ds.orientation = 25;
  ds.horizontal_fov = 0.1f;
  ds.quaternion = {1, 0, 0, 0};
  ds.signal_quality = 90;
  const MavAltitude al{123456789, 1, 2, 3, 4, -1001, 0.75f};
  auto add = [&](std::uint32_t id, std::size_t n) {
    const std::size_t len = encode_mav_v2(id, std::span(p).first(n), {0, 1, 1}, out);
    ASSERT_GT(len, 0u);
    stream.insert(stream.end(), out, out + len);
  };
  add(mavmsg::kHeartbeat, pack(hb, p));
  add(mavmsg::kAttitude, pack(at, p));
  add(mavmsg::kDistanceSensor, pack(ds, p));
  add(mavmsg::kAltitude, pack(al, p));
  MavlinkDecoder d;
  const auto c = decode(stream, d);
  ASSERT_EQ(c.frames.size(), 4u);
  EXPECT_EQ(unpack_heartbeat(c.frames[0]), hb);
  EXPECT_EQ(unpack_attitude(c.frames[1]), at);
  EXPECT_EQ(unpack_distance_sensor(c.frames[2]), ds);
  EXPECT_EQ(unpack_altitude(c.frames[3]), al);
}

TEST(Mavlink, ImpossibleAttitudeIsRejected) {
  std::array<std::uint8_t, kMavMaxPayload> p{};
  std::uint8_t out[kMavMaxFrame];
  MavlinkDecoder d;
  test::Collect c;
  for (MavAttitude a : {MavAttitude{1, std::nanf(""), 0, 0, 0, 0, 0}, MavAttitude{1, 0, 2.0f, 0, 0, 0, 0},
                        MavAttitude{1, 0, 0, 4.0f, 0, 0, 0}, MavAttitude{1, INFINITY, 0, 0, 0, 0, 0}}) {
    (void)pack(a, p);
    const std::size_t len = encode_mav_v2(mavmsg::kAttitude, std::span(p).first(28), {}, out);
    d.feed(std::span<const std::uint8_t>(out, len), 1, c);
  }
  EXPECT_TRUE(c.of<hal::AttitudeSample>().empty());
  EXPECT_EQ(d.counters().bad_value, 4u);
  EXPECT_EQ(d.counters().frames_ok, 4u);
}

TEST(Mavlink, DistanceOutOfSensorRangeIsNoMeasurement) {
  std::array<std::uint8_t, kMavMaxPayload> p{};
  std::uint8_t out[kMavMaxFrame];
  MavDistanceSensor ds;
  ds.min_distance = 10;
  ds.max_distance = 1200;
  ds.current_distance = 5;
  ds.orientation = 25;
  const std::size_t len = encode_mav_v2(mavmsg::kDistanceSensor, std::span(p).first(pack(ds, p)), {}, out);
  MavlinkDecoder d;
  const auto c = decode(std::vector<std::uint8_t>(out, out + len), d);
  EXPECT_TRUE(c.of<hal::AltitudeSample>().empty());
  EXPECT_EQ(d.counters().no_measurement, 1u);
}

TEST(Mavlink, UnknownMessageSkippedOnlyAfterAPlausibleHeader) {
  // msgid 0x123456 is unknown; payload holds no known header: skipped whole.
  std::vector<std::uint8_t> unk = {0xFD, 4, 0, 0, 0, 1, 1, 0x56, 0x34, 0x12, 1, 2, 3, 4, 0xAA, 0xBB};
  auto s = unk;
  const auto hb = test::hex(kHeartbeat);
  s.insert(s.end(), hb.begin(), hb.end());
  MavlinkDecoder d;
  auto c = decode(s, d);
  EXPECT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(d.unknown_msgid(), 1u);
  EXPECT_EQ(d.counters().bytes_skipped, 0u);
  // A "length" that would swallow a following valid frame: the valid frame survives.
  std::vector<std::uint8_t> fake = {0xFD, 30, 0, 0, 0, 1, 1, 0x56, 0x34, 0x12};
  s = fake;
  s.insert(s.end(), hb.begin(), hb.end());
  s.insert(s.end(), hb.begin(), hb.end());
  MavlinkDecoder d2;
  c = decode(s, d2);
  EXPECT_EQ(c.frames.size(), 2u);
  EXPECT_EQ(d2.counters().bytes_skipped, fake.size());
}

TEST(Mavlink, BadIncompatFlagAndLengthRejected) {
  auto f = test::hex(kHeartbeat);
  f[2] = 0x02;
  MavlinkDecoder d;
  EXPECT_TRUE(decode(f, d).frames.empty());
  EXPECT_EQ(d.counters().bad_header, 1u);
  f = test::hex(kHeartbeat);
  f[1] = 10;  // longer than HEARTBEAT can be
  MavlinkDecoder d2;
  EXPECT_TRUE(decode(f, d2).frames.empty());
  EXPECT_EQ(d2.counters().bad_length, 1u);
}

TEST(Mavlink, VisionPositionFromDomain) {
  const std::array<Interval, 6> hull = {Interval(1.0, 1.2),    Interval(-2.1, -1.9), Interval(1.4, 1.6),
                                        Interval(-0.01, 0.01), Interval(0.0, 0.02),  Interval(0.4, 0.6)};
  const auto v = vision_position_from_domain(hull, 5, 3);
  EXPECT_FLOAT_EQ(v.x, 1.1f);
  EXPECT_FLOAT_EQ(v.y, 2.0f);   // east = -y_W
  EXPECT_FLOAT_EQ(v.z, -1.5f);  // down = -z_W
  EXPECT_FLOAT_EQ(v.pitch, -0.01f);
  EXPECT_FLOAT_EQ(v.yaw, -0.5f);
  EXPECT_FLOAT_EQ(v.covariance[0], static_cast<float>(0.04 / 12));
  EXPECT_FLOAT_EQ(v.covariance[6], static_cast<float>(0.04 / 12));
  EXPECT_FLOAT_EQ(v.covariance[20], static_cast<float>(0.04 / 12));
  EXPECT_EQ(v.covariance[1], 0.0f);
  EXPECT_EQ(v.reset_counter, 3);
  std::array<Interval, 6> open = hull;
  open[0] = Interval::entire();
  EXPECT_TRUE(std::isnan(vision_position_from_domain(open, 5, 0).covariance[0]));
}

TEST(Mavlink, FaultInjectionAndChunking) {
  std::vector<std::vector<std::uint8_t>> frames;
  std::mt19937 rng(9);
  std::array<std::uint8_t, kMavMaxPayload> p{};
  std::uint8_t out[kMavMaxFrame];
  for (int i = 0; i < 600; ++i) {
    std::size_t len = 0;
    const MavHeader h{static_cast<std::uint8_t>(i), 1, 1};
    auto u = [&] { return static_cast<float>(rng() % 1000) / 1000.0f; };
    switch (rng() % 4) {
      case 0: len = encode_mav_v2(mavmsg::kHeartbeat, std::span(p).first(pack(MavHeartbeat{}, p)), h, out); break;
      case 1:
        len = encode_mav_v2(mavmsg::kAttitude, std::span(p).first(pack(MavAttitude{1, u(), u(), u(), 0, 0, 0}, p)), h,
                            out);
        break;
      case 2: {
        MavDistanceSensor ds;
        ds.max_distance = 1000;
        ds.current_distance = static_cast<std::uint16_t>(1 + rng() % 999);
        ds.orientation = 25;
        len = encode_mav_v2(mavmsg::kDistanceSensor, std::span(p).first(pack(ds, p)), h, out);
        break;
      }
      default:
        len = encode_mav_v1(mavmsg::kAltitude,
                            std::span(p).first(pack(MavAltitude{1, u(), u(), u(), u(), -2000, -1}, p)), h, out);
    }
    frames.emplace_back(out, out + len);
  }
  for (bool truncate : {false, true}) {
    for (std::uint32_t seed = 1; seed <= 8; ++seed) {
      const auto fs = test::make_faulty(frames, 0xFD, seed, true, truncate);
      std::vector<test::AnySample> expect;
      std::uint32_t intact = 0;
      for (std::size_t i = 0; i < frames.size(); ++i)
        if (fs.frame_intact[i]) {
          MavlinkDecoder one;
          const auto c1 = decode(frames[i], one);
          expect.insert(expect.end(), c1.all.begin(), c1.all.end());
          ++intact;
        }
      MavlinkDecoder d;
      test::Collect c;
      std::mt19937 crng(seed);
      test::feed_chunked(d, fs.bytes, c, crng, 100);
      if (!truncate) {
        EXPECT_EQ(test::first_diff(c.all, expect), "equal") << "seed " << seed;
        EXPECT_EQ(d.counters().frames_ok, intact);
      } else {
        // A truncated copy glued to its own frame is a valid frame when the byte
        // that completes it happens to equal the missing byte: seen once in 8 seeds,
        // where the copy lacked only its last CRC byte (0xFD) and the next frame
        // starts with 0xFD. That frame is real data (it was sent, then resent with a
        // flipped bit), so one frame more than the intact count is allowed, never less.
        EXPECT_LE(d.counters().frames_ok, intact + 1) << "seed " << seed;
        EXPECT_GE(d.counters().frames_ok, intact) << "seed " << seed;
      }
    }
  }
}

}  // namespace
}  // namespace boundloc::codec
