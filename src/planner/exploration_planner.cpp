// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/planner/exploration_planner.hpp"

#include <cmath>
#include <sstream>

namespace gvdtg {

const char* toString(PlanStatus s) {
  switch (s) {
    case PlanStatus::Goal:
      return "goal";
    case PlanStatus::Done:
      return "done";
    case PlanStatus::Stuck:
      return "stuck";
  }
  return "?";
}

std::optional<CellIndex> wholeCellShift(const MapFrame& from, const MapFrame& to) {
  if (!(from.resolution > 0.0) || std::abs(from.resolution - to.resolution) > 1e-9 * from.resolution) {
    return std::nullopt;
  }
  const double dx = (to.origin.x - from.origin.x) / from.resolution;
  const double dy = (to.origin.y - from.origin.y) / from.resolution;
  if (std::abs(dx - std::round(dx)) > 1e-3 || std::abs(dy - std::round(dy)) > 1e-3) return std::nullopt;
  return CellIndex{static_cast<int>(std::lround(dx)), static_cast<int>(std::lround(dy))};
}

std::string describeFrameChange(const MapFrame& from, const MapFrame& to) {
  std::ostringstream os;
  os << from.width << "x" << from.height << " @ " << from.resolution << " m, origin (" << from.origin.x << ", "
     << from.origin.y << ") -> " << to.width << "x" << to.height << " @ " << to.resolution << " m, origin ("
     << to.origin.x << ", " << to.origin.y << ")";
  return os.str();
}

ReanchorResult ExplorationPlanner::reanchor(const MapFrame& from, const MapFrame& to) {
  if (!wholeCellShift(from, to)) {
    reset();
    return {false, "reset: the map frame changed by more than whole cells (" + describeFrameChange(from, to) + ")"};
  }
  return {true, "kept: world-frame state carries over (" + describeFrameChange(from, to) + ")"};
}

}  // namespace gvdtg
