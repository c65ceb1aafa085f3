// SPDX-License-Identifier: BSD-3-Clause
// Small handmade ground-truth worlds shared by the simulator tests.
#pragma once

#include "gvdtg/grid/occupancy_grid.hpp"

namespace gvdtg::sim::test {

/// A w×h free grid at `res` whose outermost ring of cells is Occupied.
inline OccupancyGrid boxWorld(int w, int h, double res = 0.05) {
  OccupancyGrid g(w, h, res, {0.0, 0.0}, CellState::Free);
  for (int x = 0; x < w; ++x) {
    g(x, 0) = CellState::Occupied;
    g(x, h - 1) = CellState::Occupied;
  }
  for (int y = 0; y < h; ++y) {
    g(0, y) = CellState::Occupied;
    g(w - 1, y) = CellState::Occupied;
  }
  return g;
}

/// Fills the cell rectangle [x0, x1) × [y0, y1) with `s`.
inline void fillRect(OccupancyGrid& g, int x0, int y0, int x1, int y1, CellState s) {
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) g(x, y) = s;
}

}  // namespace gvdtg::sim::test
