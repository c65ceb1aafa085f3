// SPDX-License-Identifier: BSD-3-Clause
// ExplorationPlanner::reset() and reanchor() for every planner of the registry: a map that grows
// by whole cells keeps what the planner learned (a blacklisted target stays skipped); any other
// frame change, and reset(), give the plans of a newly made planner.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "gvdtg/planner/exploration_planner.hpp"
#include "gvdtg/registry/factory.hpp"
#include "planner/corridor_map.hpp"

namespace gvdtg {
namespace {

using test::corridorWithUnknownEnds;

// `map` grown by `pad` unknown cells on every side (a SLAM map growing): the origin moves by
// -pad cells, every known cell keeps its world position.
OccupancyGrid grown(const OccupancyGrid& map, int pad) {
  const double res = map.resolution();
  OccupancyGrid g(map.width() + 2 * pad, map.height() + 2 * pad, res, map.origin() - Point2{pad * res, pad * res});
  for (int y = 0; y < map.height(); ++y) {
    for (int x = 0; x < map.width(); ++x) g(x + pad, y + pad) = map(x, y);
  }
  return g;
}

const Pose2 kRobot{4.0, 1.5, 0.0};

// Whether two goals are at the same end of the corridor.
bool sameEnd(Point2 a, Point2 b) {
  return (a.x < kRobot.x) == (b.x < kRobot.x);
}

// Reports failures of the current goal until the planner picks the other end (at most 10 times).
Plan blacklistFirstGoal(ExplorationPlanner& p, const OccupancyGrid& map, Point2& first) {
  Plan plan = p.plan({map, kRobot, 0.0});
  first = plan.goal;
  for (int i = 0; i < 10 && plan.status == PlanStatus::Goal && sameEnd(plan.goal, first); ++i) {
    p.reportFailure(plan.goal, "test");
    plan = p.plan({map, kRobot, 1.0 + i});
  }
  return plan;
}

TEST(Reanchor, WholeCellShiftByHand) {
  const MapFrame a{{0.0, 0.0}, 0.05, 10, 10};
  const auto s = wholeCellShift(a, MapFrame{{0.1, -0.2}, 0.05, 30, 30});
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->x, 2);
  EXPECT_EQ(s->y, -4);
  EXPECT_FALSE(wholeCellShift(a, MapFrame{{0.025, 0.0}, 0.05, 10, 10}));  // half a cell
  EXPECT_FALSE(wholeCellShift(a, MapFrame{{0.0, 0.0}, 0.1, 10, 10}));     // another resolution
  EXPECT_FALSE(wholeCellShift(MapFrame{}, a));                            // no previous map
}

class EveryPlanner : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryPlanner, GrowingTheMapKeepsTheBlacklist) {
  const OccupancyGrid map = corridorWithUnknownEnds();
  auto p = makePlanner(GetParam(), {});
  Point2 first{};
  const Plan other = blacklistFirstGoal(*p, map, first);
  ASSERT_EQ(other.status, PlanStatus::Goal) << other.reason;
  ASSERT_FALSE(sameEnd(other.goal, first)) << "the failures never moved the goal";

  const OccupancyGrid big = grown(map, 20);
  const ReanchorResult r = p->reanchor(MapFrame::of(map), MapFrame::of(big));
  EXPECT_TRUE(r.kept) << r.reason;
  const Plan after = p->plan({big, kRobot, 20.0});
  ASSERT_EQ(after.status, PlanStatus::Goal) << after.reason;
  ASSERT_FALSE(other.debug.blacklisted.empty());
  EXPECT_EQ(after.debug.blacklisted, other.debug.blacklisted) << "the blacklist changed when the map grew";
  for (const Point2& b : after.debug.blacklisted) EXPECT_GT(distance(after.goal, b), 0.25) << "a blacklisted goal";
  EXPECT_EQ(big.get(big.worldToCell(after.goal).x, big.worldToCell(after.goal).y), CellState::Free);
}

TEST_P(EveryPlanner, AfterAGrowthThatMovesTheOriginTheGoalIsAFreeCellAtTheKeptTarget) {
  // The map grows by 20 cells on every side, so its origin moves by (-20, -20) cells, and the
  // cells beyond the corridor's ends are Unknown. The first plan on it aims at a Free cell of the
  // new map, the world point of the same cell 20 cells further in, at the end targeted before.
  const OccupancyGrid map = corridorWithUnknownEnds();
  const OccupancyGrid big = grown(map, 20);
  auto p = makePlanner(GetParam(), {});
  const Plan before = p->plan({map, kRobot, 0.0});
  ASSERT_EQ(before.status, PlanStatus::Goal) << before.reason;
  const ReanchorResult r = p->reanchor(MapFrame::of(map), MapFrame::of(big));
  ASSERT_TRUE(r.kept) << r.reason;
  const Plan after = p->plan({big, kRobot, 1.0});
  ASSERT_EQ(after.status, PlanStatus::Goal) << after.reason;
  const CellIndex c = big.worldToCell(after.goal);
  ASSERT_TRUE(big.inBounds(c)) << after.goal.x << ", " << after.goal.y;
  EXPECT_EQ(big(c.x, c.y), CellState::Free) << after.goal.x << ", " << after.goal.y;
  const CellIndex old_cell = map.worldToCell(after.goal);
  ASSERT_TRUE(map.inBounds(old_cell));
  EXPECT_EQ(map(old_cell.x, old_cell.y), CellState::Free);
  EXPECT_EQ(c.x, old_cell.x + 20);
  EXPECT_EQ(c.y, old_cell.y + 20);
  EXPECT_TRUE(sameEnd(after.goal, before.goal)) << "(" << before.goal.x << ", " << before.goal.y << ") before, ("
                                                << after.goal.x << ", " << after.goal.y << ") after";
}

TEST_P(EveryPlanner, ResetAndAFractionalShiftPlanAsANewPlanner) {
  const OccupancyGrid map = corridorWithUnknownEnds();
  OccupancyGrid shifted = map;
  shifted.setOrigin(map.origin() + Point2{0.5 * map.resolution(), 0.0});
  for (const bool by_reset : {true, false}) {
    auto p = makePlanner(GetParam(), {});
    Point2 first{};
    blacklistFirstGoal(*p, map, first);
    const OccupancyGrid& next = by_reset ? map : shifted;
    if (by_reset) {
      p->reset();
    } else {
      const ReanchorResult r = p->reanchor(MapFrame::of(map), MapFrame::of(shifted));
      EXPECT_FALSE(r.kept) << r.reason;
      EXPECT_NE(r.reason.find("reset"), std::string::npos) << r.reason;
    }
    auto fresh = makePlanner(GetParam(), {});
    const Plan a = p->plan({next, kRobot, 0.0});
    const Plan b = fresh->plan({next, kRobot, 0.0});
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.goal, b.goal) << (by_reset ? "reset" : "half-cell shift");
    EXPECT_EQ(a.path, b.path);
  }
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryPlanner, ::testing::ValuesIn(plannerNames()),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                           std::string n = p.param;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

}  // namespace
}  // namespace gvdtg
