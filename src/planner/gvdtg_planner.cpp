// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/planner/gvdtg_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <iterator>
#include <limits>
#include <string>
#include <unordered_map>

#include "gvdtg/baselines/nearest_frontier.hpp"
#include "gvdtg/common/error.hpp"
#include "gvdtg/frontier/grid_frontiers.hpp"
#include "gvdtg/grid/grid_algorithms.hpp"
#include "planner/internal/route_memo.hpp"

namespace gvdtg::planner {
namespace {

using Clock = std::chrono::steady_clock;
using internal::RouteMemo;
using internal::RouteSummary;

// Tour ordering: two stops at most this far apart, joined by a connected segment, are this far
// apart; farther ones are measured through the graph [m].
constexpr double kTourStraightM = 3.0;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// True when the bare robot disk, swept along [a, b] (sampled every quarter cell), keeps off every
// Occupied or Unknown cell square of `g`: the test of a first leg that starts inside the
// oracle's inflation band (where the oracle's conservative mask refuses every line).
bool diskLegClear(const OccupancyGrid& g, Point2 a, Point2 b, double radius_m) {
  const double res = g.resolution();
  const int n = std::max(1, static_cast<int>(std::ceil(distance(a, b) / (0.25 * res))));
  const int reach = static_cast<int>(std::ceil(radius_m / res)) + 1;
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    const Point2 p{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
    const CellIndex c = g.worldToCell(p);
    for (int dy = -reach; dy <= reach; ++dy) {
      for (int dx = -reach; dx <= reach; ++dx) {
        const int x = c.x + dx;
        const int y = c.y + dy;
        if (g.get(x, y) == CellState::Free) continue;
        const Point2 lo{g.origin().x + x * res, g.origin().y + y * res};
        const double ex = std::max({lo.x - p.x, 0.0, p.x - (lo.x + res)});
        const double ey = std::max({lo.y - p.y, 0.0, p.y - (lo.y + res)});
        if (ex * ex + ey * ey < radius_m * radius_m) return false;
      }
    }
  }
  return true;
}

// What the cost reads of a graph route, fed its points in order: polylineLength(route),
// route[size - 2], and the first point 0.25 m or more from the first (else the last): the
// direction the robot must turn to.
// Whether node n's disk grown by two cells (of `res`) can reach the box [lo, hi] of a frontier
// group's cell centres (nearCoveringNodes()).
bool diskReachesBox(const GvdNode& n, Point2 lo, Point2 hi, double res) {
  const double reach = n.radius_m + 2.0 * res + 1e-6;  // + 1 um: rounding of the box sums
  return !(n.position.x < lo.x - reach || n.position.x > hi.x + reach || n.position.y < lo.y - reach ||
           n.position.y > hi.y + reach);
}

}  // namespace

void ExplorerParams::validate() const {
  if (!(robot_radius_m > 0.0) || !std::isfinite(robot_radius_m)) {
    throw InvalidParamsError("explorer.robot_radius_m = " + std::to_string(robot_radius_m) + " must be > 0");
  }
  if (!(reached_m > 0.0)) throw InvalidParamsError("explorer.reached_m = " + std::to_string(reached_m) + " must be > 0");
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
  p.gvd.seed = static_cast<std::uint32_t>(seed ^ (seed >> 32));
  p.mean_shift.seed = static_cast<std::uint32_t>(seed * 2654435761ULL);
  return p;
}
}  // namespace

struct GvdtgPlanner::Fallback {
  baselines::NearestFrontier planner;
};

GvdtgPlanner::GvdtgPlanner(GvdtgParams params, std::uint64_t seed, std::string name)
    : params_(prepared(params, seed)),
      name_(std::move(name)),
      denoiser_(params_.denoise),
      sampler_(params_.gvd),
      oracle_(params_.connectivity),
      clusters_(params_.mean_shift),
      graph_(params_.graph),
      detector_(params_.frontier),
      selector_(params_.viewpoint) {
  baselines::NearestFrontierParams nf;
  nf.robot_radius_m = params_.explorer.robot_radius_m;
  nf.min_frontier_size_m = params_.explorer.fallback_min_frontier_m;
  fallback_ = std::make_unique<Fallback>(Fallback{baselines::NearestFrontier(nf)});
}

GvdtgPlanner::~GvdtgPlanner() = default;

const OccupancyGrid& GvdtgPlanner::workingMap() const {
  return params_.explorer.denoise ? denoiser_.map() : raw_prev_;
}

const OccupancyGrid& GvdtgPlanner::frontierMap() const {
  return params_.explorer.frontiers_on_raw ? raw_prev_ : workingMap();
}

void GvdtgPlanner::updateStages(const OccupancyGrid& map, const Pose2& robot, std::optional<CellRect> changed) {
  const auto t_start = Clock::now();
  ++cycle_;
  auto t = Clock::now();
  MapDelta raw_delta;
  if (changed && !raw_prev_.empty() && raw_prev_.sameGeometry(map)) {
    // The driver bounds the change: diff and copy that rectangle only (O(box), not O(map)).
    raw_delta = diffWithin(raw_prev_, map, *changed);
    for (const std::size_t i : raw_delta.changed) raw_prev_[i] = map[i];
  } else {
    raw_delta = diff(raw_prev_, map);
    raw_prev_ = map;
  }
  timings_.diff_ms = msSince(t);

  t = Clock::now();
  MapDelta work_delta;
  if (params_.explorer.denoise) {
    const CellRect rect = denoiser_.update(map, raw_delta);
    const OccupancyGrid& work = denoiser_.map();
    if (raw_delta.full_reset || !working_prev_.sameGeometry(work)) {
      work_delta = diff(OccupancyGrid{}, work);
      working_prev_ = work;
    } else {
      work_delta = diffWithin(working_prev_, work, rect);
      for (const std::size_t i : work_delta.changed) working_prev_[i] = work[i];
    }
  } else {
    work_delta = raw_delta;
  }
  const OccupancyGrid& work = workingMap();
  timings_.denoise_ms = msSince(t);

  t = Clock::now();
  const bool reset = !started_ || work_delta.full_reset;
  sampler_.update(work, work_delta, robot, cycle_);
  const gvd::SamplerStats& s = sampler_.lastStats();
  timings_.gvd_ms = msSince(t);

  t = Clock::now();
  const MapDelta mask_delta = oracle_.update(work, work_delta);
  dropEscapeCache(work, work_delta, mask_delta);
  dropStandCache(mask_delta);
  timings_.connectivity_ms = msSince(t);

  t = Clock::now();
  std::vector<GvdNode> added;  // the sampler's new nodes (every node after a reset)
  std::vector<GvdNode> nodes;  // every node, only when a stage needs them all
  if (reset || mask_delta.full_reset) {
    nodes = sampler_.nodes();
    clusters_.compute(nodes, oracle_);
    dropNearCache({}, {}, true);
    timings_.clustering_ms = msSince(t);
    t = Clock::now();
    graph_.rebuild(clusters_, oracle_);
  } else {
    added.reserve(s.added.size());
    for (const int id : s.added) {
      if (const GvdNode* n = sampler_.node(id)) added.push_back(*n);
    }
    clusters_.update(added, s.removed, mask_delta, oracle_);
    dropNearCache(added, s.removed, false);
    timings_.clustering_ms = msSince(t);
    t = Clock::now();
    graph_.update(clusters_, added, s.removed, mask_delta, oracle_);
  }
  timings_.graph_ms = msSince(t);

  t = Clock::now();
  const bool on_raw = params_.explorer.frontiers_on_raw && params_.explorer.denoise;
  // Nodes are re-tested where the frontier map changed. On the raw map that is where either map
  // changed: a node's disk can hold raw changes the denoiser hid, and newly sampled nodes come
  // from the working delta.
  MapDelta both;
  if (on_raw) {
    std::set_union(raw_delta.changed.begin(), raw_delta.changed.end(), work_delta.changed.begin(),
                   work_delta.changed.end(), std::back_inserter(both.changed));
    both.bbox = raw_delta.bbox.united(work_delta.bbox);
    both.full_reset = raw_delta.full_reset || work_delta.full_reset;
  }
  const MapDelta& frontier_delta = on_raw ? both : work_delta;
  const OccupancyGrid& frontier_map = on_raw ? raw_prev_ : work;
  if (reset || mask_delta.full_reset || frontier_delta.full_reset) {
    if (nodes.empty()) nodes = sampler_.nodes();
    detector_.update(frontier_map, nodes, frontier_delta);
  } else {
    detector_.update(frontier_map, added, s.removed, nodesReaching(frontier_delta.bbox), frontier_delta);
  }
  if (params_.explorer.uncovered_frontiers) {
    grid_frontiers_.update(on_raw ? raw_prev_ : work, on_raw ? raw_delta : work_delta);
  }
  selector_.onMapChange(map, raw_delta);
  dropVisibleCache(raw_delta, work_delta);
  timings_.frontier_ms = msSince(t);
  started_ = true;
  timings_.total_ms = msSince(t_start);
}

