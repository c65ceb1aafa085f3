// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/planner/blacklist.hpp"

#include <gtest/gtest.h>

#include "gvdtg/common/error.hpp"

namespace gvdtg::planner {
namespace {

// A 4 m × 4 m Unknown map at 0.1 m; `reveal` turns the cells of a square Free and returns the delta.
struct Map {
  OccupancyGrid g{40, 40, 0.1, {}, CellState::Unknown};
  MapDelta reveal(int x0, int y0, int side) {
    const OccupancyGrid before = g;
    for (int y = y0; y < y0 + side; ++y)
      for (int x = x0; x < x0 + side; ++x) g(x, y) = g(x, y) == CellState::Free ? CellState::Occupied : CellState::Free;
    return diff(before, g);
  }
};

BlacklistParams params() {
  BlacklistParams p;
  p.radius_m = 0.5;
  p.retry_radius_m = 1.0;
  p.retry_min_cells = 20;
  p.retry_backoff_s = 10.0;
  p.max_retries = 2;
  return p;
}

TEST(Blacklist, KeepsReasonAndTimeAndCoversItsRadius) {
  Blacklist b(params());
  b.add({2.0, 2.0}, 30.0, "no progress");
  EXPECT_TRUE(b.contains({2.4, 2.0}));
  EXPECT_FALSE(b.contains({2.6, 2.0}));
  ASSERT_NE(b.find({2.1, 2.1}), nullptr);
  EXPECT_EQ(b.find({2.1, 2.1})->reason, "no progress");
  EXPECT_DOUBLE_EQ(b.find({2.1, 2.1})->since_s, 30.0);
}

TEST(Blacklist, ChangedCellsAddUpOverCyclesButOnlyNearTheEntry) {
  Blacklist b(params());
  b.add({2.05, 2.05}, 0.0, "path blocked");
  Map m;
  // 3 × 3 = 9 cells near the entry per cycle: two cycles are not enough, the third is.
  EXPECT_EQ(b.onMapChange(m.g, m.reveal(19, 19, 3), 100.0), 0);
  EXPECT_EQ(b.onMapChange(m.g, m.reveal(19, 19, 3), 101.0), 0);
  EXPECT_TRUE(b.contains({2.05, 2.05}));
  // 100 cells 1.5 m away count for nothing.
  EXPECT_EQ(b.onMapChange(m.g, m.reveal(30, 30, 10), 102.0), 0);
  EXPECT_EQ(b.onMapChange(m.g, m.reveal(19, 19, 3), 103.0), 1);
  EXPECT_FALSE(b.contains({2.05, 2.05}));
  EXPECT_EQ(b.entries().front().retries, 1);
}

TEST(Blacklist, BackOffDoublesAndRetriesAreBounded) {
  Blacklist b(params());  // back-off 10 s, at most 2 retries
  Map m;
  const Point2 p{2.05, 2.05};
  b.add(p, 0.0, "no progress");
  EXPECT_EQ(b.onMapChange(m.g, m.reveal(17, 17, 6), 9.0), 0);   // 36 cells, but only 9 s after
  EXPECT_EQ(b.onMapChange(m.g, m.reveal(25, 25, 1), 10.0), 1);  // the counted cells carry over
  b.add({2.1, 2.0}, 50.0, "no progress again");                 // the same place fails again: the entry, not a new one
  ASSERT_EQ(b.entries().size(), 1u);
  EXPECT_EQ(b.entries().front().reason, "no progress again");
  EXPECT_EQ(b.onMapChange(m.g, m.reveal(17, 17, 6), 69.0), 0);  // the second retry waits 2 × 10 s
  EXPECT_EQ(b.onMapChange(m.g, m.reveal(25, 25, 1), 70.0), 1);
  b.add(p, 100.0, "no progress");
  EXPECT_EQ(b.onMapChange(m.g, m.reveal(17, 17, 6), 1000.0), 0);  // two retries spent
  EXPECT_TRUE(b.contains(p));
}

TEST(Blacklist, ZeroRetriesKeepsEveryEntry) {
  BlacklistParams p = params();
  p.max_retries = 0;
  Blacklist b(p);
  Map m;
  b.add({2.05, 2.05}, 0.0, "path blocked");
  EXPECT_EQ(b.onMapChange(m.g, m.reveal(15, 15, 10), 1000.0), 0);
  EXPECT_TRUE(b.contains({2.05, 2.05}));
}

TEST(Blacklist, TheFinalRecheckLiftsEachEntryOnce) {
  Blacklist b(params());
  b.add({1.0, 1.0}, 0.0, "no progress");
  b.add({3.0, 3.0}, 0.0, "no progress");
  EXPECT_EQ(b.recheck({1.2, 1.0}), 1);
  EXPECT_FALSE(b.contains({1.0, 1.0}));
  EXPECT_TRUE(b.contains({3.0, 3.0}));
  EXPECT_TRUE(b.rechecked().empty());
  b.add({1.0, 1.0}, 40.0, "no progress");
  ASSERT_EQ(b.rechecked().size(), 1u);
  EXPECT_EQ(b.recheck({1.0, 1.0}), 0);
  EXPECT_TRUE(b.contains({1.0, 1.0}));
}

TEST(Blacklist, InvalidParamsNameTheField) {
  BlacklistParams p = params();
  p.retry_min_cells = 0;
  try {
    p.validate("viewpoint");
    FAIL() << "no throw";
  } catch (const InvalidParamsError& e) {
    EXPECT_NE(std::string(e.what()).find("viewpoint.retry_min_cells"), std::string::npos) << e.what();
  }
}

// A door 0.8 m wide and 0.1 m thick (cells x = 40, 41, y = 32..47 of a 4 m map at 0.05 m, 32
// cells) closes while the robot heads through it to a goal 0.5 m beyond, at (2.6, 2.0); the
// driver reports the path blocked and the goal is blacklisted. The planner's own defaults
// (retry radius 1 m, 20 cells, 20 s back-off).
TEST(Blacklist, ADoorThatOpensAgainLiftsTheGoalBehindIt) {
  OccupancyGrid g(80, 80, 0.05, {}, CellState::Free);
  auto setDoor = [&](CellState s) {
    const OccupancyGrid before = g;
    for (int y = 32; y < 48; ++y)
      for (int x = 40; x < 42; ++x) g(x, y) = s;
    return diff(before, g);
  };
  (void)setDoor(CellState::Occupied);
  Blacklist b{BlacklistParams{}};
  const Point2 goal{2.6, 2.0}, far_goal{3.6, 2.0};
  b.add(goal, 100.0, "path blocked");
  b.add(far_goal, 100.0, "path blocked");
  // Opens 30 s later: all 32 cells lie within 1 m of the goal (the farthest centre, (2.025,
  // 1.625), is sqrt(0.575² + 0.375²) = 0.69 m off) and the 20 s back-off is over.
  EXPECT_EQ(b.onMapChange(g, setDoor(CellState::Free), 130.0), 1);
  EXPECT_FALSE(b.contains(goal));
  // A goal 1.5 m beyond the door sees none of it change (the nearest centre is 1.525 m off): it
  // stays, to be retried only by the planner's recheck before it ends the run.
  EXPECT_TRUE(b.contains(far_goal));
}

TEST(Blacklist, AGoalWhosePathABlockBarredIsRetriedOnceTheBlockClearsHoweverFar) {
  // ADoorThatOpensAgainLiftsTheGoalBehindIt's far goal, 1.5 m beyond the door, but blacklisted
  // with what blocked its path: the door's cells. When they open it is retried at once, without
  // nearby changes or the back-off.
  OccupancyGrid g(80, 80, 0.05, {}, CellState::Free);
  auto setDoor = [&](CellState s) {
    const OccupancyGrid before = g;
    for (int y = 32; y < 48; ++y)
      for (int x = 40; x < 42; ++x) g(x, y) = s;
    return diff(before, g);
  };
  (void)setDoor(CellState::Occupied);
  Blacklist b{BlacklistParams{}};
  const Point2 far_goal{3.6, 2.0}, other{3.6, 3.5};
  b.add(far_goal, 100.0, "path blocked");
  b.add(other, 100.0, "path blocked");
  const std::vector<Point2> path{{1.0, 2.0}, far_goal};
  const std::vector<Point2> block = cellsBlockingPath(g, path, 0.1);
  ASSERT_FALSE(block.empty());
  for (const Point2& c : block) EXPECT_NEAR(c.x, 2.05, 0.051) << c.y;  // the door's two columns
  EXPECT_TRUE(b.attachBlock(far_goal, block));
  EXPECT_FALSE(b.attachBlock({0.5, 0.5}, block)) << "no entry there";
  // Any change elsewhere leaves it while the door is shut.
  const OccupancyGrid before = g;
  g(5, 5) = CellState::Occupied;
  EXPECT_EQ(b.onMapChange(g, diff(before, g), 101.0), 0);
  EXPECT_TRUE(b.contains(far_goal));
  // The door opens a second later: only the entry it blocked is lifted.
  EXPECT_EQ(b.onMapChange(g, setDoor(CellState::Free), 102.0), 1);
  EXPECT_FALSE(b.contains(far_goal));
  EXPECT_TRUE(b.contains(other));
  EXPECT_EQ(b.entries().front().retries, 1);
}

TEST(Blacklist, CellsBlockingAPathAreThoseTheDiskOverlapsPastTheRobot) {
  OccupancyGrid g(60, 20, 0.05, {}, CellState::Free);
  const std::vector<Point2> path{{0.2, 0.5}, {1.0, 0.5}, {2.8, 0.5}};
  EXPECT_TRUE(cellsBlockingPath(g, path, 0.1).empty());
  g(30, 10) = CellState::Occupied;  // on the path at x = 1.5 m
  g(30, 14) = CellState::Occupied;  // 0.2 m beside it: outside the 0.1 m disk
  g(4, 10) = CellState::Occupied;   // under the robot's own disk at the start
  const std::vector<Point2> cells = cellsBlockingPath(g, path, 0.1);
  ASSERT_EQ(cells.size(), 1u);
  EXPECT_NEAR(cells[0].x, 1.525, 1e-9);
  EXPECT_NEAR(cells[0].y, 0.525, 1e-9);
  EXPECT_TRUE(cellsBlockingPath(g, {{0.2, 0.5}}, 0.1).empty()) << "a single point is no path";
}

}  // namespace
}  // namespace gvdtg::planner
