// SPDX-License-Identifier: Apache-2.0
// The Solver: the any-time frame around a search strategy (DecoupledSearch by default,
// JointSearch for the paper's joint reference). start() contracts the priors together,
// step() hands out bounded units of work and checks the budgets between them,
// current_enclosure() and finish() turn the workspace into a Result. The strategies
// are in decoupled_search.cpp and joint_search.cpp.
#include "boundloc/solver.hpp"

#include <algorithm>
#include <cmath>

#include "boundloc/assert.hpp"
#include "boundloc/estimate.hpp"
#include "boundloc/interval_angle.hpp"
#include "boundloc/interval_elem.hpp"

namespace boundloc {

const char* to_string(SolveStatus s) noexcept {
  switch (s) {
    case SolveStatus::Running: return "running";
    case SolveStatus::Complete: return "complete";
    case SolveStatus::BudgetExhausted: return "budget_exhausted";
    case SolveStatus::DeadlineReached: return "deadline_reached";
    case SolveStatus::CapacityReached: return "capacity_reached";
    case SolveStatus::Infeasible: return "infeasible";
    case SolveStatus::InvalidProblem: return "invalid_problem";
  }
  return "?";
}

namespace {

/// Added to each normalised side before the volume is taken, so that flat boxes (a side
/// of width 0) still compare by their other sides.
constexpr double kMergeSideFloor = 1e-9;
/// Boxes per step() call in solve().
constexpr std::uint64_t kSolveStepBoxes = 1024;
/// Refinement sweeps when robots are linked by ranges (each sees the others' estimates).
constexpr int kLinkedRefineSweeps = 2;

XyYawBox xy_yaw_of(const PoseBox& b) noexcept {
  return XyYawBox(std::array<Interval, 3>{b[pose::kX], b[pose::kY], b[pose::kYaw]});
}

/// Widths of the x, y and yaw sides of a pose box or an (x, y, yaw) box, in plain double
/// (the merge choice is a heuristic: it needs no rounding direction, and a full subpaving
/// scans every stored box per accept, so this runs kMaxSubpavingBoxes times per box).
template <std::size_t N>
void xy_yaw_sides(const Box<N>& b, double lo[3], double hi[3]) noexcept {
  constexpr std::size_t k[3] = {N == 6 ? pose::kX : 0u, N == 6 ? pose::kY : 1u, N == 6 ? pose::kYaw : 2u};
  for (std::size_t i = 0; i < 3; ++i) {
    lo[i] = b[k[i]].lb();
    hi[i] = b[k[i]].ub();
  }
}

/// Hull volume growth (normalised units) of merging the box with sides [blo, bhi] into the
/// box with sides [alo, ahi]; inv_scale holds 1 / epsilon per side.
double merge_cost(const double alo[3], const double ahi[3], const double blo[3], const double bhi[3],
                  const double inv_scale[3]) noexcept {
  double va = 1.0, vh = 1.0;
  for (std::size_t i = 0; i < 3; ++i) {
    va *= (ahi[i] - alo[i]) * inv_scale[i] + kMergeSideFloor;
    vh *= (std::max(ahi[i], bhi[i]) - std::min(alo[i], blo[i])) * inv_scale[i] + kMergeSideFloor;
  }
  return vh - va;
}

template <std::size_t N>
void push_merge(StaticVector<Box<N>, kMaxSubpavingBoxes>& arr, const Box<N>& b, bool& merged,
                const double scale[3]) noexcept {
  if (arr.push_back(b)) return;
  // Full: merge into the box whose hull grows least (coarser, nothing dropped).
  const double inv_scale[3] = {1.0 / scale[0], 1.0 / scale[1], 1.0 / scale[2]};
  double blo[3], bhi[3];
  xy_yaw_sides(b, blo, bhi);
  std::size_t best = 0;
  double best_cost = kInf;
  for (std::size_t i = 0; i < arr.size(); ++i) {
    double alo[3], ahi[3];
    xy_yaw_sides(arr[i], alo, ahi);
    const double cost = merge_cost(alo, ahi, blo, bhi, inv_scale);
    if (cost < best_cost) {
      best_cost = cost;
      best = i;
    }
  }
  arr[best].unite(b);
  merged = true;
}

/// Whole-turn shifts that put the yaw of a robot's boxes on the smallest arc of the
/// circle holding them all (the circle minus the largest gap between them), in the
/// representation whose midpoint is nearest 0. The gap is found on a map of kBins bins,
/// so the arc is the smallest to within two bins; the shifts themselves are rounded
/// outward by the caller (shift_turns), so every box keeps every yaw it held.
class YawArc {
 public:
  static constexpr int kBins = 256;
  /// Marks the bins that the arc a touches (plain double: only the choice of arc).
  void add(const Interval& a) noexcept {
    if (a.is_empty()) return;
    if (!(a.diam() < kTau - 2.0 * kBin)) {
      full_ = true;
      return;
    }
    const double t = a.lb() / kTau - std::floor(a.lb() / kTau);  // in [0, 1]
    const int first = std::clamp(static_cast<int>(t * kBins), 0, kBins - 1);
    const int n = static_cast<int>(std::ceil(a.diam() / kBin)) + 1;  // one bin more: generous
    for (int i = 0; i <= n && i < kBins; ++i) mark((first + i) % kBins);
  }
  /// Chooses the cut in the middle of the longest run of empty bins; false when every
  /// bin is marked (the boxes then keep their representation).
  bool choose() noexcept {
    if (full_) return false;
    int best_len = 0, best_start = 0;
    for (int s = 0; s < kBins; ++s) {  // each run is walked once: at most 2 kBins steps
      if (is_marked(s) || !is_marked((s + kBins - 1) % kBins)) continue;
      int len = 0;
      while (len < kBins && !is_marked((s + len) % kBins)) ++len;
      if (len > best_len) {
        best_len = len;
        best_start = s;
      }
    }
    if (best_len == 0) return false;
    cut_ = (best_start + 0.5 * best_len) * kBin;
    has_cut_ = true;
    return true;
  }
  /// Turns k (an integer-valued double) that move a to begin in [cut, cut + 2 pi).
  [[nodiscard]] double turns(const Interval& a) const noexcept {
    if (!has_cut_ || a.is_empty()) return 0.0;
    return -std::floor((a.lb() - cut_) / kTau);
  }

