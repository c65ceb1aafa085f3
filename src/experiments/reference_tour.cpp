// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/experiments/reference_tour.hpp"

#include <algorithm>
#include <cmath>
#include <queue>
#include <sstream>
#include <string>
#include <utility>

#include "gvdtg/common/error.hpp"
#include "gvdtg/common/motion_model.hpp"
#include "gvdtg/common/worker_pool.hpp"
#include "gvdtg/grid/grid_algorithms.hpp"
#include "gvdtg/grid/ray_traversal.hpp"
#include "gvdtg/sim/world.hpp"

namespace gvdtg::experiments {
namespace {

void require(bool ok, const char* field, double value, const char* expected) {
  requireParam(ok, "ReferenceTourParams", field, value, expected);
}

bool finite(double v) {
  return std::isfinite(v);
}

}  // namespace

void ReferenceTourParams::validate() const {
  require(finite(spacing_m) && spacing_m > 0.0, "spacing_m", spacing_m, "finite and > 0");
  require(max_candidates > 0, "max_candidates", static_cast<double>(max_candidates), "> 0");
  require(finite(exact_leg_m) && exact_leg_m > 0.0, "exact_leg_m", exact_leg_m, "finite and > 0");
  require(threads >= 1, "threads", threads, ">= 1");
  require(finite(coverage_target) && coverage_target > 0.0 && coverage_target <= 1.0, "coverage_target",
          coverage_target, "in (0, 1]");
  require(finite(robot_radius_m) && robot_radius_m > 0.0, "robot_radius_m", robot_radius_m, "finite and > 0");
  require(finite(clearance_m) && clearance_m >= 0.0, "clearance_m", clearance_m, "finite and >= 0");
  require(finite(range_min_m) && range_min_m >= 0.0, "range_min_m", range_min_m, "finite and >= 0");
  require(finite(range_max_m) && range_max_m > range_min_m, "range_max_m", range_max_m, "finite and > range_min_m");
  require(finite(angular_step_rad) && angular_step_rad > 0.0 && angular_step_rad <= M_PI, "angular_step_rad",
          angular_step_rad, "in (0, pi]");
  require(finite(v_max_mps) && v_max_mps > 0.0, "v_max_mps", v_max_mps, "finite and > 0");
  require(finite(omega_max_radps) && omega_max_radps > 0.0, "omega_max_radps", omega_max_radps, "finite and > 0");
}

namespace {

// Reusable dedupe stamps for visibility sets: a cell is in the current set when its stamp = id.
struct VisScratch {
  std::vector<std::uint32_t> stamp;
  std::uint32_t id = 0;
};

std::vector<std::uint32_t> visibleCellsWith(const OccupancyGrid& gt, Point2 p, const std::vector<std::uint8_t>& counted,
                                            const ReferenceTourParams& params, VisScratch& scratch) {
  if (scratch.stamp.size() != gt.size()) {
    scratch.stamp.assign(gt.size(), 0);
    scratch.id = 0;
  }
  if (++scratch.id == 0) {  // wrapped: reset
    std::fill(scratch.stamp.begin(), scratch.stamp.end(), 0);
    scratch.id = 1;
  }
  const std::uint32_t id = scratch.id;
  const std::size_t beams = static_cast<std::size_t>(std::floor(2.0 * M_PI / params.angular_step_rad + 1e-9));
  std::vector<std::uint32_t> out;
  std::vector<std::uint32_t> beam;
  for (std::size_t b = 0; b < beams; ++b) {
    const double angle = -M_PI + static_cast<double>(b) * params.angular_step_rad;
    beam.clear();
    bool dropped = false;
    traverseRay(gt, p, angle, params.range_max_m, [&](int x, int y, double t_enter, double, bool) {
      if (sim::blocksGroundTruth(gt, x, y)) {
        dropped = t_enter < params.range_min_m;
        return false;
      }
      const std::size_t i = gt.index(x, y);
      if (counted[i]) beam.push_back(static_cast<std::uint32_t>(i));
      return true;
    });
    if (dropped) continue;
    for (const std::uint32_t i : beam) {
      if (scratch.stamp[i] == id) continue;
      scratch.stamp[i] = id;
      out.push_back(i);
    }
  }
  return out;  // in beam order; duplicate-free
}

}  // namespace

std::vector<std::uint32_t> visibleCells(const OccupancyGrid& gt, Point2 p, const std::vector<std::uint8_t>& counted,
                                        const ReferenceTourParams& params) {
  VisScratch scratch;
  std::vector<std::uint32_t> out = visibleCellsWith(gt, p, counted, params, scratch);
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::size_t> greedySetCover(const std::vector<std::vector<std::uint32_t>>& sets,
                                        std::vector<std::uint8_t>& covered, std::size_t target_count) {
  return greedySetCover(
      sets.size(), [&sets](std::size_t s) { return sets[s]; }, covered, target_count);
}

namespace {

std::size_t gainOver(const std::vector<std::uint32_t>& set, const std::vector<std::uint8_t>& covered) {
  std::size_t g = 0;
  for (const std::uint32_t e : set) g += covered[e] ? 0 : 1;
  return g;
}

}  // namespace

std::vector<std::size_t> greedySetCover(std::size_t set_count, const SetOf& set_of, std::vector<std::uint8_t>& covered,
                                        std::size_t target_count) {
  std::vector<std::size_t> gains(set_count);
  for (std::size_t s = 0; s < set_count; ++s) gains[s] = gainOver(set_of(s), covered);
  return greedySetCover(gains, set_of, covered, target_count);
}

std::vector<std::size_t> greedySetCover(const std::vector<std::size_t>& gains, const SetOf& set_of,
                                        std::vector<std::uint8_t>& covered, std::size_t target_count) {
  std::size_t count = static_cast<std::size_t>(std::count(covered.begin(), covered.end(), std::uint8_t{1}));
  std::vector<std::uint32_t> current;
  auto gainOf = [&](std::size_t s) {
    current = set_of(s);
    return gainOver(current, covered);
  };
  // Lazy greedy: queued gains are upper bounds (gains only shrink); order (gain desc, index asc).
  using Entry = std::pair<std::size_t, std::size_t>;  // gain, index
  auto worse = [](const Entry& a, const Entry& b) {
    return a.first != b.first ? a.first < b.first : a.second > b.second;
  };
  std::priority_queue<Entry, std::vector<Entry>, decltype(worse)> queue(worse);
  for (std::size_t s = 0; s < gains.size(); ++s) {
    if (gains[s] > 0) queue.push({gains[s], s});
  }
  std::vector<std::size_t> picks;
  while (count < target_count && !queue.empty()) {
    const Entry top = queue.top();
    queue.pop();
    const std::size_t g = gainOf(top.second);
    if (g == 0) continue;
    if (g < top.first) {
      queue.push({g, top.second});
      continue;
    }
    picks.push_back(top.second);
    for (const std::uint32_t e : current) {
      if (!covered[e]) {
        covered[e] = 1;
        ++count;
      }
    }
  }
  return picks;
}

std::vector<std::size_t> nearestNeighbourTour(const std::vector<double>& d, std::size_t n) {
  std::vector<std::size_t> tour;
  if (n == 0) return tour;
  std::vector<std::uint8_t> used(n, 0);
  tour.push_back(0);
  used[0] = 1;
  for (std::size_t k = 1; k < n; ++k) {
    const std::size_t cur = tour.back();
    std::size_t best = n;
    for (std::size_t j = 0; j < n; ++j) {
      if (used[j]) continue;
      if (best == n || d[cur * n + j] < d[cur * n + best]) best = j;
    }
    used[best] = 1;
    tour.push_back(best);
  }
  return tour;
}

void twoOpt(const std::vector<double>& d, std::size_t n, std::vector<std::size_t>& t) {
  const std::size_t m = t.size();
  if (m < 3) return;
  auto dist = [&](std::size_t a, std::size_t b) { return d[t[a] * n + t[b]]; };
  bool improved = true;
  while (improved) {
    improved = false;
    for (std::size_t i = 1; i + 1 < m; ++i) {
      for (std::size_t j = i + 1; j < m; ++j) {
        double delta = dist(i - 1, j) - dist(i - 1, i);
        if (j + 1 < m) delta += dist(i, j + 1) - dist(j, j + 1);
        if (delta < -1e-9) {
          std::reverse(t.begin() + static_cast<std::ptrdiff_t>(i), t.begin() + static_cast<std::ptrdiff_t>(j) + 1);
          improved = true;
        }
      }
    }
  }
}

double tourLength(const std::vector<double>& d, std::size_t n, const std::vector<std::size_t>& tour) {
  double len = 0.0;
  for (std::size_t k = 1; k < tour.size(); ++k) len += d[tour[k - 1] * n + tour[k]];
  return len;
}

namespace {

// Lattice cells every `spacing_m` of the component `label`, the lattice coarser by whole cells
// until it holds at most max_candidates; sets the spacing used.
std::vector<CellIndex> latticeCandidates(const OccupancyGrid& gt, const std::vector<int>& labels, int label,
                                         const ReferenceTourParams& params, double& spacing_m) {
  const auto lattice = [&](int step) {
    std::vector<CellIndex> c;
    for (int y = step / 2; y < gt.height(); y += step)
      for (int x = step / 2; x < gt.width(); x += step)
        if (labels[gt.index(x, y)] == label) c.push_back({x, y});
    return c;
  };
  int step = std::max(1, static_cast<int>(std::lround(params.spacing_m / gt.resolution())));
  std::vector<CellIndex> cand = lattice(step);
  while (cand.size() > params.max_candidates) {
    const double grow = std::sqrt(static_cast<double>(cand.size()) / static_cast<double>(params.max_candidates));
    step = std::max(step + 1, static_cast<int>(std::ceil(step * grow)));
    cand = lattice(step);
  }
  spacing_m = step * gt.resolution();
  return cand;
}

// The greedy cover's picks (indices into `cand`) and the share of `counted` they and the start
// scan see.
std::vector<std::size_t> coverPicks(const OccupancyGrid& gt, const std::vector<CellIndex>& cand, Point2 start,
                                    const std::vector<std::uint8_t>& counted, std::size_t counted_cells,
                                    const ReferenceTourParams& params, WorkerPool& pool, double& coverage) {
  // Visibility sets are recomputed on demand (lazy greedy needs few re-evaluations) instead of
  // being held: all of them would take ~0.6 GB on a 400×400 map.
  std::vector<VisScratch> scratch(static_cast<std::size_t>(pool.size()));
  const SetOf set_of = [&](std::size_t i) {
    return visibleCellsWith(gt, gt.cellToWorld(cand[i]), counted, params, scratch[0]);
  };
  std::vector<std::uint8_t> covered(gt.size(), 0);
  if (params.count_start_scan)
    for (const std::uint32_t e : visibleCellsWith(gt, start, counted, params, scratch[0])) covered[e] = 1;
  const auto target =
      static_cast<std::size_t>(std::ceil(params.coverage_target * static_cast<double>(counted_cells) - 1e-9));
  // The first scan of every candidate is most of the work: made in parallel.
  std::vector<std::size_t> gains(cand.size());
  pool.forEach(cand.size(), 64, [&](std::size_t i, int w) {
    std::size_t g = 0;
    for (const std::uint32_t e : visibleCellsWith(gt, gt.cellToWorld(cand[i]), counted, params, scratch[w]))
      g += covered[e] ? 0 : 1;
    gains[i] = g;
  });
  const std::vector<std::size_t> picks = greedySetCover(gains, set_of, covered, target);
  std::size_t seen = 0;
  for (std::size_t i = 0; i < covered.size(); ++i) seen += covered[i] && counted[i] ? 1 : 0;
  coverage = static_cast<double>(seen) / static_cast<double>(counted_cells);
  return picks;
}

// Distance matrix over `verts` [m] (grid path distances on the inflated map, symmetrised),
// searched to exact_leg_m: beyond it, max(exact_leg_m, octile distance), a lower bound. A tour is
// made of short legs; the long ones only need to look long. Counts the estimated pairs.
std::vector<double> legDistances(const OccupancyGrid& gt, const std::vector<CellIndex>& verts, const Passable& passable,
                                 const ReferenceTourParams& params, WorkerPool& pool, std::size_t& estimated_pairs) {
  const std::size_t n = verts.size();
  std::vector<double> d(n * n, 0.0);
  std::vector<DistanceFieldWorkspace> fields(static_cast<std::size_t>(pool.size()));
  std::vector<std::size_t> estimated(static_cast<std::size_t>(pool.size()), 0);
  const double reach_cells = params.exact_leg_m / gt.resolution();
  pool.forEach(n > 0 ? n - 1 : 0, 1, [&](std::size_t a, int w) {
    distanceField(gt, verts[a], passable, reach_cells, fields[w]);
    for (std::size_t b = a + 1; b < n; ++b) {
      double v = fields[w].at(gt.index(verts[b]));
      if (!std::isfinite(v) || v > reach_cells) {
        const double dx = std::abs(verts[a].x - verts[b].x), dy = std::abs(verts[a].y - verts[b].y);
        v = std::max(reach_cells, std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy));
        ++estimated[w];
      }
      d[a * n + b] = v * gt.resolution();
      d[b * n + a] = d[a * n + b];
    }
  });
  estimated_pairs = 0;
  for (const std::size_t e : estimated) estimated_pairs += e;
  return d;
}

}  // namespace

ReferenceTour computeReferenceTour(const OccupancyGrid& gt, const Pose2& start, const ReferenceTourParams& params) {
  params.validate();
  const CellIndex sc = gt.worldToCell(start.position());
  if (!gt.inBounds(sc)) {
    std::ostringstream os;
    os << "computeReferenceTour(): the start (" << start.x << ", " << start.y << ") lies outside the map";
    throw InvalidParamsError(os.str());
  }
  ReferenceTour r;
  const std::vector<std::uint8_t> counted = sim::reachableFreeCells(gt, start.position(), params.robot_radius_m);
  r.reachable_cells = static_cast<std::size_t>(std::count(counted.begin(), counted.end(), std::uint8_t{1}));
  if (r.reachable_cells == 0)
    throw InvalidParamsError("computeReferenceTour(): no free cell is reachable from the start");

  const std::vector<std::uint8_t> blocked = inflate(gt, params.robot_radius_m + params.clearance_m, true);
  const Passable passable = passableFromMask(gt, blocked);
  if (!passable(sc.x, sc.y)) {
    std::ostringstream os;
    os << "computeReferenceTour(): the start (" << start.x << ", " << start.y << ") is closer than radius + clearance ("
       << params.robot_radius_m + params.clearance_m << " m) to an obstacle";
    throw InvalidParamsError(os.str());
  }
  const std::vector<int> labels = labelComponents(gt, passable);
  const std::vector<CellIndex> cand = latticeCandidates(gt, labels, labels[gt.index(sc)], params, r.spacing_m);
  r.candidates = cand.size();
  WorkerPool pool(params.threads);
  const std::vector<std::size_t> picks =
      coverPicks(gt, cand, start.position(), counted, r.reachable_cells, params, pool, r.coverage);

  std::vector<CellIndex> verts{sc};
  for (const std::size_t p : picks) verts.push_back(cand[p]);
  const std::vector<double> d = legDistances(gt, verts, passable, params, pool, r.estimated_pairs);
  std::vector<std::size_t> tour = nearestNeighbourTour(d, verts.size());
  twoOpt(d, verts.size(), tour);

  // The driven polyline: shortcut grid path of every leg.
  r.polyline.push_back(start.position());
  for (std::size_t k = 1; k < tour.size(); ++k) {
    const GridPath leg = aStar(gt, verts[tour[k - 1]], verts[tour[k]], passable);
    r.grid_length_m += leg.length_cells * gt.resolution();  // exact, where `d` may hold estimates
    const std::vector<CellIndex> cut = shortcutPath(leg.cells, passable);
    for (std::size_t c = 1; c < cut.size(); ++c) r.polyline.push_back(gt.cellToWorld(cut[c]));
    r.viewpoints.push_back(gt.cellToWorld(verts[tour[k]]));
  }
  const PathTime time = pathTime(r.polyline, start.yaw, {params.v_max_mps, params.omega_max_radps});
  r.tour_length_m = time.length_m;
  r.turn_rad = time.turn_rad;
  r.tour_time_s = time.total_s();
  return r;
}

}  // namespace gvdtg::experiments
