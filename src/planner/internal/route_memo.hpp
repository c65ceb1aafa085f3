// SPDX-License-Identifier: BSD-3-Clause
// What the selection needs of a graph route (length, last leg, heading point, topological
// centres), summed as over the built polyline, and a memo of it over one shortest-path tree.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "gvdtg/common/types.hpp"
#include "gvdtg/topology/topo_graph.hpp"

namespace gvdtg::planner::internal {

struct RouteSummary {
  static constexpr double kHeadingM = 0.25;
  std::size_t points = 0;
  Point2 front, last, before_last;
  double length_m = 0.0;
  std::optional<Point2> heading;
  void operator()(Point2 p) {
    if (points == 0)
      front = p;
    else
      length_m += distance(last, p);
    if (!heading && distance(p, front) >= kHeadingM) heading = p;
    before_last = last;
    last = p;
    ++points;
  }
};

// The RouteSummary of every graph route the selection costs, from one tree: the route to vertex
// v is the route to its tree parent plus the edge to v (TopoGraph::forEachPathPoint()), so v's
// summary continues its parent's with that edge's points, with the same additions in the same
// order as summing the whole route. Each vertex is summed once per tree, not once per candidate.
class RouteMemo {
 public:
  struct State {
    RouteSummary sum;
    Point2 last;  // the last point forEachPathPoint() passed on (its duplicate test)
    bool any = false;
    int topo = 0;  // topological centres on the route
  };
  /// `robot` is streamed first when the tree's source `src` differs from it (walkRoute()).
  RouteMemo(const topology::TopoGraph& graph, const topology::ShortestPathTree& tree, Point2 robot, Point2 src)
      : graph_(graph), tree_(tree) {
    if (!tree.attached || !tree.graph) return;
    const std::size_t n = tree.graph->keys.size();
    states_.resize(n);
    done_.assign(n, 0);
    const int a = tree.graph->denseOf(topology::TopoGraph::keyOf(tree.attach));
    State& root = states_[static_cast<std::size_t>(a)];
    if (src != robot) root.sum(robot);
    for (const Point2& p : tree.attach_path) {
      root.sum(p);
      root.last = p;
      root.any = true;
    }
    root.topo = tree.attach.type == topology::VertexType::Topo ? 1 : 0;
    done_[static_cast<std::size_t>(a)] = 1;
  }
  /// The state after the route to `v`, which the tree reaches.
  const State& to(topology::VertexRef v) {
    const topology::GraphArrays& g = *tree_.graph;
    const int target = g.denseOf(topology::TopoGraph::keyOf(v));
    int d = target;
    stack_.clear();
    for (; !done_[static_cast<std::size_t>(d)]; d = tree_.parent[static_cast<std::size_t>(d)]) stack_.push_back(d);
    for (auto it = stack_.rbegin(); it != stack_.rend(); ++it) {
      const auto u = static_cast<std::size_t>(tree_.parent[static_cast<std::size_t>(*it)]);
      State s = states_[u];
      graph_.forEachEdgePoint(g.keys[u], g.keys[static_cast<std::size_t>(*it)], [&](Point2 p) {
        if (s.any && s.last == p) return;
        s.sum(p);
        s.last = p;
        s.any = true;
      });
      s.topo +=
          topology::TopoGraph::refOf(g.keys[static_cast<std::size_t>(*it)]).type == topology::VertexType::Topo ? 1 : 0;
      states_[static_cast<std::size_t>(*it)] = s;
      done_[static_cast<std::size_t>(*it)] = 1;
    }
    return states_[static_cast<std::size_t>(target)];
  }

 private:
  const topology::TopoGraph& graph_;
  const topology::ShortestPathTree& tree_;
  std::vector<State> states_;
  std::vector<std::uint8_t> done_;
  std::vector<int> stack_;
};

}  // namespace gvdtg::planner::internal
