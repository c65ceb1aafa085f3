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

std::vector<std::size_t> greedySetCover(std::size_t set_count, const SetOf& set_of, std::vector<std::uint8_t>& covered,
                                        std::size_t target_count) {
  std::size_t count = static_cast<std::size_t>(std::count(covered.begin(), covered.end(), std::uint8_t{1}));
  std::vector<std::uint32_t> current;
  auto gainOf = [&](std::size_t s) {
    current = set_of(s);
    std::size_t g = 0;
    for (const std::uint32_t e : current) g += covered[e] ? 0 : 1;
    return g;
  };
  // Lazy greedy: queued gains are upper bounds (gains only shrink); order (gain desc, index asc).
  using Entry = std::pair<std::size_t, std::size_t>;  // gain, index
  auto worse = [](const Entry& a, const Entry& b) {
    return a.first != b.first ? a.first < b.first : a.second > b.second;
  };
  std::priority_queue<Entry, std::vector<Entry>, decltype(worse)> queue(worse);
  for (std::size_t s = 0; s < set_count; ++s) {
    const std::size_t g = gainOf(s);
    if (g > 0) queue.push({g, s});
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
  const int start_label = labels[gt.index(sc)];

  // Candidates on the lattice, in the start's component.
  const int step = std::max(1, static_cast<int>(std::lround(params.spacing_m / gt.resolution())));
  std::vector<CellIndex> cand;
  for (int y = step / 2; y < gt.height(); y += step)
    for (int x = step / 2; x < gt.width(); x += step)
      if (labels[gt.index(x, y)] == start_label) cand.push_back({x, y});
  r.candidates = cand.size();
  // Visibility sets are recomputed on demand (lazy greedy needs few re-evaluations) instead of
  // being held: all of them would take ~0.6 GB on a 400×400 map.
  VisScratch scratch;
  const SetOf set_of = [&](std::size_t i) {
    return visibleCellsWith(gt, gt.cellToWorld(cand[i]), counted, params, scratch);
  };

  std::vector<std::uint8_t> covered(gt.size(), 0);
  if (params.count_start_scan)
    for (const std::uint32_t e : visibleCellsWith(gt, start.position(), counted, params, scratch)) covered[e] = 1;
  const auto target =
      static_cast<std::size_t>(std::ceil(params.coverage_target * static_cast<double>(r.reachable_cells) - 1e-9));
  const std::vector<std::size_t> picks = greedySetCover(cand.size(), set_of, covered, target);
  std::size_t seen = 0;
  for (std::size_t i = 0; i < covered.size(); ++i) seen += covered[i] && counted[i] ? 1 : 0;
  r.coverage = static_cast<double>(seen) / static_cast<double>(r.reachable_cells);

  // Distance matrix over start + picks (grid path distances on the inflated map, symmetrised).
  std::vector<CellIndex> verts{sc};
  for (const std::size_t p : picks) verts.push_back(cand[p]);
  const std::size_t n = verts.size();
  std::vector<double> d(n * n, 0.0);
  for (std::size_t a = 0; a + 1 < n; ++a) {
    const std::vector<float> field = distanceField(gt, verts[a], passable);
    for (std::size_t b = a + 1; b < n; ++b) {
      const double v = static_cast<double>(field[gt.index(verts[b])]) * gt.resolution();
      d[a * n + b] = v;
      d[b * n + a] = v;
    }
  }
  std::vector<std::size_t> tour = nearestNeighbourTour(d, n);
  twoOpt(d, n, tour);
  r.grid_length_m = tourLength(d, n, tour);

  // The driven polyline: shortcut grid path of every leg.
  r.polyline.push_back(start.position());
  for (std::size_t k = 1; k < tour.size(); ++k) {
    const GridPath leg = aStar(gt, verts[tour[k - 1]], verts[tour[k]], passable);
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
