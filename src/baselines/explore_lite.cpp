// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/baselines/explore_lite.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>

#include "grid/internal/robot_reach.hpp"
#include "gvdtg/common/error.hpp"
#include "gvdtg/frontier/grid_frontiers.hpp"

namespace gvdtg::baselines {
using frontier::findFrontierGroups;
using frontier::FrontierGroup;
using frontier::growFrontierGroup;
using frontier::isFrontierCell;
namespace {

void check(bool ok, const char* field, double v, const char* expected) {
  if (!ok) {
    throw InvalidParamsError(std::string("ExploreLiteParams: ") + field + " = " + std::to_string(v) + "; must be " +
                             expected);
  }
}

struct Candidate {
  FrontierGroup group;
  double min_distance_m = 0.0;  ///< straight line, robot cell centre -> nearest group cell centre
  double cost = 0.0;
};

// Breadth-first search from the robot over 4-connected free cells; every frontier cell met (a
// searched cell or a free 4-neighbour of one) seeds a new 8-connected group.
std::vector<FrontierGroup> searchFrom(const OccupancyGrid& map, CellIndex robot) {
  std::vector<FrontierGroup> out;
  if (!map.inBounds(robot)) return out;
  // Start at the robot's cell, or the nearest free cell to it (BFS over any cell) like explore_lite.
  std::vector<std::uint8_t> seen(map.size(), 0);
  std::vector<std::size_t> queue{map.index(robot)};
  seen[queue[0]] = 1;
  std::optional<std::size_t> start;
  for (std::size_t q = 0; q < queue.size() && !start; ++q) {
    const CellIndex c = map.cellOf(queue[q]);
    if (map.isFree(c.x, c.y)) {
      start = queue[q];
      break;
    }
    const int nx[4] = {c.x + 1, c.x - 1, c.x, c.x}, ny[4] = {c.y, c.y, c.y + 1, c.y - 1};
    for (int k = 0; k < 4; ++k) {
      if (!map.inBounds(nx[k], ny[k]) || seen[map.index(nx[k], ny[k])]) continue;
      seen[map.index(nx[k], ny[k])] = 1;
      queue.push_back(map.index(nx[k], ny[k]));
    }
  }
  if (!start) return out;
  std::vector<std::uint8_t> visited(map.size(), 0), taken(map.size(), 0);
  queue.assign(1, *start);
  visited[*start] = 1;
  auto consider = [&](CellIndex c) {
    if (!taken[map.index(c)] && isFrontierCell(map, c.x, c.y)) out.push_back(growFrontierGroup(map, c, taken));
  };
  consider(map.cellOf(*start));
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const CellIndex c = map.cellOf(queue[q]);
    const int nx[4] = {c.x + 1, c.x - 1, c.x, c.x}, ny[4] = {c.y, c.y, c.y + 1, c.y - 1};
    for (int k = 0; k < 4; ++k) {
      if (!map.isFree(nx[k], ny[k]) || visited[map.index(nx[k], ny[k])]) continue;
      visited[map.index(nx[k], ny[k])] = 1;
      queue.push_back(map.index(nx[k], ny[k]));
      consider({nx[k], ny[k]});
    }
  }
  return out;
}

}  // namespace

void ExploreLiteParams::validate() const {
  check(std::isfinite(potential_scale) && potential_scale >= 0.0, "potential_scale", potential_scale,
        "finite and >= 0");
  check(std::isfinite(gain_scale) && gain_scale >= 0.0, "gain_scale", gain_scale, "finite and >= 0");
  check(std::isfinite(min_frontier_size_m) && min_frontier_size_m >= 0.0, "min_frontier_size_m", min_frontier_size_m,
        "finite and >= 0");
  check(std::isfinite(progress_timeout_s) && progress_timeout_s > 0.0, "progress_timeout_s", progress_timeout_s,
        "finite and > 0");
  check(blacklist_tolerance_cells >= 1, "blacklist_tolerance_cells", blacklist_tolerance_cells, ">= 1");
  check(std::isfinite(robot_radius_m) && robot_radius_m > 0.0, "robot_radius_m", robot_radius_m, "finite and > 0");
  check(std::isfinite(clearance_margin_m) && clearance_margin_m >= 0.0, "clearance_margin_m", clearance_margin_m,
        "finite and >= 0");
}

ExploreLite::ExploreLite(const ExploreLiteParams& params) : params_(params) {
  params_.validate();
}

void ExploreLite::reset() {
  *this = ExploreLite(params_);
}

void ExploreLite::reportFailure(Point2 goal, const std::string& /*reason*/) {
  blacklist_.push_back(goal);
  // The goal is where the robot stands; explore_lite blacklists the frontier's centroid.
  if (last_goal_ && *last_goal_ == goal) blacklist_.push_back(last_centroid_);
}

bool ExploreLite::blacklisted(Point2 goal, double resolution) const {
  const double tol = params_.blacklist_tolerance_cells * resolution;
  for (const Point2& b : blacklist_)
    if (std::abs(goal.x - b.x) < tol && std::abs(goal.y - b.y) < tol) return true;
  return false;
}

