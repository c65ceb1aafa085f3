// SPDX-License-Identifier: BSD-3-Clause
// A mask change's cells as one byte per cell of their bounding box: the stages that follow a mask
// change test every supercover cell of many segments against it, cheaper than probing a hash set.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "gvdtg/grid/occupancy_grid.hpp"

namespace gvdtg::topology::internal {

class ChangedCells {
 public:
  /// `changed`: linear cell indices of `g`.
  ChangedCells(const OccupancyGrid& g, const std::vector<std::size_t>& changed) {
    for (const std::size_t i : changed) {
      const CellIndex c = g.cellOf(i);
      box_ = box_.united(CellRect{c.x, c.y, c.x + 1, c.y + 1});
    }
    width_ = static_cast<std::size_t>(box_.width());
    in_.assign(width_ * static_cast<std::size_t>(box_.height()), 0);
    for (const std::size_t i : changed) {
      const CellIndex c = g.cellOf(i);
      in_[at(c.x, c.y)] = 1;
    }
  }
  bool contains(int x, int y) const { return box_.contains(x, y) && in_[at(x, y)] != 0; }

 private:
  std::size_t at(int x, int y) const {
    return static_cast<std::size_t>(y - box_.y0) * width_ + static_cast<std::size_t>(x - box_.x0);
  }
  CellRect box_;
  std::size_t width_ = 0;
  std::vector<std::uint8_t> in_;
};

}  // namespace gvdtg::topology::internal
