// SPDX-License-Identifier: Apache-2.0
#include "boundloc/contractors.hpp"

#include "boundloc/interval_fast.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <type_traits>

namespace boundloc {

namespace {

constexpr Interval kNonNeg = Interval::raw(0.0, kInf);
/// narrow_angle() leaves psi as it is when theta is at least this wide (radians, just
/// under 2 pi: theta then covers nearly the whole circle, so little would be removed).
constexpr double kNarrowAngleMaxWidth = 6.28;
/// narrow_angle() tests its shifts in plain double when psi and theta lie within this of 0
/// (radians), and skips those missing psi by more than kNarrowAngleSkip.
constexpr double kNarrowAngleNearZero = 1e3;
constexpr double kNarrowAngleSkip = 1e-6;  ///< see kNarrowAngleNearZero
/// narrow_angle() leaves psi as it is when more than this many whole turns separate the
/// first and the last shift of theta that could meet it (a bounded loop, at most 5 shifts).
constexpr double kNarrowAngleMaxTurns = 4.0;

}  // namespace

Interval atan2_corners(const Interval& y, const Interval& x) noexcept {
  if (y.is_empty() || x.is_empty()) return Interval::empty();
  double lo_y, lo_x, hi_y, hi_x;
  if (y.lb() > 0.0) {
    lo_x = x.ub();
    lo_y = x.ub() > 0.0 ? y.lb() : y.ub();
    hi_x = x.lb();
    hi_y = x.lb() < 0.0 ? y.lb() : y.ub();
  } else if (y.ub() < 0.0) {
    lo_x = x.lb();
    lo_y = x.lb() < 0.0 ? y.ub() : y.lb();
    hi_x = x.ub();
    hi_y = x.ub() > 0.0 ? y.ub() : y.lb();
  } else if (x.lb() > 0.0) {
    lo_x = x.lb();
    lo_y = y.lb();
    hi_x = x.lb();
    hi_y = y.ub();
  } else {
    return atan2(y, x);
  }
  const double lo = std::atan2(lo_y, lo_x), hi = std::atan2(hi_y, hi_x);
  return Interval::raw(std::max(-kPi.ub(), rnd::libm_down(lo)), std::min(kPi.ub(), rnd::libm_up(hi)));
}

namespace {

/// Direction of the vector (x, y) as an interval not cut at -pi when the box lies
/// left of the origin (then in (0, 2 pi)); [-pi, pi] when the box meets the origin.
Interval bearing(const Interval& y, const Interval& x) noexcept {
  if (x.ub() < 0.0 && y.lb() < 0.0 && y.ub() > 0.0) return fast::add(atan2_corners(-y, -x), kPi);
  return atan2_corners(y, x);
}

/// psi ∩ ∪_k (theta + 2 pi k); leaves psi unchanged when too many k would be needed.
bool narrow_angle(Interval& psi, const Interval& theta) noexcept {
  if (theta.is_empty()) {
    psi.set_empty();
    return false;
  }
  if (theta.diam() >= kNarrowAngleMaxWidth || psi.is_unbounded()) return true;
  const double kmin = std::floor((psi.lb() - theta.ub()) / kTwoPi.lb());
  const double kmax = std::ceil((psi.ub() - theta.lb()) / kTwoPi.lb());
  if (kmax - kmin > kNarrowAngleMaxTurns) return true;
  // Near zero a shift that misses psi by more than kNarrowAngleSkip in plain double (whose
  // error is below 1e-12 there) misses it in interval arithmetic too: skipped.
  const bool near_zero = psi.mag() < kNarrowAngleNearZero && theta.mag() < kNarrowAngleNearZero;
  Interval r = Interval::empty();
  for (double k = kmin; k <= kmax; k += 1.0) {
    if (near_zero && (theta.lb() + k * kTwoPi.lb() > psi.ub() + kNarrowAngleSkip ||
                      theta.ub() + k * kTwoPi.ub() < psi.lb() - kNarrowAngleSkip))
      continue;
    // k * 2 pi for a small integer k: the nearest products moved one ulp outward.
    const Interval shift = k >= 0.0 ? Interval::raw(rnd::next_down(k * kTwoPi.lb()), rnd::next_up(k * kTwoPi.ub()))
                                    : Interval::raw(rnd::next_down(k * kTwoPi.ub()), rnd::next_up(k * kTwoPi.lb()));
    r.unite(intersect(psi, fast::add(theta, shift)));
  }
  psi = r;
  return !psi.is_empty();
}

}  // namespace

bool enclose_inverse(const std::array<double, 9>& a, std::array<Interval, 9>& inv) noexcept {
  inv.fill(Interval::entire());
  for (double v : a)
    if (!std::isfinite(v)) return false;
  // Cofactor C_ij = a_(i+1)(j+1) a_(i+2)(j+2) - a_(i+1)(j+2) a_(i+2)(j+1) (indices mod 3).
  auto at = [&](std::size_t i, std::size_t j) noexcept { return Interval(a[3 * (i % 3) + j % 3]); };
  Interval cof[9];
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j)
      cof[3 * i + j] = at(i + 1, j + 1) * at(i + 2, j + 2) - at(i + 1, j + 2) * at(i + 2, j + 1);
  const Interval det = at(0, 0) * cof[0] + at(0, 1) * cof[1] + at(0, 2) * cof[2];
  if (!(det.lb() > 0.0 || det.ub() < 0.0)) return false;
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) inv[3 * i + j] = cof[3 * j + i] / det;  // adj = C^T
  return true;
}

