// SPDX-License-Identifier: BSD-3-Clause
// The GVD-TG explorer: one facade over the stages of DESIGN.md's planning cycle.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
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
#include "gvdtg/topology/topo_graph.hpp"

namespace gvdtg::planner {

/// Explorer-level switches; the stage params live in their own structs.
struct ExplorerParams {
  double robot_radius_m = 0.105;      ///< robot disk radius [m], > 0 (copied into the connectivity oracle)
  bool denoise = true;                ///< run Alg. 1 (off: the stages see the raw explored map)
  /// With denoise on: frontier tests (GVD frontiers, uncovered and fallback grid frontiers) read
  /// the raw explored map, so cells the denoiser filled but the lidar never saw stay targets;
  /// the GVD, connectivity and graph still use the denoised map.
  bool frontiers_on_raw = true;
  double reached_m = 0.3;             ///< a frontier this close to the robot counts as visited [m], > 0
  bool grid_fallback = true;          ///< when no GVD cell is a frontier, go to the nearest grid frontier
  double fallback_min_frontier_m = 0.3;  ///< smallest grid frontier group the fallback considers [m], >= 0
  /// Extension: grid frontier groups that no GVD frontier disk covers (e.g. a room seen through a
  /// door, whose visible patch holds no GVD node) become candidates too, costed the same way.
  bool uncovered_frontiers = true;
  double uncovered_min_frontier_m = 0.5;  ///< smallest such group [m], >= 0
  void validate() const;
};

/// Every parameter of the GVD-TG planner. Defaults are the struct initialisers (DESIGN.md).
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
  double diff_ms = 0, denoise_ms = 0, gvd_ms = 0, connectivity_ms = 0, clustering_ms = 0, graph_ms = 0,
         frontier_ms = 0, selection_ms = 0, total_ms = 0;
};

class GvdtgPlanner : public ExplorationPlanner {
 public:
  /// @throw InvalidParamsError if `params` is invalid. `seed` seeds the GVD sampling order.
  /// `name` labels variants (e.g. "gvdtg-no-denoise"; see makePlanner()).
  explicit GvdtgPlanner(GvdtgParams params = {}, std::uint64_t seed = 1, std::string name = "gvdtg");
  ~GvdtgPlanner() override;

  Plan plan(const PlanRequest& request) override;
  std::string_view name() const override { return name_; }
  void reportFailure(Point2 goal) override;

  /// Runs the perception stages (denoise → GVD → clustering → graph → frontiers) on `map`
  /// without selecting a target (used by `gvdtg topo` and by plan()). `changed`, when given,
  /// bounds every cell that changed since the previous call (see PlanRequest::changed).
  void updateStages(const OccupancyGrid& map, const Pose2& robot, std::optional<CellRect> changed = std::nullopt);

