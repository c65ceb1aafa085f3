// SPDX-License-Identifier: BSD-3-Clause
// The frontier exploration of m-explore's explore_lite (hrnr/m-explore), behind ExplorationPlanner.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include "gvdtg/planner/exploration_planner.hpp"

namespace gvdtg::baselines {

/// Defaults are those of explore_lite's shipped explore.launch. planner_frequency (0.33 Hz there)
/// is the driver's business: this planner answers whenever it is called.
struct ExploreLiteParams {
  double potential_scale = 3.0;       // >= 0
  double gain_scale = 1.0;            // >= 0
  double min_frontier_size_m = 0.75;  // >= 0; a group's size is cells x resolution
  double progress_timeout_s = 30.0;   // > 0; progress = the goal's frontier distance shrinks
  int blacklist_tolerance_cells = 5;  // >= 1, per axis
  /// true: explore_lite's own units, cost = potential_scale * d[m] * res - gain_scale * n_cells * res
  /// (the distance, already in metres, is multiplied by the resolution once more); false: both
  /// terms in metres, cost = potential_scale * d[m] - gain_scale * size[m].
  bool explore_lite_units = true;
  double robot_radius_m = 0.105;     ///< robot disk radius for path planning [m], > 0
  double clearance_margin_m = 0.05;  // >= 0

  /// @throw InvalidParamsError naming the field and its value.
  void validate() const;
  /// The params-file keys of this struct (io::loadParams, gvdtg print-params).
  template <typename V>
  void visit(V& v) {
    v.field("potential_scale", potential_scale, "weight of the distance term");
    v.field("gain_scale", gain_scale, "weight of the frontier size term");
    v.field("min_frontier_size_m", min_frontier_size_m, "smallest frontier group [m]");
    v.field("progress_timeout_s", progress_timeout_s, "no progress for this long: blacklist [s]");
    v.field("blacklist_tolerance_cells", blacklist_tolerance_cells, "blacklist tolerance [cells]");
    v.field("explore_lite_units", explore_lite_units, "explore_lite's own cost units");
    v.field("clearance_margin_m", clearance_margin_m, "extra inflation beyond the robot radius [m]");
  }
};

/// Frontier search by breadth-first search from the robot over 4-connected free cells; a frontier
/// is an 8-connected group of free cells next to unknown met by that search, kept when its
/// size_m >= min_frontier_size_m. Cost = potential_scale * (straight-line distance from the robot
/// to the group's nearest cell) - gain_scale * size (see explore_lite_units). The cheapest
/// non-blacklisted frontier wins; the goal is its centroid, or, when the centroid cell is not
/// reachable by the robot disk, the frontier's reachable cell nearest the centroid. A frontier
/// with no reachable cell is skipped this tick (explore_lite would send it to move_base, which
/// aborts, and blacklist it). Progress as in explore_lite: when the goal is unchanged and the
/// frontier's distance has not decreased for progress_timeout_s of PlanRequest::time_s, the goal
/// is blacklisted and the next frontier taken.
class ExploreLite final : public ExplorationPlanner {
 public:
  /// @throw InvalidParamsError if params are invalid.
  explicit ExploreLite(const ExploreLiteParams& params = {});

  Plan plan(const PlanRequest& request) override;
  std::string_view name() const override { return "explore-lite"; }
  /// Blacklists `goal`, and the centroid of its frontier when `goal` is the last plan's goal
  /// (explore_lite blacklists the centroid when move_base aborts).
  void reportFailure(Point2 goal, const std::string& reason) override;
  void reset() override;

  const ExploreLiteParams& params() const { return params_; }
  const std::vector<Point2>& blacklist() const { return blacklist_; }

 private:
  bool blacklisted(Point2 goal, double resolution) const;

  ExploreLiteParams params_;
  std::vector<Point2> blacklist_;
  std::optional<Point2> prev_goal_;
  double prev_distance_m_ = 0.0;
  double last_progress_s_ = 0.0;
  std::optional<Point2> last_goal_;  ///< goal of the last Goal plan (where the robot stands)
  Point2 last_centroid_{};           ///< its frontier's centroid
};

}  // namespace gvdtg::baselines
