// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/topology/topo_graph.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <queue>
#include <random>
#include <set>
#include <thread>
#include <unordered_map>

#include "gvdtg/common/error.hpp"
#include "gvdtg/topology/distance_cache.hpp"
#include "topology/topology_test_util.hpp"

namespace gvdtg::topology {
namespace {

using testing::nodeAt;

constexpr double kRobot = 0.105;

OccupancyGrid room(int w, int h) {
  OccupancyGrid g(w, h, 0.05, {}, CellState::Free);
  for (int x = 0; x < w; ++x) g(x, 0) = g(x, h - 1) = CellState::Occupied;
  for (int y = 0; y < h; ++y) g(0, y) = g(w - 1, y) = CellState::Occupied;
  return g;
}

// r_m = r: the scenes span more than r, so the cap binds on the 0.99-quantile of their distances.
MeanShiftParams smallBandwidth(double r) {
  MeanShiftParams p;
  p.quantile = 0.99;
  p.bandwidth_max_m = r;
  return p;
}

// arrays() describes the graph as it is now: one dense number per vertex, and per vertex exactly
// its edges with their lengths.
void expectArraysMatchGraph(const TopoGraph& graph) {
  const std::shared_ptr<const GraphArrays> a = graph.arrays();
  std::map<std::pair<std::uint32_t, std::uint32_t>, double> want, got;
  std::set<std::uint32_t> vertices;
  for (const Edge& e : graph.edges()) {
    const auto ka = TopoGraph::keyOf(e.a), kb = TopoGraph::keyOf(e.b);
    want[{ka, kb}] = want[{kb, ka}] = e.length_m;
  }
  ASSERT_EQ(a->start.size(), a->keys.size() + 1);
  for (std::size_t v = 0; v < a->keys.size(); ++v) {
    EXPECT_TRUE(graph.hasVertex(TopoGraph::refOf(a->keys[v])));
    EXPECT_EQ(a->denseOf(a->keys[v]), static_cast<int>(v));
    vertices.insert(a->keys[v]);
    for (int e = a->start[v]; e < a->start[v + 1]; ++e) {
      got[{a->keys[v], a->keys[static_cast<std::size_t>(a->to[static_cast<std::size_t>(e)])]}] =
          a->len[static_cast<std::size_t>(e)];
    }
  }
  EXPECT_EQ(vertices.size(), a->keys.size());
  EXPECT_EQ(got, want);
  EXPECT_EQ(graph.arrays(), a);  // kept while the graph does not change
}

void expectEdgesSafe(const TopoGraph& graph, const OccupancyGrid& g) {
  for (const Edge& e : graph.edges()) {
    ASSERT_GE(e.path.size(), 1u);
    EXPECT_EQ(e.path.front(), graph.position(e.a));
    EXPECT_EQ(e.path.back(), graph.position(e.b));
    EXPECT_TRUE(testing::diskPathCollisionFree(g, e.path, kRobot))
        << toString(e.kind) << " edge " << e.a.id << "-" << e.b.id << " collides";
  }
}

// Graph components over non-stranded GVD nodes must be exactly the robot free-space components.
void expectConnectivityMatchesFreeSpace(const TopoGraph& graph, const MeanShift& ms, const ConnectivityOracle& o) {
  const std::vector<int> free_comp = testing::maskComponents(o.grid(), o.blockedMask());
  const auto comp = graph.components();
  std::map<std::uint32_t, int> graph_to_free;
  std::map<int, std::uint32_t> free_to_graph;
  for (const auto& [id, n] : ms.nodes()) {
    if (!o.passable(n.cell)) continue;
    const std::uint32_t gc = comp.at(TopoGraph::keyOf({VertexType::Gvd, id}));
    const int fc = free_comp[o.grid().index(n.cell)];
    auto [it, fresh] = graph_to_free.emplace(gc, fc);
    EXPECT_EQ(it->second, fc) << "graph component " << gc << " spans two free-space components";
    auto [it2, fresh2] = free_to_graph.emplace(fc, gc);
    EXPECT_EQ(it2->second, gc) << "free-space component " << fc << " split into two graph components";
  }
}

TEST(TopoGraphTest, CorridorNodesWithOverlappingDisksFormOneComponent) {
  const OccupancyGrid g = room(100, 20);
  ConnectivityOracle o;
  o.reset(g);
  std::vector<GvdNode> nodes;
  for (int x = 6; x < 95; x += 4) nodes.push_back(nodeAt(g, static_cast<int>(nodes.size()), x, 10, 0.4));
  MeanShift ms;
  ms.compute(nodes, o);
  TopoGraph graph;
  const GraphStats& s = graph.rebuild(ms, o);
  EXPECT_EQ(s.components, 1u);
  EXPECT_EQ(s.joins_gvd + s.joins_astar, 0u);
  std::size_t centre_edges = 0;
  std::size_t gvd_edges = 0;
  for (const Edge& e : graph.edges()) {
    if (e.kind == EdgeKind::Center) {
      ++centre_edges;
      EXPECT_NE(e.a.type, e.b.type);
    }
    if (e.kind == EdgeKind::Gvd) {
      ++gvd_edges;
      EXPECT_LE(distance(graph.position(e.a), graph.position(e.b)), 0.8 + 1e-9);
    }
  }
  EXPECT_EQ(centre_edges, nodes.size());
  // Disks of 0.4 m spaced 0.2 m: each node touches the ones up to 0.8 m away (4 on each side).
  std::size_t expect = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    for (std::size_t j = i + 1; j < nodes.size(); ++j)
      expect += distance(nodes[i].position, nodes[j].position) <= 0.8 + 1e-9;
  }
  EXPECT_EQ(gvd_edges, expect);
  expectEdgesSafe(graph, g);
}

TEST(TopoGraphTest, GapInOpenSpaceIsJoinedByStraightGvdLink) {
  const OccupancyGrid g = room(100, 30);
  ConnectivityOracle o;
  o.reset(g);
  std::vector<GvdNode> nodes;
  for (int x = 10; x <= 20; x += 2) nodes.push_back(nodeAt(g, static_cast<int>(nodes.size()), x, 15, 0.06));
  for (int x = 60; x <= 70; x += 2) nodes.push_back(nodeAt(g, static_cast<int>(nodes.size()), x, 15, 0.06));
  MeanShift ms(smallBandwidth(0.3));
  ms.compute(nodes, o);
  ASSERT_DOUBLE_EQ(ms.bandwidth(), 0.3);
  TopoGraph graph;
  const GraphStats& s = graph.rebuild(ms, o);
  EXPECT_EQ(s.components, 1u);
  EXPECT_EQ(s.joins_gvd, 1u);
  EXPECT_EQ(s.joins_astar, 0u);
  // The join is the shortest gap: node at x=20 to node at x=60 (2 m).
  bool found = false;
  for (const Edge& e : graph.edges()) {
    if (e.kind == EdgeKind::Gvd && e.length_m > 1.0) {
      found = true;
      EXPECT_NEAR(e.length_m, 2.0, 1e-9);
    }
  }
  EXPECT_TRUE(found);
  expectEdgesSafe(graph, g);
}

TEST(TopoGraphTest, NoLineOfSightFallsBackToAStarThroughTheDoor) {
  OccupancyGrid g = room(60, 40);
  for (int y = 0; y < 40; ++y) {
    if (y < 28 || y > 35) g(30, y) = CellState::Occupied;  // wall with a door at y = 28..35
  }
  ConnectivityOracle o;
  o.reset(g);
  std::vector<GvdNode> nodes;
  for (int x = 10; x <= 20; x += 2) nodes.push_back(nodeAt(g, static_cast<int>(nodes.size()), x, 8, 0.06));
  for (int x = 40; x <= 50; x += 2) nodes.push_back(nodeAt(g, static_cast<int>(nodes.size()), x, 8, 0.06));
  MeanShift ms(smallBandwidth(0.3));
  ms.compute(nodes, o);
  ASSERT_DOUBLE_EQ(ms.bandwidth(), 0.3);
  TopoGraph graph;
  const GraphStats& s = graph.rebuild(ms, o);
  EXPECT_EQ(s.components, 1u);
  EXPECT_EQ(s.joins_gvd, 0u);
  EXPECT_EQ(s.joins_astar, 1u);
  for (const Edge& e : graph.edges()) {
    if (e.kind != EdgeKind::AStar) continue;
    // The detour through the door is longer than the straight 1 m and climbs above y = 28.
    EXPECT_GT(e.length_m, 2.0);
    double top = 0.0;
    for (const Point2& p : e.path) top = std::max(top, p.y);
    EXPECT_GT(top, 28 * 0.05);
  }
  expectEdgesSafe(graph, g);
  // A route from the left room to the right-most node uses the A* edge.
  const GraphPath p = graph.shortestPath(g.cellToWorld(CellIndex{12, 12}), {VertexType::Gvd, 11}, o);
  ASSERT_TRUE(p.found);
  EXPECT_TRUE(testing::diskPathCollisionFree(g, p.polyline, kRobot));
  EXPECT_EQ(p.polyline.back(), graph.position({VertexType::Gvd, 11}));
}

TEST(TopoGraphTest, FreeSpaceSeparatedRoomsStaySeparate) {
  OccupancyGrid g = room(60, 30);
  for (int y = 0; y < 30; ++y) g(30, y) = CellState::Occupied;
  ConnectivityOracle o;
  o.reset(g);
  std::vector<GvdNode> nodes;
  for (int x = 10; x <= 20; x += 2) nodes.push_back(nodeAt(g, static_cast<int>(nodes.size()), x, 15, 0.06));
  for (int x = 40; x <= 50; x += 2) nodes.push_back(nodeAt(g, static_cast<int>(nodes.size()), x, 15, 0.06));
  MeanShift ms(smallBandwidth(0.3));
  ms.compute(nodes, o);
  ASSERT_DOUBLE_EQ(ms.bandwidth(), 0.3);
  TopoGraph graph;
  const GraphStats& s = graph.rebuild(ms, o);
  EXPECT_EQ(s.components, 2u);
  EXPECT_GE(s.astar_failures, 1u);
  for (const Edge& e : graph.edges()) EXPECT_NE(e.kind, EdgeKind::AStar);
  const GraphPath p = graph.shortestPath(g.cellToWorld(CellIndex{12, 12}), {VertexType::Gvd, 11}, o);
  EXPECT_FALSE(p.found);
  // A second cycle with no change does not repeat the failed search.
  const GraphStats& s2 = graph.update(ms, {}, {}, MapDelta{}, o);
  EXPECT_EQ(s2.astar_failures, 0u);
  EXPECT_EQ(s2.components, 2u);
}

TEST(TopoGraphTest, RandomMapsEdgesSafeAndConnectivityMatchesFreeSpace) {
  std::mt19937 rng(77);
  std::size_t joins = 0;
  std::size_t multi_component = 0;
  for (int trial = 0; trial < 8; ++trial) {
    const OccupancyGrid g = testing::randomMap(rng, 80, 60, 16, 2);
    ConnectivityOracle o;
    o.reset(g);
    const std::vector<GvdNode> nodes = testing::randomNodes(rng, g, 120, 0.15);
    MeanShift ms;
    ms.compute(nodes, o);
    TopoGraph graph;
    const GraphStats& s = graph.rebuild(ms, o);
    joins += s.joins_gvd + s.joins_astar;
    multi_component += s.components > 1 ? 1 : 0;
    expectEdgesSafe(graph, g);
    expectConnectivityMatchesFreeSpace(graph, ms, o);
  }
  // The maps are varied enough to exercise both the joins and the separated case.
  EXPECT_GT(joins, 0u);
  EXPECT_GT(multi_component, 0u);
}

TEST(TopoGraphTest, DijkstraMatchesBellmanFordAndPathsAreConsistent) {
  std::mt19937 rng(5);
  const OccupancyGrid g = testing::randomMap(rng, 80, 60, 12, 0);
  ConnectivityOracle o;
  o.reset(g);
  MeanShift ms;
  ms.compute(testing::randomNodes(rng, g, 100, 0.15), o);
  TopoGraph graph;
  graph.rebuild(ms, o);
  const Point2 from = ms.nodes().begin()->second.position + Point2{0.01, 0.01};
  const ShortestPathTree tree = graph.shortestPaths(from, o);
  ASSERT_TRUE(tree.attached);
  // Bellman-Ford over the edge list.
  const auto edges = graph.edges();
  std::map<std::uint32_t, double> d;
  d[TopoGraph::keyOf(tree.attach)] = 0.0;
  for (std::size_t it = 0; it < edges.size(); ++it) {
    bool relaxed = false;
    for (const Edge& e : edges) {
      const auto a = TopoGraph::keyOf(e.a);
      const auto b = TopoGraph::keyOf(e.b);
      for (const auto& [u, v] : {std::pair{a, b}, std::pair{b, a}}) {
        if (!d.count(u)) continue;
        if (!d.count(v) || d[u] + e.length_m < d[v] - 1e-12) {
          d[v] = d[u] + e.length_m;
          relaxed = true;
        }
      }
    }
    if (!relaxed) break;
  }
  ASSERT_EQ(d.size(), tree.reached);
  for (const auto& [k, dist] : d) {
    EXPECT_NEAR(tree.distanceTo(TopoGraph::refOf(k)), tree.attach_length_m + dist, 1e-9);
    const GraphPath p = graph.pathTo(tree, TopoGraph::refOf(k));
    ASSERT_TRUE(p.found);
    EXPECT_EQ(p.polyline.front(), from);
    EXPECT_EQ(p.polyline.back(), graph.position(TopoGraph::refOf(k)));
    EXPECT_NEAR(p.length_m, tree.attach_length_m + dist, 1e-6);
    EXPECT_GE(p.length_m + 1e-9, distance(from, p.polyline.back()));
    int topo = 0;
    for (const VertexRef& v : p.vertices) topo += v.type == VertexType::Topo ? 1 : 0;
    EXPECT_EQ(p.topo_nodes, topo);
    EXPECT_EQ(p.vertices.front(), tree.attach);
    EXPECT_TRUE(testing::diskPathCollisionFree(g, p.polyline, kRobot));
    // Streaming the route gives the polyline's points, and the same count of centres.
    std::vector<Point2> streamed;
    EXPECT_EQ(graph.forEachPathPoint(tree, TopoGraph::refOf(k), [&](Point2 q) { streamed.push_back(q); }),
              p.topo_nodes);
    EXPECT_EQ(streamed, p.polyline);
  }
  EXPECT_EQ(graph.forEachPathPoint(tree, {VertexType::Gvd, 99999}, [](Point2) {}), -1);
  // Unknown target, and a source in a blocked cell.
  EXPECT_FALSE(graph.pathTo(tree, {VertexType::Gvd, 99999}).found);
  EXPECT_FALSE(graph.shortestPaths(g.cellToWorld(CellIndex{0, 0}), o).attached);
}

TEST(TopoGraphTest, DistancesFromEqualTheFullTreesBitForBit) {
  // Random graphs with several components: every source (vertex positions, points off them, a
  // blocked cell) against a random target list (repeats, another component, a missing vertex).
  std::mt19937 rng(11);
  std::size_t finite = 0, infinite = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const OccupancyGrid g = testing::randomMap(rng, 80, 60, 14, 2);
    ConnectivityOracle o;
    o.reset(g);
    MeanShift ms;
    ms.compute(testing::randomNodes(rng, g, 90, 0.15), o);
    TopoGraph graph;
    graph.rebuild(ms, o);
    std::vector<VertexRef> vertices;
    for (const Edge& e : graph.edges()) vertices.push_back(e.a), vertices.push_back(e.b);
    ASSERT_FALSE(vertices.empty());
    std::vector<Point2> sources{g.cellToWorld(CellIndex{0, 0})};
    std::vector<std::vector<VertexRef>> targets(1, {vertices.front()});
    for (int s = 0; s < 12; ++s) {
      const VertexRef v = vertices[rng() % vertices.size()];
      sources.push_back(graph.position(v) + (s % 2 ? Point2{0.02, -0.01} : Point2{}));
      std::vector<VertexRef> t{VertexRef{VertexType::Gvd, 99999}};
      for (int k = 0; k < 1 + static_cast<int>(rng() % 8); ++k) t.push_back(vertices[rng() % vertices.size()]);
      t.push_back(t.back());
      targets.push_back(t);
    }
    DistanceCache cache;
    const auto got = cache.distancesFrom(graph, sources, targets, o);
    ASSERT_EQ(got.size(), sources.size());
    for (std::size_t s = 0; s < sources.size(); ++s) {
      const ShortestPathTree tree = graph.shortestPaths(sources[s], o);
      ASSERT_EQ(got[s].size(), targets[s].size());
      for (std::size_t t = 0; t < targets[s].size(); ++t) {
        const double want = tree.distanceTo(targets[s][t]);
        EXPECT_EQ(got[s][t], want) << "trial " << trial << " source " << s << " target " << t;
        (std::isfinite(want) ? finite : infinite) += 1;
      }
    }
  }
  EXPECT_GT(finite, 50u);
  EXPECT_GT(infinite, 12u);  // more than the missing vertex and the blocked source alone
  ConnectivityOracle o;
  o.reset(room(10, 10));
  EXPECT_THROW(DistanceCache().distancesFrom(TopoGraph(), {Point2{}}, {}, o), InvalidParamsError);
}

