// SPDX-License-Identifier: Apache-2.0
// use_yaw: the prior yaw met with the autopilot's (own or a teammate's) modulo 2 pi.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "boundloc/pipeline/epoch_assembler.hpp"
#include "clock_sync.hpp"

namespace boundloc::pipeline {
namespace {

constexpr double kTau = 6.283185307179586;

AssemblerConfig one_robot(const Interval& prior_yaw, double yaw_bound) {
  AssemblerConfig c;
  (void)c.robots.resize(2);
  c.robots[0].robot_id = 1;
  c.robots[0].uwb_node = 1;
  c.robots[0].prior = PoseBox(std::array<Interval, 6>{Interval(-10, 10), Interval(-10, 10), Interval(0, 5),
                                                      Interval(-0.5, 0.5), Interval(-0.5, 0.5), prior_yaw});
  c.robots[0].altitude_kind = hal::AltitudeKind::LocalUp;
  c.robots[0].use_yaw = true;
  c.robots[0].yaw_bound_rad = yaw_bound;
  c.robots[1] = c.robots[0];
  c.robots[1].robot_id = 2;
  c.robots[1].uwb_node = 2;
  c.self_index = 0;
  c.max_age_us = 100'000;
  c.max_latency_us = 1'000;
  c.max_angular_rate_rps = 0.0;  // the yaw of the sample is the yaw at the epoch
  return c;
}

/// The own autopilot's yaw sample, taken at the epoch 1 s.
void own_yaw(EpochAssembler& a, double yaw_rad, double quant_rad = 0.0) {
  hal::AttitudeSample att;
  att.t_sample_us = 1'000'000;
  att.yaw_rad = yaw_rad;
  att.quant_rad = quant_rad;
  a.on_attitude(att);
}

TEST(EpochAssemblerYaw, PriorOfTheWholeCircleMetWithAYawNearPi) {
  // GIVEN the case: prior [-3.1416, 3.1416], autopilot 3.10 +- 0.2, truth -3.10
  const AssemblerConfig cfg = one_robot(Interval(-3.1416, 3.1416), 0.2);
  const Problem scene;
  EpochAssembler a(cfg, scene);
  own_yaw(a, 3.10);
  // AND the teammate's autopilot says the same about robot 2
  codec::CoopMessage m;
  m.robot_id = 2;
  m.t_epoch_us = 1'000'000;
  m.has_attitude = true;
  m.roll_rad = Interval(-0.01, 0.01);
  m.pitch_rad = Interval(-0.01, 0.01);
  m.yaw_rad = Interval(2.9, 3.3);
  m.attitude_dt_us = -500;
  test::sync_clocks(a, 2, 1, 1'000'000);
  a.on_coop(m, 1'000'000);
  // WHEN the epoch is assembled
  Problem p;
  ASSERT_EQ(a.assemble(1'000'000, p), AssembleStatus::Ok);
  // THEN both priors hold the true yaw -3.10 (up to 2 pi) and are no wider than 3.10 +- 0.2
  for (std::size_t r = 0; r < 2; ++r) {
    const Interval y = p.robots[r].prior[pose::kYaw];
    EXPECT_TRUE(contains_yaw(y, -3.10)) << "robot " << r << " [" << y.lb() << ", " << y.ub() << "]";
    EXPECT_LT(y.diam(), 0.41);
    std::printf("robot %zu: prior yaw [%.17g, %.17g]\n", r + 1, y.lb(), y.ub());
  }
}

TEST(EpochAssemblerYaw, RandomPriorsAndAutopilotYawsInAnyRepresentation) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::uniform_int_distribution<int> turns(-2, 2);
  const Problem scene;
  int on_bound = 0;
  for (int i = 0; i < 5000; ++i) {
    // Truth near +-pi half the time.
    const double truth =
        i % 2 ? (uni(rng) < 0.5 ? -1.0 : 1.0) * (3.141592653589793 - 0.2 * uni(rng)) : -3.14 + 6.28 * uni(rng);
    const double wp = 0.05 + 7.0 * uni(rng), off = uni(rng);
    const Interval prior = shift_turns(Interval(truth - off * wp, truth + (1.0 - off) * wp), turns(rng));
    const double bound = 0.01 + 0.5 * uni(rng);
    const bool on = i % 3 == 0;
    const double err = on ? (uni(rng) < 0.5 ? -bound : bound) : bound * (2.0 * uni(rng) - 1.0);
    on_bound += on ? 1 : 0;
    const AssemblerConfig cfg = one_robot(prior, bound);
    EpochAssembler a(cfg, scene);
    const double yaw = truth + err + kTau * turns(rng);
    own_yaw(a, yaw, 1e-12);  // the sum is a rounded double
    Problem p;
    ASSERT_EQ(a.assemble(1'000'000, p), AssembleStatus::Ok) << i;
    const Interval y = p.robots[0].prior[pose::kYaw];
    ASSERT_TRUE(contains_yaw(y, truth)) << i << " truth " << truth << " prior [" << prior.lb() << ", " << prior.ub()
                                        << "] yaw " << yaw << " +- " << bound << " -> [" << y.lb() << ", " << y.ub()
                                        << "]";
    EXPECT_LE(y.diam(), std::min(prior.diam(), 2.0 * bound + 1e-9) + 1e-9) << i;
  }
  std::printf("5000 epochs, %d with the autopilot error on its bound\n", on_bound);
}

TEST(EpochAssemblerYaw, DisjointOnTheCircleIsInconsistent) {
  const AssemblerConfig cfg = one_robot(Interval(0.0, 1.0), 0.1);
  const Problem scene;
  EpochAssembler a(cfg, scene);
  own_yaw(a, 3.0);
  Problem p;
  EXPECT_EQ(a.assemble(1'000'000, p), AssembleStatus::Inconsistent);
  // Beyond one turn is no contradiction.
  own_yaw(a, 0.5 + 3 * kTau);
  EXPECT_EQ(a.assemble(1'000'000, p), AssembleStatus::Ok);
  EXPECT_TRUE(contains_yaw(p.robots[0].prior[pose::kYaw], 0.5));
}

}  // namespace
}  // namespace boundloc::pipeline
