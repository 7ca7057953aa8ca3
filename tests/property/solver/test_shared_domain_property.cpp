// SPDX-License-Identifier: Apache-2.0
// Shared domains end to end: the teammate solves its own epoch (maybe stopped early), sends
// its domain through the codec, this robot's assembler dilates it into the teammate's prior,
// and this robot's solve (one landmark, one range to the teammate, no base range) keeps
// both robots' truths, with errors inside and exactly on the bounds; and is narrower for it.
#include <gtest/gtest.h>

#include <cstdio>

#include "boundloc/codec/coop.hpp"
#include "boundloc/pipeline/epoch_assembler.hpp"
#include "boundloc/solver.hpp"
#include "property/solver/scenario.hpp"
#include "unit/pipeline/clock_sync.hpp"

namespace boundloc {
namespace shared_domain_solve_test {

constexpr int kTrials = test::kSlowBuild ? 2 : 20;  // per error mode

SolverWorkspace<kMaxRobots> g_shared_ws;
Result g_mate_res, g_with_res, g_without_res;

/// Robots 1 (the teammate, index 0) and 2 (this robot, index 1) with the scenario's priors.
pipeline::AssemblerConfig team(const Problem& p, std::size_t self, bool share) {
  pipeline::AssemblerConfig c;
  (void)c.robots.resize(2);
  for (std::size_t i = 0; i < 2; ++i) {
    c.robots[i].robot_id = p.robots[i].id;
    c.robots[i].uwb_node = static_cast<std::uint32_t>(p.robots[i].id);
    c.robots[i].prior = p.robots[i].prior;
  }
  c.self_index = self;
  c.share_domain = share;
  c.track_max_speed_h_mps = 1.0;
  c.track_max_speed_v_mps = 0.5;
  return c;
}

/// This robot's epoch: the assembled priors, its own image point and the range to the teammate.
void our_epoch(const Problem& p, bool share, const codec::CoopMessage& from_mate, Problem& out) {
  const std::uint64_t t0 = 5'000'000;
  pipeline::EpochAssembler a(team(p, 1, share), p);
  test::sync_clocks(a, static_cast<std::uint8_t>(p.robots[0].id), static_cast<std::uint8_t>(p.robots[1].id), t0);
  a.on_coop(from_mate, t0 + 60'000);
  ASSERT_EQ(a.assemble(t0 + 80'000, out), pipeline::AssembleStatus::Ok);
  EXPECT_EQ(a.counters().domains_used, share ? 1u : 0u);
  for (const ImagePoint& ip : p.robots[1].image_points)
    ASSERT_TRUE(out.robots[1].add_image_point(ip.landmark_id, ip.u_px, ip.v_px));
  ASSERT_TRUE(out.add_inter_range(p.robots[0].id, p.robots[1].id, p.inter_ranges[0].range_m));
  // Coarser than the teammate's: without its domain the teammate's whole prior is paved.
  out.solver = p.solver;
  out.solver.epsilon_m = 0.2;
  out.solver.epsilon_yaw_rad = 0.1;
}

double area(const RobotResult& r) { return r.hull[pose::kX].diam() * r.hull[pose::kY].diam(); }

TEST(SharedDomainSolve, TheTeammatesDomainKeepsEveryTruthAndNarrowsThisRobots) {
  int runs = 0, narrower = 0;
  double ratio_sum = 0.0;
  for (const test::ErrorMode mode : {test::ErrorMode::Inside, test::ErrorMode::OnBounds}) {
    test::ScenarioGen gen(mode == test::ErrorMode::Inside ? 4101 : 4102);
    for (int i = 0; i < kTrials; ++i) {
      Problem p;
      test::Truth truth;
      ASSERT_TRUE(gen.make(test::Scenario::TwoOneLandmark, mode, 0.05, p, truth));
      // Robot 1 sees three landmarks and the base; robot 2 one landmark, no base range.
      ASSERT_EQ(p.robots[0].image_points.size(), 3u);
      ASSERT_EQ(p.robots[1].image_points.size(), 1u);
      p.robots[1].has_range_to_base = false;

      // GIVEN the teammate's own epoch, solved alone, every third one stopped by a box budget
      Problem mate = p;
      (void)mate.robots.resize(1);
      mate.inter_ranges.clear();
      if (i % 3 == 2) mate.solver.max_boxes = 20 + static_cast<std::uint64_t>(gen.uni(0.0, 200.0));
      Solver s;
      (void)s.solve(mate, g_shared_ws.view(), nullptr, g_mate_res);
      ASSERT_NE(g_mate_res.status, SolveStatus::Infeasible) << i;
      ASSERT_TRUE(g_mate_res.robots[0].contains(truth.pose[0])) << "the teammate's own domain, problem " << i;
      pipeline::EpochAssembler mate_asm(team(p, 0, true), p);
      mate_asm.set_own_domain(g_mate_res.robots[0], g_mate_res.status, 5'040'000, 0);
      const codec::CoopMessage sent = mate_asm.own_message(5'050'000, 1);
      ASSERT_TRUE(sent.has_domain);
      std::uint8_t buf[codec::kCoopMaxFrame];
      const std::size_t n = codec::encode_coop(sent, buf);
      struct One final : codec::CoopSink {
        codec::CoopMessage m;
        void on_coop(const codec::CoopMessage& x, std::uint64_t) noexcept override { m = x; }
      } got;
      codec::CoopDecoder dec;
      dec.feed(std::span<const std::uint8_t>(buf, n), 0, got);
      ASSERT_TRUE(got.m.has_domain);

      // WHEN this robot solves its epoch with and without the shared domain
      Problem with, without;
      our_epoch(p, true, got.m, with);
      our_epoch(p, false, got.m, without);
      Solver sw, so;
      (void)sw.solve(with, g_shared_ws.view(), nullptr, g_with_res);
      (void)so.solve(without, g_shared_ws.view(), nullptr, g_without_res);

      // THEN both robots' truths are in both results
      for (const Result* r : {&g_with_res, &g_without_res}) {
        const char* what = r == &g_with_res ? "with" : "without";
        ASSERT_NE(r->status, SolveStatus::Infeasible) << what << " problem " << i;
        for (std::size_t k = 0; k < 2; ++k)
          ASSERT_TRUE(r->robots[k].contains(truth.pose[k])) << what << " problem " << i << " robot " << k;
      }
      // AND this robot's domain is narrower with it
      const double ratio = area(g_with_res.robots[1]) / area(g_without_res.robots[1]);
      ratio_sum += ratio;
      narrower += ratio < 0.999 ? 1 : 0;
      ++runs;
    }
  }
  const double mean = ratio_sum / runs;
  std::printf("shared domain solve: %d problems, this robot's x-y hull area with/without: mean %.3f, narrower in %d\n",
              runs, mean, narrower);
  EXPECT_LT(mean, 0.5);
  EXPECT_GE(narrower, runs * 9 / 10);
}

}  // namespace shared_domain_solve_test
}  // namespace boundloc
