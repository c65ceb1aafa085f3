// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/io/graph_output.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <map>

#include "gvdtg/io/map_io.hpp"
#include "gvdtg/planner/gvdtg_planner.hpp"

namespace gvdtg::io {
namespace {

using Json = nlohmann::ordered_json;

Json vertexJson(const topology::VertexRef& v) {
  return Json{{"type", v.type == topology::VertexType::Topo ? "topo" : "gvd"}, {"id", v.id}};
}

}  // namespace

TopologySnapshot snapshotOf(const planner::GvdtgPlanner& p, std::string map_name, std::optional<Point2> robot) {
  TopologySnapshot s;
  s.map = std::move(map_name);
  s.robot = robot;
  s.gvd_nodes = p.sampler().nodes();
  s.topo_nodes = p.clusters().topoNodes(true);
  s.edges = p.graph().edges();
  s.frontiers = p.frontierDetector().frontiers();
  const topology::RegionMap regions = p.regions();
  s.regions = regions.regions();
  s.gvd_region.reserve(s.gvd_nodes.size());
  for (const GvdNode& n : s.gvd_nodes) s.gvd_region.push_back(regions.regionOf(n.id));
  std::map<topology::EdgeKind, std::size_t> by_kind;
  for (const auto& e : s.edges) ++by_kind[e.kind];
  const topology::GraphStats& g = p.graph().stats();
  const topology::ConnectivityStats& c = p.oracle().stats();
  const planner::CycleTimings& t = p.lastTimings();
  auto add = [&s](const char* name, double v) { s.stats.emplace_back(name, v); };
  add("gvd_nodes", static_cast<double>(s.gvd_nodes.size()));
  add("topo_nodes", static_cast<double>(s.topo_nodes.size()));
  add("edges", static_cast<double>(s.edges.size()));
  add("edges_gvd", static_cast<double>(by_kind[topology::EdgeKind::Gvd]));
  add("edges_center", static_cast<double>(by_kind[topology::EdgeKind::Center]));
  add("edges_astar", static_cast<double>(by_kind[topology::EdgeKind::AStar]));
  add("frontiers", static_cast<double>(s.frontiers.size()));
  add("regions", static_cast<double>(s.regions.size()));
  add("components", static_cast<double>(g.components));
  add("stranded", static_cast<double>(g.stranded));
  add("astar_failures", static_cast<double>(g.astar_failures));
  add("bandwidth_m", p.clusters().bandwidth());
  add("cache_hits", static_cast<double>(c.hits));
  add("cache_misses", static_cast<double>(c.misses));
  add("cache_hit_rate", c.hitRate());
  add("cache_size", static_cast<double>(p.oracle().cacheSize()));
  add("denoise_ms", t.denoise_ms);
  add("gvd_ms", t.gvd_ms);
  add("connectivity_ms", t.connectivity_ms);
  add("clustering_ms", t.clustering_ms);
  add("graph_ms", t.graph_ms);
  add("frontier_ms", t.frontier_ms);
  add("total_ms", t.total_ms);
  return s;
}

std::string graphJson(const TopologySnapshot& s) {
  Json j;
  j["map"] = s.map;
  if (s.robot) j["robot"] = {s.robot->x, s.robot->y};
  Json gvd = Json::array();
  for (std::size_t i = 0; i < s.gvd_nodes.size(); ++i) {
    const GvdNode& n = s.gvd_nodes[i];
    const int region = i < s.gvd_region.size() ? s.gvd_region[i] : -1;
    gvd.push_back({{"id", n.id}, {"x", n.position.x}, {"y", n.position.y}, {"r", n.radius_m}, {"region", region}});
  }
  j["gvd_nodes"] = std::move(gvd);
  Json regions = Json::array();
  for (const topology::Region& r : s.regions) {
    Json outline = Json::array();
    for (const Point2& q : r.outline) outline.push_back({q.x, q.y});
    regions.push_back({{"id", r.id},
                       {"passage", r.passage},
                       {"nodes", r.nodes},
                       {"x", r.centroid.x},
                       {"y", r.centroid.y},
                       {"r_max", r.radius_max_m},
                       {"unknown_m2", r.unknown_m2},
                       {"outline", std::move(outline)}});
  }
  j["regions"] = std::move(regions);
  Json topo = Json::array();
  for (const topology::TopoNode& n : s.topo_nodes) {
    topo.push_back({{"id", n.id}, {"x", n.position.x}, {"y", n.position.y}, {"members", n.members}});
  }
  j["topo_nodes"] = std::move(topo);
  Json edges = Json::array();
  for (const topology::Edge& e : s.edges) {
    Json path = Json::array();
    for (const Point2& q : e.path) path.push_back({q.x, q.y});
    if (path.size() == 1) path.push_back(path.front());  // coincident endpoints: still a 2-point polyline
    edges.push_back({{"a", vertexJson(e.a)},
                     {"b", vertexJson(e.b)},
                     {"kind", topology::toString(e.kind)},
                     {"length", e.length_m},
                     {"path", std::move(path)}});
  }
  j["edges"] = std::move(edges);
  j["frontiers"] = s.frontiers;
  Json stats = Json::object();
  for (const auto& [name, v] : s.stats) {
    if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 9e15) {
      stats[name] = static_cast<std::int64_t>(v);
    } else if (std::isfinite(v)) {
      stats[name] = v;
    } else {
      stats[name] = nullptr;
    }
  }
  j["stats"] = std::move(stats);
  return j.dump(1) + "\n";
}

void writeGraphJson(const std::string& path, const TopologySnapshot& s) {
  writeFileAtomic(path, graphJson(s));
}

}  // namespace gvdtg::io
