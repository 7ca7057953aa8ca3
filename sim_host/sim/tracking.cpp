// SPDX-License-Identifier: Apache-2.0
#include "boundloc/sim/tracking.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "boundloc/interval_angle.hpp"
#include "boundloc/platform/posix_clock.hpp"
#include "boundloc/sim/scenario.hpp"
#include "boundloc/solver.hpp"

namespace boundloc::sim {

std::array<double, 3> trajectory_truth_rates(const CampaignOptions& opt) {
  std::array<double, 3> r{};
  const double dt = 1e-3, end = 0.1 * static_cast<double>(std::max<std::size_t>(opt.trajectory_epochs, 2) - 1);
  for (int k = 0; k < 2; ++k)
    for (double t = 0; t + dt <= end; t += dt) {
      const Pose a = trajectory_truth(opt, k, t), b = trajectory_truth(opt, k, t + dt);
      r[0] = std::max(r[0], std::hypot(b[0] - a[0], b[1] - a[1]) / dt);
      r[1] = std::max(r[1], std::fabs(b[2] - a[2]) / dt);
      r[2] = std::max(r[2], yaw_distance(b[5], a[5]) / dt);
    }
  return r;
}

std::vector<MotionBounds> trajectory_motion(const CampaignOptions& opt) {
  // A small UAV's limits, raised to 1.25 times the truth's when a short campaign flies faster.
  const std::array<double, 3> r = trajectory_truth_rates(opt);
  std::vector<MotionBounds> m(2);
  for (std::size_t k = 0; k < 2; ++k) {
    m[k].id = static_cast<std::int32_t>(k + 1);
    m[k].max_speed_mps = std::max(0.5, 1.25 * r[0]);
    m[k].max_vertical_speed_mps = std::max(0.2, 1.25 * r[1]);
    m[k].max_yaw_rate_rps = std::max(0.5, 1.25 * r[2]);
  }
  return m;
}

void trajectory_sequence(const CampaignOptions& opt, bool dropouts, std::vector<Problem>& problems,
                         std::vector<TrajectoryEpoch>& epochs, std::vector<std::array<bool, 2>>& lost,
                         bool scheduled_failures) {
  trajectory_problems(opt, problems, epochs, scheduled_failures);
  lost.assign(problems.size(), {false, false});
  if (!dropouts) return;
  Rng rng(job_seed(opt.seed, 78'000'000ULL));  // its own draws: the base errors are unchanged
  const double end = epochs.empty() ? 0.0 : epochs.back().t_s;
  for (std::size_t k = 0; k < 2; ++k) {
    for (double t0 = rng.uniform(0.5, 3.0); t0 < end;) {
      const double t1 = t0 + rng.uniform(1.0, 3.0);
      for (std::size_t e = 0; e < problems.size(); ++e)
        if (epochs[e].t_s >= t0 && epochs[e].t_s < t1) {
          problems[e].robots[k].image_points.clear();
          lost[e][k] = true;
        }
      t0 = t1 + rng.uniform(2.0, 5.0);
    }
  }
}

TrackedRobot evaluate_robot(const Result& r, std::size_t k, const Pose& truth) {
  TrackedRobot o;
  const RobotResult& rr = r.robots[k];
  o.nonempty = r.status != SolveStatus::Infeasible && r.status != SolveStatus::InvalidProblem && rr.boxes.size() > 0;
  if (!o.nonempty) return o;
  o.contained = rr.contains(truth);
  o.n_boxes = rr.boxes.size();
  o.wx = rr.hull[pose::kX].diam();
  o.wy = rr.hull[pose::kY].diam();
  o.wyaw = rr.hull[pose::kYaw].diam();
  return o;
}

std::vector<TrackingEpoch> run_tracking(const CampaignOptions& opt, bool dropouts) {
  std::vector<Problem> problems;
  std::vector<TrajectoryEpoch> ep;
  std::vector<std::array<bool, 2>> lost;
  trajectory_sequence(opt, dropouts, problems, ep, lost);
  return track_flight(opt, problems, ep, lost);
}

std::vector<TrackingEpoch> track_flight(const CampaignOptions& opt, std::vector<Problem>& problems,
                                        const std::vector<TrajectoryEpoch>& ep,
                                        const std::vector<std::array<bool, 2>>& lost) {
  const std::vector<MotionBounds> motion = trajectory_motion(opt);
  auto ws = std::make_unique<SolverWorkspace<2>>();
  auto res = std::make_unique<Result>();
  auto tracker = std::make_unique<Tracker>();
  const platform::PosixClock clock;
  Solver solver;
  std::vector<TrackingEpoch> out(problems.size());
  bool premise = true, fresh = true;
  for (std::size_t e = 0; e < problems.size(); ++e) {
    Problem& p = problems[e];
    p.solver.mode = opt.mode;
    TrackingEpoch& o = out[e];
    o.t_s = ep[e].t_s;
    o.camera_lost = lost[e];
    o.bounds_hold = count_bound_violations(p, {ep[e].truth[0], ep[e].truth[1]}) == 0;
    o.premise_alone = o.bounds_hold;
    premise = (fresh || premise) && o.bounds_hold;
    o.premise_tracked = premise;
    std::uint64_t t0 = clock.now_us();
    (void)solver.solve(p, ws->view(), &clock, *res);
    o.alone_ms = static_cast<double>(clock.now_us() - t0) / 1000.0;
    o.alone_boxes = res->stats.boxes_processed;
    for (std::size_t k = 0; k < 2; ++k) o.alone[k] = evaluate_robot(*res, k, ep[e].truth[k]);
    const auto t_us = static_cast<std::uint64_t>(std::llround(ep[e].t_s * 1e6));
    t0 = clock.now_us();
    o.path = tracker->solve(t_us, p, motion, ws->view(), &clock, *res);
    o.tracked_ms = static_cast<double>(clock.now_us() - t0) / 1000.0;
    o.tracked_boxes = res->stats.boxes_processed;
    for (std::size_t k = 0; k < 2; ++k) o.tracked[k] = evaluate_robot(*res, k, ep[e].truth[k]);
    // After a violation or an infeasible epoch the next one starts from its own measurements.
    fresh = o.path == TrackPath::Violation || o.path == TrackPath::Infeasible;
  }
  return out;
}

}  // namespace boundloc::sim
