// SPDX-License-Identifier: Apache-2.0
// image_rate_bound() and its use by the EpochAssembler: a landmark seen at the frame
// time, a camera moving within the rate bounds, the epoch at another time.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>

#include "boundloc/codec/coop.hpp"
#include "clock_sync.hpp"
#include "boundloc/pipeline/epoch_assembler.hpp"
#include "boundloc/pipeline/image_rate.hpp"
#include "support/alloc_guard.hpp"

namespace boundloc::pipeline {
namespace {
namespace image_rate {  // names of its own in the test executable's unity build

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

Mat3 hat(const Vec3& w) {
  Mat3 m;
  m << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return m;
}

/// Camera pose (R: camera to world, c: centre in W) after a constant body twist
/// (w rad/s, v m/s, both in the camera frame) for h seconds (h < 0: backwards), exactly.
void twist_step(Mat3& R, Vec3& c, const Vec3& w, const Vec3& v, double h) {
  const Vec3 phi = w * h;
  const double th = phi.norm();
  double a = 0, b = 0, d = 0;  // sin(th)/th, (1 - cos th)/th^2, (th - sin th)/th^3
  if (th < 1e-4) {
    const double t2 = th * th;
    a = 1.0 - t2 / 6.0;
    b = 0.5 - t2 / 24.0;
    d = 1.0 / 6.0 - t2 / 120.0;
  } else {
    a = std::sin(th) / th;
    b = (1.0 - std::cos(th)) / (th * th);
    d = (th - std::sin(th)) / (th * th * th);
  }
  const Mat3 K = hat(phi), K2 = K * K, I = Mat3::Identity();
  c += R * ((I + b * K + d * K2) * (v * h));
  R = R * (I + a * K + b * K2);
}

/// Undistorted pinhole pixel of a camera-frame point.
struct Pixel {
  double u = 0, v = 0;
};
Pixel project(const Vec3& p_c, double fx, double fy, double cx, double cy) {
  return {fx * (p_c.x() / p_c.z()) + cx, fy * (p_c.y() / p_c.z()) + cy};
}

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  for (;;) {
    const Vec3 d(n(rng), n(rng), n(rng));
    if (d.norm() > 1e-6) return d.normalized();
  }
}

/// A body rate and velocity with |w| <= W, |v| <= V (often exactly on the bound).
void random_twist(std::mt19937_64& rng, double W, double V, Vec3& w, Vec3& v) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  w = random_unit(rng) * (u01(rng) < 0.5 ? W : W * u01(rng));
  v = random_unit(rng) * (u01(rng) < 0.5 ? V : V * u01(rng));
}

Problem one_landmark_scene() {
  Problem p;
  (void)p.add_landmark(7, Box3(std::array<Interval, 3>{Interval(0.0), Interval(0.0), Interval(3.0)}));
  return p;
}

AssemblerConfig robots_config(std::size_t n, std::uint64_t max_age_us, double rate) {
  AssemblerConfig c;
  (void)c.robots.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    c.robots[i].robot_id = static_cast<std::int32_t>(i + 1);
    c.robots[i].uwb_node = static_cast<std::uint32_t>(i + 1);
    c.robots[i].prior = PoseBox(std::array<Interval, 6>{Interval(-10, 10), Interval(-10, 10), Interval(0, 5),
                                                        Interval(-0.5, 0.5), Interval(-0.5, 0.5), Interval(-3.2, 3.2)});
  }
  c.max_age_us = max_age_us;
  c.image_rate_px_per_s = rate;
  return c;
}

/// [c - b, c + b] rounded outward (contains c).
Interval around(double c, double b) { return Interval(rnd::sub_down(c, b), rnd::add_up(c, b)); }

