// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/baselines/nearest_frontier.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "baselines/baseline_properties.hpp"
#include "baselines/grid_text.hpp"
#include "gvdtg/common/error.hpp"
#include "gvdtg/frontier/grid_frontiers.hpp"
#include "gvdtg/io/params_file.hpp"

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

TEST(NearestFrontierTest, DoneOnAFullyKnownMap) {
  const OccupancyGrid g = walledGrid(30, 30);
  NearestFrontier nf;
  const Plan p = nf.plan({g, at(g, 15, 15), 0.0});
  EXPECT_EQ(p.status, PlanStatus::Done);
  EXPECT_TRUE(p.path.empty());
  EXPECT_TRUE(p.debug.frontiers.empty());
}

TEST(NearestFrontierTest, DoneWhenOnlyTooSmallFrontiersRemain) {
  OccupancyGrid g = walledGrid(30, 30);
  g(1, 1) = CellState::Unknown;  // in a corner: 3 frontier cells = 0.15 m < 0.3 m
  NearestFrontier nf;
  EXPECT_EQ(nf.plan({g, at(g, 15, 15), 0.0}).status, PlanStatus::Done);
  NearestFrontierParams keep_all;
  keep_all.min_frontier_size_m = 0.0;
  const Plan p = NearestFrontier(keep_all).plan({g, at(g, 15, 15), 0.0});
  ASSERT_EQ(p.status, PlanStatus::Goal) << "kept, the corner frontier is approachable";
  EXPECT_EQ(p.debug.frontiers.size(), 3u);
  EXPECT_LE(distance(p.debug.chosen->target, g.cellToWorld(2, 2)), 0.05 + 1e-9);
}

TEST(NearestFrontierTest, ChoosesNearestByPathNotByStraightLine) {
  // A wall x = 30..31 from the bottom up to y = 44 separates the robot (24, 6) from an unknown
  // block east of it (x = 33..36), 8 cells away in a straight line but ~90 cells by path around
  // the wall's top; an unknown block west (x = 3..6) is 17 cells away by a straight free path.
  OccupancyGrid g = walledGrid(60, 60);
  fillRect(g, 30, 0, 32, 45, CellState::Occupied);
  fillRect(g, 33, 3, 37, 10, CellState::Unknown);
  fillRect(g, 3, 3, 7, 10, CellState::Unknown);
  // The Euclidean-nearest frontier cell is indeed east of the wall.
  double best = std::numeric_limits<double>::infinity();
  int best_x = -1;
  for (const auto& grp : findFrontierGroups(g, 0.3))
    for (const auto& c : grp.cells) {
      const double d = std::hypot(c.x - 24, c.y - 6);
      if (d < best) best = d, best_x = c.x;
    }
  ASSERT_GT(best_x, 31);
  NearestFrontier nf;
  const Plan p = nf.plan({g, at(g, 24, 6), 0.0});
  ASSERT_EQ(p.status, PlanStatus::Goal);
  ASSERT_TRUE(p.debug.chosen.has_value());
  EXPECT_LT(p.debug.chosen->target.x, 30 * 0.05) << "went for the frontier behind the wall";
  EXPECT_EQ(p.path.front(), g.cellToWorld(24, 6));
  EXPECT_EQ(p.path.back(), p.goal);
  // Straight free line: the shortcut path is a single segment to the standing cell.
  EXPECT_EQ(p.path.size(), 2u);
  EXPECT_FALSE(p.debug.frontiers.empty());
}