std::vector<const GvdNode*> GvdtgPlanner::nodesReaching(const CellRect& box) const {
  // Within the box grown by the widest crop the detector has tested (a node's crop is a square
  // about its cell): a circle about the box's centre through the grown box's corners.
  std::vector<const GvdNode*> near;
  const OccupancyGrid& map = frontierMap();
  const CellRect b = box.intersected(CellRect{0, 0, map.width(), map.height()});
  if (b.empty()) return near;
  const double res = map.resolution();
  const Point2 lo = map.cellToWorld(CellIndex{b.x0, b.y0});
  const Point2 hi = map.cellToWorld(CellIndex{b.x1 - 1, b.y1 - 1});
  const double reach = (detector_.maxCropReach() + 2) * res;
  std::vector<topology::Neighbour> found;
  clusters_.index().radiusSearch(0.5 * (lo + hi), std::hypot(0.5 * (hi.x - lo.x) + reach, 0.5 * (hi.y - lo.y) + reach), found);
  for (const topology::Neighbour& q : found) {
    if (const GvdNode* n = sampler_.node(q.id)) near.push_back(n);
  }
  return near;
}

void GvdtgPlanner::reportFailure(Point2 goal) {
  selector_.reportFailure(goal);
  fallback_->planner.reportFailure(goal);
}

std::optional<CellIndex> GvdtgPlanner::escapeCell(Point2 p) const {
  // Nearest passable cell (Euclidean order within a 0.5 m window, ties in raster order) when the
  // robot stands inside the inflation band next to a wall.
  const OccupancyGrid& work = workingMap();
  const CellIndex c = work.worldToCell(p);
  if (oracle_.passable(p)) return c;
  if (!work.inBounds(c)) return escapeSearch(c);
  // The answer depends on the map and mask inside the window only (dropEscapeCache()).
  const auto [it, fresh] = escape_cache_.try_emplace(work.index(c));
  if (fresh) it->second = escapeSearch(c);
  return it->second;
}

std::optional<CellIndex> GvdtgPlanner::escapeSearch(CellIndex c) const {
  const OccupancyGrid& work = workingMap();
  const int r = static_cast<int>(std::ceil(0.5 / work.resolution()));
  if (escape_offsets_.empty() || escape_radius_ != r) {
    escape_radius_ = r;
    escape_offsets_.clear();
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) escape_offsets_.push_back({dx, dy});
    }
    // Stable: equal distances keep the raster order.
    std::stable_sort(escape_offsets_.begin(), escape_offsets_.end(),
                     [](CellIndex a, CellIndex b) { return a.x * a.x + a.y * a.y < b.x * b.x + b.y * b.y; });
  }
  for (const CellIndex& o : escape_offsets_) {
    const CellIndex n{c.x + o.x, c.y + o.y};
    if (!work.inBounds(n) || !oracle_.passable(n)) continue;  // the cell of its centre is n
    // Only cells the robot can slide to: free on the raw line.
    if (lineOfSight(work, c, n)) return n;
  }
  return std::nullopt;
}

void GvdtgPlanner::dropEscapeCache(const OccupancyGrid& work, const MapDelta& work_delta, const MapDelta& mask_delta) {
  // An entry read the working map and the mask inside its window (the search offsets and the
  // lines of sight to them, which stay in the box of their two ends): drop it when a change
  // reaches that box.
  if (escape_cache_.empty()) return;
  if (work_delta.full_reset || mask_delta.full_reset || escape_radius_ < 0 || escape_cache_.size() > 200000) {
    escape_cache_.clear();
    return;
  }
  if (work_delta.changed.empty() && mask_delta.changed.empty()) return;
  const int r = escape_radius_;
  std::erase_if(escape_cache_, [&](const auto& entry) {
    const CellIndex c = work.cellOf(entry.first);
    const CellRect window{c.x - r, c.y - r, c.x + r + 1, c.y + r + 1};
    return !window.intersected(work_delta.bbox).empty() || !window.intersected(mask_delta.bbox).empty();
  });
}

void GvdtgPlanner::dropStandCache(const MapDelta& mask_delta) {
  if (mask_delta.full_reset || stand_cache_.size() > 200000) {
    stand_cache_.clear();
    return;
  }
  std::erase_if(stand_cache_, [&](const auto& entry) {
    const StandEntry& e = entry.second;
    return e.used < cycle_ - 1 || !e.box.intersected(mask_delta.bbox).empty();
  });
}

void GvdtgPlanner::dropVisibleCache(const MapDelta& raw_delta, const MapDelta& work_delta) {
  // frontierMap() is the raw or the working map: its changes lie in one of the two boxes.
  if (visible_cache_.empty()) return;
  if (raw_delta.full_reset || work_delta.full_reset || visible_cache_.size() > 100000) {
    visible_cache_.clear();
    return;
  }
  if (raw_delta.changed.empty() && work_delta.changed.empty()) return;
  const OccupancyGrid& map = frontierMap();
  std::erase_if(visible_cache_, [&](const auto& entry) {
    const CellIndex c = map.cellOf(static_cast<std::size_t>(entry.first >> 16));
    const int r = static_cast<int>(entry.first & 0xffff);
    const CellRect window{c.x - r, c.y - r, c.x + r + 1, c.y + r + 1};
    return !window.intersected(raw_delta.bbox).empty() || !window.intersected(work_delta.bbox).empty();
  });
}

