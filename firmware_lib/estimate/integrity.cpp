// SPDX-License-Identifier: Apache-2.0
#include "boundloc/integrity.hpp"

#include <algorithm>
#include <cmath>

namespace boundloc {
namespace {

constexpr double kPi = 3.141592653589793;     // below pi
constexpr double kPiUp = 3.1415926535897936;  // above pi
constexpr double kTwoPi = 6.283185307179586;  // below 2 pi
constexpr double kTwoPiErr = 2.5e-16;         // 2 pi - kTwoPi < this
constexpr double kInfD = std::numeric_limits<double>::infinity();

// Largest |v - e| over v in i, rounded up (i non-empty).
double reach(const Interval& i, double e) noexcept {
  return std::max(0.0, std::max(rnd::sub_up(i.ub(), e), rnd::sub_up(e, i.lb())));
}
double hypot_up(double a, double b) noexcept {
  const double s = rnd::add_up(rnd::mul_up(a, a), rnd::mul_up(b, b));
  return s > 0.0 ? rnd::sqrt_up(s) : 0.0;
}
// Largest angular distance from e to an angle of the arc y, in [0, pi], rounded up.
double yaw_reach(const Interval& y, double e) noexcept {
  if (!(y.diam() < kTwoPi)) return kPiUp;
  double lo = rnd::sub_down(y.lb(), e), hi = rnd::sub_up(y.ub(), e);
  // Shift the differences by k 2 pi towards 0; the shift's error widens them.
  const double k = std::nearbyint((lo + hi) / 2.0 / kTwoPi);
  if (k != 0.0) {
    const double err = std::fabs(k) * kTwoPiErr + 1e-15;
    lo = rnd::sub_down(rnd::sub_down(lo, k * kTwoPi), err);
    hi = rnd::add_up(rnd::sub_up(hi, k * kTwoPi), err);
  }
  if (!(lo > -kPi) || !(hi < kPi)) return kPiUp;  // an angle opposite the estimate may be in the arc
  return std::min(kPiUp, std::max(0.0, std::max(-lo, hi)));
}
bool finite_box(const PoseBox& b) noexcept {
  for (std::size_t k = 0; k < 6; ++k)
    if (b[k].is_empty() || !std::isfinite(b[k].lb()) || !std::isfinite(b[k].ub())) return false;
  return true;
}

}  // namespace

Integrity integrity_of(const RobotResult& r, const Pose& est, const AlertLimits& limits, bool has_domain) noexcept {
  Integrity out;
  bool est_ok = true;
  for (double v : est) est_ok = est_ok && std::isfinite(v);
  if (!has_domain || !est_ok || !finite_box(r.hull)) {
    out.radius.fill(kInfD);
    return out;
  }
  const PoseBox& h = r.hull;
  double rx = 0.0, ry = 0.0, hpl = 0.0;
  std::size_t used = 0;
  for (std::size_t i = 0; i < r.boxes.size(); ++i) {
    // The truth lies in the hull and in one box: use their intersection.
    const Interval bx = intersect(r.boxes[i][0], h[pose::kX]), by = intersect(r.boxes[i][1], h[pose::kY]);
    if (bx.is_empty() || by.is_empty()) continue;
    const double dx = reach(bx, est[pose::kX]), dy = reach(by, est[pose::kY]);
    rx = std::max(rx, dx);
    ry = std::max(ry, dy);
    hpl = std::max(hpl, hypot_up(dx, dy));
    ++used;
  }
  if (used == 0) {  // no subpaving given: the hull's corners
    rx = reach(h[pose::kX], est[pose::kX]);
    ry = reach(h[pose::kY], est[pose::kY]);
    hpl = hypot_up(rx, ry);
  }
  out.empty = false;
  out.hpl_m = hpl;
  out.vpl_m = reach(h[pose::kZ], est[pose::kZ]);
  out.yaw_bound_rad = yaw_reach(h[pose::kYaw], est[pose::kYaw]);
  out.radius = {rx,
                ry,
                out.vpl_m,
                reach(h[pose::kRoll], est[pose::kRoll]),
                reach(h[pose::kPitch], est[pose::kPitch]),
                out.yaw_bound_rad};
  out.flag = out.hpl_m > limits.horizontal_m || out.vpl_m > limits.vertical_m || out.yaw_bound_rad > limits.yaw_rad;
  if (out.flag) return out;
  double worst = 0.0;
  auto ratio = [&](double pl, double lim) noexcept {
    if (std::isfinite(lim) && lim > 0.0) worst = std::max(worst, pl / lim);
    else if (lim == 0.0 && pl > 0.0) worst = 1.0;
  };
  ratio(out.hpl_m, limits.horizontal_m);
  ratio(out.vpl_m, limits.vertical_m);
  ratio(out.yaw_bound_rad, limits.yaw_rad);
  const double q = 1.0 + std::floor(99.0 * (1.0 - std::min(1.0, worst)));
  out.quality = static_cast<std::int8_t>(std::clamp(q, 1.0, 100.0));
  return out;
}

std::array<double, 6> containing_variances(const Integrity& i) noexcept {
  std::array<double, 6> v{};
  for (std::size_t k = 0; k < 6; ++k) {
    const double r = i.radius[k];
    v[k] = std::isfinite(r) ? rnd::div_up(rnd::mul_up(r, r), 3.0) : kInfD;
  }
  return v;
}

}  // namespace boundloc
