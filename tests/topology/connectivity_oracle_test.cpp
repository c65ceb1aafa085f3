// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/topology/connectivity_oracle.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include <random>
#include <set>

#include "gvdtg/common/error.hpp"
#include "topology/topology_test_util.hpp"

namespace gvdtg::topology {
namespace {

using testing::gridFromAscii;
using testing::randomMap;

ConnectivityParams plain(std::size_t capacity = 100000) {
  ConnectivityParams p;
  p.robot_radius_m = 0.0;
  p.cache_capacity = capacity;
  return p;
}

TEST(ConnectivityOracleTest, PlainSegmentBlockedByWallAndUnknown) {
  const OccupancyGrid g = gridFromAscii({
      "..........",
      "....#.....",
      "....#..?..",
      "..........",
  });
  ConnectivityOracle o(plain());
  o.reset(g);
  // Row 3 (top) is open end to end; the wall occupies x=4 on rows 1..2 (y=2,1).
  EXPECT_TRUE(o.connected(CellIndex{0, 3}, CellIndex{9, 3}));
  EXPECT_FALSE(o.connected(CellIndex{0, 2}, CellIndex{9, 2}));
  EXPECT_TRUE(o.connected(CellIndex{0, 0}, CellIndex{9, 0}));
  // Unknown blocks: (7,1) is '?'.
  EXPECT_FALSE(o.connected(CellIndex{5, 1}, CellIndex{9, 1}));
  EXPECT_FALSE(o.connected(CellIndex{7, 1}, CellIndex{7, 1}));
  EXPECT_TRUE(o.connected(CellIndex{6, 1}, CellIndex{6, 1}));
  // Symmetric, and out of bounds is never connected.
  EXPECT_EQ(o.connected(CellIndex{9, 2}, CellIndex{0, 2}), o.connected(CellIndex{0, 2}, CellIndex{9, 2}));
  EXPECT_FALSE(o.connected(CellIndex{-1, 0}, CellIndex{3, 0}));
  EXPECT_FALSE(o.connected(CellIndex{0, 0}, CellIndex{10, 0}));
}

TEST(ConnectivityOracleTest, CachedAnswersEqualLineOfSightOnRandomGrids) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const OccupancyGrid g = randomMap(rng, 40, 30, 12, 2);
    ConnectivityOracle o(plain());
    o.reset(g);
    std::uniform_int_distribution<int> px(0, 39);
    std::uniform_int_distribution<int> py(0, 29);
    for (int k = 0; k < 400; ++k) {
      const CellIndex a{px(rng), py(rng)};
      const CellIndex b{px(rng), py(rng)};
      const bool first = o.connected(a, b);
      EXPECT_EQ(first, lineOfSight(g, a, b));
      EXPECT_EQ(o.connected(b, a), first);  // second query is a hit, same answer
    }
    EXPECT_GT(o.stats().hits, 0u);
  }
}

TEST(ConnectivityOracleTest, RobotMaskIsInflatedGridAndSegmentsAreDiskSafe) {
  std::mt19937 rng(5);
  ConnectivityParams p;
  p.robot_radius_m = 0.105;
  for (int trial = 0; trial < 10; ++trial) {
    const OccupancyGrid g = randomMap(rng, 50, 40, 10, 2);
    ConnectivityOracle o(p);
    o.reset(g);
    EXPECT_EQ(o.blockedMask(), inflate(g, o.inflationRadius(), true));
    std::uniform_int_distribution<int> px(0, 49);
    std::uniform_int_distribution<int> py(0, 39);
    std::uniform_real_distribution<double> off(-0.499, 0.499);
    int connected = 0;
    for (int k = 0; k < 300; ++k) {
      const CellIndex a{px(rng), py(rng)};
      const CellIndex b{px(rng), py(rng)};
      if (!o.connected(a, b)) continue;
      ++connected;
      // Any points inside the two cells: the disk swept between them is clear.
      const Point2 pa = g.cellToWorld(a) + g.resolution() * Point2{off(rng), off(rng)};
      const Point2 pb = g.cellToWorld(b) + g.resolution() * Point2{off(rng), off(rng)};
      EXPECT_TRUE(testing::diskPathCollisionFree(g, {pa, g.cellToWorld(a), g.cellToWorld(b), pb}, p.robot_radius_m))
          << "a=(" << a.x << "," << a.y << ") b=(" << b.x << "," << b.y << ")";
    }
    EXPECT_GT(connected, 0);
  }
}