std::vector<Point2> GvdtgPlanner::refinePath(std::vector<Point2> path) {
  if (path.size() < 2) return path;
  // String pulling: from each kept point jump to the farthest later point in straight sight
  // (robot disk), so graph detours and the attach leg do not make the robot zig-zag or turn back.
  {
    std::vector<Point2> pulled{path.front()};
    std::size_t i = 0;
    while (i + 1 < path.size()) {
      std::size_t next = i + 1;
      for (std::size_t j = path.size() - 1; j > i + 1; --j) {
        if (oracle_.connected(path[i], path[j])) {
          next = j;
          break;
        }
      }
      pulled.push_back(path[next]);
      i = next;
    }
    path = std::move(pulled);
  }
  const OccupancyGrid& work = workingMap();
  const Passable passable = oracle_.passablePredicate();
  std::vector<Point2> out{path.front()};
  for (std::size_t i = 1; i < path.size(); ++i) {
    Point2 a = out.back();
    const Point2 b = path[i];
    if (oracle_.connected(a, b)) {
      out.push_back(b);
      continue;
    }
    if (i == 1) {
      // The robot may stand inside the inflation band, where the oracle refuses every line: the
      // leg stands when the bare disk along it is clear, else the robot first steps out of the band.
      if (diskLegClear(work, a, b, params_.explorer.robot_radius_m)) {
        out.push_back(b);
        continue;
      }
      if (const auto e = escapeCell(a)) {
        const Point2 out_of_band = work.cellToWorld(*e);
        if (distance(out_of_band, a) > 1e-9) out.push_back(out_of_band);
        a = out_of_band;
        if (oracle_.connected(a, b)) {
          out.push_back(b);
          continue;
        }
      }
    }
    const GridPath gp = bidirectionalAStar(work, work.worldToCell(a), work.worldToCell(b), passable);
    if (!gp.found()) {
      out.push_back(b);  // leave it to the driver's block detection
      continue;
    }
    const auto cells = shortcutPath(gp.cells, passable);
    for (std::size_t k = 1; k + 1 < cells.size(); ++k) out.push_back(work.cellToWorld(cells[k]));
    out.push_back(b);
  }
  return out;
}

double GvdtgPlanner::unknownArea(CellIndex centre, double radius_m) const {
  const OccupancyGrid& work = frontierMap();
  const double rc = radius_m / work.resolution();
  const int r = static_cast<int>(std::ceil(rc));
  std::size_t count = 0;
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      if (dx * dx + dy * dy <= rc * rc && work.isUnknown(centre.x + dx, centre.y + dy)) ++count;
    }
  }
  return static_cast<double>(count) * work.resolution() * work.resolution();
}

double GvdtgPlanner::targetGain(Point2 stand, const GvdNode* n) const {
  const double r = params_.viewpoint.gain_radius_m;
  if (r > 0.0) return unknownArea(workingMap().worldToCell(stand), r);
  return n ? unknownArea(n->cell, n->radius_m) : 0.0;
}

double GvdtgPlanner::visibleUnknown(Point2 stand) const {
  return visibleUnknown(stand, std::numeric_limits<std::size_t>::max(), params_.viewpoint.minor_range_m);
}

double GvdtgPlanner::visibleUnknown(Point2 stand, std::size_t cap, double range_m) const {
  const OccupancyGrid& map = frontierMap();
  const double res = map.resolution();
  const int r = static_cast<int>(std::ceil(range_m / res));
  if (ray_range_ < r) {
    // The cells each ray crosses, as offsets from the stand cell with the half-cell step that
    // first reaches them (half-cell steps from its centre, repeats dropped): the same for every
    // stand cell. Built for the longest range asked so far; a shorter range is a prefix.
    ray_range_ = r;
    ray_cells_.clear();
    ray_steps_.clear();
    ray_slot_.clear();  // the tables derived below are made again
    ray_starts_.assign(1, 0);
    constexpr int kRays = 180;
    for (int k = 0; k < kRays; ++k) {
      const double a = 2.0 * M_PI * k / kRays;
      const double dx = std::cos(a), dy = std::sin(a);
      CellIndex last{0, 0};
      for (int step = 1; step <= 2 * r; ++step) {
        const double len = 0.5 * step;
        const CellIndex o{static_cast<int>(std::floor(0.5 + len * dx)), static_cast<int>(std::floor(0.5 + len * dy))};
        if (o == last) continue;
        last = o;
        ray_cells_.push_back(o);
        ray_steps_.push_back(step);
      }
      ray_starts_.push_back(ray_cells_.size());
    }
  }
  const CellIndex c0 = map.worldToCell(stand);
  // Every cell a ray reads lies in the window c0 +- r: the count is cached by (cell, r) until a
  // change reaches that window (a count stopped at a cap answers any cap up to it).
  VisibleEntry* entry = nullptr;
  if (map.inBounds(c0) && r < 0x10000) {
    const std::uint64_t key = (static_cast<std::uint64_t>(map.index(c0)) << 16) | static_cast<std::uint64_t>(r);
    entry = &visible_cache_[key];
    if (entry->cap >= cap || (entry->cap > 0 && entry->count < entry->cap)) {
      return static_cast<double>(std::min(entry->count, cap)) * res * res;
    }
  }
  // Seen-marks over the window of the table's range (every range's cells lie in it), each ray
  // cell's slot there and its offset in the map, and where each ray stops at range r.
  const int big = ray_range_;
  const std::size_t big_side = 2 * static_cast<std::size_t>(big) + 1;
  if (ray_slot_.size() != ray_cells_.size()) {
    ray_slot_.resize(ray_cells_.size());
    for (std::size_t j = 0; j < ray_cells_.size(); ++j) {
      ray_slot_[j] = static_cast<std::uint32_t>(static_cast<std::size_t>(ray_cells_[j].y + big) * big_side +
                                                static_cast<std::size_t>(ray_cells_[j].x + big));
    }
    ray_width_ = -1;
    ray_ends_r_ = -1;
  }
  if (ray_width_ != map.width()) {
    ray_width_ = map.width();
    ray_lin_.resize(ray_cells_.size());
    for (std::size_t j = 0; j < ray_cells_.size(); ++j) {
      ray_lin_[j] = static_cast<std::ptrdiff_t>(ray_cells_[j].y) * ray_width_ + ray_cells_[j].x;
    }
  }
  if (ray_ends_r_ != r) {
    ray_ends_r_ = r;
    ray_ends_.resize(ray_starts_.size() - 1);
    for (std::size_t k = 0; k + 1 < ray_starts_.size(); ++k) {
      std::size_t j = ray_starts_[k];
      while (j < ray_starts_[k + 1] && ray_steps_[j] <= 2 * r) ++j;
      ray_ends_[k] = j;
    }
  }
  const std::size_t window = big_side * big_side;
  if (ray_seen_.size() < window || ray_stamp_ == std::numeric_limits<std::uint32_t>::max()) {
    ray_seen_.assign(std::max(window, ray_seen_.size()), 0);
    ray_stamp_ = 0;
  }
  const std::uint32_t stamp = ++ray_stamp_;
  std::size_t count = 0;
  auto done = [&]() {
    if (entry != nullptr) *entry = VisibleEntry{cap, count};
    return static_cast<double>(count) * res * res;
  };
  // Each ray reads its cells in order until an Occupied cell or the map's edge; an Unknown cell
  // counts once over all rays. Away from the edge no cell needs a bounds test.
  const bool inside = c0.x - r >= 0 && c0.y - r >= 0 && c0.x + r < map.width() && c0.y + r < map.height();
  const CellState* centre = inside ? map.data().data() + map.index(c0) : nullptr;
  for (std::size_t k = 0; k + 1 < ray_starts_.size(); ++k) {
    for (std::size_t j = ray_starts_[k]; j < ray_ends_[k]; ++j) {
      const int x = c0.x + ray_cells_[j].x, y = c0.y + ray_cells_[j].y;
      if (!inside && !map.inBounds(x, y)) break;
      const CellState st = inside ? centre[ray_lin_[j]] : map.get(x, y);
      if (st == CellState::Occupied) break;
      if (st != CellState::Unknown) continue;
      std::uint32_t& m = ray_seen_[ray_slot_[j]];
      if (m == stamp) continue;
      m = stamp;
      if (++count >= cap) return done();
    }
  }
  return done();
}

