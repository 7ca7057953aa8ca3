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
/// Each robot with a carried domain and MotionBounds is solved by the epoch-alone search
/// with its carried boxes, each dilated by the motion bounds, as a filter (the seeded
/// Solver::start(), RobotSeed::filter): a box meeting none of them is dropped, and the
/// result is cut to them. So its domain lies inside the dilated carried set, and for a
/// robot without range links inside the epoch-alone domain too (the alone search's boxes,
/// fewer of them; with solver.epsilon_rel > 0 the stopping width reads the enclosure, which
/// differs, so up to epsilon_rel of its extent). With range links each robot searches against its teammates' enclosures,
/// which are tighter when tracked; the contractors' stopping rule is not monotone, so a
/// bound may lie outside the alone hull's by up to a box of the search (measured in
/// test_tracker: at most 1.37 epsilon, mean width 0.95-0.97 of alone).
///
/// Guarantee, by the path an epoch takes (TrackPath). "The history holds" means: the
/// motion bounds held since each robot's carried epoch, and that carried domain held the
/// truth (by the guarantee of the path that epoch took).
/// - Alone (no robot of the epoch has a carried domain: first epoch, after a reset, no
///   motion bounds): the Solver's guarantee: the result holds the truth whenever at most
///   q = solver.max_outliers of the epoch's measurements violate their bounds.
/// - Tracked (q = 0, or ReportEmpty): the result holds the truth whenever the history
///   holds and at most q of the epoch's measurements violate their bounds.
/// - Relaxed (Recover, q > 0: the epoch solved q-relaxed inside the carried set): the
///   same guarantee as Tracked: whenever the history holds and at most q of the epoch's
///   measurements violate their bounds. (Never a q = 0 attempt first: with one corrupted
///   measurement that does not contradict the carried set, it would lose the truth.)
/// - Reinit (Recover: the tracked attempt was proved empty, a proof that the history or
///   more than q measurements are wrong): every track is dropped, and the epoch is solved
///   alone in the same call; the Alone guarantee.
/// - Violation (ReportEmpty, the file contract of formats/problem-v1.md "Sequences": the
///   tracked epoch was proved empty): the result is Infeasible (empty), every track is
///   dropped, and the next epoch starts again from its own measurements.
/// - Infeasible: the epoch alone is proved empty (a proof that more than q measurements
///   violate their bounds); every track is dropped.
/// - InvalidProblem: nothing changes (the tracks are carried over the longer gap later).
/// stats().violations counts the epochs with a proved contradiction (Reinit and Violation
/// epochs, and Infeasible ones reached through a tracked attempt).
/// A stop at any step (budget, deadline, capacity) keeps each of these guarantees: the
/// enclosure is then that of the attempt running. Each attempt runs under the epoch's
/// budget (max_boxes, deadline_us from its own start), so an epoch takes at most three.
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

/// What the tracker does when the carried set and the epoch contradict each other.
enum class ViolationPolicy : std::uint8_t {
  /// The result is Infeasible (empty) and the next epoch starts from its own measurements
  /// (formats/problem-v1.md "Sequences"; boundloc-solve). The epoch is solved with its
  /// solver.max_outliers.
  ReportEmpty,
  /// Flight: tracked (q-relaxed when q > 0) inside the carried set; on a contradiction
  /// the epoch alone, in the same epoch.
  Recover,
};

/// Which path an epoch took (see the file comment for the guarantee of each).
enum class TrackPath : std::uint8_t {
  Alone,           ///< no robot had a carried domain: the epoch solved alone
  Tracked,         ///< at least one robot solved inside its carried domain
  Relaxed,         ///< Recover, q > 0: tracked, q-relaxed inside the carried domain
  Reinit,          ///< Recover: the tracked attempt was empty; tracks dropped, the epoch alone
  Violation,       ///< ReportEmpty: the carried set and the epoch contradict: result Infeasible, tracks dropped
  Infeasible,      ///< the epoch alone is infeasible: tracks dropped
  InvalidProblem,  ///< the Problem or a MotionBounds failed validation; tracks unchanged
};

/// Short lower-case name ("tracked", "violation").
[[nodiscard]] const char* to_string(TrackPath p) noexcept;

/// Counters over the tracker's life.
struct TrackerStats {
  std::uint64_t epochs = 0;        ///< finished epochs
  std::uint64_t tracked = 0;       ///< epochs with path Tracked
  std::uint64_t violations = 0;    ///< epochs with a proved contradiction (see the file comment)
  std::uint64_t relaxed = 0;       ///< epochs with path Relaxed
  std::uint64_t reinit = 0;        ///< epochs with path Reinit
  std::uint64_t boxes_merged = 0;  ///< carried boxes merged because kMaxTrackBoxes was reached
};

