// SPDX-License-Identifier: BSD-3-Clause
// Builds any planner by name (GVD-TG and the baselines) for the CLI, the benchmark and ROS.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "gvdtg/planner/exploration_planner.hpp"

namespace gvdtg {

struct PlannerConfig {
  std::string params_file;        ///< optional params YAML; empty = the planner's defaults
  std::uint64_t seed = 1;         ///< for any random choice inside the planner
  double robot_radius_m = 0.105;  ///< the robot's footprint radius [m], > 0
};

/// A new planner called `name` (one of plannerNames()).
/// @throw InvalidParamsError for an unknown name (listing the known ones) or bad params.
std::unique_ptr<ExplorationPlanner> makePlanner(const std::string& name, const PlannerConfig& cfg);

/// The names makePlanner() accepts, the default first.
std::vector<std::string> plannerNames();

}  // namespace gvdtg
