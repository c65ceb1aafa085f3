// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/planner/bounded_planner.hpp"

#include <algorithm>
#include <utility>

#include "gvdtg/common/error.hpp"
#include "gvdtg/grid/polygon.hpp"

namespace gvdtg::planner {

void BoundaryParams::validate() const {
  if (!polygon.empty()) validatePolygon(polygon, "boundary.polygon");
}

BoundedPlanner::BoundedPlanner(std::unique_ptr<ExplorationPlanner> inner, std::vector<Point2> polygon)
    : inner_(std::move(inner)) {
  if (!inner_) throw InvalidParamsError("BoundedPlanner: no planner to wrap");
  setPolygon(std::move(polygon));
}

void BoundedPlanner::setPolygon(std::vector<Point2> polygon) {
  BoundaryParams{polygon}.validate();
  polygon_ = std::move(polygon);
  inside_.clear();
  full_ = true;
}

void BoundedPlanner::reset() {
  inner_->reset();
  full_ = true;
}

ReanchorResult BoundedPlanner::reanchor(const MapFrame& from, const MapFrame& to) {
  inside_.clear();
  full_ = true;
  return inner_->reanchor(from, to);
}

Plan BoundedPlanner::plan(const PlanRequest& request) {
  if (polygon_.empty()) {
    // Just cleared: the wrapped planner last saw the masked map, which differs from this one
    // outside the request's changed rectangle too.
    const bool whole = full_;
    full_ = false;
    if (!whole) return inner_->plan(request);
    return inner_->plan({request.map, request.robot, request.time_s, std::nullopt, request.debug_layers});
  }
  const OccupancyGrid& map = request.map;
  if (!masked_.sameGeometry(map) || inside_.size() != map.size()) {
    inside_ = polygonCells(map, polygon_);
    full_ = true;
  }
  CellRect rect = map.bounds();
  if (!full_ && request.changed) {
    const CellRect& c = *request.changed;
    rect = {std::max(0, c.x0), std::max(0, c.y0), std::min(map.width(), c.x1), std::min(map.height(), c.y1)};
  }
  if (full_) masked_ = map;
  for (int y = rect.y0; y < rect.y1; ++y) {
    for (int x = rect.x0; x < rect.x1; ++x) {
      const std::size_t i = map.index(x, y);
      const CellState s = map[i];
      masked_[i] = s == CellState::Unknown && !inside_[i] ? CellState::Occupied : s;
    }
  }
  // A new mask changes cells anywhere: the wrapped planner compares the whole map once.
  const std::optional<CellRect> changed = full_ ? std::nullopt : request.changed;
  full_ = false;
  PlanRequest inner{masked_, request.robot, request.time_s, changed, request.debug_layers};
  return inner_->plan(inner);
}

}  // namespace gvdtg::planner