TEST(ImageRate, RefusesBadInputs) {
  ImageRateInput ok{400, 400, 0.8, 0.5, 1.0, 1.0, 1.0, 0.1};
  ASSERT_TRUE(image_rate_bound(ok).has_value());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int field = 0; field < 8; ++field) {
    for (double bad : {nan, kInf, -1.0}) {
      ImageRateInput in = ok;
      double* f[8] = {&in.fx_px,     &in.fy_px,       &in.x_max,    &in.y_max, &in.angular_rate_rps,
                      &in.speed_mps, &in.min_depth_m, &in.max_age_s};
      *f[field] = bad;
      EXPECT_FALSE(image_rate_bound(in).has_value()) << "field " << field << " = " << bad;
    }
  }
  ImageRateInput in = ok;
  in.fx_px = 0;
  EXPECT_FALSE(image_rate_bound(in).has_value());
  in = ok;
  in.min_depth_m = 0;
  EXPECT_FALSE(image_rate_bound(in).has_value());
  in = ok;
  in.speed_mps = 10.0;  // V A = 1 m >= Zmin: the landmark can reach the camera
  EXPECT_FALSE(image_rate_bound(in).has_value());
  in = ok;
  in.angular_rate_rps = 100.0;  // 10 rad over the age: no invariant box
  EXPECT_FALSE(image_rate_bound(in).has_value());
}

TEST(ImageRate, ConeBoundsFastRotationWhereNoBoxSettles) {
  // 0.3 rad of rotation takes a corner of a 75-degree view to 1.13 rad off axis: the
  // box iteration diverges (its bound grows with x^2), the cone gives tan(0.83 + 0.3).
  const auto b = image_rate_bound({427, 429, 0.77, 0.77, 2.0, 0.0, 1.0, 0.15});
  ASSERT_TRUE(b.has_value());
  const double r = std::tan(std::atan(std::hypot(0.77, 0.77)) + 0.3);
  EXPECT_GE(b->x_max, r * (1 - 1e-12));
  EXPECT_LE(b->x_max, r * (1 + 1e-9));
  EXPECT_GE(b->rate_px_per_s, 429 * 2.0 * (1 + r * r));  // rotation about x at (0, r)
  // Beyond 90 degrees there is none.
  EXPECT_FALSE(image_rate_bound({427, 429, 0.77, 0.77, 2.0, 0.0, 1.0, 0.4}).has_value());
}

TEST(ImageRate, AtAgeZeroIsTheMotionFieldBoundOnTheFieldOfView) {
  // Pure rotation about the camera y axis at the image centre: |du/dt| = fx W exactly.
  ImageRateInput in{400, 300, 0.0, 0.0, 2.0, 0.0, 1.0, 0.0};
  auto b = image_rate_bound(in);
  ASSERT_TRUE(b.has_value());
  EXPECT_GE(b->rate_px_per_s, 800.0);
  EXPECT_LE(b->rate_px_per_s, 800.0 * (1 + 1e-12));
  // The corner of the field of view, rotation and translation.
  in = ImageRateInput{500, 480, 0.6, 0.4, 1.0, 2.0, 0.5, 0.0};
  b = image_rate_bound(in);
  ASSERT_TRUE(b.has_value());
  const double x = 0.6, y = 0.4;
  const double bx = std::sqrt(x * x * y * y + (1 + x * x) * (1 + x * x) + y * y) + 2.0 * std::sqrt(1 + x * x) / 0.5;
  const double by = std::sqrt(x * x * y * y + (1 + y * y) * (1 + y * y) + x * x) + 2.0 * std::sqrt(1 + y * y) / 0.5;
  EXPECT_GE(b->rate_px_per_s, std::max(500 * bx, 480 * by));
  EXPECT_LE(b->rate_px_per_s, std::max(500 * bx, 480 * by) * (1 + 1e-12));
  EXPECT_EQ(b->x_max, 0.6);
  EXPECT_EQ(b->min_depth_m, 0.5);
  // No motion: no pixel motion.
  in = ImageRateInput{500, 480, 0.6, 0.4, 0.0, 0.0, 0.5, 1.0};
  b = image_rate_bound(in);
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->rate_px_per_s, 0.0);
}