std::size_t GvdtgPlanner::minorCap() const {
  const double cell = frontierMap().resolution();
  return static_cast<std::size_t>(std::ceil(params_.viewpoint.minor_gain_m2 / (cell * cell) - 1e-9));
}

bool GvdtgPlanner::isPocket(const Pose2& robot, Point2 stand, const GvdNode* n) const {
  const ViewpointParams& vp = params_.viewpoint;
  // An open-space node (radius r_max) touches its Unknown only at its rim: its rays reach r_max
  // farther, what the robot would see from that rim.
  const bool open = n != nullptr && n->radius_m >= params_.gvd.r_max_m - 1e-9;
  const double range = vp.minor_range_m + (open ? n->radius_m : 0.0);
  return vp.minor_gain_m2 > 0.0 && distance(robot.position(), stand) > vp.minor_grab_m &&
         visibleUnknown(stand, minorCap(), range) < vp.minor_gain_m2;
}

std::optional<Point2> GvdtgPlanner::standPoint(const GvdNode& n, bool cached) const {
  const OccupancyGrid& work = workingMap();
  const int r = static_cast<int>(std::ceil(std::min(n.radius_m, 1.5) / work.resolution()));
  if (cached) {
    const auto [it, fresh] = stand_cache_.try_emplace(n.id);
    it->second.used = cycle_;
    if (fresh) {
      const CellIndex c = work.worldToCell(n.position);
      it->second.box = CellRect{c.x, c.y, c.x + 1, c.y + 1}.united(CellRect{n.cell.x - r, n.cell.y - r, n.cell.x + r + 1, n.cell.y + r + 1});
      it->second.stand = standPoint(n, false);
    }
    return it->second.stand;
  }
  if (oracle_.passable(n.position)) return n.position;
  // The nearest passable cell of the disk, the first in row-major order among equally near
  // ones: the disk's offsets sorted by (distance, dy, dx), tried until one is passable.
  if (static_cast<std::size_t>(r) >= stand_offsets_.size()) stand_offsets_.resize(static_cast<std::size_t>(r) + 1);
  std::vector<CellIndex>& offsets = stand_offsets_[static_cast<std::size_t>(r)];
  if (offsets.empty()) {
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        if (dx * dx + dy * dy <= r * r) offsets.push_back({dx, dy});
      }
    }
    std::stable_sort(offsets.begin(), offsets.end(), [](CellIndex a, CellIndex b) {
      return a.x * a.x + a.y * a.y < b.x * b.x + b.y * b.y;
    });
  }
  for (const CellIndex& o : offsets) {
    const CellIndex c{n.cell.x + o.x, n.cell.y + o.y};
    if (work.inBounds(c) && oracle_.passable(work.cellToWorld(c))) return work.cellToWorld(c);
  }
  return std::nullopt;
}

namespace {
constexpr std::size_t kAttachNearest = 12;  // GVD nodes a stand point may attach to
}  // namespace

std::vector<topology::VertexRef> GvdtgPlanner::attachOptions(int node_id, Point2 stand) const {
  // The frontier's own topological centre and the GVD nodes nearest the stand point.
  std::vector<topology::VertexRef> options;
  const int label = clusters_.labelOf(node_id);
  if (label >= 0) options.push_back({topology::VertexType::Topo, label});
  for (const int id : nearestNodes(stand)) options.push_back({topology::VertexType::Gvd, id});
  return options;
}

const std::vector<int>& GvdtgPlanner::nearestNodes(Point2 stand) const {
  const OccupancyGrid& work = workingMap();
  const std::size_t key = work.index(work.worldToCell(stand));
  const auto it = near_cache_.find(key);
  if (it != near_cache_.end() && it->second.stand == stand) {
    it->second.used = cycle_;
    return it->second.ids;
  }
  // One more than needed: when the next one lies as far as the last, the 12 are not unique, and
  // the answer is the index's own 12-NN answer, not kept.
  std::vector<topology::Neighbour> near;
  clusters_.index().kNearest(stand, kAttachNearest + 1, near);
  if (near.size() > kAttachNearest && near[kAttachNearest].distance_sq == near[kAttachNearest - 1].distance_sq) {
    if (it != near_cache_.end()) near_cache_.erase(it);
    clusters_.index().kNearest(stand, kAttachNearest, near);
    near_scratch_.clear();
    for (const auto& nb : near) near_scratch_.push_back(nb.id);
    return near_scratch_;
  }
  if (near.size() > kAttachNearest) near.resize(kAttachNearest);
  NearEntry& e = it != near_cache_.end() ? it->second : near_cache_[key];
  e.stand = stand;
  e.ids.clear();
  for (const auto& nb : near) e.ids.push_back(nb.id);
  // With fewer than 12 nodes in the index any new node joins the answer.
  e.reach_sq = near.size() < kAttachNearest ? std::numeric_limits<double>::infinity() : near.back().distance_sq;
  e.used = cycle_;
  return e.ids;
}

void GvdtgPlanner::dropNearCache(const std::vector<GvdNode>& added, const std::vector<int>& removed, bool reset) {
  if (reset) {
    near_cache_.clear();
    return;
  }
  std::vector<int> gone = removed;
  std::sort(gone.begin(), gone.end());
  std::erase_if(near_cache_, [&](const auto& entry) {
    const NearEntry& e = entry.second;
    if (e.used < cycle_ - 1) return true;  // not asked for last cycle: its frontier is gone or moved
    for (const int id : e.ids) {
      if (std::binary_search(gone.begin(), gone.end(), id)) return true;
    }
    // A node as near as the last kept one may displace it (or tie with it): 1e-9 relative slack
    // over the index's own rounding of the squared distance.
    const double limit = e.reach_sq * (1.0 + 1e-9) + 1e-12;
    for (const GvdNode& n : added) {
      const double dx = n.position.x - e.stand.x, dy = n.position.y - e.stand.y;
      if (dx * dx + dy * dy <= limit) return true;
    }
    return false;
  });
}

