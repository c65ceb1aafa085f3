// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/topology/topo_graph.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>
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

// Union-find over dense indices.
struct Dsu {
  std::vector<std::size_t> parent;
  std::vector<std::size_t> size;
  explicit Dsu(std::size_t n) : parent(n), size(n, 1) { std::iota(parent.begin(), parent.end(), 0); }
  std::size_t find(std::size_t x) {
    while (parent[x] != x) {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  }
  void unite(std::size_t a, std::size_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (size[a] < size[b]) std::swap(a, b);
    parent[b] = a;
    size[a] += size[b];
  }
};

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
  if (!(disk_touch_tolerance_m >= 0.0) || !std::isfinite(disk_touch_tolerance_m)) {
    throw InvalidParamsError("TopoGraphParams: disk_touch_tolerance_m = " + std::to_string(disk_touch_tolerance_m) +
                             "; expected a finite value >= 0");
  }
}

double ShortestPathTree::distanceTo(VertexRef v) const {
  const int i = graph ? graph->denseOf(TopoGraph::keyOf(v)) : -1;
  return i < 0 ? std::numeric_limits<double>::infinity() : attach_length_m + dist[static_cast<std::size_t>(i)];
}

TopoGraph::TopoGraph(TopoGraphParams params) : params_(params) { params_.validate(); }

Point2 TopoGraph::position(VertexRef v) const {
  auto it = position_.find(keyOf(v));
  if (it == position_.end()) {
    throw InvalidParamsError("TopoGraph::position(): no vertex " + std::string(v.type == VertexType::Topo ? "topo " : "gvd ") +
                             std::to_string(v.id));
  }
  return it->second;
}

void TopoGraph::addVertex(std::uint32_t k, Point2 p, CellIndex c) {
  if (adjacency_.count(k)) return;
  adjacency_.emplace(k, std::unordered_set<std::uint32_t>{});
  position_[k] = p;
  cell_[k] = c;
  vertex_index_.insert(static_cast<int>(k), p);
}

void TopoGraph::removeVertex(std::uint32_t k) {
  auto it = adjacency_.find(k);
  if (it == adjacency_.end()) return;
  const std::vector<std::uint32_t> nbrs(it->second.begin(), it->second.end());
  for (const std::uint32_t n : nbrs) removeEdge(k, n);
  adjacency_.erase(k);
  position_.erase(k);
  cell_.erase(k);
  vertex_index_.erase(static_cast<int>(k));
}

void TopoGraph::addEdge(std::uint32_t a, std::uint32_t b, EdgeKind kind, std::vector<Point2> path) {
  if (a > b) {
    std::swap(a, b);
    std::reverse(path.begin(), path.end());
  }
  const double len = polylineLength(path);
  edges_[pairKey(a, b)] = EdgeData{kind, len, std::move(path)};
  adjacency_.at(a).insert(b);
  adjacency_.at(b).insert(a);
}

void TopoGraph::removeEdge(std::uint32_t a, std::uint32_t b) {
  if (edges_.erase(pairKey(a, b)) == 0) return;
  adjacency_.at(a).erase(b);
  adjacency_.at(b).erase(a);
}

std::vector<Point2> TopoGraph::straightPath(std::uint32_t a, std::uint32_t b, const ConnectivityOracle& oracle) const {
  // Through the two cell centres: the oracle vouches for the segment between cell centres, and a
  // point's offset to its own cell centre stays inside that (unblocked) cell.
  std::vector<Point2> p;
  pushDistinct(p, position_.at(a));
  pushDistinct(p, oracle.grid().cellToWorld(cell_.at(a)));
  pushDistinct(p, oracle.grid().cellToWorld(cell_.at(b)));
  pushDistinct(p, position_.at(b));
  return p;
}

