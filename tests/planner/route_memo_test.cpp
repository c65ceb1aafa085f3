// SPDX-License-Identifier: BSD-3-Clause
// RouteMemo: the summary of every tree route, built vertex by vertex from the parent's, equals
// summing the streamed route (TopoGraph::forEachPathPoint()) bit for bit.
#include "planner/internal/route_memo.hpp"

#include <gtest/gtest.h>

#include <random>

#include "gvdtg/topology/connectivity_oracle.hpp"
#include "gvdtg/topology/mean_shift.hpp"
#include "topology/topology_test_util.hpp"

namespace gvdtg::planner::internal {
namespace {

using topology::TopoGraph;
using topology::VertexRef;

void expectSameSummary(const RouteSummary& a, const RouteSummary& b) {
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.length_m, b.length_m);  // the same additions in the same order: equal bits
  EXPECT_EQ(a.front, b.front);
  EXPECT_EQ(a.last, b.last);
  EXPECT_EQ(a.before_last, b.before_last);
  EXPECT_EQ(a.heading, b.heading);
}

TEST(RouteMemoTest, EveryVertexSummaryEqualsSummingItsStreamedRoute) {
  std::mt19937 rng(21);
  std::size_t checked = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const OccupancyGrid g = topology::testing::randomMap(rng, 90, 70, 16, 2);
    topology::ConnectivityOracle o;
    o.reset(g);
    topology::MeanShift ms;
    ms.compute(topology::testing::randomNodes(rng, g, 110, 0.15), o);
    TopoGraph graph;
    graph.rebuild(ms, o);
    std::vector<VertexRef> vertices;
    for (const topology::Edge& e : graph.edges()) vertices.push_back(e.a), vertices.push_back(e.b);
    ASSERT_FALSE(vertices.empty());
    for (int s = 0; s < 4; ++s) {
      // A source on a vertex and one off it; the robot at the source or a little away from it.
      const Point2 src = graph.position(vertices[rng() % vertices.size()]) + (s % 2 ? Point2{0.03, 0.02} : Point2{});
      const Point2 robot = s < 2 ? src : src + Point2{0.04, -0.03};
      const topology::ShortestPathTree tree = graph.shortestPaths(src, o);
      if (!tree.attached) continue;
      RouteMemo memo(graph, tree, robot, src);
      // Ask in a random order, so parents are sometimes summed before and sometimes after.
      std::vector<VertexRef> order = vertices;
      std::shuffle(order.begin(), order.end(), rng);
      for (const VertexRef v : order) {
        if (!std::isfinite(tree.distanceTo(v))) continue;
        RouteSummary streamed;
        if (src != robot) streamed(robot);
        const int topo = graph.forEachPathPoint(tree, v, streamed);
        const RouteMemo::State& st = memo.to(v);
        SCOPED_TRACE("trial " + std::to_string(trial) + " source " + std::to_string(s));
        expectSameSummary(st.sum, streamed);
        EXPECT_EQ(st.topo, topo);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 500u);
}

}  // namespace
}  // namespace gvdtg::planner::internal