std::optional<topology::VertexRef> GvdtgPlanner::tourAnchor(const topology::ShortestPathTree& tree, int node_id,
                                                             Point2 stand,
                                                             const std::vector<topology::VertexRef>& options) {
  const topology::VertexRef own{topology::VertexType::Gvd, node_id};
  if (graph_.hasVertex(own) && std::isfinite(tree.distanceTo(own)) && distance(graph_.position(own), stand) < 1e-9) {
    return own;
  }
  // The reachable option nearest the stand point by a connected straight leg: unlike the
  // route's last vertex, it does not depend on where the robot is, so tour distances between
  // stops stay put from one tick to the next.
  std::optional<topology::VertexRef> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (const topology::VertexRef& v : options) {
    if (!graph_.hasVertex(v) || !std::isfinite(tree.distanceTo(v))) continue;
    const double d = distance(graph_.position(v), stand);
    if (d < best_d && oracle_.connected(graph_.position(v), stand)) {
      best = v;
      best_d = d;
    }
  }
  return best;
}

std::optional<GvdtgPlanner::RouteEnd> GvdtgPlanner::routeEnd(const topology::ShortestPathTree& tree, int node_id,
                                                             Point2 stand,
                                                             const std::vector<topology::VertexRef>& options) {
  using topology::VertexRef;
  using topology::VertexType;
  const VertexRef own{VertexType::Gvd, node_id};
  if (graph_.hasVertex(own) && std::isfinite(tree.distanceTo(own)) && distance(graph_.position(own), stand) < 1e-9) {
    return RouteEnd{own, true};
  }
  // Attach the stand point to the reachable graph vertex that minimises route + final leg:
  // its own topological centre or one of the nearest GVD nodes, by a connected straight leg.
  std::optional<VertexRef> best;
  double best_cost = std::numeric_limits<double>::infinity();
  for (const VertexRef& v : options) {
    if (!graph_.hasVertex(v)) continue;
    const double d = tree.distanceTo(v);
    if (!std::isfinite(d)) continue;
    const double cost = d + distance(graph_.position(v), stand);
    if (cost < best_cost && oracle_.connected(graph_.position(v), stand)) {
      best = v;
      best_cost = cost;
    }
  }
  if (!best) return std::nullopt;
  return RouteEnd{*best, false};
}

std::optional<std::vector<Point2>> GvdtgPlanner::trimmedLastPath(Point2 robot, Point2 goal) {
  // Project the robot onto the last path; drop what lies behind it.
  std::size_t seg = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < last_path_.size(); ++i) {
    const Point2 a = last_path_[i];
    const Point2 b = last_path_[i + 1];
    const Point2 ab = b - a;
    const double l2 = ab.x * ab.x + ab.y * ab.y;
    const double t = l2 > 0 ? std::clamp(((robot.x - a.x) * ab.x + (robot.y - a.y) * ab.y) / l2, 0.0, 1.0) : 0.0;
    const double d = distance(robot, a + t * ab);
    if (d < best) {
      best = d;
      seg = i;
    }
  }
  if (best > 0.3) return std::nullopt;  // the robot left the path
  std::vector<Point2> out{robot};
  for (std::size_t i = seg + 1; i < last_path_.size(); ++i) out.push_back(last_path_[i]);
  out.back() = goal;
  for (std::size_t i = 1; i + 1 < out.size(); ++i) {
    if (!oracle_.connected(out[i], out[i + 1])) return std::nullopt;
  }
  // The robot is up to 0.3 m off the old path, so its leg to the next kept point is a new one.
  if (!oracle_.connected(out[0], out[1]) &&
      !diskLegClear(workingMap(), out[0], out[1], params_.explorer.robot_radius_m)) {
    return std::nullopt;
  }
  return out;
}

void GvdtgPlanner::fillDebug(Plan& plan, bool layers) const {
  DebugLayers& d = plan.debug;
  d.gvd_node_count = sampler_.size();
  d.topo_node_count = clusters_.centreCount();
  if (layers) {
    for (const GvdNode& n : sampler_.nodes()) d.gvd_nodes.push_back({n.position.x, n.position.y, n.radius_m, n.id});
    for (const topology::TopoNode& t : clusters_.topoNodes(false)) d.topo_nodes.push_back({t.position.x, t.position.y, 0.0, t.id});
    std::vector<topology::Edge> edges = graph_.edges();
    d.edges.reserve(edges.size());
    for (topology::Edge& e : edges) d.edges.push_back(std::move(e.path));  // one copy of each path, not two
  }
  for (const int id : detector_.frontiers()) {
    if (const GvdNode* n = sampler_.node(id)) d.frontiers.push_back(n->position);
  }
  d.blacklisted = selector_.blacklisted();
  const CycleTimings& t = timings_;
  d.stage_ms = {{"diff", t.diff_ms},           {"denoise", t.denoise_ms},       {"gvd", t.gvd_ms},
                {"connectivity", t.connectivity_ms}, {"clustering", t.clustering_ms}, {"graph", t.graph_ms},
                {"frontier", t.frontier_ms},   {"selection", t.selection_ms}};
}

std::vector<Point2> GvdtgPlanner::uncoveredFrontierStands(const std::vector<int>& frontier_ids, bool cached) const {
  const OccupancyGrid& work = frontierMap();
  std::vector<const GvdNode*> covering;
  for (const int id : frontier_ids) {
    if (const GvdNode* n = sampler_.node(id)) covering.push_back(n);
  }
  // The covering nodes that came or went since the last call (both lists ascending by id; a
  // node never changes under its id): a kept verdict is redone when one can reach its group.
  std::vector<const GvdNode*> changed;
  std::vector<GvdNode> now;
  now.reserve(covering.size());
  for (const GvdNode* n : covering) now.push_back(*n);
  {
    auto a = uncovered_covering_.begin();
    auto b = now.begin();
    while (a != uncovered_covering_.end() || b != now.end()) {
      if (b == now.end() || (a != uncovered_covering_.end() && a->id < b->id)) {
        changed.push_back(&*a++);
      } else if (a == uncovered_covering_.end() || b->id < a->id) {
        changed.push_back(&*b++);
      } else {
        ++a;
        ++b;
      }
    }
  }
  std::vector<Point2> stands;
  std::vector<const GvdNode*> near;
  std::vector<std::pair<double, CellIndex>> by_distance;
  for (auto& [stamp, e] : uncovered_cache_) e.used = false;
  // The groups of findFrontierGroups(work), kept up to date from the map deltas.
  const std::vector<frontier::FrontierGroup> groups =
      grid_frontiers_.groups(work, params_.explorer.uncovered_min_frontier_m);
  const std::vector<std::uint64_t>& stamps = grid_frontiers_.groupStamps();
  for (std::size_t gi = 0; gi < groups.size(); ++gi) {
    const frontier::FrontierGroup& g = groups[gi];
    auto tryStands = [&](const UncoveredEntry& e) {
      if (e.covered) return;
      for (const CellIndex& c : e.tries) {
        if (const auto esc = escapeCell(work.cellToWorld(c))) {
          stands.push_back(work.cellToWorld(*esc));
          return;
        }
      }
    };
    if (cached) {
      const auto it = uncovered_cache_.find(stamps[gi]);
      if (it != uncovered_cache_.end() &&
          std::none_of(changed.begin(), changed.end(), [&](const GvdNode* n) { return diskReachesBox(*n, it->second.lo, it->second.hi, work.resolution()); })) {
        it->second.used = true;
        tryStands(it->second);
        continue;
      }
    }
    UncoveredEntry entry;
    // Covered when most of its cells lie within (a cell of) a GVD frontier disk.
    nearCoveringNodes(g, covering, near, &entry.lo, &entry.hi);
    std::size_t covered = 0;
    for (const CellIndex& c : g.cells) {
      const Point2 p = work.cellToWorld(c);
      for (const GvdNode* n : near) {
        const double reach = n->radius_m + 2.0 * work.resolution();
        // hypot(dx, dy) >= max(|dx|, |dy|): the box test only skips disks that cannot hold p.
        if (std::abs(p.x - n->position.x) > reach || std::abs(p.y - n->position.y) > reach) continue;
        if (distance(p, n->position) <= reach) {
          ++covered;
          break;
        }
      }
    }
    entry.covered = 2 * covered >= g.cells.size();
    if (!entry.covered) {
      // Stand where the robot fits, as close to the group's centroid as possible (the distances
      // computed once; std::sort sees the same comparisons, so the order is the same): every
      // (size / 8)-th cell by distance is tried.
      by_distance.clear();
      for (const CellIndex& c : g.cells) by_distance.emplace_back(distance(work.cellToWorld(c), g.centroid), c);
      std::sort(by_distance.begin(), by_distance.end(),
                [](const auto& a, const auto& b) { return a.first < b.first; });
      const std::size_t step = std::max<std::size_t>(1, by_distance.size() / 8);
      for (std::size_t k = 0; k < by_distance.size(); k += step) entry.tries.push_back(by_distance[k].second);
    }
    tryStands(entry);
    if (cached) {
      entry.used = true;
      uncovered_cache_[stamps[gi]] = std::move(entry);
    }
  }
  if (cached) {
    std::erase_if(uncovered_cache_, [](const auto& kv) { return !kv.second.used; });  // groups gone
    uncovered_covering_ = std::move(now);
  }
  return stands;
}