void build_robot_model(const Problem& problem, std::size_t r, RobotModel& m) noexcept {
  const RobotInput& ro = problem.robots[r];
  const Camera& cam = problem.camera;
  for (std::size_t i = 0; i < 9; ++i) m.rc[i] = Interval(cam.R_cam_robot[i]);
  for (std::size_t i = 0; i < 3; ++i) m.tc[i] = Interval(cam.t_cam_robot[i]);
  // validate() bounds det(Rc) near 1; an unvalidated singular Rc leaves ray and centre entire.
  (void)enclose_inverse(cam.R_cam_robot, m.rc_inv);
  const std::array<Interval, 9>& ri = m.rc_inv;
  // M = Ry(pitch) Rx(roll) over the prior: maps robot-frame vectors to the yaw-only frame.
  const Interval ph = ro.prior[pose::kRoll], th = ro.prior[pose::kPitch];
  const Interval cf = cos(ph), sf = sin(ph), ct = cos(th), st = sin(th);
  const Interval M[9] = {ct, st * sf, st * cf, Interval(0.0), cf, -sf, -st, ct * sf, ct * cf};
  // Camera centre in the robot frame: c0 = -Rc^-1 t.
  Interval c0[3];
  bool offset = false;
  for (std::size_t j = 0; j < 3; ++j) {
    c0[j] = -(ri[3 * j] * m.tc[0] + ri[3 * j + 1] * m.tc[1] + ri[3 * j + 2] * m.tc[2]);
    offset = offset || !(c0[j].lb() == 0.0 && c0[j].ub() == 0.0);
  }
  m.obs.clear();
  for (std::size_t o = 0; o < ro.image_points.size() && o < kMaxObservationsPerRobot; ++o) {
    const ImagePoint& ip = ro.image_points[o];
    const std::optional<std::size_t> li = problem.find_landmark(ip.landmark_id);
    if (!li) continue;                             // validate() rejects this; never trust a missing landmark
    ObservationModel& ob = *m.obs.emplace_back();  // at most one per image point
    ob.landmark = static_cast<std::uint8_t>(*li);
    ob.l_w = problem.landmarks[*li].p_w;
    ob.u_px = ip.u_px;
    ob.v_px = ip.v_px;
    ob.mu = (ip.u_px - Interval(cam.cx)) / Interval(cam.fx);
    ob.nu = (ip.v_px - Interval(cam.cy)) / Interval(cam.fy);
    const Interval mc[3] = {ob.mu, ob.nu, Interval(1.0)};
    Interval dir[3];  // D = Rc^-1 (mu, nu, 1): the ray in the robot frame
    for (std::size_t j = 0; j < 3; ++j) dir[j] = ri[3 * j] * mc[0] + ri[3 * j + 1] * mc[1] + ri[3 * j + 2] * mc[2];
    Interval e[3];
    for (std::size_t i = 0; i < 3; ++i) {
      e[i] = M[3 * i] * dir[0] + M[3 * i + 1] * dir[1] + M[3 * i + 2] * dir[2];
      ob.f[i] = M[3 * i] * c0[0] + M[3 * i + 1] * c0[1] + M[3 * i + 2] * c0[2];
    }
    ob.camera_offset = offset;
    const Interval eh2 = sqr(e[0]) + sqr(e[1]);
    if (eh2.lb() > 0.0) {
      ob.alpha = bearing(e[1], e[0]);
      ob.has_bearing = ob.alpha.diam() < kHalfPi.lb();
      ob.gamma = e[2] / sqrt(eh2);
      ob.has_elevation = !ob.gamma.is_unbounded();
      ob.cos_alpha_lb = std::cos(ob.alpha.lb());
      ob.sin_alpha_lb = std::sin(ob.alpha.lb());
      ob.cos_alpha_ub = std::cos(ob.alpha.ub());
      ob.sin_alpha_ub = std::sin(ob.alpha.ub());
      ob.inv_gamma = ob.gamma.contains(0.0) ? Interval::entire() : recip(ob.gamma);
    }
  }
  m.has_base = ro.has_range_to_base;
  m.range_base_m = ro.range_to_base_m;
  m.links.clear();
  for (std::size_t i = 0; i < problem.inter_ranges.size() && i < kMaxInterRanges; ++i) {
    const InterRange& ir = problem.inter_ranges[i];
    std::optional<std::size_t> other;
    if (ir.a == ro.id) other = problem.find_robot(ir.b);
    else if (ir.b == ro.id) other = problem.find_robot(ir.a);
    if (!other) continue;
    if (!m.links.push_back(RangeLink{static_cast<std::uint8_t>(*other), ir.range_m, static_cast<std::uint8_t>(i)}))
      continue;
  }
}

