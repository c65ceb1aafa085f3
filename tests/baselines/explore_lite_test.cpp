// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/baselines/explore_lite.hpp"

#include <gtest/gtest.h>

#include <random>

#include "baselines/baseline_properties.hpp"
#include "baselines/grid_text.hpp"
#include "gvdtg/common/error.hpp"
#include "gvdtg/frontier/grid_frontiers.hpp"

namespace gvdtg::baselines {
using frontier::findFrontierGroups;
using frontier::FrontierGroup;
using frontier::growFrontierGroup;
using frontier::isFrontierCell;
namespace {

using test::fillRect;
using test::walledGrid;

Pose2 at(const OccupancyGrid& g, int x, int y) {
  const Point2 p = g.cellToWorld(x, y);
  return {p.x, p.y, 0.0};
}

// An unknown block of height h flush with the west wall (x = 1..2, y = 20..20+h-1) in a 60 x 60
// room: its frontier is x = 3 over h + 2 rows plus the 4 free cells above and below the block,
// h + 6 cells in all.
OccupancyGrid westFrontier(int h) {
  OccupancyGrid g = walledGrid(60, 60);
  fillRect(g, 1, 20, 3, 20 + h, CellState::Unknown);
  return g;
}

TEST(ExploreLiteTest, MinFrontierSizeIsCellCountTimesResolution) {
  ExploreLite el;  // min_frontier_size 0.75 m = 15 cells at 0.05 m
  ASSERT_EQ(findFrontierGroups(westFrontier(8), 0.0)[0].cells.size(), 14u);
  EXPECT_EQ(el.plan({westFrontier(8), at(westFrontier(8), 30, 30), 0.0}).status, PlanStatus::Done);
  const OccupancyGrid g = westFrontier(9);  // 15 cells = 0.75 m
  EXPECT_EQ(el.plan({g, at(g, 30, 30), 0.0}).status, PlanStatus::Goal);
}

TEST(ExploreLiteTest, GoalIsTheFrontierCentroidOrItsNearestReachableCell) {
  const OccupancyGrid g = westFrontier(20);
  const auto grp = findFrontierGroups(g, 0.0).at(0);
  ExploreLite el;
  const Plan p = el.plan({g, at(g, 30, 30), 0.0});
  ASSERT_EQ(p.status, PlanStatus::Goal);
  // The centroid lies on the frontier, which touches unknown: the robot stands as near as its
  // disk allows (inflation 0.155 m + 1.5 cells).
  EXPECT_LE(distance(p.goal, grp.centroid), 0.155 + 0.075 + 0.05);
  EXPECT_NEAR(p.goal.y, grp.centroid.y, 0.05);
  EXPECT_EQ(p.path.front(), g.cellToWorld(30, 30));
  EXPECT_EQ(p.path.back(), p.goal);
  EXPECT_EQ(p.debug.frontiers.size(), grp.cells.size());
}

// Robot at (20, 40) of a 140 x 80 room. Frontier A: block x = 1..2, y = 34..45 (18 cells,
// 0.9 m), 0.85 m away. Frontier B: block x = 137..138, y = 10..59 at the east wall (56 cells,
// 2.8 m), 5.8 m away.
//   explore_lite units: A = 3 * 0.85 * 0.05 - 0.9 = -0.77,  B = 3 * 5.8 * 0.05 - 2.8 = -1.93 -> B
//   metres:             A = 3 * 0.85 - 0.9      =  1.65,  B = 3 * 5.8 - 2.8        = 14.6  -> A
OccupancyGrid twoFrontiers() {
  OccupancyGrid g = walledGrid(140, 80);
  fillRect(g, 1, 34, 3, 46, CellState::Unknown);
  fillRect(g, 137, 10, 139, 60, CellState::Unknown);
  return g;
}

TEST(ExploreLiteTest, CostTradesDistanceAgainstSizeInExploreLiteUnits) {
  const OccupancyGrid g = twoFrontiers();
  const auto groups = findFrontierGroups(g, 0.0);
  ASSERT_EQ(groups.size(), 2u);
  ExploreLite el;
  const Plan p = el.plan({g, at(g, 20, 40), 0.0});
  ASSERT_EQ(p.status, PlanStatus::Goal);
  EXPECT_GT(p.goal.x, 6.0) << "the large far frontier B wins in explore_lite's units";
  ASSERT_TRUE(p.debug.chosen.has_value());
  EXPECT_NEAR(p.debug.chosen->total, 3.0 * 5.8 * 0.05 - 2.8, 1e-9);

  ExploreLiteParams metres;
  metres.explore_lite_units = false;
  const Plan q = ExploreLite(metres).plan({g, at(g, 20, 40), 0.0});
  ASSERT_EQ(q.status, PlanStatus::Goal);
  EXPECT_LT(q.goal.x, 1.0) << "with both terms in metres the near frontier A wins";
  EXPECT_NEAR(q.debug.chosen->total, 3.0 * 0.85 - 0.9, 1e-9);
}

TEST(ExploreLiteTest, SearchesOnlyFreeSpaceConnectedToTheRobot) {
  OccupancyGrid g = walledGrid(40, 40);
  fillRect(g, 20, 0, 22, 40, CellState::Occupied);
  fillRect(g, 30, 10, 34, 30, CellState::Unknown);
  ExploreLite el;
  EXPECT_EQ(el.plan({g, at(g, 10, 20), 0.0}).status, PlanStatus::Done) << "BFS from the robot never meets it";
  // Through a 2-cell gap the BFS meets the frontier, but the robot disk cannot pass: Stuck.
  fillRect(g, 20, 5, 22, 7, CellState::Free);
  const Plan p = el.plan({g, at(g, 10, 20), 0.0});
  EXPECT_EQ(p.status, PlanStatus::Stuck);
  EXPECT_EQ(p.unreachable_frontiers.size(), 1u);
}

TEST(ExploreLiteTest, NoProgressForThirtySecondsBlacklistsTheGoal) {
  const OccupancyGrid g = westFrontier(20);
  ExploreLite el;
  EXPECT_EQ(el.plan({g, at(g, 30, 30), 0.0}).status, PlanStatus::Goal);
  EXPECT_EQ(el.plan({g, at(g, 30, 30), 29.0}).status, PlanStatus::Goal);
  EXPECT_EQ(el.plan({g, at(g, 30, 30), 30.0}).status, PlanStatus::Goal);  // "> timeout", as explore_lite
  const Plan p = el.plan({g, at(g, 30, 30), 30.5});
  EXPECT_EQ(p.status, PlanStatus::Stuck);
  EXPECT_EQ(el.blacklist().size(), 1u);
}

TEST(ExploreLiteTest, ProgressTowardsTheFrontierKeepsTheGoal) {
  const OccupancyGrid g = westFrontier(20);
  ExploreLite el;
  for (int k = 0; k <= 10; ++k) {  // 100 s, one cell closer every 10 s
    const Plan p = el.plan({g, at(g, 40 - k, 30), 10.0 * k});
    EXPECT_EQ(p.status, PlanStatus::Goal) << "t = " << 10 * k;
  }
  EXPECT_TRUE(el.blacklist().empty());
}

TEST(ExploreLiteTest, ReportFailureBlacklistsTheFrontier) {
  const OccupancyGrid g = twoFrontiers();
  ExploreLite el;
  const Plan p1 = el.plan({g, at(g, 20, 40), 0.0});
  ASSERT_EQ(p1.status, PlanStatus::Goal);
  el.reportFailure(p1.goal, "test");
  const Plan p2 = el.plan({g, at(g, 20, 40), 1.0});
  ASSERT_EQ(p2.status, PlanStatus::Goal);
  EXPECT_LT(p2.goal.x, 1.0) << "B blacklisted, A next";
  el.reportFailure(p2.goal, "test");
  EXPECT_EQ(el.plan({g, at(g, 20, 40), 2.0}).status, PlanStatus::Stuck);
}

TEST(ExploreLiteTest, ParamsAreValidated) {
  ExploreLiteParams p;
  EXPECT_NO_THROW(p.validate());
  p.progress_timeout_s = 0.0;
  EXPECT_THROW(ExploreLite{p}, InvalidParamsError);
  p = {};
  p.gain_scale = -1.0;
  try {
    p.validate();
    FAIL() << "no throw";
  } catch (const InvalidParamsError& e) {
    EXPECT_NE(std::string(e.what()).find("gain_scale"), std::string::npos);
  }
  p = {};
  p.blacklist_tolerance_cells = 0;
  EXPECT_THROW(p.validate(), InvalidParamsError);
}

TEST(ExploreLiteTest, PathsKeepTheRobotDiskClearOnRandomMapsAndAreDeterministic) {
  std::mt19937 rng(4242);
  int goals = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const OccupancyGrid g = test::randomExploredMap(rng);
    const CellIndex s = test::randomClearCell(rng, g, 0.155);
    if (s.x < 0) continue;
    ExploreLite a, b;
    const Plan p = a.plan({g, at(g, s.x, s.y), 0.0});
    const Plan q = b.plan({g, at(g, s.x, s.y), 0.0});
    ASSERT_EQ(p.status, q.status);
    EXPECT_EQ(p.goal, q.goal);
    EXPECT_EQ(p.path, q.path);
    if (p.status != PlanStatus::Goal) continue;
    ++goals;
    EXPECT_EQ(p.path.front(), g.cellToWorld(s));
    EXPECT_EQ(p.path.back(), p.goal);
    EXPECT_TRUE(test::pathClear(g, p.path, 0.105)) << "trial " << trial;
  }
  EXPECT_GT(goals, 100);
}

}  // namespace
}  // namespace gvdtg::baselines
