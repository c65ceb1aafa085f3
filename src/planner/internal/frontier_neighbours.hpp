// SPDX-License-Identifier: BSD-3-Clause
// The GVD nodes near a target: the nearest nodes a stand point may attach to the graph by, and
// the grid frontier groups no GVD frontier disk covers (explorer.uncovered_frontiers).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "gvdtg/frontier/grid_frontiers.hpp"
#include "gvdtg/gvd/gvd_node.hpp"
#include "gvdtg/topology/point_index.hpp"
#include "planner/internal/region_cache.hpp"

namespace gvdtg::planner::internal {

/// GVD nodes a stand point may attach to.
inline constexpr std::size_t kAttachNearest = 12;

/// GvdtgPlanner::nearestNodes(): the ids of the kAttachNearest GVD nodes nearest a stand point,
/// nearest first, ties by id, kept by the stand point's cell while they cannot change.
class NearestNodes {
 public:
  /// `key`: the stand point's cell index. Valid until the next call.
  const std::vector<int>& find(const topology::PointIndex& index, std::size_t key, Point2 stand, int cycle);
  /// Drops the kept answers the GVD change can alter (a node of theirs removed, a node added
  /// within their last distance; all on a reset), and those not asked for in the cycle before `cycle`.
  void onGvdChange(const std::vector<GvdNode>& added, const std::vector<int>& removed, bool reset, int cycle);

 private:
  // A kept answer: valid while no node it holds is removed and no node is added within its
  // last distance. Answers with a tie at that distance are never kept (which of the tied nodes
  // the index returns can depend on its history).
  struct Answer {
    Point2 stand;
    std::vector<int> ids;
    double reach_sq = 0.0;  // squared distance of the last of `ids`
  };
  using Entry = RegionCache<std::size_t, Answer>::Entry;
  RegionCache<std::size_t, Answer> cache_{std::numeric_limits<std::size_t>::max()};
  std::vector<int> scratch_;  // an answer that is not kept
  std::vector<topology::Neighbour> near_;
};

/// GvdtgPlanner::uncoveredFrontierStands(): one stand point per grid frontier group that no
/// GVD frontier disk (grown by 2 cells) covers for the most part.
class UncoveredFrontiers {
 public:
  using Escape = std::function<std::optional<CellIndex>(Point2)>;
  /// `groups` and their `stamps` (FrontierCells::groups() / groupStamps()) on `map`; `covering`
  /// the GVD frontier nodes, ascending by id; `work` the working map (same geometry); `escape`
  /// the escape cell of a point. `cached`: a group's verdict is kept while its stamp stays and
  /// no covering node that came or went since the last cached call can reach it (the escapes
  /// are asked again every call).
  std::vector<Point2> stands(const OccupancyGrid& map, const OccupancyGrid& work,
                             const std::vector<frontier::FrontierGroup>& groups,
                             const std::vector<std::uint64_t>& stamps, const std::vector<const GvdNode*>& covering,
                             const Escape& escape, bool cached);

 private:
  struct Verdict {
    bool covered = false;
    std::vector<CellIndex> tries;  // the cells to try escape() on, in order
    Point2 lo, hi;                 // box of the group's cell centres
  };
  using Entry = RegionCache<std::uint64_t, Verdict>::Entry;
  Verdict judge(const OccupancyGrid& map, const OccupancyGrid& work, const frontier::FrontierGroup& g,
                const std::vector<const GvdNode*>& covering);
  std::vector<const GvdNode*> changedSinceLast(const std::vector<const GvdNode*>& covering,
                                               std::vector<GvdNode>& now) const;
  RegionCache<std::uint64_t, Verdict> cache_{std::numeric_limits<std::size_t>::max()};  // by group stamp
  int calls_ = 0;                  // cached calls: the cache's use counter
  std::vector<GvdNode> covering_;  // the covering nodes of the last cached call, by id
  std::vector<const GvdNode*> near_;
  std::vector<std::pair<double, CellIndex>> by_distance_;
};

}  // namespace gvdtg::planner::internal
