// SPDX-License-Identifier: Apache-2.0
// GIVEN a recording of real wire frames, WHEN it is replayed through pseudo-terminals
// into the serial port and the drivers, THEN the samples are those the devices sent,
// and the assembled epochs contain the truth.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include "boundloc/codec/dwm1001.hpp"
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
    ASSERT_EQ(e.p.inter_ranges.size(), 1u);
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
  const std::vector<std::uint8_t> real = {0x55, 0x05, 0x32, 0x00, 0x02, 0x01, 0xF8, 0x11, 0x07, 0x00, 0x6F, 0xD0, 0x6E,
                                          0x00, 0x00, 0x00, 0x01, 0x02, 0x5A, 0x13, 0x04, 0x01, 0x00, 0x22, 0x0B, 0x00,
                                          0xB5, 0x9F, 0x01, 0x01, 0xA3, 0x17, 0x00, 0xB6, 0xA0, 0x01, 0x02, 0x88, 0x1C,
                                          0x00, 0xAA, 0x9F, 0x01, 0x03, 0xE6, 0x14, 0x00, 0xB8, 0xA0, 0x9A};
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

// One robot, no sensors: the problems carry the priors and the embedded truth only.
const char* kTruthScene = R"({
  "format": "boundloc-problem/1",
  "camera": {"fx": 550, "fy": 550, "cx": 320, "cy": 240, "width": 640, "height": 480,
             "R_cam_robot": [[0,-1,0],[0,0,-1],[1,0,0]], "t_cam_robot": [0,0,0]},
  "base_station": {"position": [[0,0],[0,0],[0,0]]},
  "landmarks": [{"id": 7, "position": [[-1.501,-1.499],[7.999,8.001],[1.199,1.201]]}],
  "robots": [{"id": 1, "prior": {"x": [-100,100], "y": [-10,10], "z": [0,5], "roll": [-0.5,0.5],
                                 "pitch": [-0.5,0.5], "yaw": [-3.2,3.2]}}],
  "solver": {"epsilon": 0.05}
})";
const char* kTruthAssembler = R"({"self_robot": 1, "epoch_period_ms": 100, "robots": [{"id": 1}]})";

/// The pose of robot 1 at t_s seconds after the start: x, roll linear, yaw crossing +pi.
std::array<double, 6> moving_truth(double t_s) {
  return {1.0 + 2.0 * t_s, 3.0, 1.5, 0.01 * t_s, -0.02, std::remainder(3.0 + 1.0 * t_s, 2.0 * std::numbers::pi)};
}

/// Epoch time and embedded truth (if any) of every problem file in dir, in order.
std::vector<std::pair<std::uint64_t, std::optional<std::array<double, 6>>>> read_truths(const std::string& dir) {
  std::vector<std::pair<std::uint64_t, std::optional<std::array<double, 6>>>> out;
  for (int k = 0;; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "/problem-%06d.json", k);
    std::ifstream f(dir + name);
    if (!f) break;
    const nlohmann::json j = nlohmann::json::parse(f);
    std::optional<std::array<double, 6>> t;
    const auto& r = j.at("robots").at(0);
    if (r.contains("truth")) {
      const auto& tj = r["truth"];
      t = std::array<double, 6>{tj.at("x").get<double>(),    tj.at("y").get<double>(),     tj.at("z").get<double>(),
                                tj.at("roll").get<double>(), tj.at("pitch").get<double>(), tj.at("yaw").get<double>()};
    }
    out.emplace_back(j.at("epoch").at("t_us").get<std::uint64_t>(), t);
  }
  return out;
}

