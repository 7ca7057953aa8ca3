// SPDX-License-Identifier: Apache-2.0
// The any-time SIVIA of paper algorithm 1, decoupled per robot (default) or joint.
//
// Decoupled search. Each robot gets its own depth-first SIVIA over (x, y, yaw);
// z, roll and pitch are contracted but never bisected (they are measured). While
// robot r is searched, each inter-robot range is contracted against the other
// robot's current enclosure (hull of its accepted and pending boxes), which holds
// that robot's true position, so no solution of the joint CSP is lost. Robots
// with more image points are searched first, so their tight enclosures help the
// others. After all searches, a coupling pass re-contracts every accepted box
// against the others' new enclosures, repeated until no enclosure shrinks by more
// than the stopping ratio (at most kMaxCouplingRounds rounds).
//
// Bisection direction: the widest of x, y, yaw measured in units of their epsilon
// (width / epsilon_m, width / epsilon_yaw_rad), split at the midpoint. Yaw is not
// bisected for a robot without image points, and nothing is bisected for a robot
// without any constraint: no constraint depends on those variables, so splitting
// them cannot remove anything, only multiply boxes.
#include "boundloc/solver.hpp"

#include <algorithm>
#include <cmath>

#include "boundloc/assert.hpp"
#include "boundloc/estimate.hpp"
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

Box3 position_of(const PoseBox& b) noexcept {
  return Box3(std::array<Interval, 3>{b[pose::kX], b[pose::kY], b[pose::kZ]});
}

XyYawBox xy_yaw_of(const PoseBox& b) noexcept {
  return XyYawBox(std::array<Interval, 3>{b[pose::kX], b[pose::kY], b[pose::kYaw]});
}

/// Normalised widths of x, y, yaw.
struct Widths {
  double w[3];
};

Widths widths(const PoseBox& b, double eps, double eps_yaw) noexcept {
  return Widths{{b[pose::kX].diam() / eps, b[pose::kY].diam() / eps, b[pose::kYaw].diam() / eps_yaw}};
}

/// Largest relative shrink from before to after.
double shrink(const Widths& before, const Widths& after) noexcept {
  double s = 0.0;
  for (int i = 0; i < 3; ++i)
    if (before.w[i] > 0.0) s = std::max(s, (before.w[i] - after.w[i]) / before.w[i]);
  return s;
}

/// Hull volume growth (normalised units) of merging b into a.
double merge_cost(const XyYawBox& a, const XyYawBox& b, const double scale[3]) noexcept {
  double va = 1.0, vh = 1.0;
  for (std::size_t i = 0; i < 3; ++i) {
    va *= a[i].diam() / scale[i] + 1e-9;
    vh *= hull(a[i], b[i]).diam() / scale[i] + 1e-9;
  }
  return vh - va;
}

template <std::size_t N>
void push_merge(std::array<Box<N>, kMaxSubpavingBoxes>& arr, std::size_t& n, const Box<N>& b, bool& merged,
                const double scale[3]) noexcept {
  if (n < kMaxSubpavingBoxes) {
    arr[n++] = b;
    return;
  }
  // Full: merge into the box whose hull grows least (coarser, nothing dropped).
  std::size_t best = 0;
  double best_cost = kInf;
  for (std::size_t i = 0; i < n; ++i) {
    XyYawBox a, c;
    if constexpr (N == 6) {
      a = xy_yaw_of(arr[i]);
      c = xy_yaw_of(b);
    } else {
      a = arr[i];
      c = b;
    }
    const double cost = merge_cost(a, c, scale);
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
  void mark(int i) noexcept { bits_[static_cast<std::size_t>(i / 64)] |= std::uint64_t{1} << (i % 64); }
  [[nodiscard]] bool is_marked(int i) const noexcept {
    return (bits_[static_cast<std::size_t>(i / 64)] >> (i % 64)) & 1u;
  }
  std::array<std::uint64_t, kBins / 64> bits_{};
  bool full_ = false;
  bool has_cut_ = false;
  double cut_ = 0.0;
};

}  // namespace

