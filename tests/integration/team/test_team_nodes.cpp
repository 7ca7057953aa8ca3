// SPDX-License-Identifier: Apache-2.0
// The two-UAV team with one real boundloc-node PROCESS per UAV (the harness of the main job,
// sim_host/flight/team_nodes.hpp): each node opens its own pseudo-terminals (UWB LinkTrack,
// MAVLink autopilot, cooperative radio), reads its own camera's frames (a folder,
// camera_time = aligned) and runs on its own clock (robot 2's is 0.4 s ahead:
// clock_offset_ms), all fed from the bundled team recording at its recorded pace; the
// cooperative frames go through the radio model (latency + jitter x U[0, 1), random loss,
// the labelled link-loss window). From each node's epoch log, every frame epoch whose
// labelled faults stay within the node's q (sim_host/flight/fault_labels.hpp, the team
// replay's rule, on the problem's inputs the log lists) must hold the recorded truth of its
// own robot in all six components, and robot 1's bound on robot 2's clock offset must hold
// the true 0.4 s.
//
// Environment (besides test_node.cpp's BOUNDLOC_NODE_EXE, _EMULATOR, _FRAMES, _SLOWDOWN):
//   BOUNDLOC_TEAM_FLIGHT_S     seconds of the flight played (default 12: all of it)
//   BOUNDLOC_TEAM_LATENCY_MS   radio latency, recorded time (default 20)
//   BOUNDLOC_TEAM_JITTER_MS    radio jitter (default 10)
//   BOUNDLOC_TEAM_LOSS         radio loss probability (default 0.02)
//   BOUNDLOC_TEAM_SEED         radio draws (default 1)
//   BOUNDLOC_NODE_TEST_KEEP    keep the nodes' folders
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "boundloc/interval_angle.hpp"
#include "integration/node/node_harness.hpp"
#include "team_nodes.hpp"

