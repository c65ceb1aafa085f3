// SPDX-License-Identifier: BSD-3-Clause
#include "planner/internal/tour_ordering.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace gvdtg::planner::internal {
namespace {

// Two stops at most this far apart, joined by a connected segment, are this far apart; farther
// ones are measured through the graph [m].
constexpr double kTourStraightM = 3.0;

}  // namespace

std::vector<double> tourDistances(const std::vector<TourStop>& stops, const std::vector<std::size_t>& members,
                                  const topology::TopoGraph& graph, topology::DistanceCache& distances,
                                  topology::ConnectivityOracle& oracle) {
  // The graph distances of all pairs come from one DistanceCache::distancesFrom() call (one search
  // per distinct first anchor, stopped once its targets are settled).
  const std::size_t n = members.size();
  std::vector<double> d(n * n, 0.0);
  struct Need {
    std::size_t i, j, source, target;
  };
  std::vector<Need> needs;
  std::unordered_map<std::uint32_t, std::size_t> source_of;  // anchor key -> index into sources
  std::vector<Point2> sources;
  std::vector<std::vector<topology::VertexRef>> targets;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const TourStop& a = stops[members[i]];
      const TourStop& b = stops[members[j]];
      const double e = distance(a.target, b.target);
      if (e <= kTourStraightM && oracle.connected(a.target, b.target)) {
        d[i * n + j] = d[j * n + i] = e;
        continue;
      }
      if (!a.anchor || !b.anchor) {
        d[i * n + j] = d[j * n + i] = 1.5 * e;
        continue;
      }
      const auto [it, fresh] = source_of.emplace(topology::TopoGraph::keyOf(*a.anchor), sources.size());
      if (fresh) {
        sources.push_back(graph.position(*a.anchor));
        targets.emplace_back();
      }
      needs.push_back({i, j, it->second, targets[it->second].size()});
      targets[it->second].push_back(*b.anchor);
    }
  }
  const std::vector<std::vector<double>> through = distances.distancesFrom(graph, sources, targets, oracle);
  for (const Need& nd : needs) {
    const TourStop& a = stops[members[nd.i]];
    const TourStop& b = stops[members[nd.j]];
    double v = through[nd.source][nd.target] + distance(graph.position(*a.anchor), a.target) +
               distance(graph.position(*b.anchor), b.target);
    if (!std::isfinite(v)) v = 1.5 * distance(a.target, b.target);
    d[nd.i * n + nd.j] = d[nd.j * n + nd.i] = v;
  }
  return d;
}

bool deferPockets(const std::vector<TourStop>& stops, const ViewpointSelector& selector) {
  auto any = [&](bool pocket) {
    return std::any_of(stops.begin(), stops.end(),
                       [&](const TourStop& s) { return s.pocket == pocket && !selector.isBlacklisted(s.target); });
  };
  return any(true) && any(false);
}

std::vector<double> onwardTours(const std::vector<TourStop>& stops, const topology::TopoGraph& graph,
                                topology::DistanceCache& distances, topology::ConnectivityOracle& oracle,
                                const ViewpointSelector& selector, const ViewpointParams& vp) {
  std::vector<std::size_t> order(stops.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return stops[a].cost < stops[b].cost; });
  // Deferred pockets stay out of the tour.
  const bool defer = deferPockets(stops, selector);
  std::vector<std::size_t> members;
  for (const std::size_t i : order) {
    if (members.size() < static_cast<std::size_t>(vp.tour_max_candidates) && !selector.isBlacklisted(stops[i].target) &&
        !(defer && stops[i].pocket)) {
      members.push_back(i);
    }
  }
  std::vector<double> out(stops.size(), 0.0);
  const std::size_t n = members.size();
  if (n < 2) return out;
  const std::vector<double> tours = onwardTourLengths(tourDistances(stops, members, graph, distances, oracle), n);
  const double longest = *std::max_element(tours.begin(), tours.end());
  std::fill(out.begin(), out.end(), longest);
  for (std::size_t k = 0; k < n; ++k) out[members[k]] = tours[k];
  return out;
}

}  // namespace gvdtg::planner::internal