TEST(ImageRate, GrowsWithTheAgeAndEnlargesTheBox) {
  double last = 0.0;
  for (double A : {0.0, 0.05, 0.1, 0.15, 0.2}) {
    const auto b = image_rate_bound({427, 429, 0.77, 0.77, 0.5, 1.0, 2.0, A});
    ASSERT_TRUE(b.has_value()) << A;
    EXPECT_GE(b->rate_px_per_s, last);
    // The box holds the motion over A (x and y are alike here, so By = Bx = rate / fy).
    EXPECT_GE(b->x_max, 0.77 + b->rate_px_per_s / 429 * A * (1 - 1e-9));
    EXPECT_LE(b->min_depth_m, 2.0 - 1.0 * A);
    last = b->rate_px_per_s;
  }
}

TEST(ImageRate, NoHeap) {
  test::AllocGuard g;
  double sum = 0.0;
  for (int i = 0; i < 100; ++i) {
    const auto b = image_rate_bound({427, 429, 0.77, 0.44, 0.5 + 0.01 * i, 1.0, 2.0, 0.15});
    if (b) sum += b->rate_px_per_s;
  }
  EXPECT_EQ(g.count(), 0u);
  EXPECT_GT(sum, 0.0);
}

// The property of the issue: random camera motions within the bounds (constant and
// piecewise constant over the interval), landmarks in view at the frame time at depth
// >= Zmin, epochs up to A before or after the frame (some exactly at +-A): the assembled
// interval (frame-time detection +- b, widened by the assembler) contains the true
// projection at the epoch, and the point stays in the box the bound was proved on.
TEST(ImageRate, WidenedPointContainsTheTruthAtTheEpochForAnyMotionWithinTheBounds) {
  std::mt19937_64 rng(20261212);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  constexpr int kDraws = 4000;
  constexpr std::uint64_t t0 = 10'000'000;
  const Problem scene = one_landmark_scene();
  auto problem = std::make_unique<Problem>();
  int used = 0, no_bound = 0, on_bounds = 0, negative = 0, at_max = 0, misses_unwidened = 0;
  double worst_ratio = 0.0;  // |true pixel motion| / (rate x age)
  for (int n = 0; n < kDraws; ++n) {
    ImageRateInput in;
    in.fx_px = 300 + 900 * u01(rng);
    in.fy_px = in.fx_px * (0.95 + 0.1 * u01(rng));
    in.x_max = 0.2 + 0.8 * u01(rng);
    in.y_max = 0.15 + 0.6 * u01(rng);
    in.angular_rate_rps = u01(rng) < 0.1 ? 0.0 : 3.0 * u01(rng);
    in.speed_mps = u01(rng) < 0.1 ? 0.0 : 2.0 * u01(rng);
    in.min_depth_m = 0.3 + 3.0 * u01(rng);
    const auto max_age_us = static_cast<std::uint64_t>(10'000 + 290'000 * u01(rng));
    in.max_age_s = rnd::next_up(static_cast<double>(max_age_us) * 1e-6);
    const auto bound = image_rate_bound(in);
    if (!bound) {
      ++no_bound;
      continue;
    }
    // The landmark at the frame time: in view, depth >= Zmin (often on the bounds).
    const int mode = static_cast<int>(rng() % 4);  // 0: all on the bounds, 1: outward push, 2, 3: anywhere
    const double sx = u01(rng) < 0.5 ? -1.0 : 1.0, sy = u01(rng) < 0.5 ? -1.0 : 1.0;
    const double x0 = mode <= 1 ? sx * in.x_max : in.x_max * (2 * u01(rng) - 1);
    const double y0 = mode <= 1 ? sy * in.y_max : in.y_max * (2 * u01(rng) - 1);
    const double z_pick = u01(rng);
    const double Z0 = mode <= 1 || z_pick < 0.2 ? in.min_depth_m
                      : z_pick < 0.4            ? in.min_depth_m + in.speed_mps * in.max_age_s
                                                : in.min_depth_m + 5.0 * u01(rng);
    const Vec3 P_w(Z0 * x0, Z0 * y0, Z0);  // W = camera frame at the frame time
    // The epoch: anywhere in [-A, A], sometimes exactly +-A.
    const double a_pick = u01(rng);
    std::int64_t a_us = a_pick < 0.15  ? static_cast<std::int64_t>(max_age_us)
                        : a_pick < 0.3 ? -static_cast<std::int64_t>(max_age_us)
                        : a_pick < 0.35
                            ? 0
                            : static_cast<std::int64_t>((2 * u01(rng) - 1) * static_cast<double>(max_age_us));
    if (mode == 0) a_us = sx > 0 ? static_cast<std::int64_t>(max_age_us) : -static_cast<std::int64_t>(max_age_us);
    const double a_s = static_cast<double>(a_us) * 1e-6;
    // The motion: constant, or piecewise constant in 2..8 pieces.
    const int pieces = mode <= 1 || u01(rng) < 0.3 ? 1 : 2 + static_cast<int>(rng() % 7);
    Mat3 R = Mat3::Identity();
    Vec3 c = Vec3::Zero();
    bool in_box = true;
    for (int k = 0; k < pieces; ++k) {
      Vec3 w, v;
      random_twist(rng, in.angular_rate_rps, in.speed_mps, w, v);
      if (mode == 1) {
        // Push the point outward in x and towards the camera, forward in time (flipped backwards).
        const double dir = a_s >= 0 ? 1.0 : -1.0;
        w = Vec3(0, -sx * dir * in.angular_rate_rps, 0);
        v = dir * in.speed_mps * Vec3(-sx, 0, std::fabs(x0)).normalized();
      }
      twist_step(R, c, w, v, a_s / pieces);
      const Vec3 p = R.transpose() * (P_w - c);
      constexpr double kSim = 1e-12;  // the simulation's own rounding (Z0 x0 / Z0 is not always x0)
      in_box &= p.z() >= bound->min_depth_m * (1 - kSim) && std::fabs(p.x() / p.z()) <= bound->x_max * (1 + kSim) &&
                std::fabs(p.y() / p.z()) <= bound->y_max * (1 + kSim);
    }
    EXPECT_TRUE(in_box) << "draw " << n << ": left the box the bound was proved on; W " << in.angular_rate_rps << " V "
                        << in.speed_mps << " A " << in.max_age_s << " a_us " << a_us << " mode " << mode << " x0 " << x0
                        << " X' " << bound->x_max << " y0 " << y0 << " Y' " << bound->y_max << " Z0 " << Z0 << " Z' "
                        << bound->min_depth_m;
    const Vec3 p_e = R.transpose() * (P_w - c);
    const double cx = 424.0, cy = 246.0;
    const Pixel f = project(P_w, in.fx_px, in.fy_px, cx, cy), e = project(p_e, in.fx_px, in.fy_px, cx, cy);
    if (mode <= 1) ++on_bounds;
    if (a_us < 0) ++negative;
    if (a_us == static_cast<std::int64_t>(max_age_us) || a_us == -static_cast<std::int64_t>(max_age_us)) ++at_max;
    // The detection at the frame time: +-b around a point within b of the truth (sometimes on its edge).
    const double b = 1.0;
    const double eu = mode == 0 ? b * sx : b * (2 * u01(rng) - 1), ev = mode == 0 ? -b * sy : b * (2 * u01(rng) - 1);
    hal::ImagePointSample ip;
    ip.t_sample_us = t0;
    ip.landmark_id = 7;
    ip.u_px = Interval(rnd::sub_down(rnd::add_down(f.u, eu), b), rnd::add_up(rnd::add_up(f.u, eu), b));
    ip.v_px = Interval(rnd::sub_down(rnd::add_down(f.v, ev), b), rnd::add_up(rnd::add_up(f.v, ev), b));
    EpochAssembler asmb(robots_config(1, max_age_us, bound->rate_px_per_s), scene);
    asmb.on_image_point(ip);
    const std::uint64_t t_epoch = static_cast<std::uint64_t>(static_cast<std::int64_t>(t0) + a_us);
    ASSERT_EQ(asmb.assemble(t_epoch, *problem), AssembleStatus::Ok);
    if (bound->rate_px_per_s == 0.0 && a_us != 0) {  // no motion: a rate of 0 still means "frame time only"
      EXPECT_EQ(problem->robots[0].image_points.size(), 0u);
      EXPECT_EQ(e.u, f.u);
      continue;
    }
    ASSERT_EQ(problem->robots[0].image_points.size(), 1u) << "draw " << n;
    const ImagePoint& got = problem->robots[0].image_points[0];
    EXPECT_TRUE(got.u_px.contains(e.u) && got.v_px.contains(e.v))
        << "draw " << n << ": u " << e.u << " not in [" << got.u_px.lb() << ", " << got.u_px.ub() << "] or v " << e.v
        << " not in [" << got.v_px.lb() << ", " << got.v_px.ub() << "], age " << a_us << " us";
    if (!ip.u_px.contains(e.u) || !ip.v_px.contains(e.v)) ++misses_unwidened;
    if (a_us != 0 && bound->rate_px_per_s > 0) {
      const double moved = std::max(std::fabs(e.u - f.u), std::fabs(e.v - f.v));
      worst_ratio = std::max(worst_ratio, moved / (bound->rate_px_per_s * std::fabs(a_s)));
    }
    ++used;
  }
  std::printf(
      "draws %d, with a bound %d (none %d), on the bounds %d, negative ages %d, at |age| = A %d, "
      "unwidened interval misses %d, worst |motion| / (rate x age) %.3f\n",
      kDraws, used, no_bound, on_bounds, negative, at_max, misses_unwidened, worst_ratio);
  EXPECT_GE(used, kDraws / 2);
  EXPECT_GT(on_bounds, kDraws / 3);
  EXPECT_GT(negative, kDraws / 4);
  EXPECT_GT(at_max, kDraws / 4);
  EXPECT_GT(misses_unwidened, kDraws / 4);  // the draws are fast enough that widening matters
  EXPECT_LE(worst_ratio, 1.0);
  EXPECT_GT(worst_ratio, 0.3);  // and the bound is not vacuous
}

