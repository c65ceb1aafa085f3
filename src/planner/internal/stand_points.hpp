// SPDX-License-Identifier: BSD-3-Clause
// Where the robot stands for a frontier: a GVD node's stand point, and the escape cell of a
// point inside the inflation band. Both answers are kept while the map and mask inside the
// cells they read stay the same.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "gvdtg/grid/footprint.hpp"
#include "gvdtg/grid/map_delta.hpp"
#include "gvdtg/gvd/gvd_node.hpp"
#include "gvdtg/topology/connectivity_oracle.hpp"
#include "planner/internal/region_cache.hpp"

namespace gvdtg::planner::internal {

/// GvdtgPlanner::standPoint(): the node's centre, or the nearest cell (centre) of its disk, up
/// to 1.5 m, that the oracle finds passable (row-major first among equally near ones).
class StandPoints {
 public:
  /// `cached`: the answer kept by node id (a node never changes under its id) while the mask
  /// keeps every cell of the node's disk; `cycle` marks it used.
  std::optional<Point2> find(const OccupancyGrid& work, const topology::ConnectivityOracle& oracle, const GvdNode& n,
                             bool cached, int cycle);
  /// Drops the kept answers whose disk a mask change reaches, and those not asked for in the
  /// cycle before `cycle` (their node left the frontiers or the map).
  void onMaskChange(const MapDelta& mask_delta, int cycle);

 private:
  std::optional<Point2> search(const OccupancyGrid& work, const topology::ConnectivityOracle& oracle, const GvdNode& n,
                               int r);
  std::vector<std::vector<CellIndex>> offsets_;  // the disks by radius, nearest first
  RegionCache<int, std::optional<Point2>> cache_{200000};
};

/// The escape cell (gvdtg::EscapeSearch over the oracle's mask) of a point inside the inflation
/// band, kept by cell until a map or mask change reaches its window.
class EscapeCells {
 public:
  std::optional<CellIndex> find(const OccupancyGrid& work, const topology::ConnectivityOracle& oracle, Point2 p);
  /// Drops the kept answers whose window a working-map or mask change reaches.
  void onMapChange(const MapDelta& work_delta, const MapDelta& mask_delta);

 private:
  EscapeSearch search_;
  RegionCache<std::size_t, std::optional<CellIndex>> cache_{200000};  // by cell index
};

}  // namespace gvdtg::planner::internal
