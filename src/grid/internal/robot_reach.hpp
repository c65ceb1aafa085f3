// SPDX-License-Identifier: BSD-3-Clause
// Where the robot disk can go on the explored map: the grid frontier search and the explore_lite baseline.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "gvdtg/grid/grid_algorithms.hpp"

namespace gvdtg::internal {

/// Where the robot should stand to reach `target`, and the path length of getting there.
struct Approach {
  CellIndex stand;        ///< a reached cell (== target when the target itself is reached)
  double distance_cells;  ///< field[stand] + straight distance stand -> target [cells]
};

/// Path distances from the robot over the explored map inflated by `inflation_m` (Unknown blocks).
/// A frontier cell touches unknown, so it is always inside the inflation: it is *approached* from
/// a reached cell clear of the inflation within `inflation_m` + 1.5 cells that sees it over
/// known-free cells (escape cells are never stand cells).
/// The robot's own cell is always passable; when it lies inside the inflation, the cells of the
/// straight line to its escape cell (gvdtg::EscapeSearch: the nearest clear cell within 0.5 m in
/// sight) are passable too, the way GVD-TG leaves the inflation.
class RobotReach {
 public:
  /// @throw InvalidParamsError if inflation_m is negative or not finite.
  RobotReach(const OccupancyGrid& map, Point2 robot, double inflation_m);

  bool robotInBounds() const { return robot_in_bounds_; }
  CellIndex robotCell() const { return robot_; }
  /// Distance field [cells], +inf where unreachable.
  const std::vector<float>& field() const { return field_; }
  bool reachable(CellIndex c) const { return map_->inBounds(c) && field_[map_->index(c)] < kInf; }
  double distanceM(CellIndex c) const { return field_[map_->index(c)] * map_->resolution(); }
  /// Best approach of `target` (see the class comment), or nullopt.
  std::optional<Approach> approach(CellIndex target) const;
  /// True when the robot disk may stand on (x, y) (including the escape cells).
  bool passable(int x, int y) const;
  /// True when (x, y) is clear of the inflation (escape cells excluded).
  bool clear(int x, int y) const { return map_->inBounds(x, y) && blocked_[map_->index(x, y)] == 0; }
  Passable predicate() const;
  /// Grid path robot -> goal, shortcut by line of sight, as world points (empty if unreachable).
  std::vector<Point2> worldPath(CellIndex goal) const;

 private:
  static constexpr float kInf = std::numeric_limits<float>::infinity();
  const OccupancyGrid* map_;
  CellIndex robot_{};
  bool robot_in_bounds_ = false;
  std::vector<std::uint8_t> blocked_;  ///< 1 = inflated obstacle/unknown, 2 = escape cell (passable)
  std::vector<float> field_;
  std::vector<CellIndex> approach_offsets_;
};

}  // namespace gvdtg::internal
