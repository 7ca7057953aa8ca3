// SPDX-License-Identifier: Apache-2.0
// merge_boxes() with its Morton keys computed once per box against its first definition
// (a key per comparison of the sort), kept here as the reference: the same boxes in the
// same order, ties of the key included.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "boundloc/tracker.hpp"

namespace boundloc {
namespace merge_order_test {

/// Bit i of v (i < 10) at bit 3 i.
std::uint32_t interleave3(std::uint32_t v) {
  std::uint32_t r = 0;
  for (std::uint32_t bit = 0; bit < 10; ++bit) r |= ((v >> bit) & 1u) << (3u * bit);
  return r;
}

/// The first merge_boxes(): sort by a key computed at each comparison, then merge
/// neighbours (halving rounds, then just enough pairs).
std::size_t reference_merge(std::vector<XyYawBox>& v, std::size_t cap) {
  std::size_t n = v.size();
  if (cap == 0 || n <= cap) return n;
  XyYawBox h = v.front();
  for (const XyYawBox& b : v) h.unite(b);
  auto morton = [&h](const XyYawBox& b) {
    std::uint32_t k = 0;
    for (std::size_t d = 0; d < 3; ++d) {
      const double f = h[d].diam() > 0.0 ? (b[d].mid() - h[d].lb()) / h[d].diam() : 0.0;
      k |= interleave3(static_cast<std::uint32_t>(std::clamp(f * 1023.0, 0.0, 1023.0))) << d;
    }
    return k;
  };
  std::sort(v.begin(), v.end(), [&morton](const XyYawBox& a, const XyYawBox& b) { return morton(a) < morton(b); });
  std::vector<XyYawBox> w;
  while (v.size() > 2 * cap) {
    w.clear();
    for (std::size_t i = 0; i < v.size(); i += 2) w.push_back(i + 1 < v.size() ? hull(v[i], v[i + 1]) : v[i]);
    v.swap(w);
  }
  std::size_t pairs = v.size() - cap;
  w.clear();
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (pairs > 0 && i % 2 == 0 && i + 1 < v.size()) {
      w.push_back(hull(v[i], v[i + 1]));
      --pairs;
      ++i;
    } else {
      w.push_back(v[i]);
    }
  }
  v.swap(w);
  return v.size();
}

/// Bit-for-bit equality (an XyYawBox is six doubles, no padding).
bool same_bits(const XyYawBox& a, const XyYawBox& b) { return std::memcmp(&a, &b, sizeof(XyYawBox)) == 0; }

std::array<XyYawBox, 2 * kMaxSubpavingBoxes> g_boxes;

TEST(TrackerMerge, SameBoxesInTheSameOrderAsTheFirstDefinition) {
  std::mt19937_64 rng(1217);
  auto uni = [&rng](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  int cases = 0;
  for (const std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{64}, std::size_t{65}, std::size_t{129},
                              std::size_t{300}, kMaxSubpavingBoxes, kMaxSubpavingBoxes + 1, 2 * kMaxSubpavingBoxes}) {
    for (const std::size_t cap : {std::size_t{0}, std::size_t{1}, std::size_t{7}, kMaxTrackBoxes}) {
      for (int rep = 0; rep < 3; ++rep) {
        std::vector<XyYawBox> ref(n);
        for (std::size_t i = 0; i < n; ++i) {
          // rep 0: few centres, boxes of several sizes around each (ties of the key); rep 2:
          // a degenerate hull side (yaw).
          const double x = rep == 0 ? std::floor(uni(0, 4)) : uni(-3, 3),
                       y = rep == 0 ? std::floor(uni(0, 3)) : uni(0, 6);
          const double a = rep == 2 ? 0.5 : uni(2.5, 3.8), r = 0.01 * static_cast<double>(1 + i % 5);
          ref[i] = XyYawBox(std::array<Interval, 3>{Interval(x - r, x + r), Interval(y - r, y + r),
                                                    Interval(a, a + (rep == 2 ? 0.0 : 0.05))});
          g_boxes[i] = ref[i];
        }
        const std::size_t m = merge_boxes(std::span<XyYawBox>(g_boxes.data(), g_boxes.size()), n, cap);
        const std::size_t m_ref = reference_merge(ref, cap);
        ASSERT_EQ(m, m_ref) << "n " << n << " cap " << cap;
        for (std::size_t i = 0; i < m; ++i) ASSERT_TRUE(same_bits(g_boxes[i], ref[i])) << "n " << n << " box " << i;
        ++cases;
      }
    }
  }
  std::printf("merge order: %d cases\n", cases);
}

}  // namespace merge_order_test
}  // namespace boundloc
