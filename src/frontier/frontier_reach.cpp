// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/frontier/frontier_reach.hpp"

#include <limits>

#include "gvdtg/frontier/grid_frontiers.hpp"
#include "gvdtg/grid/grid_algorithms.hpp"

namespace gvdtg::frontier {

FrontierReach::FrontierReach(const OccupancyGrid& map, Point2 robot, double inflation_m) : map_(map) {
  const CellIndex rc = map.worldToCell(robot);
  if (!map.inBounds(rc)) return;
  const std::vector<std::uint8_t> blocked = inflate(map, inflation_m, true);
  if (blocked[map.index(rc)]) return;
  labels_ = labelComponents(map, passableFromMask(map, blocked));
  robot_label_ = labels_[map.index(rc)];
  offsets_ = diskOffsets(inflation_m / map.resolution() + 1.5);
}

bool FrontierReach::reachable(CellIndex f) const {
  if (!valid()) return false;
  for (const CellIndex& o : offsets_) {
    const CellIndex s{f.x + o.x, f.y + o.y};
    if (map_.inBounds(s) && labels_[map_.index(s)] == robot_label_ && lineOfSight(map_, s, f)) return true;
  }
  return false;
}

CellIndex FrontierReach::anyReachableFrontier(double min_size_m) const {
  if (!valid()) return {-1, -1};
  for (const auto& g : findFrontierGroups(map_, min_size_m))
    for (const CellIndex& c : g.cells)
      if (reachable(c)) return c;
  return {-1, -1};
}

CellIndex FrontierReach::nearestReachedCell(CellIndex c) const {
  CellIndex best{-1, -1};
  if (!valid()) return best;
  long long best_d2 = std::numeric_limits<long long>::max();
  for (int y = 0; y < map_.height(); ++y) {
    for (int x = 0; x < map_.width(); ++x) {
      if (labels_[map_.index(CellIndex{x, y})] != robot_label_) continue;
      const long long dx = x - c.x, dy = y - c.y;
      if (dx * dx + dy * dy < best_d2) {
        best_d2 = dx * dx + dy * dy;
        best = {x, y};
      }
    }
  }
  return best;
}

}  // namespace gvdtg::frontier
