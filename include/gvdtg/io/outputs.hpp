// SPDX-License-Identifier: BSD-3-Clause
// Episode outputs: metrics.json and trajectory.csv. Every file is written atomically.
#pragma once

#include <string>
#include <vector>

#include "gvdtg/sim/episode.hpp"

namespace gvdtg::io {

/// The metrics as JSON text, keys in this order: map, planner, seed, success, coverage,
/// exploration_time_s, distance_m, average_speed_mps, time_limit_s, collisions, replans,
/// planning_ms {median, p95, max}, coverage_curve [[t, coverage], …], end_reason. Three keys are
/// added only when they apply: "unreachable_frontiers" [[x, y], …] when end_reason is "stuck",
/// "frontiers_left" [{x, y, size_m, why}, …] when the planner listed the frontier groups left at
/// its end (Plan::frontiers_left), and "return_home" {reached, time_s, distance_m, failure} when
/// a return was attempted.
std::string metricsJson(const sim::Metrics& m);

/// `t,x,y,yaw` header, then one row per sample (t in s to 1e-3, x y in m and yaw in rad to 1e-6).
std::string trajectoryCsv(const std::vector<sim::TrajectorySample>& trajectory);

/// Writes metricsJson() to `path` atomically. @throw IoError naming the path.
void writeMetricsJson(const std::string& path, const sim::Metrics& m);

/// Writes trajectoryCsv() to `path` atomically. @throw IoError naming the path.
void writeTrajectoryCsv(const std::string& path, const std::vector<sim::TrajectorySample>& trajectory);

}  // namespace gvdtg::io
