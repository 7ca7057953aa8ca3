// SPDX-License-Identifier: Apache-2.0
// Solver benchmarks on the paper's room (tests/property/solver/scenario.hpp):
// four scenarios, epsilon 0.03 and 0.06 m (epsilon_yaw = epsilon / 2 rad), the
// decoupled search (default) and the joint reference search. Each iteration solves
// the next of a fixed set of random problems; counters give the means per solve, and
// the thread CPU time of each solve gives cpu_mean_ms, cpu_p99_ms and cpu_max_ms (the
// 99th percentile and the maximum over the iterations: a deadline is set by those).
//   build/<dir>/tests/bench/solver/bench_solver --benchmark_filter=Decoupled
#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <cstdlib>
#include <vector>

#include "boundloc/solver.hpp"
#include "property/solver/scenario.hpp"

namespace boundloc {
namespace {

SolverWorkspace<kMaxRobots> g_ws;
Result g_res;

constexpr int kProblems = 64;

/// CPU time of this thread, milliseconds (not the wall clock: the machine may be shared).
double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

const std::vector<Problem>& problems(test::Scenario sc, double eps) {
  static std::vector<Problem> cache[4][2];
  auto& v = cache[static_cast<int>(sc)][eps < 0.045 ? 0 : 1];
  if (v.empty()) {
    test::ScenarioGen gen(2024u + static_cast<unsigned>(sc));
    v.resize(kProblems);
    test::Truth t;
    for (auto& p : v) {
      (void)gen.make(sc, test::ErrorMode::Inside, eps, p, t);
      p.solver.epsilon_yaw_rad = eps / 2.0;
    }
  }
  return v;
}

void run(benchmark::State& state, test::Scenario sc, double eps, SearchMode mode, ProjectionContractor proj,
         int n_problems) {
  const auto& ps = problems(sc, eps);
  std::size_t i = 0;
  double boxes = 0, calls = 0, wx = 0, wy = 0, wyaw = 0, n_rob = 0, n = 0;
  std::vector<double> cpu_ms;
  cpu_ms.reserve(4096);
  for (auto _ : state) {
    Problem p = ps[i % static_cast<std::size_t>(n_problems)];
    p.solver.mode = mode;
    p.solver.projection = proj;
    if (const char* e = std::getenv("BOUNDLOC_BENCH_STOP_RATIO")) p.solver.stop_ratio = std::atof(e);
    if (const char* e = std::getenv("BOUNDLOC_BENCH_POLISH")) p.solver.polish_accepted = std::atoi(e) != 0;
    Solver s;
    const double t0 = thread_cpu_ms();
    const boundloc::SolveStatus st = s.solve(p, g_ws.view(), nullptr, g_res);
    benchmark::DoNotOptimize(st);
    benchmark::DoNotOptimize(g_res.robots[0].hull);
    const double t1 = thread_cpu_ms();
    state.PauseTiming();
    cpu_ms.push_back(t1 - t0);
    boxes += static_cast<double>(g_res.stats.boxes_processed);
    calls += static_cast<double>(g_res.stats.contractor_calls);
    for (std::size_t r = 0; r < g_res.robots.size(); ++r) {
      const PoseBox& h = g_res.robots[r].hull;
      if (h.is_empty()) continue;
      wx += h[pose::kX].diam();
      wy += h[pose::kY].diam();
      wyaw += h[pose::kYaw].diam();
      n_rob += 1;
    }
    n += 1;
    ++i;
    state.ResumeTiming();
  }
  state.counters["boxes"] = boxes / n;
  state.counters["ctc_calls"] = calls / n;
  state.counters["wx_cm"] = 100.0 * wx / n_rob;
  state.counters["wy_cm"] = 100.0 * wy / n_rob;
  state.counters["wyaw_deg"] = wyaw / n_rob * 57.29577951308232;
  if (!cpu_ms.empty()) {
    double sum = 0;
    for (double v : cpu_ms) sum += v;
    std::sort(cpu_ms.begin(), cpu_ms.end());
    const std::size_t i99 =
        std::min(cpu_ms.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(cpu_ms.size())));
    state.counters["cpu_mean_ms"] = sum / static_cast<double>(cpu_ms.size());
    state.counters["cpu_p99_ms"] = cpu_ms[i99];
    state.counters["cpu_max_ms"] = cpu_ms.back();
  }
}

void register_all() {
  struct S {
    test::Scenario sc;
    const char* name;
  };
  const S scs[] = {{test::Scenario::OneRobot, "OneRobot"},
                   {test::Scenario::TwoFull, "TwoFull"},
                   {test::Scenario::TwoOneLandmark, "TwoOneLandmark"},
                   {test::Scenario::ThreeOneBlind, "ThreeOneBlind"}};
  for (const S& s : scs)
    for (double eps : {0.03, 0.06}) {
      const std::string e = eps < 0.045 ? "/eps0.03" : "/eps0.06";
      benchmark::RegisterBenchmark((std::string("Decoupled/") + s.name + e).c_str(), [=](benchmark::State& st) {
        run(st, s.sc, eps, SearchMode::Decoupled, ProjectionContractor::Polar, kProblems);
      })->Unit(benchmark::kMillisecond);
      // Joint reference search with the same contractor (isolates the decomposition).
      // Three robots jointly take ~2 min per problem at 0.03: see compare_modes instead.
      if (s.sc != test::Scenario::ThreeOneBlind)
        benchmark::RegisterBenchmark(
            (std::string("JointPolar/") + s.name + e).c_str(),
            [=](benchmark::State& st) { run(st, s.sc, eps, SearchMode::Joint, ProjectionContractor::Polar, 16); })
            ->Unit(benchmark::kMillisecond)
            ->Iterations(16);
      // Paper-style joint search with the forward-backward chain contractor only.
      if (s.sc == test::Scenario::OneRobot || s.sc == test::Scenario::TwoFull)
        benchmark::RegisterBenchmark(
            (std::string("JointChain/") + s.name + e).c_str(),
            [=](benchmark::State& st) { run(st, s.sc, eps, SearchMode::Joint, ProjectionContractor::Chain, 8); })
            ->Unit(benchmark::kMillisecond)
            ->Iterations(8);
    }
}

}  // namespace
}  // namespace boundloc

int main(int argc, char** argv) {
  boundloc::register_all();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
