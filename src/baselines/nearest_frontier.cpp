// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/baselines/nearest_frontier.hpp"

#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "baselines/internal/robot_reach.hpp"
#include "gvdtg/frontier/grid_frontiers.hpp"
#include "gvdtg/common/error.hpp"

namespace gvdtg::baselines {
using frontier::FrontierGroup;
using frontier::findFrontierGroups;
using frontier::growFrontierGroup;
using frontier::isFrontierCell;
namespace {

void checkNonNegative(const char* field, double v, bool strictly_positive = false) {
  if (!std::isfinite(v) || v < 0.0 || (strictly_positive && v == 0.0)) {
    throw InvalidParamsError(std::string("NearestFrontierParams: ") + field + " = " + std::to_string(v) +
                             (strictly_positive ? "; must be finite and > 0" : "; must be finite and >= 0"));
  }
}

}  // namespace

void NearestFrontierParams::validate() const {
  checkNonNegative("robot_radius_m", robot_radius_m, true);
  checkNonNegative("clearance_margin_m", clearance_margin_m);
  checkNonNegative("min_frontier_size_m", min_frontier_size_m);
  checkNonNegative("blacklist_radius_m", blacklist_radius_m);
  checkNonNegative("min_target_distance_m", min_target_distance_m);
}

NearestFrontier::NearestFrontier(const NearestFrontierParams& params) : params_(params) { params_.validate(); }

void NearestFrontier::reportFailure(Point2 goal) {
  blacklist_.push_back(goal);
  // The goal is where the robot stands; the frontier cell it was sent to see is blacklisted too.
  if (last_goal_ && *last_goal_ == goal) blacklist_.push_back(last_target_);
}

bool NearestFrontier::blacklisted(Point2 p) const {
  for (const Point2& b : blacklist_)
    if (distance(p, b) <= params_.blacklist_radius_m) return true;
  return false;
}

Plan NearestFrontier::plan(const PlanRequest& request) {
  const OccupancyGrid& map = request.map;
  Plan plan;
  plan.debug.blacklisted = blacklist_;
  const std::vector<FrontierGroup> groups = findFrontierGroups(map, params_.min_frontier_size_m);
  for (const auto& g : groups)
    for (const auto& c : g.cells) plan.debug.frontiers.push_back(map.cellToWorld(c));
  if (groups.empty()) {
    plan.status = PlanStatus::Done;
    plan.reason = "no frontier left";
    return plan;
  }
  const internal::RobotReach reach(map, request.robot.position(),
                                   params_.robot_radius_m + params_.clearance_margin_m);
  // The nearest reachable, non-blacklisted frontier cell (by path length to where the robot
  // stands to see it); ties go to the first found (row-major group order, then BFS order in the
  // group), so the choice is deterministic.
  // Cells near the robot (or approached from near it) only when nothing else is left.
  std::optional<internal::Approach> best;
  CellIndex target{};
  const Point2 robot = request.robot.position();
  for (const bool allow_near : {false, true}) {
    if (best) break;
    for (const auto& g : groups)
      for (const auto& c : g.cells) {
        if (!allow_near && distance(map.cellToWorld(c), robot) < params_.min_target_distance_m) continue;
        const auto a = reach.approach(c);
        if (!a || (best && a->distance_cells >= best->distance_cells) || blacklisted(map.cellToWorld(c))) continue;
        if (!allow_near && distance(map.cellToWorld(a->stand), robot) < params_.min_target_distance_m) continue;
        best = a;
        target = c;
      }
  }
  if (!best) {
    plan.status = PlanStatus::Stuck;
    plan.reason = reach.robotInBounds() ? std::to_string(groups.size()) + " frontier group(s), none reachable"
                                        : "robot outside the map";
    for (const auto& g : groups) plan.unreachable_frontiers.push_back(g.centroid);
    return plan;
  }
  plan.status = PlanStatus::Goal;
  plan.goal = map.cellToWorld(best->stand);
  plan.path = reach.worldPath(best->stand);
  TargetCost chosen;
  chosen.target = map.cellToWorld(target);
  chosen.t = best->distance_cells * map.resolution();
  chosen.total = chosen.t;
  plan.debug.chosen = chosen;
  last_goal_ = plan.goal;
  last_target_ = chosen.target;
  plan.reason = "nearest frontier at " + std::to_string(chosen.t) + " m";
  return plan;
}

}  // namespace gvdtg::baselines
