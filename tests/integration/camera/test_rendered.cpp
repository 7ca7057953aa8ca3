// SPDX-License-Identifier: Apache-2.0
// Detection on rendered frames: every visible tag found, every bounded image point contains the truth.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

extern "C" {
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
}

#include "boundloc/platform/camera/landmark_observer.hpp"
#include "boundloc/sim/arena.hpp"
#include "boundloc/sim/camera_eval.hpp"
#include "boundloc/sim/frame_renderer.hpp"

namespace bc = boundloc::camera;
namespace bs = boundloc::sim;
namespace pc = boundloc::platform::camera;

namespace {

const bs::ArenaConfig& arena() {
  static bs::ArenaConfig a;
  static bool loaded = false;
  if (!loaded) {
    std::string err;
    loaded = bs::load_miluv_arena(BOUNDLOC_SHARED_DIR "/data/miluv-config", a, err);
    EXPECT_TRUE(loaded) << err;
  }
  return a;
}

bc::CameraModel barrel_camera() {
  bc::CameraModel c = arena().camera;
  c.dist = {-0.28, 0.07, 0.0012, -0.0009, 0.0};
  EXPECT_EQ(c.check_injective(), bc::CameraError::Ok);
  return c;
}

int frames_for_test() {
  // BOUNDLOC_CAMERA_FRAMES lets a developer run a longer campaign through the test.
  const char* e = std::getenv("BOUNDLOC_CAMERA_FRAMES");
  return e ? std::max(1, std::atoi(e)) : 12;
}

void expect_campaign(const bc::CameraModel& cam, bool refine, std::uint64_t seed) {
  static bc::LandmarkMap map;
  std::string err;
  ASSERT_TRUE(bs::arena_landmark_map(arena(), "0", 0.16, 0.003, 0.01, map, err)) << err;
  pc::DetectorConfig cfg;
  cfg.refine_edges = refine;
  cfg.pixel_bound_px = refine ? cfg.kMinBoundRefinePx : cfg.kMinBoundNoRefinePx;
  bs::EvalSettings s;
  s.frames = frames_for_test();
  s.seed = seed;
  const bs::EvalResult r = bs::evaluate_rendered(cam, map, cfg, s);
  std::printf(
      "refine %d: frames %d must %d found %d detections %d wrong %d corner err p95 %.3f max %.3f, "
      "points %d covered %d, detect %.1f ms/frame\n",
      refine, r.frames, r.must_detect, r.must_detected, r.detected, r.wrong_id, bs::percentile(r.corner_err_px, 95),
      bs::percentile(r.corner_err_px, 100), r.points, r.points_covered, r.detect_ms_total / std::max(1, r.frames));
  for (const auto& f : r.failures) ADD_FAILURE() << f;
  EXPECT_EQ(r.frames, s.frames);
  EXPECT_GE(r.must_detect, s.frames);  // every frame targets one tag
  EXPECT_EQ(r.must_detected, r.must_detect);
  EXPECT_EQ(r.wrong_id, 0);
  EXPECT_GT(r.points, 4 * s.frames);
  EXPECT_EQ(r.points_covered, r.points);
}

}  // namespace

TEST(Rendered, MiluvLensNoRefinement) { expect_campaign(arena().camera, false, 101); }
TEST(Rendered, MiluvLensRefinement) { expect_campaign(arena().camera, true, 102); }
TEST(Rendered, BarrelLensNoRefinement) { expect_campaign(barrel_camera(), false, 103); }
TEST(Rendered, BarrelLensRefinement) { expect_campaign(barrel_camera(), true, 104); }

// The renderer's bitmaps are the library's own (apriltag_to_image) for every id.
TEST(Rendered, BitmapsMatchLibrary) {
  bs::FrameRenderer r(arena().camera, bc::TagFamily::Tag36h11);
  ASSERT_TRUE(r.ok()) << r.error();
  apriltag_family_t* tf = tag36h11_create();
  for (std::uint32_t id = 0; id < tf->ncodes; ++id) {
    image_u8_t* im = apriltag_to_image(tf, static_cast<int>(id));
    const cv::Mat mine = r.bitmap(id);
    ASSERT_EQ(mine.rows, im->height);
    ASSERT_EQ(mine.cols, im->width);
    for (int y = 0; y < im->height; ++y)
      for (int x = 0; x < im->width; ++x)
        ASSERT_EQ(mine.at<std::uint8_t>(y, x), im->buf[y * im->stride + x]) << "id " << id << " cell " << x << "," << y;
    std::free(im->buf);  // image_u8_destroy lives in apriltag-utils: same two allocations
    std::free(im);
  }
  tag36h11_destroy(tf);
  EXPECT_TRUE(r.bitmap(587).empty());
}

// A frontal tag: its pose from the library matches the rendered one (pixel convention and corner order).
TEST(Rendered, FrontalTagPixelConventionAndOrder) {
  bc::CameraModel cam;
  cam.fx = cam.fy = 500;
  cam.cx = 319.5;
  cam.cy = 239.5;
  cam.width = 640;
  cam.height = 480;
  ASSERT_EQ(cam.check_injective(), bc::CameraError::Ok);
  bs::FrameRenderer r(cam, bc::TagFamily::Tag36h11);
  ASSERT_TRUE(r.ok());
  bc::TagSurvey t;
  t.id = 42;
  t.size_m = 0.16;
  t.p_w = {0, 0, 0.5};
  ASSERT_TRUE(bc::rotation_from_facing_up({0, 0, -1}, {0, -1, 0}, t.R_w_tag));
  cv::Mat img;
  std::vector<bs::TagTruth> truth;
  r.render(bs::CameraPose{}, std::span(&t, 1), bs::RenderSettings{}, img, truth);
  ASSERT_EQ(truth.size(), 1u);
  // 160 px square centred on the image: corners at 239.5 +- 80 (pixel centres at integers).
  EXPECT_NEAR(truth[0].corners_px[0][0], 239.5, 1e-9);
  EXPECT_NEAR(truth[0].corners_px[0][1], 319.5, 1e-9);
  pc::DetectorConfig cfg;
  std::string err;
  auto det = pc::TagDetector::create(cfg, err);
  ASSERT_TRUE(det) << err;
  std::vector<pc::TagDetection> d;
  ASSERT_TRUE(det->detect(img, d, err)) << err;
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].id, 42u);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_NEAR(d[0].corners_px[k][0], truth[0].corners_px[k][0], 0.3) << k;
    EXPECT_NEAR(d[0].corners_px[k][1], truth[0].corners_px[k][1], 0.3) << k;
  }
  // p[0] is the bottom-left corner of the upright tag (larger v, smaller u).
  EXPECT_LT(d[0].corners_px[0][0], d[0].corners_px[1][0]);
  EXPECT_GT(d[0].corners_px[0][1], d[0].corners_px[3][1]);
}
