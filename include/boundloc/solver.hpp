// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// The any-time cooperative SIVIA (paper algorithm 1) with fixed, caller-provided
/// memory. Usage:
///   static boundloc::SolverWorkspace<2> ws;  // sized for 2 robots
///   boundloc::Solver solver;
///   boundloc::Result result;                 // large: keep it static too
///   solver.solve(problem, ws.view(), &clock, result);
/// or step by step: start(); while (step(64)) { ...current_enclosure(r)... }; finish(r).
/// At every moment the accepted boxes together with the pending ones enclose
/// the true pose of each robot (whenever every bound holds).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "boundloc/capacities.hpp"
#include "boundloc/contractors.hpp"
#include "boundloc/hal/clock.hpp"
#include "boundloc/problem.hpp"
#include "boundloc/result.hpp"
#include "boundloc/static_vector.hpp"

namespace boundloc {

/// Everything the solver needs for one robot: precomputed measurements, LIFO stack,
/// accepted boxes. Lives in the caller's SolverWorkspace.
struct RobotWork {
  RobotModel model;                                    ///< precomputed constraints
  StaticVector<PoseBox, kStackCapacity> stack;         ///< pending boxes (order: the search's)
  StaticVector<PoseBox, kMaxSubpavingBoxes> accepted;  ///< accepted boxes (outer subpaving)
  /// Hull of accepted and pending boxes (the robot's current enclosure): kept current by
  /// the decoupled search; the joint search leaves the contracted prior until it ends.
  PoseBox enclosure;
  bool merged = false;      ///< accepted boxes were merged (subpaving full)
  bool kept_whole = false;  ///< a box was accepted unbisected (stack full)
  /// Filter seeds (RobotSeed::filter), empty when the robot is not filtered: a box that
  /// meets none of them is dropped, an accepted one is cut to those it meets.
  std::span<const PoseBox> filter;
};

/// Caller-side view of a workspace (the capacity erased).
struct WorkspaceView {
  std::span<RobotWork> robots;  ///< one entry per robot the workspace can hold
};

namespace detail {
/// Called by SolverWorkspace's constructor; sets nothing the defaults have not set.
void workspace_constructed(WorkspaceView ws) noexcept;
}  // namespace detail

/// Solver memory for up to MaxRobots robots (static storage recommended: it is large).
template <std::size_t MaxRobots>
struct SolverWorkspace {
  static_assert(MaxRobots >= 1 && MaxRobots <= kMaxRobots);
  /// Empty storage. Calls the library (detail::workspace_constructed()), so that no
  /// compiler turns a static workspace into an image of its defaults in .data: it is
  /// zero-filled storage (.bss) set at start-up.
  SolverWorkspace() noexcept { detail::workspace_constructed(view()); }
  std::array<RobotWork, MaxRobots> robots{};  ///< storage of each robot
  /// The view the Solver takes.
  [[nodiscard]] WorkspaceView view() noexcept { return WorkspaceView{std::span<RobotWork>(robots)}; }
};

/// What a search strategy works on, set by Solver::start(): the problem, the caller's
/// workspace and the solver's counters, with the steps every strategy shares.
struct SearchContext {
  const Problem* problem = nullptr;  ///< the validated problem
  WorkspaceView ws{};                ///< the caller's storage, n_robots entries in use
  std::size_t n_robots = 0;          ///< robots of the problem
  SolveStats* stats = nullptr;       ///< counters the steps add to

