// SPDX-License-Identifier: Apache-2.0
// One configuration path: the node's file and the replay's "assembler" JSON entry read
// the assembler's keys through one schema (boundloc/platform/assembler_keys.hpp), with
// the same outward reading and the same defaults (AssemblerConfig's).
#include <gtest/gtest.h>

#include <string>

#include "boundloc/node/node.hpp"
#include "boundloc/platform/assembler_keys.hpp"
#include "boundloc/platform/node/node.hpp"
#include "replay_pipeline.hpp"

using namespace boundloc;

namespace {

const char* kNodeHead =
    "boundloc-node 1\nrobot_id = 1\nteammate = 2 2\nbase_position = 0 0 0\nuwb_port = /dev/null\n"
    "autopilot_port = /dev/null\ncalibration = c.yaml\nlandmarks = m.txt\nprior = -3 3 -3 3 0 2 -0.3 0.3 -0.3 0.3 -3 "
    "3\n";

/// The assembler configuration the node builds from kNodeHead + extra, and its scene.
pipeline::AssemblerConfig node_assembler(const std::string& extra, Problem& scene) {
  node::NodeConfig c;
  std::string err;
  pipeline::AssemblerConfig a;
  EXPECT_TRUE(node::parse_node_config(kNodeHead + extra, "", c, err)) << err;
  static const camera::LandmarkMap map;
  EXPECT_TRUE(node::build_scene(c, node::fallback_camera(), map, scene, a, err)) << err;
  return a;
}

/// The one the replay reads from its JSON entry over the same scene.
pipeline::AssemblerConfig replay_assembler(const std::string& json, const Problem& scene, std::string& err) {
  pipeline::AssemblerConfig a;
  std::uint64_t period = 0;
  EXPECT_TRUE(replay::parse_assembler_config(json, scene, a, period, err)) << err;
  return a;
}

void expect_same(const pipeline::AssemblerConfig& n, const pipeline::AssemblerConfig& r) {
  EXPECT_EQ(n.base_node, r.base_node);
  EXPECT_EQ(n.max_age_us, r.max_age_us);
  EXPECT_EQ(n.max_latency_us, r.max_latency_us);
  EXPECT_EQ(n.camera_latency_us, r.camera_latency_us);
  EXPECT_EQ(n.max_speed_mps, r.max_speed_mps);
  EXPECT_EQ(n.max_vertical_speed_mps, r.max_vertical_speed_mps);
  EXPECT_EQ(n.max_angular_rate_rps, r.max_angular_rate_rps);
  ASSERT_EQ(n.robots.size(), r.robots.size());
  EXPECT_EQ(n.self_index, r.self_index);
  for (std::size_t i = 0; i < n.robots.size(); ++i) {
    const pipeline::RobotSensorConfig &a = n.robots[i], &b = r.robots[i];
    EXPECT_EQ(a.robot_id, b.robot_id);
    EXPECT_EQ(a.uwb_node, b.uwb_node);
    EXPECT_EQ(a.attitude_bound_rad, b.attitude_bound_rad) << i;
    EXPECT_EQ(a.use_yaw, b.use_yaw) << i;
    EXPECT_EQ(a.yaw_bound_rad, b.yaw_bound_rad) << i;
    EXPECT_EQ(a.altitude_kind, b.altitude_kind) << i;
    EXPECT_EQ(a.altitude_bound_m, b.altitude_bound_m) << i;
    EXPECT_EQ(a.altitude_offset_m, b.altitude_offset_m) << i;
    EXPECT_EQ(a.range_bound_m, b.range_bound_m) << i;
  }
}

}  // namespace

TEST(AssemblerKeys, NodeAndReplayReadTheSameValuesOutward) {
  // GIVEN the same keys in the node's file and in the replay's JSON, with decimals that
  // have no double (0.03 and 0.3 lie above their nearest double)
  Problem scene;
  const pipeline::AssemblerConfig n = node_assembler(
      "base_node = 7\nmax_age_ms = 150\nmax_latency_ms = 0.3\nmax_speed_mps = 0.3\nmax_vertical_speed_mps = 0.5\n"
      "max_angular_rate_rps = 0.3\nattitude_bound_rad = 0.03\naltitude = local_up\naltitude_bound_m = 0.03\n"
      "range_bound_m = 0.3\n",
      scene);
  std::string err;
  const pipeline::AssemblerConfig r = replay_assembler(
      R"({"self_robot": 1, "base_node": 7, "max_age_ms": 150, "max_latency_ms": 0.3, "max_speed_mps": 0.3,
          "max_vertical_speed_mps": 0.5, "max_angular_rate_rps": 0.3,
          "robots": [{"id": 1, "uwb_node": 1, "attitude_bound_rad": 0.03, "altitude": "local_up",
                      "altitude_bound_m": 0.03, "range_bound_m": 0.3},
                     {"id": 2, "uwb_node": 2, "attitude_bound_rad": 0.03, "altitude": "local_up",
                      "altitude_bound_m": 0.03, "range_bound_m": 0.3}]})",
      scene, err);
  // THEN both configurations are the same, bounds rounded up past the decimal
  expect_same(n, r);
  EXPECT_GT(r.robots[0].altitude_bound_m, 0.03);
  EXPECT_GT(r.robots[1].range_bound_m, 0.3);
  EXPECT_GT(r.max_speed_mps, 0.3);
  EXPECT_GE(r.max_latency_us, 300u);  // 0.3 ms read up, then whole µs up: 301
}

