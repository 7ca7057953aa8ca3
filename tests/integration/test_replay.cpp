// SPDX-License-Identifier: Apache-2.0
// GIVEN a recording of real wire frames, WHEN it is replayed through pseudo-terminals
// into the serial port and the drivers, THEN the samples are those the devices sent,
// and the assembled epochs contain the truth.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "boundloc/codec/nlink.hpp"
#include "boundloc/sim/problem_json.hpp"
#include "recording.hpp"
#include "replay.hpp"
#include "replay_pipeline.hpp"
#include "synth.hpp"

namespace boundloc::replay {
namespace {

std::string tmp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("boundloc-" + std::to_string(::getpid()) + "-" + name)).string();
}

struct Capture : PipelineObserver {
  Capture(const Problem* s, const pipeline::AssemblerConfig* c) : PipelineObserver(nullptr, "", s, c) {}
  void on_attitude(const hal::AttitudeSample& s) noexcept override {
    att.push_back(s);
    PipelineObserver::on_attitude(s);
  }
  void on_altitude(const hal::AltitudeSample& s) noexcept override {
    alt.push_back(s);
    PipelineObserver::on_altitude(s);
  }
  void on_range(const hal::RangeSample& s) noexcept override {
    rng.push_back(s);
    PipelineObserver::on_range(s);
  }
  void on_heartbeat(const codec::MavFrame&, const codec::MavHeartbeat&) noexcept override { ++heartbeats; }
  void on_coop(const codec::CoopMessage& m, std::uint64_t t) noexcept override {
    ++coops;
    PipelineObserver::on_coop(m, t);
  }
  void on_problem(std::uint64_t t, const Problem& p, pipeline::AssembleStatus st) override {
    problems.push_back({t, p, st});
  }
  struct Epoch {
    std::uint64_t t;
    Problem p;
    pipeline::AssembleStatus st;
  };
  std::vector<hal::AttitudeSample> att;
  std::vector<hal::AltitudeSample> alt;
  std::vector<hal::RangeSample> rng;
  std::vector<Epoch> problems;
  int heartbeats = 0, coops = 0;
};

bool load_config(const mcap::Reader& r, Problem& scene, pipeline::AssemblerConfig& cfg, std::uint64_t& period) {
  for (const auto& md : r.metadata()) {
    if (md.name != kConfigMetadata) continue;
    sim::ReadError re;
    std::string err;
    return sim::parse_problem(md.entries.at("scene"), scene, re) &&
           parse_assembler_config(md.entries.at("assembler"), scene, cfg, period, err);
  }
  return false;
}

double d3(double ax, double ay, double az, double bx, double by, double bz) {
  return std::sqrt((ax - bx) * (ax - bx) + (ay - by) * (ay - by) + (az - bz) * (az - bz));
}

