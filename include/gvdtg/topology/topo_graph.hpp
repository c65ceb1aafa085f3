// SPDX-License-Identifier: BSD-3-Clause
// The topological graph: topological centres + GVD nodes, joined by collision-free edges, with the
// paper's switching connection (straight GVD link, else bidirectional A* on the inflated grid).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <tuple>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "gvdtg/grid/map_delta.hpp"
#include "gvdtg/gvd/gvd_node.hpp"
#include "gvdtg/topology/connectivity_oracle.hpp"
#include "gvdtg/topology/mean_shift.hpp"

namespace gvdtg::topology {

struct TopoGraphParams {
  double join_search_radius_m = 5.0;       ///< longest straight "gvd" link bridging two components [m], > 0
  bool astar_fallback = true;              ///< run bidirectional A* when no straight link exists
  /// @throw InvalidParamsError naming the field and value.
  void validate() const;
};

enum class VertexType : std::uint8_t { Topo = 0, Gvd = 1 };
struct VertexRef {
  VertexType type = VertexType::Gvd;
  int id = -1;
  friend bool operator==(const VertexRef&, const VertexRef&) = default;
};

enum class EdgeKind : std::uint8_t { Center, Gvd, AStar };
const char* toString(EdgeKind k);

/// An undirected edge; `path` runs from a to b (world points, first = a's position, last = b's).
struct Edge {
  VertexRef a;
  VertexRef b;
  EdgeKind kind = EdgeKind::Gvd;
  double length_m = 0.0;
  std::vector<Point2> path;
};

/// A route on the graph from a world point.
struct GraphPath {
  bool found = false;
  std::vector<Point2> polyline;       ///< from the query point to the target vertex [m]
  double length_m = 0.0;              ///< polyline length [m]
  int topo_nodes = 0;                 ///< topological centres on the route (paper's N)
  std::vector<VertexRef> vertices;    ///< attach vertex first, target last
};

/// The graph's adjacency as arrays: dense vertex numbers in ascending vertex-key order (so comparing
/// dense numbers compares keys), each vertex's neighbours in the order its edges were added, with
/// the edge lengths.
/// TopoGraph builds it lazily and keeps it until the next update().
struct GraphArrays {
  std::vector<std::uint32_t> keys;   ///< dense number -> vertex key
  std::vector<int> dense_of_key;     ///< vertex key -> dense number, -1 when not a vertex
  std::vector<int> start;            ///< CSR: neighbours of v are to[start[v] .. start[v + 1])
  std::vector<int> to;
  std::vector<double> len;           ///< edge length [m], parallel to `to`
  int denseOf(std::uint32_t key) const {
    return key < dense_of_key.size() ? dense_of_key[key] : -1;
  }
};

/// Single-source shortest paths from a world point (for costing many targets at once).
struct ShortestPathTree {
  bool attached = false;              ///< the source reached some vertex by a straight connected segment
  Point2 source;
  VertexRef attach;
  double attach_length_m = 0.0;
  std::vector<Point2> attach_path;    ///< source → attach vertex
  std::shared_ptr<const GraphArrays> graph;  ///< the arrays the tree was computed on
  std::vector<double> dist;           ///< by dense number: graph distance from attach [m], +inf when unreached
  std::vector<int> parent;            ///< by dense number: the previous vertex on the route, -1 for attach / unreached
  std::size_t reached = 0;            ///< vertices with a finite distance
  /// Route length from the source to `v` [m]; +inf when unreachable.
  double distanceTo(VertexRef v) const;
};

struct GraphStats {
  std::size_t vertices = 0;
  std::size_t edges = 0;
  std::size_t components = 0;          ///< among joinable vertices (stranded GVD nodes excluded)
  std::size_t stranded = 0;            ///< GVD nodes whose cell is blocked for the robot (isolated)
  std::size_t joins_gvd = 0;           ///< straight joins added this cycle
  std::size_t joins_astar = 0;         ///< A* joins added this cycle
  std::size_t astar_failures = 0;      ///< A* joins impossible this cycle (free space separates them, or the search failed)
  std::size_t edges_rechecked = 0;     ///< edges re-validated because the map changed under them
  bool components_flooded = false;     ///< the components were found by a flood over the whole graph
                                       ///< (not shown to be still one by local searches)
};

class TopoGraph {
 public:
  /// @throw InvalidParamsError if params are invalid.
  explicit TopoGraph(TopoGraphParams params = {});

  /// Rebuilds from scratch from the clusters' nodes and labels.
  const GraphStats& rebuild(const MeanShift& clusters, ConnectivityOracle& oracle);

