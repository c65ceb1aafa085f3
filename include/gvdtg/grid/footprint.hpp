// SPDX-License-Identifier: BSD-3-Clause
// The robot disk on a grid, defined once: where it may stand (the inflated mask, kept up to date
// from map deltas), how a robot standing inside the inflation leaves it (the escape cell), and
// whether the bare disk can slide along a segment. Every planner, the simulator and the known-map
// reference tour use these.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "gvdtg/grid/grid_algorithms.hpp"
#include "gvdtg/grid/map_delta.hpp"
#include "gvdtg/grid/occupancy_grid.hpp"

namespace gvdtg {

/// Where the disk of `inflation_m` centred on a cell centre touches no Occupied or Unknown cell
/// and stays inside the map: inflate(grid, inflation_m, true), kept up to date from deltas.
class FootprintMask {
 public:
  /// `inflation_m` <= 0: a cell is passable exactly when it is Free.
  explicit FootprintMask(double inflation_m = 0.0) : inflation_m_(inflation_m) {}

  /// Takes a copy of `grid` and computes the whole mask.
  void reset(const OccupancyGrid& grid);
  /// Applies `delta` (the cells of `grid` that changed since the copy; same geometry, no full
  /// reset) and returns the mask cells whose value changed (ascending) and their box.
  MapDelta update(const OccupancyGrid& grid, const MapDelta& delta);

  double inflationM() const { return inflation_m_; }
  /// How far a map change can change the mask [cells].
  int reachCells(double resolution) const;
  const OccupancyGrid& grid() const { return grid_; }
  const std::vector<std::uint8_t>& blocked() const { return blocked_; }
  bool passable(CellIndex c) const { return grid_.inBounds(c) && blocked_[grid_.index(c)] == 0; }
  Passable predicate() const { return passableFromMask(grid_, blocked_); }

 private:
  void compute(CellRect region);

  double inflation_m_;
  OccupancyGrid grid_;
  std::vector<std::uint8_t> blocked_;
};

/// How far escapeCell() looks for a way out of the inflation [m].
inline constexpr double kEscapeRadiusM = 0.5;

/// The cell a robot at `from` (inside the inflation, where no straight line is passable) first
/// slides to: the nearest cell within kEscapeRadiusM of it that `passable` accepts and that it
/// sees over known-free cells (lineOfSight()), the first in raster order among equally near ones;
/// `from` itself when passable; nullopt when there is none.
class EscapeSearch {
 public:
  std::optional<CellIndex> find(const OccupancyGrid& map, const Passable& passable, CellIndex from);

 private:
  int radius_ = -1;
  std::vector<CellIndex> offsets_;  ///< the square of radius_ cells, nearest first, then raster order
};

/// True when a disk of `radius_m` centred at `p` overlaps (strictly, by more than 1e-9 m) a cell for
/// which `blocked(x, y)` holds. Exact disk-versus-square test.
template <typename Blocked>
bool diskOverlaps(const OccupancyGrid& g, Point2 p, double radius_m, Blocked&& blocked) {
  const double res = g.resolution();
  const double cx = (p.x - g.origin().x) / res;  // in cells
  const double cy = (p.y - g.origin().y) / res;
  const double rc = radius_m / res;
  const int x0 = static_cast<int>(std::floor(cx - rc));
  const int x1 = static_cast<int>(std::floor(cx + rc));
  const int y0 = static_cast<int>(std::floor(cy - rc));
  const int y1 = static_cast<int>(std::floor(cy + rc));
  const double r2 = (rc - 1e-9 / res) * (rc - 1e-9 / res);
  for (int y = y0; y <= y1; ++y) {
    const double ny = std::clamp(cy, static_cast<double>(y), static_cast<double>(y + 1));
    for (int x = x0; x <= x1; ++x) {
      if (!blocked(x, y)) continue;
      const double nx = std::clamp(cx, static_cast<double>(x), static_cast<double>(x + 1));
      if ((nx - cx) * (nx - cx) + (ny - cy) * (ny - cy) < r2) return true;
    }
  }
  return false;
}

/// True when the bare disk of `radius_m` slid from `a` to `b` (sampled every quarter cell) overlaps
/// no cell that is not Free: the leg a robot inside the inflation may still drive.
bool diskLegClear(const OccupancyGrid& g, Point2 a, Point2 b, double radius_m);

}  // namespace gvdtg
