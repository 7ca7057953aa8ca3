// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// AprilTag detection on OpenCV images, without copying the pixels.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "boundloc/camera/landmark_map.hpp"

namespace boundloc::platform::camera {

/// Detector settings. The detector accepts only settings that keep the
/// library's pixel convention and leave the caller's image untouched
/// (validate(): no decimation, which shifts corners by -0.5 px; quad_sigma = 0,
/// since a blur is applied in place). Bounded-error observations need more
/// (validate_bound(): a pixel bound at least the validated minimum for the
/// chosen edge refinement, and tags no smaller than the validated minimum
/// side); LandmarkObserver refuses a detector whose settings fail it.
struct DetectorConfig {
  boundloc::camera::TagFamily family = boundloc::camera::TagFamily::Tag36h11;  ///< tag family to decode
  int nthreads = 1;                                                            ///< detector worker threads (1..8)
  float quad_decimate = 1.0f;                                                  ///< must be <= 1 (no decimation)
  float quad_sigma = 0.0f;            ///< must be 0 (no in-place blur or sharpening)
  bool refine_edges = false;          ///< library edge refinement
  double decode_sharpening = 0.25;    ///< library sharpening of the decoded tag image, 0..1 (helps small tags)
  int max_hamming = 0;                ///< accepted corrected bits (0..2); 0 keeps only exact codes
  float min_decision_margin = 30.0f;  ///< reject weak decodes
  double min_side_px = 20.0;          ///< reject tags whose shortest side is shorter (pixels)
  double border_margin_px = 2.0;      ///< reject tags whose white border comes closer than this to the image edge
  /// Half-width of each corner's pixel box in the distorted image (pixels), at a
  /// right-angled corner: the detector's corner accuracy. A modelling
  /// assumption, measured, not proved; every guarantee downstream holds only
  /// while it holds. Measured: on rendered frames with exact truth (the flight
  /// defaults above, blur <= 2 px, noise <= 8 grey levels, tags >= 20 px) p99
  /// 0.58 px, worst 2.6 px at an oblique corner, all inside the half-widths of
  /// corner_half_widths() (tests/integration/camera/test_rendered.cpp); on the three real photos of
  /// ../shared/data/apriltag-test-images (47 tags) against the library's own
  /// reference detections, with the references' settings (decimate 1, sigma 0,
  /// no refinement, hamming <= 2, no size/margin/border filter), worst 0.139 px
  /// (agreement with the library, not with surveyed corners). The validated
  /// minimum is kMinBoundNoRefinePx (refine_edges = false) or kMinBoundRefinePx
  /// (true). Measure your own camera with `boundloc-corner-accuracy`
  /// (docs/integration-guide.md, section 10).
  double pixel_bound_px = 1.5;

  static constexpr double kMinBoundNoRefinePx =
      1.5;  ///< validated minimum pixel_bound_px without edge refinement, pixels
  static constexpr double kMinBoundRefinePx = 1.0;  ///< validated minimum pixel_bound_px with refine_edges, pixels
  /// Smallest tag side (pixels) for which the bounds above were validated.
  static constexpr double kMinValidatedSidePx = 20.0;

  /// Empty when the detector accepts the settings, else a message naming the setting.
  [[nodiscard]] std::string validate() const;
  /// Empty when corner boxes of +-pixel_bound_px are validated for these
  /// settings (validate() plus bound and side minima), else a message.
  [[nodiscard]] std::string validate_bound() const;
};

/// One detected tag, in the distorted image, OpenCV pixel convention (pixel
/// centres at integers): the library's p[i] - 0.5 and c - 0.5.
struct TagDetection {
  std::uint32_t id = 0;                               ///< decoded tag id
  int hamming = 0;                                    ///< bits corrected in the decode
  float decision_margin = 0.0f;                       ///< library decode quality (higher is more certain)
  std::array<std::array<double, 2>, 4> corners_px{};  ///< library order: (-1,+1), (+1,+1), (+1,-1), (-1,-1)
  std::array<double, 2> centre_px{};                  ///< tag centre (u column, v row), pixels
  double min_side_px = 0.0;                           ///< shortest side of the corner quad, pixels
};

/// Counts of detections dropped by the filters of DetectorConfig (since creation).
struct DetectorCounters {
  std::uint64_t frames = 0 /**< images processed by detect() */,
                detections = 0 /**< raw library detections, before the filters */,
                dropped_hamming = 0 /**< over max_hamming */, dropped_margin = 0 /**< under min_decision_margin */,
                dropped_small = 0 /**< shortest side under min_side_px */,
                dropped_border = 0;  ///< white border closer than border_margin_px to the image edge
};

/// One AprilTag detector with its own family object; not thread-safe (one per thread).
class TagDetector {
 public:
  /// Creates a detector; nullptr with `error` set if the settings are refused or the library fails.
  static std::unique_ptr<TagDetector> create(const DetectorConfig& config, std::string& error);
  ~TagDetector();
  TagDetector(const TagDetector&) = delete;
  TagDetector& operator=(const TagDetector&) = delete;

  /// Detects tags in an 8-bit grey image (CV_8UC1, any row stride, not
  /// modified, not copied). `out` is replaced. False with `error` set on a bad image.
  bool detect(const cv::Mat& gray, std::vector<TagDetection>& out, std::string& error);

  /// The settings the detector was created with.
  [[nodiscard]] const DetectorConfig& config() const noexcept { return config_; }
  /// Counts since creation.
  [[nodiscard]] const DetectorCounters& counters() const noexcept { return counters_; }
  /// The family's outer square (white border included) over its black square (tag36h11: 1.25).
  [[nodiscard]] double border_scale() const noexcept;

 private:
  TagDetector() = default;
  struct Lib;
  DetectorConfig config_;
  DetectorCounters counters_;
  std::unique_ptr<Lib> lib_;
};

}  // namespace boundloc::platform::camera
