// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg_ros/conversions.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "gvdtg/common/error.hpp"
#include "gvdtg/io/map_io.hpp"

namespace gvdtg::ros1 {

void GridConversionParams::validate() const {
  if (occupied_threshold < 1 || occupied_threshold > 100)
    throw InvalidParamsError("occupied_threshold = " + std::to_string(occupied_threshold) + "; must be in 1..100");
  if (free_threshold < 0 || free_threshold > occupied_threshold)
    throw InvalidParamsError("free_threshold = " + std::to_string(free_threshold) +
                             "; must be in 0..occupied_threshold (" + std::to_string(occupied_threshold) + ")");
}

CellState toCellState(std::int8_t value, const GridConversionParams& params) {
  if (value < 0) return CellState::Unknown;
  if (value >= params.occupied_threshold) return CellState::Occupied;
  if (value < params.free_threshold) return CellState::Free;
  return CellState::Unknown;
}

namespace {

double yawOf(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

geometry_msgs::Quaternion quaternionOfYaw(double yaw) {
  geometry_msgs::Quaternion q;
  q.w = std::cos(0.5 * yaw);
  q.z = std::sin(0.5 * yaw);
  return q;
}

geometry_msgs::Point pointOf(Point2 p, double z = 0.0) {
  geometry_msgs::Point out;
  out.x = p.x;
  out.y = p.y;
  out.z = z;
  return out;
}

std_msgs::ColorRGBA rgba(float r, float g, float b, float a) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

}  // namespace

OccupancyGrid fromMessage(const nav_msgs::OccupancyGrid& msg, const GridConversionParams& params) {
  const auto& info = msg.info;
  if (info.width == 0 || info.height == 0 || info.width > static_cast<unsigned>(io::kMaxMapDimension) ||
      info.height > static_cast<unsigned>(io::kMaxMapDimension)) {
    throw InvalidMapError("fromMessage(): map is " + std::to_string(info.width) + "x" + std::to_string(info.height) +
                          " cells; width and height must be in 1.." + std::to_string(io::kMaxMapDimension));
  }
  const std::size_t expected = static_cast<std::size_t>(info.width) * info.height;
  if (msg.data.size() != expected) {
    throw InvalidMapError("fromMessage(): map data has " + std::to_string(msg.data.size()) + " cells, expected " +
                          std::to_string(info.width) + "x" + std::to_string(info.height) + " = " +
                          std::to_string(expected));
  }
  if (!std::isfinite(info.resolution) || info.resolution <= 0.0f) {
    throw InvalidMapError("fromMessage(): resolution " + std::to_string(info.resolution) + " must be finite and > 0");
  }
  const auto& o = info.origin;
  if (!std::isfinite(o.position.x) || !std::isfinite(o.position.y) || !std::isfinite(o.position.z) ||
      !std::isfinite(o.orientation.x) || !std::isfinite(o.orientation.y) || !std::isfinite(o.orientation.z) ||
      !std::isfinite(o.orientation.w)) {
    std::ostringstream os;
    os << "fromMessage(): map origin (" << o.position.x << ", " << o.position.y << ", " << o.position.z
       << ") / orientation (" << o.orientation.x << ", " << o.orientation.y << ", " << o.orientation.z << ", "
       << o.orientation.w << ") is not finite";
    throw InvalidMapError(os.str());
  }
  const double yaw = yawOf(info.origin.orientation);
  if (!std::isfinite(yaw) || std::abs(yaw) > 1e-3) {
    throw InvalidMapError("fromMessage(): map origin is rotated by " + std::to_string(yaw) +
                          " rad; only axis-aligned maps (yaw 0) are supported");
  }
  OccupancyGrid grid(static_cast<int>(info.width), static_cast<int>(info.height), info.resolution,
                     Point2{info.origin.position.x, info.origin.position.y});
  for (std::size_t i = 0; i < expected; ++i) grid[i] = toCellState(msg.data[i], params);
  return grid;
}

void applyUpdate(const map_msgs::OccupancyGridUpdate& update, const GridConversionParams& params, OccupancyGrid& grid) {
  const std::size_t expected = static_cast<std::size_t>(update.width) * update.height;
  if (update.data.size() != expected) {
    throw InvalidMapError("applyUpdate(): update data has " + std::to_string(update.data.size()) + " cells, expected " +
                          std::to_string(update.width) + "x" + std::to_string(update.height) + " = " +
                          std::to_string(expected));
  }
  const long long x1 = static_cast<long long>(update.x) + update.width;
  const long long y1 = static_cast<long long>(update.y) + update.height;
  if (update.x < 0 || update.y < 0 || x1 > grid.width() || y1 > grid.height()) {
    std::ostringstream os;
    os << "applyUpdate(): patch [" << update.x << ", " << x1 << ") x [" << update.y << ", " << y1 << ") leaves the "
       << grid.width() << "x" << grid.height() << " map";
    throw InvalidMapError(os.str());
  }
  for (unsigned r = 0; r < update.height; ++r) {
    for (unsigned c = 0; c < update.width; ++c) {
      grid(update.x + static_cast<int>(c), update.y + static_cast<int>(r)) =
          toCellState(update.data[static_cast<std::size_t>(r) * update.width + c], params);
    }
  }
}

namespace {
std::int8_t toValue(CellState s) {
  return s == CellState::Free ? 0 : s == CellState::Occupied ? 100 : -1;
}
}  // namespace

nav_msgs::OccupancyGrid toMessage(const OccupancyGrid& grid, const std::string& frame, const ros::Time& stamp) {
  nav_msgs::OccupancyGrid msg;
  msg.header.frame_id = frame;
  msg.header.stamp = stamp;
  msg.info.map_load_time = stamp;
  msg.info.width = static_cast<unsigned>(grid.width());
  msg.info.height = static_cast<unsigned>(grid.height());
  msg.info.resolution = static_cast<float>(grid.resolution());
  msg.info.origin.position.x = grid.origin().x;
  msg.info.origin.position.y = grid.origin().y;
  msg.info.origin.orientation.w = 1.0;
  msg.data.resize(grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) msg.data[i] = toValue(grid[i]);
  return msg;
}

map_msgs::OccupancyGridUpdate toUpdate(const OccupancyGrid& grid, const CellRect& rect, const std::string& frame,
                                       const ros::Time& stamp) {
  const CellRect r = rect.intersected(grid.bounds());
  map_msgs::OccupancyGridUpdate msg;
  msg.header.frame_id = frame;
  msg.header.stamp = stamp;
  msg.x = r.x0;
  msg.y = r.y0;
  msg.width = static_cast<unsigned>(r.width());
  msg.height = static_cast<unsigned>(r.height());
  msg.data.reserve(static_cast<std::size_t>(r.width()) * static_cast<std::size_t>(r.height()));
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x) msg.data.push_back(toValue(grid(x, y)));
  return msg;
}

sensor_msgs::LaserScan toLaserScan(const sim::Scan& scan, double scan_time_s, const std::string& frame,
                                   const ros::Time& stamp) {
  sensor_msgs::LaserScan msg;
  msg.header.frame_id = frame;
  msg.header.stamp = stamp;
  msg.angle_min = static_cast<float>(scan.angle_min);
  msg.angle_increment = static_cast<float>(scan.angle_step);
  msg.angle_max =
      static_cast<float>(scan.angle_min + static_cast<double>(scan.size() > 0 ? scan.size() - 1 : 0) * scan.angle_step);
  msg.time_increment = 0.0f;  // the simulated sweep is instantaneous
  msg.scan_time = static_cast<float>(scan_time_s);
  msg.range_min = static_cast<float>(scan.range_min);
  msg.range_max = static_cast<float>(scan.range_max);
  msg.ranges.resize(scan.size());
  const float inf = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const float r = scan.ranges[i];
    msg.ranges[i] = std::isnan(r) ? -inf : scan.hit[i] ? r : inf;
  }
  return msg;
}

