// SPDX-License-Identifier: BSD-3-Clause
// The state of a GvdtgPlanner: the perception stages of the planning cycle (docs/planner.md),
// the components the target choice asks, and what it keeps between cycles.
#pragma once

#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "gvdtg/frontier/grid_frontiers.hpp"
#include "gvdtg/frontier/morphological_detector.hpp"
#include "gvdtg/gvd/denoiser.hpp"
#include "gvdtg/gvd/hierarchical_sampler.hpp"
#include "gvdtg/planner/gvdtg_planner.hpp"
#include "gvdtg/planner/viewpoint_selector.hpp"
#include "gvdtg/topology/connectivity_oracle.hpp"
#include "gvdtg/topology/distance_cache.hpp"
#include "gvdtg/topology/mean_shift.hpp"
#include "gvdtg/topology/topo_graph.hpp"
#include "planner/internal/cycle_delta.hpp"
#include "planner/internal/frontier_neighbours.hpp"
#include "planner/internal/grid_frontier_planner.hpp"
#include "planner/internal/ray_visibility.hpp"
#include "planner/internal/stand_points.hpp"

namespace gvdtg::planner::internal {

class PlannerCore {
 public:
  explicit PlannerCore(const GvdtgParams& params);

  /// GvdtgPlanner::updateStages(): denoise, GVD, connectivity, clustering, graph, frontiers.
  void updateStages(const OccupancyGrid& map, const Pose2& robot, std::optional<CellRect> changed);

  const OccupancyGrid& workingMap() const { return params.explorer.denoise ? denoiser.map() : maps.raw(); }
  /// The map frontier tests read: the raw explored map when `frontiers_on_raw`, else workingMap().
  const OccupancyGrid& frontierMap() const { return params.explorer.frontiers_on_raw ? maps.raw() : workingMap(); }
  /// The GVD nodes whose frontier-test crop can hold a cell of `box` (GvdtgPlanner::nodesReaching()).
  std::vector<const GvdNode*> nodesReaching(const CellRect& box) const;
  std::optional<CellIndex> escapeCell(Point2 p) { return escapes.find(workingMap(), oracle, p); }
  std::optional<Point2> standPoint(const GvdNode& n, bool cached) {
    return stands.find(workingMap(), oracle, n, cached, cycle);
  }
  const std::vector<int>& nearestNodes(Point2 stand) {
    const OccupancyGrid& work = workingMap();
    return nearest.find(clusters.index(), work.index(work.worldToCell(stand)), stand, cycle);
  }
  std::vector<Point2> uncoveredFrontierStands(const std::vector<int>& frontier_ids, bool cached);
  double visibleUnknown(Point2 stand, std::size_t cap, double range_m) {
    return rays.visibleUnknown(frontierMap(), stand, cap, range_m);
  }
  bool isPocket(Point2 robot, Point2 stand, const GvdNode* n) {
    return internal::isPocket(rays, frontierMap(), params.viewpoint, params.gvd.r_max_m, robot, stand, n);
  }
  /// The debug layers and stage times of a plan.
  void fillDebug(Plan& plan, bool layers) const;

  GvdtgParams params;
  gvd::Denoiser denoiser;
  gvd::HierarchicalSampler sampler;
  topology::ConnectivityOracle oracle;
  topology::MeanShift clusters;
  topology::TopoGraph graph;
  topology::DistanceCache tour_distances;  ///< the tour ordering's graph searches, kept between cycles
  frontier::MorphologicalDetector detector;
  frontier::FrontierCells grid_frontiers;  ///< frontierMap()'s grid frontier cells (explorer.uncovered_frontiers)
  ViewpointSelector selector;
  GridFrontierPlanner fallback;  ///< the target when no GVD cell is a frontier (explorer.grid_fallback)
  MapHistory maps;
  StandPoints stands;
  EscapeCells escapes;
  RayVisibility rays;
  NearestNodes nearest;
  UncoveredFrontiers uncovered;
  std::vector<Point2> last_path;  ///< path of the last Goal plan
  /// Goals the driver reported failed, with the path each was given: the next cycles, once the
  /// planner's map shows what made the driver give up (a slow map comes seconds later), find what
  /// blocked that path (cellsBlockingPath()); after kBlockLookupS they are dropped.
  struct ReportedFailure {
    Point2 goal;
    std::vector<Point2> path;
    double at_s = 0.0;
  };
  std::vector<ReportedFailure> reported_failures;
  static constexpr double kBlockLookupS = 10.0;
  std::vector<Point2> visited;  ///< frontiers reached that stayed frontiers: not targets again
  /// Stand cells (working-map index) whose grid route failed, with the cycle it failed in: a
  /// failed search floods the robot's whole component, so it is not repeated every cycle.
  std::unordered_map<std::size_t, int> grid_route_failed;
  /// Stand cells whose short grid leg to the graph failed (target_selection.cpp), by cycle.
  std::unordered_map<std::size_t, int> grid_leg_failed;
  /// After GvdtgPlanner::reanchor(): the last explored map in the new frame. The blacklist's
  /// retry rule diffs the next map against it, not against nothing (which would count every cell).
  std::optional<OccupancyGrid> carried_map;
  /// Per raw-map cell: 1 once it was seen Free. An Occupied cell that was Free is a passage that
  /// closed (a door, a person standing): watchClosedPassage() looks at those before the end.
  std::vector<std::uint8_t> seen_free;
  /// Per raw-map cell: 1 once the robot's centre passed within kDrivenM of it. A closed passage
  /// among those cells is one the robot came through: watchClosedPassage() looks at those first.
  std::vector<std::uint8_t> driven;
  static constexpr double kDrivenM = 0.3;
  std::optional<Point2> last_robot;  ///< the robot's position at the last cycle, for driven
  /// Closed passages the robot stood watching (watchClosedPassage()), since when, and whether it
  /// gave them up; forgotten once a frontier is a target again.
  struct WatchedPassage {
    Point2 at;
    double since_s = 0.0;
    bool given_up = false;
  };
  std::vector<WatchedPassage> watched;
  CycleTimings timings;
  int cycle = 0;
  double now_s = 0.0;  ///< PlanRequest::time_s of the current cycle: the blacklist's clock
  bool started = false;

 private:
  /// The GVD, clustering and graph stages after a map change; fills `added` (the sampler's new
  /// nodes) or, after a reset, `nodes` (every node).
  void updateTopology(const CycleDelta& d, bool reset, std::vector<GvdNode>& added, std::vector<GvdNode>& nodes);
  void updateFrontiers(const OccupancyGrid& map, const CycleDelta& d, bool reset, const std::vector<GvdNode>& added,
                       std::vector<GvdNode>& nodes);
  void noteSeenFree(const MapDelta& raw_delta);
  /// Marks `driven` along the robot's way since the last cycle.
  void noteDriven(const MapDelta& raw_delta, Point2 robot);
};

}  // namespace gvdtg::planner::internal
