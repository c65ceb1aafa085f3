// SPDX-License-Identifier: BSD-3-Clause
// The nearest grid frontier as a Plan, with the blacklist of failed goals: the nearest-frontier
// baseline and the GVD-TG planner's grid fallback are both this.
#pragma once

#include <optional>
#include <vector>

#include "gvdtg/frontier/nearest_frontier_target.hpp"
#include "gvdtg/planner/exploration_planner.hpp"

namespace gvdtg::planner::internal {

class GridFrontierPlanner {
 public:
  explicit GridFrontierPlanner(const frontier::NearestTargetParams& params) : params_(params) {}

  /// frontier::nearestFrontierTarget() on `map` as a Plan: Goal (goal = the stand cell, the
  /// frontier cell in debug.chosen->target), Done when no group is left, Stuck when groups exist
  /// but no non-blacklisted cell of them is reachable.
  Plan plan(const OccupancyGrid& map, Point2 robot);
  /// Blacklists `goal` (and the frontier cell it was chosen for, when `goal` is the last plan's
  /// goal) for the rest of the run.
  void reportFailure(Point2 goal);
  const std::vector<Point2>& blacklist() const { return blacklist_; }

 private:
  frontier::NearestTargetParams params_;
  std::vector<Point2> blacklist_;
  std::optional<Point2> last_goal_;  ///< goal of the last Goal plan (where the robot stands)
  Point2 last_target_{};             ///< the frontier cell that plan was for
};

}  // namespace gvdtg::planner::internal
