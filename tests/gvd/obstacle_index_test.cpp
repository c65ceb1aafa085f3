// SPDX-License-Identifier: BSD-3-Clause
#include "gvd/internal/obstacle_index.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <random>

namespace gvdtg::gvd::internal {
namespace {

// Brute force: nearest Occupied cell or virtual edge cell (ring just outside the map).
double bruteNearest(const OccupancyGrid& g, double px, double py) {
  double best = std::numeric_limits<double>::infinity();
  for (int y = -1; y <= g.height(); ++y)
    for (int x = -1; x <= g.width(); ++x)
      if (!g.inBounds(x, y) ? (x == -1 || y == -1 || x == g.width() || y == g.height())
                            : g(x, y) == CellState::Occupied)
        best = std::min(best, std::hypot(x - px, y - py));
  return best;
}

int bruteChebyshev(const OccupancyGrid& g, int cx, int cy) {
  int best = std::numeric_limits<int>::max();
  for (int y = -1; y <= g.height(); ++y)
    for (int x = -1; x <= g.width(); ++x)
      if (!g.inBounds(x, y) || g(x, y) == CellState::Occupied)
        best = std::min(best, std::max(std::abs(x - cx), std::abs(y - cy)));
  return best;
}

OccupancyGrid randomGrid(std::mt19937& rng, int w, int h, double p_occ) {
  OccupancyGrid g(w, h, 0.05);
  std::discrete_distribution<int> s({1.0 - p_occ, 1.0, p_occ});  // unknown, free, occupied
  for (auto& c : g.data()) c = static_cast<CellState>(s(rng));
  return g;
}

// Sets `n` random cells (drawn with px, py) to random states (st) and tells the index.
void changeRandomCells(std::mt19937& rng, OccupancyGrid& g, ObstacleIndex& idx, int n,
                       std::uniform_int_distribution<int>& px, std::uniform_int_distribution<int>& py,
                       std::uniform_int_distribution<int>& st) {
  std::vector<CellIndex> changed;
  for (int k = 0; k < n; ++k) {
    const CellIndex c{px(rng), py(rng)};
    g(c.x, c.y) = static_cast<CellState>(st(rng));
    changed.push_back(c);
  }
  idx.update(g, changed);
}

// `got` is the reference answer `want` (found, the very cell, the distance bit for bit); counts
// the found answers and those with another obstacle at the same distance (the tie rule in use).
void expectSameNearest(const ObstacleIndex& idx, const ObstacleIndex::Nearest& want, const ObstacleIndex::Nearest& got,
                       double qx, double qy, double bound, std::size_t& found, std::size_t& ties) {
  ASSERT_EQ(got.found, want.found) << qx << "," << qy << " bound " << bound;
  if (!want.found) return;
  ++found;
  ASSERT_EQ(got.cell, want.cell) << qx << "," << qy << " bound " << bound;
  ASSERT_EQ(got.distance, want.distance);
  std::vector<CellIndex> at;
  idx.within(qx, qy, want.distance + 1e-9, at);
  ties += at.size() > 1 ? 1 : 0;
}

TEST(ObstacleIndexTest, EdgeRingIsAlwaysIndexed) {
  OccupancyGrid g(5, 3, 0.05, {}, CellState::Free);
  ObstacleIndex idx;
  idx.reset(g);
  EXPECT_EQ(idx.size(), 2u * 7u + 2u * 3u);
  EXPECT_TRUE(idx.contains(-1, -1));
  EXPECT_TRUE(idx.contains(5, 1));
  EXPECT_FALSE(idx.contains(2, 1));
  const auto n = idx.nearest(2, 1, 10.0);
  ASSERT_TRUE(n.found);
  EXPECT_DOUBLE_EQ(n.distance, 2.0);
  EXPECT_FALSE(idx.nearest(2, 1, 1.5).found);
}

TEST(ObstacleIndexTest, InteriorOfSolidBlockIsNotIndexed) {
  OccupancyGrid g(9, 9, 0.05, {}, CellState::Free);
  for (int y = 2; y < 7; ++y)
    for (int x = 2; x < 7; ++x) g(x, y) = CellState::Occupied;
  ObstacleIndex idx;
  idx.reset(g);
  EXPECT_FALSE(idx.contains(4, 4));
  EXPECT_TRUE(idx.contains(2, 4));
  EXPECT_TRUE(idx.contains(6, 6));
}

TEST(ObstacleIndexTest, QueriesMatchBruteForceUnderIncrementalChanges) {
  std::mt19937 rng(17);
  OccupancyGrid g = randomGrid(rng, 47, 39, 0.08);
  ObstacleIndex idx;
  idx.reset(g);
  std::uniform_int_distribution<int> px(0, 46), py(0, 38), st(0, 2);
  std::uniform_real_distribution<double> jitter(-0.5, 0.5);
  for (int round = 0; round < 40; ++round) {
    // Change a few cells, update incrementally, then compare with brute force and a fresh index.
    std::vector<CellIndex> changed;
    for (int k = 0; k < 15; ++k) {
      const CellIndex c{px(rng), py(rng)};
      g(c.x, c.y) = static_cast<CellState>(st(rng));
      changed.push_back(c);
    }
    idx.update(g, changed);
    ObstacleIndex fresh;
    fresh.reset(g);
    ASSERT_EQ(idx.size(), fresh.size());
    for (int k = 0; k < 30; ++k) {
      const int cx = px(rng), cy = py(rng);
      if (g(cx, cy) == CellState::Occupied) continue;
      const double qx = cx + jitter(rng), qy = cy + jitter(rng);
      const double expect = bruteNearest(g, qx, qy);
      const auto n = idx.nearest(qx, qy, 100.0);
      ASSERT_TRUE(n.found);
      ASSERT_NEAR(n.distance, expect, 1e-12) << qx << "," << qy;
      const auto cheb = idx.chebyshevReach(cx, cy, 0, 1, 100);
      ASSERT_TRUE(cheb.has_value());
      ASSERT_EQ(*cheb, bruteChebyshev(g, cx, cy));
      std::vector<CellIndex> within;
      idx.within(qx, qy, expect + 1.5, within);
      for (const CellIndex& o : within) ASSERT_LT(std::hypot(o.x - qx, o.y - qy), expect + 1.5);
      ASSERT_FALSE(within.empty());
      ASSERT_TRUE(idx.anyWithin(qx, qy, expect + 1e-9));
      ASSERT_FALSE(idx.anyWithin(qx, qy, expect - 1e-9));
    }
  }
}

TEST(ObstacleIndexTest, RoundHalfAwayEqualsLround) {
  // Halves, their neighbours one ulp away, negatives, and random values over the map range.
  std::vector<double> vs{
      0.0,       -0.0,       0.5,         -0.5, 1.5, -1.5, 2.5, -2.5, 0.49999999999999994, -0.49999999999999994,
      1e9 + 0.5, -1e9 - 0.5, 2147483646.4};
  for (int k = -300; k <= 300; ++k) {
    const double h = k + 0.5;
    vs.insert(vs.end(), {h, std::nextafter(h, 1e300), std::nextafter(h, -1e300), static_cast<double>(k)});
  }
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-5000.0, 5000.0);
  for (int k = 0; k < 20000; ++k) vs.push_back(u(rng));
  for (const double v : vs) ASSERT_EQ(roundHalfAway(v), static_cast<int>(std::lround(v))) << v;
}

TEST(ObstacleIndexTest, PrunedNearestKeepsTheUnprunedTieRule) {
  // Integer and half-integer query points make many equidistant obstacles: the pruned search
  // must return the very cell of the unpruned bucket-order scan, for small and large bounds,
  // near the map edge too, with the index reordered by incremental erases and inserts.
  std::mt19937 rng(23);
  OccupancyGrid g = randomGrid(rng, 61, 53, 0.05);
  ObstacleIndex idx;
  idx.reset(g);
  std::uniform_int_distribution<int> px(0, 60), py(0, 52), st(0, 2), half(0, 2);
  std::size_t found = 0, ties = 0;
  for (int round = 0; round < 30; ++round) {
    changeRandomCells(rng, g, idx, 20, px, py, st);
    for (int k = 0; k < 60; ++k) {
      const double qx = px(rng) + 0.5 * half(rng), qy = py(rng) + 0.5 * half(rng);
      for (const double bound : {1.0, 2.5, 6.0, 17.3, 40.0}) {
        ASSERT_NO_FATAL_FAILURE(expectSameNearest(idx, idx.nearestReference(qx, qy, bound), idx.nearest(qx, qy, bound),
                                                  qx, qy, bound, found, ties));
      }
    }
  }
  EXPECT_GT(found, 3000u);
  EXPECT_GT(ties, 300u);  // the tie rule is exercised
}

// The bucket-scan Chebyshev reach the bitmap version replaced (reference for the test below).
std::optional<int> bucketChebyshevReach(const OccupancyGrid& g, int x, int y, int r0, int dr, int r_cap) {
  for (int r = std::max(0, r0);; r += std::max(1, dr)) {
    if (r > r_cap) r = r_cap;
    bool hit = false;
    for (int yy = y - r; yy <= y + r && !hit; ++yy)
      for (int xx = x - r; xx <= x + r && !hit; ++xx)
        hit = (xx >= -1 && yy >= -1 && xx <= g.width() && yy <= g.height()) &&
              (!g.inBounds(xx, yy) || g(xx, yy) == CellState::Occupied);
    if (hit) return r;
    if (r >= r_cap) return std::nullopt;
  }
}

TEST(ObstacleIndexTest, BitmapChebyshevReachAndMembershipEqualTheWindowScan) {
  // chebyshevReach() (a row scan of the obstacle bitmap) must equal the growing-window scan for
  // every start, step and cap, and contains() the boundary rule, after incremental edits, on a
  // map wider than one 64-bit bitmap word (obstacles across word borders).
  std::mt19937 rng(41);
  OccupancyGrid g = randomGrid(rng, 150, 71, 0.03);
  ObstacleIndex idx;
  idx.reset(g);
  std::uniform_int_distribution<int> px(0, 149), py(0, 70), st(0, 2), step(1, 5), start(0, 12);
  std::size_t hits = 0, none = 0;
  for (int round = 0; round < 40; ++round) {
    std::vector<CellIndex> changed;
    for (int k = 0; k < 25; ++k) {
      const CellIndex c{px(rng), py(rng)};
      g(c.x, c.y) = static_cast<CellState>(st(rng));
      changed.push_back(c);
    }
    idx.update(g, changed);
    for (int k = 0; k < 80; ++k) {
      const int cx = px(rng), cy = py(rng);
      if (g(cx, cy) == CellState::Occupied) continue;
      const int r0 = start(rng), dr = step(rng);
      for (const int cap : {0, 3, 10, 40, 200}) {
        const auto want = bucketChebyshevReach(g, cx, cy, r0, dr, cap);
        ASSERT_EQ(idx.chebyshevReach(cx, cy, r0, dr, cap), want)
            << cx << "," << cy << " r0 " << r0 << " dr " << dr << " cap " << cap;
        ++(want ? hits : none);
      }
    }
    for (int y = -2; y <= g.height() + 1; ++y)
      for (int x = -2; x <= g.width() + 1; ++x) {
        const bool ring = (x == -1 || y == -1 || x == g.width() || y == g.height()) && x >= -1 && y >= -1 &&
                          x <= g.width() && y <= g.height();
        bool boundary = false;
        if (g.inBounds(x, y) && g(x, y) == CellState::Occupied)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) boundary = boundary || ((dx || dy) && !g.isOccupied(x + dx, y + dy));
        ASSERT_EQ(idx.contains(x, y), ring || boundary) << x << "," << y;
      }
  }
  EXPECT_GT(hits, 1000u);
  EXPECT_GT(none, 1000u);  // caps below the distance
}

