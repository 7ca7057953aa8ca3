// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <numeric>
#include <span>
#include <type_traits>

#include "support/alloc_guard.hpp"
#include "boundloc/static_vector.hpp"

namespace boundloc {
namespace {

struct Item {
  int a = 0;
  double b = 0.0;
  bool operator==(const Item&) const = default;
};

static_assert(std::is_trivially_copyable_v<StaticVector<Item, 4>>);
static_assert(std::is_standard_layout_v<StaticVector<Item, 4>>);
static_assert(StaticVector<Item, 4>::capacity() == 4);

constexpr int constexpr_sum() {
  StaticVector<int, 3> v;
  if (!v.push_back(1) || !v.push_back(2) || !v.push_back(3) || v.push_back(4)) return -1;
  int s = 0;
  for (int x : v) s += x;
  return s;
}
static_assert(constexpr_sum() == 6);

TEST(StaticVector, PushToFullThenRefused) {
  StaticVector<Item, 3> v;
  EXPECT_TRUE(v.empty());
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(v.push_back(Item{i, 0.5 * i}));
  EXPECT_TRUE(v.full());
  EXPECT_FALSE(v.push_back(Item{9, 9.0}));
  EXPECT_EQ(v.emplace_back(9, 9.0), nullptr);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v.back(), (Item{2, 1.0}));
}

TEST(StaticVector, EmplaceReturnsTheNewValue) {
  StaticVector<Item, 2> v;
  Item* p = v.emplace_back(4, 2.5);
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p, &v[0]);
  EXPECT_EQ(*p, (Item{4, 2.5}));
}

TEST(StaticVector, ClearAndResize) {
  StaticVector<int, 4> v;
  EXPECT_TRUE(v.push_back(7));
  v.clear();
  EXPECT_TRUE(v.empty());
  EXPECT_TRUE(v.resize(3));
  EXPECT_EQ(v.size(), 3u);
  for (int x : v) EXPECT_EQ(x, 0);  // new values are T{}
  EXPECT_FALSE(v.resize(5));
  EXPECT_EQ(v.size(), 3u);
  v.pop_back();
  EXPECT_EQ(v.size(), 2u);
}

TEST(StaticVector, IterationAndSpan) {
  StaticVector<int, 5> v;
  for (int i = 1; i <= 4; ++i) EXPECT_TRUE(v.push_back(i));
  EXPECT_EQ(std::accumulate(v.begin(), v.end(), 0), 10);
  std::span<const int> s = v;
  EXPECT_EQ(s.size(), 4u);
  EXPECT_EQ(s.data(), v.data());
  EXPECT_EQ(v.span().back(), 4);
}

TEST(StaticVector, CopyIsIndependent) {
  StaticVector<Item, 3> a;
  EXPECT_TRUE(a.push_back(Item{1, 1.0}));
  StaticVector<Item, 3> b = a;
  EXPECT_TRUE(b.push_back(Item{2, 2.0}));
  EXPECT_EQ(a.size(), 1u);
  EXPECT_EQ(b.size(), 2u);
  b.pop_back();
  EXPECT_EQ(a, b);
}

TEST(StaticVector, NoAllocation) {
  test::AllocGuard g;
  StaticVector<Item, 64> v;
  for (int i = 0; i < 70; ++i) (void)v.push_back(Item{i, 0.0});
  StaticVector<Item, 64> w = v;
  w.clear();
  EXPECT_TRUE(w.resize(10));
  EXPECT_EQ(v.size(), 64u);
  EXPECT_EQ(g.count(), 0u);
}

}  // namespace
}  // namespace boundloc
