// SPDX-License-Identifier: BSD-3-Clause
// Structures of the clustering stage: the per-bucket segment test behind the cache's
// freshness check, the batched lookups of ConnectivityOracle::connectedMany(), long miss walks,
// and the mean shift's dense node table (checked against a plain re-implementation of one
// shift).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <vector>

#include "gvdtg/topology/connectivity_oracle.hpp"
#include "gvdtg/topology/mean_shift.hpp"
#include "topology/topology_test_util.hpp"

namespace gvdtg::topology {
namespace {

using testing::randomMap;

ConnectivityParams plainParams(std::size_t capacity, int bucket) {
  ConnectivityParams p;
  p.robot_radius_m = 0.0;
  p.cache_capacity = capacity;
  p.bucket_cells = bucket;
  return p;
}

std::set<std::pair<int, int>> walkedBuckets(const ConnectivityOracle& o, CellIndex a, CellIndex b) {
  std::set<std::pair<int, int>> out;
  o.forEachSegmentBucket(a, b, [&](int bx, int by) { out.insert({bx, by}); });
  return out;
}

TEST(SegmentTouchesBucketTest, HandmadeSegments) {
  const OccupancyGrid g(16, 12, 0.05, {}, CellState::Free);  // buckets of 4: 4 x 3
  ConnectivityOracle o(plainParams(100, 4));
  o.reset(g);
  // Horizontal, row 0, cells 0..7: buckets (0,0) and (1,0) only.
  for (int bx = 0; bx < 4; ++bx) {
    for (int by = 0; by < 3; ++by) {
      EXPECT_EQ(o.segmentTouchesBucket({0, 0}, {7, 0}, bx, by), by == 0 && bx <= 1) << bx << "," << by;
    }
  }
  // The diagonal (0,0)-(7,7) passes exactly through the bucket corner (4,4) (centres at +0.5):
  // with the closed segment, all four buckets around that corner are touched, none other.
  for (int bx = 0; bx < 4; ++bx) {
    for (int by = 0; by < 3; ++by) {
      EXPECT_EQ(o.segmentTouchesBucket({0, 0}, {7, 7}, bx, by), bx <= 1 && by <= 1) << bx << "," << by;
      EXPECT_EQ(o.segmentTouchesBucket({7, 7}, {0, 0}, bx, by), bx <= 1 && by <= 1) << bx << "," << by;
    }
  }
  // A single cell touches its own bucket only.
  EXPECT_TRUE(o.segmentTouchesBucket({9, 5}, {9, 5}, 2, 1));
  EXPECT_FALSE(o.segmentTouchesBucket({9, 5}, {9, 5}, 2, 0));
  EXPECT_FALSE(o.segmentTouchesBucket({9, 5}, {9, 5}, 1, 1));
  // Out-of-range bucket columns are never touched.
  EXPECT_FALSE(o.segmentTouchesBucket({0, 0}, {15, 11}, -1, 0));
  EXPECT_FALSE(o.segmentTouchesBucket({0, 0}, {15, 11}, 4, 2));
}

TEST(SegmentTouchesBucketTest, EqualsTheBucketWalkOnRandomSegments) {
  std::mt19937 rng(71);
  for (const int bucket : {3, 4, 5, 16}) {
    const OccupancyGrid g(70, 45, 0.05, {}, CellState::Free);
    ConnectivityOracle o(plainParams(100, bucket));
    o.reset(g);
    const int nbx = (70 + bucket - 1) / bucket, nby = (45 + bucket - 1) / bucket;
    std::uniform_int_distribution<int> px(0, 69), py(0, 44), small(-9, 9);
    for (int k = 0; k < 1500; ++k) {
      const CellIndex a{px(rng), py(rng)};
      CellIndex b{px(rng), py(rng)};
      if (k % 3 == 0) b = {std::clamp(a.x + small(rng), 0, 69), std::clamp(a.y + small(rng), 0, 44)};
      if (k % 5 == 0) {  // exact diagonals: corner passes
        const int d = small(rng);
        b = {std::clamp(a.x + d, 0, 69), std::clamp(a.y + (k % 2 ? d : -d), 0, 44)};
      }
      const auto walked = walkedBuckets(o, a, b);
      for (int bx = -1; bx <= nbx; ++bx) {
        for (int by = -1; by <= nby; ++by) {
          ASSERT_EQ(o.segmentTouchesBucket(a, b, bx, by), walked.count({bx, by}) == 1)
              << "bucket " << bucket << " (" << bx << "," << by << ") of (" << a.x << "," << a.y << ")-(" << b.x << ","
              << b.y << ")";
        }
      }
    }
  }
}

TEST(ConnectivityFreshnessTest, AnEntryIsStaleExactlyWhenABucketOfItsSegmentChanged) {
  // After every pair is validated, 1..10 mask updates follow (small patches: a few stamped
  // buckets, tested one by one; large ones: many, the bucket walk; and more than the 8 recent
  // epochs: the walk). isCached() must be false exactly when a bucket the segment walk visits
  // held a changed mask cell in one of those updates, and the answers must stay exact.
  std::mt19937 rng(83);
  const int w = 80, h = 60, bucket = 4;
  OccupancyGrid g = randomMap(rng, w, h, 14, 3);
  ConnectivityOracle o(plainParams(1 << 20, bucket));
  o.reset(g);
  std::uniform_int_distribution<int> px(0, w - 1), py(0, h - 1), st(0, 2), gap(1, 10), side(1, 3), big(12, 30);
  std::vector<std::pair<CellIndex, CellIndex>> pairs;
  for (int k = 0; k < 400; ++k) pairs.push_back({{px(rng), py(rng)}, {px(rng), py(rng)}});
  std::size_t stale_seen = 0, fresh_seen = 0;
  for (int round = 0; round < 25; ++round) {
    for (const auto& [a, b] : pairs) ASSERT_EQ(o.connected(a, b), o.connectedUncached(a, b));
    std::set<std::pair<int, int>> changed_buckets;
    const int updates = gap(rng);
    for (int u = 0; u < updates; ++u) {
      OccupancyGrid next = g;
      const int patches = round % 3 == 0 ? 4 : 1;
      for (int q = 0; q < patches; ++q) {
        const int s = round % 4 == 1 ? big(rng) : side(rng);
        const int x0 = px(rng), y0 = py(rng);
        for (int y = y0; y < std::min(h, y0 + s); ++y)
          for (int x = x0; x < std::min(w, x0 + s); ++x) next(x, y) = static_cast<CellState>(st(rng));
      }
      const MapDelta d = o.update(next, diff(g, next));
      for (const std::size_t i : d.changed) {
        const CellIndex c = g.cellOf(i);
        changed_buckets.insert({c.x / bucket, c.y / bucket});
      }
      g = next;
    }
    for (const auto& [a, b] : pairs) {
      if (a == b) continue;
      bool touched = false;
      for (const auto& bk : walkedBuckets(o, a, b)) touched = touched || changed_buckets.count(bk) == 1;
      ASSERT_EQ(o.isCached(a, b), !touched)
          << "round " << round << " (" << a.x << "," << a.y << ")-(" << b.x << "," << b.y << ")";
      ++(touched ? stale_seen : fresh_seen);
    }
  }
  EXPECT_GT(stale_seen, 500u);
  EXPECT_GT(fresh_seen, 500u);
}

TEST(ConnectedManyTest, SameAnswersCacheAndCountersAsOneCallPerPair) {
  // Two oracles on the same maps: one asked through connectedMany(), the other pair by pair. A
  // small cache makes evictions frequent, so any difference in the order of the cache updates
  // would show in the counters or in later answers. Origins and targets include out-of-map
  // cells and the origin itself.
  std::mt19937 rng(91);
  for (const double radius : {0.0, 0.105}) {
    ConnectivityParams p = plainParams(64, 8);
    p.robot_radius_m = radius;
    OccupancyGrid g = randomMap(rng, 60, 50, 12, 3);
    ConnectivityOracle batch(p), single(p);
    batch.reset(g);
    single.reset(g);
    std::uniform_int_distribution<int> px(-2, 61), py(-2, 51), n(0, 40), st(0, 2);
    for (int cycle = 0; cycle < 30; ++cycle) {
      for (int q = 0; q < 20; ++q) {
        const CellIndex a{px(rng), py(rng)};
        std::vector<CellIndex> bs(static_cast<std::size_t>(n(rng)));
        for (CellIndex& b : bs) b = {px(rng), py(rng)};
        if (!bs.empty()) bs[bs.size() / 2] = a;
        std::vector<std::uint8_t> got(bs.size(), 7);
        batch.connectedMany(a, bs.data(), bs.size(), got.data());
        for (std::size_t k = 0; k < bs.size(); ++k) {
          const bool want = single.connected(a, bs[k]);
          ASSERT_EQ(got[k], want ? 1 : 0) << k;
          ASSERT_EQ(want, single.connectedUncached(a, bs[k]));
        }
        ASSERT_EQ(batch.stats().hits, single.stats().hits);
        ASSERT_EQ(batch.stats().misses, single.stats().misses);
        ASSERT_EQ(batch.stats().lru_evictions, single.stats().lru_evictions);
        ASSERT_EQ(batch.stats().invalidations, single.stats().invalidations);
        ASSERT_EQ(batch.cacheSize(), single.cacheSize());
      }
      OccupancyGrid next = g;
      const int x0 = px(rng), y0 = py(rng);
      for (int y = std::max(0, y0); y < std::min(50, y0 + 5); ++y)
        for (int x = std::max(0, x0); x < std::min(60, x0 + 5); ++x) next(x, y) = static_cast<CellState>(st(rng));
      batch.update(next, diff(g, next));
      single.update(next, diff(g, next));
      g = next;
    }
    EXPECT_GT(single.stats().lru_evictions, 100u);
  }
}

TEST(MissWalkTest, OneBlockedCellAnywhereOnTheWalkIsFound) {
  // A single blocked cell at any position along a 40-cell row (the first and the last cell
  // included) answers false, in both directions; with none blocked, true (a walk that tests
  // cells in chunks must not skip one).
  for (int k = -1; k < 40; ++k) {
    OccupancyGrid g(40, 3, 0.05, {}, CellState::Free);
    if (k >= 0) g(k, 1) = CellState::Occupied;
    ConnectivityOracle o(plainParams(1, 8));
    o.reset(g);
    EXPECT_EQ(o.connected(CellIndex{0, 1}, CellIndex{39, 1}), k < 0) << k;
    EXPECT_EQ(o.connected(CellIndex{39, 1}, CellIndex{0, 1}), k < 0) << k;
  }
  // Through exact corners: the diagonal (0,0)-(5,5) also needs both side cells of every corner
  // it passes, e.g. (1,0) and (0,1), but not (2,0).
  for (const CellIndex blocked :
       {CellIndex{1, 0}, CellIndex{0, 1}, CellIndex{5, 4}, CellIndex{2, 0}, CellIndex{5, 5}}) {
    OccupancyGrid g(6, 6, 0.05, {}, CellState::Free);
    g(blocked.x, blocked.y) = CellState::Occupied;
    ConnectivityOracle o(plainParams(1, 8));
    o.reset(g);
    const bool want = blocked == CellIndex{2, 0};
    EXPECT_EQ(o.connected(CellIndex{0, 0}, CellIndex{5, 5}), want) << blocked.x << "," << blocked.y;
    EXPECT_EQ(o.connected(CellIndex{5, 5}, CellIndex{0, 0}), want) << blocked.x << "," << blocked.y;
  }
}

TEST(MissWalkTest, LongWalksEqualTheGenericSupercover) {
  // Segments up to ~280 cells on a map with sparse single blocked cells (so most walks run long
  // and a block sits anywhere in a chunk), a one-entry cache: every query walks.
  std::mt19937 rng(101);
  OccupancyGrid g(200, 180, 0.05, {}, CellState::Free);
  std::uniform_int_distribution<int> px(0, 199), py(0, 179), d(-60, 60);
  for (int k = 0; k < 90; ++k) g(px(rng), py(rng)) = CellState::Occupied;
  ConnectivityOracle o(plainParams(1, 16));
  o.reset(g);
  std::size_t yes = 0, no = 0;
  for (int k = 0; k < 20000; ++k) {
    const CellIndex a{px(rng), py(rng)};
    const int e = d(rng);
    const CellIndex b = k % 4 == 0 ? CellIndex{std::clamp(a.x + e, 0, 199), std::clamp(a.y + (k % 8 ? e : -e), 0, 179)}
                                   : CellIndex{px(rng), py(rng)};
    const bool want = o.connectedUncached(a, b);
    ASSERT_EQ(o.connected(a, b), want) << a.x << "," << a.y << " -> " << b.x << "," << b.y;
    ++(want ? yes : no);
  }
  EXPECT_GT(yes, 2000u);
  EXPECT_GT(no, 2000u);
}

// One constrained mean shift from `start` as specified (the window in the index's order, the
// uncached connectivity test, the early stop, the convergence test), over nodes held in
// insertion order by a linear index.
std::pair<Point2, std::size_t> plainShift(const std::vector<GvdNode>& nodes, double r, Point2 start,
                                          const ConnectivityOracle& o, const MeanShiftParams& mp) {
  Point2 p = start;
  CellIndex cp = o.cellOf(p);
  std::size_t support = 0;
  for (int it = 0; it < mp.max_iterations; ++it) {
    double sx = 0.0, sy = 0.0;
    std::size_t cnt = 0;
    for (const GvdNode& q : nodes) {
      const double dx = q.position.x - p.x, dy = q.position.y - p.y;
      if (!(dx * dx + dy * dy <= r * r)) continue;
      if (!o.connectedUncached(cp, q.cell)) continue;
      sx += q.position.x;
      sy += q.position.y;
      ++cnt;
    }
    if (cnt == 0) break;
    const Point2 np{sx / static_cast<double>(cnt), sy / static_cast<double>(cnt)};
    const CellIndex nc = o.cellOf(np);
    if (!o.passable(nc) || !o.connectedUncached(cp, nc)) break;
    const double moved = distance(np, p);
    p = np;
    cp = nc;
    support = cnt;
    if (moved < mp.convergence_epsilon_m) break;
  }
  return {p, support};
}

TEST(MeanShiftDenseTableTest, ShiftsEqualAPlainShiftForDenseAndOutlyingIds) {
  // Ids 0.. (the dense table), huge and negative ids (the hash-map fallback) and a mix: every
  // shift must give the very same doubles as the plain implementation.
  std::mt19937 rng(97);
  for (int trial = 0; trial < 12; ++trial) {
    const OccupancyGrid g = randomMap(rng, 70, 60, 10, 2);
    ConnectivityParams cp;
    cp.robot_radius_m = 0.0;
    cp.cache_capacity = 512;
    ConnectivityOracle o(cp);
    o.reset(g);
    std::vector<GvdNode> nodes;
    std::uniform_int_distribution<int> px(1, 68), py(1, 58);
    for (int k = 0; static_cast<int>(nodes.size()) < 60 && k < 5000; ++k) {
      const CellIndex c{px(rng), py(rng)};
      if (!o.passable(c)) continue;
      GvdNode n;
      const int kind = trial % 3;
      const int i = static_cast<int>(nodes.size());
      n.id = kind == 0 ? i : kind == 1 ? 1000000000 - 7 * i : (i % 2 ? -1 - i : i);
      n.cell = c;
      n.position = g.cellToWorld(c);
      n.radius_m = 0.2;
      nodes.push_back(n);
    }
    MeanShiftParams mp;
    mp.quantile = 0.99;  // a bandwidth per trial (the cap, unless the quantile is smaller)
    mp.bandwidth_max_m = 0.6 + 0.1 * trial;
    mp.use_kdtree = false;  // a linear index: neighbours in insertion order
    MeanShift ms(mp);
    ms.update(nodes, {}, MapDelta{}, o);
    for (const GvdNode& n : nodes) {
      const auto got = ms.shiftFrom(n.position, o);
      const auto want = plainShift(nodes, ms.bandwidth(), n.position, o, mp);
      ASSERT_EQ(got.first.x, want.first.x) << "trial " << trial << " id " << n.id;
      ASSERT_EQ(got.first.y, want.first.y) << "trial " << trial << " id " << n.id;
      ASSERT_EQ(got.second, want.second) << "trial " << trial << " id " << n.id;
    }
  }
}

}  // namespace
}  // namespace gvdtg::topology