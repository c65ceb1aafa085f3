// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/experiments/bench_runner.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "gvdtg/common/error.hpp"
#include "gvdtg/experiments/suite_report.hpp"
#include "gvdtg/io/bench_figures.hpp"
#include "gvdtg/io/map_io.hpp"
#include "gvdtg/io/outputs.hpp"

namespace gvdtg::experiments {
namespace fs = std::filesystem;
namespace {

std::uint64_t parseUnsigned(const std::string& s, const std::string& whole, const char* what) {
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 18) {
    throw InvalidParamsError(std::string(what) + " '" + whole + "': '" + s + "' is not a non-negative whole number");
  }
  return std::stoull(s);
}

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot open '" + path + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string metricsPath(const std::string& dir, const BenchJob& j) {
  return (fs::path(runDirectory(dir, j.map, j.planner, j.seed)) / "metrics.json").string();
}

template <typename T>
void addUnique(std::vector<T>& v, const T& x) {
  if (std::find(v.begin(), v.end(), x) == v.end()) v.push_back(x);
}

}  // namespace

void Shard::validate() const {
  if (count < 1) throw InvalidParamsError("shard count " + std::to_string(count) + " must be ≥ 1");
  if (index < 0 || index >= count) {
    throw InvalidParamsError("shard index " + std::to_string(index) + " must be in [0, " + std::to_string(count) + ")");
  }
}

Shard parseShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) throw InvalidParamsError("--shard '" + text + "': expected i/n, e.g. 0/4");
  Shard s;
  const std::uint64_t i = parseUnsigned(text.substr(0, slash), text, "--shard");
  const std::uint64_t n = parseUnsigned(text.substr(slash + 1), text, "--shard");
  if (n > 1000000) throw InvalidParamsError("--shard '" + text + "': too many shards");
  s.index = static_cast<int>(std::min<std::uint64_t>(i, 1000000));
  s.count = static_cast<int>(n);
  try {
    s.validate();
  } catch (const InvalidParamsError& e) {
    throw InvalidParamsError("--shard '" + text + "': " + e.what());
  }
  return s;
}

std::vector<std::uint64_t> parseSeeds(const std::string& text) {
  std::vector<std::uint64_t> seeds;
  std::stringstream ss(text);
  std::string part;
  bool any = false;
  while (std::getline(ss, part, ',')) {
    any = true;
    const std::size_t dash = part.find('-');
    if (dash == std::string::npos) {
      addUnique(seeds, parseUnsigned(part, text, "--seeds"));
      continue;
    }
    const std::uint64_t a = parseUnsigned(part.substr(0, dash), text, "--seeds");
    const std::uint64_t b = parseUnsigned(part.substr(dash + 1), text, "--seeds");
    if (b < a) throw InvalidParamsError("--seeds '" + text + "': range '" + part + "' runs backwards");
    if (b - a > 100000) throw InvalidParamsError("--seeds '" + text + "': range '" + part + "' is too long");
    for (std::uint64_t s = a; s <= b; ++s) addUnique(seeds, s);
  }
  if (!any || text.empty() || text.back() == ',')
    throw InvalidParamsError("--seeds '" + text + "': expected e.g. 1-10 or 1,3,5");
  return seeds;
}

std::vector<BenchJob> benchJobs(const BenchPlan& plan, const Shard& shard) {
  shard.validate();
  std::vector<BenchJob> jobs;
  std::size_t k = 0;
  for (std::size_t m = 0; m < plan.maps.size(); ++m) {
    for (const std::string& planner : plan.planners) {
      for (std::uint64_t seed : plan.seeds) {
        if (k++ % static_cast<std::size_t>(shard.count) != static_cast<std::size_t>(shard.index)) continue;
        jobs.push_back({m, plan.maps[m].name, planner, seed, plan.maps[m].time_limit_s});
      }
    }
  }
  return jobs;
}

std::string runDirectory(const std::string& out_dir, const std::string& map, const std::string& planner,
                         std::uint64_t seed) {
  return (fs::path(out_dir) / map / planner / std::to_string(seed)).string();
}