namespace team_nodes_test {
namespace {

namespace fl = boundloc::flight;

const std::string kRec = std::string(BOUNDLOC_TEST_DATA_DIR) + "/flight/flight.mcap";

using node_harness::env_or;
double env_num(const char* name, double fallback) {
  return std::strtod(env_or(name, std::to_string(fallback)).c_str(), nullptr);
}

TEST(TeamNodes, TwoNodeProcessesOverARadioHoldTheTruthInEveryEpochWithinQ) {
  fl::TeamNodesOptions o;
  o.node_exe = env_or("BOUNDLOC_NODE_EXE", BOUNDLOC_NODE_EXE);
  std::istringstream em(env_or("BOUNDLOC_NODE_EMULATOR", ""));
  for (std::string w; em >> w;) o.emulator.push_back(w);
  o.seconds = env_num("BOUNDLOC_TEAM_FLIGHT_S", 12.0);
  o.slowdown = node_harness::slowdown();
  o.pgm_frames = node_harness::pgm_frames();
  o.keep = std::getenv("BOUNDLOC_NODE_TEST_KEEP") != nullptr;
  o.radio.latency_ms = env_num("BOUNDLOC_TEAM_LATENCY_MS", 20.0);
  o.radio.jitter_ms = env_num("BOUNDLOC_TEAM_JITTER_MS", 10.0);
  o.radio.loss = env_num("BOUNDLOC_TEAM_LOSS", 0.02);
  o.radio.seed = static_cast<std::uint32_t>(env_num("BOUNDLOC_TEAM_SEED", 1.0));
  fl::TeamNodesRun run;
  std::string err;
  ASSERT_TRUE(fl::run_team_nodes(kRec, o, run, err)) << err;
  ASSERT_EQ(run.nodes.size(), 2u) << "the bundled flight is a two-UAV team";
  for (const auto& u : run.nodes) {
    EXPECT_EQ(u.status, 0) << "robot " << u.id << ": " << u.err;
    ASSERT_GE(u.frame_t_us.size(), 5u);
  }
  fl::TeamSummary s;
  ASSERT_TRUE(fl::team_nodes_summary(run, o, s, err)) << err;
  static const char* names[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const fl::TeamRobot& r = s.robots[i];
    const fl::NodeProcess& u = run.nodes[i];
    std::size_t checked = 0, over = 0, inside = 0;
    double wx = 0, wy = 0;
    for (const fl::TeamEpoch& e : r.epochs) {
      if (e.over_q) {
        ++over;
        continue;
      }
      ASSERT_TRUE(e.have_truth) << "robot " << r.id << ": no truth at " << e.t_us;
      ++checked;
      const double ts = static_cast<double>(e.t_us - fl::kFlightStartUs) * 1e-6;
      if (e.empty) {
        ADD_FAILURE() << "robot " << r.id << " at " << ts << " s: empty domain with " << e.labelled
                      << " labelled bounds <= q " << r.q;
        continue;
      }
      for (std::size_t c = 0; c < 6; ++c) {
        const bool in_c = c == 5 ? boundloc::contains_yaw(boundloc::Interval(e.h[c][0], e.h[c][1]), e.truth[c])
                                 : e.h[c][0] <= e.truth[c] && e.truth[c] <= e.h[c][1];
        EXPECT_TRUE(in_c) << "robot " << r.id << " at " << ts << " s: " << names[c] << " truth " << e.truth[c]
                          << " outside [" << e.h[c][0] << ", " << e.h[c][1] << "], labelled bounds " << e.labelled
                          << " <= q " << r.q;
      }
      inside += e.inside;
      wx += e.h[0][1] - e.h[0][0];
      wy += e.h[1][1] - e.h[1][0];
    }
    EXPECT_GE(checked, r.epochs.size() / 2) << "robot " << r.id << ": most frame epochs are within q by the labels";
    // The two processes really talk: frames sent, delivered, and decoded by the other node
    // ("coop messages" of its stop line).
    EXPECT_GE(u.decoded_sent, r.epochs.size() / 2) << "robot " << r.id << " sent few cooperative frames";
    EXPECT_GT(u.delivered, 0u);
    const fl::NodeProcess& v = run.nodes[1 - i];
    const auto cm = v.err.find("coop messages ");
    ASSERT_NE(cm, std::string::npos) << v.err;
    EXPECT_GE(std::strtoul(v.err.c_str() + cm + 14, nullptr, 10), u.delivered / 2) << v.err;
    std::printf(
        "robot %d: %zu frame epochs, %zu within q checked (%zu truth inside), %zu beyond q; mean width x %.3f y %.3f "
        "m; radio: %zu sent, %zu lost in the labelled window, %zu lost at random, %zu delivered\n  %s\n",
        r.id, r.epochs.size(), checked, inside, over, checked ? wx / static_cast<double>(checked) : 0.0,
        checked ? wy / static_cast<double>(checked) : 0.0, u.sent, u.lost_window, u.lost_random, u.delivered,
        r.assembler_line.c_str());
  }
  // Robot 2's node runs 0.4 s ahead (clock_offset_ms from the recording): robot 1's
  // time transfer must bound it, and robot 2's must bound -0.4 s.
  ASSERT_EQ(run.nodes[1].clock_offset_us - run.nodes[0].clock_offset_us, 400'000) << "the recording's clock fault";
  for (std::size_t i = 0; i < 2; ++i) {
    double lo = 0, hi = 0;
    const double truth = static_cast<double>(run.nodes[1 - i].clock_offset_us - run.nodes[i].clock_offset_us) * 1e-6;
    ASSERT_TRUE(fl::last_clock_bound(run.nodes[i], run.nodes[1 - i].id, lo, hi))
        << "robot " << run.nodes[i].id << " never bounded its teammate's clock";
    EXPECT_LE(lo, truth) << "robot " << run.nodes[i].id;
    EXPECT_GE(hi, truth) << "robot " << run.nodes[i].id;
    // The interval is about a round trip wide (radio delays S times longer when slowed).
    EXPECT_LT(hi - lo, 0.2 * o.slowdown) << "robot " << run.nodes[i].id << ": the transfer narrows the offset";
    std::printf("robot %d: clock of robot %d - own in [%.4f, %.4f] s, true %.4f s\n", run.nodes[i].id,
                run.nodes[1 - i].id, lo, hi, truth);
  }
  std::printf(
      "team of %zu node processes: %.1f s of flight at slowdown %.3g, radio latency %.1f ms jitter %.1f ms loss %.3f, "
      "%.1f s wall\n",
      run.nodes.size(), run.played_s, o.slowdown, o.radio.latency_ms, o.radio.jitter_ms, o.radio.loss, run.wall_s);
}

}  // namespace
}  // namespace team_nodes_test
