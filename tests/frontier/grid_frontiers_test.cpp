// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/frontier/grid_frontiers.hpp"

#include <gtest/gtest.h>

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
  EXPECT_EQ(all[1].cells.size(), 8u);   // ring around (5, 5)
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

}  // namespace
}  // namespace gvdtg::frontier
