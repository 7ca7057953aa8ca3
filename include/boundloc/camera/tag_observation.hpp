// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// From one detected tag (four distorted corner pixels) to bounded-error
/// undistorted image points of its corners and centre. Pure; no heap.
///
/// What is proved and what is assumed: given the detector's corner accuracy
/// b (`pixel_bound_px`: every detected corner within b per coordinate of the
/// corner of the detector's straight-edge model, at a right angle), the
/// half-widths, the curvature allowance and the undistortion below are
/// rigorous (interval arithmetic over whole edges, outward rounding). b itself
/// is a modelling assumption, measured on images, not a theorem: see
/// platform::camera::DetectorConfig::pixel_bound_px for what was measured, and
/// `boundloc-corner-accuracy` to measure it for your camera.

#include <array>
#include <cstdint>
#include <span>

#include "boundloc/camera/camera_model.hpp"
#include "boundloc/camera/image_point.hpp"

namespace boundloc::camera {

/// Corner pixels of one detection in the distorted image, OpenCV convention
/// (pixel centres at integers: the AprilTag library's p[i] minus 0.5 when
/// quad_decimate <= 1), in the library's corner order.
struct TagCorners {
  std::uint32_t tag_id = 0;                           ///< decoded tag id
  std::array<std::array<double, 2>, 4> corners_px{};  ///< four corners (u column, v row), distorted pixels
};

/// Outcome of tag_image_points() and corner_half_widths().
enum class TagPointsStatus : std::uint8_t { Ok, BadInput, BadGeometry, UndistortFailed, NoCentre, CapacityFull };

/// Upper bound, in distorted pixels, of the sagitta of the image of the
/// straight undistorted edge between two detected corners a and b: the largest
/// distance from the chord a-b of D(x), x on the segment between the numerical
/// undistortions of a and b (their residual is inside the bound). Along the
/// segment, the distance times |a-b| is a polynomial of degree 7 in the edge
/// parameter t; its coefficients are computed in interval arithmetic, [0, 1] is
/// cut into 16 pieces and each piece enclosed by the Taylor expansion at its
/// midpoint, so the bound covers every point of the edge, rounding included.
/// 0 for a pinhole camera; false if an end cannot be undistorted.
[[nodiscard]] bool edge_sagitta_bound(const CameraModel& cam, const std::array<double, 2>& a,
                                      const std::array<double, 2>& b, double& sagitta_px) noexcept;

/// Extra half-width, per corner, for lens curvature: the detector fits straight
/// lines to edges that the lens bends, which moves the corners. With s_a, s_b
/// the sagitta bounds (edge_sagitta_bound) of the two edges at corner k and
/// theta its angle in the image, allowance_k = (s_a + s_b) / sin(theta)
/// (a least-squares line through an arc of sagitta s lies within 2s/3 of the
/// chord; the corner moves by the two lines' offsets over sin theta), rounded
/// up. Zero for a pinhole camera. False if a corner cannot be undistorted or
/// an angle is below ~12 degrees.
[[nodiscard]] bool curvature_allowance(const TagCorners& det, const CameraModel& cam,
                                       std::array<double, 4>& allowance_px) noexcept;

/// Half-width of each corner's pixel box. The detector's bound b holds at a
/// right-angled corner, where it is the error of two edge lines crossing at
/// 90 degrees; two lines with the same perpendicular errors crossing at angle
/// theta move their intersection by up to 1 / sqrt(1 - |cos theta|) times more,
/// so half_width_k = b / sqrt(1 - |cos theta_k|) + curvature_allowance_k,
/// evaluated in outward-rounded interval arithmetic (an upper bound).
/// b itself is a modelling assumption (the detector's corner accuracy,
/// measured, not proved: see DetectorConfig::pixel_bound_px and the
/// integration guide's "Corner accuracy" section). BadGeometry for a
/// degenerate quad or a corner sharper than ~16 degrees, UndistortFailed if a
/// corner cannot be undistorted; Ok otherwise.
[[nodiscard]] TagPointsStatus corner_half_widths(const TagCorners& det, double pixel_bound_px, const CameraModel& cam,
                                                 std::array<double, 4>& half_width_px) noexcept;

/// Writes the image points of a tag: each corner's box, of the half-width of
/// corner_half_widths(), is carried through undistortion (CameraModel::undistort_box); the centre, if
/// `with_centre`, is enclosed by intersecting the diagonals of the corner boxes
/// in interval arithmetic (the pinhole image of the centre of a square is the
/// intersection of the diagonals of its image), kept inside the corners' hull.
/// Writes 4 or 5 points to out[0..n); n_out is how many. A failed centre alone
/// gives NoCentre with the 4 corners written. Needs out.size() >= 5 when with_centre.
[[nodiscard]] TagPointsStatus tag_image_points(const TagCorners& det, double pixel_bound_px, const CameraModel& cam,
                                               bool with_centre, std::span<ImagePoint> out,
                                               std::size_t& n_out) noexcept;

/// Interval enclosure of the intersection of segments p0-p2 and p1-p3, each
/// point given as a box (u, v); false if the diagonals may be parallel.
[[nodiscard]] bool diagonal_intersection(const std::array<Interval, 4>& u, const std::array<Interval, 4>& v,
                                         Interval& cu, Interval& cv) noexcept;

}  // namespace boundloc::camera
