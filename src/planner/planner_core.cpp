// SPDX-License-Identifier: BSD-3-Clause
#include "planner/internal/planner_core.hpp"

#include <chrono>
#include <cmath>

#include "gvdtg/grid/footprint.hpp"
#include "gvdtg/topology/regions.hpp"

namespace gvdtg::planner::internal {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// The grid fallback is the nearest-frontier baseline's search with that baseline's default
// clearance margin and blacklist radius, without its deferral of frontiers next to the robot.
frontier::NearestTargetParams fallbackParams(const ExplorerParams& e) {
  constexpr double kClearanceMarginM = 0.05;
  constexpr double kBlacklistRadiusM = 0.3;
  frontier::NearestTargetParams p;
  p.inflation_m = e.robot_radius_m + kClearanceMarginM;
  p.min_frontier_size_m = e.fallback_min_frontier_m;
  p.blacklist_radius_m = kBlacklistRadiusM;
  p.min_target_distance_m = 0.0;
  return p;
}

}  // namespace

PlannerCore::PlannerCore(const GvdtgParams& p)
    : params(p),
      denoiser(params.denoise),
      sampler(params.gvd),
      oracle(params.connectivity),
      clusters(params.mean_shift),
      graph(params.graph),
      detector(params.frontier),
      selector(params.viewpoint),
      fallback(fallbackParams(params.explorer), params.viewpoint.blacklistParams()) {}

void PlannerCore::updateStages(const OccupancyGrid& map, const Pose2& robot, std::optional<CellRect> changed) {
  const auto t_start = Clock::now();
  ++cycle;
  auto t = Clock::now();
  CycleDelta d;
  d.raw = maps.updateRaw(map, changed);
  noteSeenFree(d.raw);
  noteDriven(d.raw, robot.position());
  timings.diff_ms = msSince(t);

  t = Clock::now();
  if (params.explorer.denoise) {
    const CellRect rect = denoiser.update(map, d.raw);
    d.work = maps.updateWorking(denoiser.map(), d.raw, rect);
  } else {
    d.work = d.raw;
  }
  const OccupancyGrid& work = workingMap();
  if (d.work.full_reset) {  // their cell indices belong to the old geometry
    grid_route_failed.clear();
    grid_leg_failed.clear();
  }
  timings.denoise_ms = msSince(t);

  t = Clock::now();
  const bool reset = !started || d.work.full_reset;
  sampler.update(work, d.work, robot, cycle);
  timings.gvd_ms = msSince(t);

  t = Clock::now();
  d.mask = oracle.update(work, d.work);
  escapes.onMapChange(d.work, d.mask);
  stands.onMaskChange(d.mask, cycle);
  timings.connectivity_ms = msSince(t);

  std::vector<GvdNode> added;  // the sampler's new nodes (every node after a reset)
  std::vector<GvdNode> nodes;  // every node, only when a stage needs them all
  updateTopology(d, reset, added, nodes);

  t = Clock::now();
  updateFrontiers(map, d, reset, added, nodes);
  timings.frontier_ms = msSince(t);
  started = true;
  timings.total_ms = msSince(t_start);
}

void PlannerCore::noteSeenFree(const MapDelta& raw_delta) {
  const OccupancyGrid& raw = maps.raw();
  if (raw_delta.full_reset || seen_free.size() != raw.size()) {
    // A new geometry: what was seen Free before is not known in the new cells' terms.
    seen_free.assign(raw.size(), 0);
    for (std::size_t i = 0; i < raw.size(); ++i) seen_free[i] = raw[i] == CellState::Free ? 1 : 0;
    return;
  }
  for (const std::size_t i : raw_delta.changed) {
    if (raw[i] == CellState::Free) seen_free[i] = 1;
  }
}

void PlannerCore::noteDriven(const MapDelta& raw_delta, Point2 robot) {
  const OccupancyGrid& raw = maps.raw();
  if (raw_delta.full_reset || driven.size() != raw.size()) {
    driven.assign(raw.size(), 0);
    last_robot.reset();
  }
  if (raw.empty()) return;
  // The segment since the last cycle (a cycle's drive is well under a metre; a longer one is a
  // jump of the estimate, not a way driven), sampled every half cell.
  const Point2 from = last_robot && distance(*last_robot, robot) < 1.0 ? *last_robot : robot;
  const int n = 1 + static_cast<int>(std::ceil(distance(from, robot) / (0.5 * raw.resolution())));
  for (int k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) / n;
    diskOverlaps(raw, {from.x + t * (robot.x - from.x), from.y + t * (robot.y - from.y)}, kDrivenM, [&](int x, int y) {
      if (raw.inBounds(x, y)) driven[raw.index(x, y)] = 1;
      return false;
    });
  }
  last_robot = robot;
}

void PlannerCore::updateTopology(const CycleDelta& d, bool reset, std::vector<GvdNode>& added,
                                 std::vector<GvdNode>& nodes) {
  auto t = Clock::now();
  const gvd::SamplerStats& s = sampler.lastStats();
  if (reset || d.mask.full_reset) {
    nodes = sampler.nodes();
    clusters.compute(nodes, oracle);
    nearest.onGvdChange({}, {}, true, cycle);
    timings.clustering_ms = msSince(t);
    t = Clock::now();
    graph.rebuild(clusters, oracle);
  } else {
    added.reserve(s.added.size());
    for (const int id : s.added) {
      if (const GvdNode* n = sampler.node(id)) added.push_back(*n);
    }
    clusters.update(added, s.removed, d.mask, oracle);
    nearest.onGvdChange(added, s.removed, false, cycle);
    timings.clustering_ms = msSince(t);
    t = Clock::now();
    graph.update(clusters, added, s.removed, d.mask, oracle);
  }
  timings.graph_ms = msSince(t);
}