std::vector<Point2> fromPath(const nav_msgs::Path& path) {
  std::vector<Point2> out;
  out.reserve(path.poses.size());
  for (const auto& p : path.poses) out.push_back({p.pose.position.x, p.pose.position.y});
  return out;
}

std::vector<Point2> fromPolygon(const geometry_msgs::PolygonStamped& polygon, const std::string& frame) {
  if (!polygon.header.frame_id.empty() && polygon.header.frame_id != frame) {
    throw InvalidParamsError("boundary in frame '" + polygon.header.frame_id + "', not in the map frame '" + frame +
                             "' (it is not transformed)");
  }
  std::vector<Point2> out;
  out.reserve(polygon.polygon.points.size());
  for (const auto& p : polygon.polygon.points) out.push_back({p.x, p.y});
  return out;
}

bool updateIsCurrent(const ros::Time& update, const ros::Time& map) {
  return update.isZero() || map.isZero() || update >= map;
}

bool needsReanchor(const OccupancyGrid& before, const OccupancyGrid& after) {
  if (before.empty()) return false;
  return !before.sameGeometry(after);
}

Pose2 toPose2(const geometry_msgs::Transform& transform) {
  return {transform.translation.x, transform.translation.y, wrapAngle(yawOf(transform.rotation))};
}

