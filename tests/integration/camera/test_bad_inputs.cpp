// SPDX-License-Identifier: Apache-2.0
// Bad inputs give clear errors, never a crash: detector settings, images, calibration, landmark maps, unknown ids.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "boundloc/platform/camera/camera_files.hpp"
#include "boundloc/platform/camera/landmark_observer.hpp"
#include "boundloc/sim/arena.hpp"
#include "boundloc/sim/frame_renderer.hpp"

namespace bc = boundloc::camera;
namespace bs = boundloc::sim;
namespace pc = boundloc::platform::camera;

namespace {

std::string temp_dir() {
  static std::string dir;
  if (dir.empty()) {
    char tmpl[] = "/tmp/boundloc_cam_XXXXXX";
    dir = ::mkdtemp(tmpl);
  }
  return dir;
}

std::string write_file(const std::string& name, const std::string& text) {
  const std::string p = temp_dir() + "/" + name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST(BadInputs, DetectorSettingsRefused) {
  std::string err;
  pc::DetectorConfig c;
  c.quad_decimate = 2.0f;
  EXPECT_FALSE(pc::TagDetector::create(c, err));
  EXPECT_TRUE(contains(err, "quad_decimate")) << err;
  c = {};
  c.quad_sigma = 0.8f;
  EXPECT_FALSE(pc::TagDetector::create(c, err));
  EXPECT_TRUE(contains(err, "quad_sigma")) << err;
  c = {};
  c.max_hamming = 3;
  EXPECT_FALSE(pc::TagDetector::create(c, err));
  c = {};
  c.nthreads = 0;
  EXPECT_FALSE(pc::TagDetector::create(c, err));
  c = {};
  c.pixel_bound_px = 1.0;  // below the floor without refinement
  EXPECT_TRUE(c.validate().empty());
  EXPECT_TRUE(contains(c.validate_bound(), "pixel_bound_px")) << c.validate_bound();
  c.refine_edges = true;
  EXPECT_TRUE(c.validate_bound().empty()) << c.validate_bound();
  c.min_side_px = 12;
  EXPECT_TRUE(contains(c.validate_bound(), "min_side_px"));
}

TEST(BadInputs, DetectorImages) {
  std::string err;
  auto det = pc::TagDetector::create({}, err);
  ASSERT_TRUE(det) << err;
  std::vector<pc::TagDetection> d;
  EXPECT_FALSE(det->detect(cv::Mat(), d, err));
  EXPECT_TRUE(contains(err, "empty")) << err;
  EXPECT_FALSE(det->detect(cv::Mat(100, 100, CV_8UC3, cv::Scalar(0)), d, err));
  EXPECT_TRUE(contains(err, "CV_8UC1")) << err;
  EXPECT_FALSE(det->detect(cv::Mat(100, 100, CV_16UC1, cv::Scalar(0)), d, err));
  EXPECT_FALSE(det->detect(cv::Mat(8, 8, CV_8UC1, cv::Scalar(0)), d, err));
  EXPECT_TRUE(det->detect(cv::Mat(64, 64, CV_8UC1, cv::Scalar(0)), d, err));
  EXPECT_TRUE(d.empty());
  // Random noise: no crash, and (with exact decoding only) no tags.
  cv::Mat noise(480, 640, CV_8UC1);
  cv::randu(noise, 0, 256);
  EXPECT_TRUE(det->detect(noise, d, err));
  EXPECT_TRUE(d.empty());
}

TEST(BadInputs, ObserverImagesAndUnknownIds) {
  bs::ArenaConfig arena;
  std::string err;
  ASSERT_TRUE(bs::load_miluv_arena(BOUNDLOC_SHARED_DIR "/data/miluv-config", arena, err)) << err;
  static bc::LandmarkMap map;
  ASSERT_TRUE(bs::arena_landmark_map(arena, "0", 0.16, 0.0, 0.0, map, err)) << err;
  auto det = pc::TagDetector::create({}, err);
  ASSERT_TRUE(det) << err;
  pc::LandmarkObserver obs(*det, arena.camera, map);
  std::vector<bc::ImagePoint> pts;
  pc::ObserveStats st;
  EXPECT_FALSE(obs.observe(cv::Mat(), {}, pts, st, err));
  EXPECT_FALSE(obs.observe(cv::Mat(480, 640, CV_8UC1), {}, pts, st, err));
  EXPECT_TRUE(contains(err, "calibration is 848x480")) << err;
  EXPECT_FALSE(obs.observe(cv::Mat(480, 848, CV_32FC1), {}, pts, st, err));
  // A rendered tag whose id (100) is not in the map: counted, no points; tag 5 next to it is used.
  bs::FrameRenderer r(arena.camera, bc::TagFamily::Tag36h11);
  ASSERT_TRUE(r.ok());
  std::array<bc::TagSurvey, 2> tags;
  tags[0].id = 100;
  tags[1] = *map.find(5);
  tags[0].size_m = tags[1].size_m;
  tags[0].R_w_tag = tags[1].R_w_tag;
  const bs::Vec3 f{-tags[1].R_w_tag[0][2], -tags[1].R_w_tag[1][2], -tags[1].R_w_tag[2][2]};
  const bs::Vec3 x{tags[1].R_w_tag[0][0], tags[1].R_w_tag[1][0], tags[1].R_w_tag[2][0]};
  for (std::size_t i = 0; i < 3; ++i) tags[0].p_w[i] = tags[1].p_w[i] + 0.3 * x[i];
  const bs::Vec3 target{tags[1].p_w[0] + 0.15 * x[0], tags[1].p_w[1] + 0.15 * x[1], tags[1].p_w[2] + 0.15 * x[2]};
  const bs::Vec3 eye{target[0] + 1.5 * f[0], target[1] + 1.5 * f[1], target[2] + 1.5 * f[2]};
  cv::Mat img;
  std::vector<bs::TagTruth> truth;
  r.render(bs::look_at(eye, target, {0, 0, 1}), tags, bs::RenderSettings{}, img, truth);
  std::vector<pc::TagDetection> raw;
  ASSERT_TRUE(obs.observe(img, {}, pts, st, err, &raw)) << err;
  EXPECT_EQ(st.detected, 2u);
  EXPECT_EQ(st.unknown_id, 1u);
  EXPECT_EQ(st.used, 1u);
  ASSERT_EQ(pts.size(), 5u);
  for (const auto& p : pts) EXPECT_EQ(bc::tag_of_landmark(p.landmark_id), 5u);
  // Only two landmarks wanted.
  const std::array<std::int32_t, 2> wanted{bc::landmark_id(5, 1), bc::landmark_id(5, bc::kCentre)};
  ASSERT_TRUE(obs.observe(img, wanted, pts, st, err)) << err;
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_EQ(pts[0].landmark_id, wanted[0]);
  EXPECT_EQ(pts[1].landmark_id, wanted[1]);
  // Landmarks of a tag that is not in view: nothing, no error.
  const std::array<std::int32_t, 1> absent{bc::landmark_id(7, 0)};
  ASSERT_TRUE(obs.observe(img, absent, pts, st, err)) << err;
  EXPECT_TRUE(pts.empty());
  EXPECT_EQ(st.not_wanted, 1u);
  // A detector with unvalidated bound settings is refused by the observer.
  pc::DetectorConfig loose;
  loose.pixel_bound_px = 0.5;
  auto det2 = pc::TagDetector::create(loose, err);
  ASSERT_TRUE(det2) << err;
  pc::LandmarkObserver obs2(*det2, arena.camera, map);
  EXPECT_FALSE(obs2.observe(img, {}, pts, st, err));
  EXPECT_TRUE(contains(err, "not valid for bounded observations")) << err;
}

TEST(BadInputs, CalibrationFiles) {
  bc::CameraModel cam;
  std::string err;
  EXPECT_FALSE(pc::load_calibration(temp_dir() + "/nope.yaml", cam, err));
  EXPECT_TRUE(contains(err, "no such file")) << err;
  EXPECT_FALSE(pc::load_calibration(temp_dir(), cam, err));
  EXPECT_TRUE(contains(err, "not a regular file")) << err;
  EXPECT_FALSE(pc::load_calibration(write_file("garbage.yaml", "%YAML:1.0\n---\ncamera_matrix: [[[\n: :\n"), cam, err));
  EXPECT_TRUE(contains(err, "garbage.yaml")) << err;
  EXPECT_FALSE(pc::load_calibration(write_file("binary.yaml", std::string("\x01\x02\xff\xfe\x00zz", 7)), cam, err));
  EXPECT_FALSE(err.empty());
  EXPECT_FALSE(pc::load_calibration(write_file("nomatrix.yaml", "%YAML:1.0\nimage_width: 640\n"), cam, err));
  EXPECT_TRUE(contains(err, "camera_matrix")) << err;
  const std::string K =
      "camera_matrix: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n"
      "  data: [500., 0., 320., 0., 500., 240., 0., 0., 1.]\n";
  const std::string size = "image_width: 640\nimage_height: 480\n";
  auto D = [](const std::string& data, int n) {
    return "distortion_coefficients: !!opencv-matrix\n  rows: 1\n  cols: " + std::to_string(n) +
           "\n  dt: d\n  data: [" + data + "]\n";
  };
  EXPECT_TRUE(pc::load_calibration(write_file("good.yaml", "%YAML:1.0\n" + size + K + D("-0.2, 0.05, 0., 0., 0.", 5)),
                                   cam, err))
      << err;
  EXPECT_DOUBLE_EQ(cam.dist[0], -0.2);
  EXPECT_EQ(cam.width, 640u);
  EXPECT_FALSE(pc::load_calibration(write_file("nodist.yaml", "%YAML:1.0\n" + size + K), cam, err));
  EXPECT_TRUE(contains(err, "distortion_coefficients")) << err;
  EXPECT_FALSE(pc::load_calibration(write_file("d3.yaml", "%YAML:1.0\n" + size + K + D("0.1, 0.1, 0.1", 3)), cam, err));
  EXPECT_TRUE(contains(err, "4, 5, 8")) << err;
  EXPECT_FALSE(pc::load_calibration(
      write_file("rational.yaml", "%YAML:1.0\n" + size + K + D("0.1, 0.01, 0, 0, 0, 0.3, 0, 0", 8)), cam, err));
  EXPECT_TRUE(contains(err, "not supported")) << err;
  EXPECT_FALSE(pc::load_calibration(write_file("nosize.yaml", "%YAML:1.0\n" + K + D("0, 0, 0, 0", 4)), cam, err));
  EXPECT_TRUE(contains(err, "image_width")) << err;
  const std::string skewK =
      "camera_matrix: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n"
      "  data: [500., 2., 320., 0., 500., 240., 0., 0., 1.]\n";
  EXPECT_FALSE(
      pc::load_calibration(write_file("skew.yaml", "%YAML:1.0\n" + size + skewK + D("0, 0, 0, 0", 4)), cam, err));
  EXPECT_TRUE(contains(err, "skew")) << err;
  const std::string negK =
      "camera_matrix: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n"
      "  data: [-500., 0., 320., 0., 500., 240., 0., 0., 1.]\n";
  EXPECT_FALSE(
      pc::load_calibration(write_file("neg.yaml", "%YAML:1.0\n" + size + negK + D("0, 0, 0, 0", 4)), cam, err));
  EXPECT_TRUE(contains(err, "fx, fy > 0")) << err;
  // A lens that folds over inside the image.
  const std::string wideK =
      "camera_matrix: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n"
      "  data: [250., 0., 320., 0., 250., 240., 0., 0., 1.]\n";
  EXPECT_FALSE(pc::load_calibration(write_file("fold.yaml", "%YAML:1.0\n" + size + wideK + D("-0.35, 0, 0, 0, 0", 5)),
                                    cam, err));
  EXPECT_TRUE(contains(err, "injective") || contains(err, "invertible")) << err;
  // Round trip.
  bc::CameraModel a = cam, b;
  a.fx = 431.25;
  a.dist = {-0.1, 0.02, 0.001, -0.002, 0.003};
  ASSERT_EQ(a.check_injective(), bc::CameraError::Ok);
  ASSERT_TRUE(pc::save_calibration(temp_dir() + "/rt.yaml", a, err)) << err;
  ASSERT_TRUE(pc::load_calibration(temp_dir() + "/rt.yaml", b, err)) << err;
  EXPECT_EQ(a.fx, b.fx);
  EXPECT_EQ(a.dist, b.dist);
  EXPECT_EQ(a.width, b.width);
}

TEST(BadInputs, LandmarkMapFiles) {
  bc::LandmarkMap* map = new bc::LandmarkMap;
  std::string err;
  EXPECT_FALSE(pc::load_landmark_map(temp_dir() + "/none.txt", *map, err));
  EXPECT_TRUE(contains(err, "no such file")) << err;
  EXPECT_FALSE(pc::load_landmark_map(
      write_file("unknown_id.txt",
                 "boundloc-landmarks 1\ntag 3 0.1 0 0 0 0 0 1 1 0 0 0 0\ntag 600 0.1 0 0 0 0 0 1 1 0 0 0 0\n"),
      *map, err));
  EXPECT_TRUE(contains(err, "line 3") && contains(err, "tag id not in the family")) << err;
  EXPECT_TRUE(map->tags().empty());
  EXPECT_FALSE(pc::load_landmark_map(write_file("big.txt", std::string((1u << 20) + 10, '#')), *map, err));
  EXPECT_TRUE(contains(err, "1 MiB")) << err;
  ASSERT_TRUE(pc::load_landmark_map(BOUNDLOC_TEST_DATA_DIR "/camera/miluv_landmarks.txt", *map, err)) << err;
  EXPECT_EQ(map->tags().size(), 48u);
  delete map;
}
