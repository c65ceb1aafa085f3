// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/frontier/grid_frontiers.hpp"

#include <algorithm>

namespace gvdtg::frontier {
namespace {

// Breadth-first growth of the 8-connected frontier group holding `seed`; `take(x, y)` is true
// (and marks the cell) when (x, y) is an in-bounds frontier cell not yet taken.
template <class Take>
FrontierGroup growGroup(const OccupancyGrid& map, CellIndex seed, Take&& take) {
  FrontierGroup g;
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
        if (take(nx, ny)) g.cells.push_back({nx, ny});
      }
  }
  const double n = static_cast<double>(g.cells.size());
  g.centroid = {sx / n, sy / n};
  g.size_m = n * map.resolution();
  return g;
}

}  // namespace

bool isFrontierCell(const OccupancyGrid& map, int x, int y) {
  if (!map.isFree(x, y)) return false;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx)
      if ((dx != 0 || dy != 0) && map.isUnknown(x + dx, y + dy)) return true;
  return false;
}

FrontierGroup growFrontierGroup(const OccupancyGrid& map, CellIndex seed, std::vector<std::uint8_t>& taken) {
  taken[map.index(seed)] = 1;
  return growGroup(map, seed, [&](int x, int y) {
    if (!map.inBounds(x, y) || taken[map.index(x, y)] || !isFrontierCell(map, x, y)) return false;
    taken[map.index(x, y)] = 1;
    return true;
  });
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

void FrontierCells::update(const OccupancyGrid& map, const MapDelta& delta) {
  if (delta.full_reset || map.width() != width_ || map.height() != height_) {
    width_ = map.width();
    height_ = map.height();
    cells_.clear();
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x)
        if (isFrontierCell(map, x, y)) cells_.push_back(map.index(x, y));
    indexRows();
    return;
  }
  if (delta.changed.empty()) return;
  // Cells within one cell of a change, re-tested; every other frontier cell kept its status.
  // A merge of the two sorted lists: O(frontier + change), no full sort.
  scratch_.clear();
  for (const std::size_t i : delta.changed) {
    const CellIndex c = map.cellOf(i);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (map.inBounds(c.x + dx, c.y + dy)) scratch_.push_back(map.index(c.x + dx, c.y + dy));
  }
  std::sort(scratch_.begin(), scratch_.end());
  scratch_.erase(std::unique(scratch_.begin(), scratch_.end()), scratch_.end());
  merged_.clear();
  merged_.reserve(cells_.size() + scratch_.size());
  std::size_t k = 0;
  for (const std::size_t i : scratch_) {
    while (k < cells_.size() && cells_[k] < i) merged_.push_back(cells_[k++]);
    if (k < cells_.size() && cells_[k] == i) ++k;  // re-tested below
    const CellIndex c = map.cellOf(i);
    if (isFrontierCell(map, c.x, c.y)) merged_.push_back(i);
  }
  while (k < cells_.size()) merged_.push_back(cells_[k++]);
  cells_.swap(merged_);
  indexRows();
}

void FrontierCells::indexRows() {
  row_start_.assign(static_cast<std::size_t>(height_) + 1, 0);
  const auto w = static_cast<std::size_t>(width_);
  for (const std::size_t i : cells_) ++row_start_[i / w + 1];
  for (std::size_t y = 1; y < row_start_.size(); ++y) row_start_[y] += row_start_[y - 1];
}

std::vector<FrontierGroup> FrontierCells::groups(const OccupancyGrid& map, double min_size_m) const {
  // Same scan as findFrontierGroups(): groups start at the untaken frontier cells in row-major
  // order and grow breadth-first, neighbours in the same (dy, dx) order as growGroup(). The
  // neighbours' slots in cells_ come from one merge walk of each row with the rows beside it.
  const std::size_t n = cells_.size();
  const auto w = static_cast<std::size_t>(width_);
  std::vector<std::int32_t>& nb = nb_;  // nb[9k + 3(dy + 1) + dx + 1] = slot of that neighbour
  nb.assign(9 * n, -1);  // kept between calls: no large allocation per cycle
  for (std::size_t y = 0; y < static_cast<std::size_t>(height_); ++y) {
    for (int dy = -1; dy <= 1; ++dy) {
      if ((dy < 0 && y == 0) || (dy > 0 && y + 1 == static_cast<std::size_t>(height_))) continue;
      const std::size_t ny = y + static_cast<std::size_t>(dy + 1) - 1;  // y + dy
      const std::size_t base = ny * w;
      std::size_t q = row_start_[ny];
      const std::size_t end = row_start_[ny + 1];
      for (std::size_t k = row_start_[y]; k < row_start_[y + 1]; ++k) {
        const std::size_t x = cells_[k] - y * w;
        while (q < end && cells_[q] - base + 1 < x) ++q;  // first cell of row ny at x - 1 or later
        for (std::size_t t = q; t < end && cells_[t] - base <= x + 1; ++t) {
          const int dx = static_cast<int>(cells_[t] - base) - static_cast<int>(x);
          if (dx == 0 && dy == 0) continue;
          nb[9 * k + static_cast<std::size_t>(3 * (dy + 1) + dx + 1)] = static_cast<std::int32_t>(t);
        }
      }
    }
  }
  std::vector<FrontierGroup> out;
  std::vector<std::uint8_t>& taken = taken_;
  taken.assign(n, 0);
  std::vector<std::size_t>& queue = queue_;
  for (std::size_t k = 0; k < n; ++k) {
    if (taken[k]) continue;
    taken[k] = 1;
    queue.assign(1, k);
    FrontierGroup g;
    double sx = 0.0, sy = 0.0;
    for (std::size_t h = 0; h < queue.size(); ++h) {
      const CellIndex c = map.cellOf(cells_[queue[h]]);
      g.cells.push_back(c);
      const Point2 p = map.cellToWorld(c);
      sx += p.x;
      sy += p.y;
      for (std::size_t m = 0; m < 9; ++m) {
        const std::int32_t t = nb[9 * queue[h] + m];
        if (t < 0 || taken[static_cast<std::size_t>(t)]) continue;
        taken[static_cast<std::size_t>(t)] = 1;
        queue.push_back(static_cast<std::size_t>(t));
      }
    }
    const double cnt = static_cast<double>(g.cells.size());
    g.centroid = {sx / cnt, sy / cnt};
    g.size_m = cnt * map.resolution();
    if (g.size_m + 1e-9 >= min_size_m) out.push_back(std::move(g));
  }
  return out;
}

}  // namespace gvdtg::frontier