/// The carried domain of one robot.
struct Track {
  std::int32_t id = 0;                           ///< robot id
  bool valid = false;                            ///< false: no carried domain
  std::uint64_t t_us = 0;                        ///< epoch time of the domain, µs
  std::uint64_t window_us = 0;                   ///< the domain's instant lies in [t_us - window_us, t_us]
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
  /// Sets what a contradiction does (default ReportEmpty); takes effect at the next start().
  void set_policy(ViolationPolicy p) noexcept;
  /// The policy in use.
  [[nodiscard]] ViolationPolicy policy() const noexcept { return policy_; }

  /// Prepares epoch t_us (µs, strictly after each robot's previous epoch; an earlier or
  /// equal time drops that robot's track). The epoch's instant lies in [t_us - t_window_us,
  /// t_us] (e.g. a frame's exposure before its stamp; 0: at t_us). Dilates each carried
  /// domain by the motion bounds over the largest time between the two windows (plus 1 µs
  /// for the rounding of times) and starts the solver filtered by it. The epoch, ws and clock must outlive the epoch (finish()); the
  /// epoch is not copied. A robot without MotionBounds is solved alone. Returns the validation outcome (motion bounds not finite or negative: error
  /// BadSettings, field Solver, index = the entry); when not ok, step() does nothing.
  /// Bounded work: robots * kMaxTrackBoxes.
  [[nodiscard]] ProblemCheck start(std::uint64_t t_us, const Problem& epoch, std::span<const MotionBounds> motion,
                                   WorkspaceView ws, const hal::Clock* clock, std::uint64_t t_window_us = 0) noexcept;

  /// Processes up to n boxes (the Solver's step; an attempt proved empty starts the next
  /// one, see ViolationPolicy). Returns true while work remains.
  bool step(std::uint64_t n) noexcept;

  /// True when the epoch's search is over.
  [[nodiscard]] bool done() const noexcept;

  /// The current guaranteed enclosure of the running attempt, status Running while not
  /// done. Bounded work: the Solver's current_enclosure().
  void current_enclosure(Result& out) const noexcept;

  /// Writes the epoch's result and carries it (the tracks now hold it). Returns the path.
  /// After a stop at any step the result is still a guaranteed enclosure.
  TrackPath finish(Result& out) noexcept;

  /// start(), step() until done, finish(). InvalidProblem when start() fails.
  TrackPath solve(std::uint64_t t_us, const Problem& epoch, std::span<const MotionBounds> motion, WorkspaceView ws,
                  const hal::Clock* clock, Result& out, std::uint64_t t_window_us = 0) noexcept;

  /// The carried domain of robot id (nullptr when none).
  [[nodiscard]] const Track* track(std::int32_t id) const noexcept;
  /// Counters so far.
  [[nodiscard]] const TrackerStats& stats() const noexcept { return stats_; }
  /// True when robot index r of the running epoch was solved inside a carried domain.
  [[nodiscard]] bool carried(std::size_t r) const noexcept { return r < kMaxRobots && carried_[r]; }

 private:
  enum class Phase : std::uint8_t { Idle, Solving, Invalid, Done };
  /// The solve running: alone, tracked (epoch's q), relaxed (Recover, q > 0), reinit.
  enum class Attempt : std::uint8_t { Alone, Tracked, Relaxed, Reinit };
  Track* find_or_add(std::int32_t id) noexcept;
  void begin_attempt() noexcept;
  void settle() noexcept;

  Solver solver_;
  const Problem* epoch_ = nullptr;  // the caller's epoch
  WorkspaceView ws_{};
  const hal::Clock* clock_ = nullptr;
  std::array<Track, kMaxRobots> tracks_{};
  // the running epoch: each robot's seeds (dilated carried boxes, by robot index)
  std::array<std::array<PoseBox, kMaxTrackBoxes>, kMaxRobots> seed_boxes_{};
  std::array<RobotSeed, kMaxRobots> seeds_{};
  std::array<XyYawBox, kMaxTrackBoxes> dilated_{};
  std::array<XyYawBox, kMaxTrackBoxes> cells_{};  // dilated_ as disjoint seeds
  std::array<bool, kMaxRobots> carried_{};
  std::array<XyYawBox, kMaxSubpavingBoxes> scratch_{};  // a result's boxes being merged
  ProblemCheck check_{};
  std::uint64_t t_us_ = 0;
  std::uint64_t t_window_us_ = 0;
  Phase phase_ = Phase::Idle;
  Attempt attempt_ = Attempt::Alone;
  ViolationPolicy policy_ = ViolationPolicy::ReportEmpty;
  bool violated_ = false;  // a tracked attempt of this epoch was proved empty
  TrackerStats stats_{};
};

/// Merges boxes (all yaw in one representation) into at most cap boxes by replacing
/// neighbours (in a space-filling order of their centres) with their hull; the union only
/// grows. Returns the new count. No heap; bounded work O(n log n).
std::size_t merge_boxes(std::span<XyYawBox> boxes, std::size_t n, std::size_t cap) noexcept;

}  // namespace boundloc