std::string benchPlanJson(const BenchPlan& plan) {
  nlohmann::ordered_json j;
  nlohmann::ordered_json maps = nlohmann::ordered_json::array();
  for (const BenchMap& m : plan.maps) {
    maps.push_back({{"name", m.name},
                    {"yaml", m.yaml_path},
                    {"time_limit_s", m.time_limit_s},
                    {"reference_length_m", m.reference_length_m},
                    {"family", m.family}});
  }
  j["maps"] = std::move(maps);
  j["planners"] = plan.planners;
  j["seeds"] = plan.seeds;
  return j.dump(2) + "\n";
}

namespace {
// Folders written before the reference tour had its name keep the length under "oracle_length_m";
// reading both keeps them resumable and mergeable.
double referenceLength(const nlohmann::json& map) {
  if (map.contains("reference_length_m")) return map.at("reference_length_m").get<double>();
  return map.value("oracle_length_m", 0.0);
}
}  // namespace

BenchPlan parseBenchPlan(const std::string& text, const std::string& origin) {
  BenchPlan plan;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    for (const auto& m : j.at("maps")) {
      plan.maps.push_back({m.at("name").get<std::string>(), m.at("yaml").get<std::string>(),
                           m.at("time_limit_s").get<double>(), referenceLength(m), m.value("family", "")});
    }
    plan.planners = j.at("planners").get<std::vector<std::string>>();
    plan.seeds = j.at("seeds").get<std::vector<std::uint64_t>>();
  } catch (const nlohmann::json::exception& e) {
    throw IoError(origin + ": not a benchmark sweep (" + e.what() + ")");
  }
  return plan;
}

BenchPlan readBenchPlan(const std::string& dir) {
  const std::string path = (fs::path(dir) / "bench.json").string();
  if (!fs::exists(path)) throw IoError("'" + dir + "' is not a benchmark folder: no bench.json in it");
  return parseBenchPlan(readText(path), "'" + path + "'");
}

BenchPlan mergeBenchPlans(const BenchPlan& a, const BenchPlan& b) {
  BenchPlan out = a;
  for (const BenchMap& m : b.maps) {
    auto it = std::find_if(out.maps.begin(), out.maps.end(), [&](const BenchMap& x) { return x.name == m.name; });
    if (it == out.maps.end()) {
      out.maps.push_back(m);
    } else {
      *it = m;
    }
  }
  for (const std::string& p : b.planners) addUnique(out.planners, p);
  for (std::uint64_t s : b.seeds) addUnique(out.seeds, s);
  return out;
}

namespace {

// The counters of one sweep and its progress reports, shared by the worker threads.
struct Sweep {
  const std::vector<BenchJob>& jobs;
  std::vector<sim::Metrics>& results;
  const BenchProgressCallback& progress;
  const RunKey& key;
  int threads = 1;
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  std::mutex mutex{};  // guards the counters and the progress callback
  std::size_t done = 0, resumed = 0, fresh = 0;
  double fresh_wall_s = 0.0;  // sum over fresh runs of their wall time, for the ETA