ProblemCheck Solver::start(const Problem& problem, WorkspaceView ws, const hal::Clock* clock) noexcept {
  problem_ = &problem;
  ws_ = ws;
  clock_ = clock;
  stats_ = SolveStats{};
  status_ = SolveStatus::Running;
  phase_ = Phase::Idle;
  order_pos_ = 0;
  couple_round_ = 0;
  joint_n_stack_ = 0;
  t_start_us_ = clock_ != nullptr ? clock_->now_us() : 0;
  ProblemCheck check = problem.validate();
  if (check.ok() && problem.n_robots > ws.robots.size()) {
    check.error = ProblemError::TooMany;
    check.field = ProblemField::RobotCount;
  }
  if (!check.ok()) {
    status_ = SolveStatus::InvalidProblem;
    phase_ = Phase::Done;
    n_robots_ = 0;
    return check;
  }
  n_robots_ = problem.n_robots;
  for (std::size_t r = 0; r < n_robots_; ++r) {
    RobotWork& w = ws_.robots[r];
    build_robot_model(problem, r, w.model);
    w.n_stack = 0;
    w.n_accepted = 0;
    w.merged = false;
    w.kept_whole = false;
    w.enclosure = problem.robots[r].prior;
    // The same arc of yaw, stated near [-pi, pi] (a prior may lie anywhere on the line).
    w.enclosure[pose::kYaw] = canonical_yaw(w.enclosure[pose::kYaw]);
  }
  // Contract the priors together (cheap global propagation) before any bisection.
  for (int round = 0; round < kMaxCouplingRounds; ++round) {
    double s = 0.0;
    for (std::size_t r = 0; r < n_robots_; ++r) {
      RobotWork& w = ws_.robots[r];
      const Widths before = widths(w.enclosure, problem.solver.epsilon_m, problem.solver.epsilon_yaw_rad);
      PoseBox b = w.enclosure;
      if (!contract_robot(r, b)) {
        status_ = SolveStatus::Infeasible;
        phase_ = Phase::Done;
        for (std::size_t k = 0; k < n_robots_; ++k) ws_.robots[k].enclosure.set_empty();
        return check;
      }
      w.enclosure = b;
      s = std::max(s, shrink(before, widths(b, problem.solver.epsilon_m, problem.solver.epsilon_yaw_rad)));
    }
    if (s < problem.solver.stop_ratio) break;
  }
  for (std::size_t r = 0; r < n_robots_; ++r) {
    order_[r] = static_cast<std::uint8_t>(r);
    ws_.robots[r].stack[0] = ws_.robots[r].enclosure;
  }
  if (problem.solver.mode == SearchMode::Joint) {
    for (std::size_t r = 0; r < n_robots_; ++r) ws_.robots[r].n_stack = 1;  // tuple 0
    joint_n_stack_ = 1;
    phase_ = Phase::Joint;
  } else {
    for (std::size_t r = 0; r < n_robots_; ++r) ws_.robots[r].n_stack = 1;
    // More image points first, then robots with a base range. Insertion sort: stable,
    // no temporary buffer (std::stable_sort allocates).
    auto before = [this](std::uint8_t a, std::uint8_t b) {
      const RobotModel& ma = ws_.robots[a].model;
      const RobotModel& mb = ws_.robots[b].model;
      if (ma.n_obs != mb.n_obs) return ma.n_obs > mb.n_obs;
      return ma.has_base && !mb.has_base;
    };
    for (std::size_t i = 1; i < n_robots_; ++i)
      for (std::size_t j = i; j > 0 && before(order_[j], order_[j - 1]); --j) std::swap(order_[j], order_[j - 1]);
    phase_ = Phase::Search;
  }
  return check;
}

