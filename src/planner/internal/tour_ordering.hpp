// SPDX-License-Identifier: BSD-3-Clause
// The onward tour term of the target choice (ViewpointParams::tour): per candidate, the length
// of a short open tour from it through the other candidates.
#pragma once

#include <optional>
#include <vector>

#include "gvdtg/planner/viewpoint_selector.hpp"
#include "gvdtg/topology/connectivity_oracle.hpp"
#include "gvdtg/topology/distance_cache.hpp"
#include "gvdtg/topology/topo_graph.hpp"

namespace gvdtg::planner::internal {

/// A candidate as the tour ordering sees it.
struct TourStop {
  Point2 target;
  std::optional<topology::VertexRef> anchor;  ///< graph vertex it is reached from, if any
  double cost = 0.0;                          ///< its C
  bool pocket = false;                        ///< deferred (ViewpointParams::pocket_gain_m2)
};

/// There are pocket stops to defer: some eligible (not blacklisted) stop is a pocket, another is not.
bool deferPockets(const std::vector<TourStop>& stops, const ViewpointSelector& selector);

/// Per stop: the onward tour length from it through the other stops [m]. The cheapest
/// tour_max_candidates stops by C (blacklisted and deferred ones left out) make the tour; the
/// others get the longest member's tour, so they rank behind the members and among themselves by C.
std::vector<double> onwardTours(const std::vector<TourStop>& stops, const topology::TopoGraph& graph,
                                topology::DistanceCache& distances, topology::ConnectivityOracle& oracle,
                                const ViewpointSelector& selector, const ViewpointParams& vp);

/// The tour's n x n distance matrix (row-major) between stops[members[k]]: straight when short
/// and connected, else through the graph between their anchors plus both final legs; 1.5 x
/// straight when a stop has no anchor or the graph does not join them.
/// `distances` keeps the graph searches between cycles.
std::vector<double> tourDistances(const std::vector<TourStop>& stops, const std::vector<std::size_t>& members,
                                  const topology::TopoGraph& graph, topology::DistanceCache& distances,
                                  topology::ConnectivityOracle& oracle);

}  // namespace gvdtg::planner::internal
