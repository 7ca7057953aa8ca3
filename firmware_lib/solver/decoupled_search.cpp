// SPDX-License-Identifier: Apache-2.0
// The decoupled search (the Solver's default).
//
// Each robot gets its own SIVIA over (x, y, yaw); z, roll and pitch are contracted but
// never bisected (they are measured). While robot r is searched, each inter-robot range
// is contracted against the other robot's current enclosure (hull of its accepted and
// pending boxes, updated every kRefreshBoxes of its boxes and when its stack runs empty),
// which holds that robot's true position, so no solution of the joint CSP is lost.
//
// Order of work (any-time quality, issue 15): the robots take turns, those with more
// image points first, each turn 1 + the robot's image points boxes (a robot that sees more
// finishes sooner and its tight enclosure then helps the others through the range links),
// so that at any stop every robot has had its share of the budget. Within a robot the widest pending box (largest side in epsilon units) goes
// next: the stack is a binary max-heap, so the coarse boxes that set the hull are refined
// first. A breadth-like frontier outgrows a fixed stack, so when the heap reaches
// kStackCapacity - kDiveReserve boxes the narrowest of its leaves is searched depth-first
// above it (a dive of at most about log2(width / epsilon) boxes per side) before the
// heap resumes. The order changes which boxes are processed when, never which are kept.
// After all searches, a coupling pass
// re-contracts every accepted box against the others' new enclosures, repeated until no
// enclosure shrinks by more than the stopping ratio (at most kMaxCouplingRounds rounds).
//
// Bisection direction: the widest of x, y, yaw measured in units of their epsilon
// (width / epsilon_m, width / epsilon_yaw_rad), split at the midpoint. Yaw is not
// bisected for a robot without image points, and nothing is bisected for a robot
// without any constraint: no constraint depends on those variables, so splitting
// them cannot remove anything, only multiply boxes.
//
// With solver.max_outliers = q > 0 every contraction is ctc_robot()'s q-relaxed one and
// each robot counts its own violated measurements (its links against the teammates'
// enclosures, which hold every teammate pose of the relaxed set): a box goes only when
// more than q of the robot's measurements are proved violated in it. A team pose
// violating at most q measurements violates at most q of each robot's, so nothing of the
// relaxed set is lost (more may be kept). The links-only shortcut of the coupling pass
// and the chain polish hold every measurement, so they are off then.
#include <algorithm>
#include <utility>

#include "boundloc/solver.hpp"

namespace boundloc {

namespace {

/// Rounds of the chain contractor over all image points in the polish of a small set.
constexpr int kPolishRounds = 2;
/// Stack entries kept free for a depth-first dive (see the file comment).
constexpr std::size_t kDiveReserve = kStackCapacity / 4;
/// A robot's enclosure is recomputed after this many of its boxes (O(boxes) each time).
constexpr std::uint32_t kRefreshBoxes = 8;

/// The heap's order: the largest side in epsilon units (yaw only when it is bisected).
class NarrowerThan {
 public:
  NarrowerThan(const SolverSettings& s, bool yaw) noexcept
      : per_m_(1.0 / s.epsilon_m), per_rad_(yaw ? 1.0 / s.epsilon_yaw_rad : 0.0) {}
  /// Plain double, widths unrounded: only the order of work depends on it.
  [[nodiscard]] double key(const PoseBox& b) const noexcept {
    const double wx = b[pose::kX].ub() - b[pose::kX].lb(), wy = b[pose::kY].ub() - b[pose::kY].lb();
    return std::max(std::max(wx, wy) * per_m_, (b[pose::kYaw].ub() - b[pose::kYaw].lb()) * per_rad_);
  }
  bool operator()(const PoseBox& a, const PoseBox& b) const noexcept { return key(a) < key(b); }

