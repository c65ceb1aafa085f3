// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/grid/footprint.hpp"

#include <algorithm>
#include <cmath>

namespace gvdtg {

int FootprintMask::reachCells(double resolution) const {
  return inflation_m_ > 0.0 ? static_cast<int>(std::ceil(inflation_m_ / resolution + 0.5)) + 1 : 0;
}

void FootprintMask::reset(const OccupancyGrid& grid) {
  grid_ = grid;
  blocked_.assign(grid_.size(), 1);
  compute(grid_.bounds());
}

void FootprintMask::compute(CellRect region) {
  region = region.intersected(grid_.bounds());
  if (region.empty()) return;
  if (inflation_m_ <= 0.0) {
    for (int y = region.y0; y < region.y1; ++y) {
      for (int x = region.x0; x < region.x1; ++x) {
        blocked_[grid_.index(x, y)] = grid_(x, y) == CellState::Free ? 0 : 1;
      }
    }
    return;
  }
  // Inflate a crop whose border lies farther than the inflation reach from `region`, so the crop's
  // own edge (treated as a wall by inflate()) cannot influence the cells written back.
  const int margin = static_cast<int>(std::ceil(inflation_m_ / grid_.resolution() + 0.5)) + 1;
  const CellRect crop = region.expanded(margin).intersected(grid_.bounds());
  OccupancyGrid sub(crop.width(), crop.height(), grid_.resolution(),
                    grid_.origin() + Point2{crop.x0 * grid_.resolution(), crop.y0 * grid_.resolution()});
  for (int y = crop.y0; y < crop.y1; ++y) {
    for (int x = crop.x0; x < crop.x1; ++x) sub(x - crop.x0, y - crop.y0) = grid_(x, y);
  }
  const std::vector<std::uint8_t> m = inflate(sub, inflation_m_, true);
  for (int y = region.y0; y < region.y1; ++y) {
    for (int x = region.x0; x < region.x1; ++x) blocked_[grid_.index(x, y)] = m[sub.index(x - crop.x0, y - crop.y0)];
  }
}

MapDelta FootprintMask::update(const OccupancyGrid& grid, const MapDelta& delta) {
  MapDelta out;
  if (delta.changed.empty()) return out;
  for (const std::size_t i : delta.changed) grid_[i] = grid[i];
  const CellRect region = delta.bbox.expanded(reachCells(grid_.resolution())).intersected(grid_.bounds());
  std::vector<std::uint8_t> before;
  before.reserve(static_cast<std::size_t>(region.width()) * static_cast<std::size_t>(region.height()));
  for (int y = region.y0; y < region.y1; ++y) {
    for (int x = region.x0; x < region.x1; ++x) before.push_back(blocked_[grid_.index(x, y)]);
  }
  compute(region);
  std::size_t k = 0;
  for (int y = region.y0; y < region.y1; ++y) {
    for (int x = region.x0; x < region.x1; ++x, ++k) {
      const std::size_t i = grid_.index(x, y);
      if (before[k] != blocked_[i]) {
        out.changed.push_back(i);
        out.bbox = out.bbox.united(CellRect{x, y, x + 1, y + 1});
      }
    }
  }
  return out;
}

std::optional<CellIndex> EscapeSearch::find(const OccupancyGrid& map, const Passable& passable, CellIndex from) {
  if (passable(from.x, from.y)) return from;
  const int r = static_cast<int>(std::ceil(kEscapeRadiusM / map.resolution()));
  if (radius_ != r) {
    radius_ = r;
    offsets_.clear();
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) offsets_.push_back({dx, dy});
    }
    // Stable: equal distances keep the raster order.
    std::stable_sort(offsets_.begin(), offsets_.end(),
                     [](CellIndex a, CellIndex b) { return a.x * a.x + a.y * a.y < b.x * b.x + b.y * b.y; });
  }
  for (const CellIndex& o : offsets_) {
    const CellIndex n{from.x + o.x, from.y + o.y};
    if (!map.inBounds(n) || !passable(n.x, n.y)) continue;
    // Only cells the robot can slide to: free on the raw line.
    if (lineOfSight(map, from, n)) return n;
  }
  return std::nullopt;
}

bool diskLegClear(const OccupancyGrid& g, Point2 a, Point2 b, double radius_m) {
  const double res = g.resolution();
  const int n = std::max(1, static_cast<int>(std::ceil(distance(a, b) / (0.25 * res))));
  const int reach = static_cast<int>(std::ceil(radius_m / res)) + 1;
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    const Point2 p{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
    const CellIndex c = g.worldToCell(p);
    for (int dy = -reach; dy <= reach; ++dy) {
      for (int dx = -reach; dx <= reach; ++dx) {
        const int x = c.x + dx;
        const int y = c.y + dy;
        if (g.get(x, y) == CellState::Free) continue;
        const Point2 lo{g.origin().x + x * res, g.origin().y + y * res};
        const double ex = std::max({lo.x - p.x, 0.0, p.x - (lo.x + res)});
        const double ey = std::max({lo.y - p.y, 0.0, p.y - (lo.y + res)});
        if (ex * ex + ey * ey < radius_m * radius_m) return false;
      }
    }
  }
  return true;
}

}  // namespace gvdtg
