// SPDX-License-Identifier: Apache-2.0
// Timing soundness of the epoch assembler: capture windows of own and teammates'
// samples (the coop round trip) and an uncertain epoch instant (camera latency).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "boundloc/codec/coop.hpp"
#include "boundloc/pipeline/epoch_assembler.hpp"
#include "clock_sync.hpp"
#include "support/alloc_guard.hpp"

namespace boundloc::pipeline {
namespace {
namespace timing {  // names of its own in the test executable's unity build

constexpr std::uint64_t kLat = 30'000;  // transport latency bound, us
constexpr std::uint64_t kCam = 40'000;  // camera latency bound, us
constexpr std::uint64_t kMaxAge = 200'000;
constexpr double kV = 1.0, kVz = 0.5, kW = 0.5, kRate = 300.0;  // m/s, m/s, rad/s, px/s
constexpr double kAttB = 0.02, kAltB = 0.05, kRngB = 0.10, kPx = 1.5;

PoseBox wide_prior() {
  return PoseBox(std::array<Interval, 6>{Interval(-10, 10), Interval(-10, 10), Interval(0, 5), Interval(-0.5, 0.5),
                                         Interval(-0.5, 0.5), Interval(-3.2, 3.2)});
}

AssemblerConfig team(std::size_t self) {
  AssemblerConfig c;
  (void)c.robots.resize(2);
  for (std::size_t i = 0; i < 2; ++i) {
    RobotSensorConfig& r = c.robots[i];
    r.robot_id = static_cast<std::int32_t>(i + 1);
    r.uwb_node = static_cast<std::uint32_t>(i + 1);
    r.prior = wide_prior();
    r.altitude_kind = hal::AltitudeKind::LocalUp;
    r.attitude_bound_rad = kAttB;
    r.altitude_bound_m = kAltB;
    r.range_bound_m = kRngB;
  }
  c.base_node = 0;
  c.self_index = self;
  c.max_age_us = kMaxAge;
  c.max_latency_us = kLat;
  c.camera_latency_us = kCam;
  c.max_speed_mps = kV;
  c.max_vertical_speed_mps = kVz;
  c.max_angular_rate_rps = kW;
  c.image_rate_px_per_s = kRate;
  return c;
}

Problem scene() {
  Problem p;
  (void)p.add_landmark(7, Box3(std::array<Interval, 3>{Interval(1.0), Interval(2.0), Interval(1.0)}));
  return p;
}

/// Roll drift over age_s for a level attitude sample (pitch within +-kAttB): the Euler
/// rate bound W / cos(pitch) over the pitch interval widened by W x age.
double roll_drift(double age_s) { return kW * age_s / std::cos(kAttB + kW * age_s); }

/// A true quantity moving at exactly +-rate: q(t) = q_c + rate (t - c). at(t) encloses the
/// real value (the conversion us -> s is not exact in binary).
struct Truth {
  double q_c = 0.0;
  double rate = 0.0;  ///< signed, per second
  std::uint64_t c_us = 0;
  [[nodiscard]] Interval at(std::uint64_t t_us) const {
    const Interval dt = (Interval(static_cast<double>(t_us)) - Interval(static_cast<double>(c_us))) / Interval(1e6);
    return Interval(q_c) + Interval(rate) * dt;
  }
};

/// Deterministic draws; "ends" picks a window end with probability 1/4 each.
struct Draw {
  std::mt19937_64 g{0x71e5eed};
  double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(g); }
  std::int64_t ints(std::int64_t a, std::int64_t b) { return std::uniform_int_distribution<std::int64_t>(a, b)(g); }
  double sign() { return ints(0, 1) ? 1.0 : -1.0; }
  /// An instant in [hi - slack, hi]: an end with probability 1/4 each, else uniform.
  std::uint64_t in_window(std::uint64_t hi, std::uint64_t slack, std::uint32_t& ends) {
    const std::int64_t k = ints(0, 3);
    if (k == 0) return ++ends, hi;
    if (k == 1) return ++ends, hi - slack;
    return hi - static_cast<std::uint64_t>(ints(0, static_cast<std::int64_t>(slack)));
  }
  /// A measurement error within +-b (on +-b, up to 1e-12 relative, with probability 1/2).
  double err(double b) {
    const double s = b * (1.0 - 1e-12);
    return ints(0, 1) ? sign() * s : uni(-s, s);
  }
};

/// Checks of one draw, counted without heap (gtest's macros are used after the loop).
struct Tally {
  std::uint32_t checked = 0, missed = 0, dropped = 0, inconsistent = 0, ends = 0, frame_exact = 0;
  char first_miss[160] = {};
  void check(const Interval& got, const Interval& truth, const char* what, std::uint32_t draw) {
    ++checked;
    if (truth.is_subset(got)) return;
    if (missed++ == 0)
      std::snprintf(first_miss, sizeof first_miss, "draw %u %s: [%.17g, %.17g] misses [%.17g, %.17g]", draw, what,
                    got.lb(), got.ub(), truth.lb(), truth.ub());
  }
};

/// Samples of one robot (own sensors of robot `self`) captured inside their windows.
struct RobotTruth {
  Truth roll, pitch, z, base, u, v;
};

/// Feeds robot `self`'s assembler with attitude, altitude, base range and an image
/// frame stamped t_frame (exposure drawn in its window; the one at `exposure` when given).
RobotTruth feed_own(EpochAssembler& a, Draw& d, std::uint64_t t_base, std::uint64_t t_frame, std::uint64_t exposure,
                    std::uint32_t& ends) {
  RobotTruth t;
  auto rx = [&]() { return static_cast<std::uint64_t>(static_cast<std::int64_t>(t_base) + d.ints(-150'000, 30'000)); };
  {
    const std::uint64_t t_rx = rx();
    const std::uint64_t c = d.in_window(t_rx, kLat, ends);
    t.roll = {d.uni(-0.2, 0.2), d.sign() * kW, c};
    t.pitch = {d.uni(-0.2, 0.2), d.sign() * kW, c};
    hal::AttitudeSample s;
    s.t_sample_us = s.t_rx_us = t_rx;
    s.roll_rad = t.roll.q_c + d.err(kAttB);
    s.pitch_rad = t.pitch.q_c + d.err(kAttB);
    a.on_attitude(s);
  }
  {
    const std::uint64_t t_rx = rx();
    const std::uint64_t c = d.in_window(t_rx, kLat, ends);
    t.z = {d.uni(1.5, 2.5), d.sign() * kVz, c};
    hal::AltitudeSample s;
    s.t_sample_us = s.t_rx_us = t_rx;
    s.kind = hal::AltitudeKind::LocalUp;
    s.altitude_m = t.z.q_c + d.err(kAltB);
    a.on_altitude(s);
  }
  {
    const std::uint64_t t_rx = rx();
    const std::uint64_t c = d.in_window(t_rx, kLat, ends);
    t.base = {d.uni(3.0, 5.0), d.sign() * kV, c};
    hal::RangeSample s;
    s.t_sample_us = s.t_rx_us = t_rx;
    s.from_node = a.config().robots[a.config().self_index].uwb_node;
    s.to_node = 0;
    s.range_m = t.base.q_c + d.err(kRngB);
    a.on_range(s);
  }
  {
    const std::uint64_t c = exposure != 0 ? exposure : d.in_window(t_frame, kCam, ends);
    t.u = {d.uni(200, 600), d.sign() * kRate, c};
    t.v = {d.uni(100, 400), d.sign() * kRate, c};
    hal::ImagePointSample s;
    s.t_sample_us = s.t_rx_us = t_frame;
    s.landmark_id = 7;
    const double mu = t.u.q_c + d.err(kPx), mv = t.v.q_c + d.err(kPx);
    s.u_px = Interval(mu - kPx, mu + kPx);
    s.v_px = Interval(mv - kPx, mv + kPx);
    a.on_image_point(s);
  }
  return t;
}

void check_robot(const RobotInput& r, const RobotTruth& t, std::uint64_t at_us, Tally& y, std::uint32_t draw,
                 bool want_image) {
  // A stale attitude or altitude leaves the prior (which holds the truth anyway): not counted.
  if (r.prior[pose::kRoll].diam() < 1.0) {
    y.check(r.prior[pose::kRoll], t.roll.at(at_us), "roll", draw);
    y.check(r.prior[pose::kPitch], t.pitch.at(at_us), "pitch", draw);
  } else {
    ++y.dropped;
  }
  if (r.prior[pose::kZ].diam() < 5.0) y.check(r.prior[pose::kZ], t.z.at(at_us), "z", draw);
  else ++y.dropped;
  if (r.has_range_to_base) y.check(r.range_to_base_m, t.base.at(at_us), "base range", draw);
  else ++y.dropped;
  if (r.image_points.size() == 1) {
    y.check(r.image_points[0].u_px, t.u.at(at_us), "u", draw);
    y.check(r.image_points[0].v_px, t.v.at(at_us), "v", draw);
  } else if (want_image) {
    ++y.dropped;
  }
}

TEST(EpochTiming, EveryIntervalContainsTheTruthAtTheTrueEpochInstant) {
  // GIVEN robots 1 (receiver, camera frame stamped t_e, exposed at e* in [t_e - cam, t_e])
  // and 2 (sender of coop messages), samples captured anywhere in their windows (often on
  // their ends), true values moving at exactly the rate bounds, epochs anywhere in theirs
  EpochAssembler a(team(0), scene());
  EpochAssembler b(team(1), scene());
  Problem p;
  Draw d;
  Tally y;
  codec::CoopDecoder dec;
  AssemblerSink sink(a);
  std::uint8_t buf[codec::kCoopMaxFrame];
  constexpr std::uint32_t kTimingDraws = 20000;
  test::AllocGuard g;
  for (std::uint32_t k = 0; k < kTimingDraws; ++k) {
    const std::uint64_t t_e = 10'000'000 + 1'000'000ull * k;  // every draw far from the last: no leftovers
    const std::uint64_t e_star = d.in_window(t_e, kCam, y.ends);
    const RobotTruth own = feed_own(a, d, t_e, t_e, e_star, y.ends);
    const std::uint64_t t_f2 = static_cast<std::uint64_t>(static_cast<std::int64_t>(t_e) + d.ints(-120'000, 30'000));
    const RobotTruth mate = feed_own(b, d, t_e, t_f2, 0, y.ends);
    // The 1-2 distance, measured by both (same truth, moving at 2 V).
    const std::uint64_t t_ra = static_cast<std::uint64_t>(static_cast<std::int64_t>(t_e) + d.ints(-150'000, 30'000));
    const std::uint64_t t_rb = static_cast<std::uint64_t>(static_cast<std::int64_t>(t_e) + d.ints(-150'000, 30'000));
    const std::uint64_t c_a = d.in_window(t_ra, kLat, y.ends), c_b = d.in_window(t_rb, kLat, y.ends);
    const Truth dist{d.uni(2.0, 4.0), d.sign() * 2.0 * kV, c_a};
    hal::RangeSample ra;
    ra.t_sample_us = ra.t_rx_us = t_ra;
    ra.from_node = 1;
    ra.to_node = 2;
    ra.range_m = dist.q_c + d.err(kRngB);
    a.on_range(ra);
    hal::RangeSample rb = ra;
    rb.t_sample_us = rb.t_rx_us = t_rb;
    rb.from_node = 2;
    rb.to_node = 1;
    rb.range_m = dist.at(c_b).mid() + d.err(kRngB * 0.999);  // mid(): ~1 ulp off the real value
    b.on_range(rb);
    // Robot 2 broadcasts at T_s; robot 1 decodes it.
    const std::uint64_t t_s = static_cast<std::uint64_t>(static_cast<std::int64_t>(t_e) + d.ints(-10'000, 50'000));
    const codec::CoopMessage m = b.own_message(t_s, static_cast<std::uint16_t>(k));
    const std::size_t n = codec::encode_coop(m, buf);
    if (n == 0) {
      ++y.missed;
      continue;
    }
    test::sync_clocks(a, 2, 1, t_s);  // the clocks agree; the offset interval is a few µs wide
    dec.feed(std::span<const std::uint8_t>(buf, n), t_s + 1'000, sink);

    // WHEN robot 1 assembles the frame's epoch (window [t_e - cam, t_e])
    if (a.assemble(t_e, p, kCam) != AssembleStatus::Ok) ++y.inconsistent;
    // THEN every interval holds the truth at e*, and the frame's own points are not widened
    check_robot(p.robots[0], own, e_star, y, k, true);
    if (p.robots[0].image_points.size() == 1 && p.robots[0].image_points[0].u_px.diam() <= 2 * kPx * (1 + 1e-12))
      ++y.frame_exact;
    check_robot(p.robots[1], mate, e_star, y, k, false);
    if (p.inter_ranges.size() == 1) y.check(p.inter_ranges[0].range_m, dist.at(e_star), "inter range", k);
    else ++y.dropped;

    // WHEN it assembles a camera-less epoch at an exact instant THEN the same holds there
    // (its own points aged from their exposure window)
    const std::uint64_t t2 = static_cast<std::uint64_t>(static_cast<std::int64_t>(t_e) + d.ints(-60'000, 60'000));
    if (a.assemble(t2, p) != AssembleStatus::Ok) ++y.inconsistent;
    check_robot(p.robots[0], own, t2, y, k, false);
    check_robot(p.robots[1], mate, t2, y, k, false);
    if (p.inter_ranges.size() == 1) y.check(p.inter_ranges[0].range_m, dist.at(t2), "inter range", k);
  }
  EXPECT_EQ(g.count(), 0u);
  EXPECT_EQ(y.missed, 0u) << y.first_miss;
  EXPECT_EQ(y.inconsistent, 0u);
  EXPECT_EQ(y.frame_exact, kTimingDraws);    // the frame of the epoch is used as detected, every time
  EXPECT_GT(y.checked, 20u * kTimingDraws);  // most samples are in their max_age
  EXPECT_GT(y.ends, 3u * kTimingDraws);      // many instants exactly on window ends
  std::printf("[ timing   ] %u draws, %u intervals checked, %u samples stale/aged, %u instants on window ends\n",
              kTimingDraws, y.checked, y.dropped, y.ends);
}

TEST(EpochTiming, TeammateSampleLateInItsWindowIsAgedSoundlyForAnEarlierEpoch) {
  // GIVEN robot 2's attitude received at t_rx and captured at its very end (t_rx), roll
  // moving at exactly the rate bound, sent in a coop message (dt = t_rx - latency - T)
  const std::uint64_t t_rx = 5'000'000;
  AssemblerConfig cb = team(1);
  cb.camera_latency_us = 0;
  AssemblerConfig ca = cb;
  ca.self_index = 0;
  ca.clock_drift_ppm = 0.0;  // the clock offset interval is then [-1, 1] µs, plus 1 µs of reading
  EpochAssembler b(cb, scene());
  hal::AttitudeSample s;
  s.t_sample_us = s.t_rx_us = t_rx;
  s.roll_rad = 0.1 + kAttB * (1 - 1e-12);  // true roll 0.1 at t_rx, measured on its bound
  b.on_attitude(s);
  const codec::CoopMessage m = b.own_message(t_rx + 5'000, 1);
  ASSERT_TRUE(m.has_attitude);
  EXPECT_EQ(m.attitude_dt_us, -static_cast<std::int32_t>(kLat + 5'000));  // the earliest capture (wire format)
  std::uint8_t buf[codec::kCoopMaxFrame];
  const std::size_t n = codec::encode_coop(m, buf);
  ASSERT_GT(n, 0u);
  EpochAssembler a(ca, scene());
  codec::CoopDecoder dec;
  AssemblerSink sink(a);
  test::sync_clocks(a, 2, 1, t_rx);
  dec.feed(std::span<const std::uint8_t>(buf, n), t_rx + 6'000, sink);
  // WHEN robot 1 assembles an epoch 20 ms before the capture window
  const std::uint64_t t_e = t_rx - kLat - 20'000;
  Problem p;
  ASSERT_EQ(a.assemble(t_e, p), AssembleStatus::Ok);
  // THEN the interval holds the true roll then, 0.1 - W x 50 ms (not only W x 20 ms)
  const Truth roll{0.1, kW, t_rx};
  const Interval r = p.robots[1].prior[pose::kRoll];
  EXPECT_TRUE(roll.at(t_e).is_subset(r)) << r.lb() << " " << r.ub();
  // and the receiver's window is the sender's, grown by the offset interval (1 µs before,
  // 2 µs after): after it, the age is measured from its start
  const std::uint64_t t_after = t_rx + 40'000;
  ASSERT_EQ(a.assemble(t_after, p), AssembleStatus::Ok);
  const double w_after = p.robots[1].prior[pose::kRoll].diam();
  EXPECT_NEAR(w_after, 2 * (kAttB + roll_drift(0.070001)), 1e-7);  // 40 ms + the 30 ms window (float32 on the wire)
  ASSERT_EQ(a.assemble(t_rx - kLat / 2, p), AssembleStatus::Ok);   // inside it: the farther end, 15 ms
  EXPECT_NEAR(p.robots[1].prior[pose::kRoll].diam(), 2 * (kAttB + roll_drift(0.015002)), 1e-7);
}

TEST(EpochTiming, FrameEpochAgesOtherSamplesAgainstTheWholeExposureWindow) {
  // GIVEN a camera latency of 50 ms, a frame stamped t_f (so exposed in [t_f - 50 ms, t_f]),
  // and an attitude received at t_f, captured at t_f, roll moving at the rate bound
  AssemblerConfig c = team(0);
  c.camera_latency_us = 50'000;
  c.max_latency_us = 5'000;
  c.image_rate_px_per_s = 0.0;  // frame points only at their own exposure
  EpochAssembler a(c, scene());
  const std::uint64_t t_f = 7'000'000;
  hal::AttitudeSample s;
  s.t_sample_us = s.t_rx_us = t_f;
  s.roll_rad = 0.1 - kAttB * (1 - 1e-12);
  a.on_attitude(s);
  hal::ImagePointSample ip;
  ip.t_sample_us = ip.t_rx_us = t_f;
  ip.landmark_id = 7;
  ip.u_px = Interval(300, 303);
  ip.v_px = Interval(100, 103);
  a.on_image_point(ip);
  // WHEN the frame's epoch is assembled with its exposure window
  Problem p;
  ASSERT_EQ(a.assemble(t_f, p, c.camera_latency_us), AssembleStatus::Ok);
  // THEN the roll interval holds the truth at the earliest exposure, 0.1 + W x 50 ms
  const Truth roll{0.1, -kW, t_f};
  EXPECT_TRUE(roll.at(t_f - 50'000).is_subset(p.robots[0].prior[pose::kRoll])) << p.robots[0].prior[pose::kRoll].ub();
  // and the frame's points are used as detected (age 0 at the true instant), not dropped
  ASSERT_EQ(p.robots[0].image_points.size(), 1u);
  const Interval& u = p.robots[0].image_points[0].u_px;
  EXPECT_TRUE(ip.u_px.is_subset(u) && u.is_subset(Interval(300 - 1e-12, 303 + 1e-12))) << u.lb() << " " << u.ub();
  EXPECT_EQ(a.counters().image_aged, 0u);
  // WHEN an exact epoch at t_f is assembled (e.g. no frame) THEN the frame's points, whose
  // exposure may have been 50 ms earlier, are aged and dropped without a rate
  ASSERT_EQ(a.assemble(t_f, p), AssembleStatus::Ok);
  EXPECT_EQ(p.robots[0].image_points.size(), 0u);
  EXPECT_EQ(a.counters().image_aged, 1u);
  // and without a latency the old behaviour is unchanged: exact frame time, points as detected
  AssemblerConfig c0 = c;
  c0.camera_latency_us = 0;
  EpochAssembler a0(c0, scene());
  a0.on_attitude(s);
  a0.on_image_point(ip);
  ASSERT_EQ(a0.assemble(t_f, p), AssembleStatus::Ok);
  ASSERT_EQ(p.robots[0].image_points.size(), 1u);
  EXPECT_NEAR(p.robots[0].prior[pose::kRoll].diam(), 2 * (kAttB + roll_drift(0.005)), 1e-9);
}

TEST(EpochTiming, CoopRoundTripMapsTheSendersWindowOntoTheReceiversOne) {
  // For every kind: a sample whose window on the sender is [hi - slack, hi] is aged on the
  // receiver as on the sender, the receiver's window being the sender's grown by the clock
  // offset interval (clocks that agree, drift bound 0: 1 µs before, 2 µs after).
  AssemblerConfig cb = team(1);
  AssemblerConfig ca = team(0);
  ca.clock_drift_ppm = 0.0;
  EpochAssembler b(cb, scene());
  const std::uint64_t hi = 3'000'000;
  hal::AttitudeSample at;
  at.t_sample_us = at.t_rx_us = hi;
  b.on_attitude(at);
  hal::AltitudeSample al;
  al.t_sample_us = al.t_rx_us = hi;
  al.altitude_m = 2.0;
  b.on_altitude(al);
  hal::RangeSample rg;
  rg.t_sample_us = rg.t_rx_us = hi;
  rg.from_node = 2;
  rg.range_m = 3.0;
  b.on_range(rg);
  rg.to_node = 1;
  b.on_range(rg);
  hal::ImagePointSample ip;
  ip.t_sample_us = ip.t_rx_us = hi;
  ip.landmark_id = 7;
  ip.u_px = Interval(300, 303);
  ip.v_px = Interval(100, 103);
  b.on_image_point(ip);
  const codec::CoopMessage m = b.own_message(hi + 20'000, 3);
  ASSERT_TRUE(m.has_attitude && m.has_altitude && m.has_base_range);
  ASSERT_EQ(m.ranges.size(), 1u);
  ASSERT_EQ(m.image_points.size(), 1u);
  std::uint8_t buf[codec::kCoopMaxFrame];
  const std::size_t n = codec::encode_coop(m, buf);
  ASSERT_GT(n, 0u);
  EpochAssembler a(ca, scene());
  codec::CoopDecoder dec;
  AssemblerSink sink(a);
  test::sync_clocks(a, 2, 1, hi);
  dec.feed(std::span<const std::uint8_t>(buf, n), hi + 21'000, sink);
  Problem pa, pb;
  for (std::int64_t off : {-100'000, -40'000, -30'000, -20'000, -15'000, 0, 1, 10'000, 150'000}) {
    for (std::uint64_t slack : {std::uint64_t{0}, std::uint64_t{25'000}}) {
      const std::uint64_t t = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) + off);
      ASSERT_EQ(a.assemble(t, pa, slack), AssembleStatus::Ok);
      ASSERT_EQ(b.assemble(t, pb, slack), AssembleStatus::Ok);
      const RobotInput& ra = pa.robots[1];  // robot 2 on the receiver
      const RobotInput& rb = pb.robots[1];  // robot 2 on the sender
      // The receiver's intervals contain the sender's (float32 on the wire, rounded outward)
      // and are no wider than that rounding plus the rate over the 2 µs of clock uncertainty.
      auto same = [&](const Interval& x, const Interval& y, double rate, const char* what) {
        EXPECT_TRUE(y.is_subset(x)) << what << " off " << off << " slack " << slack;
        const double f32 = 1.2e-7 * (std::fabs(y.lb()) + std::fabs(y.ub()));  // float32 outward rounding
        EXPECT_LE(x.diam(), y.diam() + f32 + 2 * rate * 2e-6) << what << " off " << off << " slack " << slack;
      };
      same(ra.prior[pose::kRoll], rb.prior[pose::kRoll], 2 * kW, "roll");  // W / cos pitch, pitch < 60 deg
      same(ra.prior[pose::kZ], rb.prior[pose::kZ], kVz, "z");
      ASSERT_EQ(ra.has_range_to_base, rb.has_range_to_base) << off;
      if (ra.has_range_to_base) same(ra.range_to_base_m, rb.range_to_base_m, kV, "base");
      if (ra.image_points.size() == 1) same(ra.image_points[0].u_px, rb.image_points[0].u_px, kRate, "u");
    }
  }
}

}  // namespace timing
}  // namespace
}  // namespace boundloc::pipeline
