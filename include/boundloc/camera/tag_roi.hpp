// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Guaranteed regions of interest for tag detection: from a pose domain (dilated by the
/// motion bounds over the time since it held) to a rectangle of distorted pixels that
/// contains the image of a surveyed tag, black square and white border, whenever the
/// bounds hold. Pure; no heap, bounded work.
///
/// How the rectangle is an enclosure (project_box, tag_pixel_rect):
/// - The tag's outer square is cut into patches; each patch's world box encloses every
///   point of it for any centre and orientation within the survey bounds (the argument of
///   tag_landmarks(): a rotation by at most theta moves a point at distance r by <= r theta).
/// - World box -> camera frame in outward-rounded interval arithmetic over the pose box
///   (R_wr = Rz(yaw) Ry(pitch) Rx(roll); interval sin and cos are rigorous).
/// - Camera frame -> normalised: points with Z <= 0, or outside the cone |X|, |Y| <= t Z
///   (t = fov_half_width), are not imaged; so the imaged part has Z >= max(mig X, mig Y) / t
///   (rounded down), which cuts a box straddling the camera plane beside the camera; then
///   x = X / Z, y = Y / Z needs Z > 0 on the whole box, else the piece is Unbounded. The normalised box is cut to the proved
///   field-of-view square T = [-t, t]^2: every point of the domain square S whose distorted
///   pixel is in the image lies in T (CameraModel::check_injective()), and points outside S
///   are taken as not imaged (the lens model's validity, the same assumption as undistortion).
/// - Normalised -> distorted pixels: CameraModel::distort_box(), the interval extension of the
///   distortion polynomial met with its mean-value form. An interval extension encloses the
///   range of a polynomial over a box whether or not it is monotone there, so the folds of
///   the distortion need no special case; rounding is outward.
/// - The rectangle of a tag is the hull over patches and over pieces of the pose box (its
///   x, y and yaw are cut into pieces: the union of the pieces is the box), clamped to the image.

#include <cstdint>
#include <span>

#include "boundloc/camera/camera_model.hpp"
#include "boundloc/camera/landmark_map.hpp"
#include "boundloc/problem.hpp"

namespace boundloc::camera {

/// A closed rectangle of distorted pixels, OpenCV convention (pixel centres at integers).
struct PixelRect {
  double u_lo = 0.0 /**< first column, pixels */, u_hi = -1.0 /**< last column, pixels */,
         v_lo = 0.0 /**< first row, pixels */, v_hi = -1.0;  ///< last row, pixels
  /// True when no pixel position lies in it (the default).
  [[nodiscard]] bool is_empty() const noexcept { return !(u_lo <= u_hi && v_lo <= v_hi); }
  /// True when (u, v) lies in it.
  [[nodiscard]] bool contains(double u_px, double v_px) const noexcept {
    return u_lo <= u_px && u_px <= u_hi && v_lo <= v_px && v_px <= v_hi;
  }
  /// Sets this to the hull of this and b (an empty operand is ignored).
  void unite(const PixelRect& b) noexcept;
};

/// Motion bounds used to carry a domain to a later frame (the assembler's, AssemblerConfig).
struct RoiMotion {
  double max_speed_mps = 0.0;           ///< bound on the horizontal speed, m/s
  double max_vertical_speed_mps = 0.0;  ///< bound on |dz/dt|, m/s
  double max_angular_rate_rps = 0.0;    ///< bound W on the norm of the body angular velocity, rad/s
};

/// Widens a pose box to every pose reachable within dt_s under m: x, y by max_speed dt, z
/// by max_vertical_speed dt, pitch by W dt, roll and yaw by W dt / cos(pitch) over the
/// widened pitch (|roll'|, |yaw'| <= W / cos pitch). False (out untouched) on a negative or
/// non-finite dt or bound, an empty box, or a widened pitch that may reach +-pi/2.
[[nodiscard]] bool dilate_pose_box(const PoseBox& in, const RoiMotion& m, double dt_s, PoseBox& out) noexcept;

/// Outcome of project_box() and tag_pixel_rect().
enum class RoiStatus : std::uint8_t {
  Outside,    ///< proved not imaged from any pose of the box
  Inside,     ///< the rectangle is written
  Unbounded,  ///< no bound (a piece straddles the camera plane, bad input): use the whole frame
};

/// Enclosure of the distorted pixel of every point of the world box p_w seen from every
/// pose of `pose` through the camera mounted by `mount` (its R_cam_robot, t_cam_robot) with
/// the lens `cam` (check_injective() passed). Inside: u_px, v_px written, cut to the image.
[[nodiscard]] RoiStatus project_box(const CameraModel& cam, const Camera& mount, const PoseBox& pose, const Box3& p_w,
                                    Interval& u_px, Interval& v_px) noexcept;

/// Resolution of tag_pixel_rect(); work is tag_splits^2 * xy_splits^2 * yaw_splits projections.
struct TagRoiSettings {
  double border_scale = 1.25;  ///< outer square over black square (tag36h11: 10 / 8)
  int tag_splits = 2;          ///< patches per side of the outer square (1..8)
  int xy_splits = 1;           ///< pieces of the pose box's x and of its y (1..8)
  int yaw_splits = 2;          ///< pieces of the pose box's yaw (1..16)
};

/// Rectangle of distorted pixels holding the image of the tag's outer square (black square
/// and white border) from every pose of `pose`, whenever the tag is within its survey
/// bounds (file comment). Outside: no patch can be imaged; Unbounded: some patch has no bound.
[[nodiscard]] RoiStatus tag_pixel_rect(const CameraModel& cam, const Camera& mount, const TagSurvey& tag,
                                       const PoseBox& pose, const TagRoiSettings& s, PixelRect& out) noexcept;

/// The same for the union of `boxes` (a subpaving's boxes): the rectangle of their hull
/// (hull_settings) met with the hull of the boxes' own rectangles (box_settings); both hold
/// the tag's image, so their intersection does. The hull's status when a box is Unbounded;
/// Outside when the hull or every box is. Work: one tag_pixel_rect() per box, plus the hull's.
[[nodiscard]] RoiStatus tag_pixel_rect(const CameraModel& cam, const Camera& mount, const TagSurvey& tag,
                                       std::span<const PoseBox> boxes, const TagRoiSettings& hull_settings,
                                       const TagRoiSettings& box_settings, PixelRect& out) noexcept;

}  // namespace boundloc::camera