TEST(TopoGraphTest, IncrementalExplorationMatchesFreeSpaceEveryCycle) {
  std::mt19937 rng(13);
  const OccupancyGrid truth = testing::randomMap(rng, 120, 60, 22, 0);
  const std::vector<GvdNode> all = testing::randomNodes(rng, truth, 220, 0.15);
  ConnectivityOracle o;
  OccupancyGrid known(truth.width(), truth.height(), truth.resolution());
  OccupancyGrid prev;
  MeanShift ms;
  TopoGraph graph;
  std::set<int> held;
  for (int cycle = 0; cycle < 10; ++cycle) {
    const int reveal = 25 + 10 * cycle;
    for (int y = 0; y < truth.height(); ++y) {
      for (int x = 0; x < std::min(reveal, truth.width()); ++x) known(x, y) = truth(x, y);
    }
    // Now and then a new obstacle appears in the known part (a door closing, a person).
    if (cycle == 5) {
      for (int y = 1; y < truth.height() - 1; ++y) known(40, y) = CellState::Occupied;
    }
    const MapDelta md = o.update(known, diff(prev, known));
    prev = known;
    std::vector<GvdNode> added;
    for (const GvdNode& n : all) {
      if (n.cell.x < reveal - 3 && !held.count(n.id)) added.push_back(n);
    }
    std::vector<int> removed;
    for (const int id : held) {
      if (id % 13 == cycle) removed.push_back(id);
    }
    ms.update(added, removed, md, o);
    graph.update(ms, added, removed, md, o);
    for (const auto& n : added) held.insert(n.id);
    for (const int id : removed) held.erase(id);
    expectEdgesSafe(graph, known);
    expectConnectivityMatchesFreeSpace(graph, ms, o);
    expectArraysMatchGraph(graph);
  }
  // Removals alone, one node at a time, on an unchanged map: the arrays follow each of them.
  const MapDelta none;
  for (int k = 0; k < 8 && !held.empty(); ++k) {
    const int id = *held.begin();
    ms.update({}, {id}, none, o);
    graph.update(ms, {}, {id}, none, o);
    held.erase(id);
    expectArraysMatchGraph(graph);
  }
}

