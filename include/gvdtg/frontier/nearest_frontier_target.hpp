// SPDX-License-Identifier: BSD-3-Clause
// The nearest reachable grid frontier (Yamauchi 1997): the search of the nearest-frontier
// baseline, and the GVD-TG planner's grid fallback when no GVD cell is a frontier.
#pragma once

#include <vector>

#include "gvdtg/frontier/grid_frontiers.hpp"
#include "gvdtg/grid/occupancy_grid.hpp"

namespace gvdtg::frontier {

struct NearestTargetParams {
  double inflation_m = 0.155;        ///< robot radius + clearance margin: the map's inflation [m], >= 0
  double min_frontier_size_m = 0.3;  ///< groups shorter than this (cells x resolution) are dropped [m]
  double blacklist_radius_m = 0.3;   ///< frontier cells this close to a blacklisted point are skipped [m]
  double min_target_distance_m =
      0.0;  ///< frontier cells (or stand cells) nearer the robot only when no other is left [m]
};

/// The answer of nearestFrontierTarget().
struct NearestTarget {
  std::vector<FrontierGroup> groups;  ///< findFrontierGroups(map, min_frontier_size_m)
  bool robot_in_bounds = false;       ///< false also when `groups` is empty (the search did not run)
  bool found = false;                 ///< a reachable, non-blacklisted frontier cell was found
  CellIndex frontier{};               ///< the chosen frontier cell (when found)
  CellIndex stand{};                  ///< where the robot stands to see it (when found)
  double distance_cells = 0.0;        ///< path length robot -> stand + straight stand -> frontier [cells]
  std::vector<Point2> path;           ///< grid path robot -> stand, shortcut by line of sight [m]
};

/// Frontier cells = known-free cells 8-adjacent to unknown, 8-connected groups, small groups
/// dropped; the target = the reachable frontier cell nearest by grid path distance on `map`
/// inflated by inflation_m (Unknown blocks), approached from a reached cell clear of the
/// inflation that sees it (the robot's own cell inside the inflation may escape it). Ties go to
/// the first found (row-major group order, then BFS order in the group), so the choice is
/// deterministic. Cells within `blacklist_radius_m` (<=) of a `blacklist` point are skipped; cells
/// within min_target_distance_m of the robot, or approached from a stand cell that is, only when
/// no other is reachable. @throw InvalidParamsError if inflation_m is negative or not finite.
NearestTarget nearestFrontierTarget(const OccupancyGrid& map, Point2 robot, const NearestTargetParams& params,
                                    const std::vector<Point2>& blacklist);

}  // namespace gvdtg::frontier
