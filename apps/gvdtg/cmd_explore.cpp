// SPDX-License-Identifier: BSD-3-Clause
// `gvdtg explore`: loads a map, runs one simulated exploration, writes metrics.json,
// trajectory.csv, trajectory.png and the final map (map.yaml + map.pgm) into --out; with
// --replay also replay.jsonl (docs/replay.md) for `gvdtg view`.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli_util.hpp"
#include "commands.hpp"
#include "gvdtg/common/error.hpp"
#include "gvdtg/io/figures.hpp"
#include "gvdtg/io/map_io.hpp"
#include "gvdtg/io/outputs.hpp"
#include "gvdtg/io/params_file.hpp"
#include "gvdtg/io/replay.hpp"
#include "gvdtg/registry/factory.hpp"
#include "gvdtg/sim/episode.hpp"
#include "gvdtg/sim/world.hpp"

namespace gvdtg::cli {
namespace {

struct ExploreOptions {
  std::string map;
  std::string planner;
  std::string start;  // "x,y,yaw"
  std::uint64_t seed = 1;
  std::optional<double> time_limit_s;
  std::optional<double> coverage_target;
  std::string config;
  std::string out = "out";
  bool quiet = false;
  bool return_home = false;
  bool replay = false;
  std::optional<std::string> faults;
};

int runExplore(const ExploreOptions& o) {
  const io::LoadedMap map = io::loadMap(o.map);
  const OccupancyGrid& gt = map.grid;

  // Simulator params: defaults < the params file's sim section < the map's time_limit < CLI flags.
  sim::SimParams params = o.config.empty() ? sim::SimParams{} : io::loadParams(o.config).sim;
  params.episode.seed = o.seed;
  if (o.coverage_target) {
    if (!(*o.coverage_target > 0.0 && *o.coverage_target <= 1.0)) {
      throw InvalidParamsError("--coverage-target " + std::to_string(*o.coverage_target) + " must be in (0, 1]");
    }
    params.episode.coverage_target = *o.coverage_target;
  }
  if (o.return_home) params.episode.return_home = true;
  if (o.faults) params.faults.enabled = checkedFaults(*o.faults);
  if (o.time_limit_s) {
    if (!std::isfinite(*o.time_limit_s) || *o.time_limit_s <= 0.0) {
      throw InvalidParamsError("--time-limit " + std::to_string(*o.time_limit_s) + " s must be finite and > 0");
    }
    params.episode.time_limit_s = *o.time_limit_s;
  } else if (map.meta.time_limit_s) {
    params.episode.time_limit_s = *map.meta.time_limit_s;
  }
  if (!std::isfinite(params.episode.time_limit_s) || params.episode.time_limit_s <= 0.0) {
    throw InvalidParamsError("time limit " + std::to_string(params.episode.time_limit_s) + " s must be finite and > 0");
  }
  const Pose2 start = startPose(o.start, map, o.map, params.robot.radius_m);
  params.validate();

  const std::string planner_name = o.planner.empty() ? plannerNames().front() : o.planner;
  PlannerConfig cfg;
  cfg.params_file = o.config;
  cfg.seed = o.seed;
  cfg.robot_radius_m = params.robot.radius_m;
  cfg.v_max_mps = params.robot.v_max_mps;
  cfg.omega_max_radps = params.robot.omega_max_radps;
  std::unique_ptr<ExplorationPlanner> planner = makePlanner(planner_name, cfg);
  prepareOutDir(o.out);  // every input is valid: fail now, not after the episode, if --out is not writable

  const bool show = !o.quiet && ::isatty(STDERR_FILENO);
  sim::ProgressCallback progress;
  if (show) {
    const double limit = params.episode.time_limit_s;
    progress = [&map, &planner_name, limit](double t, double coverage) {
      std::fprintf(stderr, "\r%s %s: t = %4.0f / %.0f s, coverage %5.1f %%   ", map.name.c_str(), planner_name.c_str(),
                   t, limit, 100.0 * coverage);
      std::fflush(stderr);
    };
  }
  std::optional<io::ReplayRecorder> recorder;
  sim::PlanObserver observer;
  if (o.replay) {
    recorder.emplace(io::ReplayInfo{map.name, planner_name, o.seed, gt.width(), gt.height(), gt.resolution(),
                                    gt.origin(), start, params.episode.time_limit_s, params.episode.coverage_target,
                                    params.episode.boundary});
    observer = [&recorder](const sim::PlanCycle& c) { recorder->addCycle(c); };
  }
  sim::EpisodeWorld world;
  if (sim::hasFault(sim::parseFaults(params.faults.enabled), sim::Fault::Doors))
    world.doors = io::loadDoorLabels(o.map);
  const sim::EpisodeResult result =
      sim::runEpisode(gt, start, *planner, params, {map.name, planner_name}, progress, observer, world);
  if (show) std::fputc('\n', stderr);

  const std::filesystem::path out(o.out);
  const sim::Metrics& m = result.metrics;
  if (recorder) {
    recorder->finish(m);
    io::writeReplay((out / "replay.jsonl").string(), recorder->replay());
  }
  io::writeMetricsJson((out / "metrics.json").string(), m);
  io::writeTrajectoryCsv((out / "trajectory.csv").string(), m.trajectory);
  io::FigureOptions figure;
  figure.boundary = params.episode.boundary;
  io::writeTrajectoryPng((out / "trajectory.png").string(), gt, result.explored, m.trajectory, figure);
  io::saveMap(result.explored, (out / "map.yaml").string());

  std::printf("%s %s: success=%s coverage=%.1f%% time=%.1fs distance=%.2fm end=%s", m.map.c_str(), m.planner.c_str(),
              m.success ? "yes" : "no", 100.0 * m.coverage, m.exploration_time_s, m.distance_m,
              sim::toString(m.end_reason));
  if (m.return_home.attempted) {
    std::printf(" return=%s(%.1fs)", m.return_home.reached ? "reached" : "failed", m.return_home.time_s);
  }
  std::printf(" -> %s\n", out.string().c_str());
  return 0;
}

}  // namespace

void addExploreCommand(CLI::App& app, Command& selected) {
  auto o = std::make_shared<ExploreOptions>();
  CLI::App* cmd = app.add_subcommand("explore", "Explore a map in the 2D simulator and write metrics and figures");
  cmd->add_option("--map", o->map, "map_server YAML of the ground-truth world")->required();
  cmd->add_option("--planner", o->planner, "planner name (default: the first of the registered planners)");
  cmd->add_option("--start", o->start, "start pose x,y,yaw [m,m,rad] (default: the map's 'start' key)");
  cmd->add_option("--seed", o->seed, "random seed of the lidar noise and the planner")->capture_default_str();
  cmd->add_option(
      "--time-limit", o->time_limit_s,
      "exploration time limit [s] (default: the map's 'time_limit', else the params file's sim.episode.time_limit_s)");
  cmd->add_option("--coverage-target", o->coverage_target,
                  "success when this share of the reachable free cells is explored, in (0,1] (default: "
                  "sim.episode.coverage_target, 0.95)");
  cmd->add_option("--config", o->config,
                  "params YAML (planner sections and sim; see gvdtg print-params); flags override it");
  cmd->add_option("--out", o->out, "output folder")->capture_default_str();
  cmd->add_flag("--quiet", o->quiet, "no progress display");
  cmd->add_flag("--return-home", o->return_home,
                "drive back to the start after exploring (time reported apart; or sim.episode.return_home)");
  cmd->add_option("--faults", o->faults,
                  "seeded faults, a comma list of dropouts, slow-maps, movers, doors, pose-drift, or all (default: "
                  "sim.faults.enabled, none); doors close the doors of the map's .labels.json");
  cmd->add_flag("--replay", o->replay,
                "also write replay.jsonl, every planning cycle for the replay viewer (gvdtg view DIR)");
  cmd->callback([o, &selected] { selected = [o] { return runExplore(*o); }; });
}

}  // namespace gvdtg::cli
