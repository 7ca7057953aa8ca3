// SPDX-License-Identifier: Apache-2.0
// Sharded campaigns without Slurm (sim_host/sim/shard.cpp): shards 1..N of a campaign merged
// give exactly the unsharded report and figures for N = 1, 3, 4 (shards on one thread, the
// unsharded run on two); a merge refuses partials of another campaign, seed, option set or
// build and names missing shards; damaged partial files are refused naming a field.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "boundloc/sim/scenario.hpp"
#include "boundloc/sim/shard.hpp"
#include "boundloc/sim/study.hpp"

namespace {

namespace fs = std::filesystem;
using namespace boundloc::sim;

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("boundloc_shard_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

CampaignOptions small() {
  CampaignOptions o;
  o.n_positions = 3;
  o.trajectory_epochs = 8;
  o.flights = 4;  // one flight per fault model
  o.threads = 2;
  o.progress = false;
  o.wallclock = false;
  return o;
}

/// Every campaign kind the shards see: configurations (single, coop, and estimates, timing
/// and joint over them), trajectory epochs, tracked flights and validation flights.
void run_all(Study& s) {
  s.single();
  s.coop();
  s.estimates();
  s.timing();
  s.trajectory();
  s.tracking();
  s.validation();
}

struct Report {
  std::string markdown;
  std::map<std::string, std::string> files;  // figure name -> bytes
};

Report collect(const Study& s, const fs::path& dir) {
  Report r;
  r.markdown = s.report("boundloc-sim test", 0.0).str();
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".svg") r.files[e.path().filename().string()] = slurp(e.path());
  return r;
}

PartialHeader header_for(const CampaignOptions& o, ShardSpec shard) {
  return PartialHeader{"test", o.seed, result_options(o), build_version(), build_id(), shard};
}

/// Runs shards 1..n (one thread each) into partial files; returns their paths.
std::vector<std::string> run_shards(const CampaignOptions& opt, std::size_t n, const fs::path& dir) {
  std::vector<std::string> paths;
  for (std::size_t k = 1; k <= n; ++k) {
    CampaignOptions o = opt;
    o.threads = 1;
    std::FILE* sink = std::tmpfile();
    RunLedger ledger(ShardSpec{k, n});
    Study s(o, (dir / "figs").string(), sink);
    s.use(ledger);
    run_all(s);
    std::fclose(sink);
    paths.push_back((dir / ("part-" + std::to_string(k))).string());
    EXPECT_EQ(ledger.write(paths.back(), header_for(opt, ShardSpec{k, n})), "");
  }
  return paths;
}

TEST(Shard, ShardsMergedGiveTheUnshardedReportAndFigures) {
  // GIVEN the unsharded run on two threads
  const fs::path whole = fresh_dir("whole");
  std::FILE* sink = std::tmpfile();
  Study unsharded(small(), whole.string(), sink);
  run_all(unsharded);
  std::fclose(sink);
  const Report expected = collect(unsharded, whole);
  ASSERT_GE(expected.files.size(), 4u);
  EXPECT_EQ(unsharded.violations(), 0u);
  for (const std::size_t n : {1u, 3u, 4u}) {
    // WHEN shards 1..n run alone, one thread each, and a merge reads their files back
    const fs::path dir = fresh_dir("n" + std::to_string(n));
    const std::vector<std::string> parts = run_shards(small(), n, dir);
    RunLedger merged;
    PartialHeader h;
    ASSERT_EQ(RunLedger::read(parts, merged, h), "") << n;
    EXPECT_EQ(h.campaign, "test");
    std::FILE* sink2 = std::tmpfile();
    Study s(small(), (dir / "out").string(), sink2);
    s.use(merged);
    run_all(s);
    std::fclose(sink2);
    // THEN the report and every figure are the same bytes, and so are the counts
    EXPECT_TRUE(merged.errors().empty()) << merged.errors().front();
    const Report got = collect(s, dir / "out");
    EXPECT_EQ(got.markdown, expected.markdown) << "N = " << n;
    EXPECT_EQ(got.files, expected.files) << "N = " << n;
    EXPECT_EQ(s.configurations(), unsharded.configurations());
    EXPECT_EQ(s.violations(), unsharded.violations());
  }
}

TEST(Shard, TrackingRecordsRoundTripEveryFieldAndRefuseABadLandmarkCount) {
  // GIVEN a tracked flight's epochs with every field set, the landmarks in view included
  std::vector<TrackingEpoch> flight(3);
  for (std::size_t e = 0; e < flight.size(); ++e) {
    TrackingEpoch& t = flight[e];
    t.t_s = 0.1 * static_cast<double>(e) + 1e-17;
    t.bounds_hold = e != 1;
    t.premise_alone = e != 2;
    t.premise_tracked = e == 0;
    t.path = e == 1 ? boundloc::TrackPath::Violation : boundloc::TrackPath::Tracked;
    t.camera_lost = {e == 2, false};
    t.landmarks = {e, 3 - e};
    for (std::size_t k = 0; k < 2; ++k) {
      t.alone[k] = TrackedRobot{true, k == 0, 10 + e, 0.3 + 1e-16, 0.1 * static_cast<double>(k), 0.7};
      t.tracked[k] = TrackedRobot{k == 1, true, 20 + e, 0.2, 0.05, 0.1 / 3};
    }
    t.alone_ms = 1.0 / 3;
    t.tracked_ms = 2.0 / 7;
    t.alone_boxes = 100 + e;
    t.tracked_boxes = 50 + e;
  }
  // WHEN written to a record and read back
  RecordWriter w;
  write_record(w, flight);
  std::vector<TrackingEpoch> back;
  RecordReader r(w.str());
  ASSERT_TRUE(read_record(r, back)) << r.error();
  EXPECT_TRUE(r.done()) << r.error();
  // THEN the landmarks in view are back, and every field is (the same record, hex floats)
  ASSERT_EQ(back.size(), flight.size());
  for (std::size_t e = 0; e < flight.size(); ++e) EXPECT_EQ(back[e].landmarks, flight[e].landmarks) << e;
  RecordWriter again;
  write_record(again, back);
  EXPECT_EQ(again.str(), w.str());
  // AND a landmark count beyond a robot's observations is refused by name
  flight[1].landmarks[0] = 1u << 20;
  RecordWriter w2;
  write_record(w2, flight);
  RecordReader r2(w2.str());
  EXPECT_FALSE(read_record(r2, back));
  EXPECT_NE(r2.error().find("landmarks"), std::string::npos) << r2.error();
}

TEST(Shard, EveryRunIsComputedByExactlyOneShard) {
  for (const std::size_t n : {1u, 2u, 7u})
    for (std::size_t run = 0; run < 50; ++run) {
      int owners = 0;
      for (std::size_t k = 1; k <= n; ++k) owners += RunLedger(ShardSpec{k, n}).computes(run);
      EXPECT_EQ(owners, 1) << run << " of " << n;
    }
  EXPECT_TRUE(RunLedger().computes(12345));
}

TEST(Shard, ParsesKOverNAndRefusesTheRest) {
  ShardSpec s;
  EXPECT_EQ(parse_shard("2/4", s), "");
  EXPECT_EQ(s.k, 2u);
  EXPECT_EQ(s.n, 4u);
  for (const char* bad : {"", "2", "0/4", "5/4", "1/0", "a/b", "1/4x", "-1/4", "1/100001", "/4", "1/"})
    EXPECT_NE(parse_shard(bad, s), "") << bad;
}

TEST(Shard, OptionsRoundTripAndBadOptionsAreNamed) {
  CampaignOptions o = small();
  o.mode = boundloc::SearchMode::Joint;
  o.epsilon_m = 0.06;
  o.epsilon_rel = 0.03;
  CampaignOptions back;
  ASSERT_EQ(parse_result_options(result_options(o), back), "");
  EXPECT_EQ(result_options(back), result_options(o));
  EXPECT_EQ(back.epsilon_rel, 0.03);
  EXPECT_NE(parse_result_options("positions=4", back).find("'epochs' missing"), std::string::npos);
  EXPECT_NE(parse_result_options(result_options(o) + " colour=red", back).find("colour"), std::string::npos);
  EXPECT_NE(parse_result_options("positions=x", back).find("positions"), std::string::npos);
}

class ShardRefusals : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fresh_dir("refuse");
    CampaignOptions o = small();
    o.flights = 3;
    o.trajectory_epochs = 6;
    opt_ = o;
    for (std::size_t k = 1; k <= 3; ++k) {
      RunLedger ledger(ShardSpec{k, 3});
      std::FILE* sink = std::tmpfile();
      Study s(o, (dir_ / "figs").string(), sink);
      s.use(ledger);
      s.single();
      s.validation();
      std::fclose(sink);
      parts_.push_back((dir_ / ("p" + std::to_string(k))).string());
      ASSERT_EQ(ledger.write(parts_.back(), header_for(o, ShardSpec{k, 3})), "");
    }
  }
  /// Shard 2's file rewritten with another header (its own checksum).
  static std::string variant(const std::string& name, PartialHeader h) {
    PartialHeader orig;
    std::map<std::pair<std::string, std::size_t>, std::string> recs;
    EXPECT_EQ(RunLedger::parse(slurp(parts_[1]), orig, recs), "");
    RunLedger l(orig.shard);
    for (auto& [key, rec] : recs) l.put(key.first, key.second, rec);
    const std::string path = (dir_ / name).string();
    EXPECT_EQ(l.write(path, h), "");
    return path;
  }
  static std::string refuse(const std::vector<std::string>& paths) {
    RunLedger l;
    PartialHeader h;
    return RunLedger::read(paths, l, h);
  }
  static inline fs::path dir_;
  static inline CampaignOptions opt_;
  static inline std::vector<std::string> parts_;
};

