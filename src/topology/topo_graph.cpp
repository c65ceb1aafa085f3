// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/topology/topo_graph.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <iterator>
#include <stdexcept>
#include <string>

#include "gvdtg/common/error.hpp"
#include "gvdtg/grid/grid_algorithms.hpp"
#include "gvdtg/topology/free_space_probe.hpp"

namespace gvdtg::topology {
namespace {

double polylineLength(const std::vector<Point2>& p) {
  double len = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) len += distance(p[i - 1], p[i]);
  return len;
}

void pushDistinct(std::vector<Point2>& out, Point2 p) {
  if (out.empty() || !(out.back() == p)) out.push_back(p);
}

}  // namespace

const char* toString(EdgeKind k) {
  switch (k) {
    case EdgeKind::Center: return "center";
    case EdgeKind::Gvd: return "gvd";
    case EdgeKind::AStar: return "astar";
  }
  return "?";
}

void TopoGraphParams::validate() const {
  if (!(join_search_radius_m > 0.0) || !std::isfinite(join_search_radius_m)) {
    throw InvalidParamsError("TopoGraphParams: join_search_radius_m = " + std::to_string(join_search_radius_m) +
                             "; expected a finite value > 0");
  }
}

double ShortestPathTree::distanceTo(VertexRef v) const {
  const int i = graph ? graph->denseOf(TopoGraph::keyOf(v)) : -1;
  return i < 0 ? std::numeric_limits<double>::infinity() : attach_length_m + dist[static_cast<std::size_t>(i)];
}

TopoGraph::TopoGraph(TopoGraphParams params) : params_(params) { params_.validate(); }

const TopoGraph::Slot& TopoGraph::vertex(std::uint32_t k) const {
  if (!isVertex(k)) throw std::out_of_range("TopoGraph: no vertex with key " + std::to_string(k));
  return slots_[k];
}

Point2 TopoGraph::position(VertexRef v) const {
  if (!isVertex(keyOf(v))) {
    throw InvalidParamsError("TopoGraph::position(): no vertex " + std::string(v.type == VertexType::Topo ? "topo " : "gvd ") +
                             std::to_string(v.id));
  }
  return slots_[keyOf(v)].position;
}

void TopoGraph::addVertex(std::uint32_t k, Point2 p, CellIndex c) {
  if (isVertex(k)) return;
  if (k >= slots_.size()) {
    slots_.resize(static_cast<std::size_t>(k) + 1);
    live_bits_.resize(slots_.size() / 64 + 1, 0);
  }
  live_bits_[k / 64] |= std::uint64_t{1} << (k % 64);
  Slot& s = slots_[k];
  s.position = p;
  s.cell = c;
  s.live = true;
  s.nbrs.clear();
  ++vertex_count_;
  if (one_component_) {
    join_added_.push_back(k);
    join_log_full_ = join_log_full_ || join_added_.size() > 4096;
  }
  vertex_order_.insert(k);
  vertex_index_.insert(static_cast<int>(k), p);
}

void TopoGraph::removeVertex(std::uint32_t k) {
  if (!isVertex(k)) return;
  std::vector<Nbr> nbrs;
  nbrs.swap(slots_[k].nbrs);
  for (const Nbr& n : nbrs) removeEdge(k, n.key);
  nbrs.clear();
  slots_[k].nbrs.swap(nbrs);  // keep the capacity for the key's next vertex
  slots_[k].live = false;
  live_bits_[k / 64] &= ~(std::uint64_t{1} << (k % 64));
  --vertex_count_;
  if (!kept_.empty()) removed_log_.push_back(k);
  vertex_order_.erase(k);
  vertex_index_.erase(static_cast<int>(k));
}

namespace {

// Sets the length of the neighbour `key` in `nbrs`, adding it when absent.
template <class N>
void setNbr(std::vector<N>& nbrs, std::uint32_t key, double len) {
  for (N& n : nbrs) {
    if (n.key == key) {
      n.length_m = len;
      return;
    }
  }
  nbrs.push_back({key, len});
}

template <class N>
void eraseNbr(std::vector<N>& nbrs, std::uint32_t key) {
  for (N& n : nbrs) {
    if (n.key == key) {
      n = nbrs.back();
      nbrs.pop_back();
      return;
    }
  }
}

}  // namespace

void TopoGraph::addEdge(std::uint32_t a, std::uint32_t b, EdgeKind kind, std::vector<Point2> path, const OccupancyGrid& grid) {
  if (a > b) {
    std::swap(a, b);
    std::reverse(path.begin(), path.end());
  }
  if (!isVertex(a) || !isVertex(b)) throw std::out_of_range("TopoGraph::addEdge(): an end is not a vertex");
  const double len = polylineLength(path);
  CellRect cells;
  for (const Point2& p : path) {
    const CellIndex c = grid.worldToCell(p);
    cells = cells.united(CellRect{c.x, c.y, c.x + 1, c.y + 1});
  }
  const std::uint64_t pk = pairKey(a, b);
  const auto [it, fresh] = edges_.try_emplace(pk);
  logEdgeChange(a, b, fresh ? std::numeric_limits<double>::quiet_NaN() : it->second.length_m, len);
  const auto slot = fresh ? static_cast<std::uint32_t>(edge_boxes_.size()) : it->second.box_slot;
  if (fresh) {
    edge_boxes_.push_back({cells, pk});
  } else {
    edge_boxes_[slot].cells = cells;
  }
  it->second = EdgeData{kind, len, std::move(path), slot};
  setNbr(slots_[a].nbrs, b, len);
  setNbr(slots_[b].nbrs, a, len);
}

void TopoGraph::removeEdge(std::uint32_t a, std::uint32_t b) {
  const auto it = edges_.find(pairKey(a, b));
  if (it == edges_.end()) return;
  logEdgeChange(a, b, it->second.length_m, std::numeric_limits<double>::quiet_NaN());
  if (one_component_) {
    join_removed_.emplace_back(a, b);
    join_log_full_ = join_log_full_ || join_removed_.size() > 4096;
  }
  const std::uint32_t slot = it->second.box_slot;
  edges_.erase(it);
  if (slot + 1 != edge_boxes_.size()) {
    edge_boxes_[slot] = edge_boxes_.back();
    edges_.at(edge_boxes_[slot].pair).box_slot = slot;
  }
  edge_boxes_.pop_back();
  eraseNbr(slots_[a].nbrs, b);
  eraseNbr(slots_[b].nbrs, a);
}