TEST(ConnectivityOracleTest, LruEvictsLeastRecentlyUsed) {
  const OccupancyGrid g(10, 10, 0.05, {}, CellState::Free);
  ConnectivityOracle o(plain(3));
  o.reset(g);
  const CellIndex a{0, 0}, b{5, 5}, c{9, 0}, d{0, 9}, e{9, 9};
  o.connected(a, b);
  o.connected(a, c);
  o.connected(a, d);
  EXPECT_EQ(o.cacheSize(), 3u);
  EXPECT_EQ(o.stats().misses, 3u);
  o.connected(b, a);  // hit, (a,b) becomes most recent
  EXPECT_EQ(o.stats().hits, 1u);
  o.connected(a, e);  // evicts (a,c), the least recent
  EXPECT_EQ(o.cacheSize(), 3u);
  EXPECT_EQ(o.stats().lru_evictions, 1u);
  EXPECT_TRUE(o.isCached(a, b));
  EXPECT_FALSE(o.isCached(a, c));
  EXPECT_TRUE(o.isCached(a, d));
  EXPECT_TRUE(o.isCached(e, a));
  EXPECT_DOUBLE_EQ(o.stats().hitRate(), 1.0 / 5.0);
}

// Reference for invalidation: the prefix of the supercover the original check visited (up to the
// first cell blocked in the old mask) crosses a cell whose blocked state changed.
bool prefixCrosses(const OccupancyGrid& g, const std::vector<std::uint8_t>& old_mask,
                   const std::vector<std::uint8_t>& new_mask, CellIndex a, CellIndex b) {
  if (g.index(a) > g.index(b)) std::swap(a, b);
  bool hit = false;
  forEachSupercoverCell(a, b, [&](int x, int y) {
    const std::size_t i = g.index(x, y);
    if (old_mask[i] != new_mask[i]) {
      hit = true;
      return false;
    }
    return old_mask[i] == 0;
  });
  return hit;
}

// Reference for what must stay cached: no changed cell lies in a bucket overlapping the
// segment's bounding box (the oracle's stamp test is finer than that, never coarser).
bool bboxBucketsChanged(const OccupancyGrid& g, const std::vector<std::uint8_t>& old_mask,
                        const std::vector<std::uint8_t>& new_mask, CellIndex a, CellIndex b, int bucket) {
  const int bx0 = std::min(a.x, b.x) / bucket, bx1 = std::max(a.x, b.x) / bucket;
  const int by0 = std::min(a.y, b.y) / bucket, by1 = std::max(a.y, b.y) / bucket;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (old_mask[i] == new_mask[i]) continue;
    const CellIndex c = g.cellOf(i);
    if (c.x / bucket >= bx0 && c.x / bucket <= bx1 && c.y / bucket >= by0 && c.y / bucket <= by1) return true;
  }
  return false;
}

TEST(ConnectivityOracleTest, SegmentBucketsHoldEverySupercoverCell) {
  std::mt19937 rng(29);
  ConnectivityParams p = plain();
  p.bucket_cells = 4;
  const OccupancyGrid g(70, 45, 0.05, {}, CellState::Free);
  ConnectivityOracle o(p);
  o.reset(g);
  std::uniform_int_distribution<int> px(0, 69), py(0, 44), small(0, 12);
  for (int k = 0; k < 3000; ++k) {
    // Short and long segments, with exact corner passes (diagonals) included.
    const CellIndex a{px(rng), py(rng)};
    CellIndex b{px(rng), py(rng)};
    if (k % 3 == 0) b = {std::min(69, a.x + small(rng)), std::min(44, a.y + small(rng))};
    if (k % 5 == 0) {
      const int d = std::min({69 - a.x, 44 - a.y, small(rng)});
      b = {a.x + d, a.y + d};
    }
    std::set<std::pair<int, int>> buckets;
    o.forEachSegmentBucket(a, b, [&](int bx, int by) { buckets.insert({bx, by}); });
    forEachSupercoverCell(a, b, [&](int x, int y) {
      EXPECT_TRUE(buckets.count({x / 4, y / 4}))
          << "cell (" << x << "," << y << ") of (" << a.x << "," << a.y << ")-(" << b.x << "," << b.y << ")";
      return true;
    });
  }
}