TEST_F(ShardRefusals, TheThreeShardsMerge) { EXPECT_EQ(refuse(parts_), ""); }

TEST_F(ShardRefusals, AnotherSeedCampaignOptionSetOrBuildIsRefusedByName) {
  PartialHeader h = header_for(opt_, ShardSpec{2, 3});
  h.seed = 2;
  std::string e = refuse({parts_[0], variant("seed", h), parts_[2]});
  EXPECT_NE(e.find("seed '2', but"), std::string::npos) << e;
  EXPECT_NE(e.find("another seed"), std::string::npos) << e;
  h = header_for(opt_, ShardSpec{2, 3});
  h.campaign = "tracking";
  e = refuse({parts_[0], variant("campaign", h), parts_[2]});
  EXPECT_NE(e.find("another campaign"), std::string::npos) << e;
  CampaignOptions other = opt_;
  other.trajectory_epochs = 7;
  h = header_for(other, ShardSpec{2, 3});
  e = refuse({parts_[0], variant("options", h), parts_[2]});
  EXPECT_NE(e.find("another options"), std::string::npos) << e;
  h = header_for(opt_, ShardSpec{2, 3});
  h.version = "boundloc 0.0.1 (v0.0.1)";
  e = refuse({parts_[0], variant("version", h), parts_[2]});
  EXPECT_NE(e.find("another version"), std::string::npos) << e;
  h = header_for(opt_, ShardSpec{2, 3});
  h.build = "0123456789abcdef";
  e = refuse({parts_[0], variant("build", h), parts_[2]});
  EXPECT_NE(e.find("another build"), std::string::npos) << e;
  h = header_for(opt_, ShardSpec{2, 4});
  e = refuse({parts_[0], variant("count", h), parts_[2]});
  EXPECT_NE(e.find("another shard count"), std::string::npos) << e;
}

