// SPDX-License-Identifier: Apache-2.0
#include "boundloc/camera/tag_roi.hpp"

#include <algorithm>
#include <cmath>

#include "boundloc/interval_elem.hpp"

namespace boundloc::camera {
namespace {

constexpr double kRotationSlackM = 1e-12;  // as tag_landmarks(): the survey decimals' rounding

bool finite_box(const Interval& a) noexcept { return !a.is_empty() && !a.is_unbounded(); }

// World box of the patch a x b (tag frame T, metres, z = 0) for any centre and
// orientation within the survey bounds.
Box3 patch_box(const TagSurvey& tag, const Interval& a, const Interval& b, const Interval& defect) noexcept {
  const Interval arm = sqrt(sqr(Interval(a.mag())) + sqr(Interval(b.mag())));
  const Interval slack =
      Interval(tag.pos_bound_m) + arm * (Interval(tag.rot_bound_rad) + defect) + Interval(kRotationSlackM);
  const Interval pm(-slack.ub(), slack.ub());
  Box3 out;
  for (std::size_t i = 0; i < 3; ++i)
    out[i] = Interval(tag.p_w[i]) + Interval(tag.R_w_tag[i][0]) * a + Interval(tag.R_w_tag[i][1]) * b + pm;
  return out;
}

}  // namespace

void PixelRect::unite(const PixelRect& b) noexcept {
  if (b.is_empty()) return;
  if (is_empty()) {
    *this = b;
    return;
  }
  u_lo = std::min(u_lo, b.u_lo);
  u_hi = std::max(u_hi, b.u_hi);
  v_lo = std::min(v_lo, b.v_lo);
  v_hi = std::max(v_hi, b.v_hi);
}

bool dilate_pose_box(const PoseBox& in, const RoiMotion& m, double dt_s, PoseBox& out) noexcept {
  const auto ok_bound = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!ok_bound(dt_s) || !ok_bound(m.max_speed_mps) || !ok_bound(m.max_vertical_speed_mps) ||
      !ok_bound(m.max_angular_rate_rps))
    return false;
  for (std::size_t k = 0; k < 6; ++k)
    if (!finite_box(in[k])) return false;
  const Interval dt(dt_s);
  const auto pm = [](const Interval& r) { return Interval(-r.ub(), r.ub()); };
  const Interval dxy = pm(Interval(m.max_speed_mps) * dt);
  const Interval dz = pm(Interval(m.max_vertical_speed_mps) * dt);
  const Interval dang = pm(Interval(m.max_angular_rate_rps) * dt);
  PoseBox r = in;
  r[pose::kX] = in[pose::kX] + dxy;
  r[pose::kY] = in[pose::kY] + dxy;
  r[pose::kZ] = in[pose::kZ] + dz;
  r[pose::kPitch] = in[pose::kPitch] + dang;
  if (!(r[pose::kPitch].mag() < kHalfPi.lb())) return false;
  const Interval c = cos(r[pose::kPitch]);
  if (!(c.lb() > 0.0)) return false;
  const Interval d_ry = pm(dang / Interval(c.lb()));
  r[pose::kRoll] = in[pose::kRoll] + d_ry;
  r[pose::kYaw] = in[pose::kYaw] + d_ry;
  out = r;
  return true;
}

