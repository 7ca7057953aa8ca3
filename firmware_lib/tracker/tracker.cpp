// SPDX-License-Identifier: Apache-2.0
#include "boundloc/tracker.hpp"

#include <algorithm>
#include <cmath>

#include "boundloc/interval_angle.hpp"

namespace boundloc {

namespace {

/// [-r, r] for r = bound * dt, rounded up.
Interval symmetric(double bound, const Interval& dt_s) noexcept {
  const double r = (Interval(bound) * dt_s).ub();
  return Interval(-r, r);
}

bool motion_ok(const MotionBounds& m) noexcept {
  const auto ok = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!ok(m.max_speed_mps) || !ok(m.max_vertical_speed_mps) || !ok(m.max_yaw_rate_rps)) return false;
  if (m.has_velocity)
    for (std::size_t i = 0; i < 3; ++i)
      if (m.velocity_w_mps[i].is_empty() || m.velocity_w_mps[i].is_unbounded()) return false;
  return true;
}

/// b ∩ c with the yaw of c taken modulo 2 pi, inside b's representation.
XyYawBox meet(const XyYawBox& b, const XyYawBox& c) noexcept {
  XyYawBox r = b;
  if (!r[0].narrow(c[0]) || !r[1].narrow(c[1])) {
    r.set_empty();
    return r;
  }
  r[2] = covers_circle(c[2]) ? b[2] : detail::intersect_in(b[2], c[2]);
  if (r[2].is_empty()) r.set_empty();
  return r;
}

/// 10-bit interleave (Morton order) of three cell indices.
std::uint32_t spread(std::uint32_t v) noexcept {
  v &= 0x3ffu;
  v = (v | (v << 16)) & 0x30000ffu;
  v = (v | (v << 8)) & 0x300f00fu;
  v = (v | (v << 4)) & 0x30c30c3u;
  v = (v | (v << 2)) & 0x9249249u;
  return v;
}

void write_empty(Result& out) noexcept {
  out.status = SolveStatus::Infeasible;
  for (std::size_t r = 0; r < out.robots.size() && r < kMaxRobots; ++r) {
    out.robots[r].hull.set_empty();
    out.robots[r].boxes.clear();
    out.robots[r].refined_valid = false;
  }
}

}  // namespace

const char* to_string(TrackPath p) noexcept {
  switch (p) {
    case TrackPath::Alone: return "alone";
    case TrackPath::Tracked: return "tracked";
    case TrackPath::Violation: return "violation";
    case TrackPath::Infeasible: return "infeasible";
    case TrackPath::InvalidProblem: return "invalid problem";
  }
  return "?";
}

std::size_t merge_boxes(std::span<XyYawBox> boxes, std::size_t n, std::size_t cap) noexcept {
  n = std::min(n, boxes.size());
  if (cap == 0 || n <= cap) return n;
  XyYawBox h = boxes[0];
  for (std::size_t i = 1; i < n; ++i) h.unite(boxes[i]);
  const auto key = [&h](const XyYawBox& b) {
    std::uint32_t k = 0;
    for (std::size_t d = 0; d < 3; ++d) {
      const double w = h[d].diam();
      const double f = w > 0.0 ? (b[d].mid() - h[d].lb()) / w : 0.0;
      const double cell = std::clamp(f * 1023.0, 0.0, 1023.0);
      k |= spread(static_cast<std::uint32_t>(cell)) << d;
    }
    return k;
  };
  std::sort(boxes.begin(), boxes.begin() + static_cast<std::ptrdiff_t>(n),
            [&key](const XyYawBox& a, const XyYawBox& b) { return key(a) < key(b); });
  // Halve by merging Morton neighbours until at most 2 cap remain (<= log2(n) passes),
  // then merge just enough neighbouring pairs.
  while (n > 2 * cap) {
    std::size_t m = 0;
    for (std::size_t i = 0; i < n; i += 2) boxes[m++] = i + 1 < n ? hull(boxes[i], boxes[i + 1]) : boxes[i];
    n = m;
  }
  const std::size_t merges = n - cap;
  std::size_t m = 0;
  for (std::size_t i = 0; i < n;) {
    if (i / 2 < merges && i + 1 < n && (i % 2) == 0) {
      boxes[m++] = hull(boxes[i], boxes[i + 1]);
      i += 2;
    } else {
      boxes[m++] = boxes[i++];
    }
  }
  return m;
}

void Tracker::reset() noexcept {
  for (Track& t : tracks_) t.valid = false;
}

const Track* Tracker::track(std::int32_t id) const noexcept {
  for (const Track& t : tracks_)
    if (t.valid && t.id == id) return &t;
  return nullptr;
}

