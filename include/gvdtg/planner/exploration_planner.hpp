// SPDX-License-Identifier: BSD-3-Clause
// The interface between every exploration planner and its driver (simulator, ROS node).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gvdtg/grid/occupancy_grid.hpp"

namespace gvdtg {

enum class PlanStatus {
  Goal,   ///< a goal and a path to it
  Done,   ///< no frontier left: exploration complete
  Stuck,  ///< frontiers exist but none is reachable
};

const char* toString(PlanStatus s);

/// What a planner sees each tick: the explored map (never the ground truth) and the pose.
struct PlanRequest {
  const OccupancyGrid& map;
  Pose2 robot;
  double time_s = 0.0;
  /// Optional promise of the driver: every cell of `map` whose state changed since the map of the
  /// previous plan() call on this planner lies inside this rectangle (e.g. the mapper's changed
  /// box). Lets incremental planners diff only that rectangle instead of the whole map. nullopt:
  /// unknown, the planner compares the whole map. A wrong hint makes the planner miss changes.
  std::optional<CellRect> changed = std::nullopt;
  /// Whether to fill the debug layers that grow with the map (DebugLayers::gvd_nodes, topo_nodes,
  /// edges): copying them costs O(map) per call, so a driver that draws or records nothing asks
  /// for none. Their sizes are in DebugLayers::gvd_node_count / topo_node_count either way.
  bool debug_layers = true;
};

/// A circle in world coordinates, for debug layers.
struct DebugCircle {
  double x = 0.0, y = 0.0, r = 0.0;
  int id = -1;
  friend bool operator==(const DebugCircle&, const DebugCircle&) = default;
};

/// The cost terms of a candidate target (paper eq. viewpoint_selection).
struct TargetCost {
  Point2 target;
  bool direct = false;      ///< straight collision-free line from the robot
  double d_t = 0.0;         ///< Euclidean distance when direct [m]
  double t = 0.0;           ///< topological path length (incl. D_e) otherwise [m]
  int n = 0;                ///< topological nodes on the path
  double d_e = 0.0;         ///< end node → target [m]
  double theta_t = 0.0;     ///< heading change [rad], in [0, pi]
  double unknown_m2 = 0.0;  ///< unknown area inside the frontier's GVD disk [m²]
  double tour_m = 0.0;      ///< extension: onward tour from this target through the other candidates [m], 0 when off
  double total = 0.0;       ///< C (+ tour_weight · tour_m when the tour ordering is on)
  int node_id = -1;         ///< GVD node of the frontier
  friend bool operator==(const TargetCost&, const TargetCost&) = default;
};

/// What a planner can show of its reasoning (figures, replay viewer, RViz markers).
struct DebugLayers {
  std::vector<DebugCircle> gvd_nodes;
  std::vector<DebugCircle> topo_nodes;
  std::vector<std::vector<Point2>> edges;  ///< polylines
  std::vector<Point2> frontiers;
  std::vector<Point2> blacklisted;
  std::optional<TargetCost> chosen;
  std::vector<TargetCost> runners_up;  ///< next-best candidates, cheapest first
  /// Wall-clock time of each stage of this plan() call [ms], in pipeline order (name, ms); empty
  /// for planners that do not time their stages.
  std::vector<std::pair<std::string, double>> stage_ms;
  /// Sizes of gvd_nodes and topo_nodes, set also when PlanRequest::debug_layers left them empty
  /// (0 for planners without these layers).
  std::size_t gvd_node_count = 0;
  std::size_t topo_node_count = 0;
};

struct Plan {
  PlanStatus status = PlanStatus::Done;
  Point2 goal{};
  std::vector<Point2> path;                   ///< from (near) the robot to the goal, world coordinates
  std::string reason;                         ///< human-readable why (for Stuck/Done, and for logs)
  std::vector<Point2> unreachable_frontiers;  ///< filled when Stuck
  DebugLayers debug;
};

class ExplorationPlanner {
 public:
  virtual ~ExplorationPlanner() = default;
  /// Called every replanning tick.
  virtual Plan plan(const PlanRequest& request) = 0;
  virtual std::string_view name() const = 0;
  /// Told by the driver that the current goal could not be reached (path blocked, no progress).
  virtual void reportFailure(Point2 /*goal*/) {}
};

}  // namespace gvdtg
