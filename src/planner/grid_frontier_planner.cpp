// SPDX-License-Identifier: BSD-3-Clause
#include "planner/internal/grid_frontier_planner.hpp"

#include <string>

namespace gvdtg::planner::internal {

namespace {
BlacklistParams withRadius(BlacklistParams b, double radius_m) {
  b.radius_m = radius_m;
  return b;
}
}  // namespace

GridFrontierPlanner::GridFrontierPlanner(const frontier::NearestTargetParams& params, BlacklistParams retry)
    : params_(params), blacklist_(withRadius(retry, params.blacklist_radius_m)) {}

void GridFrontierPlanner::reportFailure(Point2 goal, double t, const std::string& reason) {
  blacklist_.add(goal, t, reason);
  // The goal is where the robot stands; the frontier cell it was sent to see is blacklisted too.
  if (last_goal_ && *last_goal_ == goal) blacklist_.add(last_target_, t, reason);
}

void GridFrontierPlanner::attachBlock(Point2 goal, const std::vector<Point2>& cells) {
  blacklist_.attachBlock(goal, cells);
  if (last_goal_ && *last_goal_ == goal) blacklist_.attachBlock(last_target_, cells);
}

Plan GridFrontierPlanner::plan(const OccupancyGrid& map, Point2 robot) {
  return plan(map, robot, blacklist_.active());
}

Plan GridFrontierPlanner::plan(const OccupancyGrid& map, Point2 robot, const std::vector<Point2>& skip) {
  Plan plan;
  plan.debug.blacklisted = skip;
  const frontier::NearestTarget t = frontier::nearestFrontierTarget(map, robot, params_, skip);
  for (const auto& g : t.groups)
    for (const auto& c : g.cells) plan.debug.frontiers.push_back(map.cellToWorld(c));
  if (t.groups.empty()) {
    plan.status = PlanStatus::Done;
    plan.reason = "no frontier left";
    return plan;
  }
  if (!t.found) {
    plan.status = PlanStatus::Stuck;
    plan.reason = t.robot_in_bounds ? std::to_string(t.groups.size()) + " frontier group(s), none reachable"
                                    : "robot outside the map";
    for (const auto& g : t.groups) plan.unreachable_frontiers.push_back(g.centroid);
    return plan;
  }
  plan.status = PlanStatus::Goal;
  plan.goal = map.cellToWorld(t.stand);
  plan.path = t.path;
  DebugCandidate chosen;
  chosen.target = map.cellToWorld(t.frontier);
  const double path_m = t.distance_cells * map.resolution();
  chosen.terms.push_back({"path", path_m, "m"});
  chosen.total = path_m;
  plan.debug.chosen = chosen;
  last_goal_ = plan.goal;
  last_target_ = chosen.target;
  plan.reason = "nearest frontier at " + std::to_string(path_m) + " m";
  return plan;
}

}  // namespace gvdtg::planner::internal
