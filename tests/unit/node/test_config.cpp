// SPDX-License-Identifier: Apache-2.0
// Node configuration: decimals read outward (formats/problem-v1.md, decimals) and the
// base box computed in interval arithmetic.
#include <gtest/gtest.h>

#include <string>

#include "boundloc/node/node.hpp"
#include "boundloc/platform/node/node.hpp"
#include "boundloc/platform/posix_clock.hpp"

using namespace boundloc;
namespace rnd = boundloc::rnd;

namespace {

std::string config(const std::string& extra) {
  return "boundloc-node 1\nrobot_id = 1\nuwb_port = /dev/null\nautopilot_port = /dev/null\n"
         "calibration = c.yaml\nlandmarks = m.txt\n" +
         extra;
}

}  // namespace

TEST(NodeConfig, PriorBoundsAreReadOutward) {
  // GIVEN a prior whose bounds are decimals without a double (0.1 is above 1/10, 0.3 below 3/10)
  node::NodeConfig c;
  std::string err;
  ASSERT_TRUE(node::parse_node_config(
      config("base_position = 0 0 0\nprior = 0.1 0.3 0.1 0.1 -0.3 0.5 0 0 0 0 -0.1 0.1\n"), "", c, err))
      << err;
  // THEN each lower bound is rounded down and each upper bound up; 0.5 and 0 stay
  EXPECT_EQ(c.prior[0], rnd::next_down(0.1));
  EXPECT_EQ(c.prior[1], rnd::next_up(0.3));
  EXPECT_EQ(c.prior[2], rnd::next_down(0.1));  // [0.1, 0.1]: the one-ulp interval around 1/10
  EXPECT_EQ(c.prior[3], 0.1);
  EXPECT_EQ(c.prior[4], -rnd::next_up(0.3));
  EXPECT_EQ(c.prior[5], 0.5);
  EXPECT_EQ(c.prior[6], 0.0);
  EXPECT_EQ(c.prior[10], -0.1);
  EXPECT_EQ(c.prior[11], 0.1);
}

TEST(NodeConfig, BaseBoxAndBoundsAreOutward) {
  // GIVEN the base at (0.1, 0.3, 0.5) with a zero survey bound, and bounds that are decimals
  node::NodeConfig c;
  std::string err;
  ASSERT_TRUE(node::parse_node_config(config("base_position = 0.1 0.3 0.5\nbase_bound_m = 0\n"
                                             "prior = -1 1 -1 1 0 1 0 0 0 0 -1 1\nrange_bound_m = 0.3\n"
                                             "attitude_bound_rad = 0.3\nmin_landmark_depth_m = 0.1\n"),
                                      "", c, err))
      << err;
  // THEN the base box holds the real base position: one ulp where the decimal has no double
  EXPECT_EQ(c.base_position_box[0].lb(), rnd::next_down(0.1));
  EXPECT_EQ(c.base_position_box[0].ub(), 0.1);
  EXPECT_EQ(c.base_position_box[1].lb(), 0.3);
  EXPECT_EQ(c.base_position_box[1].ub(), rnd::next_up(0.3));
  EXPECT_EQ(c.base_position_box[2].lb(), 0.5);
  EXPECT_EQ(c.base_position_box[2].ub(), 0.5);
  // and bounds are rounded to their safe side: upper bounds up, the minimum depth down
  EXPECT_EQ(c.sensors.range_bound_m, rnd::next_up(0.3));
  EXPECT_EQ(c.sensors.attitude_bound_rad, rnd::next_up(0.3));
  EXPECT_EQ(c.min_landmark_depth_m, rnd::next_down(0.1));
  // WHEN the scene is built, the base box is base +- bound in interval arithmetic
  const camera::CameraModel cam = node::fallback_camera();  // VGA pinhole, 500 px
  static camera::LandmarkMap map;
  Problem scene;
  pipeline::AssemblerConfig a;
  c.base_bound_m = 0.1;
  ASSERT_TRUE(node::build_scene(c, cam, map, scene, a, err)) << err;
  // 0.1 - 0.1 and 0.5 + 0.1 are not doubles either way: the box is rounded outward
  EXPECT_LE(scene.base_p_w[0].lb(), rnd::next_down(0.1) - 0.1);
  EXPECT_GE(scene.base_p_w[0].ub(), 0.2);
  EXPECT_LT(scene.base_p_w[2].lb(), 0.4);
  EXPECT_GT(scene.base_p_w[2].ub(), 0.5 + 0.1);
}

TEST(NodeConfig, NumbersThatAreNotDecimalsAreRefused) {
  for (const char* bad : {"range_bound_m = 1e999\n", "range_bound_m = inf\n", "range_bound_m = 0x10\n",
                          "range_bound_m = nan\n", "range_bound_m = 1.5.5\n", "range_bound_m = \xff\n"}) {
    node::NodeConfig c;
    std::string err;
    EXPECT_FALSE(node::parse_node_config(config(std::string("base_position = 0 0 0\n") + bad), "", c, err)) << bad;
    EXPECT_NE(err.find("range_bound_m"), std::string::npos) << err;
  }
}

