// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Set-membership tracking (formats/problem-v1.md, "Sequences"): each robot's domain is
/// carried to the next epoch within bounded motion, intersected with the epoch's priors,
/// and the epoch is solved inside it. Fixed memory (no heap), no exceptions, bounded work
/// per call, any-time like the Solver. Usage, once per epoch:
///   static boundloc::Tracker tracker;        // large: static storage
///   static boundloc::SolverWorkspace<2> ws;
///   static boundloc::Result result;
///   tracker.solve(t_us, problem, motion, ws.view(), &clock, result);
/// or step by step: start(); while (step(64)) { ...current_enclosure(r)... }; finish(r).
///
/// Guarantee, by the path an epoch takes (TrackPath):
/// - Alone (no carried domain for any robot of the epoch: first epoch, after a reset or a
///   violation, no motion bounds): the Solver's guarantee, the result contains the truth
///   whenever every bound of the epoch holds.
/// - Tracked: the result contains the truth whenever the motion bounds held since the
///   robot's last carried epoch and every bound of this epoch and of every epoch since the
///   last reset held. Each domain lies inside the epoch's priors and the dilated carried set.
/// - Violation (the carried set and the epoch contradict each other: empty prior, the solver
///   proved the tracked epoch infeasible, or no result box meets the carried set): a proof
///   that some bound (motion, or a measurement of this or an earlier epoch) was violated.
///   The result is Infeasible (empty, as the file contract says), stats().violations counts
///   it, every track is dropped, and the next epoch starts again from its own measurements.
///   TODO(#13): with solver.max_outliers = q > 0 the q-relaxed epoch is tried first.
/// - Infeasible alone: the Solver's proof; every track is dropped too.
/// - InvalidProblem: nothing changes (the tracks are carried over the longer gap later).
/// A stop at any step (budget, deadline, capacity) keeps each of these guarantees.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "boundloc/capacities.hpp"
#include "boundloc/hal/clock.hpp"
#include "boundloc/problem.hpp"
#include "boundloc/result.hpp"
#include "boundloc/solver.hpp"
#include "boundloc/static_vector.hpp"

namespace boundloc {

/// Boxes of the carried set kept per robot (x, y, yaw); when full, neighbouring boxes are
/// merged into their hull (coarser, never dropped). Tracker-local capacity (not in
/// capacities.hpp).
inline constexpr std::size_t kMaxTrackBoxes = 64;

/// Bounds on one robot's motion that hold at every instant between two epochs.
struct MotionBounds {
  std::int32_t id = 0;                  ///< the robot's id in the Problems
  double max_speed_mps = 0.0;           ///< bound on the norm of the horizontal velocity, m/s
  double max_vertical_speed_mps = 0.0;  ///< bound on |dz/dt|, m/s
  double max_yaw_rate_rps = 0.0;        ///< bound on |d yaw/dt|, rad/s
  /// When true, the velocity in W (x, y, z, m/s) lies in velocity_w_mps at every instant
  /// since the previous epoch (from the autopilot); used beside the bounds above.
  bool has_velocity = false;
  Box3 velocity_w_mps;  ///< velocity intervals in W, m/s (when has_velocity)
};

/// Which path an epoch took (see the file comment for the guarantee of each).
enum class TrackPath : std::uint8_t {
  Alone,           ///< no robot had a carried domain: the epoch solved alone
  Tracked,         ///< at least one robot solved inside its carried domain
  Violation,       ///< the carried set and the epoch contradict: result Infeasible, tracks dropped
  Infeasible,      ///< the epoch alone is infeasible: tracks dropped
  InvalidProblem,  ///< the Problem or a MotionBounds failed validation; tracks unchanged
};

/// Short lower-case name ("tracked", "violation").
[[nodiscard]] const char* to_string(TrackPath p) noexcept;

/// Counters over the tracker's life.
struct TrackerStats {
  std::uint64_t epochs = 0;        ///< finished epochs
  std::uint64_t tracked = 0;       ///< epochs with path Tracked
  std::uint64_t violations = 0;    ///< epochs with path Violation
  std::uint64_t boxes_merged = 0;  ///< carried boxes merged because kMaxTrackBoxes was reached
};

/// The carried domain of one robot.
struct Track {
  std::int32_t id = 0;                           ///< robot id
  bool valid = false;                            ///< false: no carried domain
  std::uint64_t t_us = 0;                        ///< epoch time of the domain, µs
  Interval z_m;                                  ///< z enclosure at t_us, metres
  StaticVector<XyYawBox, kMaxTrackBoxes> boxes;  ///< (x, y, yaw) boxes, yaw in one representation
};

/// Carries domains from epoch to epoch (one instance per team; not copyable).
class Tracker {
 public:
  Tracker() noexcept = default;
  Tracker(const Tracker&) = delete;
  Tracker& operator=(const Tracker&) = delete;