// An exploration of a random 140 x 60 map for the kept-answer tests: for 16 cycles the known part
// grows by 8 columns, a wall closes across it at cycle 7 and opens at cycle 10, and the nodes
// with id % 11 == cycle % 11 go (they come back the next cycle, as all known nodes do); then a
// quiet phase where short walls come and go and one node goes per cycle.
struct ChurnExploration {
  explicit ChurnExploration(unsigned seed)
      : rng(seed),
        truth(testing::randomMap(rng, 140, 60, 24, 0)),
        all(testing::randomNodes(rng, truth, 260, 0.15)),
        known(truth.width(), truth.height(), truth.resolution()) {}
  /// The map change of `cycle` (applied to the oracle), with the nodes that come and go.
  MapDelta next(int cycle, std::vector<GvdNode>& added, std::vector<int>& removed) {
    const int reveal = 30 + 8 * std::min(cycle, 15);
    for (int y = 0; y < truth.height(); ++y) {
      for (int x = 0; x < std::min(reveal, truth.width()); ++x) known(x, y) = truth(x, y);
    }
    for (int y = 1; y < truth.height() - 1; ++y) {
      if (cycle == 7) known(45, y) = CellState::Occupied;  // closes
      if (cycle == 10) known(45, y) = truth(45, y);        // opens again
    }
    if (cycle >= 16 && cycle % 4 != 3) {
      const int wx = 20 + 9 * (cycle % 11);
      for (int y = 5 + cycle % 7; y < 30 + cycle % 13; ++y) known(wx, y) = CellState::Occupied;
    }
    const MapDelta md = o.update(known, diff(prev, known));
    prev = known;
    added.clear();
    for (const GvdNode& n : all) {
      if (n.cell.x < reveal - 3 && !held.count(n.id)) added.push_back(n);
    }
    removed.clear();
    for (const int id : held) {
      if (cycle < 16 ? id % 11 == cycle % 11 && id > 20 : id == 21 + 7 * cycle) removed.push_back(id);
    }
    for (const auto& n : added) held.insert(n.id);
    for (const int id : removed) held.erase(id);
    return md;
  }
  /// next(), then `ms` and `graph` follow that change.
  void step(int cycle, MeanShift& ms, TopoGraph& graph) {
    std::vector<GvdNode> added;
    std::vector<int> removed;
    const MapDelta md = next(cycle, added, removed);
    ms.update(added, removed, md, o);
    graph.update(ms, added, removed, md, o);
  }
  std::mt19937 rng;
  OccupancyGrid truth;
  std::vector<GvdNode> all;
  ConnectivityOracle o;
  OccupancyGrid known, prev;
  std::set<int> held;
};

