// SPDX-License-Identifier: Apache-2.0
// Solver benchmarks on the paper's room (tests/property/solver/scenario.hpp):
// four scenarios, epsilon 0.03 and 0.06 m (epsilon_yaw = epsilon / 2 rad), the
// decoupled search (default) and the joint reference search. Each iteration solves
// the next of a fixed set of random problems; counters give the means per solve, and
// the thread CPU time of each solve gives cpu_mean_ms, cpu_p99_ms and cpu_max_ms (the
// 99th percentile and the maximum over the iterations: a deadline is set by those).
//   build/<dir>/tests/bench/solver/bench_solver --benchmark_filter=Decoupled
// --anytime prints the any-time profile instead (anytime_profile()), --visibility the cost
// per landmarks in view (visibility_profile()); BOUNDLOC_BENCH_EPS_REL sets epsilon_rel.
#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <ctime>
#include <cstdlib>
#include <cstring>
#include <string>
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
    if (const char* e = std::getenv("BOUNDLOC_BENCH_EPS_REL")) p.solver.epsilon_rel = std::atof(e);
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

struct S {
  test::Scenario sc;
  const char* name;
};
const S scs[] = {{test::Scenario::OneRobot, "OneRobot"},
                 {test::Scenario::TwoFull, "TwoFull"},
                 {test::Scenario::TwoOneLandmark, "TwoOneLandmark"},
                 {test::Scenario::ThreeOneBlind, "ThreeOneBlind"}};

/// The any-time profile (issue 15): per scenario at eps 0.03, the hull widths of the
/// enclosure (current_enclosure()) after 10 %, 25 % and 50 % of the boxes the full solve of
/// the same problem processes, as ratios of sums over robots and problems to the final
/// widths (x, y, yaw), and the worst robot's x ratio (robot index r over all problems);
/// also the full solve's mean boxes, CPU time and hull widths.
void anytime_profile() {
  constexpr std::array<double, 3> kFractions = {0.10, 0.25, 0.50};
  std::printf("%-15s %8s %8s %7s %7s %8s |", "scenario", "boxes", "ms", "wx_cm", "wy_cm", "wyaw_deg");
  for (double f : kFractions) std::printf(" %3.0f%%: x     y     yaw   worst_x |", 100.0 * f);
  std::printf("\n");
  for (const S& sc : scs) {
    const auto& ps = problems(sc.sc, 0.03);
    using W = std::array<double, 3>;
    std::array<W, kMaxRobots> fin{};
    std::array<std::array<W, kMaxRobots>, kFractions.size()> at{};
    double boxes = 0.0, ms = 0.0;
    std::size_t n_rob = 0;
    auto add = [](W& w, const Result& res, std::size_t r) {
      const PoseBox& h = res.robots[r].hull;
      if (h.is_empty()) return;
      w[0] += h[pose::kX].diam();
      w[1] += h[pose::kY].diam();
      w[2] += h[pose::kYaw].diam();
    };
    for (const Problem& p0 : ps) {
      Problem p = p0;
      if (const char* e = std::getenv("BOUNDLOC_BENCH_EPS_REL")) p.solver.epsilon_rel = std::atof(e);
      Solver s;
      const std::clock_t t0 = std::clock();
      (void)s.solve(p, g_ws.view(), nullptr, g_res);
      ms += 1000.0 * static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC;
      const std::uint64_t n = g_res.stats.boxes_processed;
      boxes += static_cast<double>(n);
      n_rob = g_res.robots.size();
      for (std::size_t r = 0; r < n_rob; ++r) add(fin[r], g_res, r);
      for (std::size_t f = 0; f < kFractions.size(); ++f) {
        const auto stop = static_cast<std::uint64_t>(kFractions[f] * static_cast<double>(n));
        Solver a;
        (void)a.start(p, g_ws.view(), nullptr);
        while (a.stats().boxes_processed < stop && a.step(1)) {}
        a.current_enclosure(g_res);
        for (std::size_t r = 0; r < n_rob; ++r) add(at[f][r], g_res, r);
      }
    }
    W tot{};
    for (std::size_t r = 0; r < n_rob; ++r)
      for (std::size_t k = 0; k < 3; ++k) tot[k] += fin[r][k];
    const double np = static_cast<double>(ps.size());
    const double nr = np * static_cast<double>(n_rob);
    std::printf("%-15s %8.0f %8.3f %7.2f %7.2f %8.3f |", sc.name, boxes / np, ms / np, 100.0 * tot[0] / nr,
                100.0 * tot[1] / nr, tot[2] / nr * 57.29577951308232);
    for (std::size_t f = 0; f < kFractions.size(); ++f) {
      W a{};
      double worst = 0.0;
      for (std::size_t r = 0; r < n_rob; ++r) {
        for (std::size_t k = 0; k < 3; ++k) a[k] += at[f][r][k];
        worst = std::max(worst, at[f][r][0] / fin[r][0]);
      }
      std::printf("      %5.2f %5.2f %5.2f %7.2f |", a[0] / tot[0], a[1] / tot[1], a[2] / tot[2], worst);
    }
    std::printf("\n");
  }
}

