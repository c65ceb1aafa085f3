// SPDX-License-Identifier: BSD-3-Clause
// Regions of the explored free space (rooms, halls, corridor segments, doors) read off the
// topological graph: its GVD nodes split where the clearance narrows.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "gvdtg/common/types.hpp"
#include "gvdtg/grid/occupancy_grid.hpp"
#include "gvdtg/topology/mean_shift.hpp"
#include "gvdtg/topology/topo_graph.hpp"

namespace gvdtg::topology {

/// One region: GVD nodes joined by graph edges that pass no constriction (see RegionMap).
struct Region {
  int id = -1;                ///< 0, 1, ... in the order of each region's smallest GVD node id
  bool passage = false;       ///< door nodes (a door, a narrow corridor) between two floor regions
  std::size_t nodes = 0;      ///< GVD nodes in it
  Point2 centroid;            ///< mean position of its nodes [m]
  double radius_max_m = 0.0;  ///< largest clearance of its nodes [m]
  /// What it still owes: Unknown cells inside its nodes' disks (a GVD radius is not stopped by
  /// Unknown), each cell counted once [m²].
  double unknown_m2 = 0.0;
  /// Where it lies: the convex hull of its nodes' disks (each disk by 8 points on its circle),
  /// counter-clockwise and closed (the first point repeated last) [m]. A region that is not
  /// convex (an L-shaped room) is drawn larger than it is.
  std::vector<Point2> outline;
};

/// The door radius GvdtgPlanner::regions() and the planner's debug layers use [m].
inline constexpr double kDoorRadiusM = 0.55;

/// The regions of a graph, rebuilt from scratch by build() (O(vertices + edges), plus a probe of
/// the floor along the edges whose ends' disks do not show them wide).
///
/// A door node is a GVD node narrower than door_radius_m with Occupied cells within
/// door_radius_m in two opposite directions (a door's frames, a narrow corridor's walls; a node
/// in a room's corner or beside one wall is none). The other vertices (GVD nodes
/// and topological centres) are floor. Two floor vertices joined by a graph edge are in one
/// region unless the edge passes such a constriction (the disks of two rooms' nodes often touch
/// through a door with no node in it); door nodes joined by an edge are in one component. A door
/// component that touches two or more floor regions is a passage between them; one that touches
/// a single floor region belongs to it (a niche); one that touches none is a region of its own
/// (a maze of narrow corridors). Region ids are renumbered at every build(): compare regions
/// within one cycle only.
class RegionMap {
 public:
  /// `map` is the map the graph was built on; its Occupied cells bound the clearance along edges.
  void build(const TopoGraph& graph, const MeanShift& clusters, const OccupancyGrid& map, double door_radius_m);
  /// The region of the GVD node `gvd_id`; -1 when it is no vertex of the graph.
  int regionOf(int gvd_id) const;
  /// The region of a vertex: a GVD node's, or a topological centre's floor region (-1 when its
  /// floor component holds no GVD node, or it is no vertex).
  int regionOfVertex(VertexRef v) const;
  const std::vector<Region>& regions() const { return regions_; }
  void clear();

 private:
  void addOutlines(const std::vector<char>& gvd, const std::vector<Point2>& pos, const std::vector<double>& radius);
  void addUnknownArea(const OccupancyGrid& map, const std::vector<char>& gvd, const std::vector<Point2>& pos,
                      const std::vector<double>& radius);
  std::vector<int> region_of_dense_;  // by the graph arrays' dense number
  std::shared_ptr<const GraphArrays> arrays_;
  std::vector<Region> regions_;
};

}  // namespace gvdtg::topology
