// SPDX-License-Identifier: BSD-3-Clause
// Shared checks for the baseline planner tests: random explored maps and a continuous collision
// check of a path for the robot disk.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "baselines/grid_text.hpp"
#include "gvdtg/grid/grid_algorithms.hpp"

namespace gvdtg::test {

/// A walled random explored map: occupied and unknown rectangles on free space.
inline OccupancyGrid randomExploredMap(std::mt19937& rng, int w = 80, int h = 80) {
  OccupancyGrid g = walledGrid(w, h);
  auto uni = [&](int lo, int hi) { return lo + static_cast<int>(rng() % static_cast<unsigned>(hi - lo + 1)); };
  for (int k = 0; k < 10; ++k) {
    const int x = uni(1, w - 2), y = uni(1, h - 2);
    fillRect(g, x, y, x + uni(2, 10), y + uni(2, 10), CellState::Occupied);
  }
  for (int k = 0; k < 6; ++k) {
    const int x = uni(1, w - 2), y = uni(1, h - 2);
    fillRect(g, x, y, x + uni(3, 15), y + uni(3, 15), CellState::Unknown);
  }
  return g;
}

/// A random cell where a disk of `radius_m` touches no occupied or unknown cell, or {-1, -1}.
inline CellIndex randomClearCell(std::mt19937& rng, const OccupancyGrid& g, double radius_m) {
  const auto blocked = inflate(g, radius_m, true);
  for (int tries = 0; tries < 1000; ++tries) {
    const CellIndex c{static_cast<int>(rng() % static_cast<unsigned>(g.width())),
                      static_cast<int>(rng() % static_cast<unsigned>(g.height()))};
    if (!blocked[g.index(c)]) return c;
  }
  return {-1, -1};
}

/// True when a disk of radius_m centred at p touches no Occupied/Unknown cell square (the map
/// edge counts as occupied).
inline bool diskClear(const OccupancyGrid& g, Point2 p, double radius_m) {
  const CellIndex c = g.worldToCell(p);
  const int r = static_cast<int>(std::ceil(radius_m / g.resolution())) + 1;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const int x = c.x + dx, y = c.y + dy;
      if (g.get(x, y) == CellState::Free) continue;
      const double x0 = g.origin().x + x * g.resolution(), y0 = g.origin().y + y * g.resolution();
      const double ex = std::max({x0 - p.x, 0.0, p.x - (x0 + g.resolution())});
      const double ey = std::max({y0 - p.y, 0.0, p.y - (y0 + g.resolution())});
      if (ex * ex + ey * ey < radius_m * radius_m) return false;
    }
  return true;
}

/// Samples every segment of the path every 5 mm and checks the robot disk.
inline ::testing::AssertionResult pathClear(const OccupancyGrid& g, const std::vector<Point2>& path, double radius_m) {
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double len = distance(path[i], path[i + 1]);
    const int n = std::max(1, static_cast<int>(std::ceil(len / 0.005)));
    for (int k = 0; k <= n; ++k) {
      const Point2 p = path[i] + (static_cast<double>(k) / n) * (path[i + 1] - path[i]);
      if (!diskClear(g, p, radius_m))
        return ::testing::AssertionFailure()
               << "disk touches an obstacle or unknown at (" << p.x << ", " << p.y << ") on segment " << i;
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace gvdtg::test
