// SPDX-License-Identifier: BSD-3-Clause
// TopoGraph's state: the store and the two subsystems that change it, the stats of the last
// cycle, and the arrays the route queries share.
#pragma once

#include <memory>

#include "gvdtg/topology/topo_graph.hpp"
#include "topology/internal/component_joiner.hpp"
#include "topology/internal/graph_maintainer.hpp"
#include "topology/internal/graph_store.hpp"

namespace gvdtg::topology {

struct TopoGraph::Impl {
  TopoGraphParams params;
  internal::GraphStore store;
  internal::GraphMaintainer maintainer;
  internal::ComponentJoiner joiner;
  GraphStats stats;
  std::shared_ptr<const GraphArrays> arrays;  // of the graph as it is
};

namespace internal {

/// The graph's adjacency as arrays.
std::shared_ptr<const GraphArrays> buildArrays(const GraphStore& store);
/// Attaches `from` to the nearest vertex it has a connected straight segment to: fills the tree's
/// source and, when one is found, its attach fields. False when none is.
bool attachSource(const GraphStore& store, Point2 from, ConnectivityOracle& oracle, ShortestPathTree& tree);

}  // namespace internal
}  // namespace gvdtg::topology
