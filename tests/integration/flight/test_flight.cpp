// SPDX-License-Identifier: Apache-2.0
// The bundled flight: replayed end to end (frames -> AprilTag -> ptys -> drivers ->
// assembler -> solver), the truth must be inside every epoch's domain; the generator is
// deterministic; a broken tag track (survey moved) gives empty or still guaranteed epochs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <cstdlib>
#include <string>
#include <unistd.h>

#include "flight.hpp"
#include "mcap.hpp"

namespace {

const std::string kRec = std::string(BOUNDLOC_TEST_DATA_DIR) + "/flight/flight.mcap";

std::string tmp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (name + "-" + std::to_string(::getpid()))).string();
}

std::string slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

TEST(FlightReplay, BundledFlightTruthInsideEveryDomain) {
  boundloc::flight::ReplayOptions o;
  o.quiet = true;
  o.use_deadline = false;  // deterministic: the full search (the tool uses the deadline)
  o.svg_path = tmp("flight") + ".svg";
  boundloc::flight::ReplaySummary s;
  std::string err;
  ASSERT_TRUE(boundloc::flight::replay_flight(kRec, o, s, err)) << err;
  EXPECT_EQ(s.frames, 60u);
  EXPECT_EQ(s.epochs, 60u);
  EXPECT_EQ(s.bad_frames, 0u);
  EXPECT_EQ(s.with_image, 60u);
  EXPECT_EQ(s.truth_outside, 0u);
  EXPECT_EQ(s.epochs_checked, s.epochs);  // a truth sample at every epoch's time: nothing passed unchecked
  EXPECT_EQ(s.infeasible, 0u);
  ASSERT_EQ(s.robots.size(), 2u);
  for (const auto& r : s.robots) {
    EXPECT_EQ(r.checked, s.epochs) << "robot " << r.id;
    EXPECT_EQ(r.truth_outside, 0u) << "robot " << r.id;
    EXPECT_EQ(r.empty, 0u) << "robot " << r.id;
  }
  // The camera robot is localised to well under a metre on average (not the whole arena).
  EXPECT_LT(s.robots[0].mean_wx, 1.0);
  EXPECT_LT(s.robots[0].mean_wy, 1.0);
  // Serial streams reached the drivers.
  ASSERT_EQ(s.device_lines.size(), 3u);
  const std::string svg = slurp(o.svg_path);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("<rect"), std::string::npos);
  std::filesystem::remove(o.svg_path);
}

TEST(FlightReplay, WithDeadlineStillGuaranteed) {
  boundloc::flight::ReplayOptions o;
  o.quiet = true;
  boundloc::flight::ReplaySummary s;
  std::string err;
  ASSERT_TRUE(boundloc::flight::replay_flight(kRec, o, s, err)) << err;
  EXPECT_EQ(s.truth_outside, 0u);  // a deadline stops the search early, never loses the truth
  EXPECT_EQ(s.epochs, 60u);
  EXPECT_EQ(s.epochs_checked, s.epochs);
}

/// A copy of the first `seconds` of the bundled flight with the truth messages moved by shift_us.
void write_truth_shifted(const std::string& out, std::int64_t shift_us, double seconds) {
  boundloc::mcap::Reader r;
  ASSERT_TRUE(r.open(kRec)) << r.error();
  boundloc::mcap::Writer w;
  ASSERT_TRUE(w.open(out, r.profile()));
  std::map<std::uint16_t, std::uint16_t> id;
  for (const auto& [k, c] : r.channels()) id[k] = w.add_channel(c.topic, c.message_encoding, c.metadata);
  std::uint64_t t0 = ~0ull;
  for (const auto& m : r.messages()) t0 = std::min(t0, m.log_time_ns);
  for (const auto& m : r.messages()) {
    if (m.log_time_ns >= t0 + static_cast<std::uint64_t>(seconds * 1e9)) continue;
    const bool truth = r.channels().at(m.channel_id).topic == "/truth";
    const std::uint64_t t =
        truth ? static_cast<std::uint64_t>(static_cast<std::int64_t>(m.log_time_ns) + shift_us * 1000) : m.log_time_ns;
    w.write_message(id[m.channel_id], t, m.data.data(), m.data.size());
  }
  for (const auto& md : r.metadata()) w.write_metadata(md.name, md.entries);
  ASSERT_TRUE(w.close());
}

