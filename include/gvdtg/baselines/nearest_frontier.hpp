// SPDX-License-Identifier: BSD-3-Clause
// Nearest-frontier exploration (Yamauchi 1997): go to the frontier cell with the shortest path.
#pragma once

#include <memory>
#include <string_view>
#include <vector>

#include "gvdtg/planner/exploration_planner.hpp"

namespace gvdtg::planner::internal {
class GridFrontierPlanner;
}  // namespace gvdtg::planner::internal

namespace gvdtg::baselines {

struct NearestFrontierParams {
  double robot_radius_m = 0.105;  ///< robot disk radius [m], > 0
  /// >= 0; at least half a cell diagonal keeps the whole disk clear between cell centres.
  double clearance_margin_m = 0.05;
  double min_frontier_size_m = 0.3;    // >= 0; a group's size is cells x resolution
  double blacklist_radius_m = 0.3;     // >= 0
  double min_target_distance_m = 0.0;  // >= 0; 0 = off

  /// @throw InvalidParamsError naming the field and its value.
  void validate() const;
  /// The params-file keys of this struct (io::loadParams, gvdtg print-params).
  template <typename V>
  void visit(V& v) {
    v.field("clearance_margin_m", clearance_margin_m, "extra inflation beyond the robot radius [m]");
    v.field("min_frontier_size_m", min_frontier_size_m, "smallest frontier group [m]");
    v.field("blacklist_radius_m", blacklist_radius_m, "blacklist radius around failed goals [m]");
    v.field("min_target_distance_m", min_target_distance_m,
            "frontier cells nearer the robot only when no other is left [m]");
  }
};

/// Frontier cells = known-free cells 8-adjacent to unknown, 8-connected groups, small groups
/// dropped; goal = the reachable frontier cell nearest by grid path distance on the explored map
/// inflated by robot_radius_m + clearance_margin_m (unknown blocks); a frontier cell, always
/// inside that inflation, counts as reached from a reached cell within the inflation radius + 1.5
/// cells that sees it. Plan::goal is that standing cell (the path's last point), the frontier cell
/// is in debug.chosen->target; path = the grid path shortcut by line of sight. Done when no group is left; Stuck when
/// groups exist but no non-blacklisted cell of them is reachable. Frontier cells within min_target_distance_m (straight
/// line) of the robot, or whose standing cell is, are chosen only when no other is reachable: the robot already stands
/// there without having revealed them (the lidar's dead zone below its minimum range, its blind sector behind), so
/// driving "to" them changes nothing until the no-progress watch gives up (10 s lost at every start).
class NearestFrontier final : public ExplorationPlanner {
 public:
  /// @throw InvalidParamsError if params are invalid.
  explicit NearestFrontier(const NearestFrontierParams& params = {});
  ~NearestFrontier() override;
  NearestFrontier(NearestFrontier&&) noexcept;
  NearestFrontier& operator=(NearestFrontier&&) noexcept;

  Plan plan(const PlanRequest& request) override;
  std::string_view name() const override { return "nearest-frontier"; }
  /// Blacklists the frontier cells within blacklist_radius_m of `goal` (and of the frontier cell
  /// it was chosen for, when `goal` is the last plan's goal) for the rest of the run.
  void reportFailure(Point2 goal, const std::string& reason) override;
  void reset() override;

  const NearestFrontierParams& params() const { return params_; }
  std::vector<Point2> blacklist() const;

 private:
  NearestFrontierParams params_;
  std::unique_ptr<planner::internal::GridFrontierPlanner>
      search_;  ///< frontier::nearestFrontierTarget() with its blacklist
};

}  // namespace gvdtg::baselines
