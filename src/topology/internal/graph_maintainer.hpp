// SPDX-License-Identifier: BSD-3-Clause
// Keeps the graph's vertices and local edges in step with the clustering and the robot's mask:
// GVD nodes and topological centres as vertices, "gvd" edges between touching GVD disks, one
// "center" edge per labelled GVD node, and the edges a mask change blocks dropped.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <unordered_set>
#include <vector>

#include "gvdtg/grid/map_delta.hpp"
#include "gvdtg/topology/mean_shift.hpp"
#include "topology/internal/graph_store.hpp"

namespace gvdtg::topology::internal {

class GraphMaintainer {
 public:
  void clear();
  /// The GVD nodes MeanShift::update() was given, as vertices; returns the ids to re-link.
  std::vector<int> followNodes(GraphStore& store, const std::vector<GvdNode>& added, const std::vector<int>& removed);
  /// Drops the edges the mask change blocks and adds to `relink` the GVD nodes whose links it may
  /// have opened. Returns the edges it re-checked.
  std::size_t followMask(GraphStore& store, const MeanShift& clusters, const MapDelta& mask_delta,
                         ConnectivityOracle& oracle, std::vector<int>& relink);
  /// The "gvd" edges of GVD node `id`: to every node whose disk touches its own and which it has a
  /// connected straight segment to. A node whose cell is blocked is stranded (kept isolated).
  void linkGvd(GraphStore& store, int id, const MeanShift& clusters, ConnectivityOracle& oracle);
  /// The centres as vertices and the labels as "center" edges.
  void syncCentres(GraphStore& store, const MeanShift& clusters, ConnectivityOracle& oracle);

  bool stranded(int gvd_id) const { return stranded_.count(gvd_id) != 0; }
  std::size_t strandedCount() const { return stranded_.size(); }

 private:
  void syncCentreVertices(GraphStore& store, const MeanShift& clusters, bool all);
  void syncLabels(GraphStore& store, const MeanShift& clusters, ConnectivityOracle& oracle, bool all);
  /// Drops gid's "center" edge when its label or its centre changed.
  void unlinkIfChanged(GraphStore& store, const MeanShift& clusters, int gid);

  // Ordered containers where the graph iterates: the order edges come and go in shapes the
  // adjacency lists. The hash sets are only asked for membership.
  std::map<int, int> centre_of_;      // gvd id -> centre id of its "center" edge
  std::set<int> unlinked_;            // labelled gvd ids without a "center" edge
  std::uint64_t synced_update_ = 0;   // the MeanShift update syncCentres() followed last
  bool sync_all_ = true;              // syncCentres() looks at every centre and label next time
  std::unordered_set<int> stranded_;  // gvd ids whose cell is blocked
  double max_radius_m_ = 0.0;         // the largest GVD disk seen
};

}  // namespace gvdtg::topology::internal
