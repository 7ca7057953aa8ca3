// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// A guaranteed bound on how fast a static landmark's undistorted pixel
/// coordinates can move, for widening image points used away from their frame
/// time (AssemblerConfig::image_rate_px_per_s).
///
/// Derivation. In the camera frame a static point P = (X, Y, Z) moves as
/// dP/dt = -v - w x P (v, w: the camera's linear and angular velocity in its
/// own frame, |v| <= V, |w| <= W). With x = X/Z, y = Y/Z (pinhole motion field):
///   dx/dt = x y wx - (1 + x^2) wy + y wz + (x vz - vx) / Z,
///   dy/dt = (1 + y^2) wx - x y wy - x wz + (y vz - vy) / Z.
/// Cauchy-Schwarz on each term, with the components increasing in |x| and |y|:
///   |dx/dt| <= Bx = W sqrt(X'^2 Y'^2 + (1 + X'^2)^2 + Y'^2) + V sqrt(1 + X'^2) / Z',
///   |dy/dt| <= By = W sqrt(X'^2 Y'^2 + (1 + Y'^2)^2 + X'^2) + V sqrt(1 + Y'^2) / Z',
/// whenever |x| <= X', |y| <= Y' and Z >= Z' > 0; then |du/dt| <= fx Bx, |dv/dt| <= fy By.
/// Depth: dZ/dt = -vz - wx Y + wy X >= -V - W r' Z with r' = sqrt(X'^2 + Y'^2), so
/// by Gronwall Z(t) >= Zmin (1 - W r' |t|) - V |t| for a point at depth >= Zmin at t = 0
/// (the same holds backwards in time). The enlarged box over the age A:
///   X' >= xmax + Bx A,  Y' >= ymax + By A,  Z' <= Zmin (1 - W r' A) - V A.
/// A box (X', Y', Z') with these three inequalities is invariant over |t| <= A
/// (at the first exit time t* < A the point would still be strictly inside it),
/// so the returned rate max(fx Bx, fy By) holds for |t - t_frame| <= A. The box
/// is found by iterating X' <- xmax + Bx(X', Y') A (with a small inflation) from
/// the field of view until the inequalities are verified.
/// A cone also holds, without iteration: the distance rho = |P| changes at most at V
/// and the ray's angle theta off the optical axis at most at W + V / rho, so over
/// the age rho >= rho' = Zmin - V A and theta <= theta' = atan(hypot(xmax, ymax))
/// + W A + V A / rho'; if theta' < pi/2, |x|, |y| <= tan(theta') and Z >= rho' cos(theta').
/// The rates are taken on the box intersected with the cone, or on the cone alone
/// when no box is found. Every bound is rounded outward.
#include <optional>

namespace boundloc::pipeline {

/// Camera, motion and time bounds for image_rate_bound().
struct ImageRateInput {
  double fx_px = 0.0;             ///< focal length along u, pixels (> 0)
  double fy_px = 0.0;             ///< focal length along v, pixels (> 0)
  double x_max = 0.0;             ///< |x| <= x_max: undistorted normalised field of view at the frame time (>= 0)
  double y_max = 0.0;             ///< |y| <= y_max: undistorted normalised field of view at the frame time (>= 0)
  double angular_rate_rps = 0.0;  ///< bound on the norm of the camera's angular velocity, rad/s (>= 0)
  double speed_mps = 0.0;         ///< bound on the speed of the camera's optical centre, m/s (>= 0)
  double min_depth_m = 0.0;       ///< depth (camera z) of every landmark in view at the frame time is >= this, m (> 0)
  double max_age_s = 0.0;         ///< the bound is valid for |t_epoch - t_frame| <= this, s (>= 0)
};

/// A pixel-rate bound and the box it was proved on.
struct ImageRateBound {
  double rate_px_per_s = 0.0;  ///< bound on |du/dt| and |dv/dt| over the age, pixels per second
  double x_max = 0.0;          ///< the point's |x| stays <= this over the age (enlarged field of view)
  double y_max = 0.0;          ///< the point's |y| stays <= this over the age
  double min_depth_m = 0.0;    ///< the point's depth stays >= this over the age, m (> 0)
};

/// Outward-rounded bound on the undistorted pixel velocity of any static landmark
/// that is in the field of view at depth >= min_depth_m at the frame time, valid for
/// every motion within the rate bounds over |t - t_frame| <= max_age_s (see the
/// file comment). Pure, no heap, at most 64 iterations. Empty when an input is
/// out of range or not finite, or when no bound exists over that age (the
/// landmark can reach the camera or 90 degrees off its axis).
[[nodiscard]] std::optional<ImageRateBound> image_rate_bound(const ImageRateInput& in) noexcept;

}  // namespace boundloc::pipeline
