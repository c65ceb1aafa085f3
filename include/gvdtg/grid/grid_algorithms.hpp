// SPDX-License-Identifier: BSD-3-Clause
// Grid utilities: line of sight, inflation, shortest paths. All take core types only.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "gvdtg/grid/occupancy_grid.hpp"

namespace gvdtg {

/// Every cell a segment between two cell centres touches, including both ends (supercover:
/// when the segment passes exactly through a cell corner, both side cells are included).
std::vector<CellIndex> supercoverLine(CellIndex a, CellIndex b);

/// Calls `visit(x, y)` for each supercover cell from a to b, stopping early when it returns false.
/// Returns false if stopped early.
bool forEachSupercoverCell(CellIndex a, CellIndex b, const std::function<bool(int, int)>& visit);

/// The same walk (same cells, same order) with the visitor inlined, for hot loops.
template <class Visit>
bool walkSupercover(CellIndex a, CellIndex b, Visit&& visit) {
  int x = a.x;
  int y = a.y;
  const int dx = b.x > a.x ? b.x - a.x : a.x - b.x;
  const int dy = b.y > a.y ? b.y - a.y : a.y - b.y;
  const int sx = b.x > a.x ? 1 : -1;
  const int sy = b.y > a.y ? 1 : -1;
  // Error term between centre-to-centre line and the cell boundary crossings, scaled by 2.
  int error = dx - dy;
  const int ddx = 2 * dx;
  const int ddy = 2 * dy;
  int n = 1 + dx + dy;
  while (n > 0) {
    if (!visit(x, y)) return false;
    if (error > 0) {
      x += sx;
      error -= ddy;
      --n;
    } else if (error < 0) {
      y += sy;
      error += ddx;
      --n;
    } else {
      if (n == 1) break;  // at b
      // The line passes exactly through a corner: both side cells are touched.
      if (!visit(x + sx, y)) return false;
      if (!visit(x, y + sy)) return false;
      x += sx;
      y += sy;
      error += ddx - ddy;
      n -= 2;
    }
  }
  return true;
}

/// True when every supercover cell between a and b is Free (Unknown and Occupied block,
/// out of bounds blocks).
bool lineOfSight(const OccupancyGrid& grid, CellIndex a, CellIndex b);

/// A boolean mask of cells where a disk of `radius_m` centred on the cell centre would touch a
/// blocking cell (Occupied; also Unknown when `unknown_blocks`). Result is row-major like the grid,
/// 1 = blocked. Out-of-bounds counts as blocking.
std::vector<std::uint8_t> inflate(const OccupancyGrid& grid, double radius_m, bool unknown_blocks);

/// Offsets (dx, dy) of the cells whose square a disk of `radius_cells` centred on the origin cell's
/// centre touches (distance to the nearest point of the square < radius), origin included: the
/// robot-disk footprint used by inflate().
std::vector<CellIndex> footprintOffsets(double radius_cells);

/// Offsets (dx, dy) of all cells whose centre lies within `radius_cells` of the origin cell centre.
std::vector<CellIndex> diskOffsets(double radius_cells);

/// A 8-connected grid path, from start to goal inclusive, and its length [cells].
struct GridPath {
  std::vector<CellIndex> cells;
  double length_cells = 0.0;
  bool found() const { return !cells.empty(); }
};

/// Traversability predicate used by the searches: true when the robot may stand on (x, y).
using Passable = std::function<bool(int, int)>;

/// A predicate over a blocked-mask as produced by inflate().
Passable passableFromMask(const OccupancyGrid& grid, const std::vector<std::uint8_t>& blocked);

/// The passable cell nearest to `c` by 8-connected breadth-first search within `max_cells` steps:
/// `c` itself when passable, none when `c` is off the map or nothing passable is that near.
std::optional<CellIndex> nearestPassable(const OccupancyGrid& grid, CellIndex c, const Passable& passable,
                                         int max_cells);

/// 8-connected A* with octile heuristic. Diagonal moves must not cut a blocked corner.
/// Returns an empty path when no path exists or an endpoint is not passable.
GridPath aStar(const OccupancyGrid& grid, CellIndex start, CellIndex goal, const Passable& passable);

/// Bidirectional A* (two frontiers meeting in the middle, front-to-end octile heuristics,
/// stopping rule of Pohl / Ikeda: stop when min f of either side >= best meeting cost).
/// Returns a shortest path, same cost as aStar().
GridPath bidirectionalAStar(const OccupancyGrid& grid, CellIndex start, CellIndex goal, const Passable& passable);

/// Shortest 8-connected path distances [cells] from `source` to every cell (Dijkstra, same move
/// rules as aStar). Unreachable cells hold +infinity. Stops expanding beyond `max_distance`.
std::vector<float> distanceField(const OccupancyGrid& grid, CellIndex source, const Passable& passable,
                                 double max_distance = std::numeric_limits<double>::infinity());

/// distanceField() over a mask, `passable[i]` != 0 where the cell may be entered: the same field
/// (bit for bit) without a predicate call per neighbour, for the whole-map searches of every cycle.
std::vector<float> distanceField(const OccupancyGrid& grid, CellIndex source,
                                 const std::vector<std::uint8_t>& passable);

/// The buffers of distanceField() kept between calls on one grid, so that a call costs the cells
/// it reaches, not the grid (many short searches on a large map).
class DistanceFieldWorkspace {
 public:
  /// The distance [cells] of cell `i` found by the last call, +infinity when it was not reached.
  double at(std::size_t i) const { return i < g_.size() ? g_[i] : std::numeric_limits<double>::infinity(); }