void TopoGraph::linkGvd(int id, const MeanShift& clusters, ConnectivityOracle& oracle) {
  const GvdNode* n = clusters.node(id);
  if (n == nullptr) return;
  const std::uint32_t k = keyOf({VertexType::Gvd, id});
  if (!oracle.passable(n->cell)) {
    // Stranded: keep the vertex isolated.
    stranded_.insert(id);
    const std::vector<std::uint32_t> nbrs(adjacency_.at(k).begin(), adjacency_.at(k).end());
    for (const std::uint32_t o : nbrs) removeEdge(k, o);
    return;
  }
  stranded_.erase(id);
  std::vector<Neighbour> nb;
  // kTouchEps absorbs rounding for disks that touch exactly.
  constexpr double kTouchEps = 1e-9;
  clusters.index().radiusSearch(n->position, n->radius_m + max_radius_m_ + params_.disk_touch_tolerance_m + kTouchEps, nb);
  for (const Neighbour& q : nb) {
    if (q.id == id) continue;
    const GvdNode* m = clusters.node(q.id);
    if (m == nullptr || stranded_.count(q.id)) continue;
    const double reach = n->radius_m + m->radius_m + params_.disk_touch_tolerance_m + kTouchEps;
    if (q.distance_sq > reach * reach) continue;
    const std::uint32_t o = keyOf({VertexType::Gvd, q.id});
    if (!adjacency_.count(o)) continue;
    if (oracle.connected(n->cell, m->cell)) {
      auto it = edges_.find(pairKey(k, o));
      if (it == edges_.end() || it->second.kind != EdgeKind::Gvd) addEdge(k, o, EdgeKind::Gvd, straightPath(k, o, oracle));
    } else {
      removeEdge(k, o);
    }
  }
}

void TopoGraph::syncCentres(const MeanShift& clusters, ConnectivityOracle& oracle) {
  std::unordered_set<std::uint32_t> live;
  for (const TopoNode& t : clusters.topoNodes(false)) {
    const std::uint32_t k = keyOf({VertexType::Topo, t.id});
    live.insert(k);
    auto it = position_.find(k);
    if (it != position_.end() && !(it->second == t.position)) removeVertex(k);
    addVertex(k, t.position, t.cell);
  }
  std::vector<std::uint32_t> dead;
  for (const auto& [k, adj] : adjacency_) {
    if (refOf(k).type == VertexType::Topo && !live.count(k)) dead.push_back(k);
  }
  for (const std::uint32_t k : dead) removeVertex(k);
  // Follow the labels: one "center" edge per labelled GVD node.
  std::vector<int> gone;
  for (const auto& [gid, cid] : centre_of_) {
    const int now = clusters.labelOf(gid);
    if (now != cid || !adjacency_.count(keyOf({VertexType::Topo, cid}))) gone.push_back(gid);
  }
  for (const int gid : gone) {
    const std::uint32_t g = keyOf({VertexType::Gvd, gid});
    const std::uint32_t c = keyOf({VertexType::Topo, centre_of_.at(gid)});
    if (adjacency_.count(g) && adjacency_.count(c)) removeEdge(g, c);
    centre_of_.erase(gid);
  }
  for (const auto& [gid, cid] : clusters.labels()) {
    if (centre_of_.count(gid)) continue;
    const std::uint32_t g = keyOf({VertexType::Gvd, gid});
    const std::uint32_t c = keyOf({VertexType::Topo, cid});
    if (!adjacency_.count(g) || !adjacency_.count(c) || stranded_.count(gid)) continue;
    if (!oracle.connected(cell_.at(g), cell_.at(c))) continue;  // plain mean shift may label across walls
    addEdge(g, c, EdgeKind::Center, straightPath(g, c, oracle));
    centre_of_[gid] = cid;
  }
}