bool Solver::contract_robot(std::size_t r, PoseBox& b) noexcept {
  const RobotWork& w = ws_.robots[r];
  const RobotModel& m = w.model;
  const SolverSettings& s = problem_->solver;
  const bool polar = s.projection != ProjectionContractor::Chain;
  const bool chain = s.projection != ProjectionContractor::Polar;
  for (int round = 0; round < kMaxPropagationRounds; ++round) {
    const Widths before = widths(b, s.epsilon_m, s.epsilon_yaw_rad);
    ++stats_.propagation_rounds;
    if (m.has_base) {
      Box3 q = problem_->base_p_w;
      ++stats_.contractor_calls;
      if (!ctc_range(b[pose::kX], b[pose::kY], b[pose::kZ], q, m.range_base_m)) break;
    }
    for (std::size_t k = 0; k < m.n_links; ++k) {
      Box3 q = position_of(ws_.robots[m.links[k].other].enclosure);
      ++stats_.contractor_calls;
      if (!ctc_range(b[pose::kX], b[pose::kY], b[pose::kZ], q, m.links[k].range_m)) break;
    }
    if (b.is_empty()) break;
    for (std::size_t o = 0; o < m.n_obs; ++o) {
      Box3 l = m.obs[o].l_w;
      if (polar) {
        ++stats_.contractor_calls;
        if (!ctc_projection_polar(b, l, m.obs[o], chain)) break;
      }
      if (chain) {
        ++stats_.contractor_calls;
        if (!ctc_projection_chain(b, l, m.obs[o], m.rc, m.tc)) break;
      }
    }
    if (b.is_empty()) break;
    if (shrink(before, widths(b, s.epsilon_m, s.epsilon_yaw_rad)) < s.stop_ratio) break;
  }
  if (b.is_empty()) {
    b.set_empty();
    return false;
  }
  return true;
}

bool Solver::is_small(std::size_t r, const PoseBox& b) const noexcept {
  const RobotModel& m = ws_.robots[r].model;
  const SolverSettings& s = problem_->solver;
  const bool xy_free = m.n_obs == 0 && !m.has_base && m.n_links == 0;
  if (xy_free) return true;
  const bool xy = b[pose::kX].diam() < s.epsilon_m && b[pose::kY].diam() < s.epsilon_m;
  return xy && (!m.yaw_constrained() || b[pose::kYaw].diam() < s.epsilon_yaw_rad);
}

std::size_t Solver::choose_bisection(std::size_t r, const PoseBox& b) const noexcept {
  const SolverSettings& s = problem_->solver;
  const Widths w = widths(b, s.epsilon_m, s.epsilon_yaw_rad);
  std::size_t k = w.w[0] >= w.w[1] ? pose::kX : pose::kY;
  const double wk = k == pose::kX ? w.w[0] : w.w[1];
  if (ws_.robots[r].model.yaw_constrained() && w.w[2] > wk) k = pose::kYaw;
  return k;
}

void Solver::push_accepted(RobotWork& w, const PoseBox& b) noexcept {
  const SolverSettings& s = problem_->solver;
  const double scale[3] = {s.epsilon_m, s.epsilon_m, s.epsilon_yaw_rad};
  push_merge(w.accepted, w.n_accepted, b, w.merged, scale);
}

void Solver::update_enclosure(std::size_t r) noexcept {
  RobotWork& w = ws_.robots[r];
  PoseBox h;
  h.set_empty();
  for (std::size_t i = 0; i < w.n_accepted; ++i) h.unite(w.accepted[i]);
  const std::size_t n_pending = problem_->solver.mode == SearchMode::Joint ? joint_n_stack_ : w.n_stack;
  for (std::size_t i = 0; i < n_pending; ++i) h.unite(w.stack[i]);
  w.enclosure = h;
}

bool Solver::check_budget() noexcept {
  const SolverSettings& s = problem_->solver;
  if (s.max_boxes != 0 && stats_.boxes_processed >= s.max_boxes) {
    status_ = SolveStatus::BudgetExhausted;
    stats_.box_budget_reached = true;
    return false;
  }
  if (clock_ != nullptr && s.deadline_us != 0 && clock_->now_us() - t_start_us_ >= s.deadline_us) {
    status_ = SolveStatus::DeadlineReached;
    stats_.deadline_reached = true;
    return false;
  }
  return true;
}

bool Solver::step_decoupled_box(std::size_t r) noexcept {
  RobotWork& w = ws_.robots[r];
  PoseBox b = w.stack[--w.n_stack];
  ++stats_.boxes_processed;
  if (!contract_robot(r, b)) return true;
  if (is_small(r, b)) {
    if (problem_->solver.polish_accepted && problem_->solver.projection == ProjectionContractor::Polar) {
      const RobotModel& m = w.model;
      bool ok = true;
      for (std::size_t o = 0; ok && o < m.n_obs; ++o) {
        Box3 l = m.obs[o].l_w;
        ++stats_.contractor_calls;
        ok = ctc_projection_chain(b, l, m.obs[o], m.rc, m.tc);
      }
      if (!ok) return true;
    }
    push_accepted(w, b);
    return true;
  }
  if (w.n_stack + 2 > kStackCapacity) {  // keep the box whole rather than lose it
    w.kept_whole = true;
    push_accepted(w, b);
    return true;
  }
  const std::size_t k = choose_bisection(r, b);
  b.bisect(k, w.stack[w.n_stack], w.stack[w.n_stack + 1]);
  w.n_stack += 2;
  return true;
}

