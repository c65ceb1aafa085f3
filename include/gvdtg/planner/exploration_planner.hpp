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
  /// Whether to fill the debug layers that grow with the map (DebugLayers::circles, polylines):
  /// copying them costs O(map) per call, so a driver that draws or records nothing asks for none.
  /// Their sizes are in DebugLayers::counts either way.
  bool debug_layers = true;
};

/// A circle in world coordinates, for debug layers.
struct DebugCircle {
  double x = 0.0, y = 0.0, r = 0.0;
  int id = -1;
  friend bool operator==(const DebugCircle&, const DebugCircle&) = default;
};

/// One term of a candidate's cost, named as the planner's documentation names it.
struct CostTerm {
  std::string name;  ///< e.g. "D_t", "theta_t"
  double value = 0.0;
  std::string unit;  ///< e.g. "m", "rad"; empty for a count or a ratio
  friend bool operator==(const CostTerm&, const CostTerm&) = default;
};

/// A target a planner weighed, with the terms of its cost; every planner fills what it has, so a
/// reader shows the terms it finds instead of knowing each planner's cost model.
struct DebugCandidate {
  Point2 target;
  double total = 0.0;  ///< the cost the planner ranks by (lower is better)
  std::vector<CostTerm> terms;
  int id = -1;       ///< the planner's own id of the candidate (e.g. a GVD node), -1 when none
  std::string note;  ///< why it was not taken, when it was not and the planner says
  /// The value of the term `name`, or nullopt when the candidate has no such term.
  std::optional<double> term(std::string_view name) const {
    for (const CostTerm& t : terms) {
      if (t.name == name) return t.value;
    }
    return std::nullopt;
  }
  friend bool operator==(const DebugCandidate&, const DebugCandidate&) = default;
};

/// A named debug layer (e.g. "gvd_nodes" of circles, "edges" of polylines).
template <typename T>
struct NamedLayer {
  std::string name;
  std::vector<T> items;
};

/// What a planner can show of its reasoning (figures, replay viewer, RViz markers). The layers
/// are named by the planner; readers look them up by name and draw those they know.
struct DebugLayers {
  std::vector<NamedLayer<DebugCircle>> circles;            ///< e.g. "gvd_nodes", "topo_nodes"
  std::vector<NamedLayer<std::vector<Point2>>> polylines;  ///< e.g. "edges"
  std::vector<Point2> frontiers;
  std::vector<Point2> blacklisted;
  /// Why each `blacklisted` point is (same order; e.g. "blacklisted at 310 s: no progress (2
  /// failures), retried 1x"); empty for a planner that keeps no reasons.
  std::vector<std::string> blacklisted_why;
  std::optional<DebugCandidate> chosen;
  std::vector<DebugCandidate> runners_up;  ///< next-best candidates, cheapest first, each with its note
  /// Targets the planner dropped before ranking them, each with the reason in its note (e.g. no
  /// place to stand, no route, already visited); terms and total are empty.
  std::vector<DebugCandidate> dropped;
  /// Wall-clock time of each stage of this plan() call [ms], in pipeline order (name, ms); empty
  /// for planners that do not time their stages.
  std::vector<std::pair<std::string, double>> stage_ms;
  /// Sizes of the layers that grow with the map, by layer name, set also when
  /// PlanRequest::debug_layers left the layers empty.
  std::vector<std::pair<std::string, std::size_t>> counts;

  /// The circle layer `name`, or nullptr when the planner has none of that name.
  const std::vector<DebugCircle>* circleLayer(std::string_view name) const { return find(circles, name); }
  std::vector<DebugCircle>& circleLayer(std::string_view name) { return get(circles, name); }
  const std::vector<std::vector<Point2>>* polylineLayer(std::string_view name) const { return find(polylines, name); }
  std::vector<std::vector<Point2>>& polylineLayer(std::string_view name) { return get(polylines, name); }
  /// The count `name`, 0 when there is none.
  std::size_t count(std::string_view name) const {
    for (const auto& [n, c] : counts) {
      if (n == name) return c;
    }
    return 0;
  }

