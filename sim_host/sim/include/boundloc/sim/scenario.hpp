// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Scenario generation for the simulation study of the paper (section V-A): the
/// room, the 50 test positions, true poses facing the landmarks, bounded-error
/// measurements drawn inside their bounds (seeded, reproducible on every platform),
/// and the translation into a boundloc::Problem.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "boundloc/problem.hpp"

namespace boundloc::sim {

/// Portable pseudo-random generator (SplitMix64): the same seed gives the same
/// numbers with every compiler and standard library.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) noexcept : s_(seed) {}
  /// Next 64 random bits.
  std::uint64_t next() noexcept;
  /// Uniform in [0, 1).
  double uniform() noexcept;
  /// Uniform in [a, b).
  double uniform(double a, double b) noexcept { return a + (b - a) * uniform(); }
  /// Standard normal (Box-Muller).
  double normal() noexcept;

 private:
  std::uint64_t s_;
};

/// Seed of job `index` of a campaign seeded with `seed` (independent streams).
[[nodiscard]] std::uint64_t job_seed(std::uint64_t seed, std::uint64_t index) noexcept;

/// The simulated room (paper fig. 3): base station, landmarks, camera, prior box.
struct Room {
  double x_min = -4.0, x_max = 4.0;  ///< room extent in W, metres
  double y_min = 0.0, y_max = 8.0;
  std::array<double, 3> base{0.0, 0.0, 0.0};
  std::vector<std::array<double, 3>> landmarks;
  Camera camera;
  double flight_z_m = 1.5;  ///< nominal flight altitude
};

/// The room used for every campaign: 8 m x 8 m, base at the middle of the south
/// wall (origin), three landmarks on the north wall.
[[nodiscard]] Room paper_room();

/// The 50 test positions (x, y) in W: 5 columns x 10 rows.
[[nodiscard]] std::vector<std::array<double, 2>> test_positions();

/// Half-widths of the measurement error bounds (paper section V-A).
struct SensorBounds {
  double range_m = 0.05;                                   ///< base and inter-robot UWB ranges
  double pixel_px = 0.5;                                   ///< image points, u and v
  double yaw_rad = 20.0 * 3.14159265358979323846 / 180.0;  ///< compass heading
  double z_m = 0.002;                                      ///< altimeter
  double roll_pitch_rad = 0.001;                           ///< IMU roll and pitch
};

/// One robot of a scenario: its true pose and what it measures.
struct RobotSpec {
  std::int32_t id = 1;
  Pose truth{};
  std::vector<int> visible;  ///< indices into Room::landmarks of the landmarks it sees
  bool range_to_base = true;
};

/// What one epoch consists of, before measurement errors.
struct Scenario {
  Room room;
  std::vector<RobotSpec> robots;
  bool inter_ranges = true;  ///< range between every pair of robots
  SensorBounds bounds;
  double epsilon_m = 0.03;
  double epsilon_yaw_rad = 0.03;
  double epsilon_rel = SolverSettings{}.epsilon_rel;  ///< solver.epsilon_rel
  SearchMode mode = SearchMode::Decoupled;            ///< the solver's search (Joint = the paper's)
};

/// The measured values (centres of the measurement intervals) of one epoch.
struct RobotMeasurements {
  double z_m = 0, roll_rad = 0, pitch_rad = 0, yaw_rad = 0;
  double range_to_base_m = 0;
  std::vector<std::array<double, 2>> uv_px;  ///< one per RobotSpec::visible entry
};
struct Measurements {
  std::vector<RobotMeasurements> robots;
  std::vector<double> inter_range_m;  ///< pairs (0,1), (0,2), ..., (1,2), ... in that order
};

/// A true pose at (x, y) facing the middle of the landmarks' bearings (yaw offset within
/// +-yaw_jitter_rad), altitude flight_z_m +- 0.25 m, roll and pitch within +-2 degrees.
[[nodiscard]] Pose pose_facing_landmarks(const Room& room, double x, double y, Rng& rng,
                                         double yaw_jitter_rad = 3.0 * 3.14159265358979323846 / 180.0);

/// True when every landmark of the room projects into the image of `pose`, at least
/// margin_px inside its border, with Z_c > 0.
[[nodiscard]] bool sees_all_landmarks(const Room& room, const Pose& pose, double margin_px);

/// Exact (error-free) measurements of the scenario. Returns false and explains in
/// `why` when a visible landmark is behind the camera or outside the image.
[[nodiscard]] bool exact_measurements(const Scenario& sc, Measurements& m, std::string* why = nullptr);

/// Adds errors drawn uniformly inside the bounds (strictly: at most 0.999 of each bound).
void add_uniform_errors(const SensorBounds& b, Rng& rng, Measurements& m);

/// The problem: every measurement becomes [value - bound, value + bound], rounded outward.
/// Priors: x, y the room, z/roll/pitch/yaw the measurement intervals.
[[nodiscard]] Problem build_problem(const Scenario& sc, const Measurements& m);

/// exact_measurements + add_uniform_errors(seed) + build_problem. False when not visible.
[[nodiscard]] bool make_problem(const Scenario& sc, std::uint64_t seed, Problem& out, std::string* why = nullptr);

/// Number of measurement intervals of `p` that do not contain the value computed from
/// the true poses (reprojection in double precision). 0 means every bound holds.
[[nodiscard]] int count_bound_violations(const Problem& p, const std::vector<Pose>& truths);

/// True poses of the scenario's robots.
[[nodiscard]] std::vector<Pose> truths(const Scenario& sc);

}  // namespace boundloc::sim
