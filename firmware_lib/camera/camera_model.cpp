// SPDX-License-Identifier: Apache-2.0
#include "boundloc/camera/camera_model.hpp"

#include <cmath>

namespace boundloc::camera {
namespace {

constexpr int kInjectivityGrid = 48;
// Field-of-view proof: pieces per side of the square, bisection depth per piece,
// and growth steps of the square beyond the sampled guess.
constexpr int kFovPieces = 64;
constexpr int kFovDepth = 8;
constexpr int kFovGrowSteps = 12;
constexpr double kFovFirstGrowth = 1.0 / 4096.0;
constexpr int kMaxGrowSteps = 12;
constexpr int kTightenSteps = 2;
constexpr int kMaxNewtonSteps = 30;
constexpr double kDomainMargin = 1.1;

struct I2 {
  Interval x, y;
};
struct J2 {
  Interval a, b, c, d;  // [[a, b], [c, d]]
};

// D over an interval box, in outward-rounded arithmetic.
I2 distort_i(const std::array<double, 5>& k, const Interval& x, const Interval& y) noexcept {
  const Interval k1(k[0]), k2(k[1]), p1(k[2]), p2(k[3]), k3(k[4]);
  const Interval r2 = sqr(x) + sqr(y);
  const Interval L = Interval(1.0) + r2 * (k1 + r2 * (k2 + r2 * k3));
  const Interval xy = x * y;
  return {x * L + Interval(2.0) * p1 * xy + p2 * (r2 + Interval(2.0) * sqr(x)),
          y * L + p1 * (r2 + Interval(2.0) * sqr(y)) + Interval(2.0) * p2 * xy};
}

// Jacobian of D over an interval box.
J2 jacobian_i(const std::array<double, 5>& k, const Interval& x, const Interval& y) noexcept {
  const Interval k1(k[0]), k2(k[1]), p1(k[2]), p2(k[3]), k3(k[4]);
  const Interval two(2.0);
  const Interval r2 = sqr(x) + sqr(y);
  const Interval L = Interval(1.0) + r2 * (k1 + r2 * (k2 + r2 * k3));
  const Interval Lp = k1 + r2 * (two * k2 + Interval(3.0) * k3 * r2);  // dL/d(r2)
  const Interval xy2 = two * x * y * Lp + two * p1 * x + two * p2 * y;
  return {L + two * sqr(x) * Lp + two * p1 * y + Interval(6.0) * p2 * x, xy2, xy2,
          L + two * sqr(y) * Lp + Interval(6.0) * p1 * y + two * p2 * x};
}

// D over a box: the natural extension intersected with the mean-value form
// D(m) + J(X) (X - m) (per component, the mean-value theorem on the segment).
I2 distort_enclose(const std::array<double, 5>& k, const Interval& x, const Interval& y) noexcept {
  I2 nat = distort_i(k, x, y);
  const Interval mx(x.mid()), my(y.mid());
  const I2 dm = distort_i(k, mx, my);
  const J2 J = jacobian_i(k, x, y);
  const Interval ex = x - mx, ey = y - my;
  const Interval mvx = dm.x + J.a * ex + J.b * ey, mvy = dm.y + J.c * ex + J.d * ey;
  // Both contain the range; an empty meet could only come from a NaN: keep the natural form then.
  if (nat.x.intersects(mvx)) nat.x.narrow(mvx);
  if (nat.y.intersects(mvy)) nat.y.narrow(mvy);
  return nat;
}

void distort_d(const std::array<double, 5>& k, double x, double y, double& xd, double& yd) noexcept {
  const double r2 = x * x + y * y;
  const double L = 1.0 + r2 * (k[0] + r2 * (k[1] + r2 * k[4]));
  xd = x * L + 2.0 * k[2] * x * y + k[3] * (r2 + 2.0 * x * x);
  yd = y * L + k[2] * (r2 + 2.0 * y * y) + 2.0 * k[3] * x * y;
}

void jacobian_d(const std::array<double, 5>& k, double x, double y, double J[4]) noexcept {
  const double r2 = x * x + y * y;
  const double L = 1.0 + r2 * (k[0] + r2 * (k[1] + r2 * k[4]));
  const double Lp = k[0] + r2 * (2.0 * k[1] + 3.0 * k[4] * r2);
  const double off = 2.0 * x * y * Lp + 2.0 * k[2] * x + 2.0 * k[3] * y;
  J[0] = L + 2.0 * x * x * Lp + 2.0 * k[2] * y + 6.0 * k[3] * x;
  J[1] = off;
  J[2] = off;
  J[3] = L + 2.0 * y * y * Lp + 6.0 * k[2] * y + 2.0 * k[3] * x;
}

bool finite_nonempty(const Interval& a) noexcept { return !a.is_empty() && !a.is_unbounded(); }

bool strictly_inside(const Interval& a, const Interval& b) noexcept { return a.lb() > b.lb() && a.ub() < b.ub(); }

}  // namespace

std::string_view camera_error_text(CameraError e) noexcept {
  switch (e) {
    case CameraError::Ok: return "ok";
    case CameraError::BadIntrinsics: return "camera matrix must have finite fx, fy > 0 and finite cx, cy";
    case CameraError::BadDistortion: return "distortion coefficients must be finite and invertible over the image";
    case CameraError::BadSize: return "image width and height must be positive";
    case CameraError::NotInjective: return "lens distortion folds over within the field of view (not injective)";
  }
  return "?";
}

void CameraModel::distort_normalized(double x, double y, double& xd, double& yd) const noexcept {
  distort_d(dist, x, y, xd, yd);
}

bool CameraModel::project_distorted(const std::array<double, 3>& X_c, double& u_px, double& v_px) const noexcept {
  if (!(X_c[2] > 0.0)) return false;
  double xd = 0, yd = 0;
  distort_d(dist, X_c[0] / X_c[2], X_c[1] / X_c[2], xd, yd);
  u_px = fx * xd + cx;
  v_px = fy * yd + cy;
  return std::isfinite(u_px) && std::isfinite(v_px);
}

bool CameraModel::undistort_normalized(double u_px, double v_px, double& x, double& y) const noexcept {
  const double xd = (u_px - cx) / fx;
  const double yd = (v_px - cy) / fy;
  if (!(std::isfinite(xd) && std::isfinite(yd))) return false;
  x = xd;
  y = yd;
  for (int it = 0; it < kMaxNewtonSteps; ++it) {
    double fxd = 0, fyd = 0, J[4];
    distort_d(dist, x, y, fxd, fyd);
    jacobian_d(dist, x, y, J);
    const double ex = fxd - xd, ey = fyd - yd;
    if (std::fabs(ex) + std::fabs(ey) < 1e-15) return true;
    const double det = J[0] * J[3] - J[1] * J[2];
    if (!(std::fabs(det) > 1e-12)) return false;
    x -= (J[3] * ex - J[1] * ey) / det;
    y -= (-J[2] * ex + J[0] * ey) / det;
    if (!(std::isfinite(x) && std::isfinite(y))) return false;
  }
  double fxd = 0, fyd = 0;
  distort_d(dist, x, y, fxd, fyd);
  return std::fabs(fxd - xd) + std::fabs(fyd - yd) < 1e-12;
}

namespace {

// True when the pixel image of D over the normalised box x * y is proved to
// miss the closed rectangle [u0, u1] x [v0, v1].
bool image_misses(const CameraModel& c, const Interval& x, const Interval& y, double u0, double u1, double v0,
                  double v1) noexcept {
  const I2 d = distort_enclose(c.dist, x, y);
  const Interval u = Interval(c.fx) * d.x + Interval(c.cx), v = Interval(c.fy) * d.y + Interval(c.cy);
  return u.lb() > u1 || u.ub() < u0 || v.lb() > v1 || v.ub() < v0;
}

// True when D maps the whole boundary of the square [-t, t]^2 outside the
// pixel rectangle: each side is cut into kFovPieces pieces, each piece bisected
// (depth first, at most kFovDepth levels) until its interval image misses it.
// Consecutive pieces share their end points, so the pieces cover every side.
bool boundary_misses(const CameraModel& c, double t, double u0, double u1, double v0, double v1) noexcept {
  struct Seg {
    double lo, hi;
    int depth;
  };
  for (int side = 0; side < 4; ++side) {
    const double fixed = side % 2 == 0 ? t : -t;
    for (int i = 0; i < kFovPieces; ++i) {
      const double lo = i == 0 ? -t : -t + (2.0 * t) * i / kFovPieces;
      const double hi = i + 1 == kFovPieces ? t : -t + (2.0 * t) * (i + 1) / kFovPieces;
      std::array<Seg, kFovDepth + 2> stack{};
      std::size_t n = 0;
      stack[n++] = {lo, hi, 0};
      while (n > 0) {  // at most 2^(kFovDepth + 1) evaluations per piece
        const Seg s = stack[--n];
        const Interval run(s.lo, s.hi), pt(fixed);
        if (side < 2 ? image_misses(c, pt, run, u0, u1, v0, v1) : image_misses(c, run, pt, u0, u1, v0, v1)) continue;
        if (s.depth == kFovDepth) return false;
        const double m = 0.5 * s.lo + 0.5 * s.hi;
        stack[n++] = {s.lo, m, s.depth + 1};
        stack[n++] = {m, s.hi, s.depth + 1};
      }
    }
  }
  return true;
}

}  // namespace

CameraError CameraModel::check_injective() noexcept {
  domain_half_width = 0.0;
  fov_half_width = 0.0;
  if (!(std::isfinite(fx) && std::isfinite(fy) && fx > 0.0 && fy > 0.0 && std::isfinite(cx) && std::isfinite(cy)))
    return CameraError::BadIntrinsics;
  for (double k : dist)
    if (!std::isfinite(k)) return CameraError::BadDistortion;
  if (width == 0 || height == 0 || width > 100000 || height > 100000) return CameraError::BadSize;
  // The image rectangle R (pixel edges at -0.5 and size - 0.5).
  const double u0 = -0.5, u1 = static_cast<double>(width) - 0.5;
  const double v0 = -0.5, v1 = static_cast<double>(height) - 0.5;
  if (is_pinhole()) {  // x = (u - cx) / fx exactly: the extreme is at a corner of R
    const Interval Fx(fx), Fy(fy), Cx(cx), Cy(cy);
    const double t = std::max(std::max(((Interval(u0) - Cx) / Fx).mag(), ((Interval(u1) - Cx) / Fx).mag()),
                              std::max(((Interval(v0) - Cy) / Fy).mag(), ((Interval(v1) - Cy) / Fy).mag()));
    fov_half_width = t;
    domain_half_width = rnd::mul_up(t, kDomainMargin);
    return CameraError::Ok;
  }
  // A guess: the numerically undistorted border, 65 points per side (not a bound).
  constexpr int kSteps = 64;
  double h = 0.0;
  for (int i = 0; i <= kSteps; ++i) {
    const double s = static_cast<double>(i) / kSteps;
    const double pts[4][2] = {
        {u0 + s * (u1 - u0), v0}, {u0 + s * (u1 - u0), v1}, {u0, v0 + s * (v1 - v0)}, {u1, v0 + s * (v1 - v0)}};
    for (const auto& p : pts) {
      double x = 0, y = 0;
      if (!undistort_normalized(p[0], p[1], x, y)) return CameraError::BadDistortion;
      h = std::max(h, std::max(std::fabs(x), std::fabs(y)));
    }
  }
  // An anchor: a point whose image is proved inside R.
  double ax = 0, ay = 0;
  if (!undistort_normalized(0.5 * (u0 + u1), 0.5 * (v0 + v1), ax, ay)) return CameraError::BadDistortion;
  {
    const I2 d = distort_i(dist, Interval(ax), Interval(ay));
    const Interval u = Interval(fx) * d.x + Interval(cx), v = Interval(fy) * d.y + Interval(cy);
    if (!(u.lb() > u0 && u.ub() < u1 && v.lb() > v0 && v.ub() < v1)) return CameraError::BadDistortion;
  }
  // The proof (see the file comment): D injective on S = [-m t, m t]^2 (m = kDomainMargin),
  // D(boundary of T = [-t, t]^2) outside R, and the anchor in T; then every
  // x in S with D(x) in R lies in T.
  double t = 0.0;
  double growth = kFovFirstGrowth;
  for (int k = 0; k < kFovGrowSteps && t == 0.0; ++k, growth *= 2.0) {
    const double c = rnd::mul_up(h, 1.0 + growth);
    if (std::fabs(ax) < c && std::fabs(ay) < c && boundary_misses(*this, c, u0, u1, v0, v1)) t = c;
  }
  if (t == 0.0) return CameraError::BadDistortion;
  const double hd = rnd::mul_up(t, kDomainMargin);
  // D is injective on the convex square when J + J^T is positive definite on it.
  const double step = 2.0 * hd / kInjectivityGrid;
  for (int i = 0; i < kInjectivityGrid; ++i) {
    const Interval X(-hd + i * step, i + 1 == kInjectivityGrid ? hd : -hd + (i + 1) * step);
    for (int j = 0; j < kInjectivityGrid; ++j) {
      const Interval Y(-hd + j * step, j + 1 == kInjectivityGrid ? hd : -hd + (j + 1) * step);
      const J2 J = jacobian_i(dist, X, Y);
      const Interval s = (J.b + J.c) * Interval(0.5);
      if (!(J.a.lb() > 0.0) || !((J.a * J.d - sqr(s)).lb() > 0.0)) return CameraError::NotInjective;
    }
  }
  fov_half_width = t;
  domain_half_width = hd;
  return CameraError::Ok;
}

bool CameraModel::distort_box(const Interval& x, const Interval& y, Interval& u_px, Interval& v_px) const noexcept {
  if (!finite_nonempty(x) || !finite_nonempty(y)) return false;
  const I2 d = distort_enclose(dist, x, y);
  u_px = Interval(fx) * d.x + Interval(cx);
  v_px = Interval(fy) * d.y + Interval(cy);
  return finite_nonempty(u_px) && finite_nonempty(v_px);
}

bool CameraModel::undistort_box(const Interval& u_px, const Interval& v_px, Interval& und_u_px,
                                Interval& und_v_px) const noexcept {
  if (!(domain_half_width > 0.0) || !finite_nonempty(u_px) || !finite_nonempty(v_px)) return false;
  const Interval Fx(fx), Fy(fy), Cx(cx), Cy(cy);
  if (is_pinhole()) {  // the identity, kept inside the domain like the distorted case
    const Interval x = (u_px - Cx) / Fx, y = (v_px - Cy) / Fy, H(-domain_half_width, domain_half_width);
    if (!(x.is_subset(H) && y.is_subset(H))) return false;
    und_u_px = u_px;
    und_v_px = v_px;
    return true;
  }
  const Interval Yx = (u_px - Cx) / Fx;
  const Interval Yy = (v_px - Cy) / Fy;
  double x0 = 0, y0 = 0;
  if (!undistort_normalized(u_px.mid(), v_px.mid(), x0, y0)) return false;
  double J0[4];
  jacobian_d(dist, x0, y0, J0);
  const double det = J0[0] * J0[3] - J0[1] * J0[2];
  if (!(std::fabs(det) > 1e-12)) return false;
  // M ~ J(x~)^-1; any M gives a valid enclosure, a good one a tight one.
  const double m[4] = {J0[3] / det, -J0[1] / det, -J0[2] / det, J0[0] / det};
  const Interval Ma(m[0]), Mb(m[1]), Mc(m[2]), Md(m[3]);
  const Interval X0(x0), Y0(y0);
  const I2 D0 = distort_i(dist, X0, Y0);
  const Interval rx = D0.x - Yx, ry = D0.y - Yy;
  // Constant part: x~ - M (D(x~) - Y).
  const Interval cxI = X0 - (Ma * rx + Mb * ry);
  const Interval cyI = Y0 - (Mc * rx + Md * ry);
  auto krawczyk = [&](const Interval& X, const Interval& Y, Interval& Kx, Interval& Ky) {
    const J2 J = jacobian_i(dist, X, Y);
    // I - M J(X)
    const Interval a = Interval(1.0) - (Ma * J.a + Mb * J.c);
    const Interval b = -(Ma * J.b + Mb * J.d);
    const Interval c = -(Mc * J.a + Md * J.c);
    const Interval d = Interval(1.0) - (Mc * J.b + Md * J.d);
    const Interval ex = X - X0, ey = Y - Y0;
    Kx = cxI + a * ex + b * ey;
    Ky = cyI + c * ex + d * ey;
  };
  double rhox = 1.5 * (std::fabs(m[0]) * 0.5 * Yx.diam() + std::fabs(m[1]) * 0.5 * Yy.diam()) + 1e-12;
  double rhoy = 1.5 * (std::fabs(m[2]) * 0.5 * Yx.diam() + std::fabs(m[3]) * 0.5 * Yy.diam()) + 1e-12;
  Interval X, Y, Kx, Ky;
  bool ok = false;
  for (int it = 0; it < kMaxGrowSteps && !ok; ++it) {
    X = Interval(x0 - rhox, x0 + rhox);
    Y = Interval(y0 - rhoy, y0 + rhoy);
    krawczyk(X, Y, Kx, Ky);
    if (!finite_nonempty(Kx) || !finite_nonempty(Ky)) return false;
    if (strictly_inside(Kx, X) && strictly_inside(Ky, Y)) {
      ok = true;
    } else {
      rhox = 2.0 * std::max(rhox, std::max(std::fabs(Kx.lb() - x0), std::fabs(Kx.ub() - x0)));
      rhoy = 2.0 * std::max(rhoy, std::max(std::fabs(Ky.lb() - y0), std::fabs(Ky.ub() - y0)));
    }
  }
  if (!ok) return false;
  // Every solution in X lies in K(X) subset X: iterate on the smaller box.
  for (int it = 0; it < kTightenSteps; ++it) {
    X = Kx;
    Y = Ky;
    krawczyk(X, Y, Kx, Ky);
    Kx = intersect(Kx, X);
    Ky = intersect(Ky, Y);
    if (Kx.is_empty() || Ky.is_empty()) return false;  // cannot happen when K(X) subset int X held
  }
  const double h = domain_half_width;
  if (!(Kx.lb() >= -h && Kx.ub() <= h && Ky.lb() >= -h && Ky.ub() <= h)) return false;
  und_u_px = Fx * Kx + Cx;
  und_v_px = Fy * Ky + Cy;
  return true;
}

}  // namespace boundloc::camera
