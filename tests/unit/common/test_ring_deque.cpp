// RingDeque (common/ring_deque.hpp): the same order as std::deque under the
// queue operations the delayed links use, across the ring's wrap and its
// growth, and no allocation once it holds what it is sized for.
#include <gtest/gtest.h>

#include <cstdint>
#include <deque>
#include <random>
#include <vector>

#include "kestrel/common/ring_deque.hpp"
#include "kestrel_nodes/alloc_counter.hpp"

using kestrel::RingDeque;

namespace {

std::vector<int> contents(const RingDeque<int>& q) {
  std::vector<int> v;
  for (size_t i = 0; i < q.size(); ++i) v.push_back(q[i]);
  return v;
}

}  // namespace

TEST(RingDeque, KeepsTheOrderOfADequeThroughWrapAndGrowth) {
  // Random pushes, sorted inserts (from the back, as the links keep arrival
  // order) and pops, against std::deque doing the same.
  std::mt19937 rng(7);
  for (const size_t capacity : {0u, 1u, 3u, 16u}) {
    RingDeque<int> q(capacity);
    std::deque<int> ref;
    for (int step = 0; step < 2000; ++step) {
      const unsigned op = rng() % 3;
      if (op == 0) {
        const int v = static_cast<int>(rng() % 100);
        q.push_back(v);
        ref.push_back(v);
      } else if (op == 1) {
        const int v = static_cast<int>(rng() % 100);
        size_t at = q.size();
        while (at > 0 && q[at - 1] > v) --at;
        q.insert(at, v);
        ref.insert(ref.begin() + static_cast<std::ptrdiff_t>(at), v);
      } else if (!ref.empty()) {
        ASSERT_EQ(q.front(), ref.front());
        q.pop_front();
        ref.pop_front();
      }
      ASSERT_EQ(q.size(), ref.size()) << "capacity " << capacity << ", step " << step;
      ASSERT_EQ(contents(q), std::vector<int>(ref.begin(), ref.end())) << "capacity " << capacity << ", step " << step;
      if (!ref.empty()) {
        ASSERT_EQ(q.back(), ref.back());
      }
    }
  }
}

TEST(RingDeque, GrowsOnlyWhenFull) {
  RingDeque<int> q(3);
  EXPECT_EQ(q.capacity(), 3u);
  for (int i = 0; i < 3; ++i) q.push_back(i);
  EXPECT_EQ(q.capacity(), 3u);
  q.insert(1, 9);
  EXPECT_EQ(q.capacity(), 6u);
  EXPECT_EQ(contents(q), (std::vector<int>{0, 9, 1, 2}));
}

TEST(RingDeque, DoesNotAllocateWithinItsCapacity) {
  RingDeque<int64_t> q(8);
  namespace alloc = kestrel_nodes::alloc;
  const uint64_t before = alloc::count();
  {
    alloc::ArmedScope armed;
    for (int64_t tick = 0; tick < 10000; ++tick) {
      q.insert(q.size(), tick);
      if (q.size() > 5) q.pop_front();
      if (tick % 3 == 0) q.insert(0, -tick);
      if (q.size() > 7) q.pop_front();
    }
  }
  EXPECT_EQ(alloc::count() - before, 0u);
  EXPECT_EQ(q.capacity(), 8u);
}