TEST(TopoGraphTest, ComponentsAreFloodedUnlessTheGraphIsStillOneComponent) {
  // The exploration that adds and removes nodes and closes a door: whenever an update skips the
  // component flood (local searches showed the joinable vertices still form one component), a
  // flood over the whole graph must reach every joinable vertex (all but the GVD nodes on a
  // blocked cell, which stay isolated) from any one of them.
  std::size_t skipped = 0, flooded = 0;
  for (unsigned seed = 21; seed <= 28; ++seed) {
    ChurnExploration ex(seed);
    MeanShift ms;
    TopoGraph graph;
    for (int cycle = 0; cycle < 30; ++cycle) {
      ex.step(cycle, ms, graph);
      if (graph.stats().components_flooded) {
        ++flooded;
        continue;
      }
      ++skipped;
      const std::shared_ptr<const GraphArrays> g = graph.arrays();
      auto joinable = [&](std::size_t v) {
        const VertexRef r = TopoGraph::refOf(g->keys[v]);
        const GvdNode* n = r.type == VertexType::Gvd ? ms.node(r.id) : nullptr;
        return r.type == VertexType::Topo || (n != nullptr && ex.o.passable(n->cell));
      };
      std::size_t start = 0, want = 0;
      for (std::size_t v = g->keys.size(); v-- > 0;) {
        if (joinable(v)) start = v, ++want;
      }
      ASSERT_GT(want, 0u);
      std::vector<char> seen(g->keys.size(), 0);
      std::vector<int> stack{static_cast<int>(start)};
      seen[start] = 1;
      std::size_t reached = 1;
      while (!stack.empty()) {
        const int v = stack.back();
        stack.pop_back();
        for (int e = g->start[static_cast<std::size_t>(v)]; e < g->start[static_cast<std::size_t>(v) + 1]; ++e) {
          const auto w = static_cast<std::size_t>(g->to[static_cast<std::size_t>(e)]);
          if (seen[w] == 0) {
            seen[w] = 1;
            reached += joinable(w) ? 1 : 0;
            stack.push_back(static_cast<int>(w));
          }
        }
      }
      ASSERT_EQ(reached, want) << "seed " << seed << " cycle " << cycle;
      EXPECT_EQ(graph.stats().components, 1u);
    }
  }
  // The shortcut is taken (in 22 of 240 cycles with GCC, 9 with clang, whose random scenes
  // differ)...
  EXPECT_GT(skipped, 3u);
  EXPECT_GT(flooded, 8u);  // ... and so is the flood
}

