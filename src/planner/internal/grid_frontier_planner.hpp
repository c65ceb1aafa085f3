// SPDX-License-Identifier: BSD-3-Clause
// The nearest grid frontier as a Plan, with the blacklist of failed goals: the nearest-frontier
// baseline and the GVD-TG planner's grid fallback are both this.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "gvdtg/frontier/nearest_frontier_target.hpp"
#include "gvdtg/planner/blacklist.hpp"
#include "gvdtg/planner/exploration_planner.hpp"

namespace gvdtg::planner::internal {

class GridFrontierPlanner {
 public:
  /// `retry` says when a blacklisted goal is tried again; its radius is params.blacklist_radius_m.
  GridFrontierPlanner(const frontier::NearestTargetParams& params, BlacklistParams retry);

  /// frontier::nearestFrontierTarget() on `map` as a Plan: Goal (goal = the stand cell, the
  /// frontier cell in debug.chosen->target), Done when no group is left, Stuck when groups exist
  /// but no non-blacklisted cell of them is reachable.
  Plan plan(const OccupancyGrid& map, Point2 robot);
  /// The same search skipping only `skip` instead of the active blacklist entries.
  Plan plan(const OccupancyGrid& map, Point2 robot, const std::vector<Point2>& skip);
  /// Blacklists `goal` (and the frontier cell it was chosen for, when `goal` is the last plan's
  /// goal) at time `t` for `reason`.
  void reportFailure(Point2 goal, double t, const std::string& reason);
  /// Blacklist::attachBlock() for the entries reportFailure() made for `goal`.
  void attachBlock(Point2 goal, const std::vector<Point2>& cells);
  void onMapChange(const OccupancyGrid& map, const MapDelta& delta, double t) { blacklist_.onMapChange(map, delta, t); }
  std::vector<Point2> blacklist() const { return blacklist_.active(); }
  Blacklist& blacklistEntries() { return blacklist_; }
  const Blacklist& blacklistEntries() const { return blacklist_; }
  const frontier::NearestTargetParams& params() const { return params_; }

 private:
  frontier::NearestTargetParams params_;
  Blacklist blacklist_;
  std::optional<Point2> last_goal_;  ///< goal of the last Goal plan (where the robot stands)
  Point2 last_target_{};             ///< the frontier cell that plan was for
};

}  // namespace gvdtg::planner::internal
