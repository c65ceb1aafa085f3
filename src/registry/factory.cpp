// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/registry/factory.hpp"

#include "gvdtg/baselines/explore_lite.hpp"
#include "gvdtg/baselines/nearest_frontier.hpp"
#include "gvdtg/common/error.hpp"
#include "gvdtg/io/params_file.hpp"
#include "gvdtg/planner/bounded_planner.hpp"
#include "gvdtg/planner/gvdtg_planner.hpp"

namespace gvdtg {

namespace {

// Named variants of the GVD-TG planner: the comparison method "uniform-gvd" (in the spirit of the
// paper's "GVD" baseline) and one ablation per switch. Each is a params preset, so a params file
// still applies on top of what the preset does not fix.
struct Variant {
  const char* name;
  void (*apply)(planner::GvdtgParams&);
};
const Variant kVariants[] = {
    {"uniform-gvd",
     [](planner::GvdtgParams& p) {
       p.explorer.denoise = false;
       p.gvd.hierarchy = false;
       p.gvd.step_high_cells = 8;  // one uniform step everywhere (0.4 m; finer makes thousands of nodes)
       p.gvd.coverage = false;
       p.mean_shift.constrained = false;
       p.frontier.test = frontier::FrontierTest::Naive;
       p.viewpoint.selection = planner::Selection::Nearest;
       p.viewpoint.tour = false;
       p.viewpoint.pocket_gain_m2 = 0.0;
     }},
    // The paper's selection alone: none of the extensions (tour ordering, deferred pockets,
    // uncovered grid frontiers, frontier tests on the raw map, the bandwidth cap, the turn cost
    // and the switching floor in seconds).
    {"gvdtg-paper",
     [](planner::GvdtgParams& p) {
       p.viewpoint.tour = false;
       p.viewpoint.turn_weight = 0.0;
       p.viewpoint.switch_min_s = 0.0;
       p.mean_shift.bandwidth_max_m = 0.0;
       p.viewpoint.pocket_gain_m2 = 0.0;
       p.explorer.uncovered_frontiers = false;
       p.explorer.frontiers_on_raw = false;
     }},
    {"gvdtg-no-tour", [](planner::GvdtgParams& p) { p.viewpoint.tour = false; }},
    {"gvdtg-distance-cost", [](planner::GvdtgParams& p) { p.viewpoint.turn_weight = 0.0; }},
    {"gvdtg-share-switching", [](planner::GvdtgParams& p) { p.viewpoint.switch_min_s = 0.0; }},
    {"gvdtg-no-pockets", [](planner::GvdtgParams& p) { p.viewpoint.pocket_gain_m2 = 0.0; }},
    {"gvdtg-uncapped-bandwidth", [](planner::GvdtgParams& p) { p.mean_shift.bandwidth_max_m = 0.0; }},
    {"gvdtg-no-denoise", [](planner::GvdtgParams& p) { p.explorer.denoise = false; }},
    {"gvdtg-denoised-frontiers", [](planner::GvdtgParams& p) { p.explorer.frontiers_on_raw = false; }},
    {"gvdtg-no-hierarchy",
     [](planner::GvdtgParams& p) {
       p.gvd.hierarchy = false;
       p.gvd.step_high_cells = p.gvd.step_low_cells;
     }},
    {"gvdtg-no-coverage", [](planner::GvdtgParams& p) { p.gvd.coverage = false; }},
    {"gvdtg-no-constraint", [](planner::GvdtgParams& p) { p.mean_shift.constrained = false; }},
    {"gvdtg-naive-frontier", [](planner::GvdtgParams& p) { p.frontier.test = frontier::FrontierTest::Naive; }},
    {"gvdtg-nearest-target", [](planner::GvdtgParams& p) { p.viewpoint.selection = planner::Selection::Nearest; }},
    {"gvdtg-no-switching", [](planner::GvdtgParams& p) { p.viewpoint.switching = false; }},
};

}  // namespace

std::vector<std::string> plannerNames() {
  std::vector<std::string> names{"gvdtg", "nearest-frontier", "explore-lite"};
  for (const Variant& v : kVariants) names.emplace_back(v.name);
  return names;
}

namespace {

std::unique_ptr<ExplorationPlanner> makeUnbounded(const std::string& name, io::ParamsFile& params,
                                                  const PlannerConfig& cfg) {
  params.gvdtg.explorer.v_max_mps = cfg.v_max_mps;
  params.gvdtg.explorer.omega_max_radps = cfg.omega_max_radps;
  if (name == "gvdtg") {
    params.gvdtg.explorer.robot_radius_m = cfg.robot_radius_m;
    return std::make_unique<planner::GvdtgPlanner>(params.gvdtg, cfg.seed);
  }
  for (const Variant& v : kVariants) {
    if (name == v.name) {
      params.gvdtg.explorer.robot_radius_m = cfg.robot_radius_m;
      v.apply(params.gvdtg);
      return std::make_unique<planner::GvdtgPlanner>(params.gvdtg, cfg.seed, name);
    }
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

}  // namespace

std::unique_ptr<ExplorationPlanner> makePlanner(const std::string& name, const PlannerConfig& cfg) {
  io::ParamsFile params = cfg.params_file.empty() ? io::ParamsFile{} : io::loadParams(cfg.params_file);
  std::unique_ptr<ExplorationPlanner> inner = makeUnbounded(name, params, cfg);
  if (params.boundary.polygon.empty()) return inner;
  return std::make_unique<planner::BoundedPlanner>(std::move(inner), params.boundary.polygon);
}

}  // namespace gvdtg
