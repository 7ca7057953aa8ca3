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

void occlude_landmarks(const CampaignOptions& opt, std::vector<Problem>& problems,
                       const std::vector<TrajectoryEpoch>& epochs, std::vector<std::array<bool, 2>>& lost) {
  lost.assign(problems.size(), {false, false});
  Rng rng(job_seed(opt.seed, 79'000'000ULL));  // its own draws: the base errors are unchanged
  const double end = epochs.empty() ? 0.0 : epochs.back().t_s;
  const std::size_t n = std::min(problems.size(), epochs.size());
  std::vector<std::array<std::array<bool, 3>, 2>> hidden(n);
  for (std::size_t k = 0; k < 2; ++k)
    for (std::size_t li = 0; li < 3; ++li)
      for (double t0 = rng.uniform(0.0, 3.0); t0 < end;) {
        const double t1 = t0 + rng.uniform(1.0, 3.0);
        for (std::size_t e = 0; e < n; ++e)
          if (epochs[e].t_s >= t0 && epochs[e].t_s < t1) hidden[e][k][li] = true;
        t0 = t1 + rng.uniform(1.0, 4.0);
      }
  for (std::size_t e = 0; e < n; ++e)
    for (std::size_t k = 0; k < 2 && k < problems[e].robots.size(); ++k) {
      auto& pts = problems[e].robots[k].image_points;
      StaticVector<ImagePoint, kMaxObservationsPerRobot> kept;
      const auto& marks = problems[e].landmarks;
      for (const ImagePoint& ip : pts) {
        bool hide = false;
        for (std::size_t li = 0; li < 3 && li < marks.size(); ++li)
          hide = hide || (hidden[e][k][li] && ip.landmark_id == marks[li].id);
        if (!hide) (void)kept.push_back(ip);
      }
      pts = kept;
      lost[e][k] = pts.empty();
    }
}

std::size_t landmarks_in_view(const Problem& p, std::size_t k) {
  if (k >= p.robots.size()) return 0;
  const auto& pts = p.robots[k].image_points;
  std::size_t n = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    bool first = true;
    for (std::size_t j = 0; j < i; ++j) first = first && pts[j].landmark_id != pts[i].landmark_id;
    n += first;
  }
  return n;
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

std::vector<TrackingEpoch> run_tracking(const CampaignOptions& opt, TrackingSequence sequence) {
  std::vector<Problem> problems;
  std::vector<TrajectoryEpoch> ep;
  std::vector<std::array<bool, 2>> lost;
  trajectory_sequence(opt, sequence == TrackingSequence::Dropouts, problems, ep, lost);
  if (sequence == TrackingSequence::Occlusions) occlude_landmarks(opt, problems, ep, lost);
  return track_flight(opt, problems, ep, lost);
}

std::array<VisibilityClass, kVisibilityClasses> visibility_classes(const std::vector<TrackingEpoch>& flight,
                                                                   bool tracked) {
  std::array<VisibilityClass, kVisibilityClasses> out{};
  std::array<std::vector<double>, kVisibilityClasses> ms, wx, wy, wyaw;
  for (const TrackingEpoch& e : flight)
    for (std::size_t k = 0; k < 2; ++k) {
      const std::size_t c = std::min(e.landmarks[k], kVisibilityClasses - 1);
      VisibilityClass& v = out[c];
      ++v.robot_epochs;
      ms[c].push_back(tracked ? e.tracked_ms : e.alone_ms);
      v.processed_mean += static_cast<double>(tracked ? e.tracked_boxes : e.alone_boxes);
      const TrackedRobot& r = (tracked ? e.tracked : e.alone)[k];
      const bool premise = tracked ? e.premise_tracked : e.premise_alone;
      if (!r.nonempty || !r.contained) {
        ++v.outside_all;
        v.outside_premise += premise;
      }
      if (!r.nonempty) continue;
      ++v.with_domain;
      v.boxes_mean += static_cast<double>(r.n_boxes);
      wx[c].push_back(r.wx);
      wy[c].push_back(r.wy);
      wyaw[c].push_back(r.wyaw);
    }
  for (std::size_t c = 0; c < kVisibilityClasses; ++c) {
    VisibilityClass& v = out[c];
    v.processed_mean /= std::max<double>(1.0, static_cast<double>(v.robot_epochs));
    v.boxes_mean /= std::max<double>(1.0, static_cast<double>(v.with_domain));
    v.epoch_ms = report::summarize(ms[c]);
    v.wx_m = report::summarize(wx[c]);
    v.wy_m = report::summarize(wy[c]);
    v.wyaw_rad = report::summarize(wyaw[c]);
  }
  return out;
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
    for (std::size_t k = 0; k < 2; ++k) o.landmarks[k] = landmarks_in_view(p, k);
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