namespace {

/// The range constraint's backward part from a narrowed sum of squares: each square from
/// the sum less the others, each difference from its square, then p = q + e (and q = p - e
/// when Q is not const). The forward values e, s are those of the box.
template <class Q>
bool range_backward(Interval* const p[3], Q& q, Interval (&e)[3], Interval (&s)[3], const Interval& sum) noexcept {
  bool ok = true;
  for (std::size_t i = 0; ok && i < 3; ++i) {
    const Interval s0 = s[i];
    ok = narrow(s[i], fast::sub(fast::sub(sum, s[(i + 1) % 3]), s[(i + 2) % 3]));
    // An unchanged square gives back its difference and its ends (sqrt(e²) ⊇ |e|, q + (p - q) ⊇ p).
    if (!ok || s[i] == s0) continue;
    ok = fast::bwd_sqr(s[i], e[i]) && narrow(*p[i], fast::add(q[i], e[i]));
    if constexpr (!std::is_const_v<Q>) ok = ok && narrow(q[i], fast::sub(*p[i], e[i]));
  }
  return ok;
}

/// ctc_range() on p = (x, y, z); q (a Box3, const or not) is narrowed when it is not const.
/// When the forward evaluation shows the constraint holding on the whole box (the squared
/// distance's enclosure lies inside d²), the backward part could remove nothing: skipped.
template <class Q>
bool range_on(Interval* const p[3], Q& q, const Interval& d_in) noexcept {
  Interval e[3], s[3];
  for (std::size_t i = 0; i < 3; ++i) {
    e[i] = fast::sub(*p[i], q[i]);
    s[i] = fast::sqr(e[i]);
  }
  Interval sum = fast::add(fast::add(s[0], s[1]), s[2]);
  Interval d = d_in;
  if (!narrow(d, fast::sqrt(sum))) return false;
  const Interval d2 = fast::sqr(intersect(d, kNonNeg));
  if (sum.is_subset(d2)) return true;  // sum ∩ d² = sum: the backward part is the identity
  return narrow(sum, d2) && range_backward(p, q, e, s, sum);
}

/// Range from the position of b to a fixed box q (base station, teammate): false (b empty) when proved empty.
bool range_fixed(PoseBox& b, const Box3& q, const Interval& d) noexcept {
  Interval* const p[3] = {&b[pose::kX], &b[pose::kY], &b[pose::kZ]};
  if (range_on(p, q, d)) return true;
  b.set_empty();
  return false;
}

/// t ∩ [lo, +inf); false when empty.
bool raise_lb(Interval& t, double lo) noexcept { return t.narrow(Interval::raw(std::max(t.lb(), lo), t.ub())); }

/// p ∩ {v : ∃ α ∈ a, α v ∈ t}: one division when a has a sign (the quotient of fast::div
/// holds t / α for every α ∈ a), else the kernel's mul_rev (two pieces when 0 ∈ a).
bool narrow_quotient(Interval& p, const Interval& t, const Interval& a) noexcept {
  if (a.lb() > 0.0 || a.ub() < 0.0) return p.narrow(fast::div(t, a));
  p = mul_rev(a, t, p);
  return !p.is_empty();
}

/// ctc_halfplane() with the fast operations. a p + c q >= 0 holds on the whole box when the
/// forward sum's lower bound is >= 0: nothing to narrow. Otherwise t1 = a p rises to
/// -max(c q) (and t2 likewise); a term whose bound did not move leaves its variable as it is.
bool halfplane(const Interval& a, Interval& p, const Interval& c, Interval& q) noexcept {
  Interval t1 = fast::mul(a, p), t2 = fast::mul(c, q);
  const Interval sum = fast::add(t1, t2);
  if (sum.lb() >= 0.0) return true;
  if (sum.ub() < 0.0) return false;
  const double t1_lb = t1.lb(), t2_lb = t2.lb();
  if (!raise_lb(t1, -t2.ub()) || !raise_lb(t2, -t1.ub())) return false;
  if (t1.lb() != t1_lb && !narrow_quotient(p, t1, a)) return false;
  return t2.lb() == t2_lb || narrow_quotient(q, t2, c);
}

/// libm's sin and cos of the two ends of a yaw interval psi, each kept while that end does
/// not change: the image points of a robot share them within a propagation round. (Reusing
/// them for a narrower yaw would be sound but, tried with half the width, costs a fifth
/// more boxes; turning them by the yaw's change with Taylor enclosures cost as many
/// instructions as libm's sincos.)
struct YawTrig {
  double lb = kInf, ub = -kInf;  // the yaw ends they belong to (none yet)
  double s_lb = 0.0, c_lb = 1.0, s_ub = 0.0, c_ub = 1.0;
  /// Each end separately: the rays' narrowing often moves one end only.
  void update(const Interval& yaw) noexcept {
    if (!(yaw.lb() == lb)) {
      lb = yaw.lb();
      s_lb = std::sin(lb);
      c_lb = std::cos(lb);
    }
    if (!(yaw.ub() == ub)) {
      ub = yaw.ub();
      s_ub = std::sin(ub);
      c_ub = std::cos(ub);
    }
  }
};

/// The corner of the box (x, y) with the least (lo) or the greatest (hi) bearing, for a
/// box that does not meet the origin (the cases of atan2_corners(), and the box left of the
/// origin across the negative x axis, whose bearings run through pi).
void bearing_corner(const Interval& x, const Interval& y, bool hi, double& px, double& py) noexcept {
  if (y.lb() > 0.0) {
    px = hi ? x.lb() : x.ub();
    py = hi ? (x.lb() < 0.0 ? y.lb() : y.ub()) : (x.ub() > 0.0 ? y.lb() : y.ub());
  } else if (y.ub() < 0.0) {
    px = hi ? x.ub() : x.lb();
    py = hi ? (x.ub() > 0.0 ? y.ub() : y.lb()) : (x.lb() < 0.0 ? y.ub() : y.lb());
  } else if (x.lb() > 0.0) {
    px = x.lb();
    py = hi ? y.ub() : y.lb();
  } else {  // x.ub() < 0: the caller proved the box off the origin
    px = x.ub();
    py = hi ? y.lb() : y.ub();
  }
}

/// Error bound of ray_cross() and ray_dot() per metre of |p_x| + |p_y| (see ray_margin()).
constexpr double kRayErr = fast::kAngleSumErr;

/// A bound on the error of ray_cross(c, s, p) or ray_dot(c, s, p) against the exact value
/// for the direction (cos theta, sin theta) that c, s approximate (cos_sin_of_sum(): within
/// 2^-47 each): 2^-47 (|p_x| + |p_y|) from c and s, and three roundings of at most 2^-53 of
/// at most |p_x| + |p_y| (1 + 2^-47) each, or an absolute eta / 2 each in the subnormal
/// range; kRayErr = 2e-14 > 2^-46.9 with room for the rounding of the bound itself, and
/// 2^-1022 covers the subnormal terms.
[[nodiscard]] double ray_margin(double px_mag, double py_mag) noexcept {
  return kRayErr * (px_mag + py_mag) + std::numeric_limits<double>::min();
}
/// cross(u, p) = u_x p_y - u_y p_x for u = (c, s), in plain double (see ray_margin()).
[[nodiscard]] double ray_cross(double c, double s, double px, double py) noexcept { return c * py - s * px; }
/// dot(u, p) = u_x p_x + u_y p_y for u = (c, s), in plain double (see ray_margin()).
[[nodiscard]] double ray_dot(double c, double s, double px, double py) noexcept { return c * px + s * py; }

/// Whether every point of the box (dx, dy) lies strictly left (sign 1) or right (sign -1)
/// of the exact direction that u = (c, s) approximates: the extreme of cross(u, p) over the
/// box (each term's over its own interval) beyond the error bound of ray_margin().
[[nodiscard]] bool strictly_on_side(double c, double s, const Interval& dx, const Interval& dy, double sign) noexcept {
  const double m = ray_margin(dx.mag(), dy.mag());
  if (sign > 0.0) return std::min(c * dy.lb(), c * dy.ub()) - std::max(s * dx.lb(), s * dx.ub()) > m;
  return std::max(c * dy.lb(), c * dy.ub()) - std::min(s * dx.lb(), s * dx.ub()) < -m;
}

/// A lower bound of the angle from the direction u = (c, s) to the point p, turning left
/// (sign 1) or right (sign -1), for p known to lie strictly on that side of u: atan of a
/// lower bound of |cross| over an upper bound of dot (when dot may be <= 0 the angle is
/// at least pi / 2 = atan(+inf)).
[[nodiscard]] double ray_angle_lower(double c, double s, double px, double py, double sign) noexcept {
  const double m = ray_margin(std::fabs(px), std::fabs(py));
  const double cross_lb = fast::widen_sum_down(sign * ray_cross(c, s, px, py) - m);
  const double dot_ub = fast::widen_sum_up(ray_dot(c, s, px, py) + m);
  if (!(cross_lb > 0.0)) return 0.0;
  return fast::atan_lower(dot_ub > 0.0 ? fast::widen_down(cross_lb / dot_ub) : kInf);
}

/// Yaw from the bearing of d = (dx, dy), without atan2: with u the direction at bearing
/// psi.lb + alpha.ub, if every point of d lies strictly left of u (cross(u, d) > 0 on the
/// whole box), each solution's yaw is at least psi.lb + delta, delta the least angle from
/// u to a point of d (reached at the box's corner of least bearing): a solution p at yaw
/// in psi, alpha' in alpha has bearing yaw + alpha' = the bearing of u + delta(p) + 2 pi k,
/// so yaw - psi.lb = delta(p) + (alpha.ub - alpha') + 2 pi k, with delta(p) in (0, pi) and
/// alpha' within pi / 2 of alpha.ub; k < 0 would make it negative, so yaw - psi.lb >=
/// delta(p) >= delta. The upper end mirrors it with the direction at psi.ub + alpha.lb, d
/// strictly right of it. The side tests and the angle's bound are plain double with the
/// error bound of ray_margin() taken against them, the sums with psi rounded outward.
/// Skipping a side never removes a solution. False when psi becomes empty.
bool narrow_yaw_by_rays(Interval& psi, const Interval& dx, const Interval& dy, const ObservationModel& o,
                        const YawTrig& trig) noexcept {
  double lo = psi.lb(), hi = psi.ub();
  const double c_lo = trig.c_lb * o.cos_alpha_ub - trig.s_lb * o.sin_alpha_ub;
  const double s_lo = trig.s_lb * o.cos_alpha_ub + trig.c_lb * o.sin_alpha_ub;
  if (strictly_on_side(c_lo, s_lo, dx, dy, 1.0)) {
    double px, py;
    bearing_corner(dx, dy, false, px, py);
    lo = std::max(lo, fast::widen_sum_down(lo + ray_angle_lower(c_lo, s_lo, px, py, 1.0)));
  }
  const double c_hi = trig.c_ub * o.cos_alpha_lb - trig.s_ub * o.sin_alpha_lb;
  const double s_hi = trig.s_ub * o.cos_alpha_lb + trig.c_ub * o.sin_alpha_lb;
  if (strictly_on_side(c_hi, s_hi, dx, dy, -1.0)) {
    double px, py;
    bearing_corner(dx, dy, true, px, py);
    hi = std::min(hi, fast::widen_sum_up(hi - ray_angle_lower(c_hi, s_hi, px, py, -1.0)));
  }
  if (!(lo <= hi)) {
    psi.set_empty();
    return false;
  }
  psi = Interval::raw(lo, hi);
  return true;
}

/// ctc_projection_polar() with the yaw's sines and cosines from trig.
bool polar_on(PoseBox& b, Box3& l, const ObservationModel& o, bool narrow_landmark, YawTrig& trig) noexcept {
  Interval& psi = b[pose::kYaw];
  // g = Rz(yaw) f: the camera centre offset in W (zero for a camera at the robot origin).
  Interval g[3] = {Interval(0.0), Interval(0.0), Interval(0.0)};
  Interval d[3];  // landmark minus camera centre, in W
  if (o.camera_offset) {
    const Interval cp = cos(psi), sp = sin(psi);
    g[0] = fast::sub(fast::mul(cp, o.f[0]), fast::mul(sp, o.f[1]));
    g[1] = fast::add(fast::mul(sp, o.f[0]), fast::mul(cp, o.f[1]));
    g[2] = o.f[2];
    for (std::size_t i = 0; i < 3; ++i) d[i] = fast::sub(fast::sub(l[i], b[i]), g[i]);
  } else {
    for (std::size_t i = 0; i < 3; ++i) d[i] = fast::sub(l[i], b[i]);
  }
  bool ok = true;
  if (o.has_elevation) {
    // d_z = gamma * |d_xy|
    Interval sx = fast::sqr(d[0]), sy = fast::sqr(d[1]);
    Interval h2 = fast::add(sx, sy);
    Interval h = fast::sqrt(h2);
    ok = narrow(d[2], fast::mul(o.gamma, h));
    if (ok) {
      // h ∩ d_z / gamma, as d_z times the enclosure of 1 / gamma when gamma has a sign.
      const Interval h0 = h;
      if (o.inv_gamma.is_unbounded()) h = mul_rev(o.gamma, d[2], h);
      else h = intersect(h, fast::mul(d[2], o.inv_gamma));
      // h unchanged: h2, sx, sy and d_xy would be narrowed by their own forward values only.
      if (!(h == h0))
        ok = narrow(h, kNonNeg) && narrow(h2, fast::sqr(h)) && narrow(sx, fast::sub(h2, sy)) &&
             fast::bwd_sqr(sx, d[0]) && narrow(sy, fast::sub(h2, sx)) && fast::bwd_sqr(sy, d[1]);
    }
  }
  if (ok && o.has_bearing) {
    const Interval beta = fast::add(psi, o.alpha);  // horizontal bearing of d in W
    bool by_rays = false;
    if (beta.diam() < kPi.lb()) {
      // Wedge between the bearings psi.lb + alpha.lb and psi.ub + alpha.ub (reals; their
      // difference is at most beta's width): two half-planes through the camera centre,
      // their normals from the angle-sum formulas on enclosures of the ends' sin and cos.
      // A half-plane that holds on the whole of d (strictly_on_side(), on the centres of the
      // enclosures) would narrow nothing: skipped.
      trig.update(psi);
      Interval c1, s1, c2, s2;
      fast::cos_sin_of_sum(trig.c_lb, trig.s_lb, o.cos_alpha_lb, o.sin_alpha_lb, c1, s1);
      fast::cos_sin_of_sum(trig.c_ub, trig.s_ub, o.cos_alpha_ub, o.sin_alpha_ub, c2, s2);
      const double c1m = trig.c_lb * o.cos_alpha_lb - trig.s_lb * o.sin_alpha_lb;
      const double s1m = trig.s_lb * o.cos_alpha_lb + trig.c_lb * o.sin_alpha_lb;
      const double c2m = trig.c_ub * o.cos_alpha_ub - trig.s_ub * o.sin_alpha_ub;
      const double s2m = trig.s_ub * o.cos_alpha_ub + trig.c_ub * o.sin_alpha_ub;
      ok = (strictly_on_side(c1m, s1m, d[0], d[1], 1.0) || halfplane(-s1, d[0], c1, d[1])) &&
           (strictly_on_side(c2m, s2m, d[0], d[1], -1.0) || halfplane(s2, d[0], -c2, d[1]));
      // A bounded d: the yaw from the rays at its ends, without atan2 (see there).
      by_rays = ok && fast::finite(d[0]) && fast::finite(d[1]);
      if (by_rays) ok = narrow_yaw_by_rays(psi, d[0], d[1], o, trig);
    }
    if (ok && !by_rays) ok = narrow_angle(psi, fast::sub(bearing(d[1], d[0]), o.alpha));
  }
  // Back to the robot position and the landmark: l - p = d + g.
  for (std::size_t i = 0; ok && i < 3; ++i) {
    const Interval dg = o.camera_offset ? fast::add(d[i], g[i]) : d[i];
    ok = b[i].narrow(fast::sub(l[i], dg));
    if (ok && narrow_landmark) ok = l[i].narrow(fast::add(b[i], dg));
  }
  if (!ok) b.set_empty();
  return ok;
}

}  // namespace

