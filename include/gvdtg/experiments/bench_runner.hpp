// SPDX-License-Identifier: BSD-3-Clause
// The benchmark sweep: maps × planners × seeds, run in worker threads, resumable, shardable and
// mergeable. Layout of a result folder DIR:
//   DIR/bench.json                               the sweep (maps with YAML path and time limit, planners, seeds)
//   DIR/<map>/<planner>/<seed>/metrics.json      one run (written last: its presence = the run is complete)
//   DIR/<map>/<planner>/<seed>/trajectory.csv
//   DIR/results.csv, DIR/table.md, DIR/coverage.png, DIR/trajectories.png   the reports
// The episode itself is injected (EpisodeRunner): this room knows files, not planners.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "gvdtg/experiments/bench_report.hpp"
#include "gvdtg/sim/episode.hpp"

namespace gvdtg::experiments {

/// One map of a sweep.
struct BenchMap {
  std::string name;               ///< folder name and table label (the YAML's file stem)
  std::string yaml_path;          ///< map_server YAML of the ground truth (absolute when written by the CLI)
  double time_limit_s = 0;        ///< exploration time limit of its runs [s], > 0
  double reference_length_m = 0;  ///< known-map reference tour length (`gvdtg reference`) [m]; 0 = not computed
  std::string family{};           ///< suite family of the map ("real" for map files), empty outside a suite
};

/// A sweep: every map × planner × seed.
struct BenchPlan {
  std::vector<BenchMap> maps;
  std::vector<std::string> planners;
  std::vector<std::uint64_t> seeds;
};

/// Runs `index` of every `count` (jobs enumerated map-major, then planner, then seed).
struct Shard {
  int index = 0;  ///< which share, in [0, count)
  int count = 1;  ///< number of shares, ≥ 1
  void validate() const;
};

/// Parses "i/n". @throw InvalidParamsError naming the text.
Shard parseShard(const std::string& text);

/// Parses a seed list: "1-10", "3", "1,4,7-9". @throw InvalidParamsError naming the text.
std::vector<std::uint64_t> parseSeeds(const std::string& text);

/// One run of a sweep.
struct BenchJob {
  std::size_t map_index = 0;  ///< into BenchPlan::maps
  std::string map;
  std::string planner;
  std::uint64_t seed = 0;
  double time_limit_s = 0;
};

/// The jobs of `plan` in shard `shard`: job k of the full enumeration belongs to shard k mod n.
std::vector<BenchJob> benchJobs(const BenchPlan& plan, const Shard& shard = {});

/// DIR/<map>/<planner>/<seed>
std::string runDirectory(const std::string& out_dir, const std::string& map, const std::string& planner,
                         std::uint64_t seed);

/// Runs one episode; returns its metrics with the trajectory filled in. May throw.
using EpisodeRunner = std::function<sim::Metrics(const BenchJob&)>;

/// Reported once per finished run (resumed ones included), serialised (never two at once).
struct BenchProgress {
  std::size_t done = 0;      ///< runs finished so far, resumed ones included
  std::size_t total = 0;     ///< runs of this invocation
  std::size_t resumed = 0;   ///< runs read back instead of run
  double elapsed_s = 0.0;    ///< wall time since the start of runBench [s]
  double eta_s = -1.0;       ///< estimated wall time left [s], < 0 while unknown
  bool was_resumed = false;  ///< this run was read back
  const BenchJob* job = nullptr;
  const sim::Metrics* metrics = nullptr;
};
using BenchProgressCallback = std::function<void(const BenchProgress&)>;

/// The cache key of a run: a text that changes whenever what the run depends on changes (simulator
/// params, planner name and params, map content, seed, time limit). See runBench().
using RunKey = std::function<std::string(const BenchJob&)>;

/// Runs the jobs of `plan` in `shard` into `out_dir`: a run whose metrics.json exists (and, when
/// `key` is given, whose key.txt holds key(job)) is read back and not run again; the others are given to `threads`
/// worker threads (0 = the hardware's concurrency), each writing trajectory.csv then metrics.json. Merges `plan` into
/// the folder's bench.json first. Returns the metrics of the shard's jobs in job order (trajectories empty for resumed
/// runs). If a runner throws, no new job starts and the first error is rethrown after the workers stop; finished runs
/// stay on disk. With `key`, a run also writes key.txt before its metrics.json, and a run without key.txt is run again.
std::vector<sim::Metrics> runBench(const BenchPlan& plan, const Shard& shard, const std::string& out_dir,
                                   const EpisodeRunner& runner, int threads = 0,
                                   const BenchProgressCallback& progress = {}, const RunKey& key = {});

/// bench.json text / file. The folder's existing sweep is extended, never shrunk, by writeBenchPlan.
std::string benchPlanJson(const BenchPlan& plan);
BenchPlan parseBenchPlan(const std::string& text, const std::string& origin);
/// Reads DIR/bench.json. @throw IoError when missing or malformed.
BenchPlan readBenchPlan(const std::string& dir);
/// Union of two sweeps: maps (by name; `b` wins on a conflict), planners and seeds, in first-seen order.
BenchPlan mergeBenchPlans(const BenchPlan& a, const BenchPlan& b);

/// The completed runs of DIR (those of its bench.json whose metrics.json exists), in sweep order.
std::vector<sim::Metrics> collectRuns(const std::string& dir);

/// Writes results.csv, table.md, coverage.png and trajectories.png of DIR from its completed runs.
/// The trajectory panels show the smallest seed of the sweep; a map whose YAML cannot be loaded
/// gets blank panels. Returns the table rows.
std::vector<TableRow> writeBenchReports(const std::string& dir);

/// Copies the completed runs of every folder of `dirs` into `out_dir` (a run already there is kept),
/// merges their sweeps into out_dir/bench.json and rewrites the reports. `out_dir` may be one of
/// `dirs`. Returns the table rows. @throw IoError for a folder without bench.json.
std::vector<TableRow> mergeBenchDirs(const std::vector<std::string>& dirs, const std::string& out_dir);

}  // namespace gvdtg::experiments
