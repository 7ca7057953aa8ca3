// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// The tracking campaign: the trajectory campaign (table V) solved epoch by epoch with the
/// Tracker (boundloc/tracker.hpp) beside every epoch solved alone, with and without camera
/// dropouts; and its epochs as a sequence (formats/problem-v1.md, "Sequences").
#include <array>
#include <string>
#include <vector>

#include "boundloc/sim/campaign.hpp"
#include "boundloc/tracker.hpp"

namespace boundloc::sim {

/// Motion bounds of the trajectory campaign's robots: 0.5 m/s, 0.2 m/s, 0.5 rad/s, or 1.25
/// times the truth's largest rates when a shortened campaign flies faster.
[[nodiscard]] std::vector<MotionBounds> trajectory_motion(const CampaignOptions& opt);

/// The trajectory campaign's problems and truths; with dropouts, each robot's camera sees
/// nothing during windows of 1-3 s (2-5 s apart), its ranges kept. lost[e][k] says when.
/// Without scheduled_failures, campaign 6's tracking failures are left out (trajectory_problems()).
void trajectory_sequence(const CampaignOptions& opt, bool dropouts, std::vector<Problem>& problems,
                         std::vector<TrajectoryEpoch>& epochs, std::vector<std::array<bool, 2>>& lost,
                         bool scheduled_failures = true);

/// One robot of one epoch, as solved one way.
struct TrackedRobot {
  bool nonempty = false;   ///< the domain exists
  bool contained = false;  ///< the truth is in the hull and in one box
  std::size_t n_boxes = 0;
  double wx = 0, wy = 0, wyaw = 0;  ///< hull widths, m, m, rad
};

/// Robot k of a solver result against its truth.
[[nodiscard]] TrackedRobot evaluate_robot(const Result& r, std::size_t k, const Pose& truth);

/// One epoch, alone and tracked.
struct TrackingEpoch {
  double t_s = 0;
  bool bounds_hold = true;      ///< every measurement interval of the epoch holds its truth
  bool premise_alone = true;    ///< the epoch alone is guaranteed (bounds_hold)
  bool premise_tracked = true;  ///< every epoch since the tracker's last reset has bounds_hold
  TrackPath path = TrackPath::Alone;
  std::array<bool, 2> camera_lost{};
  std::array<TrackedRobot, 2> alone{}, tracked{};
  double alone_ms = 0, tracked_ms = 0;
  std::uint64_t alone_boxes = 0, tracked_boxes = 0;  ///< boxes processed
};

/// Runs the trajectory (with or without dropouts) both ways. Sequential (one tracker).
[[nodiscard]] std::vector<TrackingEpoch> run_tracking(const CampaignOptions& opt, bool dropouts);

/// Solves a flight's epochs (trajectory_sequence()) both ways, alone and with one tracker.
[[nodiscard]] std::vector<TrackingEpoch> track_flight(const CampaignOptions& opt, std::vector<Problem>& problems,
                                                      const std::vector<TrajectoryEpoch>& epochs,
                                                      const std::vector<std::array<bool, 2>>& lost);

/// Largest speed norm, vertical speed and yaw rate of the campaign's truth (finite
/// differences at 1 ms), for the check against trajectory_motion().
[[nodiscard]] std::array<double, 3> trajectory_truth_rates(const CampaignOptions& opt);

}  // namespace boundloc::sim
