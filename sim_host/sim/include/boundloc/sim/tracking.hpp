// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// The tracking campaign: the trajectory campaign (table V) solved epoch by epoch with the
/// Tracker (boundloc/tracker.hpp) beside every epoch solved alone, with and without camera
/// dropouts; and its epochs as a sequence (formats/problem-v1.md, "Sequences").
#include <array>
#include <string>
#include <vector>

#include "boundloc/report/stats.hpp"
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

/// Landmarks occluded one at a time: each robot loses each landmark's image point for
/// windows of 1-3 s, 1-4 s apart (its own draws; ranges and the other landmarks kept), so
/// that epochs see 0, 1, 2 or 3 landmarks. lost[e][k] is set when robot k sees none.
void occlude_landmarks(const CampaignOptions& opt, std::vector<Problem>& problems,
                       const std::vector<TrajectoryEpoch>& epochs, std::vector<std::array<bool, 2>>& lost);

/// Landmarks in robot k's view in problem p: the distinct landmark ids of its image points
/// (the landmarks with observations in the epoch's problem), 0 when k is not a robot of p.
[[nodiscard]] std::size_t landmarks_in_view(const Problem& p, std::size_t k);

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
  std::array<std::size_t, 2> landmarks{};  ///< landmarks_in_view() of each robot
  std::array<TrackedRobot, 2> alone{}, tracked{};
  double alone_ms = 0, tracked_ms = 0;
  std::uint64_t alone_boxes = 0, tracked_boxes = 0;  ///< boxes processed
};

/// The flights of the tracking campaign: campaign 6 as flown (table V), with camera
/// dropouts (trajectory_sequence()), with landmarks occluded one at a time (occlude_landmarks()).
enum class TrackingSequence : std::uint8_t { TableV, Dropouts, Occlusions };

/// Runs one flight both ways. Sequential (one tracker).
[[nodiscard]] std::vector<TrackingEpoch> run_tracking(const CampaignOptions& opt, TrackingSequence sequence);
/// run_tracking() of the table V flight, or with dropouts.
[[nodiscard]] inline std::vector<TrackingEpoch> run_tracking(const CampaignOptions& opt, bool dropouts) {
  return run_tracking(opt, dropouts ? TrackingSequence::Dropouts : TrackingSequence::TableV);
}

/// Solves a flight's epochs (trajectory_sequence()) both ways, alone and with one tracker.
[[nodiscard]] std::vector<TrackingEpoch> track_flight(const CampaignOptions& opt, std::vector<Problem>& problems,
                                                      const std::vector<TrajectoryEpoch>& epochs,
                                                      const std::vector<std::array<bool, 2>>& lost);

/// Visibility classes of a robot-epoch: 0, 1, 2, and 3 or more landmarks in view.
inline constexpr std::size_t kVisibilityClasses = 4;

/// One visibility class of a flight solved one way. The solve is joint (both robots in one
/// Solver call), so time and boxes processed are the epoch's, counted once per robot-epoch
/// of the class; boxes and widths are the robot's own.
struct VisibilityClass {
  std::size_t robot_epochs = 0;          ///< robot-epochs of the class
  std::size_t with_domain = 0;           ///< of them, with a nonempty domain
  report::Summary epoch_ms;              ///< solve time of the robot-epoch's epoch, ms
  double processed_mean = 0;             ///< boxes processed by the epoch's solve, mean
  double boxes_mean = 0;                 ///< boxes of the robot's domain, mean over with_domain
  report::Summary wx_m, wy_m, wyaw_rad;  ///< hull widths over with_domain
  std::size_t outside_premise = 0;       ///< truth outside (or no domain) while the premise holds
  std::size_t outside_all = 0;           ///< truth outside (or no domain), premise or not
};

/// The robot-epochs of a flight by visibility class (TrackingEpoch::landmarks, 3 and more
/// together), solved alone or tracked.
[[nodiscard]] std::array<VisibilityClass, kVisibilityClasses> visibility_classes(
    const std::vector<TrackingEpoch>& flight, bool tracked);

/// Largest speed norm, vertical speed and yaw rate of the campaign's truth (finite
/// differences at 1 ms), for the check against trajectory_motion().
[[nodiscard]] std::array<double, 3> trajectory_truth_rates(const CampaignOptions& opt);

}  // namespace boundloc::sim