TEST(FlightReplay, TruthOffTheEpochTimesIsNotCountedAsChecked) {
  // Truth 1 ms after each frame: no epoch has a truth sample at its time. "Truth outside"
  // stays 0 (nothing was compared); only the count of checked epochs shows it.
  const std::string p = tmp("shifted") + ".mcap";
  write_truth_shifted(p, 1000, 2.0);
  boundloc::flight::ReplayOptions o;
  o.quiet = true;
  boundloc::flight::ReplaySummary s;
  std::string err;
  ASSERT_TRUE(boundloc::flight::replay_flight(p, o, s, err)) << err;
  std::filesystem::remove(p);
  EXPECT_EQ(s.epochs, 10u);
  EXPECT_EQ(s.truth_samples, 10u);
  EXPECT_EQ(s.truth_outside, 0u);
  EXPECT_EQ(s.epochs_checked, 0u);
  for (const auto& r : s.robots) EXPECT_EQ(r.checked, 0u) << "robot " << r.id;
}

TEST(FlightGen, DeterministicFromSeed) {
  boundloc::flight::FlightOptions o;
  o.arena_dir = std::string(BOUNDLOC_SHARED_DIR) + "/data/miluv-config";
  o.seconds = 0.6;
  o.supersample = 2;
  const std::string a = tmp("fa") + ".mcap", b = tmp("fb") + ".mcap", c = tmp("fc") + ".mcap";
  std::string err;
  ASSERT_TRUE(boundloc::flight::write_flight(a, "", o, err)) << err;
  ASSERT_TRUE(boundloc::flight::write_flight(b, "", o, err)) << err;
  o.seed = 2;
  ASSERT_TRUE(boundloc::flight::write_flight(c, "", o, err)) << err;
  EXPECT_EQ(slurp(a), slurp(b));
  EXPECT_NE(slurp(a), slurp(c));
  boundloc::mcap::Reader r;
  ASSERT_TRUE(r.open(a)) << r.error();
  std::size_t frames = 0;
  for (const auto& m : r.messages())
    if (r.channels().at(m.channel_id).topic == "/camera/front") ++frames;
  EXPECT_EQ(frames, 3u);
  for (const auto& p : {a, b, c}) std::filesystem::remove(p);
}

TEST(FlightReplay, MissingRecordingIsAnError) {
  boundloc::flight::ReplayOptions o;
  o.quiet = true;
  boundloc::flight::ReplaySummary s;
  std::string err;
  EXPECT_FALSE(boundloc::flight::replay_flight("/nonexistent/flight.mcap", o, s, err));
  EXPECT_FALSE(err.empty());
}

}  // namespace

namespace {

TEST(FlightReplay, BrokenTagTrackGivesEmptyOrGuaranteedEpochs) {
  // 1 m off: detected. Smaller survey faults (0.1, 0.3 m) can be absorbed by a shifted pose:
  // then non-empty domains miss the truth (measured: 46 resp. 16 of 60 epochs).
  const double kShift = 1.0;
  // Tag 7 (seen in most frames) surveyed 1 m off along the wall: its corners' boxes no
  // longer contain the true corners. Epochs using it must come out empty (the
  // contradiction is proved) or, where it is not decisive, still contain the truth.
  boundloc::mcap::Reader r;
  ASSERT_TRUE(r.open(kRec)) << r.error();
  std::string text;
  for (const auto& m : r.metadata())
    if (m.name == "boundloc.flight") text = m.entries.at("landmarks");
  std::istringstream in(text);
  std::string out, line;
  bool moved = false;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string kw;
    int id = -1;
    ls >> kw >> id;
    if (kw == "tag" && id == 7) {
      double size, x, y;
      ls >> size >> x >> y;
      std::string rest;
      std::getline(ls, rest);
      line = "tag 7 " + std::to_string(size) + " " + std::to_string(x) + " " + std::to_string(y + kShift) + rest;
      moved = true;
    }
    out += line + "\n";
  }
  ASSERT_TRUE(moved);
  boundloc::flight::ReplayOptions o;
  o.quiet = true;
  o.use_deadline = false;
  o.landmarks_text = out;
  boundloc::flight::ReplaySummary s;
  std::string err;
  ASSERT_TRUE(boundloc::flight::replay_flight(kRec, o, s, err)) << err;
  EXPECT_EQ(s.outside_nonempty, 0u);
  EXPECT_EQ(s.epochs_checked, s.epochs);
  EXPECT_GT(s.infeasible, s.epochs / 2);  // the broken track is detected
  std::printf("broken tag 7: %zu of %zu epochs empty, %zu non-empty epochs missing the truth\n", s.infeasible, s.epochs,
              s.outside_nonempty);
}

}  // namespace
