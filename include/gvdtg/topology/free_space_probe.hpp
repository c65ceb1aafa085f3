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
  /// Per-cell marks that the probes of successive planning cycles share: without them each probe
  /// fills a grid-sized array, which on a whole building floor was most of a cycle. A probe's
  /// searches take ids above every earlier probe's, and a mark below its first id is unvisited.
  struct Marks {
    std::vector<std::uint32_t> mark;  // per cell: the search that reached it last
    std::uint32_t next = 0;           // the last search id given out
  };
  FreeSpaceProbe(const OccupancyGrid& grid, const std::vector<std::uint8_t>& blocked)
      : FreeSpaceProbe(grid, blocked, own_) {}
  /// With `marks` kept by the caller between probes (over grids of any size).
  FreeSpaceProbe(const OccupancyGrid& grid, const std::vector<std::uint8_t>& blocked, Marks& marks);
  FreeSpaceProbe(const FreeSpaceProbe&) = delete;
  FreeSpaceProbe& operator=(const FreeSpaceProbe&) = delete;
  bool sameComponent(CellIndex a, CellIndex b);
  /// Cells visited by all searches so far (for tests and benchmarks).
  std::size_t visited() const { return visited_; }

 private:
  bool free(int x, int y) const { return g_.inBounds(x, y) && blocked_[g_.index(x, y)] == 0; }
  bool expand(std::uint32_t i, std::uint32_t own, std::uint32_t other, std::vector<std::uint32_t>& queue);

  /// This probe's number of a search id, 0 for an id of an earlier probe (an unvisited cell).
  std::uint32_t local(std::uint32_t id) const { return id >= first_ ? id - first_ + 1 : 0; }

  Marks own_;
  const OccupancyGrid& g_;
  const std::vector<std::uint8_t>& blocked_;
  Marks& marks_;
  std::uint32_t first_ = 1;             // this probe's first search id
  std::vector<std::uint8_t> complete_;  // by local search number: 1 when it exhausted its component
  std::vector<std::uint32_t> qa_, qb_;
  std::size_t visited_ = 0;
};

}  // namespace gvdtg::topology