  // Call with `mutex` held, after counting run i.
  void report(std::size_t i, bool was_resumed) const {
    if (!progress) return;
    BenchProgress p;
    p.done = done;
    p.total = jobs.size();
    p.resumed = resumed;
    p.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    p.was_resumed = was_resumed;
    p.job = &jobs[i];
    p.metrics = &results[i];
    const std::size_t left = jobs.size() - done;
    if (left == 0) {
      p.eta_s = 0.0;
    } else if (fresh > 0) {
      // Wall time per fresh run, shared by the workers that run in parallel.
      p.eta_s =
          fresh_wall_s / static_cast<double>(fresh) * static_cast<double>(left) /
          static_cast<double>(std::max<std::size_t>(1, std::min<std::size_t>(static_cast<std::size_t>(threads), left)));
    }
    progress(p);
  }
};

std::string keyPath(const std::string& out_dir, const BenchJob& j) {
  return (fs::path(runDirectory(out_dir, j.map, j.planner, j.seed)) / "key.txt").string();
}

// Without a key function every finished run is kept; with one, only those run under the same key.
bool keyMatches(const Sweep& sweep, const std::string& out_dir, const BenchJob& job) {
  if (!sweep.key) return true;
  std::ifstream in(keyPath(out_dir, job));
  std::stringstream text;
  text << in.rdbuf();
  return in && text.str() == sweep.key(job);
}

// Reads back the finished runs (same key, when keyed); returns the indices of the others.
std::vector<std::size_t> resumeRuns(Sweep& sweep, const std::string& out_dir) {
  std::vector<std::size_t> pending;
  for (std::size_t i = 0; i < sweep.jobs.size(); ++i) {
    const std::string path = metricsPath(out_dir, sweep.jobs[i]);
    if (fs::exists(path) && keyMatches(sweep, out_dir, sweep.jobs[i])) {
      sweep.results[i] = readMetricsJson(path);
      std::lock_guard lock(sweep.mutex);
      ++sweep.done;
      ++sweep.resumed;
      sweep.report(i, true);
    } else {
      pending.push_back(i);
    }
  }
  return pending;
}

// Runs the pending jobs on sweep.threads threads (this one included), writing each run's files;
// stops taking jobs after the first exception, which it rethrows once every thread is done.
void runPending(Sweep& sweep, const std::vector<std::size_t>& pending, const std::string& out_dir,
                const EpisodeRunner& runner) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr first_error;
  auto worker = [&] {
    while (!failed.load()) {
      const std::size_t k = next.fetch_add(1);
      if (k >= pending.size()) return;
      const std::size_t i = pending[k];
      const BenchJob& job = sweep.jobs[i];
      const auto start = std::chrono::steady_clock::now();
      try {
        sim::Metrics m = runner(job);
        const std::string dir = runDirectory(out_dir, job.map, job.planner, job.seed);
        io::writeTrajectoryCsv((fs::path(dir) / "trajectory.csv").string(), m.trajectory);
        if (sweep.key) io::writeFileAtomic(keyPath(out_dir, job), sweep.key(job));
        io::writeMetricsJson((fs::path(dir) / "metrics.json").string(), m);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::lock_guard lock(sweep.mutex);
        sweep.results[i] = std::move(m);
        ++sweep.done;
        ++sweep.fresh;
        sweep.fresh_wall_s += wall;
        sweep.report(i, false);
      } catch (...) {
        std::lock_guard lock(sweep.mutex);
        if (!first_error) first_error = std::current_exception();
        failed.store(true);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < sweep.threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (first_error) std::rethrow_exception(first_error);
}

}  // namespace

std::vector<sim::Metrics> runBench(const BenchPlan& plan, const Shard& shard, const std::string& out_dir,
                                   const EpisodeRunner& runner, int threads, const BenchProgressCallback& progress,
                                   const RunKey& key) {
  const std::vector<BenchJob> jobs = benchJobs(plan, shard);
  BenchPlan on_disk = plan;
  if (fs::exists(fs::path(out_dir) / "bench.json")) on_disk = mergeBenchPlans(readBenchPlan(out_dir), plan);
  io::writeFileAtomic((fs::path(out_dir) / "bench.json").string(), benchPlanJson(on_disk));

  std::vector<sim::Metrics> results(jobs.size());
  Sweep sweep{jobs, results, progress, key};
  const std::vector<std::size_t> pending = resumeRuns(sweep, out_dir);
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  sweep.threads = static_cast<int>(
      std::min<std::size_t>(static_cast<std::size_t>(threads), std::max<std::size_t>(1, pending.size())));
  if (!pending.empty()) runPending(sweep, pending, out_dir, runner);
  return results;
}

std::vector<sim::Metrics> collectRuns(const std::string& dir) {
  const BenchPlan plan = readBenchPlan(dir);
  std::vector<sim::Metrics> runs;
  for (const BenchJob& j : benchJobs(plan)) {
    const std::string path = metricsPath(dir, j);
    if (fs::exists(path)) runs.push_back(readMetricsJson(path));
  }
  return runs;
}

namespace {

// A coverage panel titled `title`: per planner, the coverage curves of the runs `take` accepts.
template <typename Take>
io::CoveragePanel coveragePanel(const std::string& title, double time_limit_s, const std::vector<std::string>& planners,
                                const std::vector<sim::Metrics>& runs, Take take) {
  io::CoveragePanel panel;
  panel.map = title;
  panel.time_limit_s = time_limit_s;
  for (const std::string& planner : planners) {
    io::CoverageSeries s;
    s.planner = planner;
    for (const sim::Metrics& m : runs) {
      if (m.planner == planner && take(m)) s.curves.push_back(m.coverage_curve);
    }
    if (!s.curves.empty()) panel.series.push_back(std::move(s));
  }
  return panel;
}

// coverage_families.png: a panel per family, each planner's coverage over all runs of its maps.
void writeFamilyCoverage(const std::string& dir, const BenchPlan& plan, const std::vector<sim::Metrics>& runs) {
  std::map<std::string, std::pair<std::set<std::string>, double>> families;  // family -> (maps, largest limit)
  for (const BenchMap& m : plan.maps) {
    auto& f = families[m.family.empty() ? "maps" : m.family];
    f.first.insert(m.name);
    f.second = std::max(f.second, m.time_limit_s);
  }
  std::vector<io::CoveragePanel> panels;
  for (const auto& family : families) {
    const std::set<std::string>& names = family.second.first;
    io::CoveragePanel panel =
        coveragePanel(family.first + " (" + std::to_string(names.size()) + " maps)", family.second.second,
                      plan.planners, runs, [&](const sim::Metrics& m) { return names.count(m.map) > 0; });
    if (!panel.series.empty()) panels.push_back(std::move(panel));
  }
  io::writePng((fs::path(dir) / "coverage_families.png").string(), io::renderCoverageFigure(panels));
}

// suite.json and ratios.png of DIR; returns the suite's markdown, or "" when no baseline ran
// (there is nothing to compare with).
std::string writeSuiteReport(const std::string& dir, const BenchPlan& plan, const std::vector<sim::Metrics>& runs) {
  std::vector<SuiteMapInfo> maps;
  for (const BenchMap& m : plan.maps) {
    maps.push_back({m.name, m.family.empty() ? "maps" : m.family, m.time_limit_s, m.reference_length_m});
  }
  const SuiteSummary s = summarizeSuite(runs, maps, plan.planners);
  if (s.baselines.empty()) return "";
  io::writeFileAtomic((fs::path(dir) / "suite.json").string(), suiteJson(s));
  std::vector<io::RatioSeries> series;
  for (const std::string& p : plan.planners) {
    io::RatioSeries r{p, {}};
    for (const SuiteMapRow& row : s.maps) {
      const auto it = row.planners.find(p);
      if (row.counted && it != row.planners.end()) r.ratios.push_back(it->second.ratio);
    }
    series.push_back(std::move(r));
  }
  io::writePng(
      (fs::path(dir) / "ratios.png").string(),
      io::renderRatioFigure(series, "time / best baseline per map (" + std::to_string(s.maps.size()) + " maps)"));
  writeFamilyCoverage(dir, plan, runs);
  return "\n" + suiteMarkdown(s);
}

}  // namespace

std::vector<TableRow> writeBenchReports(const std::string& dir) {
  const BenchPlan plan = readBenchPlan(dir);
  const std::vector<sim::Metrics> runs = collectRuns(dir);
  ReferenceLengths reference;
  for (const BenchMap& m : plan.maps) {
    if (m.reference_length_m > 0.0) reference[m.name] = m.reference_length_m;
  }
  const std::vector<TableRow> rows = summarizeRuns(runs, reference);
  io::writeFileAtomic((fs::path(dir) / "results.csv").string(), resultsCsv(runs, reference));
  const std::string suite_md = writeSuiteReport(dir, plan, runs);
  io::writeFileAtomic((fs::path(dir) / "table.md").string(), faultsSummary(runs) + tableMarkdown(rows) + suite_md);

  // coverage.png: one panel per map that has runs.
  std::vector<io::CoveragePanel> panels;
  for (const BenchMap& map : plan.maps) {
    io::CoveragePanel panel = coveragePanel(map.name, map.time_limit_s, plan.planners, runs,
                                            [&](const sim::Metrics& m) { return m.map == map.name; });
    if (!panel.series.empty()) panels.push_back(std::move(panel));
  }
  io::writePng((fs::path(dir) / "coverage.png").string(), io::renderCoverageFigure(panels));

  // trajectories.png: maps × planners, the smallest seed of the sweep.
  if (!plan.seeds.empty() && !plan.maps.empty() && !plan.planners.empty()) {
    const std::uint64_t seed = *std::min_element(plan.seeds.begin(), plan.seeds.end());
    std::vector<std::unique_ptr<OccupancyGrid>> grids;
    std::vector<std::string> row_labels;
    std::vector<std::vector<io::TrajectoryCell>> cells;
    for (const BenchMap& map : plan.maps) {
      auto grid = std::make_unique<OccupancyGrid>();
      try {
        *grid = io::loadMap(map.yaml_path).grid;
      } catch (const Error&) {
        grid.reset();  // a sweep merged from another machine: its maps may live elsewhere
      }
      row_labels.push_back(map.name);
      std::vector<io::TrajectoryCell> row;
      for (const std::string& planner : plan.planners) {
        io::TrajectoryCell cell;
        const std::string run_dir = runDirectory(dir, map.name, planner, seed);
        const std::string traj = (fs::path(run_dir) / "trajectory.csv").string();
        if (grid && fs::exists(fs::path(run_dir) / "metrics.json") && fs::exists(traj)) {
          cell.ground_truth = grid.get();
          cell.trajectory = readTrajectoryCsv(traj);
        }
        row.push_back(std::move(cell));
      }
      cells.push_back(std::move(row));
      grids.push_back(std::move(grid));
    }
    const std::string title = "seed " + std::to_string(seed) + ", blue = start, red = end";
    io::writePng((fs::path(dir) / "trajectories.png").string(),
                 io::renderTrajectoryGrid(row_labels, plan.planners, cells, title));
  }
  return rows;
}

std::vector<TableRow> mergeBenchDirs(const std::vector<std::string>& dirs, const std::string& out_dir) {
  BenchPlan merged;
  std::vector<BenchPlan> plans;
  for (const std::string& d : dirs) plans.push_back(readBenchPlan(d));
  if (fs::exists(fs::path(out_dir) / "bench.json")) merged = readBenchPlan(out_dir);
  for (const BenchPlan& p : plans) merged = mergeBenchPlans(merged, p);
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    std::error_code ec;
    if (fs::exists(out_dir) && fs::equivalent(dirs[k], out_dir, ec)) continue;
    for (const BenchJob& j : benchJobs(plans[k])) {
      const fs::path src = runDirectory(dirs[k], j.map, j.planner, j.seed);
      const fs::path dst = runDirectory(out_dir, j.map, j.planner, j.seed);
      if (!fs::exists(src / "metrics.json") || fs::exists(dst / "metrics.json")) continue;
      // trajectory.csv first, metrics.json last: an interrupted merge leaves no half run.
      if (fs::exists(src / "trajectory.csv"))
        io::writeFileAtomic((dst / "trajectory.csv").string(), readText((src / "trajectory.csv").string()));
      io::writeFileAtomic((dst / "metrics.json").string(), readText((src / "metrics.json").string()));
    }
  }
  io::writeFileAtomic((fs::path(out_dir) / "bench.json").string(), benchPlanJson(merged));
  return writeBenchReports(out_dir);
}

}  // namespace gvdtg::experiments
