// SPDX-License-Identifier: BSD-3-Clause
// `gvdtg bench`: runs maps × planners × seeds in worker threads into --out (resumable, shardable),
// then writes results.csv, table.md, coverage.png and trajectories.png; `--merge` combines folders.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "gvdtg/common/error.hpp"
#include "gvdtg/experiments/bench_report.hpp"
#include "gvdtg/experiments/bench_runner.hpp"
#include "gvdtg/io/map_io.hpp"
#include "gvdtg/io/params_file.hpp"
#include "gvdtg/registry/factory.hpp"
#include "gvdtg/sim/episode.hpp"
#include "gvdtg/experiments/reference_tour.hpp"
#include "gvdtg/sim/world.hpp"

namespace gvdtg::cli {
namespace {

namespace fs = std::filesystem;

struct BenchOptions {
  std::string maps;
  std::string planners = "gvdtg,nearest-frontier,explore-lite";
  int runs = 10;
  std::string seeds;
  int jobs = 0;
  std::string config;
  std::string shard = "0/1";
  std::vector<std::string> merge;
  std::string out;
  bool quiet = false;
  bool no_reference = false;
};

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string part; std::getline(ss, part, ',');) {
    if (!part.empty()) out.push_back(part);
  }
  return out;
}

std::string formatDuration(double s) {
  if (s < 0) return "?";
  const long total = std::lround(s);
  char buf[32];
  if (total >= 3600) {
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", total / 3600, (total % 3600) / 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ldm%02lds", total / 60, total % 60);
  }
  return buf;
}

void printTable(const std::vector<experiments::TableRow>& rows, const std::string& out) {
  std::fputs(experiments::tableMarkdown(rows).c_str(), stdout);
  std::printf("-> %s (results.csv, table.md, coverage.png, trajectories.png)\n", out.c_str());
}

int runMerge(const BenchOptions& o) {
  if (o.out.empty()) throw InvalidParamsError("--merge needs --out DIR");
  printTable(experiments::mergeBenchDirs(o.merge, o.out), o.out);
  return 0;
}

