// SPDX-License-Identifier: Apache-2.0
// Static instances of the large value types, whose sections the test
// Storage.StaticInstancesInBss reads with objdump (check_storage_sections.cmake), and a
// control that must be found in .data. Run, it checks that the instances still hold
// their defaults (set at start-up) and exits 0.
#include <cmath>
#include <cstdio>

#include "boundloc/solver.hpp"

boundloc::Problem boundloc_probe_problem;
boundloc::Result boundloc_probe_result;
boundloc::SolverWorkspace<2> boundloc_probe_workspace;
// Control: constant-initialised non-zero storage, as Problem was before (in .data).
std::array<boundloc::PoseBox, 512> boundloc_probe_control;

namespace {
bool entire(const boundloc::Interval& x) {
  return std::isinf(x.lb()) && x.lb() < 0 && std::isinf(x.ub()) && x.ub() > 0;
}
}  // namespace

int main() {
  using namespace boundloc;
  const Problem& p = boundloc_probe_problem;
  const Result& r = boundloc_probe_result;
  const RobotWork& w = boundloc_probe_workspace.robots[1];
  const bool ok = p.camera.fx == 550.0 && p.camera.R_cam_robot[1] == -1.0 && p.solver.epsilon_m == 0.03 &&
                  p.solver.refine && p.robots.empty() && entire(p.landmarks.data()[kMaxLandmarks - 1].p_w[2]) &&
                  entire(p.robots.data()[kMaxRobots - 1].prior[pose::kYaw]) &&
                  entire(p.robots.data()[0].image_points.data()[kMaxObservationsPerRobot - 1].v_px) &&
                  p.base_p_w[0].lb() == 0.0 && r.status == SolveStatus::Running && !r.check.index &&
                  entire(r.robots.data()[kMaxRobots - 1].boxes.data()[kMaxSubpavingBoxes - 1][2]) &&
                  entire(w.stack.data()[kStackCapacity - 1][pose::kX]) && entire(w.accepted.data()[0][pose::kYaw]) &&
                  w.stack.empty() && entire(boundloc_probe_control[511][0]);
  std::printf("sizeof Problem %zu, Result %zu, SolverWorkspace<2> %zu bytes; defaults %s\n", sizeof(Problem),
              sizeof(Result), sizeof(SolverWorkspace<2>), ok ? "held" : "LOST");
  return ok ? 0 : 1;
}