bool Solver::polish_small_sets() noexcept {
  // A solution set of a few boxes is the usual sign of a violated bound: the polar
  // contractor relaxes roll and pitch per image point, the chain contractor couples
  // them through all image points and can prove such boxes empty. Cheap: at most
  // kPolishMaxBoxes boxes per robot.
  if (problem_->solver.polish_accepted || problem_->solver.projection != ProjectionContractor::Polar) return true;
  for (std::size_t r = 0; r < n_robots_; ++r) {
    RobotWork& w = ws_.robots[r];
    if (w.n_accepted > kPolishMaxBoxes || w.n_stack != 0) continue;
    const RobotModel& m = w.model;
    std::size_t i = 0;
    while (i < w.n_accepted) {  // each iteration removes a box or advances
      PoseBox b = w.accepted[i];
      bool ok = true;
      for (int round = 0; ok && round < 2; ++round)
        for (std::size_t o = 0; ok && o < m.n_obs; ++o) {
          Box3 l = m.obs[o].l_w;
          ++stats_.contractor_calls;
          ok = ctc_projection_chain(b, l, m.obs[o], m.rc, m.tc);
        }
      if (ok) {
        w.accepted[i++] = b;
      } else {
        w.accepted[i] = w.accepted[--w.n_accepted];
      }
    }
    update_enclosure(r);
    if (w.enclosure.is_empty()) return false;
  }
  return true;
}

bool Solver::couple_pass() noexcept {
  const SolverSettings& s = problem_->solver;
  double max_shrink = 0.0;
  for (std::size_t r = 0; r < n_robots_; ++r) {
    RobotWork& w = ws_.robots[r];
    if (w.model.n_links == 0) continue;
    const Widths before = widths(w.enclosure, s.epsilon_m, s.epsilon_yaw_rad);
    std::size_t i = 0;
    while (i < w.n_accepted) {  // at most n_accepted iterations: each removes or advances
      PoseBox b = w.accepted[i];
      ++stats_.boxes_processed;
      // The box is already a fixpoint of the robot's own constraints: contract with the
      // range links first and run the full propagation only when they changed it.
      bool ok = true;
      for (std::size_t k = 0; ok && k < w.model.n_links; ++k) {
        Box3 q = position_of(ws_.robots[w.model.links[k].other].enclosure);
        ++stats_.contractor_calls;
        ok = ctc_range(b[pose::kX], b[pose::kY], b[pose::kZ], q, w.model.links[k].range_m);
      }
      if (ok && !(b == w.accepted[i])) ok = contract_robot(r, b);
      if (ok) {
        w.accepted[i++] = b;
      } else {
        w.accepted[i] = w.accepted[--w.n_accepted];
      }
    }
    update_enclosure(r);
    if (w.enclosure.is_empty()) return false;
    max_shrink = std::max(max_shrink, shrink(before, widths(w.enclosure, s.epsilon_m, s.epsilon_yaw_rad)));
  }
  ++stats_.coupling_rounds;
  return max_shrink >= s.stop_ratio && stats_.coupling_rounds < static_cast<std::uint32_t>(kMaxCouplingRounds);
}

