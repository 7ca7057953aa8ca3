// SPDX-License-Identifier: Apache-2.0
#include "boundloc/platform/camera/landmark_observer.hpp"

#include <algorithm>
#include <array>

#include <opencv2/imgproc.hpp>

#include "boundloc/camera/tag_observation.hpp"

namespace boundloc::platform::camera {

namespace bc = boundloc::camera;

LandmarkObserver::LandmarkObserver(TagDetector& detector, const bc::CameraModel& cam, const bc::LandmarkMap& map,
                                   bool with_centre)
    : detector_(detector), cam_(cam), map_(map), with_centre_(with_centre) {}

bool LandmarkObserver::observe(const cv::Mat& image, std::span<const std::int32_t> wanted,
                               std::vector<bc::ImagePoint>& points, ObserveStats& stats, std::string& error,
                               std::vector<TagDetection>* detections) {
  points.clear();
  stats = {};
  const std::string bad = detector_.config().validate_bound();
  if (!bad.empty()) {
    error = "detector settings not valid for bounded observations: " + bad;
    return false;
  }
  if (image.empty()) {
    error = "empty image";
    return false;
  }
  if (image.cols != static_cast<int>(cam_.width) || image.rows != static_cast<int>(cam_.height)) {
    error = "image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) + ", calibration is " +
            std::to_string(cam_.width) + "x" + std::to_string(cam_.height);
    return false;
  }
  const cv::Mat* gray = &image;
  if (image.type() == CV_8UC3) {
    cv::cvtColor(image, gray_, cv::COLOR_BGR2GRAY);
    gray = &gray_;
  } else if (image.type() != CV_8UC1) {
    error = "image must be 8-bit grey or BGR";
    return false;
  }
  roi_stats_ = RoiFrameStats{RoiMode::Disabled};
  if (roi_ != nullptr ? !roi_->detect(*gray, domain_, dets_, roi_stats_, error)
                      : !detector_.detect(*gray, dets_, error))
    return false;
  stats.detected = dets_.size();
  auto is_wanted = [&](std::int32_t lm) {
    return wanted.empty() || std::find(wanted.begin(), wanted.end(), lm) != wanted.end();
  };
  const double b = detector_.config().pixel_bound_px;
  for (const TagDetection& d : dets_) {
    if (map_.find(d.id) == nullptr) {
      ++stats.unknown_id;
      continue;
    }
    bool any = false;
    for (std::int32_t k = 0; k < bc::kLandmarksPerTag; ++k) any = any || is_wanted(bc::landmark_id(d.id, k));
    if (!any) {
      ++stats.not_wanted;
      continue;
    }
    bc::TagCorners tc;
    tc.tag_id = d.id;
    tc.corners_px = d.corners_px;
    std::array<bc::ImagePoint, bc::kLandmarksPerTag> pts;
    std::size_t n = 0;
    const bc::TagPointsStatus st = bc::tag_image_points(tc, b, cam_, with_centre_, pts, n);
    if (st == bc::TagPointsStatus::UndistortFailed || st == bc::TagPointsStatus::BadInput ||
        st == bc::TagPointsStatus::BadGeometry) {
      ++stats.undistort_failed;
      continue;
    }
    if (st == bc::TagPointsStatus::NoCentre) ++stats.no_centre;
    ++stats.used;
    for (std::size_t i = 0; i < n; ++i)
      if (is_wanted(pts[i].landmark_id)) points.push_back(pts[i]);
  }
  if (detections) *detections = dets_;
  return true;
}

}  // namespace boundloc::platform::camera
