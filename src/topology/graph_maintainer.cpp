// SPDX-License-Identifier: BSD-3-Clause
#include "topology/internal/graph_maintainer.hpp"

#include <algorithm>

#include "gvdtg/grid/grid_algorithms.hpp"
#include "topology/internal/changed_cells.hpp"

namespace gvdtg::topology::internal {
namespace {

std::uint32_t gvdKey(int id) {
  return TopoGraph::keyOf({VertexType::Gvd, id});
}
std::uint32_t topoKey(int id) {
  return TopoGraph::keyOf({VertexType::Topo, id});
}

// The edges whose path crosses a changed cell and is no longer connected; `rechecked` counts the
// edges that cross one.
std::vector<std::uint64_t> blockedEdges(const GraphStore& store, const MapDelta& mask_delta, ConnectivityOracle& oracle,
                                        std::size_t& rechecked) {
  const OccupancyGrid& g = oracle.grid();
  const ChangedCells changed(g, mask_delta.changed);
  const CellRect box = mask_delta.bbox;
  auto segmentHits = [&](CellIndex a, CellIndex b) {
    const CellRect sb{std::min(a.x, b.x), std::min(a.y, b.y), std::max(a.x, b.x) + 1, std::max(a.y, b.y) + 1};
    if (sb.intersected(box).empty()) return false;
    return !forEachSupercoverCell(a, b, [&](int x, int y) { return !(g.inBounds(x, y) && changed.contains(x, y)); });
  };
  std::vector<std::uint64_t> drop;
  for (const EdgeBox& eb : store.edgeBoxes()) {
    // Every segment's cell box lies in the path's: no segment can reach `box` when it does not.
    if (eb.cells.intersected(box).empty()) continue;
    const EdgeData& e = store.edge(eb.pair);
    bool hit = false;
    for (std::size_t i = 1; i < e.path.size() && !hit; ++i) {
      hit = segmentHits(g.worldToCell(e.path[i - 1]), g.worldToCell(e.path[i]));
    }
    if (!hit) continue;
    ++rechecked;
    bool ok = true;
    for (std::size_t i = 1; i < e.path.size() && ok; ++i) {
      ok = oracle.connected(g.worldToCell(e.path[i - 1]), g.worldToCell(e.path[i]));
    }
    if (!ok) drop.push_back(eb.pair);
  }
  return drop;
}

}  // namespace

void GraphMaintainer::clear() {
  centre_of_.clear();
  unlinked_.clear();
  sync_all_ = true;
  stranded_.clear();
  max_radius_m_ = 0.0;
}

std::vector<int> GraphMaintainer::followNodes(GraphStore& store, const std::vector<GvdNode>& added,
                                              const std::vector<int>& removed) {
  for (const int id : removed) {
    store.removeVertex(gvdKey(id));
    centre_of_.erase(id);
    stranded_.erase(id);
  }
  std::vector<int> relink;
  for (const GvdNode& n : added) {
    store.addVertex(gvdKey(n.id), n.position, n.cell);
    max_radius_m_ = std::max(max_radius_m_, n.radius_m);
    relink.push_back(n.id);
  }
  return relink;
}

std::size_t GraphMaintainer::followMask(GraphStore& store, const MeanShift& clusters, const MapDelta& mask_delta,
                                        ConnectivityOracle& oracle, std::vector<int>& relink) {
  std::size_t rechecked = 0;
  for (const std::uint64_t pk : blockedEdges(store, mask_delta, oracle, rechecked)) {
    const auto a = static_cast<std::uint32_t>(pk >> 32);
    const auto b = static_cast<std::uint32_t>(pk);
    if (store.edge(pk).kind == EdgeKind::Center) {
      const VertexRef ra = TopoGraph::refOf(a);
      const int gid = ra.type == VertexType::Gvd ? ra.id : TopoGraph::refOf(b).id;
      centre_of_.erase(gid);
      unlinked_.insert(gid);
    }
    store.removeEdge(a, b);
  }
  // Pairs whose link may have opened: both ends within reach of the changed box.
  const OccupancyGrid& g = oracle.grid();
  const CellRect box = mask_delta.bbox;
  const Point2 lo = g.cellToWorld(CellIndex{box.x0, box.y0});
  const Point2 hi = g.cellToWorld(CellIndex{box.x1 - 1, box.y1 - 1});
  const Point2 mid{(lo.x + hi.x) / 2.0, (lo.y + hi.y) / 2.0};
  const double half_diag = distance(lo, hi) / 2.0 + g.resolution();
  std::vector<Neighbour> nb;
  clusters.index().radiusSearch(mid, half_diag + 2.0 * max_radius_m_, nb);
  for (const Neighbour& q : nb) relink.push_back(q.id);
  return rechecked;
}

void GraphMaintainer::linkGvd(GraphStore& store, int id, const MeanShift& clusters, ConnectivityOracle& oracle) {
  const GvdNode* n = clusters.node(id);
  if (n == nullptr) return;
  const std::uint32_t k = gvdKey(id);
  if (!oracle.passable(n->cell)) {
    // Stranded: keep the vertex isolated.
    stranded_.insert(id);
    std::vector<std::uint32_t> nbrs;
    for (const Nbr& o : store.vertex(k).nbrs) nbrs.push_back(o.key);
    for (const std::uint32_t o : nbrs) store.removeEdge(k, o);
    return;
  }
  // Joinable again: to the component joiner, as if new.
  if (stranded_.erase(id) > 0 && store.joinLog().on) store.joinLog().added.push_back(k);
  std::vector<Neighbour> nb;
  // kTouchEps absorbs rounding for disks that touch exactly.
  constexpr double kTouchEps = 1e-9;
  clusters.index().radiusSearch(n->position, n->radius_m + max_radius_m_ + kTouchEps, nb);
  for (const Neighbour& q : nb) {
    if (q.id == id) continue;
    const GvdNode* m = clusters.node(q.id);
    if (m == nullptr || stranded_.count(q.id)) continue;
    const double reach = n->radius_m + m->radius_m + kTouchEps;
    if (q.distance_sq > reach * reach) continue;
    const std::uint32_t o = gvdKey(q.id);
    if (!store.isVertex(o)) continue;
    if (oracle.connected(n->cell, m->cell)) {
      const EdgeData* e = store.findEdge(k, o);
      if (e == nullptr || e->kind != EdgeKind::Gvd)
        store.addEdge(k, o, EdgeKind::Gvd, store.straightPath(k, o, oracle), oracle.grid());
    } else {
      store.removeEdge(k, o);
    }
  }
}

void GraphMaintainer::syncCentres(GraphStore& store, const MeanShift& clusters, ConnectivityOracle& oracle) {
  // After an update() of `clusters` the graph has seen the one before of, only what it changed
  // is looked at; otherwise (the first call, a rebuild, a full re-cluster, a skipped update)
  // every centre and label. Both give the same graph.
  const MeanShiftChanges& ch = clusters.changes();
  const bool all = sync_all_ || ch.full || ch.update != synced_update_ + 1;
  synced_update_ = ch.update;
  sync_all_ = false;
  syncCentreVertices(store, clusters, all);
  syncLabels(store, clusters, oracle, all);
}

void GraphMaintainer::syncCentreVertices(GraphStore& store, const MeanShift& clusters, bool all) {
  const MeanShiftChanges& ch = clusters.changes();
  // Centres that are not vertices yet (or moved), added in ascending id order: the order the
  // vertex index sees them in.
  struct Fresh {
    int id;
    Point2 position;
    CellIndex cell;
  };
  std::vector<Fresh> fresh;
  auto consider = [&](int id, Point2 p, CellIndex c) {
    const std::uint32_t k = topoKey(id);
    if (!store.isVertex(k) || !(store.slot(k).position == p)) fresh.push_back({id, p, c});
  };
  if (all) {
    clusters.forEachCentre(consider);
  } else {
    for (const int id : ch.centres_created) {
      Point2 p;
      CellIndex c;
      if (clusters.centre(id, p, c)) consider(id, p, c);
    }
  }
  std::sort(fresh.begin(), fresh.end(), [](const Fresh& a, const Fresh& b) { return a.id < b.id; });
  for (const Fresh& t : fresh) {
    const std::uint32_t k = topoKey(t.id);
    if (store.isVertex(k) && !(store.slot(k).position == t.position)) store.removeVertex(k);
    store.addVertex(k, t.position, t.cell);
  }
  // Centres that are gone, removed in ascending key order (the order reaches the vertex index's
  // structure). Only an erased centre can be one when the graph followed every update.
  std::vector<std::uint32_t> dead;
  std::vector<std::uint32_t> erased;
  if (!all) {
    for (const int id : ch.centres_erased) {
      const std::uint32_t k = topoKey(id);
      if (store.isVertex(k) && !clusters.hasCentre(id)) erased.push_back(k);
    }
  }
  if (all || erased.size() > 1) {
    store.forEachVertexKey([&](std::uint32_t k) {
      const VertexRef r = TopoGraph::refOf(k);
      if (r.type == VertexType::Topo && !clusters.hasCentre(r.id)) dead.push_back(k);
    });
  } else {
    dead = erased;
  }
  for (const std::uint32_t k : dead) store.removeVertex(k);
}

void GraphMaintainer::unlinkIfChanged(GraphStore& store, const MeanShift& clusters, int gid) {
  const auto it = centre_of_.find(gid);
  if (it == centre_of_.end()) return;
  const int cid = it->second;
  if (clusters.labelOf(gid) == cid && store.isVertex(topoKey(cid))) return;
  const std::uint32_t g = gvdKey(gid);
  const std::uint32_t c = topoKey(cid);
  if (store.isVertex(g) && store.isVertex(c)) store.removeEdge(g, c);
  centre_of_.erase(it);
}

void GraphMaintainer::syncLabels(GraphStore& store, const MeanShift& clusters, ConnectivityOracle& oracle, bool all) {
  // One "center" edge per labelled GVD node. A node whose label changed (or whose centre went)
  // loses its edge; the labelled nodes without one try to link, every cycle until they do
  // (unlinked_ keeps them between cycles).
  const MeanShiftChanges& ch = clusters.changes();
  std::vector<int> tries;
  if (all) {
    std::vector<int> gone;
    for (const auto& [gid, cid] : centre_of_) gone.push_back(gid);
    for (const int gid : gone) unlinkIfChanged(store, clusters, gid);
    for (const auto& [gid, cid] : clusters.labels()) tries.push_back(gid);
    std::sort(tries.begin(), tries.end());  // the labels' map has no order of its own
    unlinked_.clear();
  } else {
    for (const int gid : ch.relabelled) unlinkIfChanged(store, clusters, gid);
    tries.assign(unlinked_.begin(), unlinked_.end());
    tries.insert(tries.end(), ch.relabelled.begin(), ch.relabelled.end());
    std::sort(tries.begin(), tries.end());
    tries.erase(std::unique(tries.begin(), tries.end()), tries.end());
  }
  for (const int gid : tries) {
    const int cid = clusters.labelOf(gid);
    if (cid < 0 || centre_of_.count(gid)) {
      unlinked_.erase(gid);
      continue;
    }
    const std::uint32_t g = gvdKey(gid);
    const std::uint32_t c = topoKey(cid);
    // (plain mean shift may label across walls)
    if (!store.isVertex(g) || !store.isVertex(c) || stranded_.count(gid) ||
        !oracle.connected(store.slot(g).cell, store.slot(c).cell)) {
      unlinked_.insert(gid);
      continue;
    }
    store.addEdge(g, c, EdgeKind::Center, store.straightPath(g, c, oracle), oracle.grid());
    centre_of_[gid] = cid;
    unlinked_.erase(gid);
  }
}

}  // namespace gvdtg::topology::internal
