// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Compile-time capacities of the model and of the solver (one header, all constexpr).
#include <cstddef>

namespace boundloc {

/// Robots in one Problem (the paper's case is 2; any ranging graph up to this).
inline constexpr std::size_t kMaxRobots = 8;
/// Surveyed landmarks in one Problem.
inline constexpr std::size_t kMaxLandmarks = 64;
/// Image points (landmark observations) per robot.
inline constexpr std::size_t kMaxObservationsPerRobot = 32;
/// Inter-robot ranges in one Problem: every pair of kMaxRobots robots once.
inline constexpr std::size_t kMaxInterRanges = kMaxRobots * (kMaxRobots - 1) / 2;
/// Depth of the solver's LIFO stack, per robot in the decoupled search and in
/// joint tuples in the joint search. A depth-first SIVIA needs about one entry per
/// bisection level (~25 per robot for an 8 m room at 3 cm); when it is full the
/// box is kept whole (accepted coarser), never dropped.
inline constexpr std::size_t kStackCapacity = 256;
/// Boxes of the outer subpaving kept per robot; when full, boxes are merged into
/// their hull with a neighbour (coarser, never dropped) and the result says so.
inline constexpr std::size_t kMaxSubpavingBoxes = 512;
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
