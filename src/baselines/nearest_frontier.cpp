// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/baselines/nearest_frontier.hpp"

#include <cmath>
#include <string>

#include "gvdtg/common/error.hpp"
#include "planner/internal/grid_frontier_planner.hpp"

namespace gvdtg::baselines {
namespace {

void checkNonNegative(const char* field, double v, bool strictly_positive = false) {
  if (!std::isfinite(v) || v < 0.0 || (strictly_positive && v == 0.0)) {
    throw InvalidParamsError(std::string("NearestFrontierParams: ") + field + " = " + std::to_string(v) +
                             (strictly_positive ? "; must be finite and > 0" : "; must be finite and >= 0"));
  }
}

}  // namespace

void NearestFrontierParams::validate() const {
  checkNonNegative("robot_radius_m", robot_radius_m, true);
  checkNonNegative("clearance_margin_m", clearance_margin_m);
  checkNonNegative("min_frontier_size_m", min_frontier_size_m);
  checkNonNegative("blacklist_radius_m", blacklist_radius_m);
  checkNonNegative("min_target_distance_m", min_target_distance_m);
}

NearestFrontier::NearestFrontier(const NearestFrontierParams& params) : params_(params) {
  params_.validate();
  frontier::NearestTargetParams t;
  t.inflation_m = params_.robot_radius_m + params_.clearance_margin_m;
  t.min_frontier_size_m = params_.min_frontier_size_m;
  t.blacklist_radius_m = params_.blacklist_radius_m;
  t.min_target_distance_m = params_.min_target_distance_m;
  // The baseline's blacklist is permanent, as in the usual nearest-frontier explorers.
  planner::BlacklistParams permanent;
  permanent.max_retries = 0;
  search_ = std::make_unique<planner::internal::GridFrontierPlanner>(t, permanent);
}

NearestFrontier::~NearestFrontier() = default;
NearestFrontier::NearestFrontier(NearestFrontier&&) noexcept = default;
NearestFrontier& NearestFrontier::operator=(NearestFrontier&&) noexcept = default;

void NearestFrontier::reportFailure(Point2 goal, const std::string& reason) {
  search_->reportFailure(goal, 0.0, reason);
}

void NearestFrontier::reset() {
  *this = NearestFrontier(params_);
}

std::vector<Point2> NearestFrontier::blacklist() const {
  return search_->blacklist();
}

Plan NearestFrontier::plan(const PlanRequest& request) {
  return search_->plan(request.map, request.robot.position());
}

}  // namespace gvdtg::baselines
