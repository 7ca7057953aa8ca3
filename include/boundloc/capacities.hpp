// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Compile-time capacities of the model and of the solver (all constexpr). The storage
/// capacities (kMaxRobots, kMaxLandmarks, kMaxObservationsPerRobot, kStackCapacity,
/// kMaxSubpavingBoxes) are CMake options of the library's build, BOUNDLOC_MAX_ROBOTS,
/// BOUNDLOC_MAX_LANDMARKS, BOUNDLOC_MAX_OBSERVATIONS_PER_ROBOT, BOUNDLOC_STACK_CAPACITY,
/// BOUNDLOC_MAX_SUBPAVING_BOXES, found in the generated capacities_config.hpp; the
/// others are fixed here.
#include <cstddef>

#include "boundloc/capacities_config.hpp"

namespace boundloc {

/// Inter-robot ranges in one Problem: every pair of kMaxRobots robots once.
inline constexpr std::size_t kMaxInterRanges = kMaxRobots * (kMaxRobots - 1) / 2;
/// Rounds of the propagation loop on one box (the loop also stops earlier when
/// a round shrinks the box by less than the stopping ratio).
inline constexpr int kMaxPropagationRounds = 12;
/// Rounds of the inter-robot coupling fixpoint in the decoupled search.
inline constexpr int kMaxCouplingRounds = 8;
/// A robot whose outer subpaving has at most this many boxes at the end gets them
/// re-checked with the full chain contractor (a small set often means a violated bound).
inline constexpr std::size_t kPolishMaxBoxes = 8;
/// Levenberg-Marquardt iterations of the point refinement.
inline constexpr int kMaxLmIterations = 30;

}  // namespace boundloc