bool ctc_range(Interval& x, Interval& y, Interval& z, Box3& q, const Interval& d_in) noexcept {
  Interval* const p[3] = {&x, &y, &z};
  const bool ok = range_on(p, q, d_in);
  if (!ok) {
    x.set_empty();
    q.set_empty();
  }
  return ok;
}

bool ctc_halfplane(const Interval& a_in, Interval& p, const Interval& c_in, Interval& q) noexcept {
  // The coefficients are constants of the constraint: only p and q are narrowed.
  const bool ok = halfplane(a_in, p, c_in, q);
  if (!ok) {
    p.set_empty();
    q.set_empty();
  }
  return ok;
}

bool ctc_projection_polar(PoseBox& b, Box3& l, const ObservationModel& o, bool narrow_landmark) noexcept {
  YawTrig trig;
  return polar_on(b, l, o, narrow_landmark, trig);
}

bool ctc_projection_chain(PoseBox& b, Box3& l, const ObservationModel& o, const std::array<Interval, 9>& rc,
                          const std::array<Interval, 3>& tc) noexcept {
  Interval& psi = b[pose::kYaw];
  Interval& th = b[pose::kPitch];
  Interval& ph = b[pose::kRoll];
  Interval mu = o.mu, nu = o.nu;
  // Forward: d = l - p; a = Rz(-yaw) d; r = Rx(-roll) Ry(-pitch) a (= X_r); X_c = Rc r + t.
  Interval dx = l[0] - b[0], dy = l[1] - b[1], dz = l[2] - b[2];
  Interval cps = cos(psi), sps = sin(psi);
  Interval t1 = cps * dx, t2 = sps * dy, a1 = t1 + t2;
  Interval t3 = cps * dy, t4 = sps * dx, a2 = t3 - t4;
  Interval& a3 = dz;
  Interval cth = cos(th), sth = sin(th);
  Interval t5 = cth * a1, t6 = sth * a3, r1 = t5 - t6;
  Interval t7 = sth * a1, t8 = cth * a3, b3 = t7 + t8;
  Interval& b2 = a2;
  Interval cph = cos(ph), sph = sin(ph);
  Interval t9 = cph * b2, t10 = sph * b3, r2 = t9 + t10;
  Interval t11 = cph * b3, t12 = sph * b2, r3 = t11 - t12;
  Interval* rr[3] = {&r1, &r2, &r3};
  Interval q[9];
  Interval xc[3];
  for (std::size_t i = 0; i < 3; ++i) {
    xc[i] = tc[i];
    for (std::size_t j = 0; j < 3; ++j) {
      q[3 * i + j] = rc[3 * i + j] * *rr[j];
      xc[i] = xc[i] + q[3 * i + j];
    }
  }
  // Pixel and front constraints: X_c = mu Z_c, Y_c = nu Z_c, Z_c > 0 (closed: outer).
  Interval p1 = mu * xc[2], p2 = nu * xc[2];
  bool ok = narrow(xc[2], kNonNeg) && narrow(xc[0], p1) && narrow(xc[1], p2) && bwd_mul(xc[0], mu, xc[2]) &&
            bwd_mul(xc[1], nu, xc[2]);
  // Backward through the extrinsics: for each row, each term from the others.
  for (std::size_t i = 0; ok && i < 3; ++i) {
    const Interval s = xc[i] - tc[i];
    for (std::size_t j = 0; ok && j < 3; ++j) {
      if (rc[3 * i + j].lb() == 0.0 && rc[3 * i + j].ub() == 0.0) continue;
      const Interval others = q[3 * i + (j + 1) % 3] + q[3 * i + (j + 2) % 3];
      ok = narrow(q[3 * i + j], s - others);
      if (ok) {
        *rr[j] = mul_rev(rc[3 * i + j], q[3 * i + j], *rr[j]);
        ok = !rr[j]->is_empty();
      }
    }
  }
  // Backward through the rotations, reverse order.
  ok = ok && bwd_sub(r3, t11, t12) && bwd_mul(t11, cph, b3) && bwd_mul(t12, sph, b2) && bwd_add(r2, t9, t10) &&
       bwd_mul(t9, cph, b2) && bwd_mul(t10, sph, b3) && bwd_cos(cph, ph) && bwd_sin(sph, ph);
  ok = ok && bwd_add(b3, t7, t8) && bwd_mul(t7, sth, a1) && bwd_mul(t8, cth, a3) && bwd_sub(r1, t5, t6) &&
       bwd_mul(t5, cth, a1) && bwd_mul(t6, sth, a3) && bwd_cos(cth, th) && bwd_sin(sth, th);
  ok = ok && bwd_sub(a2, t3, t4) && bwd_mul(t3, cps, dy) && bwd_mul(t4, sps, dx) && bwd_add(a1, t1, t2) &&
       bwd_mul(t1, cps, dx) && bwd_mul(t2, sps, dy) && bwd_cos(cps, psi) && bwd_sin(sps, psi);
  ok = ok && bwd_sub(dx, l[0], b[0]) && bwd_sub(dy, l[1], b[1]) && bwd_sub(dz, l[2], b[2]);
  if (!ok) b.set_empty();
  return ok;
}

