// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Integrity of a published point estimate: protection levels (the largest distance from
/// the estimate to any pose of the domain), the integrity flag against alert limits, and the
/// quality an autopilot reads (MAVLink ODOMETRY.quality). Bounds are rounded up, so a
/// protection level is never under-stated: if the truth lies in the domain, it lies within
/// the protection levels of the estimate.
#include <array>
#include <cstdint>
#include <limits>

#include "boundloc/problem.hpp"
#include "boundloc/result.hpp"

namespace boundloc {

/// Alert limits (infinite: no limit on that component).
struct AlertLimits {
  double horizontal_m = std::numeric_limits<double>::infinity();  ///< horizontal alert limit (HAL), metres
  double vertical_m = std::numeric_limits<double>::infinity();    ///< vertical alert limit (VAL), metres
  double yaw_rad = std::numeric_limits<double>::infinity();       ///< yaw alert limit, radians
};

/// One robot's integrity for one epoch.
struct Integrity {
  /// Horizontal protection level: max over the subpaving boxes (each within the hull) of the
  /// distance in (x, y) from the estimate to the box's farthest corner, metres, rounded up.
  double hpl_m = std::numeric_limits<double>::infinity();
  /// Vertical protection level: max |z - z_est| over the hull's z, metres, rounded up.
  double vpl_m = std::numeric_limits<double>::infinity();
  /// Max angular distance from the estimate's yaw to the domain's yaw, radians, in [0, pi].
  double yaw_bound_rad = 3.141592653589793;
  /// Per pose component (x, y, z, roll, pitch, yaw), the largest |p_k - est_k| over the domain
  /// (the yaw one is yaw_bound_rad), rounded up: the domain lies in the box est +- radius.
  std::array<double, 6> radius{};
  bool empty = true;  ///< no domain (infeasible, invalid or unbounded): every bound is unknown
  /// Raised when the domain is empty or a protection level exceeds its alert limit.
  bool flag = true;
  /// ODOMETRY quality: -1 when flagged, else 1 + floor(99 (1 - worst PL / alert limit)), so
  /// 100 at PL 0 and 1 at the limit; 100 when no limit is set.
  std::int8_t quality = -1;
};

/// Integrity of estimate est (a pose in W) against the domain of r (hull and subpaving);
/// `has_domain` false (infeasible or invalid problem) gives an empty, flagged result. Work
/// O(r.boxes.size()), no heap.
[[nodiscard]] Integrity integrity_of(const RobotResult& r, const Pose& est, const AlertLimits& limits,
                                     bool has_domain) noexcept;

/// Variances of a diagonal covariance whose 3-sigma ellipsoid holds the domain: for the
/// position block (x, y, z) and the attitude block (roll, pitch, yaw) separately, sigma_k =
/// radius_k / sqrt(3), so the ellipsoid sum_k (d_k / 3 sigma_k)^2 <= 1 of each block
/// contains the box |d_k| <= radius_k of that block (a corner gives 3 x 1/3 = 1), hence the
/// domain. Returned as radius_k^2 / 3 rounded up, order x, y, z, roll, pitch, yaw.
[[nodiscard]] std::array<double, 6> containing_variances(const Integrity& i) noexcept;

}  // namespace boundloc