TEST(NearestFrontierTest, StuckWhenTheOnlyFrontierIsUnreachable) {
  OccupancyGrid g = walledGrid(40, 40);
  fillRect(g, 20, 0, 22, 40, CellState::Occupied);  // splits the map
  fillRect(g, 30, 18, 34, 23, CellState::Unknown);
  NearestFrontier nf;
  const Plan p = nf.plan({g, at(g, 10, 20), 0.0});
  EXPECT_EQ(p.status, PlanStatus::Stuck);
  ASSERT_EQ(p.unreachable_frontiers.size(), 1u);
  EXPECT_NEAR(p.unreachable_frontiers[0].x, 32 * 0.05, 0.05);
  // A gap of 2 cells (0.1 m) in the wall lets the free space through, but not the robot.
  fillRect(g, 20, 10, 22, 12, CellState::Free);
  EXPECT_EQ(nf.plan({g, at(g, 10, 20), 0.0}).status, PlanStatus::Stuck);
  // A 0.5 m gap lets it through.
  fillRect(g, 20, 10, 22, 20, CellState::Free);
  EXPECT_EQ(nf.plan({g, at(g, 10, 20), 0.0}).status, PlanStatus::Goal);
}

TEST(NearestFrontierTest, ReportFailureBlacklistsTheGoalNeighbourhood) {
  // A corridor 10 cells wide with unknown at both ends; the robot is nearer the west end.
  OccupancyGrid g = walledGrid(80, 12);
  fillRect(g, 1, 1, 3, 11, CellState::Unknown);
  fillRect(g, 77, 1, 79, 11, CellState::Unknown);
  NearestFrontier nf;
  const Plan p1 = nf.plan({g, at(g, 20, 5), 0.0});
  ASSERT_EQ(p1.status, PlanStatus::Goal);
  EXPECT_LT(p1.goal.x, 1.0);
  nf.reportFailure(p1.goal, "test");
  const Plan p2 = nf.plan({g, at(g, 20, 5), 1.0});
  ASSERT_EQ(p2.status, PlanStatus::Goal);
  EXPECT_GT(p2.goal.x, 3.0) << "the west frontier (0.5 m long) lies within 0.3 m of the failed target";
  EXPECT_EQ(p2.debug.blacklisted.size(), 2u);  // the goal and its target cell
  nf.reportFailure(p2.goal, "test");
  const Plan p3 = nf.plan({g, at(g, 20, 5), 2.0});
  EXPECT_EQ(p3.status, PlanStatus::Stuck);
  EXPECT_EQ(p3.unreachable_frontiers.size(), 2u);
}

TEST(NearestFrontierTest, FrontierAtTheRobotsFeetOnlyWhenNothingElseIsLeft) {
  // An unknown block x = 17..18, y = 14..16 just behind the robot (20, 15), like the lidar's blind
  // wedge at the start: its frontier ring (x = 16..19, y = 13..17) lies within 4.5 cells = 0.22 m
  // of the robot, and every cell that sees it clear of the inflation is within 0.3 m too. The
  // other frontier is the unknown east end, x ≥ 50: 29 cells = 1.45 m away.
  OccupancyGrid g = walledGrid(60, 30);
  fillRect(g, 17, 14, 19, 17, CellState::Unknown);
  fillRect(g, 50, 1, 59, 29, CellState::Unknown);
  NearestFrontierParams on;
  on.min_target_distance_m = 0.3;  // the baseline's setting (io::ParamsFile); the struct's 0 is off
  EXPECT_DOUBLE_EQ(io::ParamsFile{}.nearest_frontier.min_target_distance_m, 0.3);
  NearestFrontier nf(on);
  const Plan p = nf.plan({g, at(g, 20, 15), 0.0});
  ASSERT_EQ(p.status, PlanStatus::Goal);
  EXPECT_NEAR(p.debug.chosen->target.x, g.cellToWorld(49, 0).x, 1e-9) << "the east frontier, not the one underfoot";
  EXPECT_GE(distance(p.goal, at(g, 20, 15).position()), 0.3);
  // With the rule off, the block underfoot wins (nearest by path).
  const Plan q = NearestFrontier().plan({g, at(g, 20, 15), 0.0});
  ASSERT_EQ(q.status, PlanStatus::Goal);
  EXPECT_LT(distance(q.debug.chosen->target, at(g, 20, 15).position()), 0.3);
  // When it is the only frontier left, it is still a target (not Stuck, not Done).
  fillRect(g, 50, 1, 59, 29, CellState::Free);
  const Plan r = nf.plan({g, at(g, 20, 15), 1.0});
  ASSERT_EQ(r.status, PlanStatus::Goal);
  EXPECT_LT(distance(r.debug.chosen->target, at(g, 20, 15).position()), 0.3);
}

