// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/experiments/bench_runner.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>

#include "gvdtg/common/error.hpp"
#include "gvdtg/io/map_io.hpp"
#include "gvdtg/registry/factory.hpp"
#include "gvdtg/sim/episode.hpp"

namespace gvdtg::experiments {
namespace {
namespace fs = std::filesystem;

// Real episodes on `map` with default params and the job's planner, seed and time limit.
EpisodeRunner realEpisodes(const io::LoadedMap& map) {
  return [&map](const BenchJob& j) {
    sim::SimParams params;
    params.episode.seed = j.seed;
    params.episode.time_limit_s = j.time_limit_s;
    PlannerConfig cfg;
    cfg.seed = j.seed;
    auto planner = makePlanner(j.planner, cfg);
    return sim::runEpisode(map.grid, *map.meta.start, *planner, params, {map.name, j.planner}).metrics;
  };
}

class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("gvdtg_bench_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string operator/(const std::string& s) const { return (path_ / s).string(); }

 private:
  fs::path path_;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// results.csv without the three wall-clock planning columns (11–13), which differ between runs.
std::string deterministicColumns(const std::string& csv) {
  std::istringstream in(csv);
  std::string out;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (i >= 10 && i <= 12) continue;
      out += f[i] + (i + 1 < f.size() ? "," : "\n");
    }
  }
  return out;
}

BenchPlan fakePlan() {
  BenchPlan p;
  p.maps = {{"A", "/nonexistent/A.yaml", 100.0}, {"B", "/nonexistent/B.yaml", 200.0}};
  p.planners = {"p1"};
  p.seeds = {1, 2, 3};
  return p;
}

sim::Metrics fakeMetrics(const BenchJob& j) {
  sim::Metrics m;
  m.map = j.map;
  m.planner = j.planner;
  m.seed = j.seed;
  m.success = j.seed != 2;
  m.coverage = 0.9 + 0.01 * static_cast<double>(j.seed);
  m.exploration_time_s = 10.0 * static_cast<double>(j.seed);
  m.distance_m = 2.0 * static_cast<double>(j.seed);
  m.average_speed_mps = 0.2;
  m.time_limit_s = j.time_limit_s;
  m.coverage_curve = {{0.0, 0.2}, {m.exploration_time_s, m.coverage}};
  m.end_reason = m.success ? sim::EndReason::CoverageReached : sim::EndReason::TimeLimit;
  m.trajectory = {{0.0, 1.0, 1.0, 0.0}, {0.1, 1.02, 1.0, 0.0}};
  return m;
}

TEST(ParseShardAndSeeds, AcceptsTheDocumentedFormsAndRejectsTheRest) {
  const Shard s = parseShard("1/4");
  EXPECT_EQ(s.index, 1);
  EXPECT_EQ(s.count, 4);
  EXPECT_THROW(parseShard("4/4"), InvalidParamsError);
  EXPECT_THROW(parseShard("0/0"), InvalidParamsError);
  EXPECT_THROW(parseShard("1"), InvalidParamsError);
  EXPECT_THROW(parseShard("-1/2"), InvalidParamsError);
  EXPECT_EQ(parseSeeds("1-3"), (std::vector<std::uint64_t>{1, 2, 3}));
  EXPECT_EQ(parseSeeds("5,1-2,2"), (std::vector<std::uint64_t>{5, 1, 2}));
  EXPECT_THROW(parseSeeds("3-1"), InvalidParamsError);
  EXPECT_THROW(parseSeeds("1,"), InvalidParamsError);
  EXPECT_THROW(parseSeeds("a"), InvalidParamsError);
}

TEST(BenchJobs, ShardsPartitionTheSweepInEnumerationOrder) {
  BenchPlan p = fakePlan();
  p.planners = {"p1", "p2"};
  const std::vector<BenchJob> all = benchJobs(p);
  ASSERT_EQ(all.size(), 12u);
  EXPECT_EQ(all[0].map, "A");
  EXPECT_EQ(all[3].planner, "p2");  // map-major, then planner, then seed
  EXPECT_EQ(all[6].map, "B");
  EXPECT_DOUBLE_EQ(all[6].time_limit_s, 200.0);
  std::set<std::string> seen;
  std::size_t total = 0;
  for (int i = 0; i < 3; ++i) {
    const std::vector<BenchJob> part = benchJobs(p, {i, 3});
    EXPECT_EQ(part.size(), 4u);
    for (std::size_t k = 0; k < part.size(); ++k) {
      EXPECT_EQ(part[k].map + part[k].planner + std::to_string(part[k].seed),
                all[3 * k + static_cast<std::size_t>(i)].map + all[3 * k + static_cast<std::size_t>(i)].planner +
                    std::to_string(all[3 * k + static_cast<std::size_t>(i)].seed));
      seen.insert(part[k].map + part[k].planner + std::to_string(part[k].seed));
    }
    total += part.size();
  }
  EXPECT_EQ(total, 12u);
  EXPECT_EQ(seen.size(), 12u);
}

TEST(RunBench, ResumptionSkipsFinishedRuns) {
  TempDir tmp;
  const std::string out = tmp / "out";
  std::atomic<int> calls{0};
  const EpisodeRunner runner = [&](const BenchJob& j) {
    ++calls;
    return fakeMetrics(j);
  };
  std::vector<BenchProgress> reports;
  const BenchProgressCallback progress = [&](const BenchProgress& p) { reports.push_back(p); };
  const std::vector<sim::Metrics> first = runBench(fakePlan(), {}, out, runner, 2, progress);
  EXPECT_EQ(calls.load(), 6);
  ASSERT_EQ(first.size(), 6u);
  ASSERT_EQ(reports.size(), 6u);
  EXPECT_EQ(reports.back().done, 6u);
  EXPECT_EQ(reports.back().resumed, 0u);
  EXPECT_TRUE(fs::exists(runDirectory(out, "B", "p1", 3) + "/metrics.json"));
  EXPECT_TRUE(fs::exists(runDirectory(out, "B", "p1", 3) + "/trajectory.csv"));

  // Everything is there: no call, the same metrics read back.
  reports.clear();
  const std::vector<sim::Metrics> second = runBench(fakePlan(), {}, out, runner, 2, progress);
  EXPECT_EQ(calls.load(), 6);
  ASSERT_EQ(reports.size(), 6u);
  EXPECT_EQ(reports.back().resumed, 6u);
  EXPECT_TRUE(reports.back().was_resumed);
  EXPECT_EQ(resultsCsv(second), resultsCsv(first));

  // One run lost: only it runs again.
  fs::remove(runDirectory(out, "A", "p1", 2) + "/metrics.json");
  runBench(fakePlan(), {}, out, runner, 2);
  EXPECT_EQ(calls.load(), 7);

  // A wider sweep on the same folder runs only the new seed and keeps the old ones in bench.json.
  BenchPlan wider = fakePlan();
  wider.seeds = {4};
  runBench(wider, {}, out, runner, 1);
  EXPECT_EQ(calls.load(), 9);
  EXPECT_EQ(readBenchPlan(out).seeds, (std::vector<std::uint64_t>{1, 2, 3, 4}));
  EXPECT_EQ(collectRuns(out).size(), 8u);
}

TEST(RunBench, AFailingRunnerStopsAndRethrowsKeepingFinishedRuns) {
  TempDir tmp;
  const std::string out = tmp / "out";
  std::atomic<int> calls{0};
  const EpisodeRunner failing = [&](const BenchJob& j) -> sim::Metrics {
    ++calls;
    if (j.map == "A" && j.seed == 2) throw InvalidMapError("broken map");
    return fakeMetrics(j);
  };
  EXPECT_THROW(runBench(fakePlan(), {}, out, failing, 1), InvalidMapError);
  EXPECT_EQ(calls.load(), 2);  // one thread: A1 done, A2 threw, nothing after
  EXPECT_TRUE(fs::exists(runDirectory(out, "A", "p1", 1) + "/metrics.json"));
  calls = 0;
  const EpisodeRunner ok = [&](const BenchJob& j) {
    ++calls;
    return fakeMetrics(j);
  };
  runBench(fakePlan(), {}, out, ok, 1);
  EXPECT_EQ(calls.load(), 5);
}

// A 3 m × 2 m room with a wall stub, saved as a map_server map: real episodes, a few seconds each.
std::string tinyMap(const std::string& dir) {
  OccupancyGrid g(60, 40, 0.05, {}, CellState::Free);
  for (int x = 0; x < 60; ++x) g(x, 0) = g(x, 39) = CellState::Occupied;
  for (int y = 0; y < 40; ++y) g(0, y) = g(59, y) = CellState::Occupied;
  for (int y = 0; y < 28; ++y) g(30, y) = g(31, y) = CellState::Occupied;  // wall from the south, gap at the top
  io::MapMetadata meta;
  meta.start = Pose2{0.5, 0.5, 0.0};
  meta.time_limit_s = 40.0;
  const std::string yaml = dir + "/tiny.yaml";
  io::saveMap(g, yaml, meta);
  return yaml;
}

TEST(RunBench, ShardsMergedEqualOneWholeRun) {
  TempDir tmp;
  const io::LoadedMap map = io::loadMap(tinyMap(tmp / ""));
  BenchPlan plan;
  plan.maps = {{map.name, map.yaml_path, *map.meta.time_limit_s}};
  plan.planners = {"nearest-frontier", "explore-lite"};
  plan.seeds = {1, 2, 3};
  const EpisodeRunner real = realEpisodes(map);
  runBench(plan, {}, tmp / "whole", real, 2);
  writeBenchReports(tmp / "whole");
  runBench(plan, {0, 2}, tmp / "s0", real, 2);
  runBench(plan, {1, 2}, tmp / "s1", real, 1);
  EXPECT_EQ(collectRuns(tmp / "s0").size(), 3u);
  EXPECT_EQ(collectRuns(tmp / "s1").size(), 3u);
  const std::vector<TableRow> rows = mergeBenchDirs({tmp / "s0", tmp / "s1"}, tmp / "merged");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].runs, 3u);
  EXPECT_EQ(rows[1].runs, 3u);
  const std::string whole_csv = slurp(tmp / "whole/results.csv");
  EXPECT_EQ(std::count(whole_csv.begin(), whole_csv.end(), '\n'), 7);
  EXPECT_EQ(deterministicColumns(slurp(tmp / "merged/results.csv")), deterministicColumns(whole_csv));
  EXPECT_EQ(slurp(tmp / "merged/table.md"), slurp(tmp / "whole/table.md"));
  EXPECT_EQ(slurp(tmp / "merged/bench.json"), slurp(tmp / "whole/bench.json"));
  for (const char* f : {"coverage.png", "trajectories.png", "table.md"}) {
    EXPECT_GT(fs::file_size(tmp / (std::string("merged/") + f)), 100u) << f;
  }
  // Trajectories: the merged copy is byte-identical to the whole run's (deterministic episodes).
  EXPECT_EQ(slurp(runDirectory(tmp / "merged", "tiny", "explore-lite", 2) + "/trajectory.csv"),
            slurp(runDirectory(tmp / "whole", "tiny", "explore-lite", 2) + "/trajectory.csv"));
  // Merging into one of the inputs works too, and is idempotent.
  mergeBenchDirs({tmp / "s0", tmp / "s1"}, tmp / "s0");
  EXPECT_EQ(slurp(tmp / "s0/results.csv"), slurp(tmp / "merged/results.csv"));
  EXPECT_THROW(mergeBenchDirs({tmp / "nothing"}, tmp / "x"), IoError);
}

