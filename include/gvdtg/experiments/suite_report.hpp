// SPDX-License-Identifier: BSD-3-Clause
// The suite-level summary of a bench folder (docs/bench.md, "Suite figures"): per map the median
// time, distance and success of every planner; over the suite each planner's time ratio to the
// best baseline (median and geometric mean, with percentile-bootstrap 95 % intervals over maps),
// win rate, successes, distance over the reference tour, mean speed and in-place turning; the
// same per family.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "gvdtg/sim/episode.hpp"

namespace gvdtg::experiments {

/// What the summary needs of each map of the suite.
struct SuiteMapInfo {
  std::string name;
  std::string family;               ///< generator family, or "real" for map files
  double time_limit_s = 0.0;        ///< a failed run counts with this time
  double reference_length_m = 0.0;  ///< 0 = no reference tour
};

/// One planner on one map, over its seeds.
struct MapPlannerCell {
  int runs = 0, successes = 0;
  double median_time_s = 0.0;  ///< failed runs count as the time limit
  double median_distance_m = 0.0;
  double ratio = 0.0;  ///< median time / the map's best-baseline median time; 0 when the map is not counted
};

struct SuiteMapRow {
  SuiteMapInfo map;
  bool counted = false;  ///< some planner succeeded at least once
  double best_baseline_s = 0.0;
  std::map<std::string, MapPlannerCell> planners;
};

/// A planner over a set of maps (the suite, or one family).
struct PlannerFigures {
  std::string planner;
  int maps = 0;  ///< counted maps
  int runs = 0, successes = 0;
  double median_ratio = 0.0, median_ratio_lo = 0.0, median_ratio_hi = 0.0;
  double geomean_ratio = 0.0, geomean_ratio_lo = 0.0, geomean_ratio_hi = 0.0;
  double win_rate = 0.0;                 ///< share of counted maps with ratio < kWinRatio
  double distance_over_reference = 0.0;  ///< median over maps with a reference tour; 0 when none
  double mean_speed_mps = 0.0;           ///< mean over runs of distance / time
  double turning_share = 0.0;            ///< mean over runs of in-place turning time / exploration time
  /// Runs per end reason (sim::toString names), over every map of the set, counted or not.
  std::map<std::string, int> end_reasons;
  /// Runs that ended `stuck` or `no_frontier` (below the coverage target, before the time limit).
  int premature_ends = 0;
  int collision_runs = 0;  ///< runs with at least one collision
};

struct SuiteSummary {
  std::vector<std::string> planners;
  std::vector<std::string> baselines;
  std::vector<SuiteMapRow> maps;
  std::vector<std::string> unsolved;  ///< maps where no planner succeeded: listed, not counted
  std::vector<PlannerFigures> overall;
  std::map<std::string, std::vector<PlannerFigures>> by_family;
};

constexpr double kWinRatio = 0.97;  ///< a win: time ratio below this
constexpr int kBootstrapResamples = 10000;
constexpr std::uint64_t kBootstrapSeed = 20240601;

/// The summary of `runs` over `maps`. `baselines`: the planners whose lower median time per map
/// is the best baseline (those of them that ran). Deterministic.
SuiteSummary summarizeSuite(const std::vector<sim::Metrics>& runs, const std::vector<SuiteMapInfo>& maps,
                            const std::vector<std::string>& planners,
                            const std::vector<std::string>& baselines = {"nearest-frontier", "explore-lite"});

/// Percentile bootstrap 95 % interval of `stat` over resamples (with replacement) of `values`.
struct Interval {
  double lo = 0.0, hi = 0.0;
};
Interval bootstrapInterval(const std::vector<double>& values, double (*stat)(std::vector<double>), int resamples,
                           std::uint64_t seed);
double medianOf(std::vector<double> v);
double geometricMeanOf(std::vector<double> v);

/// suite.json: the summary as JSON.
std::string suiteJson(const SuiteSummary& s);
/// The summary's markdown: overall table, per-family tables, per-map table, unsolved maps.
std::string suiteMarkdown(const SuiteSummary& s);

}  // namespace gvdtg::experiments