TEST(NearestFrontierTest, ParamsAreValidated) {
  NearestFrontierParams p;
  EXPECT_NO_THROW(p.validate());
  p.robot_radius_m = 0.0;
  EXPECT_THROW(NearestFrontier{p}, InvalidParamsError);
  p = {};
  p.min_frontier_size_m = -1.0;
  try {
    p.validate();
    FAIL() << "no throw";
  } catch (const InvalidParamsError& e) {
    EXPECT_NE(std::string(e.what()).find("min_frontier_size_m"), std::string::npos);
  }
  p = {};
  p.blacklist_radius_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(p.validate(), InvalidParamsError);
  p = {};
  p.min_target_distance_m = -0.1;
  EXPECT_THROW(p.validate(), InvalidParamsError);
}

TEST(NearestFrontierTest, PathsKeepTheRobotDiskClearOnRandomMaps) {
  std::mt19937 rng(12345);
  int goals = 0, stuck = 0, done = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const OccupancyGrid g = test::randomExploredMap(rng);
    const CellIndex s = test::randomClearCell(rng, g, 0.155);
    if (s.x < 0) continue;
    NearestFrontier nf;
    const Plan p = nf.plan({g, at(g, s.x, s.y), 0.0});
    const auto groups = findFrontierGroups(g, 0.3);
    if (p.status == PlanStatus::Done) {
      ++done;
      EXPECT_TRUE(groups.empty());
      continue;
    }
    EXPECT_FALSE(groups.empty());
    if (p.status == PlanStatus::Stuck) {
      ++stuck;
      EXPECT_EQ(p.unreachable_frontiers.size(), groups.size());
      continue;
    }
    ++goals;
    ASSERT_GE(p.path.size(), 1u);
    EXPECT_EQ(p.path.front(), g.cellToWorld(s));
    EXPECT_EQ(p.path.back(), p.goal);
    EXPECT_TRUE(test::pathClear(g, p.path, 0.105)) << "trial " << trial;
    // The chosen frontier cell is within reach of the goal.
    ASSERT_TRUE(p.debug.chosen.has_value());
    EXPECT_LE(distance(p.debug.chosen->target, p.goal), 0.155 + 1.5 * 0.05 + 1e-9);
  }
  EXPECT_GT(goals, 100);  // the property is exercised
  (void)stuck;
  (void)done;
}

TEST(NearestFrontierTest, DeterministicAcrossInstances) {
  std::mt19937 rng(99);
  for (int trial = 0; trial < 20; ++trial) {
    const OccupancyGrid g = test::randomExploredMap(rng);
    const CellIndex s = test::randomClearCell(rng, g, 0.155);
    if (s.x < 0) continue;
    NearestFrontier a, b;
    for (int k = 0; k < 3; ++k) {
      const Plan pa = a.plan({g, at(g, s.x, s.y), static_cast<double>(k)});
      const Plan pb = b.plan({g, at(g, s.x, s.y), static_cast<double>(k)});
      ASSERT_EQ(pa.status, pb.status);
      EXPECT_EQ(pa.goal, pb.goal);
      EXPECT_EQ(pa.path, pb.path);
      EXPECT_EQ(pa.debug.frontiers, pb.debug.frontiers);
      if (pa.status != PlanStatus::Goal) break;
      a.reportFailure(pa.goal, "test");
      b.reportFailure(pb.goal, "test");
    }
  }
}

}  // namespace
}  // namespace gvdtg::baselines
