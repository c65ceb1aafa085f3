// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/io/graph_output.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "gvdtg/common/error.hpp"
#include "gvdtg/planner/gvdtg_planner.hpp"

namespace gvdtg::io {
namespace {

using Json = nlohmann::json;

// Two 1.5 m x 1 m rooms joined by a 0.5 m door, walls all round (0.05 m cells); the right room's
// far half is unknown, so GVD disks reaching into it are frontiers.
OccupancyGrid twoRooms(bool unknown_part) {
  OccupancyGrid g(64, 24, 0.05, {0.0, 0.0}, CellState::Free);
  for (int x = 0; x < 64; ++x) {
    g.set({x, 0}, CellState::Occupied);
    g.set({x, 23}, CellState::Occupied);
  }
  for (int y = 0; y < 24; ++y) {
    g.set({0, y}, CellState::Occupied);
    g.set({63, y}, CellState::Occupied);
    if (y < 7 || y > 16) g.set({31, y}, CellState::Occupied);  // the wall with a 10-cell door
  }
  if (unknown_part) {
    for (int y = 1; y < 23; ++y) {
      for (int x = 48; x < 63; ++x) g.set({x, y}, CellState::Unknown);
    }
  }
  return g;
}

// Runs the stages; `working` receives the planner's (denoised) working map.
TopologySnapshot runStages(const OccupancyGrid& g, Point2 robot, OccupancyGrid* working = nullptr) {
  planner::GvdtgPlanner p({}, 5);
  p.updateStages(g, {robot.x, robot.y, 0.0});
  if (working) *working = p.workingMap();
  return snapshotOf(p, "two_rooms", robot);
}

// Identifies a vertex as "topo:3" / "gvd:7".
std::string vertexName(const Json& v) {
  return v.at("type").get<std::string>() + ":" + std::to_string(v.at("id").get<int>());
}

TEST(GraphOutputTest, JsonOfTheStagesIsSelfConsistent) {
  const OccupancyGrid g = twoRooms(true);
  OccupancyGrid work;
  const TopologySnapshot s = runStages(g, {0.5, 0.6}, &work);
  const Json j = Json::parse(graphJson(s));
  EXPECT_EQ(j.at("map"), "two_rooms");
  ASSERT_EQ(j.at("gvd_nodes").size(), s.gvd_nodes.size());
  ASSERT_FALSE(s.gvd_nodes.empty());
  ASSERT_FALSE(s.edges.empty());

  std::map<std::string, std::pair<double, double>> pos;
  for (const Json& n : j.at("gvd_nodes")) {
    pos["gvd:" + std::to_string(n.at("id").get<int>())] = {n.at("x"), n.at("y")};
    EXPECT_GT(n.at("r").get<double>(), 0.0);
    // Every node centre is a free cell of the working (denoised) map the stages ran on.
    const CellIndex c = work.worldToCell({n.at("x"), n.at("y")});
    EXPECT_EQ(work.get(c.x, c.y), CellState::Free);
  }
  // Regions: every node in one of the listed regions, whose node counts add up.
  std::map<int, std::size_t> per_region;
  for (const Json& n : j.at("gvd_nodes")) ++per_region[n.at("region").get<int>()];
  ASSERT_FALSE(j.at("regions").empty());
  for (const Json& r : j.at("regions")) EXPECT_EQ(per_region[r.at("id").get<int>()], r.at("nodes").get<std::size_t>());
  EXPECT_EQ(per_region.count(-1), 0u);
  EXPECT_EQ(per_region.size(), j.at("regions").size());
  std::set<int> gvd_ids;
  for (const auto& n : s.gvd_nodes) gvd_ids.insert(n.id);
  for (const Json& t : j.at("topo_nodes")) {
    pos["topo:" + std::to_string(t.at("id").get<int>())] = {t.at("x"), t.at("y")};
    for (const Json& m : t.at("members")) EXPECT_TRUE(gvd_ids.count(m.get<int>())) << "member " << m;
  }
  std::set<std::string> kinds;
  for (const Json& e : j.at("edges")) {
    const std::string a = vertexName(e.at("a"));
    const std::string b = vertexName(e.at("b"));
    ASSERT_TRUE(pos.count(a)) << "edge endpoint " << a << " is not a node";
    ASSERT_TRUE(pos.count(b)) << "edge endpoint " << b << " is not a node";
    const Json& path = e.at("path");
    ASSERT_GE(path.size(), 2u);
    EXPECT_NEAR(path.front()[0].get<double>(), pos[a].first, 1e-9) << a;
    EXPECT_NEAR(path.front()[1].get<double>(), pos[a].second, 1e-9) << a;
    EXPECT_NEAR(path.back()[0].get<double>(), pos[b].first, 1e-9) << b;
    EXPECT_NEAR(path.back()[1].get<double>(), pos[b].second, 1e-9) << b;
    double len = 0.0;
    for (std::size_t i = 1; i < path.size(); ++i) {
      len += std::hypot(path[i][0].get<double>() - path[i - 1][0].get<double>(),
                        path[i][1].get<double>() - path[i - 1][1].get<double>());
    }
    EXPECT_NEAR(e.at("length").get<double>(), len, 1e-6);
    kinds.insert(e.at("kind").get<std::string>());
  }
  for (const auto& k : kinds) EXPECT_TRUE(k == "gvd" || k == "center" || k == "astar") << k;
  EXPECT_TRUE(kinds.count("center"));
  // Frontiers: GVD node ids, and some exist since part of the right room is unknown.
  EXPECT_FALSE(j.at("frontiers").empty());
  for (const Json& f : j.at("frontiers")) EXPECT_TRUE(gvd_ids.count(f.get<int>()));
  // Stats: the counts agree with the arrays; whole numbers written as integers.
  const Json& st = j.at("stats");
  EXPECT_TRUE(st.at("gvd_nodes").is_number_integer());
  EXPECT_EQ(st.at("gvd_nodes").get<std::size_t>(), j.at("gvd_nodes").size());
  EXPECT_EQ(st.at("edges").get<std::size_t>(), j.at("edges").size());
  EXPECT_EQ(st.at("edges_gvd").get<std::size_t>() + st.at("edges_center").get<std::size_t>() +
                st.at("edges_astar").get<std::size_t>(),
            j.at("edges").size());
  EXPECT_EQ(st.at("frontiers").get<std::size_t>(), j.at("frontiers").size());
  EXPECT_GE(st.at("cache_hit_rate").get<double>(), 0.0);
  EXPECT_LE(st.at("cache_hit_rate").get<double>(), 1.0);
}

TEST(GraphOutputTest, HandmadeSnapshotIsWrittenAsGiven) {
  TopologySnapshot s;
  s.map = "tiny";
  GvdNode n;
  n.id = 4;
  n.position = {1.0, 2.0};
  n.radius_m = 0.5;
  s.gvd_nodes.push_back(n);
  s.topo_nodes.push_back({9, {1.5, 2.0}, {}, {4}});
  topology::Edge e;
  e.a = {topology::VertexType::Topo, 9};
  e.b = {topology::VertexType::Gvd, 4};
  e.kind = topology::EdgeKind::Center;
  e.length_m = 0.5;
  e.path = {{1.5, 2.0}, {1.0, 2.0}};
  s.edges.push_back(e);
  s.frontiers = {4};
  topology::Region r;
  r.id = 0;
  r.nodes = 1;
  r.centroid = {1.0, 2.0};
  r.radius_max_m = 0.5;
  r.unknown_m2 = 0.25;
  r.outline = {{0.5, 1.5}, {1.5, 1.5}, {1.0, 2.5}, {0.5, 1.5}};
  s.regions.push_back(r);
  s.gvd_region = {0};
  s.stats = {{"count", 3.0}, {"rate", 0.25}};
  const Json j = Json::parse(graphJson(s));
  EXPECT_FALSE(j.contains("robot"));
  EXPECT_EQ(j.at("gvd_nodes")[0], (Json{{"id", 4}, {"x", 1.0}, {"y", 2.0}, {"r", 0.5}, {"region", 0}}));
  EXPECT_EQ(j.at("regions")[0], (Json{{"id", 0},
                                      {"passage", false},
                                      {"nodes", 1},
                                      {"x", 1.0},
                                      {"y", 2.0},
                                      {"r_max", 0.5},
                                      {"unknown_m2", 0.25},
                                      {"outline", Json::array({Json::array({0.5, 1.5}), Json::array({1.5, 1.5}),
                                                               Json::array({1.0, 2.5}), Json::array({0.5, 1.5})})}}));
  EXPECT_EQ(j.at("topo_nodes")[0].at("members"), Json::array({4}));
  EXPECT_EQ(j.at("edges")[0].at("a"), (Json{{"type", "topo"}, {"id", 9}}));
  EXPECT_EQ(j.at("edges")[0].at("b"), (Json{{"type", "gvd"}, {"id", 4}}));
  EXPECT_EQ(j.at("edges")[0].at("kind"), "center");
  EXPECT_EQ(j.at("frontiers"), Json::array({4}));
  EXPECT_TRUE(j.at("stats").at("count").is_number_integer());
  EXPECT_DOUBLE_EQ(j.at("stats").at("rate").get<double>(), 0.25);

  const auto path = std::filesystem::temp_directory_path() / "gvdtg_graph_output_test" / "graph.json";
  writeGraphJson(path.string(), s);
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), graphJson(s));
  std::filesystem::remove_all(path.parent_path());
}

