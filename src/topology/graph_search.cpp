// SPDX-License-Identifier: BSD-3-Clause
// TopoGraph's route queries: attaching a point to the graph, Dijkstra over the graph's arrays,
// and routes read from the tree.
#include <algorithm>
#include <limits>

#include "gvdtg/topology/topo_graph.hpp"
#include "topology/internal/open_set.hpp"
#include "topology/internal/topo_graph_impl.hpp"

namespace gvdtg::topology {
namespace internal {

std::shared_ptr<const GraphArrays> buildArrays(const GraphStore& store) {
  auto g = std::make_shared<GraphArrays>();
  g->keys.reserve(store.vertexCount());
  g->dense_of_key.assign(store.slotCount(), -1);
  store.forEachVertexKey([&](std::uint32_t k) {
    g->dense_of_key[k] = static_cast<int>(g->keys.size());
    g->keys.push_back(k);
  });
  g->start.reserve(g->keys.size() + 1);
  g->start.push_back(0);
  g->to.reserve(2 * store.edgeCount());
  g->len.reserve(2 * store.edgeCount());
  for (const std::uint32_t k : g->keys) {
    for (const Nbr& w : store.slot(k).nbrs) {
      g->to.push_back(g->dense_of_key[w.key]);
      g->len.push_back(w.length_m);
    }
    g->start.push_back(static_cast<int>(g->to.size()));
  }
  return g;
}

bool attachSource(const GraphStore& store, Point2 from, ConnectivityOracle& oracle, ShortestPathTree& tree) {
  tree.source = from;
  const CellIndex fc = oracle.cellOf(from);
  if (!oracle.passable(fc) || store.vertexIndex().size() == 0) return false;
  std::vector<Neighbour> nb;
  std::size_t k = 8;
  std::size_t checked = 0;
  while (true) {
    store.vertexIndex().kNearest(from, k, nb);
    for (std::size_t i = checked; i < nb.size(); ++i) {
      const auto key = static_cast<std::uint32_t>(nb[i].id);
      const Slot& sk = store.vertex(key);
      if (oracle.connected(fc, sk.cell)) {
        tree.attached = true;
        tree.attach = TopoGraph::refOf(key);
        pushDistinct(tree.attach_path, from);
        pushDistinct(tree.attach_path, oracle.grid().cellToWorld(fc));
        pushDistinct(tree.attach_path, oracle.grid().cellToWorld(sk.cell));
        pushDistinct(tree.attach_path, sk.position);
        tree.attach_length_m = polylineLength(tree.attach_path);
        return true;
      }
    }
    checked = nb.size();
    if (nb.size() < k) return false;  // every vertex tried
    k *= 4;
  }
}

}  // namespace internal

ShortestPathTree TopoGraph::shortestPaths(Point2 from, ConnectivityOracle& oracle) const {
  ShortestPathTree tree;
  if (!internal::attachSource(impl_->store, from, oracle, tree)) return tree;
  tree.graph = arrays();
  const GraphArrays& g = *tree.graph;
  const std::size_t n = g.keys.size();
  tree.dist.assign(n, std::numeric_limits<double>::infinity());
  tree.parent.assign(n, -1);
  // Settled in (distance, vertex key) order (dense numbers ascend with keys), relaxing with a
  // strict improvement: the parents of a (distance, key) heap.
  std::vector<int> heap;
  std::vector<int> heap_pos(n, -1);
  internal::OpenSet open(heap, heap_pos, tree.dist.data());
  const int s = g.denseOf(keyOf(tree.attach));
  tree.dist[static_cast<std::size_t>(s)] = 0.0;
  tree.reached = 1;
  open.pushOrDecrease(s);
  while (!open.empty()) {
    const int v = open.pop();
    const auto vi = static_cast<std::size_t>(v);
    const double d = tree.dist[vi];
    for (int e = g.start[vi]; e < g.start[vi + 1]; ++e) {
      const auto wi = static_cast<std::size_t>(g.to[static_cast<std::size_t>(e)]);
      const double nd = d + g.len[static_cast<std::size_t>(e)];
      // A settled vertex is never improved (lengths are >= 0), so it is not re-opened.
      if (nd < tree.dist[wi]) {
        if (tree.dist[wi] == std::numeric_limits<double>::infinity()) ++tree.reached;
        tree.dist[wi] = nd;
        tree.parent[wi] = v;
        open.pushOrDecrease(static_cast<int>(wi));
      }
    }
  }
  return tree;
}

bool TopoGraph::routeKeys(const ShortestPathTree& tree, VertexRef to, std::vector<std::uint32_t>& seq) {
  seq.clear();
  if (!tree.attached || !tree.graph) return false;
  const GraphArrays& g = *tree.graph;
  int v = g.denseOf(keyOf(to));
  if (v < 0 || tree.dist[static_cast<std::size_t>(v)] == std::numeric_limits<double>::infinity()) return false;
  for (; v >= 0; v = tree.parent[static_cast<std::size_t>(v)]) seq.push_back(g.keys[static_cast<std::size_t>(v)]);
  std::reverse(seq.begin(), seq.end());
  return true;
}

GraphPath TopoGraph::pathTo(const ShortestPathTree& tree, VertexRef to) const {
  GraphPath out;
  const int topo = forEachPathPoint(tree, to, [&](Point2 p) { out.polyline.push_back(p); });
  if (topo < 0) return out;
  out.found = true;
  out.topo_nodes = topo;
  out.length_m = internal::polylineLength(out.polyline);
  std::vector<std::uint32_t> seq;
  routeKeys(tree, to, seq);
  for (const std::uint32_t k : seq) out.vertices.push_back(refOf(k));
  return out;
}

GraphPath TopoGraph::shortestPath(Point2 from, VertexRef to, ConnectivityOracle& oracle) const {
  return pathTo(shortestPaths(from, oracle), to);
}

}  // namespace gvdtg::topology
