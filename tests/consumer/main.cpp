// SPDX-License-Identifier: Apache-2.0
// boundloc consumer: an onboard application linking the installed SDK, and the
// example of docs/integration-guide.md. It runs one localisation epoch of two UAVs
// (camera on landmarks, UWB ranges to the base and between the UAVs, IMU roll and
// pitch, altimeter) through the public API, prints the pose domains, then runs the
// rigour checks. Exit status 0 when the domains hold the truth and every check held.
#include <boundloc/problem.hpp>
#include <boundloc/result.hpp>
#include <boundloc/solver.hpp>
#include <boundloc/platform/posix_clock.hpp>
#include <boundloc/version.hpp>

#include <array>
#include <cmath>
#include <cstdio>

#include "alloc_count.hpp"
#include "rigour_checks.hpp"

static_assert(BOUNDLOC_VERSION_MAJOR == 0 && BOUNDLOC_VERSION_MINOR >= 1, "written against boundloc 0.1");

namespace {

using boundloc::Interval;
using boundloc::Pose;
using boundloc::PoseBox;

// Storage for the flight path: fixed size, allocated once (static), never on the stack.
constexpr std::size_t kRobots = 2;
boundloc::Problem g_problem;                     // one epoch's measurements
boundloc::SolverWorkspace<kRobots> g_workspace;  // boxes of the search, per robot
boundloc::Result g_result;                       // the answer, per robot

// Stand-in for the drivers: the true poses the sensors see (x, y, z m; roll, pitch, yaw rad in W).
constexpr std::array<Pose, kRobots> kTruth{{{1.0, 2.0, 1.5, 0.02, -0.01, 0.3}, {3.0, 1.0, 1.2, 0.0, 0.01, -0.4}}};
constexpr std::array<std::array<double, 3>, 5> kLandmarksW{
    {{7.0, 3.0, 2.0}, {7.5, 0.5, 1.0}, {8.0, 2.0, 0.5}, {6.5, 4.5, 1.8}, {7.2, -1.0, 1.4}}};

Interval around(double value, double half_width) noexcept { return Interval(value - half_width, value + half_width); }

double distance(const Pose& a, const std::array<double, 3>& b) noexcept {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

/// One epoch as the epoch assembler hands it over: every measurement is an interval
/// that holds the true value (the sensor's error bound, widened by rounding).
bool fill_epoch(boundloc::Problem& p) noexcept {
  p = boundloc::Problem{};                                // camera defaults: 640 x 480, f = 550 px, forward-looking
  for (std::size_t k = 0; k < kLandmarksW.size(); ++k) {  // surveyed to +-1 cm
    const auto& l = kLandmarksW[k];
    const boundloc::Box3 box(std::array<Interval, 3>{around(l[0], 0.01), around(l[1], 0.01), around(l[2], 0.01)});
    if (!p.add_landmark(static_cast<std::int32_t>(k), box)) return false;
  }
  for (std::size_t r = 0; r < kRobots; ++r) {
    const Pose& t = kTruth[r];
    PoseBox prior;  // x, y: the 10 m x 10 m flight area; yaw: unknown; z, roll, pitch: sensors
    prior[boundloc::pose::kX] = Interval(-5.0, 5.0);
    prior[boundloc::pose::kY] = Interval(-5.0, 5.0);
    prior[boundloc::pose::kZ] = around(t[2], 0.05);     // altimeter, +-5 cm
    prior[boundloc::pose::kRoll] = around(t[3], 0.01);  // IMU, +-0.01 rad
    prior[boundloc::pose::kPitch] = around(t[4], 0.01);
    prior[boundloc::pose::kYaw] = Interval(-3.2, 3.2);  // heading not measured
    const std::optional<std::size_t> idx = p.add_robot(static_cast<std::int32_t>(r + 1), prior);
    if (!idx) return false;
    boundloc::RobotInput& in = p.robots[*idx];
    for (std::size_t k = 0; k < kLandmarksW.size(); ++k) {  // AprilTag corners, +-1.5 px
      double u = 0.0, v = 0.0;
      if (!boundloc::project_point(p.camera, t, kLandmarksW[k], u, v)) continue;
      if (u < 0.0 || u > p.camera.width || v < 0.0 || v > p.camera.height) continue;
      if (!in.add_image_point(static_cast<std::int32_t>(k), around(u, 1.5), around(v, 1.5))) return false;
    }
    in.set_range_to_base(around(distance(t, {0.0, 0.0, 0.0}), 0.10));  // UWB, +-10 cm
  }
  const std::array<double, 3> p2{kTruth[1][0], kTruth[1][1], kTruth[1][2]};
  if (!p.add_inter_range(1, 2, around(distance(kTruth[0], p2), 0.10))) return false;
  // Budget for a 10 Hz epoch: 30 ms of the injected clock, and a box cap as a backstop.
  p.solver.deadline_us = 30000;
  p.solver.max_boxes = 20000;
  return true;
}

void print_domain(const boundloc::RobotResult& r) noexcept {
  const char* names[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  std::printf("robot %d: %zu boxes in the subpaving%s\n", r.id, r.boxes.size(), r.boxes_merged ? " (merged)" : "");
  for (std::size_t i = 0; i < 6; ++i)
    std::printf("  %-5s [%+.4f, %+.4f]  centre %+.4f  refined %+.4f\n", names[i], r.hull[i].lb(), r.hull[i].ub(),
                r.center[i], r.refined[i]);
}

}  // namespace

int main() {
  boundloc::platform::PosixClock clock;  // the solver reads time only through hal::Clock
  std::printf("boundloc %s\n", BOUNDLOC_VERSION_STRING);
  int failed = 0;

  // The life of an epoch: fill the problem, solve within the budget, use the result.
  if (!fill_epoch(g_problem)) {
    std::printf("epoch: a capacity was too small\n");
    return 1;
  }
  boundloc::Solver solver;
  const std::uint64_t allocs_before = consumer::allocation_count();
  const boundloc::SolveStatus status = solver.solve(g_problem, g_workspace.view(), &clock, g_result);
  const std::uint64_t allocs = consumer::allocation_count() - allocs_before;

  std::printf("epoch: status %s, %llu boxes, %llu us, %llu heap allocations in solve()\n", boundloc::to_string(status),
              static_cast<unsigned long long>(g_result.stats.boxes_processed),
              static_cast<unsigned long long>(g_result.stats.solve_us), static_cast<unsigned long long>(allocs));
  if (status == boundloc::SolveStatus::InvalidProblem) {
    char why[96];
    (void)boundloc::describe(g_result.check, why);
    std::printf("epoch: invalid problem: %s\n", why);
    return 1;
  }
  if (status == boundloc::SolveStatus::Infeasible) {
    std::printf("epoch: infeasible, some measurement broke its bound\n");
    return 1;
  }
  for (std::size_t r = 0; r < g_result.robots.size(); ++r) {
    const boundloc::RobotResult& rr = g_result.robots[r];
    print_domain(rr);
    const Pose& t = kTruth[r];
    if (!rr.hull.contains(t)) {  // the guarantee: the domain holds the true pose
      std::printf("epoch: FAILED robot %d: the domain does not hold the true pose\n", rr.id);
      ++failed;
    }
  }
  if (allocs != 0) {
    std::printf("epoch: FAILED solve() allocated on the heap\n");
    ++failed;
  }

  int epoch_checks = static_cast<int>(g_result.robots.size()) + 1;  // each domain, no heap

  // The same epoch without a deadline (box budget only): deterministic on any host,
  // slow under emulation, so not the flight setting.
  g_problem.solver.deadline_us = 0;
  const boundloc::SolveStatus full = solver.solve(g_problem, g_workspace.view(), &clock, g_result);
  std::printf("epoch without deadline: status %s, %llu boxes\n", boundloc::to_string(full),
              static_cast<unsigned long long>(g_result.stats.boxes_processed));
  for (std::size_t r = 0; r < g_result.robots.size(); ++r, ++epoch_checks) {
    const boundloc::RobotResult& rr = g_result.robots[r];
    std::printf("  robot %d: x [%+.4f, %+.4f] y [%+.4f, %+.4f] yaw [%+.4f, %+.4f]\n", rr.id,
                rr.hull[boundloc::pose::kX].lb(), rr.hull[boundloc::pose::kX].ub(), rr.hull[boundloc::pose::kY].lb(),
                rr.hull[boundloc::pose::kY].ub(), rr.hull[boundloc::pose::kYaw].lb(),
                rr.hull[boundloc::pose::kYaw].ub());
    if (full == boundloc::SolveStatus::InvalidProblem || full == boundloc::SolveStatus::Infeasible ||
        !rr.hull.contains(kTruth[r])) {
      std::printf("epoch: FAILED robot %d without deadline: the domain does not hold the true pose\n", rr.id);
      ++failed;
    }
  }

  const consumer::CheckCounts c = consumer::run_rigour_checks();
  std::printf("rigour: %d checks passed, %d failed\n", c.passed, c.failed);
  std::printf("consumer: %d passed, %d failed\n", c.passed + epoch_checks - failed, c.failed + failed);
  return failed + c.failed == 0 ? 0 : 1;
}
