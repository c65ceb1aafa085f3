// SPDX-License-Identifier: BSD-3-Clause
// refinePath(): a graph route that enters at a node behind the robot is replanned on the grid
// over its first metres, so the robot does not drive back to that node; a good route stays.
#include "planner/internal/path_refinement.hpp"

#include <gtest/gtest.h>

#include "baselines/grid_text.hpp"

namespace gvdtg::planner::internal {
namespace {

double length(const std::vector<Point2>& p) {
  double l = 0.0;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) l += distance(p[i], p[i + 1]);
  return l;
}

std::optional<CellIndex> noEscape(Point2) {
  return std::nullopt;
}

// A 4 m x 3 m room with a wall at y = 2.0 m from x = 1.5 m to the east side. The robot at
// (2, 1.5) below the wall; the goal at (3, 2.5) above it. The shortest way passes the wall's west
// end: about 0.9 m up-left to clear it, then about 1.8 m to the goal.
struct WallRoom : ::testing::Test {
  WallRoom() : grid(test::walledGrid(80, 60)) {
    test::fillRect(grid, 30, 40, 80, 41, CellState::Occupied);
    oracle.reset(grid);
  }
  OccupancyGrid grid;
  topology::ConnectivityOracle oracle;
  const Point2 robot{2.0, 1.5};
  const Point2 goal{3.0, 2.5};
};

TEST_F(WallRoom, ARouteThroughANodeBehindTheRobotIsReplannedOnTheGrid) {
  // The graph's route: back west to (1, 1.5), up to (1, 2.5), east to the goal (4 m). String
  // pulling keeps all of it: neither the goal nor (1, 2.5) is in straight sight of the robot.
  const std::vector<Point2> route{robot, {1.0, 1.5}, {1.0, 2.5}, goal};
  ASSERT_FALSE(oracle.connected(robot, goal));
  ASSERT_FALSE(oracle.connected(robot, Point2{1.0, 2.5}));
  const std::vector<Point2> path = refinePath(route, grid, oracle, 0.105, noEscape);
  ASSERT_GE(path.size(), 2U);
  EXPECT_EQ(path.front().x, robot.x);
  EXPECT_EQ(path.front().y, robot.y);
  EXPECT_NEAR(distance(path.back(), goal), 0.0, 1e-9);
  EXPECT_LT(length(path), 3.0);
  for (const Point2& p : path) EXPECT_GT(p.x, 1.2) << "the path drives back towards the node behind the robot";
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    EXPECT_TRUE(oracle.connected(path[i], path[i + 1])) << "leg " << i;
  }
}

TEST_F(WallRoom, AStraightRouteStaysAsItIs) {
  // Below the wall the route to (3.5, 1.0) is one straight leg: nothing to repair.
  const std::vector<Point2> route{robot, {2.5, 1.2}, {3.5, 1.0}};
  const std::vector<Point2> path = refinePath(route, grid, oracle, 0.105, noEscape);
  ASSERT_EQ(path.size(), 2U);
  EXPECT_NEAR(distance(path[1], Point2{3.5, 1.0}), 0.0, 1e-9);
}

}  // namespace
}  // namespace gvdtg::planner::internal