 private:
  template <typename T>
  static const std::vector<T>* find(const std::vector<NamedLayer<T>>& layers, std::string_view name) {
    for (const NamedLayer<T>& l : layers) {
      if (l.name == name) return &l.items;
    }
    return nullptr;
  }
  template <typename T>
  static std::vector<T>& get(std::vector<NamedLayer<T>>& layers, std::string_view name) {
    for (NamedLayer<T>& l : layers) {
      if (l.name == name) return l.items;
    }
    return layers.emplace_back(NamedLayer<T>{std::string(name), {}}).items;
  }
};

/// A frontier group left when a planner ends, and why it was not taken.
struct FrontierLeft {
  Point2 at;            ///< the group's cell nearest its centroid [m]
  double size_m = 0.0;  ///< cells × resolution [m]
  std::string why;      ///< e.g. "below size", "blacklisted at 310 s: no progress", "unreachable: ..."
  friend bool operator==(const FrontierLeft&, const FrontierLeft&) = default;
};

struct Plan {
  PlanStatus status = PlanStatus::Done;
  Point2 goal{};
  std::vector<Point2> path;                   ///< from (near) the robot to the goal, world coordinates
  std::string reason;                         ///< human-readable why (for Stuck/Done, and for logs)
  std::vector<Point2> unreachable_frontiers;  ///< filled when Stuck
  /// Filled by planners that say so when Stuck or Done: every frontier group left on the map.
  std::vector<FrontierLeft> frontiers_left;
  DebugLayers debug;
};

/// Where a map lies in the world: what changes when a SLAM map grows or shifts.
struct MapFrame {
  Point2 origin{};  ///< world position of cell (0, 0)'s lower-left corner [m]
  double resolution = 0.0;
  int width = 0;
  int height = 0;
  static MapFrame of(const OccupancyGrid& map) { return {map.origin(), map.resolution(), map.width(), map.height()}; }
  friend bool operator==(const MapFrame&, const MapFrame&) = default;
};

/// The offset of `to`'s cell grid in `from`'s [cells] (cell (x, y) of `to` is cell (x + dx, y + dy)
/// of `from`), when both have the same resolution and their origins differ by whole cells (to
/// 1e-3 cell); nullopt otherwise. Sizes may differ.
std::optional<CellIndex> wholeCellShift(const MapFrame& from, const MapFrame& to);

/// "WxH @ res m, origin (x, y) -> WxH @ res m, origin (x, y)", for logs.
std::string describeFrameChange(const MapFrame& from, const MapFrame& to);

/// What ExplorationPlanner::reanchor() did.
struct ReanchorResult {
  bool kept = false;   ///< false: the planner reset itself (see reason)
  std::string reason;  ///< one line for the driver's log
};

class ExplorationPlanner {
 public:
  virtual ~ExplorationPlanner() = default;
  /// Called every replanning tick.
  virtual Plan plan(const PlanRequest& request) = 0;
  virtual std::string_view name() const = 0;
  /// Told by the driver that the current goal could not be reached, and why in a few words (e.g.
  /// "path blocked", "no progress", a navigation stack's abort text); planners that blacklist
  /// keep the reason with the entry.
  virtual void reportFailure(Point2 /*goal*/, const std::string& /*reason*/) {}
  /// Forgets everything learned since construction (blacklist, current target, graph): the next
  /// plan() behaves as a newly made planner's with the same params and seed.
  virtual void reset() = 0;
  /// Told by the driver that the next map's frame differs from the previous one's (a SLAM map
  /// grew, or its origin moved). When the new frame is the old one shifted by whole cells
  /// (wholeCellShift()), what the planner learned in world coordinates is kept (blacklist,
  /// failures, current target); otherwise (another resolution, a shift by part of a cell) it
  /// resets. This default suits planners whose whole state is in world coordinates; a planner
  /// that keeps cell-indexed state overrides it. Use it instead of re-creating the planner.
  virtual ReanchorResult reanchor(const MapFrame& from, const MapFrame& to);
};

}  // namespace gvdtg
