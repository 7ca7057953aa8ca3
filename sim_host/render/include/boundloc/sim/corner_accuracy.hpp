// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// The detector's corner accuracy measured on an integrator's own images
/// against reference corners (`boundloc-corner-accuracy`).
///
/// Reference file (one per image, `IMAGE.txt` beside `IMAGE.jpg`; the format of
/// the AprilTag library's test data): one tag per line,
///
///     ID, (u0 v0), (u1 v1), (u2 v2), (u3 v3)
///
/// the four corners in the library's order, in the library's pixel convention
/// (the centre of the top-left pixel at (0.5, 0.5); boundloc's TagDetection is
/// that minus 0.5). Blank lines and lines starting with `#` are skipped.
///
/// Error of a corner: the larger of |du| and |dv| (the library's corner box is
/// per coordinate). Angle-normalised error: that times sqrt(1 - |cos theta|)
/// at the corner's image angle theta, the quantity that pixel_bound_px bounds
/// (corner_half_widths() divides b by that factor).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "boundloc/platform/camera/tag_detector.hpp"

namespace boundloc::sim {

/// One reference tag.
struct ReferenceTag {
  std::uint32_t id = 0;                      ///< tag id
  std::array<std::array<double, 2>, 4> p{};  ///< corners, library convention (pixel centres at +0.5)
  std::size_t line = 0;                      ///< 1-based line in its file
};

/// Parses a reference text; false with `error` naming the line on a malformed one.
bool parse_reference_tags(const std::string& text, std::vector<ReferenceTag>& out, std::string& error);

/// The match of one reference tag.
struct TagAccuracy {
  ReferenceTag ref;                  ///< the reference
  bool matched = false;              ///< a detection of the same id was found
  double worst_px = 0.0;             ///< largest corner coordinate error
  double worst_normalised_px = 0.0;  ///< largest angle-normalised corner error
};

/// Accuracy of one image.
struct ImageAccuracy {
  std::string name;               ///< image path as given
  std::size_t detections = 0;     ///< tags the detector kept
  std::vector<TagAccuracy> tags;  ///< one per reference tag
};

/// Detects the tags of `gray` and matches reference tags to detections of the
/// same id, best pairs first, each used once; a pair whose worst corner error
/// exceeds half the reference's shortest side is not a match (another tag).
bool measure_image(platform::camera::TagDetector& det, const cv::Mat& gray, const std::vector<ReferenceTag>& ref,
                   ImageAccuracy& out, std::string& error);

}  // namespace boundloc::sim
