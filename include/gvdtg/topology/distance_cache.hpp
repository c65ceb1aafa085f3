// SPDX-License-Identifier: BSD-3-Clause
// Graph distances from many sources at once, with the searches kept between calls and repaired
// after the graph changes (docs/topology.md). The cache belongs to its user, so the graph's own
// queries stay read-only.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "gvdtg/topology/topo_graph.hpp"

namespace gvdtg::topology {

class DistanceCache {
 public:
  DistanceCache();
  DistanceCache(const DistanceCache& other);
  DistanceCache& operator=(const DistanceCache& other);
  DistanceCache(DistanceCache&&) noexcept;  ///< the moved-from cache may only be assigned or destroyed
  DistanceCache& operator=(DistanceCache&&) noexcept;
  ~DistanceCache();

  /// Route lengths [m] from each of `sources` to each of its `targets` on `graph`: result[s][t] ==
  /// graph.shortestPaths(sources[s], oracle).distanceTo(targets[s][t]) (+inf when unreachable or
  /// not a vertex), bit for bit. One array snapshot of the graph serves every source, and each
  /// search stops once all its targets are settled. A search is kept for the next calls (per
  /// source vertex, while its source is asked for) and answers again when it settled the targets
  /// asked and no graph change since can alter a distance it settled (see searchCounts()). Kept
  /// searches of another graph, or of this one before a rebuild, are dropped.
  /// @throw InvalidParamsError if the two sizes differ.
  std::vector<std::vector<double>> distancesFrom(const TopoGraph& graph, const std::vector<Point2>& sources,
                                                 const std::vector<std::vector<VertexRef>>& targets,
                                                 ConnectivityOracle& oracle);
  /// distancesFrom()'s sources so far: answered by a new search, or by a kept one.
  struct SearchCounts {
    std::size_t searched = 0;
    std::size_t reused = 0;
  };
  const SearchCounts& searchCounts() const;

  struct State;  ///< opaque: the kept searches and buffers (src/topology/internal/kept_search.hpp)

 private:
  std::unique_ptr<State> state_;
};

}  // namespace gvdtg::topology
