// SPDX-License-Identifier: Apache-2.0
// boundloc-node's image rate keys and the rate build_scene() gives the assembler.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "boundloc/node/frame_pipeline.hpp"
#include "boundloc/node/node.hpp"
#include "boundloc/pipeline/image_rate.hpp"
#include "boundloc/platform/camera/camera_files.hpp"

namespace boundloc::node {
namespace {

const std::string kDir = std::string(BOUNDLOC_TEST_DATA_DIR) + "/flight";

struct Loaded {
  NodeConfig cfg;
  camera::CameraModel cam;
  camera::LandmarkMap map;
};

/// The bundled flight's node.conf with extra lines appended.
std::unique_ptr<Loaded> load(const std::string& extra) {
  auto l = std::make_unique<Loaded>();
  std::string text, e;
  NodeConfig plain;
  EXPECT_TRUE(load_node_config(kDir + "/node.conf", plain, e)) << e;
  std::FILE* f = std::fopen((kDir + "/node.conf").c_str(), "rb");
  EXPECT_NE(f, nullptr);
  if (f != nullptr) {
    char buf[4096];
    std::size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
    std::fclose(f);
  }
  EXPECT_TRUE(parse_node_config(text + extra, kDir, l->cfg, e)) << e;
  EXPECT_TRUE(platform::camera::load_calibration(l->cfg.calibration, l->cam, e)) << e;
  EXPECT_TRUE(platform::camera::load_landmark_map(l->cfg.landmarks, l->map, e)) << e;
  return l;
}

double scene_rate(const Loaded& l) {
  auto scene = std::make_unique<Problem>();
  auto a = std::make_unique<pipeline::AssemblerConfig>();
  std::string e;
  EXPECT_TRUE(build_scene(l.cfg, l.cam, l.map, *scene, *a, e)) << e;
  return a->image_rate_px_per_s;
}

TEST(NodeImageRate, BundledFlightHasNoBoundSoPointsStayAtTheirFrameTime) {
  // 1 m/s over the bundled max_age_ms (300 ms) can bring a landmark at 0.3 m to the lens:
  // no finite pixel rate.
  const auto l = load("");
  EXPECT_EQ(l->cfg.min_landmark_depth_m, 0.3);
  EXPECT_FALSE(l->cfg.image_rate_set);
  const pipeline::ImageRateInput in = image_rate_inputs(l->cfg, l->cam);
  EXPECT_EQ(in.fx_px, l->cam.fx);
  EXPECT_EQ(in.x_max, l->cam.domain_half_width);
  EXPECT_GT(in.x_max, 1.0);  // 848 px at fx 427, +10 %
  EXPECT_GE(in.max_age_s, 0.3);
  EXPECT_LE(in.max_age_s, 0.3 * (1 + 1e-12));
  EXPECT_FALSE(pipeline::image_rate_bound(in).has_value());
  EXPECT_EQ(scene_rate(*l), 0.0);
}

TEST(NodeImageRate, DerivedFromTheCalibrationAndTheMotionBounds) {
  const auto l = load("min_landmark_depth_m = 2.0\n");
  const double rate = scene_rate(*l);
  const auto direct = pipeline::image_rate_bound(
      {l->cam.fx, l->cam.fy, l->cam.domain_half_width, l->cam.domain_half_width, 0.5, 1.0, 2.0, 0.3});
  ASSERT_TRUE(direct.has_value());
  EXPECT_GE(rate, direct->rate_px_per_s);
  EXPECT_LE(rate, direct->rate_px_per_s * (1 + 1e-9));
  // A camera 20 cm from the robot's origin moves faster: V + W |t| = 1.1 m/s.
  const auto arm = load("min_landmark_depth_m = 2.0\ncamera_translation = 0.12 0 0.16\n");
  const pipeline::ImageRateInput in = image_rate_inputs(arm->cfg, arm->cam);
  EXPECT_GE(in.speed_mps, 1.1);
  EXPECT_LE(in.speed_mps, 1.1 + 1e-12);
  EXPECT_GT(scene_rate(*arm), rate);
}

TEST(NodeImageRate, ExplicitRateOverridesAndKeysAreChecked) {
  const auto l = load("image_rate_px_s = 900\n");
  EXPECT_TRUE(l->cfg.image_rate_set);
  EXPECT_EQ(scene_rate(*l), 900.0);
  const auto zero = load("min_landmark_depth_m = 2.0\nimage_rate_px_s = 0\n");
  EXPECT_EQ(scene_rate(*zero), 0.0);
  NodeConfig c;
  std::string e;
  const std::string head = "boundloc-node 1\n";
  EXPECT_FALSE(parse_node_config(head + "min_landmark_depth_m = 0\n", "", c, e));
  EXPECT_EQ(e, "line 2: min_landmark_depth_m: must be > 0");
  EXPECT_FALSE(parse_node_config(head + "image_rate_px_s = -3\n", "", c, e));
  EXPECT_EQ(e, "line 2: image_rate_px_s: must be >= 0");
  EXPECT_FALSE(parse_node_config(head + "image_rate_px_s = fast\n", "", c, e));
  EXPECT_EQ(e, "line 2: image_rate_px_s: expected one number");
}

TEST(NodeImageRate, UncheckedCameraGivesNoBound) {
  auto l = load("min_landmark_depth_m = 2.0\n");
  l->cam.domain_half_width = 0.0;  // as the node's fallback camera when the calibration fails
  EXPECT_FALSE(pipeline::image_rate_bound(image_rate_inputs(l->cfg, l->cam)).has_value());
  EXPECT_EQ(scene_rate(*l), 0.0);
}

TEST(NodeCameraLatency, KeyDefaultsToZeroAndIsChecked) {
  const auto l = load("");
  EXPECT_EQ(l->cfg.assembler.camera_latency_us, 0u);  // the bundled flight: frame times are exposures
  auto scene = std::make_unique<Problem>();
  auto a = std::make_unique<pipeline::AssemblerConfig>();
  std::string e;
  ASSERT_TRUE(build_scene(l->cfg, l->cam, l->map, *scene, *a, e)) << e;
  EXPECT_EQ(a->camera_latency_us, 0u);
  const auto live = load("camera_latency_ms = 33.3334\n");
  ASSERT_TRUE(build_scene(live->cfg, live->cam, live->map, *scene, *a, e)) << e;
  EXPECT_EQ(a->camera_latency_us, 33'334u);  // rounded up: a bound
  NodeConfig c;
  EXPECT_FALSE(parse_node_config("boundloc-node 1\ncamera_latency_ms = -1\n", "", c, e));
  EXPECT_EQ(e, "line 2: camera_latency_ms: must be >= 0");
}

/// Width of robot 1's roll interval after one FramePipeline epoch at t_f (attitude received
/// at t_f), with a (blank) frame or without.
double roll_width(const std::string& extra, bool with_frame) {
  const auto l = load(extra);
  auto scene = std::make_unique<Problem>();
  auto acfg = std::make_unique<pipeline::AssemblerConfig>();
  std::string e;
  EXPECT_TRUE(build_scene(l->cfg, l->cam, l->map, *scene, *acfg, e)) << e;
  auto a = std::make_unique<pipeline::EpochAssembler>(*acfg, *scene);
  FramePipeline pipe(*a, l->cam, l->map);
  EXPECT_TRUE(pipe.init(l->cfg.pixel_bound_px, l->cfg.refine_edges, e)) << e;
  const std::uint64_t t_f = 5'000'000;
  hal::AttitudeSample s;
  s.t_sample_us = s.t_rx_us = t_f;
  a->on_attitude(s);
  const cv::Mat blank(static_cast<int>(l->cam.height), static_cast<int>(l->cam.width), CV_8UC1, cv::Scalar(128));
  hal::ManualClock clock;
  EpochReport rep;
  pipe.epoch(t_f, with_frame ? &blank : nullptr, clock, 0, rep);
  EXPECT_EQ(rep.have_image, with_frame);
  EXPECT_NE(rep.problem, nullptr);
  return rep.problem != nullptr ? rep.problem->robots[0].prior[pose::kRoll].diam() : 0.0;
}

TEST(NodeCameraLatency, FrameEpochsAreAgedOverTheExposureWindowOthersAreExact) {
  // max_latency_ms 30, max_angular_rate_rps 0.5 and attitude_bound_rad 0.01 in the bundled
  // config: roll moves at most 0.5 / cos(pitch) over the level pitch interval widened for the age.
  auto drift = [](double age_s) { return 0.5 * age_s / std::cos(0.01 + 0.5 * age_s); };
  const double w_lat = 2 * drift(0.030);
  // GIVEN camera_latency_ms = 80: a frame's epoch is anywhere in [t_f - 80 ms, t_f]
  const double frame = roll_width("camera_latency_ms = 80\n", true);
  const double none = roll_width("camera_latency_ms = 80\n", false);
  // THEN the attitude received at t_f is widened for 80 ms at the frame's epoch, for the
  // 30 ms transport window at an exact epoch without a frame
  EXPECT_NEAR(frame - none, 2 * drift(0.080) - w_lat, 1e-9);
  // and with 0 (the bundled flight) both are as before: the 30 ms window only
  EXPECT_NEAR(roll_width("", true), none, 1e-12);
  EXPECT_NEAR(roll_width("", false), none, 1e-12);
}

TEST(NodeImageRate, LeverArmUsesTheInverseOfANearOrthonormalRotation) {
  // The optical centre is -Rc^-1 t; with rows scaled by 1 - 3e-7 (validate() accepts
  // that) it is 3e-7 farther out than |t|, and moves that much faster.
  const auto l = load("");
  NodeConfig c = l->cfg;
  c.camera_rotation = {0, -1, 0, 0, 0, -1, 1, 0, 0};
  for (double& v : c.camera_rotation) v *= 1.0 - 3e-7;
  c.camera_translation = {0.1, 0.0, 0.0};
  c.assembler.max_speed_mps = 0.0;
  c.assembler.max_angular_rate_rps = 1.0;
  EXPECT_GE(image_rate_inputs(c, l->cam).speed_mps, 0.1 / (1.0 - 3e-7));
}

}  // namespace
}  // namespace boundloc::node
