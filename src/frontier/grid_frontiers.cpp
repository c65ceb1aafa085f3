// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/frontier/grid_frontiers.hpp"

namespace gvdtg::frontier {

bool isFrontierCell(const OccupancyGrid& map, int x, int y) {
  if (!map.isFree(x, y)) return false;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx)
      if ((dx != 0 || dy != 0) && map.isUnknown(x + dx, y + dy)) return true;
  return false;
}

FrontierGroup growFrontierGroup(const OccupancyGrid& map, CellIndex seed, std::vector<std::uint8_t>& taken) {
  FrontierGroup g;
  taken[map.index(seed)] = 1;
  g.cells.push_back(seed);
  double sx = 0.0, sy = 0.0;
  for (std::size_t q = 0; q < g.cells.size(); ++q) {
    const CellIndex c = g.cells[q];
    const Point2 p = map.cellToWorld(c);
    sx += p.x;
    sy += p.y;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = c.x + dx, ny = c.y + dy;
        if (!map.inBounds(nx, ny) || taken[map.index(nx, ny)] || !isFrontierCell(map, nx, ny)) continue;
        taken[map.index(nx, ny)] = 1;
        g.cells.push_back({nx, ny});
      }
  }
  const double n = static_cast<double>(g.cells.size());
  g.centroid = {sx / n, sy / n};
  g.size_m = n * map.resolution();
  return g;
}

std::vector<FrontierGroup> findFrontierGroups(const OccupancyGrid& map, double min_size_m) {
  std::vector<FrontierGroup> out;
  std::vector<std::uint8_t> taken(map.size(), 0);
  for (int y = 0; y < map.height(); ++y)
    for (int x = 0; x < map.width(); ++x) {
      if (taken[map.index(x, y)] || !isFrontierCell(map, x, y)) continue;
      FrontierGroup g = growFrontierGroup(map, {x, y}, taken);
      if (g.size_m + 1e-9 >= min_size_m) out.push_back(std::move(g));
    }
  return out;
}

}  // namespace gvdtg::frontier
