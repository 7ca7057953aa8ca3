// SPDX-License-Identifier: Apache-2.0
#include "boundloc/sim/campaign.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numeric>
#include <numbers>

#include "boundloc/estimate.hpp"
#include "boundloc/platform/posix_clock.hpp"
#include "boundloc/report/parallel.hpp"
#include "boundloc/sim/ekf.hpp"
#include "boundloc/solver.hpp"

namespace boundloc::sim {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

struct ThreadState {
  SolverWorkspace<kMaxRobots> ws;
  Result result;
};

ThreadState& thread_state() {
  thread_local std::unique_ptr<ThreadState> s;
  if (!s) s = std::make_unique<ThreadState>();
  return *s;
}

PoseBox wide_box() {
  PoseBox b;
  for (std::size_t k = 0; k < 6; ++k) b[k] = Interval(-1e4, 1e4);
  return b;
}

/// Levenberg-Marquardt for all robots from `start`: block Gauss-Seidel rounds of
/// refine_pose (each robot with the others fixed at their current estimates).
std::vector<Pose> lm_team(const Problem& p, const std::vector<Pose>& start, const std::vector<PoseBox>& hulls) {
  std::vector<Pose> est = start;
  std::array<Pose, kMaxRobots> others{};
  const int rounds = p.robots.size() > 1 ? 4 : 1;
  for (int round = 0; round < rounds; ++round)
    for (std::size_t r = 0; r < p.robots.size(); ++r) {
      for (std::size_t k = 0; k < p.robots.size(); ++k) others[k] = est[k];
      (void)refine_pose(p, r, others, hulls[r], est[r]);
    }
  return est;
}

}  // namespace

bool Outcome::guarantee_violated() const noexcept {
  if (bound_violations != 0) return false;
  for (const auto& r : robots)
    if (!r.contained) return true;
  return false;
}

std::vector<int> used_positions(std::size_t n) {
  const std::size_t total = test_positions().size();
  n = std::clamp<std::size_t>(n, 1, total);
  std::vector<int> idx;
  for (std::size_t k = 0; k < n; ++k) idx.push_back(static_cast<int>(k * total / n));
  return idx;
}

Pose position_truth(const Room& room, int index, std::uint64_t seed) {
  const auto pos = test_positions()[static_cast<std::size_t>(index)];
  Rng rng(job_seed(seed, 1'000'000ULL + static_cast<std::uint64_t>(index)));
  Pose p = pose_facing_landmarks(room, pos[0], pos[1], rng);
  for (int tries = 0; tries < 64 && !sees_all_landmarks(room, p, 10.0); ++tries)  // redraw until all in view
    p = pose_facing_landmarks(room, pos[0], pos[1], rng);
  return p;
}

std::vector<Config> make_configs(CampaignKind kind, const CampaignOptions& opt) {
  const Room room = paper_room();
  const std::vector<int> used = used_positions(opt.n_positions);
  std::vector<Config> out;
  auto base_scenario = [&]() {
    Scenario sc;
    sc.room = room;
    sc.epsilon_m = opt.epsilon_m;
    sc.epsilon_rel = opt.epsilon_rel;
    sc.epsilon_yaw_rad = opt.epsilon_yaw_rad;
    sc.mode = opt.mode;
    return sc;
  };
  const std::vector<int> all_lm{0, 1, 2};
  const std::uint64_t kind_tag = static_cast<std::uint64_t>(kind) * 10'000'000ULL;
  if (kind == CampaignKind::Single) {
    for (std::size_t i = 0; i < used.size(); ++i) {
      Config c;
      c.pos = {static_cast<int>(i), -1};
      c.scenario = base_scenario();
      c.scenario.inter_ranges = false;
      c.scenario.robots.push_back(RobotSpec{1, position_truth(room, used[i], opt.seed), all_lm, true});
      c.seed = job_seed(opt.seed, kind_tag + i);
      out.push_back(std::move(c));
    }
    return out;
  }
  for (std::size_t i = 0; i < used.size(); ++i)
    for (std::size_t j = 0; j < used.size(); ++j) {
      if (i == j) continue;
      Config c;
      c.pos = {static_cast<int>(i), static_cast<int>(j)};
      c.scenario = base_scenario();
      c.scenario.robots.push_back(RobotSpec{1, position_truth(room, used[i], opt.seed), all_lm, true});
      c.scenario.robots.push_back(RobotSpec{2, position_truth(room, used[j], opt.seed),
                                            kind == CampaignKind::Reduced ? std::vector<int>{1} : all_lm, true});
      c.seed = job_seed(opt.seed, kind_tag + i * 1000 + j);
      out.push_back(std::move(c));
    }
  return out;
}

