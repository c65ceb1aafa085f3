// SPDX-License-Identifier: BSD-3-Clause
// Nothing grows without bound across 10 000 planning cycles of a static map — GVD nodes,
// topological centres, graph edges, the connectivity cache, the planner's own bookkeeping and
// the process memory.
#include <gtest/gtest.h>

#include <string>

#include "gvdtg/planner/gvdtg_planner.hpp"
#include "reliability/adversarial_grids.hpp"

namespace gvdtg::test {
namespace {

struct Sizes {
  std::size_t nodes = 0, centres = 0, edges = 0, cache = 0, visited = 0, rss = 0;
};

Sizes sizesOf(const planner::GvdtgPlanner& pl) {
  return {pl.sampler().size(),     pl.clusters().topoNodes(false).size(), pl.graph().edgeCount(),
          pl.oracle().cacheSize(), pl.visitedFrontiers().size(),          residentBytes()};
}

// A walled 60 x 40 room (3 m x 2 m), a pillar, the right third unknown: frontiers stay forever.
OccupancyGrid staticRoom() {
  OccupancyGrid g = walledGrid(60, 40);
  fillRect(g, 20, 15, 26, 25, CellState::Occupied);
  fillRect(g, 40, 1, 59, 39, CellState::Unknown);
  return g;
}

// Runs `cycles` cycles on the same map; the robot either stays or jumps to every goal.
void runStatic(bool follow_goals, int cycles) {
  const OccupancyGrid map = staticRoom();
  planner::GvdtgPlanner pl({}, 7);
  Pose2 robot{0.5, 1.0, 0.0};
  Sizes warm{};
  const int warmup = 200;
  std::size_t max_nodes = 0, max_edges = 0, max_visited = 0;
  for (int k = 0; k < cycles; ++k) {
    const Plan p = pl.plan(PlanRequest{map, robot, 0.1 * k});
    ASSERT_NE(p.status, PlanStatus::Done) << "cycle " << k << ": the unknown third is never explored";
    if (follow_goals && p.status == PlanStatus::Goal) robot = Pose2{p.goal.x, p.goal.y, robot.yaw};
    const Sizes s = sizesOf(pl);
    if (k == warmup) warm = s;
    if (k >= warmup) {
      max_nodes = std::max(max_nodes, s.nodes);
      max_edges = std::max(max_edges, s.edges);
      max_visited = std::max(max_visited, s.visited);
    }
  }
  const Sizes end = sizesOf(pl);
  SCOPED_TRACE("after warm-up: " + std::to_string(warm.nodes) + " nodes, " + std::to_string(warm.edges) + " edges, " +
               std::to_string(warm.cache) + " cached pairs, " + std::to_string(warm.visited) + " visited, rss " +
               std::to_string(warm.rss >> 10) + " KiB; end: " + std::to_string(end.nodes) + " nodes, " +
               std::to_string(end.edges) + " edges, " + std::to_string(end.cache) + " cached pairs, " +
               std::to_string(end.visited) + " visited, rss " + std::to_string(end.rss >> 10) + " KiB");
  // A static map: the perception stages see no change after the first cycle.
  EXPECT_EQ(end.nodes, warm.nodes);
  EXPECT_EQ(max_nodes, warm.nodes);
  EXPECT_EQ(end.centres, warm.centres);
  EXPECT_EQ(max_edges, warm.edges);
  // The cache holds pairs of a fixed map: bounded by its capacity, and by what the warm-up asked
  // plus one cycle's worth of new pairs.
  EXPECT_LE(end.cache, pl.params().connectivity.cache_capacity);
  EXPECT_LE(end.cache, 2 * warm.cache + 1000);
  // Visited frontiers are distinct points (one per reached frontier node), not one per cycle.
  EXPECT_LE(max_visited, warm.nodes);
  // Memory: 10 000 cycles may not add more than 8 MiB beyond the warm-up.
  if (!kSanitized && warm.rss > 0) {
    EXPECT_LT(end.rss, warm.rss + (8u << 20));
  }
}

TEST(BoundedGrowth, TenThousandCyclesRobotStill) {
  runStatic(false, scaledCount(10000));
}

TEST(BoundedGrowth, TenThousandCyclesRobotFollowsGoals) {
  runStatic(true, scaledCount(10000));
}

}  // namespace
}  // namespace gvdtg::test