namespace {

// The pose box's rigorous sines and cosines, computed once for all the patches of a piece.
struct PoseTrig {
  Interval x, y, z, cy, sy, cp, sp, cr, sr;
};

bool pose_trig(const PoseBox& pose, PoseTrig& t) noexcept {
  for (std::size_t k = 0; k < 6; ++k)
    if (!finite_box(pose[k])) return false;
  t.x = pose[pose::kX], t.y = pose[pose::kY], t.z = pose[pose::kZ];
  t.cy = cos(pose[pose::kYaw]), t.sy = sin(pose[pose::kYaw]);
  t.cp = cos(pose[pose::kPitch]), t.sp = sin(pose[pose::kPitch]);
  t.cr = cos(pose[pose::kRoll]), t.sr = sin(pose[pose::kRoll]);
  return true;
}

RoiStatus project_trig(const CameraModel& cam, const Camera& mount, const PoseTrig& pt, const Box3& p_w, Interval& u_px,
                       Interval& v_px) noexcept {
  if (!(cam.fov_half_width > 0.0)) return RoiStatus::Unbounded;
  for (std::size_t k = 0; k < 3; ++k)
    if (!finite_box(p_w[k])) return RoiStatus::Unbounded;
  // d = p_w - position, then X_r = Rx(-roll) Ry(-pitch) Rz(-yaw) d (R_wr^T d).
  const Interval d0 = p_w[0] - pt.x, d1 = p_w[1] - pt.y, d2 = p_w[2] - pt.z;
  const Interval e0 = pt.cy * d0 + pt.sy * d1, e1 = pt.cy * d1 - pt.sy * d0;
  const Interval f0 = pt.cp * e0 - pt.sp * d2, f2 = pt.sp * e0 + pt.cp * d2;
  const Interval xr[3] = {f0, pt.cr * e1 + pt.sr * f2, pt.cr * f2 - pt.sr * e1};
  Interval xc[3];
  for (std::size_t i = 0; i < 3; ++i) {
    xc[i] = Interval(mount.t_cam_robot[i]);
    for (std::size_t j = 0; j < 3; ++j) xc[i] += Interval(mount.R_cam_robot[3 * i + j]) * xr[j];
  }
  if (!finite_box(xc[0]) || !finite_box(xc[1]) || !finite_box(xc[2])) return RoiStatus::Unbounded;
  const Interval t(cam.fov_half_width);
  // Imaged points have Z > 0 and |X|, |Y| <= t Z (x in T): refuse the box when none can.
  if (!(xc[2].ub() > 0.0)) return RoiStatus::Outside;
  const double tz = (t * Interval(xc[2].ub())).ub();
  if (xc[0].mig() > tz || xc[1].mig() > tz) return RoiStatus::Outside;
  // The same cone bounds Z from below on the imaged part: Z >= |X| / t >= mig(X) / t.
  const double z_min = (Interval(std::max(xc[0].mig(), xc[1].mig())) / t).lb();
  if (z_min > 0.0) xc[2] = intersect(xc[2], Interval(z_min, kInf));
  if (!(xc[2].lb() > 0.0)) return RoiStatus::Unbounded;
  const Interval T(-cam.fov_half_width, cam.fov_half_width);
  const Interval x = intersect(xc[0] / xc[2], T), y = intersect(xc[1] / xc[2], T);
  if (x.is_empty() || y.is_empty()) return RoiStatus::Outside;
  Interval u, v;
  if (!cam.distort_box(x, y, u, v)) return RoiStatus::Unbounded;
  u = intersect(u, Interval(-0.5, static_cast<double>(cam.width) - 0.5));
  v = intersect(v, Interval(-0.5, static_cast<double>(cam.height) - 0.5));
  if (u.is_empty() || v.is_empty()) return RoiStatus::Outside;
  u_px = u;
  v_px = v;
  return RoiStatus::Inside;
}

}  // namespace

RoiStatus project_box(const CameraModel& cam, const Camera& mount, const PoseBox& pose, const Box3& p_w, Interval& u_px,
                      Interval& v_px) noexcept {
  if (!(cam.fov_half_width > 0.0)) return RoiStatus::Unbounded;
  PoseTrig pt;
  if (!pose_trig(pose, pt)) return RoiStatus::Unbounded;
  return project_trig(cam, mount, pt, p_w, u_px, v_px);
}