double horizontal_error(const Pose& a, const Pose& b) noexcept {
  return std::hypot(a[pose::kX] - b[pose::kX], a[pose::kY] - b[pose::kY]);
}

double heading_error(const Pose& a, const Pose& b) noexcept {
  double d = std::fmod(a[pose::kYaw] - b[pose::kYaw], 2 * std::numbers::pi);
  if (d > std::numbers::pi) d -= 2 * std::numbers::pi;
  if (d < -std::numbers::pi) d += 2 * std::numbers::pi;
  return std::fabs(d);
}

int count_components(const std::vector<XyYawBox>& boxes) {
  const std::size_t n = boxes.size();
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](std::size_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  auto touch = [](const Interval& a, const Interval& b) {
    constexpr double kTol = 1e-9;
    return a.lb() <= b.ub() + kTol && b.lb() <= a.ub() + kTol;
  };
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b)
      if (touch(boxes[a][0], boxes[b][0]) && touch(boxes[a][1], boxes[b][1])) parent[find(a)] = find(b);
  int c = 0;
  for (std::size_t a = 0; a < n; ++a)
    if (find(a) == a) ++c;
  return c;
}

Outcome solve_and_evaluate(const Problem& problem, const std::vector<Pose>& tr, bool keep_boxes, bool estimates) {
  ThreadState& ts = thread_state();
  static const platform::PosixClock clock;
  Solver solver;
  Outcome o;
  o.bound_violations = count_bound_violations(problem, tr);
  o.status = solver.solve(problem, ts.ws.view(), &clock, ts.result);
  o.solve_us = ts.result.stats.solve_us;
  o.boxes_processed = ts.result.stats.boxes_processed;
  const Result& res = ts.result;
  std::vector<Pose> centres, truths_v;
  std::vector<PoseBox> hulls, wide;
  for (std::size_t k = 0; k < problem.robots.size(); ++k) {
    RobotOutcome ro;
    ro.truth = k < tr.size() ? tr[k] : Pose{};
    if (k < res.robots.size() && o.status != SolveStatus::InvalidProblem) {
      const RobotResult& rr = res.robots[k];
      ro.hull = rr.hull;
      ro.n_boxes = rr.boxes.size();
      ro.center = rr.center;
      std::vector<XyYawBox> boxes(rr.boxes.begin(), rr.boxes.end());
      ro.contained = !rr.hull.is_empty() && rr.contains(ro.truth);  // yaw modulo 2 pi
      ro.components = count_components(boxes);
      if (keep_boxes) ro.boxes = std::move(boxes);
    } else {
      ro.hull.set_empty();
    }
    centres.push_back(ro.center);
    truths_v.push_back(ro.truth);
    hulls.push_back(ro.hull);
    wide.push_back(wide_box());
    o.robots.push_back(std::move(ro));
  }
  if (estimates && o.status != SolveStatus::Infeasible && o.status != SolveStatus::InvalidProblem) {
    const std::vector<Pose> ilm = lm_team(problem, centres, hulls);
    const std::vector<Pose> lmt = lm_team(problem, truths_v, wide);
    std::vector<Pose> room_centre;
    for (std::size_t k = 0; k < problem.robots.size(); ++k) {
      Pose c{};
      for (std::size_t d = 0; d < 6; ++d) c[d] = problem.robots[k].prior[d].mid();
      room_centre.push_back(c);
    }
    const std::vector<Pose> lmc = lm_team(problem, room_centre, wide);
    for (Pose& c : room_centre) c[pose::kYaw] = 0.0;
    const std::vector<Pose> lmc0 = lm_team(problem, room_centre, wide);
    for (std::size_t k = 0; k < problem.robots.size(); ++k) {
      o.robots[k].interval_lm = ilm[k];
      o.robots[k].lm_truth = lmt[k];
      o.robots[k].lm_centre = lmc[k];
      o.robots[k].lm_centre_yaw0 = lmc0[k];
    }
  }
  return o;
}

Outcome run_config(const Config& config, bool keep_boxes, bool estimates) {
  Problem p;
  if (!make_problem(config.scenario, config.seed, p)) {
    Outcome o;
    o.status = SolveStatus::InvalidProblem;  // a landmark not visible: reported as invalid
    return o;
  }
  return solve_and_evaluate(p, truths(config.scenario), keep_boxes, estimates);
}

