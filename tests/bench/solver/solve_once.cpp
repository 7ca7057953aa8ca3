// SPDX-License-Identifier: Apache-2.0
// One solve of one random problem, for instruction counts:
//   valgrind --tool=callgrind build/<dir>/tests/bench/solver/solve_once 1 0.03
// argument 1: scenario (0 one robot, 1 two full, 2 two / one landmark, 3 three / one blind);
// argument 2: epsilon (m; epsilon_yaw = epsilon / 2); argument 3: "joint" for the joint search,
// anything else for the decoupled one; argument 4: solve the first N problems of the
// benchmark's seeded set (the instruction count divided by N is the mean per solve; the
// problem with the most boxes is named, so `solve_once SC EPS d K` ends on it).
// BOUNDLOC_BENCH_EPS_REL sets epsilon_rel, BOUNDLOC_BENCH_KEEP_IMAGE_POINTS=k keeps k image points per robot.
// Also prints the static memory of the solver for 2 and 8 robots.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "boundloc/solver.hpp"
#include "property/solver/scenario.hpp"

using namespace boundloc;

static SolverWorkspace<kMaxRobots> g_ws;
static Result g_res;

int main(int argc, char** argv) {
  const int sc = argc > 1 ? std::atoi(argv[1]) : 1;
  const double eps = argc > 2 ? std::atof(argv[2]) : 0.03;
  const bool joint = argc > 3 && std::strcmp(argv[3], "joint") == 0;
  const int n = argc > 4 ? std::atoi(argv[4]) : 1;
  test::ScenarioGen gen(2024u + static_cast<unsigned>(sc));
  static Problem p;
  test::Truth t;
  unsigned long long boxes = 0, calls = 0, rounds = 0, max_boxes = 0;
  int max_at = 0;
  for (int i = 0; i < n; ++i) {
    if (!gen.make(static_cast<test::Scenario>(sc), test::ErrorMode::Inside, eps, p, t)) return 1;
    p.solver.epsilon_yaw_rad = eps / 2.0;
    if (joint) p.solver.mode = SearchMode::Joint;
    if (const char* e = std::getenv("BOUNDLOC_BENCH_STOP_RATIO")) p.solver.stop_ratio = std::atof(e);
    if (const char* e = std::getenv("BOUNDLOC_BENCH_EPS_REL")) p.solver.epsilon_rel = std::atof(e);
    if (const char* e = std::getenv("BOUNDLOC_BENCH_KEEP_IMAGE_POINTS"))  // landmarks in view per robot
      for (RobotInput& ro : p.robots)
        (void)ro.image_points.resize(std::min(ro.image_points.size(), static_cast<std::size_t>(std::atoi(e))));
    Solver s;
    const SolveStatus st = s.solve(p, g_ws.view(), nullptr, g_res);
    boxes += g_res.stats.boxes_processed;
    calls += g_res.stats.contractor_calls;
    rounds += g_res.stats.propagation_rounds;
    if (g_res.stats.boxes_processed > max_boxes) {
      max_boxes = g_res.stats.boxes_processed;
      max_at = i;
    }
    if (n == 1) std::printf("status %s\n", to_string(st));
  }
  std::printf("%d solve(s): mean boxes %.1f, mean contractor calls %.1f, mean propagation rounds %.1f\n", n,
              static_cast<double>(boxes) / n, static_cast<double>(calls) / n, static_cast<double>(rounds) / n);
  if (n > 1) std::printf("most boxes: %llu, problem %d of the set\n", max_boxes, max_at + 1);
  std::printf("sizeof Solver %zu, SolverWorkspace<2> %zu, SolverWorkspace<8> %zu, Result %zu, Problem %zu bytes\n",
              sizeof(Solver), sizeof(SolverWorkspace<2>), sizeof(SolverWorkspace<8>), sizeof(Result), sizeof(Problem));
  return 0;
}
