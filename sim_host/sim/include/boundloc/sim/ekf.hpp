// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Extended Kalman filter for a team of robots (evaluation baseline of paper table V).
/// State per robot: x, y, yaw, vx, vy (constant velocity); z, roll and pitch are taken
/// from the altimeter and the IMU. Measurements: image points, base and inter-robot
/// ranges, compass heading, each with the standard deviation of a uniform error over
/// its interval (half-width / sqrt(3)): "tuned on the same error widths".
#include <Eigen/Core>
#include <vector>

#include "boundloc/problem.hpp"

namespace boundloc::sim {

/// Process noise and initial uncertainty of the EKF.
struct EkfSettings {
  double accel_sigma = 0.3;      ///< white acceleration, m/s^2 per sqrt(s)
  double yaw_rate_sigma = 0.05;  ///< yaw random walk, rad per sqrt(s)
  double init_pos_sigma = 0.02;  ///< initial position standard deviation, m
  double init_yaw_sigma = 0.01;  ///< initial heading standard deviation, rad
  double init_vel_sigma = 0.1;   ///< initial velocity standard deviation, m/s
};

/// The filter. Host code (allocates).
class TeamEkf {
 public:
  TeamEkf(const std::vector<Pose>& initial, const EkfSettings& s);
  /// Propagates the state by dt seconds.
  void predict(double dt_s);
  /// One update with every measurement of the epoch (robots in the problem's order).
  void update(const Problem& p);
  /// Current pose of robot k (z, roll, pitch from the last update's priors).
  [[nodiscard]] Pose pose(std::size_t k) const;

 private:
  [[nodiscard]] Eigen::VectorXd predict_measurements(const Problem& p, const Eigen::VectorXd& x) const;
  EkfSettings s_;
  std::size_t n_;
  Eigen::VectorXd x_;
  Eigen::MatrixXd P_;
  std::vector<std::array<double, 3>> zrp_;
};

}  // namespace boundloc::sim
