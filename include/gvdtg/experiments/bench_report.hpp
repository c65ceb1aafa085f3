// SPDX-License-Identifier: BSD-3-Clause
// Benchmark reports: reading episode outputs back, the per-run results.csv, the paper's table
// ("Result of simulations") as Markdown, and the default time limit of a map without one.
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "gvdtg/grid/occupancy_grid.hpp"
#include "gvdtg/sim/episode.hpp"

namespace gvdtg::experiments {

/// Default time limit of a map without `time_limit`: max(kTimeLimitFloorS, kTimeLimitPerFreeM2 ·
/// free area). k = 2.25 s/m² is the largest limit/area ratio of the built-in scenes (S1 500 s /
/// 347.4 m² = 1.44, S2 1.60, S3 1.70, S4 750 s / 335.0 m² = 2.24), so a real map, cluttered like
/// S4, is never given a tighter budget per square metre than any of the paper's scenes.
inline constexpr double kTimeLimitPerFreeM2 = 2.25;  ///< [s/m²]
inline constexpr double kTimeLimitFloorS = 300.0;    ///< [s]

/// The default limit for `ground_truth` [s]; free area = Free cells × resolution².
double defaultTimeLimitS(const OccupancyGrid& ground_truth);

/// Parses metrics.json text as written by metricsJson() (the trajectory is left empty; the
/// unreachable frontiers and the return home are read when present). `origin` names the source
/// in errors. @throw IoError naming the origin and the missing or mistyped key.
sim::Metrics parseMetricsJson(const std::string& text, const std::string& origin);

/// Reads and parses a metrics.json file. @throw IoError naming the path.
sim::Metrics readMetricsJson(const std::string& path);

/// Parses trajectory.csv text as written by trajectoryCsv(). @throw IoError naming the origin and line.
std::vector<sim::TrajectorySample> parseTrajectoryCsv(const std::string& text, const std::string& origin);

/// Reads and parses a trajectory.csv file. @throw IoError naming the path.
std::vector<sim::TrajectorySample> readTrajectoryCsv(const std::string& path);

/// `end_reason` string of metrics.json → EndReason. @throw IoError for an unknown string.
sim::EndReason parseEndReason(const std::string& text);

/// One line of the paper's table: one scene (map) and one method (planner).
struct TableRow {
  std::string map;
  std::string planner;
  std::size_t runs = 0;       ///< all runs of this map and planner
  std::size_t successes = 0;  ///< runs with success = true ("success number")
  double time_limit_s = 0.0;  ///< the limit of the runs (their largest, should they differ) [s]
  // Over the successful runs only; empty when none succeeded. Standard deviations are sample
  // standard deviations (n − 1 in the denominator), 0 for a single run.
  std::optional<double> time_mean_s, time_std_s;          ///< exploration time [s]
  std::optional<double> distance_mean_m, distance_std_m;  ///< movement distance [m]
  std::optional<double> speed_mean_mps;                   ///< mean of the runs' average speeds [m/s]
  std::optional<double> reference_ratio_mean;             ///< mean distance / the map's reference tour length
  // Over all runs (failures included).
  double coverage_mean = 0.0;       ///< mean final coverage, in [0, 1]
  double planning_ms_median = 0.0;  ///< median of the runs' median planning times [ms] (wall clock)
  double time_all_mean_s = 0.0;     ///< mean exploration time, failures at their end [s]
  // Over the runs that carry a motion breakdown (metrics.json "motion"); empty when none does.
  std::optional<double> turning_in_place_mean_s;  ///< mean time turning in place [s]
  std::optional<double> rotation_per_m_mean;      ///< mean of the runs' rotation / distance [rad/m]
};

/// True for an ablation preset of the GVD-TG planner: a name "gvdtg-<switch>" (src/planner/factory.cpp).
/// `gvdtg` itself, the baselines and `uniform-gvd` are not.
bool isAblationPreset(const std::string& planner);

/// Reference tour length per map name (`gvdtg reference`) [m]; maps without one are absent.
using ReferenceLengths = std::map<std::string, double>;

/// Groups runs by (map, planner), in the order in which each map, and each planner within it,
/// first appears in `runs`.
std::vector<TableRow> summarizeRuns(const std::vector<sim::Metrics>& runs, const ReferenceLengths& reference = {});

/// results.csv: header `map,planner,seed,success,coverage,time_s,distance_m,average_speed_mps,
/// time_limit_s,collisions,planning_ms_median,planning_ms_p95,planning_ms_max,end_reason,reference_ratio,
/// turning_in_place_s,rotation_rad,faults,mover_contacts`, then one row per run in the given order
/// (success as 0/1; coverage to 1e-4, times to 0.1 s, distances to 0.01 m, speeds to 1e-3 m/s,
/// planning times to 0.01 ms; reference_ratio = distance / the map's reference tour length, to
/// 1e-3, empty when the map has none; the motion columns empty for runs without a breakdown;
/// faults = the run's fault classes, quoted when several, and mover_contacts empty without faults).
std::string resultsCsv(const std::vector<sim::Metrics>& runs, const ReferenceLengths& reference = {});

/// The line table.md starts with when runs had faults: each fault set with its number of runs,
/// and the mover contacts per hour of those runs' exploration time. Empty when no run had faults.
std::string faultsSummary(const std::vector<sim::Metrics>& runs);

/// table.md: the paper's table layout — Scene | Method | exploration time avg, std (s) |
/// movement distance avg, std (m) | average speed (m/s) | time limit (s) | success number (k/n) |
/// distance / reference (mean over the successful runs).
/// The scene name stands on the first row of its group only. "–" where no run succeeded.
/// Ablation presets (isAblationPreset) are left out of that table and get their own section
/// "## Ablations of gvdtg" when there are any: per scene, the `gvdtg` row (when present) then each
/// preset, with success number, time and distance avg/std, time against `gvdtg` in % ("–" when
/// either has no success), mean final coverage and the median planning time.
std::string tableMarkdown(const std::vector<TableRow>& rows);

}  // namespace gvdtg::experiments
