// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/frontier/grid_frontiers.hpp"

#include <gtest/gtest.h>

#include <map>

#include <random>

#include "baselines/grid_text.hpp"

namespace gvdtg::frontier {
namespace {

using test::fillRect;
using test::walledGrid;

TEST(FrontiersTest, FreeBlockInUnknownHasItsRingAsOneFrontier) {
  OccupancyGrid g(10, 10, 0.05);  // all unknown
  fillRect(g, 2, 2, 6, 6, CellState::Free);
  const auto groups = findFrontierGroups(g, 0.0);
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups[0].cells.size(), 12u);  // the 4x4 block's border; the 2x2 inside is not frontier
  EXPECT_DOUBLE_EQ(groups[0].size_m, 12 * 0.05);
  EXPECT_NEAR(groups[0].centroid.x, 0.2, 1e-12);  // centre of cells 2..5
  EXPECT_NEAR(groups[0].centroid.y, 0.2, 1e-12);
  EXPECT_FALSE(isFrontierCell(g, 3, 3));
  EXPECT_TRUE(isFrontierCell(g, 2, 3));
  EXPECT_FALSE(isFrontierCell(g, 0, 0));  // unknown cells are not frontier cells
}

TEST(FrontiersTest, FullyKnownMapHasNoFrontierAndMapEdgeIsNotUnknown) {
  OccupancyGrid g(8, 8, 0.05, {}, CellState::Free);
  EXPECT_TRUE(findFrontierGroups(g, 0.0).empty());
  g(4, 4) = CellState::Occupied;
  EXPECT_TRUE(findFrontierGroups(g, 0.0).empty());
}

TEST(FrontiersTest, GroupsSplitAndSizeFilter) {
  // An unknown strip x = 18, y = 2..9 against the east wall: its frontier is x = 17, y = 1..10
  // plus (18, 1) and (18, 10): 12 cells. An isolated unknown cell: the ring of its 8 neighbours.
  OccupancyGrid g = walledGrid(20, 12);
  fillRect(g, 18, 2, 19, 10, CellState::Unknown);  // x = 18, y = 2..9: 8 cells
  g(5, 5) = CellState::Unknown;
  const auto all = findFrontierGroups(g, 0.0);
  ASSERT_EQ(all.size(), 2u);
  // Row-major order of first cells: the strip's starts at y = 1, the ring's at y = 4.
  EXPECT_EQ(all[0].cells.size(), 12u);
  EXPECT_EQ(all[1].cells.size(), 8u);                 // ring around (5, 5)
  EXPECT_EQ(findFrontierGroups(g, 0.4).size(), 2u);   // 8 cells = 0.40 m kept at 0.40
  EXPECT_EQ(findFrontierGroups(g, 0.45).size(), 1u);  // ring dropped, strip (0.6 m) kept
  EXPECT_EQ(findFrontierGroups(g, 0.6).size(), 1u);
  EXPECT_EQ(findFrontierGroups(g, 0.65).size(), 0u);
}

TEST(FrontiersTest, DiagonalNeighboursJoinOneGroup) {
  OccupancyGrid g(6, 6, 0.05, {}, CellState::Occupied);
  // Two free cells touching only diagonally, each next to unknown.
  g(2, 2) = CellState::Free;
  g(3, 3) = CellState::Free;
  g(1, 2) = CellState::Unknown;
  g(4, 3) = CellState::Unknown;
  const auto groups = findFrontierGroups(g, 0.0);
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups[0].cells.size(), 2u);
}

void expectSameGroups(const std::vector<FrontierGroup>& got, const std::vector<FrontierGroup>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(got[k].cells, want[k].cells) << "group " << k;
    EXPECT_EQ(got[k].centroid.x, want[k].centroid.x);
    EXPECT_EQ(got[k].centroid.y, want[k].centroid.y);
    EXPECT_EQ(got[k].size_m, want[k].size_m);
  }
}

TEST(FrontierCellsTest, FollowsAChangeNextToTheTrackedCells) {
  // The 4 x 4 free block of the first test: 12 frontier cells. Revealing the unknown column
  // x = 6, y = 2..5 as free moves the east side of the ring out by one cell.
  OccupancyGrid g(10, 10, 0.05);
  fillRect(g, 2, 2, 6, 6, CellState::Free);
  FrontierCells fc;
  fc.update(g, diff(OccupancyGrid{}, g));
  EXPECT_EQ(fc.cells().size(), 12u);
  OccupancyGrid next = g;
  fillRect(next, 6, 2, 7, 6, CellState::Free);
  const MapDelta d = diff(g, next);
  ASSERT_EQ(d.changed.size(), 4u);
  fc.update(next, d);
  // Now a 5 x 4 block: its border has 14 cells, and (5, 3), (5, 4) are inside it.
  EXPECT_EQ(fc.cells().size(), 14u);
  EXPECT_FALSE(std::binary_search(fc.cells().begin(), fc.cells().end(), next.index(5, 3)));
  EXPECT_TRUE(std::binary_search(fc.cells().begin(), fc.cells().end(), next.index(6, 3)));
  expectSameGroups(fc.groups(next, 0.0), findFrontierGroups(next, 0.0));
}