TEST_F(ShardRefusals, MissingAndRepeatedShardsAreNamed) {
  std::string e = refuse({parts_[0], parts_[2]});
  EXPECT_NE(e.find("missing shard 2 of 3"), std::string::npos) << e;
  e = refuse({parts_[1]});
  EXPECT_NE(e.find("missing shards 1, 3 of 3"), std::string::npos) << e;
  e = refuse({parts_[0], parts_[1], parts_[1], parts_[2]});
  EXPECT_NE(e.find("shard 2/3 already read"), std::string::npos) << e;
  e = refuse({parts_[0], (dir_ / "nothing-here").string()});
  EXPECT_NE(e.find("cannot open"), std::string::npos) << e;
}

TEST_F(ShardRefusals, DamagedFilesAreRefusedNamingAFieldNeverACrash) {
  // GIVEN shard 2's file cut at every length and with bytes changed (fixed seed)
  const std::string good = slurp(parts_[1]);
  std::vector<std::string> bad;
  for (std::size_t n = 0; n < good.size(); n += 1 + n / 16) bad.push_back(good.substr(0, n));
  Rng rng(16);
  for (int t = 0; t < 400; ++t) {
    std::string s = good;
    const int flips = 1 + static_cast<int>(rng.uniform() * 3);
    for (int f = 0; f < flips; ++f) {
      const auto at = static_cast<std::size_t>(rng.uniform() * static_cast<double>(s.size() - 1));
      const char* alphabet = " \n0123456789abcdefxp.-+/=runendinfnanZ\x01\xff";
      s[at] = alphabet[static_cast<std::size_t>(rng.uniform() * 40)];
    }
    if (s != good) bad.push_back(s);
  }
  bad.push_back(good + "run single 0 1 2 3\n");
  bad.push_back("boundloc-sim-partial 2\n");
  bad.push_back(std::string("\0\0\0", 3));
  // WHEN each is parsed; THEN each is refused with a message naming a field or the format
  std::size_t refused = 0;
  for (const std::string& s : bad) {
    PartialHeader h;
    std::map<std::pair<std::string, std::size_t>, std::string> recs;
    const std::string e = RunLedger::parse(s, h, recs);
    ASSERT_NE(e, "") << "accepted: " << s.substr(0, 200);
    EXPECT_TRUE(e.find("field '") != std::string::npos || e.find("first line") != std::string::npos ||
                e.find("format '") != std::string::npos || e.find("after the end line") != std::string::npos)
        << e;
    ++refused;
  }
  std::printf("damaged partial files refused: %zu\n", refused);
}

