// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/frontier/nearest_frontier_target.hpp"

#include <optional>

#include "grid/internal/robot_reach.hpp"

namespace gvdtg::frontier {

NearestTarget nearestFrontierTarget(const OccupancyGrid& map, Point2 robot, const NearestTargetParams& params,
                                    const std::vector<Point2>& blacklist) {
  NearestTarget out;
  out.groups = findFrontierGroups(map, params.min_frontier_size_m);
  if (out.groups.empty()) return out;
  const internal::RobotReach reach(map, robot, params.inflation_m);
  out.robot_in_bounds = reach.robotInBounds();
  auto blacklisted = [&](Point2 p) {
    for (const Point2& b : blacklist)
      if (distance(p, b) <= params.blacklist_radius_m) return true;
    return false;
  };
  // The nearest reachable, non-blacklisted frontier cell (by path length to where the robot
  // stands to see it); cells near the robot (or approached from near it) only when nothing else is left.
  std::optional<internal::Approach> best;
  for (const bool allow_near : {false, true}) {
    if (best) break;
    for (const auto& g : out.groups)
      for (const auto& c : g.cells) {
        if (!allow_near && distance(map.cellToWorld(c), robot) < params.min_target_distance_m) continue;
        const auto a = reach.approach(c);
        if (!a || (best && a->distance_cells >= best->distance_cells) || blacklisted(map.cellToWorld(c))) continue;
        if (!allow_near && distance(map.cellToWorld(a->stand), robot) < params.min_target_distance_m) continue;
        best = a;
        out.frontier = c;
      }
  }
  if (!best) return out;
  out.found = true;
  out.stand = best->stand;
  out.distance_cells = best->distance_cells;
  out.path = reach.worldPath(best->stand);
  return out;
}

}  // namespace gvdtg::frontier
