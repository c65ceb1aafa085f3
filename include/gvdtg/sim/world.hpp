// SPDX-License-Identifier: BSD-3-Clause
// The ground-truth world: blocking cells, the robot disk's collision test, the unicycle model and
// the set of free cells an exploration must cover.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "gvdtg/grid/footprint.hpp"
#include "gvdtg/grid/occupancy_grid.hpp"

namespace gvdtg::sim {

/// True for cells a robot or a beam cannot enter: Occupied, Unknown (the outside of the
/// building, the inside of solid objects) and out of bounds.
inline bool blocksGroundTruth(const OccupancyGrid& g, int x, int y) {
  return g.get(x, y, CellState::Occupied) != CellState::Free;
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
