// SPDX-License-Identifier: BSD-3-Clause
// ROS 1 messages <-> gvdtg library types. Pure functions: no node handle, no roscore, no logging,
// so they are unit-tested offline and a ROS 2 port only swaps the message headers.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/PolygonStamped.h>
#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Transform.h>
#include <map_msgs/OccupancyGridUpdate.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <sensor_msgs/LaserScan.h>
#include <visualization_msgs/MarkerArray.h>

#include "gvdtg/grid/occupancy_grid.hpp"
#include "gvdtg/planner/exploration_planner.hpp"
#include "gvdtg/sim/lidar.hpp"

namespace gvdtg::ros1 {

/// How nav_msgs/OccupancyGrid values (-1 unknown, 0..100 occupancy %) map to CellState.
struct GridConversionParams {
  int occupied_threshold = 65;  ///< value >= this is Occupied [%], 1..100
  int free_threshold = 25;      ///< value < this (and >= 0) is Free [%], 0..occupied_threshold;
                                ///< values in between, and -1 or any other negative, are Unknown

  /// @throw InvalidParamsError naming the field and its value.
  void validate() const;
};

/// One message value -> cell state (values above 100 read as Occupied).
CellState toCellState(std::int8_t value, const GridConversionParams& params);

/// nav_msgs/OccupancyGrid -> gvdtg::OccupancyGrid, same index order (row 0 = bottom).
/// @throw InvalidMapError if data.size() != width*height, width/height is 0 or too large,
///        resolution is not finite and > 0, or the origin is rotated (|yaw| > 1e-3 rad).
OccupancyGrid fromMessage(const nav_msgs::OccupancyGrid& msg, const GridConversionParams& params);

/// Writes a map_msgs/OccupancyGridUpdate patch into `grid` (as received after `fromMessage`).
/// @throw InvalidMapError if the patch's data size is not width*height or it leaves the grid.
void applyUpdate(const map_msgs::OccupancyGridUpdate& update, const GridConversionParams& params, OccupancyGrid& grid);

/// Whether a map_msgs/OccupancyGridUpdate stamped `update` is to be applied to the full map stamped
/// `map`: not when it is older. ROS 1 does not order /map and /map_updates, so a patch published
/// before a full map can arrive after it; its cells are in that map already, and its offsets are
/// cells of the map it was cut from, whose origin may differ (the map grew): written into the new
/// map, its cells would land displaced by the shift. A zero stamp on either side orders nothing.
bool updateIsCurrent(const ros::Time& update, const ros::Time& map);

/// gvdtg::OccupancyGrid -> nav_msgs/OccupancyGrid: Free 0, Occupied 100, Unknown -1, same index order.
nav_msgs::OccupancyGrid toMessage(const OccupancyGrid& grid, const std::string& frame, const ros::Time& stamp);

/// The cells of `rect` (grid cell coordinates, inside the grid) as a patch of `grid`, values as in toMessage().
map_msgs::OccupancyGridUpdate toUpdate(const OccupancyGrid& grid, const CellRect& rect, const std::string& frame,
                                       const ros::Time& stamp);

/// A simulated scan as sensor_msgs/LaserScan in the sensor's frame (REP 117: a beam without a
/// return reads +inf, a reading dropped below range_min reads -inf). `scan_time_s` = 1 / rate.
sensor_msgs::LaserScan toLaserScan(const sim::Scan& scan, double scan_time_s, const std::string& frame,
                                   const ros::Time& stamp);

/// Points of a nav_msgs/Path.
std::vector<Point2> fromPath(const nav_msgs::Path& path);

/// The vertices of an exploration boundary (x, y; z is ignored). The polygon must be in `frame`
/// (an empty frame_id counts as it): the planner works in the map frame and the boundary is not
/// transformed. No vertices clears the boundary.
/// @throw InvalidParamsError naming the message's frame when it is another one.
std::vector<Point2> fromPolygon(const geometry_msgs::PolygonStamped& polygon, const std::string& frame);

/// True when a planner that planned on `before` must be told (ExplorationPlanner::reanchor()) before
/// it plans on `after`: size, resolution or origin differ. An empty `before` never needs it.
bool needsReanchor(const OccupancyGrid& before, const OccupancyGrid& after);

/// Planar pose of a transform (x, y and the yaw of its rotation about z).
Pose2 toPose2(const geometry_msgs::Transform& transform);

/// Goal message: position `goal`, heading `yaw`.
geometry_msgs::PoseStamped toPoseStamped(Point2 goal, double yaw, const std::string& frame, const ros::Time& stamp);

/// Path message; each pose heads towards the next point (the last keeps the previous heading).
nav_msgs::Path toPath(const std::vector<Point2>& path, const std::string& frame, const ros::Time& stamp);

/// Frontier points as a PoseArray (identity orientations).
geometry_msgs::PoseArray toPoseArray(const std::vector<Point2>& points, const std::string& frame,
                                     const ros::Time& stamp);

geometry_msgs::PointStamped toPointStamped(Point2 p, const std::string& frame, const ros::Time& stamp);

/// Marker namespaces produced by toMarkers(), one marker per namespace (plus a text marker).
inline const std::vector<std::string> kMarkerNamespaces = {"gvd_nodes", "topo_nodes",  "topo_edges", "regions",
                                                           "frontiers", "blacklisted", "chosen",     "chosen_cost"};

/// RViz markers of a plan's debug layers: the circle layers "gvd_nodes" (disks, diameter =
/// clearance) and "topo_nodes" (spheres), the polyline layers "edges" and "regions" (the regions'
/// outlines; line lists), frontiers,
/// blacklisted frontiers, the chosen target and a text with its cost terms by name. Every namespace
/// is always present (empty or absent layers become DELETE markers), so stale markers disappear in
/// RViz.
visualization_msgs::MarkerArray toMarkers(const DebugLayers& debug, const std::string& frame, const ros::Time& stamp);

/// What goes wrong when gvdtg's robot disk (`robot_radius` [m]) is smaller than the navigation
/// stack's costmap inflation radius (`inflation_radius` [m], 0 = not given): an empty string when
/// they are consistent, else one line for the log.
std::string radiusWarning(double robot_radius, double inflation_radius);

/// "exploring", "done", "stuck" (+ ": reason" when the reason is not empty).
std::string statusText(PlanStatus status, const std::string& reason);

}  // namespace gvdtg::ros1
