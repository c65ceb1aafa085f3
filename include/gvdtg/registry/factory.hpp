// SPDX-License-Identifier: BSD-3-Clause
// Builds planners by name, so drivers (CLI, benchmark, ROS node) need not know their types.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "gvdtg/planner/exploration_planner.hpp"

namespace gvdtg {

struct PlannerConfig {
  std::string params_file;        ///< optional YAML params file ("" = defaults)
  std::uint64_t seed = 1;         ///< seeds every random choice of the planner
  double robot_radius_m = 0.105;  ///< robot disk radius used for collision-free paths [m]
  double v_max_mps = 0.3;         ///< the robot's speed limit: costs in seconds [m/s]
  double omega_max_radps = 0.3;   ///< the robot's turn-rate limit [rad/s]
};

/// @throw InvalidParamsError for an unknown name (the message lists the known ones) or bad params.
std::unique_ptr<ExplorationPlanner> makePlanner(const std::string& name, const PlannerConfig& cfg);

/// Registered planner names, the default ("gvdtg") first.
std::vector<std::string> plannerNames();

}  // namespace gvdtg