  /// One cycle: GVD nodes `added`/`removed` (same lists as given to MeanShift::update, which must
  /// already have run), and the oracle's mask delta. Re-validates edges the change touches,
  /// follows label changes, then re-joins components.
  const GraphStats& update(const MeanShift& clusters, const std::vector<GvdNode>& added,
                           const std::vector<int>& removed, const MapDelta& mask_delta,
                           ConnectivityOracle& oracle);

  std::vector<Edge> edges() const;  ///< sorted by (a, b)
  std::size_t edgeCount() const { return edges_.size(); }
  bool hasVertex(VertexRef v) const { return isVertex(keyOf(v)); }
  Point2 position(VertexRef v) const;
  /// Component label of every vertex key (labels are the smallest key of the component).
  std::unordered_map<std::uint32_t, std::uint32_t> components() const;
  const GraphStats& stats() const { return stats_; }

  /// Shortest route from `from` (attached to the nearest vertex it has a connected straight segment
  /// to) to `to`. found = false when `to` is unknown, the source cannot attach, or no route exists.
  GraphPath shortestPath(Point2 from, VertexRef to, ConnectivityOracle& oracle) const;
  /// Dijkstra from `from` to every vertex. shortestPaths() and distancesFrom() reuse heap buffers
  /// of this object (as they use the oracle's cache): not for concurrent calls on one graph.
  ShortestPathTree shortestPaths(Point2 from, ConnectivityOracle& oracle) const;
  /// Route lengths [m] from each of `sources` to each of its `targets`: result[s][t] ==
  /// shortestPaths(sources[s], oracle).distanceTo(targets[s][t]) (+inf when unreachable or not a
  /// vertex), bit for bit. One array snapshot of the graph serves every source, and each search
  /// stops once all its targets are settled. A search is kept for the next calls (per source
  /// vertex, while its source is asked for) and answers again when it settled the targets asked
  /// and no graph change since can alter a distance it settled (see searchCounts()).
  /// @throw InvalidParamsError if the two sizes differ.
  std::vector<std::vector<double>> distancesFrom(const std::vector<Point2>& sources,
                                                 const std::vector<std::vector<VertexRef>>& targets,
                                                 ConnectivityOracle& oracle) const;
  /// distancesFrom()'s sources so far: answered by a new search, or by a kept one.
  struct SearchCounts {
    std::size_t searched = 0;
    std::size_t reused = 0;
  };
  const SearchCounts& searchCounts() const { return search_counts_; }
  /// Route to `to` read from a tree computed by shortestPaths().
  GraphPath pathTo(const ShortestPathTree& tree, VertexRef to) const;
  /// Calls f(p) for every point of pathTo(tree, to).polyline, in order, without building it.
  /// Returns the route's topological centres (pathTo's topo_nodes), or -1 when there is no route.
  template <class F>
  int forEachPathPoint(const ShortestPathTree& tree, VertexRef to, F&& f) const;
  /// Calls f(p) for every point of the edge between vertex keys `from` and `to`, in travel order
  /// (the leg forEachPathPoint() streams, before it drops a point equal to the previous one).
  /// @throw std::out_of_range when there is no such edge.
  template <class F>
  void forEachEdgePoint(std::uint32_t from, std::uint32_t to, F&& f) const;
  /// The arrays of the current graph (rebuilt here when the graph changed since the last call).
  std::shared_ptr<const GraphArrays> arrays() const;

  static std::uint32_t keyOf(VertexRef v) {
    return (static_cast<std::uint32_t>(v.id) << 1) | static_cast<std::uint32_t>(v.type);
  }
  static VertexRef refOf(std::uint32_t key) {
    return {static_cast<VertexType>(key & 1U), static_cast<int>(key >> 1)};
  }

