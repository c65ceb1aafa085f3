// SPDX-License-Identifier: BSD-3-Clause
// What changed since the last planning cycle, map by map: each stage is updated from the change
// of the map it reads, so one cycle costs O(change), not O(map).
#pragma once

#include <optional>

#include "gvdtg/grid/map_delta.hpp"
#include "gvdtg/grid/occupancy_grid.hpp"

namespace gvdtg::planner::internal {

/// The changes of one cycle and who reads them.
struct CycleDelta {
  MapDelta raw;       ///< the explored map: the denoiser, the blacklist, frontier tests on the raw map
  MapDelta work;      ///< the working (denoised) map: the GVD sampler, the oracle, escape cells
  MapDelta mask;      ///< the oracle's passability mask: clustering, graph, stand points, escape cells
  MapDelta frontier;  ///< the frontier map: the frontier detector (on the raw map: raw and work united)
};

/// The previous cycle's raw and working maps, kept to diff the next ones against.
class MapHistory {
 public:
  /// The change from the kept raw map to `map`, which is kept instead. `changed` (when given,
  /// and the geometry is the same) bounds the change: only that rectangle is diffed and copied.
  MapDelta updateRaw(const OccupancyGrid& map, std::optional<CellRect> changed);
  /// The change from the kept working map to `work` (the denoiser's map), which is kept
  /// instead; `rect` bounds it unless the raw map was reset or the geometry changed.
  MapDelta updateWorking(const OccupancyGrid& work, const MapDelta& raw_delta, CellRect rect);
  const OccupancyGrid& raw() const { return raw_prev_; }

 private:
  OccupancyGrid raw_prev_;
  OccupancyGrid working_prev_;
};

/// The union of two deltas of maps of one geometry (changed cells ascending, boxes united).
MapDelta unitedDelta(const MapDelta& a, const MapDelta& b);

}  // namespace gvdtg::planner::internal