geometry_msgs::PoseStamped toPoseStamped(Point2 goal, double yaw, const std::string& frame, const ros::Time& stamp) {
  geometry_msgs::PoseStamped msg;
  msg.header.frame_id = frame;
  msg.header.stamp = stamp;
  msg.pose.position = pointOf(goal);
  msg.pose.orientation = quaternionOfYaw(yaw);
  return msg;
}

nav_msgs::Path toPath(const std::vector<Point2>& path, const std::string& frame, const ros::Time& stamp) {
  nav_msgs::Path msg;
  msg.header.frame_id = frame;
  msg.header.stamp = stamp;
  double yaw = 0.0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (i + 1 < path.size() && distance(path[i], path[i + 1]) > 0.0)
      yaw = std::atan2(path[i + 1].y - path[i].y, path[i + 1].x - path[i].x);
    msg.poses.push_back(toPoseStamped(path[i], yaw, frame, stamp));
  }
  return msg;
}

geometry_msgs::PoseArray toPoseArray(const std::vector<Point2>& points, const std::string& frame,
                                     const ros::Time& stamp) {
  geometry_msgs::PoseArray msg;
  msg.header.frame_id = frame;
  msg.header.stamp = stamp;
  for (const Point2& p : points) {
    geometry_msgs::Pose pose;
    pose.position = pointOf(p);
    pose.orientation.w = 1.0;
    msg.poses.push_back(pose);
  }
  return msg;
}

geometry_msgs::PointStamped toPointStamped(Point2 p, const std::string& frame, const ros::Time& stamp) {
  geometry_msgs::PointStamped msg;
  msg.header.frame_id = frame;
  msg.header.stamp = stamp;
  msg.point = pointOf(p);
  return msg;
}

namespace {

// One marker per namespace, ids in the order of kMarkerNamespaces.
struct MarkerBuilder {
  const std::string& frame;
  const ros::Time& stamp;
  visualization_msgs::MarkerArray out;
  int id = 0;

