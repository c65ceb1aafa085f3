// SPDX-License-Identifier: BSD-3-Clause
// The params file: one YAML mapping per module, keys = the fields of that module's params
// struct. Absent keys keep the struct's default; unknown keys and wrong types are errors.
#pragma once

#include <string>

#include "gvdtg/baselines/explore_lite.hpp"
#include "gvdtg/baselines/nearest_frontier.hpp"
#include "gvdtg/planner/bounded_planner.hpp"
#include "gvdtg/planner/gvdtg_planner.hpp"
#include "gvdtg/sim/sim_params.hpp"

namespace gvdtg::io {

/// Everything a params file can set. Defaults are those of the member structs, except the one
/// set at nearest_frontier's initialiser.
struct ParamsFile {
  planner::GvdtgParams gvdtg;  ///< sections denoise, gvd, topology, graph, frontier, viewpoint, explorer
  /// Section nearest_frontier. The baseline skips frontier cells within 0.3 m (the robot's own cell
  /// and its lidar dead zone are no target); the struct's default stays 0 because the GVD-TG grid
  /// fallback uses the struct unchanged.
  baselines::NearestFrontierParams nearest_frontier{.min_target_distance_m = 0.3};
  baselines::ExploreLiteParams explore_lite;  ///< section explore_lite
  /// Section boundary, for every planner (makePlanner() wraps it in a BoundedPlanner); parsing
  /// copies the polygon to sim.episode.boundary, so that the simulator's coverage counts its
  /// inside only.
  planner::BoundaryParams boundary;
  /// Section sim with sub-sections robot, lidar, mapper, follower, episode. The seed
  /// (episode.seed) is not part of the file: drivers take it from the command line.
  sim::SimParams sim;
};

/// Reads and validates a params file. @throw IoError if unreadable; InvalidParamsError naming
/// the file, section and key for an unknown section or key, a wrong type or an invalid value.
ParamsFile loadParams(const std::string& path);

/// Parses params from YAML text (`origin` names it in errors).
ParamsFile parseParams(const std::string& yaml_text, const std::string& origin);

/// Which sections dumpParams() writes.
enum class ParamsScope {
  Everything,       ///< the whole file (`gvdtg print-params`)
  Gvdtg,            ///< the GVD-TG sections (explorer … viewpoint), boundary and sim
  NearestFrontier,  ///< nearest_frontier, boundary and sim
  ExploreLite,      ///< explore_lite, boundary and sim
};

/// The params file with every default and its doc comment (`gvdtg print-params`), or only the
/// sections one planner reads (a cache key that other planners' params do not change).
std::string dumpParams(const ParamsFile& params = {}, ParamsScope scope = ParamsScope::Everything);

}  // namespace gvdtg::io
