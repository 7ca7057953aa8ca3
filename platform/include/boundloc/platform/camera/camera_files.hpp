// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Loading the camera calibration and the landmark map file.

#include <cstddef>
#include <string>
#include <string_view>

#include "boundloc/camera/camera_model.hpp"
#include "boundloc/camera/landmark_map.hpp"

namespace boundloc::platform::camera {

/// Largest calibration text accepted (a calibration is a few hundred bytes).
inline constexpr std::size_t kMaxCalibrationBytes = 64 * 1024;

/// Reads a camera calibration from text, in any of the forms calibration tools
/// write: OpenCV FileStorage YAML (`%YAML:1.0`, `!!opencv-matrix` maps), the ROS
/// camera_info YAML, JSON, and OpenCV FileStorage XML (`<opencv_storage>`). The
/// keys: `camera_matrix` (3x3, zero skew), `distortion_coefficients` (4, 5, 8, 12
/// or 14 values; only k1 k2 p1 p2 k3 may be non-zero), `image_width`,
/// `image_height`; others are ignored. A matrix is a `{rows, cols, data}` map, a
/// list of numbers or a list of rows. Checks the model and proves the distortion
/// injective over the image (CameraModel::check_injective()). On any error: false,
/// and a message naming `name`, the line and the field. Bounded time on any input;
/// never throws except std::bad_alloc.
bool parse_calibration(std::string_view text, std::string_view name, boundloc::camera::CameraModel& out,
                       std::string& error);

/// Reads a calibration file (at most kMaxCalibrationBytes) with parse_calibration().
bool load_calibration(const std::string& path, boundloc::camera::CameraModel& out, std::string& error);

/// The calibration as OpenCV FileStorage YAML text (17 significant digits: parse_calibration() reads it back exactly).
std::string format_calibration(const boundloc::camera::CameraModel& cam);

/// Writes format_calibration() to a file.
bool save_calibration(const std::string& path, const boundloc::camera::CameraModel& cam, std::string& error);

/// Reads a `boundloc-landmarks 1` file (at most 1 MiB); the message names the file, line and reason.
bool load_landmark_map(const std::string& path, boundloc::camera::LandmarkMap& out, std::string& error);

}  // namespace boundloc::platform::camera