namespace {

// The frontier groups the search reaches from the robot, big enough, cheapest first (ties in
// search order).
std::vector<Candidate> rankedCandidates(const OccupancyGrid& map, Point2 robot, const ExploreLiteParams& p) {
  const double res = map.resolution();
  const CellIndex robot_cell = map.worldToCell(robot);
  const Point2 reference = map.inBounds(robot_cell) ? map.cellToWorld(robot_cell) : robot;
  std::vector<Candidate> cands;
  for (auto& g : searchFrom(map, robot_cell)) {
    if (g.size_m + 1e-9 < p.min_frontier_size_m) continue;
    Candidate c;
    c.min_distance_m = std::numeric_limits<double>::infinity();
    for (const auto& cell : g.cells)
      c.min_distance_m = std::min(c.min_distance_m, distance(reference, map.cellToWorld(cell)));
    const double n_cells = static_cast<double>(g.cells.size());
    c.cost = p.explore_lite_units ? p.potential_scale * c.min_distance_m * res - p.gain_scale * n_cells * res
                                  : p.potential_scale * c.min_distance_m - p.gain_scale * g.size_m;
    c.group = std::move(g);
    cands.push_back(std::move(c));
  }
  std::stable_sort(cands.begin(), cands.end(), [](const Candidate& a, const Candidate& b) { return a.cost < b.cost; });
  return cands;
}

// Goal: the centroid when the robot disk can get to it, else the frontier's reachable cell
// nearest the centroid (reachable = approachable, see RobotReach).
std::optional<internal::Approach> approachOf(const internal::RobotReach& reach, const OccupancyGrid& map,
                                             const FrontierGroup& g) {
  std::optional<internal::Approach> a = reach.approach(map.worldToCell(g.centroid));
  if (a) return a;
  std::vector<std::pair<double, std::size_t>> order;
  for (std::size_t i = 0; i < g.cells.size(); ++i)
    order.push_back({distance(map.cellToWorld(g.cells[i]), g.centroid), i});
  std::stable_sort(order.begin(), order.end(), [](const auto& l, const auto& r) { return l.first < r.first; });
  for (const auto& [d, i] : order)
    if ((a = reach.approach(g.cells[i]))) break;
  return a;
}

}  // namespace

Plan ExploreLite::plan(const PlanRequest& request) {
  const OccupancyGrid& map = request.map;
  const double res = map.resolution();
  Plan plan;
  const std::vector<Candidate> cands = rankedCandidates(map, request.robot.position(), params_);
  for (const auto& c : cands)
    for (const auto& cell : c.group.cells) plan.debug.frontiers.push_back(map.cellToWorld(cell));
  if (cands.empty()) {
    plan.status = PlanStatus::Done;
    plan.reason = "no frontier left";
    plan.debug.blacklisted = blacklist_;
    return plan;
  }
  const internal::RobotReach reach(map, request.robot.position(), params_.robot_radius_m + params_.clearance_margin_m);
  for (const auto& c : cands) {
    if (blacklisted(c.group.centroid, res)) continue;
    const std::optional<internal::Approach> a = approachOf(reach, map, c.group);
    if (!a) {
      plan.unreachable_frontiers.push_back(c.group.centroid);
      continue;
    }
    const CellIndex goal_cell = a->stand;
    // explore_lite's progress rule: a new goal, or a shrinking distance, is progress.
    const Point2 target = c.group.centroid;
    const bool same_goal = prev_goal_ && *prev_goal_ == target;
    prev_goal_ = target;
    if (!same_goal || prev_distance_m_ > c.min_distance_m) {
      last_progress_s_ = request.time_s;
      prev_distance_m_ = c.min_distance_m;
    }
    if (request.time_s - last_progress_s_ > params_.progress_timeout_s) {
      blacklist_.push_back(target);
      prev_goal_.reset();
      continue;
    }
    plan.status = PlanStatus::Goal;
    plan.goal = map.cellToWorld(goal_cell);
    plan.path = reach.worldPath(goal_cell);
    plan.reason = "frontier of " + std::to_string(c.group.size_m) + " m at " + std::to_string(c.min_distance_m) +
                  " m, cost " + std::to_string(c.cost);
    // explore_lite's own terms: cost = potential_scale · distance − gain_scale · size.
    DebugCandidate tc;
    tc.target = plan.goal;
    tc.terms = {{"distance", c.min_distance_m, "m"}, {"size", c.group.size_m, "m"}};
    tc.total = c.cost;
    plan.debug.chosen = tc;
    last_goal_ = plan.goal;
    last_centroid_ = target;
    plan.debug.blacklisted = blacklist_;
    return plan;
  }
  plan.status = PlanStatus::Stuck;
  plan.reason = std::to_string(cands.size()) + " frontier(s), none reachable or all blacklisted";
  if (plan.unreachable_frontiers.empty())
    for (const auto& c : cands) plan.unreachable_frontiers.push_back(c.group.centroid);
  plan.debug.blacklisted = blacklist_;
  return plan;
}

}  // namespace gvdtg::baselines