Track* Tracker::find_or_add(std::int32_t id) noexcept {
  for (Track& t : tracks_)
    if (t.id == id && t.valid) return &t;
  Track* oldest = &tracks_[0];
  for (Track& t : tracks_) {
    if (!t.valid) return &t;
    if (t.t_us < oldest->t_us) oldest = &t;
  }
  return oldest;  // evicting a track loses precision only, never a solution
}

ProblemCheck Tracker::start(std::uint64_t t_us, const Problem& epoch, std::span<const MotionBounds> motion,
                            WorkspaceView ws, const hal::Clock* clock) noexcept {
  carried_.fill(false);
  for (auto& d : dilated_) d.clear();
  check_ = epoch.validate();
  if (check_.ok()) {
    for (std::size_t i = 0; i < motion.size(); ++i)
      if (!motion_ok(motion[i])) {
        check_ = ProblemCheck{ProblemError::BadSettings, ProblemField::Solver, i, std::nullopt};
        break;
      }
  }
  if (!check_.ok()) {
    phase_ = Phase::Invalid;
    return check_;
  }
  work_ = epoch;
  t_us_ = t_us;
  bool violated = false;
  for (std::size_t r = 0; r < work_.robots.size(); ++r) {
    RobotInput& ri = work_.robots[r];
    const MotionBounds* m = nullptr;
    for (const MotionBounds& mb : motion)
      if (mb.id == ri.id) m = &mb;
    Track* t = nullptr;
    for (Track& tr : tracks_)
      if (tr.valid && tr.id == ri.id) t = &tr;
    if (t == nullptr || m == nullptr) continue;
    if (t_us <= t->t_us) {  // time went backwards: the history says nothing here
      t->valid = false;
      continue;
    }
    // Elapsed time, each epoch time known to half a microsecond.
    const double us = static_cast<double>(t_us - t->t_us);
    const Interval dt_s = Interval(std::max(0.0, us - 1.0), us + 1.0) / Interval(1e6);
    Interval dx = symmetric(m->max_speed_mps, dt_s), dy = dx;
    Interval dz = symmetric(m->max_vertical_speed_mps, dt_s);
    const Interval dyaw = symmetric(m->max_yaw_rate_rps, dt_s);
    if (m->has_velocity) {  // both bounds hold, so their intersection does
      dx = intersect(dx, m->velocity_w_mps[0] * dt_s);
      dy = intersect(dy, m->velocity_w_mps[1] * dt_s);
      dz = intersect(dz, m->velocity_w_mps[2] * dt_s);
    }
    XyYawBox h;
    h.set_empty();
    for (const XyYawBox& carried : t->boxes) {  // as many as dilated_[r] holds
      XyYawBox c = carried;
      c[0] = c[0] + dx;
      c[1] = c[1] + dy;
      c[2] = c[2] + dyaw;
      if (c.is_empty()) continue;
      (void)dilated_[r].push_back(c);
      h.unite(c);
    }
    carried_[r] = true;
    PoseBox& pr = ri.prior;
    const Interval z = t->z_m + dz;
    if (dilated_[r].empty() || !pr[pose::kX].narrow(h[0]) || !pr[pose::kY].narrow(h[1]) || !pr[pose::kZ].narrow(z) ||
        !narrow_yaw(pr[pose::kYaw], h[2])) {
      violated = true;
      break;
    }
  }
  // TODO(#13): with solver.max_outliers = q > 0, a violation first tries the q-relaxed epoch
  // inside the carried set before it is reported (here, and in finish() for the solver's).
  if (violated) {
    phase_ = Phase::Violated;
    return check_;
  }
  check_ = solver_.start(work_, ws, clock);
  phase_ = check_.ok() ? Phase::Solving : Phase::Invalid;
  return check_;
}

bool Tracker::step(std::uint64_t n) noexcept { return phase_ == Phase::Solving && solver_.step(n); }

bool Tracker::done() const noexcept { return phase_ != Phase::Solving || solver_.done(); }