TEST_F(ShardRefusals, RecordsOfTheWrongShapeAreRefusedByTheMergeNotIndexed) {
  // GIVEN shard 2's records with one configuration given a single robot (a valid checksum)
  PartialHeader orig;
  std::map<std::pair<std::string, std::size_t>, std::string> recs;
  ASSERT_EQ(RunLedger::parse(slurp(parts_[1]), orig, recs), "");
  RunLedger l(orig.shard);
  for (auto& [key, rec] : recs) l.put(key.first, key.second, key.first == "single" ? "0 0 0 0 2" : "1 2 3");
  const std::string path = (dir_ / "shape").string();
  ASSERT_EQ(l.write(path, orig), "");
  RunLedger merged;
  PartialHeader h;
  ASSERT_EQ(RunLedger::read({parts_[0], path, parts_[2]}, merged, h), "");
  // WHEN the study merges them; THEN the bad records are errors naming their field
  std::FILE* sink = std::tmpfile();
  Study s(opt_, (dir_ / "out").string(), sink);
  s.use(merged);
  s.single();
  s.validation();
  std::fclose(sink);
  ASSERT_FALSE(merged.errors().empty());
  std::string all;
  for (const auto& e : merged.errors()) all += e + "\n";
  EXPECT_NE(all.find("field '"), std::string::npos) << all;
}

}  // namespace
