// SPDX-License-Identifier: MIT
// The tournament tree always exposes the earliest event, with deterministic ties.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <vector>

#include "ls/event_tree.hpp"
#include "rng.hpp"

using namespace phistar::engine;

TEST(EventTree, MinimumAfterRandomUpdates) {
  const std::size_t n = 1000;
  EventTree tree(n);
  std::vector<double> t(n, std::numeric_limits<double>::infinity());
  Rng rng(3, 0);
  for (int k = 0; k < 20000; ++k) {
    const auto i = static_cast<std::size_t>(rng.uniform() * n);
    t[i] = rng.uniform();
    tree.update(i, t[i]);
    const auto it = std::min_element(t.begin(), t.end());
    ASSERT_EQ(tree.top_time(), *it);
    ASSERT_EQ(tree.top(), static_cast<std::size_t>(
                              it - t.begin()));  // first minimum: the lower index wins ties
  }
}

TEST(EventTree, ShiftKeepsOrder) {
  EventTree tree(5);
  for (std::size_t i = 0; i < 5; ++i) tree.update(i, 10.0 + static_cast<double>(5 - i));
  tree.shift(10.0);
  EXPECT_EQ(tree.top(), 4u);
  EXPECT_DOUBLE_EQ(tree.top_time(), 1.0);
}
