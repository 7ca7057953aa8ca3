// SPDX-License-Identifier: Apache-2.0
// Detection in guaranteed regions of interest against whole-frame detection, on the
// AprilTag library's real photographs: a scene is built from each photograph (a pinhole
// camera at the origin, each detected tag placed where its corners put it, by IPPE), so
// that the pose box around the origin is the true pose box of that scene.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "boundloc/camera/landmark_map.hpp"
#include "boundloc/camera/tag_roi.hpp"
#include "boundloc/platform/camera/landmark_observer.hpp"
#include "boundloc/platform/camera/roi_detector.hpp"
#include "boundloc/platform/camera/tag_detector.hpp"

namespace bc = boundloc::camera;
namespace pc = boundloc::platform::camera;
using boundloc::Interval;
using boundloc::PoseBox;

namespace roi_detector_test {

constexpr double kTagSizeM = 0.16;

// Single precision of the library's quad fit at 1000 px (the corners are floats there).
constexpr double kFloatPx = 1e-4;

struct Scene {
  cv::Mat gray;
  bc::CameraModel cam;
  boundloc::Camera mount;               // forward-looking, at the robot origin
  std::vector<bc::TagSurvey> tags;      // one per detection that IPPE fits within 1 px
  std::vector<pc::TagDetection> whole;  // the whole-frame detections
  std::vector<std::size_t> tag_of;      // index into whole of each tag
  PoseBox truth;                        // a small box around the origin pose
};

pc::DetectorConfig photo_config() {
  pc::DetectorConfig cfg;  // every decoded tag of the photographs, border filter kept
  cfg.max_hamming = 2;
  cfg.min_decision_margin = 0;
  cfg.min_side_px = 0;
  return cfg;
}

// The photograph's scene: tags at the IPPE pose of their whole-frame detection. The
// photographs' tags all decode as id 0, so each tag gets its own map (ids are unique in one).
void make_scene(const std::string& name, pc::TagDetector& det, Scene& s) {
  const std::string path = std::string(BOUNDLOC_SHARED_DIR "/data/apriltag-test-images/") + name + ".jpg";
  s.gray = cv::imread(path, cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(s.gray.empty()) << path;
  s.cam.width = static_cast<std::uint32_t>(s.gray.cols);
  s.cam.height = static_cast<std::uint32_t>(s.gray.rows);
  s.cam.fx = s.cam.fy = 0.9 * s.gray.cols;
  s.cam.cx = 0.5 * (s.gray.cols - 1);
  s.cam.cy = 0.5 * (s.gray.rows - 1);
  ASSERT_EQ(s.cam.check_injective(), bc::CameraError::Ok);
  std::string err;
  ASSERT_TRUE(det.detect(s.gray, s.whole, err)) << err;
  ASSERT_GT(s.whole.size(), 3u);
  const cv::Matx33d K(s.cam.fx, 0, s.cam.cx, 0, s.cam.fy, s.cam.cy, 0, 0, 1);
  std::vector<cv::Point3d> obj;
  for (int k = 0; k < 4; ++k) {
    const auto o = bc::tag_point_t(kTagSizeM, k);
    obj.emplace_back(o[0], o[1], o[2]);
  }
  const auto& Rc = s.mount.R_cam_robot;  // X_c = Rc X_r; the robot (and W) at the origin
  for (std::size_t i = 0; i < s.whole.size(); ++i) {
    const pc::TagDetection& d = s.whole[i];
    std::vector<cv::Point2d> img, back;
    for (const auto& c : d.corners_px) img.emplace_back(c[0], c[1]);
    cv::Vec3d rvec, tvec;
    if (!cv::solvePnP(obj, img, K, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_IPPE_SQUARE)) continue;
    cv::projectPoints(obj, rvec, tvec, K, cv::noArray(), back);
    double res = 0;
    for (std::size_t k = 0; k < 4; ++k) res = std::max(res, cv::norm(back[k] - img[k]));
    if (res > 1.0) continue;  // not a square under this camera: no scene for it
    cv::Matx33d Rct;
    cv::Rodrigues(rvec, Rct);
    bc::TagSurvey t;
    t.id = d.id;
    t.size_m = kTagSizeM;
    for (int r = 0; r < 3; ++r) {
      t.p_w[r] = Rc[0 + r] * tvec[0] + Rc[3 + r] * tvec[1] + Rc[6 + r] * tvec[2];
      for (int j = 0; j < 3; ++j)
        t.R_w_tag[r][j] = Rc[0 + r] * Rct(0, j) + Rc[3 + r] * Rct(1, j) + Rc[6 + r] * Rct(2, j);
    }
    t.pos_bound_m = 0.003;
    t.rot_bound_rad = 0.01;
    s.tags.push_back(t);
    s.tag_of.push_back(i);
  }
  ASSERT_GT(s.tags.size(), s.whole.size() / 2);
  for (int k = 0; k < 6; ++k) s.truth[k] = k < 3 ? Interval(-0.005, 0.005) : Interval(-0.003, 0.003);
}

bc::LandmarkMap map_of(const bc::TagSurvey& t) {
  bc::LandmarkMap m;
  EXPECT_EQ(m.add(t), bc::MapError::Ok);
  return m;
}

// Largest corner difference of a detection of `d`'s id centred within 3 px of it; -1 if none.
double corner_diff(const pc::TagDetection& d, const std::vector<pc::TagDetection>& in) {
  double best = -1;
  for (const pc::TagDetection& y : in) {
    if (y.id != d.id || std::fabs(d.centre_px[0] - y.centre_px[0]) > 3 ||
        std::fabs(d.centre_px[1] - y.centre_px[1]) > 3)
      continue;
    double e = 0;
    for (std::size_t k = 0; k < 4; ++k)
      for (std::size_t c = 0; c < 2; ++c) e = std::max(e, std::fabs(d.corners_px[k][c] - y.corners_px[k][c]));
    best = best < 0 ? e : std::min(best, e);
  }
  return best;
}

class RoiRealPhotos : public ::testing::TestWithParam<const char*> {};

// Regions from the true pose box find each tag of the whole frame, with the same corners;
// every tag found in a region is a whole-frame detection, with the same corners.
TEST_P(RoiRealPhotos, SameTagsAndCornersAsWholeFrame) {
  std::string err;
  auto det = pc::TagDetector::create(photo_config(), err);
  ASSERT_TRUE(det) << err;
  Scene s;
  make_scene(GetParam(), *det, s);
  if (HasFatalFailure()) return;
  pc::RoiConfig rc;
  rc.full_frame_every = 0;
  rc.max_area_fraction = 1.0;  // regions even when they cover much of the frame
  const std::vector<PoseBox> domain{s.truth};
  double worst = 0, area = 0;
  for (std::size_t i = 0; i < s.tags.size(); ++i) {
    const bc::LandmarkMap map = map_of(s.tags[i]);
    pc::RoiTagDetector roi(*det, s.cam, s.mount, map, rc);
    const pc::TagDetection& d = s.whole[s.tag_of[i]];
    pc::RoiPlan plan;
    roi.plan(domain, plan);
    ASSERT_EQ(plan.mode, pc::RoiMode::Regions);
    ASSERT_EQ(plan.tags.size(), 1u);
    for (const auto& c : d.corners_px)  // the projection from the true box holds the tag
      EXPECT_TRUE(plan.tags[0].rect.contains(c[0], c[1])) << "tag " << i << " corner (" << c[0] << ", " << c[1] << ")";
    // The same pose box as a subpaving of four boxes: the tag still in its rectangle and crop.
    std::vector<PoseBox> cells;
    for (int c = 0; c < 4; ++c) {
      PoseBox b = s.truth;
      b[0] = c % 2 ? Interval(s.truth[0].mid(), s.truth[0].ub()) : Interval(s.truth[0].lb(), s.truth[0].mid());
      b[5] = c / 2 ? Interval(s.truth[5].mid(), s.truth[5].ub()) : Interval(s.truth[5].lb(), s.truth[5].mid());
      cells.push_back(b);
    }
    pc::RoiPlan plan4;
    roi.plan(cells, plan4);
    ASSERT_EQ(plan4.mode, pc::RoiMode::Regions);
    ASSERT_EQ(plan4.tags.size(), 1u);
    EXPECT_EQ(plan4.tags[0].crop, 0);
    for (const auto& c : d.corners_px)
      EXPECT_TRUE(plan4.tags[0].rect.contains(c[0], c[1])) << "tag " << i << " corner (" << c[0] << ", " << c[1] << ")";
    std::vector<pc::TagDetection> got;
    pc::RoiFrameStats st;
    ASSERT_TRUE(roi.detect(s.gray, domain, got, st, err)) << err;
    EXPECT_EQ(st.mode, pc::RoiMode::Regions) << "tag " << i;
    EXPECT_EQ(st.missing, 0u);
    const double e = corner_diff(d, got);
    EXPECT_GE(e, 0.0) << "tag " << i << " not found in its region";
    EXPECT_LE(e, kFloatPx) << "tag " << i;
    worst = std::max(worst, e);
    for (const pc::TagDetection& g : got) {  // nothing the whole frame does not have
      const double eg = corner_diff(g, s.whole);
      EXPECT_GE(eg, 0.0) << "a region found a tag the whole frame did not";
      EXPECT_LE(eg, kFloatPx);
    }
    area += st.area_fraction;
  }
  std::printf(
      "%s: %zu of %zu tags in a scene, each found in its region (mean %.1f %% of the frame), worst corner "
      "difference %.2e px\n",
      GetParam(), s.tags.size(), s.whole.size(), 100.0 * area / static_cast<double>(s.tags.size()), worst);
}

INSTANTIATE_TEST_SUITE_P(Swarmathon, RoiRealPhotos,
                         ::testing::Values("33369213973_9d9bb4cc96_c", "34085369442_304b6bafd9_c",
                                           "34139872896_defdb2f8d9_c"));

// The fallbacks: no domain, every N-th frame, a predicted tag not in its region.
TEST(RoiFallbacks, NoDomainPeriodicAndMissing) {
  std::string err;
  auto det = pc::TagDetector::create(photo_config(), err);
  ASSERT_TRUE(det) << err;
  Scene s;
  make_scene("34139872896_defdb2f8d9_c", *det, s);
  if (HasFatalFailure()) return;
  pc::RoiConfig rc;
  rc.full_frame_every = 3;
  const bc::LandmarkMap map = map_of(s.tags[0]);
  pc::RoiTagDetector roi(*det, s.cam, s.mount, map, rc);
  const std::vector<PoseBox> domain{s.truth};
  std::vector<pc::TagDetection> got;
  pc::RoiFrameStats st;
  // GIVEN no domain WHEN a frame comes THEN the whole frame is searched.
  ASSERT_TRUE(roi.detect(s.gray, {}, got, st, err)) << err;
  EXPECT_EQ(st.mode, pc::RoiMode::NoDomain);
  EXPECT_EQ(got.size(), s.whole.size());
  // GIVEN a domain WHEN frames come THEN regions twice, the third whole.
  ASSERT_TRUE(roi.detect(s.gray, domain, got, st, err));
  EXPECT_EQ(st.mode, pc::RoiMode::Regions);
  EXPECT_LT(got.size(), s.whole.size());
  ASSERT_TRUE(roi.detect(s.gray, domain, got, st, err));
  EXPECT_EQ(st.mode, pc::RoiMode::Regions);
  ASSERT_TRUE(roi.detect(s.gray, domain, got, st, err));
  EXPECT_EQ(st.mode, pc::RoiMode::Periodic);
  EXPECT_EQ(got.size(), s.whole.size());
  EXPECT_EQ(roi.counters().full_frames, 2u);
  EXPECT_EQ(roi.counters().region_frames, 2u);

  // GIVEN a tag surveyed where the picture shows nothing (a violated bound) WHEN its region
  // is searched THEN it is missing there, and the whole frame is searched at once.
  rc.full_frame_every = 0;
  bc::TagSurvey moved = s.tags[0];
  bool placed = false;
  for (int k = 0; k < 64 && !placed; ++k) {
    moved.p_w = s.tags[0].p_w;
    moved.p_w[1] += 0.08 * (k % 8 - 3.5) * moved.p_w[0];
    moved.p_w[2] += 0.06 * (k / 8 - 3.5) * moved.p_w[0];
    const bc::LandmarkMap mm = map_of(moved);
    pc::RoiPlan plan;
    pc::RoiTagDetector probe(*det, s.cam, s.mount, mm, rc);
    probe.plan(domain, plan);
    if (plan.mode != pc::RoiMode::Regions || plan.tags.size() != 1 || !plan.tags[0].expected) continue;
    bool empty = true;
    for (const pc::TagDetection& d : s.whole)
      for (const cv::Rect& r : plan.crops)
        empty = empty && !r.contains(cv::Point(static_cast<int>(d.centre_px[0]), static_cast<int>(d.centre_px[1])));
    placed = empty;
  }
  ASSERT_TRUE(placed) << "no empty place for the moved tag";
  const bc::LandmarkMap mm = map_of(moved);
  pc::RoiTagDetector roi2(*det, s.cam, s.mount, mm, rc);
  ASSERT_TRUE(roi2.detect(s.gray, domain, got, st, err));
  EXPECT_EQ(st.mode, pc::RoiMode::Missing);
  EXPECT_EQ(st.missing, 1u);
  EXPECT_EQ(st.recovered, 1u);  // its id is in the picture (elsewhere)
  EXPECT_EQ(got.size(), s.whole.size());
  EXPECT_EQ(roi2.counters().missing_frames, 1u);

  // GIVEN regions disabled THEN the whole frame.
  rc.enabled = false;
  pc::RoiTagDetector off(*det, s.cam, s.mount, map, rc);
  ASSERT_TRUE(off.detect(s.gray, domain, got, st, err));
  EXPECT_EQ(st.mode, pc::RoiMode::Disabled);
  EXPECT_EQ(got.size(), s.whole.size());
  // GIVEN a domain box that straddles the tag's camera plane on the optical axis (beside
  // the camera the field of view's cone bounds it) THEN the whole frame.
  PoseBox wide = s.truth;
  for (std::size_t k = 0; k < 3; ++k) wide[k] = Interval(-10.0, 10.0);
  const std::vector<PoseBox> wide_domain{wide};
  ASSERT_TRUE(roi.detect(s.gray, wide_domain, got, st, err));
  EXPECT_EQ(st.mode, pc::RoiMode::Unbounded);
  EXPECT_EQ(got.size(), s.whole.size());
}

TEST(RoiFallbacks, ConfigIsValidated) {
  pc::RoiConfig c;
  EXPECT_TRUE(c.validate().empty());
  c.margin_px = 4;
  EXPECT_NE(c.validate().find("roi_margin_px"), std::string::npos);
  c = {};
  c.full_frame_every = -1;
  EXPECT_NE(c.validate().find("roi_full_frame_every"), std::string::npos);
  c = {};
  c.max_area_fraction = 0;
  EXPECT_NE(c.validate().find("roi_max_area_fraction"), std::string::npos);
}

}  // namespace roi_detector_test
