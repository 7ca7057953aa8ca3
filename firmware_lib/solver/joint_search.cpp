// SPDX-License-Identifier: Apache-2.0
// The joint search: the paper's SIVIA (algorithm 1) over tuples of all robots' boxes,
// kept as the reference the decoupled search is measured against (tests/bench/solver).
// Each tuple is propagated over every constraint of every robot (HC4 style): a range
// link narrows both of its ends; the widest side of the tuple, in epsilon units, is
// bisected.
#include <algorithm>

#include "boundloc/solver.hpp"

namespace boundloc {

void JointSearch::start(const SearchContext& c) noexcept {
  for (std::size_t r = 0; r < c.n_robots; ++r) {
    c.ws.robots[r].stack.clear();  // tuple 0: the contracted priors
    (void)c.ws.robots[r].stack.push_back(c.ws.robots[r].enclosure);
  }
  n_tuples_ = 1;
}

SearchStrategy::Progress JointSearch::advance(const SearchContext& c) noexcept {
  if (n_tuples_ == 0) {
    // Robots accept together: one robot without a box means every tuple was proved empty.
    bool empty = false;
    for (std::size_t r = 0; r < c.n_robots; ++r) {
      c.update_enclosure(r);
      empty = empty || c.ws.robots[r].accepted.empty();
    }
    return empty ? Progress::Infeasible : Progress::Searched;
  }
  const SolverSettings& s = c.problem->solver;
  const std::size_t idx = --n_tuples_;
  std::array<PoseBox, kMaxRobots> t;
  for (std::size_t r = 0; r < c.n_robots; ++r) {
    t[r] = c.ws.robots[r].stack[idx];
    (void)c.ws.robots[r].stack.resize(n_tuples_);  // fewer
  }
  ++c.stats->boxes_processed;
  auto meets_filters = [&]() {  // filtered robots (RobotSeed::filter): the tuple must meet their seeds
    for (std::size_t r = 0; r < c.n_robots; ++r)
      if (!c.meets_filter(r, t[r])) return false;
    return true;
  };
  if (!meets_filters()) return Progress::Box;
  std::array<Box3, kMaxRobots> q;  // the tuple's positions: the teammates of each robot
  const std::span<const Box3> teammates(q.data(), c.n_robots);
  for (int round = 0; round < kMaxPropagationRounds; ++round) {
    double sh = 0.0;
    for (std::size_t r = 0; r < c.n_robots; ++r) {
      const NormalisedWidths before = NormalisedWidths::of(t[r], s);
      for (std::size_t k = 0; k < c.n_robots; ++k) q[k] = position_of(t[k]);
      if (!c.contract(r, t[r], teammates)) return Progress::Box;
      // Range links act on both ends of the tuple: contract the other side too (not with
      // outliers allowed: each robot then counts its violated links itself).
      const RobotModel& m = c.ws.robots[r].model;
      for (std::size_t k = 0; s.max_outliers == 0 && k < m.links.size(); ++k) {
        PoseBox& o = t[m.links[k].other];
        Box3 p = position_of(o);
        ++c.stats->contractor_calls;
        if (!ctc_range(t[r][pose::kX], t[r][pose::kY], t[r][pose::kZ], p, m.links[k].range_m)) return Progress::Box;
        o[pose::kX] = p[0];
        o[pose::kY] = p[1];
        o[pose::kZ] = p[2];
      }
      sh = std::max(sh, before.shrink_to(NormalisedWidths::of(t[r], s)));
    }
    if (sh < s.stop_ratio) break;
  }
  if (!meets_filters()) return Progress::Box;
  bool all_small = true;
  std::size_t br = 0, bk = pose::kX;
  double bw = -1.0;
  for (std::size_t r = 0; r < c.n_robots; ++r) {
    if (c.is_small(r, t[r])) continue;
    all_small = false;
    const std::size_t k = c.choose_bisection(r, t[r]);
    const double w = k == pose::kYaw ? t[r][k].diam() / s.epsilon_yaw_rad : t[r][k].diam() / s.epsilon_m;
    if (w > bw) {
      bw = w;
      br = r;
      bk = k;
    }
  }
  if (all_small || n_tuples_ + 2 > kStackCapacity) {  // full: keep the tuple whole rather than lose it
    for (std::size_t r = 0; r < c.n_robots; ++r) {
      c.ws.robots[r].kept_whole = c.ws.robots[r].kept_whole || !all_small;
      c.accept(r, t[r]);
    }
    return Progress::Box;
  }
  PoseBox left, right;
  t[br].bisect(bk, left, right);
  for (std::size_t r = 0; r < c.n_robots; ++r) {
    (void)c.ws.robots[r].stack.push_back(r == br ? left : t[r]);
    (void)c.ws.robots[r].stack.push_back(r == br ? right : t[r]);
  }
  n_tuples_ += 2;
  return Progress::Box;
}

}  // namespace boundloc