void GvdtgPlanner::nearCoveringNodes(const frontier::FrontierGroup& g, const std::vector<const GvdNode*>& covering,
                                     std::vector<const GvdNode*>& near, Point2* box_lo, Point2* box_hi) const {
  // The nodes whose disk (+ 2 cells) reaches the box of the group's cell centres, in their order.
  const OccupancyGrid& work = workingMap();
  Point2 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  Point2 hi{-lo.x, -lo.y};
  for (const CellIndex& c : g.cells) {
    const Point2 p = work.cellToWorld(c);
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  }
  if (box_lo) *box_lo = lo;
  if (box_hi) *box_hi = hi;
  near.clear();
  for (const GvdNode* n : covering) {
    if (diskReachesBox(*n, lo, hi, work.resolution())) near.push_back(n);
  }
}

std::vector<double> GvdtgPlanner::tourDistances(const std::vector<TourStop>& stops,
                                                const std::vector<std::size_t>& members) {
  // Distances between stops: straight when short and connected, else through the graph between
  // their anchors plus both final legs; 1.5 x straight when a stop has no anchor or the graph
  // does not join them. The graph distances of all pairs come from one DistanceCache::distancesFrom()
  // call (one search per distinct first anchor, stopped once its targets are settled).
  const std::size_t n = members.size();
  std::vector<double> d(n * n, 0.0);
  struct Need {
    std::size_t i, j, source, target;
  };
  std::vector<Need> needs;
  std::unordered_map<std::uint32_t, std::size_t> source_of;  // anchor key -> index into sources
  std::vector<Point2> sources;
  std::vector<std::vector<topology::VertexRef>> targets;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const TourStop& a = stops[members[i]];
      const TourStop& b = stops[members[j]];
      const double e = distance(a.target, b.target);
      if (e <= kTourStraightM && oracle_.connected(a.target, b.target)) {
        d[i * n + j] = d[j * n + i] = e;
        continue;
      }
      if (!a.anchor || !b.anchor) {
        d[i * n + j] = d[j * n + i] = 1.5 * e;
        continue;
      }
      const auto [it, fresh] = source_of.emplace(topology::TopoGraph::keyOf(*a.anchor), sources.size());
      if (fresh) {
        sources.push_back(graph_.position(*a.anchor));
        targets.emplace_back();
      }
      needs.push_back({i, j, it->second, targets[it->second].size()});
      targets[it->second].push_back(*b.anchor);
    }
  }
  const std::vector<std::vector<double>> through = tour_distances_.distancesFrom(graph_, sources, targets, oracle_);
  for (const Need& nd : needs) {
    const TourStop& a = stops[members[nd.i]];
    const TourStop& b = stops[members[nd.j]];
    double v = through[nd.source][nd.target] + distance(graph_.position(*a.anchor), a.target) +
               distance(graph_.position(*b.anchor), b.target);
    if (!std::isfinite(v)) v = 1.5 * distance(a.target, b.target);
    d[nd.i * n + nd.j] = d[nd.j * n + nd.i] = v;
  }
  return d;
}

std::vector<double> GvdtgPlanner::onwardTours(const std::vector<TourStop>& stops) {
  const ViewpointParams& vp = params_.viewpoint;
  // The cheapest stops by C (blacklisted ones left out) make the tour; the others get the
  // longest member's tour, so they rank behind the members and among themselves by C.
  std::vector<std::size_t> order(stops.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return stops[a].cost < stops[b].cost; });
  // With regions, every eligible stop is a member and the limit counts regions instead.
  const bool regions = vp.tour_region_m > 0.0;
  // Deferred pockets (deferPockets()) stay out of the tour.
  const bool defer = deferPockets(stops);
  std::vector<std::size_t> members;
  for (const std::size_t i : order) {
    if ((regions || members.size() < static_cast<std::size_t>(vp.tour_max_candidates)) &&
        !selector_.isBlacklisted(stops[i].target) && !(defer && stops[i].pocket)) {
      members.push_back(i);
    }
  }
  return regions ? regionTours(stops, members) : memberTours(stops, members);
}

bool GvdtgPlanner::deferPockets(const std::vector<TourStop>& stops) const {
  auto any = [&](bool pocket) {
    return std::any_of(stops.begin(), stops.end(),
                       [&](const TourStop& s) { return s.pocket == pocket && !selector_.isBlacklisted(s.target); });
  };
  return any(true) && any(false);
}

std::vector<double> GvdtgPlanner::memberTours(const std::vector<TourStop>& stops, const std::vector<std::size_t>& members) {
  const ViewpointParams& vp = params_.viewpoint;
  std::vector<double> out(stops.size(), 0.0);
  const std::size_t n = members.size();
  if (n < 2) return out;
  const std::vector<double> d = tourDistances(stops, members);
  std::vector<double> tours;
  if (vp.tour_warm_start) {
    tour_orders_.assign(stops.size(), {});
    tours = warmStartedTours(stops, members, d);
  } else {
    tours = onwardTourLengths(d, n);
  }
  const double longest = *std::max_element(tours.begin(), tours.end());
  std::fill(out.begin(), out.end(), longest);
  for (std::size_t k = 0; k < n; ++k) out[members[k]] = tours[k];
  return out;
}

