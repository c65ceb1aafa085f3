// SPDX-License-Identifier: BSD-3-Clause
#include "grid/internal/robot_reach.hpp"

#include <cmath>
#include <string>

#include "gvdtg/common/error.hpp"
#include "gvdtg/grid/footprint.hpp"

namespace gvdtg::internal {

RobotReach::RobotReach(const OccupancyGrid& map, Point2 robot, double inflation_m) : map_(&map) {
  if (!std::isfinite(inflation_m) || inflation_m < 0.0) {
    throw InvalidParamsError("RobotReach: inflation_m = " + std::to_string(inflation_m) + "; must be finite and >= 0");
  }
  robot_ = map.worldToCell(robot);
  robot_in_bounds_ = map.inBounds(robot_);
  field_.assign(map.size(), kInf);
  if (!robot_in_bounds_) return;
  blocked_ = inflate(map, inflation_m, true);
  const std::size_t ri = map.index(robot_);
  if (blocked_[ri] != 0) {
    // Escape as every planner does (gvdtg::EscapeSearch): the straight slide to the escape cell
    // becomes passable (marked 2), the robot cell in any case.
    const Passable clear_cell = [this](int x, int y) { return clear(x, y); };
    if (const std::optional<CellIndex> e = EscapeSearch().find(map, clear_cell, robot_)) {
      for (const CellIndex& c : supercoverLine(robot_, *e)) {
        if (blocked_[map.index(c)] == 1) blocked_[map.index(c)] = 2;
      }
    }
    blocked_[ri] = 2;
  }
  std::vector<std::uint8_t> pass(blocked_.size());
  for (std::size_t i = 0; i < pass.size(); ++i) pass[i] = blocked_[i] != 1 ? 1 : 0;
  field_ = distanceField(map, robot_, pass);
  approach_offsets_ = diskOffsets(inflation_m / map.resolution() + 1.5);
}

std::optional<Approach> RobotReach::approach(CellIndex target) const {
  if (!map_->inBounds(target)) return std::nullopt;
  // Stand cells must be clear of the inflation: the escape cells around a robot inside it are
  // for leaving it, not for stopping (their disk may touch a wall or the unknown).
  if (reachable(target) && clear(target.x, target.y)) return Approach{target, field_[map_->index(target)]};
  std::optional<Approach> best;
  for (const auto& o : approach_offsets_) {
    const CellIndex p{target.x + o.x, target.y + o.y};
    if (!reachable(p) || !clear(p.x, p.y)) continue;
    const double d = field_[map_->index(p)] + std::hypot(o.x, o.y);
    if ((!best || d < best->distance_cells) && lineOfSight(*map_, p, target)) best = Approach{p, d};
  }
  return best;
}

bool RobotReach::passable(int x, int y) const {
  return map_->inBounds(x, y) && blocked_[map_->index(x, y)] != 1;
}

Passable RobotReach::predicate() const {
  return [this](int x, int y) { return passable(x, y); };
}

std::vector<Point2> RobotReach::worldPath(CellIndex goal) const {
  if (!reachable(goal)) return {};
  const Passable pass = predicate();
  const GridPath p = pathFromDistanceField(*map_, field_, goal, pass);
  if (!p.found()) return {};
  return toWorld(*map_, shortcutPath(p.cells, pass));
}

}  // namespace gvdtg::internal