TEST(TopoGraphTest, KeptSearchesAnswerLikeFreshSearchesWhileTheGraphChanges) {
  // An exploration that adds nodes, removes some on the routes, closes a door across the known
  // part and opens it again: every cycle the same sources (the oldest vertices still there) ask
  // for random targets, and each answer, kept or searched, must equal a fresh tree's bit for bit.
  std::size_t kept_after_change = 0, searched = 0, finite = 0;
  for (const unsigned seed : {21U, 22U, 23U}) {
    ChurnExploration ex(seed);
    std::mt19937& rng = ex.rng;
    ConnectivityOracle& o = ex.o;
    MeanShift ms;
    TopoGraph graph;
    DistanceCache cache;
    for (int cycle = 0; cycle < 16; ++cycle) {
      ex.step(cycle, ms, graph);
      std::vector<VertexRef> vertices;
      for (const Edge& e : graph.edges()) vertices.push_back(e.a), vertices.push_back(e.b);
      if (vertices.empty()) continue;
      std::sort(vertices.begin(), vertices.end(),
                [](const VertexRef& a, const VertexRef& b) { return TopoGraph::keyOf(a) < TopoGraph::keyOf(b); });
      vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
      std::vector<Point2> sources;
      std::vector<std::vector<VertexRef>> targets;
      for (std::size_t s = 0; s < std::min<std::size_t>(8, vertices.size()); ++s) {
        sources.push_back(graph.position(vertices[s]));
        std::vector<VertexRef> t;
        for (int k = 0; k < 1 + static_cast<int>(rng() % 6); ++k) t.push_back(vertices[rng() % vertices.size()]);
        targets.push_back(t);
      }
      for (int ask = 0; ask < 2; ++ask) {  // the second call, on the same graph, is all kept answers
        const DistanceCache::SearchCounts before = cache.searchCounts();
        const auto got = cache.distancesFrom(graph, sources, targets, o);
        if (ask == 0) kept_after_change += cache.searchCounts().reused - before.reused;
        if (ask == 1) {
          EXPECT_EQ(cache.searchCounts().searched, before.searched) << "cycle " << cycle;
        }
        for (std::size_t s = 0; s < sources.size(); ++s) {
          const ShortestPathTree tree = graph.shortestPaths(sources[s], o);
          for (std::size_t t = 0; t < targets[s].size(); ++t) {
            const double want = tree.distanceTo(targets[s][t]);
            EXPECT_EQ(got[s][t], want) << "seed " << seed << " cycle " << cycle << " source " << s << " target " << t;
            finite += std::isfinite(want) ? 1 : 0;
          }
        }
      }
    }
    searched += cache.searchCounts().searched;
  }
  EXPECT_GT(finite, 300u);
  // Kept searches answered after changes (221 here), and searches ran (163).
  EXPECT_GT(kept_after_change, 150u);
  EXPECT_GT(searched, 30u);
}

TEST(DistanceCacheTest, ARebuiltOrAnotherGraphIsSearchedAfresh) {
  ChurnExploration ex(31);
  MeanShift ms;
  TopoGraph graph;
  for (int cycle = 0; cycle < 6; ++cycle) ex.step(cycle, ms, graph);
  std::vector<VertexRef> vertices;
  for (const Edge& e : graph.edges()) vertices.push_back(e.a), vertices.push_back(e.b);
  ASSERT_GT(vertices.size(), 8u);
  std::vector<Point2> sources;
  std::vector<std::vector<VertexRef>> targets;
  for (std::size_t s = 0; s < 4; ++s) {
    sources.push_back(graph.position(vertices[2 * s]));
    targets.push_back({vertices[vertices.size() - 1 - s], vertices[s + 1]});
  }
  auto expectFresh = [&](const TopoGraph& g, const std::vector<std::vector<double>>& got) {
    for (std::size_t s = 0; s < sources.size(); ++s) {
      const ShortestPathTree tree = g.shortestPaths(sources[s], ex.o);
      for (std::size_t t = 0; t < targets[s].size(); ++t) EXPECT_EQ(got[s][t], tree.distanceTo(targets[s][t]));
    }
  };
  DistanceCache cache;
  expectFresh(graph, cache.distancesFrom(graph, sources, targets, ex.o));
  const DistanceCache::SearchCounts first = cache.searchCounts();
  EXPECT_EQ(first.searched + first.reused, sources.size());
  expectFresh(graph, cache.distancesFrom(graph, sources, targets, ex.o));
  EXPECT_EQ(cache.searchCounts().searched, first.searched);  // kept: the graph did not change
  // The same vertices after a rebuild, and on another graph: the kept searches do not apply.
  graph.rebuild(ms, ex.o);
  const std::size_t before_rebuild = cache.searchCounts().searched;
  expectFresh(graph, cache.distancesFrom(graph, sources, targets, ex.o));
  EXPECT_EQ(cache.searchCounts().searched, before_rebuild + first.searched);
  TopoGraph other;
  other.rebuild(ms, ex.o);
  expectFresh(other, cache.distancesFrom(other, sources, targets, ex.o));
  EXPECT_EQ(cache.searchCounts().searched, before_rebuild + 2 * first.searched);
  // A second cache on the first graph keeps its own searches.
  DistanceCache second;
  expectFresh(graph, second.distancesFrom(graph, sources, targets, ex.o));
  EXPECT_EQ(second.searchCounts().searched, first.searched);
}

