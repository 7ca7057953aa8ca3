// SPDX-License-Identifier: Apache-2.0
// What q-relaxed solving (solver.max_outliers, issue 13) costs and buys, on the paper's
// room (tests/property/solver/scenario.hpp, errors inside the bounds). Prints a markdown
// table per scenario:
//   - clean problems solved with q = 0, 1, 2: mean time, boxes processed, hull widths;
//   - the same problems with one range biased 0.3-1.5 m, or one pixel 20-60 px off, solved
//     with q = 1: problems with the truth inside (every robot, hull and one box), widths
//     against the clean problem's q = 0 domain, how often the corrupted one is named (and
//     how often anything else is: never, if the guarantee holds).
//   build/<dir>/tests/bench/solver/bench_outliers [problems per scenario = 24] [epsilon = 0.06]
//       [projection polar|both = polar] [scenarios = 4: the first N of the four]
// epsilon_yaw = epsilon / 2 rad. Timings are the wall clock of solve(), one core.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "boundloc/solver.hpp"
#include "property/solver/scenario.hpp"

using namespace boundloc;

namespace {

SolverWorkspace<kMaxRobots> g_ws;
Result g_res;
Problem g_clean, g_bad;

struct Tally {
  double ms = 0, boxes = 0;
  double width[3] = {0, 0, 0};  // sums over robots of the hull's x, y, yaw widths
  int n = 0, n_robots = 0, inside = 0, named = 0, wrongly_named = 0, empty = 0;
  void add_widths(const Result& r) {
    constexpr std::size_t kComp[3] = {pose::kX, pose::kY, pose::kYaw};
    for (std::size_t k = 0; k < r.robots.size(); ++k) {
      if (r.robots[k].hull.is_empty()) continue;
      for (std::size_t j = 0; j < 3; ++j) width[j] += r.robots[k].hull[kComp[j]].diam();
      ++n_robots;
    }
  }
  [[nodiscard]] double mean(std::size_t j, double unit) const { return n_robots ? unit * width[j] / n_robots : 0.0; }
  [[nodiscard]] double mx() const { return mean(0, 100.0); }
  [[nodiscard]] double my() const { return mean(1, 100.0); }
  [[nodiscard]] double myaw() const { return mean(2, 57.29577951308232); }
};

bool same(const MeasurementId& a, const MeasurementId& b) {
  if (a.kind != b.kind) return false;
  return a.kind == MeasurementId::Kind::InterRange ? a.a == b.a && a.b == b.b
                                                   : a.robot == b.robot && a.landmark == b.landmark;
}

void solve(const Problem& p, const test::Truth& truth, Tally& t, const MeasurementId* bad) {
  Solver s;
  const auto t0 = std::chrono::steady_clock::now();
  const SolveStatus st = s.solve(p, g_ws.view(), nullptr, g_res);
  const auto t1 = std::chrono::steady_clock::now();
  t.ms += std::chrono::duration<double, std::milli>(t1 - t0).count();
  t.boxes += static_cast<double>(g_res.stats.boxes_processed);
  ++t.n;
  if (st == SolveStatus::Infeasible) {
    ++t.empty;
    return;
  }
  t.add_widths(g_res);
  bool in = true;
  for (std::size_t r = 0; r < truth.n; ++r) in = in && g_res.robots[r].contains(truth.pose[r]);
  t.inside += in ? 1 : 0;
  for (std::size_t i = 0; i < g_res.outliers.size(); ++i) {
    if (bad != nullptr && same(g_res.outliers[i], *bad)) ++t.named;
    else ++t.wrongly_named;
  }
}

void row(const char* what, const Tally& t, const Tally* ref) {
  std::printf("| %s | %.2f | %.0f | %.1f | %.1f | %.2f |", what, t.ms / t.n, t.boxes / t.n, t.mx(), t.my(), t.myaw());
  if (ref != nullptr && ref->mx() > 0.0)
    std::printf(" %.2f / %.2f / %.2f |", t.mx() / ref->mx(), t.my() / ref->my(), t.myaw() / ref->myaw());
  else std::printf(" - |");
  std::printf(" %d / %d | %d | %d | %d |\n", t.inside, t.n, t.empty, t.named, t.wrongly_named);
}

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 24;
  const double eps = argc > 2 ? std::atof(argv[2]) : 0.06;
  const bool both = argc > 3 && std::strcmp(argv[3], "both") == 0;
  const int n_scenarios = argc > 4 ? std::atoi(argv[4]) : 4;
  const char* const names[4] = {"one robot, 3 landmarks, base range", "two robots, 3 landmarks each, all ranges",
                                "two robots, the second sees 1 landmark", "three robots, the third blind"};
  std::printf("epsilon %.3f m, epsilon_yaw %.3f rad, %d problems per scenario (errors inside the bounds), %s\n\n", eps,
              eps / 2.0, n, both ? "polar and chain contractors" : "polar contractor");
  for (int k = 0; k < 4 && k < n_scenarios; ++k) {
    const auto sc = static_cast<test::Scenario>(k);
    test::ScenarioGen gen(2024u + static_cast<unsigned>(k));
    Tally clean[3], range, pixel;
    test::Truth truth;
    for (int i = 0; i < n; ++i) {
      if (!gen.make(sc, test::ErrorMode::Inside, eps, g_clean, truth)) return 1;
      g_clean.solver.epsilon_yaw_rad = eps / 2.0;
      if (both) g_clean.solver.projection = ProjectionContractor::Both;
      for (std::uint32_t q = 0; q < 3; ++q) {
        g_clean.solver.max_outliers = q;
        solve(g_clean, truth, clean[q], nullptr);
      }
      for (const test::Corrupt kind : {test::Corrupt::Range, test::Corrupt::Pixel}) {
        g_bad = g_clean;
        g_bad.solver.max_outliers = 1;
        std::array<MeasurementId, kMaxMeasurements> ids;
        if (gen.corrupt(g_bad, 1, kind, ids) != 1) return 1;
        solve(g_bad, truth, kind == test::Corrupt::Range ? range : pixel, &ids[0]);
      }
    }
    std::printf("%s\n\n", names[k]);
    std::printf(
        "| problems | ms | boxes | hull x cm | hull y cm | hull yaw deg | x / y / yaw vs clean q=0 | truth inside |"
        " empty | corrupted one named | other named |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
    row("clean, q=0", clean[0], nullptr);
    row("clean, q=1", clean[1], &clean[0]);
    row("clean, q=2", clean[2], &clean[0]);
    row("one range 0.3-1.5 m off, q=1", range, &clean[0]);
    row("one pixel 20-60 px off, q=1", pixel, &clean[0]);
    std::printf("\n");
    std::fflush(stdout);
  }
  return 0;
}
