// SPDX-License-Identifier: Apache-2.0
// The sample header every codec fills (codec/sample_header.hpp): the helper itself, and
// the header fields of each decoder's samples (arrival time as t_rx_us and t_sample_us,
// source from the configuration, the wire rounding bound, the device time stamp).
// test::Collect zeroes the times, so these tests use a sink of their own.
#include <gtest/gtest.h>

#include <cmath>
#include <concepts>
#include <string>
#include <vector>

#include "boundloc/codec/benewake.hpp"
#include "boundloc/codec/dwm1001.hpp"
#include "boundloc/codec/dwm1001_shell.hpp"
#include "boundloc/codec/mavlink.hpp"
#include "boundloc/codec/nlink.hpp"
#include "boundloc/codec/sample_header.hpp"
#include "codec_test_util.hpp"

namespace boundloc::codec {
namespace {

// The helper: which types it takes, and what it fills.
static_assert(QuantizedSample<hal::RangeSample> && QuantizedSample<hal::AttitudeSample> &&
              QuantizedSample<hal::AltitudeSample> && QuantizedSample<hal::PositionSample>);
static_assert(!QuantizedSample<hal::ImagePointSample>);  // no rounding bound: not a codec output
static_assert(DeviceTimedSample<hal::RangeSample> && DeviceTimedSample<hal::AttitudeSample> &&
              DeviceTimedSample<hal::AltitudeSample>);
static_assert(!DeviceTimedSample<hal::PositionSample>);  // no device time: the 4-argument form does not compile
// One header struct: the two times and the source, the same fields in every sample type.
static_assert(std::derived_from<hal::AttitudeSample, hal::SampleHeader> &&
              std::derived_from<hal::AltitudeSample, hal::SampleHeader> &&
              std::derived_from<hal::RangeSample, hal::SampleHeader> &&
              std::derived_from<hal::ImagePointSample, hal::SampleHeader> &&
              std::derived_from<hal::PositionSample, hal::SampleHeader>);
static_assert(make_sample<hal::AttitudeSample>(7, {hal::SourceKind::Autopilot, 2}, 0.25, 9).quant_rad == 0.25);
static_assert(make_sample<hal::AttitudeSample>(7, {hal::SourceKind::Autopilot, 2}, 0.25, 9).device_time_us == 9);

// The header written field by field, as the codecs did before the helper.
template <class S>
S by_hand(std::uint64_t t_rx, hal::SourceId src, double quant_m) {
  S s;
  s.t_sample_us = t_rx;
  s.t_rx_us = t_rx;
  s.source = src;
  s.quant_m = quant_m;
  return s;
}

TEST(SampleHeader, FillsTheHeaderAndLeavesTheRestDefault) {
  const hal::SourceId src{hal::SourceKind::Uwb, 4};
  hal::RangeSample want = by_hand<hal::RangeSample>(1234, src, 0.0005);
  want.device_time_us = 99;
  EXPECT_EQ(make_sample<hal::RangeSample>(1234, src, 0.0005, 99), want);
  EXPECT_EQ(make_sample<hal::PositionSample>(5, src, 0.005), by_hand<hal::PositionSample>(5, src, 0.005));
  const auto a = make_sample<hal::AltitudeSample>(6, src, 0.01);
  EXPECT_EQ(a.device_time_us, 0u);
  EXPECT_EQ(a.kind, hal::AltitudeKind::LocalUp);
  EXPECT_EQ(a.altitude_m, 0.0);
}

/// Keeps every sample as decoded (times included).
struct Keep : MavlinkSink {
  void on_attitude(const hal::AttitudeSample& s) noexcept override { att.push_back(s); }
  void on_altitude(const hal::AltitudeSample& s) noexcept override { alt.push_back(s); }
  void on_range(const hal::RangeSample& s) noexcept override { rng.push_back(s); }
  void on_position(const hal::PositionSample& s) noexcept override { pos.push_back(s); }
  std::vector<hal::AttitudeSample> att;
  std::vector<hal::AltitudeSample> alt;
  std::vector<hal::RangeSample> rng;
  std::vector<hal::PositionSample> pos;
};

template <class S>
void expect_header(const S& s, std::uint64_t t_rx, hal::SourceId src, const char* what) {
  EXPECT_EQ(s.t_rx_us, t_rx) << what;
  EXPECT_EQ(s.t_sample_us, t_rx) << what;  // the arrival: an upper bound of the capture time
  EXPECT_EQ(s.source, src) << what;
}

TEST(SampleHeader, Dwm1001TlvSamples) {
  DwmConfig cfg;
  cfg.source = {hal::SourceKind::Uwb, 3};
  cfg.self_node = 77;
  Dwm1001Decoder d(cfg);
  Keep k;
  d.request_sent(DwmRequest::LocGet);
  d.feed(test::hex("40 01 00 41 0D D2 04 00 00 29 09 00 00 C2 01 00 00 55 49 29 02 2B 1A 8A 0C 00 00 64 00 00 00 00 "
                   "00 00 00 00 D0 07 00 00 64 4D 3C D7 11 00 00 5F 88 13 00 00 00 00 00 00 D0 07 00 00 64"),
         123456, k);
  ASSERT_EQ(k.pos.size(), 1u);
  expect_header(k.pos[0], 123456, cfg.source, "position");
  EXPECT_EQ(k.pos[0].quant_m, kDwmQuantM);
  ASSERT_EQ(k.rng.size(), 2u);
  for (const auto& r : k.rng) {
    expect_header(r, 123456, cfg.source, "range");
    EXPECT_EQ(r.quant_m, kDwmQuantM);
    EXPECT_EQ(r.device_time_us, 0u);  // the TLV response has no device time
    EXPECT_EQ(r.from_node, 77u);
    EXPECT_EQ(r.fp_rssi_dbm, 0.0f);
  }
}

TEST(SampleHeader, Dwm1001ShellSamples) {
  DwmShellConfig cfg;
  cfg.source = {hal::SourceKind::Uwb, 2};
  cfg.self_node = 5;
  Dwm1001ShellDecoder d(cfg);
  Keep k;
  const std::string line = "DIST,2,AN0,1A2B,0.00,0.00,2.00,3.21,AN1,3C4D,5.00,0.00,2.00,4.57,POS,1.23,2.35,0.45,85\r\n";
  d.feed(std::vector<std::uint8_t>(line.begin(), line.end()), 987, k);
  ASSERT_EQ(k.rng.size(), 2u);
  for (const auto& r : k.rng) {
    expect_header(r, 987, cfg.source, "range");
    EXPECT_EQ(r.quant_m, kDwmShellQuantM);
    EXPECT_EQ(r.device_time_us, 0u);
    EXPECT_EQ(r.from_node, 5u);
  }
  ASSERT_EQ(k.pos.size(), 1u);
  expect_header(k.pos[0], 987, cfg.source, "position");
  EXPECT_EQ(k.pos[0].quant_m, kDwmShellQuantM);
}

TEST(SampleHeader, NlinkSamples) {
  NlinkConfig cfg;
  cfg.source = {hal::SourceKind::Uwb, 6};
  NlinkDecoder d(cfg);
  Keep k;
  d.feed(test::hex("55 05 24 00 02 01 40 E2 01 00 40 42 0F 00 00 00 00 00 88 13 02 01 00 B2 0C 00 AA A0 01 02 C4 09 "
                   "00 B0 A2 FD"),
         555, k);
  ASSERT_EQ(k.rng.size(), 2u);
  for (const auto& r : k.rng) {
    expect_header(r, 555, cfg.source, "range");
    EXPECT_EQ(r.quant_m, kNlinkRangeQuantM);
    EXPECT_EQ(r.device_time_us, 1'000'000'000u);  // system_time 1000000 ms
  }
}

TEST(SampleHeader, BenewakeSamples) {
  BenewakeConfig cfg;
  cfg.source = {hal::SourceKind::Rangefinder, 1};
  BenewakeDecoder d(cfg);
  Keep k;
  d.feed(test::hex("59 59 99 00 10 02 C8 08 2D"), 31, k);
  ASSERT_EQ(k.alt.size(), 1u);
  expect_header(k.alt[0], 31, cfg.source, "altitude");
  EXPECT_EQ(k.alt[0].quant_m, kBenewakeQuantM);
  EXPECT_EQ(k.alt[0].device_time_us, 0u);
}

TEST(SampleHeader, MavlinkSamples) {
  MavlinkConfig cfg;
  cfg.source = {hal::SourceKind::Autopilot, 1};
  MavlinkDecoder d(cfg);
  Keep k;
  d.feed(test::hex("FD 10 00 00 01 01 01 1E 00 00 40 E2 01 00 CD CC CC 3D CD CC 4C BD 00 00 C0 3F 4B D8"), 1000, k);
  d.feed(test::hex("FD 0E 00 00 02 01 01 84 00 00 88 13 00 00 0A 00 B0 04 99 00 00 00 19 FF 57 7A"), 2000, k);
  d.feed(test::hex("FD 20 00 00 03 01 01 8D 00 00 80 96 98 00 00 00 00 00 00 80 CA 42 00 80 16 43 00 00 C0 3F 00 00 "
                   "C0 3F 00 40 7A C4 0A D7 C3 3F C4 0F"),
         3000, k);
  ASSERT_EQ(k.att.size(), 1u);
  expect_header(k.att[0], 1000, cfg.source, "attitude");
  EXPECT_EQ(k.att[0].quant_rad, std::ldexp(1.0, -22));  // float32 angle within pi: 2^-22 rad
  EXPECT_EQ(k.att[0].device_time_us, 123'456'000u);     // time_boot_ms 123456
  ASSERT_EQ(k.alt.size(), 4u);                          // DISTANCE_SENSOR, then ALTITUDE local, relative, clearance
  expect_header(k.alt[0], 2000, cfg.source, "distance sensor");
  EXPECT_EQ(k.alt[0].quant_m, 0.005);              // centimetre field
  EXPECT_EQ(k.alt[0].device_time_us, 5'000'000u);  // time_boot_ms 5000
  const float v[3] = {1.5f, 1.5f, 1.53f};
  for (std::size_t i = 1; i < 4; ++i) {
    expect_header(k.alt[i], 3000, cfg.source, "altitude");
    EXPECT_EQ(k.alt[i].quant_m, std::ldexp(static_cast<double>(v[i - 1]), -23));  // float32 half-ulp bound
    EXPECT_EQ(k.alt[i].device_time_us, 10'000'000u);                              // time_usec
  }
}

}  // namespace
}  // namespace boundloc::codec
