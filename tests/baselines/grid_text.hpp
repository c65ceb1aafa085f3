// SPDX-License-Identifier: BSD-3-Clause
// Test helper: grids from text. '#' occupied, '.' free, '?' unknown; the first string is the top row.
#pragma once

#include <string>
#include <vector>

#include "gvdtg/grid/occupancy_grid.hpp"

namespace gvdtg::test {

inline OccupancyGrid gridFromText(const std::vector<std::string>& rows, double res = 0.05) {
  const int h = static_cast<int>(rows.size());
  const int w = static_cast<int>(rows.front().size());
  OccupancyGrid g(w, h, res);
  for (int r = 0; r < h; ++r)
    for (int x = 0; x < w; ++x) {
      const char ch = rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(x)];
      g(x, h - 1 - r) = ch == '#' ? CellState::Occupied : ch == '?' ? CellState::Unknown : CellState::Free;
    }
  return g;
}

/// Fills [x0, x1) x [y0, y1) cells with s.
inline void fillRect(OccupancyGrid& g, int x0, int y0, int x1, int y1, CellState s) {
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      if (g.inBounds(x, y)) g(x, y) = s;
}

/// A free grid with an occupied border ring.
inline OccupancyGrid walledGrid(int w, int h, double res = 0.05) {
  OccupancyGrid g(w, h, res, {}, CellState::Occupied);
  fillRect(g, 1, 1, w - 1, h - 1, CellState::Free);
  return g;
}

}  // namespace gvdtg::test
