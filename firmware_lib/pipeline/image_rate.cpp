// SPDX-License-Identifier: Apache-2.0
#include "boundloc/pipeline/image_rate.hpp"

#include <cmath>

#include "boundloc/interval.hpp"

namespace boundloc::pipeline {
namespace {

constexpr int kMaxIterations = 64;
/// Relative inflation of each step, so that the fixpoint is passed and the check succeeds.
constexpr double kInflation = 1.0 / 1024.0;
/// Larger normalised coordinates (about 89.4 degrees off axis) are refused.
constexpr double kMaxNormalised = 64.0;

bool finite_nonneg(double d) noexcept { return std::isfinite(d) && d >= 0.0; }

/// Bx, By and Z' of the file comment on the box |x| <= X, |y| <= Y; false if Z' <= 0.
bool rates_on_box(const ImageRateInput& in, double X, double Y, double& bx, double& by, double& z_low) noexcept {
  const Interval Xi(X), Yi(Y), W(in.angular_rate_rps), V(in.speed_mps), A(in.max_age_s), one(1.0);
  const Interval x2 = sqr(Xi), y2 = sqr(Yi), xy2 = x2 * y2;
  const Interval shrink = one - W * sqrt(x2 + y2) * A;
  const Interval z = Interval(in.min_depth_m) * Interval(shrink.lb()) - V * A;
  if (!(shrink.lb() > 0.0) || !(z.lb() > 0.0)) return false;
  const Interval Z(z.lb());
  bx = (W * sqrt(xy2 + sqr(one + x2) + y2) + V * sqrt(one + x2) / Z).ub();
  by = (W * sqrt(xy2 + sqr(one + y2) + x2) + V * sqrt(one + y2) / Z).ub();
  z_low = z.lb();
  return std::isfinite(bx) && std::isfinite(by);
}

}  // namespace

std::optional<ImageRateBound> image_rate_bound(const ImageRateInput& in) noexcept {
  if (!(std::isfinite(in.fx_px) && in.fx_px > 0.0 && std::isfinite(in.fy_px) && in.fy_px > 0.0)) return std::nullopt;
  if (!(finite_nonneg(in.x_max) && finite_nonneg(in.y_max) && finite_nonneg(in.angular_rate_rps) &&
        finite_nonneg(in.speed_mps) && finite_nonneg(in.max_age_s)))
    return std::nullopt;
  if (!(std::isfinite(in.min_depth_m) && in.min_depth_m > 0.0)) return std::nullopt;
  if (in.x_max > kMaxNormalised || in.y_max > kMaxNormalised) return std::nullopt;
  double X = in.x_max, Y = in.y_max;
  for (int it = 0; it < kMaxIterations; ++it) {
    double bx = 0, by = 0, z_low = 0;
    if (!rates_on_box(in, X, Y, bx, by, z_low)) return std::nullopt;
    const double xn = rnd::add_up(in.x_max, rnd::mul_up(bx, in.max_age_s));
    const double yn = rnd::add_up(in.y_max, rnd::mul_up(by, in.max_age_s));
    if (xn <= X && yn <= Y) {  // the box is invariant over the age
      const double rate = std::fmax(rnd::mul_up(in.fx_px, bx), rnd::mul_up(in.fy_px, by));
      if (!std::isfinite(rate)) return std::nullopt;
      return ImageRateBound{rate, X, Y, z_low};
    }
    // The map is increasing: grow towards its least fixpoint, a little beyond it.
    X = std::fmax(X, rnd::add_up(xn, rnd::mul_up(rnd::sub_up(xn, in.x_max), kInflation)));
    Y = std::fmax(Y, rnd::add_up(yn, rnd::mul_up(rnd::sub_up(yn, in.y_max), kInflation)));
    if (!(X <= kMaxNormalised && Y <= kMaxNormalised)) return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace boundloc::pipeline
