// SPDX-License-Identifier: BSD-3-Clause
// The core motion model against the simulator's controller: on S1-S4, the paths gvdtg plans
// during an exploration are driven to their end by the path follower on the map of that moment,
// and pathTime() must predict the total driven time within 10 % on every map.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "gvdtg/common/motion_model.hpp"
#include "gvdtg/io/map_io.hpp"
#include "gvdtg/registry/factory.hpp"
#include "gvdtg/sim/episode.hpp"
#include "gvdtg/sim/path_follower.hpp"
#include "gvdtg/sim/world.hpp"

namespace gvdtg {
namespace {

struct Segment {
  Pose2 pose;
  OccupancyGrid map;
  std::vector<Point2> path;
};

// Every 5th planned path of at least 1 m from the first 300 s of a gvdtg exploration of `map_name`.
std::vector<Segment> plannedSegments(const std::string& map_name) {
  const io::LoadedMap m = io::loadMap(std::string(GVDTG_SOURCE_DIR) + "/maps/" + map_name + ".yaml");
  PlannerConfig cfg;
  cfg.seed = 1;
  auto planner = makePlanner("gvdtg", cfg);
  sim::SimParams sp;
  sp.episode.time_limit_s = 300.0;
  std::vector<Segment> out;
  int cycle = 0;
  const sim::PlanObserver observer = [&](const sim::PlanCycle& c) {
    if (cycle++ % 5 != 0 || c.plan.path.size() < 2) return;
    double len = 0.0;
    for (std::size_t i = 1; i < c.plan.path.size(); ++i) len += distance(c.plan.path[i - 1], c.plan.path[i]);
    if (len >= 1.0) out.push_back({c.pose, c.map, c.plan.path});
  };
  sim::runEpisode(m.grid, *m.meta.start, *planner, sp, {map_name, "gvdtg"}, {}, observer);
  return out;
}

class MotionModelDrivenTest : public ::testing::TestWithParam<std::string> {};

TEST_P(MotionModelDrivenTest, PredictsTheDrivenTimeWithinTenPercent) {
  const std::vector<Segment> segments = plannedSegments(GetParam());
  ASSERT_GE(segments.size(), 20u);
  const sim::RobotParams robot;
  const sim::FollowerParams follower;
  const MotionLimits limits{
      robot.v_max_mps, robot.omega_max_radps,
      std::clamp(robot.v_max_mps * follower.lookahead_time_s, follower.min_lookahead_m, follower.max_lookahead_m),
      follower.turn_arc_radius_m};
  double driven = 0.0, predicted = 0.0;
  int reached = 0;
  for (const Segment& s : segments) {
    sim::PathFollower f(robot, follower);
    f.setMap(&s.map);
    f.setPath(s.path);
    Pose2 pose = s.pose;
    double t = 0.0;
    for (; t < 300.0 && !f.reached(); t += 0.1) {
      const sim::Twist c = f.command(pose, 0.1);
      pose = sim::integrateUnicycle(pose, c.v, c.omega, 0.1);
    }
    if (!f.reached()) continue;  // a path the map of that moment does not let the robot finish
    ++reached;
    driven += t;
    predicted += pathTime(s.path, s.pose.yaw, limits).total_s();
  }
  ASSERT_GE(reached, 20);
  std::printf("%s: %d segments, driven %.1f s, predicted %.1f s, ratio %.3f\n", GetParam().c_str(), reached, driven,
              predicted, predicted / driven);
  EXPECT_NEAR(predicted / driven, 1.0, 0.10);
}

INSTANTIATE_TEST_SUITE_P(S1toS4, MotionModelDrivenTest, ::testing::Values("S1", "S2", "S3", "S4"));

}  // namespace
}  // namespace gvdtg
