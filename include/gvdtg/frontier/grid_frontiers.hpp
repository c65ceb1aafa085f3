// SPDX-License-Identifier: BSD-3-Clause
// Grid frontiers (used by the baseline planners and as the GVD-TG fallback): known-free cells 8-adjacent to an unknown
// cell, grouped by 8-connectivity.
#pragma once

#include <cstdint>
#include <vector>

#include "gvdtg/grid/map_delta.hpp"
#include "gvdtg/grid/occupancy_grid.hpp"

namespace gvdtg::frontier {

/// One 8-connected group of frontier cells.
struct FrontierGroup {
  std::vector<CellIndex> cells;  ///< in discovery (BFS) order from the group's first cell
  Point2 centroid{};             ///< mean of the cell centres [m]
  double size_m = 0.0;           ///< cells.size() x resolution [m] (explore_lite's measure)
};

/// True when (x, y) is Free and one of its 8 neighbours is Unknown (out of bounds is not unknown).
bool isFrontierCell(const OccupancyGrid& map, int x, int y);

/// Grows the 8-connected group of frontier cells holding `seed` (which must be a frontier cell
/// not yet in `taken`), marking its cells in `taken` (row-major, map-sized).
FrontierGroup growFrontierGroup(const OccupancyGrid& map, CellIndex seed, std::vector<std::uint8_t>& taken);

/// Every frontier group of the map whose size_m >= min_size_m, ordered by the row-major index of
/// the group's first cell (deterministic).
std::vector<FrontierGroup> findFrontierGroups(const OccupancyGrid& map, double min_size_m);

/// The frontier cells of a map kept up to date from its deltas, so that the groups cost what the
/// frontier holds, not what the map holds: a cell's frontier status depends on it and its 8
/// neighbours only, so only cells within one cell of a changed cell are re-tested.
/// groups() returns exactly what findFrontierGroups() returns on the map of the last update().
class FrontierCells {
 public:
  /// Adopts `map`, which differs from the map of the previous call exactly in `delta.changed`.
  /// The first call, `delta.full_reset` or a new map size rescans the whole map.
  void update(const OccupancyGrid& map, const MapDelta& delta);
  /// findFrontierGroups(map, min_size_m), for the same `map` as the last update() (uses scratch
  /// buffers kept in the object: not for concurrent calls).
  std::vector<FrontierGroup> groups(const OccupancyGrid& map, double min_size_m) const;
  /// Frontier cells, linear indices ascending.
  const std::vector<std::size_t>& cells() const { return cells_; }
  /// Groups the last groups() call kept from the call before (their cells lie two cells or more
  /// from every map change in between), and groups it re-grew.
  std::size_t keptGroups() const { return kept_; }
  std::size_t grownGroups() const { return grown_; }
  /// One stamp per group of the last groups() result, in its order: a group keeps its stamp
  /// while it is kept from call to call, a (re-)grown group gets a new one, so an equal stamp
  /// means the same cells (and centroid) as when the stamp was first seen.
  const std::vector<std::uint64_t>& groupStamps() const { return stamps_; }

 private:
  // Every group (of any size) of the cells at the last groups() call, by first cell ascending.
  struct Held {
    FrontierGroup group;
    std::size_t first;        // linear index of the group's first cell (its smallest)
    CellRect box;             // of its cells
    std::uint64_t stamp = 0;  // see groupStamps()
  };
  void indexRows();
  void regroupAll(const OccupancyGrid& map) const;
  void regroupNear(const OccupancyGrid& map) const;
  /// Slot in cells_ of the frontier cell (x, y), or -1.
  std::int64_t slotOf(int x, int y) const;
  /// Grows the group from slot `k` (untaken) breadth-first, neighbours in growGroup()'s order.
  Held grow(const OccupancyGrid& map, std::size_t k, std::vector<std::uint8_t>& taken) const;
  int width_ = -1;
  int height_ = -1;
  std::vector<std::size_t> cells_;
  std::vector<std::uint32_t> row_start_;     // cells_[row_start_[y] .. row_start_[y + 1]) lie in row y
  std::vector<std::size_t> scratch_;         // per-update scratch: cells near the change
  std::vector<std::size_t> merged_;          // per-update scratch: the new cells_
  mutable std::vector<std::uint8_t> taken_;  // groups() scratch
  mutable std::vector<std::size_t> queue_;   // groups() scratch
  mutable std::vector<Held> held_;
  mutable bool held_valid_ = false;  // false after a rescan: groups() regroups everything
  mutable CellRect pending_;         // box of the map changes since held_ was made
  mutable std::size_t kept_ = 0, grown_ = 0;
  mutable std::uint64_t next_stamp_ = 1;
  mutable std::vector<std::uint64_t> stamps_;  // of the last groups() result
};

}  // namespace gvdtg::frontier
