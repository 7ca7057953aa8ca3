// SPDX-License-Identifier: Apache-2.0
// The rules of sim_host/replay/recording.hpp, one test each: GIVEN a hand-built
// recording that breaks the rule, WHEN boundloc-replay plays it, THEN it refuses it
// (exit 2, naming the channel and message) or warns on stderr with a count; and the
// same recording written by the rule is replayed without a word.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "boundloc/codec/mavlink.hpp"
#include "mcap.hpp"
#include "recording.hpp"
#include "recording_check.hpp"
#include "replay.hpp"
#include "synth.hpp"

namespace boundloc::replay {
namespace {
namespace rules {  // names of its own in the test executable's unity build

namespace fs = std::filesystem;

fs::path tmp(const std::string& name) {
  return fs::temp_directory_path() / ("boundloc-rules-" + std::to_string(::getpid()) + "-" + name);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct ToolRun {
  int status = -1;
  std::string out, err;
};

/// boundloc-replay REC args, stdout and stderr captured.
ToolRun replay_tool(const fs::path& rec, const std::string& args = "") {
  const fs::path o = tmp("out.txt"), e = tmp("err.txt");
  const std::string cmd = std::string("'") + BOUNDLOC_REPLAY_EXE + "' '" + rec.string() + "' " + args + " > '" +
                          o.string() + "' 2> '" + e.string() + "' < /dev/null";
  const int rc = std::system(cmd.c_str());
  ToolRun r{WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, slurp(o), slurp(e)};
  fs::remove(o);
  fs::remove(e);
  return r;
}

/// The "scene" and "assembler" entries of the synthetic recording (self robot 1, 100 ms epochs).
mcap::StringMap synth_config() {
  const fs::path p = tmp("synth.mcap");
  std::string err;
  EXPECT_TRUE(write_synthetic_recording(p.string(), 0.2, 1, err)) << err;
  mcap::Reader r;
  EXPECT_TRUE(r.open(p.string())) << r.error();
  fs::remove(p);
  for (const auto& md : r.metadata())
    if (md.name == kConfigMetadata) return md.entries;
  ADD_FAILURE() << "no configuration in the synthetic recording";
  return {};
}

/// One MAVLink v2 frame from system 1.
template <class M>
std::vector<std::uint8_t> mav(std::uint32_t msgid, const M& m, std::uint8_t seq) {
  std::array<std::uint8_t, codec::kMavMaxPayload> pl{};
  std::array<std::uint8_t, codec::kMavMaxFrame> buf{};
  const std::size_t n = codec::encode_mav_v2(msgid, std::span(pl).first(codec::pack(m, pl)), {seq, 1, 1}, buf);
  return {buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n)};
}

struct Message {
  std::uint16_t channel;
  std::uint64_t t_ns;
  std::vector<std::uint8_t> data;
};

/// A recording with an autopilot channel (id 1), a truth channel (id 2) and the given
/// metadata entries (none: no boundloc.config), messages in the order given.
fs::path write(const std::string& name, const std::vector<Message>& msgs, const mcap::StringMap& config) {
  const fs::path p = tmp(name);
  mcap::Writer w;
  EXPECT_TRUE(w.open(p.string()));
  EXPECT_EQ(w.add_channel(kSerialPrefix + "fc", kSerialEncoding, {{"protocol", "mavlink"}, {"baud", "921600"}}), 1);
  EXPECT_EQ(w.add_channel(kTruthTopic, "json"), 2);
  if (!config.empty()) w.write_metadata(kConfigMetadata, config);
  for (const Message& m : msgs) w.write_message(m.channel, m.t_ns, m.data.data(), m.data.size());
  EXPECT_TRUE(w.close());
  return p;
}

std::vector<std::uint8_t> truth_json(double pitch, double yaw) {
  const std::string s = R"({"robots":[{"id":1,"x":1,"y":2,"z":1.5,"roll":0.01,"pitch":)" + std::to_string(pitch) +
                        ",\"yaw\":" + std::to_string(yaw) + "}]}";
  return {s.begin(), s.end()};
}

TEST(RecordingRules, Rule1LogTimeGoingBackWithinASerialChannelIsRefused) {
  // GIVEN one ATTITUDE frame written in two reads, the second logged before the first
  const std::vector<std::uint8_t> f =
      mav(codec::mavmsg::kAttitude, codec::MavAttitude{10, 0.01f, 0.02f, 0.3f, 0, 0, 0}, 0);
  const std::vector<std::uint8_t> a(f.begin(), f.begin() + 10), b(f.begin() + 10, f.end());
  const fs::path bad = write("rule1.mcap", {{1, 2'000'000, a}, {1, 1'000'000, b}}, {});
  // WHEN it is replayed THEN it is refused, naming the channel and the message
  const ToolRun r = replay_tool(bad);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("channel /serial/fc: message 1 has log_time 1000000 ns, before message 0's 2000000 ns"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  mcap::Reader rec;
  ASSERT_TRUE(rec.open(bad.string()));
  Replayer rp;
  std::string err;
  EXPECT_FALSE(rp.load(rec, err));  // the library refuses it too (boundloc-flight-replay)
  EXPECT_NE(err.find("rule 1"), std::string::npos) << err;
  // In order (equal times keep file order), the frame is decoded and nothing is said.
  const fs::path good = write("rule1-ok.mcap", {{1, 1'000'000, a}, {1, 1'000'000, b}}, {});
  const ToolRun g = replay_tool(good);
  EXPECT_EQ(g.status, 0) << g.err;
  EXPECT_EQ(g.err.find("warning"), std::string::npos) << g.err;
  EXPECT_NE(g.out.find("\"type\":\"attitude\""), std::string::npos) << g.out;
  fs::remove(bad);
  fs::remove(good);
}

TEST(RecordingRules, Rule2EpochsBeforeTheFirstSerialMessageAreWarnedWithTheirCount) {
  // GIVEN a truth message at 0 s and the first serial bytes at 10 s, 100 ms epochs
  const std::vector<std::uint8_t> hb = mav(codec::mavmsg::kHeartbeat, codec::MavHeartbeat{0, 2, 12, 0x81, 4, 3}, 0);
  const mcap::StringMap cfg = synth_config();
  const fs::path bad = write("rule2.mcap", {{2, 0, truth_json(0, 0)}, {1, 10'000'000'000, hb}}, cfg);
  // WHEN it is replayed THEN the empty epochs are counted on stderr, the origin named
  const ToolRun r = replay_tool(bad, "--samples /dev/null");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("boundloc-replay: warning: 100 epochs before the first serial message"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("here /truth message 0 at 0 ns"), std::string::npos) << r.err;
  // Truth and serial data starting together: no warning.
  const fs::path good = write("rule2-ok.mcap", {{2, 10'000'000'000, truth_json(0, 0)}, {1, 10'000'000'000, hb}}, cfg);
  const ToolRun g = replay_tool(good, "--samples /dev/null");
  EXPECT_EQ(g.status, 0) << g.err;
  EXPECT_EQ(g.err.find("warning"), std::string::npos) << g.err;
  fs::remove(bad);
  fs::remove(good);
}

TEST(RecordingRules, Rule3ConfigurationWithoutTheAssemblerEntryIsRefused) {
  // GIVEN a boundloc.config with the scene only
  mcap::StringMap cfg = synth_config();
  cfg.erase("assembler");
  const std::vector<std::uint8_t> hb = mav(codec::mavmsg::kHeartbeat, codec::MavHeartbeat{0, 2, 12, 0x81, 4, 3}, 0);
  const fs::path bad = write("rule3.mcap", {{1, 1'000'000, hb}}, cfg);
  // WHEN it is replayed (with or without --problems) THEN it is refused, naming the entry
  for (const char* args : {"", "--problems /nonexistent/never-created"}) {
    const ToolRun r = replay_tool(bad, args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("metadata boundloc.config: no \"assembler\" entry"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  EXPECT_FALSE(fs::exists("/nonexistent/never-created"));
  fs::remove(bad);
}

/// Ten ATTITUDE frames of robot 1 at pitch 0.2, yaw 0.8 (in W) and the truth beside them;
/// ned: written as an autopilot sends them (pitch and yaw negated), else as W.
std::vector<Message> attitude_flight(bool ned) {
  std::vector<Message> m;
  for (std::uint8_t i = 0; i < 10; ++i) {
    const std::uint64_t t_ns = 1'000'000'000ull + i * 20'000'000ull;
    const float s = ned ? -1.0f : 1.0f;
    m.push_back({2, t_ns, truth_json(0.2, 0.8)});
    m.push_back({1, t_ns, mav(codec::mavmsg::kAttitude, codec::MavAttitude{i, 0.01f, s * 0.2f, s * 0.8f, 0, 0, 0}, i)});
  }
  return m;
}

TEST(RecordingRules, Rule4AttitudeNotInNedIsWarnedWithItsCount) {
  // GIVEN attitudes written in W (z up) instead of NED, with the truth of the self robot
  const mcap::StringMap cfg = synth_config();
  const fs::path bad = write("rule4.mcap", attitude_flight(false), cfg);
  // WHEN it is replayed THEN stderr says how many ATTITUDE messages look unconverted
  const ToolRun r = replay_tool(bad, "--samples /dev/null");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("warning: channel /serial/fc: 10 of 10 ATTITUDE messages match robot 1's truth better "
                       "without the NED conversion, first in message 0"),
            std::string::npos)
      << r.err;
  const fs::path good = write("rule4-ok.mcap", attitude_flight(true), cfg);
  const ToolRun g = replay_tool(good, "--samples /dev/null");
  EXPECT_EQ(g.status, 0) << g.err;
  EXPECT_EQ(g.err.find("warning"), std::string::npos) << g.err;
  fs::remove(bad);
  fs::remove(good);
}

/// Three DISTANCE_SENSOR readings of 1.5 m with the given orientation.
std::vector<Message> rangefinder(std::uint8_t orientation) {
  std::vector<Message> m;
  for (std::uint8_t i = 0; i < 3; ++i) {
    codec::MavDistanceSensor d;
    d.time_boot_ms = i;
    d.min_distance = 10;
    d.max_distance = 1200;
    d.current_distance = 150;
    d.orientation = orientation;
    m.push_back({1, 1'000'000ull * (i + 1), mav(codec::mavmsg::kDistanceSensor, d, i)});
  }
  return m;
}

TEST(RecordingRules, Rule5RangefinderNotFacingDownIsWarnedWithItsCount) {
  // GIVEN a rangefinder with orientation 0 (forward)
  const fs::path bad = write("rule5.mcap", rangefinder(0), {});
  // WHEN it is replayed THEN its readings are not altitudes and stderr says so, with the count
  const ToolRun r = replay_tool(bad);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("warning: channel /serial/fc: 3 DISTANCE_SENSOR messages ignored, first in message 0 with "
                       "orientation 0"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.out.find("\"type\":\"altitude\""), std::string::npos) << r.out;
  // Facing down (25), each reading is an altitude and nothing is said.
  const fs::path good = write("rule5-ok.mcap", rangefinder(25), {});
  const ToolRun g = replay_tool(good);
  EXPECT_EQ(g.status, 0) << g.err;
  EXPECT_EQ(g.err.find("warning"), std::string::npos) << g.err;
  std::size_t n_alt = 0;
  for (std::size_t p = g.out.find("\"type\":\"altitude\""); p != std::string::npos;
       p = g.out.find("\"type\":\"altitude\"", p + 1))
    ++n_alt;
  EXPECT_EQ(n_alt, 3u) << g.out;
  fs::remove(bad);
  fs::remove(good);
}

TEST(RecordingRules, TheBundledRecordingsMeetEveryRule) {
  // The project's own writers: the synthetic recording and the bundled flight.
  const fs::path p = tmp("synth-ok.mcap");
  std::string err;
  ASSERT_TRUE(write_synthetic_recording(p.string(), 2.0, 3, err)) << err;
  for (const std::string& path : {p.string(), std::string(BOUNDLOC_TEST_DATA_DIR) + "/flight/flight.mcap"}) {
    mcap::Reader rec;
    ASSERT_TRUE(rec.open(path)) << path << ": " << rec.error();
    const RecordingCheck c = check_recording(rec, 100'000, 1);
    EXPECT_TRUE(c.error.empty()) << path << ": " << c.error;
    for (const std::string& w : c.warnings) ADD_FAILURE() << path << ": " << w;
  }
  fs::remove(p);
}

}  // namespace rules
}  // namespace
}  // namespace boundloc::replay
