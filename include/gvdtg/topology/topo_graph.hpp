// SPDX-License-Identifier: BSD-3-Clause
// The topological graph: topological centres + GVD nodes, joined by collision-free edges, with the
// paper's switching connection (straight GVD link, else bidirectional A* on the inflated grid).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "gvdtg/grid/map_delta.hpp"
#include "gvdtg/gvd/gvd_node.hpp"
#include "gvdtg/topology/connectivity_oracle.hpp"
#include "gvdtg/topology/mean_shift.hpp"

namespace gvdtg::topology {

struct TopoGraphParams {
  double join_search_radius_m = 5.0;  // > 0
  bool astar_fallback = true;
  /// @throw InvalidParamsError naming the field and value.
  void validate() const;
  /// The params-file keys of this struct (io::loadParams, gvdtg print-params).
  template <typename V>
  void visit(V& v) {
    v.field("join_search_radius_m", join_search_radius_m, "longest straight link joining components [m]");
    v.field("astar_fallback", astar_fallback, "bidirectional A* when no GVD link joins components");
  }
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
  std::vector<Point2> polyline;     ///< from the query point to the target vertex [m]
  double length_m = 0.0;            ///< polyline length [m]
  int topo_nodes = 0;               ///< topological centres on the route (paper's N)
  std::vector<VertexRef> vertices;  ///< attach vertex first, target last
};

/// The graph's adjacency as arrays: dense vertex numbers in ascending vertex-key order (so comparing
/// dense numbers compares keys), each vertex's neighbours in the order its edges were added, with
/// the edge lengths. TopoGraph builds them at every update() and shares them until the next.
struct GraphArrays {
  std::vector<std::uint32_t> keys;  ///< dense number -> vertex key
  std::vector<int> dense_of_key;    ///< vertex key -> dense number, -1 when not a vertex
  std::vector<int> start;           ///< CSR: neighbours of v are to[start[v] .. start[v + 1])
  std::vector<int> to;
  std::vector<double> len;  ///< edge length [m], parallel to `to`
  int denseOf(std::uint32_t key) const { return key < dense_of_key.size() ? dense_of_key[key] : -1; }
};

/// Single-source shortest paths from a world point (for costing many targets at once).
struct ShortestPathTree {
  bool attached = false;  ///< the source reached some vertex by a straight connected segment
  Point2 source;
  VertexRef attach;
  double attach_length_m = 0.0;
  std::vector<Point2> attach_path;           ///< source → attach vertex
  std::shared_ptr<const GraphArrays> graph;  ///< the arrays the tree was computed on
  std::vector<double> dist;                  ///< by dense number: graph distance from attach [m], +inf when unreached
  std::vector<int> parent;  ///< by dense number: the previous vertex on the route, -1 for attach / unreached
  std::size_t reached = 0;  ///< vertices with a finite distance
  /// Route length from the source to `v` [m]; +inf when unreachable.
  double distanceTo(VertexRef v) const;
};

struct GraphStats {
  std::size_t vertices = 0;
  std::size_t edges = 0;
  std::size_t components = 0;      ///< among joinable vertices (stranded GVD nodes excluded)
  std::size_t stranded = 0;        ///< GVD nodes whose cell is blocked for the robot (isolated)
  std::size_t joins_gvd = 0;       ///< straight joins added this cycle
  std::size_t joins_astar = 0;     ///< A* joins added this cycle
  std::size_t astar_failures = 0;  ///< A* joins impossible this cycle (free space separates them, or the search failed)
  std::size_t edges_rechecked = 0;  ///< edges re-validated because the map changed under them
  bool components_flooded = false;  ///< the components were found by a flood over the whole graph
                                    ///< (not shown to be still one by local searches)
};

/// The topological graph (docs/topology.md): a vertex/edge store that follows the clustering and
/// the robot's mask, joins its components, and answers route queries. Const queries read the
/// graph only, so they may run concurrently (each with its own oracle, whose cache they fill);
/// searches kept between calls belong to the caller (DistanceCache).
class TopoGraph {
 public:
  /// @throw InvalidParamsError if params are invalid.
  explicit TopoGraph(TopoGraphParams params = {});
  TopoGraph(TopoGraph&&) noexcept;  ///< the moved-from graph may only be assigned or destroyed
  TopoGraph& operator=(TopoGraph&&) noexcept;
  ~TopoGraph();

  /// Rebuilds from scratch from the clusters' nodes and labels.
  const GraphStats& rebuild(const MeanShift& clusters, ConnectivityOracle& oracle);
  /// One cycle: GVD nodes `added`/`removed` (same lists as given to MeanShift::update, which must
  /// already have run), and the oracle's mask delta. Re-validates edges the change touches,
  /// follows label changes, then re-joins components.
  const GraphStats& update(const MeanShift& clusters, const std::vector<GvdNode>& added,
                           const std::vector<int>& removed, const MapDelta& mask_delta, ConnectivityOracle& oracle);

  std::vector<Edge> edges() const;  ///< sorted by (a, b)
  std::size_t edgeCount() const;
  bool hasVertex(VertexRef v) const;
  Point2 position(VertexRef v) const;
  /// Component label of every vertex key (labels are the smallest key of the component).
  std::unordered_map<std::uint32_t, std::uint32_t> components() const;
  const GraphStats& stats() const;

  /// Shortest route from `from` (attached to the nearest vertex it has a connected straight segment
  /// to) to `to`. found = false when `to` is unknown, the source cannot attach, or no route exists.
  GraphPath shortestPath(Point2 from, VertexRef to, ConnectivityOracle& oracle) const;
  /// Dijkstra from `from` to every vertex.
  ShortestPathTree shortestPaths(Point2 from, ConnectivityOracle& oracle) const;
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
  /// The points of the edge between vertex keys `a` and `b`, from the smaller key to the larger.
  /// @throw std::out_of_range when there is no such edge.
  const std::vector<Point2>& edgePath(std::uint32_t a, std::uint32_t b) const;
  /// The arrays of the current graph (built by every update()).
  std::shared_ptr<const GraphArrays> arrays() const;
  /// Vertex keys of the tree's route to `to`, attach first; false when there is none.
  static bool routeKeys(const ShortestPathTree& tree, VertexRef to, std::vector<std::uint32_t>& seq);

  static std::uint32_t keyOf(VertexRef v) {
    return (static_cast<std::uint32_t>(v.id) << 1) | static_cast<std::uint32_t>(v.type);
  }
  static VertexRef refOf(std::uint32_t key) { return {static_cast<VertexType>(key & 1U), static_cast<int>(key >> 1)}; }

 private:
  friend class DistanceCache;  // reads the store and its change journal
  struct Impl;                 // src/topology/internal/topo_graph_impl.hpp
  std::unique_ptr<Impl> impl_;
};

template <class F>
int TopoGraph::forEachPathPoint(const ShortestPathTree& tree, VertexRef to, F&& f) const {
  std::vector<std::uint32_t> seq;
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
