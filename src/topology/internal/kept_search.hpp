// SPDX-License-Identifier: BSD-3-Clause
// DistanceCache's state: the searches it keeps (their settled distances and tree), how far it has
// followed the graph's change journal, and its per-vertex search buffers.
#pragma once

#include <cstdint>
#include <tuple>
#include <vector>

#include "gvdtg/topology/distance_cache.hpp"
#include "topology/internal/graph_store.hpp"

namespace gvdtg::topology::internal {

/// A Dijkstra search from one source vertex, kept after it stopped.
struct KeptSearch {
  // kExact: the kept distance is the graph's; kUnsettled: the vertex was removed, or a change
  // left its distance unknown (the vertex is at least `bound` away, as if never settled).
  enum State : std::uint8_t { kExact, kUnsettled };
  std::uint32_t source = 0;         // the attach vertex's key
  std::vector<std::uint32_t> keys;  // the settled vertices (and some that are no more)
  std::vector<double> dist;         // parallel to keys: settled distance from source
  std::vector<int> parent;          // the tree parent's index, -1 for the source
  // Each entry's children (entries whose parent it is, settled or not) as a doubly linked list.
  std::vector<int> first_child, next_sibling, prev_sibling;
  std::vector<State> state;
  std::vector<int> table;             // open addressing, key -> index, -1 empty; size a power of 2
  double bound = 0.0;                 // every unsettled vertex is at least this far (+inf: unreachable)
  std::uint64_t used = 0;             // the distancesFrom() call that last used it
  void index();                       // builds `table` from `keys`
  int find(std::uint32_t key) const;  // index, or -1 when never settled
  int add(std::uint32_t key);         // a new entry for a key never settled
  void setParent(int i, int p);       // parent[i] = p, keeping the children lists
  bool exact(int i) const { return i >= 0 && state[static_cast<std::size_t>(i)] == kExact; }
  /// A lower bound on the graph's distance to entry i (-1: never settled): its distance, or
  /// `bound` when it is unsettled.
  double lowerBound(int i) const { return exact(i) ? dist[static_cast<std::size_t>(i)] : bound; }
};

/// The graph changes a kept search has not seen: vertices removed, edges changed (in order).
struct PendingChanges {
  std::vector<std::uint32_t> removed;
  std::vector<EdgeChange> edges;
  bool empty() const { return removed.empty() && edges.empty(); }
};

/// Brings `k` to Dijkstra's distances on the graph of `store`, which differs from the one it was
/// kept on by `changes`. False when the change removed its source (the search is then useless).
bool applyChanges(KeptSearch& k, const GraphStore& store, const PendingChanges& changes);

}  // namespace gvdtg::topology::internal

namespace gvdtg::topology {

struct DistanceCache::State {
  std::vector<internal::KeptSearch> kept;
  // The graph's journal as followed so far (epoch 0: none yet).
  std::uint64_t epoch = 0;
  std::uint64_t seen_edges = 0;
  std::uint64_t seen_removed = 0;
  std::uint64_t calls = 0;
  SearchCounts counts;
  // Per-vertex search buffers, kept between calls.
  std::vector<double> dist;
  std::vector<std::uint8_t> done;
  std::vector<int> wanted;  // how many of the current source's targets a vertex is
  std::vector<int> touched;
  std::vector<int> heap;      // Dijkstra's open set: a binary heap of dense numbers
  std::vector<int> heap_pos;  // by dense number: place in heap, -1 when absent
  std::vector<int> parent;    // by dense number, set when a vertex is improved
  std::vector<int> settled;   // dense numbers settled by the current search
  std::vector<int> order;     // by dense number: index in the search's settling order
};

}  // namespace gvdtg::topology