TEST(AssemblerKeys, OneSetOfDefaults) {
  // GIVEN a node file and a JSON entry that give no assembler key
  Problem scene;
  const pipeline::AssemblerConfig n = node_assembler("", scene);
  std::string err;
  const pipeline::AssemblerConfig r =
      replay_assembler(R"({"self_robot": 1, "robots": [{"id": 1}, {"id": 2}]})", scene, err);
  // THEN both hold AssemblerConfig's and RobotSensorConfig's defaults
  expect_same(n, r);
  const pipeline::AssemblerConfig d;
  const pipeline::RobotSensorConfig rd;
  EXPECT_EQ(n.max_age_us, d.max_age_us);
  EXPECT_EQ(n.max_latency_us, d.max_latency_us);
  EXPECT_EQ(n.max_speed_mps, d.max_speed_mps);
  EXPECT_EQ(n.robots[0].range_bound_m, rd.range_bound_m);
  EXPECT_EQ(n.robots[1].altitude_kind, rd.altitude_kind);
}

TEST(AssemblerKeys, TheRobotKeysTheNodeGainedAndTopLevelRobotKeysInJson) {
  // GIVEN use_yaw, yaw_bound_rad and altitude_offset_m for the whole team: in the node's
  // file, and at the top level of the JSON (one robot overriding its yaw bound)
  Problem scene;
  const pipeline::AssemblerConfig n =
      node_assembler("use_yaw = 1\nyaw_bound_rad = 0.3\naltitude_offset_m = -0.1\ncamera_latency_ms = 2.5\n", scene);
  std::string err;
  const pipeline::AssemblerConfig r = replay_assembler(
      R"({"self_robot": 1, "use_yaw": true, "yaw_bound_rad": 0.3, "altitude_offset_m": -0.1, "camera_latency_ms": 2.5,
          "robots": [{"id": 1}, {"id": 2, "yaw_bound_rad": 0.5}]})",
      scene, err);
  // THEN both robots have them, read the same way; the override holds for robot 2 only
  EXPECT_TRUE(n.robots[1].use_yaw);
  EXPECT_GT(n.robots[0].yaw_bound_rad, 0.3);
  EXPECT_EQ(n.robots[0].altitude_offset_m, -0.1);
  EXPECT_EQ(n.camera_latency_us, 2500u);
  EXPECT_EQ(r.robots[1].yaw_bound_rad, 0.5);
  pipeline::AssemblerConfig r_same = r;
  r_same.robots[1].yaw_bound_rad = r.robots[0].yaw_bound_rad;
  expect_same(n, r_same);
}

TEST(AssemblerKeys, BadValuesNameTheKeyInBothFormats) {
  Problem scene;
  (void)node_assembler("", scene);
  node::NodeConfig c;
  std::string err;
  // A negative bound, in the node's file and in the JSON
  EXPECT_FALSE(node::parse_node_config(std::string(kNodeHead) + "range_bound_m = -0.1\n", "", c, err));
  EXPECT_EQ(err, "line 10: range_bound_m: must be >= 0");
  pipeline::AssemblerConfig a;
  std::uint64_t period = 0;
  EXPECT_FALSE(replay::parse_assembler_config(R"({"self_robot": 1, "robots": [{"id": 1, "range_bound_m": -0.1}]})",
                                              scene, a, period, err));
  EXPECT_EQ(err, "assembler.robots[].range_bound_m: must be >= 0");
  // Unknown keys, a team key in a robot entry, a value of the wrong type
  EXPECT_FALSE(replay::parse_assembler_config(R"({"self_robot": 1, "max_agee_ms": 3, "robots": [{"id": 1}]})", scene, a,
                                              period, err));
  EXPECT_EQ(err, "assembler.max_agee_ms: unknown key");
  EXPECT_FALSE(replay::parse_assembler_config(R"({"self_robot": 1, "robots": [{"id": 1, "max_age_ms": 3}]})", scene, a,
                                              period, err));
  EXPECT_EQ(err, "assembler.robots[].max_age_ms: a team key (give it at the top level)");
  EXPECT_FALSE(replay::parse_assembler_config(R"({"self_robot": 1, "max_age_ms": [3], "robots": [{"id": 1}]})", scene,
                                              a, period, err));
  EXPECT_EQ(err, "assembler.max_age_ms: expected a number, true/false or a name");
  EXPECT_FALSE(replay::parse_assembler_config(R"({"self_robot": 1, "max_age_ms": 1e12, "robots": [{"id": 1}]})", scene,
                                              a, period, err));
  EXPECT_EQ(err, "assembler.max_age_ms: at most 86400000 (a day)");
}