void TopoGraph::joinComponents(const MeanShift& clusters, ConnectivityOracle& oracle) {
  std::vector<std::uint32_t> keys;
  keys.reserve(adjacency_.size());
  for (const auto& [k, adj] : adjacency_) keys.push_back(k);
  std::sort(keys.begin(), keys.end());
  // Dense numbers by vertex key (keys ascending), in an array: looked up once per edge per cycle.
  std::vector<std::size_t> dense(keys.empty() ? 0 : static_cast<std::size_t>(keys.back()) + 1, 0);
  for (std::size_t i = 0; i < keys.size(); ++i) dense[keys[i]] = i;
  Dsu dsu(keys.size());
  for (const auto& [pk, e] : edges_) dsu.unite(dense[static_cast<std::uint32_t>(pk >> 32)], dense[static_cast<std::uint32_t>(pk)]);
  auto joinable = [&](std::uint32_t k) {
    const VertexRef r = refOf(k);
    return r.type == VertexType::Topo || !stranded_.count(r.id);
  };
  std::unordered_set<std::size_t> separated;
  const Passable passable = oracle.passablePredicate();
  FreeSpaceProbe space(oracle.grid(), oracle.blockedMask());
  std::vector<Neighbour> nb;
  while (true) {
    // Current components of joinable vertices.
    std::unordered_map<std::size_t, std::vector<std::uint32_t>> comps;
    for (const std::uint32_t k : keys) {
      if (joinable(k)) comps[dsu.find(dense[k])].push_back(k);
    }
    stats_.components = comps.size();
    std::size_t best_root = 0;
    std::size_t best_size = std::numeric_limits<std::size_t>::max();
    for (const auto& [root, members] : comps) {
      if (separated.count(root)) continue;
      if (members.size() < best_size || (members.size() == best_size && members.front() < comps.at(best_root).front())) {
        best_root = root;
        best_size = members.size();
      }
    }
    if (comps.size() <= 1 || best_size == std::numeric_limits<std::size_t>::max()) break;
    const std::vector<std::uint32_t>& x = comps.at(best_root);
    // 1) The shortest straight collision-free link from a GVD node of X to one of another component.
    struct Cand {
      double d;
      std::uint32_t u;
      std::uint32_t v;
    };
    std::vector<Cand> cands;
    for (const std::uint32_t u : x) {
      if (refOf(u).type != VertexType::Gvd) continue;
      clusters.index().radiusSearch(position_.at(u), params_.join_search_radius_m, nb);
      for (const Neighbour& q : nb) {
        const std::uint32_t v = keyOf({VertexType::Gvd, q.id});
        if (!adjacency_.count(v) || !joinable(v) || dsu.find(dense[v]) == best_root) continue;
        cands.push_back({std::sqrt(q.distance_sq), u, v});
      }
    }
    std::sort(cands.begin(), cands.end(), [](const Cand& a, const Cand& b) {
      return a.d < b.d || (a.d == b.d && (a.u < b.u || (a.u == b.u && a.v < b.v)));
    });
    bool joined = false;
    for (const Cand& c : cands) {
      if (oracle.connected(cell_.at(c.u), cell_.at(c.v))) {
        addEdge(c.u, c.v, EdgeKind::Gvd, straightPath(c.u, c.v, oracle));
        dsu.unite(dense[c.u], dense[c.v]);
        ++stats_.joins_gvd;
        joined = true;
        break;
      }
    }
    if (joined) continue;
    // 2) Bidirectional A* on the inflated grid between X and each other component's closest node,
    //    nearest component first; components the free space separates from X all fail.
    if (params_.astar_fallback) {
      std::unordered_map<std::size_t, Cand> closest;  // other root -> closest pair
      for (const std::uint32_t u : x) {
        if (refOf(u).type != VertexType::Gvd) continue;
        for (const auto& [root, members] : comps) {
          if (root == best_root) continue;
          for (const std::uint32_t v : members) {
            if (refOf(v).type != VertexType::Gvd) continue;
            const double d = distance(position_.at(u), position_.at(v));
            auto it = closest.find(root);
            if (it == closest.end() || d < it->second.d) closest[root] = {d, u, v};
          }
        }
      }
      std::vector<Cand> order;
      for (const auto& [root, c] : closest) order.push_back(c);
      std::sort(order.begin(), order.end(), [](const Cand& a, const Cand& b) {
        return a.d < b.d || (a.d == b.d && (a.u < b.u || (a.u == b.u && a.v < b.v)));
      });
      // Free-space components of the robot's passable mask (FreeSpaceProbe): A* between cells of
      // different components cannot succeed, so it is not run (on a large map each failing
      // search would flood a whole component).
      for (const Cand& c : order) {
        if (failed_astar_.count(pairKey(c.u, c.v))) continue;
        if (!space.sameComponent(cell_.at(c.u), cell_.at(c.v))) {
          ++stats_.astar_failures;
          failed_astar_.insert(pairKey(c.u, c.v));
          continue;
        }
        const GridPath gp = bidirectionalAStar(oracle.grid(), cell_.at(c.u), cell_.at(c.v), passable);
        if (!gp.found()) {
          ++stats_.astar_failures;
          failed_astar_.insert(pairKey(c.u, c.v));
          continue;
        }
        std::vector<Point2> path;
        pushDistinct(path, position_.at(c.u));
        for (const Point2& p : toWorld(oracle.grid(), shortcutPath(gp.cells, passable))) pushDistinct(path, p);
        pushDistinct(path, position_.at(c.v));
        addEdge(c.u, c.v, EdgeKind::AStar, std::move(path));
        dsu.unite(dense[c.u], dense[c.v]);
        ++stats_.joins_astar;
        joined = true;
        break;
      }
    }
    if (!joined) separated.insert(best_root);
  }
}