std::vector<Point2> TopoGraph::straightPath(std::uint32_t a, std::uint32_t b, const ConnectivityOracle& oracle) const {
  // Through the two cell centres: the oracle vouches for the segment between cell centres, and a
  // point's offset to its own cell centre stays inside that (unblocked) cell.
  std::vector<Point2> p;
  const Slot& sa = vertex(a);
  const Slot& sb = vertex(b);
  pushDistinct(p, sa.position);
  pushDistinct(p, oracle.grid().cellToWorld(sa.cell));
  pushDistinct(p, oracle.grid().cellToWorld(sb.cell));
  pushDistinct(p, sb.position);
  return p;
}

void TopoGraph::linkGvd(int id, const MeanShift& clusters, ConnectivityOracle& oracle) {
  const GvdNode* n = clusters.node(id);
  if (n == nullptr) return;
  const std::uint32_t k = keyOf({VertexType::Gvd, id});
  if (!oracle.passable(n->cell)) {
    // Stranded: keep the vertex isolated.
    stranded_.insert(id);
    std::vector<std::uint32_t> nbrs;
    for (const Nbr& o : vertex(k).nbrs) nbrs.push_back(o.key);
    for (const std::uint32_t o : nbrs) removeEdge(k, o);
    return;
  }
  if (stranded_.erase(id) > 0 && one_component_) join_added_.push_back(k);  // joinable again: as if new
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
    const std::uint32_t o = keyOf({VertexType::Gvd, q.id});
    if (!isVertex(o)) continue;
    if (oracle.connected(n->cell, m->cell)) {
      auto it = edges_.find(pairKey(k, o));
      if (it == edges_.end() || it->second.kind != EdgeKind::Gvd) addEdge(k, o, EdgeKind::Gvd, straightPath(k, o, oracle), oracle.grid());
    } else {
      removeEdge(k, o);
    }
  }
}

void TopoGraph::syncCentres(const MeanShift& clusters, ConnectivityOracle& oracle) {
  // After an update() of `clusters` the graph has seen the one before of, only what it changed
  // is looked at; otherwise (the first call, a rebuild, a full re-cluster, a skipped update)
  // every centre and label. Both give the same graph.
  const MeanShiftChanges& ch = clusters.changes();
  const bool all = sync_all_ || ch.full || ch.update != synced_update_ + 1;
  synced_update_ = ch.update;
  sync_all_ = false;
  // Centres that are not vertices yet (or moved), added in ascending id order: the order the
  // vertex index sees them in.
  struct Fresh {
    int id;
    Point2 position;
    CellIndex cell;
  };
  std::vector<Fresh> fresh;
  auto consider = [&](int id, Point2 p, CellIndex c) {
    const std::uint32_t k = keyOf({VertexType::Topo, id});
    if (!isVertex(k) || !(slots_[k].position == p)) fresh.push_back({id, p, c});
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
    const std::uint32_t k = keyOf({VertexType::Topo, t.id});
    if (isVertex(k) && !(slots_[k].position == t.position)) removeVertex(k);
    addVertex(k, t.position, t.cell);
  }
  // Centres that are gone, removed in vertex_order_'s order (it reaches the vertex index). Only
  // an erased centre can be one when the graph followed every update.
  std::vector<std::uint32_t> dead;
  std::vector<std::uint32_t> erased;
  if (!all) {
    for (const int id : ch.centres_erased) {
      const std::uint32_t k = keyOf({VertexType::Topo, id});
      if (isVertex(k) && !clusters.hasCentre(id)) erased.push_back(k);
    }
  }
  if (all || erased.size() > 1) {
    for (const std::uint32_t k : vertex_order_) {
      const VertexRef r = refOf(k);
      if (r.type == VertexType::Topo && !clusters.hasCentre(r.id)) dead.push_back(k);
    }
  } else {
    dead = erased;
  }
  for (const std::uint32_t k : dead) removeVertex(k);
  // Follow the labels: one "center" edge per labelled GVD node. A node whose label changed (or
  // whose centre went) loses its edge; the labelled nodes without one try to link, every cycle
  // until they do (unlinked_ keeps them between cycles).
  auto relink = [&](int gid) {
    const auto it = centre_of_.find(gid);
    if (it == centre_of_.end()) return;
    const int cid = it->second;
    if (clusters.labelOf(gid) == cid && isVertex(keyOf({VertexType::Topo, cid}))) return;
    const std::uint32_t g = keyOf({VertexType::Gvd, gid});
    const std::uint32_t c = keyOf({VertexType::Topo, cid});
    if (isVertex(g) && isVertex(c)) removeEdge(g, c);
    centre_of_.erase(it);
  };
  std::vector<int> tries;
  if (all) {
    std::vector<int> gone;
    for (const auto& [gid, cid] : centre_of_) gone.push_back(gid);
    for (const int gid : gone) relink(gid);
    for (const auto& [gid, cid] : clusters.labels()) tries.push_back(gid);
    unlinked_.clear();
  } else {
    for (const int gid : ch.relabelled) relink(gid);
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
    const std::uint32_t g = keyOf({VertexType::Gvd, gid});
    const std::uint32_t c = keyOf({VertexType::Topo, cid});
    // (plain mean shift may label across walls)
    if (!isVertex(g) || !isVertex(c) || stranded_.count(gid) || !oracle.connected(slots_[g].cell, slots_[c].cell)) {
      unlinked_.insert(gid);
      continue;
    }
    addEdge(g, c, EdgeKind::Center, straightPath(g, c, oracle), oracle.grid());
    centre_of_[gid] = cid;
    unlinked_.erase(gid);
  }
}

