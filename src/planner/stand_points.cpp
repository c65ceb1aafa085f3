// SPDX-License-Identifier: BSD-3-Clause
#include "planner/internal/stand_points.hpp"

#include <algorithm>
#include <cmath>

#include "gvdtg/grid/grid_algorithms.hpp"

namespace gvdtg::planner::internal {

std::optional<Point2> StandPoints::find(const OccupancyGrid& work, const topology::ConnectivityOracle& oracle,
                                        const GvdNode& n, bool cached, int cycle) {
  const int r = static_cast<int>(std::ceil(std::min(n.radius_m, 1.5) / work.resolution()));
  if (!cached) return search(work, oracle, n, r);
  // The answer reads the mask at the node's centre and inside its disk only.
  const auto [e, fresh] = cache_.findOrAdd(n.id, cycle);
  if (fresh) {
    const CellIndex c = work.worldToCell(n.position);
    e->box = CellRect{c.x, c.y, c.x + 1, c.y + 1}.united(
        CellRect{n.cell.x - r, n.cell.y - r, n.cell.x + r + 1, n.cell.y + r + 1});
    e->value = search(work, oracle, n, r);
  }
  return e->value;
}

std::optional<Point2> StandPoints::search(const OccupancyGrid& work, const topology::ConnectivityOracle& oracle,
                                          const GvdNode& n, int r) {
  if (oracle.passable(n.position)) return n.position;
  // The nearest passable cell of the disk, the first in row-major order among equally near
  // ones: the disk's offsets sorted by (distance, dy, dx), tried until one is passable.
  if (static_cast<std::size_t>(r) >= offsets_.size()) offsets_.resize(static_cast<std::size_t>(r) + 1);
  std::vector<CellIndex>& offsets = offsets_[static_cast<std::size_t>(r)];
  if (offsets.empty()) {
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        if (dx * dx + dy * dy <= r * r) offsets.push_back({dx, dy});
      }
    }
    std::stable_sort(offsets.begin(), offsets.end(),
                     [](CellIndex a, CellIndex b) { return a.x * a.x + a.y * a.y < b.x * b.x + b.y * b.y; });
  }
  for (const CellIndex& o : offsets) {
    const CellIndex c{n.cell.x + o.x, n.cell.y + o.y};
    if (work.inBounds(c) && oracle.passable(work.cellToWorld(c))) return work.cellToWorld(c);
  }
  return std::nullopt;
}

void StandPoints::onMaskChange(const MapDelta& mask_delta, int cycle) {
  cache_.dropReaching(mask_delta.full_reset, {mask_delta.bbox});
  cache_.evictUnusedBefore(cycle - 1);
}

std::optional<CellIndex> EscapeCells::find(const OccupancyGrid& work, const topology::ConnectivityOracle& oracle,
                                           Point2 p) {
  const CellIndex c = work.worldToCell(p);
  if (oracle.passable(p)) return c;
  if (!work.inBounds(c)) return search_.find(work, oracle.passablePredicate(), c);
  // The answer reads the working map and the mask inside its window only (the search offsets
  // and the lines of sight to them, which stay in the box of their two ends).
  const auto [e, fresh] = cache_.findOrAdd(work.index(c), 0);
  if (fresh) {
    e->value = search_.find(work, oracle.passablePredicate(), c);
    const int r = static_cast<int>(std::ceil(kEscapeRadiusM / work.resolution()));
    e->box = CellRect{c.x - r, c.y - r, c.x + r + 1, c.y + r + 1};
  }
  return e->value;
}

void EscapeCells::onMapChange(const MapDelta& work_delta, const MapDelta& mask_delta) {
  cache_.dropReaching(work_delta.full_reset || mask_delta.full_reset, {work_delta.bbox, mask_delta.bbox});
}

}  // namespace gvdtg::planner::internal
