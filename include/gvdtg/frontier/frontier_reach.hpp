// SPDX-License-Identifier: BSD-3-Clause
// Which frontier cells the robot disk can reach on a map: the test the planner's honest end and
// the reliability invariants both use.
#pragma once

#include <cstdint>
#include <vector>

#include "gvdtg/grid/occupancy_grid.hpp"

namespace gvdtg::frontier {

/// Reachability of frontiers for the robot disk: blocked = inflate(map, inflation_m, unknown
/// blocks); the robot's component = labelComponents() of the unblocked cells holding the robot's
/// cell (which must be unblocked: `valid()`). A frontier cell f (isFrontierCell(); it touches
/// Unknown, so it is always blocked) is reachable when a cell s of the robot's component lies
/// within inflation_m / res + 1.5 cells (centre distance) of f and lineOfSight(map, s, f) holds.
class FrontierReach {
 public:
  FrontierReach(const OccupancyGrid& map, Point2 robot, double inflation_m);
  /// Whether the robot's cell is clear of the inflation (otherwise nothing is reachable).
  bool valid() const { return robot_label_ >= 0; }
  bool reachable(CellIndex f) const;
  /// A reachable cell of a frontier group of at least min_size_m, or {-1, -1}.
  CellIndex anyReachableFrontier(double min_size_m) const;
  /// The cell of the robot's component nearest to `c` (straight-line), or {-1, -1} when invalid.
  CellIndex nearestReachedCell(CellIndex c) const;

 private:
  const OccupancyGrid& map_;
  std::vector<int> labels_;
  std::vector<CellIndex> offsets_;
  int robot_label_ = -1;
};

}  // namespace gvdtg::frontier