  /// All constraints of robot r on b (ctc_robot()), the other ends of its range links
  /// taken from teammates (by robot index). False when b is proved empty.
  [[nodiscard]] bool contract(std::size_t r, PoseBox& b, std::span<const Box3> teammates) const noexcept;
  /// contract() with each teammate's position taken from its current enclosure.
  [[nodiscard]] bool contract_in_team(std::size_t r, PoseBox& b) const noexcept;
  /// True when b needs no further bisection (narrower than epsilon where constrained).
  [[nodiscard]] bool is_small(std::size_t r, const PoseBox& b) const noexcept;
  /// The variable to bisect: the widest of x, y (and yaw when constrained) in epsilon units.
  [[nodiscard]] std::size_t choose_bisection(std::size_t r, const PoseBox& b) const noexcept;
  /// Appends b to robot r's accepted boxes, merging when they are full (nothing dropped).
  void accept(std::size_t r, const PoseBox& b) const noexcept;
  /// Sets robot r's enclosure to the hull of its accepted and pending boxes (pending ones
  /// cut to the robot's filter seeds).
  void update_enclosure(std::size_t r) const noexcept;
  /// False when robot r is filtered and b meets none of its filter seeds (b then holds no
  /// pose of the result); true otherwise.
  [[nodiscard]] bool meets_filter(std::size_t r, const PoseBox& b) const noexcept;
  /// b cut to the hull of its parts in robot r's filter seeds (b itself when unfiltered);
  /// false when empty.
  [[nodiscard]] bool cut_to_filter(std::size_t r, PoseBox& b) const noexcept;
};

/// One search strategy of the Solver: how boxes are taken from the stacks, contracted,
/// bisected and accepted. Implementations hold a few counters; all boxes live in the
/// workspace (each robot's pending boxes in RobotWork::stack, its accepted ones in
/// RobotWork::accepted), so the Solver's enclosure is the same for every strategy.
class SearchStrategy {
 public:
  /// What one advance() did.
  enum class Progress : std::uint8_t {
    Box,         ///< processed one box (or one coupling pass): counts against step()'s n
    Moved,       ///< moved on inside the search without processing a box
    Searched,    ///< nothing is pending: the accepted boxes are the result
    Infeasible,  ///< proved that no pose satisfies every bound
  };
  /// Fills the stacks from the robots' (contracted) enclosures.
  virtual void start(const SearchContext& c) noexcept = 0;
  /// One bounded unit of work.
  [[nodiscard]] virtual Progress advance(const SearchContext& c) noexcept = 0;

 protected:
  SearchStrategy() = default;
  ~SearchStrategy() = default;
};

/// The default search: one SIVIA per robot over (x, y, yaw), widest box first within the
/// fixed stack, the robots taking turns of 1 + their image points boxes (more image points
/// first), each range link contracted against the teammate's current enclosure; then
/// coupling passes over the accepted boxes until the enclosures stop shrinking, and a
/// chain-contractor polish of small solution sets.
class DecoupledSearch final : public SearchStrategy {
 public:
  void start(const SearchContext& c) noexcept override;
  [[nodiscard]] Progress advance(const SearchContext& c) noexcept override;

 private:
  enum class Stage : std::uint8_t { Robots, Couple };
  [[nodiscard]] Progress search_robot(const SearchContext& c) noexcept;
  void next_box(const SearchContext& c, std::size_t r) noexcept;
  [[nodiscard]] bool couple_pass(const SearchContext& c) noexcept;
  [[nodiscard]] bool polish_small_sets(const SearchContext& c) noexcept;

  Stage stage_ = Stage::Robots;
  std::array<std::uint8_t, kMaxRobots> order_{};  // turn order of the robots
  std::size_t order_pos_ = 0;                     // whose turn it is (index in order_)
  std::size_t turn_boxes_ = 0;                    // boxes of this turn (1 + the robot's image points per turn)
  std::array<bool, kMaxRobots> searching_{};      // the robot's stack has not run empty yet
  // stack[0, heap_size_[r]) is a max-heap by widest normalised side; above it, a depth-first
  // dive (LIFO) into one box, taken when the heap nears the stack's capacity.
  std::array<std::size_t, kMaxRobots> heap_size_{};
  std::array<std::uint32_t, kMaxRobots> since_refresh_{};  // boxes since the enclosure was updated
  std::array<PoseBox, kMaxRobots> accepted_hull_{};        // hull of the accepted boxes (until merged)
};

/// The paper's joint SIVIA (algorithm 1), the reference: one search over tuples of all
/// robots' boxes, every range link contracted on both of its ends. Pending tuple i is
/// (robots[0].stack[i], ..., robots[n-1].stack[i]): every robot's stack holds its own
/// part of each tuple, so all stacks have the same size.
class JointSearch final : public SearchStrategy {
 public:
  void start(const SearchContext& c) noexcept override;
  [[nodiscard]] Progress advance(const SearchContext& c) noexcept override;