bool TopoGraph::stillOneComponent() {
  // At the last call every joinable vertex ("old") was in one component; a stranded vertex is
  // isolated and never joinable. An old vertex's path to another, if it used a removed edge or
  // vertex, reaches first a surviving end of a removed edge, a joinable one. So the joinable
  // vertices are still in one component when those ends are joined to one another and every
  // added (or no longer stranded) joinable vertex to an old one or to those ends: each is shown
  // by a search over few vertices.
  if (!one_component_ || join_log_full_ || vertex_count_ == 0) return false;
  auto joinable = [&](std::uint32_t k) {
    const VertexRef r = refOf(k);
    return r.type == VertexType::Topo || !stranded_.count(r.id);
  };
  constexpr std::size_t kMaxVisited = 512;
  for (auto* m : {&join_added_mark_, &join_proven_mark_, &join_visit_mark_}) {
    if (m->size() < slots_.size()) m->resize(slots_.size(), 0);
  }
  if (join_stamp_ > std::numeric_limits<std::uint32_t>::max() - 8) {
    for (auto* m : {&join_added_mark_, &join_proven_mark_, &join_visit_mark_}) std::fill(m->begin(), m->end(), 0);
    join_stamp_ = 0;
  }
  const std::uint32_t added = ++join_stamp_;
  const std::uint32_t proven = ++join_stamp_;
  for (const std::uint32_t k : join_added_) {
    if (isVertex(k)) join_added_mark_[k] = added;
  }
  // A search from `from` until `done(v)` for a visited v; its vertices are then proven joined.
  auto search = [&](std::uint32_t from, auto&& done) {
    const std::uint32_t visit = ++join_stamp_;
    join_queue_.assign(1, from);
    join_visit_mark_[from] = visit;
    for (std::size_t i = 0; i < join_queue_.size(); ++i) {
      const std::uint32_t v = join_queue_[i];
      if (done(v)) {
        for (const std::uint32_t q : join_queue_) join_proven_mark_[q] = proven;
        return true;
      }
      if (join_queue_.size() > kMaxVisited) return false;
      for (const Nbr& w : slots_[v].nbrs) {
        if (join_visit_mark_[w.key] != visit) {
          join_visit_mark_[w.key] = visit;
          join_queue_.push_back(w.key);
        }
      }
    }
    return false;
  };
  bool first = true;
  for (const auto& [a, b] : join_removed_) {
    for (const std::uint32_t e : {a, b}) {
      if (!isVertex(e) || !joinable(e) || join_proven_mark_[e] == proven) continue;
      if (first) {
        join_proven_mark_[e] = proven;
        first = false;
        continue;
      }
      if (!search(e, [&](std::uint32_t v) { return join_proven_mark_[v] == proven; })) return false;
    }
  }
  for (const std::uint32_t k : join_added_) {
    if (!isVertex(k) || !joinable(k) || join_proven_mark_[k] == proven) continue;
    if (!search(k, [&](std::uint32_t v) { return join_proven_mark_[v] == proven || join_added_mark_[v] != added; })) {
      return false;
    }
  }
  return true;
}