// nearestRings() visits buckets in rings around the query point (nearest first); it must return the
// very cell and distance of the bucket-order scan: on sparse maps (answers many rings away, as
// for candidates in open space), with walls of equidistant cells (ties across rings and within
// a bucket), for query points between cells and off the map, with lists reordered by erasures.
TEST(ObstacleIndexTest, RingOrderNearestEqualsTheBucketOrderScan) {
  std::mt19937 rng(77);
  std::size_t found = 0, ties = 0, none = 0;
  for (const double p_occ : {0.0005, 0.004, 0.03}) {
    OccupancyGrid g = randomGrid(rng, 203, 141, p_occ);
    for (int x = 20; x < 180; ++x) g(x, 70) = CellState::Occupied;  // a long wall: many ties
    for (int y = 10; y < 130; ++y) g(100, y) = CellState::Occupied;
    ObstacleIndex idx;
    idx.reset(g);
    std::uniform_int_distribution<int> px(0, 202), py(0, 140), st(0, 2), half(0, 2);
    std::uniform_real_distribution<double> ux(-12.0, 215.0), uy(-12.0, 153.0);
    for (int round = 0; round < 12; ++round) {
      changeRandomCells(rng, g, idx, 40, px, py, st);
      for (int k = 0; k < 150; ++k) {
        const bool lattice = k % 2 == 0;
        const double qx = lattice ? px(rng) + 0.5 * half(rng) : ux(rng);
        const double qy = lattice ? py(rng) + 0.5 * half(rng) : uy(rng);
        for (const double bound : {0.5, 3.0, 9.7, 24.0, 71.0, 300.0}) {
          const auto want = idx.nearestReference(qx, qy, bound);
          const auto got = idx.nearestRings(qx, qy, bound);
          ASSERT_EQ(got.found, want.found) << qx << "," << qy << " bound " << bound;
          const auto rows = idx.nearest(qx, qy, bound);
          ASSERT_EQ(rows.found, want.found);
          ASSERT_EQ(rows.cell, want.cell);
          none += want.found ? 0 : 1;
          ASSERT_NO_FATAL_FAILURE(expectSameNearest(idx, want, got, qx, qy, bound, found, ties));
        }
      }
    }
  }
  EXPECT_GT(found, 8000u);
  EXPECT_GT(ties, 1000u);
  EXPECT_GT(none, 300u);
}