// The threaded part of `gvdtg bench` (what `make test-tsan` runs under ThreadSanitizer): every
// planner family (the GVD-TG planner, a preset of it, both frontier baselines) in two worker
// threads that share the ground-truth grid. Episodes are deterministic, so the parallel sweep must
// equal the one-worker sweep run for run; shared mutable state in a planner would show as a
// difference here and as a race under TSan.
TEST(RunBench, TwoWorkersEqualOneWorkerForEveryPlannerFamily) {
  TempDir tmp;
  const io::LoadedMap map = io::loadMap(tinyMap(tmp / ""));
  BenchPlan plan;
  plan.maps = {{map.name, map.yaml_path, *map.meta.time_limit_s}};
  plan.planners = {"gvdtg", "uniform-gvd", "nearest-frontier", "explore-lite"};
  plan.seeds = {1, 2};
  const EpisodeRunner real = realEpisodes(map);
  const std::vector<sim::Metrics> par = runBench(plan, {}, tmp / "par", real, 2);
  const std::vector<sim::Metrics> ser = runBench(plan, {}, tmp / "ser", real, 1);
  ASSERT_EQ(par.size(), 8u);
  ASSERT_EQ(ser.size(), 8u);
  for (std::size_t i = 0; i < par.size(); ++i) {
    SCOPED_TRACE(par[i].planner + " seed " + std::to_string(par[i].seed));
    EXPECT_EQ(par[i].planner, ser[i].planner);
    EXPECT_GT(par[i].trajectory.size(), 10u);  // the robot moved: a real episode, not an early exit
    EXPECT_EQ(par[i].collisions, 0);
    EXPECT_EQ(par[i].trajectory.size(), ser[i].trajectory.size());
    EXPECT_EQ(par[i].distance_m, ser[i].distance_m);
    EXPECT_EQ(par[i].coverage, ser[i].coverage);
    EXPECT_EQ(slurp(runDirectory(tmp / "par", "tiny", par[i].planner, par[i].seed) + "/trajectory.csv"),
              slurp(runDirectory(tmp / "ser", "tiny", ser[i].planner, ser[i].seed) + "/trajectory.csv"));
  }
}

}  // namespace
}  // namespace gvdtg::experiments
