// SPDX-License-Identifier: BSD-3-Clause
// The simulator node's ROS-free parts: the robot driving goals, the growing SLAM window, and the
// message conversions it publishes with.
#include "gvdtg_ros/sim_robot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "gvdtg/common/error.hpp"
#include "gvdtg/io/map_io.hpp"
#include "gvdtg_ros/conversions.hpp"

namespace gvdtg::ros1 {
namespace {

const io::LoadedMap& s1() {
  static const io::LoadedMap m = io::loadMap(std::string(GVDTG_SOURCE_DIR) + "/maps/S1.yaml");
  return m;
}

SimRobot makeRobot() {
  return SimRobot(s1().grid, *s1().meta.start, sim::SimParams{}, DriveParams{});
}

/// Runs sense + move until the goal is no longer active or `max_s` passes.
GoalState drive(SimRobot& r, double max_s) {
  while (r.goalState() == GoalState::Active && r.time() < max_s) {
    r.sense();
    r.move();
  }
  return r.goalState();
}

TEST(SimRobot, AMapCorrectionMovesTheBlockLeavesUnknownBehindAndLaterScansMapItAgain) {
  SimRobot r = makeRobot();
  r.sense();  // the first scan from the start
  const OccupancyGrid before = r.explored();
  const double coverage0 = r.coverage();
  r.takeChangedBox();
  const CellIndex s = before.worldToCell(s1().meta.start->position());
  const CellRect block{s.x - 20, s.y - 20, s.x + 20, s.y + 20};
  const std::size_t changed = r.shiftMap(block, 4, 0);  // 0.2 m east
  ASSERT_GT(changed, 0u);
  const OccupancyGrid& after = r.explored();
  for (int y = block.y0; y < block.y1; ++y) {
    for (int x = block.x0; x < block.x1 + 4; ++x) {
      if (!before.inBounds(x, y)) continue;
      const CellState want = x >= block.x0 + 4 ? before(x - 4, y) : CellState::Unknown;
      ASSERT_EQ(after(x, y), want) << x << ", " << y;
    }
  }
  EXPECT_EQ(after(block.x0 - 1, block.y0), before(block.x0 - 1, block.y0));  // outside: unchanged
  const CellRect box = r.takeChangedBox();
  for (std::size_t i = 0; i < after.size(); ++i) {
    const CellIndex c = after.cellOf(i);
    if (after[i] != before[i]) ASSERT_TRUE(box.contains(c.x, c.y)) << c.x << ", " << c.y;
  }
  // The Unknown strip and the walls moved into free space are no longer covered.
  EXPECT_LT(r.coverage(), coverage0);
  // Later scans map the strip again.
  for (int k = 0; k < 10; ++k) {
    r.sense();
    r.move();
  }
  EXPECT_GT(r.coverage(), 0.9 * coverage0);
}

TEST(SlamWindow, StartsAroundTheKnownPartWithTheMarginAndTheGrowth) {
  SlamWindow w(2.0, 1.0, 0.05);
  EXPECT_TRUE(w.cover({100, 100, 110, 120}, {0, 0}));
  EXPECT_EQ(w.bounds(), (CellRect{40, 40, 170, 180}));  // 40 + 20 cells on every side
  EXPECT_FALSE(w.cover({90, 100, 110, 120}, {0, 0}));   // still >= 40 cells of margin
}

TEST(SlamWindow, MovesOnlyTheEdgesThatComeTooCloseAndNeverShrinks) {
  SlamWindow w(2.0, 1.0, 0.05);
  w.cover({100, 100, 110, 120}, {0, 0});
  EXPECT_TRUE(w.cover({100, 100, 140, 120}, {0, 0}));  // the right edge is now 30 cells away
  EXPECT_EQ(w.bounds(), (CellRect{40, 40, 200, 180}));
  EXPECT_FALSE(w.cover({105, 105, 106, 106}, {0, 0}));
  EXPECT_EQ(w.bounds(), (CellRect{40, 40, 200, 180}));
}

TEST(SlamWindow, StartsAroundTheSeedWhileNothingIsKnown) {
  SlamWindow w(1.0, 0.0, 0.1);
  w.cover({}, {5, 7});
  EXPECT_EQ(w.bounds(), (CellRect{-5, -3, 16, 18}));
}

TEST(SlamWindow, CropIsUnknownBeyondTheGroundTruthAndPatchesAreInWindowCells) {
  OccupancyGrid g(10, 10, 0.1, {1.0, 2.0}, CellState::Free);
  SlamWindow w(0.3, 0.0, 0.1);
  w.cover({0, 0, 2, 2}, {0, 0});
  ASSERT_EQ(w.bounds(), (CellRect{-3, -3, 5, 5}));
  const OccupancyGrid c = w.crop(g);
  EXPECT_EQ(c.width(), 8);
  EXPECT_NEAR(c.origin().x, 0.7, 1e-12);
  EXPECT_NEAR(c.origin().y, 1.7, 1e-12);
  EXPECT_EQ(c(0, 0), CellState::Unknown);
  EXPECT_EQ(c(3, 3), CellState::Free);
  EXPECT_EQ(w.patch({4, 4, 9, 9}), (CellRect{7, 7, 8, 8}));
  EXPECT_TRUE(w.patch({6, 6, 9, 9}).empty());
  EXPECT_THROW(SlamWindow(-1.0, 0.0, 0.1), InvalidParamsError);
}

TEST(SimRobot, FirstScanMapsAroundTheStart) {
  SimRobot r = makeRobot();
  ASSERT_TRUE(r.sense().has_value());
  EXPECT_FALSE(r.knownBox().empty());
  EXPECT_GT(r.explored().count(CellState::Free), 1000u);
  EXPECT_GT(r.coverage(), 0.0);
  EXPECT_LT(r.coverage(), 0.5);
  r.move();
  EXPECT_FALSE(r.sense().has_value());  // 5 Hz lidar, 0.1 s steps
}

TEST(SimRobot, ReachesAKnownFreeGoalOnItsOwnPath) {
  SimRobot r = makeRobot();
  r.sense();
  ASSERT_TRUE(r.setGoal({3.0, 1.6})) << r.abortReason();
  EXPECT_EQ(r.pathSource(), "own");
  EXPECT_EQ(drive(r, 60.0), GoalState::Reached) << r.abortReason();
  EXPECT_LT(distance(r.pose().position(), {3.0, 1.6}), 0.11);
}

TEST(SimRobot, DrivesAnOfferedPathOnlyWhenItEndsAtTheGoal) {
  SimRobot r = makeRobot();
  r.sense();
  const std::vector<Point2> offered = {{1.525, 1.525}, {2.2, 1.525}, {2.2, 2.2}};
  ASSERT_TRUE(r.setGoal({2.2, 2.2}, offered));
  EXPECT_EQ(r.pathSource(), "offered");
  EXPECT_FALSE(r.offerPath({{1.525, 1.525}, {2.0, 1.525}}));  // ends elsewhere
  EXPECT_EQ(r.path().back(), (Point2{2.2, 2.2}));
  EXPECT_EQ(drive(r, 60.0), GoalState::Reached) << r.abortReason();
}

TEST(SimRobot, PreemptionByANewGoalKeepsMoving) {
  SimRobot r = makeRobot();
  r.sense();
  ASSERT_TRUE(r.setGoal({3.0, 1.6}));
  for (int i = 0; i < 30; ++i) {
    r.sense();
    r.move();
  }
  ASSERT_GT(r.twist().v, 0.0);
  ASSERT_TRUE(r.setGoal({3.0, 2.0}));
  r.sense();
  r.move();
  EXPECT_EQ(r.goalState(), GoalState::Active);
  EXPECT_GT(r.twist().v + std::abs(r.twist().omega), 0.0);
  EXPECT_EQ(drive(r, 60.0), GoalState::Reached) << r.abortReason();
}

TEST(SimRobot, AbortsGoalsItCannotReachWithTheReason) {
  SimRobot r = makeRobot();
  r.sense();
  EXPECT_FALSE(r.setGoal({-5.0, 1.0}));
  EXPECT_EQ(r.goalState(), GoalState::Aborted);
  EXPECT_NE(r.abortReason().find("outside the map"), std::string::npos) << r.abortReason();
  EXPECT_FALSE(r.setGoal({18.0, 18.0}));  // never seen
  EXPECT_NE(r.abortReason().find("unknown"), std::string::npos) << r.abortReason();
  EXPECT_FALSE(r.setGoal({std::nan(""), 1.0}));
  r.cancelGoal();
  EXPECT_EQ(r.goalState(), GoalState::Idle);
}

TEST(GridPath, AGoalOnACellEdgeTakesTheFreeSide) {
  OccupancyGrid g(20, 10, 0.1, {0.0, 0.0}, CellState::Free);
  for (int y = 0; y < 10; ++y) g(15, y) = CellState::Unknown;
  std::string why;
  const auto path = gridPath(g, {0.55, 0.55}, {1.5, 0.55}, 0.1, 0.3, why);  // between cells 14 and 15
  ASSERT_FALSE(path.empty()) << why;
  EXPECT_LE(distance(path.back(), {1.5, 0.55}), 0.3);  // snapped off the unknown edge
}

TEST(SimRobot, RejectsAStartInAWall) {
  EXPECT_THROW(SimRobot(s1().grid, Pose2{0.01, 0.01, 0.0}, sim::SimParams{}, DriveParams{}), InvalidParamsError);
  DriveParams bad;
  bad.no_progress_timeout_s = 0.0;
  EXPECT_THROW(SimRobot(s1().grid, *s1().meta.start, sim::SimParams{}, bad), InvalidParamsError);
  DriveParams no_turn;
  no_turn.no_progress_turn_rad = -1.0;
  try {
    SimRobot(s1().grid, *s1().meta.start, sim::SimParams{}, no_turn);
    ADD_FAILURE() << "a negative no_progress_turn was accepted";
  } catch (const InvalidParamsError& e) {
    EXPECT_NE(std::string(e.what()).find("no_progress_turn = -1"), std::string::npos) << e.what();
  }
}

TEST(SimConversions, LaserScanFollowsRep117AndMapsRoundTrip) {
  sim::Scan s;
  s.angle_min = -1.0;
  s.angle_step = 0.5;
  s.range_min = 0.1;
  s.range_max = 3.5;
  s.ranges = {1.0f, 3.5f, std::numeric_limits<float>::quiet_NaN()};
  s.hit = {1, 0, 1};
  const auto msg = toLaserScan(s, 0.2, "base_link", ros::Time(1.0));
  ASSERT_EQ(msg.ranges.size(), 3u);
  EXPECT_FLOAT_EQ(msg.ranges[0], 1.0f);
  EXPECT_TRUE(std::isinf(msg.ranges[1]) && msg.ranges[1] > 0);
  EXPECT_TRUE(std::isinf(msg.ranges[2]) && msg.ranges[2] < 0);
  EXPECT_FLOAT_EQ(msg.angle_max, 0.0f);

  OccupancyGrid g(3, 2, 0.05, {1.0, -2.0});
  g(0, 0) = CellState::Free;
  g(2, 1) = CellState::Occupied;
  const OccupancyGrid back = fromMessage(toMessage(g, "map", ros::Time(1.0)), GridConversionParams{});
  EXPECT_EQ(back.data(), g.data());
  EXPECT_NEAR(back.origin().y, -2.0, 1e-9);
  const auto u = toUpdate(g, {1, 1, 3, 2}, "map", ros::Time(1.0));
  EXPECT_EQ(u.x, 1);
  EXPECT_EQ(u.width, 2u);
  EXPECT_EQ(u.data, (std::vector<std::int8_t>{-1, 100}));
}

}  // namespace
}  // namespace gvdtg::ros1