TEST(GraphOutputTest, FigureDrawsNodesInTheirColours) {
  const OccupancyGrid g = twoRooms(false);
  const TopologySnapshot s = runStages(g, {0.5, 0.6});
  FigureOptions opts;
  opts.min_size_px = 640;  // 10 px per cell
  const RgbImage img = renderTopologyFigure(g, s, opts);
  const int scale = 10;
  EXPECT_EQ(img.width, 64 * scale);
  EXPECT_GT(img.height, 24 * scale);  // legend under the map
  ASSERT_FALSE(s.topo_nodes.empty());
  for (const auto& t : s.topo_nodes) {
    const int u = static_cast<int>(std::lround(t.position.x / 0.05 * scale));
    const int v = static_cast<int>(std::lround(24 * scale - t.position.y / 0.05 * scale));
    EXPECT_EQ(img.at(u, v), topology_colours::kTopoNode) << "centre " << t.id;
  }
  // A wall cell far from every drawing keeps the obstacle colour: the bottom-right corner cell.
  EXPECT_EQ(img.at(64 * scale - 2, 24 * scale - 2), figure_colours::kObstacle);
  EXPECT_THROW(renderTopologyFigure(OccupancyGrid{}, s), InvalidMapError);
}

}  // namespace
}  // namespace gvdtg::io
