// SPDX-License-Identifier: Apache-2.0
// The MILUV arena: YAML reader, scenario map, and the lens model against OpenCV's.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <opencv2/calib3d.hpp>

#include "boundloc/camera/landmark_map.hpp"
#include "boundloc/platform/camera/camera_files.hpp"
#include "boundloc/sim/arena.hpp"

namespace bc = boundloc::camera;
namespace bs = boundloc::sim;
namespace pc = boundloc::platform::camera;

TEST(Arena, ReadsMiluvConfig) {
  bs::ArenaConfig a;
  std::string err;
  ASSERT_TRUE(bs::load_miluv_arena(BOUNDLOC_SHARED_DIR "/data/miluv-config", a, err)) << err;
  EXPECT_EQ(a.tag_constellations.size(), 4u);
  for (const auto& [name, tags] : a.tag_constellations) EXPECT_EQ(tags.size(), 48u) << name;
  EXPECT_EQ(a.anchor_constellations.size(), 5u);
  for (const auto& [name, anchors] : a.anchor_constellations) EXPECT_EQ(anchors.size(), 6u) << name;
  ASSERT_EQ(a.uwb_tag_arms.size(), 3u);
  EXPECT_DOUBLE_EQ(a.uwb_tag_arms.at("ifo002").at(21)[1], 0.16972);
  EXPECT_DOUBLE_EQ(a.tag_constellations.at("0b").at(47)[0], 3.3580661621093753);
  EXPECT_DOUBLE_EQ(a.anchor_constellations.at("2b").at(5)[2], 1.236715087890625);
  EXPECT_DOUBLE_EQ(a.camera.fx, 426.8825036040236);
  EXPECT_DOUBLE_EQ(a.camera.dist[3], 0.00016572677706572472);
  EXPECT_EQ(a.camera.width, 848u);
  EXPECT_GT(a.camera.domain_half_width, 0.9);
  EXPECT_FALSE(bs::load_miluv_arena("/nonexistent", a, err));
  EXPECT_NE(err.find("apriltags_apriltags.yaml"), std::string::npos) << err;
}

TEST(Arena, LandmarkMapRoundTrip) {
  bs::ArenaConfig a;
  std::string err;
  ASSERT_TRUE(bs::load_miluv_arena(BOUNDLOC_SHARED_DIR "/data/miluv-config", a, err)) << err;
  static bc::LandmarkMap m, back;
  for (const auto& [name, tags] : a.tag_constellations) {
    ASSERT_TRUE(bs::arena_landmark_map(a, name, 0.16, 0.005, 0.02, m, err)) << err;
    ASSERT_EQ(m.tags().size(), 48u);
    bc::MapParseError pe;
    ASSERT_TRUE(bc::parse_landmark_map(bs::format_landmark_map(m), back, pe))
        << bc::map_error_text(pe.error) << pe.line;
    ASSERT_EQ(back.tags().size(), 48u);
    for (const bc::TagSurvey& t : m.tags()) {
      const bc::TagSurvey* u = back.find(t.id);
      ASSERT_NE(u, nullptr);
      EXPECT_EQ(u->p_w, t.p_w);
      for (std::size_t i = 0; i < 3; ++i)
        for (std::size_t j = 0; j < 3; ++j) EXPECT_NEAR(u->R_w_tag[i][j], t.R_w_tag[i][j], 1e-15);
    }
  }
  // Floor tags face up, wall tags face the arena axis.
  ASSERT_TRUE(bs::arena_landmark_map(a, "0", 0.16, 0, 0, m, err));
  EXPECT_NEAR(m.find(14)->R_w_tag[2][2], -1.0, 1e-12);  // z_T = -facing = down
  const auto& t5 = *m.find(5);                          // wall at x = +3.2
  EXPECT_GT(t5.R_w_tag[0][2], 0.9);                     // z_T points into the wall (+x)
  EXPECT_NEAR(t5.R_w_tag[2][1], -1.0, 1e-12);           // y_T = down
  EXPECT_FALSE(bs::arena_landmark_map(a, "9", 0.16, 0, 0, m, err));
  // The shipped test map is this constellation.
  static bc::LandmarkMap shipped;
  ASSERT_TRUE(pc::load_landmark_map(BOUNDLOC_TEST_DATA_DIR "/camera/miluv_landmarks.txt", shipped, err)) << err;
  ASSERT_TRUE(bs::arena_landmark_map(a, "0", 0.16, 0.005, 0.02, m, err));
  for (const bc::TagSurvey& t : m.tags()) EXPECT_EQ(shipped.find(t.id)->p_w, t.p_w);
}

TEST(Arena, YamlSubset) {
  bs::YamlNode n;
  std::string err;
  ASSERT_TRUE(bs::parse_yaml(
      "a:\n  'b': \"[1, 2]\"  # c\n  c: x\nd:\n  - [1, 2]\n  - [3]\ne: 'quoted # not a comment'\n", n, err))
      << err;
  EXPECT_EQ(n.map.at("a").map.at("b").scalar, "[1, 2]");
  EXPECT_EQ(n.map.at("d").map.at("1").scalar, "[3]");
  EXPECT_EQ(n.map.at("e").scalar, "quoted # not a comment");
  EXPECT_FALSE(bs::parse_yaml("a:\n\tb: 1\n", n, err));
  EXPECT_NE(err.find("tab"), std::string::npos);
  EXPECT_FALSE(bs::parse_yaml("a: 1\n   b: 2\n", n, err));
  EXPECT_FALSE(bs::parse_yaml("a: 1\na: 2\n", n, err));
  EXPECT_NE(err.find("duplicate"), std::string::npos);
  EXPECT_FALSE(bs::parse_yaml("just text\n", n, err));
  EXPECT_FALSE(bs::parse_yaml("a: 'open\n", n, err));
  std::vector<double> v;
  EXPECT_TRUE(bs::parse_number_list("'[1.5, -2e-3, 3]'", v));
  EXPECT_EQ(v.size(), 3u);
  EXPECT_FALSE(bs::parse_number_list("[1, x]", v));
  EXPECT_FALSE(bs::parse_number_list("[1, nan]", v));
  EXPECT_FALSE(bs::parse_number_list("1, 2", v));
}

// The lens model is OpenCV's: projectPoints agrees to 1e-9 px on random points.
TEST(Arena, LensModelMatchesOpenCv) {
  bc::CameraModel c;
  c.fx = 460;
  c.fy = 458;
  c.cx = 322.5;
  c.cy = 238.2;
  c.dist = {-0.28, 0.07, 0.0012, -0.0009, 0.01};
  c.width = 640;
  c.height = 480;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(-0.6, 0.6);
  std::vector<cv::Point3d> X;
  for (int i = 0; i < 2000; ++i) X.emplace_back(U(rng), 0.8 * U(rng), 1.0);
  std::vector<cv::Point2d> uv;
  const cv::Mat K = (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  const cv::Mat D = (cv::Mat_<double>(1, 5) << c.dist[0], c.dist[1], c.dist[2], c.dist[3], c.dist[4]);
  cv::projectPoints(X, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, uv);
  for (std::size_t i = 0; i < X.size(); ++i) {
    double u = 0, v = 0;
    ASSERT_TRUE(c.project_distorted({X[i].x, X[i].y, X[i].z}, u, v));
    EXPECT_NEAR(u, uv[i].x, 1e-9);
    EXPECT_NEAR(v, uv[i].y, 1e-9);
  }
}
