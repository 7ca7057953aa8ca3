// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file
/// Random problems in the paper's room (section V-A), for tests and benchmarks:
/// base station at the origin, three landmarks on the far wall (y = 8 m), robots
/// facing it; ranges +-5 cm, pixels +-0.5 px, yaw prior +-20 deg, z +-1 cm,
/// roll and pitch +-0.01 rad. Errors are drawn inside the bounds, exactly on them,
/// or (Gross) far outside.
#include <array>
#include <cmath>
#include <algorithm>
#include <cstdint>
#include <limits>
#include <random>
#include <utility>

#include "boundloc/interval_angle.hpp"
#include "boundloc/problem.hpp"
#include "boundloc/result.hpp"

namespace boundloc::test {

/// True where every instruction is slow (sanitizers, qemu): property tests run fewer problems.
#if defined(__SANITIZE_ADDRESS__) || defined(__aarch64__)
inline constexpr bool kSlowBuild = true;
#else
inline constexpr bool kSlowBuild = false;
#endif

enum class ErrorMode { Inside, OnBounds, Zero, Gross, GrossShift };
/// Which measurements corrupt() may push outside their bounds.
enum class Corrupt { Any, Range, Pixel };
enum class Scenario { OneRobot, TwoFull, TwoOneLandmark, ThreeOneBlind };

inline constexpr double kRangeErr = 0.05, kPixErr = 0.5, kYawErr = 20.0 * 3.14159265358979323846 / 180.0, kZErr = 0.01,
                        kAttErr = 0.01;

struct Truth {
  std::array<Pose, kMaxRobots> pose{};
  std::size_t n = 0;
};

class ScenarioGen {
 public:
  explicit ScenarioGen(std::uint64_t seed) : rng_(seed) {}

  /// Camera used by make() (default: forward-looking at the robot origin).
  Camera camera;
  /// Yaw prior half-width used by make() (default +-20 deg, the paper's).
  double yaw_err = kYawErr;
  /// The room turned by this many quarter turns about z (exact): 1 puts the wall at
  /// x = -8 and the true headings near +-pi; truths' yaw are then given in (-pi, pi].
  int quarter_turns = 0;
  /// When finite, every robot's true yaw (in W, after the turn) instead of a random one.
  double truth_yaw = std::numeric_limits<double>::quiet_NaN();
  /// When not empty, every robot's yaw prior (the caller makes it hold the truth mod 2 pi).
  Interval yaw_prior = Interval::empty();
  /// The measured yaw prior is stated this many whole turns away (shifted outward).
  int yaw_prior_turns = 0;

  double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }

  /// An error within +-bound according to the mode.
  double err(ErrorMode m, double bound) {
    switch (m) {
      case ErrorMode::Inside: return uni(-bound, bound);
      case ErrorMode::OnBounds: return uni(0.0, 1.0) < 0.5 ? -bound : bound;
      case ErrorMode::Zero: return 0.0;
      case ErrorMode::Gross:
      case ErrorMode::GrossShift: return uni(-bound, bound);  // the gross error is added separately
    }
    return 0.0;
  }
  /// A measured interval [m - bound, m + bound] around truth + err, computed so that it
  /// holds `truth` even after double rounding (on the bounds: truth is an end point).
  /// slack widens it by a relative 1e-9 for values that are themselves computed in double
  /// (pixels, ranges), whose exact real value is only known to a few ulps.
  Interval meas(ErrorMode m, double truth, double bound, bool slack = false) {
    const double c = truth + err(m, bound);
    double lo = std::min(c - bound, truth), hi = std::max(c + bound, truth);
    if (slack) {
      const double s = 1e-9 * std::max(1.0, std::fabs(truth));
      lo -= s;
      hi += s;
    }
    return Interval(lo, hi);
  }

