// SPDX-License-Identifier: BSD-3-Clause
// `gvdtg bench`: runs maps × planners × seeds in worker threads into --out (resumable, shardable),
// then writes results.csv, table.md (with the suite summary), suite.json, coverage.png, ratios.png
// and trajectories.png; `--suite NAME` takes maps, planners and seeds from bench/suites/NAME.yaml;
// `--merge` combines folders.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_util.hpp"
#include "commands.hpp"
#include "gvdtg/common/error.hpp"
#include "gvdtg/experiments/bench_report.hpp"
#include "gvdtg/experiments/bench_runner.hpp"
#include "gvdtg/experiments/map_families.hpp"
#include "gvdtg/experiments/reference_tour.hpp"
#include "gvdtg/experiments/suite.hpp"
#include "gvdtg/io/map_io.hpp"
#include "gvdtg/io/outputs.hpp"
#include "gvdtg/io/params_file.hpp"
#include "gvdtg/io/suite_file.hpp"
#include "gvdtg/registry/factory.hpp"
#include "gvdtg/sim/episode.hpp"
#include "gvdtg/sim/world.hpp"

namespace gvdtg::cli {
namespace {

namespace fs = std::filesystem;

struct BenchOptions {
  std::string maps;
  std::string suite;
  std::string planners = "gvdtg,nearest-frontier,explore-lite";
  std::string planners_given;  // --planners as typed; empty = the default or the suite's
  int runs = 10;
  std::string seeds;
  int jobs = 0;
  std::string config;
  std::string shard = "0/1";
  std::vector<std::string> merge;
  std::string out;
  bool quiet = false;
  bool no_reference = false;
  std::optional<std::string> faults;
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

struct Loaded {
  io::LoadedMap map;
  Pose2 start;
  sim::EpisodeWorld world{};
};

// The maps of --maps, each with its start and time limit, into plan.maps and `loaded`.
void loadMapList(const std::string& list, experiments::BenchPlan& plan, std::vector<Loaded>& loaded) {
  for (const std::string& path : splitList(list)) {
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
}

// `name` as a suite file: a path, else bench/suites/NAME.yaml here or in the source tree.
std::string suitePath(const std::string& name) {
  if (fs::is_regular_file(name)) return name;
  for (const fs::path& dir : {fs::path("bench/suites"), fs::path(GVDTG_SUITES_DIR)}) {
    if (fs::is_regular_file(dir / (name + ".yaml"))) return (dir / (name + ".yaml")).string();
  }
  throw InvalidParamsError("--suite '" + name + "': no such file, and no bench/suites/" + name +
                           ".yaml (suites: dev, smoke, standard, holdout, large)");
}

// The maps of a suite, made and checked before any run, written to OUT/maps/ (YAML + PGM and the
// labels of generated maps) so that every run, figure and later resume reads them as files.
void loadSuite(const BenchOptions& o, const io::SuiteFile& suite, experiments::BenchPlan& plan,
               std::vector<Loaded>& loaded, double radius_m) {
  const std::vector<experiments::SuiteMap> maps = experiments::resolveSuite(suite, plannerNames(), radius_m);
  const fs::path dir = fs::path(o.out) / "maps";
  fs::create_directories(dir);
  for (const experiments::SuiteMap& m : maps) {
    io::MapMetadata meta;
    meta.start = m.entry.start;
    meta.time_limit_s = m.entry.time_limit_s;
    const std::string yaml = fs::absolute(dir / (m.entry.name + ".yaml")).lexically_normal().string();
    io::saveMap(m.grid, yaml, meta);
    if (!m.labels_json.empty()) io::writeFileAtomic((dir / (m.entry.name + ".labels.json")).string(), m.labels_json);
    plan.maps.push_back({m.entry.name, yaml, m.entry.time_limit_s, m.entry.reference_length_m, m.family});
    loaded.push_back({io::loadMap(yaml), m.entry.start});
  }
  if (o.planners_given.empty()) plan.planners = suite.planners;
  if (o.seeds.empty()) plan.seeds = experiments::parseSeeds(suite.seeds);
  if (!o.quiet) {
    std::fprintf(stderr, "suite %s: %zu maps, planners %s, seeds %s\n", suite.name.c_str(), maps.size(),
                 o.planners_given.empty() ? "of the suite" : o.planners_given.c_str(),
                 o.seeds.empty() ? suite.seeds.c_str() : o.seeds.c_str());
  }
}

// The cache key of a run: everything its result depends on that the folder cannot tell by name.
// Only the planner's own params sections and sim count, defaults included, so a change to gvdtg's
// params or defaults re-runs gvdtg only.
std::string runKey(const experiments::BenchJob& job, const io::ParamsFile& params, const std::vector<Loaded>& loaded) {
  const io::ParamsScope scope = job.planner == "nearest-frontier" ? io::ParamsScope::NearestFrontier
                                : job.planner == "explore-lite"   ? io::ParamsScope::ExploreLite
                                                                  : io::ParamsScope::Gvdtg;
  std::ostringstream os;
  const Pose2& s = loaded[job.map_index].start;
  os << "planner " << job.planner << "\nseed " << job.seed << "\ntime_limit " << job.time_limit_s << "\nmap "
     << experiments::contentHash(loaded[job.map_index].map.grid) << "\nstart " << s.x << " " << s.y << " " << s.yaw
     << "\n"
     << io::dumpParams(params, scope);
  return os.str();
}

experiments::BenchProgressCallback progressPrinter(const BenchOptions& o) {
  const bool tty = !o.quiet && ::isatty(STDERR_FILENO);
  return [&o, tty](const experiments::BenchProgress& p) {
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
      std::fprintf(
          stderr, "[%zu/%zu] %s %s seed %llu: %s coverage %.1f%% time %.1f s distance %.2f m end %s%s (ETA %s)\n",
          p.done, p.total, p.job->map.c_str(), p.job->planner.c_str(), static_cast<unsigned long long>(p.job->seed),
          m.success ? "success" : "failure", 100.0 * m.coverage, m.exploration_time_s, m.distance_m,
          sim::toString(m.end_reason), p.was_resumed ? " (resumed)" : "", formatDuration(p.eta_s).c_str());
    }
    std::fflush(stderr);
  };
}

// The known-map reference tour of every map without one (each row's distance / reference tour),
// kept in the folder's bench.json so that a resumed sweep does not compute it again.
void addReferenceTours(const BenchOptions& o, experiments::BenchPlan& plan, const std::vector<Loaded>& loaded) {
  std::map<std::string, double> known;
  if (fs::exists(fs::path(o.out) / "bench.json")) {
    for (const experiments::BenchMap& m : experiments::readBenchPlan(o.out).maps) {
      if (m.reference_length_m > 0.0) known[m.yaml_path] = m.reference_length_m;
    }
  }
  for (std::size_t i = 0; i < plan.maps.size(); ++i) {
    experiments::BenchMap& m = plan.maps[i];
    if (m.reference_length_m > 0.0) continue;
    if (const auto it = known.find(m.yaml_path); it != known.end()) {
      m.reference_length_m = it->second;
      continue;
    }
    if (!o.quiet) std::fprintf(stderr, "reference %s: computing the known-map reference tour...", m.name.c_str());
    experiments::ReferenceTourParams params;
    params.threads = o.jobs > 0 ? o.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    const experiments::ReferenceTour r = experiments::computeReferenceTour(loaded[i].map.grid, loaded[i].start, params);
    m.reference_length_m = r.tour_length_m;
    if (!o.quiet) std::fprintf(stderr, " %.2f m (coverage %.3f)\n", r.tour_length_m, r.coverage);
  }
}

int runBenchCommand(const BenchOptions& o) {
  if (!o.merge.empty()) return runMerge(o);
  if (o.maps.empty() == o.suite.empty()) {
    throw InvalidParamsError("bench needs exactly one of --maps a.yaml,b.yaml,… and --suite NAME (or --merge DIR…)");
  }
  if (o.out.empty()) throw InvalidParamsError("bench needs --out DIR");
  if (o.runs < 1) throw InvalidParamsError("--runs " + std::to_string(o.runs) + " must be ≥ 1");
  if (o.jobs < 0) throw InvalidParamsError("--jobs " + std::to_string(o.jobs) + " must be ≥ 0 (0 = number of cores)");
  const experiments::Shard shard = experiments::parseShard(o.shard);
  // Simulator params as in `gvdtg explore`: defaults < the params file's sim section < each map's
  // time_limit (or the default that grows with its free area). The params file is --config, else
  // the suite's own (its `config` key).
  std::optional<io::SuiteFile> suite;
  if (!o.suite.empty()) suite = io::loadSuiteFile(suitePath(o.suite));
  const std::string config = !o.config.empty() ? o.config : suite ? suite->configPath() : std::string();
  io::ParamsFile params = config.empty() ? io::ParamsFile{} : io::loadParams(config);
  if (o.faults) params.sim.faults.enabled = checkedFaults(*o.faults);

  // Every map up front: errors surface before any run starts, and the workers share the grids.
  experiments::BenchPlan plan;
  std::vector<Loaded> loaded;
  plan.planners = splitList(o.planners_given.empty() ? o.planners : o.planners_given);
  plan.seeds = experiments::parseSeeds(o.seeds.empty() ? "1-" + std::to_string(o.runs) : o.seeds);
  if (o.suite.empty()) {
    loadMapList(o.maps, plan, loaded);
  } else {
    loadSuite(o, *suite, plan, loaded, params.sim.robot.radius_m);
  }
  if (plan.planners.empty()) throw InvalidParamsError("--planners is empty");
  PlannerConfig check_cfg;
  check_cfg.params_file = config;
  for (const std::string& p : plan.planners) (void)makePlanner(p, check_cfg);  // unknown names and bad params fail now
  if (sim::hasFault(sim::parseFaults(params.sim.faults.enabled), sim::Fault::Doors)) {
    for (Loaded& l : loaded) l.world.doors = io::loadDoorLabels(l.map.yaml_path);
  }
  for (const Loaded& l : loaded) {
    if (sim::collides(l.map.grid, l.start.position(), params.sim.robot.radius_m)) {
      throw InvalidParamsError("map '" + l.map.yaml_path + "': its start is in or too close to an obstacle");
    }
  }
  const experiments::EpisodeRunner runner = [&](const experiments::BenchJob& job) {
    const Loaded& l = loaded[job.map_index];
    sim::SimParams sp = params.sim;
    sp.episode.seed = job.seed;
    sp.episode.time_limit_s = job.time_limit_s;
    sp.validate();
    PlannerConfig cfg;
    cfg.params_file = config;
    cfg.seed = job.seed;
    cfg.robot_radius_m = sp.robot.radius_m;
    cfg.v_max_mps = sp.robot.v_max_mps;
    cfg.omega_max_radps = sp.robot.omega_max_radps;
    std::unique_ptr<ExplorationPlanner> planner = makePlanner(job.planner, cfg);
    return sim::runEpisode(l.map.grid, l.start, *planner, sp, {l.map.name, job.planner}, {}, {}, l.world).metrics;
  };
  // A suite file records its reference tours; where it has none (building-sized maps, the second
  // robot) none is computed.
  if (!o.no_reference && o.suite.empty()) addReferenceTours(o, plan, loaded);
  const experiments::RunKey key = [&](const experiments::BenchJob& job) { return runKey(job, params, loaded); };
  experiments::runBench(plan, shard, o.out, runner, o.jobs, progressPrinter(o), key);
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
  cmd->add_option("--suite", o->suite,
                  "a suite file, or NAME of bench/suites/NAME.yaml (dev, smoke, standard, standard-full, "
                  "standard-full-wide, holdout, large): its maps, "
                  "planners and seeds (--planners and --seeds override them)");
  cmd->add_option("--planners", o->planners_given,
                  "comma-separated planner names (default: gvdtg,nearest-frontier,explore-lite, or the suite's)");
  cmd->add_option("--runs", o->runs, "seeds 1..runs (ignored when --seeds is given)")->capture_default_str();
  cmd->add_option("--seeds", o->seeds, "seed list, e.g. 1-10 or 1,3,5");
  cmd->add_option("--jobs", o->jobs, "worker threads (0 = number of cores)")->capture_default_str();
  cmd->add_option("--config", o->config, "params YAML: planner sections and sim (see gvdtg print-params)");
  cmd->add_option(
      "--faults", o->faults,
      "seeded faults of every run: a comma list of dropouts, slow-maps, movers, doors, pose-drift, or all (default: "
      "sim.faults.enabled, none)");
  cmd->add_option("--shard", o->shard, "run share i of n (every n-th run starting at i), e.g. 0/2")
      ->capture_default_str();
  cmd->add_option("--merge", o->merge, "result folders to combine into --out (no runs)")->expected(1, -1);
  cmd->add_option("--out", o->out, "output folder")->required();
  cmd->add_flag("--quiet", o->quiet, "no progress output");
  cmd->add_flag("--no-reference", o->no_reference,
                "skip the known-map reference tour per map (the reference_ratio column stays empty); a suite uses the "
                "lengths its file records");
  cmd->callback([o, &selected] { selected = [o] { return runBenchCommand(*o); }; });
}

}  // namespace gvdtg::cli
