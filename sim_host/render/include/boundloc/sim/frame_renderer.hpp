// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Synthetic camera frames of AprilTags with exactly known corners.
///
/// Tags are real bitmaps built from the AprilTag library's family codes
/// (tag36h11_create()), placed in W with the landmark map's tag frame
/// (x right, y down, z into the tag), and ray-cast per sample: each
/// sample of a pixel (supersampled n x n) is undistorted through the lens
/// model, intersected with the tag plane and given the colour of the tag
/// cell it hits. Lighting (gain, offset, a linear gradient), Gaussian blur
/// and sensor noise follow. Pixel centres are at integers (OpenCV), so the
/// truth is CameraModel::project_distorted() of the tag's corners.

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "boundloc/camera/camera_model.hpp"
#include "boundloc/camera/landmark_map.hpp"

namespace boundloc::sim {

using Mat3 = std::array<std::array<double, 3>, 3>;
using Vec3 = std::array<double, 3>;

/// Camera pose: X_c = R_cam_w * X_w + t_cam_w.
struct CameraPose {
  Mat3 R_cam_w{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  Vec3 t_cam_w{};
};

/// Image formation settings.
struct RenderSettings {
  int supersample = 4;    ///< samples per pixel side (1..8)
  double black = 25.0;    ///< albedo of the black cells (0..255 scale)
  double white = 225.0;   ///< albedo of the white cells
  double gain = 1.0;      ///< lighting gain
  double offset = 0.0;    ///< lighting offset (grey levels)
  double gradient = 0.0;  ///< relative gain change across the image width (e.g. 0.3)
  double gradient_angle_rad = 0.0;
  double blur_sigma_px = 0.0;  ///< optical blur (Gaussian), 0 = none
  double noise_sigma = 0.0;    ///< sensor noise, grey levels
  std::uint64_t seed = 1;      ///< noise seed
};

/// The truth for one tag of a frame.
struct TagTruth {
  std::uint32_t id = 0;
  std::array<std::array<double, 2>, 4> corners_px{};      ///< distorted image, library corner order
  std::array<std::array<double, 2>, 4> corners_und_px{};  ///< undistorted pinhole image
  std::array<double, 2> centre_und_px{};
  bool front_facing = false;
  bool in_view = false;         ///< the whole tag, white border included, is inside the image
  double border_px = 0.0;       ///< distance of the white border's corners to the image edge (if in_view)
  double min_side_px = 0.0;     ///< shortest side of the black square (distorted image)
  double view_angle_rad = 0.0;  ///< angle between the tag normal and the ray to the camera
};

/// Renders frames for one camera; holds the undistortion map of its pixel lattice.
class FrameRenderer {
 public:
  /// `cam` must have passed check_injective(). Builds the tag bitmaps of the
  /// map's family from the AprilTag library (tag36h11 only for now).
  FrameRenderer(const boundloc::camera::CameraModel& cam, boundloc::camera::TagFamily family);

  /// False if the family is unsupported or the lens map could not be built.
  [[nodiscard]] bool ok() const noexcept { return ok_; }
  [[nodiscard]] const std::string& error() const noexcept { return error_; }

  /// Renders the tags of `tags` seen from `pose` into `out` (CV_8UC1) and
  /// fills `truth` with one entry per front-facing tag in front of the camera.
  void render(const CameraPose& pose, std::span<const boundloc::camera::TagSurvey> tags, const RenderSettings& s,
              cv::Mat& out, std::vector<TagTruth>& truth) const;

  /// The family's bitmap of one id, total_width x total_width cells (255 = white).
  [[nodiscard]] cv::Mat bitmap(std::uint32_t id) const;

 private:
  boundloc::camera::CameraModel cam_;
  int cells_ = 10;                     // total width in cells
  int black_cells_ = 8;                // width at the black border (tag size)
  std::vector<std::uint8_t> bitmaps_;  // ncodes * cells * cells
  std::uint32_t ncodes_ = 0;
  cv::Mat lattice_x_, lattice_y_;  // undistorted normalised coords at pixel corners, (H+1) x (W+1)
  bool ok_ = false;
  std::string error_;
};

/// Camera pose looking from `eye` at `target` with world `up` (camera y = down).
[[nodiscard]] CameraPose look_at(const Vec3& eye, const Vec3& target, const Vec3& up);

}  // namespace boundloc::sim
