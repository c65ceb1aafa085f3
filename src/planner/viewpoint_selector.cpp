// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/planner/viewpoint_selector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "gvdtg/common/error.hpp"

namespace gvdtg::planner {

void ViewpointParams::validate() const {
  auto bad = [](const std::string& f, double v, const char* range) {
    throw InvalidParamsError("viewpoint." + f + " = " + std::to_string(v) + " must be " + range);
  };
  if (!(alpha >= 0.0) || !std::isfinite(alpha)) bad("alpha", alpha, ">= 0");
  if (!(beta >= 0.0) || !std::isfinite(beta)) bad("beta", beta, ">= 0");
  if (!(tour_weight >= 0.0) || !std::isfinite(tour_weight)) bad("tour_weight", tour_weight, ">= 0");
  if (!(turn_weight >= 0.0) || !std::isfinite(turn_weight)) bad("turn_weight", turn_weight, ">= 0");
  if (!(pocket_gain_m2 >= 0.0) || !std::isfinite(pocket_gain_m2)) bad("pocket_gain_m2", pocket_gain_m2, ">= 0");
  if (!(pocket_range_m > 0.0) || !std::isfinite(pocket_range_m)) bad("pocket_range_m", pocket_range_m, "> 0");
  if (!(pocket_grab_m >= 0.0) || !std::isfinite(pocket_grab_m)) bad("pocket_grab_m", pocket_grab_m, ">= 0");
  if (tour_max_candidates < 2) bad("tour_max_candidates", tour_max_candidates, ">= 2");
  if (!(switch_margin >= 0.0 && switch_margin < 1.0)) bad("switch_margin", switch_margin, "in [0, 1)");
  if (!(same_target_m >= 0.0)) bad("same_target_m", same_target_m, ">= 0");
  if (!(switch_min_s >= 0.0) || !std::isfinite(switch_min_s)) bad("switch_min_s", switch_min_s, ">= 0");
  if (!(v_max_mps > 0.0) || !std::isfinite(v_max_mps)) bad("v_max_mps", v_max_mps, "> 0");
  if (!(omega_max_radps > 0.0) || !std::isfinite(omega_max_radps)) bad("omega_max_radps", omega_max_radps, "> 0");
  if (max_failures < 1) bad("max_failures", max_failures, ">= 1");
  blacklistParams().validate("viewpoint");
}

double headingChange(const Pose2& robot, Point2 toward) {
  const double dx = toward.x - robot.x;
  const double dy = toward.y - robot.y;
  if (std::hypot(dx, dy) < 1e-9) return 0.0;
  return std::abs(wrapAngle(std::atan2(dy, dx) - robot.yaw));
}

namespace {

// 2-opt on the open path with its first vertex fixed: reversing tour[i..j] replaces edges
// (i-1, i) and (j, j+1) by (i-1, j) and (i, j+1); the last vertex has no edge after it.
void twoOpt(const std::vector<double>& d, std::size_t n, std::vector<std::size_t>& tour) {
  const std::size_t m = tour.size();
  for (bool improved = true; improved;) {
    improved = false;
    for (std::size_t i = 1; i + 1 < m; ++i) {
      // Rows of the two stops at the cut before i (tour[i] changes only when a move is made).
      const double* prev = &d[tour[i - 1] * n];
      const double* first = &d[tour[i] * n];
      for (std::size_t j = i + 1; j < m; ++j) {
        const double before = prev[tour[i]] + (j + 1 < m ? d[tour[j] * n + tour[j + 1]] : 0.0);
        const double after = prev[tour[j]] + (j + 1 < m ? first[tour[j + 1]] : 0.0);
        if (after < before - 1e-9) {
          std::reverse(tour.begin() + static_cast<std::ptrdiff_t>(i),
                       tour.begin() + static_cast<std::ptrdiff_t>(j) + 1);
          first = &d[tour[i] * n];
          improved = true;
        }
      }
    }
  }
}

void checkSquare(const std::vector<double>& d, std::size_t n, const char* who) {
  if (d.size() != n * n) throw InvalidParamsError(std::string(who) + "(): matrix is not n x n");
}

}  // namespace

double openTourLength(const std::vector<double>& d, std::size_t n, const std::vector<std::size_t>& tour) {
  double len = 0.0;
  for (std::size_t k = 1; k < tour.size(); ++k) len += d[tour[k - 1] * n + tour[k]];
  return len;
}

std::vector<std::vector<std::size_t>> onwardTourOrders(const std::vector<double>& d, std::size_t n) {
  checkSquare(d, n, "onwardTourOrders");
  std::vector<std::vector<std::size_t>> out(n);
  std::vector<char> used(n);
  for (std::size_t s = 0; s < n; ++s) {
    std::vector<std::size_t>& tour = out[s];
    tour.assign(1, s);
    std::fill(used.begin(), used.end(), 0);
    used[s] = 1;
    while (tour.size() < n) {
      std::size_t next = n;
      const double* row = &d[tour.back() * n];
      for (std::size_t j = 0; j < n; ++j) {
        if (!used[j] && (next == n || row[j] < row[next])) next = j;
      }
      used[next] = 1;
      tour.push_back(next);
    }
    twoOpt(d, n, tour);
  }
  return out;
}

std::vector<double> onwardTourLengths(const std::vector<double>& d, std::size_t n) {
  const std::vector<std::vector<std::size_t>> orders = onwardTourOrders(d, n);
  std::vector<double> out(n, 0.0);
  for (std::size_t s = 0; s < n; ++s) out[s] = openTourLength(d, n, orders[s]);
  return out;
}

double estimatedSeconds(const TargetCost& c, const ViewpointParams& p) {
  const double route_m = c.direct ? c.d_t : c.t;
  return (route_m + p.tour_weight * c.tour_m) / p.v_max_mps + c.theta_t / p.omega_max_radps;
}

DebugCandidate debugCandidate(const TargetCost& c) {
  DebugCandidate d;
  d.target = c.target;
  d.total = c.total;
  d.id = c.node_id;
  if (c.direct) {
    d.terms.push_back({"D_t", c.d_t, "m"});
  } else {
    d.terms.push_back({"T", c.t, "m"});
    d.terms.push_back({"N", static_cast<double>(c.n), ""});
    d.terms.push_back({"D_e", c.d_e, "m"});
  }
  d.terms.push_back({"theta_t", c.theta_t, "rad"});
  if (c.tour_m != 0.0) d.terms.push_back({"tour", c.tour_m, "m"});
  return d;
}

void evaluateCost(TargetCost& c, const ViewpointParams& p) {
  if (p.selection == Selection::Nearest) {
    c.total = c.direct ? c.d_t : c.t;
  } else if (c.direct) {
    c.total = c.d_t + p.alpha * c.theta_t * c.d_t;
  } else {
    c.total = c.t + p.alpha * c.n * c.t + p.beta * c.theta_t * c.d_e;
  }
  if (p.selection == Selection::CostFunction) c.total += p.turn_weight * c.theta_t * p.v_max_mps / p.omega_max_radps;
}

namespace {
ViewpointParams validated(const ViewpointParams& p) {
  p.validate();
  return p;
}
}  // namespace

ViewpointSelector::ViewpointSelector(ViewpointParams params)
    : params_(validated(params)), blacklist_(params_.blacklistParams()) {}

std::optional<std::size_t> ViewpointSelector::choose(const std::vector<TargetCost>& candidates) {
  std::optional<std::size_t> best;
  std::optional<std::size_t> continuing;
  double continuing_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const TargetCost& c = candidates[i];
    if (isBlacklisted(c.target)) continue;
    if (!best || c.total < candidates[*best].total) best = i;
    if (current_) {
      const double d = distance(c.target, *current_);
      if (d < params_.same_target_m && d < continuing_d) {
        continuing = i;
        continuing_d = d;
      }
    }
  }
  if (!best) {
    current_.reset();
    return std::nullopt;
  }
  std::size_t pick = *best;
  if (continuing) {
    // The onward tour is a heuristic over the other candidates: when one of them drops out of
    // the robot's graph component for a cycle or ten (speckle breaking an edge as the robot
    // moves), the current target's tour jumps by tens of metres and back, and without a memory the
    // robot turns back and forth between two targets. The current target keeps the smallest
    // tour it had lately; a switch must beat that.
    TargetCost cur = candidates[*continuing];
    double tour = cur.tour_m;
    for (const double t : current_tours_) tour = std::min(tour, t);
    cur.total -= params_.tour_weight * (cur.tour_m - tour);
    cur.tour_m = tour;
    // The margin is a share of the current target's own cost C, not of its tour term: a long
    // onward tour would otherwise make every switch look small.
    const double own = cur.total - params_.tour_weight * cur.tour_m;
    const bool saves = params_.switch_min_s <= 0.0 || estimatedSeconds(candidates[*best], params_) <=
                                                          estimatedSeconds(cur, params_) - params_.switch_min_s;
    const bool cheaper = candidates[*best].total < cur.total - params_.switch_margin * own && saves;
    if (!params_.switching || !cheaper) pick = *continuing;
  }
  if (!continuing || pick != *continuing) current_tours_.clear();
  current_tours_.push_back(candidates[pick].tour_m);
  if (current_tours_.size() > kTourMemory) current_tours_.pop_front();
  current_ = candidates[pick].target;
  return pick;
}

void ViewpointSelector::blacklist(Point2 p, double t, std::string reason) {
  blacklist_.add(p, t, std::move(reason));
  if (current_ && distance(*current_, p) < params_.blacklist_radius_m) current_.reset();
}

void ViewpointSelector::reportFailure(Point2 goal, double t, const std::string& reason) {
  current_.reset();
  for (auto& f : failures_) {
    if (distance(f.at, goal) < params_.blacklist_radius_m) {
      if (++f.count >= params_.max_failures) {
        blacklist(goal, t, reason + " (" + std::to_string(f.count) + " failures)");
        f.count = 0;  // a retried entry gets max_failures tries again
      }
      return;
    }
  }
  failures_.push_back({goal, 1});
  if (params_.max_failures <= 1) {
    blacklist(goal, t, reason);
    failures_.back().count = 0;
  }
}

void ViewpointSelector::onMapChange(const OccupancyGrid& map, const MapDelta& delta, double t) {
  blacklist_.onMapChange(map, delta, t);
}

}  // namespace gvdtg::planner
