// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/planner/factory.hpp"

#include "gvdtg/baselines/explore_lite.hpp"
#include "gvdtg/baselines/nearest_frontier.hpp"
#include "gvdtg/common/error.hpp"
#include "gvdtg/io/params_file.hpp"
#include "gvdtg/planner/gvdtg_planner.hpp"

namespace gvdtg {

std::vector<std::string> plannerNames() { return {"gvdtg", "nearest-frontier", "explore-lite"}; }

std::unique_ptr<ExplorationPlanner> makePlanner(const std::string& name, const PlannerConfig& cfg) {
  io::ParamsFile params = cfg.params_file.empty() ? io::ParamsFile{} : io::loadParams(cfg.params_file);
  if (name == "gvdtg") {
    params.gvdtg.explorer.robot_radius_m = cfg.robot_radius_m;
    return std::make_unique<planner::GvdtgPlanner>(params.gvdtg, cfg.seed);
  }
  if (name == "nearest-frontier") {
    params.nearest_frontier.robot_radius_m = cfg.robot_radius_m;
    return std::make_unique<baselines::NearestFrontier>(params.nearest_frontier);
  }
  if (name == "explore-lite") {
    params.explore_lite.robot_radius_m = cfg.robot_radius_m;
    return std::make_unique<baselines::ExploreLite>(params.explore_lite);
  }
  std::string known;
  for (const auto& n : plannerNames()) known += (known.empty() ? "" : ", ") + n;
  throw InvalidParamsError("unknown planner '" + name + "' (known: " + known + ")");
}

}  // namespace gvdtg