int runBenchCommand(const BenchOptions& o) {
  if (!o.merge.empty()) return runMerge(o);
  if (o.maps.empty()) throw InvalidParamsError("bench needs --maps a.yaml,b.yaml,… (or --merge DIR…)");
  if (o.out.empty()) throw InvalidParamsError("bench needs --out DIR");
  if (o.runs < 1) throw InvalidParamsError("--runs " + std::to_string(o.runs) + " must be ≥ 1");
  if (o.jobs < 0) throw InvalidParamsError("--jobs " + std::to_string(o.jobs) + " must be ≥ 0 (0 = number of cores)");
  const experiments::Shard shard = experiments::parseShard(o.shard);

  // Load every map once up front: errors surface before any run starts, workers share the grids.
  experiments::BenchPlan plan;
  struct Loaded {
    io::LoadedMap map;
    Pose2 start;
  };
  std::vector<Loaded> loaded;
  for (const std::string& path : splitList(o.maps)) {
    io::LoadedMap map = io::loadMap(path);
    if (!map.meta.start) throw InvalidParamsError("map '" + path + "' has no 'start' key: bench needs one per map");
    for (const experiments::BenchMap& m : plan.maps) {
      if (m.name == map.name) throw InvalidParamsError("two maps named '" + map.name + "' in --maps");
    }
    const double limit = map.meta.time_limit_s.value_or(experiments::defaultTimeLimitS(map.grid));
    plan.maps.push_back({map.name, fs::absolute(path).lexically_normal().string(), limit});
    const Pose2 start = *map.meta.start;
    loaded.push_back({std::move(map), start});
  }
  plan.planners = splitList(o.planners);
  if (plan.planners.empty()) throw InvalidParamsError("--planners is empty");
  PlannerConfig check_cfg;
  check_cfg.params_file = o.config;
  for (const std::string& p : plan.planners) (void)makePlanner(p, check_cfg);  // unknown names and bad params fail now
  if (o.seeds.empty()) {
    for (int s = 1; s <= o.runs; ++s) plan.seeds.push_back(static_cast<std::uint64_t>(s));
  } else {
    plan.seeds = experiments::parseSeeds(o.seeds);
  }

  // Simulator params as in `gvdtg explore`: defaults < the params file's sim section < each map's
  // time_limit (or the default that grows with its free area).
  const sim::SimParams base = o.config.empty() ? sim::SimParams{} : io::loadParams(o.config).sim;
  for (const Loaded& l : loaded) {
    if (sim::collides(l.map.grid, l.start.position(), base.robot.radius_m)) {
      throw InvalidParamsError("map '" + l.map.yaml_path + "': its start is in or too close to an obstacle");
    }
  }

  const experiments::EpisodeRunner runner = [&](const experiments::BenchJob& job) {
    const Loaded& l = loaded[job.map_index];
    sim::SimParams params = base;
    params.episode.seed = job.seed;
    params.episode.time_limit_s = job.time_limit_s;
    params.validate();
    PlannerConfig cfg;
    cfg.params_file = o.config;
    cfg.seed = job.seed;
    cfg.robot_radius_m = params.robot.radius_m;
    std::unique_ptr<ExplorationPlanner> planner = makePlanner(job.planner, cfg);
    return sim::runEpisode(l.map.grid, l.start, *planner, params, {l.map.name, job.planner}).metrics;
  };

  const bool tty = !o.quiet && ::isatty(STDERR_FILENO);
  const experiments::BenchProgressCallback progress = [&](const experiments::BenchProgress& p) {
    if (o.quiet) return;
    const sim::Metrics& m = *p.metrics;
    if (tty) {
      constexpr int kWidth = 30;
      const int filled = p.total ? static_cast<int>(kWidth * p.done / p.total) : kWidth;
      std::fprintf(stderr, "\r[%s%s] %zu/%zu  elapsed %s  ETA %s  last: %s %s #%llu %s   ",
                   std::string(static_cast<std::size_t>(filled), '#').c_str(),
                   std::string(static_cast<std::size_t>(kWidth - filled), '.').c_str(), p.done, p.total,
                   formatDuration(p.elapsed_s).c_str(), formatDuration(p.eta_s).c_str(), p.job->map.c_str(),
                   p.job->planner.c_str(), static_cast<unsigned long long>(p.job->seed), m.success ? "ok" : "FAIL");
      if (p.done == p.total) std::fputc('\n', stderr);
    } else {
      std::fprintf(stderr, "[%zu/%zu] %s %s seed %llu: %s coverage %.1f%% time %.1f s distance %.2f m end %s%s (ETA %s)\n",
                   p.done, p.total, p.job->map.c_str(), p.job->planner.c_str(),
                   static_cast<unsigned long long>(p.job->seed), m.success ? "success" : "failure", 100.0 * m.coverage,
                   m.exploration_time_s, m.distance_m, sim::toString(m.end_reason), p.was_resumed ? " (resumed)" : "",
                   formatDuration(p.eta_s).c_str());
    }
    std::fflush(stderr);
  };

  // The known-map reference of every map (each row's distance / reference tour), computed
  // once per output folder and kept in its bench.json, so a resumed sweep does not redo it.
  if (!o.no_reference) {
    std::map<std::string, double> known;
    if (fs::exists(fs::path(o.out) / "bench.json")) {
      for (const experiments::BenchMap& m : experiments::readBenchPlan(o.out).maps) {
        if (m.reference_length_m > 0.0) known[m.yaml_path] = m.reference_length_m;
      }
    }
    for (std::size_t i = 0; i < plan.maps.size(); ++i) {
      experiments::BenchMap& m = plan.maps[i];
      if (const auto it = known.find(m.yaml_path); it != known.end()) {
        m.reference_length_m = it->second;
        continue;
      }
      if (!o.quiet) std::fprintf(stderr, "reference %s: computing the known-map reference tour...", m.name.c_str());
      const experiments::ReferenceTour r = experiments::computeReferenceTour(loaded[i].map.grid, loaded[i].start);
      m.reference_length_m = r.tour_length_m;
      if (!o.quiet) std::fprintf(stderr, " %.2f m (coverage %.3f)\n", r.tour_length_m, r.coverage);
    }
  }

  experiments::runBench(plan, shard, o.out, runner, o.jobs, progress);
  printTable(experiments::writeBenchReports(o.out), o.out);
  return 0;
}

}  // namespace

void addBenchCommand(CLI::App& app, Command& selected) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "bench",
      "Run maps x planners x seeds in parallel into --out (resumable), write results.csv, table.md, coverage.png, "
      "trajectories.png; or --merge result folders");
  cmd->add_option("--maps", o->maps,
                  "comma-separated map YAMLs; a map without 'time_limit' gets max(300 s, 2.25 s/m^2 x free area)");
  cmd->add_option("--planners", o->planners, "comma-separated planner names")->capture_default_str();
  cmd->add_option("--runs", o->runs, "seeds 1..runs (ignored when --seeds is given)")->capture_default_str();
  cmd->add_option("--seeds", o->seeds, "seed list, e.g. 1-10 or 1,3,5");
  cmd->add_option("--jobs", o->jobs, "worker threads (0 = number of cores)")->capture_default_str();
  cmd->add_option("--config", o->config, "params YAML: planner sections and sim (see gvdtg print-params)");
  cmd->add_option("--shard", o->shard, "run share i of n (every n-th run starting at i), e.g. 0/2")->capture_default_str();
  cmd->add_option("--merge", o->merge, "result folders to combine into --out (no runs)")->expected(1, -1);
  cmd->add_option("--out", o->out, "output folder")->required();
  cmd->add_flag("--quiet", o->quiet, "no progress output");
  cmd->add_flag("--no-reference", o->no_reference,
                "skip the known-map reference tour per map (the reference_ratio column stays empty)");
  cmd->callback([o, &selected] { selected = [o] { return runBenchCommand(*o); }; });
}

}  // namespace gvdtg::cli