  /// Pushes n distinct measurements of p, drawn at random among those of the kind,
  /// outside their bounds (issue 13): a base or inter-robot range biased by 0.3 to 1.5 m,
  /// an image point moved 20 to 60 px along u or v, either sign. Their ids go to ids;
  /// returns how many were corrupted (fewer when p has fewer such measurements).
  std::size_t corrupt(Problem& p, std::size_t n, Corrupt kind, std::array<MeasurementId, kMaxMeasurements>& ids) {
    std::array<MeasurementId, kMaxMeasurements> cand{};
    std::size_t n_cand = 0;
    for (std::size_t r = 0; r < p.robots.size(); ++r) {
      const RobotInput& ro = p.robots[r];
      if (kind != Corrupt::Range)
        for (std::size_t o = 0; o < ro.image_points.size(); ++o)
          cand[n_cand++] = MeasurementId{MeasurementId::Kind::ImagePoint, ro.id, ro.image_points[o].landmark_id, 0, 0};
      if (kind != Corrupt::Pixel && ro.has_range_to_base)
        cand[n_cand++] = MeasurementId{MeasurementId::Kind::RangeToBase, ro.id, 0, 0, 0};
    }
    if (kind != Corrupt::Pixel)
      for (std::size_t i = 0; i < p.inter_ranges.size(); ++i)
        cand[n_cand++] = MeasurementId{MeasurementId::Kind::InterRange, 0, 0, p.inter_ranges[i].a, p.inter_ranges[i].b};
    std::size_t done = 0;
    for (; done < n && done < n_cand; ++done) {
      const std::size_t j =
          done + static_cast<std::size_t>(uni(0.0, 1.0) * static_cast<double>(n_cand - done)) % (n_cand - done);
      std::swap(cand[done], cand[j]);
      const MeasurementId& m = cand[done];
      ids[done] = m;
      const double sign = uni(0.0, 1.0) < 0.5 ? -1.0 : 1.0;
      switch (m.kind) {
        case MeasurementId::Kind::ImagePoint: {
          RobotInput& ro = p.robots[*p.find_robot(m.robot)];
          for (std::size_t o = 0; o < ro.image_points.size(); ++o) {
            if (ro.image_points[o].landmark_id != m.landmark) continue;
            Interval& c = uni(0.0, 1.0) < 0.5 ? ro.image_points[o].u_px : ro.image_points[o].v_px;
            c = c + Interval(sign * uni(20.0, 60.0));
          }
          break;
        }
        case MeasurementId::Kind::RangeToBase: {
          RobotInput& ro = p.robots[*p.find_robot(m.robot)];
          const double bias = uni(0.3, 1.5);  // too short only while the range stays >= 0 (a valid problem)
          ro.range_to_base_m = ro.range_to_base_m + Interval(ro.range_to_base_m.lb() < bias ? bias : sign * bias);
          break;
        }
        case MeasurementId::Kind::InterRange:
          for (std::size_t i = 0; i < p.inter_ranges.size(); ++i)
            if (p.inter_ranges[i].a == m.a && p.inter_ranges[i].b == m.b) {
              const double bias = uni(0.3, 1.5);  // too short only while the range stays >= 0
              Interval& d = p.inter_ranges[i].range_m;
              d = d + Interval(d.lb() < bias ? bias : sign * bias);
            }
          break;
      }
    }
    return done;
  }