  visualization_msgs::Marker base(const std::string& ns, int type) {
    visualization_msgs::Marker m;
    m.header.frame_id = frame;
    m.header.stamp = stamp;
    m.ns = ns;
    m.id = id++;
    m.type = type;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    return m;
  }
  void finish(visualization_msgs::Marker& m, bool empty) {
    if (empty) m.action = visualization_msgs::Marker::DELETE;
    out.markers.push_back(std::move(m));
  }
};

// The graph layers, looked up by name: a layer the planner does not have is drawn as empty, so
// that its markers are deleted.
void addGraphMarkers(MarkerBuilder& b, const DebugLayers& debug) {
  static const std::vector<DebugCircle> kNoCircles;
  static const std::vector<std::vector<Point2>> kNoLines;
  const std::vector<DebugCircle>* gvd = debug.circleLayer("gvd_nodes");
  const std::vector<DebugCircle>* topo = debug.circleLayer("topo_nodes");
  const std::vector<std::vector<Point2>>* edges = debug.polylineLayer("edges");
  // GVD disks: one flat cylinder per node would be many markers; a SPHERE_LIST cannot vary radii,
  // so disks are drawn as a TRIANGLE_LIST fan per node (one marker for all).
  {
    auto m = b.base("gvd_nodes", visualization_msgs::Marker::TRIANGLE_LIST);
    m.scale.x = m.scale.y = m.scale.z = 1.0;
    m.color = rgba(0.2f, 0.6f, 1.0f, 0.25f);
    constexpr int kSegments = 16;
    for (const DebugCircle& c : gvd ? *gvd : kNoCircles) {
      for (int k = 0; k < kSegments; ++k) {
        const double a0 = 2.0 * M_PI * k / kSegments, a1 = 2.0 * M_PI * (k + 1) / kSegments;
        m.points.push_back(pointOf({c.x, c.y}, 0.01));
        m.points.push_back(pointOf({c.x + c.r * std::cos(a0), c.y + c.r * std::sin(a0)}, 0.01));
        m.points.push_back(pointOf({c.x + c.r * std::cos(a1), c.y + c.r * std::sin(a1)}, 0.01));
      }
    }
    b.finish(m, m.points.empty());
  }
  {
    auto m = b.base("topo_nodes", visualization_msgs::Marker::SPHERE_LIST);
    m.scale.x = m.scale.y = m.scale.z = 0.15;
    m.color = rgba(1.0f, 0.5f, 0.0f, 1.0f);
    for (const DebugCircle& c : topo ? *topo : kNoCircles) m.points.push_back(pointOf({c.x, c.y}, 0.05));
    b.finish(m, m.points.empty());
  }
  // Edges and region outlines: one line list each, every polyline as its segments.
  auto lineList = [&](const char* ns, const std::vector<std::vector<Point2>>* layer, float r, float g, float bl,
                      double z) {
    auto m = b.base(ns, visualization_msgs::Marker::LINE_LIST);
    m.scale.x = 0.03;
    m.color = rgba(r, g, bl, 1.0f);
    for (const auto& line : layer ? *layer : kNoLines) {
      for (std::size_t i = 0; i + 1 < line.size(); ++i) {
        m.points.push_back(pointOf(line[i], z));
        m.points.push_back(pointOf(line[i + 1], z));
      }
    }
    b.finish(m, m.points.empty());
  };
  lineList("topo_edges", edges, 1.0f, 0.8f, 0.0f, 0.04);
  lineList("regions", debug.polylineLayer("regions"), 1.0f, 0.85f, 0.35f, 0.02);
}

void addTargetMarkers(MarkerBuilder& b, const DebugLayers& debug) {
  {
    auto m = b.base("chosen", visualization_msgs::Marker::SPHERE);
    m.scale.x = m.scale.y = m.scale.z = 0.3;
    m.color = rgba(1.0f, 0.0f, 1.0f, 0.9f);
    if (debug.chosen) m.pose.position = pointOf(debug.chosen->target, 0.1);
    b.finish(m, !debug.chosen);
  }
  auto m = b.base("chosen_cost", visualization_msgs::Marker::TEXT_VIEW_FACING);
  m.scale.z = 0.25;
  m.color = rgba(1.0f, 1.0f, 1.0f, 1.0f);
  if (debug.chosen) {
    // Whatever terms the planner gave, in its order.
    const DebugCandidate& c = *debug.chosen;
    std::ostringstream os;
    os.precision(3);
    os << "C=" << c.total;
    for (const CostTerm& t : c.terms) os << ' ' << t.name << '=' << t.value;
    m.text = os.str();
    m.pose.position = pointOf(c.target, 0.5);
  }
  b.finish(m, !debug.chosen);
}

}  // namespace

visualization_msgs::MarkerArray toMarkers(const DebugLayers& debug, const std::string& frame, const ros::Time& stamp) {
  MarkerBuilder b{frame, stamp, {}};
  addGraphMarkers(b, debug);
  {
    auto m = b.base("frontiers", visualization_msgs::Marker::POINTS);
    m.scale.x = m.scale.y = 0.05;
    m.color = rgba(0.0f, 0.9f, 0.2f, 1.0f);
    for (const Point2& p : debug.frontiers) m.points.push_back(pointOf(p, 0.02));
    b.finish(m, m.points.empty());
  }
  {
    auto m = b.base("blacklisted", visualization_msgs::Marker::POINTS);
    m.scale.x = m.scale.y = 0.08;
    m.color = rgba(0.9f, 0.0f, 0.0f, 1.0f);
    for (const Point2& p : debug.blacklisted) m.points.push_back(pointOf(p, 0.03));
    b.finish(m, m.points.empty());
  }
  addTargetMarkers(b, debug);
  return std::move(b.out);
}

std::string radiusWarning(double robot_radius, double inflation_radius) {
  if (!(inflation_radius > robot_radius)) return "";
  std::ostringstream os;
  os.precision(3);
  os << "~robot_radius " << robot_radius << " m is below the costmap's inflation radius " << inflation_radius
     << " m: gvdtg chooses goals and paths that keep only " << robot_radius
     << " m off walls, move_base rejects or aborts the goals inside its inflation, and gvdtg blacklists them "
        "(rooms behind narrow doors are then left). Set ~robot_radius to the radius the costmap keeps clear.";
  return os.str();
}

std::string statusText(PlanStatus status, const std::string& reason) {
  std::string s = status == PlanStatus::Goal ? "exploring" : status == PlanStatus::Done ? "done" : "stuck";
  if (!reason.empty()) s += ": " + reason;
  return s;
}

}  // namespace gvdtg::ros1
