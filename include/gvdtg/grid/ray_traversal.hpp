// SPDX-License-Identifier: BSD-3-Clause
// Exact grid traversal of a ray (Amanatides & Woo 1987), shared by the lidar, the mapper and the reference tour.
#pragma once

#include <cmath>
#include <limits>

#include "gvdtg/grid/occupancy_grid.hpp"

namespace gvdtg {

/// Visits, in order, every cell the segment from `origin` along `angle_rad` over `length_m` passes
/// through, calling `visit(x, y, t_enter_m, t_exit_m, last)`; `last` marks the cell holding the end
/// point. Cells may be out of bounds. Stops early when `visit` returns false.
template <typename Visit>
void traverseRay(const OccupancyGrid& g, Point2 origin, double angle_rad, double length_m, Visit&& visit) {
  const double res = g.resolution();
  const double px = (origin.x - g.origin().x) / res;
  const double py = (origin.y - g.origin().y) / res;
  const double dx = std::cos(angle_rad);
  const double dy = std::sin(angle_rad);
  const double t_end = length_m / res;  // in cells
  constexpr double kInf = std::numeric_limits<double>::infinity();
  int ix = static_cast<int>(std::floor(px));
  int iy = static_cast<int>(std::floor(py));
  const int sx = dx > 0.0 ? 1 : -1;
  const int sy = dy > 0.0 ? 1 : -1;
  // Distance along the ray to the next vertical / horizontal cell edge, and between edges.
  double t_max_x = dx != 0.0 ? ((dx > 0.0 ? ix + 1 : ix) - px) / dx : kInf;
  double t_max_y = dy != 0.0 ? ((dy > 0.0 ? iy + 1 : iy) - py) / dy : kInf;
  const double t_delta_x = dx != 0.0 ? 1.0 / std::abs(dx) : kInf;
  const double t_delta_y = dy != 0.0 ? 1.0 / std::abs(dy) : kInf;
  double t_enter = 0.0;
  for (;;) {
    const double t_next = std::min(t_max_x, t_max_y);
    const bool last = t_next >= t_end;
    if (!visit(ix, iy, t_enter * res, (last ? t_end : t_next) * res, last) || last) return;
    t_enter = t_next;
    if (t_max_x < t_max_y) {
      ix += sx;
      t_max_x += t_delta_x;
    } else {
      iy += sy;
      t_max_y += t_delta_y;
    }
  }
}

}  // namespace gvdtg