  /// Drops every carried domain (the next epoch is solved alone).
  void reset() noexcept;

  /// Prepares epoch t_us (µs, strictly after each robot's previous epoch; an earlier or
  /// equal time drops that robot's track): dilates each carried domain by the motion
  /// bounds over the elapsed time (plus 1 µs for the rounding of times), intersects it
  /// with the epoch's priors, and starts the solver on the narrowed copy. The epoch is
  /// copied; ws and clock must outlive the epoch. A robot without MotionBounds is solved
  /// alone. Returns the validation outcome (motion bounds not finite or negative: error
  /// BadSettings, field Solver, index = the entry); when not ok, step() does nothing.
  /// Bounded work: robots * kMaxTrackBoxes.
  [[nodiscard]] ProblemCheck start(std::uint64_t t_us, const Problem& epoch, std::span<const MotionBounds> motion,
                                   WorkspaceView ws, const hal::Clock* clock) noexcept;

  /// Processes up to n boxes (the Solver's step). Returns true while work remains.
  bool step(std::uint64_t n) noexcept;

  /// True when the epoch's search is over.
  [[nodiscard]] bool done() const noexcept;

  /// The current guaranteed enclosure (solver's, kept to the carried set), status Running
  /// while not done. Bounded work: robots * kMaxSubpavingBoxes * kMaxTrackBoxes.
  void current_enclosure(Result& out) const noexcept;

  /// Writes the epoch's result and carries it (the tracks now hold it). Returns the path.
  /// After a stop at any step the result is still a guaranteed enclosure.
  TrackPath finish(Result& out) noexcept;

  /// start(), step() until done, finish(). InvalidProblem when start() fails.
  TrackPath solve(std::uint64_t t_us, const Problem& epoch, std::span<const MotionBounds> motion, WorkspaceView ws,
                  const hal::Clock* clock, Result& out) noexcept;

  /// The carried domain of robot id (nullptr when none).
  [[nodiscard]] const Track* track(std::int32_t id) const noexcept;
  /// Counters so far.
  [[nodiscard]] const TrackerStats& stats() const noexcept { return stats_; }
  /// True when robot index r of the running epoch was solved inside a carried domain.
  [[nodiscard]] bool carried(std::size_t r) const noexcept { return r < kMaxRobots && carried_[r]; }

 private:
  enum class Phase : std::uint8_t { Idle, Solving, Violated, Invalid, Done };
  void filter(Result& out) const noexcept;
  Track* find_or_add(std::int32_t id) noexcept;

  Solver solver_;
  Problem work_;  // the epoch with narrowed priors (the solver points at it)
  std::array<Track, kMaxRobots> tracks_{};
  // the running epoch: each robot's dilated carried boxes (by robot index of work_)
  std::array<StaticVector<XyYawBox, kMaxTrackBoxes>, kMaxRobots> dilated_{};
  std::array<bool, kMaxRobots> carried_{};
  std::array<XyYawBox, kMaxSubpavingBoxes> scratch_{};  // a result's boxes being merged
  ProblemCheck check_{};
  std::uint64_t t_us_ = 0;
  Phase phase_ = Phase::Idle;
  TrackerStats stats_{};
};

/// Merges boxes (all yaw in one representation) into at most cap boxes by replacing
/// neighbours (in a space-filling order of their centres) with their hull; the union only
/// grows. Returns the new count. No heap; bounded work O(n log n).
std::size_t merge_boxes(std::span<XyYawBox> boxes, std::size_t n, std::size_t cap) noexcept;

}  // namespace boundloc
