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

namespace boundloc {

/// Everything the solver needs for one robot: precomputed measurements, LIFO stack,
/// accepted boxes. Lives in the caller's SolverWorkspace.
struct RobotWork {
  RobotModel model;                                     ///< precomputed constraints
  std::array<PoseBox, kStackCapacity> stack{};          ///< pending boxes (LIFO)
  std::size_t n_stack = 0;                              ///< pending boxes in use
  std::array<PoseBox, kMaxSubpavingBoxes> accepted{};   ///< accepted boxes (outer subpaving)
  std::size_t n_accepted = 0;                           ///< accepted boxes in use
  /// Hull of accepted and pending boxes (the robot's current enclosure).
  PoseBox enclosure;
  bool merged = false;      ///< accepted boxes were merged (subpaving full)
  bool kept_whole = false;  ///< a box was accepted unbisected (stack full)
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
  enum class Phase : std::uint8_t { Idle, Search, Couple, Joint, Done };
  bool check_budget() noexcept;
  bool step_decoupled_box(std::size_t r) noexcept;
  bool couple_pass() noexcept;
  bool polish_small_sets() noexcept;
  bool step_joint_box() noexcept;
  void push_accepted(RobotWork& w, const PoseBox& b) noexcept;
  void update_enclosure(std::size_t r) noexcept;
  [[nodiscard]] bool contract_robot(std::size_t r, PoseBox& b) noexcept;
  [[nodiscard]] std::size_t choose_bisection(std::size_t r, const PoseBox& b) const noexcept;
  [[nodiscard]] bool is_small(std::size_t r, const PoseBox& b) const noexcept;

  const Problem* problem_ = nullptr;
  WorkspaceView ws_{};
  const hal::Clock* clock_ = nullptr;
  std::uint64_t t_start_us_ = 0;
  SolveStats stats_{};
  SolveStatus status_ = SolveStatus::Running;
  Phase phase_ = Phase::Idle;
  std::size_t n_robots_ = 0;
  std::array<std::uint8_t, kMaxRobots> order_{};  // search order of the robots
  std::size_t order_pos_ = 0;
  int couple_round_ = 0;
  // joint mode: the stack of N-tuples is stored in robots[k].stack[i] for each k
  std::size_t joint_n_stack_ = 0;
};

}  // namespace boundloc
