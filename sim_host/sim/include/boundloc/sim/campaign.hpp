// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Campaigns of the simulation study (paper section V): configurations, one solve
/// per configuration on a thread pool (deterministic by job index), the guarantee
/// check on every configuration, point estimates, and the trajectory campaign.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "boundloc/result.hpp"
#include "boundloc/sim/scenario.hpp"

namespace boundloc::sim {

/// Settings shared by every campaign.
struct CampaignOptions {
  std::size_t n_positions = 50;  ///< test positions used (evenly picked from the 50)
  unsigned threads = 0;          ///< 0 = all cores
  std::uint64_t seed = 1;
  bool progress = true;
  double epsilon_m = 0.03;
  double epsilon_yaw_rad = 0.03;
  double epsilon_rel = SolverSettings{}.epsilon_rel;  ///< solver.epsilon_rel of every problem (decoupled search)
  std::size_t trajectory_epochs = 301;                ///< epochs of the trajectory campaign (10 Hz)
  SearchMode mode = SearchMode::Decoupled;            ///< solver search; Joint is the paper's joint SIVIA
  std::size_t flights = 8;                            ///< flights of the validation campaign
  bool wallclock = true;                              ///< false: the report writes "-" for every wall-clock time
};

/// The configurations of a campaign.
enum class CampaignKind : std::uint8_t { Single, Coop, Reduced };

/// One configuration: which test positions, and the scenario drawn for it.
struct Config {
  std::array<int, 2> pos{-1, -1};  ///< indices into the used positions (second -1 for one robot)
  Scenario scenario;
  std::uint64_t seed = 0;  ///< measurement-error seed
};

/// Indices (into test_positions()) of the n positions used.
[[nodiscard]] std::vector<int> used_positions(std::size_t n);

/// True pose at test position `index` (the same in every campaign for a given seed).
[[nodiscard]] Pose position_truth(const Room& room, int index, std::uint64_t seed);

/// All configurations of a campaign: single = one per position; coop and reduced =
/// every ordered pair of distinct positions (robot 2 sees only landmark 2 when reduced).
[[nodiscard]] std::vector<Config> make_configs(CampaignKind kind, const CampaignOptions& opt);

/// What is kept of one robot's solve.
struct RobotOutcome {
  PoseBox hull;
  std::size_t n_boxes = 0;
  int components = 0;      ///< connected parts of the subpaving's (x, y) projection
  bool contained = false;  ///< truth in the hull and in one box of the subpaving
  Pose truth{};
  Pose center{};                ///< centre of the hull (CoB)
  Pose interval_lm{};           ///< LM from the CoB, clamped to the hull
  Pose lm_truth{};              ///< LM from the truth, unconstrained
  Pose lm_centre{};             ///< LM from the room centre (prior-box centre), unconstrained
  Pose lm_centre_yaw0{};        ///< LM from the room centre with heading 0 (facing +x), unconstrained
  std::vector<XyYawBox> boxes;  ///< kept only when asked
};

/// What is kept of one configuration's solve.
struct Outcome {
  SolveStatus status = SolveStatus::Running;
  std::uint64_t solve_us = 0;
  std::uint64_t boxes_processed = 0;
  int bound_violations = 0;  ///< measurement intervals not containing the truth (0 here)
  std::vector<RobotOutcome> robots;
  /// True when every bound holds and some robot's truth is outside its enclosure.
  [[nodiscard]] bool guarantee_violated() const noexcept;
};

/// Solves one problem and evaluates it against the truths. Thread-safe (uses a
/// thread-local workspace). keep_boxes stores the subpavings; estimates runs the LM variants.
[[nodiscard]] Outcome solve_and_evaluate(const Problem& problem, const std::vector<Pose>& truths, bool keep_boxes,
                                         bool estimates);

/// Builds and solves one configuration (InvalidProblem when a landmark is not visible).
[[nodiscard]] Outcome run_config(const Config& config, bool keep_boxes, bool estimates);

/// Runs every configuration (parallel, results in configuration order).
/// keep_boxes(i) says which configurations keep their subpavings.
[[nodiscard]] std::vector<Outcome> run_configs(const std::vector<Config>& configs, const CampaignOptions& opt,
                                               const std::string& label, bool estimates,
                                               const std::vector<bool>& keep_boxes = {});

/// Horizontal position error (m) and absolute heading error (rad, wrapped).
[[nodiscard]] double horizontal_error(const Pose& a, const Pose& b) noexcept;
[[nodiscard]] double heading_error(const Pose& a, const Pose& b) noexcept;

/// Number of connected parts of the (x, y) projection of boxes (touching boxes connect).
[[nodiscard]] int count_components(const std::vector<XyYawBox>& boxes);

/// One epoch of the trajectory campaign.
struct TrajectoryEpoch {
  double t_s = 0;
  int bound_violations = 0;   ///< > 0 at the tracking-failure epochs
  Outcome interval;           ///< the interval method, each epoch alone
  std::array<Pose, 2> ekf{};  ///< EKF estimate after the epoch's update
  std::array<Pose, 2> truth{};
};

/// True pose of robot k (0 or 1) at time t_s of the trajectory campaign.
[[nodiscard]] Pose trajectory_truth(const CampaignOptions& opt, int k, double t_s);

/// The trajectory campaign's problems and truths (epochs without solver outcomes); without
/// scheduled_failures no measurement leaves its bound (the same draws otherwise).
void trajectory_problems(const CampaignOptions& opt, std::vector<Problem>& problems,
                         std::vector<TrajectoryEpoch>& epochs, bool scheduled_failures = true);

/// Runs the EKF of the trajectory campaign over the epochs (sets each epoch's ekf).
void trajectory_ekf(const std::vector<Problem>& problems, std::vector<TrajectoryEpoch>& epochs);

/// Two robots flying along x in front of the landmarks; image errors biased and
/// correlated in time, a few epochs where tracking fails beyond its bound.
[[nodiscard]] std::vector<TrajectoryEpoch> run_trajectory(const CampaignOptions& opt);

}  // namespace boundloc::sim
