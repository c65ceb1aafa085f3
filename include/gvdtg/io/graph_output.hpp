// SPDX-License-Identifier: BSD-3-Clause
// The output of `gvdtg topo`: the GVD-TG stages' state as graph.json and as a figure (topology.png).
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gvdtg/grid/occupancy_grid.hpp"
#include "gvdtg/gvd/gvd_node.hpp"
#include "gvdtg/io/figures.hpp"
#include "gvdtg/topology/mean_shift.hpp"
#include "gvdtg/topology/regions.hpp"
#include "gvdtg/topology/topo_graph.hpp"

namespace gvdtg::planner {
class GvdtgPlanner;
}

namespace gvdtg::io {

/// A copy of what the perception stages hold after a cycle, independent of the planner object.
struct TopologySnapshot {
  std::string map;                                    ///< map name
  std::optional<Point2> robot;                        ///< robot position used for M_high [m]
  std::vector<GvdNode> gvd_nodes;                     ///< ascending id
  std::vector<topology::TopoNode> topo_nodes;         ///< ascending id, with members
  std::vector<topology::Edge> edges;                  ///< path from a to b [m]
  std::vector<int> frontiers;                         ///< GVD node ids that are frontiers, ascending
  std::vector<topology::Region> regions;              ///< topology::RegionMap of the graph, ascending id
  std::vector<int> gvd_region;                        ///< region of each gvd_nodes entry, -1 when none
  std::vector<std::pair<std::string, double>> stats;  ///< counters in output order (name, value)
};

/// Snapshot of `planner` after updateStages(): nodes, centres, edges, frontiers and stats
/// (node/edge counts per kind, components, stranded nodes, bandwidth, cache hits/misses/hit rate,
/// stage timings).
TopologySnapshot snapshotOf(const planner::GvdtgPlanner& planner, std::string map_name, std::optional<Point2> robot);

/// graph.json text: {"map", "robot"?, "gvd_nodes": [{"id","x","y","r","region"}], "regions":
/// [{"id","passage","nodes","x","y","r_max","unknown_m2"}], "topo_nodes":
/// [{"id","x","y","members"}], "edges": [{"a": {"type": "topo"|"gvd", "id"}, "b": {…}, "kind":
/// "gvd"|"center"|"astar", "length", "path": [[x,y],…]}], "frontiers": [ids], "stats": {…}}.
/// Every path has at least two points (a's position first, b's last). Stats whose value is a
/// whole number are written as integers.
std::string graphJson(const TopologySnapshot& snapshot);

/// Writes graphJson() to `path` atomically. @throw IoError naming the path.
void writeGraphJson(const std::string& path, const TopologySnapshot& snapshot);

/// The topology figure: the map (Occupied dark, Unknown grey, Free light), GVD disks as thin
/// circles, GVD node centres in their region's colour (passages black), topological nodes (bigger, outlined), edges
/// coloured by kind, frontier nodes highlighted, the robot, and a legend under the map with the counts.
/// @throw InvalidMapError when the map is empty.
RgbImage renderTopologyFigure(const OccupancyGrid& map, const TopologySnapshot& snapshot,
                              const FigureOptions& opts = {});

/// Renders and writes a PNG atomically. @throw IoError naming the path.
void writeTopologyPng(const std::string& path, const OccupancyGrid& map, const TopologySnapshot& snapshot,
                      const FigureOptions& opts = {});

/// Colours of the topology figure ({r, g, b}).
namespace topology_colours {
inline constexpr std::array<std::uint8_t, 3> kGvdDisk{90, 150, 230};      ///< disk outlines (blended)
inline constexpr std::array<std::uint8_t, 3> kGvdNode{20, 80, 200};       ///< GVD node centres
inline constexpr std::array<std::uint8_t, 3> kTopoNode{255, 150, 0};      ///< topological centres
inline constexpr std::array<std::uint8_t, 3> kEdgeGvd{0, 150, 140};       ///< GVD ↔ GVD edges
inline constexpr std::array<std::uint8_t, 3> kEdgeCenter{170, 120, 200};  ///< GVD ↔ centre edges
inline constexpr std::array<std::uint8_t, 3> kEdgeAStar{230, 0, 130};     ///< A* join edges
inline constexpr std::array<std::uint8_t, 3> kFrontier{230, 30, 30};      ///< frontier GVD nodes
inline constexpr std::array<std::uint8_t, 3> kRobot{0, 170, 0};           ///< robot position
}  // namespace topology_colours

}  // namespace gvdtg::io