TEST(AssemblerKeys, TrackingKeysOnByDefaultReadUpAndChecked) {
  // GIVEN no tracking key, then all four in the node's file and in the JSON
  Problem scene;
  const pipeline::AssemblerConfig d = node_assembler("", scene);
  EXPECT_TRUE(d.track) << "tracking is on by default";
  const pipeline::AssemblerConfig n = node_assembler(
      "track = 0\ntrack_max_speed_h_mps = 0.3\ntrack_max_speed_v_mps = 0.5\ntrack_max_yaw_rate_dps = 35\n", scene);
  std::string err;
  const pipeline::AssemblerConfig r = replay_assembler(
      R"({"self_robot": 1, "track": false, "track_max_speed_h_mps": 0.3, "track_max_speed_v_mps": 0.5,
          "track_max_yaw_rate_dps": 35, "robots": [{"id": 1}, {"id": 2}]})",
      scene, err);
  // THEN both read them the same way, bounds up past the decimal
  for (const pipeline::AssemblerConfig* a : {&n, &r}) {
    EXPECT_FALSE(a->track);
    EXPECT_GT(a->track_max_speed_h_mps, 0.3);
    EXPECT_EQ(a->track_max_speed_v_mps, 0.5);
    EXPECT_EQ(a->track_max_yaw_rate_dps, 35.0);
  }
  EXPECT_EQ(n.track_max_speed_h_mps, r.track_max_speed_h_mps);
  // AND a bad value names its key
  node::NodeConfig c;
  EXPECT_FALSE(node::parse_node_config(std::string(kNodeHead) + "track_max_yaw_rate_dps = -1\n", "", c, err));
  EXPECT_EQ(err, "line 10: track_max_yaw_rate_dps: must be >= 0");
  EXPECT_FALSE(node::parse_node_config(std::string(kNodeHead) + "track = 2\n", "", c, err));
  EXPECT_EQ(err, "line 10: track: expected 0 or 1");
}

TEST(AssemblerKeys, SharedDomainKeysOnByDefaultAndChecked) {
  // GIVEN no key, then both in the node's file and in the replay's JSON
  Problem scene;
  const pipeline::AssemblerConfig d = node_assembler("", scene);
  EXPECT_TRUE(d.share_domain) << "shared domains are on by default";
  EXPECT_EQ(d.domain_max_age_us, 1'000'000u);
  const pipeline::AssemblerConfig n = node_assembler("coop_share_domain = 0\ncoop_domain_max_age_ms = 2500\n", scene);
  std::string err;
  const pipeline::AssemblerConfig r = replay_assembler(
      R"({"self_robot": 1, "coop_share_domain": false, "coop_domain_max_age_ms": 2500, "robots": [{"id": 1}]})", scene,
      err);
  // THEN both read them the same way
  for (const pipeline::AssemblerConfig* a : {&n, &r}) {
    EXPECT_FALSE(a->share_domain);
    EXPECT_EQ(a->domain_max_age_us, 2'500'000u);
  }
  // AND a bad value names its key
  node::NodeConfig c;
  EXPECT_FALSE(node::parse_node_config(std::string(kNodeHead) + "coop_share_domain = 2\n", "", c, err));
  EXPECT_EQ(err, "line 10: coop_share_domain: expected 0 or 1");
  EXPECT_FALSE(node::parse_node_config(std::string(kNodeHead) + "coop_domain_max_age_ms = 0\n", "", c, err));
  EXPECT_EQ(err, "line 10: coop_domain_max_age_ms: must be > 0");
}
