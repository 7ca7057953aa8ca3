// SPDX-License-Identifier: Apache-2.0
// The angular rate bound of the epoch assembler at large pitch: max_angular_rate_rps bounds
// the norm of the body rate, and roll and yaw (Euler angles) then move up to 1/cos(pitch)
// faster. The truth rotates at exactly the bound, in the worst directions, between an
// attitude sample and the epoch (or the altitude sample it tilts); its measurements lie on
// their bounds.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/Geometry>

#include "boundloc/pipeline/epoch_assembler.hpp"

namespace boundloc::pipeline {
namespace {

constexpr double kW = 1.0;      // body rate bound, rad/s
constexpr double kAttB = 1e-3;  // attitude bound, rad
constexpr double kAltB = 0.01;  // altimeter bound, m
constexpr std::uint64_t kT0 = 10'000'000;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct Euler {
  double roll, pitch, yaw;
};

/// The attitude after rotating at the constant body rate w (rad/s) for s seconds from e:
/// R' = R exp(s [w]x), since dR/dt = R [w]x for a body rate w. Yaw is unwrapped near e.yaw.
Euler rotate(const Euler& e, const std::array<double, 3>& w, double s) {
  const std::array<double, 9> r0 = rotation_w_r(e.roll, e.pitch, e.yaw);
  const Eigen::Vector3d v(w[0] * s, w[1] * s, w[2] * s);
  const Eigen::Matrix3d r = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(r0.data()) *
                            Eigen::AngleAxisd(v.norm(), v.normalized()).toRotationMatrix();
  Euler o{std::atan2(r(2, 1), r(2, 2)), std::asin(-r(2, 0)), std::atan2(r(1, 0), r(0, 0))};
  while (o.yaw - e.yaw > 3.141592653589793) o.yaw -= 2.0 * 3.141592653589793;
  while (o.yaw - e.yaw < -3.141592653589793) o.yaw += 2.0 * 3.141592653589793;
  return o;
}

/// A body rate of norm kW: worst for roll (phi' = W / cos theta), worst for yaw
/// (psi' = W / cos theta) or random; with a random sign, or the sign `sign` when given.
std::array<double, 3> body_rate(std::mt19937_64& g, const Euler& e, int kind, double sign = 0.0) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const double s = sign != 0.0 ? sign : U(g) < 0 ? -1.0 : 1.0;
  std::array<double, 3> w{};
  if (kind == 0) w = {std::cos(e.pitch), std::sin(e.pitch) * std::sin(e.roll), std::sin(e.pitch) * std::cos(e.roll)};
  if (kind == 1) w = {0.0, std::sin(e.roll), std::cos(e.roll)};
  if (kind == 2) w = {U(g), U(g), U(g)};
  const double n = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  for (double& c : w) c *= s * kW / n;
  return w;
}

AssemblerConfig one_robot(hal::AltitudeKind kind, double offset_m) {
  AssemblerConfig c;
  (void)c.robots.resize(1);
  c.robots[0] = RobotSensorConfig{.robot_id = 1,
                                  .uwb_node = 1,
                                  .prior = PoseBox(std::array<Interval, 6>{
                                      Interval(-10, 10), Interval(-10, 10), Interval(-1, 20), Interval(-1.5707, 1.5707),
                                      Interval(-1.5707, 1.5707), Interval(-3.1, 3.1)}),
                                  .attitude_bound_rad = kAttB,
                                  .use_yaw = true,
                                  .yaw_bound_rad = kAttB,
                                  .altitude_kind = kind,
                                  .altitude_bound_m = kAltB,
                                  .altitude_offset_m = offset_m};
  c.max_age_us = 200'000;
  c.max_latency_us = 0;
  c.max_angular_rate_rps = kW;
  return c;
}

/// An attitude sample of e at t with each angle's truth on a bound of its interval.
hal::AttitudeSample attitude(std::mt19937_64& g, const Euler& e, std::uint64_t t) {
  auto on_bound = [&](double v) { return v + (g() % 2 == 0 ? kAttB : -kAttB); };
  hal::AttitudeSample s;
  s.t_sample_us = t;
  s.t_rx_us = t;
  s.roll_rad = on_bound(e.roll);
  s.pitch_rad = on_bound(e.pitch);
  s.yaw_rad = on_bound(e.yaw);
  return s;
}

/// Large pitch, +-60 to 80 degrees; moderate roll and yaw.
Euler large_pitch(std::mt19937_64& g) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const double p = (70.0 + 10.0 * U(g)) * kDeg;
  return {0.5 * U(g), U(g) < 0 ? -p : p, U(g)};
}