void Tracker::filter(Result& out) const noexcept {
  if (out.status == SolveStatus::Infeasible || out.status == SolveStatus::InvalidProblem) return;
  for (std::size_t r = 0; r < out.robots.size() && r < kMaxRobots; ++r) {
    if (!carried_[r]) continue;
    RobotResult& rr = out.robots[r];
    // Keep of each box the hull of its parts inside the dilated carried boxes: the truth
    // lies in one of each, so in one kept part.
    std::size_t kept = 0;
    XyYawBox h;
    h.set_empty();
    for (std::size_t b = 0; b < rr.boxes.size() && b < kMaxSubpavingBoxes; ++b) {
      XyYawBox acc;
      acc.set_empty();
      for (const XyYawBox& d : dilated_[r]) acc.unite(meet(rr.boxes[b], d));
      if (acc.is_empty()) continue;
      rr.boxes[kept++] = acc;
      h.unite(acc);
    }
    (void)rr.boxes.resize(kept);  // fewer: always fits
    if (kept == 0) {
      rr.hull.set_empty();
      rr.refined_valid = false;
      continue;
    }
    // The kept boxes lie in the old ones, so their hull in the hull (the boxes' yaw are
    // stated in the hull's representation); a component is replaced only when it does.
    for (std::size_t c = 0; c < 3; ++c) {
      const std::size_t k = c == 2 ? pose::kYaw : c;
      if (h[c].is_subset(rr.hull[k])) rr.hull[k] = h[c];
    }
    for (std::size_t k = 0; k < 6; ++k) rr.center[k] = rr.hull[k].mid();
    rr.yaw_ambiguous = rr.hull[pose::kYaw].diam() > kYawAmbiguousRad;
    if (!contains_pose(rr.hull, rr.refined) || rr.yaw_ambiguous) {
      rr.refined = rr.center;
      rr.refined_valid = false;
    }
  }
}

void Tracker::current_enclosure(Result& out) const noexcept {
  if (phase_ == Phase::Solving) {
    solver_.current_enclosure(out);
    filter(out);
    return;
  }
  (void)out.robots.resize(work_.robots.size());  // the same capacity
  for (std::size_t r = 0; r < work_.robots.size(); ++r) out.robots[r].id = work_.robots[r].id;
  if (phase_ == Phase::Violated) write_empty(out);
}

TrackPath Tracker::finish(Result& out) noexcept {
  const Phase ph = phase_;
  phase_ = Phase::Done;
  if (ph == Phase::Invalid || ph == Phase::Idle || ph == Phase::Done) {
    out.status = SolveStatus::InvalidProblem;
    out.robots.clear();
    out.check = check_;
    return TrackPath::InvalidProblem;
  }
  ++stats_.epochs;
  bool any_carried = false;
  for (std::size_t r = 0; r < work_.robots.size(); ++r) any_carried = any_carried || carried_[r];
  bool violated = ph == Phase::Violated;
  if (!violated) {
    solver_.finish(out);
    filter(out);
    if (out.status == SolveStatus::Infeasible) {
      violated = any_carried;
      if (!violated) {
        reset();
        return TrackPath::Infeasible;
      }
    }
    for (std::size_t r = 0; r < out.robots.size() && r < kMaxRobots; ++r)
      violated = violated || out.robots[r].boxes.size() == 0;
  } else {
    out.stats = SolveStats{};
    out.check = check_;
    (void)out.robots.resize(work_.robots.size());  // the same capacity
    for (std::size_t r = 0; r < work_.robots.size(); ++r) out.robots[r].id = work_.robots[r].id;
  }
  if (violated) {
    write_empty(out);
    ++stats_.violations;
    reset();
    return TrackPath::Violation;
  }
  for (std::size_t r = 0; r < out.robots.size() && r < kMaxRobots; ++r) {
    const RobotResult& rr = out.robots[r];
    Track* t = find_or_add(rr.id);
    t->id = rr.id;
    t->valid = true;
    t->t_us = t_us_;
    t->z_m = rr.hull[pose::kZ];
    std::size_t n = 0;
    for (std::size_t b = 0; b < rr.boxes.size() && b < kMaxSubpavingBoxes; ++b) scratch_[n++] = rr.boxes[b];
    const std::size_t m = merge_boxes(scratch_, n, kMaxTrackBoxes);
    stats_.boxes_merged += n - m;
    t->boxes.clear();
    for (std::size_t b = 0; b < m && b < kMaxTrackBoxes; ++b) (void)t->boxes.push_back(scratch_[b]);
  }
  if (any_carried) ++stats_.tracked;
  return any_carried ? TrackPath::Tracked : TrackPath::Alone;
}

TrackPath Tracker::solve(std::uint64_t t_us, const Problem& epoch, std::span<const MotionBounds> motion,
                         WorkspaceView ws, const hal::Clock* clock, Result& out) noexcept {
  if (!start(t_us, epoch, motion, ws, clock).ok()) return finish(out);
  // Bounded: the solver's budget and capacities end the search.
  while (step(256)) {}
  return finish(out);
}

}  // namespace boundloc