/// Epochs that see little (issue 15): one robot of the paper's room solved alone with 3, 2,
/// 1 or 0 of its image points kept (and two robots with none), at eps 0.03 m, for each
/// epsilon_rel: mean CPU time, boxes processed, hull widths and result boxes per class.
void visibility_profile() {
  constexpr int kN = 32;
  std::printf("%-10s %7s %8s %8s %8s %8s %9s %7s\n", "class", "eps_rel", "ms", "boxes", "wx_cm", "wy_cm", "wyaw_deg",
              "n_box");
  for (int cls = 3; cls >= -1; --cls) {  // -1: two robots, no landmark in view
    for (double rel : {0.0, 0.005, 0.01, 0.02}) {
      test::ScenarioGen gen(77u + static_cast<unsigned>(cls + 1));
      double ms = 0.0, boxes = 0.0, wx = 0.0, wy = 0.0, wyaw = 0.0, nb = 0.0, n_rob = 0.0;
      Problem p;
      test::Truth t;
      for (int i = 0; i < kN; ++i) {
        (void)gen.make(cls < 0 ? test::Scenario::TwoFull : test::Scenario::OneRobot, test::ErrorMode::Inside, 0.03, p,
                       t);
        p.solver.epsilon_yaw_rad = 0.015;
        p.solver.epsilon_rel = rel;
        for (RobotInput& ro : p.robots) (void)ro.image_points.resize(static_cast<std::size_t>(std::max(cls, 0)));
        Solver s;
        const std::clock_t t0 = std::clock();
        (void)s.solve(p, g_ws.view(), nullptr, g_res);
        ms += 1000.0 * static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC;
        boxes += static_cast<double>(g_res.stats.boxes_processed);
        for (const RobotResult& rr : g_res.robots) {
          if (rr.hull.is_empty()) continue;
          wx += rr.hull[pose::kX].diam();
          wy += rr.hull[pose::kY].diam();
          wyaw += rr.hull[pose::kYaw].diam();
          nb += static_cast<double>(rr.boxes.size());
          n_rob += 1.0;
        }
      }
      std::printf("%-10s %7.3f %8.3f %8.0f %8.2f %8.2f %9.2f %7.0f\n",
                  cls < 0 ? "0+0 (two)" : std::to_string(cls).c_str(), rel, ms / kN, boxes / kN, 100.0 * wx / n_rob,
                  100.0 * wy / n_rob, wyaw / n_rob * 57.29577951308232, nb / n_rob);
    }
  }
}

void register_all() {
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
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--anytime") == 0) {
      boundloc::anytime_profile();
      return 0;
    } else if (std::strcmp(argv[i], "--visibility") == 0) {
      boundloc::visibility_profile();
      return 0;
    }
  boundloc::register_all();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
