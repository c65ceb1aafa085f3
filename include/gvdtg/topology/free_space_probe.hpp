// SPDX-License-Identifier: BSD-3-Clause
// "Are these two cells in one free-space component?" without flooding both components.
#pragma once

#include <cstdint>
#include <vector>

#include "gvdtg/grid/occupancy_grid.hpp"

namespace gvdtg::topology {

/// Answers whether two cells lie in one free-space component of a blocked mask (nonzero =
/// blocked), with LazyComponents' moves (4 straight, 4 diagonal when both straight neighbours
/// are free): the same answer as comparing two LazyComponents labels, false when either cell is
/// blocked or outside the grid. Two breadth-first searches grow alternately, one cell each turn,
/// from the two cells; the answer is "yes" when they meet and "no" when either runs out of
/// cells, so a query costs about twice the smaller component (or the ball the two searches fill
/// before meeting) instead of both components whole. A component a search exhausted stays
/// labelled for the object's lifetime, so later queries into it cost O(1). The grid and mask
/// must outlive the object and not change while it is used.
class FreeSpaceProbe {
 public:
  FreeSpaceProbe(const OccupancyGrid& grid, const std::vector<std::uint8_t>& blocked) : g_(grid), blocked_(blocked) {}
  bool sameComponent(CellIndex a, CellIndex b);
  /// Cells visited by all searches so far (for tests and benchmarks).
  std::size_t visited() const { return visited_; }

 private:
  bool free(int x, int y) const { return g_.inBounds(x, y) && blocked_[g_.index(x, y)] == 0; }
  bool expand(std::uint32_t i, std::uint32_t own, std::uint32_t other, std::vector<std::uint32_t>& queue);

  const OccupancyGrid& g_;
  const std::vector<std::uint8_t>& blocked_;
  std::vector<std::uint32_t> mark_;     // per cell: the search that reached it last, 0 = none
  std::vector<std::uint8_t> complete_;  // by search: 1 when it exhausted its component
  std::uint32_t next_ = 0;
  std::vector<std::uint32_t> qa_, qb_;
  std::size_t visited_ = 0;
};

}  // namespace gvdtg::topology
