// SPDX-License-Identifier: Apache-2.0
// The calibration text reader against OpenCV's own FileStorage writer (YAML, XML,
// JSON), the ROS camera_info layout, and damaged texts (among them the one on
// which OpenCV's YAML parser never returns).
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/core/persistence.hpp>
#include <random>
#include <string>

#include "boundloc/platform/camera/camera_files.hpp"

namespace bc = boundloc::camera;
namespace pc = boundloc::platform::camera;

namespace {

bool has(const std::string& s, const char* part) { return s.find(part) != std::string::npos; }

bc::CameraModel model(double fx, double fy, double cx, double cy, std::array<double, 5> d) {
  bc::CameraModel c;
  c.fx = fx;
  c.fy = fy;
  c.cx = cx;
  c.cy = cy;
  c.dist = d;
  c.width = 848;
  c.height = 480;
  return c;
}

// What cv::FileStorage writes for this model, in the format of the extension.
std::string opencv_text(const bc::CameraModel& c, const char* ext) {
  cv::FileStorage fs(std::string("calibration") + ext, cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  const cv::Mat K = (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  const cv::Mat D = (cv::Mat_<double>(1, 5) << c.dist[0], c.dist[1], c.dist[2], c.dist[3], c.dist[4]);
  fs << "image_width" << static_cast<int>(c.width) << "image_height" << static_cast<int>(c.height);
  fs << "camera_matrix" << K << "distortion_coefficients" << D;
  return fs.releaseAndGetString();
}

}  // namespace

TEST(CalibrationText, ReadsWhatOpenCvWritesInEachFormatExactly) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> f(420, 900), k(-0.02, 0.02), p(-0.001, 0.001);
  int checked = 0;
  for (int n = 0; n < 40; ++n) {
    bc::CameraModel a =
        model(f(rng), f(rng), 424 + k(rng) * 100, 240 + k(rng) * 100, {k(rng), k(rng), p(rng), p(rng), k(rng) * 0.1});
    ASSERT_EQ(a.check_injective(), bc::CameraError::Ok) << n;
    for (const char* ext : {".yaml", ".xml", ".json"}) {
      const std::string text = opencv_text(a, ext);
      bc::CameraModel b;
      std::string err;
      ASSERT_TRUE(pc::parse_calibration(text, ext, b, err)) << err << "\n" << text;
      EXPECT_EQ(a.fx, b.fx) << ext;
      EXPECT_EQ(a.fy, b.fy) << ext;
      EXPECT_EQ(a.cx, b.cx) << ext;
      EXPECT_EQ(a.cy, b.cy) << ext;
      EXPECT_EQ(a.dist, b.dist) << ext;
      EXPECT_EQ(a.width, b.width) << ext;
      EXPECT_EQ(a.height, b.height) << ext;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 120);
}

TEST(CalibrationText, OurTextIsReadBackByOpenCvAndByUsExactly) {
  const bc::CameraModel a =
      model(426.88250360402361, 429.44382200390550, 424.99696244351532, 245.66951373382361,
            {5.4832401049058898e-05, -4.3854069355583028e-05, -2.0332907329503183e-04, 1.6572677706572472e-04, 0.});
  const std::string text = pc::format_calibration(a);
  bc::CameraModel b;
  std::string err;
  ASSERT_TRUE(pc::parse_calibration(text, "ours", b, err)) << err;
  EXPECT_EQ(a.fx, b.fx);
  EXPECT_EQ(a.dist, b.dist);
  cv::FileStorage fs(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  ASSERT_TRUE(fs.isOpened());
  cv::Mat K, D;
  fs["camera_matrix"] >> K;
  fs["distortion_coefficients"] >> D;
  EXPECT_EQ(K.at<double>(0, 0), a.fx);
  EXPECT_EQ(K.at<double>(1, 2), a.cy);
  EXPECT_EQ(D.at<double>(0, 3), a.dist[3]);
  EXPECT_EQ(static_cast<int>(fs["image_width"]), 848);
}

TEST(CalibrationText, ReadsRosCameraInfoAndPlainForms) {
  const std::string ros =
      "image_width: 640\n"
      "image_height: 480\n"
      "camera_name: narrow_stereo   # a comment\n"
      "camera_matrix:\n"
      "  rows: 3\n"
      "  cols: 3\n"
      "  data: [500.0, 0.0, 320.0,\n"
      "         0.0, 501.5, 240.0,\n"
      "         0.0, 0.0, 1.0]\n"
      "distortion_model: plumb_bob\n"
      "distortion_coefficients:\n"
      "  rows: 1\n"
      "  cols: 5\n"
      "  data: [-0.1, 0.01, 0.0, 0.0, 0.0]\n"
      "rectification_matrix:\n"
      "  rows: 3\n"
      "  cols: 3\n"
      "  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n";
  bc::CameraModel c;
  std::string err;
  ASSERT_TRUE(pc::parse_calibration(ros, "ros.yaml", c, err)) << err;
  EXPECT_EQ(c.fy, 501.5);
  EXPECT_EQ(c.dist[0], -0.1);
  const std::string json = R"({"image_width": 640, "image_height": 480,
    "camera_matrix": [[500, 0, 320], [0, 500, 240], [0, 0, 1]],
    "distortion_coefficients": [0.01, -0.02, 0, 0]})";
  ASSERT_TRUE(pc::parse_calibration(json, "plain.json", c, err)) << err;
  EXPECT_EQ(c.cx, 320.0);
  EXPECT_EQ(c.dist[1], -0.02);
  const std::string block_list =
      "image_width: 640\nimage_height: 480\ncamera_matrix: [500, 0, 320, 0, 500, 240, 0, 0, 1]\n"
      "distortion_coefficients:\n  - 0.01\n  - 0\n  - 0\n  - 0\n";
  ASSERT_TRUE(pc::parse_calibration(block_list, "list.yaml", c, err)) << err;
  EXPECT_EQ(c.dist[0], 0.01);
}

TEST(CalibrationText, DamagedTextsAreRefusedWithTheLineAndTheField) {
  bc::CameraModel c;
  std::string err;
  struct Case {
    std::string text;
    const char* says;
  };
  const std::string good_k = "camera_matrix: [500, 0, 320, 0, 500, 240, 0, 0, 1]\n";
  const std::string good_d = "distortion_coefficients: [0, 0, 0, 0]\n";
  const std::string size = "image_width: 640\nimage_height: 480\n";
  const Case cases[] = {
      // libFuzzer's input on which OpenCV 4.6's YAML parser never returned (CI, stop 18).
      {std::string("%YAML:1.$0\n--------i-\n-ie-nts\":[2,0,0,0]}me_heig 550., 240., 0., 0., 1. ]\n"
                   "distortion_coefficients: [ 0.01, -0.02, 0., 0., 0. ]\n"),
       "line"},
      {"%YAML:1.0\n---\ncamera_matrix: [[[\n: :\n", "line"},
      {size + "camera_matrix: [500, 0, 320, 0, 500, 240, 0, 0, 1\n" + good_d, "expected ',' or ']'"},
      {size + "camera_matrix: [500, 0, 320, 0, 500, 240, 0, 0, x]\n" + good_d, "'x' is not a finite number"},
      {size + "camera_matrix: [500, 0, 320, 0, 500, 240, 0, 0, .inf]\n" + good_d, "camera_matrix"},
      {size + "camera_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 2]\n" + good_d, "has 2 values for 3x3"},
      {size + "camera_matrix:\n  rows: 300000\n  cols: 3\n  data: [1, 2]\n" + good_d, "from 1 to 16"},
      {size + "camera_matrix:\n  rows: 3\n cols: 3\n" + good_d, "line 5: unexpected indentation"},
      {size + "camera_matrix:\n\t rows: 3\n" + good_d, "tab"},
      {"image_width: 0\nimage_height: 480\n" + good_k + good_d, "image_width"},
      {"image_width: 640.5\nimage_height: 480\n" + good_k + good_d, "image_width"},
      {size + good_k + "distortion_coefficients: [0, 0, 0]\n", "4, 5, 8"},
      {"{\"image_width\": 640, \"camera_matrix\": [1, 2,}", "line 1"},
      {"{\"image_width\": 640} trailing", "after the end"},
      {"<?xml version=\"1.0\"?>\n<opencv_storage>\n<image_width>640</image_width>\n<camera_matrix>", "not closed"},
      {"<?xml version=\"1.0\"?>\n<storage></storage>\n", "not <opencv_storage>"},
      {"<opencv_storage><a><b>1</a></b></opencv_storage>", "closed by another element"},
      {std::string(200, '[') + "1", "expected 'key: value'"},
      {"a: " + std::string(200, '[') + "1", "nested more than 8"},
      {std::string("\x01\x02\xff\xfe\x00zz", 7), "line 1"},
      {"", "empty"},
  };
  for (const Case& k : cases) {
    err.clear();
    EXPECT_FALSE(pc::parse_calibration(k.text, "bad.yaml", c, err)) << k.text;
    EXPECT_TRUE(has(err, "bad.yaml")) << err;
    EXPECT_TRUE(has(err, k.says)) << "expected '" << k.says << "' in: " << err;
  }
  err.clear();
  EXPECT_FALSE(pc::parse_calibration(std::string(pc::kMaxCalibrationBytes + 1, ' '), "big.yaml", c, err));
  EXPECT_TRUE(has(err, "larger than 64 KiB")) << err;
  // Many values: refused by count, in bounded time.
  std::string many = "camera_matrix: [";
  for (int i = 0; i < 5000; ++i) many += "1,";
  many += "1]\n";
  err.clear();
  EXPECT_FALSE(pc::parse_calibration(many, "many.yaml", c, err));
  EXPECT_TRUE(has(err, "more than")) << err;
}