std::vector<double> GvdtgPlanner::regionTours(const std::vector<TourStop>& stops, const std::vector<std::size_t>& members) {
  // `members` are sorted by C, so a region's first member is its cheapest: its representative.
  std::vector<Point2> points;
  points.reserve(members.size());
  for (const std::size_t i : members) points.push_back(stops[i].target);
  const std::vector<std::size_t> group = regionGroups(points, params_.viewpoint.tour_region_m);
  // Regions are numbered in order of their cheapest member; the first tour_max_candidates of
  // them make the tour, the members of the others get the longest tour (as non-members do).
  const std::size_t limit = static_cast<std::size_t>(params_.viewpoint.tour_max_candidates);
  std::vector<std::size_t> reps;
  for (std::size_t k = 0; k < members.size(); ++k) {
    if (group[k] == reps.size() && reps.size() < limit) reps.push_back(members[k]);
  }
  std::vector<double> out(stops.size(), 0.0);
  if (reps.size() < 2) return out;
  const std::vector<double> tours = onwardTourLengths(tourDistances(stops, reps), reps.size());
  std::fill(out.begin(), out.end(), *std::max_element(tours.begin(), tours.end()));
  for (std::size_t k = 0; k < members.size(); ++k) {
    if (group[k] < reps.size()) out[members[k]] = tours[group[k]];
  }
  return out;
}

