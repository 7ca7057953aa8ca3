// SPDX-License-Identifier: Apache-2.0
// Campaign 8 (issue 13): q-relaxed solving on campaign 2's configurations, clean and with
// one measurement pushed outside its bound. Run: boundloc-sim outliers [--positions N].
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "boundloc/sim/study.hpp"
#include "boundloc/solver.hpp"

namespace boundloc::sim {

namespace {

/// One solve: time, boxes, robot 1's x width, truth inside for every robot, named ids.
struct QSolve {
  double ms = 0, boxes = 0, wx = 0;
  bool inside = true, named = false, wrong_named = false;
};

enum class Fault : std::uint8_t { None, Range, Pixel };

/// Pushes robot 1's base range (bias 0.3-1.5 m) or its first image point (u by 20-60 px)
/// outside its bound, either sign. False when the problem has no such measurement.
bool corrupt(Problem& p, Fault f, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> sign(-1.0, 1.0);
  RobotInput& r = p.robots[0];
  const double s = sign(rng) < 0 ? -1.0 : 1.0;
  if (f == Fault::Range) {
    if (!r.has_range_to_base) return false;
    const double b = std::uniform_real_distribution<double>(0.3, 1.5)(rng);
    r.range_to_base_m = r.range_to_base_m + Interval(s * b);
    return true;
  }
  if (r.image_points.size() == 0) return false;
  const double d = std::uniform_real_distribution<double>(20.0, 60.0)(rng);
  r.image_points[0].u_px = r.image_points[0].u_px + Interval(s * d);
  return true;
}

QSolve solve(const Problem& p, const std::vector<Pose>& truth, Fault f, Solver& solver, SolverWorkspace<2>& ws,
             Result& res) {
  QSolve q;
  const auto t0 = std::chrono::steady_clock::now();
  (void)solver.solve(p, ws.view(), nullptr, res);
  q.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  q.boxes = static_cast<double>(res.stats.boxes_processed);
  q.wx = res.status == SolveStatus::Infeasible ? 0.0 : res.robots[0].hull[pose::kX].diam();
  for (std::size_t k = 0; k < truth.size() && k < res.robots.size(); ++k)
    q.inside = q.inside && res.status != SolveStatus::Infeasible && res.robots[k].contains(truth[k]);
  for (std::size_t i = 0; i < res.outliers.size(); ++i) {
    const MeasurementId& m = res.outliers[i];
    const bool hit = m.robot == p.robots[0].id && ((f == Fault::Range && m.kind == MeasurementId::Kind::RangeToBase) ||
                                                   (f == Fault::Pixel && m.kind == MeasurementId::Kind::ImagePoint &&
                                                    m.landmark == p.robots[0].image_points[0].landmark_id));
    q.named = q.named || hit;
    q.wrong_named = q.wrong_named || !hit;
  }
  return q;
}

}  // namespace

void Study::outliers() {
  section("Campaign 8: q-relaxed solving with one corrupted measurement (issue 13)");
  const std::vector<Config> configs = make_configs(CampaignKind::Coop, opt_);
  auto ws = std::make_unique<SolverWorkspace<2>>();
  auto res = std::make_unique<Result>();
  Solver solver;
  std::mt19937_64 rng(opt_.seed + 13);
  // rows: clean q = 0, 1, 2; range fault q = 1; pixel fault q = 1
  struct Row {
    std::string what;
    std::size_t n = 0, inside = 0, named = 0, wrong = 0;
    double ms = 0, boxes = 0, ratio = 0;
  };
  std::array<Row, 5> rows{Row{"clean, q = 0"}, Row{"clean, q = 1"}, Row{"clean, q = 2"},
                          Row{"range biased 0.3-1.5 m, q = 1"}, Row{"pixel moved 20-60 px, q = 1"}};
  std::size_t bad = 0;
  // At most kMaxConfigs configurations, evenly picked: q = 2 costs about 60x q = 0.
  constexpr std::size_t kMaxConfigs = 90;
  const std::size_t stride = std::max<std::size_t>(1, (configs.size() + kMaxConfigs - 1) / kMaxConfigs);
  for (std::size_t ci = 0; ci < configs.size(); ci += stride) {
    const Config& c = configs[ci];
    Problem p;
    if (!make_problem(c.scenario, c.seed, p)) continue;
    std::vector<Pose> truth;
    for (const RobotSpec& r : c.scenario.robots) truth.push_back(r.truth);
    double wx0 = 0;
    for (std::uint8_t q = 0; q <= 2; ++q) {
      p.solver.max_outliers = q;
      const QSolve s = solve(p, truth, Fault::None, solver, *ws, *res);
      if (q == 0) wx0 = s.wx;
      Row& r = rows[q];
      ++r.n;
      r.inside += s.inside;
      r.wrong += s.wrong_named;
      r.ms += s.ms;
      r.boxes += s.boxes;
      r.ratio += wx0 > 0 ? s.wx / wx0 : 1.0;
      bad += !s.inside;
    }
    for (const Fault f : {Fault::Range, Fault::Pixel}) {
      Problem pc = p;
      pc.solver.max_outliers = 1;
      if (!corrupt(pc, f, rng)) continue;
      const QSolve s = solve(pc, truth, f, solver, *ws, *res);
      Row& r = rows[f == Fault::Range ? 3 : 4];
      ++r.n;
      r.inside += s.inside;
      r.named += s.named;
      r.wrong += s.wrong_named;
      r.ms += s.ms;
      r.boxes += s.boxes;
      r.ratio += wx0 > 0 ? s.wx / wx0 : 1.0;
      bad += !s.inside;  // at most q = 1 bound is violated: the truth must be inside
    }
  }
  std::vector<std::vector<std::string>> table;
  for (const Row& r : rows) {
    const double n = std::max<double>(1.0, static_cast<double>(r.n));
    table.push_back({r.what, std::to_string(r.n), std::to_string(r.inside), fmt(r.ms / n, 2), fmt(r.boxes / n, 0),
                     fmt(r.ratio / n, 2), r.what.starts_with("clean") ? "-" : std::to_string(r.named),
                     std::to_string(r.wrong)});
  }
  violations_ += bad;
  configs_ += rows[0].n;
  char line[256];
  std::snprintf(line, sizeof line,
                "outliers: %zu configurations x 5 solves, truth outside with at most q violated: %zu", rows[0].n, bad);
  checks_.push_back(line);
  std::fprintf(out_, "%s\n", line);
  Markdown t;
  t.table({"problems", "solved", "truth inside", "time ms mean", "boxes processed", "width x / clean q = 0 (robot 1)",
           "corrupted one named", "other measurement named"},
          table);
  body_.paragraph(
      "Campaign 2's configurations (at most 90, evenly picked) solved with solver.max_outliers = q, clean and with one "
      "measurement of robot 1 "
      "pushed outside its bound (its base range biased by 0.3-1.5 m, or its first image point moved 20-60 px along "
      "u, either sign). With one corrupted measurement and q = 1 the guarantee holds: the truth must be inside. "
      "The width ratio is robot 1's x width over the clean q = 0 solve of the same configuration. A named "
      "measurement is one proved violated in every surviving box (Result::outliers).");
  emit_table(t.str());
}

}  // namespace boundloc::sim