 private:
  struct EdgeData {
    EdgeKind kind;
    double length_m;
    std::vector<Point2> path;  // from the smaller key to the larger key
    std::uint32_t box_slot;    // this edge's entry in edge_boxes_
  };
  // Every edge's bounding box of the cells of its path's points, in one flat array that
  // update()'s mask-change test scans (instead of walking the edge map's nodes).
  struct EdgeBox {
    CellRect cells;
    std::uint64_t pair;
  };
  static std::uint64_t pairKey(std::uint32_t a, std::uint32_t b) {
    return a < b ? (static_cast<std::uint64_t>(a) << 32) | b : (static_cast<std::uint64_t>(b) << 32) | a;
  }
  /// A vertex: slots_ is indexed by vertex key (keys are small: ids count up), live = a vertex.
  struct Nbr {
    std::uint32_t key;
    double length_m;  // == edges_.at(pairKey(this vertex, key)).length_m
  };
  struct Slot {
    Point2 position;
    CellIndex cell;
    bool live = false;
    std::vector<Nbr> nbrs;  // one per edge
  };
  bool isVertex(std::uint32_t k) const { return k < slots_.size() && slots_[k].live; }
  /// Calls f(key) for every vertex, ascending key (O(vertices + largest key / 64)).
  template <class F>
  void forEachVertexKey(F&& f) const {
    for (std::size_t w = 0; w < live_bits_.size(); ++w) {
      for (std::uint64_t b = live_bits_[w]; b != 0; b &= b - 1) {
        f(static_cast<std::uint32_t>(w * 64 + static_cast<std::size_t>(__builtin_ctzll(b))));
      }
    }
  }
  /// @throw std::out_of_range when `k` is not a vertex.
  const Slot& vertex(std::uint32_t k) const;
  void addVertex(std::uint32_t k, Point2 p, CellIndex c);
  void removeVertex(std::uint32_t k);
  void addEdge(std::uint32_t a, std::uint32_t b, EdgeKind kind, std::vector<Point2> path, const OccupancyGrid& grid);
  void removeEdge(std::uint32_t a, std::uint32_t b);
  std::vector<Point2> straightPath(std::uint32_t a, std::uint32_t b, const ConnectivityOracle& oracle) const;
  void linkGvd(int id, const MeanShift& clusters, ConnectivityOracle& oracle);
  void syncCentres(const MeanShift& clusters, ConnectivityOracle& oracle);
  void joinComponents(const MeanShift& clusters, ConnectivityOracle& oracle);
  /// joinComponents()'s shortcut: the graph was one component at the end of the last call, and
  /// local searches show the edges and vertices removed since and the vertices added since left
  /// it one component. False when they cannot show it (within a few hundred vertices each).
  bool stillOneComponent();
  bool attachSource(Point2 from, ConnectivityOracle& oracle, ShortestPathTree& tree) const;
  /// Vertex keys of the tree's route to `to`, attach first; false when there is none.
  bool routeKeys(const ShortestPathTree& tree, VertexRef to, std::vector<std::uint32_t>& seq) const;
  const std::vector<Point2>& edgePath(std::uint32_t a, std::uint32_t b) const { return edges_.at(pairKey(a, b)).path; }

  TopoGraphParams params_;
  std::vector<Slot> slots_;
  std::size_t vertex_count_ = 0;
  std::vector<std::uint64_t> live_bits_;  // bit k = slots_[k].live
  // The vertex keys, inserted and erased as vertices come and go: its iteration order is the one
  // the hash map of vertices this replaced had, which syncCentres() removes dead centres in (the
  // order reaches the vertex KD-tree, whose structure depends on it).
  std::unordered_set<std::uint32_t> vertex_order_;
  std::unordered_map<std::uint64_t, EdgeData> edges_;
  std::vector<EdgeBox> edge_boxes_;
  std::unordered_map<int, int> centre_of_;      // gvd id -> centre id of its "center" edge
  std::unordered_set<int> unlinked_;            // labelled gvd ids without a "center" edge
  std::uint64_t synced_update_ = 0;             // the MeanShift update syncCentres() followed last
  bool sync_all_ = true;                        // syncCentres() looks at every centre and label next time
  std::unordered_set<int> stranded_;            // gvd ids whose cell is blocked
  PointIndex vertex_index_;                     // every vertex, id = vertex key
  std::unordered_set<std::uint64_t> failed_astar_;  // (u, v) pairs A* failed on since the last map change
  // stillOneComponent()'s inputs: whether the graph was one component at the end of the last
  // joinComponents(), and the edges removed and vertices added since (logged while it was).
  bool one_component_ = false;
  bool join_log_full_ = false;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> join_removed_;
  std::vector<std::uint32_t> join_added_;
  std::vector<std::uint32_t> join_added_mark_, join_proven_mark_, join_visit_mark_;  // by key: stamps
  std::uint32_t join_stamp_ = 0;
  std::vector<std::uint32_t> join_queue_;
  double max_radius_m_ = 0.0;
  GraphStats stats_;
  std::uint64_t version_ = 0;  // bumped by every update(), the one way the graph changes
  mutable std::shared_ptr<const GraphArrays> arrays_;  // of version arrays_version_
  mutable std::uint64_t arrays_version_ = 0;
  mutable std::vector<std::uint32_t> route_scratch_;   // forEachPathPoint()
  // distancesFrom()'s per-vertex buffers, kept between calls.
  mutable std::vector<double> search_dist_;
  mutable std::vector<std::uint8_t> search_done_;
  mutable std::vector<int> search_wanted_;
  mutable std::vector<int> search_touched_;
  mutable std::vector<int> heap_;      // Dijkstra's open set: a binary heap of dense numbers
  mutable std::vector<int> heap_pos_;  // by dense number: place in heap_, -1 when absent
  mutable std::vector<int> search_parent_;  // by dense number, set when a vertex is improved
  mutable std::vector<int> search_settled_;  // dense numbers settled by the current search
  mutable std::vector<int> search_order_;    // by dense number: index in the search's settling order

