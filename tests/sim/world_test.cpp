// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/sim/world.hpp"

#include <gtest/gtest.h>

#include "gvdtg/common/error.hpp"
#include "sim/test_worlds.hpp"

namespace gvdtg::sim {
namespace {

TEST(Collides, DiskAgainstCellSquares) {
  OccupancyGrid g(20, 20, 0.05, {}, CellState::Free);
  g(5, 5) = CellState::Occupied;                    // [0.25, 0.30]²
  EXPECT_TRUE(collides(g, {0.2, 0.275}, 0.105));    // 0.05 m from the square
  EXPECT_FALSE(collides(g, {0.14, 0.275}, 0.105));  // 0.11 m
  EXPECT_FALSE(collides(g, {0.17, 0.17}, 0.105));   // corner 0.08·√2 = 0.113 m away
  EXPECT_TRUE(collides(g, {0.18, 0.18}, 0.105));    // corner 0.07·√2 = 0.099 m away
  g(5, 5) = CellState::Unknown;                     // unknown counts as an obstacle
  EXPECT_TRUE(collides(g, {0.2, 0.275}, 0.105));
  g(5, 5) = CellState::Free;
  EXPECT_FALSE(collides(g, {0.5, 0.5}, 0.105));
  EXPECT_TRUE(collides(g, {0.05, 0.5}, 0.105));  // the map edge is a wall
}

TEST(IntegrateUnicycle, StraightAndArc) {
  const Pose2 a = integrateUnicycle({0.0, 0.0, 0.0}, 0.3, 0.0, 1.0);
  EXPECT_NEAR(a.x, 0.3, 1e-12);
  EXPECT_NEAR(a.y, 0.0, 1e-12);
  // Half a circle of radius v/ω = 1 m to the left.
  const Pose2 b = integrateUnicycle({0.0, 0.0, 0.0}, 0.3, 0.3, M_PI / 0.3);
  EXPECT_NEAR(b.x, 0.0, 1e-9);
  EXPECT_NEAR(b.y, 2.0, 1e-9);
  EXPECT_NEAR(std::abs(b.yaw), M_PI, 1e-9);
  const Pose2 c = integrateUnicycle({1.0, 2.0, 0.5}, 0.0, -0.3, 1.0);
  EXPECT_EQ(c.x, 1.0);
  EXPECT_EQ(c.y, 2.0);
  EXPECT_NEAR(c.yaw, 0.2, 1e-12);
}

// Two 1.9 m rooms split by a wall in column 20 with a door in rows 7.. of `door` cells.
OccupancyGrid twoRooms(int door) {
  OccupancyGrid g = test::boxWorld(41, 20);
  test::fillRect(g, 20, 0, 21, 20, CellState::Occupied);
  test::fillRect(g, 20, 7, 21, 7 + door, CellState::Free);
  return g;
}

TEST(ReachableFreeCells, NarrowDoorSeparatesRooms) {
  const OccupancyGrid g = twoRooms(3);  // 0.15 m door < 0.21 m robot
  const auto r = reachableFreeCells(g, {0.5, 0.5}, 0.105);
  for (int y = 0; y < 20; ++y)
    for (int x = 21; x < 41; ++x) EXPECT_EQ(r[g.index(x, y)], 0) << x << "," << y;
  // Robot centres keep 2.1 cells from walls: cell centres from column/row 3 on are reachable.
  EXPECT_EQ(r[g.index(1, 10)], 1);   // touched by the disk at (3.5, 10.5) cells: 1.5 cells away
  EXPECT_EQ(r[g.index(19, 10)], 1);  // and by the one at column 17
  EXPECT_EQ(r[g.index(1, 1)], 0);    // corner: nearest reachable centre (3.5, 3.5) is 2.12 cells away
  // The centre (18.5, 8.5) in front of the door keeps 2.12 cells from the door posts, so the disk
  // there reaches into the door cell (1.5 cells) but not beyond it (2.5 cells).
  EXPECT_EQ(r[g.index(18, 8)], 1);
  EXPECT_EQ(r[g.index(20, 8)], 1);
  EXPECT_EQ(r[g.index(20, 7)], 1);
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (r[i]) {
      EXPECT_EQ(g[i], CellState::Free);
    }
  }
}

TEST(ReachableFreeCells, WideDoorJoinsRooms) {
  const OccupancyGrid g = twoRooms(6);  // 0.3 m door
  const auto r = reachableFreeCells(g, {0.5, 0.5}, 0.105);
  EXPECT_EQ(r[g.index(30, 10)], 1);
  EXPECT_EQ(r[g.index(20, 9)], 1);
  EXPECT_THROW(reachableFreeCells(g, {-1.0, 0.5}, 0.105), InvalidParamsError);
}

}  // namespace
}  // namespace gvdtg::sim
