// SPDX-License-Identifier: Apache-2.0
#include "boundloc/pipeline/image_rate.hpp"

#include <cmath>

#include "boundloc/interval.hpp"
#include "boundloc/interval_elem.hpp"

namespace boundloc::pipeline {
namespace {

constexpr int kMaxIterations = 64;
/// Relative inflation of each step, so that the fixpoint is passed and the check succeeds.
constexpr double kInflation = 1.0 / 1024.0;
/// Larger normalised coordinates (about 89.1 degrees off axis) end the box iteration.
constexpr double kMaxNormalised = 64.0;

bool finite_nonneg(double d) noexcept { return std::isfinite(d) && d >= 0.0; }

/// The cone of the file comment: |x|, |y| <= r and Z >= z over the age (r = inf, z = 0 if none).
struct Cone {
  double r = kInf;
  double z = 0.0;
};

Cone cone_bound(const ImageRateInput& in) noexcept {
  const Interval V(in.speed_mps), A(in.max_age_s);
  const Interval rho = Interval(in.min_depth_m) - V * A;  // distance bound rho'
  if (!(rho.lb() > 0.0)) return {};
  const Interval theta = atan(sqrt(sqr(Interval(in.x_max)) + sqr(Interval(in.y_max)))) +
                         Interval(in.angular_rate_rps) * A + V * A / Interval(rho.lb());
  if (!(theta.ub() < kHalfPi.lb())) return {};
  const Interval t(theta.ub());
  const double r = tan(t).ub(), z = (Interval(rho.lb()) * cos(t)).lb();
  if (!(std::isfinite(r) && z > 0.0)) return {};
  return {r, z};
}

/// Bx, By of the file comment on the box |x| <= X, |y| <= Y intersected with the cone,
/// and the depth bound there; false if no positive depth bound.
bool rates_on(const ImageRateInput& in, const Cone& cone, double X, double Y, double& bx, double& by, double& xe,
              double& ye, double& z_low) noexcept {
  xe = std::fmin(X, cone.r);
  ye = std::fmin(Y, cone.r);
  const Interval Xi(xe), Yi(ye), W(in.angular_rate_rps), V(in.speed_mps), A(in.max_age_s), one(1.0);
  const Interval x2 = sqr(Xi), y2 = sqr(Yi), xy2 = x2 * y2;
  const Interval shrink = one - W * sqrt(x2 + y2) * A;
  const double z_box = shrink.lb() > 0.0 ? (Interval(in.min_depth_m) * Interval(shrink.lb()) - V * A).lb() : 0.0;
  z_low = std::fmax(z_box, cone.z);
  if (!(z_low > 0.0)) return false;
  const Interval Z(z_low);
  bx = (W * sqrt(xy2 + sqr(one + x2) + y2) + V * sqrt(one + x2) / Z).ub();
  by = (W * sqrt(xy2 + sqr(one + y2) + x2) + V * sqrt(one + y2) / Z).ub();
  return std::isfinite(bx) && std::isfinite(by);
}

std::optional<ImageRateBound> bound_of(const ImageRateInput& in, double bx, double by, double xe, double ye,
                                       double z_low) noexcept {
  const double rate = std::fmax(rnd::mul_up(in.fx_px, bx), rnd::mul_up(in.fy_px, by));
  if (!std::isfinite(rate)) return std::nullopt;
  return ImageRateBound{rate, xe, ye, z_low};
}

}  // namespace

std::optional<ImageRateBound> image_rate_bound(const ImageRateInput& in) noexcept {
  if (!(std::isfinite(in.fx_px) && in.fx_px > 0.0 && std::isfinite(in.fy_px) && in.fy_px > 0.0)) return std::nullopt;
  if (!(finite_nonneg(in.x_max) && finite_nonneg(in.y_max) && finite_nonneg(in.angular_rate_rps) &&
        finite_nonneg(in.speed_mps) && finite_nonneg(in.max_age_s)))
    return std::nullopt;
  if (!(std::isfinite(in.min_depth_m) && in.min_depth_m > 0.0)) return std::nullopt;
  if (in.x_max > kMaxNormalised || in.y_max > kMaxNormalised) return std::nullopt;
  const Cone cone = cone_bound(in);
  double X = in.x_max, Y = in.y_max;
  double bx = 0, by = 0, xe = 0, ye = 0, z_low = 0;
  for (int it = 0; it < kMaxIterations; ++it) {
    if (!rates_on(in, cone, X, Y, bx, by, xe, ye, z_low)) break;
    const double xn = rnd::add_up(in.x_max, rnd::mul_up(bx, in.max_age_s));
    const double yn = rnd::add_up(in.y_max, rnd::mul_up(by, in.max_age_s));
    if (xn <= X && yn <= Y) return bound_of(in, bx, by, xe, ye, z_low);  // the box is invariant over the age
    // The map is increasing: grow towards its least fixpoint, a little beyond it.
    X = std::fmax(X, rnd::add_up(xn, rnd::mul_up(rnd::sub_up(xn, in.x_max), kInflation)));
    Y = std::fmax(Y, rnd::add_up(yn, rnd::mul_up(rnd::sub_up(yn, in.y_max), kInflation)));
    if (!(X <= kMaxNormalised && Y <= kMaxNormalised)) break;
  }
  // No invariant box: the cone alone holds over the age, if it exists.
  if (!(cone.r < kInf) || !rates_on(in, cone, kInf, kInf, bx, by, xe, ye, z_low)) return std::nullopt;
  return bound_of(in, bx, by, xe, ye, z_low);
}

}  // namespace boundloc::pipeline
