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

/// Refines the pose of robot r from `pose` (usually the hull centre), using its image
/// points, its base range, its ranges to the other robots (at others[k]), and its prior
/// as pseudo-measurements (the yaw one modulo 2 pi, none for a yaw prior wider than pi).
/// Each residual is weighted by the inverse half-width of its interval. The result is
/// clamped to `hull` (which holds the truth; its yaw in one representation).
/// Bounded: kMaxLmIterations iterations. Returns false when no step could be made.
bool refine_pose(const Problem& problem, std::size_t r, const std::array<Pose, kMaxRobots>& others, const PoseBox& hull,
                 Pose& pose) noexcept;

}  // namespace boundloc