bool ctc_measurement(PoseBox& b, const RobotModel& m, std::size_t i, const Box3& base_p_w,
                     std::span<const Box3> teammates, const SolverSettings& s, SolveStats& stats) noexcept {
  bool ok = true;
  if (i < m.obs.size()) {
    Box3 l = m.obs[i].l_w;
    const bool chain = s.projection != ProjectionContractor::Polar;
    if (s.projection != ProjectionContractor::Chain) {
      ++stats.contractor_calls;
      ok = ctc_projection_polar(b, l, m.obs[i], chain);
    }
    if (ok && chain) {
      ++stats.contractor_calls;
      ok = ctc_projection_chain(b, l, m.obs[i], m.rc, m.tc);
    }
  } else if (i - m.obs.size() < m.links.size() + (m.has_base ? 1u : 0u)) {
    const bool base = m.has_base && i == m.obs.size();
    const std::size_t k = i - m.obs.size() - (m.has_base ? 1u : 0u);
    ++stats.contractor_calls;
    ok = range_fixed(b, base ? base_p_w : teammates[m.links[k].other], base ? m.range_base_m : m.links[k].range_m);
  }
  if (!ok || b.is_empty()) {
    b.set_empty();
    return false;
  }
  return true;
}

namespace {

/// Work bound of the relaxed contractor's subset form: at most this many propagations
/// per call (one per set of q measurements left out); beyond it, the order statistics.
constexpr std::size_t kMaxRelaxedSubsets = 64;

/// Which contractors of a propagation have to run again: a contractor whose inputs (the
/// position, and the yaw for an image point) no call changed since its own last one is
/// skipped. Skipping never removes a solution; it only gives up re-applying a contractor to
/// its own output. Used with the polar form only (the chain reads and narrows roll and pitch too).
class Rerun {
 public:
  explicit Rerun(bool on) noexcept : on_(on) {}
  /// Whether measurement i (with the yaw among its inputs or not) has to run.
  [[nodiscard]] bool needed(std::size_t i, bool reads_yaw) const noexcept {
    return !on_ || ran_[i] == 0 || pos_changed_ > ran_[i] || (reads_yaw && yaw_changed_ > ran_[i]);
  }
  /// The inputs before a call: x, y, z and yaw.
  struct Inputs {
    Interval v[4];
    explicit Inputs(const PoseBox& b) noexcept : v{b[pose::kX], b[pose::kY], b[pose::kZ], b[pose::kYaw]} {}
  };
  /// Records that measurement i ran, taking the inputs from before to those of b.
  void ran(std::size_t i, const Inputs& before, const PoseBox& b) noexcept {
    ran_[i] = ++calls_;
    if (!(before.v[0] == b[pose::kX] && before.v[1] == b[pose::kY] && before.v[2] == b[pose::kZ]))
      pos_changed_ = calls_;
    if (!(before.v[3] == b[pose::kYaw])) yaw_changed_ = calls_;
  }