  const CycleTimings& lastTimings() const { return timings_; }
  const OccupancyGrid& workingMap() const;
  /// The map frontier tests read: the raw explored map when `frontiers_on_raw`, else workingMap().
  const OccupancyGrid& frontierMap() const;
  const gvd::HierarchicalSampler& sampler() const { return sampler_; }
  const topology::MeanShift& clusters() const { return clusters_; }
  const topology::TopoGraph& graph() const { return graph_; }
  const topology::DistanceCache& tourDistanceCache() const { return tour_distances_; }
  const topology::ConnectivityOracle& oracle() const { return oracle_; }
  const frontier::MorphologicalDetector& frontierDetector() const { return detector_; }
  const GvdtgParams& params() const { return params_; }
  int cycle() const { return cycle_; }
  /// Frontier targets the robot came within reached_m of (never targets again), distinct.
  const std::vector<Point2>& visitedFrontiers() const { return visited_; }
  /// Unknown cells of frontierMap() [m² of cells] that rays from `stand` cross: 180 rays (every
  /// 2°) of viewpoint.minor_range_m, through Unknown, stopped by Occupied and the map edge. The
  /// pocket test of viewpoint.minor_gain_m2; far cells between two rays are not counted.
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
  Plan selectTarget(const Pose2& robot);
  std::optional<Plan> gridFallback(const Pose2& robot);
  std::vector<Point2> refinePath(std::vector<Point2> path);
  mutable std::vector<std::vector<CellIndex>> stand_offsets_;  // standPoint()'s disks by radius, nearest first
  /// standPoint()'s kept answers by node id: a node never changes under its id, and the answer
  /// reads the mask inside `box` only (dropStandCache()).
  struct StandEntry {
    std::optional<Point2> stand;
    CellRect box;
    int used = 0;  // cycle_ of the last call
  };
  mutable std::unordered_map<int, StandEntry> stand_cache_;
  /// Drops the kept stand points whose box a mask change reaches, and those not asked for
  /// last cycle (their node left the frontiers or the map).
  void dropStandCache(const MapDelta& mask_delta);
  /// Unknown area [m²] of frontierMap() within `radius_m` of `centre`.
  double unknownArea(CellIndex centre, double radius_m) const;
  /// The gain term's A_u of a target: unknown area within gain_radius_m of its stand point, or,
  /// when that is 0, inside its GVD node's disk (0 for a grid frontier).
  double targetGain(Point2 stand, const GvdNode* n) const;
  /// Vertices a stand point may attach to: its node's topological centre, its 12 nearest GVD nodes.
  std::vector<topology::VertexRef> attachOptions(int node_id, Point2 stand) const;
  /// A kept answer of nearestNodes(): valid while no node it holds is removed and no node is
  /// added within its 12th distance. Answers with a tie at that distance are never kept (which
  /// of the tied nodes the index returns can depend on its history).
  struct NearEntry {
    Point2 stand;
    std::vector<int> ids;
    double reach_sq = 0.0;  // squared distance of the last of `ids`
    int used = 0;           // the last cycle that asked
  };
  /// Drops the kept nearestNodes() answers the GVD change can alter, and those not asked for
  /// in the last cycle.
  void dropNearCache(const std::vector<GvdNode>& added, const std::vector<int>& removed, bool reset);
  mutable std::unordered_map<std::size_t, NearEntry> near_cache_;  // by the stand point's cell index
  mutable std::vector<int> near_scratch_;                          // an answer that is not kept
  /// The tour's anchor of a stop: the reachable vertex nearest `stand` joined to it by a
  /// connected leg (node_id's own vertex when `stand` is on it); independent of the robot.
  /// `options` = attachOptions(node_id, stand).
  std::optional<topology::VertexRef> tourAnchor(const topology::ShortestPathTree& tree, int node_id, Point2 stand,
                                                const std::vector<topology::VertexRef>& options);
  /// Where a graph route from the tree's source to `stand` (the stand point of GVD node
  /// `node_id`) leaves the graph: node_id's own vertex when `stand` is on it (`own`), else the
  /// reachable option minimising route + straight connected leg. nullopt when none.
  struct RouteEnd {
    topology::VertexRef vertex;
    bool own = false;
  };
  std::optional<RouteEnd> routeEnd(const topology::ShortestPathTree& tree, int node_id, Point2 stand,
                                   const std::vector<topology::VertexRef>& options);
  std::optional<std::vector<Point2>> trimmedLastPath(Point2 robot, Point2 goal);
  std::optional<CellIndex> escapeCell(Point2 p) const;
  mutable std::vector<CellIndex> escape_offsets_;  // escapeCell()'s window, nearest first
  mutable int escape_radius_ = -1;
  std::optional<CellIndex> escapeSearch(CellIndex c) const;  // escapeCell() for a blocked cell, uncached
  /// Drops the escapeCell() answers whose window a working-map or mask change reaches.
  void dropEscapeCache(const OccupancyGrid& work, const MapDelta& work_delta, const MapDelta& mask_delta);
  mutable std::unordered_map<std::size_t, std::optional<CellIndex>> escape_cache_;  // by cell index
  /// A grid frontier group's verdict in uncoveredFrontierStands(), kept while its group keeps
  /// its stamp (FrontierCells::groupStamps()) and no covering node near it changes: covered, or
  /// the cells to try escapeCell() on, in order (the escapes are asked again every call).
  struct UncoveredEntry {
    bool covered = false;
    std::vector<CellIndex> tries;
    Point2 lo, hi;  // box of the group's cell centres
    bool used = false;
  };
  mutable std::unordered_map<std::uint64_t, UncoveredEntry> uncovered_cache_;  // by group stamp
  mutable std::vector<GvdNode> uncovered_covering_;  // the covering nodes of the last call, by id
  /// The nodes of `covering` whose disk (grown by 2 cells) can hold a cell of `g`, in order;
  /// `box_lo`/`box_hi`, if given, receive the box of g's cell centres.
  void nearCoveringNodes(const frontier::FrontierGroup& g, const std::vector<const GvdNode*>& covering,
                         std::vector<const GvdNode*>& near, Point2* box_lo = nullptr, Point2* box_hi = nullptr) const;
  /// A candidate as the tour ordering sees it (viewpoint.tour).
  struct TourStop {
    Point2 target;
    std::optional<topology::VertexRef> anchor;  ///< graph vertex it is reached from, if any
    double cost = 0.0;                          ///< its C
    bool pocket = false;                        ///< deferred (ViewpointParams::minor_gain_m2)
  };
  /// Per stop: the onward tour length from it through the other stops [m] (see ViewpointParams::tour).
  std::vector<double> onwardTours(const std::vector<TourStop>& stops);
  /// There are pocket stops to defer: some eligible (not blacklisted) stop is a pocket, another is not.
  bool deferPockets(const std::vector<TourStop>& stops) const;
  /// A candidate at `stand` (of frontier node `n`, nullptr for a grid frontier) is a deferred
  /// pocket (ViewpointParams::minor_gain_m2). An open-space node (radius r_max) sees r_max farther.
  bool isPocket(const Pose2& robot, Point2 stand, const GvdNode* n) const;
  /// visibleUnknown() with rays of `range_m`, counting up to `cap` cells (the pocket test needs no more).
  double visibleUnknown(Point2 stand, std::size_t cap, double range_m) const;
  /// The cell count at which a stand point sees minor_gain_m2 of Unknown.
  std::size_t minorCap() const;
  mutable int ray_range_ = -1;                 // visibleUnknown()'s ray table, built up to this range [cells]
  mutable std::vector<CellIndex> ray_cells_;   // ... cells of all rays, as offsets
  mutable std::vector<int> ray_steps_;           // ... the half-cell step first reaching each
  mutable std::vector<std::size_t> ray_starts_;  // ... ray k is [starts[k], starts[k + 1])
  mutable std::vector<std::uint32_t> ray_seen_;  // ... cells counted in call ray_stamp_, over the (2 range + 1)^2 window
  mutable std::uint32_t ray_stamp_ = 0;
  mutable std::vector<std::uint32_t> ray_slot_;  // ... each cell's slot in ray_seen_
  mutable std::vector<std::ptrdiff_t> ray_lin_;  // ... each cell's offset in a map of width ray_width_
  mutable int ray_width_ = -1;
  mutable std::vector<std::size_t> ray_ends_;    // ... ray k read over [starts[k], ends[k]) at range ray_ends_r_
  mutable int ray_ends_r_ = -1;
  /// The pocket test's counts by (stand cell, range): valid while frontierMap() keeps every cell
  /// of the entry's (2 range + 1)^2 window (dropVisibleCache()).
  struct VisibleEntry {
    std::size_t cap = 0, count = 0;
  };
  mutable std::unordered_map<std::uint64_t, VisibleEntry> visible_cache_;
  void dropVisibleCache(const MapDelta& raw_delta, const MapDelta& work_delta);
  /// onwardTours() over the chosen members (not regions): the others get the longest tour.
  std::vector<double> memberTours(const std::vector<TourStop>& stops, const std::vector<std::size_t>& members);
  /// viewpoint.tour_warm_start: onwardTourLengths() over `d`, with the first stop of last_tour_'s
  /// match taking the warm-started tour when shorter; fills tour_orders_ for the members.
  std::vector<double> warmStartedTours(const std::vector<TourStop>& stops, const std::vector<std::size_t>& members,
                                       const std::vector<double>& d);
  /// viewpoint.tour_region_m > 0: the onward tours over the members' regions (regionGroups()),
  /// represented by their cheapest member; each member gets its region's tour.
  std::vector<double> regionTours(const std::vector<TourStop>& stops, const std::vector<std::size_t>& members);
  /// The tour's n x n distance matrix (row-major) between stops[members[k]].
  std::vector<double> tourDistances(const std::vector<TourStop>& stops, const std::vector<std::size_t>& members);
  void fillDebug(Plan& plan, bool layers) const;