TEST(TopoGraphTest, ConstQueriesRunConcurrentlyLikeSerialOnes) {
  // The graph's queries only read it (each thread has its own oracle, whose cache they fill).
  ChurnExploration ex(32);
  MeanShift ms;
  TopoGraph graph;
  for (int cycle = 0; cycle < 10; ++cycle) ex.step(cycle, ms, graph);
  const std::shared_ptr<const GraphArrays> arr = graph.arrays();
  ASSERT_GT(arr->keys.size(), 20u);
  std::vector<Point2> sources;
  for (std::size_t v = 0; v < arr->keys.size(); v += 7)
    sources.push_back(graph.position(TopoGraph::refOf(arr->keys[v])));
  auto run = [&](ConnectivityOracle& o, std::vector<std::vector<double>>& out) {
    for (const Point2& s : sources) {
      const ShortestPathTree tree = graph.shortestPaths(s, o);
      out.push_back(tree.dist);
      std::size_t points = 0;
      for (std::size_t v = 0; v < arr->keys.size(); v += 5) {
        graph.forEachPathPoint(tree, TopoGraph::refOf(arr->keys[v]), [&](Point2) { ++points; });
      }
      out.back().push_back(static_cast<double>(points));
    }
  };
  std::vector<std::vector<double>> serial, a, b;
  run(ex.o, serial);
  ConnectivityOracle oa, ob;
  oa.reset(ex.known);
  ob.reset(ex.known);
  std::thread ta([&] { run(oa, a); });
  std::thread tb([&] { run(ob, b); });
  ta.join();
  tb.join();
  EXPECT_EQ(a, serial);
  EXPECT_EQ(b, serial);
  EXPECT_EQ(graph.arrays(), arr);  // the queries left the graph as it was
}

TEST(TopoGraphTest, FollowingTheClustersChangesGivesTheGraphOfLookingAtEveryCentre) {
  // Graph A follows MeanShift::changes() every cycle. Graph B is fed a twin of the clusters that
  // gets an extra empty update() first, so B never sees consecutive updates and looks at every
  // centre and label each cycle. Same exploration as above (door closing and opening, removals
  // on the routes): the two must hold the same edges, cycle by cycle.
  std::size_t centre_edges = 0;
  for (const unsigned seed : {31U, 32U}) {
    ChurnExploration ex(seed);
    ConnectivityOracle& o = ex.o;
    MeanShift ms, twin;
    TopoGraph a, b;
    const MapDelta none;
    std::vector<GvdNode> added;
    std::vector<int> removed;
    // 16 cycles of exploration, then 24 quiet ones.
    for (int cycle = 0; cycle < 40; ++cycle) {
      const MapDelta md = ex.next(cycle, added, removed);
      ms.update(added, removed, md, o);
      twin.update({}, {}, none, o);
      twin.update(added, removed, md, o);
      ASSERT_EQ(ms.labels(), twin.labels()) << "cycle " << cycle;
      a.update(ms, added, removed, md, o);
      b.update(twin, added, removed, md, o);
      const std::vector<Edge> ea = a.edges(), eb = b.edges();
      ASSERT_EQ(ea.size(), eb.size()) << "seed " << seed << " cycle " << cycle;
      for (std::size_t i = 0; i < ea.size(); ++i) {
        EXPECT_EQ(ea[i].a, eb[i].a);
        EXPECT_EQ(ea[i].b, eb[i].b);
        EXPECT_EQ(ea[i].kind, eb[i].kind);
        EXPECT_EQ(ea[i].path, eb[i].path);
        centre_edges += ea[i].kind == EdgeKind::Center ? 1 : 0;
      }
      EXPECT_EQ(a.arrays()->keys, b.arrays()->keys) << "seed " << seed << " cycle " << cycle;  // the vertices
      expectArraysMatchGraph(a);
    }
  }
  EXPECT_GT(centre_edges, 500u);
}

// The Dijkstra of the (distance, vertex key) heap with stale entries skipped and a strict
// improvement, over the graph's edge list: the reference for shortestPaths()'s distances and, on
// ties, parents.
struct ReferenceTree {
  std::map<std::uint32_t, double> dist;
  std::map<std::uint32_t, std::uint32_t> parent;
};
ReferenceTree referenceDijkstra(const TopoGraph& graph, std::uint32_t source) {
  std::map<std::uint32_t, std::vector<std::pair<std::uint32_t, double>>> adj;
  for (const Edge& e : graph.edges()) {
    const auto a = TopoGraph::keyOf(e.a), b = TopoGraph::keyOf(e.b);
    adj[a].push_back({b, e.length_m});
    adj[b].push_back({a, e.length_m});
  }
  ReferenceTree t;
  std::set<std::uint32_t> done;
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  t.dist[source] = 0.0;
  open.push({0.0, source});
  while (!open.empty()) {
    const auto [d, v] = open.top();
    open.pop();
    if (!done.insert(v).second) continue;
    for (const auto& [w, len] : adj[v]) {
      const double nd = d + len;
      auto it = t.dist.find(w);
      if (it == t.dist.end() || nd < it->second) {
        t.dist[w] = nd;
        t.parent[w] = v;
        open.push({nd, w});
      }
    }
  }
  return t;
}

// Every distance and parent of `tree` equals the reference Dijkstra's; returns how many vertices
// had several predecessors at exactly their distance (ties the order decided).
std::size_t expectTreeMatchesReference(const TopoGraph& graph, const ShortestPathTree& tree) {
  const ReferenceTree ref = referenceDijkstra(graph, TopoGraph::keyOf(tree.attach));
  const GraphArrays& a = *tree.graph;
  EXPECT_EQ(tree.reached, ref.dist.size());
  std::size_t ties = 0;
  for (std::size_t v = 0; v < a.keys.size(); ++v) {
    const std::uint32_t k = a.keys[v];
    auto it = ref.dist.find(k);
    if (it == ref.dist.end()) {
      EXPECT_EQ(tree.dist[v], std::numeric_limits<double>::infinity());
      continue;
    }
    EXPECT_EQ(tree.dist[v], it->second) << "vertex " << k;
    auto pit = ref.parent.find(k);
    if (pit == ref.parent.end()) {
      EXPECT_EQ(tree.parent[v], -1);
    } else {
      EXPECT_GE(tree.parent[v], 0);
      if (tree.parent[v] >= 0) {
        EXPECT_EQ(a.keys[static_cast<std::size_t>(tree.parent[v])], pit->second) << "vertex " << k;
      }
    }
    int preds = 0;
    for (int e = a.start[v]; e < a.start[v + 1]; ++e) {
      const auto w = static_cast<std::size_t>(a.to[static_cast<std::size_t>(e)]);
      if (tree.dist[w] + a.len[static_cast<std::size_t>(e)] == tree.dist[v]) ++preds;
    }
    ties += preds >= 2 ? 1 : 0;
  }
  return ties;
}

