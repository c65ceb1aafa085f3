// SPDX-License-Identifier: BSD-3-Clause
#include "planner/internal/region_cache.hpp"

#include <gtest/gtest.h>

namespace gvdtg::planner::internal {
namespace {

using Cache = RegionCache<int, double>;

// Adds `key` with `value` and `box`, used in `cycle`.
void put(Cache& c, int key, double value, CellRect box, int cycle) {
  const auto [e, fresh] = c.findOrAdd(key, cycle);
  ASSERT_TRUE(fresh) << "key " << key;
  e->value = value;
  e->box = box;
}

TEST(RegionCacheTest, DropsTheEntriesAChangedBoxMeets) {
  Cache c(100);
  put(c, 1, 1.5, CellRect{0, 0, 2, 2}, 1);      // cells x, y in [0, 2)
  put(c, 2, 2.5, CellRect{5, 5, 7, 7}, 1);      // cells x, y in [5, 7)
  put(c, 3, 3.5, CellRect{10, 10, 11, 11}, 1);  // cell (10, 10)
  // [2, 4) x [0, 2) touches entry 1's box along x = 2 but holds none of its cells: nothing drops.
  c.dropReaching(false, {CellRect{2, 0, 4, 2}});
  EXPECT_EQ(c.size(), 3u);
  // [1, 3) x [1, 3) holds cell (1, 1) of entry 1, [6, 20) x [0, 6) cell (6, 5) of entry 2;
  // entry 3's (10, 10) lies outside both.
  c.dropReaching(false, {CellRect{1, 1, 3, 3}, CellRect{6, 0, 20, 6}});
  EXPECT_EQ(c.find(1, 2), nullptr);
  EXPECT_EQ(c.find(2, 2), nullptr);
  ASSERT_NE(c.find(3, 2), nullptr);
  EXPECT_EQ(c.find(3, 2)->value, 3.5);
  // An empty change drops nothing; a full reset drops everything.
  c.dropReaching(false, {CellRect{}});
  EXPECT_EQ(c.size(), 1u);
  c.dropReaching(true, {CellRect{}});
  EXPECT_TRUE(c.empty());
}

TEST(RegionCacheTest, EvictsTheEntriesUnusedSinceACycle) {
  Cache c(100);
  put(c, 1, 1.0, CellRect{0, 0, 1, 1}, 1);
  put(c, 2, 2.0, CellRect{0, 0, 1, 1}, 1);
  put(c, 3, 3.0, CellRect{0, 0, 1, 1}, 2);
  ASSERT_NE(c.find(1, 3), nullptr);  // a look-up marks entry 1 used in cycle 3
  // Entry 2 was last used in cycle 1, entry 3 in 2, entry 1 in 3.
  c.evictUnusedBefore(2);
  EXPECT_EQ(c.size(), 2u);
  EXPECT_EQ(c.find(2, 4), nullptr);
  c.evictUnusedBefore(3);  // entry 3 (cycle 2) goes, entry 1 (cycle 3) stays
  EXPECT_EQ(c.size(), 1u);
  ASSERT_NE(c.find(1, 4), nullptr);
  EXPECT_EQ(c.find(1, 4)->value, 1.0);
  // findOrAdd() of a kept key returns it, not a new entry.
  const auto [e, fresh] = c.findOrAdd(1, 5);
  EXPECT_FALSE(fresh);
  EXPECT_EQ(e->value, 1.0);
  EXPECT_EQ(e->used, 5);
}

TEST(RegionCacheTest, OverCapacityDropsAllAtTheNextChange) {
  Cache c(2);
  put(c, 1, 1.0, CellRect{0, 0, 1, 1}, 1);
  put(c, 2, 2.0, CellRect{0, 0, 1, 1}, 1);
  c.dropReaching(false, {CellRect{50, 50, 51, 51}});  // 2 entries: within capacity, none met
  EXPECT_EQ(c.size(), 2u);
  put(c, 3, 3.0, CellRect{0, 0, 1, 1}, 1);
  c.dropReaching(false, {CellRect{50, 50, 51, 51}});  // 3 > 2: all dropped though none is met
  EXPECT_TRUE(c.empty());
  put(c, 4, 4.0, CellRect{0, 0, 1, 1}, 1);
  put(c, 5, 5.0, CellRect{0, 0, 1, 1}, 1);
  c.dropIf([](int key, const Cache::Entry& e) { return key == 4 && e.value == 4.0; });
  EXPECT_EQ(c.size(), 1u);
  EXPECT_NE(c.find(5, 1), nullptr);
}

}  // namespace
}  // namespace gvdtg::planner::internal