  struct Fallback;  ///< the grid frontier planner used when no GVD cell is a frontier

  GvdtgParams params_;
  std::string name_;
  gvd::Denoiser denoiser_;
  gvd::HierarchicalSampler sampler_;
  topology::ConnectivityOracle oracle_;
  topology::MeanShift clusters_;
  topology::TopoGraph graph_;
  topology::DistanceCache tour_distances_;  ///< tourDistances()'s graph searches, kept between cycles
  frontier::MorphologicalDetector detector_;
  frontier::FrontierCells grid_frontiers_;  ///< frontierMap()'s grid frontier cells (explorer.uncovered_frontiers)
  ViewpointSelector selector_;
  OccupancyGrid raw_prev_;
  OccupancyGrid working_prev_;
  std::vector<Point2> last_path_;  ///< path of the last Goal plan
  std::vector<Point2> last_tour_;  ///< onward tour of the last chosen target, its stops in order (viewpoint.tour_warm_start)
  std::vector<std::vector<Point2>> tour_orders_;  ///< per stop of the last onwardTours() call: its tour's stops, empty for non-members
  std::vector<Point2> visited_;  ///< frontiers reached that stayed frontiers: not targets again
  std::unique_ptr<Fallback> fallback_;
  CycleTimings timings_;
  int cycle_ = 0;
  bool started_ = false;
};

}  // namespace gvdtg::planner
