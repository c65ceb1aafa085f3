// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/sim/path_follower.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gvdtg::sim {
namespace {

// Closest point parameter of p on segment [a, b], in [0, 1].
double projectParam(Point2 p, Point2 a, Point2 b) {
  const Point2 ab = b - a;
  const double len2 = ab.x * ab.x + ab.y * ab.y;
  if (len2 <= 0.0) return 0.0;
  return std::clamp(((p.x - a.x) * ab.x + (p.y - a.y) * ab.y) / len2, 0.0, 1.0);
}

Point2 lerp(Point2 a, Point2 b, double t) { return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)}; }

double distToSegment(Point2 p, Point2 a, Point2 b) { return distance(p, lerp(a, b, projectParam(p, a, b))); }

}  // namespace

PathFollower::PathFollower(const RobotParams& robot, const FollowerParams& params) : robot_(robot), params_(params) {
  robot_.validate();
  params_.validate();
}

void PathFollower::setPath(std::vector<Point2> path) {
  path_ = std::move(path);
  segment_ = 0;
  seg_t_ = 0.0;
  reached_ = path_.empty();
  rotating_ = false;
}

void PathFollower::clear() { setPath({}); }

void PathFollower::advanceProjection(Point2 p) {
  if (path_.size() < 2) return;
  // Search forward only, over the segments within lookahead + 1 m of path ahead.
  const double window = params_.lookahead_m + 1.0;
  double best_d = std::numeric_limits<double>::infinity();
  std::size_t best_seg = segment_;
  double best_t = seg_t_;
  double ahead = 0.0;
  for (std::size_t i = segment_; i + 1 < path_.size(); ++i) {
    const double t0 = i == segment_ ? seg_t_ : 0.0;
    double t = projectParam(p, path_[i], path_[i + 1]);
    t = std::max(t, t0);
    const double d = distance(p, lerp(path_[i], path_[i + 1], t));
    if (d < best_d) {
      best_d = d;
      best_seg = i;
      best_t = t;
    }
    ahead += distance(path_[i], path_[i + 1]) * (1.0 - t0);
    if (ahead > window) break;
  }
  segment_ = best_seg;
  seg_t_ = best_t;
}

Point2 PathFollower::chooseCarrot(Point2 p) const {
  if (path_.size() < 2) return path_.back();
  const Point2 q0 = lerp(path_[segment_], path_[segment_ + 1], seg_t_);
  std::vector<Point2> between;  // path vertices passed so far, from q0 towards the candidate
  Point2 best = path_[segment_ + 1];
  double travelled = distance(q0, path_[segment_ + 1]);
  if (travelled >= params_.lookahead_m) {
    return lerp(q0, path_[segment_ + 1], params_.lookahead_m / travelled);
  }
  auto chord_ok = [&](Point2 c) {
    for (const Point2& v : between) {
      if (distToSegment(v, p, c) > params_.corridor_tolerance_m) return false;
    }
    return true;
  };
  for (std::size_t j = segment_ + 1; j + 1 < path_.size(); ++j) {
    between.push_back(path_[j]);
    const double seg = distance(path_[j], path_[j + 1]);
    const bool beyond = travelled + seg >= params_.lookahead_m;
    const Point2 c = beyond ? lerp(path_[j], path_[j + 1], (params_.lookahead_m - travelled) / seg) : path_[j + 1];
    if (!chord_ok(c)) break;
    best = c;
    if (beyond) break;
    travelled += seg;
  }
  return best;
}

double PathFollower::remainingLength(Point2 p) const {
  if (path_.size() < 2) return distance(p, path_.back());
  double len = distance(lerp(path_[segment_], path_[segment_ + 1], seg_t_), path_[segment_ + 1]);
  for (std::size_t i = segment_ + 1; i + 1 < path_.size(); ++i) len += distance(path_[i], path_[i + 1]);
  return len;
}

Twist PathFollower::command(const Pose2& pose) {
  if (reached_ || path_.empty()) return {};
  const Point2 p = pose.position();
  advanceProjection(p);
  const double remaining = remainingLength(p);
  if (distance(p, path_.back()) < params_.goal_tolerance_m &&
      remaining < params_.goal_tolerance_m + params_.lookahead_m) {
    reached_ = true;
    return {};
  }
  carrot_ = chooseCarrot(p);
  if (distance(p, carrot_) < 1e-6) carrot_ = path_.back();
  const double d = distance(p, carrot_);
  const double err = wrapAngle(std::atan2(carrot_.y - p.y, carrot_.x - p.x) - pose.yaw);
  const double ae = std::abs(err);
  if (rotating_ && ae < params_.rotate_exit_rad) rotating_ = false;
  if (!rotating_ && ae > params_.rotate_enter_rad) rotating_ = true;
  Twist cmd;
  if (rotating_) {
    cmd.omega = std::clamp(params_.rotate_gain * err, -robot_.omega_max_radps, robot_.omega_max_radps);
    return cmd;
  }
  double v = robot_.v_max_mps;
  if (params_.slowdown_distance_m > 0.0) {
    v = std::max(params_.v_min_mps, robot_.v_max_mps * std::min(1.0, remaining / params_.slowdown_distance_m));
  }
  // Pure-pursuit arc through the carrot; slow down so its turn rate stays within the limit.
  const double kappa = d > 1e-9 ? 2.0 * std::sin(err) / d : 0.0;
  if (std::abs(kappa) * v > robot_.omega_max_radps) v = robot_.omega_max_radps / std::abs(kappa);
  cmd.v = std::clamp(v, 0.0, robot_.v_max_mps);
  cmd.omega = std::clamp(cmd.v * kappa, -robot_.omega_max_radps, robot_.omega_max_radps);
  return cmd;
}

}  // namespace gvdtg::sim