// Would fail with the old behaviour (frame-time interval used unwidened at age > 0).
TEST(ImageRate, UnwidenedUseMissesTheTruthUnderFastRotation) {
  // GIVEN a landmark at the image centre, 2 m away, and a camera yawing at 2 rad/s
  const double fx = 427.0, fy = 429.0, cx = 424.0, cy = 246.0, b = 1.5;
  const std::uint64_t t0 = 5'000'000, max_age_us = 100'000;
  const auto bound = image_rate_bound({fx, fy, 0.5, 0.5, 2.0, 0.2, 1.5, 0.1});
  ASSERT_TRUE(bound.has_value());
  const Vec3 P_w(0.0, 0.0, 2.0);
  Mat3 R = Mat3::Identity();
  Vec3 c = Vec3::Zero();
  twist_step(R, c, Vec3(0, 2.0, 0), Vec3::Zero(), 0.1);
  const Pixel f = project(P_w, fx, fy, cx, cy), e = project(R.transpose() * (P_w - c), fx, fy, cx, cy);
  hal::ImagePointSample ip;
  ip.t_sample_us = t0;
  ip.landmark_id = 7;
  ip.u_px = around(f.u, b);
  ip.v_px = around(f.v, b);
  // WHEN the epoch is 100 ms after the frame
  auto p = std::make_unique<Problem>();
  EpochAssembler widened(robots_config(1, max_age_us, bound->rate_px_per_s), one_landmark_scene());
  widened.on_image_point(ip);
  ASSERT_EQ(widened.assemble(t0 + 100'000, *p), AssembleStatus::Ok);
  // THEN the frame-time interval misses the truth by tens of pixels, the widened one holds it
  EXPECT_GT(std::fabs(e.u - f.u), 80.0);
  EXPECT_FALSE(ip.u_px.contains(e.u));
  ASSERT_EQ(p->robots[0].image_points.size(), 1u);
  EXPECT_TRUE(p->robots[0].image_points[0].u_px.contains(e.u));
  EXPECT_TRUE(p->robots[0].image_points[0].v_px.contains(e.v));
  // and without a rate the point is not used at all
  EpochAssembler no_rate(robots_config(1, max_age_us, 0.0), one_landmark_scene());
  no_rate.on_image_point(ip);
  ASSERT_EQ(no_rate.assemble(t0 + 100'000, *p), AssembleStatus::Ok);
  EXPECT_EQ(p->robots[0].image_points.size(), 0u);
  EXPECT_EQ(no_rate.counters().image_aged, 1u);
}

// A teammate's image points: its own_message at an epoch after its frame, through the
// codec, assembled by the receiver before, at and after the frame time.
TEST(ImageRate, TeammatesPointsHoldTheTruthAtTheReceiversEpoch) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double fx = 427.0, fy = 429.0, cx = 424.0, cy = 246.0, b = 1.5;
  const std::uint64_t max_age_us = 150'000, t0 = 20'000'000;
  const ImageRateInput in{fx, fy, 0.77, 0.77, 0.5, 1.0, 1.5, rnd::next_up(static_cast<double>(max_age_us) * 1e-6)};
  const auto bound = image_rate_bound(in);
  ASSERT_TRUE(bound.has_value());
  const AssemblerConfig sender_cfg = robots_config(2, max_age_us, bound->rate_px_per_s);
  AssemblerConfig receiver_cfg = sender_cfg;
  receiver_cfg.self_index = 1;
  auto p = std::make_unique<Problem>();
  int checked = 0;
  for (int n = 0; n < 500; ++n) {
    const double x0 = in.x_max * (2 * u01(rng) - 1), y0 = in.y_max * (2 * u01(rng) - 1);
    const double Z0 = in.min_depth_m + 3.0 * u01(rng);
    const Vec3 P_w(Z0 * x0, Z0 * y0, Z0);
    const Pixel f = project(P_w, fx, fy, cx, cy);
    EpochAssembler sender(sender_cfg, one_landmark_scene());
    hal::ImagePointSample ip;
    ip.t_sample_us = t0;
    ip.landmark_id = 7;
    ip.u_px = around(f.u, b);
    ip.v_px = around(f.v, b);
    sender.on_image_point(ip);
    const auto send_dt = static_cast<std::int64_t>(u01(rng) * static_cast<double>(max_age_us));
    const codec::CoopMessage m = sender.own_message(t0 + static_cast<std::uint64_t>(send_dt), 1);
    ASSERT_EQ(m.image_points.size(), 1u);
    EXPECT_EQ(m.image_points[0].dt_us, -send_dt);  // the frame time travels, not the epoch's
    std::uint8_t buf[codec::kCoopMaxFrame];
    const std::size_t len = codec::encode_coop(m, buf);
    ASSERT_GT(len, 0u);
    EpochAssembler receiver(receiver_cfg, one_landmark_scene());
    codec::CoopDecoder dec;
    AssemblerSink sink(receiver);
    test::sync_clocks(receiver, 1, 2, t0);
    dec.feed(std::span<const std::uint8_t>(buf, len), t0 + static_cast<std::uint64_t>(send_dt) + 2'000, sink);
    // The receiver's epoch: up to A before or after the frame (less the few µs of the
    // clock offset interval, which the receiver adds to the age).
    const std::int64_t end_us = static_cast<std::int64_t>(max_age_us) - 10;
    const std::int64_t a_us = n % 5 == 0 ? end_us
                              : n % 5 == 1
                                  ? -end_us
                                  : static_cast<std::int64_t>((2 * u01(rng) - 1) * static_cast<double>(max_age_us));
    Mat3 R = Mat3::Identity();
    Vec3 c = Vec3::Zero();
    Vec3 w, v;
    random_twist(rng, in.angular_rate_rps, in.speed_mps, w, v);
    twist_step(R, c, w, v, static_cast<double>(a_us) * 1e-6);
    const Pixel e = project(R.transpose() * (P_w - c), fx, fy, cx, cy);
    ASSERT_EQ(receiver.assemble(static_cast<std::uint64_t>(static_cast<std::int64_t>(t0) + a_us), *p),
              AssembleStatus::Ok);
    ASSERT_EQ(p->robots[0].id, 1);
    ASSERT_EQ(p->robots[0].image_points.size(), 1u) << n;
    EXPECT_TRUE(p->robots[0].image_points[0].u_px.contains(e.u)) << n;
    EXPECT_TRUE(p->robots[0].image_points[0].v_px.contains(e.v)) << n;
    ++checked;
  }
  EXPECT_EQ(checked, 500);
}

}  // namespace image_rate
}  // namespace
}  // namespace boundloc::pipeline