std::vector<Outcome> run_configs(const std::vector<Config>& configs, const CampaignOptions& opt,
                                 const std::string& label, bool estimates, const std::vector<bool>& keep_boxes) {
  std::vector<Outcome> out(configs.size());
  report::parallel_for(
      configs.size(),
      [&](std::size_t i) { out[i] = run_config(configs[i], i < keep_boxes.size() && keep_boxes[i], estimates); },
      opt.threads, opt.progress ? label : std::string());
  return out;
}

Pose trajectory_truth(const CampaignOptions& opt, int k, double t) {
  const Room room = paper_room();
  const double duration = 0.1 * static_cast<double>(std::max<std::size_t>(opt.trajectory_epochs, 2) - 1);
  // Truth: R1 along y = 2.0, R2 along y = 3.2, both from x = -2.4 to x = 2.4, with
  // small lateral, vertical and heading motions; both keep facing the landmarks.
  const double s = t / duration;
  const double y0 = k == 0 ? 2.0 : 3.2;
  const double x = -2.4 + 4.8 * s + (k == 0 ? 0.0 : -0.3);
  const double y = y0 + 0.15 * std::sin(2 * std::numbers::pi * t / 9.0 + k);
  Pose p{};
  p[pose::kX] = x;
  p[pose::kY] = y;
  p[pose::kZ] = room.flight_z_m + (k == 0 ? 0.0 : 0.3) + 0.05 * std::sin(2 * std::numbers::pi * t / 7.0);
  p[pose::kRoll] = 1.5 * kDeg * std::sin(2 * std::numbers::pi * t / 3.0 + k);
  p[pose::kPitch] = 1.5 * kDeg * std::cos(2 * std::numbers::pi * t / 4.0 + k);
  p[pose::kYaw] = std::atan2(8.0 - y, 0.0 - x) + 4.0 * kDeg * std::sin(2 * std::numbers::pi * t / 11.0 + k);
  return p;
}

