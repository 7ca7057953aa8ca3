// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Point estimate: Levenberg-Marquardt weighted least squares from the centre of
/// the pose domain (paper section V-B), Eigen fixed-size types, no heap.
#include <array>
#include <cstddef>

#include "boundloc/capacities.hpp"
#include "boundloc/problem.hpp"

namespace boundloc {

/// Residuals of one robot's point estimate: two per image point, the base range, one per
/// inter-robot range, six prior pseudo-measurements.
inline constexpr std::size_t kMaxPoseResiduals = 2 * kMaxObservationsPerRobot + kMaxRobots + 6;
/// Weighted residuals, kMaxPoseResiduals of them (the first pose_residuals() are used).
using PoseResiduals = std::array<double, kMaxPoseResiduals>;
/// Jacobian of PoseResiduals: row i is d res[i] / d pose, columns indexed by pose::k*.
using PoseJacobian = std::array<std::array<double, 6>, kMaxPoseResiduals>;

/// The weighted residuals that refine_pose() minimises for robot r at `pose`, and their
/// analytic Jacobian there (the rotation evaluated once). Residuals, in order: u, v of
/// each image point (pinhole of problem.camera at the landmark box centre; a point
/// behind the camera gives a constant 1e3 on u and 0 on v, with zero derivatives), the
/// base range, the ranges to the other robots (at others[k]), the prior's six components
/// (yaw modulo 2 pi, zero for a yaw prior wider than pi); each the error over the half-width
/// of its interval. Returns their count; no heap, bounded by the robot's measurements.
std::size_t pose_residuals(const Problem& problem, std::size_t r, const std::array<Pose, kMaxRobots>& others,
                           const Pose& pose, PoseResiduals& res, PoseJacobian& jac) noexcept;

/// Refines the pose of robot r from `pose` (usually the hull centre), using its image
/// points, its base range, its ranges to the other robots (at others[k]), and its prior
/// as pseudo-measurements (the yaw one modulo 2 pi, none for a yaw prior wider than pi).
/// Each residual is weighted by the inverse half-width of its interval (pose_residuals()).
/// The result is clamped to `hull` (which holds the truth; its yaw in one representation).
/// Bounded: kMaxLmIterations iterations. Returns false when no step could be made.
bool refine_pose(const Problem& problem, std::size_t r, const std::array<Pose, kMaxRobots>& others, const PoseBox& hull,
                 Pose& pose) noexcept;

}  // namespace boundloc
