// SPDX-License-Identifier: Apache-2.0
// Shared domains (epoch_assembler.hpp, "Shared domains"): a teammate's domain that holds
// its true pose at t0, dilated by the motion bounds over the age measured through the
// clock transfer, holds its true pose at this robot's epoch t1, at any latency.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "boundloc/codec/coop.hpp"
#include "boundloc/pipeline/epoch_assembler.hpp"
#include "clock_sync.hpp"

namespace boundloc::pipeline {
namespace shared_domain_test {

/// Trials: fewer under sanitizers and on aarch64 (qemu), times BOUNDLOC_PROPERTY_SCALE.
int trials(int base) {
  double s = 1.0;
#if defined(__SANITIZE_ADDRESS__) || defined(__aarch64__)
  s = 0.05;
#endif
  if (const char* e = std::getenv("BOUNDLOC_PROPERTY_SCALE"))
    if (std::atof(e) > 0.0) s *= std::atof(e);
  return std::max(1, static_cast<int>(base * s));
}

constexpr double kW = 0.4;  // body rate bound, rad/s

AssemblerConfig team(std::size_t self, double yaw_rate_dps) {
  AssemblerConfig c;
  (void)c.robots.resize(2);
  for (std::size_t i = 0; i < 2; ++i) {
    c.robots[i].robot_id = static_cast<std::int32_t>(i + 1);
    c.robots[i].uwb_node = static_cast<std::uint32_t>(i + 1);
    c.robots[i].prior = PoseBox(std::array<Interval, 6>{Interval(-50, 50), Interval(-50, 50), Interval(-10, 20),
                                                        Interval(-1.5, 1.5), Interval(-1.5, 1.5), Interval(-3.2, 3.2)});
  }
  c.self_index = self;
  c.track_max_speed_h_mps = 1.0;
  c.track_max_speed_v_mps = 0.5;
  c.track_max_yaw_rate_dps = yaw_rate_dps;
  c.max_angular_rate_rps = kW;
  c.clock_drift_ppm = 100.0;
  c.domain_max_age_us = 3'000'000;
  return c;
}

/// The teammate's clock: theta + t (1 + rate) µs at true time t (this robot's clock), read whole.
struct TeammateClock {
  double theta_us, rate;
  [[nodiscard]] std::uint64_t read(double t_us) const {
    return static_cast<std::uint64_t>(std::floor(theta_us + t_us * (1.0 + rate)));
  }
};

std::uint64_t read_own(double t_us) { return static_cast<std::uint64_t>(std::floor(t_us)); }

/// m through the codec (f32 bounds rounded outward).
codec::CoopMessage over_the_air(const codec::CoopMessage& m) {
  std::array<std::uint8_t, codec::kCoopMaxFrame> buf{};
  const std::size_t n = codec::encode_coop(m, buf);
  EXPECT_GT(n, 0u);
  struct One final : codec::CoopSink {
    codec::CoopMessage got;
    int n = 0;
    void on_coop(const codec::CoopMessage& x, std::uint64_t) noexcept override { got = x, ++n; }
  } sink;
  codec::CoopDecoder d;
  d.feed(std::span<const std::uint8_t>(buf.data(), n), 0, sink);
  EXPECT_EQ(sink.n, 1);
  return sink.got;
}

TEST(SharedDomain, DilatedOverTheTransferredAgeItHoldsTheTeammatesTruePose) {
  const int n_trials = trials(3000);
  std::mt19937_64 rng(0x5eed'd0ULL);
  auto U = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  auto coin = [&] { return U(0, 1) < 0.5; };
  int used = 0, stale = 0;
  for (int trial = 0; trial < n_trials; ++trial) {
    const bool on_bounds = trial % 2 == 1;  // errors and motions exactly at their bounds
    const auto pick = [&](double lim) { return on_bounds ? (coin() ? lim : 0.0) : U(0, lim); };
    const double yaw_dps = coin() ? 20.0 : 60.0;  // below and above the Euler bound of kW
    EpochAssembler us(team(0, yaw_dps), Problem{}), mate(team(1, yaw_dps), Problem{});
    const AssemblerConfig& cfg = us.config();
    const TeammateClock c2{U(-5e8, 5e8), on_bounds ? (coin() ? 1e-4 : -1e-4) : U(-1e-4, 1e-4)};

    // GIVEN a two-way clock transfer over links with latencies up to 80 ms
    double t = 1e9 + U(0, 1e6);
    codec::CoopMessage m1 = us.own_message(read_own(t), 1);
    t += pick(80'000);
    mate.on_coop(m1, c2.read(t));
    t += pick(20'000);
    codec::CoopMessage m2 = mate.own_message(c2.read(t), 1);
    t += pick(80'000);
    us.on_coop(m2, read_own(t));

    // AND the teammate's domain at true instant tau0, its clock's stamp of that epoch up to
    // `slack` after it: the pose in the hull and in one of 0..14 boxes, maybe on their bounds
    const double tau0 = t + U(0, 50'000);
    const std::uint64_t slack = static_cast<std::uint64_t>(pick(40'000));
    const std::uint64_t stamp = c2.read(tau0) + static_cast<std::uint64_t>(pick(static_cast<double>(slack)));
    Pose p0 = {U(-20, 20), U(-20, 20), U(0.5, 5), U(-0.3, 0.3), U(-0.3, 0.3), U(-3.14159, 3.14159)};
    RobotResult r;
    r.id = 2;
    for (std::size_t k = 0; k < 6; ++k) {
      const double w = k < 3 ? 2.0 : 0.2;
      r.hull[k] = Interval(p0[k] - pick(w), p0[k] + pick(w));
    }
    const double turns = coin() ? 0.0 : (coin() ? 1.0 : -1.0);  // the yaw in another representation
    r.hull[pose::kYaw] = shift_turns(r.hull[pose::kYaw], turns);
    const std::size_t n_boxes = static_cast<std::size_t>(U(0, 15));
    const std::size_t true_box = n_boxes > 0 ? static_cast<std::size_t>(U(0, static_cast<double>(n_boxes))) : 0;
    for (std::size_t b = 0; b < n_boxes; ++b) {
      XyYawBox box;
      for (std::size_t k = 0; k < 3; ++k) {
        const std::size_t c = k < 2 ? k : pose::kYaw;
        const Interval& h = r.hull[c];
        const double lo = U(h.lb(), h.ub()), hi = U(lo, h.ub());
        box[k] = Interval(lo, hi);
      }
      if (b == true_box) {
        box[0] = Interval(p0[0] - pick(0.3), p0[0] + pick(0.3));
        box[1] = Interval(p0[1] - pick(0.3), p0[1] + pick(0.3));
        box[2] = shift_turns(Interval(p0[5] - pick(0.05), p0[5] + pick(0.05)), turns);
      }
      (void)r.boxes.push_back(box);
    }
    mate.set_own_domain(r, coin() ? SolveStatus::Complete : SolveStatus::DeadlineReached, stamp, slack);

    // WHEN the teammate sends it up to 100 ms after its epoch, at any latency up to 2 s
    const double t_send = tau0 + static_cast<double>(slack) + pick(100'000) + 1.0;
    const codec::CoopMessage m3 = mate.own_message(c2.read(t_send), 2);
    ASSERT_TRUE(m3.has_domain) << trial;
    ASSERT_LE(m3.domain.boxes.size(), codec::kCoopMaxDomainBoxes);
    const double t_rx = t_send + pick(2'000'000);
    us.on_coop(over_the_air(m3), read_own(t_rx));

    // AND this robot's epoch at true instant tau1 (before or after tau0), stamped up to
    // `eslack` after it, while the teammate moved within its bounds (on them: exactly at them)
    const double tau1 = std::floor(t_rx + U(-300'000, 500'000));
    const std::uint64_t eslack = static_cast<std::uint64_t>(pick(40'000));
    const std::uint64_t t_ep = static_cast<std::uint64_t>(tau1) + static_cast<std::uint64_t>(pick(double(eslack)));
    const double dt = (tau1 - tau0) * 1e-6;  // signed, s
    Pose p1 = p0;
    const double heading = on_bounds ? 1.5707963267948966 * std::floor(U(0, 4)) : U(-3.2, 3.2);
    const double vh = on_bounds ? cfg.track_max_speed_h_mps : U(0, cfg.track_max_speed_h_mps);
    p1[0] += vh * std::cos(heading) * dt;
    p1[1] += vh * std::sin(heading) * dt;
    p1[2] += (coin() ? 1 : -1) * pick(cfg.track_max_speed_v_mps) * dt;
    // A constant body rate f W (|omega| = f W <= W), pitch constant but in case 1. With
    // s = q sin roll + r cos roll: roll' = p + s tan pitch, pitch' = q cos roll - r sin roll,
    // yaw' = s / cos pitch (epoch_assembler.cpp, euler_drift()). Cases: p alone (roll at f W);
    // pitch' = f W; (p, s) = f W (-sin, cos) pitch (yaw at f W, roll still); s = f W (yaw at
    // f W / cos pitch, its Euler bound, roll at f W tan pitch); (p, s) = f W (cos, sin) pitch
    // (roll at f W / cos pitch, yaw at f W tan pitch). Yaw rates over the yaw bound are not drawn.
    const double sign = coin() ? 1 : -1, f = on_bounds ? 1.0 : U(0, 1), c = std::cos(p0[4]), tn = std::tan(p0[4]);
    const double yaw_bound = cfg.track_max_yaw_rate_dps * 3.141592653589793 / 180.0;
    const int rotation = static_cast<int>(U(0, 5));
    if (rotation == 0) p1[3] += sign * f * kW * dt;
    if (rotation == 1) p1[4] += sign * f * kW * dt;
    if (rotation == 2) p1[5] += sign * f * std::min(kW, yaw_bound) * dt;
    if (rotation == 3 && kW / c <= yaw_bound) p1[5] += sign * f * kW / c * dt, p1[3] += sign * f * kW * tn * dt;
    if (rotation == 4 && kW * std::fabs(tn) <= yaw_bound)
      p1[3] += sign * f * kW / c * dt, p1[5] += sign * f * kW * tn * dt;
    Problem p;
    ASSERT_EQ(us.assemble(t_ep, p, eslack), AssembleStatus::Ok);

    // THEN the teammate's prior, narrowed by its dilated domain, holds its pose at tau1
    ASSERT_TRUE(contains_pose(p.robots[1].prior, p1))
        << "trial " << trial << (on_bounds ? " (on bounds)" : "") << ": dt " << dt << " s, latency "
        << (t_rx - t_send) * 1e-3 << " ms, boxes " << n_boxes << "; x " << p1[0] << " in [" << p.robots[1].prior[0].lb()
        << ", " << p.robots[1].prior[0].ub() << "], y " << p1[1] << " in [" << p.robots[1].prior[1].lb() << ", "
        << p.robots[1].prior[1].ub() << "], z " << p1[2] << " in [" << p.robots[1].prior[2].lb() << ", "
        << p.robots[1].prior[2].ub() << "], roll " << p1[3] << " in [" << p.robots[1].prior[3].lb() << ", "
        << p.robots[1].prior[3].ub() << "], pitch " << p1[4] << " in [" << p.robots[1].prior[4].lb() << ", "
        << p.robots[1].prior[4].ub() << "], yaw " << p1[5] << " in [" << p.robots[1].prior[5].lb() << ", "
        << p.robots[1].prior[5].ub() << "]";
    used += static_cast<int>(us.counters().domains_used);
    stale += static_cast<int>(us.counters().domain_stale);
    EXPECT_EQ(us.counters().domain_conflicts, 0u) << trial;
  }
  std::printf("shared domain property: %d trials, domain used in %d, stale in %d\n", n_trials, used, stale);
}

/// Robot 2's message at T whose domain holds at T exactly, x in [x_lo, x_lo + 1].
codec::CoopMessage domain_at(std::uint64_t T, double x_lo, SolveStatus st = SolveStatus::Complete) {
  codec::CoopMessage m;
  m.robot_id = 2;
  m.t_epoch_us = m.t_send_us = T;
  m.has_domain = true;
  m.domain.status = st;
  m.domain.hull = PoseBox(std::array<Interval, 6>{Interval(x_lo, x_lo + 1), Interval(0, 1), Interval(1, 2),
                                                  Interval(-0.1, 0.1), Interval(-0.1, 0.1), Interval(0, 0.5)});
  return m;
}

TEST(SharedDomain, StaleConflictingOrUnusableDomainsAreNotUsedAndCounted) {
  const std::uint64_t T = 10'000'000;
  const AssemblerConfig cfg = team(0, 35.0);
  const Interval prior_x = cfg.robots[1].prior[pose::kX];
  Problem p;
  {
    // GIVEN a domain at T WHEN assembled within and beyond domain_max_age_us
    EpochAssembler a(cfg, Problem{});
    test::sync_clocks(a, 2, 1, T);
    a.on_coop(domain_at(T, 3.0), T + 1'000);
    ASSERT_EQ(a.assemble(T + 500'000, p), AssembleStatus::Ok);
    // THEN it is used, dilated by 1 m/s over 0.5 s (plus the clock's microseconds)
    EXPECT_TRUE(Interval(2.5, 4.5).is_subset(p.robots[1].prior[pose::kX]));
    EXPECT_TRUE(p.robots[1].prior[pose::kX].is_subset(Interval(2.499, 4.501)));
    ASSERT_EQ(a.assemble(T + cfg.domain_max_age_us + 10, p), AssembleStatus::Ok);
    EXPECT_EQ(p.robots[1].prior[pose::kX], prior_x);
    EXPECT_EQ(a.counters().domains_used, 1u);
    EXPECT_EQ(a.counters().domain_stale, 1u);
    // AND an older domain arriving later does not replace it
    a.on_coop(domain_at(T - 100'000, -3.0), T + 2'000);
    ASSERT_EQ(a.assemble(T, p), AssembleStatus::Ok);
    EXPECT_TRUE(p.robots[1].prior[pose::kX].is_subset(Interval(2.99, 4.01)));
  }
  {
    // GIVEN a domain outside the prior THEN the prior is kept, the conflict counted
    EpochAssembler a(cfg, Problem{});
    test::sync_clocks(a, 2, 1, T);
    a.on_coop(domain_at(T, 100.0), T + 1'000);
    ASSERT_EQ(a.assemble(T, p), AssembleStatus::Ok);
    EXPECT_EQ(p.robots[1].prior[pose::kX], prior_x);
    EXPECT_EQ(a.counters().domain_conflicts, 1u);
  }
  {
    // GIVEN a domain of a status without enclosure, or one not finite THEN it is not kept
    EpochAssembler a(cfg, Problem{});
    test::sync_clocks(a, 2, 1, T);
    a.on_coop(domain_at(T, 3.0, SolveStatus::Infeasible), T + 1'000);
    codec::CoopMessage m = domain_at(T, 3.0);
    m.domain.hull[pose::kZ] = Interval::entire();
    a.on_coop(m, T + 1'000);
    ASSERT_EQ(a.assemble(T, p), AssembleStatus::Ok);
    EXPECT_EQ(p.robots[1].prior[pose::kX], prior_x);
    EXPECT_EQ(a.counters().domain_refused, 2u);
  }
  {
    // GIVEN no clock transfer THEN its time is unknown: not kept
    EpochAssembler a(cfg, Problem{});
    a.on_coop(domain_at(T, 3.0), T + 1'000);
    ASSERT_EQ(a.assemble(T, p), AssembleStatus::Ok);
    EXPECT_EQ(p.robots[1].prior[pose::kX], prior_x);
    EXPECT_EQ(a.counters().clock_unknown, 1u);
  }
  {
    // GIVEN share_domain off THEN a received domain is ignored and none is sent
    AssemblerConfig off = cfg;
    off.share_domain = false;
    EpochAssembler a(off, Problem{});
    test::sync_clocks(a, 2, 1, T);
    a.on_coop(domain_at(T, 3.0), T + 1'000);
    ASSERT_EQ(a.assemble(T, p), AssembleStatus::Ok);
    EXPECT_EQ(p.robots[1].prior[pose::kX], prior_x);
    RobotResult r;
    r.hull = cfg.robots[0].prior;
    a.set_own_domain(r, SolveStatus::Complete, T, 0);
    EXPECT_FALSE(a.own_message(T, 1).has_domain);
  }
}

}  // namespace shared_domain_test
}  // namespace boundloc::pipeline
