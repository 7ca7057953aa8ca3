// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Campaigns over rendered frames: detection rate, corner errors against the
/// exact truth, and coverage of the bounded image points. Used by the tests
/// (few frames) and by `boundloc-camera-eval` (many frames, prints figures).

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "boundloc/camera/camera_model.hpp"
#include "boundloc/camera/landmark_map.hpp"
#include "boundloc/platform/camera/tag_detector.hpp"
#include "boundloc/sim/frame_renderer.hpp"

namespace boundloc::sim {

/// A random camera pose that sees `tag`: from a distance in [d_min, d_max] m,
/// within max_angle_rad of the tag's normal, looking near it with a random
/// roll (all corner orientations) and an offset that keeps it in view.
CameraPose random_view_of(const boundloc::camera::TagSurvey& tag, const boundloc::camera::CameraModel& cam,
                          double d_min, double d_max, double max_angle_rad, std::mt19937_64& rng);

/// Campaign settings.
struct EvalSettings {
  int frames = 50;
  std::uint64_t seed = 1;
  double d_min_m = 0.8, d_max_m = 4.0;
  double max_angle_rad = 1.0;
  /// Image formation is drawn per frame within these ranges.
  double blur_max_px = 1.0, noise_max = 4.0, gain_min = 0.6, gain_max = 1.3, gradient_max = 0.4;
  /// A tag must be detected when in view, at least this large and this frontal.
  double must_min_side_px = 24.0, must_max_angle_rad = 1.05, must_border_px = 4.0;
  /// When set, frames with a miss or an uncovered point are written there as PNG.
  std::string dump_dir;
};

/// Campaign outcome.
struct EvalResult {
  int frames = 0;
  int must_detect = 0, must_detected = 0;  ///< visible tags that must be found, and how many were
  int detected = 0;                        ///< detections kept by the detector (any size)
  int wrong_id = 0;                        ///< detections whose id was not rendered in view
  std::vector<double> corner_err_px;       ///< |detected - true| per corner of matched detections
  int points = 0, points_covered = 0;      ///< observer points and how many contain the truth
  int corner_points = 0, corner_covered = 0, centre_points = 0, centre_covered = 0;
  std::vector<double> worst_excess_px;                    ///< per uncovered point: distance outside its interval
  double corner_width_sum = 0.0, centre_width_sum = 0.0;  ///< sums of the u-interval widths, pixels
  double detect_ms_total = 0.0, render_ms_total = 0.0;
  std::vector<std::string> failures;  ///< first few misses, for messages
};

/// Renders `settings.frames` views of random tags of `map` through `cam` and
/// evaluates detector `config` on them (observations via LandmarkObserver).
EvalResult evaluate_rendered(const boundloc::camera::CameraModel& cam, const boundloc::camera::LandmarkMap& map,
                             const boundloc::platform::camera::DetectorConfig& config, const EvalSettings& settings);

/// Percentile (0..100) of a sample (copy sorted); 0 for an empty sample.
double percentile(std::vector<double> v, double p);

}  // namespace boundloc::sim
