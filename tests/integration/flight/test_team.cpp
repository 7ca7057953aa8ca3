// SPDX-License-Identifier: Apache-2.0
// The team flight (sim_host/flight/team.hpp): the bundled recording's fault labels and
// surveyed map, and its replay with one node per UAV: the truth is inside every epoch whose
// labelled faults stay within the node's q; a clean three-UAV flight holds the truth everywhere.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "boundloc/camera/landmark_map.hpp"
#include "flight.hpp"
#include "mcap.hpp"
#include "team.hpp"

namespace team_test {
namespace {

namespace fl = boundloc::flight;
const std::string kRec = std::string(BOUNDLOC_TEST_DATA_DIR) + "/flight/flight.mcap";

std::map<std::string, std::string> metadata(const boundloc::mcap::Reader& r, const std::string& name) {
  for (const auto& m : r.metadata())
    if (m.name == name) return m.entries;
  return {};
}

/// Every epoch of every robot whose labelled faults (and tracked history) stay within q
/// holds the truth; returns the number of such epochs checked per robot.
std::vector<std::size_t> expect_truth_inside_within_q(const fl::TeamSummary& s) {
  std::vector<std::size_t> n;
  for (const auto& r : s.robots) {
    std::size_t checked = 0;
    for (const auto& e : r.epochs) {
      if (e.over_q || !e.have_truth) continue;
      ++checked;
      EXPECT_TRUE(e.inside) << "robot " << r.id << " at " << (static_cast<double>(e.t_us) - 1e7) * 1e-6
                            << " s: labelled bounds " << e.labelled << " <= q " << r.q
                            << (e.empty ? ", empty domain" : ", truth outside the hull");
    }
    n.push_back(checked);
  }
  return n;
}

TEST(TeamFlight, FaultsAreLabelledAndTheRecordedMapIsTheSurveyedOne) {
  boundloc::mcap::Reader rec;
  ASSERT_TRUE(rec.open(kRec)) << rec.error();
  const auto fm = metadata(rec, "boundloc.faults");
  ASSERT_TRUE(fm.count("faults") && fm.count("landmarks_truth"));
  const auto faults = nlohmann::json::parse(fm.at("faults"));
  std::map<std::string, int> kinds;
  int inter_nlos = 0;
  for (const auto& f : faults) {
    ++kinds[f.at("kind").get<std::string>()];
    inter_nlos += f.at("kind") == "uwb_nlos" && f.at("measurement") == "inter_range";
    EXPECT_LT(f.at("start_s").get<double>(), f.at("end_s").get<double>()) << f.dump();
    if (f.at("kind") == "uwb_nlos") {  // the NLOS bursts: 0.3-1.5 m for 0.5-2 s
      EXPECT_GE(f.at("magnitude").get<double>(), 0.3);
      EXPECT_LE(f.at("magnitude").get<double>(), 1.5);
      const double d = f.at("end_s").get<double>() - f.at("start_s").get<double>();
      EXPECT_GE(d, 0.5);
      EXPECT_LE(d, 2.0);
    }
  }
  EXPECT_EQ(kinds["uwb_nlos"], 4);
  EXPECT_EQ(inter_nlos, 1) << "one NLOS burst on the inter-robot range";
  EXPECT_EQ(kinds["tag_survey"], 1);
  EXPECT_EQ(kinds["camera_dropout"], 1);
  EXPECT_EQ(kinds["coop_link_loss"], 1);
  EXPECT_EQ(kinds["clock_offset"], 1);
  // The recorded map is the surveyed one: tag 9 is 0.3 m off the truth's, the others agree.
  boundloc::camera::LandmarkMap surveyed, truth;
  boundloc::camera::MapParseError pe;
  ASSERT_TRUE(boundloc::camera::parse_landmark_map(metadata(rec, "boundloc.flight").at("landmarks"), surveyed, pe));
  ASSERT_TRUE(boundloc::camera::parse_landmark_map(fm.at("landmarks_truth"), truth, pe));
  ASSERT_EQ(surveyed.tags().size(), truth.tags().size());
  for (std::size_t i = 0; i < truth.tags().size(); ++i) {
    const auto &a = surveyed.tags()[i], &b = truth.tags()[i];
    const double d = std::hypot(a.p_w[0] - b.p_w[0], a.p_w[1] - b.p_w[1], a.p_w[2] - b.p_w[2]);
    EXPECT_NEAR(d, static_cast<std::int32_t>(b.id) == fl::kSurveyFaultTag ? 0.3 : 0.0, 1e-6) << "tag " << b.id;
  }
  // Each robot's node configuration, streams and clock are recorded.
  for (const char* id : {"1", "2"}) {
    const auto m = metadata(rec, std::string("boundloc.flight.robot") + id);
    for (const char* k : {"node_config", "uwb_topic", "autopilot_topic", "camera_topic", "clock_offset_us"})
      EXPECT_TRUE(m.count(k)) << "robot " << id << ": " << k;
  }
  EXPECT_EQ(metadata(rec, "boundloc.flight.robot2").at("clock_offset_us"), "400000");
}

TEST(TeamReplay, BundledTeamHoldsTheTruthInEveryEpochWithinQ) {
  fl::TeamOptions o;
  o.alone = false;  // the cooperation baseline is the main job's; here the guarantee
  fl::TeamSummary s;
  std::string err;
  ASSERT_TRUE(fl::replay_team(kRec, o, s, err)) << err;
  ASSERT_EQ(s.robots.size(), 2u);
  const auto checked = expect_truth_inside_within_q(s);
  std::size_t over = 0, no_image = 0, named_labelled = 0;
  for (const auto& r : s.robots) {
    EXPECT_EQ(r.q, 1u);
    EXPECT_EQ(r.epochs.size(), 61u) << "robot " << r.id;  // a frame period each, one more after the last message
    for (const auto& e : r.epochs) {
      over += e.over_q;
      no_image += r.id == 2 && !e.have_image;
      named_labelled += e.named_labelled;
    }
  }
  EXPECT_GE(checked[0], 45u);         // robot 1: all but the end, where robot 2's shared domain is beyond q
  EXPECT_GE(checked[1], 40u);         // robot 2: all but the end, where the mis-surveyed tag is in view
  EXPECT_GT(over, 0u);                // ... so the labels put some epochs beyond q
  EXPECT_GE(no_image, 10u);           // robot 2's 2 s camera dropout: epochs on the other sensors
  EXPECT_GT(named_labelled, 0u);      // the q-relaxed solver names labelled faults
  EXPECT_GT(s.link_lost_window, 0u);  // the labelled link loss
  EXPECT_GT(s.link_decoded, 0u);
  EXPECT_EQ(s.link_pty_errors, 0u);  // every frame whole through the receivers' radio ptys
  EXPECT_EQ(s.link_decoded, s.link_delivered);
  std::printf(
      "team replay: epochs within q checked: robot 1 %zu, robot 2 %zu; beyond q %zu; outliers named under a "
      "label %zu\n",
      checked[0], checked[1], over, named_labelled);
}

TEST(TeamReplay, CleanThreeUavFlightHoldsTheTruthEverywhere) {
  const std::string p =
      (std::filesystem::temp_directory_path() / ("team3-" + std::to_string(::getpid()) + ".mcap")).string();
  fl::FlightOptions fo;
  fo.robots = 3;
  fo.faults = false;
  fo.seconds = 2.0;
  fo.supersample = 2;
  fo.arena_dir = std::string(BOUNDLOC_SHARED_DIR) + "/data/miluv-config";
  std::string err;
  ASSERT_TRUE(fl::write_flight(p, "", fo, err)) << err;
  fl::TeamOptions o;
  o.alone = false;
  fl::TeamSummary s;
  ASSERT_TRUE(fl::replay_team(p, o, s, err)) << err;
  std::filesystem::remove(p);
  EXPECT_TRUE(s.faults.empty());
  ASSERT_EQ(s.robots.size(), 3u);
  const auto checked = expect_truth_inside_within_q(s);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_GE(checked[i], 10u) << "robot " << s.robots[i].id;
    for (const auto& e : s.robots[i].epochs) EXPECT_EQ(e.labelled, 0u);
  }
}

}  // namespace
}  // namespace team_test
