// SPDX-License-Identifier: Apache-2.0
// The filter predicates of the tracked search (SearchContext::meets_filter, cut_to_filter,
// update_enclosure) against their first definitions, kept here as the reference: one
// meet_pose() copy of the box per filter box. The results must be the same bits, so that
// the tracked search stays the alone search's tree with boxes removed.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "boundloc/interval_angle.hpp"
#include "boundloc/solver.hpp"

namespace boundloc {
namespace filter_predicates_test {

// ---- the reference: the definitions before the per-component tests ----

bool ref_meet_pose(PoseBox& b, const PoseBox& c) {
  for (std::size_t k = 0; k < 6; ++k) {
    if (k == pose::kYaw) continue;
    if (!b[k].narrow(c[k])) return false;
  }
  if (!covers_circle(c[pose::kYaw])) b[pose::kYaw] = detail::intersect_in(b[pose::kYaw], c[pose::kYaw]);
  return !b[pose::kYaw].is_empty();
}

bool ref_meets_filter(std::span<const PoseBox> filter, const PoseBox& b) {
  if (filter.empty()) return true;
  for (const PoseBox& f : filter) {
    PoseBox c = b;
    if (ref_meet_pose(c, f)) return true;
  }
  return false;
}

bool ref_cut_to_filter(std::span<const PoseBox> filter, PoseBox& b) {
  if (filter.empty()) return !b.is_empty();
  PoseBox h;
  h.set_empty();
  for (const PoseBox& f : filter) {
    PoseBox c = b;
    if (ref_meet_pose(c, f)) h.unite(c);
  }
  b = h;
  return !b.is_empty();
}

PoseBox ref_enclosure(std::span<const PoseBox> filter, std::span<const PoseBox> accepted,
                      std::span<const PoseBox> stack) {
  PoseBox h;
  h.set_empty();
  for (const PoseBox& a : accepted) h.unite(a);
  for (const PoseBox& p : stack) {
    PoseBox c = p;
    if (ref_cut_to_filter(filter, c)) h.unite(c);
  }
  return h;
}

// ---- random boxes ----

SolverWorkspace<1> g_fp_ws;

bool same_bits(const PoseBox& a, const PoseBox& b) {
  for (std::size_t k = 0; k < 6; ++k)
    if (std::bit_cast<std::uint64_t>(a[k].lb()) != std::bit_cast<std::uint64_t>(b[k].lb()) ||
        std::bit_cast<std::uint64_t>(a[k].ub()) != std::bit_cast<std::uint64_t>(b[k].ub()))
      return false;
  return true;
}

std::string show(const PoseBox& b) {
  std::string s;
  char buf[80];
  for (std::size_t k = 0; k < 6; ++k) {
    std::snprintf(buf, sizeof buf, "[%.17g, %.17g] ", b[k].lb(), b[k].ub());
    s += buf;
  }
  return s;
}

/// n in Release; n / 20 under ASan and on ARM64 (qemu); times BOUNDLOC_PROPERTY_SCALE.
int case_count(int n) {
#if defined(__SANITIZE_ADDRESS__) || defined(__aarch64__)
  n /= 20;
#endif
  const char* e = std::getenv("BOUNDLOC_PROPERTY_SCALE");
  const double v = e != nullptr ? std::atof(e) : 1.0;
  return std::max(50, static_cast<int>(n * (v > 0.0 ? v : 1.0)));
}

class Gen {
 public:
  explicit Gen(std::uint64_t seed) : rng_(seed) {}
  double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }
  int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }

  /// A bound from a small grid (so that boxes touch on a bound), or anywhere.
  double bound(double lo, double hi) {
    if (pick(2) == 0) return lo + (hi - lo) * 0.25 * pick(5);
    return uni(lo, hi);
  }
  Interval lin(double lo, double hi) {
    switch (pick(8)) {
      case 0: {
        const double x = bound(lo, hi);
        return Interval(x, x);  // degenerate
      }
      case 1: return Interval(-0.0, bound(0.0, hi));  // a signed zero on a bound
      default: {
        double a = bound(lo, hi), b = bound(lo, hi);
        if (a > b) std::swap(a, b);
        return Interval(a, b);
      }
    }
  }
  /// Yaw intervals: near the wrap at +-pi, in other representations (+-2 pi k), covering
  /// the circle, nearly covering it, degenerate, and touching a partner's bound shifted by
  /// a turn.
  Interval yaw(const Interval* partner) {
    const double pi = kPi.mid();
    const double shift = 2.0 * pi * (pick(5) - 2) * (pick(3) == 0 ? 1.0 : 0.0);
    switch (pick(10)) {
      case 0: return Interval(-pi, pi);
      case 1: {
        const double a = uni(-8.0, 8.0);
        return Interval(a, a + (pick(2) == 0 ? 6.2832 : 6.2831));  // about one turn
      }
      case 2: {
        const double a = uni(-4.0, 4.0);
        return Interval(a, a);
      }
      case 3:
        if (partner != nullptr && !partner->is_empty()) {  // touching a partner's bound, maybe a turn away
          const double t = (pick(2) == 0 ? partner->ub() : partner->lb()) + shift;
          return pick(2) == 0 ? Interval(t, t + uni(0.0, 1.0)) : Interval(t - uni(0.0, 1.0), t);
        }
        [[fallthrough]];
      case 4: {
        const double a = uni(2.5, 3.5);  // across +pi
        return Interval(a, a + uni(0.0, 1.5)) + Interval(shift);
      }
      case 5: {
        const double a = uni(-3.8, -2.8);  // across -pi
        return Interval(a, a + uni(0.0, 1.5)) + Interval(shift);
      }
      default: {
        const double a = uni(-3.5, 3.5);
        return Interval(a, a + uni(0.0, 2.5)) + Interval(shift);
      }
    }
  }
  PoseBox box(const PoseBox* partner) {
    PoseBox b;
    b[pose::kX] = lin(-2.0, 2.0);
    b[pose::kY] = lin(-2.0, 2.0);
    b[pose::kZ] = lin(0.0, 2.0);
    b[pose::kRoll] = lin(-0.1, 0.1);
    b[pose::kPitch] = lin(-0.1, 0.1);
    b[pose::kYaw] = yaw(partner != nullptr ? &(*partner)[pose::kYaw] : nullptr);
    const int e = pick(40);
    if (e == 0) b.set_empty();
    if (e == 1) b[static_cast<std::size_t>(pick(5))].set_empty();  // one empty component (not yaw)
    return b;
  }