// A lattice of equal disks in an open room: many equal-length edges, so many vertices have
// several predecessors at exactly the same distance and the parent is decided by the order.
struct Lattice {
  Lattice() : g(room(60, 60)), ms(smallBandwidth(0.5)) {
    o.reset(g);
    for (int y = 6; y <= 54; y += 6) {
      for (int x = 6; x <= 54; x += 6) nodes.push_back(nodeAt(g, static_cast<int>(nodes.size()), x, y, 0.16));
    }
    ms.compute(nodes, o);
    graph.rebuild(ms, o);
  }
  OccupancyGrid g;
  ConnectivityOracle o;
  std::vector<GvdNode> nodes;
  MeanShift ms;
  TopoGraph graph;
};

TEST(TopoGraphTest, ShortestPathsParentsFollowTheDistanceKeyOrderOnTies) {
  Lattice lat;
  ConnectivityOracle& o = lat.o;
  const std::vector<GvdNode>& nodes = lat.nodes;
  TopoGraph& graph = lat.graph;
  std::size_t ties = 0;
  for (int s = 0; s < static_cast<int>(nodes.size()); s += 7) {
    const ShortestPathTree tree = graph.shortestPaths(nodes[static_cast<std::size_t>(s)].position, o);
    ASSERT_TRUE(tree.attached);
    ties += expectTreeMatchesReference(graph, tree);
  }
  EXPECT_GT(ties, 20u);
}

TEST(TopoGraphTest, ShortestPathsEqualTheReferenceWhileTheLatticeChanges) {
  // The same lattice; every cycle a few nodes go (the source's stays) and those of the cycle
  // before come back. Each tree (asked for twice per cycle, as the planner's scratch buffers
  // are reused) must equal the reference Dijkstra, parents on ties included.
  Lattice lat;
  ConnectivityOracle& o = lat.o;
  const std::vector<GvdNode>& nodes = lat.nodes;
  MeanShift& ms = lat.ms;
  TopoGraph& graph = lat.graph;
  const Point2 source = nodes[40].position;
  std::mt19937 rng(5);
  std::vector<int> out;
  const MapDelta none;
  std::size_t ties = 0;
  for (int cycle = 0; cycle < 12; ++cycle) {
    std::vector<GvdNode> back;
    for (const int id : out) back.push_back(nodes[static_cast<std::size_t>(id)]);
    std::vector<int> gone;
    for (int k = 0; k < 3; ++k) {
      const int id = static_cast<int>(rng() % nodes.size());
      if (id != 40 && std::find(out.begin(), out.end(), id) == out.end() &&
          std::find(gone.begin(), gone.end(), id) == gone.end()) {
        gone.push_back(id);
      }
    }
    ms.update(back, gone, none, o);
    graph.update(ms, back, gone, none, o);
    out = gone;
    for (int ask = 0; ask < 2; ++ask) {
      const ShortestPathTree tree = graph.shortestPaths(source, o);
      ASSERT_TRUE(tree.attached);
      ties += expectTreeMatchesReference(graph, tree);
    }
  }
  EXPECT_GT(ties, 100u);
}

// Components from the edge list (label = smallest key), over the vertices that exist: the
// clusters' GVD nodes and the centres the graph holds.
void componentsFromEdgeList(const TopoGraph& graph, const MeanShift& ms, std::set<std::uint32_t>& keys,
                            std::map<std::uint32_t, std::uint32_t>& label) {
  std::map<std::uint32_t, std::set<std::uint32_t>> adj;
  for (const auto& [id, n] : ms.nodes()) keys.insert(TopoGraph::keyOf({VertexType::Gvd, id}));
  for (const TopoNode& t : ms.topoNodes(false)) {
    if (graph.hasVertex({VertexType::Topo, t.id})) keys.insert(TopoGraph::keyOf({VertexType::Topo, t.id}));
  }
  for (const Edge& e : graph.edges()) {
    const auto a = TopoGraph::keyOf(e.a), b = TopoGraph::keyOf(e.b);
    adj[a].insert(b);
    adj[b].insert(a);
    EXPECT_TRUE(keys.count(a) && keys.count(b)) << "an edge end is not a vertex";
  }
  for (const std::uint32_t s : keys) {
    if (label.count(s)) continue;
    std::vector<std::uint32_t> stack{s};
    label[s] = s;
    while (!stack.empty()) {
      const std::uint32_t v = stack.back();
      stack.pop_back();
      for (const std::uint32_t w : adj[v]) {
        if (label.emplace(w, s).second) stack.push_back(w);
      }
    }
  }
}

