// SPDX-License-Identifier: BSD-3-Clause
#include "planner/internal/path_refinement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "gvdtg/grid/footprint.hpp"
#include "gvdtg/grid/grid_algorithms.hpp"

namespace gvdtg::planner::internal {
namespace {

// String pulling: from each kept point jump to the farthest later point in straight sight
// (robot disk), so graph detours and the attach leg do not make the robot zig-zag or turn back.
std::vector<Point2> pulled(const std::vector<Point2>& path, topology::ConnectivityOracle& oracle) {
  std::vector<Point2> out{path.front()};
  std::size_t i = 0;
  while (i + 1 < path.size()) {
    std::size_t next = i + 1;
    for (std::size_t j = path.size() - 1; j > i + 1; --j) {
      if (oracle.connected(path[i], path[j])) {
        next = j;
        break;
      }
    }
    out.push_back(path[next]);
    i = next;
  }
  return out;
}

double pathLength(const std::vector<Point2>& path, std::size_t upto) {
  double len = 0.0;
  for (std::size_t i = 0; i < upto && i + 1 < path.size(); ++i) len += distance(path[i], path[i + 1]);
  return len;
}

// The route enters the graph at the node nearest the robot, which often lies behind it (the robot
// has driven past it): the pulled path then doubles back, and the robot turns on the spot twice
// for nothing. The first kStartRepairM of the path are planned again on the grid, and the grid
// path replaces them when it is shorter by more than kStartRepairGainM.
constexpr double kStartRepairM = 3.0;
constexpr double kStartRepairGainM = 0.1;

std::vector<Point2> repairedStart(std::vector<Point2> path, const OccupancyGrid& work,
                                  topology::ConnectivityOracle& oracle,
                                  const std::function<std::optional<CellIndex>(Point2)>& escape) {
  if (path.size() < 3) return path;
  // The anchor: the first vertex at least kStartRepairM along the path, else the goal.
  std::size_t anchor = 1;
  double along = distance(path[0], path[1]);
  while (anchor + 1 < path.size() && along < kStartRepairM) {
    along += distance(path[anchor], path[anchor + 1]);
    ++anchor;
  }
  const Passable passable = oracle.passablePredicate();
  CellIndex start = work.worldToCell(path.front());
  std::vector<Point2> head{path.front()};
  if (!oracle.passable(start)) {
    const auto e = escape(path.front());
    if (!e) return path;
    start = *e;
    head.push_back(work.cellToWorld(start));
  }
  const GridPath gp = bidirectionalAStar(work, start, work.worldToCell(path[anchor]), passable);
  if (!gp.found()) return path;
  const std::vector<CellIndex> cells = shortcutPath(gp.cells, passable);
  for (std::size_t k = 1; k + 1 < cells.size(); ++k) head.push_back(work.cellToWorld(cells[k]));
  head.push_back(path[anchor]);
  if (pathLength(head, head.size()) > pathLength(path, anchor) - kStartRepairGainM) return path;
  head.insert(head.end(), path.begin() + static_cast<std::ptrdiff_t>(anchor) + 1, path.end());
  return head;
}

}  // namespace

std::vector<Point2> refinePath(std::vector<Point2> path, const OccupancyGrid& work,
                               topology::ConnectivityOracle& oracle, double robot_radius_m,
                               const std::function<std::optional<CellIndex>(Point2)>& escape) {
  if (path.size() < 2) return path;
  path = pulled(path, oracle);
  const Passable passable = oracle.passablePredicate();
  std::vector<Point2> out{path.front()};
  for (std::size_t i = 1; i < path.size(); ++i) {
    Point2 a = out.back();
    const Point2 b = path[i];
    if (oracle.connected(a, b)) {
      out.push_back(b);
      continue;
    }
    if (i == 1) {
      // The robot may stand inside the inflation band, where the oracle refuses every line: the
      // leg stands when the bare disk along it is clear, else the robot first steps out of the band.
      if (diskLegClear(work, a, b, robot_radius_m)) {
        out.push_back(b);
        continue;
      }
      if (const auto e = escape(a)) {
        const Point2 out_of_band = work.cellToWorld(*e);
        if (distance(out_of_band, a) > 1e-9) out.push_back(out_of_band);
        a = out_of_band;
        if (oracle.connected(a, b)) {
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
  return repairedStart(std::move(out), work, oracle, escape);
}

std::optional<std::vector<Point2>> trimmedLastPath(const std::vector<Point2>& last_path, Point2 robot, Point2 goal,
                                                   const OccupancyGrid& work, topology::ConnectivityOracle& oracle,
                                                   double robot_radius_m) {
  // Project the robot onto the last path; drop what lies behind it.
  std::size_t seg = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < last_path.size(); ++i) {
    const Point2 a = last_path[i];
    const Point2 b = last_path[i + 1];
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
  for (std::size_t i = seg + 1; i < last_path.size(); ++i) out.push_back(last_path[i]);
  out.back() = goal;
  for (std::size_t i = 1; i + 1 < out.size(); ++i) {
    if (!oracle.connected(out[i], out[i + 1])) return std::nullopt;
  }
  // The robot is up to 0.3 m off the old path, so its leg to the next kept point is a new one.
  if (!oracle.connected(out[0], out[1]) && !diskLegClear(work, out[0], out[1], robot_radius_m)) return std::nullopt;
  return out;
}

}  // namespace gvdtg::planner::internal
