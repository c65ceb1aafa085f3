// SPDX-License-Identifier: BSD-3-Clause
// Benchmark suites (docs/bench.md): the maps of a suite file made or loaded and checked against
// the file before any run, and the entries a suite file is written from.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gvdtg/experiments/map_families.hpp"
#include "gvdtg/grid/occupancy_grid.hpp"
#include "gvdtg/io/suite_file.hpp"

namespace gvdtg::experiments {

/// A map of a suite, ready to run.
struct SuiteMap {
  io::SuiteMapEntry entry;
  std::string family;       ///< the generator family, or "real" for a map file
  OccupancyGrid grid;       ///< the ground truth
  std::string labels_json;  ///< rooms and doors of a generated map (labelsJson()), empty for files
};

/// Makes every map of `suite`: generated ones from family, seed and variant, files relative to
/// the suite file's folder. Checks, before any run, that every map hashes to its entry's hash,
/// its start is free for a disk of `robot_radius_m`, and every planner is in `known_planners`.
/// @throw InvalidParamsError "SUITE:LINE: …" naming the map, the hash or the planner at fault.
std::vector<SuiteMap> resolveSuite(const io::SuiteFile& suite, const std::vector<std::string>& known_planners,
                                   double robot_radius_m = 0.105);

/// The time limit of a suite map: max(300 s, 2.25 s/m² × free area, 1.5 × the reference tour's time).
double suiteTimeLimit(double free_area_m2, double reference_time_s);

/// The suite entry of a ground truth: its hash, the start, the free area reachable by a disk of
/// `robot_radius_m`, the reference tour (computed here when `reference`; building-sized maps skip
/// it) and the time limit from them. `entry` holds name and either file or family/seed/variant.
io::SuiteMapEntry completeSuiteEntry(io::SuiteMapEntry entry, const OccupancyGrid& grid, const Pose2& start,
                                     bool reference = true, double robot_radius_m = 0.105);

}  // namespace gvdtg::experiments