RoiStatus tag_pixel_rect(const CameraModel& cam, const Camera& mount, const TagSurvey& tag, const PoseBox& pose,
                         const TagRoiSettings& s, PixelRect& out) noexcept {
  if (s.tag_splits < 1 || s.tag_splits > 8 || s.yaw_splits < 1 || s.yaw_splits > 16 || s.xy_splits < 1 ||
      s.xy_splits > 8 || !finite_box(pose[pose::kX]) || !finite_box(pose[pose::kY]) ||
      !(s.border_scale >= 1.0 && std::isfinite(s.border_scale)) || !finite_box(pose[pose::kYaw]))
    return RoiStatus::Unbounded;
  const Interval defect = rotation_defect(tag);
  const double h = (Interval(0.5 * tag.size_m) * Interval(s.border_scale)).ub();  // half side, outward
  PixelRect rect;
  bool unbounded = false;
  // The pieces of each cut component share their ends: together they cover the box.
  const auto piece_of = [](const Interval& a, int i, int n) {
    const double lo = i == 0 ? a.lb() : a.lb() + a.diam() * i / n;
    const double hi = i + 1 == n ? a.ub() : a.lb() + a.diam() * (i + 1) / n;
    return Interval(lo, hi);
  };
  const int nxy = s.xy_splits, nyaw = s.yaw_splits;
  for (int ip = 0; ip < nxy * nxy * nyaw; ++ip) {
    PoseBox piece = pose;
    piece[pose::kX] = piece_of(pose[pose::kX], ip % nxy, nxy);
    piece[pose::kY] = piece_of(pose[pose::kY], (ip / nxy) % nxy, nxy);
    piece[pose::kYaw] = piece_of(pose[pose::kYaw], ip / (nxy * nxy), nyaw);
    PoseTrig pt;
    if (!pose_trig(piece, pt)) return RoiStatus::Unbounded;
    for (int ia = 0; ia < s.tag_splits; ++ia) {
      const double a0 = ia == 0 ? -h : -h + 2.0 * h * ia / s.tag_splits;
      const double a1 = ia + 1 == s.tag_splits ? h : -h + 2.0 * h * (ia + 1) / s.tag_splits;
      for (int ib = 0; ib < s.tag_splits; ++ib) {
        const double b0 = ib == 0 ? -h : -h + 2.0 * h * ib / s.tag_splits;
        const double b1 = ib + 1 == s.tag_splits ? h : -h + 2.0 * h * (ib + 1) / s.tag_splits;
        const Box3 pw = patch_box(tag, Interval(a0, a1), Interval(b0, b1), defect);
        Interval u, v;
        const RoiStatus st = project_trig(cam, mount, pt, pw, u, v);
        if (st == RoiStatus::Unbounded) unbounded = true;
        if (st == RoiStatus::Inside) rect.unite(PixelRect{u.lb(), u.ub(), v.lb(), v.ub()});
      }
    }
  }
  if (unbounded) return RoiStatus::Unbounded;
  if (rect.is_empty()) return RoiStatus::Outside;
  out = rect;
  return RoiStatus::Inside;
}

RoiStatus tag_pixel_rect(const CameraModel& cam, const Camera& mount, const TagSurvey& tag,
                         std::span<const PoseBox> boxes, const TagRoiSettings& hull_settings,
                         const TagRoiSettings& box_settings, PixelRect& out) noexcept {
  if (boxes.empty()) return RoiStatus::Unbounded;
  PoseBox h = boxes[0];
  for (const PoseBox& b : boxes)
    for (std::size_t k = 0; k < 6; ++k) h[k] = hull(h[k], b[k]);
  PixelRect rect;
  RoiStatus st = tag_pixel_rect(cam, mount, tag, h, hull_settings, rect);
  if (st == RoiStatus::Outside || boxes.size() == 1) {
    if (st == RoiStatus::Inside) out = rect;
    return st;
  }
  PixelRect u;
  for (const PoseBox& b : boxes) {
    PixelRect r;
    const RoiStatus sb = tag_pixel_rect(cam, mount, tag, b, box_settings, r);
    if (sb == RoiStatus::Unbounded) {  // the hull's rectangle alone, if it has one
      if (st == RoiStatus::Inside) out = rect;
      return st;
    }
    if (sb == RoiStatus::Inside) u.unite(r);
  }
  if (u.is_empty()) return RoiStatus::Outside;
  if (st == RoiStatus::Inside)
    u = PixelRect{std::max(rect.u_lo, u.u_lo), std::min(rect.u_hi, u.u_hi), std::max(rect.v_lo, u.v_lo),
                  std::min(rect.v_hi, u.v_hi)};
  if (u.is_empty()) return RoiStatus::Outside;  // two enclosures that do not meet: nothing is imaged
  out = u;
  return RoiStatus::Inside;
}

}  // namespace boundloc::camera
