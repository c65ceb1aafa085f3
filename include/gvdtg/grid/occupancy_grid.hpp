// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "gvdtg/common/types.hpp"

namespace gvdtg {

/// Trinary cell state of an occupancy grid.
enum class CellState : std::uint8_t { Unknown = 0, Free = 1, Occupied = 2 };

const char* toString(CellState s);

/// A 2D grid of CellState with a metric frame. Cell (x, y) covers
/// [origin.x + x·res, origin.x + (x+1)·res) × [origin.y + y·res, origin.y + (y+1)·res);
/// storage is row-major from the bottom row (index = y·width + x), as nav_msgs/OccupancyGrid.
class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  /// @throw InvalidMapError if width/height < 0, or resolution is not finite and > 0.
  OccupancyGrid(int width, int height, double resolution_m, Point2 origin = {}, CellState fill = CellState::Unknown);

  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t size() const { return cells_.size(); }
  bool empty() const { return cells_.empty(); }
  /// Cell edge length [m/cell].
  double resolution() const { return resolution_; }
  /// World position of the lower-left corner of cell (0, 0) [m]. Yaw is always 0.
  Point2 origin() const { return origin_; }
  void setOrigin(Point2 o) { origin_ = o; }

  bool inBounds(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  bool inBounds(CellIndex c) const { return inBounds(c.x, c.y); }
  CellRect bounds() const { return {0, 0, width_, height_}; }

  std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x);
  }
  std::size_t index(CellIndex c) const { return index(c.x, c.y); }
  CellIndex cellOf(std::size_t i) const {
    return {static_cast<int>(i % static_cast<std::size_t>(width_)),
            static_cast<int>(i / static_cast<std::size_t>(width_))};
  }

  /// Unchecked access (asserts in debug builds).
  CellState operator()(int x, int y) const { return cells_[index(x, y)]; }
  CellState& operator()(int x, int y) { return cells_[index(x, y)]; }
  CellState operator[](std::size_t i) const { return cells_[i]; }
  CellState& operator[](std::size_t i) { return cells_[i]; }

  /// Checked access. @throw OutOfBoundsError naming the cell and the grid size.
  CellState at(CellIndex c) const;
  void set(CellIndex c, CellState s);

  /// State with out-of-bounds reading as `outside` (default Occupied: the map edge is a wall).
  CellState get(int x, int y, CellState outside = CellState::Occupied) const {
    return inBounds(x, y) ? cells_[index(x, y)] : outside;
  }
  bool isFree(int x, int y) const { return get(x, y) == CellState::Free; }
  bool isOccupied(int x, int y) const { return get(x, y) == CellState::Occupied; }
  bool isUnknown(int x, int y) const { return inBounds(x, y) && cells_[index(x, y)] == CellState::Unknown; }

  /// Cell holding a world point (floor). May be out of bounds: check with inBounds().
  CellIndex worldToCell(Point2 p) const;
  /// Centre of a cell in world coordinates [m].
  Point2 cellToWorld(CellIndex c) const;
  Point2 cellToWorld(int x, int y) const { return cellToWorld(CellIndex{x, y}); }
  /// True when the grids have the same size, resolution and origin.
  bool sameGeometry(const OccupancyGrid& o) const;

  std::size_t count(CellState s) const;
  const std::vector<CellState>& data() const { return cells_; }
  std::vector<CellState>& data() { return cells_; }

  friend bool operator==(const OccupancyGrid&, const OccupancyGrid&) = default;

 private:
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 0.05;
  Point2 origin_{};
  std::vector<CellState> cells_;
};

}  // namespace gvdtg