 private:
  static constexpr double kTau = kTwoPi.lb();  // the double nearest 2 pi
  static constexpr double kBin = kTau / kBins;
  static constexpr int kWordBits = 64;  // bins per word of bits_
  void mark(int i) noexcept { bits_[static_cast<std::size_t>(i / kWordBits)] |= std::uint64_t{1} << (i % kWordBits); }
  [[nodiscard]] bool is_marked(int i) const noexcept {
    return (bits_[static_cast<std::size_t>(i / kWordBits)] >> (i % kWordBits)) & 1u;
  }
  std::array<std::uint64_t, kBins / kWordBits> bits_{};
  bool full_ = false;
  bool has_cut_ = false;
  double cut_ = 0.0;
};

/// With a.ub - b.lb and b.ub - a.lb below this, b shifted by a whole turn (2 pi =
/// 6.2831853...) surely misses a: the margin, 1.8e-4 rad, is far above the rounding of
/// shift_turns() and of those plain differences for bounds below kYawFastMag.
constexpr double kYawNoWrap = 6.283;
constexpr double kYawFastMag = 1e6;

/// no_wrap(a, b): b shifted by a whole turn cannot meet a. yaw_in(a, b):
/// detail::intersect_in(a, b), the same interval bit for bit, computed without the
/// shifted pieces when none can meet a: when a.ub - b.lb and b.ub - a.lb are below
/// kYawNoWrap, intersect_in's shifts k run over [-2, 2] and each k != 0 is empty, so its
/// result is the k = 0 piece, a ∩ b. Anything else (empty, unbounded, large) goes to it.
bool no_wrap(const Interval& a, const Interval& b) noexcept {
  const double m =
      std::max(std::max(std::fabs(a.lb()), std::fabs(a.ub())), std::max(std::fabs(b.lb()), std::fabs(b.ub())));
  return m < kYawFastMag && a.ub() - b.lb() < kYawNoWrap && b.ub() - a.lb() < kYawNoWrap;
}
Interval yaw_in(const Interval& a, const Interval& b) noexcept {
  return no_wrap(a, b) ? intersect(a, b) : detail::intersect_in(a, b);
}

/// b ∩ c, the yaw taken modulo 2 pi inside b's representation; false when empty.
bool meet_pose(PoseBox& b, const PoseBox& c) noexcept {
  for (std::size_t k = 0; k < 6; ++k) {
    if (k == pose::kYaw) continue;
    if (!b[k].narrow(c[k])) return false;
  }
  if (!covers_circle(c[pose::kYaw])) b[pose::kYaw] = yaw_in(b[pose::kYaw], c[pose::kYaw]);
  return !b[pose::kYaw].is_empty();
}

/// meet_pose(copy of b, c) without the copy: true when b and c meet (yaw modulo 2 pi).
bool meets_pose(const PoseBox& b, const PoseBox& c) noexcept {
  if (!b[pose::kX].intersects(c[pose::kX]) || !b[pose::kY].intersects(c[pose::kY])) return false;
  for (std::size_t k = 2; k < 5; ++k)  // z, roll, pitch
    if (!b[k].intersects(c[k])) return false;
  const Interval& by = b[pose::kYaw];
  const Interval& cy = c[pose::kYaw];
  if (covers_circle(cy)) return !by.is_empty();
  // Meeting on the line: intersect_in(by, cy) then holds by ∩ cy (its k = 0 piece) or is by.
  return by.intersects(cy) || !yaw_in(by, cy).is_empty();
}

/// True when meet_pose(b, c) leaves b unchanged: b is not empty and lies inside c (yaw on
/// the line, or c covering the circle).
bool inside_pose(const PoseBox& b, const PoseBox& c) noexcept {
  for (std::size_t k = 0; k < 5; ++k)
    if (b[k].is_empty() || !b[k].is_subset(c[k])) return false;
  const Interval& by = b[pose::kYaw];
  return !by.is_empty() && (by.is_subset(c[pose::kYaw]) || covers_circle(c[pose::kYaw]));
}

/// The hull of meet_pose(b, f) over the filter boxes f (empty when none meets b),
/// without a copy of b per f.
PoseBox cut_pose(const PoseBox& b, std::span<const PoseBox> filter) noexcept {
  // Each part lies in b (meet_pose only narrows), so b inside one f is the hull.
  for (const PoseBox& f : filter)
    if (inside_pose(b, f)) return b;
  PoseBox h;
  h.set_empty();
  for (const PoseBox& f : filter) {
    PoseBox c;
    bool ok = true;
    for (std::size_t k = 0; ok && k < 5; ++k) {
      c[k] = intersect(b[k], f[k]);
      ok = !c[k].is_empty();
    }
    if (!ok) continue;
    c[pose::kYaw] = covers_circle(f[pose::kYaw]) ? b[pose::kYaw] : yaw_in(b[pose::kYaw], f[pose::kYaw]);
    if (!c[pose::kYaw].is_empty()) h.unite(c);  // yaw in b's representation: one hull
  }
  return h;
}

}  // namespace

bool SearchContext::contract(std::size_t r, PoseBox& b, std::span<const Box3> teammates) const noexcept {
  BOUNDLOC_ASSERT(problem != nullptr && stats != nullptr && r < n_robots && n_robots <= ws.robots.size());
  BOUNDLOC_ASSERT(teammates.empty() || teammates.size() == n_robots);
  return ctc_robot(b, ws.robots[r].model, problem->base_p_w, teammates, problem->solver, *stats);
}

bool SearchContext::contract_in_team(std::size_t r, PoseBox& b) const noexcept {
  if (ws.robots[r].model.links.size() == 0) return contract(r, b, {});  // no teammate is read
  std::array<Box3, kMaxRobots> q;
  for (std::size_t k = 0; k < n_robots; ++k) q[k] = position_of(ws.robots[k].enclosure);
  return contract(r, b, std::span<const Box3>(q.data(), n_robots));
}

bool SearchContext::is_small(std::size_t r, const PoseBox& b) const noexcept {
  const RobotModel& m = ws.robots[r].model;
  const SolverSettings& s = problem->solver;
  // No measurement: no box of the robot can be discarded. With q > 0, also when at most
  // one measurement must hold: the set is then the union of single-measurement sets
  // (annuli, wedges), whose hull the relaxed contraction of the whole box already gives;
  // bisecting would only spend (area / epsilon^2) boxes on its subpaving.
  const std::size_t n = m.n_measurements();
  const bool xy_free = s.max_outliers == 0 ? n == 0 : n <= std::size_t{s.max_outliers} + 1;
  if (xy_free) return true;
  double eps_m = s.epsilon_m, eps_yaw = s.epsilon_yaw_rad;
  const PoseBox& e = ws.robots[r].enclosure;  // a sound superset of the robot's domain
  // Decoupled search only: the joint search leaves the enclosures at the contracted priors.
  if (s.epsilon_rel > 0.0 && s.mode == SearchMode::Decoupled && !e.is_empty()) {
    eps_m = std::max(eps_m, s.epsilon_rel * std::max(e[pose::kX].diam(), e[pose::kY].diam()));
    eps_yaw = std::max(eps_yaw, s.epsilon_rel * e[pose::kYaw].diam());
  }
  const bool xy = b[pose::kX].diam() < eps_m && b[pose::kY].diam() < eps_m;
  return xy && (!m.yaw_constrained() || b[pose::kYaw].diam() < eps_yaw);
}

std::size_t SearchContext::choose_bisection(std::size_t r, const PoseBox& b) const noexcept {
  const NormalisedWidths w = NormalisedWidths::of(b, problem->solver);
  std::size_t k = w.w[0] >= w.w[1] ? pose::kX : pose::kY;
  const double wk = k == pose::kX ? w.w[0] : w.w[1];
  if (ws.robots[r].model.yaw_constrained() && w.w[2] > wk) k = pose::kYaw;
  return k;
}

void SearchContext::accept(std::size_t r, const PoseBox& b) const noexcept {
  BOUNDLOC_ASSERT(problem != nullptr && r < n_robots && n_robots <= ws.robots.size());
  const SolverSettings& s = problem->solver;
  const double scale[3] = {s.epsilon_m, s.epsilon_m, s.epsilon_yaw_rad};
  RobotWork& w = ws.robots[r];
  if (w.filter.empty()) {
    push_merge(w.accepted, b, w.merged, scale);
    return;
  }
  // A box below epsilon in x and y (a leaf) is cut to one box, the hull of its parts in the
  // filter seeds, so a leaf stays one box; a wider one (kept whole, or of a robot with too
  // few measurements to bisect) keeps its part in each seed (at most filter.size() boxes).
  if (b[pose::kX].diam() < s.epsilon_m && b[pose::kY].diam() < s.epsilon_m) {
    PoseBox c = b;
    if (cut_to_filter(r, c)) push_merge(w.accepted, c, w.merged, scale);
    return;
  }
  for (const PoseBox& f : w.filter) {
    PoseBox c = b;
    if (meet_pose(c, f)) push_merge(w.accepted, c, w.merged, scale);
  }
}

bool SearchContext::meets_filter(std::size_t r, const PoseBox& b) const noexcept {
  const RobotWork& w = ws.robots[r];
  if (w.filter.empty()) return true;
  for (const PoseBox& f : w.filter)
    if (meets_pose(b, f)) return true;
  return false;
}

bool SearchContext::cut_to_filter(std::size_t r, PoseBox& b) const noexcept {
  const RobotWork& w = ws.robots[r];
  if (w.filter.empty()) return !b.is_empty();
  b = cut_pose(b, w.filter);
  return !b.is_empty();
}

void SearchContext::update_enclosure(std::size_t r) const noexcept {
  BOUNDLOC_ASSERT(r < n_robots && n_robots <= ws.robots.size());
  RobotWork& w = ws.robots[r];
  PoseBox h;
  h.set_empty();
  for (const PoseBox& a : w.accepted) h.unite(a);
  if (w.filter.empty()) {
    for (const PoseBox& p : w.stack) h.unite(p);
    w.enclosure = h;
    return;
  }
  // A pending box's cut lies inside the box and, but for yaw, inside the filter's hull fh;
  // its yaw too when no filter box can meet it shifted by a turn (no_wrap() on fh,
  // which holds every filter yaw). A cut inside h leaves h unchanged: it is not computed.
  PoseBox fh;
  fh.set_empty();
  bool any_covers = false;
  for (const PoseBox& f : w.filter) {
    fh.unite(f);
    any_covers = any_covers || covers_circle(f[pose::kYaw]);
  }
  const Interval& fy = fh[pose::kYaw];
  bool h_set = !h.is_empty();
  for (const PoseBox& p : w.stack) {
    if (h_set) {
      // p's part in fh (no copy) inside h? none: a component of p misses fh, so no part.
      bool in = true, none = false;
      for (std::size_t k = 0; !none && k < 5; ++k) {
        const double lo = std::max(p[k].lb(), fh[k].lb()), hi = std::min(p[k].ub(), fh[k].ub());
        none = lo > hi;
        in = in && h[k].lb() <= lo && hi <= h[k].ub();
      }
      if (none) continue;
      if (in) {
        Interval y = p[pose::kYaw];
        if (!any_covers && no_wrap(y, fy)) y.narrow(fy);
        if (y.is_subset(h[pose::kYaw])) continue;  // an empty yaw too: no part
      }
    }
    h.unite(cut_pose(p, w.filter));
    h_set = !h.is_empty();
  }
  w.enclosure = h;
}

ProblemCheck Solver::start(const Problem& problem, WorkspaceView ws, const hal::Clock* clock) noexcept {
  return start(problem, std::span<const RobotSeed>{}, ws, clock);
}

namespace {

/// Puts robot w's seeds, each cut to prior, on its stack (merging the last ones when it is
/// full) and sets its enclosure to their hull; empty when no seed meets the prior.
void stack_seeds(RobotWork& w, const RobotSeed& seed, const PoseBox& prior) noexcept {
  w.enclosure.set_empty();
  for (const PoseBox& s : seed.boxes) {
    PoseBox b = s;
    if (!meet_pose(b, prior)) continue;
    w.enclosure.unite(b);
    if (!w.stack.push_back(b)) w.stack[w.stack.size() - 1].unite(b);  // full: merged, never dropped
  }
}

}  // namespace

ProblemCheck Solver::start(const Problem& problem, std::span<const RobotSeed> seeds, WorkspaceView ws,
                           const hal::Clock* clock) noexcept {
  problem_ = &problem;
  clock_ = clock;
  stats_ = SolveStats{};
  status_ = SolveStatus::Running;
  phase_ = Phase::Idle;
  ctx_ = SearchContext{&problem, ws, 0, &stats_};
  search_ = problem.solver.mode == SearchMode::Joint ? static_cast<SearchStrategy*>(&joint_) : &decoupled_;
  t_start_us_ = clock_ != nullptr ? clock_->now_us() : 0;
  ProblemCheck check = problem.validate();
  if (check.ok() && problem.robots.size() > ws.robots.size()) {
    check.error = ProblemError::TooMany;
    check.field = ProblemField::RobotCount;
  }
  if (!check.ok()) {
    status_ = SolveStatus::InvalidProblem;
    phase_ = Phase::Done;
    return check;
  }
  ctx_.n_robots = problem.robots.size();
  bool seeded_empty = false;  // a seeded robot without a seed inside its prior
  for (std::size_t r = 0; r < ctx_.n_robots; ++r) {
    RobotWork& w = ws.robots[r];
    build_robot_model(problem, r, w.model);
    w.stack.clear();
    w.accepted.clear();
    w.merged = false;
    w.kept_whole = false;
    w.filter = {};
    if (r < seeds.size() && seeds[r].seeded && seeds[r].filter) {
      // Searched as alone from the prior; the seeds only remove (cut after the search's start).
      bool meets = false;
      for (const PoseBox& f : seeds[r].boxes) {
        PoseBox c = problem.robots[r].prior;
        meets = meets || meet_pose(c, f);
      }
      seeded_empty = seeded_empty || !meets;
      w.filter = seeds[r].boxes;
    } else if (r < seeds.size() && seeds[r].seeded) {
      // The seeds' hull (their yaw in their own representation); the search starts from
      // the seeds cut to the contracted hull (DecoupledSearch::start()).
      stack_seeds(w, seeds[r], problem.robots[r].prior);
      seeded_empty = seeded_empty || w.stack.empty();
      continue;
    }
    w.enclosure = problem.robots[r].prior;
    // The same arc of yaw, stated near [-pi, pi] (a prior may lie anywhere on the line).
    w.enclosure[pose::kYaw] = canonical_yaw(w.enclosure[pose::kYaw]);
  }
  if (seeded_empty || !contract_priors()) {
    for (std::size_t k = 0; k < ctx_.n_robots; ++k) ws.robots[k].enclosure.set_empty();
    end_search(End::Infeasible);
    return check;
  }
  // Seeded robots: each seed cut to the contracted enclosure, which holds every solution
  // inside the seeds (a seed outside it holds none).
  for (std::size_t r = 0; r < ctx_.n_robots; ++r) {
    RobotWork& w = ws.robots[r];
    std::size_t n = 0;
    for (std::size_t i = 0; i < w.stack.size(); ++i) {
      PoseBox b = w.stack[i];
      if (meet_pose(b, w.enclosure)) w.stack[n++] = b;
    }
    if (!w.stack.empty() && n == 0) {
      for (std::size_t k = 0; k < ctx_.n_robots; ++k) ws.robots[k].enclosure.set_empty();
      end_search(End::Infeasible);
      return check;
    }
    (void)w.stack.resize(n);
  }
  search_->start(ctx_);
  // Filtered robots: the search has stacked the contracted prior, as alone; their
  // enclosure (read by teammates' range links) is cut to the filter seeds now.
  for (std::size_t r = 0; r < ctx_.n_robots; ++r) {
    RobotWork& w = ws.robots[r];
    if (w.filter.empty() || ctx_.cut_to_filter(r, w.enclosure)) continue;
    for (std::size_t k = 0; k < ctx_.n_robots; ++k) ws.robots[k].enclosure.set_empty();
    for (std::size_t k = 0; k < ctx_.n_robots; ++k) ws.robots[k].stack.clear();
    end_search(End::Infeasible);
    return check;
  }
  phase_ = Phase::Search;
  return check;
}

bool Solver::contract_priors() noexcept {
  // Cheap global propagation before any bisection: each robot against the others' enclosures.
  const SolverSettings& s = problem_->solver;
  for (int round = 0; round < kMaxCouplingRounds; ++round) {
    double sh = 0.0;
    for (std::size_t r = 0; r < ctx_.n_robots; ++r) {
      RobotWork& w = ctx_.ws.robots[r];
      const NormalisedWidths before = NormalisedWidths::of(w.enclosure, s);
      PoseBox b = w.enclosure;
      if (!ctx_.contract_in_team(r, b)) return false;
      w.enclosure = b;
      sh = std::max(sh, before.shrink_to(NormalisedWidths::of(b, s)));
    }
    if (sh < s.stop_ratio) break;
  }
  return true;
}

bool Solver::out_of_budget(End& why) const noexcept {
  const SolverSettings& s = problem_->solver;
  if (s.max_boxes != 0 && stats_.boxes_processed >= s.max_boxes) {
    why = End::BoxBudget;
    return true;
  }
  if (clock_ != nullptr && s.deadline_us != 0 && clock_->now_us() - t_start_us_ >= s.deadline_us) {
    why = End::Deadline;
    return true;
  }
  return false;
}

void Solver::end_search(End why) noexcept {
  phase_ = Phase::Done;
  switch (why) {
    case End::BoxBudget:
      stats_.box_budget_reached = true;
      status_ = SolveStatus::BudgetExhausted;
      return;
    case End::Deadline:
      stats_.deadline_reached = true;
      status_ = SolveStatus::DeadlineReached;
      return;
    case End::Infeasible: status_ = SolveStatus::Infeasible; return;
    case End::Searched: {
      bool capacity = false;
      for (std::size_t r = 0; r < ctx_.n_robots; ++r)
        capacity = capacity || ctx_.ws.robots[r].merged || ctx_.ws.robots[r].kept_whole;
      stats_.capacity_reached = capacity;
      status_ = capacity ? SolveStatus::CapacityReached : SolveStatus::Complete;
      return;
    }
  }
}

bool Solver::step(std::uint64_t n) noexcept {
  using Progress = SearchStrategy::Progress;
  std::uint64_t n_boxes = 0;
  // Each iteration does one unit of the strategy's work; the strategies bound the moves
  // between two boxes (a robot switch, the end of a stage).
  while (phase_ == Phase::Search && n_boxes < n) {
    End why = End::Searched;
    if (out_of_budget(why)) {
      end_search(why);
      break;
    }
    switch (search_->advance(ctx_)) {
      case Progress::Box: ++n_boxes; break;
      case Progress::Moved: break;
      case Progress::Searched: end_search(End::Searched); break;
      case Progress::Infeasible: end_search(End::Infeasible); break;
    }
  }
  if (clock_ != nullptr) stats_.solve_us = clock_->now_us() - t_start_us_;
  return phase_ == Phase::Search;
}

bool Solver::done() const noexcept { return phase_ == Phase::Done; }

void Solver::current_enclosure(Result& out) const noexcept {
  out.status = status_;
  out.stats = stats_;
  (void)out.robots.resize(ctx_.n_robots);  // at most kMaxRobots (validated)
  if (problem_ == nullptr) return;
  const SolverSettings& s = problem_->solver;
  const double scale[3] = {s.epsilon_m, s.epsilon_m, s.epsilon_yaw_rad};
  const bool infeasible = status_ == SolveStatus::Infeasible;
  for (std::size_t r = 0; r < ctx_.n_robots; ++r) {
    const RobotWork& w = ctx_.ws.robots[r];
    RobotResult& rr = out.robots[r];
    rr.id = problem_->robots[r].id;
    rr.boxes.clear();
    rr.boxes_merged = w.merged;
    rr.refined_valid = false;
    PoseBox h;
    h.set_empty();
    if (!infeasible) {
      // Pending boxes cut to the robot's filter seeds (an empty cut holds no pose: skipped).
      auto box = [&](std::size_t i) -> PoseBox {
        if (i < w.accepted.size()) return w.accepted[i];
        PoseBox c = w.stack[i - w.accepted.size()];
        if (!ctx_.cut_to_filter(r, c)) c.set_empty();
        return c;
      };
      const std::size_t n = w.accepted.size() + w.stack.size();
      // Yaw on the circle: every box's yaw shifted by whole turns onto one short arc.
      YawArc arc;
      for (std::size_t i = 0; i < n; ++i) arc.add(box(i)[pose::kYaw]);
      arc.choose();
      double lo = kInf, hi = -kInf;
      for (std::size_t i = 0; i < n; ++i) {
        const PoseBox bi = box(i);
        if (bi.is_empty()) continue;
        const Interval& y = bi[pose::kYaw];
        const double k = arc.turns(y);
        // Only picks the representation; the hull itself is built from shift_turns below.
        lo = std::min(lo, y.lb() + k * kTwoPi.lb());
        hi = std::max(hi, y.ub() + k * kTwoPi.lb());
      }
      const double centre_turns = n == 0 ? 0.0 : turns_to_centre(0.5 * lo + 0.5 * hi);
      for (std::size_t i = 0; i < n; ++i) {
        PoseBox b = box(i);
        if (b.is_empty()) continue;
        b[pose::kYaw] = shift_turns(b[pose::kYaw], arc.turns(b[pose::kYaw]) + centre_turns);
        h.unite(b);
        push_merge(rr.boxes, xy_yaw_of(b), rr.boxes_merged, scale);
      }
    }
    rr.hull = h;
    rr.yaw_ambiguous = !h.is_empty() && !(h[pose::kYaw].diam() <= kYawAmbiguousRad);
    for (std::size_t k = 0; k < 6; ++k) rr.center[k] = h.is_empty() ? 0.0 : h[k].mid();
    rr.refined = rr.center;
    out.stats.capacity_reached = out.stats.capacity_reached || rr.boxes_merged || w.kept_whole;
  }
  name_outliers(out);
}

void Solver::name_outliers(Result& out) const noexcept {
  out.outliers.clear();
  if (problem_->solver.max_outliers == 0 || status_ == SolveStatus::Infeasible) return;
  // Each robot's position hull over its accepted and pending boxes: the teammates of a
  // link (a link violated against the hull is violated against every box of the other end).
  std::array<Box3, kMaxRobots> hulls;
  for (std::size_t r = 0; r < ctx_.n_robots; ++r) {
    const RobotWork& w = ctx_.ws.robots[r];
    PoseBox h;
    h.set_empty();
    for (const PoseBox& a : w.accepted) h.unite(a);
    for (const PoseBox& p : w.stack) h.unite(p);
    hulls[r] = position_of(h);
  }
  const std::span<const Box3> teammates(hulls.data(), ctx_.n_robots);
  std::array<bool, kMaxInterRanges> range_named{};
  SolveStats scratch;  // the naming is not part of the search's counters
  for (std::size_t r = 0; r < ctx_.n_robots; ++r) {
    const RobotWork& w = ctx_.ws.robots[r];
    const RobotModel& m = w.model;
    const std::size_t n_boxes = w.accepted.size() + w.stack.size();
    if (n_boxes == 0) continue;
    const std::size_t n = std::min(m.n_measurements(), kMaxRobotMeasurements);
    for (std::size_t i = 0; i < n; ++i) {
      const bool link = i >= m.obs.size() + (m.has_base ? 1u : 0u);
      const std::size_t k = link ? i - m.obs.size() - (m.has_base ? 1u : 0u) : 0;
      if (link && range_named[m.links[k].range]) continue;
      bool violated = true;  // in every box, accepted and pending (at most n_boxes contractions)
      for (std::size_t j = 0; violated && j < n_boxes; ++j) {
        PoseBox b = j < w.accepted.size() ? w.accepted[j] : w.stack[j - w.accepted.size()];
        violated = !ctc_measurement(b, m, i, problem_->base_p_w, teammates, problem_->solver, scratch);
      }
      if (!violated) continue;
      MeasurementId* named = out.outliers.emplace_back();
      if (named == nullptr) continue;
      MeasurementId& id = *named;
      id.robot = problem_->robots[r].id;
      if (i < m.obs.size()) {
        id.kind = MeasurementId::Kind::ImagePoint;
        id.landmark = problem_->landmarks[m.obs[i].landmark].id;
      } else if (!link) {
        id.kind = MeasurementId::Kind::RangeToBase;
      } else {
        const InterRange& ir = problem_->inter_ranges[m.links[k].range];
        range_named[m.links[k].range] = true;
        id.kind = MeasurementId::Kind::InterRange;
        id.robot = 0;
        id.a = ir.a;
        id.b = ir.b;
      }
    }
  }
}

void Solver::finish(Result& out) const noexcept {
  current_enclosure(out);
  if (problem_ == nullptr || status_ == SolveStatus::Infeasible || status_ == SolveStatus::InvalidProblem) return;
  if (!problem_->solver.refine) return;
  std::array<Pose, kMaxRobots> others{};
  for (std::size_t r = 0; r < ctx_.n_robots; ++r) others[r] = out.robots[r].center;
  // A second sweep only matters when robots see each other's estimates (range links).
  const int sweeps = problem_->inter_ranges.size() > 0 ? kLinkedRefineSweeps : 1;
  for (int sweep = 0; sweep < sweeps; ++sweep)
    for (std::size_t r = 0; r < ctx_.n_robots; ++r) {
      RobotResult& rr = out.robots[r];
      Pose p = others[r];
      // A heading from a yaw domain wider than half the circle may be 180 degrees off.
      rr.refined_valid = refine_pose(*problem_, r, others, rr.hull, p) && !rr.yaw_ambiguous;
      rr.refined = p;
      others[r] = p;
    }
}

SolveStatus Solver::solve(const Problem& problem, WorkspaceView ws, const hal::Clock* clock, Result& out) noexcept {
  out.check = start(problem, ws, clock);
  // Each step() call is bounded; the loop ends because every box either shrinks below
  // epsilon after finitely many bisections or a budget stops it.
  while (step(kSolveStepBoxes)) {}
  finish(out);
  return status_;
}

}  // namespace boundloc