const GraphStats& TopoGraph::rebuild(const MeanShift& clusters, ConnectivityOracle& oracle) {
  position_.clear();
  cell_.clear();
  adjacency_.clear();
  edges_.clear();
  centre_of_.clear();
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
  if (mask_delta.full_reset && !adjacency_.empty()) return rebuild(clusters, oracle);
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
    std::unordered_set<std::size_t> changed(mask_delta.changed.begin(), mask_delta.changed.end());
    const CellRect box = mask_delta.bbox;
    auto segmentHits = [&](CellIndex a, CellIndex b) {
      const CellRect sb{std::min(a.x, b.x), std::min(a.y, b.y), std::max(a.x, b.x) + 1, std::max(a.y, b.y) + 1};
      if (sb.intersected(box).empty()) return false;
      return !forEachSupercoverCell(a, b, [&](int x, int y) { return !(g.inBounds(x, y) && changed.count(g.index(x, y))); });
    };
    std::vector<std::uint64_t> drop;
    for (const auto& [pk, e] : edges_) {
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
        centre_of_.erase(ra.type == VertexType::Gvd ? ra.id : refOf(b).id);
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
    clusters.index().radiusSearch(mid, half_diag + 2.0 * max_radius_m_ + params_.disk_touch_tolerance_m, nb);
    for (const Neighbour& q : nb) relink.insert(q.id);
  }
  std::vector<int> order(relink.begin(), relink.end());
  std::sort(order.begin(), order.end());
  for (const int id : order) linkGvd(id, clusters, oracle);
  syncCentres(clusters, oracle);
  joinComponents(clusters, oracle);
  stats_.vertices = adjacency_.size();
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
  std::vector<std::uint32_t> keys;
  for (const auto& [k, adj] : adjacency_) keys.push_back(k);
  std::sort(keys.begin(), keys.end());
  for (const std::uint32_t s : keys) {
    if (label.count(s)) continue;
    std::vector<std::uint32_t> stack{s};
    label[s] = s;
    while (!stack.empty()) {
      const std::uint32_t v = stack.back();
      stack.pop_back();
      for (const std::uint32_t w : adjacency_.at(v)) {
        if (label.emplace(w, s).second) stack.push_back(w);
      }
    }
  }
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
      if (oracle.connected(fc, cell_.at(key))) {
        tree.attached = true;
        tree.attach = refOf(key);
        pushDistinct(tree.attach_path, from);
        pushDistinct(tree.attach_path, oracle.grid().cellToWorld(fc));
        pushDistinct(tree.attach_path, oracle.grid().cellToWorld(cell_.at(key)));
        pushDistinct(tree.attach_path, position_.at(key));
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
  g->keys.reserve(adjacency_.size());
  std::uint32_t max_key = 0;
  for (const auto& [k, adj] : adjacency_) {
    g->keys.push_back(k);
    max_key = std::max(max_key, k);
  }
  g->dense_of_key.assign(g->keys.empty() ? 0 : static_cast<std::size_t>(max_key) + 1, -1);
  for (std::size_t i = 0; i < g->keys.size(); ++i) g->dense_of_key[g->keys[i]] = static_cast<int>(i);
  g->start.reserve(g->keys.size() + 1);
  g->start.push_back(0);
  g->to.reserve(2 * edges_.size());
  g->len.reserve(2 * edges_.size());
  for (const std::uint32_t k : g->keys) {
    for (const std::uint32_t w : adjacency_.at(k)) {
      g->to.push_back(g->dense_of_key[w]);
      g->len.push_back(edges_.at(pairKey(k, w)).length_m);
    }
    g->start.push_back(static_cast<int>(g->to.size()));
  }
  arrays_ = std::move(g);
  arrays_version_ = version_;
  return arrays_;
}

ShortestPathTree TopoGraph::shortestPaths(Point2 from, ConnectivityOracle& oracle) const {
  ShortestPathTree tree;
  if (!attachSource(from, oracle, tree)) return tree;
  tree.graph = arrays();
  const GraphArrays& g = *tree.graph;
  const std::size_t n = g.keys.size();
  tree.dist.assign(n, std::numeric_limits<double>::infinity());
  tree.parent.assign(n, -1);
  std::vector<std::uint8_t> done(n, 0);
  // Ordered by (distance, vertex key), and relaxing in adjacency-set order with a strict
  // improvement, as the hash-map version this replaced: ties resolve the same way.
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const std::uint32_t s = keyOf(tree.attach);
  tree.dist[static_cast<std::size_t>(g.denseOf(s))] = 0.0;
  tree.reached = 1;
  open.push({0.0, s});
  while (!open.empty()) {
    const auto [d, v] = open.top();
    open.pop();
    const auto vi = static_cast<std::size_t>(g.dense_of_key[v]);
    if (done[vi]) continue;
    done[vi] = 1;
    for (int e = g.start[vi]; e < g.start[vi + 1]; ++e) {
      const auto wi = static_cast<std::size_t>(g.to[static_cast<std::size_t>(e)]);
      const double nd = d + g.len[static_cast<std::size_t>(e)];
      if (nd < tree.dist[wi]) {
        if (tree.dist[wi] == std::numeric_limits<double>::infinity()) ++tree.reached;
        tree.dist[wi] = nd;
        tree.parent[wi] = static_cast<int>(vi);
        open.push({nd, g.keys[wi]});
      }
    }
  }
  return tree;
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
  // Dijkstra's settled distances are min over neighbours of fl(d(u) + length), whatever the
  // order the neighbours are relaxed in, so they equal shortestPaths()'s.
  const std::shared_ptr<const GraphArrays> arr = arrays();
  const std::vector<int>& start = arr->start;
  const std::vector<int>& to = arr->to;
  const std::vector<double>& len = arr->len;
  const std::size_t n = arr->keys.size();
  std::vector<double> dist(n, kInf);
  std::vector<std::uint8_t> done(n, 0);
  std::vector<int> touched;
  std::vector<int> wanted(n, 0);  // per vertex: how many of the current source's targets it is
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  for (std::size_t s = 0; s < sources.size(); ++s) {
    ShortestPathTree tree;
    if (!attachSource(sources[s], oracle, tree)) continue;
    int left = 0;
    for (const VertexRef& t : targets[s]) {
      const int ti = arr->denseOf(keyOf(t));
      if (ti >= 0 && wanted[static_cast<std::size_t>(ti)]++ == 0) ++left;
    }
    const int src = arr->denseOf(keyOf(tree.attach));
    dist[static_cast<std::size_t>(src)] = 0.0;
    touched.push_back(src);
    open.push({0.0, src});
    while (!open.empty() && left > 0) {
      const auto [d, v] = open.top();
      open.pop();
      const auto vi = static_cast<std::size_t>(v);
      if (done[vi]) continue;
      done[vi] = 1;
      if (wanted[vi] > 0) --left;
      for (int e = start[vi]; e < start[vi + 1]; ++e) {
        const auto w = static_cast<std::size_t>(to[static_cast<std::size_t>(e)]);
        const double nd = d + len[static_cast<std::size_t>(e)];
        if (nd < dist[w]) {
          if (dist[w] == kInf) touched.push_back(static_cast<int>(w));
          dist[w] = nd;
          open.push({nd, static_cast<int>(w)});
        }
      }
    }
    for (std::size_t t = 0; t < targets[s].size(); ++t) {
      const int tk = arr->denseOf(keyOf(targets[s][t]));
      if (tk < 0) continue;
      const auto ti = static_cast<std::size_t>(tk);
      if (done[ti]) out[s][t] = tree.attach_length_m + dist[ti];
    }
    for (const VertexRef& t : targets[s]) {
      const int ti = arr->denseOf(keyOf(t));
      if (ti >= 0) wanted[static_cast<std::size_t>(ti)] = 0;
    }
    for (const int v : touched) {
      dist[static_cast<std::size_t>(v)] = kInf;
      done[static_cast<std::size_t>(v)] = 0;
    }
    touched.clear();
    open = {};
  }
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
