// SPDX-License-Identifier: BSD-3-Clause
// `gvdtg reference`: the known-map reference tour (greedy viewpoint cover + NN/2-opt tour) of one map,
// written to --out/reference.json. A reference, not a proven optimum.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "cli_util.hpp"
#include "commands.hpp"
#include "gvdtg/common/error.hpp"
#include "gvdtg/experiments/reference_tour.hpp"
#include "gvdtg/io/map_io.hpp"

namespace gvdtg::cli {
namespace {

constexpr const char* kNote =
    "known-map reference: greedy set cover of candidate viewpoints under a noise-free 360-degree lidar, "
    "then a nearest-neighbour + 2-opt tour over grid path distances; a reference, not a proven optimum";

struct ReferenceOptions {
  std::string map;
  std::string start;  // "x,y,yaw"
  std::string out = "out";
  experiments::ReferenceTourParams params;
  int jobs = 0;  // 0 = the number of cores
};

int runReference(ReferenceOptions o) {
  if (o.jobs < 0) throw InvalidParamsError("--jobs " + std::to_string(o.jobs) + " must be >= 0");
  o.params.threads = o.jobs > 0 ? o.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  o.params.validate();
  const io::LoadedMap map = io::loadMap(o.map);
  const OccupancyGrid& grid = map.grid;
  const Pose2 start = startPose(o.start, map, o.map, o.params.robot_radius_m);
  prepareOutDir(o.out);
  const auto t0 = std::chrono::steady_clock::now();
  const experiments::ReferenceTour r = experiments::computeReferenceTour(grid, start, o.params);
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
  j["spacing_m"] = r.spacing_m;
  j["estimated_pairs"] = r.estimated_pairs;
  j["note"] = kNote;
  const std::filesystem::path out(o.out);
  io::writeFileAtomic((out / "reference.json").string(), j.dump(2) + "\n");

  std::printf(
      "%s: %zu viewpoints (of %zu candidates every %.2f m), coverage %.4f (target %.2f), tour %.2f m, "
      "turns %.1f rad, time %.1f s at %.2f m/s and %.2f rad/s [computed in %.1f s] -> %s\n",
      map.name.c_str(), r.viewpoints.size(), r.candidates, r.spacing_m, r.coverage, o.params.coverage_target,
      r.tour_length_m, r.turn_rad, r.tour_time_s, o.params.v_max_mps, o.params.omega_max_radps, secs,
      (out / "reference.json").string().c_str());
  std::printf("note: this is a reference (greedy cover + NN/2-opt tour), not a proven optimum\n");
  return 0;
}

}  // namespace

void addReferenceCommand(CLI::App& app, Command& selected) {
  auto o = std::make_shared<ReferenceOptions>();
  CLI::App* cmd = app.add_subcommand(
      "reference",
      "Known-map reference tour: viewpoints covering the map and a tour through them (not a proven optimum)");
  cmd->add_option("--map", o->map, "map_server YAML (the whole map is used as known)")->required();
  cmd->add_option("--start", o->start, "start pose x,y,yaw [m, m, rad] (default: the map YAML's start)");
  cmd->add_option("--spacing", o->params.spacing_m,
                  "candidate viewpoint spacing [m] (made coarser beyond --max-candidates)")
      ->capture_default_str();
  cmd->add_option("--max-candidates", o->params.max_candidates,
                  "most candidate viewpoints; the lattice is coarsened to fit")
      ->capture_default_str();
  cmd->add_option("--jobs", o->jobs, "threads (0 = number of cores; the result does not depend on it)")
      ->capture_default_str();
  cmd->add_option("--coverage-target", o->params.coverage_target, "fraction of reachable free cells to see")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "output folder (reference.json)")->capture_default_str();
  cmd->callback([o, &selected] { selected = [o] { return runReference(*o); }; });
  // The command's former name: a clear pointer instead of CLI11's "unknown subcommand".
  CLI::App* old = app.add_subcommand("oracle", "")->group("");  // hidden from --help
  old->allow_extras();
  old->callback([&selected] {
    selected = [] {
      throw InvalidParamsError("'gvdtg oracle' is now 'gvdtg reference' (same options, writes reference.json)");
      return 2;
    };
  });
}

}  // namespace gvdtg::cli