TEST(NodeConfig, CoopClockDriftBoundReachesTheAssembler) {
  const camera::CameraModel cam = node::fallback_camera();
  static camera::LandmarkMap map;
  const std::string base = "base_position = 0 0 0\nprior = -1 1 -1 1 0 1 0 0 0 0 -1 1\ncoop_port = /dev/null 115200\n";
  // GIVEN no key THEN the default bound (two +-50 ppm crystals) is used
  node::NodeConfig c;
  std::string err;
  Problem scene;
  pipeline::AssemblerConfig a;
  ASSERT_TRUE(node::parse_node_config(config(base), "", c, err)) << err;
  ASSERT_TRUE(node::build_scene(c, cam, map, scene, a, err)) << err;
  EXPECT_EQ(a.clock_drift_ppm, 100.0);
  // GIVEN 20.5 ppm THEN the assembler gets it, rounded up
  ASSERT_TRUE(node::parse_node_config(config(base + "coop_clock_drift_ppm = 20.5\n"), "", c, err)) << err;
  ASSERT_TRUE(node::build_scene(c, cam, map, scene, a, err)) << err;
  EXPECT_EQ(a.clock_drift_ppm, 20.5);
  ASSERT_TRUE(node::parse_node_config(config(base + "coop_clock_drift_ppm = 0.3\n"), "", c, err)) << err;
  EXPECT_EQ(c.assembler.clock_drift_ppm, rnd::next_up(0.3));  // 0.3 is below 3/10
  // GIVEN a negative, non-decimal or absurd bound THEN the line is refused, naming the key
  for (const char* bad : {"-1", "nan", "200000", "x"}) {
    node::NodeConfig d;
    EXPECT_FALSE(node::parse_node_config(config(base + "coop_clock_drift_ppm = " + bad + "\n"), "", d, err)) << bad;
    EXPECT_NE(err.find("coop_clock_drift_ppm"), std::string::npos) << err;
  }
}

TEST(NodeConfig, RegionsOfInterestAndDetectorThreads) {
  node::NodeConfig c;
  std::string err;
  ASSERT_TRUE(node::parse_node_config(config("base_position = 0 0 0\nprior = 0 1 0 1 0 1 0 0 0 0 -1 1\n"), "", c, err))
      << err;
  EXPECT_TRUE(c.roi_enabled);
  EXPECT_EQ(c.roi_full_frame_every, 10);
  EXPECT_EQ(c.detector_threads, 1);
  ASSERT_TRUE(node::parse_node_config(config("base_position = 0 0 0\nprior = 0 1 0 1 0 1 0 0 0 0 -1 1\nroi_enabled = "
                                             "0\nroi_full_frame_every = 3\ndetector_threads = 2\n"),
                                      "", c, err))
      << err;
  EXPECT_FALSE(c.roi_enabled);
  EXPECT_EQ(c.roi_full_frame_every, 3);
  EXPECT_EQ(c.detector_threads, 2);
  for (const char* bad : {"roi_enabled = 2\n", "roi_full_frame_every = -1\n", "roi_full_frame_every = 1.5\n",
                          "detector_threads = 0\n", "detector_threads = 9\n"}) {
    node::NodeConfig d;
    EXPECT_FALSE(node::parse_node_config(
        config(std::string("base_position = 0 0 0\nprior = 0 1 0 1 0 1 0 0 0 0 -1 1\n") + bad), "", d, err))
        << bad;
    const std::string key(bad, std::string(bad).find(' '));
    EXPECT_NE(err.find(key), std::string::npos) << err;
  }
}

