// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <vector>

#include "gvdtg/grid/occupancy_grid.hpp"

namespace gvdtg {

/// The cells whose state changed between two explored maps (the paper's M_inc).
struct MapDelta {
  std::vector<std::size_t> changed;  ///< linear indices into the current grid, ascending
  CellRect bbox;                     ///< minimum bounding rectangle of `changed`; empty if none
  bool full_reset = false;           ///< geometry changed: every cell must be treated as new
  bool empty() const { return changed.empty() && !full_reset; }
};

/// Cells whose state differs between `previous` and `current`. When the two grids differ in
/// geometry (size, resolution or origin), or `previous` is empty, every cell of `current` that
/// is not Unknown is reported and `full_reset` is set.
MapDelta diff(const OccupancyGrid& previous, const OccupancyGrid& current);

/// Same, restricted to a rectangle the caller knows bounds every change (e.g. the lidar's reach):
/// O(area of `hint`) instead of O(map). Both grids must share geometry.
MapDelta diffWithin(const OccupancyGrid& previous, const OccupancyGrid& current, CellRect hint);

}  // namespace gvdtg
