// SPDX-License-Identifier: Apache-2.0
// Decoupled search against the joint reference search on the same problems: mean hull
// widths (x, y in cm, yaw in deg) per search, their ratio, mean time, and whether each
// truth was enclosed.
//   compare_modes SCENARIO EPS N [chain|all]   (SCENARIO 0..3 as in solve_once; eps_yaw = eps / 2)
// The decoupled search always uses the polar (bearing/elevation) contractor. The joint
// search uses it too by default; with "chain" the paper's forward-backward chain
// contractor instead (the paper-style search); with "all" both, on the same problems.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "boundloc/solver.hpp"
#include "property/solver/scenario.hpp"

using namespace boundloc;

static SolverWorkspace<kMaxRobots> g_ws;
static Result g_res;

struct Acc {
  double wx = 0, wy = 0, wyaw = 0, n = 0, ms = 0, boxes = 0;
  int missed = 0;
};

static void run(const Problem& p, const test::Truth& t, SearchMode mode, ProjectionContractor proj, Acc& a) {
  Problem q = p;
  q.solver.mode = mode;
  q.solver.projection = proj;
  Solver s;
  const auto t0 = std::chrono::steady_clock::now();
  (void)s.solve(q, g_ws.view(), nullptr, g_res);  // status checked through g_res
  a.ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  a.boxes += static_cast<double>(g_res.stats.boxes_processed);
  for (std::size_t r = 0; r < t.n; ++r) {
    const PoseBox& h = g_res.robots[r].hull;
    if (!contains_pose(h, t.pose[r])) ++a.missed;
    a.wx += h[pose::kX].diam();
    a.wy += h[pose::kY].diam();
    a.wyaw += h[pose::kYaw].diam();
    a.n += 1;
  }
}

int main(int argc, char** argv) {
  const int sc = argc > 1 ? std::atoi(argv[1]) : 1;
  const double eps = argc > 2 ? std::atof(argv[2]) : 0.03;
  const int n = argc > 3 ? std::atoi(argv[3]) : 16;
  const bool chain = argc > 4 && std::strcmp(argv[4], "chain") == 0;
  const bool all = argc > 4 && std::strcmp(argv[4], "all") == 0;
  if (argc > 4 && !chain && !all) {
    std::fprintf(stderr, "compare_modes: unknown mode '%s' (chain or all)\n", argv[4]);
    return 2;
  }
  test::ScenarioGen gen(2024u + static_cast<unsigned>(sc));
  static Problem p;
  test::Truth t;
  Acc d, j, c;
  for (int i = 0; i < n; ++i) {
    if (!gen.make(static_cast<test::Scenario>(sc), test::ErrorMode::Inside, eps, p, t)) return 1;
    p.solver.epsilon_yaw_rad = eps / 2.0;
    run(p, t, SearchMode::Decoupled, ProjectionContractor::Polar, d);
    if (!chain) run(p, t, SearchMode::Joint, ProjectionContractor::Polar, j);
    if (chain || all) run(p, t, SearchMode::Joint, ProjectionContractor::Chain, c);
  }
  auto line = [&](const char* name, const Acc& a) {
    std::printf("%-22s wx %7.2f cm  wy %7.2f cm  wyaw %6.2f deg  %9.3f ms  %9.0f boxes  missed %d\n", name,
                100 * a.wx / a.n, 100 * a.wy / a.n, a.wyaw / a.n * 57.29577951308232, a.ms / n, a.boxes / n, a.missed);
  };
  std::printf("scenario %d eps %.3f (yaw %.4f rad), %d problems\n", sc, eps, eps / 2, n);
  auto ratio = [](const char* name, const Acc& a, const Acc& b) {
    std::printf("ratio %-22s wx %.3f  wy %.3f  wyaw %.3f  time %.4f\n", name, a.wx / b.wx, a.wy / b.wy, a.wyaw / b.wyaw,
                a.ms / b.ms);
  };
  line("decoupled/polar", d);
  if (!chain) line("joint/polar", j);
  if (chain || all) line("joint/chain", c);
  if (!chain) ratio(all ? "decoupled/joint-polar" : "decoupled/joint", d, j);
  if (chain || all) ratio(all ? "decoupled/joint-chain" : "decoupled/joint", d, c);
  return 0;
}