TEST(AttitudeRate, AgedAttitudeHoldsTheTruthAtLargePitch) {
  // GIVEN one attitude sample at kT0 (truth on its bounds) and a body rotating at exactly
  // max_angular_rate_rps, in the worst directions for roll and yaw or at random
  std::mt19937_64 g(0xa77);
  std::uniform_int_distribution<std::uint64_t> age_us(1'000, 60'000);
  const AssemblerConfig cfg = one_robot(hal::AltitudeKind::LocalUp, 0.0);
  const Problem sc;
  int lost[3] = {0, 0, 0}, n = 0;
  for (int i = 0; i < 3000; ++i) {
    const Euler e0 = large_pitch(g);
    const std::array<double, 3> w = body_rate(g, e0, i % 3);
    const std::uint64_t a = age_us(g);
    const Euler e1 = rotate(e0, w, static_cast<double>(a) * 1e-6);
    EpochAssembler asm1(cfg, sc);
    asm1.on_attitude(attitude(g, e0, kT0));
    // WHEN the epoch is a later
    Problem p;
    const AssembleStatus st = asm1.assemble(kT0 + a, p);
    // THEN roll, pitch and yaw at the epoch are inside
    ++n;
    const PoseBox& b = p.robots[0].prior;
    if (st != AssembleStatus::Ok || !b[pose::kRoll].contains(e1.roll)) ++lost[0];
    if (st != AssembleStatus::Ok || !b[pose::kPitch].contains(e1.pitch)) ++lost[1];
    if (st != AssembleStatus::Ok || !b[pose::kYaw].contains(e1.yaw)) ++lost[2];
  }
  std::printf("aged attitude at pitch 60-80 deg, rate at the bound, %d draws: roll %d, pitch %d, yaw %d lost\n", n,
              lost[0], lost[1], lost[2]);
  EXPECT_EQ(lost[0], 0);
  EXPECT_EQ(lost[1], 0);
  EXPECT_EQ(lost[2], 0);
}

