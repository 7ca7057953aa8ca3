// SPDX-License-Identifier: Apache-2.0
#include "boundloc/tracker.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "boundloc/interval_angle.hpp"

namespace boundloc {

namespace {

/// Seeds per side of the grid over a carried set (grid_seeds()).
constexpr std::size_t kSeedGrid = 4;

/// [-r, r] for r = bound * dt, rounded up.
Interval symmetric(double bound, const Interval& dt_s) noexcept {
  const double r = (Interval(bound) * dt_s).mag();  // dt_s may reach below 0 (overlapping windows)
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

/// 10-bit interleave (Morton order) of three cell indices.
std::uint32_t spread(std::uint32_t v) noexcept {
  v &= 0x3ffu;
  v = (v | (v << 16)) & 0x30000ffu;
  v = (v | (v << 8)) & 0x300f00fu;
  v = (v | (v << 4)) & 0x30c30c3u;
  v = (v | (v << 2)) & 0x9249249u;
  return v;
}

/// A box's Morton key and its index before the sort (merge_boxes()).
struct KeyIndex {
  std::uint32_t key;
  std::uint32_t index;
};

/// boxes[i] = (boxes before)[ki[i].index] for i < n, in place by following each cycle of
/// the permutation (n moves and one box of storage); ki's indices are spent.
void permute(std::span<XyYawBox> boxes, std::span<KeyIndex> ki, std::size_t n) noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    if (ki[i].index == i) continue;
    const XyYawBox first = boxes[i];
    std::size_t j = i;
    for (;;) {  // each step places one box: at most n steps over all cycles
      const std::size_t k = ki[j].index;
      ki[j].index = static_cast<std::uint32_t>(j);
      if (k == i) {
        boxes[j] = first;
        break;
      }
      boxes[j] = boxes[k];
      j = k;
    }
  }
}

/// The union of boxes (yaw in one representation) as disjoint seeds: their (x, y) hull cut
/// into a kSeedGrid x kSeedGrid grid, each cell holding the hull of the boxes' parts in it
/// (none when no box meets it). Every point of every box lies in one seed; neighbouring
/// cells share only their edge, so the search does not visit a region twice.
std::size_t grid_seeds(std::span<const XyYawBox> boxes, std::span<XyYawBox> cells) noexcept {
  XyYawBox h;
  h.set_empty();
  for (const XyYawBox& b : boxes) h.unite(b);
  if (h.is_empty()) return 0;
  const auto edge = [](const Interval& a, std::size_t i) {  // a point on a's bound at i = 0, kSeedGrid
    if (i == 0) return a.lb();
    if (i == kSeedGrid) return a.ub();
    return a.lb() + (a.ub() - a.lb()) * static_cast<double>(i) / static_cast<double>(kSeedGrid);
  };
  std::size_t n = 0;
  for (std::size_t i = 0; i < kSeedGrid; ++i)
    for (std::size_t j = 0; j < kSeedGrid && n < cells.size(); ++j) {
      const Interval cx(edge(h[0], i), edge(h[0], i + 1)), cy(edge(h[1], j), edge(h[1], j + 1));
      XyYawBox acc;
      acc.set_empty();
      for (const XyYawBox& b : boxes) {
        XyYawBox c = b;
        if (c[0].narrow(cx) && c[1].narrow(cy)) acc.unite(c);
      }
      if (!acc.is_empty()) cells[n++] = acc;
    }
  return n;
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
    case TrackPath::Relaxed: return "relaxed";
    case TrackPath::Reinit: return "reinit";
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
  const double hw[3] = {h[0].diam(), h[1].diam(), h[2].diam()};  // once, not per comparison
  const auto key = [&h, &hw](const XyYawBox& b) {
    std::uint32_t k = 0;
    for (std::size_t d = 0; d < 3; ++d) {
      const double w = hw[d];
      const double f = w > 0.0 ? (b[d].mid() - h[d].lb()) / w : 0.0;
      const double cell = std::clamp(f * 1023.0, 0.0, 1023.0);
      k |= spread(static_cast<std::uint32_t>(cell)) << d;
    }
    return k;
  };
  if (n <= kMaxSubpavingBoxes) {
    // Each key once: the (key, index) pairs sorted by key. std::sort's moves follow only
    // its comparisons' outcomes, which are those of sorting the boxes by key (ties too), so
    // the boxes then take the same order, by the pairs' permutation.
    std::array<KeyIndex, kMaxSubpavingBoxes> ki;  // 4 KiB of stack
    for (std::size_t i = 0; i < n; ++i) ki[i] = KeyIndex{key(boxes[i]), static_cast<std::uint32_t>(i)};
    std::sort(ki.begin(), ki.begin() + static_cast<std::ptrdiff_t>(n),
              [](const KeyIndex& a, const KeyIndex& b) { return a.key < b.key; });
    permute(boxes, ki, n);
  } else {
    std::sort(boxes.begin(), boxes.begin() + static_cast<std::ptrdiff_t>(n),
              [&key](const XyYawBox& a, const XyYawBox& b) { return key(a) < key(b); });
  }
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

void Tracker::set_policy(ViolationPolicy p) noexcept { policy_ = p; }

ProblemCheck Tracker::start(std::uint64_t t_us, const Problem& epoch, std::span<const MotionBounds> motion,
                            WorkspaceView ws, const hal::Clock* clock, std::uint64_t t_window_us) noexcept {
  carried_.fill(false);
  seeds_.fill(RobotSeed{});
  violated_ = false;
  epoch_ = &epoch;
  ws_ = ws;
  clock_ = clock;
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
  t_us_ = t_us;
  t_window_us_ = t_window_us;
  bool any_carried = false;
  for (std::size_t r = 0; r < epoch.robots.size(); ++r) {
    const RobotInput& ri = epoch.robots[r];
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
    // Elapsed time between the two instants, each in its window [t - window, t] (each end
    // known to half a microsecond).
    const double us = static_cast<double>(t_us - t->t_us);
    const Interval dt_s =
        Interval(us - static_cast<double>(t_window_us) - 1.0, us + static_cast<double>(t->window_us) + 1.0) /
        Interval(1e6);
    Interval dx = symmetric(m->max_speed_mps, dt_s), dy = dx;
    Interval dz = symmetric(m->max_vertical_speed_mps, dt_s);
    const Interval dyaw = symmetric(m->max_yaw_rate_rps, dt_s);
    if (m->has_velocity) {  // both bounds hold, so their intersection does
      dx = intersect(dx, m->velocity_w_mps[0] * dt_s);
      dy = intersect(dy, m->velocity_w_mps[1] * dt_s);
      dz = intersect(dz, m->velocity_w_mps[2] * dt_s);
    }
    // The seeds: each carried box dilated, in the prior's other components (the solver
    // cuts them to the prior).
    const Interval z = t->z_m + dz;
    std::size_t n = 0;
    for (std::size_t b = 0; b < t->boxes.size(); ++b) {
      XyYawBox c = t->boxes[b];
      c[0] = c[0] + dx;
      c[1] = c[1] + dy;
      c[2] = c[2] + dyaw;
      if (!c.is_empty()) dilated_[n++] = c;
    }
    n = grid_seeds(std::span<const XyYawBox>(dilated_.data(), n), cells_);
    for (std::size_t b = 0; b < n; ++b) {
      PoseBox c = ri.prior;
      c[pose::kX] = cells_[b][0];
      c[pose::kY] = cells_[b][1];
      c[pose::kZ] = z;
      // A yaw around the whole circle as [-pi, pi], not wider with every epoch.
      c[pose::kYaw] = covers_circle(cells_[b][2]) ? canonical_yaw(cells_[b][2]) : cells_[b][2];
      seed_boxes_[r][b] = c;
    }
    seeds_[r] = RobotSeed{true, std::span<const PoseBox>(seed_boxes_[r].data(), n), true};
    carried_[r] = true;
    any_carried = true;
  }
  const std::uint8_t q = epoch.solver.max_outliers;
  attempt_ = !any_carried                                   ? Attempt::Alone
             : policy_ == ViolationPolicy::Recover && q > 0 ? Attempt::Relaxed
                                                            : Attempt::Tracked;
  phase_ = Phase::Solving;
  begin_attempt();
  return check_;
}

void Tracker::begin_attempt() noexcept {
  const std::span<const RobotSeed> seeds(seeds_.data(), epoch_->robots.size());
  switch (attempt_) {
    case Attempt::Tracked:
    case Attempt::Relaxed: (void)solver_.start(*epoch_, seeds, ws_, clock_); break;
    case Attempt::Alone:
    case Attempt::Reinit: (void)solver_.start(*epoch_, ws_, clock_); break;
  }
  settle();
}

void Tracker::settle() noexcept {
  // At most one move (Tracked or Relaxed -> Reinit), a new solver start.
  if (!solver_.done() || solver_.status() != SolveStatus::Infeasible) return;
  if (policy_ != ViolationPolicy::Recover) return;
  if (attempt_ == Attempt::Tracked || attempt_ == Attempt::Relaxed) {
    violated_ = true;
    attempt_ = Attempt::Reinit;
    begin_attempt();
  }
}

bool Tracker::step(std::uint64_t n) noexcept {
  if (phase_ != Phase::Solving) return false;
  const bool more = solver_.step(n);
  if (!more) settle();
  return !solver_.done();
}

bool Tracker::done() const noexcept { return phase_ != Phase::Solving || solver_.done(); }

void Tracker::current_enclosure(Result& out) const noexcept {
  if (phase_ == Phase::Solving) {
    solver_.current_enclosure(out);
    return;
  }
  out.robots.clear();
  out.status = SolveStatus::InvalidProblem;
}

TrackPath Tracker::finish(Result& out) noexcept {
  const Phase ph = phase_;
  phase_ = Phase::Done;
  if (ph != Phase::Solving) {
    out.status = SolveStatus::InvalidProblem;
    out.robots.clear();
    out.check = check_;
    return TrackPath::InvalidProblem;
  }
  ++stats_.epochs;
  solver_.finish(out);
  out.check = check_;
  const bool infeasible = out.status == SolveStatus::Infeasible;
  if (violated_) ++stats_.violations;
  TrackPath path = TrackPath::Alone;
  switch (attempt_) {
    case Attempt::Alone: path = infeasible ? TrackPath::Infeasible : TrackPath::Alone; break;
    case Attempt::Tracked:
      if (infeasible) {  // ViolationPolicy::ReportEmpty (Recover moved on)
        ++stats_.violations;
        write_empty(out);
        path = TrackPath::Violation;
      } else {
        path = TrackPath::Tracked;
      }
      break;
    case Attempt::Relaxed: path = TrackPath::Relaxed; break;  // feasible (else Reinit)
    case Attempt::Reinit: path = infeasible ? TrackPath::Infeasible : TrackPath::Reinit; break;
  }
  if (path == TrackPath::Tracked) ++stats_.tracked;
  if (path == TrackPath::Relaxed) ++stats_.relaxed;
  if (path == TrackPath::Reinit) ++stats_.reinit;
  if (infeasible || path == TrackPath::Reinit) reset();
  if (infeasible) return path;
  for (std::size_t r = 0; r < out.robots.size(); ++r) {
    const RobotResult& rr = out.robots[r];
    Track* t = find_or_add(rr.id);
    t->id = rr.id;
    t->valid = true;
    t->t_us = t_us_;
    t->window_us = t_window_us_;
    t->z_m = rr.hull[pose::kZ];
    std::size_t n = 0;
    for (std::size_t b = 0; b < rr.boxes.size() && b < kMaxSubpavingBoxes; ++b) scratch_[n++] = rr.boxes[b];
    const std::size_t m = merge_boxes(scratch_, n, kMaxTrackBoxes);
    stats_.boxes_merged += n - m;
    (void)t->boxes.resize(m);  // m <= kMaxTrackBoxes, the capacity
    for (std::size_t b = 0; b < m; ++b) t->boxes[b] = scratch_[b];
  }
  return path;
}

TrackPath Tracker::solve(std::uint64_t t_us, const Problem& epoch, std::span<const MotionBounds> motion,
                         WorkspaceView ws, const hal::Clock* clock, Result& out, std::uint64_t t_window_us) noexcept {
  if (!start(t_us, epoch, motion, ws, clock, t_window_us).ok()) return finish(out);
  // Bounded: the solver's budget and capacities end each of at most three attempts.
  while (step(256)) {}
  return finish(out);
}

}  // namespace boundloc
