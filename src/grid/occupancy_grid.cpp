// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/grid/occupancy_grid.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "gvdtg/common/error.hpp"

namespace gvdtg {

const char* toString(CellState s) {
  switch (s) {
    case CellState::Unknown:
      return "unknown";
    case CellState::Free:
      return "free";
    case CellState::Occupied:
      return "occupied";
  }
  return "?";
}

OccupancyGrid::OccupancyGrid(int width, int height, double resolution_m, Point2 origin, CellState fill)
    : width_(width), height_(height), resolution_(resolution_m), origin_(origin) {
  if (width < 0 || height < 0) {
    throw InvalidMapError("OccupancyGrid(): size " + std::to_string(width) + "x" + std::to_string(height) +
                          " is negative");
  }
  if (!std::isfinite(resolution_m) || resolution_m <= 0.0) {
    throw InvalidMapError("OccupancyGrid(): resolution " + std::to_string(resolution_m) + " must be finite and > 0");
  }
  cells_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), fill);
}

CellState OccupancyGrid::at(CellIndex c) const {
  if (!inBounds(c)) {
    throw OutOfBoundsError("OccupancyGrid::at(): cell (" + std::to_string(c.x) + ", " + std::to_string(c.y) +
                           ") is outside the " + std::to_string(width_) + "x" + std::to_string(height_) + " grid");
  }
  return cells_[index(c)];
}

void OccupancyGrid::set(CellIndex c, CellState s) {
  if (!inBounds(c)) {
    throw OutOfBoundsError("OccupancyGrid::set(): cell (" + std::to_string(c.x) + ", " + std::to_string(c.y) +
                           ") is outside the " + std::to_string(width_) + "x" + std::to_string(height_) + " grid");
  }
  cells_[index(c)] = s;
}

CellIndex OccupancyGrid::worldToCell(Point2 p) const {
  return {static_cast<int>(std::floor((p.x - origin_.x) / resolution_)),
          static_cast<int>(std::floor((p.y - origin_.y) / resolution_))};
}

Point2 OccupancyGrid::cellToWorld(CellIndex c) const {
  return {origin_.x + (c.x + 0.5) * resolution_, origin_.y + (c.y + 0.5) * resolution_};
}

bool OccupancyGrid::sameGeometry(const OccupancyGrid& o) const {
  return width_ == o.width_ && height_ == o.height_ && resolution_ == o.resolution_ && origin_ == o.origin_;
}

std::size_t OccupancyGrid::count(CellState s) const {
  return static_cast<std::size_t>(std::count(cells_.begin(), cells_.end(), s));
}

}  // namespace gvdtg