void trajectory_problems(const CampaignOptions& opt, std::vector<Problem>& problems,
                         std::vector<TrajectoryEpoch>& epochs, bool scheduled_failures) {
  const Room room = paper_room();
  const std::size_t n = std::max<std::size_t>(opt.trajectory_epochs, 2);
  const double dt = 0.1;
  const double duration = dt * static_cast<double>(n - 1);
  Rng rng(job_seed(opt.seed, 77'000'000ULL));
  SensorBounds bounds;

  auto truth_at = [&](int k, double t) { return trajectory_truth(opt, k, t); };

  // Image errors: per robot, landmark and axis a constant bias within +-0.25 px plus a
  // first-order Gauss-Markov process (time constant 1 s), clipped to 0.49 px in total.
  struct Track {
    double bias, state;
  };
  std::array<std::array<std::array<Track, 2>, 3>, 2> track{};
  for (auto& r : track)
    for (auto& l : r)
      for (auto& a : l) a = Track{rng.uniform(-0.25, 0.25), 0.0};
  const double a_gm = std::exp(-dt / 1.0);
  const double gm_sigma = 0.15;
  // Range and compass errors: bias plus white, inside the bounds.
  std::array<double, 2> range_bias{rng.uniform(-0.02, 0.02), rng.uniform(-0.02, 0.02)};
  const double inter_bias = rng.uniform(-0.02, 0.02);
  std::array<double, 2> yaw_bias{rng.uniform(-10.0, 10.0) * kDeg, rng.uniform(-10.0, 10.0) * kDeg};

  // Tracking failures beyond the bound: robot 1's landmark 1 is tracked 2.5 px off at
  // t = 2.0-2.2 s, landmark 3 jumps 8 px at t = 15.9-16.1 s, robot 2's landmark 2 is
  // 6 px off at t = 19.8-20.4 s (scaled with the campaign's duration).
  struct Failure {
    double t0, t1;
    int robot, landmark;
    double du, dv;
  };
  const double scale = duration / 30.0;
  const std::vector<Failure> failures{{2.0 * scale, 2.25 * scale, 0, 0, 2.5, 0.0},
                                      {15.9 * scale, 16.15 * scale, 0, 2, 8.0, -3.0},
                                      {19.8 * scale, 20.45 * scale, 1, 1, -6.0, 2.0}};

  epochs.assign(n, TrajectoryEpoch{});
  problems.assign(n, Problem{});
  for (std::size_t e = 0; e < n; ++e) {
    const double t = dt * static_cast<double>(e);
    Scenario sc;
    sc.room = room;
    sc.epsilon_m = opt.epsilon_m;
    sc.epsilon_rel = opt.epsilon_rel;
    sc.epsilon_yaw_rad = opt.epsilon_yaw_rad;
    sc.mode = opt.mode;
    for (int k = 0; k < 2; ++k) sc.robots.push_back(RobotSpec{k + 1, truth_at(k, t), {0, 1, 2}, true});
    Measurements m;
    if (!exact_measurements(sc, m)) {  // keep only the landmarks in view
      for (auto& r : sc.robots) {
        std::vector<int> vis;
        for (int li : r.visible) {
          double u = 0, v = 0;
          if (project_point(room.camera, r.truth, room.landmarks[static_cast<std::size_t>(li)], u, v) && u >= 0 &&
              u <= room.camera.width && v >= 0 && v <= room.camera.height)
            vis.push_back(li);
        }
        r.visible = vis;
      }
      (void)exact_measurements(sc, m);
    }
    for (std::size_t k = 0; k < 2; ++k) {
      RobotMeasurements& rm = m.robots[k];
      rm.z_m += 0.999 * bounds.z_m * rng.uniform(-1, 1);
      rm.roll_rad += 0.999 * bounds.roll_pitch_rad * rng.uniform(-1, 1);
      rm.pitch_rad += 0.999 * bounds.roll_pitch_rad * rng.uniform(-1, 1);
      rm.yaw_rad += yaw_bias[k] + 8.0 * kDeg * rng.uniform(-1, 1);
      rm.range_to_base_m += range_bias[k] + 0.025 * rng.uniform(-1, 1);
      for (std::size_t o = 0; o < rm.uv_px.size(); ++o) {
        const auto li = static_cast<std::size_t>(sc.robots[k].visible[o]);
        for (std::size_t a = 0; a < 2; ++a) {
          Track& tr = track[k][li][a];
          tr.state = a_gm * tr.state + gm_sigma * std::sqrt(1 - a_gm * a_gm) * rng.normal();
          const double err = std::clamp(tr.bias + tr.state, -0.49, 0.49);
          rm.uv_px[o][a] += err;
        }
        for (const Failure& f : failures)
          if (scheduled_failures && t >= f.t0 && t <= f.t1 && static_cast<int>(k) == f.robot &&
              static_cast<int>(li) == f.landmark) {
            rm.uv_px[o][0] += f.du;
            rm.uv_px[o][1] += f.dv;
          }
      }
    }
    for (double& d : m.inter_range_m) d += inter_bias + 0.025 * rng.uniform(-1, 1);
    problems[e] = build_problem(sc, m);
    epochs[e].t_s = t;
    epochs[e].truth = {sc.robots[0].truth, sc.robots[1].truth};
  }
}

std::vector<TrajectoryEpoch> run_trajectory(const CampaignOptions& opt) {
  std::vector<Problem> problems;
  std::vector<TrajectoryEpoch> epochs;
  trajectory_problems(opt, problems, epochs);
  const std::size_t n = epochs.size();
  report::parallel_for(
      n,
      [&](std::size_t e) {
        const std::vector<Pose> tr{epochs[e].truth[0], epochs[e].truth[1]};
        epochs[e].bound_violations = count_bound_violations(problems[e], tr);
        epochs[e].interval = solve_and_evaluate(problems[e], tr, false, true);
      },
      opt.threads, opt.progress ? "trajectory" : "");
  trajectory_ekf(problems, epochs);
  return epochs;
}

void trajectory_ekf(const std::vector<Problem>& problems, std::vector<TrajectoryEpoch>& epochs) {
  const std::size_t n = std::min(problems.size(), epochs.size());
  if (n == 0) return;
  const double dt = n > 1 ? epochs[1].t_s - epochs[0].t_s : 0.1;
  TeamEkf ekf({epochs[0].truth[0], epochs[0].truth[1]}, EkfSettings{});
  for (std::size_t e = 0; e < n; ++e) {
    if (e > 0) ekf.predict(dt);
    ekf.update(problems[e]);
    epochs[e].ekf = {ekf.pose(0), ekf.pose(1)};
  }
}

}  // namespace boundloc::sim