void TopoGraph::joinComponents(const MeanShift& clusters, ConnectivityOracle& oracle) {
  auto joinable = [&](std::uint32_t k) {
    const VertexRef r = refOf(k);
    return r.type == VertexType::Topo || !stranded_.count(r.id);
  };
  // The joinable vertices still in one component: the flood below would find it and stop with
  // one counted component (none when no vertex is joinable).
  const bool still = stillOneComponent();
  one_component_ = false;
  join_log_full_ = false;
  join_removed_.clear();
  join_added_.clear();
  if (still) {
    stats_.components = 0;
    for (std::size_t w = 0; w < live_bits_.size() && stats_.components == 0; ++w) {
      for (std::uint64_t b = live_bits_[w]; b != 0 && stats_.components == 0; b &= b - 1) {
        if (joinable(static_cast<std::uint32_t>(w * 64 + static_cast<std::size_t>(__builtin_ctzll(b))))) stats_.components = 1;
      }
    }
    one_component_ = true;
    return;
  }
  // Components by a flood over the adjacency. `size` counts every vertex of a component,
  // `members` its joinable vertices, ascending. A join merges two components the way the
  // union-find this replaced did (union by size): the larger survives, the one joined from (x)
  // on a tie, and the survivor keeps its `separated` mark (it failed to join this call).
  struct Comp {
    std::vector<std::uint32_t> members;
    std::size_t size = 0;
    bool separated = false;
  };
  stats_.components_flooded = true;
  std::vector<Comp> comps;
  std::vector<int> comp(slots_.size(), -1);  // by vertex key
  {
    std::vector<std::uint32_t> stack;
    forEachVertexKey([&](std::uint32_t k) {
      if (comp[k] >= 0) return;
      const int c = static_cast<int>(comps.size());
      comps.emplace_back();
      comp[k] = c;
      stack.assign(1, k);
      while (!stack.empty()) {
        const std::uint32_t v = stack.back();
        stack.pop_back();
        ++comps[static_cast<std::size_t>(c)].size;
        for (const Nbr& w : slots_[v].nbrs) {
          if (comp[w.key] < 0) {
            comp[w.key] = c;
            stack.push_back(w.key);
          }
        }
      }
    });
    forEachVertexKey([&](std::uint32_t k) {
      if (joinable(k)) comps[static_cast<std::size_t>(comp[k])].members.push_back(k);
    });
  }
  auto merge = [&](std::uint32_t u, std::uint32_t v) {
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
  };
  FreeSpaceProbe space(oracle.grid(), oracle.blockedMask());
  const Passable passable = oracle.passablePredicate();
  std::vector<Neighbour> nb;
  while (true) {
    // Current components of joinable vertices; X = the smallest not yet separated (ties: the one
    // with the smallest key).
    std::size_t count = 0;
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
      if (k.members.size() < b.members.size() || (k.members.size() == b.members.size() && k.members.front() < b.members.front())) {
        best = static_cast<int>(c);
      }
    }
    stats_.components = count;
    if (count <= 1 || best < 0) break;
    const std::vector<std::uint32_t>& x = comps[static_cast<std::size_t>(best)].members;
    // 1) The shortest straight collision-free link from a GVD node of X to one of another component.
    struct Cand {
      double d;
      std::uint32_t u;
      std::uint32_t v;
    };
    std::vector<Cand> cands;
    for (const std::uint32_t u : x) {
      if (refOf(u).type != VertexType::Gvd) continue;
      clusters.index().radiusSearch(slots_[u].position, params_.join_search_radius_m, nb);
      for (const Neighbour& q : nb) {
        const std::uint32_t v = keyOf({VertexType::Gvd, q.id});
        if (!isVertex(v) || !joinable(v) || comp[v] == best) continue;
        cands.push_back({std::sqrt(q.distance_sq), u, v});
      }
    }
    std::sort(cands.begin(), cands.end(), [](const Cand& a, const Cand& b) {
      return a.d < b.d || (a.d == b.d && (a.u < b.u || (a.u == b.u && a.v < b.v)));
    });
    bool joined = false;
    for (const Cand& c : cands) {
      if (oracle.connected(slots_[c.u].cell, slots_[c.v].cell)) {
        addEdge(c.u, c.v, EdgeKind::Gvd, straightPath(c.u, c.v, oracle), oracle.grid());
        merge(c.u, c.v);
        ++stats_.joins_gvd;
        joined = true;
        break;
      }
    }
    if (joined) continue;
    // 2) Bidirectional A* on the inflated grid between X and each other component's closest node,
    //    nearest component first; components the free space separates from X all fail.
    if (params_.astar_fallback) {
      std::vector<Cand> closest(comps.size(), Cand{0.0, 0, 0});
      std::vector<std::uint8_t> has(comps.size(), 0);
      for (const std::uint32_t u : x) {
        if (refOf(u).type != VertexType::Gvd) continue;
        for (std::size_t r = 0; r < comps.size(); ++r) {
          if (static_cast<int>(r) == best) continue;
          for (const std::uint32_t v : comps[r].members) {
            if (refOf(v).type != VertexType::Gvd) continue;
            const double d = distance(slots_[u].position, slots_[v].position);
            if (has[r] == 0 || d < closest[r].d) {
              closest[r] = {d, u, v};
              has[r] = 1;
            }
          }
        }
      }
      std::vector<Cand> order;
      for (std::size_t r = 0; r < comps.size(); ++r) {
        if (has[r] != 0) order.push_back(closest[r]);
      }
      std::sort(order.begin(), order.end(), [](const Cand& a, const Cand& b) {
        return a.d < b.d || (a.d == b.d && (a.u < b.u || (a.u == b.u && a.v < b.v)));
      });
      // Free-space components of the robot's passable mask (FreeSpaceProbe): A* between cells of
      // different components cannot succeed, so it is not run (on a large map each failing
      // search would flood a whole component).
      for (const Cand& c : order) {
        if (failed_astar_.count(pairKey(c.u, c.v))) continue;
        const CellIndex cu = slots_[c.u].cell;
        const CellIndex cv = slots_[c.v].cell;
        if (!space.sameComponent(cu, cv)) {
          ++stats_.astar_failures;
          failed_astar_.insert(pairKey(c.u, c.v));
          continue;
        }
        const GridPath gp = bidirectionalAStar(oracle.grid(), cu, cv, passable);
        if (!gp.found()) {
          ++stats_.astar_failures;
          failed_astar_.insert(pairKey(c.u, c.v));
          continue;
        }
        std::vector<Point2> path;
        pushDistinct(path, slots_[c.u].position);
        for (const Point2& p : toWorld(oracle.grid(), shortcutPath(gp.cells, passable))) pushDistinct(path, p);
        pushDistinct(path, slots_[c.v].position);
        addEdge(c.u, c.v, EdgeKind::AStar, std::move(path), oracle.grid());
        merge(c.u, c.v);
        ++stats_.joins_astar;
        joined = true;
        break;
      }
    }
    if (!joined) comps[static_cast<std::size_t>(best)].separated = true;
  }
  one_component_ = stats_.components <= 1;
}

const GraphStats& TopoGraph::rebuild(const MeanShift& clusters, ConnectivityOracle& oracle) {
  kept_.clear();  // vertex keys start over: no kept search applies
  edge_log_.clear();
  removed_log_.clear();
  one_component_ = false;  // nor does the last component check
  join_log_full_ = false;
  join_removed_.clear();
  join_added_.clear();
  slots_.clear();
  live_bits_.clear();
  vertex_count_ = 0;
  vertex_order_.clear();
  edges_.clear();
  edge_boxes_.clear();
  centre_of_.clear();
  unlinked_.clear();
  sync_all_ = true;
  stranded_.clear();
  failed_astar_.clear();
  vertex_index_.clear();
  max_radius_m_ = 0.0;
  std::vector<GvdNode> all;
  all.reserve(clusters.nodes().size());
  for (const auto& [id, n] : clusters.nodes()) all.push_back(n);
  std::sort(all.begin(), all.end(), [](const GvdNode& a, const GvdNode& b) { return a.id < b.id; });
  MapDelta none;
  return update(clusters, all, {}, none, oracle);
}

