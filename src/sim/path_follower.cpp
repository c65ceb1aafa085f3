// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/sim/path_follower.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "gvdtg/common/error.hpp"
#include "gvdtg/grid/footprint.hpp"
#include "gvdtg/sim/world.hpp"

namespace gvdtg::sim {
namespace {

// Closest point parameter of p on segment [a, b], in [0, 1].
double projectParam(Point2 p, Point2 a, Point2 b) {
  const Point2 ab = b - a;
  const double len2 = ab.x * ab.x + ab.y * ab.y;
  if (len2 <= 0.0) return 0.0;
  return std::clamp(((p.x - a.x) * ab.x + (p.y - a.y) * ab.y) / len2, 0.0, 1.0);
}

Point2 lerp(Point2 a, Point2 b, double t) {
  return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
}

// The margins are tried in steps of this [m]: fine enough that a path planned a few centimetres
// inside clearance_m costs the robot at most this much of it.
constexpr double kMarginStepM = 0.01;
// Each shorter carrot candidate is this share of the previous lookahead, down to kShortestCarrotM.
constexpr double kCarrotShrink = 0.6;
constexpr double kShortestCarrotM = 0.05;
// A path ending this close to the previous one's end leads to the same goal (its turn is kept).
constexpr double kSameGoalM = 0.05;
// A turn arc keeps the carrot this share of the way out to the circle through it; arcs tighter
// than kShortestTurnArcM are turned on the spot.
constexpr double kTurnArcShare = 0.9;
constexpr double kShortestTurnArcM = 0.1;

}  // namespace

PathFollower::PathFollower(const RobotParams& robot, const FollowerParams& params) : robot_(robot), params_(params) {
  robot_.validate();
  params_.validate();
  if (params_.regulated_min_speed_mps > robot_.v_max_mps || params_.approach_min_speed_mps > robot_.v_max_mps) {
    throw InvalidParamsError("PathFollower: the speed floors must not exceed robot.v_max_mps");
  }
}

void PathFollower::setPath(std::vector<Point2> path) {
  // The last command and the turn-in-place state are kept: a replan neither stops the robot nor
  // shrinks its lookahead, and the next command() re-evaluates the turn with the same hysteresis.
  // A new goal may lie on the other side: its turn direction is chosen afresh.
  if (path.empty() || path_.empty() || distance(path.back(), path_.back()) > kSameGoalM) turn_sign_ = 0;
  path_ = std::move(path);
  segment_ = 0;
  seg_t_ = 0.0;
  reached_ = path_.empty();
}

void PathFollower::clear() {
  setPath({});
  rotating_ = false;
  last_ = {};
}

double PathFollower::lookahead() const {
  return std::clamp(std::abs(last_.v) * params_.lookahead_time_s, params_.min_lookahead_m, params_.max_lookahead_m);
}

void PathFollower::advanceProjection(Point2 p) {
  if (path_.size() < 2) return;
  // Search forward only, over the segments within the longest lookahead + 1 m of path ahead.
  const double window = params_.max_lookahead_m + 1.0;
  double best_d = std::numeric_limits<double>::infinity();
  std::size_t best_seg = segment_;
  double best_t = seg_t_;
  double ahead = 0.0;
  for (std::size_t i = segment_; i + 1 < path_.size(); ++i) {
    const double t0 = i == segment_ ? seg_t_ : 0.0;
    const double t = std::max(projectParam(p, path_[i], path_[i + 1]), t0);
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

double PathFollower::remainingLength() const {
  if (path_.size() < 2) return 0.0;
  double len = distance(lerp(path_[segment_], path_[segment_ + 1], seg_t_), path_[segment_ + 1]);
  for (std::size_t i = segment_ + 1; i + 1 < path_.size(); ++i) len += distance(path_[i], path_[i + 1]);
  return len;
}

Point2 PathFollower::carrotAt(Point2 p, double look) const {
  if (path_.size() < 2) return path_.back();
  // Walk the path from the projection; the carrot is where it first leaves the circle of radius
  // `look` around the robot. The walk is bounded so that a path looping back near the robot does
  // not put the carrot far along it.
  Point2 a = lerp(path_[segment_], path_[segment_ + 1], seg_t_);
  if (distance(a, p) >= look) return a;
  double walked = 0.0;
  for (std::size_t i = segment_ + 1; i < path_.size(); ++i) {
    const Point2 b = path_[i];
    const double len = distance(a, b);
    if (distance(b, p) >= look && len > 0.0) {
      // |a + t (b − a) − p| = look with |a − p| < look: the larger root, in (0, 1].
      const Point2 ab = b - a, ap = a - p;
      const double qa = ab.x * ab.x + ab.y * ab.y;
      const double qb = 2.0 * (ab.x * ap.x + ab.y * ap.y);
      const double qc = ap.x * ap.x + ap.y * ap.y - look * look;
      const double t = (-qb + std::sqrt(std::max(0.0, qb * qb - 4.0 * qa * qc))) / (2.0 * qa);
      return lerp(a, b, std::clamp(t, 0.0, 1.0));
    }
    walked += len;
    if (walked > 3.0 * look) return b;
    a = b;
  }
  return path_.back();
}

double PathFollower::marginAt(Point2 p) const {
  const auto occupied = [&](int x, int y) { return map_->inBounds(x, y) && (*map_)(x, y) == CellState::Occupied; };
  const int steps = static_cast<int>(std::ceil(params_.clearance_m / kMarginStepM - 1e-9));
  for (int k = 0; k <= steps; ++k) {
    const double m = std::max(0.0, params_.clearance_m - k * kMarginStepM);
    if (!diskOverlaps(*map_, p, robot_.radius_m + m, occupied)) return m;
  }
  return -1.0;
}

double PathFollower::stepMargin(Point2 p, Point2 carrot) const {
  const double own = std::min(params_.clearance_m, marginAt(p));
  double m = own;
  if (path_.size() < 2) return m;
  // The path from the projection on to the carrot's distance (plus one step), sampled every quarter
  // cell: where the planner's path itself comes closer, the robot may too (but keeps the bare disk
  // off Occupied cells). A path whose bare disk runs into an Occupied cell there is blocked, not
  // close: it lowers nothing.
  const auto occupied = [&](int x, int y) { return map_->inBounds(x, y) && (*map_)(x, y) == CellState::Occupied; };
  const double reach = distance(p, carrot) + 0.25;
  const double step = 0.25 * map_->resolution();
  double along = 0.0;
  Point2 a = lerp(path_[segment_], path_[segment_ + 1], seg_t_);
  for (std::size_t i = segment_ + 1; i < path_.size() && along < reach; ++i) {
    const double len = distance(a, path_[i]);
    const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
    for (int j = 0; j <= n; ++j) {
      const Point2 q = lerp(a, path_[i], static_cast<double>(j) / n);
      if (!diskOverlaps(*map_, q, robot_.radius_m + m, occupied)) continue;
      const double mq = marginAt(q);
      if (mq < 0.0) return own;
      m = std::min(m, mq);
    }
    along += len;
    a = path_[i];
  }
  return m;
}

double PathFollower::clearance(Point2 p) const {
  const double top = params_.slow_clearance_m;
  const auto occupied = [&](int x, int y) { return map_->inBounds(x, y) && (*map_)(x, y) == CellState::Occupied; };
  if (!diskOverlaps(*map_, p, robot_.radius_m + top, occupied)) return top;
  double lo = 0.0, hi = top;  // the grown disk overlaps at hi
  if (diskOverlaps(*map_, p, robot_.radius_m, occupied)) return 0.0;
  for (int k = 0; k < 6; ++k) {
    const double mid = 0.5 * (lo + hi);
    (diskOverlaps(*map_, p, robot_.radius_m + mid, occupied) ? hi : lo) = mid;
  }
  return lo;
}

void PathFollower::updateMargin(Point2 p, double look) {
  margin_ = map_ != nullptr ? stepMargin(p, carrotAt(p, look)) : params_.clearance_m;
  touched_ = margin_ < 0.0 ? touchedCells(p) : std::vector<CellIndex>{};
}

std::vector<CellIndex> PathFollower::touchedCells(Point2 p) const {
  // Every Occupied cell of the disk's bounding square, then those the disk overlaps.
  std::vector<CellIndex> near;
  diskOverlaps(*map_, p, robot_.radius_m, [&](int x, int y) {
    if (map_->inBounds(x, y) && (*map_)(x, y) == CellState::Occupied) near.push_back({x, y});
    return false;
  });
  std::vector<CellIndex> out;
  for (const CellIndex c : near) {
    if (diskOverlaps(*map_, p, robot_.radius_m, [&](int x, int y) { return x == c.x && y == c.y; })) out.push_back(c);
  }
  return out;
}

bool PathFollower::touchesUnknown(Point2 p) const {
  const auto unknown = [&](int x, int y) { return !map_->inBounds(x, y) || map_->isUnknown(x, y); };
  return diskOverlaps(*map_, p, robot_.radius_m, unknown);
}

bool PathFollower::poseClear(Point2 p, double margin) const {
  const auto occupied = [&](int x, int y) { return map_->inBounds(x, y) && (*map_)(x, y) == CellState::Occupied; };
  if (margin >= 0.0) {
    if (diskOverlaps(*map_, p, robot_.radius_m + margin, occupied)) return false;
  } else {
    // The bare disk already overlaps Occupied cells (a noisy hit beside the robot): it may move off
    // them, but not onto any other.
    const auto other = [&](int x, int y) {
      return occupied(x, y) && std::find(touched_.begin(), touched_.end(), CellIndex{x, y}) == touched_.end();
    };
    if (diskOverlaps(*map_, p, robot_.radius_m, other)) return false;
  }
  return !unknown_blocks_ || !touchesUnknown(p);
}

bool PathFollower::arcClear(const Pose2& pose, const Twist& c, double length, double margin, double dt_s) const {
  if (map_ == nullptr || !(c.v > 0.0)) return true;
  const double kappa = c.omega / c.v;
  // The step's own midpoint and end exactly (the poses the robot will take), then the arc on to
  // the carrot every quarter cell.
  for (const double s : {0.5 * c.v * dt_s, c.v * dt_s}) {
    if (!poseClear(integrateUnicycle(pose, 1.0, kappa, s).position(), margin)) return false;
  }
  const double step = 0.25 * map_->resolution();
  const int n = std::max(1, static_cast<int>(std::ceil(length / step)));
  for (int i = 1; i <= n; ++i) {
    if (!poseClear(integrateUnicycle(pose, 1.0, kappa, length * i / n).position(), margin)) return false;
  }
  return true;
}

Twist PathFollower::pursue(const Pose2& pose, Point2 carrot, double err, double remaining) {
  const double d = distance(pose.position(), carrot);
  const double kappa = d > 1e-9 ? 2.0 * std::sin(err) / d : 0.0;
  const double v_max = robot_.v_max_mps;
  const double w_max = robot_.omega_max_radps;
  double v = v_max;
  // Curvature and clearance regulation (floored so that the robot keeps moving), then the approach
  // to the path's end, then the turn-rate limit, which keeps the robot on the arc it checked.
  if (params_.min_turn_radius_m > 0.0 && std::abs(kappa) * params_.min_turn_radius_m > 1.0) {
    v *= 1.0 / (std::abs(kappa) * params_.min_turn_radius_m);
  }
  if (map_ != nullptr && params_.slow_clearance_m > 0.0) {
    v *= clearance(pose.position()) / params_.slow_clearance_m;
  }
  v = std::max(v, params_.regulated_min_speed_mps);
  if (params_.approach_distance_m > 0.0 && remaining < params_.approach_distance_m) {
    v = std::min(v, std::max(params_.approach_min_speed_mps, v * remaining / params_.approach_distance_m));
  }
  if (std::abs(kappa) * v > w_max) v = w_max / std::abs(kappa);
  Twist c;
  c.v = std::clamp(v, 0.0, v_max);
  c.omega = std::clamp(c.v * kappa, -w_max, w_max);
  return c;
}

Twist PathFollower::finish(Twist c, double dt_s) {
  if (params_.max_accel_mps2 > 0.0) {
    const double dv = params_.max_accel_mps2 * dt_s;
    c.v = std::clamp(c.v, std::max(-robot_.v_max_mps, last_.v - dv), std::min(robot_.v_max_mps, last_.v + dv));
  }
  if (params_.max_angular_accel_radps2 > 0.0) {
    const double dw = params_.max_angular_accel_radps2 * dt_s;
    const double w_max = robot_.omega_max_radps;
    c.omega = std::clamp(c.omega, std::max(-w_max, last_.omega - dw), std::min(w_max, last_.omega + dw));
  }
  last_ = c;
  return c;
}

Twist PathFollower::command(const Pose2& pose, double dt_s) {
  if (!(dt_s > 0.0)) throw InvalidParamsError("PathFollower::command(): dt_s must be > 0");
  if (reached_ || path_.empty()) return finish({}, dt_s);
  // Driving backwards is driving forwards with the heading turned by π: the same ω, the opposite v,
  // and every arc the same in the world.
  const auto facing = [&] { return backward_ ? Pose2{pose.x, pose.y, wrapAngle(pose.yaw + M_PI)} : pose; };
  std::optional<Twist> c = drive(facing(), dt_s, params_.reverse);
  if (!c) {
    // The path lies behind: the robot's other end faces it (within π/2), and it drives that way
    // instead of turning round. After the flip the error is below π/2, so it never flips back at once.
    backward_ = !backward_;
    rotating_ = false;
    turn_sign_ = 0;
    c = drive(facing(), dt_s, false);
  }
  if (backward_) c->v = -c->v;
  return finish(*c, dt_s);
}

std::optional<Twist> PathFollower::drive(const Pose2& pose, double dt_s, bool may_flip) {
  const Point2 p = pose.position();
  advanceProjection(p);
  const double remaining = path_.size() < 2 ? distance(p, path_.back()) : remainingLength();
  if (distance(p, path_.back()) < params_.goal_tolerance_m &&
      remaining < params_.goal_tolerance_m + params_.max_lookahead_m) {
    reached_ = true;
    return Twist{};
  }
  const double look = lookahead();
  updateMargin(p, look);
  // A robot that overlaps Unknown cells itself (at the start, before its own footprint was seen)
  // could not move at all under the Unknown rule; it keeps only the Occupied one until it is out.
  unknown_blocks_ = map_ != nullptr && !touchesUnknown(p);
  const double enter = rotating_ ? params_.rotate_exit_rad : params_.rotate_enter_rad;
  // Carrots from the lookahead inwards: the first one the robot can drive an arc to (heading error
  // below the turn-in-place bound, arc clear) wins, so the robot keeps driving round a corner
  // instead of stopping to face a carrot beyond it.
  std::optional<double> far_err;  // towards the farthest carrot
  Point2 far_carrot{};
  double near_err = 0.0;  // towards the nearest one
  Point2 near_carrot{};
  bool blocked = false;  // some carrot was within the bound, but its arc was not clear
  Point2 previous{std::numeric_limits<double>::quiet_NaN(), 0.0};
  for (double l = look; l >= std::min(look, kShortestCarrotM) - 1e-12; l *= kCarrotShrink) {
    const Point2 c = carrotAt(p, l);
    if (distance(c, previous) < 1e-9) continue;
    previous = c;
    const double err = distance(p, c) > 1e-9 ? wrapAngle(std::atan2(c.y - p.y, c.x - p.x) - pose.yaw) : 0.0;
    if (!far_err) {
      far_err = err;
      far_carrot = c;
    }
    near_err = err;
    near_carrot = c;
    if (std::abs(err) > enter) continue;
    const Twist cmd = pursue(pose, c, err, remaining);
    const double ae = std::abs(err);
    const double arc = ae > 1e-6 ? std::min(3.0, ae / std::sin(ae)) * distance(p, c) : distance(p, c);
    if (!arcClear(pose, cmd, arc, margin_, dt_s)) {
      blocked = true;
      continue;
    }
    rotating_ = false;
    carrot_ = c;
    return cmd;
  }
  // No drivable arc: turn towards the farthest carrot when the heading error was the reason,
  // towards the nearest one when an arc was blocked (off the path beside an obstacle, the straight
  // line to the nearest path point is the one most likely clear).
  if (may_flip && !blocked && far_err && std::abs(*far_err) > 0.5 * M_PI) return std::nullopt;
  carrot_ = blocked ? near_carrot : far_carrot;
  double turn_err = blocked ? near_err : far_err.value_or(0.0);
  // A turn keeps the direction it began with until some carrot is drivable (or the goal moves):
  // the two rules above can disagree, and at a hairpin whose corner-cutting arc is blocked,
  // turning towards the nearest carrot brings the farthest one within the bound, whose blocked arc
  // hands the turn back to the other rule; switching with them rocks the robot on the spot.
  const int sign = turn_err > 0.0 ? 1 : (turn_err < 0.0 ? -1 : 0);
  if (!rotating_ || turn_sign_ == 0) {
    turn_sign_ = sign;
  } else if (sign != turn_sign_) {
    turn_err = turn_sign_ * M_PI;
  }
  rotating_ = true;
  const double w_max = robot_.omega_max_radps;
  if (!blocked) {
    // A large heading error (a new goal beside or behind the robot): the turn takes |e| / ω_max
    // either way, so it is driven on the widest clear arc (at ω_max) that still leaves the carrot
    // outside the turning circle, r <= d / (2 |sin e|), and is made on the spot only when none is.
    const double d = distance(p, carrot_);
    const double s = std::abs(std::sin(turn_err));
    double r = params_.turn_arc_radius_m;
    if (s > 1e-9) r = std::min(r, kTurnArcShare * d / (2.0 * s));
    for (; r >= kShortestTurnArcM; r *= kCarrotShrink) {
      const Twist arc{r * w_max, turn_err > 0.0 ? w_max : -w_max};
      if (arcClear(pose, arc, r * std::abs(turn_err), margin_, dt_s)) return arc;
    }
  }
  return Twist{0.0, std::clamp(params_.rotate_gain * turn_err, -w_max, w_max)};
}

}  // namespace gvdtg::sim
