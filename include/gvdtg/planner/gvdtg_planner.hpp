// SPDX-License-Identifier: BSD-3-Clause
// The GVD-TG explorer: one facade over the stages of the planning cycle (docs/planner.md).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gvdtg/frontier/grid_frontiers.hpp"
#include "gvdtg/frontier/morphological_detector.hpp"
#include "gvdtg/gvd/denoiser.hpp"
#include "gvdtg/gvd/hierarchical_sampler.hpp"
#include "gvdtg/planner/exploration_planner.hpp"
#include "gvdtg/planner/viewpoint_selector.hpp"
#include "gvdtg/topology/connectivity_oracle.hpp"
#include "gvdtg/topology/distance_cache.hpp"
#include "gvdtg/topology/mean_shift.hpp"
#include "gvdtg/topology/regions.hpp"
#include "gvdtg/topology/topo_graph.hpp"

namespace gvdtg::planner {
namespace internal {
class PlannerCore;
}  // namespace internal

/// Explorer-level switches; the stage params live in their own structs.
struct ExplorerParams {
  double robot_radius_m = 0.105;  // > 0; copied into the connectivity oracle
  /// The robot's limits, for estimates in seconds (> 0). Not params-file keys: the driver knows
  /// them (sim.robot, the ROS node's ~max_speed / ~max_turn_rate) and makePlanner() sets them.
  double v_max_mps = 0.3;
  double omega_max_radps = 0.3;
  bool denoise = true;  // off: the stages see the raw explored map
  /// With denoise on: frontier tests (GVD frontiers, uncovered and fallback grid frontiers) read
  /// the raw explored map, so cells the denoiser filled but the lidar never saw stay targets;
  /// the GVD, connectivity and graph still use the denoised map.
  bool frontiers_on_raw = true;
  double reached_m = 0.3;                // > 0
  bool grid_fallback = true;             // the fallback goes to the nearest grid frontier
  double fallback_min_frontier_m = 0.3;  // >= 0
  /// Extension: grid frontier groups that no GVD frontier disk covers (e.g. a room seen through a
  /// door, whose visible patch holds no GVD node) become candidates too, costed the same way.
  bool uncovered_frontiers = true;
  double uncovered_min_frontier_m = 0.5;  // >= 0
  void validate() const;
  /// The params-file keys of this struct (io::loadParams, gvdtg print-params).
  template <typename V>
  void visit(V& v) {
    v.field("robot_radius_m", robot_radius_m, "robot disk radius [m]");
    v.field("denoise", denoise, "run the incremental denoiser (Alg. 1)");
    v.field("frontiers_on_raw", frontiers_on_raw, "frontier tests read the raw explored map, not the denoised one");
    v.field("reached_m", reached_m, "a frontier this close to the robot counts as visited [m]");
    v.field("grid_fallback", grid_fallback, "use grid frontiers when no GVD cell is a frontier");
    v.field("fallback_min_frontier_m", fallback_min_frontier_m, "smallest grid frontier group of the fallback [m]");
    v.field("uncovered_frontiers", uncovered_frontiers, "grid frontiers no GVD frontier covers are candidates too");
    v.field("uncovered_min_frontier_m", uncovered_min_frontier_m, "smallest such grid frontier group [m]");
  }
};

/// Every parameter of the GVD-TG planner. Defaults are the struct initialisers (docs/planner.md).
struct GvdtgParams {
  ExplorerParams explorer;
  gvd::DenoiseParams denoise;
  gvd::SamplerParams gvd;
  topology::ConnectivityParams connectivity;
  topology::MeanShiftParams mean_shift;
  topology::TopoGraphParams graph;
  frontier::FrontierParams frontier;
  ViewpointParams viewpoint;
  /// Validates every section. @throw InvalidParamsError naming the field.
  void validate() const;
};

/// Wall-clock time of each stage of the last cycle [ms].
struct CycleTimings {
  double diff_ms = 0, denoise_ms = 0, gvd_ms = 0, connectivity_ms = 0, clustering_ms = 0, graph_ms = 0, frontier_ms = 0,
         selection_ms = 0, total_ms = 0;
};

class GvdtgPlanner : public ExplorationPlanner {
 public:
  /// @throw InvalidParamsError if `params` is invalid. `seed` seeds the GVD sampling order.
  /// `name` labels variants (e.g. "gvdtg-no-denoise"; see makePlanner()).
  explicit GvdtgPlanner(GvdtgParams params = {}, std::uint64_t seed = 1, std::string name = "gvdtg");
  ~GvdtgPlanner() override;