void PlannerCore::updateFrontiers(const OccupancyGrid& map, const CycleDelta& d, bool reset,
                                  const std::vector<GvdNode>& added, std::vector<GvdNode>& nodes) {
  const bool on_raw = params.explorer.frontiers_on_raw && params.explorer.denoise;
  // Nodes are re-tested where the frontier map changed. On the raw map that is where either map
  // changed: a node's disk can hold raw changes the denoiser hid, and newly sampled nodes come
  // from the working delta.
  const MapDelta frontier_delta = on_raw ? unitedDelta(d.raw, d.work) : d.work;
  const OccupancyGrid& frontier_map = on_raw ? maps.raw() : workingMap();
  if (reset || d.mask.full_reset || frontier_delta.full_reset) {
    if (nodes.empty()) nodes = sampler.nodes();
    detector.update(frontier_map, nodes, frontier_delta);
  } else {
    detector.update(frontier_map, added, sampler.lastStats().removed, nodesReaching(frontier_delta.bbox),
                    frontier_delta);
  }
  if (params.explorer.uncovered_frontiers) grid_frontiers.update(frontier_map, on_raw ? d.raw : d.work);
  const MapDelta since_last = carried_map ? diff(*carried_map, map) : MapDelta{};
  const MapDelta& raw_delta = carried_map ? since_last : d.raw;
  selector.onMapChange(map, raw_delta, now_s);
  fallback.onMapChange(map, raw_delta, now_s);
  carried_map.reset();
  rays.onMapChange(d.raw, d.work);
}

std::vector<const GvdNode*> PlannerCore::nodesReaching(const CellRect& box) const {
  // Within the box grown by the widest crop the detector has tested (a node's crop is a square
  // about its cell): a circle about the box's centre through the grown box's corners.
  std::vector<const GvdNode*> near;
  const OccupancyGrid& map = frontierMap();
  const CellRect b = box.intersected(CellRect{0, 0, map.width(), map.height()});
  if (b.empty()) return near;
  const double res = map.resolution();
  const Point2 lo = map.cellToWorld(CellIndex{b.x0, b.y0});
  const Point2 hi = map.cellToWorld(CellIndex{b.x1 - 1, b.y1 - 1});
  const double reach = (detector.maxCropReach() + 2) * res;
  std::vector<topology::Neighbour> found;
  clusters.index().radiusSearch(0.5 * (lo + hi), std::hypot(0.5 * (hi.x - lo.x) + reach, 0.5 * (hi.y - lo.y) + reach),
                                found);
  for (const topology::Neighbour& q : found) {
    if (const GvdNode* n = sampler.node(q.id)) near.push_back(n);
  }
  return near;
}

std::vector<Point2> PlannerCore::uncoveredFrontierStands(const std::vector<int>& frontier_ids, bool cached) {
  const OccupancyGrid& map = frontierMap();
  std::vector<const GvdNode*> covering;
  for (const int id : frontier_ids) {
    if (const GvdNode* n = sampler.node(id)) covering.push_back(n);
  }
  // The groups of findFrontierGroups(map), kept up to date from the map deltas.
  const std::vector<frontier::FrontierGroup> groups =
      grid_frontiers.groups(map, params.explorer.uncovered_min_frontier_m);
  return uncovered.stands(
      map, workingMap(), groups, grid_frontiers.groupStamps(), covering, [this](Point2 p) { return escapeCell(p); },
      cached);
}

void PlannerCore::fillDebug(Plan& plan, bool layers) const {
  DebugLayers& d = plan.debug;
  d.counts = {{"gvd_nodes", sampler.size()}, {"topo_nodes", clusters.centreCount()}};
  if (layers) {
    std::vector<DebugCircle>& gvd = d.circleLayer("gvd_nodes");
    for (const GvdNode& n : sampler.nodes()) gvd.push_back({n.position.x, n.position.y, n.radius_m, n.id});
    std::vector<DebugCircle>& topo = d.circleLayer("topo_nodes");
    for (const topology::TopoNode& t : clusters.topoNodes(false))
      topo.push_back({t.position.x, t.position.y, 0.0, t.id});
    std::vector<topology::Edge> edges = graph.edges();
    std::vector<std::vector<Point2>>& lines = d.polylineLayer("edges");
    lines.reserve(edges.size());
    for (topology::Edge& e : edges) lines.push_back(std::move(e.path));  // one copy of each path, not two
    topology::RegionMap regions;
    regions.build(graph, clusters, workingMap(), topology::kDoorRadiusM);
    std::vector<std::vector<Point2>>& outlines = d.polylineLayer("regions");
    for (const topology::Region& r : regions.regions()) outlines.push_back(r.outline);
  }
  for (const int id : detector.frontiers()) {
    if (const GvdNode* n = sampler.node(id)) d.frontiers.push_back(n->position);
  }
  d.blacklisted.clear();
  d.blacklisted_why.clear();
  for (const BlacklistEntry& e : selector.blacklistEntries().entries()) {
    if (!e.active) continue;
    d.blacklisted.push_back(e.at);
    d.blacklisted_why.push_back(describe(e));
  }
  const CycleTimings& t = timings;
  d.stage_ms = {{"diff", t.diff_ms},
                {"denoise", t.denoise_ms},
                {"gvd", t.gvd_ms},
                {"connectivity", t.connectivity_ms},
                {"clustering", t.clustering_ms},
                {"graph", t.graph_ms},
                {"frontier", t.frontier_ms},
                {"selection", t.selection_ms}};
}

}  // namespace gvdtg::planner::internal