bool Solver::step_joint_box() noexcept {
  const SolverSettings& s = problem_->solver;
  const std::size_t idx = --joint_n_stack_;
  std::array<PoseBox, kMaxRobots> t;
  for (std::size_t r = 0; r < n_robots_; ++r) {
    t[r] = ws_.robots[r].stack[idx];
    ws_.robots[r].n_stack = joint_n_stack_;
  }
  ++stats_.boxes_processed;
  // HC4-style propagation over all constraints of all robots on the tuple.
  for (int round = 0; round < kMaxPropagationRounds; ++round) {
    double sh = 0.0;
    for (std::size_t r = 0; r < n_robots_; ++r) {
      const Widths before = widths(t[r], s.epsilon_m, s.epsilon_yaw_rad);
      // contract_robot reads the other ends of the links from the enclosures: the tuple's boxes.
      for (std::size_t r2 = 0; r2 < n_robots_; ++r2) ws_.robots[r2].enclosure = t[r2];
      if (!contract_robot(r, t[r])) return true;
      // Range links act on both ends of the tuple: contract the other side too.
      const RobotModel& m = ws_.robots[r].model;
      for (std::size_t k = 0; k < m.n_links; ++k) {
        PoseBox& o = t[m.links[k].other];
        Box3 q = position_of(o);
        ++stats_.contractor_calls;
        if (!ctc_range(t[r][pose::kX], t[r][pose::kY], t[r][pose::kZ], q, m.links[k].range_m)) return true;
        o[pose::kX] = q[0];
        o[pose::kY] = q[1];
        o[pose::kZ] = q[2];
      }
      sh = std::max(sh, shrink(before, widths(t[r], s.epsilon_m, s.epsilon_yaw_rad)));
    }
    if (sh < s.stop_ratio) break;
  }
  bool all_small = true;
  std::size_t br = 0, bk = pose::kX;
  double bw = -1.0;
  for (std::size_t r = 0; r < n_robots_; ++r) {
    if (is_small(r, t[r])) continue;
    all_small = false;
    const std::size_t k = choose_bisection(r, t[r]);
    const double w = k == pose::kYaw ? t[r][k].diam() / s.epsilon_yaw_rad : t[r][k].diam() / s.epsilon_m;
    if (w > bw) {
      bw = w;
      br = r;
      bk = k;
    }
  }
  if (all_small || joint_n_stack_ + 2 > kStackCapacity) {
    if (!all_small)
      for (std::size_t r = 0; r < n_robots_; ++r) ws_.robots[r].kept_whole = true;
    for (std::size_t r = 0; r < n_robots_; ++r) push_accepted(ws_.robots[r], t[r]);
    return true;
  }
  PoseBox left, right;
  t[br].bisect(bk, left, right);
  for (std::size_t r = 0; r < n_robots_; ++r) {
    ws_.robots[r].stack[joint_n_stack_] = r == br ? left : t[r];
    ws_.robots[r].stack[joint_n_stack_ + 1] = r == br ? right : t[r];
    ws_.robots[r].n_stack = joint_n_stack_ + 2;
  }
  joint_n_stack_ += 2;
  return true;
}

bool Solver::step(std::uint64_t n) noexcept {
  std::uint64_t done_boxes = 0;
  // Each iteration processes one box or advances the phase (at most n_robots + coupling rounds times).
  while (phase_ != Phase::Done && done_boxes < n) {
    if (!check_budget()) {
      phase_ = Phase::Done;
      break;
    }
    if (phase_ == Phase::Joint) {
      if (joint_n_stack_ == 0) {
        phase_ = Phase::Done;
        break;
      }
      step_joint_box();
      ++done_boxes;
      continue;
    }
    if (phase_ == Phase::Search) {
      const std::size_t r = order_[order_pos_];
      RobotWork& w = ws_.robots[r];
      if (w.n_stack == 0) {
        update_enclosure(r);
        if (w.enclosure.is_empty()) {
          status_ = SolveStatus::Infeasible;
          phase_ = Phase::Done;
          break;
        }
        if (++order_pos_ == n_robots_) phase_ = Phase::Couple;
        continue;
      }
      step_decoupled_box(r);
      ++done_boxes;
      continue;
    }
    if (phase_ == Phase::Couple) {
      bool any_link = false;
      for (std::size_t r = 0; r < n_robots_; ++r) any_link = any_link || ws_.robots[r].model.n_links > 0;
      const bool again = any_link && couple_pass();
      bool empty = false;
      for (std::size_t r = 0; r < n_robots_; ++r) empty = empty || ws_.robots[r].enclosure.is_empty();
      if (empty) {
        status_ = SolveStatus::Infeasible;
        phase_ = Phase::Done;
        break;
      }
      ++done_boxes;
      if (!again) {
        phase_ = Phase::Done;
        if (!polish_small_sets()) status_ = SolveStatus::Infeasible;
      }
    }
  }
  if (phase_ == Phase::Done && status_ == SolveStatus::Running) {
    bool capacity = false;
    bool empty = false;
    for (std::size_t r = 0; r < n_robots_; ++r) {
      capacity = capacity || ws_.robots[r].merged || ws_.robots[r].kept_whole;
      if (problem_->solver.mode == SearchMode::Joint) empty = empty || ws_.robots[r].n_accepted == 0;
    }
    stats_.capacity_reached = capacity;
    status_ = empty ? SolveStatus::Infeasible : capacity ? SolveStatus::CapacityReached : SolveStatus::Complete;
  }
  if (clock_ != nullptr) stats_.solve_us = clock_->now_us() - t_start_us_;
  return phase_ != Phase::Done;
}