/// Writes a recording of truth messages only, at t0 + k * step (k < n), and replays it
/// into problem files; returns what the files say.
std::vector<std::pair<std::uint64_t, std::optional<std::array<double, 6>>>> replay_truth(const std::string& tag,
                                                                                         std::uint64_t t0,
                                                                                         std::uint64_t step, int n) {
  const std::string p = tmp(tag + ".mcap"), dir = tmp(tag + "-problems");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  {
    mcap::Writer w;
    EXPECT_TRUE(w.open(p));
    const auto ch = w.add_channel(kTruthTopic, "json");
    w.write_metadata(kConfigMetadata, {{"scene", kTruthScene}, {"assembler", kTruthAssembler}});
    for (int k = 0; k < n; ++k) {
      const std::uint64_t t = t0 + step * static_cast<std::uint64_t>(k);
      const auto q = moving_truth(static_cast<double>(t - t0) * 1e-6);
      const nlohmann::json tj = {
          {"robots",
           {{{"id", 1}, {"x", q[0]}, {"y", q[1]}, {"z", q[2]}, {"roll", q[3]}, {"pitch", q[4]}, {"yaw", q[5]}}}}};
      const std::string s = tj.dump();
      w.write_message(ch, t * 1000u, reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
    }
    EXPECT_TRUE(w.close());
  }
  mcap::Reader rec;
  EXPECT_TRUE(rec.open(p));
  auto scene = std::make_unique<Problem>();
  pipeline::AssemblerConfig cfg;
  ReplayOptions opt;
  EXPECT_TRUE(load_config(rec, *scene, cfg, opt.epoch_period_us));
  PipelineObserver obs(nullptr, dir, scene.get(), &cfg);
  Replayer r;
  std::string err;
  EXPECT_TRUE(r.load(rec, err)) << err;
  EXPECT_TRUE(r.run(opt, obs, err)) << err;
  auto out = read_truths(dir);
  EXPECT_EQ(out.size(), obs.problems_written());
  std::filesystem::remove(p);
  std::filesystem::remove_all(dir);
  return out;
}

void expect_truth_at(const std::array<double, 6>& got, std::uint64_t t_us, std::uint64_t t0, double tol) {
  const auto want = moving_truth(static_cast<double>(t_us - t0) * 1e-6);
  for (int c = 0; c < 5; ++c) EXPECT_NEAR(got[c], want[c], tol) << "component " << c << " at epoch " << t_us;
  EXPECT_NEAR(std::remainder(got[5] - want[5], 2.0 * std::numbers::pi), 0.0, tol) << "yaw at epoch " << t_us;
}

TEST(ReplayTruth, ProblemFilesCarryTheRecordedSampleAtTheEpochTime) {
  // GIVEN truth recorded at the epoch times (10 Hz from the first message)
  const std::uint64_t t0 = 7'000'000;
  const auto files = replay_truth("truth-exact", t0, 100'000, 20);

  // WHEN it is replayed into problem files, THEN each file carries the truth sampled at its
  // epoch time (not the one 100 ms before); the epoch after the last sample carries none
  ASSERT_EQ(files.size(), 20u);
  int with_truth = 0;
  for (const auto& [t, q] : files) {
    if (t > t0 + 19 * 100'000) {
      EXPECT_FALSE(q.has_value()) << "epoch " << t << " after the last truth sample";
      continue;
    }
    ASSERT_TRUE(q.has_value()) << "epoch " << t;
    expect_truth_at(*q, t, t0, 0.0);
    ++with_truth;
  }
  EXPECT_EQ(with_truth, 19);
}

TEST(ReplayTruth, TruthBetweenSamplesIsInterpolatedLinearlyAnglesOnTheShortArc) {
  // GIVEN truth recorded every 70 ms (not on the epoch grid), the yaw crossing +pi
  const std::uint64_t t0 = 7'000'000;
  const auto files = replay_truth("truth-interp", t0, 70'000, 30);  // samples up to t0 + 2.03 s

  // THEN each epoch inside the recorded span carries the linear interpolation of the two
  // samples around it (exact here: the motion is linear), none outside it
  ASSERT_EQ(files.size(), 21u);
  int with_truth = 0;
  for (const auto& [t, q] : files) {
    if (t > t0 + 29 * 70'000) {
      EXPECT_FALSE(q.has_value()) << "epoch " << t;
      continue;
    }
    ASSERT_TRUE(q.has_value()) << "epoch " << t;
    expect_truth_at(*q, t, t0, 1e-9);
    ++with_truth;
  }
  EXPECT_EQ(with_truth, 20);
}

TEST(ReplayIntegration, Dwm1001RangesCarryTheChannelsSelfNode) {
  // GIVEN a DWM1001 channel whose metadata names the tag's node (the TLVs do not)
  const codec::DwmAnchorEntry a[2] = {{0x1A2B, 3210, 100, 0, 0, 2000, 100}, {0x3C4D, 4567, 95, 5000, 0, 2000, 100}};
  std::uint8_t out[128];
  const std::size_t n = codec::encode_dwm_loc_get_response(1234, 2345, 450, 85, a, out);
  const std::string p = tmp("dwm.mcap");
  {
    mcap::Writer w;
    ASSERT_TRUE(w.open(p));
    const auto ch = w.add_channel("/serial/uwb", kSerialEncoding, {{"protocol", "dwm1001"}, {"self_node", "3"}});
    w.write_message(ch, 1'000'000'000u, out, n);
    ASSERT_TRUE(w.close());
  }
  mcap::Reader rec;
  ASSERT_TRUE(rec.open(p));
  Capture cap(nullptr, nullptr);
  Replayer r;
  std::string err;
  ASSERT_TRUE(r.load(rec, err)) << err;
  ASSERT_TRUE(r.run({}, cap, err)) << err;
  // THEN its ranges say that node measured them (the assembler takes only its own node's)
  ASSERT_EQ(cap.rng.size(), 2u);
  for (const auto& s : cap.rng) EXPECT_EQ(s.from_node, 3u);
  std::filesystem::remove(p);
}

/// The error Replayer::load() gives for a recording with one serial channel of metadata md.
std::string load_error(const std::string& tag, const mcap::StringMap& md) {
  const std::string p = tmp(tag + ".mcap");
  {
    mcap::Writer w;
    EXPECT_TRUE(w.open(p));
    (void)w.add_channel("/serial/x", kSerialEncoding, md);
    EXPECT_TRUE(w.close());
  }
  mcap::Reader rec;
  EXPECT_TRUE(rec.open(p));
  Replayer r;
  std::string err;
  EXPECT_FALSE(r.load(rec, err));
  std::filesystem::remove(p);
  return err;
}

TEST(ReplayIntegration, BadRecordingConfigurationIsReported) {
  EXPECT_NE(load_error("badproto", {{"protocol", "nmea"}, {"baud", "9600"}}).find("unknown protocol"),
            std::string::npos);
  const std::string e = load_error("badnode", {{"protocol", "dwm1001"}, {"self_node", "tag7"}});
  EXPECT_NE(e.find("self_node 'tag7'"), std::string::npos) << e;
}

}  // namespace
}  // namespace boundloc::replay
