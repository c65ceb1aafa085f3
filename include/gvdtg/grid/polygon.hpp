// SPDX-License-Identifier: BSD-3-Clause
// Polygons in world coordinates over an occupancy grid: an exploration boundary's inside.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gvdtg/common/types.hpp"
#include "gvdtg/grid/occupancy_grid.hpp"

namespace gvdtg {

/// True when `p` lies inside the polygon `vertices` (world points in order, closed implicitly),
/// by the even-odd rule: a self-crossing outline counts the parts it winds round twice as outside.
/// Points on the outline may fall either way. Fewer than 3 vertices: false.
bool insidePolygon(const std::vector<Point2>& vertices, Point2 p);

/// One byte per cell of `grid` (its index() order): 1 where the cell's centre is insidePolygon(),
/// else 0. A scanline fill, O(rows × vertices + cells).
std::vector<std::uint8_t> polygonCells(const OccupancyGrid& grid, const std::vector<Point2>& vertices);

/// @throw InvalidParamsError naming `what` unless `vertices` has at least 3 finite vertices and
/// encloses a positive area.
void validatePolygon(const std::vector<Point2>& vertices, const std::string& what);

}  // namespace gvdtg
