// SPDX-License-Identifier: BSD-3-Clause
#include "topology/internal/component_joiner.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

#include "gvdtg/grid/grid_algorithms.hpp"
#include "gvdtg/topology/free_space_probe.hpp"

namespace gvdtg::topology::internal {
namespace {

bool joinable(const GraphMaintainer& nodes, std::uint32_t k) {
  const VertexRef r = TopoGraph::refOf(k);
  return r.type == VertexType::Topo || !nodes.stranded(r.id);
}

// A candidate join u-v of GVD nodes `d` apart.
struct Cand {
  double d;
  std::uint32_t u;
  std::uint32_t v;
};

void sortCands(std::vector<Cand>& cands) {
  std::sort(cands.begin(), cands.end(), [](const Cand& a, const Cand& b) {
    return a.d < b.d || (a.d == b.d && (a.u < b.u || (a.u == b.u && a.v < b.v)));
  });
}

}  // namespace

// The components, found by a flood over the adjacency. `size` counts every vertex of a
// component, `members` its joinable vertices, ascending. A join merges two components by size:
// the larger survives, the one joined from on a tie, and the survivor keeps its `separated` mark
// (it failed to join this call).
struct ComponentJoiner::Components {
  struct Comp {
    std::vector<std::uint32_t> members;
    std::size_t size = 0;
    bool separated = false;
  };
  std::vector<Comp> comps;
  std::vector<int> comp;  // by vertex key

  Components(const GraphStore& store, const GraphMaintainer& nodes) : comp(store.slotCount(), -1) {
    std::vector<std::uint32_t> stack;
    store.forEachVertexKey([&](std::uint32_t k) {
      if (comp[k] >= 0) return;
      const int c = static_cast<int>(comps.size());
      comps.emplace_back();
      comp[k] = c;
      stack.assign(1, k);
      while (!stack.empty()) {
        const std::uint32_t v = stack.back();
        stack.pop_back();
        ++comps[static_cast<std::size_t>(c)].size;
        for (const Nbr& w : store.slot(v).nbrs) {
          if (comp[w.key] < 0) {
            comp[w.key] = c;
            stack.push_back(w.key);
          }
        }
      }
    });
    store.forEachVertexKey([&](std::uint32_t k) {
      if (joinable(nodes, k)) comps[static_cast<std::size_t>(comp[k])].members.push_back(k);
    });
  }

  void merge(std::uint32_t u, std::uint32_t v) {
    int a = comp[u];
    int b = comp[v];
    if (comps[static_cast<std::size_t>(a)].size < comps[static_cast<std::size_t>(b)].size) std::swap(a, b);
    Comp& ca = comps[static_cast<std::size_t>(a)];
    Comp& cb = comps[static_cast<std::size_t>(b)];
    for (const std::uint32_t k : cb.members) comp[k] = a;
    std::vector<std::uint32_t> merged;
    merged.reserve(ca.members.size() + cb.members.size());
    std::merge(ca.members.begin(), ca.members.end(), cb.members.begin(), cb.members.end(), std::back_inserter(merged));
    ca.members = std::move(merged);
    ca.size += cb.size;
    cb.members.clear();
    cb.size = 0;
  }

