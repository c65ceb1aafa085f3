// SPDX-License-Identifier: BSD-3-Clause
// `gvdtg oracle`: the known-map reference (greedy viewpoint cover + NN/2-opt tour) of one map,
// written to --out/oracle.json. A reference, not a proven optimum.
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "cli_util.hpp"
#include "commands.hpp"
#include "gvdtg/io/map_io.hpp"
#include "gvdtg/sim/oracle.hpp"

namespace gvdtg::cli {
namespace {

constexpr const char* kNote =
    "known-map reference: greedy set cover of candidate viewpoints under a noise-free 360-degree lidar, "
    "then a nearest-neighbour + 2-opt tour over grid path distances; a reference, not a proven optimum";

struct OracleOptions {
  std::string map;
  std::string out = "out";
  sim::OracleParams params;
};

int runOracle(const OracleOptions& o) {
  o.params.validate();
  const io::LoadedMap map = io::loadMap(o.map);
  const OccupancyGrid& grid = map.grid;
  Pose2 start;
  if (map.meta.start) {
    start = *map.meta.start;
  } else {
    const Point2 g = grid.origin();
    start = {g.x + 0.5 * grid.width() * grid.resolution(), g.y + 0.5 * grid.height() * grid.resolution(), 0.0};
  }
  prepareOutDir(o.out);
  const auto t0 = std::chrono::steady_clock::now();
  const sim::OracleResult r = sim::computeOracle(grid, start, o.params);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  nlohmann::json j;
  j["map"] = map.name;
  j["start"] = {start.x, start.y, start.yaw};
  nlohmann::json vps = nlohmann::json::array();
  for (const Point2& p : r.viewpoints) vps.push_back({p.x, p.y});
  j["viewpoints"] = vps;
  j["candidates"] = r.candidates;
  j["reachable_free_cells"] = r.reachable_cells;
  j["coverage_target"] = o.params.coverage_target;
  j["coverage"] = r.coverage;
  j["grid_length_m"] = r.grid_length_m;
  j["tour_length_m"] = r.tour_length_m;
  j["turn_rad"] = r.turn_rad;
  j["tour_time_s"] = r.tour_time_s;
  j["v_max_mps"] = o.params.v_max_mps;
  j["omega_max_radps"] = o.params.omega_max_radps;
  j["spacing_m"] = o.params.spacing_m;
  j["note"] = kNote;
  const std::filesystem::path out(o.out);
  io::writeFileAtomic((out / "oracle.json").string(), j.dump(2) + "\n");

  std::printf("%s: %zu viewpoints (of %zu candidates), coverage %.4f (target %.2f), tour %.2f m, "
              "turns %.1f rad, time %.1f s at %.2f m/s and %.2f rad/s [computed in %.1f s] -> %s\n",
              map.name.c_str(), r.viewpoints.size(), r.candidates, r.coverage, o.params.coverage_target,
              r.tour_length_m, r.turn_rad, r.tour_time_s, o.params.v_max_mps, o.params.omega_max_radps, secs,
              (out / "oracle.json").string().c_str());
  std::printf("note: this is a reference (greedy cover + NN/2-opt tour), not a proven optimum\n");
  return 0;
}

}  // namespace

void addOracleCommand(CLI::App& app, Command& selected) {
  auto o = std::make_shared<OracleOptions>();
  CLI::App* cmd = app.add_subcommand(
      "oracle", "Known-map reference: viewpoints covering the map and a tour through them (not a proven optimum)");
  cmd->add_option("--map", o->map, "map_server YAML (the whole map is used as known)")->required();
  cmd->add_option("--spacing", o->params.spacing_m, "candidate viewpoint spacing [m]")->capture_default_str();
  cmd->add_option("--coverage-target", o->params.coverage_target, "fraction of reachable free cells to see")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "output folder (oracle.json)")->capture_default_str();
  cmd->callback([o, &selected] { selected = [o] { return runOracle(*o); }; });
}

}  // namespace gvdtg::cli