 private:
  double per_m_, per_rad_;  // the epsilons' inverses (0: yaw not bisected)
};

/// The robot's own image points through the chain contractor; false when b is proved empty.
bool chain_all(const RobotModel& m, PoseBox& b, SolveStats& stats) noexcept {
  bool ok = true;
  for (std::size_t o = 0; ok && o < m.obs.size(); ++o) {
    Box3 l = m.obs[o].l_w;
    ++stats.contractor_calls;
    ok = ctc_projection_chain(b, l, m.obs[o], m.rc, m.tc);
  }
  return ok;
}

/// Takes one box from robot r's stack: contracts it, then accepts, bisects or drops it.
void process_box(const SearchContext& c, std::size_t r) noexcept {
  RobotWork& w = c.ws.robots[r];
  const SolverSettings& s = c.problem->solver;
  PoseBox b = w.stack.back();
  w.stack.pop_back();
  ++c.stats->boxes_processed;
  // A filtered robot (RobotSeed::filter) keeps only boxes meeting its seeds, before and
  // after the contraction; the others are the same search as alone.
  if (!c.meets_filter(r, b) || !c.contract_in_team(r, b) || !c.meets_filter(r, b)) return;
  if (c.is_small(r, b)) {
    // chain_all() holds every image point: not with outliers allowed.
    if (s.polish_accepted && s.max_outliers == 0 && s.projection == ProjectionContractor::Polar &&
        !chain_all(w.model, b, *c.stats))
      return;
    c.accept(r, b);
    return;
  }
  if (w.stack.size() + 2 > kStackCapacity) {  // keep the box whole rather than lose it
    w.kept_whole = true;
    c.accept(r, b);
    return;
  }
  const std::size_t k = c.choose_bisection(r, b);
  const std::size_t n = w.stack.size();
  (void)w.stack.resize(n + 2);  // fits: checked above
  b.bisect(k, w.stack[n], w.stack[n + 1]);
}

/// Passes each accepted box of robot r through ctc (which narrows it, or returns false to
/// drop it), then updates the robot's enclosure; false when it is empty.
template <class Ctc>
bool recontract_accepted(const SearchContext& c, std::size_t r, Ctc ctc) noexcept {
  RobotWork& w = c.ws.robots[r];
  std::size_t i = 0;
  while (i < w.accepted.size()) {  // at most accepted.size() iterations: each removes or advances
    PoseBox b = w.accepted[i];
    if (ctc(b)) {
      w.accepted[i++] = b;
    } else {
      w.accepted[i] = w.accepted.back();
      w.accepted.pop_back();
    }
  }
  c.update_enclosure(r);
  return !w.enclosure.is_empty();
}

}  // namespace

void DecoupledSearch::start(const SearchContext& c) noexcept {
  stage_ = Stage::Robots;
  order_pos_ = 0;
  for (std::size_t r = 0; r < c.n_robots; ++r) {
    order_[r] = static_cast<std::uint8_t>(r);
    RobotWork& w = c.ws.robots[r];
    if (w.stack.empty()) (void)w.stack.push_back(w.enclosure);  // else seeded: Solver::start() stacked the seeds
    std::make_heap(w.stack.begin(), w.stack.end(), NarrowerThan(c.problem->solver, w.model.yaw_constrained()));
    heap_size_[r] = w.stack.size();
    searching_[r] = true;
    since_refresh_[r] = 0;
    accepted_hull_[r].set_empty();
  }
  // More image points first, then robots with a base range. Insertion sort: stable,
  // no temporary buffer (std::stable_sort allocates).
  auto before = [&c](std::uint8_t a, std::uint8_t b) {
    const RobotModel& ma = c.ws.robots[a].model;
    const RobotModel& mb = c.ws.robots[b].model;
    if (ma.obs.size() != mb.obs.size()) return ma.obs.size() > mb.obs.size();
    return ma.has_base && !mb.has_base;
  };
  for (std::size_t i = 1; i < c.n_robots; ++i)
    for (std::size_t j = i; j > 0 && before(order_[j], order_[j - 1]); --j) std::swap(order_[j], order_[j - 1]);
}

SearchStrategy::Progress DecoupledSearch::advance(const SearchContext& c) noexcept {
  switch (stage_) {
    case Stage::Robots: return search_robot(c);
    case Stage::Couple: {
      bool any_link = false;
      for (std::size_t r = 0; r < c.n_robots; ++r) any_link = any_link || c.ws.robots[r].model.links.size() > 0;
      const bool again = any_link && couple_pass(c);
      for (std::size_t r = 0; r < c.n_robots; ++r)
        if (c.ws.robots[r].enclosure.is_empty()) return Progress::Infeasible;
      if (again) return Progress::Box;
      return polish_small_sets(c) ? Progress::Searched : Progress::Infeasible;
    }
  }
  return Progress::Infeasible;
}

SearchStrategy::Progress DecoupledSearch::search_robot(const SearchContext& c) noexcept {
  for (std::size_t i = 0; i < c.n_robots; ++i) {  // the next robot still searched, in turn
    const std::size_t r = order_[order_pos_];
    if (++turn_boxes_ >= 1 + c.ws.robots[r].model.obs.size() || !searching_[r]) {
      order_pos_ = order_pos_ + 1 == c.n_robots ? 0 : order_pos_ + 1;
      turn_boxes_ = 0;
    }
    if (!searching_[r]) continue;
    RobotWork& w = c.ws.robots[r];
    if (!w.stack.empty()) {
      next_box(c, r);
      return Progress::Box;
    }
    searching_[r] = false;
    c.update_enclosure(r);
    return w.enclosure.is_empty() ? Progress::Infeasible : Progress::Moved;
  }
  stage_ = Stage::Couple;
  return Progress::Moved;
}

void DecoupledSearch::next_box(const SearchContext& c, std::size_t r) noexcept {
  RobotWork& w = c.ws.robots[r];
  std::size_t& h = heap_size_[r];
  const NarrowerThan less(c.problem->solver, w.model.yaw_constrained());
  PoseBox* const heap = w.stack.begin();
  // The box to process goes to the top of the stack, just above the heap, where
  // process_box() takes it and puts its halves.
  bool into_heap = false;
  if (w.stack.size() == h) {
    if (h + kDiveReserve >= kStackCapacity) {
      // A dive into the narrowest leaf (the narrowest box is a leaf of a max-heap).
      std::size_t m = h > 16 ? h - 16 : h / 2;
      double km = less.key(heap[m]);
      for (std::size_t i = m + 1; i < h; ++i) {  // at most h / 2 + 1 keys
        const double k = less.key(heap[i]);
        if (k < km) {
          km = k;
          m = i;
        }
      }
      std::swap(heap[m], heap[h - 1]);
      --h;
      if (m < h) std::push_heap(heap, heap + m + 1, less);  // the last leaf, moved into m, sifts up
    } else {
      std::pop_heap(heap, heap + h, less);
      --h;
      into_heap = true;
    }
  }
  const std::size_t n_accepted = w.accepted.size();
  process_box(c, r);
  if (w.accepted.size() > n_accepted) accepted_hull_[r].unite(w.accepted.back());
  while (into_heap && h < w.stack.size()) std::push_heap(heap, heap + ++h, less);  // at most 2 halves
  // During the search the enclosure is read by teammates (range links) and by epsilon_rel;
  // refreshed every kRefreshBoxes boxes, or a quarter of the stack's size: at most 4 unions per box.
  const bool read = w.model.links.size() > 0 || c.problem->solver.epsilon_rel > 0.0;
  if (!read || ++since_refresh_[r] < std::max<std::size_t>(kRefreshBoxes, w.stack.size() / 4)) return;
  since_refresh_[r] = 0;
  if (w.merged || !w.filter.empty()) {  // a merge grew a box, or boxes are cut to the filter: recomputed
    c.update_enclosure(r);
    return;
  }
  PoseBox e = accepted_hull_[r];
  for (const PoseBox& p : w.stack) e.unite(p);  // at most kStackCapacity boxes
  w.enclosure = e;
}

bool DecoupledSearch::couple_pass(const SearchContext& c) noexcept {
  const SolverSettings& s = c.problem->solver;
  double max_shrink = 0.0;
  for (std::size_t r = 0; r < c.n_robots; ++r) {
    RobotWork& w = c.ws.robots[r];
    if (w.model.links.size() == 0) continue;
    const NormalisedWidths before = NormalisedWidths::of(w.enclosure, s);
    const bool kept = recontract_accepted(c, r, [&](PoseBox& b) {
      ++c.stats->boxes_processed;
      if (s.max_outliers > 0) return c.contract_in_team(r, b);  // the links alone hold no more
      // The box is already a fixpoint of the robot's own constraints: contract with the
      // range links first and run the full propagation only when they changed it.
      const PoseBox b0 = b;
      bool ok = true;
      for (std::size_t k = 0; ok && k < w.model.links.size(); ++k) {
        Box3 q = position_of(c.ws.robots[w.model.links[k].other].enclosure);
        ++c.stats->contractor_calls;
        ok = ctc_range(b[pose::kX], b[pose::kY], b[pose::kZ], q, w.model.links[k].range_m);
      }
      return ok && (b == b0 || c.contract_in_team(r, b));
    });
    if (!kept) return false;
    max_shrink = std::max(max_shrink, before.shrink_to(NormalisedWidths::of(w.enclosure, s)));
  }
  ++c.stats->coupling_rounds;
  return max_shrink >= s.stop_ratio && c.stats->coupling_rounds < static_cast<std::uint32_t>(kMaxCouplingRounds);
}

bool DecoupledSearch::polish_small_sets(const SearchContext& c) noexcept {
  // A solution set of a few boxes is the usual sign of a violated bound: the polar
  // contractor relaxes roll and pitch per image point, the chain contractor couples
  // them through all image points and can prove such boxes empty. Cheap: at most
  // kPolishMaxBoxes boxes per robot.
  const SolverSettings& s = c.problem->solver;
  if (s.polish_accepted || s.projection != ProjectionContractor::Polar || s.max_outliers > 0) return true;
  for (std::size_t r = 0; r < c.n_robots; ++r) {
    RobotWork& w = c.ws.robots[r];
    if (w.accepted.size() > kPolishMaxBoxes || !w.stack.empty()) continue;
    const bool kept = recontract_accepted(c, r, [&](PoseBox& b) {
      bool ok = true;
      for (int round = 0; ok && round < kPolishRounds; ++round) ok = chain_all(w.model, b, *c.stats);
      return ok;
    });
    if (!kept) return false;
  }
  return true;
}

}  // namespace boundloc
