// SPDX-License-Identifier: BSD-3-Clause
// How much Unknown a stand point sees (rays through Unknown, stopped by Occupied), and the
// deferred-pocket test built on it (ViewpointParams::pocket_gain_m2).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "gvdtg/grid/map_delta.hpp"
#include "gvdtg/gvd/gvd_node.hpp"
#include "gvdtg/planner/viewpoint_selector.hpp"
#include "planner/internal/region_cache.hpp"

namespace gvdtg::planner::internal {

class RayVisibility {
 public:
  /// Unknown cells of `map` [m² of cells] that 180 rays (every 2°) of `range_m` from `stand`
  /// cross, through Unknown, stopped by Occupied and the map edge, counting up to `cap` cells.
  /// Kept by (stand cell, range) while `map` keeps every cell of its (2 range + 1)² window (a
  /// count stopped at a cap answers any cap up to it).
  double visibleUnknown(const OccupancyGrid& map, Point2 stand, std::size_t cap, double range_m);
  /// `map` (the frontier map) is the raw or the working map: its changes lie in one of the boxes.
  void onMapChange(const MapDelta& raw_delta, const MapDelta& work_delta);

 private:
  struct Count {
    std::size_t cap = 0, count = 0;
  };
  void buildRays(int r);
  void deriveTables(int map_width, int r);
  std::size_t countRays(const OccupancyGrid& map, CellIndex c0, int r, std::size_t cap);

  int range_ = -1;                   // the ray table, built up to this range [cells]
  std::vector<CellIndex> cells_;     // ... cells of all rays, as offsets
  std::vector<int> steps_;           // ... the half-cell step first reaching each
  std::vector<std::size_t> starts_;  // ... ray k is [starts[k], starts[k + 1])
  std::vector<std::uint32_t> seen_;  // ... cells counted in call stamp_, over the (2 range + 1)^2 window
  std::uint32_t stamp_ = 0;
  std::vector<std::uint32_t> slot_;  // ... each cell's slot in seen_
  std::vector<std::ptrdiff_t> lin_;  // ... each cell's offset in a map of width width_
  int width_ = -1;
  std::vector<std::size_t> ends_;  // ... ray k read over [starts[k], ends[k]) at range ends_r_
  int ends_r_ = -1;
  RegionCache<std::uint64_t, Count> cache_{100000};
};

/// The deferred-pocket test: a candidate at `stand` (of frontier node `n`, nullptr for a grid
/// frontier) farther than pocket_grab_m from the robot whose stand point sees less than
/// pocket_gain_m2 of Unknown. An open-space node (radius r_max) sees r_max farther: it touches
/// its Unknown only at its rim, and that is what the robot would see from there.
bool isPocket(RayVisibility& rays, const OccupancyGrid& frontier_map, const ViewpointParams& vp, double r_max_m,
              Point2 robot, Point2 stand, const GvdNode* n);

}  // namespace gvdtg::planner::internal
