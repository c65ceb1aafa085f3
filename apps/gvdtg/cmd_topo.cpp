// SPDX-License-Identifier: BSD-3-Clause
// `gvdtg topo`: runs the GVD-TG perception stages once on a static map and writes graph.json and
// topology.png into --out.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "cli_util.hpp"
#include "commands.hpp"
#include "gvdtg/common/error.hpp"
#include "gvdtg/io/graph_output.hpp"
#include "gvdtg/io/map_io.hpp"
#include "gvdtg/io/params_file.hpp"
#include "gvdtg/planner/gvdtg_planner.hpp"

namespace gvdtg::cli {
namespace {

struct TopoOptions {
  std::string map;
  std::string robot;  // "x,y"
  std::string config;
  std::uint64_t seed = 1;
  std::string out = "out";
};

int runTopo(const TopoOptions& o) {
  const io::LoadedMap map = io::loadMap(o.map);
  const OccupancyGrid& grid = map.grid;
  Pose2 robot;
  if (!o.robot.empty()) {
    const std::vector<double> v = parseNumbers("--robot", o.robot, 2, "x,y (metres)");
    robot = {v[0], v[1], 0.0};
  } else if (map.meta.start) {
    robot = *map.meta.start;
  } else {
    const Point2 o2 = grid.origin();
    robot = {o2.x + 0.5 * grid.width() * grid.resolution(), o2.y + 0.5 * grid.height() * grid.resolution(), 0.0};
  }
  if (!grid.inBounds(grid.worldToCell(robot.position()))) {
    std::ostringstream os;
    os << "--robot (" << robot.x << ", " << robot.y << ") lies outside the map '" << o.map << "' ("
       << grid.width() * grid.resolution() << " m x " << grid.height() * grid.resolution() << " m from origin ("
       << grid.origin().x << ", " << grid.origin().y << "))";
    throw InvalidParamsError(os.str());
  }
  const io::ParamsFile params = o.config.empty() ? io::ParamsFile{} : io::loadParams(o.config);
  planner::GvdtgPlanner planner(params.gvdtg, o.seed);
  prepareOutDir(o.out);

  planner.updateStages(grid, robot);
  const io::TopologySnapshot snap = io::snapshotOf(planner, map.name, robot.position());
  const std::filesystem::path out(o.out);
  io::writeGraphJson((out / "graph.json").string(), snap);
  io::FigureOptions fig;
  fig.min_size_px = 1200;
  io::writeTopologyPng((out / "topology.png").string(), grid, snap, fig);

  std::size_t astar = 0;
  for (const auto& e : snap.edges) astar += e.kind == topology::EdgeKind::AStar ? 1 : 0;
  std::printf("%s: %zu GVD nodes, %zu topological nodes, %zu edges (%zu A*), %zu frontiers, %zu components -> %s\n",
              map.name.c_str(), snap.gvd_nodes.size(), snap.topo_nodes.size(), snap.edges.size(), astar,
              snap.frontiers.size(), planner.graph().stats().components, out.string().c_str());
  return 0;
}

}  // namespace

void addTopoCommand(CLI::App& app, Command& selected) {
  auto o = std::make_shared<TopoOptions>();
  CLI::App* cmd =
      app.add_subcommand("topo", "Run the GVD-TG stages on a static map; write graph.json and topology.png");
  cmd->add_option("--map", o->map, "map_server YAML (all known, or with unknown cells as in the file)")->required();
  cmd->add_option("--robot", o->robot,
                  "robot position x,y [m] placing the dense window (default: the map's start, else its centre)");
  cmd->add_option("--config", o->config, "params YAML (see gvdtg print-params)");
  cmd->add_option("--seed", o->seed, "seed of the GVD sampling order")->capture_default_str();
  cmd->add_option("--out", o->out, "output folder")->capture_default_str();
  cmd->callback([o, &selected] { selected = [o] { return runTopo(*o); }; });
}

void addPrintParamsCommand(CLI::App& app, Command& selected) {
  CLI::App* cmd =
      app.add_subcommand("print-params", "Print the params file with every default (the content of config/gvdtg.yaml)");
  cmd->callback([&selected] {
    selected = [] {
      const std::string text = io::dumpParams();
      std::fwrite(text.data(), 1, text.size(), stdout);
      return 0;
    };
  });
}

}  // namespace gvdtg::cli