 private:
  std::size_t n_tuples_ = 0;  // pending tuples (each robot's stack size)
};

/// Boxes that hold one robot's pose, for the seeded Solver::start() (e.g. a carried domain).
struct RobotSeed {
  bool seeded = false;  ///< false: the robot starts from its prior, as in the unseeded start()
  /// The boxes (seeded: none means no pose of the robot is kept). Only poses inside their
  /// union and the robot's prior (yaw modulo 2 pi) are kept.
  std::span<const PoseBox> boxes;
  /// false: the search starts from the boxes (copied). true: the search starts from the
  /// prior, exactly as the unseeded start(), and the boxes only remove: a box meeting none
  /// of them is dropped before it is contracted or bisected, and every box of the result
  /// (accepted or pending) is cut to the hull of its parts in them. For a robot without
  /// range links this result lies inside the unseeded result; with links, the teammates'
  /// enclosures differ, so only up to a box of the search. The boxes are not copied: they
  /// must outlive the solve.
  bool filter = false;
};

/// The any-time SIVIA. Holds no buffer of its own beyond a few counters; all
/// storage is the workspace. Not copyable while running (it points at the problem).
class Solver {
 public:
  Solver() noexcept = default;
  Solver(const Solver&) = delete;
  Solver& operator=(const Solver&) = delete;

  /// Validates the problem and prepares the search; the problem and workspace must
  /// outlive the solve. clock may be null (then deadline_us is ignored and solve_us is 0).
  /// Returns the validation outcome; when not ok, step() does nothing.
  [[nodiscard]] ProblemCheck start(const Problem& problem, WorkspaceView ws, const hal::Clock* clock) noexcept;

  /// start() with robot r (index in the problem) searched from seeds[r] when seeded: the
  /// result holds every pose of the problem's solution set inside the seed boxes, and
  /// lies inside them (their hull with the joint search). The seeds are copied into the workspace's stack (when more than it holds,
  /// the last ones are merged into their hull: coarser, nothing dropped); seeds may be
  /// shorter than the robot count. The joint search starts from the seeds' hull.
  /// Bounded work: the seed count. Without a seeded robot it is start().
  [[nodiscard]] ProblemCheck start(const Problem& problem, std::span<const RobotSeed> seeds, WorkspaceView ws,
                                   const hal::Clock* clock) noexcept;

  /// The status so far (Running until done).
  [[nodiscard]] SolveStatus status() const noexcept { return status_; }

  /// Processes up to n boxes (bounded work: n contractions plus, at the end of a
  /// search phase, one coupling pass over the accepted boxes). Returns true while work remains.
  bool step(std::uint64_t n) noexcept;

  /// True when the search is over (complete, infeasible, or a budget was hit).
  [[nodiscard]] bool done() const noexcept;

  /// Writes the current guaranteed enclosure (accepted plus pending boxes) into out,
  /// without point refinement; status Running while not done.
  void current_enclosure(Result& out) const noexcept;

  /// Writes the final result (enclosure, centre, Levenberg-Marquardt refinement).
  void finish(Result& out) const noexcept;

  /// start(), step() until done or budget, finish(). Returns the status.
  [[nodiscard]] SolveStatus solve(const Problem& problem, WorkspaceView ws, const hal::Clock* clock,
                                  Result& out) noexcept;

  /// Counters so far.
  [[nodiscard]] const SolveStats& stats() const noexcept { return stats_; }

 private:
  enum class Phase : std::uint8_t { Idle, Search, Done };
  /// Why the search ended (end_search() turns it into the status).
  enum class End : std::uint8_t { BoxBudget, Deadline, Infeasible, Searched };
  [[nodiscard]] bool out_of_budget(End& why) const noexcept;
  [[nodiscard]] bool contract_priors() noexcept;
  void end_search(End why) noexcept;
  /// Fills out.outliers (max_outliers > 0): the measurements proved violated in every box.
  void name_outliers(Result& out) const noexcept;

  const Problem* problem_ = nullptr;
  const hal::Clock* clock_ = nullptr;
  std::uint64_t t_start_us_ = 0;
  SolveStats stats_{};
  SearchContext ctx_{};
  SolveStatus status_ = SolveStatus::Running;
  Phase phase_ = Phase::Idle;
  DecoupledSearch decoupled_;
  JointSearch joint_;
  SearchStrategy* search_ = nullptr;  // decoupled_ or joint_, chosen by start()
};

}  // namespace boundloc
