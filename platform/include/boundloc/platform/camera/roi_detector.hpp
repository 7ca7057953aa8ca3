// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// AprilTag detection in guaranteed regions of interest: from a pose domain (already
/// carried to the frame's time, boundloc::camera::dilate_pose_box) each tag of the map is
/// projected to a pixel rectangle that holds its image whenever the bounds hold
/// (boundloc::camera::tag_pixel_rect); the detector runs only on those rectangles, widened
/// by the margin AprilTag needs, aligned to its 4-pixel threshold tiles and clamped to the
/// image; overlapping crops are merged into their bounding box when that searches no more
/// pixels. A domain of several boxes gives each tag the hull's rectangle met with the union
/// of the boxes' rectangles. A predicted tag is taken from the crop holding its own crop
/// only. Detections are mapped back to full-frame pixels.
///
/// The whole frame is searched instead when there is no domain, every
/// `full_frame_every`-th frame (tags newly in view: a tag outside the map is never
/// predicted), when a rectangle cannot be bounded, when the regions would cover most of
/// the frame, and, in the same frame, when a tag predicted well inside the image is not
/// found in its region (then the frame's detections are the whole frame's).
///
/// Why the corners are those of the whole frame: with no decimation and no blur, the
/// library's threshold at a pixel depends on the 4x4 tile holding it and its 8
/// neighbouring tiles, and segmentation, quad fitting, edge refinement and decoding read
/// pixels near the quad; a crop whose origin is on the tile grid and which keeps
/// `margin_px` (>= 2 tiles) of image around the tag's white border sees the same pixels,
/// tiles and components around the tag. The corners then differ only by the rounding of
/// the library's single-precision quad fit in shifted coordinates (tested on real
/// photographs: within 1e-4 px, float precision at 1000 px).

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "boundloc/camera/camera_model.hpp"
#include "boundloc/camera/landmark_map.hpp"
#include "boundloc/camera/tag_roi.hpp"
#include "boundloc/platform/camera/tag_detector.hpp"
#include "boundloc/problem.hpp"

namespace boundloc::platform::camera {

/// Settings of RoiTagDetector.
struct RoiConfig {
  bool enabled = true;        ///< false: always the whole frame
  int full_frame_every = 10;  ///< every N-th frame the whole frame (1: always; 0: only the other fallbacks)
  int margin_px = 16;         ///< image kept around each predicted rectangle, pixels (>= 8: two tiles)
  /// Whole frame when the merged regions cover more than this fraction of it.
  double max_area_fraction = 0.75;
  boundloc::camera::TagRoiSettings projection{};  ///< border_scale is set from the detector's family
  /// Empty when valid, else a message naming the setting.
  [[nodiscard]] std::string validate() const;
};

/// Why a frame was searched whole, or not.
enum class RoiMode : std::uint8_t {
  Disabled,   ///< RoiConfig::enabled is false
  NoDomain,   ///< no domain given
  Periodic,   ///< the full_frame_every-th frame
  Unbounded,  ///< a tag's rectangle could not be bounded
  Large,      ///< the regions would cover more than max_area_fraction of the frame
  Regions,    ///< regions only
  Missing,    ///< regions, then the whole frame: a predicted tag was not found
};
/// Short lower-case name ("regions", "no_domain").
[[nodiscard]] const char* to_string(RoiMode m) noexcept;

/// What one frame did.
struct RoiFrameStats {
  RoiMode mode = RoiMode::NoDomain;  ///< how the frame was searched
  std::size_t predicted = 0;         ///< tags of the map whose rectangle meets the image
  std::size_t regions = 0;           ///< crops searched (after merging)
  double area_fraction = 0.0;        ///< pixels searched in regions / frame pixels
  /// Predicted, expected in view, and no detection of their id centred in their rectangle.
  std::size_t missing = 0;
  /// Missing tags whose id the whole-frame search of a Missing frame found: each one is a
  /// region that failed (the domain or a bound did not hold, or the tag moved in the map).
  std::size_t recovered = 0;
};

/// Counters over the detector's life (part of the interface).
struct RoiCounters {
  std::uint64_t frames = 0 /**< frames given to detect() */, region_frames = 0 /**< frames searched in regions only */,
                full_frames = 0 /**< frames searched whole (any reason) */,
                missing_frames = 0 /**< frames searched again whole for a missing tag */,
                recovered = 0;  ///< tags found whole after their region missed them (see RoiFrameStats)
};

/// The regions of one frame (planning only; no image needed).
struct RoiPlan {
  RoiMode mode = RoiMode::NoDomain;  ///< Regions, or why the whole frame
  std::vector<cv::Rect> crops;       ///< merged, aligned, clamped crops (Regions)
  /// Predicted tags: id and the rectangle (before the margin) of each; `expected` when
  /// the rectangle lies inside the image by the detector's border margin.
  struct Tag {
    std::uint32_t id = 0;              ///< tag id of the map
    boundloc::camera::PixelRect rect;  ///< where its outer square is, distorted pixels
    bool expected = false;             ///< rect inside the image by the border margin
    int crop = -1;                     ///< index of the crop that holds its own crop and margin (-1: none)
  };
  std::vector<Tag> tags;       ///< the tags whose rectangle meets the image
  double area_fraction = 0.0;  ///< crop pixels / frame pixels
};

/// A TagDetector driven by pose domains. Holds references (they must outlive it); one per thread.
class RoiTagDetector {
 public:
  /// `cam` must have passed check_injective(); `mount` gives R_cam_robot, t_cam_robot.
  RoiTagDetector(TagDetector& detector, const boundloc::camera::CameraModel& cam, const Camera& mount,
                 const boundloc::camera::LandmarkMap& map, const RoiConfig& config);

  /// Plans the regions for a domain (pose boxes at the frame's time; empty: no domain).
  void plan(std::span<const PoseBox> domain, RoiPlan& out) const;

  /// Detects tags of `gray` (CV_8UC1, the calibration's size) in the regions of `domain`,
  /// or the whole frame (see the file comment); `out` is replaced, in full-frame pixels.
  /// Advances the frame count. False with `error` on a bad image.
  bool detect(const cv::Mat& gray, std::span<const PoseBox> domain, std::vector<TagDetection>& out,
              RoiFrameStats& stats, std::string& error);

  /// The settings.
  [[nodiscard]] const RoiConfig& config() const noexcept { return config_; }
  /// Counts since creation.
  [[nodiscard]] const RoiCounters& counters() const noexcept { return counters_; }

 private:
  TagDetector& det_;
  const boundloc::camera::CameraModel& cam_;
  Camera mount_;
  const boundloc::camera::LandmarkMap& map_;
  RoiConfig config_;
  RoiCounters counters_;
  std::uint64_t frame_ = 0;
  RoiPlan plan_;
  std::vector<TagDetection> crop_dets_;
  mutable std::vector<cv::Rect> tag_crops_;  // plan()'s per-tag crops before merging (reused)
};

}  // namespace boundloc::platform::camera
