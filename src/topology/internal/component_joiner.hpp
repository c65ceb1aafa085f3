// SPDX-License-Identifier: BSD-3-Clause
// Joins the graph's components with the paper's switching connection: the shortest straight
// collision-free link between GVD nodes of two components, else bidirectional A* on the inflated
// grid (docs/topology.md).
#pragma once

#include <cstdint>
#include <unordered_set>
#include <vector>

#include "gvdtg/topology/free_space_probe.hpp"
#include "gvdtg/topology/mean_shift.hpp"
#include "topology/internal/graph_maintainer.hpp"
#include "topology/internal/graph_store.hpp"

namespace gvdtg::topology::internal {

class ComponentJoiner {
 public:
  void clear() { failed_astar_.clear(); }
  /// The mask changed: A* may now succeed where it failed.
  void forgetFailures() { failed_astar_.clear(); }
  /// Joins the components of joinable vertices (topological centres and the GVD nodes `nodes`
  /// does not keep stranded)
  /// until one is left or none can be joined; counts in `stats` (components, joins, failures).
  void join(GraphStore& store, const GraphMaintainer& nodes, const MeanShift& clusters, ConnectivityOracle& oracle,
            const TopoGraphParams& params, GraphStats& stats);

 private:
  struct Components;
  /// The graph was one component at the end of the last call, and local searches show the edges
  /// and vertices removed since and the vertices added since left it one component. False when
  /// they cannot show it (within a few hundred vertices each).
  bool stillOneComponent(const GraphStore& store, const GraphMaintainer& nodes);
  /// One join of component `x` to another by a straight link; false when none is connected.
  bool joinByLink(GraphStore& store, const GraphMaintainer& nodes, Components& comps, int x, const MeanShift& clusters,
                  ConnectivityOracle& oracle, const TopoGraphParams& params, GraphStats& stats);
  /// One join of component `x` to another by A*, nearest component first; false when every one fails.
  bool joinByAStar(GraphStore& store, Components& comps, int x, ConnectivityOracle& oracle, FreeSpaceProbe& space,
                   GraphStats& stats);

  // (u, v) pairs A* failed on since the last mask change (only asked for membership).
  std::unordered_set<std::uint64_t> failed_astar_;
  // stillOneComponent()'s per-key stamps and search queue, kept between calls.
  std::vector<std::uint32_t> added_mark_, proven_mark_, visit_mark_;
  std::uint32_t stamp_ = 0;
  std::vector<std::uint32_t> queue_;
  // The free-space probe's per-cell marks, kept between the cycles that flood the components.
  FreeSpaceProbe::Marks probe_marks_;
};

}  // namespace gvdtg::topology::internal
