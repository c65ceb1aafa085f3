// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/grid/grid_algorithms.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "gvdtg/common/error.hpp"
#include "gvdtg/grid/map_delta.hpp"

namespace gvdtg {
namespace {

OccupancyGrid randomGrid(std::mt19937& rng, int w, int h, double p_occ) {
  OccupancyGrid g(w, h, 0.05);
  std::bernoulli_distribution occ(p_occ);
  for (auto& c : g.data()) c = occ(rng) ? CellState::Occupied : CellState::Free;
  return g;
}

TEST(SupercoverTest, HorizontalLineVisitsEveryCell) {
  auto cells = supercoverLine({0, 0}, {4, 0});
  ASSERT_EQ(cells.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(cells[static_cast<std::size_t>(i)], (CellIndex{i, 0}));
}

TEST(SupercoverTest, DiagonalIncludesBothCornerNeighbours) {
  // (0,0)->(2,2) passes exactly through the corners: supercover has the side cells too.
  auto cells = supercoverLine({0, 0}, {2, 2});
  EXPECT_EQ(cells.size(), 7u);
  EXPECT_NE(std::find(cells.begin(), cells.end(), CellIndex{1, 0}), cells.end());
  EXPECT_NE(std::find(cells.begin(), cells.end(), CellIndex{0, 1}), cells.end());
  EXPECT_EQ(cells.back(), (CellIndex{2, 2}));
}

TEST(SupercoverTest, ShallowLineIsFourConnectedAndEndsAtGoal) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> d(-30, 30);
  for (int k = 0; k < 500; ++k) {
    CellIndex a{d(rng), d(rng)}, b{d(rng), d(rng)};
    auto cells = supercoverLine(a, b);
    ASSERT_EQ(cells.front(), a);
    ASSERT_EQ(cells.back(), b);
    for (std::size_t i = 1; i < cells.size(); ++i) {
      const int step = std::abs(cells[i].x - cells[i - 1].x) + std::abs(cells[i].y - cells[i - 1].y);
      ASSERT_LE(step, 2);  // a corner pass jumps to a side cell and back: still adjacent
    }
    // Every cell the continuous segment crosses (sampled densely) is in the cover.
    for (int s = 0; s <= 400; ++s) {
      const double t = s / 400.0;
      const double x = a.x + 0.5 + t * (b.x - a.x);
      const double y = a.y + 0.5 + t * (b.y - a.y);
      CellIndex c{static_cast<int>(std::floor(x)), static_cast<int>(std::floor(y))};
      ASSERT_NE(std::find(cells.begin(), cells.end(), c), cells.end()) << "missing " << c.x << "," << c.y;
    }
  }
}

TEST(LineOfSightTest, WallBlocksAndUnknownBlocks) {
  OccupancyGrid g(10, 10, 0.05, {}, CellState::Free);
  EXPECT_TRUE(lineOfSight(g, {0, 5}, {9, 5}));
  g(5, 5) = CellState::Occupied;
  EXPECT_FALSE(lineOfSight(g, {0, 5}, {9, 5}));
  g(5, 5) = CellState::Unknown;
  EXPECT_FALSE(lineOfSight(g, {0, 5}, {9, 5}));
  EXPECT_TRUE(lineOfSight(g, {0, 4}, {9, 4}));
}

TEST(GridTest, WorldCellRoundTrip) {
  OccupancyGrid g(20, 10, 0.05, {-1.0, 2.0});
  const Point2 c = g.cellToWorld({3, 4});
  EXPECT_NEAR(c.x, -1.0 + 3.5 * 0.05, 1e-12);
  EXPECT_NEAR(c.y, 2.0 + 4.5 * 0.05, 1e-12);
  EXPECT_EQ(g.worldToCell(c), (CellIndex{3, 4}));
  EXPECT_EQ(g.worldToCell({-1.0001, 2.0}), (CellIndex{-1, 0}));
  EXPECT_FALSE(g.inBounds(g.worldToCell({-1.0001, 2.0})));
  EXPECT_THROW(g.at({20, 0}), OutOfBoundsError);
  EXPECT_THROW(OccupancyGrid(2, 2, 0.0), InvalidMapError);
  EXPECT_THROW(OccupancyGrid(2, 2, std::nan("")), InvalidMapError);
}

TEST(InflateTest, DiskAroundSingleObstacle) {
  OccupancyGrid g(21, 21, 0.05, {}, CellState::Free);
  g(10, 10) = CellState::Occupied;
  const auto m = inflate(g, 0.105, false);  // 2.1 cells
  EXPECT_EQ(m[g.index(10, 10)], 1);
  EXPECT_EQ(m[g.index(12, 10)], 1);  // 1.5 cells from the square edge
  EXPECT_EQ(m[g.index(13, 10)], 0);  // 2.5 cells
  EXPECT_EQ(m[g.index(12, 11)], 1);  // square 1.58 cells away
  EXPECT_EQ(m[g.index(12, 12)], 0);  // square corner 2.121 cells away > 2.1
}

TEST(InflateTest, MatchesBruteForceOnRandomGrids) {
  std::mt19937 rng(3);
  for (int k = 0; k < 20; ++k) {
    auto g = randomGrid(rng, 25, 17, 0.08);
    const double r = 0.05 * (0.5 + k * 0.2);
    const auto m = inflate(g, r, true);
    const double rc = r / 0.05;
    for (int y = 0; y < g.height(); ++y) {
      for (int x = 0; x < g.width(); ++x) {
        bool hit = g(x, y) != CellState::Free;
        for (int oy = -6; oy <= g.height() + 6 && !hit; ++oy) {
          for (int ox = -6; ox <= g.width() + 6 && !hit; ++ox) {
            if (g.get(ox, oy) == CellState::Free) continue;
            const double ex = std::max(std::abs(ox - x) - 0.5, 0.0);
            const double ey = std::max(std::abs(oy - y) - 0.5, 0.0);
            if (ex * ex + ey * ey < rc * rc - 1e-9) hit = true;
          }
        }
        ASSERT_EQ(m[g.index(x, y)] != 0, hit) << "cell " << x << "," << y << " r=" << r;
      }
    }
  }
}

TEST(AStarTest, StraightCorridorAndNoPath) {
  OccupancyGrid g(10, 3, 0.05, {}, CellState::Free);
  auto pass = [&](int x, int y) { return g.isFree(x, y); };
  auto p = aStar(g, {0, 1}, {9, 1}, pass);
  ASSERT_TRUE(p.found());
  EXPECT_DOUBLE_EQ(p.length_cells, 9.0);
  for (int y = 0; y < 3; ++y) g(5, y) = CellState::Occupied;
  EXPECT_FALSE(aStar(g, {0, 1}, {9, 1}, pass).found());
  EXPECT_FALSE(bidirectionalAStar(g, {0, 1}, {9, 1}, pass).found());
}

TEST(AStarTest, NoCornerCutting) {
  OccupancyGrid g(2, 2, 0.05, {}, CellState::Free);
  g(1, 0) = CellState::Occupied;
  g(0, 1) = CellState::Occupied;
  auto pass = [&](int x, int y) { return g.isFree(x, y); };
  EXPECT_FALSE(aStar(g, {0, 0}, {1, 1}, pass).found());
}

TEST(AStarTest, BidirectionalMatchesPlainCostOnRandomGrids) {
  std::mt19937 rng(11);
  int found = 0;
  for (int k = 0; k < 2000; ++k) {
    std::uniform_int_distribution<int> sz(2, 30);
    auto g = randomGrid(rng, sz(rng), sz(rng), 0.3);
    std::uniform_int_distribution<int> dx(0, g.width() - 1), dy(0, g.height() - 1);
    CellIndex a{dx(rng), dy(rng)}, b{dx(rng), dy(rng)};
    auto pass = [&](int x, int y) { return g.isFree(x, y); };
    auto p1 = aStar(g, a, b, pass);
    auto p2 = bidirectionalAStar(g, a, b, pass);
    ASSERT_EQ(p1.found(), p2.found()) << "k=" << k;
    if (pass(a.x, a.y) && pass(b.x, b.y)) {
      const auto lab = labelComponents(g, pass);
      ASSERT_EQ(p1.found(), lab[g.index(a)] == lab[g.index(b)]) << "k=" << k;
    }
    if (!p1.found()) continue;
    ++found;
    ASSERT_NEAR(p1.length_cells, p2.length_cells, 1e-9) << "k=" << k;
    // The bidirectional path is a real path of that length.
    ASSERT_EQ(p2.cells.front(), a);
    ASSERT_EQ(p2.cells.back(), b);
    double len = 0;
    for (std::size_t i = 1; i < p2.cells.size(); ++i) {
      const int ddx = std::abs(p2.cells[i].x - p2.cells[i - 1].x), ddy = std::abs(p2.cells[i].y - p2.cells[i - 1].y);
      ASSERT_LE(std::max(ddx, ddy), 1);
      ASSERT_TRUE(pass(p2.cells[i].x, p2.cells[i].y));
      len += std::hypot(ddx, ddy);
    }
    ASSERT_NEAR(len, p2.length_cells, 1e-9);
    // Components agree with reachability.
    const auto labels = labelComponents(g, pass);
    ASSERT_EQ(labels[g.index(a)], labels[g.index(b)]);
    // Dijkstra agrees too.
    auto field = distanceField(g, a, pass);
    ASSERT_NEAR(field[g.index(b)], p1.length_cells, 1e-3);
    auto p3 = pathFromDistanceField(g, field, b, pass);
    ASSERT_TRUE(p3.found());
    ASSERT_EQ(p3.cells.front(), a);
  }
  EXPECT_GT(found, 500);
}

TEST(DistanceFieldTest, AWorkspaceReusedAcrossSearchesGivesTheFreshFields) {
  // One workspace for many searches (from other sources, with and without a bound): every field
  // equals a fresh distanceField(), the bounded one up to the bound.
  std::mt19937 rng(5);
  const OccupancyGrid g = randomGrid(rng, 40, 30, 0.3);
  auto pass = [&](int x, int y) { return g.isFree(x, y); };
  DistanceFieldWorkspace ws;
  std::uniform_int_distribution<int> dx(0, g.width() - 1), dy(0, g.height() - 1);
  for (int k = 0; k < 40; ++k) {
    const CellIndex a{dx(rng), dy(rng)};
    const double bound = k % 2 == 0 ? std::numeric_limits<double>::infinity() : 8.0;
    const std::vector<float> fresh = distanceField(g, a, pass, bound);
    distanceField(g, a, pass, bound, ws);
    for (std::size_t i = 0; i < g.size(); ++i) {
      if (std::isfinite(fresh[i]) && fresh[i] <= bound) {
        ASSERT_NEAR(ws.at(i), fresh[i], 1e-4) << "k=" << k << " i=" << i;
      } else {  // beyond the bound, or not reached
        ASSERT_FALSE(std::isfinite(ws.at(i)) && ws.at(i) <= bound) << "k=" << k << " i=" << i;
      }
    }
  }
}

TEST(DistanceFieldTest, TheMaskVersionGivesThePredicateVersionsFieldBitForBit) {
  // Random grids, sources anywhere (blocked ones too): the same float in every cell, infinities
  // included. A diagonal through a blocked corner cell is the move rule most easily got wrong, so
  // the grids are dense with single blocked cells.
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> density(0.05, 0.45);
  int compared = 0;
  for (int k = 0; k < 60; ++k) {
    const OccupancyGrid g = randomGrid(rng, 37, 23, density(rng));
    std::vector<std::uint8_t> mask(g.size());
    for (int y = 0; y < g.height(); ++y) {
      for (int x = 0; x < g.width(); ++x) mask[g.index(x, y)] = g.isFree(x, y) ? 1 : 0;
    }
    std::uniform_int_distribution<int> dx(0, g.width() - 1), dy(0, g.height() - 1);
    const CellIndex a{dx(rng), dy(rng)};
    const std::vector<float> by_predicate = distanceField(g, a, [&](int x, int y) { return g.isFree(x, y); });
    const std::vector<float> by_mask = distanceField(g, a, mask);
    ASSERT_EQ(by_mask.size(), by_predicate.size());
    for (std::size_t i = 0; i < g.size(); ++i) {
      ASSERT_EQ(by_mask[i], by_predicate[i]) << "k=" << k << " i=" << i;
      compared += std::isfinite(by_mask[i]) ? 1 : 0;
    }
  }
  EXPECT_GT(compared, 10000);
}

TEST(MapDeltaTest, ReportsChangedCellsAndBox) {
  OccupancyGrid a(10, 10, 0.05), b(10, 10, 0.05);
  b(2, 3) = CellState::Free;
  b(7, 5) = CellState::Occupied;
  auto d = diff(a, b);
  EXPECT_FALSE(d.full_reset);
  ASSERT_EQ(d.changed.size(), 2u);
  EXPECT_EQ(d.bbox, (CellRect{2, 3, 8, 6}));
  auto d2 = diffWithin(a, b, {0, 0, 5, 5});
  EXPECT_EQ(d2.changed.size(), 1u);
  auto d3 = diff(OccupancyGrid{}, b);
  EXPECT_TRUE(d3.full_reset);
  EXPECT_EQ(d3.changed.size(), 2u);
}

}  // namespace
}  // namespace gvdtg

