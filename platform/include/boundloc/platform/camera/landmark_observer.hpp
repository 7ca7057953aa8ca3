// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// From a camera image to bounded-error image points of surveyed landmarks:
/// detection -> known tags -> corner boxes -> undistortion -> ImagePoint.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "boundloc/camera/camera_model.hpp"
#include "boundloc/camera/image_point.hpp"
#include "boundloc/camera/landmark_map.hpp"
#include "boundloc/platform/camera/roi_detector.hpp"
#include "boundloc/platform/camera/tag_detector.hpp"
#include "boundloc/problem.hpp"

namespace boundloc::platform::camera {

/// What happened to the tags of one image.
struct ObserveStats {
  std::size_t detected = 0;          ///< tags the detector kept (after its filters)
  std::size_t used = 0;              ///< tags turned into image points
  std::size_t unknown_id = 0;        ///< detected tags not in the landmark map
  std::size_t not_wanted = 0;        ///< tags in the map but none of their landmarks requested
  std::size_t undistort_failed = 0;  ///< tags dropped: degenerate quad, corner < 16 deg, or a box not undistortable
  std::size_t no_centre = 0;         ///< tags whose centre could not be enclosed (corners still used)
};

/// Turns images into image points for the landmarks of a map. Holds references
/// to its detector, camera and map (they must outlive it); one per thread.
class LandmarkObserver {
 public:
  /// `cam` must have passed check_injective(); with_centre adds each tag's centre.
  LandmarkObserver(TagDetector& detector, const boundloc::camera::CameraModel& cam,
                   const boundloc::camera::LandmarkMap& map, bool with_centre = true);

  /// Detects tags in `image` (CV_8UC1, or CV_8UC3 BGR, converted to grey) and
  /// appends to `points` the undistorted image points, with the detector's pixel
  /// bound carried through undistortion, of every landmark in `wanted`
  /// (landmark ids tag*5+k; empty span = every landmark of the map). The image
  /// must have the calibration's size. `points` is replaced; `detections`, if
  /// non-null, receives the kept raw detections. False with `error` set on a bad
  /// image (empty, wrong type or size); unknown tag ids are counted, not errors.
  bool observe(const cv::Mat& image, std::span<const std::int32_t> wanted,
               std::vector<boundloc::camera::ImagePoint>& points, ObserveStats& stats, std::string& error,
               std::vector<TagDetection>* detections = nullptr);

  /// Detects through `roi` (built on this observer's detector; null: the whole frame
  /// always) in the regions of the domain last given to set_domain().
  void use_regions(RoiTagDetector* roi) noexcept { roi_ = roi; }
  /// The domain of the next frames (pose boxes at the frame's time, copied; empty: none).
  void set_domain(std::span<const PoseBox> domain) { domain_.assign(domain.begin(), domain.end()); }
  /// How the last observe() searched the frame (RoiMode::Disabled without regions).
  [[nodiscard]] const RoiFrameStats& roi_stats() const noexcept { return roi_stats_; }

 private:
  TagDetector& detector_;
  const boundloc::camera::CameraModel& cam_;
  const boundloc::camera::LandmarkMap& map_;
  bool with_centre_;
  cv::Mat gray_;
  std::vector<TagDetection> dets_;
  RoiTagDetector* roi_ = nullptr;
  std::vector<PoseBox> domain_;
  RoiFrameStats roi_stats_{RoiMode::Disabled};
};

}  // namespace boundloc::platform::camera