TEST(FrontierCellsTest, EqualsTheFullScanOnRandomChangingMaps) {
  // Seeded property test: random maps, random patches of changes (some touching the border),
  // groups compared after every update, with and without a size filter.
  for (const std::uint32_t seed : {1u, 2u, 3u, 4u}) {
    std::mt19937 rng(seed);
    const int w = 30 + static_cast<int>(rng() % 20), h = 25 + static_cast<int>(rng() % 20);
    OccupancyGrid g(w, h, 0.05, {-0.3, 0.7});
    std::uniform_int_distribution<int> state(0, 2);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) g(x, y) = static_cast<CellState>(state(rng));
    FrontierCells fc;
    fc.update(g, diff(OccupancyGrid{}, g));
    for (int step = 0; step < 40; ++step) {
      OccupancyGrid next = g;
      const int n = static_cast<int>(rng() % 6);
      for (int k = 0; k < n; ++k) {
        const int x0 = static_cast<int>(rng() % w), y0 = static_cast<int>(rng() % h);
        const int side = 1 + static_cast<int>(rng() % 5);
        const auto s = static_cast<CellState>(state(rng));
        for (int y = y0; y < std::min(h, y0 + side); ++y)
          for (int x = x0; x < std::min(w, x0 + side); ++x) next(x, y) = s;
      }
      fc.update(next, diff(g, next));
      g = next;
      if (step % 4 == 3) continue;  // changes of two updates reach the next groups() together
      expectSameGroups(fc.groups(g, 0.0), findFrontierGroups(g, 0.0));
      expectSameGroups(fc.groups(g, 0.3), findFrontierGroups(g, 0.3));
    }
  }
}

TEST(FrontierCellsTest, LocalChangesKeepTheFarGroupsAndEqualTheFullScan) {
  // An explorer's changes: one small patch at a time (a cell from, next to or far from the
  // frontier), on a map with many groups. The groups far from the patch are kept, the others
  // re-grown, and the result equals the full scan after every update.
  for (const std::uint32_t seed : {7u, 8u, 9u}) {
    std::mt19937 rng(seed);
    const int w = 120, h = 80;
    OccupancyGrid g(w, h, 0.05, {1.0, -2.0});
    std::uniform_int_distribution<int> state(0, 2);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) g(x, y) = static_cast<CellState>(state(rng));
    FrontierCells fc;
    fc.update(g, diff(OccupancyGrid{}, g));
    expectSameGroups(fc.groups(g, 0.0), findFrontierGroups(g, 0.0));
    std::size_t kept = 0, grown = 0;
    for (int step = 0; step < 60; ++step) {
      OccupancyGrid next = g;
      const int x0 = static_cast<int>(rng() % w), y0 = static_cast<int>(rng() % h);
      const int side = 1 + static_cast<int>(rng() % 4);
      const auto st = static_cast<CellState>(state(rng));
      for (int y = y0; y < std::min(h, y0 + side); ++y)
        for (int x = x0; x < std::min(w, x0 + side); ++x) next(x, y) = st;
      fc.update(next, diff(g, next));
      g = next;
      expectSameGroups(fc.groups(g, 0.1), findFrontierGroups(g, 0.1));
      kept += fc.keptGroups();
      grown += fc.grownGroups();
    }
    EXPECT_GT(kept, 20 * grown) << "seed " << seed;  // most groups lie far from a patch
  }
}

// groupStamps(): a stamp seen before means the very cells seen with it; most stamps carry over
// from call to call (kept groups), and a re-grown group never reuses one.
TEST(FrontierCellsTest, EqualStampsMeanEqualGroups) {
  for (const std::uint32_t seed : {11u, 12u}) {
    std::mt19937 rng(seed);
    const int w = 120, h = 80;
    OccupancyGrid g(w, h, 0.05);
    std::uniform_int_distribution<int> state(0, 2);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) g(x, y) = static_cast<CellState>(state(rng));
    FrontierCells fc;
    fc.update(g, diff(OccupancyGrid{}, g));
    std::map<std::uint64_t, std::vector<CellIndex>> seen;
    std::size_t carried = 0, fresh = 0;
    for (int step = 0; step < 40; ++step) {
      if (step > 0) {
        OccupancyGrid next = g;
        const int x0 = static_cast<int>(rng() % w), y0 = static_cast<int>(rng() % h);
        const auto st = static_cast<CellState>(state(rng));
        for (int y = y0; y < std::min(h, y0 + 3); ++y)
          for (int x = x0; x < std::min(w, x0 + 3); ++x) next(x, y) = st;
        fc.update(next, diff(g, next));
        g = next;
      }
      const std::vector<FrontierGroup> groups = fc.groups(g, 0.1);
      ASSERT_EQ(fc.groupStamps().size(), groups.size());
      for (std::size_t i = 0; i < groups.size(); ++i) {
        const auto [it, is_new] = seen.emplace(fc.groupStamps()[i], groups[i].cells);
        if (is_new) {
          ++fresh;
        } else {
          ++carried;
          ASSERT_EQ(it->second, groups[i].cells) << "seed " << seed << " step " << step;
        }
      }
    }
    EXPECT_GT(carried, 10 * fresh) << "seed " << seed;
  }
}

}  // namespace
}  // namespace gvdtg::frontier
