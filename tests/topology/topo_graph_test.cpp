// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/topology/topo_graph.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>

#include "gvdtg/common/error.hpp"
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

MeanShiftParams smallBandwidth(double r) {
  MeanShiftParams p;
  p.bandwidth_override_m = r;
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
      got[{a->keys[v], a->keys[static_cast<std::size_t>(a->to[static_cast<std::size_t>(e)])]}] = a->len[static_cast<std::size_t>(e)];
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
    for (std::size_t j = i + 1; j < nodes.size(); ++j) expect += distance(nodes[i].position, nodes[j].position) <= 0.8 + 1e-9;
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
    EXPECT_EQ(graph.forEachPathPoint(tree, TopoGraph::refOf(k), [&](Point2 q) { streamed.push_back(q); }), p.topo_nodes);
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
    const auto got = graph.distancesFrom(sources, targets, o);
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
  EXPECT_THROW(TopoGraph().distancesFrom({Point2{}}, {}, o), InvalidParamsError);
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

TEST(TopoGraphTest, InvalidParamsThrow) {
  TopoGraphParams p;
  p.join_search_radius_m = 0.0;
  EXPECT_THROW(TopoGraph{p}, InvalidParamsError);
  p = {};
  p.disk_touch_tolerance_m = -0.1;
  EXPECT_THROW(TopoGraph{p}, InvalidParamsError);
}

}  // namespace
}  // namespace gvdtg::topology