  /// Fills p (and truth) with a random problem of the scenario; returns false if a
  /// visible configuration was not found (very unlikely).
  bool make(Scenario sc, ErrorMode mode, double epsilon, Problem& p, Truth& truth) {
    p = Problem{};
    p.camera = camera;
    truth = Truth{};
    std::array<std::array<double, 3>, 3> lms{{{-1.5, 8.0, 1.2}, {0.0, 8.0, 1.8}, {1.5, 8.0, 1.2}}};
    const int q = ((quarter_turns % 4) + 4) % 4;
    for (auto& l : lms) turn(q, l[0], l[1]);
    for (int i = 0; i < 3; ++i) {
      const auto& l = lms[static_cast<std::size_t>(i)];
      const double lerr = 0.001;
      (void)p.add_landmark(10 + i, Box3(std::array<Interval, 3>{meas(mode, l[0], lerr), meas(mode, l[1], lerr),
                                                                meas(mode, l[2], lerr)}));
    }
    const std::size_t n = sc == Scenario::OneRobot ? 1 : sc == Scenario::ThreeOneBlind ? 3 : 2;
    truth.n = n;
    for (std::size_t r = 0; r < n; ++r) {
      Pose t{};
      bool found = false;
      for (int attempt = 0; attempt < 200 && !found; ++attempt) {
        t = {uni(-3.0, 3.0),   uni(1.0, 6.0),    uni(1.3, 1.7),
             uni(-0.05, 0.05), uni(-0.05, 0.05), 1.5707963267948966 + uni(-0.3, 0.3)};
        turn(q, t[0], t[1]);
        if (q != 0) {
          t[5] += 1.5707963267948966 * q;
          if (t[5] > 3.141592653589793) t[5] -= 6.283185307179586;
        }
        if (std::isfinite(truth_yaw)) t[5] = truth_yaw;
        found = true;
        for (const auto& l : lms) {
          double u = 0, v = 0;
          if (!project_point(p.camera, t, l, u, v) || u < 5 || u > 635 || v < 5 || v > 475) found = false;
        }
        for (std::size_t k = 0; k < r; ++k) {  // keep robots apart
          const double dx = t[0] - truth.pose[k][0], dy = t[1] - truth.pose[k][1];
          if (dx * dx + dy * dy < 0.5 * 0.5) found = false;
        }
      }
      if (!found) return false;
      truth.pose[r] = t;
      PoseBox prior;
      prior[pose::kX] = Interval(-4.0, 4.0);
      prior[pose::kY] = Interval(0.0, 8.0);
      if (q % 2 == 1) std::swap(prior[pose::kX], prior[pose::kY]);
      if (q == 1) prior[pose::kX] = Interval(-8.0, 0.0);
      if (q == 2) prior[pose::kY] = Interval(-8.0, 0.0);
      prior[pose::kZ] = meas(mode, t[2], kZErr);
      prior[pose::kRoll] = meas(mode, t[3], kAttErr);
      prior[pose::kPitch] = meas(mode, t[4], kAttErr);
      prior[pose::kYaw] = shift_turns(meas(mode, t[5], yaw_err), yaw_prior_turns);
      if (!yaw_prior.is_empty()) prior[pose::kYaw] = yaw_prior;
      const std::optional<std::size_t> ri = p.add_robot(static_cast<std::int32_t>(r + 1), prior);
      RobotInput& ro = p.robots[*ri];
      std::size_t n_obs = 3;
      if (sc == Scenario::TwoOneLandmark && r == 1) n_obs = 1;
      if (sc == Scenario::ThreeOneBlind && r == 2) n_obs = 0;
      const std::size_t first = n_obs == 1 ? static_cast<std::size_t>(uni(0.0, 2.999)) : 0;
      for (std::size_t o = 0; o < n_obs; ++o) {
        const std::size_t li = first + o;
        double u = 0, v = 0;
        (void)project_point(p.camera, t, lms[li], u, v);
        (void)ro.add_image_point(static_cast<std::int32_t>(10 + li), meas(mode, u, kPixErr, true),
                                 meas(mode, v, kPixErr, true));
      }
      const double d = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
      ro.set_range_to_base(meas(mode, d, kRangeErr, true));
    }
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = a + 1; b < n; ++b) {
        const auto& A = truth.pose[a];
        const auto& B = truth.pose[b];
        const double d =
            std::sqrt((A[0] - B[0]) * (A[0] - B[0]) + (A[1] - B[1]) * (A[1] - B[1]) + (A[2] - B[2]) * (A[2] - B[2]));
        (void)p.add_inter_range(static_cast<std::int32_t>(a + 1), static_cast<std::int32_t>(b + 1),
                                meas(mode, d, kRangeErr, true));
      }
    if (mode == ErrorMode::Gross && p.robots[0].image_points.size() == 3) {
      // Robot 1 sees the left and right landmarks swapped: from anywhere in front of the
      // wall that order is fixed, so no pose is consistent (a base range 1 m off alone
      // can be: it sometimes matches another pose exactly).
      RobotInput& ro = p.robots[0];
      std::swap(ro.image_points[0].u_px, ro.image_points[2].u_px);
      ro.range_to_base_m = ro.range_to_base_m + Interval(1.0);
    }
    if (mode == ErrorMode::GrossShift && p.robots[0].image_points.size() > 0) {
      // Robot 1: base range 1 m long and one image point 40 px off.
      RobotInput& ro = p.robots[0];
      ro.range_to_base_m = ro.range_to_base_m + Interval(1.0);
      ro.image_points[0].u_px = ro.image_points[0].u_px + Interval(40.0);
    }
    p.solver.epsilon_m = epsilon;
    p.solver.epsilon_yaw_rad = epsilon;
    return true;
  }

 private:
  /// (x, y) turned by q quarter turns about z, exactly.
  static void turn(int q, double& x, double& y) {
    for (int i = 0; i < q; ++i) {
      const double x0 = x;
      x = -y;
      y = x0;
    }
  }
  std::mt19937_64 rng_;
};

}  // namespace boundloc::test