  // distancesFrom()'s kept searches, and the graph changes they have not seen yet.
  struct KeptSearch {
    // kExact: the kept distance is the graph's; kUnsettled: the vertex was removed, or a change
    // left its distance unknown (the vertex is at least `bound` away, as if never settled).
    enum State : std::uint8_t { kExact, kUnsettled };
    std::uint32_t source = 0;            // the attach vertex's key
    std::vector<std::uint32_t> keys;     // the settled vertices (and some that are no more)
    std::vector<double> dist;            // parallel to keys: settled distance from source
    std::vector<int> parent;             // the tree parent's index, -1 for the source
    // Each entry's children (entries whose parent it is, settled or not) as a doubly linked list.
    std::vector<int> first_child, next_sibling, prev_sibling;
    std::vector<State> state;
    std::vector<int> table;              // open addressing, key -> index, -1 empty; size a power of 2
    double bound = 0.0;                  // every unsettled vertex is at least this far (+inf: unreachable)
    std::uint64_t used = 0;              // the distancesFrom() call that last used it
    void index();                        // builds `table` from `keys`
    int find(std::uint32_t key) const;   // index, or -1 when never settled
    int add(std::uint32_t key);          // a new entry for a key never settled
    void setParent(int i, int p);        // parent[i] = p, keeping the children lists
    bool exact(int i) const { return i >= 0 && state[static_cast<std::size_t>(i)] == kExact; }
    /// A lower bound on the graph's distance to entry i (-1: never settled): its distance, or
    /// `bound` when it is unsettled.
    double lowerBound(int i) const { return exact(i) ? dist[static_cast<std::size_t>(i)] : bound; }
  };
  struct EdgeChange {
    std::uint32_t a, b;
    double before, after;  // length [m], NaN when there was / is no edge
  };
  void logEdgeChange(std::uint32_t a, std::uint32_t b, double before, double after);
  /// Fills `k` from the search just run (search_settled_, search_dist_, search_parent_).
  void keepSearch(KeptSearch& k, std::uint32_t source, std::uint64_t call, bool exhausted, const GraphArrays& arr) const;
  /// Applies the logged changes to the kept searches and clears the log (see applyChanges()).
  void applyChangeLog() const;
  /// Dijkstra over the current graph from the `seeds` (distance, key, parent index), through the
  /// vertices it brings below their lowerBound(), which it settles at their new distance.
  void repair(KeptSearch& k, std::vector<std::tuple<double, std::uint32_t, int>>& seeds) const;
  mutable std::vector<KeptSearch> kept_;
  mutable std::vector<EdgeChange> edge_log_;        // edges changed since the last distancesFrom()
  mutable std::vector<std::uint32_t> removed_log_;  // vertex keys removed since then
  mutable std::uint64_t search_calls_ = 0;
  mutable SearchCounts search_counts_;
};

template <class F>
int TopoGraph::forEachPathPoint(const ShortestPathTree& tree, VertexRef to, F&& f) const {
  std::vector<std::uint32_t>& seq = route_scratch_;
  if (!routeKeys(tree, to, seq)) return -1;
  // pathTo(): the attach path, then each edge's points in travel order, a point equal to the
  // previous one dropped.
  bool any = false;
  Point2 last;
  auto emit = [&](Point2 p, bool distinct_only) {
    if (distinct_only && any && last == p) return;
    f(p);
    last = p;
    any = true;
  };
  for (const Point2& p : tree.attach_path) emit(p, false);
  for (std::size_t i = 1; i < seq.size(); ++i) forEachEdgePoint(seq[i - 1], seq[i], [&](Point2 p) { emit(p, true); });
  int topo = 0;
  for (const std::uint32_t k : seq) topo += refOf(k).type == VertexType::Topo ? 1 : 0;
  return topo;
}

template <class F>
void TopoGraph::forEachEdgePoint(std::uint32_t from, std::uint32_t to, F&& f) const {
  const std::vector<Point2>& path = edgePath(from, to);  // stored from the smaller key
  if (from < to) {
    for (const Point2& p : path) f(p);
  } else {
    for (auto p = path.rbegin(); p != path.rend(); ++p) f(*p);
  }
}

}  // namespace gvdtg::topology
