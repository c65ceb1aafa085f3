// SPDX-License-Identifier: BSD-3-Clause
// A small map the planner tests share.
#pragma once

#include "gvdtg/grid/occupancy_grid.hpp"

namespace gvdtg::test {

/// A corridor 8 m x 3 m (0.05 m cells, walls 2 cells thick), known over x 1.5-6.5 m, its two ends
/// unknown: one frontier at each end.
inline OccupancyGrid corridorWithUnknownEnds() {
  const int w = 160, h = 60;
  OccupancyGrid g(w, h, 0.05, {}, CellState::Free);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (y < 2 || y >= h - 2) g(x, y) = CellState::Occupied;
      if (x < 30 || x >= w - 30) g(x, y) = CellState::Unknown;
    }
  }
  return g;
}

}  // namespace gvdtg::test
