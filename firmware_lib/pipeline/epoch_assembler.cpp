// SPDX-License-Identifier: Apache-2.0
#include "boundloc/pipeline/epoch_assembler.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>

#include "boundloc/interval_elem.hpp"
#include "boundloc/tracker.hpp"

namespace boundloc::pipeline {
namespace {

/// [v - w, v + w] rounded outward; w >= 0 already includes every error term.
Interval around(double v, double w) noexcept {
  const double wu = rnd::next_up(w);
  return Interval(rnd::next_down(v - wu), rnd::next_up(v + wu));
}
/// i widened by w on both sides, outward.
Interval widen(const Interval& i, double w) noexcept {
  const double wu = rnd::next_up(w);
  return Interval(rnd::next_down(i.lb() - wu), rnd::next_up(i.ub() + wu));
}

/// How far the Euler angles can move over age_s when the body rate norm is at most w_rps.
/// Euler kinematics (R = Rz Ry Rx, body rate (p, q, r)):
///   roll'  = p + (q sin roll + r cos roll) tan pitch,
///   pitch' = q cos roll - r sin roll,
///   yaw'   = (q sin roll + r cos roll) / cos pitch.
/// With s = q sin roll + r cos roll, s^2 + pitch'^2 = q^2 + r^2, so |pitch'| <= w,
/// |yaw'| <= w / cos pitch and (Cauchy-Schwarz on (1, tan pitch) . (p, s))
/// |roll'| <= w sqrt(1 + tan^2 pitch) = w / cos pitch: tight, both are reached.
/// Over the age the pitch stays in the sample's interval widened by w * age, so roll and
/// yaw move at most w * age / min cos over that interval; none when it may reach +-90 deg.
/// Rounding: w * age is rounded up (next_up of the product), the cosine's lower bound and
/// the quotient come from the interval kernel, so each drift is an upper bound.
struct EulerDrift {
  double pitch = 0.0;      ///< bound on |pitch(t) - pitch(capture)|, rad
  double roll_yaw = kInf;  ///< bound on the roll and yaw changes, rad (inf: none)
  [[nodiscard]] bool bounded() const noexcept { return roll_yaw < kInf; }
};

EulerDrift euler_drift(const Interval& pitch, double w_rps, double age_s) noexcept {
  EulerDrift d;
  d.pitch = rnd::next_up(w_rps * age_s);
  const Interval over_age = widen(pitch, d.pitch);
  const double c = cos(over_age).lb();
  if (!(over_age.lb() > -kHalfPi.lb() && over_age.ub() < kHalfPi.lb() && c > 0.0)) return d;
  const double q = (Interval(d.pitch) / Interval(c)).ub();
  if (std::isfinite(q)) d.roll_yaw = q;
  return d;
}

/// Every bound finite, none empty.
template <std::size_t N>
bool finite_box(const Box<N>& b) noexcept {
  for (std::size_t k = 0; k < N; ++k)
    if (b[k].is_empty() || b[k].is_unbounded()) return false;
  return true;
}

}  // namespace

static_assert(kMaxRobots - 1 <= codec::kCoopMaxEchoes, "a message echoes every teammate");

EpochAssembler::EpochAssembler(const AssemblerConfig& cfg, const Problem& scene) noexcept : cfg_(cfg), scene_(scene) {
  scene_.robots.clear();
  scene_.inter_ranges.clear();
  for (ClockOffset& c : clock_) c = ClockOffset(cfg.clock_drift_ppm);
}

std::optional<std::size_t> EpochAssembler::robot_of_node(std::uint32_t node) const noexcept {
  for (std::size_t i = 0; i < cfg_.robots.size(); ++i)
    if (cfg_.robots[i].uwb_node == node) return i;
  return std::nullopt;
}
std::optional<std::size_t> EpochAssembler::robot_of_id(std::int32_t id) const noexcept {
  for (std::size_t i = 0; i < cfg_.robots.size(); ++i)
    if (cfg_.robots[i].robot_id == id) return i;
  return std::nullopt;
}

void EpochAssembler::on_attitude(const hal::AttitudeSample& s) noexcept {
  const RobotSensorConfig& rc = cfg_.robots[cfg_.self_index];
  Att& a = state_[cfg_.self_index].att;
  const double w = s.quant_rad + rc.attitude_bound_rad;
  a.valid = true;
  a.t_us = s.t_sample_us;
  a.slack_us = cfg_.max_latency_us;
  a.roll = around(s.roll_rad, w);
  a.pitch = around(s.pitch_rad, w);
  a.yaw = around(s.yaw_rad, s.quant_rad + rc.yaw_bound_rad);
  last_att_ = s;
  has_last_att_ = true;
}

void EpochAssembler::on_altitude(const hal::AltitudeSample& s) noexcept {
  const RobotSensorConfig& rc = cfg_.robots[cfg_.self_index];
  if (s.kind != rc.altitude_kind) return;
  Alt& a = state_[cfg_.self_index].alt;
  const Interval d = around(s.altitude_m, s.quant_m + rc.altitude_bound_m);
  // Tilt factor cos(roll) cos(pitch) at the capture: the vertical of a unit vector on the
  // robot's z axis. Without an attitude, roll and pitch lie in (-90, 90) deg: [0, 1].
  Interval tilt(0.0, 1.0);
  const bool needs_tilt = s.kind == hal::AltitudeKind::RangeDown || rc.altitude_offset_m != 0.0;
  if (needs_tilt && has_last_att_) {
    const Att& at = state_[cfg_.self_index].att;
    // The attitude is from another instant: move it by the Euler-rate bounds over the gap.
    const std::uint64_t a_lo = at.t_us > at.slack_us ? at.t_us - at.slack_us : 0;
    const std::uint64_t s_lo = s.t_sample_us > cfg_.max_latency_us ? s.t_sample_us - cfg_.max_latency_us : 0;
    const std::uint64_t gap =
        std::max(s.t_sample_us > a_lo ? s.t_sample_us - a_lo : 0, at.t_us > s_lo ? at.t_us - s_lo : 0);
    const EulerDrift dr =
        euler_drift(at.pitch, cfg_.max_angular_rate_rps, rnd::next_up(static_cast<double>(gap) * 1e-6));
    const Interval roll = dr.bounded() ? widen(at.roll, dr.roll_yaw) : Interval(-kHalfPi.ub(), kHalfPi.ub());
    tilt = intersect(cos(roll) * cos(widen(at.pitch, dr.pitch)), Interval(0.0, 1.0));
  } else if (s.kind == hal::AltitudeKind::RangeDown) {
    return;
  }
  // Vertical height from a slant range: h = d cos(roll) cos(pitch) (PROTOCOLS.md §4). The
  // sensor at altitude_offset_m on the robot's z axis is offset * tilt above the origin.
  const Interval h = s.kind == hal::AltitudeKind::RangeDown ? d * tilt : d;
  const Interval z = h - Interval(rc.altitude_offset_m) * tilt;
  a.valid = true;
  a.t_us = s.t_sample_us;
  a.slack_us = cfg_.max_latency_us;
  a.z = z;
}

void EpochAssembler::on_range(const hal::RangeSample& s) noexcept {
  const RobotSensorConfig& rc = cfg_.robots[cfg_.self_index];
  // A module in distributed ranging reports other tags' ranges too: only its own are ours.
  if (s.from_node != rc.uwb_node) {
    ++counters_.other_node;
    return;
  }
  RobotState& st = state_[cfg_.self_index];
  const Interval r = around(s.range_m, s.quant_m + rc.range_bound_m);
  Rng* slot = nullptr;
  if (s.to_node == cfg_.base_node) {
    slot = &st.base;
  } else {
    const std::optional<std::size_t> j = robot_of_node(s.to_node);
    if (!j || *j == cfg_.self_index) {
      ++counters_.unknown_node;
      return;
    }
    slot = &st.peer[*j];
  }
  slot->valid = true;
  slot->t_us = s.t_sample_us;
  slot->slack_us = cfg_.max_latency_us;
  slot->r = intersect(r, Interval(0.0, kInf));
}

void EpochAssembler::add_image(RobotState& st, std::int32_t landmark, const Interval& u, const Interval& v,
                               std::uint64_t t_us, std::uint64_t slack_us) noexcept {
  if (!scene_.find_landmark(landmark)) {
    ++counters_.unknown_landmark;
    return;
  }
  if (t_us != st.img_frame_us) {  // a newer frame replaces the older one's points
    st.img.clear();
    st.img_frame_us = t_us;
  }
  Img* added = st.img.emplace_back();
  if (added == nullptr) {
    ++counters_.full;
    return;
  }
  Img& im = *added;
  im.valid = true;
  im.t_us = t_us;
  im.slack_us = slack_us;
  im.landmark = landmark;
  im.u = widen(u, cfg_.image_bound_px);
  im.v = widen(v, cfg_.image_bound_px);
}

void EpochAssembler::on_image_point(const hal::ImagePointSample& s) noexcept {
  add_image(state_[cfg_.self_index], s.landmark_id, s.u_px, s.v_px, s.t_sample_us, cfg_.camera_latency_us);
}

void EpochAssembler::on_coop(const codec::CoopMessage& m, std::uint64_t t_rx_us) noexcept {
  const std::optional<std::size_t> i = robot_of_id(m.robot_id);
  if (!i || *i == cfg_.self_index) {
    ++counters_.unknown_robot;
    return;
  }
  const std::size_t ti = *i;
  heard_[ti] = Heard{true, m.seq, m.t_send_us, t_rx_us};
  ClockOffset& clock = clock_[ti];
  const std::int32_t self_id = cfg_.robots[cfg_.self_index].robot_id;
  for (std::size_t k = 0; k < m.echoes.size() && k < codec::kCoopMaxEchoes; ++k) {
    const codec::CoopEcho& e = m.echoes[k];
    if (e.robot_id != self_id) continue;
    if (e.t_send_us < clock_start_us_) {  // sent before this run: maybe another clock
      ++counters_.clock_rejected;
      break;
    }
    switch (clock.add(ClockTransfer{e.t_send_us, e.t_rx_us, m.t_send_us, t_rx_us})) {
      case ClockUpdate::Taken: ++counters_.clock_transfers; break;
      case ClockUpdate::Rejected: ++counters_.clock_rejected; break;
      case ClockUpdate::Reset: ++counters_.clock_transfers, ++counters_.clock_resets; break;
    }
    break;
  }
  RobotState& st = state_[ti];
  // dt is the earliest possible capture minus T (own_message()); the sender's window has
  // the team-wide length `slack`, so the capture lies in [T + dt, T + dt + slack] on the
  // sender's clock, mapped onto this one through the offset interval.
  auto window = [&](std::int32_t dt, std::uint64_t slack, Timed& w) noexcept {
    const std::int64_t lo = static_cast<std::int64_t>(m.t_epoch_us) + dt;
    std::uint64_t own_lo = 0, own_hi = 0;
    if (lo < 0 ||
        !clock.to_own(static_cast<std::uint64_t>(lo), static_cast<std::uint64_t>(lo) + slack, own_lo, own_hi)) {
      ++counters_.clock_unknown;
      return false;
    }
    w = Timed{true, own_hi, own_hi - own_lo};
    return true;
  };
  const std::uint64_t lat = cfg_.max_latency_us;
  Timed w;
  if (m.has_attitude && window(m.attitude_dt_us, lat, w)) st.att = Att{w, m.roll_rad, m.pitch_rad, m.yaw_rad};
  if (m.has_altitude && window(m.altitude_dt_us, lat, w)) st.alt = Alt{w, m.z_m};
  if (m.has_base_range && window(m.base_range_dt_us, lat, w)) st.base = Rng{w, m.base_range_m};
  for (std::size_t k = 0; k < m.ranges.size() && k < codec::kCoopMaxRanges; ++k) {
    const std::optional<std::size_t> j = robot_of_id(m.ranges[k].peer_robot);
    if (!j || *j == ti) {
      ++counters_.unknown_robot;
      continue;
    }
    if (window(m.ranges[k].dt_us, lat, w)) st.peer[*j] = Rng{w, m.ranges[k].range_m};
  }
  for (std::size_t k = 0; k < m.image_points.size() && k < codec::kCoopMaxImagePoints; ++k) {
    const codec::CoopImagePoint& p = m.image_points[k];
    if (window(p.dt_us, cfg_.camera_latency_us, w)) add_image(st, p.landmark_id, p.u_px, p.v_px, w.t_us, w.slack_us);
  }
  if (m.has_domain && cfg_.share_domain) {
    const codec::CoopDomain& d = m.domain;
    bool usable = d.status <= SolveStatus::CapacityReached && finite_box(d.hull);
    for (std::size_t b = 0; usable && b < d.boxes.size(); ++b) usable = finite_box(d.boxes[b]);
    if (!usable) {
      ++counters_.domain_refused;
    } else if (window(d.dt_us, d.span_us, w) && (!st.domain.valid || w.t_us >= st.domain.t_us)) {
      st.domain.valid = true;  // the latest: a message that overtook it may be older
      st.domain.t_us = w.t_us;
      st.domain.slack_us = w.slack_us;
      st.domain.status = d.status;
      st.domain.hull = d.hull;
      st.domain.boxes = d.boxes;
    }
  }
}

void EpochAssembler::set_own_domain(const RobotResult& r, SolveStatus status, std::uint64_t t_us,
                                    std::uint64_t slack_us) noexcept {
  own_domain_.valid = false;
  if (status > SolveStatus::CapacityReached || !finite_box(r.hull)) return;
  own_domain_.valid = true;
  own_domain_.t_us = t_us;
  own_domain_.slack_us = slack_us > t_us ? t_us : slack_us;
  own_domain_.status = status;
  own_domain_.hull = r.hull;
  // Morton neighbours merged into their hulls (tracker.hpp): the union only grows.
  const std::size_t n = std::min(r.boxes.size(), merge_scratch_.size());
  std::copy_n(r.boxes.data(), n, merge_scratch_.data());
  const std::size_t m = merge_boxes(merge_scratch_, n, codec::kCoopMaxDomainBoxes);
  own_domain_.boxes.clear();
  for (std::size_t k = 0; k < m; ++k) (void)own_domain_.boxes.push_back(merge_scratch_[k]);
}

void EpochAssembler::apply_shared(std::size_t i, Epoch e, PoseBox& prior) noexcept {
  const Shared& d = state_[i].domain;
  if (!d.valid || !cfg_.share_domain) return;
  const std::uint64_t worst = worst_age_us(d, e);
  if (worst > cfg_.domain_max_age_us) {
    ++counters_.domain_stale;
    return;
  }
  const double a = rnd::next_up(static_cast<double>(worst) * 1e-6);
  const double h = rnd::next_up(cfg_.track_max_speed_h_mps * a);
  const double v = rnd::next_up(cfg_.track_max_speed_v_mps * a);
  const double yaw_rps = (Interval(cfg_.track_max_yaw_rate_dps) * kPi / Interval(180.0)).ub();
  double w_yaw = rnd::next_up(yaw_rps * a);
  const EulerDrift dr = euler_drift(d.hull[pose::kPitch], cfg_.max_angular_rate_rps, a);
  if (dr.bounded()) w_yaw = std::min(w_yaw, dr.roll_yaw);  // both bound the same change
  if (!(std::isfinite(h) && std::isfinite(v) && std::isfinite(w_yaw))) return;
  PoseBox dil = d.hull;
  dil[pose::kX] = widen(d.hull[pose::kX], h);
  dil[pose::kY] = widen(d.hull[pose::kY], h);
  dil[pose::kZ] = widen(d.hull[pose::kZ], v);
  dil[pose::kPitch] = widen(d.hull[pose::kPitch], dr.pitch);
  dil[pose::kRoll] = dr.bounded() ? widen(d.hull[pose::kRoll], dr.roll_yaw) : Interval::entire();
  dil[pose::kYaw] = widen(d.hull[pose::kYaw], w_yaw);
  bool ok = true;
  if (!d.boxes.empty()) {  // the union of the boxes holds the pose: so does their hull, dilated
    XyYawBox bh = d.boxes[0];
    for (const XyYawBox& b : d.boxes) bh.unite(b);
    ok = dil[pose::kX].narrow(widen(bh[0], h)) && dil[pose::kY].narrow(widen(bh[1], h)) &&
         narrow_yaw(dil[pose::kYaw], widen(bh[2], w_yaw));
  }
  PoseBox met = prior;
  for (std::size_t k = 0; ok && k < pose::kYaw; ++k) ok = met[k].narrow(dil[k]);
  ok = ok && narrow_yaw(met[pose::kYaw], dil[pose::kYaw]);
  if (!ok) {  // a bound is violated somewhere (this robot's or the teammate's): not used
    ++counters_.domain_conflicts;
    return;
  }
  prior = met;
  ++counters_.domains_used;
}

bool EpochAssembler::age(const Timed& s, Epoch e, double& age_s) noexcept {
  std::uint64_t worst_us = 0;
  return age(s, e, age_s, worst_us);
}

std::uint64_t EpochAssembler::worst_age_us(const Timed& s, Epoch e) noexcept {
  // sup |epoch - capture| over epoch in [e_lo, e.t_us] and capture in [lo, s.t_us]:
  // max(e.t_us - lo, s.t_us - e_lo), at least one of them >= 0.
  const std::uint64_t lo = s.t_us > s.slack_us ? s.t_us - s.slack_us : 0;
  const std::uint64_t e_lo = e.t_us > e.slack_us ? e.t_us - e.slack_us : 0;
  const std::uint64_t a = e.t_us > lo ? e.t_us - lo : 0;
  const std::uint64_t b = s.t_us > e_lo ? s.t_us - e_lo : 0;
  return a > b ? a : b;
}

bool EpochAssembler::age(const Timed& s, Epoch e, double& age_s, std::uint64_t& worst_us) noexcept {
  std::uint32_t stale = 0;
  const bool ok = fresh(s, e, age_s, worst_us, stale);
  counters_.stale += stale;
  return ok;
}

bool EpochAssembler::fresh(const Timed& s, Epoch e, double& age_s, std::uint64_t& worst_us,
                           std::uint32_t& stale) const noexcept {
  if (!s.valid) return false;
  const std::uint64_t worst = worst_age_us(s, e);
  if (worst > cfg_.max_age_us) {
    ++stale;
    return false;
  }
  age_s = rnd::next_up(static_cast<double>(worst) * 1e-6);
  worst_us = worst;
  return true;
}

bool EpochAssembler::own_sensor_prior(std::size_t i, Epoch ep, PoseBox& prior, std::uint32_t& stale) const noexcept {
  const RobotSensorConfig& rc = cfg_.robots[i];
  const RobotState& st = state_[i];
  prior = rc.prior;
  bool consistent = true;
  double dt = 0.0;
  std::uint64_t worst_us = 0;
  if (fresh(st.att, ep, dt, worst_us, stale)) {
    const EulerDrift dr = euler_drift(st.att.pitch, cfg_.max_angular_rate_rps, dt);
    consistent &= prior[pose::kPitch].narrow(widen(st.att.pitch, dr.pitch));
    if (dr.bounded()) {  // else roll and yaw keep the prior (pitch may reach 90 deg)
      const double w = dr.roll_yaw;
      consistent &= prior[pose::kRoll].narrow(widen(st.att.roll, w));
      // Yaw is periodic: the prior and the autopilot's yaw meet modulo 2 pi.
      if (rc.use_yaw) consistent &= narrow_yaw(prior[pose::kYaw], widen(st.att.yaw, w));
    }
  }
  if (fresh(st.alt, ep, dt, worst_us, stale))
    consistent &= prior[pose::kZ].narrow(widen(st.alt.z, rnd::next_up(cfg_.max_vertical_speed_mps * dt)));
  return consistent;
}

std::optional<PoseBox> EpochAssembler::prior_of(std::int32_t robot_id, std::uint64_t t_epoch_us,
                                                std::uint64_t epoch_slack_us) const noexcept {
  const std::optional<std::size_t> i = robot_of_id(robot_id);
  if (!i || *i != cfg_.self_index) return std::nullopt;
  PoseBox prior;
  std::uint32_t stale = 0;
  if (!own_sensor_prior(*i, Epoch{t_epoch_us, epoch_slack_us}, prior, stale)) return std::nullopt;
  return prior;
}

bool EpochAssembler::image_at(const Img& im, Epoch e, bool same_instant, Interval& u, Interval& v) noexcept {
  u = im.u;
  v = im.v;
  if (same_instant) return true;  // the frame of this epoch: exposed at the true epoch instant
  double a = 0.0;
  std::uint64_t worst_us = 0;
  if (!age(im, e, a, worst_us)) return false;
  if (worst_us == 0) return true;  // at its own frame time the interval holds as it is
  const double rate = cfg_.image_rate_px_per_s;
  if (!(rate > 0.0 && std::isfinite(rate))) {
    ++counters_.image_aged;
    return false;
  }
  const double w = rnd::next_up(rate * a);
  u = widen(u, w);
  v = widen(v, w);
  return true;
}

AssembleStatus EpochAssembler::assemble(std::uint64_t t_epoch_us, Problem& out, std::uint64_t epoch_slack_us) noexcept {
  const Epoch ep{t_epoch_us, epoch_slack_us};
  out = scene_;
  ++counters_.epochs;
  bool consistent = true;
  for (std::size_t i = 0; i < cfg_.robots.size(); ++i) {
    const RobotSensorConfig& rc = cfg_.robots[i];
    RobotState& st = state_[i];
    PoseBox prior;
    consistent &= own_sensor_prior(i, ep, prior, counters_.stale);
    double dt = 0.0;
    if (i != cfg_.self_index && consistent) apply_shared(i, ep, prior);
    const std::optional<std::size_t> idx = out.add_robot(rc.robot_id, prior);
    if (!idx) {
      ++counters_.full;
      continue;
    }
    RobotInput& r = out.robots[*idx];
    if (age(st.base, ep, dt))
      r.set_range_to_base(intersect(widen(st.base.r, rnd::next_up(cfg_.max_speed_mps * dt)), Interval(0.0, kInf)));
    // The own frame stamped t_epoch_us, when the epoch window is its exposure window, was
    // taken at the true epoch instant (whichever it is in the window).
    const bool this_frame =
        i == cfg_.self_index && st.img_frame_us == t_epoch_us && epoch_slack_us == cfg_.camera_latency_us;
    for (std::size_t k = 0; k < st.img.size(); ++k) {
      Interval u, v;
      if (!image_at(st.img[k], ep, this_frame, u, v)) continue;
      if (!r.add_image_point(st.img[k].landmark, u, v)) ++counters_.full;
    }
  }
  // Inter-robot ranges: both ends may have measured the pair; both intervals contain
  // the truth, so their intersection does. With outliers allowed (q > 0) two disjoint
  // measurements prove one of them violated, not the epoch: their hull is used, which is
  // violated only when both are, so the problem never counts more violated bounds than
  // the raw measurements have.
  for (std::size_t i = 0; i < cfg_.robots.size(); ++i) {
    for (std::size_t j = i + 1; j < cfg_.robots.size(); ++j) {
      Interval r = Interval::entire();
      Interval either = Interval::empty();
      bool have = false;
      double dt = 0.0;
      const double two_v = 2.0 * cfg_.max_speed_mps;  // both ends move
      if (age(state_[i].peer[j], ep, dt)) {
        const Interval m = widen(state_[i].peer[j].r, rnd::next_up(two_v * dt));
        r = intersect(r, m);
        either = hull(either, m);
        have = true;
      }
      if (age(state_[j].peer[i], ep, dt)) {
        const Interval m = widen(state_[j].peer[i].r, rnd::next_up(two_v * dt));
        r = intersect(r, m);
        either = hull(either, m);
        have = true;
      }
      if (!have) continue;
      if (r.is_empty() && out.solver.max_outliers > 0) r = either;
      r = intersect(r, Interval(0.0, kInf));
      if (r.is_empty()) {
        consistent = false;
        continue;
      }
      if (!out.add_inter_range(cfg_.robots[i].robot_id, cfg_.robots[j].robot_id, r)) ++counters_.full;
    }
  }
  if (!consistent) {
    ++counters_.inconsistent;
    return AssembleStatus::Inconsistent;
  }
  return AssembleStatus::Ok;
}

codec::CoopMessage EpochAssembler::own_message(std::uint64_t t_epoch_us, std::uint16_t seq) noexcept {
  codec::CoopMessage m;
  const RobotSensorConfig& rc = cfg_.robots[cfg_.self_index];
  RobotState& st = state_[cfg_.self_index];
  m.robot_id = static_cast<std::uint8_t>(rc.robot_id);
  m.seq = seq;
  m.t_epoch_us = t_epoch_us;
  m.t_send_us = t_epoch_us;
  for (std::size_t j = 0; j < cfg_.robots.size() && m.echoes.size() < codec::kCoopMaxEchoes; ++j) {
    if (j == cfg_.self_index || !heard_[j].valid) continue;
    (void)m.echoes.push_back(
        {static_cast<std::uint8_t>(cfg_.robots[j].robot_id), heard_[j].seq, heard_[j].t_send_us, heard_[j].t_rx_us});
  }
  const Epoch ep{t_epoch_us, 0};
  auto dt_of = [&](const Timed& t) noexcept {
    // The earliest possible capture: on_coop() adds the team-wide window length back.
    const std::int64_t lo = static_cast<std::int64_t>(t.t_us) - static_cast<std::int64_t>(t.slack_us);
    return static_cast<std::int32_t>(lo - static_cast<std::int64_t>(t_epoch_us));
  };
  double dt = 0.0;
  if (age(st.att, ep, dt)) {
    m.has_attitude = true;
    m.roll_rad = st.att.roll;
    m.pitch_rad = st.att.pitch;
    m.yaw_rad = st.att.yaw;
    m.attitude_dt_us = dt_of(st.att);
  }
  if (age(st.alt, ep, dt)) {
    m.has_altitude = true;
    m.z_m = st.alt.z;
    m.altitude_dt_us = dt_of(st.alt);
  }
  if (age(st.base, ep, dt)) {
    m.has_base_range = true;
    m.base_range_m = st.base.r;
    m.base_range_dt_us = dt_of(st.base);
  }
  for (std::size_t j = 0; j < cfg_.robots.size() && m.ranges.size() < codec::kCoopMaxRanges; ++j) {
    if (j == cfg_.self_index || !age(st.peer[j], ep, dt)) continue;
    (void)m.ranges.push_back({static_cast<std::uint8_t>(cfg_.robots[j].robot_id), st.peer[j].r, dt_of(st.peer[j])});
  }
  // Image points go out as at their frame time, with dt at that time: the receiver widens
  // for the whole age from the frame (widening here as well would count it twice).
  for (std::size_t k = 0; k < st.img.size() && m.image_points.size() < codec::kCoopMaxImagePoints; ++k) {
    Interval u, v;
    if (!image_at(st.img[k], ep, false, u, v)) continue;
    (void)m.image_points.push_back(
        {static_cast<std::uint16_t>(st.img[k].landmark), st.img[k].u, st.img[k].v, dt_of(st.img[k])});
  }
  // The own domain, while young enough for a receiver to use it (dt fits the wire's i32).
  const Shared& od = own_domain_;
  if (cfg_.share_domain && od.valid && worst_age_us(od, ep) <= cfg_.domain_max_age_us &&
      od.slack_us <= 0xFFFF'FFFFull) {
    const std::int64_t lo = static_cast<std::int64_t>(od.t_us - od.slack_us) - static_cast<std::int64_t>(t_epoch_us);
    if (lo >= INT32_MIN && lo <= INT32_MAX) {
      m.domain.dt_us = static_cast<std::int32_t>(lo);
      m.domain.span_us = static_cast<std::uint32_t>(od.slack_us);
      m.domain.status = od.status;
      m.domain.hull = od.hull;
      m.domain.boxes = od.boxes;
      m.has_domain = codec::coop_domain_ok(m.domain);  // else the frame could not be sent at all
    }
  }
  return m;
}

}  // namespace boundloc::pipeline