TEST(NodeConfig, SigningKeysAlertLimitsAndAutopilotOutput) {
  const std::string base = "base_position = 0 0 0\nprior = 0 1 0 1 0 1 0 0 0 0 0 0\n";
  const std::string hex = "000102030405060708090a0b0c0d0e0f101112131415161718191A1B1C1D1E1F";
  node::NodeConfig c;
  std::string err;
  // GIVEN keys as hex, in a file, link ids, limits and the output choice
  const std::string path = ::testing::TempDir() + "/team.key";
  std::FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fprintf(f, "  %s\n", hex.c_str());
  std::fclose(f);
  ASSERT_TRUE(
      node::parse_node_config(config(base + "coop_key = " + hex + "\ncoop_require_signed = 0\ncoop_link_id = 9\n" +
                                     "mavlink_key_file = " + path + "\nmavlink_link_id = 4\n" +
                                     "horizontal_alert_limit_m = 0.1\nvertical_alert_limit_m = 1\n"
                                     "yaw_alert_limit_rad = 0.2\nautopilot_out = odometry\n"),
                              "", c, err))
      << err;
  // THEN they are set; a limit is read down (it is compared against a bound)
  EXPECT_TRUE(c.coop_key_set && c.mavlink_key_set);
  EXPECT_EQ(c.coop_key[0], 0x00);
  EXPECT_EQ(c.coop_key[31], 0x1F);
  EXPECT_EQ(c.mavlink_key, c.coop_key);
  EXPECT_FALSE(c.coop_require_signed);
  EXPECT_TRUE(c.mavlink_require_signed);
  EXPECT_EQ(c.coop_link_id, 9);
  EXPECT_EQ(c.mavlink_link_id, 4);
  EXPECT_EQ(c.alert_limits.horizontal_m, rnd::next_down(0.1));  // 0.1 is above 1/10
  EXPECT_EQ(c.alert_limits.vertical_m, 1.0);
  EXPECT_FALSE(c.send_vision_position);
  EXPECT_TRUE(c.send_odometry);
  // AND bad values name the key
  EXPECT_FALSE(node::parse_node_config(config(base + "coop_key = 0011\n"), "", c, err));
  EXPECT_NE(err.find("coop_key: expected 64 hex digits"), std::string::npos) << err;
  EXPECT_FALSE(node::parse_node_config(config(base + "mavlink_key = " + hex.substr(0, 62) + "zz\n"), "", c, err));
  EXPECT_NE(err.find("mavlink_key:"), std::string::npos) << err;
  EXPECT_FALSE(node::parse_node_config(config(base + "coop_key_file = /nonexistent/k\n"), "", c, err));
  EXPECT_NE(err.find("coop_key_file: /nonexistent/k: cannot read"), std::string::npos) << err;
  EXPECT_FALSE(node::parse_node_config(config(base + "coop_link_id = 256\n"), "", c, err));
  EXPECT_NE(err.find("coop_link_id"), std::string::npos) << err;
  EXPECT_FALSE(node::parse_node_config(config(base + "vertical_alert_limit_m = 0\n"), "", c, err));
  EXPECT_NE(err.find("vertical_alert_limit_m: must be > 0"), std::string::npos) << err;
  EXPECT_FALSE(node::parse_node_config(config(base + "autopilot_out = all\n"), "", c, err));
  EXPECT_NE(err.find("autopilot_out"), std::string::npos) << err;
  // AND without keys nothing is signed
  ASSERT_TRUE(node::parse_node_config(config(base), "", c, err)) << err;
  EXPECT_FALSE(c.coop_key_set || c.mavlink_key_set);
  EXPECT_TRUE(c.send_vision_position && c.send_odometry);
}

TEST(NodeConfig, MaxOutliersReachesTheSolver) {
  const std::string base = "base_position = 0 0 0\nprior = 0 1 0 1 0 1 0 0 0 0 -1 1\n";
  node::NodeConfig c;
  std::string err;
  ASSERT_TRUE(node::parse_node_config(config(base), "", c, err)) << err;
  EXPECT_EQ(c.max_outliers, 0u);  // default: every bound holds
  ASSERT_TRUE(node::parse_node_config(config(base + "max_outliers = 2\n"), "", c, err)) << err;
  EXPECT_EQ(c.max_outliers, 2u);
  const camera::CameraModel cam = node::fallback_camera();
  Problem scene;
  pipeline::AssemblerConfig acfg;
  ASSERT_TRUE(node::build_scene(c, cam, camera::LandmarkMap{}, scene, acfg, err)) << err;
  EXPECT_EQ(scene.solver.max_outliers, 2u);
  for (const char* bad : {"max_outliers = -1\n", "max_outliers = 1.5\n", "max_outliers = 65\n", "max_outliers = x\n"}) {
    node::NodeConfig d;
    EXPECT_FALSE(node::parse_node_config(config(base + bad), "", d, err)) << bad;
    EXPECT_NE(err.find("max_outliers"), std::string::npos) << err;
  }
}

TEST(NodeConfig, ClockOffsetIsAReplaySettingOfTheNodesClock) {
  const std::string base = "base_position = 0 0 0\nprior = 0 1 0 1 0 1 0 0 0 0 -1 1\n";
  node::NodeConfig c;
  std::string err;
  ASSERT_TRUE(node::parse_node_config(config(base), "", c, err)) << err;
  EXPECT_EQ(c.clock_offset_us, 0);  // default: CLOCK_MONOTONIC itself
  ASSERT_TRUE(node::parse_node_config(config(base + "clock_offset_ms = 400\n"), "", c, err)) << err;
  EXPECT_EQ(c.clock_offset_us, 400'000);
  ASSERT_TRUE(node::parse_node_config(config(base + "clock_offset_ms = -12.5\n"), "", c, err)) << err;
  EXPECT_EQ(c.clock_offset_us, -12'500);
  // THEN the node's clock reads CLOCK_MONOTONIC + the offset
  const platform::PosixClock mono, ahead(400'000);
  const std::uint64_t a = mono.now_us(), b = ahead.now_us(), d = mono.now_us();
  EXPECT_GE(b, a + 400'000);
  EXPECT_LE(b, d + 400'000);
  for (const char* bad : {"clock_offset_ms = x\n", "clock_offset_ms = 1e12\n", "clock_offset_ms = 1 2\n"}) {
    node::NodeConfig e;
    EXPECT_FALSE(node::parse_node_config(config(base + bad), "", e, err)) << bad;
    EXPECT_NE(err.find("clock_offset_ms"), std::string::npos) << err;
  }
}
