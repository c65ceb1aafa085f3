// SPDX-License-Identifier: BSD-3-Clause
// The ground-truth world: blocking cells, the robot disk's collision test, the unicycle model and
// the set of free cells an exploration must cover.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "gvdtg/grid/occupancy_grid.hpp"

namespace gvdtg::sim {

/// True for cells a robot or a beam cannot enter: Occupied, Unknown (the outside of the
/// building, the inside of solid objects) and out of bounds.
inline bool blocksGroundTruth(const OccupancyGrid& g, int x, int y) {
  return g.get(x, y, CellState::Occupied) != CellState::Free;
}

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

/// True when the robot disk at `p` touches a ground-truth blocking cell.
bool collides(const OccupancyGrid& ground_truth, Point2 p, double radius_m);

/// Unicycle motion over `dt_s` with constant (v, ω), integrated exactly along the arc.
Pose2 integrateUnicycle(const Pose2& pose, double v_mps, double omega_radps, double dt_s);

/// The free ground-truth cells an exploration from `start` must cover (1 = counted): inflate the
/// ground truth by the robot radius (Unknown blocks), flood-fill 8-connected (no corner cutting)
/// from the start cell, then dilate that component back by the radius (every cell the robot disk
/// can overlap from a reachable cell centre) and keep the Free cells. If the start cell itself is
/// inflated-blocked the fill is seeded from its unblocked 8-neighbours.
/// @throw InvalidParamsError when the start lies outside the map.
std::vector<std::uint8_t> reachableFreeCells(const OccupancyGrid& ground_truth, Point2 start, double radius_m);

}  // namespace gvdtg::sim