 private:
  std::mt19937_64 rng_;
};

TEST(FilterPredicates, EqualTheirFirstDefinitionsOnRandomBoxes) {
  const int n_cases = case_count(4000);
  Gen g(20261217);
  RobotWork& w = g_fp_ws.robots[0];
  SearchContext ctx;
  ctx.ws = g_fp_ws.view();
  ctx.n_robots = 1;
  std::vector<PoseBox> filter;
  std::size_t n_meets = 0, n_cut = 0, n_boxes = 0;
  for (int i = 0; i < n_cases; ++i) {
    filter.clear();
    const int nf = g.pick(17);  // 0 .. 16 filter boxes (the tracker's 4 x 4 grid)
    for (int k = 0; k < nf; ++k) filter.push_back(g.box(nullptr));
    w.filter = std::span<const PoseBox>(filter);
    w.accepted.clear();
    w.stack.clear();
    const int na = g.pick(4), ns = g.pick(40);
    for (int k = 0; k < na; ++k) (void)w.accepted.push_back(g.box(nullptr));
    for (int k = 0; k < ns; ++k) {
      // Half the pending boxes drawn against a filter box (inside it, touching it, a turn away).
      const PoseBox* partner = nf > 0 && g.pick(2) == 0 ? &filter[static_cast<std::size_t>(g.pick(nf))] : nullptr;
      PoseBox b = g.box(partner);
      if (partner != nullptr && g.pick(3) == 0) {  // inside the partner but for yaw
        b = *partner;
        b[pose::kX] = Interval((*partner)[pose::kX].lb(), (*partner)[pose::kX].mid());
      }
      if (k > 0 && g.pick(4) == 0) {  // half of an earlier pending box (the refresh may skip it)
        b = w.stack[static_cast<std::size_t>(g.pick(k))];
        if (!b[pose::kY].is_empty()) b[pose::kY] = Interval(b[pose::kY].mid(), b[pose::kY].ub());
      }
      (void)w.stack.push_back(b);
      ++n_boxes;
      const bool m_ref = ref_meets_filter(w.filter, b);
      ASSERT_EQ(ctx.meets_filter(0, b), m_ref) << "case " << i << " box " << show(b);
      n_meets += m_ref ? 1 : 0;
      PoseBox c_ref = b, c = b;
      const bool ok_ref = ref_cut_to_filter(w.filter, c_ref);
      ASSERT_EQ(ctx.cut_to_filter(0, c), ok_ref) << "case " << i << " box " << show(b);
      ASSERT_TRUE(same_bits(c, c_ref)) << "case " << i << " box " << show(b) << "\n new " << show(c) << "\n ref "
                                       << show(c_ref);
      n_cut += ok_ref ? 1 : 0;
    }
    ctx.update_enclosure(0);
    const PoseBox e_ref = ref_enclosure(w.filter, w.accepted, w.stack);
    ASSERT_TRUE(same_bits(w.enclosure, e_ref))
        << "case " << i << "\n new " << show(w.enclosure) << "\n ref " << show(e_ref);
  }
  w.filter = {};
  w.accepted.clear();
  w.stack.clear();
  std::printf("filter predicates: %d cases, %zu boxes (%zu meet the filter, %zu cut non-empty)\n", n_cases, n_boxes,
              n_meets, n_cut);
  EXPECT_GT(n_meets, n_boxes / 10);  // the draw exercises both outcomes
  EXPECT_LT(n_meets, n_boxes);
}

}  // namespace filter_predicates_test
}  // namespace boundloc
