// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cstdio>
#include <limits>
#include <optional>

#include "boundloc/codec/coop.hpp"
#include "boundloc/codec/nlink.hpp"
#include "boundloc/pipeline/epoch_assembler.hpp"
#include "clock_sync.hpp"
#include "support/alloc_guard.hpp"

namespace boundloc::pipeline {
namespace {

PoseBox wide_prior() {
  return PoseBox(std::array<Interval, 6>{Interval(-10, 10), Interval(-10, 10), Interval(0, 5), Interval(-0.5, 0.5),
                                         Interval(-0.5, 0.5), Interval(-3.2, 3.2)});
}

AssemblerConfig two_robots() {
  AssemblerConfig c;
  (void)c.robots.resize(2);
  c.robots[0].robot_id = 1;
  c.robots[0].uwb_node = 1;
  c.robots[0].prior = wide_prior();
  c.robots[0].altitude_kind = hal::AltitudeKind::LocalUp;
  c.robots[1] = c.robots[0];
  c.robots[1].robot_id = 2;
  c.robots[1].uwb_node = 2;
  c.base_node = 0;
  c.self_index = 0;
  c.max_age_us = 100'000;
  c.max_latency_us = 1'000;
  return c;
}

/// A range from node `from` to node `to`, sampled at t_us.
hal::RangeSample range_sample(std::uint64_t t_us, std::uint32_t from, std::uint32_t to, double m) {
  hal::RangeSample r;
  r.t_sample_us = t_us;
  r.from_node = from;
  r.to_node = to;
  r.range_m = m;
  return r;
}

Problem scene() {
  Problem p;
  (void)p.add_landmark(7, Box3(std::array<Interval, 3>{Interval(1.0), Interval(2.0), Interval(1.0)}));
  return p;
}

TEST(EpochAssembler, BuildsAProblemWhoseIntervalsContainTheTruth) {
  // GIVEN robot 1 with attitude, altitude, a base range, a range to robot 2 and an
  // image point; robot 2's cooperative message with its own measurements
  AssemblerConfig cfg = two_robots();
  cfg.image_rate_px_per_s = 100.0;
  const Problem sc = scene();
  EpochAssembler a(cfg, sc);
  Problem p;
  test::AllocGuard g;  // no heap from here on: sample intake, teammate intake, assembly
  const std::uint64_t t = 10'000'000;
  hal::AttitudeSample att;
  att.t_sample_us = t - 20'000;
  att.roll_rad = 0.05;
  att.pitch_rad = -0.02;
  att.quant_rad = 1e-7;
  a.on_attitude(att);
  hal::AltitudeSample alt;
  alt.t_sample_us = t - 10'000;
  alt.kind = hal::AltitudeKind::LocalUp;
  alt.altitude_m = 1.5;
  a.on_altitude(alt);
  const hal::RangeSample rb = range_sample(t - 5'000, 1, 0, 4.2);
  a.on_range(rb);
  hal::RangeSample rr = rb;
  rr.to_node = 2;
  rr.range_m = 2.5;
  a.on_range(rr);
  hal::RangeSample unknown = rb;
  unknown.to_node = 99;
  a.on_range(unknown);
  hal::ImagePointSample ip;
  ip.t_sample_us = t - 30'000;
  ip.landmark_id = 7;
  ip.u_px = Interval(100, 101);
  ip.v_px = Interval(200, 201);
  a.on_image_point(ip);
  ip.landmark_id = 8;  // not in the scene
  a.on_image_point(ip);
  codec::CoopMessage m;
  m.robot_id = 2;
  m.t_epoch_us = t - 50'000;
  m.has_altitude = true;
  m.z_m = Interval(1.2, 1.3);
  (void)m.ranges.resize(1);
  m.ranges[0] = {1, Interval(2.45, 2.58), 0};
  test::sync_clocks(a, 2, 1, t - 60'000);
  a.on_coop(m, t);

  // WHEN the epoch at t is assembled
  const AssembleStatus st = a.assemble(t, p);
  EXPECT_EQ(g.count(), 0u);

  // THEN every measurement is an interval around its value, widened for age, and the
  // two measurements of the 1-2 range are intersected
  ASSERT_EQ(st, AssembleStatus::Ok);
  ASSERT_TRUE(p.validate().ok()) << to_string(p.validate().error);
  ASSERT_EQ(p.robots.size(), 2u);
  const RobotInput& r1 = p.robots[0];
  EXPECT_TRUE(r1.prior[pose::kRoll].contains(0.05));
  EXPECT_TRUE(r1.prior[pose::kRoll].contains(0.05 + 0.02 + 0.02));  // bound + 1 rad/s x 21 ms
  EXPECT_FALSE(r1.prior[pose::kRoll].contains(0.05 + 0.02 + 0.022));
  EXPECT_TRUE(r1.prior[pose::kZ].contains(1.5 + 0.05 + 0.011 - 1e-9));
  EXPECT_FALSE(r1.prior[pose::kZ].contains(1.5 + 0.05 + 0.0111));
  ASSERT_TRUE(r1.has_range_to_base);
  EXPECT_TRUE(r1.range_to_base_m.contains(4.2 + 0.1 + 0.012 - 1e-9));
  ASSERT_EQ(r1.image_points.size(), 1u);
  EXPECT_EQ(r1.image_points[0].landmark_id, 7);
  EXPECT_TRUE(Interval(100 - 3.0, 101 + 3.0).is_subset(r1.image_points[0].u_px));  // 100 px/s x 30 ms
  EXPECT_TRUE(Interval(200 - 3.0, 201 + 3.0).is_subset(r1.image_points[0].v_px));
  EXPECT_TRUE(r1.image_points[0].u_px.is_subset(Interval(100 - 3.0 - 1e-9, 101 + 3.0 + 1e-9)));
  EXPECT_EQ(a.counters().image_aged, 0u);
  EXPECT_TRUE(p.robots[1].prior[pose::kZ].is_subset(Interval(1.2 - 0.06, 1.3 + 0.06)));
  ASSERT_EQ(p.inter_ranges.size(), 1u);
  EXPECT_GE(p.inter_ranges[0].range_m.lb(), 2.45 - 0.2 - 1e-9);         // teammate's (widened 2 x 2 m/s x 50 ms)
  EXPECT_LE(p.inter_ranges[0].range_m.ub(), 2.5 + 0.1 + 0.024 + 1e-9);  // own, widened for 6 ms
  EXPECT_EQ(a.counters().unknown_node, 1u);
  EXPECT_EQ(a.counters().unknown_landmark, 1u);
}

TEST(EpochAssembler, RangesMeasuredByAnotherNodeAreDropped) {
  // GIVEN robot 1 (UWB node 1) whose LinkTrack also reports the ranges of other tags:
  // node 2 (its teammate) and node 5 (not in the team) to the base and to each other
  const AssemblerConfig cfg = two_robots();
  EpochAssembler a(cfg, scene());
  const std::uint64_t t = 5'000'000;
  hal::RangeSample s;
  s.t_sample_us = s.t_rx_us = t;
  s.range_m = 7.0;
  for (const auto& [from, to] : {std::pair<std::uint32_t, std::uint32_t>{2, 0}, {5, 0}, {5, 2}, {2, 1}}) {
    s.from_node = from;
    s.to_node = to;
    a.on_range(s);
  }

  // WHEN the epoch is assembled
  Problem p;
  ASSERT_EQ(a.assemble(t, p), AssembleStatus::Ok);

  // THEN none of them is given to robot 1, and each is counted
  EXPECT_FALSE(p.robots[0].has_range_to_base) << "base range of node 2 or 5 given to robot 1";
  EXPECT_EQ(p.inter_ranges.size(), 0u) << "range 5-2 given to robot 1 as its range to robot 2";
  EXPECT_EQ(a.own_message(t, 1).ranges.size(), 0u);
  EXPECT_EQ(a.counters().other_node, 4u);

  // AND the own node's ranges are still used
  s.from_node = 1;
  s.to_node = 0;
  s.range_m = 3.0;
  a.on_range(s);
  s.to_node = 2;
  a.on_range(s);
  ASSERT_EQ(a.assemble(t, p), AssembleStatus::Ok);
  ASSERT_TRUE(p.robots[0].has_range_to_base);
  EXPECT_TRUE(p.robots[0].range_to_base_m.contains(3.0));
  EXPECT_EQ(p.inter_ranges.size(), 1u);
  EXPECT_EQ(a.counters().other_node, 4u);
}

TEST(EpochAssembler, StaleSamplesAreDropped) {
  const AssemblerConfig cfg = two_robots();
  EpochAssembler a(cfg, scene());
  a.on_range(range_sample(1'000'000, 1, 0, 3.0));
  Problem p;
  ASSERT_EQ(a.assemble(1'050'000, p), AssembleStatus::Ok);
  EXPECT_TRUE(p.robots[0].has_range_to_base);
  ASSERT_EQ(a.assemble(1'200'000, p), AssembleStatus::Ok);
  EXPECT_FALSE(p.robots[0].has_range_to_base);
  EXPECT_EQ(a.counters().stale, 1u);
}

TEST(EpochAssembler, ContradictionIsReportedNotHidden) {
  AssemblerConfig cfg = two_robots();
  cfg.robots[0].prior[pose::kZ] = Interval(0, 1);
  EpochAssembler a(cfg, scene());
  hal::AltitudeSample alt;
  alt.t_sample_us = 1'000'000;
  alt.kind = hal::AltitudeKind::LocalUp;
  alt.altitude_m = 3.0;
  a.on_altitude(alt);
  Problem p;
  EXPECT_EQ(a.assemble(1'000'000, p), AssembleStatus::Inconsistent);
  EXPECT_EQ(a.counters().inconsistent, 1u);
}

TEST(EpochAssembler, DisjointRangeEndsAreOneOutlierWhenOutliersAreAllowed) {
  // GIVEN robot 1's own range to robot 2 (2.5 m) and robot 2's of the same pair 1.3 m
  // longer (non-line-of-sight at its end), so the two intervals are disjoint
  for (const std::uint8_t q : {std::uint8_t{0}, std::uint8_t{1}}) {
    Problem sc = scene();
    sc.solver.max_outliers = q;
    EpochAssembler a(two_robots(), sc);
    const std::uint64_t t = 10'000'000;
    a.on_range(range_sample(t - 5'000, 1, 2, 2.5));
    codec::CoopMessage m;
    m.robot_id = 2;
    m.t_epoch_us = t - 10'000;
    (void)m.ranges.resize(1);
    m.ranges[0] = {1, Interval(3.75, 3.85), 0};
    test::sync_clocks(a, 2, 1, t - 60'000);
    a.on_coop(m, t);
    // WHEN the epoch is assembled
    Problem p;
    const AssembleStatus st = a.assemble(t, p);
    if (q == 0) {
      // THEN with q = 0 the epoch is a proved contradiction
      EXPECT_EQ(st, AssembleStatus::Inconsistent);
      continue;
    }
    // THEN with q = 1 it is one measurement holding both ends (the truth is in one)
    ASSERT_EQ(st, AssembleStatus::Ok);
    ASSERT_EQ(p.inter_ranges.size(), 1u);
    EXPECT_TRUE(p.inter_ranges[0].range_m.contains(2.5));
    EXPECT_TRUE(p.inter_ranges[0].range_m.contains(3.8));
  }
}

TEST(EpochAssembler, OwnMessageRoundTripsThroughTheCoopCodec) {
  const AssemblerConfig cfg = two_robots();
  EpochAssembler a(cfg, scene());
  a.on_range(range_sample(2'000'000, 1, 2, 2.0));
  const codec::CoopMessage m = a.own_message(2'010'000, 5);
  ASSERT_EQ(m.ranges.size(), 1u);
  std::uint8_t buf[codec::kCoopMaxFrame];
  const std::size_t n = codec::encode_coop(m, buf);
  ASSERT_GT(n, 0u);
  // Robot 2's assembler receives it.
  AssemblerConfig c2 = cfg;
  c2.self_index = 1;
  EpochAssembler b(c2, scene());
  codec::CoopDecoder dec;
  AssemblerSink sink(b);
  test::sync_clocks(b, 1, 2, 2'000'000);
  dec.feed(std::span<const std::uint8_t>(buf, n), 2'011'000, sink);
  Problem p;
  ASSERT_EQ(b.assemble(2'010'000, p), AssembleStatus::Ok);
  ASSERT_EQ(p.inter_ranges.size(), 1u);
  EXPECT_TRUE(p.inter_ranges[0].range_m.contains(2.0 + 0.1));
}

/// i is [lo, hi] up to the assembler's outward rounding (no widening for age).
bool as_given(const Interval& i, double lo, double hi) {
  return Interval(lo, hi).is_subset(i) && i.is_subset(Interval(lo - 1e-12, hi + 1e-12));
}

hal::ImagePointSample image_point(std::uint64_t t_us) {
  hal::ImagePointSample ip;
  ip.t_sample_us = t_us;
  ip.landmark_id = 7;
  ip.u_px = Interval(100, 101);
  ip.v_px = Interval(200, 201);
  return ip;
}

TEST(EpochAssembler, WithoutARateImagePointsAreUsedOnlyAtTheirFrameTime) {
  // GIVEN no image rate bound and a frame at t
  const AssemblerConfig cfg = two_robots();
  ASSERT_EQ(cfg.image_rate_px_per_s, 0.0);
  EpochAssembler a(cfg, scene());
  const std::uint64_t t = 3'000'000;
  a.on_image_point(image_point(t));
  Problem p;
  // WHEN assembled at the frame time THEN the point is used as it is
  ASSERT_EQ(a.assemble(t, p), AssembleStatus::Ok);
  ASSERT_EQ(p.robots[0].image_points.size(), 1u);
  EXPECT_TRUE(as_given(p.robots[0].image_points[0].u_px, 100, 101));
  EXPECT_TRUE(as_given(p.robots[0].image_points[0].v_px, 200, 201));
  EXPECT_EQ(a.counters().image_aged, 0u);
  // WHEN assembled 1 us after or before THEN it is dropped and counted (not stale)
  ASSERT_EQ(a.assemble(t + 1, p), AssembleStatus::Ok);
  EXPECT_EQ(p.robots[0].image_points.size(), 0u);
  ASSERT_EQ(a.assemble(t - 1, p), AssembleStatus::Ok);
  EXPECT_EQ(p.robots[0].image_points.size(), 0u);
  EXPECT_EQ(a.counters().image_aged, 2u);
  EXPECT_EQ(a.counters().stale, 0u);
  // and own_message does not send it away from the frame time either
  codec::CoopMessage m = a.own_message(t + 20'000, 1);
  EXPECT_EQ(m.image_points.size(), 0u);
  EXPECT_EQ(a.counters().image_aged, 3u);
  m = a.own_message(t, 2);
  ASSERT_EQ(m.image_points.size(), 1u);
  EXPECT_EQ(m.image_points[0].dt_us, 0);
  // A rate that is not a bound (NaN, infinite, negative) counts as none.
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), kInf, -5.0}) {
    AssemblerConfig c = two_robots();
    c.image_rate_px_per_s = bad;
    EpochAssembler b(c, scene());
    b.on_image_point(image_point(t));
    ASSERT_EQ(b.assemble(t + 10, p), AssembleStatus::Ok);
    EXPECT_EQ(p.robots[0].image_points.size(), 0u) << bad;
    EXPECT_EQ(b.counters().image_aged, 1u) << bad;
  }
}

TEST(EpochAssembler, ImagePointsAreWidenedByRateTimesWorstAge) {
  AssemblerConfig cfg = two_robots();
  cfg.image_rate_px_per_s = 200.0;
  EpochAssembler a(cfg, scene());
  const std::uint64_t t = 3'000'000;
  a.on_image_point(image_point(t));
  Problem p;
  for (std::int64_t age_us : {-100'000, -40'000, 25'000, 100'000}) {  // +-max_age included
    ASSERT_EQ(a.assemble(static_cast<std::uint64_t>(static_cast<std::int64_t>(t) + age_us), p), AssembleStatus::Ok);
    ASSERT_EQ(p.robots[0].image_points.size(), 1u) << age_us;
    const double w = 200.0 * static_cast<double>(age_us < 0 ? -age_us : age_us) * 1e-6;
    const Interval& u = p.robots[0].image_points[0].u_px;
    EXPECT_TRUE(Interval(100 - w, 101 + w).is_subset(u)) << age_us;
    EXPECT_TRUE(u.is_subset(Interval(100 - w - 1e-9, 101 + w + 1e-9))) << age_us;
    EXPECT_TRUE(Interval(200 - w, 201 + w).is_subset(p.robots[0].image_points[0].v_px)) << age_us;
  }
  ASSERT_EQ(a.assemble(t + 100'001, p), AssembleStatus::Ok);  // beyond max_age: stale
  EXPECT_EQ(p.robots[0].image_points.size(), 0u);
  EXPECT_EQ(a.counters().stale, 1u);
  EXPECT_EQ(a.counters().image_aged, 0u);
}

TEST(EpochAssembler, TeammatesImagePointsAreAgedFromTheirCaptureTime) {
  // GIVEN robot 2's message at T with an image point captured 20 ms before it
  const std::uint64_t T = 4'000'000;
  codec::CoopMessage m;
  m.robot_id = 2;
  m.t_epoch_us = T;
  (void)m.image_points.resize(1);
  m.image_points[0] = {7, Interval(300, 302), Interval(50, 52), -20'000};
  Problem p;
  {
    // WHEN robot 1 has a rate bound THEN the point is widened by rate x |epoch - (T + dt)|,
    // the capture instant on robot 1's clock known to within the clock offset interval
    // (+-1 us of stamp slack, +1 us of reading, 100 ppm x 20 ms of drift: 6 us, 0.003 px)
    AssemblerConfig cfg = two_robots();
    cfg.image_rate_px_per_s = 500.0;
    EpochAssembler a(cfg, scene());
    test::sync_clocks(a, 2, 1, T);
    a.on_coop(m, T + 1'000);
    constexpr double kClockPx = 0.004;
    ASSERT_EQ(a.assemble(T - 20'000, p), AssembleStatus::Ok);  // its frame time
    ASSERT_EQ(p.robots[1].image_points.size(), 1u);
    EXPECT_TRUE(Interval(300, 302).is_subset(p.robots[1].image_points[0].u_px));
    EXPECT_TRUE(p.robots[1].image_points[0].u_px.is_subset(Interval(300 - kClockPx, 302 + kClockPx)));
    ASSERT_EQ(a.assemble(T, p), AssembleStatus::Ok);  // 20 ms later: +-10 px
    ASSERT_EQ(p.robots[1].image_points.size(), 1u);
    EXPECT_TRUE(Interval(290, 312).is_subset(p.robots[1].image_points[0].u_px));
    EXPECT_TRUE(p.robots[1].image_points[0].u_px.is_subset(Interval(290 - kClockPx, 312 + kClockPx)));
    EXPECT_TRUE(Interval(40, 62).is_subset(p.robots[1].image_points[0].v_px));
    ASSERT_EQ(a.assemble(T - 50'000, p), AssembleStatus::Ok);  // 30 ms before it: +-15 px
    EXPECT_TRUE(Interval(285, 317).is_subset(p.robots[1].image_points[0].u_px));
    EXPECT_TRUE(p.robots[1].image_points[0].u_px.is_subset(Interval(285 - kClockPx, 317 + kClockPx)));
  }
  {
    // WHEN it has none THEN the point is never used: on robot 1's clock its frame time is
    // only known to within the offset interval, so no epoch is exactly at it
    EpochAssembler a(two_robots(), scene());
    test::sync_clocks(a, 2, 1, T);
    a.on_coop(m, T + 1'000);
    ASSERT_EQ(a.assemble(T, p), AssembleStatus::Ok);
    EXPECT_EQ(p.robots[1].image_points.size(), 0u);
    ASSERT_EQ(a.assemble(T - 20'000, p), AssembleStatus::Ok);
    EXPECT_EQ(p.robots[1].image_points.size(), 0u);
    EXPECT_EQ(a.counters().image_aged, 2u);
  }
  {
    // WHEN the only echo is of a message sent before this run's start THEN it is no transfer
    AssemblerConfig cfg = two_robots();
    cfg.image_rate_px_per_s = 500.0;
    EpochAssembler a(cfg, scene());
    a.set_clock_start(T - 10'000);
    codec::CoopMessage old_echo;
    old_echo.robot_id = 2;
    old_echo.t_send_us = T - 20'000;
    (void)old_echo.echoes.resize(1);
    old_echo.echoes[0] = {1, 0, T - 30'000, T - 25'000};
    a.on_coop(old_echo, T - 19'000);
    a.on_coop(m, T + 1'000);
    ASSERT_EQ(a.assemble(T, p), AssembleStatus::Ok);
    EXPECT_EQ(p.robots[1].image_points.size(), 0u);
    EXPECT_EQ(a.counters().clock_rejected, 1u);
    EXPECT_EQ(a.counters().clock_transfers, 0u);
    test::sync_clocks(a, 2, 1, T);  // one of this run's: taken
    EXPECT_EQ(a.counters().clock_transfers, 1u);
  }
  {
    // WHEN no clock transfer was made THEN nothing of the message is used, and counted
    AssemblerConfig cfg = two_robots();
    cfg.image_rate_px_per_s = 500.0;
    EpochAssembler a(cfg, scene());
    a.on_coop(m, T + 1'000);
    ASSERT_EQ(a.assemble(T, p), AssembleStatus::Ok);
    EXPECT_EQ(p.robots[1].image_points.size(), 0u);
    EXPECT_EQ(a.counters().clock_unknown, 1u);
  }
}

TEST(EpochAssembler, AgingImagePointsNeedNoHeap) {
  AssemblerConfig cfg = two_robots();
  cfg.image_rate_px_per_s = 300.0;
  EpochAssembler a(cfg, scene());
  Problem p;
  codec::CoopMessage in;
  in.robot_id = 2;
  in.t_epoch_us = 1'000'000;
  (void)in.image_points.resize(1);
  in.image_points[0] = {7, Interval(300, 302), Interval(50, 52), -5'000};
  test::sync_clocks(a, 2, 1, 1'000'000);
  test::AllocGuard g;
  std::size_t used = 0;
  for (std::uint64_t k = 0; k < 50; ++k) {
    const std::uint64_t t = 1'000'000 + 10'000 * k;
    a.on_image_point(image_point(t));
    in.t_epoch_us = t;
    a.on_coop(in, t);
    if (a.assemble(t + 30'000, p) == AssembleStatus::Ok)
      used += p.robots[0].image_points.size() + p.robots[1].image_points.size();
    const codec::CoopMessage m = a.own_message(t + 30'000, static_cast<std::uint16_t>(k));
    used += m.image_points.size();
  }
  EXPECT_EQ(g.count(), 0u);
  EXPECT_EQ(used, 150u);  // own point in the problem and the message, the teammate's in the problem
}

TEST(EpochAssembler, SharingDomainsNeedsNoHeap) {
  // GIVEN two robots' assemblers with a clock transfer, robot 2 with a domain of 40 boxes
  const AssemblerConfig cfg = two_robots();
  AssemblerConfig c2 = cfg;
  c2.self_index = 1;
  EpochAssembler a(cfg, scene()), b(c2, scene());
  test::sync_clocks(a, 2, 1, 1'000'000);
  static RobotResult r;  // large: static storage
  r.id = 2;
  r.hull = wide_prior();
  (void)r.boxes.resize(40);
  for (std::size_t k = 0; k < r.boxes.size(); ++k) {
    const double x = -10.0 + 0.5 * static_cast<double>(k);
    r.boxes[k] = XyYawBox(std::array<Interval, 3>{Interval(x, x + 0.5), Interval(-1, 1), Interval(-0.1, 0.1)});
  }
  Problem p;
  std::uint8_t buf[codec::kCoopMaxFrame];
  codec::CoopDecoder dec;
  AssemblerSink sink(a);
  // WHEN robot 2 keeps, sends and robot 1 receives and uses it, epoch after epoch
  test::AllocGuard g;
  std::uint32_t sent_boxes = 0;
  for (std::uint64_t k = 0; k < 20; ++k) {
    const std::uint64_t t = 1'000'000 + 100'000 * k;
    b.set_own_domain(r, SolveStatus::Complete, t, 0);
    const codec::CoopMessage m = b.own_message(t + 10'000, static_cast<std::uint16_t>(k));
    sent_boxes += static_cast<std::uint32_t>(m.domain.boxes.size());
    const std::size_t n = codec::encode_coop(m, buf);
    dec.feed(std::span<const std::uint8_t>(buf, n), t + 20'000, sink);
    (void)a.assemble(t + 30'000, p);
  }
  // THEN no heap, the boxes merged to the capacity, and each epoch used the domain
  EXPECT_EQ(g.count(), 0u);
  EXPECT_EQ(sent_boxes, 20 * codec::kCoopMaxDomainBoxes);
  EXPECT_EQ(a.counters().domains_used, 20u);
  EXPECT_TRUE(p.robots[1].prior[pose::kX].is_subset(Interval(-10.1, 10.1)));
}

TEST(EpochAssembler, PriorOfEqualsTheAssembledOwnPriorAndCountsNothing) {
  // GIVEN random attitude and altitude samples (some stale, some contradicting the prior),
  // with and without the autopilot yaw, epochs with and without an exposure window
  std::uint64_t seed = 12345;
  const auto next = [&seed] {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(seed >> 11) * 0x1.0p-53;
  };
  std::size_t compared = 0, refused = 0;
  for (int run = 0; run < 40; ++run) {
    AssemblerConfig cfg = two_robots();
    cfg.camera_latency_us = run % 2 ? 30'000 : 0;
    cfg.robots[0].use_yaw = run % 3 == 0;
    cfg.robots[0].attitude_bound_rad = 0.01;
    cfg.max_angular_rate_rps = 0.5;
    cfg.max_vertical_speed_mps = 0.5;
    EpochAssembler a(cfg, scene());
    Problem p;
    for (int k = 0; k < 30; ++k) {
      const std::uint64_t t = 1'000'000 + 40'000 * static_cast<std::uint64_t>(k);
      if (next() < 0.7) {
        hal::AttitudeSample att;
        att.t_sample_us = t - static_cast<std::uint64_t>(next() * 150'000);
        att.t_rx_us = att.t_sample_us;
        att.roll_rad = next() < 0.05 ? 0.9 : 0.4 * (next() - 0.5);  // 0.9: outside the prior
        att.pitch_rad = 0.4 * (next() - 0.5);
        att.yaw_rad = 6.0 * (next() - 0.5);
        a.on_attitude(att);
      }
      if (next() < 0.7) {
        hal::AltitudeSample alt;
        alt.t_sample_us = t - static_cast<std::uint64_t>(next() * 150'000);
        alt.t_rx_us = alt.t_sample_us;
        alt.altitude_m = 5.0 * next();
        a.on_altitude(alt);
      }
      const std::uint64_t slack = next() < 0.5 ? cfg.camera_latency_us : 0;
      // WHEN the prior is queried, then the problem assembled
      const AssemblerCounters before = a.counters();
      std::optional<PoseBox> q;
      {
        test::AllocGuard g;
        q = a.prior_of(1, t, slack);
        EXPECT_EQ(g.count(), 0u);
      }
      // THEN the query counted nothing and equals the assembled own prior
      EXPECT_EQ(a.counters().epochs, before.epochs);
      EXPECT_EQ(a.counters().stale, before.stale);
      EXPECT_EQ(a.counters().inconsistent, before.inconsistent);
      EXPECT_FALSE(a.prior_of(2, t, slack).has_value());  // not the own robot
      const AssembleStatus st = a.assemble(t, p, slack);
      if (!q) {
        ++refused;
        EXPECT_EQ(st, AssembleStatus::Inconsistent);
        continue;
      }
      ASSERT_EQ(st, AssembleStatus::Ok);
      ASSERT_GE(p.robots.size(), 1u);
      for (std::size_t c = 0; c < 6; ++c) {
        EXPECT_EQ((*q)[c].lb(), p.robots[0].prior[c].lb()) << "component " << c;
        EXPECT_EQ((*q)[c].ub(), p.robots[0].prior[c].ub()) << "component " << c;
      }
      ++compared;
    }
  }
  std::printf("prior_of: %zu epochs compared, %zu inconsistent\n", compared, refused);
  EXPECT_GT(compared, 500u);
  EXPECT_GT(refused, 5u);
}

}  // namespace
}  // namespace boundloc::pipeline
