// SPDX-License-Identifier: BSD-3-Clause
// From the chosen route to the path the robot follows: string pulling, grid detours where the
// route's legs are not connected, and keeping the path the robot already follows.
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include "gvdtg/grid/occupancy_grid.hpp"
#include "gvdtg/topology/connectivity_oracle.hpp"

namespace gvdtg::planner::internal {

/// The path the robot follows along `path` (robot first): each kept point jumps to the farthest
/// later point in straight sight; a leg the oracle does not connect becomes a shortcut grid path
/// on `work` (the first leg may instead be clear for the bare disk, or start by stepping to the
/// `escape` cell of the robot). A leg without a grid path stays (the driver's block detection).
std::vector<Point2> refinePath(std::vector<Point2> path, const OccupancyGrid& work,
                               topology::ConnectivityOracle& oracle, double robot_radius_m,
                               const std::function<std::optional<CellIndex>(Point2)>& escape);

/// `last_path` from the robot's projection on it on, ending at `goal`, while every leg is still
/// connected (the robot's own leg may be clear for the bare disk instead); nullopt when the
/// robot is more than 0.3 m off the path or a leg is blocked.
std::optional<std::vector<Point2>> trimmedLastPath(const std::vector<Point2>& last_path, Point2 robot, Point2 goal,
                                                   const OccupancyGrid& work, topology::ConnectivityOracle& oracle,
                                                   double robot_radius_m);

}  // namespace gvdtg::planner::internal
