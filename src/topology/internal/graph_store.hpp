// SPDX-License-Identifier: BSD-3-Clause
// The topological graph's vertices and edges, with the records its readers need of how it
// changed: the component joiner's (while the graph is one component) and the distance caches'.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <unordered_map>
#include <utility>
#include <vector>

#include "gvdtg/topology/connectivity_oracle.hpp"
#include "gvdtg/topology/point_index.hpp"
#include "gvdtg/topology/topo_graph.hpp"

namespace gvdtg::topology::internal {

/// A neighbour of a vertex, with the length of the edge to it (== the edge's length_m).
struct Nbr {
  std::uint32_t key;
  double length_m;
};

/// A vertex key's slot: slots are indexed by vertex key (keys are small: ids count up).
struct Slot {
  Point2 position;
  CellIndex cell;
  bool live = false;      // a vertex
  std::vector<Nbr> nbrs;  // one per edge
};

struct EdgeData {
  EdgeKind kind;
  double length_m;
  std::vector<Point2> path;  // from the smaller key to the larger key
  std::uint32_t box_slot;    // this edge's entry in GraphStore::edgeBoxes()
};

/// An edge's bounding box of the cells of its path's points. The boxes sit in one flat array that
/// the mask-change test scans (cheaper than walking the edge map's nodes).
struct EdgeBox {
  CellRect cells;
  std::uint64_t pair;
};

inline std::uint64_t pairKey(std::uint32_t a, std::uint32_t b) {
  return a < b ? (static_cast<std::uint64_t>(a) << 32) | b : (static_cast<std::uint64_t>(b) << 32) | a;
}

/// An edge added, removed or replaced.
struct EdgeChange {
  std::uint32_t a, b;
  double before, after;  // length [m], NaN when there was / is no edge
};

/// The changes a distance cache repairs its kept searches with. A cache remembers the counts it
/// has seen; more than kMaxEdgeChanges edge changes since then and it forgets its searches (a
/// graph that changes for long between two asks costs less to search again). Only that many are
/// kept, and the vertex removals no such cache can still need are dropped.
struct ChangeJournal {
  static constexpr std::size_t kMaxEdgeChanges = std::size_t{1} << 16;
  std::uint64_t epoch = 0;        // unique to a graph and its vertex keys (a rebuild starts over)
  std::uint64_t edge_end = 0;     // edge changes logged in this epoch
  std::uint64_t removed_end = 0;  // vertex removals logged in this epoch
  std::deque<EdgeChange> edges;   // the last ones: edges[i] is change edge_end - edges.size() + i
  std::deque<std::pair<std::uint64_t, std::uint32_t>> removed;  // (edge_end then, key), likewise
  void restart();                                               // a new epoch, nothing logged
  void logEdge(const EdgeChange& c);
  void logRemoved(std::uint32_t key);
};

/// What the component joiner needs of the changes while the graph was one component: the edges
/// removed and the vertices added (or joinable again) since.
struct JoinLog {
  static constexpr std::size_t kMaxEntries = 4096;
  bool on = false;    // the graph was one component at the end of the last join
  bool full = false;  // too much changed to show it still is by local searches
  std::vector<std::pair<std::uint32_t, std::uint32_t>> removed;
  std::vector<std::uint32_t> added;
  void clear() {
    on = full = false;
    removed.clear();
    added.clear();
  }
};

class GraphStore {
 public:
  GraphStore();
  /// Forgets every vertex and edge; the vertex keys start over (a new journal epoch).
  void clear();

  bool isVertex(std::uint32_t k) const { return k < slots_.size() && slots_[k].live; }
  /// @throw std::out_of_range when `k` is not a vertex.
  const Slot& vertex(std::uint32_t k) const;
  /// Unchecked: `k` is a vertex (or was one: its slot keeps no edge).
  const Slot& slot(std::uint32_t k) const { return slots_[k]; }
  std::size_t slotCount() const { return slots_.size(); }
  std::size_t vertexCount() const { return vertex_count_; }
  /// Calls f(key) for every vertex, ascending key (O(vertices + largest key / 64)).
  template <class F>
  void forEachVertexKey(F&& f) const {
    for (std::size_t w = 0; w < live_bits_.size(); ++w) {
      for (std::uint64_t b = live_bits_[w]; b != 0; b &= b - 1) {
        f(static_cast<std::uint32_t>(w * 64 + static_cast<std::size_t>(__builtin_ctzll(b))));
      }
    }
  }
  const PointIndex& vertexIndex() const { return vertex_index_; }

  void addVertex(std::uint32_t k, Point2 p, CellIndex c);
  void removeVertex(std::uint32_t k);
  /// Adds the edge a-b, or replaces it (kind, path, length).
  void addEdge(std::uint32_t a, std::uint32_t b, EdgeKind kind, std::vector<Point2> path, const OccupancyGrid& grid);
  void removeEdge(std::uint32_t a, std::uint32_t b);
  /// The edge a-b, or nullptr.
  const EdgeData* findEdge(std::uint32_t a, std::uint32_t b) const;
  /// @throw std::out_of_range when there is no such edge.
  const EdgeData& edge(std::uint64_t pair) const { return edges_.at(pair); }
  std::size_t edgeCount() const { return edges_.size(); }
  /// Every edge's pair key, ascending.
  std::vector<std::uint64_t> sortedPairs() const;
  const std::vector<EdgeBox>& edgeBoxes() const { return edge_boxes_; }
  /// The straight path a-b through the two cell centres: the oracle vouches for the segment
  /// between cell centres, and a point's offset to its own cell centre stays inside that
  /// (unblocked) cell.
  std::vector<Point2> straightPath(std::uint32_t a, std::uint32_t b, const ConnectivityOracle& oracle) const;

  JoinLog& joinLog() { return join_log_; }
  const JoinLog& joinLog() const { return join_log_; }
  const ChangeJournal& journal() const { return journal_; }

 private:
  std::vector<Slot> slots_;
  std::size_t vertex_count_ = 0;
  std::vector<std::uint64_t> live_bits_;  // bit k = slots_[k].live
  std::unordered_map<std::uint64_t, EdgeData> edges_;
  std::vector<EdgeBox> edge_boxes_;
  PointIndex vertex_index_;  // every vertex, id = vertex key
  JoinLog join_log_;
  ChangeJournal journal_;
};

double polylineLength(const std::vector<Point2>& p);
inline void pushDistinct(std::vector<Point2>& out, Point2 p) {
  if (out.empty() || !(out.back() == p)) out.push_back(p);
}

}  // namespace gvdtg::topology::internal
