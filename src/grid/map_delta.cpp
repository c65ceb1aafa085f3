// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/grid/map_delta.hpp"

#include <algorithm>

#include "gvdtg/common/error.hpp"

namespace gvdtg {
namespace {

void addChanged(MapDelta& d, const OccupancyGrid& g, std::size_t i) {
  d.changed.push_back(i);
  const CellIndex c = g.cellOf(i);
  d.bbox = d.bbox.united(CellRect{c.x, c.y, c.x + 1, c.y + 1});
}

}  // namespace

MapDelta diff(const OccupancyGrid& previous, const OccupancyGrid& current) {
  MapDelta d;
  if (previous.empty() || !previous.sameGeometry(current)) {
    d.full_reset = true;
    for (std::size_t i = 0; i < current.size(); ++i) {
      if (current[i] != CellState::Unknown) addChanged(d, current, i);
    }
    return d;
  }
  const auto& a = previous.data();
  const auto& b = current.data();
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (a[i] != b[i]) addChanged(d, current, i);
  }
  return d;
}

MapDelta diffWithin(const OccupancyGrid& previous, const OccupancyGrid& current, CellRect hint) {
  if (previous.empty() || !previous.sameGeometry(current)) return diff(previous, current);
  MapDelta d;
  const CellRect r = hint.intersected(current.bounds());
  for (int y = r.y0; y < r.y1; ++y) {
    for (int x = r.x0; x < r.x1; ++x) {
      const std::size_t i = current.index(x, y);
      if (previous[i] != current[i]) addChanged(d, current, i);
    }
  }
  return d;
}

}  // namespace gvdtg
