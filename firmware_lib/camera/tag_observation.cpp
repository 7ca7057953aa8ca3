// SPDX-License-Identifier: Apache-2.0
#include "boundloc/camera/tag_observation.hpp"

#include <algorithm>
#include <cmath>

#include "boundloc/assert.hpp"

namespace boundloc::camera {
namespace {

struct P2 {
  double x, y;
};
constexpr std::size_t kMaxPoly = 24;
// Corners sharper than acos(0.96) ~ 16 degrees (or flatter than 164) are refused.
constexpr double kMaxAbsCosCorner = 0.96;
// Absolute slack, in pixels, for the rounding of the polygon clipping below
// (coordinates below 1e5 px, a few dozen operations of relative error 1e-16).
constexpr double kClipSlackPx = 1e-6;
// Pieces of an edge in the sagitta bound (each enclosed in interval arithmetic).
constexpr int kSagittaPieces = 16;  // a power of two: i / 16 is exact

double cross(P2 o, P2 a, P2 b) noexcept { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

// Convex hull (counter-clockwise, Andrew's monotone chain) of the 8 corners of two boxes.
std::size_t hull_of_boxes(const Interval& u0, const Interval& v0, const Interval& u1, const Interval& v1,
                          std::array<P2, kMaxPoly>& h) noexcept {
  std::array<P2, 8> p{P2{u0.lb(), v0.lb()}, P2{u0.ub(), v0.lb()}, P2{u0.ub(), v0.ub()}, P2{u0.lb(), v0.ub()},
                      P2{u1.lb(), v1.lb()}, P2{u1.ub(), v1.lb()}, P2{u1.ub(), v1.ub()}, P2{u1.lb(), v1.ub()}};
  // Insertion sort by (x, y): 8 points.
  for (std::size_t i = 1; i < p.size(); ++i)
    for (std::size_t j = i; j > 0 && (p[j].x < p[j - 1].x || (p[j].x == p[j - 1].x && p[j].y < p[j - 1].y)); --j) {
      const P2 t = p[j];
      p[j] = p[j - 1];
      p[j - 1] = t;
    }
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  const std::size_t lower = k + 1;
  for (std::size_t i = p.size() - 1; i-- > 0;) {
    while (k >= lower && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  return k - 1;  // the last point repeats the first
}

// Clips convex polygon a (n vertices) by convex CCW polygon b (m vertices); returns the vertex count.
std::size_t clip(std::array<P2, kMaxPoly>& a, std::size_t n, const std::array<P2, kMaxPoly>& b,
                 std::size_t m) noexcept {
  std::array<P2, kMaxPoly> tmp{};
  for (std::size_t e = 0; e < m && n > 0; ++e) {
    const P2 p = b[e], q = b[(e + 1) % m];
    std::size_t k = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const P2 s = a[i], t = a[(i + 1) % n];
      const double ds = cross(p, q, s), dt = cross(p, q, t);
      if (ds >= 0 && k < kMaxPoly) tmp[k++] = s;
      if (((ds >= 0) != (dt >= 0)) && k < kMaxPoly) {
        const double r = ds / (ds - dt);
        tmp[k++] = P2{s.x + r * (t.x - s.x), s.y + r * (t.y - s.y)};
      }
    }
    a = tmp;
    n = k;
  }
  return n;
}

// Polynomials in t of degree <= kPolyDegree with interval coefficients.
constexpr std::size_t kPolyDegree = 7;
using Poly = std::array<Interval, kPolyDegree + 1>;

Poly poly(const Interval& c0, const Interval& c1 = Interval(0.0)) noexcept {
  Poly p;
  p.fill(Interval(0.0));
  p[0] = c0;
  p[1] = c1;
  return p;
}
Poly add(const Poly& a, const Poly& b) noexcept {
  Poly r;
  for (std::size_t i = 0; i <= kPolyDegree; ++i) r[i] = a[i] + b[i];
  return r;
}
Poly scale(const Poly& a, const Interval& c) noexcept {
  Poly r;
  for (std::size_t i = 0; i <= kPolyDegree; ++i) r[i] = a[i] * c;
  return r;
}
// Product; the callers' degrees sum to at most kPolyDegree (asserted).
Poly mul(const Poly& a, const Poly& b) noexcept {
  Poly r = poly(Interval(0.0));
  for (std::size_t i = 0; i <= kPolyDegree; ++i)
    for (std::size_t j = 0; j <= kPolyDegree; ++j) {
      if (a[i] == Interval(0.0) || b[j] == Interval(0.0)) continue;  // above the degree
      BOUNDLOC_ASSERT(i + j <= kPolyDegree);
      r[i + j] += a[i] * b[j];
    }
  return r;
}
// Coefficients q of p(t0 + s) = sum q_k s^k, enclosing those of every t0 in `t0`
// (repeated synthetic division).
Poly taylor_shift(const Poly& p, const Interval& t0) noexcept {
  Poly q = p;
  for (std::size_t i = 0; i < kPolyDegree; ++i)
    for (std::size_t j = kPolyDegree; j-- > i;) q[j] += t0 * q[j + 1];
  return q;
}

// |cos| and |sin| of the image angle at corner k (between the edges to k+1 and
// to k-1), in interval arithmetic; false for a zero-length edge.
bool corner_angle(const TagCorners& det, std::size_t k, Interval& abs_cos, Interval& abs_sin) noexcept {
  const auto& p = det.corners_px[k];
  const auto& q = det.corners_px[(k + 1) % 4];
  const auto& r = det.corners_px[(k + 3) % 4];
  const Interval ax = Interval(q[0]) - Interval(p[0]), ay = Interval(q[1]) - Interval(p[1]);
  const Interval bx = Interval(r[0]) - Interval(p[0]), by = Interval(r[1]) - Interval(p[1]);
  const Interval nn = sqrt((sqr(ax) + sqr(ay)) * (sqr(bx) + sqr(by)));
  if (!(nn.lb() > 0.0) || nn.is_unbounded()) return false;
  abs_cos = abs(ax * bx + ay * by) / nn;
  abs_sin = abs(ax * by - ay * bx) / nn;
  abs_cos.narrow(Interval(0.0, 1.0));
  abs_sin.narrow(Interval(0.0, 1.0));
  return true;
}

}  // namespace

bool edge_sagitta_bound(const CameraModel& cam, const std::array<double, 2>& a, const std::array<double, 2>& b,
                        double& sagitta_px) noexcept {
  sagitta_px = 0.0;
  if (cam.is_pinhole()) return true;
  // Numerical undistorted end points: the bound is for the edge between them,
  // measured from the chord a-b, so their residual |D(x~a) - a| (about 1e-13 px)
  // is inside it (f(0) below encloses it).
  double pa[2], pb[2];
  if (!cam.undistort_normalized(a[0], a[1], pa[0], pa[1]) || !cam.undistort_normalized(b[0], b[1], pb[0], pb[1]))
    return false;
  const Interval x0(pa[0]), y0(pa[1]), ex = Interval(pb[0]) - x0, ey = Interval(pb[1]) - y0;
  const Interval a0(a[0]), a1(a[1]);
  const Interval cu = Interval(b[0]) - a0, cv = Interval(b[1]) - a1;
  const Interval len = sqrt(sqr(cu) + sqr(cv));
  if (!(len.lb() > 0.0)) return true;  // coincident corners: no edge (refused by the angle check)
  // Along x(t) = x~a + t (x~b - x~a), D is a polynomial of degree 7 in t, and so is
  // f(t) = cross(chord, D(x(t)) - a) in pixels^2; the sagitta is max |f| / len over [0, 1].
  const Interval k1(cam.dist[0]), k2(cam.dist[1]), p1(cam.dist[2]), p2(cam.dist[3]), k3(cam.dist[4]);
  const Interval two(2.0);
  const Poly X = poly(x0, ex), Y = poly(y0, ey);
  const Poly r2 = add(mul(X, X), mul(Y, Y));
  const Poly L = add(poly(Interval(1.0)), mul(r2, add(poly(k1), mul(r2, add(poly(k2), scale(r2, k3))))));
  const Poly xy = mul(X, Y);
  const Poly xd = add(add(mul(X, L), scale(xy, two * p1)), scale(add(r2, scale(mul(X, X), two)), p2));
  const Poly yd = add(add(mul(Y, L), scale(add(r2, scale(mul(Y, Y), two)), p1)), scale(xy, two * p2));
  Poly du = scale(xd, Interval(cam.fx)), dv = scale(yd, Interval(cam.fy));
  du[0] += Interval(cam.cx) - a0;
  dv[0] += Interval(cam.cy) - a1;
  const Poly f = add(scale(du, cv), scale(dv, -cu));
  // On each piece [tm - h, tm + h] of [0, 1]: the Taylor coefficients of f at tm
  // (exact shift, in interval arithmetic), summed over s in [-h, h].
  const Interval n(static_cast<double>(kSagittaPieces));
  double worst = 0.0;
  for (int i = 0; i < kSagittaPieces; ++i) {
    const Interval T = Interval(static_cast<double>(i), static_cast<double>(i + 1)) / n;
    const Interval tm(T.mid());
    const Interval S = T - tm;
    const Poly q = taylor_shift(f, tm);
    Interval range = q[kPolyDegree];
    for (std::size_t k = kPolyDegree; k-- > 0;) range = q[k] + S * range;
    if (range.is_empty() || range.is_unbounded()) return false;
    worst = std::max(worst, (Interval(range.mag()) / len).ub());
  }
  sagitta_px = worst;
  return std::isfinite(worst);
}

bool curvature_allowance(const TagCorners& det, const CameraModel& cam, std::array<double, 4>& allowance_px) noexcept {
  std::array<double, 4> sag{};
  for (std::size_t k = 0; k < 4; ++k)
    if (!edge_sagitta_bound(cam, det.corners_px[k], det.corners_px[(k + 1) % 4], sag[k])) return false;
  for (std::size_t k = 0; k < 4; ++k) {
    // Corner k joins edges k-1 (from corner k-1) and k (to corner k+1).
    const Interval s = Interval(sag[k]) + Interval(sag[(k + 3) % 4]);
    if (s.ub() == 0.0) {
      allowance_px[k] = 0.0;
      continue;
    }
    Interval abs_cos, abs_sin;
    if (!corner_angle(det, k, abs_cos, abs_sin)) return false;
    if (!(abs_sin.lb() > 0.2)) return false;  // a corner sharper than ~12 degrees: no allowance is trustworthy
    allowance_px[k] = (s / abs_sin).ub();
  }
  return true;
}

TagPointsStatus corner_half_widths(const TagCorners& det, double pixel_bound_px, const CameraModel& cam,
                                   std::array<double, 4>& half_width_px) noexcept {
  std::array<Interval, 4> angle_factor{};
  for (std::size_t k = 0; k < 4; ++k) {
    Interval abs_cos, abs_sin;
    if (!corner_angle(det, k, abs_cos, abs_sin)) return TagPointsStatus::BadGeometry;
    if (!(abs_cos.ub() < kMaxAbsCosCorner)) return TagPointsStatus::BadGeometry;
    angle_factor[k] = Interval(1.0) / sqrt(Interval(1.0) - abs_cos);
  }
  std::array<double, 4> curv{};
  if (!curvature_allowance(det, cam, curv)) return TagPointsStatus::UndistortFailed;
  for (std::size_t k = 0; k < 4; ++k)
    half_width_px[k] = (Interval(pixel_bound_px) * angle_factor[k] + Interval(curv[k])).ub();
  return TagPointsStatus::Ok;
}

bool diagonal_intersection(const std::array<Interval, 4>& u, const std::array<Interval, 4>& v, Interval& cu,
                           Interval& cv) noexcept {
  // p = p0 + t (p2 - p0), t = cross(p1 - p0, p3 - p1) / cross(p2 - p0, p3 - p1).
  const Interval ax = u[2] - u[0], ay = v[2] - v[0];
  const Interval bx = u[3] - u[1], by = v[3] - v[1];
  const Interval wx = u[1] - u[0], wy = v[1] - v[0];
  const Interval den = ax * by - ay * bx;
  if (den.contains(0.0) || den.is_empty()) return false;
  Interval t = (wx * by - wy * bx) / den;
  // The image of a square is convex: its diagonals cross inside both segments.
  if (!t.narrow(Interval(0.0, 1.0))) return false;
  cu = u[0] + t * ax;
  cv = v[0] + t * ay;
  // The same point seen from the other end of the diagonal, and the hull of the corners.
  Interval hu = u[0], hv = v[0];
  for (std::size_t i = 1; i < 4; ++i) {
    hu.unite(u[i]);
    hv.unite(v[i]);
  }
  const Interval cu2 = u[2] - (Interval(1.0) - t) * ax;
  const Interval cv2 = v[2] - (Interval(1.0) - t) * ay;
  if (!(cu.narrow(cu2) && cv.narrow(cv2) && cu.narrow(hu) && cv.narrow(hv))) return false;
  // Tighter: the centre lies on both diagonals, so in the intersection of the
  // convex hulls of (box 0, box 2) and of (box 1, box 3); take its bounding box.
  std::array<P2, kMaxPoly> a{}, b{};
  const std::size_t na = hull_of_boxes(u[0], v[0], u[2], v[2], a);
  const std::size_t nb = hull_of_boxes(u[1], v[1], u[3], v[3], b);
  if (na < 3 || nb < 3) return true;  // degenerate (point boxes): keep the interval result
  const std::size_t n = clip(a, na, b, nb);
  if (n == 0) return true;  // rounding at a touching corner: keep the interval result
  double lu = a[0].x, hu2 = a[0].x, lv = a[0].y, hv2 = a[0].y;
  for (std::size_t i = 1; i < n; ++i) {
    lu = std::min(lu, a[i].x);
    hu2 = std::max(hu2, a[i].x);
    lv = std::min(lv, a[i].y);
    hv2 = std::max(hv2, a[i].y);
  }
  Interval pu(lu - kClipSlackPx, hu2 + kClipSlackPx), pv(lv - kClipSlackPx, hv2 + kClipSlackPx);
  if (pu.intersects(cu) && pv.intersects(cv)) {
    cu.narrow(pu);
    cv.narrow(pv);
  }
  return true;
}

TagPointsStatus tag_image_points(const TagCorners& det, double pixel_bound_px, const CameraModel& cam, bool with_centre,
                                 std::span<ImagePoint> out, std::size_t& n_out) noexcept {
  n_out = 0;
  if (!(std::isfinite(pixel_bound_px) && pixel_bound_px >= 0.0)) return TagPointsStatus::BadInput;
  if (out.size() < (with_centre ? 5u : 4u)) return TagPointsStatus::CapacityFull;
  std::array<Interval, 4> u, v;
  for (std::size_t k = 0; k < 4; ++k)
    if (!(std::isfinite(det.corners_px[k][0]) && std::isfinite(det.corners_px[k][1]))) return TagPointsStatus::BadInput;
  std::array<double, 4> half_width{};
  const TagPointsStatus hw = corner_half_widths(det, pixel_bound_px, cam, half_width);
  if (hw != TagPointsStatus::Ok) return hw;
  for (std::size_t k = 0; k < 4; ++k) {
    const double pu = det.corners_px[k][0], pv = det.corners_px[k][1];
    // Interval(p) - b and + b round outward, so the box holds every point within b.
    const Interval b = Interval(half_width[k]);
    if (!cam.undistort_box(Interval(pu) + Interval(-b.ub(), b.ub()), Interval(pv) + Interval(-b.ub(), b.ub()), u[k],
                           v[k]))
      return TagPointsStatus::UndistortFailed;
  }
  for (std::size_t k = 0; k < 4; ++k)
    out[k] = ImagePoint{landmark_id(det.tag_id, static_cast<std::int32_t>(k)), u[k], v[k]};
  n_out = 4;
  if (!with_centre) return TagPointsStatus::Ok;
  Interval cu, cv;
  if (!diagonal_intersection(u, v, cu, cv)) return TagPointsStatus::NoCentre;
  out[4] = ImagePoint{landmark_id(det.tag_id, kCentre), cu, cv};
  n_out = 5;
  return TagPointsStatus::Ok;
}

}  // namespace boundloc::camera