 private:
  bool on_;
  std::uint32_t calls_ = 0, pos_changed_ = 0, yaw_changed_ = 0;  // call numbers, from 1
  std::array<std::uint32_t, kMaxRobotMeasurements> ran_{};       // 0: not run yet
};

/// ctc_robot() with every measurement but those whose bit is set in skip (numbered as in
/// RobotModel::n_measurements()), propagated in rounds.
bool propagate(PoseBox& b, const RobotModel& m, const Box3& base_p_w, std::span<const Box3> teammates,
               const SolverSettings& s, SolveStats& stats, std::uint64_t skip) noexcept {
  const bool polar = s.projection != ProjectionContractor::Chain;
  const bool chain = s.projection != ProjectionContractor::Polar;
  const std::size_t first_link = m.obs.size() + (m.has_base ? 1u : 0u);
  auto skipped = [skip](std::size_t i) noexcept { return ((skip >> i) & 1u) != 0; };
  YawTrig trig;  // shared by the image points while the yaw does not move
  Rerun rerun(!chain);
  for (int round = 0; round < kMaxPropagationRounds; ++round) {
    const NormalisedWidths before = NormalisedWidths::of(b, s);
    ++stats.propagation_rounds;
    if (m.has_base && !skipped(m.obs.size()) && rerun.needed(m.obs.size(), false)) {
      ++stats.contractor_calls;
      const Rerun::Inputs b0(b);
      if (!range_fixed(b, base_p_w, m.range_base_m)) break;
      rerun.ran(m.obs.size(), b0, b);
    }
    for (std::size_t k = 0; k < m.links.size(); ++k) {
      if (skipped(first_link + k) || !rerun.needed(first_link + k, false)) continue;
      ++stats.contractor_calls;
      const Rerun::Inputs b0(b);
      if (!range_fixed(b, teammates[m.links[k].other], m.links[k].range_m)) break;
      rerun.ran(first_link + k, b0, b);
    }
    if (b.is_empty()) break;
    for (std::size_t o = 0; o < m.obs.size(); ++o) {
      if (skipped(o) || !rerun.needed(o, true)) continue;
      Box3 l = m.obs[o].l_w;
      const Rerun::Inputs b0(b);
      if (polar) {
        ++stats.contractor_calls;
        if (!polar_on(b, l, m.obs[o], chain, trig)) break;
      }
      if (chain) {
        ++stats.contractor_calls;
        if (!ctc_projection_chain(b, l, m.obs[o], m.rc, m.tc)) break;
      }
      rerun.ran(o, b0, b);
    }
    if (b.is_empty()) break;
    if (before.shrink_to(NormalisedWidths::of(b, s)) < s.stop_ratio) break;
  }
  if (b.is_empty()) {
    b.set_empty();
    return false;
  }
  return true;
}

/// C(n, k), or limit + 1 when it is larger than limit.
std::size_t choose_capped(std::size_t n, std::size_t k, std::size_t limit) noexcept {
  std::size_t c = 1;
  for (std::size_t i = 0; i < k; ++i) {  // c = C(n, i + 1) after each step, exact in integers
    c = c * (n - i) / (i + 1);
    if (c > limit) return limit + 1;
  }
  return c;
}

/// The q-relaxed contraction as the hull of the union, over every set J of q of the n
/// measurements, of b propagated with all measurements but J: a pose violating at most q
/// of them violates none outside some such J (n > q), so it is kept. C(n, q) <= limit.
bool relaxed_by_subsets(PoseBox& b, const RobotModel& m, const Box3& base_p_w, std::span<const Box3> teammates,
                        const SolverSettings& s, SolveStats& stats, std::size_t n, std::size_t q) noexcept {
  std::array<std::size_t, kMaxRobotMeasurements> idx{};  // the left-out set J, increasing
  for (std::size_t i = 0; i < q; ++i) idx[i] = i;
  PoseBox h;
  h.set_empty();
  for (std::size_t count = 0; count < kMaxRelaxedSubsets; ++count) {
    std::uint64_t skip = 0;
    for (std::size_t i = 0; i < q; ++i) skip |= std::uint64_t{1} << idx[i];
    PoseBox c = b;
    if (propagate(c, m, base_p_w, teammates, s, stats, skip)) h.unite(c);
    // Next set in lexicographic order: the last index that can move, then the rest after it.
    std::size_t i = q;
    while (i > 0 && idx[i - 1] == n - q + (i - 1)) --i;
    if (i == 0) break;
    ++idx[i - 1];
    for (std::size_t j = i; j < q; ++j) idx[j] = idx[j - 1] + 1;
  }
  if (h.is_empty()) {
    b.set_empty();
    return false;
  }
  b = h;  // each c lies in b
  return true;
}

/// The q-relaxed form of ctc_robot() (q = s.max_outliers > 0): a point of b survives a
/// round when it lies in the contraction of b by all but q of the measurements, so each
/// component keeps [(q'+1)-th largest lower bound, (q'+1)-th smallest upper bound] of the
/// contracted copies, q' being q less the measurements proved violated in b.
bool ctc_robot_relaxed(PoseBox& b, const RobotModel& m, const Box3& base_p_w, std::span<const Box3> teammates,
                       const SolverSettings& s, SolveStats& stats) noexcept {
  const std::size_t n = std::min(m.n_measurements(), kMaxRobotMeasurements);
  const std::size_t q = s.max_outliers;
  if (q >= n) return !b.is_empty();  // any measurement may be a violated one: nothing is removed
  if (choose_capped(n, q, kMaxRelaxedSubsets) <= kMaxRelaxedSubsets)
    return relaxed_by_subsets(b, m, base_p_w, teammates, s, stats, n, q);
  std::array<std::array<double, kMaxRobotMeasurements>, 6> lo, hi;
  for (int round = 0; round < kMaxPropagationRounds; ++round) {
    const NormalisedWidths before = NormalisedWidths::of(b, s);
    ++stats.propagation_rounds;
    std::size_t n_ok = 0, n_violated = 0;
    for (std::size_t i = 0; i < n; ++i) {
      PoseBox c = b;
      if (!ctc_measurement(c, m, i, base_p_w, teammates, s, stats)) {
        if (++n_violated > q) {
          b.set_empty();
          return false;
        }
        continue;
      }
      for (std::size_t k = 0; k < 6; ++k) {
        lo[k][n_ok] = c[k].lb();
        hi[k][n_ok] = c[k].ub();
      }
      ++n_ok;
    }
    // q < n, so keep < n_ok: a point must lie in n_ok - keep of the n_ok copies.
    const std::size_t keep = q - n_violated;
    for (std::size_t k = 0; k < 6; ++k) {
      const auto l0 = lo[k].begin(), h0 = hi[k].begin();
      const auto l_end = l0 + static_cast<std::ptrdiff_t>(n_ok), h_end = h0 + static_cast<std::ptrdiff_t>(n_ok);
      const auto lk = l0 + static_cast<std::ptrdiff_t>(keep), hk = h0 + static_cast<std::ptrdiff_t>(keep);
      std::nth_element(l0, lk, l_end, std::greater<double>());
      std::nth_element(h0, hk, h_end, std::less<double>());
      if (*lk > *hk || !b[k].narrow(Interval::raw(*lk, *hk))) {
        b.set_empty();
        return false;
      }
    }
    if (before.shrink_to(NormalisedWidths::of(b, s)) < s.stop_ratio) break;
  }
  return true;
}

}  // namespace

bool ctc_robot(PoseBox& b, const RobotModel& m, const Box3& base_p_w, std::span<const Box3> teammates,
               const SolverSettings& s, SolveStats& stats) noexcept {
  if (s.max_outliers > 0) return ctc_robot_relaxed(b, m, base_p_w, teammates, s, stats);
  return propagate(b, m, base_p_w, teammates, s, stats, 0);
}

}  // namespace boundloc