bool Solver::done() const noexcept { return phase_ == Phase::Done; }

void Solver::current_enclosure(Result& out) const noexcept {
  out.status = status_;
  out.stats = stats_;
  out.n_robots = n_robots_;
  if (problem_ == nullptr) return;
  const SolverSettings& s = problem_->solver;
  const double scale[3] = {s.epsilon_m, s.epsilon_m, s.epsilon_yaw_rad};
  const bool infeasible = status_ == SolveStatus::Infeasible;
  for (std::size_t r = 0; r < n_robots_; ++r) {
    const RobotWork& w = ws_.robots[r];
    RobotResult& rr = out.robots[r];
    rr.id = problem_->robots[r].id;
    rr.n_boxes = 0;
    rr.boxes_merged = w.merged;
    rr.refined_valid = false;
    PoseBox h;
    h.set_empty();
    if (!infeasible) {
      const std::size_t n_pending = s.mode == SearchMode::Joint ? joint_n_stack_ : w.n_stack;
      auto box = [&](std::size_t i) -> const PoseBox& { return i < w.n_accepted ? w.accepted[i] : w.stack[i - w.n_accepted]; };
      const std::size_t n = w.n_accepted + n_pending;
      // Yaw on the circle: every box's yaw shifted by whole turns onto one short arc.
      YawArc arc;
      for (std::size_t i = 0; i < n; ++i) arc.add(box(i)[pose::kYaw]);
      arc.choose();
      double lo = kInf, hi = -kInf;
      for (std::size_t i = 0; i < n; ++i) {
        const Interval& y = box(i)[pose::kYaw];
        const double k = arc.turns(y);
        // Only picks the representation; the hull itself is built from shift_turns below.
        lo = std::min(lo, y.lb() + k * kTwoPi.lb());
        hi = std::max(hi, y.ub() + k * kTwoPi.lb());
      }
      const double centre_turns = n == 0 ? 0.0 : turns_to_centre(0.5 * lo + 0.5 * hi);
      for (std::size_t i = 0; i < n; ++i) {
        PoseBox b = box(i);
        b[pose::kYaw] = shift_turns(b[pose::kYaw], arc.turns(b[pose::kYaw]) + centre_turns);
        h.unite(b);
        push_merge(rr.boxes, rr.n_boxes, xy_yaw_of(b), rr.boxes_merged, scale);
      }
    }
    rr.hull = h;
    rr.yaw_ambiguous = !h.is_empty() && !(h[pose::kYaw].diam() <= kYawAmbiguousRad);
    for (std::size_t k = 0; k < 6; ++k) rr.center[k] = h.is_empty() ? 0.0 : h[k].mid();
    rr.refined = rr.center;
    out.stats.capacity_reached = out.stats.capacity_reached || rr.boxes_merged || w.kept_whole;
  }
}

void Solver::finish(Result& out) const noexcept {
  current_enclosure(out);
  if (problem_ == nullptr || status_ == SolveStatus::Infeasible || status_ == SolveStatus::InvalidProblem) return;
  if (!problem_->solver.refine) return;
  std::array<Pose, kMaxRobots> others{};
  for (std::size_t r = 0; r < n_robots_; ++r) others[r] = out.robots[r].center;
  // A second sweep only matters when robots see each other's estimates (range links).
  const int sweeps = problem_->n_inter_ranges > 0 ? 2 : 1;
  for (int sweep = 0; sweep < sweeps; ++sweep)
    for (std::size_t r = 0; r < n_robots_; ++r) {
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
  while (step(1024)) {
  }
  finish(out);
  return status_;
}

}  // namespace boundloc
