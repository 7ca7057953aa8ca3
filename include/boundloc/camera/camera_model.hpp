// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Pinhole camera with OpenCV's plumb-bob lens distortion, and a rigorous
/// enclosure of undistorted points for a box of distorted pixels.
///
/// Model (OpenCV, pixel centres at integers): for a normalised undistorted
/// point (x, y), r2 = x^2 + y^2, L = 1 + k1 r2 + k2 r2^2 + k3 r2^3,
///   xd = x L + 2 p1 x y + p2 (r2 + 2 x^2),  yd = y L + p1 (r2 + 2 y^2) + 2 p2 x y,
///   u = fx xd + cx, v = fy yd + cy.
/// The undistorted image uses the same fx, fy, cx, cy (u = fx x + cx).
///
/// How the pixel bound is carried through undistortion (undistort_box): the
/// distorted pixel box is mapped to normalised coordinates in interval
/// arithmetic, giving a box Y. With x~ the numerical inverse of Y's centre and
/// M ~ J(x~)^-1, the Krawczyk operator
///   K(X) = x~ - M (D(x~) - Y) + (I - M J(X)) (X - x~)
/// is evaluated in outward-rounded interval arithmetic, J(X) being the
/// interval Jacobian of D over X. When K(X) lies in the interior of X, every
/// y in Y has exactly one preimage in X and all of them lie in K(X) (Krawczyk's
/// theorem); X is grown from a first guess until that holds, then tightened
/// by X <- K(X). Preimages outside X are excluded by check_injective(): D is
/// injective on the square S of half-width `domain_half_width` when the
/// symmetric part of J is positive definite on it (checked with intervals on
/// a grid at initialisation); the result is also required to lie in that
/// domain. Hence the returned box contains the true undistorted point of every
/// distorted point in the input box, rounding included.
///
/// The field of view (check_injective): with R the image rectangle in distorted
/// pixels and T = [-t, t]^2 (t = `fov_half_width`, S = [-1.1 t, 1.1 t]^2), it
/// proves in interval arithmetic that D maps the whole boundary of T outside R
/// (each side in 64 pieces, bisected up to 8 times until the piece's interval
/// image misses R: an enclosure of every point, not samples) and one point of
/// T into R. D is injective on S, so D(boundary T) is a Jordan curve, R (connected,
/// disjoint from it) lies inside it, and every x in S with D(x) in R lies in T.
/// A sampled border (65 points per side) is only the first guess of t.

#include <array>
#include <cstdint>
#include <string_view>

#include "boundloc/interval.hpp"

namespace boundloc::camera {

/// Why a camera model was refused.
enum class CameraError : std::uint8_t { Ok, BadIntrinsics, BadDistortion, BadSize, NotInjective };
/// Short English text of a CameraError.
[[nodiscard]] std::string_view camera_error_text(CameraError e) noexcept;

/// Intrinsics and plumb-bob distortion (k1, k2, p1, p2, k3: OpenCV's order).
struct CameraModel {
  double fx = 0 /**< focal length along x (columns), pixels */, fy = 0 /**< focal length along y (rows), pixels */,
         cx = 0 /**< principal point column, pixels */, cy = 0;     ///< principal point row, pixels
  std::array<double, 5> dist{};                                     ///< k1, k2, p1, p2, k3
  std::uint32_t width = 0 /**< image width, pixels */, height = 0;  ///< image height, pixels
  /// Half-width, in normalised undistorted coordinates, of the square on which
  /// D is proved injective; set by check_injective(), 0 before.
  double domain_half_width = 0.0;
  /// Half-width t of the proved field-of-view box: every x in the domain square
  /// whose distorted pixel lies in the image lies in [-t, t]^2 (file comment);
  /// domain_half_width = 1.1 t. Set by check_injective(), 0 before.
  double fov_half_width = 0.0;

  /// True when all distortion coefficients are zero.
  [[nodiscard]] bool is_pinhole() const noexcept {
    for (double k : dist)
      if (k != 0.0) return false;
    return true;
  }
  /// Checks values (finite, f > 0, size > 0), proves the field-of-view box
  /// and D injective over it with a 10 % margin (file comment); sets
  /// fov_half_width and domain_half_width. Init-time, bounded work: at most 12
  /// candidate boxes of 4 x 64 x 2^9 interval evaluations, and a 48 x 48 grid.
  [[nodiscard]] CameraError check_injective() noexcept;

  /// Distortion of a normalised point (double, not rigorous: for simulation and guesses).
  void distort_normalized(double x, double y, double& xd, double& yd) const noexcept;
  /// Projects a camera-frame point to distorted pixels; false if z <= 0.
  [[nodiscard]] bool project_distorted(const std::array<double, 3>& X_c, double& u_px, double& v_px) const noexcept;
  /// Numerical undistortion (Newton, at most 30 steps) of a distorted pixel to
  /// normalised coordinates; false if it does not converge.
  [[nodiscard]] bool undistort_normalized(double u_px, double v_px, double& x, double& y) const noexcept;

  /// Rigorous enclosure of the distorted pixels u = fx xd + cx, v = fy yd + cy of every
  /// normalised undistorted point of the box x * y: the interval extension of the
  /// distortion polynomial (it encloses the range over the box, monotone or not) met with
  /// its mean-value form, in outward-rounded arithmetic. False for an empty or unbounded box.
  [[nodiscard]] bool distort_box(const Interval& x, const Interval& y, Interval& u_px, Interval& v_px) const noexcept;

  /// Rigorous enclosure of the undistorted pixel coordinates of every point
  /// of the distorted pixel box u_px x v_px (see file comment). Needs
  /// check_injective() to have succeeded (a pinhole camera: the identity,
  /// also only inside the domain). Returns false (outputs untouched)
  /// when the box cannot be enclosed: it leaves the proved domain, or the
  /// Krawczyk test fails within a bounded number (12) of growth steps.
  [[nodiscard]] bool undistort_box(const Interval& u_px, const Interval& v_px, Interval& und_u_px,
                                   Interval& und_v_px) const noexcept;
};

}  // namespace boundloc::camera