TEST(AttitudeRate, NearVerticalPitchLeavesRollAndYawToThePrior) {
  // A pitch interval that may reach 90 degrees over the age bounds no Euler rate.
  const AssemblerConfig cfg = one_robot(hal::AltitudeKind::LocalUp, 0.0);
  EpochAssembler a(cfg, Problem{});
  hal::AttitudeSample s;
  s.t_sample_us = kT0;
  s.roll_rad = 0.2;
  s.pitch_rad = 1.55;
  s.yaw_rad = 0.3;
  a.on_attitude(s);
  Problem p;
  ASSERT_EQ(a.assemble(kT0 + 50'000, p), AssembleStatus::Ok);
  const PoseBox& b = p.robots[0].prior;
  EXPECT_EQ(b[pose::kRoll], cfg.robots[0].prior[pose::kRoll]);
  EXPECT_EQ(b[pose::kYaw], cfg.robots[0].prior[pose::kYaw]);
  EXPECT_TRUE(b[pose::kPitch].is_subset(Interval(1.55 - 0.052, 1.5707)));
  // At a level attitude the widening is rate x age for each angle, as before.
  EpochAssembler lv(cfg, Problem{});
  s.pitch_rad = 0.0;
  lv.on_attitude(s);
  ASSERT_EQ(lv.assemble(kT0 + 50'000, p), AssembleStatus::Ok);
  EXPECT_NEAR(p.robots[0].prior[pose::kRoll].diam(), 2.0 * (kAttB + kW * 0.05 / std::cos(kW * 0.05 + kAttB)), 1e-9);
  EXPECT_NEAR(p.robots[0].prior[pose::kPitch].diam(), 2.0 * (kAttB + kW * 0.05), 1e-9);
}

TEST(AttitudeRate, RangefinderTiltFromAStaleAttitudeAtLargePitch) {
  // GIVEN an attitude sample at kT0, then a slant range d = h / (cos roll cos pitch) at
  // kT0 + gap, taken with the attitude the body has reached by then (rate at the bound).
  // Every other draw banks 63-77 degrees and rolls towards level at the worst rate, where
  // the roll error outweighs what the pitch widening gives away.
  std::mt19937_64 g(0x7a1);
  std::uniform_int_distribution<std::uint64_t> gap_us(1'000, 60'000);
  std::uniform_real_distribution<double> bank(1.1, 1.35);
  const AssemblerConfig cfg = one_robot(hal::AltitudeKind::RangeDown, 0.0);
  int lost = 0, n = 0;
  for (int i = 0; i < 3000; ++i) {
    Euler e0 = large_pitch(g);
    double sign = 0.0;
    if (i % 2 == 0) {
      e0.roll = g() % 2 == 0 ? bank(g) : -bank(g);
      sign = e0.roll > 0 ? -1.0 : 1.0;
    }
    const std::array<double, 3> w = body_rate(g, e0, i % 2 == 0 ? 0 : (i / 2) % 3, sign);
    const std::uint64_t gap = gap_us(g);
    const Euler e1 = rotate(e0, w, static_cast<double>(gap) * 1e-6);
    const double h = 2.0 + 3.0 * std::fabs(std::uniform_real_distribution<double>(-1, 1)(g));
    EpochAssembler a(cfg, Problem{});
    a.on_attitude(attitude(g, e0, kT0));
    hal::AltitudeSample alt;
    alt.t_sample_us = kT0 + gap;
    alt.kind = hal::AltitudeKind::RangeDown;
    alt.altitude_m = h / (std::cos(e1.roll) * std::cos(e1.pitch)) + (g() % 2 == 0 ? kAltB : -kAltB);
    a.on_altitude(alt);
    // WHEN the epoch is the range's capture  THEN z holds the true height
    Problem p;
    ++n;
    if (a.assemble(kT0 + gap, p) != AssembleStatus::Ok || !p.robots[0].prior[pose::kZ].contains(h)) ++lost;
  }
  std::printf("range_down tilt from a stale attitude at pitch 60-80 deg, %d draws: %d lost\n", n, lost);
  EXPECT_EQ(lost, 0);
}

TEST(AttitudeRate, AltimeterOffsetRotatesWithTheTilt) {
  // GIVEN an altimeter 0.3 m above the origin on the robot's z axis, tilted 60-80 degrees:
  // it reads z + 0.3 cos(roll) cos(pitch), not z + 0.3
  std::mt19937_64 g(0x0ff);
  const double off = 0.3;
  int lost = 0, lost_no_att = 0, n = 0;
  for (int i = 0; i < 2000; ++i) {
    const Euler e = large_pitch(g);
    const double z = 1.0 + std::fabs(std::uniform_real_distribution<double>(-1, 1)(g));
    hal::AltitudeSample alt;
    alt.t_sample_us = kT0;
    alt.kind = hal::AltitudeKind::LocalUp;
    alt.altitude_m = z + off * std::cos(e.roll) * std::cos(e.pitch) + (g() % 2 == 0 ? kAltB : -kAltB);
    const AssemblerConfig cfg = one_robot(hal::AltitudeKind::LocalUp, off);
    EpochAssembler a(cfg, Problem{});
    a.on_attitude(attitude(g, e, kT0));
    a.on_altitude(alt);
    EpochAssembler blind(cfg, Problem{});  // no attitude: any tilt in (-90, 90) degrees
    blind.on_altitude(alt);
    Problem p, q;
    ++n;
    if (a.assemble(kT0, p) != AssembleStatus::Ok || !p.robots[0].prior[pose::kZ].contains(z)) ++lost;
    if (blind.assemble(kT0, q) != AssembleStatus::Ok || !q.robots[0].prior[pose::kZ].contains(z)) ++lost_no_att;
  }
  std::printf("altimeter lever arm 0.3 m at pitch 60-80 deg, %d draws: %d lost, %d lost without attitude\n", n, lost,
              lost_no_att);
  EXPECT_EQ(lost, 0);
  EXPECT_EQ(lost_no_att, 0);
}

}  // namespace
}  // namespace boundloc::pipeline