TEST(ConnectivityOracleTest, DeltaInvalidatesTheEntriesWhoseCellsChanged) {
  std::mt19937 rng(23);
  for (const double radius : {0.0, 0.105}) {
    ConnectivityParams p = plain();
    p.robot_radius_m = radius;
    p.bucket_cells = 8;
    OccupancyGrid g = randomMap(rng, 60, 50, 12, 3);
    ConnectivityOracle o(p);
    o.reset(g);
    std::uniform_int_distribution<int> px(0, 59);
    std::uniform_int_distribution<int> py(0, 49);
    for (int cycle = 0; cycle < 15; ++cycle) {
      std::vector<std::pair<CellIndex, CellIndex>> pairs;
      for (int k = 0; k < 300; ++k) {
        pairs.push_back({{px(rng), py(rng)}, {px(rng), py(rng)}});
        o.connected(pairs.back().first, pairs.back().second);
      }
      // A small patch changes state.
      OccupancyGrid next = g;
      const int x0 = px(rng);
      const int y0 = py(rng);
      std::uniform_int_distribution<int> st(0, 2);
      for (int y = y0; y < std::min(50, y0 + 4); ++y) {
        for (int x = x0; x < std::min(60, x0 + 4); ++x) next(x, y) = static_cast<CellState>(st(rng));
      }
      const std::vector<std::uint8_t> old_mask = o.blockedMask();
      std::vector<bool> cached_before;
      for (const auto& [a, b] : pairs) cached_before.push_back(o.isCached(a, b));
      const MapDelta mask_delta = o.update(next, diff(g, next));
      const std::vector<std::uint8_t> full = radius > 0.0 ? inflate(next, o.inflationRadius(), true) : [&] {
        std::vector<std::uint8_t> m(next.size());
        for (std::size_t i = 0; i < next.size(); ++i) m[i] = next[i] == CellState::Free ? 0 : 1;
        return m;
      }();
      ASSERT_EQ(o.blockedMask(), full) << "incremental mask differs from a full inflation, cycle " << cycle;
      std::size_t expect_changed = 0;
      for (std::size_t i = 0; i < full.size(); ++i) expect_changed += old_mask[i] != full[i] ? 1 : 0;
      EXPECT_EQ(mask_delta.changed.size(), expect_changed);
      for (std::size_t k = 0; k < pairs.size(); ++k) {
        const auto& [a, b] = pairs[k];
        if (!cached_before[k]) continue;
        // A changed cell on the checked prefix always invalidates; a change away from every
        // bucket of the segment's box never does.
        if (prefixCrosses(next, old_mask, full, a, b)) {
          EXPECT_FALSE(o.isCached(a, b));
        }
        if (!bboxBucketsChanged(next, old_mask, full, a, b, p.bucket_cells)) {
          EXPECT_TRUE(o.isCached(a, b));
        }
        EXPECT_EQ(o.connected(a, b), o.connectedUncached(a, b));
      }
      g = next;
    }
    EXPECT_GT(o.stats().invalidations, 0u);
  }
}

TEST(ConnectivityOracleTest, MissWalksEqualTheGenericSupercoverAfterDeltas) {
  // Cache misses walk the supercover with a stepped pointer: with a one-entry cache nearly every
  // query is a miss and must equal connectedUncached() (walkSupercover with a cell visitor)
  // after each incremental update, with and without inflation, in all eight directions and
  // through exact corners (pairs on diagonals are frequent on a small map).
  std::mt19937 rng(57);
  for (const double radius : {0.0, 0.105}) {
    ConnectivityParams p = plain();
    p.robot_radius_m = radius;
    p.cache_capacity = 1;
    OccupancyGrid g = randomMap(rng, 61, 45, 10, 3);
    ConnectivityOracle o(p);
    o.reset(g);
    std::uniform_int_distribution<int> px(0, 60), py(0, 44), st(0, 2), d(-12, 12);
    std::size_t yes = 0, no = 0;
    for (int cycle = 0; cycle < 20; ++cycle) {
      OccupancyGrid next = g;
      const int x0 = px(rng), y0 = py(rng);
      for (int y = y0; y < std::min(45, y0 + 6); ++y)
        for (int x = x0; x < std::min(61, x0 + 6); ++x) next(x, y) = static_cast<CellState>(st(rng));
      o.update(next, diff(g, next));
      for (int k = 0; k < 600; ++k) {
        const CellIndex a{px(rng), py(rng)};
        const int e = d(rng);
        // A third of the pairs exactly diagonal (the corner rule at every step).
        const CellIndex b = k % 3 == 0
                                ? CellIndex{std::clamp(a.x + e, 0, 60), std::clamp(a.y + (k % 2 ? e : -e), 0, 44)}
                                : CellIndex{px(rng), py(rng)};
        const bool want = o.connectedUncached(a, b);
        ASSERT_EQ(o.connected(a, b), want) << a.x << "," << a.y << " -> " << b.x << "," << b.y;
        ++(want ? yes : no);
      }
      g = next;
    }
    EXPECT_GT(yes, 300u);
    EXPECT_GT(no, 300u);
  }
}

TEST(ConnectivityOracleTest, FullResetDeltaAdoptsNewGeometry) {
  ConnectivityOracle o(plain());
  const OccupancyGrid a(10, 10, 0.05, {}, CellState::Free);
  o.update(a, diff(OccupancyGrid{}, a));
  EXPECT_TRUE(o.connected(CellIndex{0, 0}, CellIndex{9, 9}));
  const OccupancyGrid b(20, 5, 0.05, {}, CellState::Occupied);
  const MapDelta d = o.update(b, diff(a, b));
  EXPECT_TRUE(d.full_reset);
  EXPECT_EQ(o.cacheSize(), 0u);
  EXPECT_FALSE(o.connected(CellIndex{0, 0}, CellIndex{19, 4}));
}

TEST(ConnectivityOracleTest, InvalidParamsThrow) {
  ConnectivityParams p;
  p.robot_radius_m = -1.0;
  EXPECT_THROW(ConnectivityOracle{p}, InvalidParamsError);
  p = {};
  p.cache_capacity = 0;
  EXPECT_THROW(ConnectivityOracle{p}, InvalidParamsError);
  p = {};
  p.bucket_cells = 0;
  EXPECT_THROW(ConnectivityOracle{p}, InvalidParamsError);
}

}  // namespace
}  // namespace gvdtg::topology