const GraphStats& TopoGraph::update(const MeanShift& clusters, const std::vector<GvdNode>& added,
                                    const std::vector<int>& removed, const MapDelta& mask_delta,
                                    ConnectivityOracle& oracle) {
  if (mask_delta.full_reset && vertex_count_ > 0) return rebuild(clusters, oracle);
  ++version_;  // arrays() are rebuilt after any update
  stats_ = {};
  for (const int id : removed) {
    removeVertex(keyOf({VertexType::Gvd, id}));
    centre_of_.erase(id);
    stranded_.erase(id);
  }
  for (const GvdNode& n : added) {
    addVertex(keyOf({VertexType::Gvd, n.id}), n.position, n.cell);
    max_radius_m_ = std::max(max_radius_m_, n.radius_m);
  }
  std::unordered_set<int> relink;
  for (const GvdNode& n : added) relink.insert(n.id);
  if (!mask_delta.changed.empty()) {
    failed_astar_.clear();
    const OccupancyGrid& g = oracle.grid();
    // The changed cells as one byte per cell of their bounding box (not a hash set probed for
    // every supercover cell).
    CellRect cbox;
    for (const std::size_t i : mask_delta.changed) {
      const CellIndex c = g.cellOf(i);
      cbox = cbox.united(CellRect{c.x, c.y, c.x + 1, c.y + 1});
    }
    const auto cw = static_cast<std::size_t>(cbox.width());
    std::vector<std::uint8_t> in_delta(cw * static_cast<std::size_t>(cbox.height()), 0);
    for (const std::size_t i : mask_delta.changed) {
      const CellIndex c = g.cellOf(i);
      in_delta[static_cast<std::size_t>(c.y - cbox.y0) * cw + static_cast<std::size_t>(c.x - cbox.x0)] = 1;
    }
    auto changedAt = [&](int x, int y) {
      return cbox.contains(x, y) && in_delta[static_cast<std::size_t>(y - cbox.y0) * cw + static_cast<std::size_t>(x - cbox.x0)] != 0;
    };
    const CellRect box = mask_delta.bbox;
    auto segmentHits = [&](CellIndex a, CellIndex b) {
      const CellRect sb{std::min(a.x, b.x), std::min(a.y, b.y), std::max(a.x, b.x) + 1, std::max(a.y, b.y) + 1};
      if (sb.intersected(box).empty()) return false;
      return !forEachSupercoverCell(a, b, [&](int x, int y) { return !(g.inBounds(x, y) && changedAt(x, y)); });
    };
    std::vector<std::uint64_t> drop;
    for (const EdgeBox& eb : edge_boxes_) {
      // Every segment's cell box lies in the path's: no segment can reach `box` when it does not.
      if (eb.cells.intersected(box).empty()) continue;
      const std::uint64_t pk = eb.pair;
      const EdgeData& e = edges_.at(pk);
      bool hit = false;
      for (std::size_t i = 1; i < e.path.size() && !hit; ++i) {
        hit = segmentHits(g.worldToCell(e.path[i - 1]), g.worldToCell(e.path[i]));
      }
      if (!hit) continue;
      ++stats_.edges_rechecked;
      bool ok = true;
      for (std::size_t i = 1; i < e.path.size() && ok; ++i) {
        ok = oracle.connected(g.worldToCell(e.path[i - 1]), g.worldToCell(e.path[i]));
      }
      if (!ok) drop.push_back(pk);
    }
    for (const std::uint64_t pk : drop) {
      const auto a = static_cast<std::uint32_t>(pk >> 32);
      const auto b = static_cast<std::uint32_t>(pk);
      if (edges_.at(pk).kind == EdgeKind::Center) {
        const VertexRef ra = refOf(a);
        const int gid = ra.type == VertexType::Gvd ? ra.id : refOf(b).id;
        centre_of_.erase(gid);
        unlinked_.insert(gid);
      }
      removeEdge(a, b);
    }
    // Pairs whose link may have opened: both ends within reach of the changed box.
    const double res = g.resolution();
    const Point2 lo = g.cellToWorld(CellIndex{box.x0, box.y0});
    const Point2 hi = g.cellToWorld(CellIndex{box.x1 - 1, box.y1 - 1});
    const Point2 mid{(lo.x + hi.x) / 2.0, (lo.y + hi.y) / 2.0};
    const double half_diag = distance(lo, hi) / 2.0 + res;
    std::vector<Neighbour> nb;
    clusters.index().radiusSearch(mid, half_diag + 2.0 * max_radius_m_, nb);
    for (const Neighbour& q : nb) relink.insert(q.id);
  }
  std::vector<int> order(relink.begin(), relink.end());
  std::sort(order.begin(), order.end());
  for (const int id : order) linkGvd(id, clusters, oracle);
  syncCentres(clusters, oracle);
  joinComponents(clusters, oracle);
  stats_.vertices = vertex_count_;
  stats_.edges = edges_.size();
  stats_.stranded = stranded_.size();
  return stats_;
}

std::vector<Edge> TopoGraph::edges() const {
  std::vector<std::uint64_t> keys;
  keys.reserve(edges_.size());
  for (const auto& [pk, e] : edges_) keys.push_back(pk);
  std::sort(keys.begin(), keys.end());
  std::vector<Edge> out;
  out.reserve(keys.size());
  for (const std::uint64_t pk : keys) {
    const EdgeData& e = edges_.at(pk);
    out.push_back({refOf(static_cast<std::uint32_t>(pk >> 32)), refOf(static_cast<std::uint32_t>(pk)), e.kind, e.length_m, e.path});
  }
  return out;
}

std::unordered_map<std::uint32_t, std::uint32_t> TopoGraph::components() const {
  std::unordered_map<std::uint32_t, std::uint32_t> label;
  forEachVertexKey([&](std::uint32_t s) {
    if (label.count(s)) return;
    std::vector<std::uint32_t> stack{s};
    label[s] = s;
    while (!stack.empty()) {
      const std::uint32_t v = stack.back();
      stack.pop_back();
      for (const Nbr& w : slots_[v].nbrs) {
        if (label.emplace(w.key, s).second) stack.push_back(w.key);
      }
    }
  });
  return label;
}