 private:
  friend void distanceField(const OccupancyGrid&, CellIndex, const Passable&, double, DistanceFieldWorkspace&);
  std::vector<double> g_;
  std::vector<std::size_t> reached_;
};

/// distanceField() into `workspace` (the same distances, read with workspace.at()).
void distanceField(const OccupancyGrid& grid, CellIndex source, const Passable& passable, double max_distance,
                   DistanceFieldWorkspace& workspace);

/// Reconstructs the path to `goal` from a distance field by steepest descent (empty if unreachable).
GridPath pathFromDistanceField(const OccupancyGrid& grid, const std::vector<float>& field, CellIndex goal,
                               const Passable& passable);

/// Labels the connected components of passable cells under the move rules of aStar() (8-connected,
/// no corner cutting): two cells share a label exactly when aStar() finds a path between them.
/// Impassable cells hold -1. O(map).
std::vector<int> labelComponents(const OccupancyGrid& grid, const Passable& passable);

/// labelComponents() of a blocked mask (passable = in bounds and mask 0), computed lazily: a
/// cell's component is flooded the first time one of its cells is asked for, so the cost is the
/// size of the components asked about, not of the map. of(a) == of(b) exactly when
/// labelComponents() gives a and b the same label (the numbering differs); -1 for impassable.
/// The grid and mask must outlive this object and stay unchanged.
class LazyComponents {
 public:
  LazyComponents(const OccupancyGrid& grid, const std::vector<std::uint8_t>& blocked)
      : grid_(grid), blocked_(blocked) {}
  int of(CellIndex c);

 private:
  const OccupancyGrid& grid_;
  const std::vector<std::uint8_t>& blocked_;
  std::vector<std::uint32_t> label_;  ///< per cell: component + 1, 0 = not flooded yet
  std::vector<std::uint32_t> stack_;
  std::uint32_t next_ = 0;
};

/// Converts grid cells to world points (cell centres).
std::vector<Point2> toWorld(const OccupancyGrid& grid, const std::vector<CellIndex>& cells);

/// Removes intermediate cells of a path while line of sight (for the predicate) holds between the
/// kept points; the result starts and ends with the original ends.
std::vector<CellIndex> shortcutPath(const std::vector<CellIndex>& cells, const Passable& passable);

}  // namespace gvdtg
