// SPDX-License-Identifier: Apache-2.0
#include "boundloc/sim/validation.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <tuple>

#include "boundloc/platform/posix_clock.hpp"
#include "boundloc/sim/scenario.hpp"
#include "boundloc/sim/tracking.hpp"
#include "boundloc/solver.hpp"

namespace boundloc::sim {

const char* to_string(FaultModel m) noexcept {
  switch (m) {
    case FaultModel::Nominal: return "nominal";
    case FaultModel::Dropouts: return "dropouts";
    case FaultModel::Outliers: return "outliers";
    default: return "dropouts + outliers";
  }
}

namespace {

/// Gross outliers: in 8 % of the epochs one measurement, in 3 % two distinct ones, far beyond
/// their bound (an image coordinate 1.5-12 px off, a base range 0.15-0.6 m off); each
/// shifts one coordinate, so every outlier is one violated bound. Returns how many.
std::uint64_t inject_outliers(std::vector<Problem>& problems, std::uint64_t seed) {
  Rng rng(seed);
  std::uint64_t total = 0;
  for (Problem& p : problems) {
    const double x = rng.uniform();
    const int n = x < 0.08 ? 1 : x < 0.11 ? 2 : 0;
    std::set<std::tuple<std::size_t, std::size_t>> hit;  // (robot, image point or 99 = range)
    for (int j = 0, tries = 0; j < n && tries < 16; ++tries) {
      const std::size_t k = rng.uniform() < 0.5 ? 0 : 1;
      RobotInput& r = p.robots[k];
      const double sign = rng.uniform() < 0.5 ? -1.0 : 1.0;
      const bool image = r.image_points.size() > 0 && (rng.uniform() < 0.7 || !r.has_range_to_base);
      const std::size_t o =
          image ? std::min(r.image_points.size() - 1,
                           static_cast<std::size_t>(rng.uniform(0, static_cast<double>(r.image_points.size()))))
                : 99;
      if ((!image && !r.has_range_to_base) || !hit.insert({k, o}).second) continue;
      if (image) {
        Interval& c = rng.uniform() < 0.5 ? r.image_points[o].u_px : r.image_points[o].v_px;
        const double d = sign * rng.uniform(1.5, 12.0);
        c = Interval(c.lb() + d, c.ub() + d);
      } else {
        const double d = sign * rng.uniform(0.15, 0.6);
        r.range_to_base_m = Interval(r.range_to_base_m.lb() + d, r.range_to_base_m.ub() + d);
      }
      ++j;
      ++total;
    }
  }
  return total;
}

void add(WayStats& w, std::size_t cls, const TrackedRobot& r, bool premise) {
  ++w.robot_epochs[cls];
  if (!r.nonempty) {
    ++w.empty[cls];
    w.guarantee_violations += premise;
    return;
  }
  ++w.with_domain;
  w.sum_wx += r.wx;
  w.sum_wy += r.wy;
  w.sum_wyaw += r.wyaw;
  w.available += r.wx <= 1.0 && r.wy <= 1.0;
  if (!r.contained) {
    ++w.missed[cls];
    w.guarantee_violations += premise;
  }
}

}  // namespace

FlightStats run_validation_flight(const CampaignOptions& opt, std::size_t index) {
  CampaignOptions fo = opt;
  fo.seed = job_seed(opt.seed, 79'000'000ULL + index);
  FlightStats fs;
  fs.model = static_cast<FaultModel>(index % kFaultModels);
  const bool dropouts = fs.model == FaultModel::Dropouts || fs.model == FaultModel::DropoutsOutliers;
  const bool outliers = fs.model == FaultModel::Outliers || fs.model == FaultModel::DropoutsOutliers;
  std::vector<Problem> problems;
  std::vector<TrajectoryEpoch> ep;
  std::vector<std::array<bool, 2>> lost;
  trajectory_sequence(fo, dropouts, problems, ep, lost, false);
  if (outliers) fs.outliers = inject_outliers(problems, job_seed(fo.seed, 80'000'000ULL));
  std::vector<std::size_t> cls(problems.size());
  for (std::size_t e = 0; e < problems.size(); ++e)
    cls[e] =
        static_cast<std::size_t>(std::min(count_bound_violations(problems[e], {ep[e].truth[0], ep[e].truth[1]}), 2));
  const std::vector<TrackingEpoch> tr = track_flight(fo, problems, ep, lost);

  auto ws = std::make_unique<SolverWorkspace<2>>();
  auto res = std::make_unique<Result>();
  const platform::PosixClock clock;
  Solver solver;
  fs.epochs = problems.size();
  for (std::size_t e = 0; e < problems.size(); ++e) {
    Problem p = problems[e];
    p.solver.max_outliers = 1;
    const std::uint64_t t0 = clock.now_us();
    (void)solver.solve(p, ws->view(), &clock, *res);
    fs.ms += static_cast<double>(clock.now_us() - t0) / 1000.0 + tr[e].alone_ms + tr[e].tracked_ms;
    for (std::size_t k = 0; k < 2; ++k) {
      add(fs.ways[0], cls[e], tr[e].alone[k], cls[e] == 0);
      add(fs.ways[1], cls[e], evaluate_robot(*res, k, ep[e].truth[k]), cls[e] <= 1);
      add(fs.ways[2], cls[e], tr[e].tracked[k], tr[e].premise_tracked);
    }
  }
  return fs;
}

void write_record(RecordWriter& w, const FlightStats& f) {
  w.u(static_cast<std::uint64_t>(f.model));
  w.u(f.epochs);
  w.u(f.outliers);
  for (const WayStats& s : f.ways) {
    for (const auto* a : {&s.robot_epochs, &s.empty, &s.missed})
      for (std::uint64_t v : *a) w.u(v);
    w.u(s.available);
    w.u(s.with_domain);
    w.d(s.sum_wx);
    w.d(s.sum_wy);
    w.d(s.sum_wyaw);
    w.u(s.guarantee_violations);
  }
  w.d(f.ms);
}

bool read_record(RecordReader& r, FlightStats& f) {
  std::uint64_t model = 0;
  if (!r.u("model", model, kFaultModels - 1) || !r.u("epochs", f.epochs) || !r.u("outliers", f.outliers)) return false;
  f.model = static_cast<FaultModel>(model);
  for (WayStats& s : f.ways) {
    for (auto [name, a] : {std::pair<const char*, std::array<std::uint64_t, 3>*>{"robot_epochs", &s.robot_epochs},
                           {"empty", &s.empty},
                           {"missed", &s.missed}})
      for (std::uint64_t& v : *a)
        if (!r.u(name, v)) return false;
    if (!r.u("available", s.available) || !r.u("with_domain", s.with_domain) || !r.d("sum_wx", s.sum_wx) ||
        !r.d("sum_wy", s.sum_wy) || !r.d("sum_wyaw", s.sum_wyaw) ||
        !r.u("guarantee_violations", s.guarantee_violations))
      return false;
  }
  return r.d("ms", f.ms);
}

}  // namespace boundloc::sim