std::vector<double> GvdtgPlanner::warmStartedTours(const std::vector<TourStop>& stops, const std::vector<std::size_t>& members,
                                                   const std::vector<double>& d) {
  const std::size_t n = members.size();
  std::vector<std::vector<std::size_t>> orders = onwardTourOrders(d, n);
  std::vector<double> tours(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) tours[k] = openTourLength(d, n, orders[k]);
  // Match the last chosen tour's stops, in order, to the nearest unmatched member each.
  std::vector<std::size_t> warm;
  std::vector<char> taken(n, 0);
  for (const Point2 p : last_tour_) {
    std::size_t best = n;
    double best_d = params_.viewpoint.same_target_m;
    for (std::size_t k = 0; k < n; ++k) {
      const double e = distance(p, stops[members[k]].target);
      if (!taken[k] && e < best_d) {
        best = k;
        best_d = e;
      }
    }
    if (best == n) continue;
    taken[best] = 1;
    warm.push_back(best);
  }
  if (!warm.empty()) {
    const std::size_t first = warm.front();
    const double len = warmTour(d, n, warm);
    if (len < tours[first] - 1e-9) {
      tours[first] = len;
      orders[first] = std::move(warm);
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    for (const std::size_t j : orders[k]) tour_orders_[members[k]].push_back(stops[members[j]].target);
  }
  return tours;
}

std::optional<Plan> GvdtgPlanner::gridFallback(const Pose2& robot) {
  if (!params_.explorer.grid_fallback) return std::nullopt;
  Plan p = fallback_->planner.plan(PlanRequest{workingMap(), robot, 0.0});
  p.reason = "grid fallback: " + p.reason;
  return p;
}

Plan GvdtgPlanner::selectTarget(const Pose2& robot) {
  Plan plan;
  const std::vector<int>& frontier_ids = detector_.frontiers();
  const std::optional<CellIndex> src_cell = escapeCell(robot.position());
  const OccupancyGrid& work = workingMap();

  struct Scored {
    TargetCost cost;
    std::vector<Point2> route;
    std::optional<topology::VertexRef> anchor;  // last graph vertex of a graph route to the target
    std::optional<RouteEnd> end;                // a graph route's end; `route` is then built for the pick only
    bool pocket = false;                        // deferred, see ViewpointParams::minor_gain_m2
  };
  std::vector<Scored> scored;
  std::vector<Point2> unreachable;
  int skipped_visited = 0;
  int skipped_pockets = 0;
  Point2 src;
  topology::ShortestPathTree tree;
  std::optional<RouteMemo> routes;  // of `tree`
  // The points of a graph route to `stand`, in order: the robot when it plans from an escape
  // cell, the tree's route to the end vertex, then `stand` unless the route ends on it. Returns
  // the route's topological centres.
  auto walkRoute = [&](const RouteEnd& end, Point2 stand, auto&& f) {
    if (src != robot.position()) f(robot.position());
    const int topo = graph_.forEachPathPoint(tree, end.vertex, f);
    if (!end.own) f(stand);
    return topo;
  };
  if (!frontier_ids.empty() && src_cell) {
    src = *src_cell == work.worldToCell(robot.position()) ? robot.position() : work.cellToWorld(*src_cell);
    tree = graph_.shortestPaths(src, oracle_);
    routes.emplace(graph_, tree, robot.position(), src);
    // A target the robot stands at is visited (recorded once per point: a robot parked at a
    // frontier used to add it every cycle); one near a visited point is not a target again.
    auto visited = [&](Point2 target) {
      if (distance(robot.position(), target) < params_.explorer.reached_m) {
        if (std::find(visited_.begin(), visited_.end(), target) == visited_.end()) visited_.push_back(target);
        return true;
      }
      return std::any_of(visited_.begin(), visited_.end(),
                         [&](Point2 v) { return distance(v, target) < params_.explorer.reached_m; });
    };
    // The paper's cost of going to `stand`: direct when the oracle connects it to the robot, else
    // by the topological graph (`node_id` = the frontier's GVD node, -1 for a grid frontier, whose
    // D_e is then the final leg). Nothing when the graph does not reach it.
    auto costed = [&](Point2 stand, int node_id) -> std::optional<Scored> {
      Scored sc;
      sc.cost.target = stand;
      sc.cost.node_id = node_id;
      if (oracle_.connected(src, stand)) {
        sc.cost.direct = true;
        sc.cost.d_t = distance(robot.position(), stand);
        sc.cost.theta_t = headingChange(robot, stand);
        sc.route = {robot.position(), stand};
        if (src != robot.position()) sc.route.insert(sc.route.begin() + 1, src);
        if (params_.viewpoint.tour) sc.anchor = tourAnchor(tree, node_id, stand, attachOptions(node_id, stand));
        return sc;
      }
      const std::vector<topology::VertexRef> options = attachOptions(node_id, stand);
      sc.end = routeEnd(tree, node_id, stand, options);
      if (!sc.end) return std::nullopt;
      if (params_.viewpoint.tour) sc.anchor = tourAnchor(tree, node_id, stand, options);
      // The route's length, last leg and heading point, summed point by point as over the
      // built polyline (the same additions in the same order; walkRoute() with the memo's
      // summary of the route to the end vertex).
      const RouteMemo::State& to_end = routes->to(sc.end->vertex);
      RouteSummary sum = to_end.sum;
      if (!sc.end->own) sum(stand);
      sc.cost.n = to_end.topo;
      sc.cost.t = sum.length_m;
      if (node_id < 0) {
        sc.cost.d_e = sum.points >= 2 ? distance(sum.before_last, stand) : 0.0;
      } else {
        Point2 centre;
        CellIndex centre_cell;
        const int label = clusters_.labelOf(node_id);
        sc.cost.d_e = label >= 0 && clusters_.centre(label, centre, centre_cell) ? distance(centre, stand) : 0.0;
      }
      sc.cost.theta_t = headingChange(robot, sum.heading.value_or(sum.last));
      return sc;
    };
    // Every frontier node, then every uncovered grid frontier: where the robot would stand and
    // whether it is a pocket.
    struct Candidate {
      Point2 stand;
      int node_id;
      const GvdNode* node;
      Point2 where;  // reported when unreachable
      bool pocket;
      std::optional<Scored> scored;
      bool tried;  // costed, or without a stand point
    };
    std::vector<Candidate> candidates;
    for (const int id : frontier_ids) {
      const GvdNode* n = sampler_.node(id);
      if (!n) continue;
      if (visited(n->position)) {
        ++skipped_visited;
        continue;
      }
      // A frontier node's centre often lies within the robot's clearance of the unknown it
      // touches; the robot then aims at the nearest cell of the disk it can stand on.
      const std::optional<Point2> stand = standPoint(*n, true);
      if (stand) {
        candidates.push_back({*stand, id, n, n->position, isPocket(robot, *stand, n), std::nullopt, false});
      } else {
        candidates.push_back({n->position, id, n, n->position, false, std::nullopt, true});  // unreachable
      }
    }
    if (params_.explorer.uncovered_frontiers) {
      for (const Point2 stand : uncoveredFrontierStands(frontier_ids)) {
        if (visited(stand)) {
          ++skipped_visited;
          continue;
        }
        candidates.push_back({stand, -1, nullptr, stand, isPocket(robot, stand, nullptr), std::nullopt, false});
      }
    }
    auto cost = [&](Candidate& c) {
      if (c.tried) return;
      c.tried = true;
      c.scored = costed(c.stand, c.node_id);
      if (!c.scored) return;
      if (params_.viewpoint.gain_weight > 0.0) c.scored->cost.unknown_m2 = targetGain(c.stand, c.node);
      evaluateCost(c.scored->cost, params_.viewpoint);
      c.scored->pocket = c.pocket;
    };
    auto eligible = [&](const Candidate& c) { return c.scored && !selector_.isBlacklisted(c.stand); };
    // Deferred pockets need no route. They stay out of the tour and rank behind every other
    // candidate (the penalty below), and only the switching test reads a pocket's cost, when
    // it continues the current target. So the others and the pockets near the current target
    // are costed first. If no pocket among them is eligible and six others are (the choice and
    // its five runners-up), the pockets are costed only until one is eligible: the deferral
    // holds, and the choice, its runners-up and the tour are those of costing them all.
    const std::optional<Point2> current = selector_.current();
    bool continuing_pocket = false;
    std::size_t others = 0;
    for (Candidate& c : candidates) {
      const bool near_current = current && distance(c.stand, *current) < params_.viewpoint.same_target_m;
      if (c.pocket && !near_current) continue;
      cost(c);
      if (eligible(c) && c.pocket) continuing_pocket = true;
      if (eligible(c) && !c.pocket) ++others;
    }
    const bool skip = !params_.viewpoint.route_pockets && !continuing_pocket && others >= 6;
    bool deferral_shown = false;
    for (Candidate& c : candidates) {
      if (skip && deferral_shown) {
        if (!c.tried) ++skipped_pockets;
        continue;
      }
      cost(c);
      deferral_shown = deferral_shown || (c.pocket && eligible(c));
    }
    for (Candidate& c : candidates) {
      if (!c.tried) continue;
      if (c.scored) {
        scored.push_back(std::move(*c.scored));
      } else {
        unreachable.push_back(c.where);
      }
    }
  } else if (!frontier_ids.empty()) {
    for (const int id : frontier_ids) {
      if (const GvdNode* n = sampler_.node(id)) unreachable.push_back(n->position);
    }
  }

  tour_orders_.clear();
  if (params_.viewpoint.tour && scored.size() >= 2) {
    std::vector<TourStop> stops;
    stops.reserve(scored.size());
    for (const Scored& sc : scored) stops.push_back({sc.cost.target, sc.anchor, sc.cost.total, sc.pocket});
    const std::vector<double> tour = onwardTours(stops);
    for (std::size_t i = 0; i < scored.size(); ++i) {
      scored[i].cost.tour_m = tour[i];
      scored[i].cost.total += params_.viewpoint.tour_weight * tour[i];
    }
  }
  if (params_.viewpoint.minor_gain_m2 > 0.0) {
    // Deferred pockets rank behind every other candidate: a penalty above every total.
    std::vector<TourStop> stops;
    double penalty = 0.0;
    for (const Scored& sc : scored) {
      stops.push_back({sc.cost.target, sc.anchor, sc.cost.total, sc.pocket});
      penalty = std::max(penalty, sc.cost.total + 1.0);
    }
    if (deferPockets(stops)) {
      for (Scored& sc : scored) {
        if (sc.pocket) sc.cost.total += penalty;
      }
    }
  }
  std::vector<TargetCost> costs;
  costs.reserve(scored.size());
  for (const auto& s : scored) costs.push_back(s.cost);
  const std::optional<std::size_t> pick = selector_.choose(costs);
  last_tour_.clear();
  if (pick && params_.viewpoint.tour && *pick < tour_orders_.size()) last_tour_ = tour_orders_[*pick];
  const std::string tally = " [" + std::to_string(frontier_ids.size()) + " GVD frontiers: " +
                            std::to_string(scored.size()) + " costed, " + std::to_string(unreachable.size()) +
                            " unreachable, " + std::to_string(skipped_visited) + " visited" +
                            (skipped_pockets > 0 ? ", " + std::to_string(skipped_pockets) + " deferred pockets not costed]" : "]");
  if (!pick) {
    last_path_.clear();
    if (auto fb = gridFallback(robot)) {
      fb->reason += tally;
      if (fb->status == PlanStatus::Stuck) {
        fb->unreachable_frontiers.insert(fb->unreachable_frontiers.end(), unreachable.begin(), unreachable.end());
      }
      return *fb;
    }
    if (frontier_ids.empty()) {
      plan.status = PlanStatus::Done;
      plan.reason = "no frontier left";
    } else {
      plan.status = PlanStatus::Stuck;
      plan.reason = std::to_string(frontier_ids.size()) + " frontier(s), none reachable";
      plan.unreachable_frontiers = unreachable;
    }
    return plan;
  }
  plan.status = PlanStatus::Goal;
  plan.goal = scored[*pick].cost.target;
  // Continuing the same target: keep the path the robot is already following while it is still
  // collision-free, so that re-planning every tick does not make the heading flicker.
  std::optional<std::vector<Point2>> kept;
  if (!last_path_.empty() && distance(last_path_.back(), plan.goal) < params_.viewpoint.same_target_m) {
    kept = trimmedLastPath(robot.position(), plan.goal);
  }
  if (!kept && scored[*pick].end) {
    walkRoute(*scored[*pick].end, plan.goal, [&](Point2 p) { scored[*pick].route.push_back(p); });
  }
  plan.path = kept ? *kept : refinePath(scored[*pick].route);
  last_path_ = plan.path;
  plan.reason = std::string(scored[*pick].cost.direct ? "direct frontier" : "frontier via topological graph") + tally;
  plan.debug.chosen = scored[*pick].cost;
  std::vector<std::size_t> order(scored.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return costs[a].total < costs[b].total; });
  for (const std::size_t i : order) {
    if (i != *pick && plan.debug.runners_up.size() < 5) plan.debug.runners_up.push_back(costs[i]);
  }
  return plan;
}

Plan GvdtgPlanner::plan(const PlanRequest& request) {
  updateStages(request.map, request.robot, request.changed);
  const auto t = Clock::now();
  Plan p = selectTarget(request.robot);
  timings_.selection_ms = msSince(t);
  timings_.total_ms += timings_.selection_ms;
  fillDebug(p, request.debug_layers);
  return p;
}

}  // namespace gvdtg::planner
