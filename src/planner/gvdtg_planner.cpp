// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/planner/gvdtg_planner.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "gvdtg/common/error.hpp"
#include "planner/internal/planner_core.hpp"
#include "planner/internal/target_selection.hpp"

namespace gvdtg::planner {

void ExplorerParams::validate() const {
  if (!(robot_radius_m > 0.0) || !std::isfinite(robot_radius_m)) {
    throw InvalidParamsError("explorer.robot_radius_m = " + std::to_string(robot_radius_m) + " must be > 0");
  }
  if (!(v_max_mps > 0.0) || !std::isfinite(v_max_mps)) {
    throw InvalidParamsError("explorer.v_max_mps = " + std::to_string(v_max_mps) + " must be > 0");
  }
  if (!(omega_max_radps > 0.0) || !std::isfinite(omega_max_radps)) {
    throw InvalidParamsError("explorer.omega_max_radps = " + std::to_string(omega_max_radps) + " must be > 0");
  }
  if (!(reached_m > 0.0))
    throw InvalidParamsError("explorer.reached_m = " + std::to_string(reached_m) + " must be > 0");
  if (!(uncovered_min_frontier_m >= 0.0)) {
    throw InvalidParamsError("explorer.uncovered_min_frontier_m = " + std::to_string(uncovered_min_frontier_m) +
                             " must be >= 0");
  }
  if (!(fallback_min_frontier_m >= 0.0)) {
    throw InvalidParamsError("explorer.fallback_min_frontier_m = " + std::to_string(fallback_min_frontier_m) +
                             " must be >= 0");
  }
}

void GvdtgParams::validate() const {
  explorer.validate();
  denoise.validate();
  gvd.validate();
  connectivity.validate();
  mean_shift.validate();
  graph.validate();
  frontier.validate();
  viewpoint.validate();
}

namespace {
GvdtgParams prepared(GvdtgParams p, std::uint64_t seed) {
  p.validate();
  p.connectivity.robot_radius_m = p.explorer.robot_radius_m;
  p.viewpoint.v_max_mps = p.explorer.v_max_mps;
  p.viewpoint.omega_max_radps = p.explorer.omega_max_radps;
  p.gvd.seed = static_cast<std::uint32_t>(seed ^ (seed >> 32));
  p.mean_shift.seed = static_cast<std::uint32_t>(seed * 2654435761ULL);
  return p;
}

// The blacklist entries of a goal reported failed learn what blocked its path, on the first map
// since the report that shows Occupied cells on it, so they are retried once that clears.
void attachReportedBlocks(internal::PlannerCore& core) {
  // Half a cell less than the disk: a path that only grazes a cell was not blocked by it.
  const OccupancyGrid& raw = core.maps.raw();
  const double radius = core.params.explorer.robot_radius_m - 0.5 * raw.resolution();
  std::erase_if(core.reported_failures, [&](const internal::PlannerCore::ReportedFailure& f) {
    const std::vector<Point2> cells = cellsBlockingPath(raw, f.path, radius);
    if (!cells.empty()) {
      core.selector.blacklistEntries().attachBlock(f.goal, cells);
      core.fallback.attachBlock(f.goal, cells);
      return true;
    }
    return core.now_s - f.at_s > internal::PlannerCore::kBlockLookupS;
  });
}
}  // namespace

GvdtgPlanner::GvdtgPlanner(GvdtgParams params, std::uint64_t seed, std::string name)
    : name_(std::move(name)), core_(std::make_unique<internal::PlannerCore>(prepared(params, seed))) {}

GvdtgPlanner::~GvdtgPlanner() = default;

// The paper's planning cycle: the perception stages on the new map (denoise, GVD,
// connectivity, clustering, topological graph, frontier nodes), then the viewpoint selection,
// which also turns the chosen route into the path the robot follows.
Plan GvdtgPlanner::plan(const PlanRequest& request) {
  core_->now_s = request.time_s;
  updateStages(request.map, request.robot, request.changed);
  attachReportedBlocks(*core_);
  const auto t = std::chrono::steady_clock::now();
  Plan p = internal::selectTarget(*core_, request.robot);
  CycleTimings& timings = core_->timings;
  timings.selection_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
  timings.total_ms += timings.selection_ms;
  core_->fillDebug(p, request.debug_layers);
  return p;
}

void GvdtgPlanner::updateStages(const OccupancyGrid& map, const Pose2& robot, std::optional<CellRect> changed) {
  core_->updateStages(map, robot, changed);
}

void GvdtgPlanner::reportFailure(Point2 goal, const std::string& reason) {
  core_->selector.reportFailure(goal, core_->now_s, reason);
  core_->fallback.reportFailure(goal, core_->now_s, reason);
  core_->reported_failures.push_back({goal, core_->last_path, core_->now_s});
}

void GvdtgPlanner::reset() {
  core_ = std::make_unique<internal::PlannerCore>(core_->params);
}

namespace {
// `map` in the frame `to`, whose cell (x, y) is `map`'s (x + shift.x, y + shift.y); Unknown outside it.
OccupancyGrid reframed(const OccupancyGrid& map, const MapFrame& to, CellIndex shift) {
  OccupancyGrid out(to.width, to.height, to.resolution, to.origin);
  for (int y = 0; y < to.height; ++y) {
    for (int x = 0; x < to.width; ++x) out(x, y) = map.get(x + shift.x, y + shift.y);
  }
  return out;
}
}  // namespace

ReanchorResult GvdtgPlanner::reanchor(const MapFrame& from, const MapFrame& to) {
  const std::optional<CellIndex> shift = wholeCellShift(from, to);
  if (!shift) {
    reset();
    return {false, "reset: the map frame changed by more than whole cells (" + describeFrameChange(from, to) + ")"};
  }
  auto next = std::make_unique<internal::PlannerCore>(core_->params);
  next->selector = std::move(core_->selector);
  next->fallback = std::move(core_->fallback);
  next->visited = std::move(core_->visited);
  next->last_path = std::move(core_->last_path);
  next->cycle = core_->cycle;
  next->now_s = core_->now_s;
  if (!core_->maps.raw().empty()) next->carried_map = reframed(core_->maps.raw(), to, *shift);
  core_ = std::move(next);
  return {true, "kept: blacklist, visited frontiers and current target; graph rebuilt from the next map (" +
                    describeFrameChange(from, to) + ")"};
}

const CycleTimings& GvdtgPlanner::lastTimings() const {
  return core_->timings;
}
const OccupancyGrid& GvdtgPlanner::workingMap() const {
  return core_->workingMap();
}
const OccupancyGrid& GvdtgPlanner::frontierMap() const {
  return core_->frontierMap();
}
const gvd::HierarchicalSampler& GvdtgPlanner::sampler() const {
  return core_->sampler;
}
const topology::MeanShift& GvdtgPlanner::clusters() const {
  return core_->clusters;
}
const topology::TopoGraph& GvdtgPlanner::graph() const {
  return core_->graph;
}
topology::RegionMap GvdtgPlanner::regions(double door_radius_m) const {
  topology::RegionMap r;
  r.build(core_->graph, core_->clusters, core_->workingMap(), door_radius_m);
  return r;
}
const topology::DistanceCache& GvdtgPlanner::tourDistanceCache() const {
  return core_->tour_distances;
}
const topology::ConnectivityOracle& GvdtgPlanner::oracle() const {
  return core_->oracle;
}
const frontier::MorphologicalDetector& GvdtgPlanner::frontierDetector() const {
  return core_->detector;
}
const GvdtgParams& GvdtgPlanner::params() const {
  return core_->params;
}
int GvdtgPlanner::cycle() const {
  return core_->cycle;
}
const std::vector<Point2>& GvdtgPlanner::visitedFrontiers() const {
  return core_->visited;
}

double GvdtgPlanner::visibleUnknown(Point2 stand) const {
  return core_->visibleUnknown(stand, std::numeric_limits<std::size_t>::max(), core_->params.viewpoint.pocket_range_m);
}

std::optional<Point2> GvdtgPlanner::standPoint(const GvdNode& n, bool cached) const {
  return core_->standPoint(n, cached);
}

std::vector<Point2> GvdtgPlanner::uncoveredFrontierStands(const std::vector<int>& frontier_ids, bool cached) const {
  return core_->uncoveredFrontierStands(frontier_ids, cached);
}

std::vector<const GvdNode*> GvdtgPlanner::nodesReaching(const CellRect& box) const {
  return core_->nodesReaching(box);
}

const std::vector<int>& GvdtgPlanner::nearestNodes(Point2 stand) const {
  return core_->nearestNodes(stand);
}

}  // namespace gvdtg::planner
