// SPDX-License-Identifier: BSD-3-Clause
#include "grid/internal/robot_reach.hpp"

#include <gtest/gtest.h>

#include "baselines/grid_text.hpp"
#include "gvdtg/common/error.hpp"

namespace gvdtg::internal {
namespace {

using test::fillRect;
using test::walledGrid;

TEST(RobotReachTest, OpenRoomDistancesAreOctile) {
  const OccupancyGrid g = walledGrid(30, 30);
  const RobotReach r(g, g.cellToWorld(10, 10), 0.155);
  EXPECT_FLOAT_EQ(r.field()[g.index(10, 10)], 0.0f);
  EXPECT_FLOAT_EQ(r.field()[g.index(15, 10)], 5.0f);
  EXPECT_NEAR(r.field()[g.index(13, 13)], 3 * std::sqrt(2.0), 1e-5);
  EXPECT_FALSE(r.reachable({1, 10}));  // inside the inflation of the west wall
}

TEST(RobotReachTest, RobotInsideInflationEscapesToTheNearestClearCell) {
  const OccupancyGrid g = walledGrid(30, 30);
  const RobotReach r(g, g.cellToWorld(1, 15), 0.155);  // touching the west wall
  EXPECT_FALSE(r.clear(1, 15));
  ASSERT_TRUE(r.reachable({15, 15}));
  const auto path = r.worldPath({15, 15});
  ASSERT_GE(path.size(), 2u);
  EXPECT_EQ(path.front(), g.cellToWorld(1, 15));
  EXPECT_EQ(path.back(), g.cellToWorld(15, 15));
  // Escape cells are only near the robot: the far side of the room stays blocked near the wall.
  EXPECT_FALSE(r.passable(1, 2));
}

TEST(RobotReachTest, FrontierCellIsApproachedFromAClearCellThatSeesIt) {
  OccupancyGrid g = walledGrid(30, 30);
  fillRect(g, 20, 1, 29, 29, CellState::Unknown);  // east part unknown; x = 19 is the frontier
  const RobotReach r(g, g.cellToWorld(5, 15), 0.155);
  EXPECT_FALSE(r.reachable({19, 15}));
  const auto a = r.approach({19, 15});
  ASSERT_TRUE(a.has_value());
  EXPECT_TRUE(r.reachable(a->stand));
  EXPECT_LE(std::hypot(a->stand.x - 19, a->stand.y - 15), 0.155 / 0.05 + 1.5);
  EXPECT_EQ(a->stand.y, 15);                   // straight approach along the row is the shortest
  EXPECT_NEAR(a->distance_cells, 14.0, 1e-5);  // 5 -> stand, then stand -> 19
}

TEST(RobotReachTest, EscapeCellsAreNeverStandCells) {
  // The robot stands 2.5 cells from the west wall, inside the 0.155 m inflation; an unknown pocket
  // 3 cells east of it. A stand cell must be clear: never the robot's own cell nor a frontier cell
  // 0.5 cell from the unknown, where the disk touches it.
  OccupancyGrid g = walledGrid(30, 30);
  fillRect(g, 1, 10, 3, 20, CellState::Occupied);   // west wall 3 cells thick: free from x = 3
  fillRect(g, 10, 14, 13, 17, CellState::Unknown);  // pocket: x = 9 is its frontier column
  const CellIndex robot{5, 15};
  const RobotReach r(g, g.cellToWorld(robot), 0.155);
  ASSERT_FALSE(r.clear(robot.x, robot.y));  // 0.125 m from the wall face < 0.155
  ASSERT_TRUE(r.passable(robot.x, robot.y));
  // The escape slides one cell east, to the nearest clear cell; the frontier cells stay blocked.
  EXPECT_TRUE(r.clear(6, 15));
  EXPECT_FALSE(r.passable(9, 15));
  const auto a = r.approach({9, 15});
  ASSERT_TRUE(a.has_value());  // from a clear cell farther out (the east side of the room)
  EXPECT_TRUE(r.clear(a->stand.x, a->stand.y)) << "stand (" << a->stand.x << ", " << a->stand.y << ")";
  EXPECT_NE(a->stand, (CellIndex{9, 15}));
}

TEST(RobotReachTest, NoApproachThroughAWall) {
  OccupancyGrid g = walledGrid(30, 30);
  fillRect(g, 14, 0, 16, 30, CellState::Occupied);  // wall x = 14..15
  fillRect(g, 18, 10, 25, 20, CellState::Unknown);
  const RobotReach r(g, g.cellToWorld(5, 15), 0.155);
  EXPECT_FALSE(r.approach({17, 15}).has_value());
}

TEST(RobotReachTest, RejectsNegativeInflation) {
  const OccupancyGrid g = walledGrid(10, 10);
  EXPECT_THROW(RobotReach(g, {0.2, 0.2}, -0.1), InvalidParamsError);
}

}  // namespace
}  // namespace gvdtg::internal