bool TopoGraph::attachSource(Point2 from, ConnectivityOracle& oracle, ShortestPathTree& tree) const {
  tree.source = from;
  const CellIndex fc = oracle.cellOf(from);
  if (!oracle.passable(fc) || vertex_index_.size() == 0) return false;
  std::vector<Neighbour> nb;
  std::size_t k = 8;
  std::size_t checked = 0;
  while (true) {
    vertex_index_.kNearest(from, k, nb);
    for (std::size_t i = checked; i < nb.size(); ++i) {
      const auto key = static_cast<std::uint32_t>(nb[i].id);
      const Slot& sk = vertex(key);
      if (oracle.connected(fc, sk.cell)) {
        tree.attached = true;
        tree.attach = refOf(key);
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

std::shared_ptr<const GraphArrays> TopoGraph::arrays() const {
  if (arrays_ && arrays_version_ == version_) return arrays_;
  auto g = std::make_shared<GraphArrays>();
  g->keys.reserve(vertex_count_);
  g->dense_of_key.assign(slots_.size(), -1);
  forEachVertexKey([&](std::uint32_t k) {
    g->dense_of_key[k] = static_cast<int>(g->keys.size());
    g->keys.push_back(k);
  });
  g->start.reserve(g->keys.size() + 1);
  g->start.push_back(0);
  g->to.reserve(2 * edges_.size());
  g->len.reserve(2 * edges_.size());
  for (const std::uint32_t k : g->keys) {
    for (const Nbr& w : slots_[k].nbrs) {
      g->to.push_back(g->dense_of_key[w.key]);
      g->len.push_back(w.length_m);
    }
    g->start.push_back(static_cast<int>(g->to.size()));
  }
  arrays_ = std::move(g);
  arrays_version_ = version_;
  return arrays_;
}

namespace {

// Dijkstra's open set: a binary min-heap of dense vertex numbers ordered by (dist, number), with
// decrease-key (pos[v] = v's place, -1 when absent). Popping the least (distance, number) among
// the open vertices is what a heap of (distance, number) entries with stale entries skipped does,
// so the settling order, and with it every tie, is the same.
class OpenSet {
 public:
  OpenSet(std::vector<int>& heap, std::vector<int>& pos, const double* dist) : heap_(heap), pos_(pos), dist_(dist) {}
  bool empty() const { return heap_.empty(); }
  void pushOrDecrease(int v) {
    std::size_t i;
    if (pos_[static_cast<std::size_t>(v)] < 0) {
      i = heap_.size();
      heap_.push_back(v);
    } else {
      i = static_cast<std::size_t>(pos_[static_cast<std::size_t>(v)]);
    }
    while (i > 0) {
      const std::size_t p = (i - 1) / 2;
      if (!less(v, heap_[p])) break;
      place(heap_[p], i);
      i = p;
    }
    place(v, i);
  }
  int pop() {
    const int top = heap_.front();
    pos_[static_cast<std::size_t>(top)] = -1;
    const int last = heap_.back();
    heap_.pop_back();
    const std::size_t n = heap_.size();
    if (n > 0) {
      std::size_t i = 0;
      while (true) {
        std::size_t c = 2 * i + 1;
        if (c >= n) break;
        if (c + 1 < n && less(heap_[c + 1], heap_[c])) ++c;
        if (!less(heap_[c], last)) break;
        place(heap_[c], i);
        i = c;
      }
      place(last, i);
    }
    return top;
  }
  /// Empties the set (pos of what is left back to -1).
  void clear() {
    for (const int v : heap_) pos_[static_cast<std::size_t>(v)] = -1;
    heap_.clear();
  }

 private:
  bool less(int a, int b) const {
    const double da = dist_[a], db = dist_[b];
    return da < db || (da == db && a < b);
  }
  void place(int v, std::size_t i) {
    heap_[i] = v;
    pos_[static_cast<std::size_t>(v)] = static_cast<int>(i);
  }
  std::vector<int>& heap_;
  std::vector<int>& pos_;
  const double* dist_;
};

}  // namespace

ShortestPathTree TopoGraph::shortestPaths(Point2 from, ConnectivityOracle& oracle) const {
  ShortestPathTree tree;
  if (!attachSource(from, oracle, tree)) return tree;
  tree.graph = arrays();
  const GraphArrays& g = *tree.graph;
  const std::size_t n = g.keys.size();
  tree.dist.assign(n, std::numeric_limits<double>::infinity());
  tree.parent.assign(n, -1);
  // Settled in (distance, vertex key) order (dense numbers ascend with keys), relaxing with a
  // strict improvement: the parents are those of the (distance, key) heap this replaced.
  heap_.clear();
  heap_pos_.assign(n, -1);
  OpenSet open(heap_, heap_pos_, tree.dist.data());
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

void TopoGraph::logEdgeChange(std::uint32_t a, std::uint32_t b, double before, double after) {
  if (kept_.empty()) return;
  edge_log_.push_back({a, b, before, after});
  // A graph that changes for long without a distancesFrom() call: forget the kept searches
  // rather than let the log grow.
  constexpr std::size_t kMaxLog = std::size_t{1} << 16;
  if (edge_log_.size() > kMaxLog) {
    kept_.clear();
    edge_log_.clear();
    removed_log_.clear();
  }
}

namespace {
std::size_t slotOf(std::uint32_t key, std::size_t mask) {
  return (static_cast<std::size_t>(key) * 0x9E3779B1U) & mask;
}
}  // namespace

void TopoGraph::KeptSearch::index() {
  std::size_t cap = 16;
  while (cap < 2 * keys.size()) cap *= 2;
  table.assign(cap, -1);
  const std::size_t mask = cap - 1;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    std::size_t h = slotOf(keys[i], mask);
    while (table[h] >= 0) h = (h + 1) & mask;
    table[h] = static_cast<int>(i);
  }
}

int TopoGraph::KeptSearch::find(std::uint32_t key) const {
  const std::size_t mask = table.size() - 1;
  for (std::size_t h = slotOf(key, mask);; h = (h + 1) & mask) {
    const int i = table[h];
    if (i < 0 || keys[static_cast<std::size_t>(i)] == key) return i;
  }
}

int TopoGraph::KeptSearch::add(std::uint32_t key) {
  const int i = static_cast<int>(keys.size());
  keys.push_back(key);
  dist.push_back(bound);
  parent.push_back(-1);
  first_child.push_back(-1);
  next_sibling.push_back(-1);
  prev_sibling.push_back(-1);
  state.push_back(kUnsettled);
  if (2 * keys.size() > table.size()) {
    index();
  } else {
    const std::size_t mask = table.size() - 1;
    std::size_t h = slotOf(key, mask);
    while (table[h] >= 0) h = (h + 1) & mask;
    table[h] = i;
  }
  return i;
}

void TopoGraph::KeptSearch::setParent(int i, int p) {
  const auto ii = static_cast<std::size_t>(i);
  if (const int old = parent[ii]; old >= 0) {
    const int prev = prev_sibling[ii], next = next_sibling[ii];
    (prev >= 0 ? next_sibling[static_cast<std::size_t>(prev)] : first_child[static_cast<std::size_t>(old)]) = next;
    if (next >= 0) prev_sibling[static_cast<std::size_t>(next)] = prev;
  }
  parent[ii] = p;
  prev_sibling[ii] = -1;
  next_sibling[ii] = -1;
  if (p < 0) return;
  const auto pp = static_cast<std::size_t>(p);
  next_sibling[ii] = first_child[pp];
  if (first_child[pp] >= 0) prev_sibling[static_cast<std::size_t>(first_child[pp])] = i;
  first_child[pp] = i;
}

void TopoGraph::repair(KeptSearch& k, std::vector<std::tuple<double, std::uint32_t, int>>& seeds) const {
  // Values do not depend on the order vertices are settled in (Dijkstra's sums are the least
  // route sums), only the parents of ties do.
  using Item = std::tuple<double, std::uint32_t, int>;
  std::make_heap(seeds.begin(), seeds.end(), std::greater<>());
  while (!seeds.empty()) {
    std::pop_heap(seeds.begin(), seeds.end(), std::greater<>());
    const auto [d, key, from] = seeds.back();
    seeds.pop_back();
    int i = k.find(key);
    if (d >= k.lowerBound(i)) continue;
    if (i < 0) i = k.add(key);
    const auto ii = static_cast<std::size_t>(i);
    k.dist[ii] = d;
    k.setParent(i, from);
    k.state[ii] = KeptSearch::kExact;
    for (const Nbr& w : slots_[key].nbrs) {
      const double nd = d + w.length_m;
      if (nd < k.lowerBound(k.find(w.key))) {
        seeds.push_back(Item{nd, w.key, i});
        std::push_heap(seeds.begin(), seeds.end(), std::greater<>());
      }
    }
  }
}

void TopoGraph::applyChangeLog() const {
  // A kept search's distances are Dijkstra's: each settled vertex's is its tree parent's plus the
  // edge between them, no edge offers a settled vertex less, and every unsettled vertex is at
  // least `bound` away. After a change:
  // 1. A removed vertex is unsettled, and so is every vertex whose tree route lost or changed an
  //    edge (the subtrees below such edges): their distances are no longer known.
  // 2. Every other settled vertex keeps an intact route, so its distance is at most the kept
  //    one, and lowerBound() is still a lower bound for every vertex unless a route uses a new or
  //    changed edge x-y with fl(lowerBound(x) + length) < lowerBound(y), or enters an unsettled
  //    vertex of step 1 from a settled one (removing edges only lengthens routes, and
  //    floating-point sums are monotone, so this holds for the rounded sums Dijkstra adds up).
  // 3. repair() from those edges settles every vertex some route brings below its bound.
  // The search then holds Dijkstra's distances of the changed graph again.
  if (edge_log_.empty() && removed_log_.empty()) return;
  std::vector<std::tuple<double, std::uint32_t, int>> seeds;
  std::vector<int> roots, queue;
  std::erase_if(kept_, [&](KeptSearch& k) {
    roots.clear();
    for (const std::uint32_t r : removed_log_) {
      if (r == k.source) return true;
      const int i = k.find(r);
      if (k.exact(i)) roots.push_back(i);
    }
    for (const EdgeChange& c : edge_log_) {
      if (c.before == c.after) continue;  // (false when either is NaN)
      for (const auto& [x, y] : {std::pair{c.a, c.b}, std::pair{c.b, c.a}}) {
        const int iy = k.find(y);
        if (k.exact(iy) && k.parent[static_cast<std::size_t>(iy)] >= 0 && k.parent[static_cast<std::size_t>(iy)] == k.find(x)) {
          roots.push_back(iy);
        }
      }
    }
    seeds.clear();
    if (!roots.empty()) {
      // The subtrees below the roots, breadth first.
      queue.clear();
      for (const int r : roots) {
        if (!k.exact(r)) continue;
        k.state[static_cast<std::size_t>(r)] = KeptSearch::kUnsettled;
        queue.push_back(r);
      }
      for (std::size_t q = 0; q < queue.size(); ++q) {
        for (int c = k.first_child[static_cast<std::size_t>(queue[q])]; c >= 0; c = k.next_sibling[static_cast<std::size_t>(c)]) {
          if (!k.exact(c)) continue;
          k.state[static_cast<std::size_t>(c)] = KeptSearch::kUnsettled;
          queue.push_back(c);
        }
      }
      // Routes into them from the settled vertices left.
      for (const int v : queue) {
        const std::uint32_t key = k.keys[static_cast<std::size_t>(v)];
        if (!isVertex(key)) continue;
        for (const Nbr& w : slots_[key].nbrs) {
          const int iw = k.find(w.key);
          if (k.exact(iw)) seeds.emplace_back(k.dist[static_cast<std::size_t>(iw)] + w.length_m, key, iw);
        }
      }
    }
    for (const EdgeChange& c : edge_log_) {
      if (std::isnan(c.after)) continue;
      for (const auto& [x, y] : {std::pair{c.a, c.b}, std::pair{c.b, c.a}}) {
        const int ix = k.find(x);
        if (!k.exact(ix)) continue;
        const double d = k.dist[static_cast<std::size_t>(ix)] + c.after;
        if (d < k.lowerBound(k.find(y))) seeds.emplace_back(d, y, ix);
      }
    }
    repair(k, seeds);
    return false;
  });
  edge_log_.clear();
  removed_log_.clear();
}

void TopoGraph::keepSearch(KeptSearch& k, std::uint32_t source, std::uint64_t call, bool exhausted,
                           const GraphArrays& arr) const {
  const std::vector<int>& settled = search_settled_;
  k.source = source;
  k.used = call;
  k.bound = exhausted ? std::numeric_limits<double>::infinity() : search_dist_[static_cast<std::size_t>(settled.back())];
  k.keys.clear();
  k.dist.clear();
  k.parent.assign(settled.size(), -1);
  k.first_child.assign(settled.size(), -1);
  k.next_sibling.assign(settled.size(), -1);
  k.prev_sibling.assign(settled.size(), -1);
  k.state.assign(settled.size(), KeptSearch::kExact);
  // search_order_[dense number] = index, set for a vertex before its children read it.
  for (std::size_t i = 0; i < settled.size(); ++i) {
    const auto vi = static_cast<std::size_t>(settled[i]);
    const int p = search_parent_[vi];
    k.keys.push_back(arr.keys[vi]);
    k.dist.push_back(search_dist_[vi]);
    k.setParent(static_cast<int>(i), p < 0 ? -1 : search_order_[static_cast<std::size_t>(p)]);
    search_order_[vi] = static_cast<int>(i);
  }
  k.index();
}

std::vector<std::vector<double>> TopoGraph::distancesFrom(const std::vector<Point2>& sources,
                                                          const std::vector<std::vector<VertexRef>>& targets,
                                                          ConnectivityOracle& oracle) const {
  if (sources.size() != targets.size()) {
    throw InvalidParamsError("TopoGraph::distancesFrom(): " + std::to_string(sources.size()) + " sources but " +
                             std::to_string(targets.size()) + " target lists; expected one list per source");
  }
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> out(sources.size());
  for (std::size_t s = 0; s < sources.size(); ++s) out[s].assign(targets[s].size(), kInf);
  if (sources.empty()) return out;
  applyChangeLog();
  const std::uint64_t call = ++search_calls_;
  // Dijkstra's settled distances are min over neighbours of fl(d(u) + length), whatever the
  // order the neighbours are relaxed in, so they equal shortestPaths()'s.
  const std::shared_ptr<const GraphArrays> arr = arrays();
  const std::vector<int>& start = arr->start;
  const std::vector<int>& to = arr->to;
  const std::vector<double>& len = arr->len;
  const std::size_t n = arr->keys.size();
  std::vector<double>& dist = search_dist_;
  std::vector<std::uint8_t>& done = search_done_;
  std::vector<int>& wanted = search_wanted_;  // per vertex: how many of the current source's targets it is
  std::vector<int>& touched = search_touched_;
  std::vector<int>& parent = search_parent_;
  std::vector<int>& settled = search_settled_;
  dist.assign(n, kInf);
  done.assign(n, 0);
  wanted.assign(n, 0);
  parent.assign(n, -1);
  search_order_.resize(n);
  touched.clear();
  heap_.clear();
  heap_pos_.assign(n, -1);
  OpenSet open(heap_, heap_pos_, dist.data());
  for (std::size_t s = 0; s < sources.size(); ++s) {
    ShortestPathTree tree;
    if (!attachSource(sources[s], oracle, tree)) continue;
    const std::uint32_t src_key = keyOf(tree.attach);
    // A kept search answers when it settled every target that is a vertex (or, complete, knows
    // the others are unreachable).
    auto kept = std::find_if(kept_.begin(), kept_.end(), [&](const KeptSearch& k) { return k.source == src_key; });
    if (kept != kept_.end()) {
      bool answers = true;
      for (std::size_t t = 0; t < targets[s].size() && answers; ++t) {
        const std::uint32_t tk = keyOf(targets[s][t]);
        if (arr->denseOf(tk) < 0) continue;
        const int i = kept->find(tk);
        if (kept->exact(i)) {
          out[s][t] = tree.attach_length_m + kept->dist[static_cast<std::size_t>(i)];
        } else if (kept->lowerBound(i) != kInf) {
          answers = false;  // (a complete search knows that what it did not settle is unreachable)
        }
      }
      if (answers) {
        kept->used = call;
        ++search_counts_.reused;
        continue;
      }
      std::fill(out[s].begin(), out[s].end(), kInf);
    }
    ++search_counts_.searched;
    int left = 0;
    for (const VertexRef& t : targets[s]) {
      const int ti = arr->denseOf(keyOf(t));
      if (ti >= 0 && wanted[static_cast<std::size_t>(ti)]++ == 0) ++left;
    }
    const int src = arr->denseOf(src_key);
    dist[static_cast<std::size_t>(src)] = 0.0;
    touched.push_back(src);
    open.pushOrDecrease(src);
    settled.clear();
    while (!open.empty() && left > 0) {
      const int v = open.pop();
      const auto vi = static_cast<std::size_t>(v);
      done[vi] = 1;
      settled.push_back(v);
      if (wanted[vi] > 0) --left;
      const double d = dist[vi];
      for (int e = start[vi]; e < start[vi + 1]; ++e) {
        const auto w = static_cast<std::size_t>(to[static_cast<std::size_t>(e)]);
        const double nd = d + len[static_cast<std::size_t>(e)];
        if (nd < dist[w]) {
          if (dist[w] == kInf) touched.push_back(static_cast<int>(w));
          dist[w] = nd;
          parent[w] = v;
          open.pushOrDecrease(static_cast<int>(w));
        }
      }
    }
    for (std::size_t t = 0; t < targets[s].size(); ++t) {
      const int tk = arr->denseOf(keyOf(targets[s][t]));
      if (tk < 0) continue;
      const auto ti = static_cast<std::size_t>(tk);
      if (done[ti]) out[s][t] = tree.attach_length_m + dist[ti];
    }
    // Keep the search for the next calls.
    if (settled.empty()) {
      if (kept != kept_.end()) kept_.erase(kept);
    } else {
      if (kept == kept_.end()) kept = kept_.insert(kept_.end(), KeptSearch{});
      keepSearch(*kept, src_key, call, open.empty(), *arr);
    }
    for (const VertexRef& t : targets[s]) {
      const int ti = arr->denseOf(keyOf(t));
      if (ti >= 0) wanted[static_cast<std::size_t>(ti)] = 0;
    }
    for (const int v : touched) {
      dist[static_cast<std::size_t>(v)] = kInf;
      done[static_cast<std::size_t>(v)] = 0;
      parent[static_cast<std::size_t>(v)] = -1;
    }
    touched.clear();
    open.clear();
  }
  // Searches no source asked for in the last few calls are dropped.
  constexpr std::uint64_t kKeepCalls = 3;
  std::erase_if(kept_, [&](const KeptSearch& k) { return k.used + kKeepCalls <= call; });
  return out;
}

bool TopoGraph::routeKeys(const ShortestPathTree& tree, VertexRef to, std::vector<std::uint32_t>& seq) const {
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
  out.length_m = polylineLength(out.polyline);
  for (const std::uint32_t k : route_scratch_) out.vertices.push_back(refOf(k));
  return out;
}

GraphPath TopoGraph::shortestPath(Point2 from, VertexRef to, ConnectivityOracle& oracle) const {
  return pathTo(shortestPaths(from, oracle), to);
}

}  // namespace gvdtg::topology