namespace gvdtg {
namespace {

TEST(LazyComponentsTest, SamePartitionAsLabelComponents) {
  // Random masks from sparse to dense (many small components, diagonal contacts that the
  // no-corner-cutting rule separates): every pair of cells is in one lazy component exactly when
  // labelComponents() gives them one label; impassable cells are -1. Queried in random order, so
  // components are flooded from arbitrary cells.
  std::mt19937 rng(7);
  std::size_t same = 0, differ = 0;
  for (const double p_block : {0.1, 0.3, 0.45, 0.6}) {
    for (int rep = 0; rep < 5; ++rep) {
      OccupancyGrid g(37, 29, 0.05);
      std::bernoulli_distribution b(p_block);
      std::vector<std::uint8_t> blocked(g.size());
      for (auto& v : blocked) v = b(rng) ? 1 : 0;
      const std::vector<int> full = labelComponents(g, passableFromMask(g, blocked));
      LazyComponents lazy(g, blocked);
      std::uniform_int_distribution<int> px(-1, 37), py(-1, 29);
      for (int k = 0; k < 3000; ++k) {
        const CellIndex a{px(rng), py(rng)}, c{px(rng), py(rng)};
        const int fa = g.inBounds(a) ? full[g.index(a)] : -1, fc = g.inBounds(c) ? full[g.index(c)] : -1;
        const int la = lazy.of(a), lc = lazy.of(c);
        ASSERT_EQ(la < 0, fa < 0) << a.x << "," << a.y;
        if (fa < 0 || fc < 0) continue;
        ASSERT_EQ(la == lc, fa == fc) << a.x << "," << a.y << " / " << c.x << "," << c.y;
        ++(fa == fc ? same : differ);
      }
    }
  }
  EXPECT_GT(same, 1000u);
  EXPECT_GT(differ, 1000u);
}

}  // namespace
}  // namespace gvdtg
