// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// What the solver returns for one epoch: per-robot hull, outer subpaving on
/// (x, y, yaw), centre, refined estimate; status and statistics.
#include <array>
#include <cstddef>
#include <cstdint>

#include "boundloc/capacities.hpp"
#include "boundloc/problem.hpp"
#include "boundloc/static_vector.hpp"

namespace boundloc {

/// Why the solver stopped. Every status but InvalidProblem comes with a guaranteed
/// enclosure (accepted plus pending boxes); Infeasible proves a bound was violated.
enum class SolveStatus : std::uint8_t {
  Running,          ///< not finished (current_enclosure() while stepping)
  Complete,         ///< every box is below epsilon or proved empty
  BudgetExhausted,  ///< max_boxes reached; pending boxes are part of the enclosure
  DeadlineReached,  ///< deadline_us reached; pending boxes are part of the enclosure
  CapacityReached,  ///< a stack or subpaving capacity forced keeping or merging boxes whole
  Infeasible,       ///< the enclosure is empty: more than solver.max_outliers bounds are violated
  InvalidProblem,   ///< validate() failed; no enclosure
};

/// Short lower-case name ("complete", "infeasible").
[[nodiscard]] const char* to_string(SolveStatus s) noexcept;

/// A box of the outer subpaving projected on (x, y, yaw): index 0 x, 1 y, 2 yaw.
using XyYawBox = Box<3>;

/// True when (x, y, yaw) of p lies in b, the yaw modulo 2 pi (contains_yaw()).
[[nodiscard]] inline bool contains_pose(const XyYawBox& b, const Pose& p) noexcept {
  return b[0].contains(p[pose::kX]) && b[1].contains(p[pose::kY]) && contains_yaw(b[2], p[pose::kYaw]);
}

/// Width of the smallest arc holding a robot's yaw domain (pi/2) above which its yaw is
/// ambiguous (RobotResult::yaw_ambiguous): a heading anywhere on a narrower arc, as the
/// refinement's is, is within 90 degrees of the truth, the centre within 45; on a wider
/// one a point estimate can point the wrong way (and past pi no heading is within 90
/// degrees of every yaw of the domain).
inline constexpr double kYawAmbiguousRad = 1.5707963267948966;

/// The enclosure of one robot.
struct RobotResult {
  std::int32_t id = 0;  ///< the robot's id in the Problem
  /// Bounding box of the outer subpaving, all six components (empty when infeasible).
  /// Its yaw is the smallest arc found to hold every box's yaw (to within 2 pi/128), in
  /// the representation whose midpoint is nearest 0; the boxes' yaw are given in it too.
  PoseBox hull;
  /// The outer subpaving projected on (x, y, yaw); the true pose lies in one of them.
  StaticVector<XyYawBox, kMaxSubpavingBoxes> boxes;
  /// True when boxes were merged because kMaxSubpavingBoxes was reached.
  bool boxes_merged = false;
  /// Centre of the hull (CoB estimate, paper section V-B); its yaw is the midpoint of the
  /// hull's yaw arc (a centre on the circle), meaningless when yaw_ambiguous.
  Pose center{};
  /// Levenberg-Marquardt estimate started at center (equals center when not refined).
  Pose refined{};
  /// True when the refinement made a step and the yaw is not ambiguous.
  bool refined_valid = false;
  /// True when the hull's yaw arc is wider than kYawAmbiguousRad (the heading of the
  /// centre or refinement could then be far off, up to 180 degrees): use the domain.
  bool yaw_ambiguous = false;

  /// True when p lies in the hull and in one box of the subpaving, yaw modulo 2 pi.
  [[nodiscard]] bool contains(const Pose& p) const noexcept {
    if (!contains_pose(hull, p)) return false;
    for (const XyYawBox& b : boxes)
      if (contains_pose(b, p)) return true;
    return false;
  }
};

/// Counters of one solve.
struct SolveStats {
  std::uint64_t boxes_processed = 0;     ///< boxes taken from a stack and contracted
  std::uint64_t contractor_calls = 0;    ///< individual constraint contractions
  std::uint64_t propagation_rounds = 0;  ///< rounds of the propagation loop, all boxes
  std::uint32_t coupling_rounds = 0;     ///< fixpoint rounds over the inter-robot ranges
  std::uint64_t solve_us = 0;            ///< clock time of the solve (0 without a clock)
  /// Set by max_boxes alone: the box budget stopped the search.
  bool box_budget_reached = false;
  /// Set by deadline_us alone: the injected clock stopped the search.
  bool deadline_reached = false;
  /// Set whenever a capacity made the enclosure coarser, at any stop: a box kept whole
  /// because a stack was full, or boxes merged in the workspace or in a RobotResult's
  /// subpaving (then that robot's boxes_merged is set too). A deadline stop with many
  /// pending boxes may set it beside deadline_reached; the status names one reason only.
  bool capacity_reached = false;
};

/// Measurements of one Problem at most (image points, base ranges, inter-robot ranges):
/// the capacity of Result::outliers.
inline constexpr std::size_t kMaxMeasurements = kMaxRobots * (kMaxObservationsPerRobot + 1) + kMaxInterRanges;

/// One measurement of a Problem, named as in formats/problem-v1.md `outliers`.
struct MeasurementId {
  /// Which kind of measurement.
  enum class Kind : std::uint8_t {
    ImagePoint,   ///< one image point (both coordinates): robot and landmark
    RangeToBase,  ///< one robot's range to the base station: robot
    InterRange,   ///< one range between two robots: a and b, as in the Problem
  };
  Kind kind = Kind::ImagePoint;  ///< image point, base range or inter-robot range
  std::int32_t robot = 0;        ///< robot id (ImagePoint, RangeToBase)
  std::int32_t landmark = 0;     ///< landmark id (ImagePoint)
  std::int32_t a = 0;            ///< one robot id (InterRange)
  std::int32_t b = 0;            ///< the other robot id (InterRange)
};

/// The solver's answer for one epoch, in the robots' order of the Problem.
struct Result {
  /// The defaults below, set by the library (not constexpr): a static Result is then
  /// zero-filled storage (.bss) set at start-up, not an image in .data.
  Result() noexcept;

  SolveStatus status = SolveStatus::Running;     ///< why the solver stopped
  StaticVector<RobotResult, kMaxRobots> robots;  ///< one per robot of the Problem
  SolveStats stats;                              ///< counters
  /// Validation outcome (status InvalidProblem when not ok).
  ProblemCheck check;
  /// With solver.max_outliers > 0: the measurements proved violated in every box of the
  /// enclosure (every robot's accepted and pending boxes). Whenever at most max_outliers
  /// bounds are violated, each one named here is violated. Empty when max_outliers is 0.
  StaticVector<MeasurementId, kMaxMeasurements> outliers;
};

}  // namespace boundloc