// The sampler asks one nearest() bounded just past r_max instead of the paper's growing square
// window followed by a query within reach·√2: both must find the same obstacle, and agree on
// open space (no window up to r_cap, or the obstacle at >= r_max).
TEST(ObstacleIndexTest, OneBoundedQueryEqualsChebyshevReachThenNearest) {
  std::mt19937 rng(5);
  std::size_t open = 0, near = 0;
  for (const double p_occ : {0.0003, 0.002, 0.02}) {
    OccupancyGrid g = randomGrid(rng, 260, 230, p_occ);
    ObstacleIndex idx;
    idx.reset(g);
    std::uniform_int_distribution<int> px(0, 259), py(0, 229);
    for (const double r_max : {12.5, 40.0, 70.0}) {
      const int r_cap = static_cast<int>(std::ceil(r_max));
      for (int k = 0; k < 1500; ++k) {
        const int cx = px(rng), cy = py(rng);
        if (g(cx, cy) != CellState::Free) continue;
        bool want_open = false;
        ObstacleIndex::Nearest want;
        if (const auto reach = idx.chebyshevReach(cx, cy, 3, 1, r_cap)) {
          want = idx.nearest(cx, cy, *reach * std::sqrt(2.0) + 1e-6);
          ASSERT_TRUE(want.found);
          want_open = want.distance >= r_max;
        } else {
          want_open = true;
        }
        const auto got = idx.nearestRings(cx, cy, r_max + 1.0);
        const bool got_open = !got.found || got.distance >= r_max;
        ASSERT_EQ(got_open, want_open) << cx << "," << cy << " r_max " << r_max;
        ++(want_open ? open : near);
        if (want_open) continue;
        ASSERT_EQ(got.cell, want.cell) << cx << "," << cy;
        ASSERT_EQ(got.distance, want.distance);
      }
    }
  }
  EXPECT_GT(open, 300u);
  EXPECT_GT(near, 3000u);
}

TEST(ObstacleIndexTest, ChebyshevReachRespectsStepAndCap) {
  OccupancyGrid g(101, 101, 0.05, {}, CellState::Free);
  g(50, 60) = CellState::Occupied;  // Chebyshev distance 10 from (50, 50)
  ObstacleIndex idx;
  idx.reset(g);
  EXPECT_EQ(idx.chebyshevReach(50, 50, 3, 1, 40), 10);
  EXPECT_EQ(idx.chebyshevReach(50, 50, 3, 4, 40), 11);  // 3, 7, 11: first window holding it
  EXPECT_FALSE(idx.chebyshevReach(50, 50, 3, 1, 9).has_value());
  EXPECT_EQ(idx.chebyshevReach(50, 50, 30, 1, 80), 30);  // starts already past it
}

}  // namespace
}  // namespace gvdtg::gvd::internal