  // The components of joinable vertices are counted into `count`; returns the smallest not yet
  // separated (ties: the one with the smallest key), -1 when every one is.
  int smallestOpen(std::size_t& count) const {
    count = 0;
    int best = -1;
    for (std::size_t c = 0; c < comps.size(); ++c) {
      const Comp& k = comps[c];
      if (k.members.empty()) continue;
      ++count;
      if (k.separated) continue;
      if (best < 0) {
        best = static_cast<int>(c);
        continue;
      }
      const Comp& b = comps[static_cast<std::size_t>(best)];
      if (k.members.size() < b.members.size() ||
          (k.members.size() == b.members.size() && k.members.front() < b.members.front())) {
        best = static_cast<int>(c);
      }
    }
    return best;
  }
};

bool ComponentJoiner::stillOneComponent(const GraphStore& store, const GraphMaintainer& nodes) {
  // At the last call every joinable vertex ("old") was in one component; a stranded vertex is
  // isolated and never joinable. An old vertex's path to another, if it used a removed edge or
  // vertex, reaches first a surviving end of a removed edge, a joinable one. So the joinable
  // vertices are still in one component when those ends are joined to one another and every
  // added (or no longer stranded) joinable vertex to an old one or to those ends: each is shown
  // by a search over few vertices.
  const JoinLog& log = store.joinLog();
  if (!log.on || log.full || store.vertexCount() == 0) return false;
  constexpr std::size_t kMaxVisited = 512;
  for (auto* m : {&added_mark_, &proven_mark_, &visit_mark_}) {
    if (m->size() < store.slotCount()) m->resize(store.slotCount(), 0);
  }
  if (stamp_ > std::numeric_limits<std::uint32_t>::max() - 8) {
    for (auto* m : {&added_mark_, &proven_mark_, &visit_mark_}) std::fill(m->begin(), m->end(), 0);
    stamp_ = 0;
  }
  const std::uint32_t added = ++stamp_;
  const std::uint32_t proven = ++stamp_;
  for (const std::uint32_t k : log.added) {
    if (store.isVertex(k)) added_mark_[k] = added;
  }
  // A search from `from` until `done(v)` for a visited v; its vertices are then proven joined.
  auto search = [&](std::uint32_t from, auto&& done) {
    const std::uint32_t visit = ++stamp_;
    queue_.assign(1, from);
    visit_mark_[from] = visit;
    for (std::size_t i = 0; i < queue_.size(); ++i) {
      const std::uint32_t v = queue_[i];
      if (done(v)) {
        for (const std::uint32_t q : queue_) proven_mark_[q] = proven;
        return true;
      }
      if (queue_.size() > kMaxVisited) return false;
      for (const Nbr& w : store.slot(v).nbrs) {
        if (visit_mark_[w.key] != visit) {
          visit_mark_[w.key] = visit;
          queue_.push_back(w.key);
        }
      }
    }
    return false;
  };
  bool first = true;
  for (const auto& [a, b] : log.removed) {
    for (const std::uint32_t e : {a, b}) {
      if (!store.isVertex(e) || !joinable(nodes, e) || proven_mark_[e] == proven) continue;
      if (first) {
        proven_mark_[e] = proven;
        first = false;
        continue;
      }
      if (!search(e, [&](std::uint32_t v) { return proven_mark_[v] == proven; })) return false;
    }
  }
  for (const std::uint32_t k : log.added) {
    if (!store.isVertex(k) || !joinable(nodes, k) || proven_mark_[k] == proven) continue;
    if (!search(k, [&](std::uint32_t v) { return proven_mark_[v] == proven || added_mark_[v] != added; })) return false;
  }
  return true;
}

void ComponentJoiner::join(GraphStore& store, const GraphMaintainer& nodes, const MeanShift& clusters,
                           ConnectivityOracle& oracle, const TopoGraphParams& params, GraphStats& stats) {
  // The joinable vertices still in one component: the flood below would find it and stop with
  // one counted component (none when no vertex is joinable).
  const bool still = stillOneComponent(store, nodes);
  store.joinLog().clear();
  if (still) {
    stats.components = 0;
    store.forEachVertexKey([&](std::uint32_t k) {
      if (joinable(nodes, k)) stats.components = 1;
    });
    store.joinLog().on = true;
    return;
  }
  stats.components_flooded = true;
  Components comps(store, nodes);
  FreeSpaceProbe space(oracle.grid(), oracle.blockedMask(), probe_marks_);  // its searches serve every A* join
  while (true) {
    std::size_t count = 0;
    const int x = comps.smallestOpen(count);
    stats.components = count;
    if (count <= 1 || x < 0) break;
    if (joinByLink(store, nodes, comps, x, clusters, oracle, params, stats)) continue;
    if (params.astar_fallback && joinByAStar(store, comps, x, oracle, space, stats)) continue;
    comps.comps[static_cast<std::size_t>(x)].separated = true;
  }
  store.joinLog().on = stats.components <= 1;
}

bool ComponentJoiner::joinByLink(GraphStore& store, const GraphMaintainer& nodes, Components& comps, int x,
                                 const MeanShift& clusters, ConnectivityOracle& oracle, const TopoGraphParams& params,
                                 GraphStats& stats) {
  // The shortest straight collision-free link from a GVD node of X to one of another component.
  std::vector<Cand> cands;
  std::vector<Neighbour> nb;
  for (const std::uint32_t u : comps.comps[static_cast<std::size_t>(x)].members) {
    if (TopoGraph::refOf(u).type != VertexType::Gvd) continue;
    clusters.index().radiusSearch(store.slot(u).position, params.join_search_radius_m, nb);
    for (const Neighbour& q : nb) {
      const std::uint32_t v = TopoGraph::keyOf({VertexType::Gvd, q.id});
      if (!store.isVertex(v) || !joinable(nodes, v) || comps.comp[v] == x) continue;
      cands.push_back({std::sqrt(q.distance_sq), u, v});
    }
  }
  sortCands(cands);
  for (const Cand& c : cands) {
    if (oracle.connected(store.slot(c.u).cell, store.slot(c.v).cell)) {
      store.addEdge(c.u, c.v, EdgeKind::Gvd, store.straightPath(c.u, c.v, oracle), oracle.grid());
      comps.merge(c.u, c.v);
      ++stats.joins_gvd;
      return true;
    }
  }
  return false;
}

bool ComponentJoiner::joinByAStar(GraphStore& store, Components& comps, int x, ConnectivityOracle& oracle,
                                  FreeSpaceProbe& space, GraphStats& stats) {
  // Bidirectional A* on the inflated grid between X and each other component's closest node,
  // nearest component first; components the free space separates from X all fail.
  const std::size_t n = comps.comps.size();
  std::vector<Cand> closest(n, Cand{0.0, 0, 0});
  std::vector<std::uint8_t> has(n, 0);
  for (const std::uint32_t u : comps.comps[static_cast<std::size_t>(x)].members) {
    if (TopoGraph::refOf(u).type != VertexType::Gvd) continue;
    for (std::size_t r = 0; r < n; ++r) {
      if (static_cast<int>(r) == x) continue;
      for (const std::uint32_t v : comps.comps[r].members) {
        if (TopoGraph::refOf(v).type != VertexType::Gvd) continue;
        const double d = distance(store.slot(u).position, store.slot(v).position);
        if (has[r] == 0 || d < closest[r].d) {
          closest[r] = {d, u, v};
          has[r] = 1;
        }
      }
    }
  }
  std::vector<Cand> order;
  for (std::size_t r = 0; r < n; ++r) {
    if (has[r] != 0) order.push_back(closest[r]);
  }
  sortCands(order);
  // Free-space components of the robot's passable mask (FreeSpaceProbe): A* between cells of
  // different components cannot succeed, so it is not run (on a large map each failing search
  // would flood a whole component).
  const Passable passable = oracle.passablePredicate();
  for (const Cand& c : order) {
    if (failed_astar_.count(pairKey(c.u, c.v))) continue;
    const CellIndex cu = store.slot(c.u).cell;
    const CellIndex cv = store.slot(c.v).cell;
    const GridPath gp = space.sameComponent(cu, cv) ? bidirectionalAStar(oracle.grid(), cu, cv, passable) : GridPath{};
    if (!gp.found()) {
      ++stats.astar_failures;
      failed_astar_.insert(pairKey(c.u, c.v));
      continue;
    }
    std::vector<Point2> path;
    pushDistinct(path, store.slot(c.u).position);
    for (const Point2& p : toWorld(oracle.grid(), shortcutPath(gp.cells, passable))) pushDistinct(path, p);
    pushDistinct(path, store.slot(c.v).position);
    store.addEdge(c.u, c.v, EdgeKind::AStar, std::move(path), oracle.grid());
    comps.merge(c.u, c.v);
    ++stats.joins_astar;
    return true;
  }
  return false;
}

}  // namespace gvdtg::topology::internal