// components(), arrays() and the stats follow random incremental sequences (nodes added and
// removed, walls appearing and disappearing) exactly as a from-scratch reading of edges() does.
TEST(TopoGraphTest, AdjacencyBookkeepingMatchesTheEdgeListOnRandomSequences) {
  for (const unsigned seed : {3u, 17u, 29u}) {
    std::mt19937 rng(seed);
    const OccupancyGrid truth = testing::randomMap(rng, 90, 60, 14, 0);
    const std::vector<GvdNode> all = testing::randomNodes(rng, truth, 160, 0.15);
    ConnectivityOracle o;
    OccupancyGrid known = truth;
    o.reset(known);
    OccupancyGrid prev = known;
    MeanShift ms;
    TopoGraph graph;
    std::set<int> held;
    bool first = true;
    for (int cycle = 0; cycle < 14; ++cycle) {
      // A wall segment toggles now and then.
      if (cycle % 3 == 2) {
        const int x = 10 + static_cast<int>(rng() % 70);
        const int y0 = 1 + static_cast<int>(rng() % 40);
        const bool block = rng() % 2 == 0;
        for (int y = y0; y < std::min(y0 + 18, known.height() - 1); ++y)
          known(x, y) = block ? CellState::Occupied : truth(x, y);
      }
      const MapDelta md = o.update(known, diff(prev, known));
      prev = known;
      std::vector<GvdNode> added;
      for (const GvdNode& n : all) {
        if (!held.count(n.id) && rng() % 4 == 0) added.push_back(n);
      }
      std::vector<int> removed;
      for (const int id : held) {
        if (rng() % 6 == 0) removed.push_back(id);
      }
      if (first) {
        ms.compute(added, o);
        graph.rebuild(ms, o);
        first = false;
      } else {
        ms.update(added, removed, md, o);
        graph.update(ms, added, removed, md, o);
      }
      for (const auto& n : added) held.insert(n.id);
      for (const int id : removed) held.erase(id);
      expectArraysMatchGraph(graph);
      std::set<std::uint32_t> keys;
      std::map<std::uint32_t, std::uint32_t> want;
      componentsFromEdgeList(graph, ms, keys, want);
      const auto got = graph.components();
      const std::map<std::uint32_t, std::uint32_t> got_sorted(got.begin(), got.end());
      EXPECT_EQ(got_sorted, want) << "seed " << seed << " cycle " << cycle;
      EXPECT_EQ(graph.stats().vertices, keys.size());
      EXPECT_EQ(graph.stats().edges, graph.edges().size());
      // Components left after the joins: those holding a vertex that is not a stranded GVD node.
      std::set<std::uint32_t> joinable_comps;
      for (const std::uint32_t k : keys) {
        const VertexRef r = TopoGraph::refOf(k);
        if (r.type == VertexType::Topo || o.passable(ms.node(r.id)->cell)) joinable_comps.insert(want.at(k));
      }
      EXPECT_EQ(graph.stats().components, joinable_comps.size()) << "seed " << seed << " cycle " << cycle;
    }
  }
}

// An A* edge replaced by a straight "gvd" edge once the wall between its ends goes: the
// adjacency's copy of the edge length follows the replacement.
TEST(TopoGraphTest, ReplacedEdgeKeepsTheArraysLengthInStep) {
  OccupancyGrid g = room(60, 40);
  for (int y = 0; y < 40; ++y) {
    if (y < 28 || y > 35) g(30, y) = CellState::Occupied;  // wall with a door at y = 28..35
  }
  ConnectivityOracle o;
  o.reset(g);
  // Touching disks on both sides of the wall.
  const std::vector<GvdNode> nodes{nodeAt(g, 0, 26, 8, 0.25), nodeAt(g, 1, 34, 8, 0.25)};
  MeanShift ms(smallBandwidth(0.3));
  ms.compute(nodes, o);
  ASSERT_DOUBLE_EQ(ms.bandwidth(), 0.3);
  TopoGraph graph;
  const GraphStats& s = graph.rebuild(ms, o);
  ASSERT_EQ(s.joins_astar, 1u);
  const auto kindBetween = [&]() {
    for (const Edge& e : graph.edges()) {
      if (e.a == VertexRef{VertexType::Gvd, 0} && e.b == VertexRef{VertexType::Gvd, 1}) return std::optional<Edge>(e);
    }
    return std::optional<Edge>();
  };
  ASSERT_TRUE(kindBetween());
  EXPECT_EQ(kindBetween()->kind, EdgeKind::AStar);
  expectArraysMatchGraph(graph);
  OccupancyGrid open = g;
  for (int y = 1; y < 39; ++y) open(30, y) = CellState::Free;
  const MapDelta md = o.update(open, diff(g, open));
  ms.update({}, {}, md, o);
  graph.update(ms, {}, {}, md, o);
  ASSERT_TRUE(kindBetween());
  EXPECT_EQ(kindBetween()->kind, EdgeKind::Gvd);
  EXPECT_LT(kindBetween()->length_m, 1.0);
  expectArraysMatchGraph(graph);
}

// A wall appearing across the middle of a long straight edge (far from both ends): the edge
// is re-checked and dropped (update() skips edges by the box of their path's cells).
TEST(TopoGraphTest, WallAcrossTheMiddleOfALongEdgeDropsIt) {
  OccupancyGrid g = room(100, 30);
  ConnectivityOracle o;
  o.reset(g);
  const std::vector<GvdNode> nodes{nodeAt(g, 0, 20, 15, 1.0), nodeAt(g, 1, 60, 15, 1.0)};  // touching disks, 2 m apart
  MeanShift ms(smallBandwidth(0.3));
  ms.compute(nodes, o);
  ASSERT_DOUBLE_EQ(ms.bandwidth(), 0.3);
  TopoGraph graph;
  graph.rebuild(ms, o);
  auto linked = [&]() {
    for (const Edge& e : graph.edges()) {
      if (e.a == VertexRef{VertexType::Gvd, 0} && e.b == VertexRef{VertexType::Gvd, 1}) return true;
    }
    return false;
  };
  ASSERT_TRUE(linked());
  OccupancyGrid walled = g;
  for (int y = 1; y < 29; ++y) walled(40, y) = CellState::Occupied;
  const MapDelta md = o.update(walled, diff(g, walled));
  ms.update({}, {}, md, o);
  const GraphStats& s = graph.update(ms, {}, {}, md, o);
  EXPECT_GE(s.edges_rechecked, 1u);
  EXPECT_FALSE(linked());
  EXPECT_EQ(s.components, 2u);
  expectEdgesSafe(graph, walled);
  expectArraysMatchGraph(graph);
}

TEST(TopoGraphTest, InvalidParamsThrow) {
  TopoGraphParams p;
  p.join_search_radius_m = 0.0;
  EXPECT_THROW(TopoGraph{p}, InvalidParamsError);
}

}  // namespace
}  // namespace gvdtg::topology
