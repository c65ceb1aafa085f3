// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/grid/footprint.hpp"

#include <gtest/gtest.h>

#include <random>

#include "gvdtg/grid/map_delta.hpp"

namespace gvdtg {
namespace {

// 0.05 m cells; a wall along x = 10 (one column), everything else Free.
OccupancyGrid wallAtColumn10(int w = 30, int h = 20) {
  OccupancyGrid g(w, h, 0.05, {}, CellState::Free);
  for (int y = 0; y < h; ++y) g(10, y) = CellState::Occupied;
  return g;
}

TEST(FootprintMaskTest, ResetIsTheInflatedMap) {
  const OccupancyGrid g = wallAtColumn10();
  FootprintMask m(0.155);
  m.reset(g);
  EXPECT_EQ(m.blocked(), inflate(g, 0.155, true));
  // 0.155 m = 3.1 cells: a cell centre 3 cells from the wall column (2.5 cells from its face) is
  // blocked, one 4 cells away (3.5 cells) is not; the map edge blocks as a wall.
  EXPECT_FALSE(m.passable({13, 10}));
  EXPECT_TRUE(m.passable({14, 10}));
  EXPECT_FALSE(m.passable({29, 10}));
  EXPECT_FALSE(m.passable({20, 0}));
  EXPECT_TRUE(m.passable({20, 10}));
}

TEST(FootprintMaskTest, ZeroInflationPassesExactlyTheFreeCells) {
  OccupancyGrid g = wallAtColumn10();
  g(20, 5) = CellState::Unknown;
  FootprintMask m(0.0);
  m.reset(g);
  EXPECT_FALSE(m.passable({10, 3}));
  EXPECT_FALSE(m.passable({20, 5}));
  EXPECT_TRUE(m.passable({11, 3}));
  EXPECT_TRUE(m.passable({0, 0}));
}

TEST(FootprintMaskTest, UpdatesEqualAFreshInflationOnRandomMaps) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> cell(0, 59);
  std::uniform_int_distribution<int> state(0, 2);
  OccupancyGrid g(60, 60, 0.05, {}, CellState::Free);
  FootprintMask m(0.155);
  m.reset(g);
  for (int step = 0; step < 40; ++step) {
    OccupancyGrid next = g;
    for (int k = 0; k < 6; ++k) next(cell(rng), cell(rng)) = static_cast<CellState>(state(rng));
    const std::vector<std::uint8_t> before = m.blocked();
    const MapDelta mask_delta = m.update(next, diff(g, next));
    const std::vector<std::uint8_t> full = inflate(next, 0.155, true);
    ASSERT_EQ(m.blocked(), full) << "step " << step;
    std::size_t changed = 0;
    for (std::size_t i = 0; i < full.size(); ++i) changed += before[i] != full[i] ? 1 : 0;
    EXPECT_EQ(mask_delta.changed.size(), changed) << "step " << step;
    g = next;
  }
}

TEST(EscapeSearchTest, NearestPassableCellInSight) {
  const OccupancyGrid g = wallAtColumn10();
  FootprintMask m(0.155);
  m.reset(g);
  EscapeSearch e;
  // The robot at (12, 10), 1.5 cells from the wall face: the nearest passable cell in sight is
  // two cells further from the wall, (14, 10).
  const auto c = e.find(g, m.predicate(), {12, 10});
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(*c, (CellIndex{14, 10}));
  // A passable cell is its own escape.
  EXPECT_EQ(e.find(g, m.predicate(), {20, 10}), (CellIndex{20, 10}));
}

TEST(EscapeSearchTest, NoneThroughAWallNorInAOneCellCorridor) {
  OccupancyGrid g(40, 20, 0.05, {}, CellState::Occupied);
  // A free pocket of 3 x 3 cells (too small to be passable) and, behind a wall, a free area.
  for (int y = 8; y < 11; ++y) {
    for (int x = 8; x < 11; ++x) g(x, y) = CellState::Free;
  }
  for (int y = 0; y < 20; ++y) {
    for (int x = 13; x < 40; ++x) g(x, y) = CellState::Free;
  }
  FootprintMask m(0.155);
  m.reset(g);
  EscapeSearch e;
  EXPECT_FALSE(e.find(g, m.predicate(), {9, 9}).has_value());  // passable cells lie behind the wall
  OccupancyGrid open(40, 20, 0.05, {}, CellState::Occupied);
  for (int x = 1; x < 39; ++x) open(x, 10) = CellState::Free;  // a 1-cell corridor: never passable
  m.reset(open);
  EXPECT_FALSE(e.find(open, m.predicate(), {5, 10}).has_value());
}

TEST(DiskLegTest, ClearAlongAWallOnlyBeyondTheRadius) {
  const OccupancyGrid g = wallAtColumn10();
  // The wall's face is at x = 0.55 m. A leg at x = 0.70 m keeps a 0.105 m disk off it, one at
  // x = 0.60 m does not; a leg ending in the wall does not.
  EXPECT_TRUE(diskLegClear(g, {0.70, 0.2}, {0.70, 0.8}, 0.105));
  EXPECT_FALSE(diskLegClear(g, {0.60, 0.2}, {0.60, 0.8}, 0.105));
  EXPECT_FALSE(diskLegClear(g, {1.0, 0.5}, {0.52, 0.5}, 0.105));
}

TEST(DiskOverlapsTest, ExactDiskVersusSquare) {
  const OccupancyGrid g = wallAtColumn10();
  auto occupied = [&](int x, int y) { return g.get(x, y) == CellState::Occupied; };
  EXPECT_FALSE(diskOverlaps(g, {0.66, 0.5}, 0.105, occupied));  // 0.11 m from the face
  EXPECT_TRUE(diskOverlaps(g, {0.65, 0.5}, 0.105, occupied));   // 0.10 m
}

}  // namespace
}  // namespace gvdtg
