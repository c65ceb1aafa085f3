// SPDX-License-Identifier: BSD-3-Clause
// The exploration boundary around every planner of the registry.
#include "gvdtg/planner/bounded_planner.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>

#include "gvdtg/common/error.hpp"
#include "gvdtg/registry/factory.hpp"
#include "planner/corridor_map.hpp"

namespace gvdtg::planner {
namespace {

using test::corridorWithUnknownEnds;
// The robot at x = 5 m is nearer the right end of the corridor.
const Pose2 kRobot{5.0, 1.5, 0.0};
const std::vector<Point2> kLeftPart{{-1, -1}, {4, -1}, {4, 4}, {-1, 4}};
const std::vector<Point2> kKnownPart{{1.6, -1}, {6.4, -1}, {6.4, 4}, {1.6, 4}};

class BoundaryForEveryPlanner : public testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<ExplorationPlanner> make() const { return makePlanner(GetParam(), PlannerConfig{}); }
};

TEST_P(BoundaryForEveryPlanner, TakesTheNearerEndWithoutABoundaryAndTheFartherOneInsideIt) {
  const OccupancyGrid map = corridorWithUnknownEnds();
  const Plan free_plan = make()->plan({map, kRobot, 0.0});
  ASSERT_EQ(free_plan.status, PlanStatus::Goal);
  EXPECT_GT(free_plan.goal.x, kRobot.x);
  BoundedPlanner bounded(make(), kLeftPart);
  const Plan plan = bounded.plan({map, kRobot, 0.0});
  ASSERT_EQ(plan.status, PlanStatus::Goal) << plan.reason;
  EXPECT_LT(plan.goal.x, 4.0);
}

TEST_P(BoundaryForEveryPlanner, IsDoneWhenTheOnlyUnknownLiesOutside) {
  const OccupancyGrid map = corridorWithUnknownEnds();
  BoundedPlanner bounded(make(), kKnownPart);
  EXPECT_EQ(bounded.plan({map, kRobot, 0.0}).status, PlanStatus::Done);
  // Without the polygon from the next call on, the ends are targets again, even when the driver
  // says that no cell changed (the wrapped planner last saw them masked).
  bounded.setPolygon({});
  EXPECT_EQ(bounded.plan({map, kRobot, 1.0, CellRect{}}).status, PlanStatus::Goal);
}

TEST_P(BoundaryForEveryPlanner, AChangedRectangleGivesThePlanOfTheWholeMap) {
  // The left end explored a little further (x 1.0-1.5 m), told as a changed rectangle to one
  // bounded planner and as nothing to another: the same plan.
  OccupancyGrid map = corridorWithUnknownEnds();
  BoundedPlanner hinted(make(), kLeftPart), whole(make(), kLeftPart);
  (void)hinted.plan({map, kRobot, 0.0});
  (void)whole.plan({map, kRobot, 0.0});
  for (int y = 2; y < 58; ++y) {
    for (int x = 20; x < 30; ++x) map(x, y) = CellState::Free;
  }
  const Plan a = hinted.plan({map, kRobot, 1.0, CellRect{20, 2, 30, 58}});
  const Plan b = whole.plan({map, kRobot, 1.0});
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.goal, b.goal);
  EXPECT_EQ(a.path, b.path);
}

INSTANTIATE_TEST_SUITE_P(Registry, BoundaryForEveryPlanner,
                         testing::Values("gvdtg", "nearest-frontier", "explore-lite"));

TEST(BoundedPlanner, ThePlannersOfAParamsFileWithABoundaryKeepInsideIt) {
  const auto file = std::filesystem::temp_directory_path() / ("gvdtg_boundary_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(file) << "boundary:\n  polygon: [[-1, -1], [4, -1], [4, 4], [-1, 4]]\n";
  PlannerConfig cfg;
  cfg.params_file = file.string();
  const OccupancyGrid map = corridorWithUnknownEnds();
  for (const char* name : {"gvdtg", "explore-lite"}) {
    const Plan plan = makePlanner(name, cfg)->plan({map, kRobot, 0.0});
    ASSERT_EQ(plan.status, PlanStatus::Goal) << name;
    EXPECT_LT(plan.goal.x, 4.0) << name;
  }
  std::filesystem::remove(file);
}

TEST(BoundedPlanner, RejectsANonPolygonAndNoPlanner) {
  EXPECT_THROW(BoundedPlanner(makePlanner("gvdtg", {}), {{0, 0}, {1, 1}}), InvalidParamsError);
  EXPECT_THROW(BoundedPlanner(nullptr, {}), InvalidParamsError);
  BoundedPlanner ok(makePlanner("gvdtg", {}), {});
  EXPECT_THROW(ok.setPolygon({{0, 0}, {1, 0}, {2, 0}}), InvalidParamsError);
  EXPECT_EQ(ok.name(), "gvdtg");
}

}  // namespace
}  // namespace gvdtg::planner