  Plan plan(const PlanRequest& request) override;
  std::string_view name() const override { return name_; }
  void reportFailure(Point2 goal, const std::string& reason) override;
  void reset() override;
  /// A whole-cell shift or growth keeps what was learned by driving (blacklist, failures, visited
  /// frontiers, the current target and last path, the cycle count); the GVD, graph and caches,
  /// indexed by the old frame's cells, are rebuilt from the next map in one full cycle. Any other
  /// change resets.
  ReanchorResult reanchor(const MapFrame& from, const MapFrame& to) override;

  /// Runs the perception stages (denoise → GVD → clustering → graph → frontiers) on `map`
  /// without selecting a target (used by `gvdtg topo` and by plan()). `changed`, when given,
  /// bounds every cell that changed since the previous call (see PlanRequest::changed).
  void updateStages(const OccupancyGrid& map, const Pose2& robot, std::optional<CellRect> changed = std::nullopt);

  const CycleTimings& lastTimings() const;
  const OccupancyGrid& workingMap() const;
  /// The map frontier tests read: the raw explored map when `frontiers_on_raw`, else workingMap().
  const OccupancyGrid& frontierMap() const;
  const gvd::HierarchicalSampler& sampler() const;
  const topology::MeanShift& clusters() const;
  const topology::TopoGraph& graph() const;
  /// The regions of the current graph (topology::RegionMap) on workingMap(), split where the floor
  /// is narrower than 2 · door_radius_m (by default at doors up to 1.1 m), built on each call.
  topology::RegionMap regions(double door_radius_m = topology::kDoorRadiusM) const;
  /// The tour ordering's kept graph searches (their counts, for bench_replay).
  const topology::DistanceCache& tourDistanceCache() const;
  const topology::ConnectivityOracle& oracle() const;
  const frontier::MorphologicalDetector& frontierDetector() const;
  const GvdtgParams& params() const;
  int cycle() const;
  /// Frontier targets the robot came within reached_m of (never targets again), distinct.
  const std::vector<Point2>& visitedFrontiers() const;
  /// Unknown cells of frontierMap() [m² of cells] that rays from `stand` cross: 180 rays (every
  /// 2°) of viewpoint.pocket_range_m, through Unknown, stopped by Occupied and the map edge. The
  /// pocket test of viewpoint.pocket_gain_m2; far cells between two rays are not counted.
  double visibleUnknown(Point2 stand) const;
  /// Where the robot aims for a frontier node: its centre, or the nearest cell (centre) of its
  /// disk, up to 1.5 m, that the oracle finds passable, the first in row-major order among
  /// equally near ones; nullopt if none. `cached` (for the sampler's own nodes): the answer kept
  /// by node id while the mask keeps every cell of the node's disk (the same answer).
  std::optional<Point2> standPoint(const GvdNode& n, bool cached = false) const;
  /// Stand points of the grid frontier groups no disk of the GVD frontier nodes `frontier_ids`
  /// (ascending) covers (explorer.uncovered_frontiers), one per group, in group order. `cached`:
  /// reuse the verdicts of groups that did not change (the same answer; false recomputes all).
  std::vector<Point2> uncoveredFrontierStands(const std::vector<int>& frontier_ids, bool cached = true) const;
  /// The GVD nodes whose frontier-test crop (frontier::MorphologicalDetector) can hold a cell of
  /// `box` (frontierMap() cells): a superset of those whose crop meets the box. The frontier
  /// stage re-tests these after a change.
  std::vector<const GvdNode*> nodesReaching(const CellRect& box) const;
  /// The ids of the 12 GVD nodes nearest `stand` (a cell centre), nearest first, ties by id:
  /// clusters().index()'s answer, kept between cycles while it cannot change. Valid until the
  /// next call.
  const std::vector<int>& nearestNodes(Point2 stand) const;

 private:
  std::string name_;
  std::unique_ptr<internal::PlannerCore> core_;  ///< the stages, the target choice's components and their caches
};

}  // namespace gvdtg::planner