TEST(ReplayIntegration, SyntheticFlightThroughPtys) {
  // GIVEN a 2 s synthetic recording of four serial devices
  const std::string p = tmp("synth.mcap");
  std::string err;
  ASSERT_TRUE(write_synthetic_recording(p, 2.0, 3, err)) << err;
  mcap::Reader rec;
  ASSERT_TRUE(rec.open(p)) << rec.error();
  auto scene = std::make_unique<Problem>();
  pipeline::AssemblerConfig cfg;
  ReplayOptions opt;
  ASSERT_TRUE(load_config(rec, *scene, cfg, opt.epoch_period_us));
  ASSERT_EQ(opt.epoch_period_us, 100'000u);

  // WHEN it is replayed as fast as possible through ptys
  Capture cap(scene.get(), &cfg);
  Replayer r;
  ASSERT_TRUE(r.load(rec, err)) << err;
  ASSERT_TRUE(r.run(opt, cap, err)) << err;

  // THEN every frame comes out, with the values the devices sent
  ASSERT_EQ(r.devices().size(), 4u);
  for (const auto& d : r.devices()) {
    EXPECT_EQ(d.bytes_read, d.bytes_written) << d.name;
    EXPECT_EQ(d.counters.bytes_skipped, 0u) << d.name;
    EXPECT_EQ(d.counters.bad_checksum, 0u) << d.name;
  }
  ASSERT_EQ(cap.rng.size(), 200u);  // 50 Hz x 2 s x 2 entries
  const SynthTruth r2 = synth_robot2();
  for (const auto& s : cap.rng) {
    const SynthTruth t = synth_robot1(static_cast<double>(s.device_time_us - kSynthStartUs) * 1e-6);
    const double truth = s.to_node == 0 ? d3(t.x, t.y, t.z, 0, 0, 0) : d3(t.x, t.y, t.z, r2.x, r2.y, r2.z);
    EXPECT_LE(std::fabs(s.range_m - truth), s.quant_m + 1e-12);
    EXPECT_EQ(s.from_node, 1u);
  }
  ASSERT_EQ(cap.att.size(), 100u);
  for (const auto& a : cap.att) {
    EXPECT_NEAR(a.roll_rad, 0.02, 1e-7);
    EXPECT_NEAR(a.pitch_rad, -0.01, 1e-7);
    EXPECT_NEAR(a.yaw_rad, 0.3, 1e-7);
  }
  EXPECT_EQ(cap.alt.size(), 200u);
  EXPECT_EQ(cap.heartbeats, 2);
  EXPECT_EQ(cap.coops, 20);

  // AND every assembled epoch contains the truth at the epoch time
  ASSERT_EQ(cap.problems.size(), 20u);
  int checked = 0;
  for (const auto& e : cap.problems) {
    ASSERT_EQ(e.st, pipeline::AssembleStatus::Ok);
    ASSERT_TRUE(e.p.validate().ok());
    const SynthTruth t = synth_robot1(static_cast<double>(e.t - kSynthStartUs) * 1e-6);
    const RobotInput& a = e.p.robots[0];
    EXPECT_TRUE(a.prior[pose::kZ].contains(t.z));
    EXPECT_TRUE(a.prior[pose::kRoll].contains(t.roll));
    EXPECT_TRUE(a.prior[pose::kPitch].contains(t.pitch));
    ASSERT_TRUE(a.has_range_to_base);
    EXPECT_TRUE(a.range_to_base_m.contains(d3(t.x, t.y, t.z, 0, 0, 0)));
    ASSERT_EQ(e.p.n_inter_ranges, 1u);
    EXPECT_TRUE(e.p.inter_ranges[0].range_m.contains(d3(t.x, t.y, t.z, r2.x, r2.y, r2.z)));
    EXPECT_LT(e.p.inter_ranges[0].range_m.diam(), 0.3);
    if (e.t > kSynthStartUs + 200'000) {
      EXPECT_TRUE(e.p.robots[1].prior[pose::kZ].contains(r2.z));
      EXPECT_TRUE(e.p.robots[1].has_range_to_base);
    }
    ++checked;
  }
  EXPECT_EQ(checked, 20);  // every epoch of the 2 s at 100 ms was checked against the truth
  std::filesystem::remove(p);
}

TEST(ReplayIntegration, CapturedLinkTrackFrameAndGarbageThroughAPty) {
  // GIVEN the real captured NodeFrame3 repeated, with garbage reads in between
  const std::vector<std::uint8_t> real = {
      0x55, 0x05, 0x32, 0x00, 0x02, 0x01, 0xF8, 0x11, 0x07, 0x00, 0x6F, 0xD0, 0x6E, 0x00, 0x00, 0x00, 0x01,
      0x02, 0x5A, 0x13, 0x04, 0x01, 0x00, 0x22, 0x0B, 0x00, 0xB5, 0x9F, 0x01, 0x01, 0xA3, 0x17, 0x00, 0xB6,
      0xA0, 0x01, 0x02, 0x88, 0x1C, 0x00, 0xAA, 0x9F, 0x01, 0x03, 0xE6, 0x14, 0x00, 0xB8, 0xA0, 0x9A};
  const std::string p = tmp("real.mcap");
  {
    mcap::Writer w;
    ASSERT_TRUE(w.open(p));
    const auto ch = w.add_channel("/serial/uwb", kSerialEncoding, {{"protocol", "nlink"}, {"baud", "921600"}});
    std::mt19937 g(4);
    for (int i = 0; i < 100; ++i) {
      std::vector<std::uint8_t> junk(1 + g() % 30);
      for (auto& b : junk) b = static_cast<std::uint8_t>(g() % 0x55);  // noise below the sync byte value
      if (i % 3 == 0) w.write_message(ch, 1'000'000u * static_cast<std::uint64_t>(i) + 1, junk.data(), junk.size());
      const std::size_t cut = g() % real.size();
      w.write_message(ch, 1'000'000u * static_cast<std::uint64_t>(i) + 2, real.data(), cut);
      w.write_message(ch, 1'000'000u * static_cast<std::uint64_t>(i) + 3, real.data() + cut, real.size() - cut);
    }
    ASSERT_TRUE(w.close());
  }
  mcap::Reader rec;
  ASSERT_TRUE(rec.open(p));
  Capture cap(nullptr, nullptr);
  Replayer r;
  std::string err;
  ASSERT_TRUE(r.load(rec, err));
  ASSERT_TRUE(r.run({}, cap, err)) << err;
  // THEN all 100 frames decode to the documented values; the garbage is counted
  ASSERT_EQ(cap.rng.size(), 400u);
  const double dist[4] = {2.850, 6.051, 7.304, 5.350};
  for (std::size_t i = 0; i < cap.rng.size(); ++i) EXPECT_DOUBLE_EQ(cap.rng[i].range_m, dist[i % 4]);
  EXPECT_EQ(r.devices()[0].counters.frames_ok, 100u);
  EXPECT_GT(r.devices()[0].counters.bytes_skipped, 0u);
  EXPECT_EQ(r.devices()[0].counters.bytes_skipped + 100u * real.size(), r.devices()[0].bytes_read);
  std::filesystem::remove(p);
}

TEST(ReplayIntegration, BadRecordingConfigurationIsReported) {
  const std::string p = tmp("badproto.mcap");
  {
    mcap::Writer w;
    ASSERT_TRUE(w.open(p));
    (void)w.add_channel("/serial/x", kSerialEncoding, {{"protocol", "nmea"}, {"baud", "9600"}});
    ASSERT_TRUE(w.close());
  }
  mcap::Reader rec;
  ASSERT_TRUE(rec.open(p));
  Replayer r;
  std::string err;
  EXPECT_FALSE(r.load(rec, err));
  EXPECT_NE(err.find("unknown protocol"), std::string::npos);
  std::filesystem::remove(p);
}

}  // namespace
}  // namespace boundloc::replay
