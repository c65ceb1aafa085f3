// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/frontier/grid_frontiers.hpp"

#include <algorithm>
#include <iterator>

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
    held_valid_ = false;
    return;
  }
  if (delta.changed.empty()) return;
  for (const std::size_t i : delta.changed) {
    const CellIndex c = map.cellOf(i);
    pending_ = pending_.united(CellRect{c.x, c.y, c.x + 1, c.y + 1});
  }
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

std::int64_t FrontierCells::slotOf(int x, int y) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return -1;
  const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x);
  const auto b = cells_.begin() + row_start_[static_cast<std::size_t>(y)];
  const auto e = cells_.begin() + row_start_[static_cast<std::size_t>(y) + 1];
  const auto it = std::lower_bound(b, e, i);
  return it != e && *it == i ? it - cells_.begin() : -1;
}

FrontierCells::Held FrontierCells::grow(const OccupancyGrid& map, std::size_t k,
                                        std::vector<std::uint8_t>& taken) const {
  // findFrontierGroups()'s growth: breadth-first, neighbours in (dy, dx) order, the centroid
  // summed in discovery order.
  Held h{{}, cells_[k], {}, next_stamp_++};
  FrontierGroup& g = h.group;
  std::vector<std::size_t>& queue = queue_;
  taken[k] = 1;
  queue.assign(1, k);
  double sx = 0.0, sy = 0.0;
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const CellIndex c = map.cellOf(cells_[queue[q]]);
    g.cells.push_back(c);
    h.box = h.box.united(CellRect{c.x, c.y, c.x + 1, c.y + 1});
    const Point2 p = map.cellToWorld(c);
    sx += p.x;
    sy += p.y;
    // Rows y - 1, y, y + 1: one search per row for x - 1, then its cells up to x + 1 in order.
    for (int dy = -1; dy <= 1; ++dy) {
      const int y = c.y + dy;
      if (y < 0 || y >= height_) continue;
      const std::size_t base = static_cast<std::size_t>(y) * static_cast<std::size_t>(width_);
      const auto e = cells_.begin() + row_start_[static_cast<std::size_t>(y) + 1];
      auto it = std::lower_bound(cells_.begin() + row_start_[static_cast<std::size_t>(y)], e,
                                 base + static_cast<std::size_t>(std::max(c.x - 1, 0)));
      for (; it != e && *it <= base + static_cast<std::size_t>(c.x) + 1; ++it) {
        if (dy == 0 && *it == base + static_cast<std::size_t>(c.x)) continue;
        const auto t = static_cast<std::size_t>(it - cells_.begin());
        if (taken[t]) continue;
        taken[t] = 1;
        queue.push_back(t);
      }
    }
  }
  const double cnt = static_cast<double>(g.cells.size());
  g.centroid = {sx / cnt, sy / cnt};
  g.size_m = cnt * map.resolution();
  return h;
}

void FrontierCells::regroupAll(const OccupancyGrid& map) const {
  // Groups start at the untaken frontier cells in row-major order (findFrontierGroups()).
  held_.clear();
  std::vector<std::uint8_t>& taken = taken_;
  taken.assign(cells_.size(), 0);
  for (std::size_t k = 0; k < cells_.size(); ++k) {
    if (!taken[k]) held_.push_back(grow(map, k, taken));
  }
  kept_ = 0;
  grown_ = held_.size();
}

void FrontierCells::regroupNear(const OccupancyGrid& map) const {
  // A cell's frontier status changes only within one cell of a changed cell, so a group with no
  // cell within two cells of a change lost no cell and gained no neighbour: it is still a whole
  // group, with the same first cell, so it grows into the same list. The other groups' cells and
  // the cells near the changes are regrouped, seeded in row-major order: every cell of a new
  // group that is not a kept one is among the seeds, so each grows from its first cell.
  const CellRect near = pending_.expanded(2);
  const CellRect retested = pending_.expanded(1).intersected(CellRect{0, 0, width_, height_});
  std::vector<Held> kept;
  std::vector<std::size_t> seeds;
  for (Held& h : held_) {
    if (h.box.intersected(near).empty()) {
      kept.push_back(std::move(h));
      continue;
    }
    for (const CellIndex& c : h.group.cells) {
      if (const std::int64_t t = slotOf(c.x, c.y); t >= 0) seeds.push_back(static_cast<std::size_t>(t));
    }
  }
  for (int y = retested.y0; y < retested.y1; ++y) {
    const std::size_t base = static_cast<std::size_t>(y) * static_cast<std::size_t>(width_);
    const auto e = cells_.begin() + row_start_[static_cast<std::size_t>(y) + 1];
    for (auto it = std::lower_bound(cells_.begin() + row_start_[static_cast<std::size_t>(y)], e,
                                    base + static_cast<std::size_t>(retested.x0));
         it != e && *it < base + static_cast<std::size_t>(retested.x1); ++it) {
      seeds.push_back(static_cast<std::size_t>(it - cells_.begin()));
    }
  }
  std::sort(seeds.begin(), seeds.end());
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
  std::vector<std::uint8_t>& taken = taken_;
  taken.assign(cells_.size(), 0);
  std::vector<Held> grown;
  for (const std::size_t k : seeds) {
    if (!taken[k]) grown.push_back(grow(map, k, taken));
  }
  kept_ = kept.size();
  grown_ = grown.size();
  held_.clear();
  std::merge(std::make_move_iterator(kept.begin()), std::make_move_iterator(kept.end()),
             std::make_move_iterator(grown.begin()), std::make_move_iterator(grown.end()), std::back_inserter(held_),
             [](const Held& a, const Held& b) { return a.first < b.first; });
}

std::vector<FrontierGroup> FrontierCells::groups(const OccupancyGrid& map, double min_size_m) const {
  if (!held_valid_) {
    regroupAll(map);
  } else if (!pending_.empty()) {
    regroupNear(map);
  } else {
    kept_ = held_.size();
    grown_ = 0;
  }
  held_valid_ = true;
  pending_ = {};
  std::vector<FrontierGroup> out;
  stamps_.clear();
  for (const Held& h : held_) {
    if (h.group.size_m + 1e-9 >= min_size_m) {
      out.push_back(h.group);
      stamps_.push_back(h.stamp);
    }
  }
  return out;
}

}  // namespace gvdtg::frontier
