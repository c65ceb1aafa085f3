// SPDX-License-Identifier: BSD-3-Clause
// TEST-ONLY stand-in for gvdtg::makePlanner(), linked into gvdtg_explore only while the library
// does not define the factory yet (ros/CMakeLists.txt checks src/ and warns). It knows one
// planner, the nearest-frontier baseline; it is not the GVD-TG planner.
#include "gvdtg/baselines/nearest_frontier.hpp"
#include "gvdtg/common/error.hpp"
#include "gvdtg/planner/factory.hpp"

namespace gvdtg {

std::vector<std::string> plannerNames() { return {"nearest-frontier"}; }

std::unique_ptr<ExplorationPlanner> makePlanner(const std::string& name, const PlannerConfig& cfg) {
  if (name != "nearest-frontier") {
    throw InvalidParamsError("makePlanner(): unknown planner '" + name +
                             "'; known: nearest-frontier (test-only fallback factory)");
  }
  if (!cfg.params_file.empty())
    throw InvalidParamsError("makePlanner(): the test-only fallback factory reads no params file ('" +
                             cfg.params_file + "')");
  baselines::NearestFrontierParams p;
  p.robot_radius_m = cfg.robot_radius_m;
  return std::make_unique<baselines::NearestFrontier>(p);
}

}  // namespace gvdtg
