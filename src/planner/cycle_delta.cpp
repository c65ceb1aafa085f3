// SPDX-License-Identifier: BSD-3-Clause
#include "planner/internal/cycle_delta.hpp"

#include <algorithm>
#include <iterator>

namespace gvdtg::planner::internal {

MapDelta MapHistory::updateRaw(const OccupancyGrid& map, std::optional<CellRect> changed) {
  MapDelta d;
  if (changed && !raw_prev_.empty() && raw_prev_.sameGeometry(map)) {
    d = diffWithin(raw_prev_, map, *changed);
    for (const std::size_t i : d.changed) raw_prev_[i] = map[i];
  } else {
    d = diff(raw_prev_, map);
    raw_prev_ = map;
  }
  return d;
}

MapDelta MapHistory::updateWorking(const OccupancyGrid& work, const MapDelta& raw_delta, CellRect rect) {
  MapDelta d;
  if (raw_delta.full_reset || !working_prev_.sameGeometry(work)) {
    d = diff(OccupancyGrid{}, work);
    working_prev_ = work;
  } else {
    d = diffWithin(working_prev_, work, rect);
    for (const std::size_t i : d.changed) working_prev_[i] = work[i];
  }
  return d;
}

MapDelta unitedDelta(const MapDelta& a, const MapDelta& b) {
  MapDelta u;
  std::set_union(a.changed.begin(), a.changed.end(), b.changed.begin(), b.changed.end(), std::back_inserter(u.changed));
  u.bbox = a.bbox.united(b.bbox);
  u.full_reset = a.full_reset || b.full_reset;
  return u;
}

}  // namespace gvdtg::planner::internal
