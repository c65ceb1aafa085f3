// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/sim/path_follower.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "gvdtg/common/error.hpp"
#include "gvdtg/grid/grid_algorithms.hpp"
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

// Heading error below which the robot counts as facing a target [rad].
constexpr double kRecoverAlignRad = 0.05;

Point2 lerp(Point2 a, Point2 b, double t) {
  return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
}

double distToSegment(Point2 p, Point2 a, Point2 b) {
  return distance(p, lerp(a, b, projectParam(p, a, b)));
}

}  // namespace

PathFollower::PathFollower(const RobotParams& robot, const FollowerParams& params) : robot_(robot), params_(params) {
  robot_.validate();
  params_.validate();
}

void PathFollower::setPath(std::vector<Point2> path) {
  // The turn-in-place state is kept: the next command() re-evaluates it against the new path with
  // the same hysteresis, so a replan towards the same side neither stops nor restarts a turn.
  path_ = std::move(path);
  segment_ = 0;
  seg_t_ = 0.0;
  reached_ = path_.empty();
  recovering_ = false;
}

void PathFollower::setMap(const OccupancyGrid* map) {
  map_ = map;
  occupied_offsets_.clear();
  unknown_offsets_.clear();
  if (map_ == nullptr) return;
  const double res = map_->resolution();
  occupied_offsets_ = footprintOffsets((robot_.radius_m + params_.map_clearance_m) / res);
  unknown_offsets_ = diskOffsets(robot_.radius_m / res);
}

bool PathFollower::footprintClear(Point2 p) const {
  const CellIndex c = map_->worldToCell(p);
  for (const CellIndex& o : occupied_offsets_) {
    if (map_->get(c.x + o.x, c.y + o.y) == CellState::Occupied) return false;
  }
  for (const CellIndex& o : unknown_offsets_) {
    if (map_->isUnknown(c.x + o.x, c.y + o.y)) return false;
  }
  return true;
}

bool PathFollower::touchesMap(Point2 p) const {
  return diskOverlaps(*map_, p, robot_.radius_m, [&](int x, int y) { return map_->get(x, y) != CellState::Free; });
}

bool PathFollower::stepBlockedByMap(const Pose2& pose, const Twist& c, double dt_s) const {
  // With the explored map (map mode on), a step must keep the bare robot disk off explored
  // non-Free cells, unless the robot already touches one: a path leg planned at exactly the radius
  // from a box corner plus the tube's 2.5 cm let the robot clip the corner (S4 seed 2).
  if (map_ == nullptr || !(params_.map_lookahead_m > 0.0) || touchesMap(pose.position())) return false;
  return touchesMap(integrateUnicycle(pose, c.v, c.omega, 0.5 * dt_s).position()) ||
         touchesMap(integrateUnicycle(pose, c.v, c.omega, dt_s).position());
}

bool PathFollower::chordClear(Point2 a, Point2 b) const {
  const double len = distance(a, b);
  const double step = 0.5 * map_->resolution();
  const int n = static_cast<int>(std::ceil(len / step));
  for (int i = 1; i <= n; ++i) {
    if (!footprintClear(lerp(a, b, static_cast<double>(i) / n))) return false;
  }
  return true;
}

std::optional<Twist> PathFollower::mapCommand(const Pose2& pose, double remaining) {
  if (path_.size() < 2) return std::nullopt;
  const Point2 p = pose.position();
  // The farthest carrot (path vertices, or the point at map_lookahead_m) with a clear chord that
  // passes every skipped vertex within map_corridor_m; the search stops at the first refusal.
  const double look = params_.map_lookahead_m;
  std::vector<Point2> between;
  std::optional<Point2> best;
  Point2 from = lerp(path_[segment_], path_[segment_ + 1], seg_t_);
  double travelled = 0.0;
  for (std::size_t j = segment_ + 1; j < path_.size(); ++j) {
    const double seg = distance(from, path_[j]);
    const bool beyond = travelled + seg >= look;
    const Point2 c = beyond && seg > 0.0 ? lerp(from, path_[j], (look - travelled) / seg) : path_[j];
    bool ok = chordClear(p, c);
    for (std::size_t k = 0; ok && k < between.size(); ++k)
      ok = distToSegment(between[k], p, c) <= params_.map_corridor_m;
    if (!ok) break;
    best = c;
    if (beyond) break;
    travelled += seg;
    between.push_back(path_[j]);
    from = path_[j];
  }
  if (!best || distance(p, *best) < 1e-6) return std::nullopt;
  const Point2 c = *best;
  const double err = wrapAngle(std::atan2(c.y - p.y, c.x - p.x) - pose.yaw);
  const double ae = std::abs(err);
  const double w_max = robot_.omega_max_radps;
  const Twist turn{0.0, std::clamp(params_.rotate_gain * err, -w_max, w_max)};
  const bool was_rotating = rotating_;
  if (rotating_ && ae < params_.rotate_exit_rad) rotating_ = false;
  if (!rotating_ && (ae > params_.rotate_enter_rad || ae >= 0.5 * M_PI)) rotating_ = true;
  if (rotating_) {
    carrot_ = c;
    return turn;
  }
  double v = robot_.v_max_mps;
  if (params_.slowdown_distance_m > 0.0) {
    v = std::max(params_.v_min_mps, robot_.v_max_mps * std::min(1.0, remaining / params_.slowdown_distance_m));
  }
  const double d = distance(p, c);
  const double kappa = 2.0 * std::sin(err) / d;
  if (std::abs(kappa) * v > w_max) v = w_max / std::abs(kappa);
  // The pure-pursuit arc through the carrot (chord d, turning 2·err) must be clear all along.
  const double arc = ae > 1e-9 ? d * ae / std::sin(ae) : d;
  const double step = 0.5 * map_->resolution();
  const int n = static_cast<int>(std::ceil(arc / step));
  for (int i = 1; i <= n; ++i) {
    const Pose2 q = integrateUnicycle(pose, 1.0, kappa, arc * i / n);
    if (footprintClear(q.position())) continue;
    // A turn in place towards this carrot has begun: finish it while the arc is blocked (the
    // chord is clear, and the arc tends to it as the error shrinks) rather than hand over to the
    // tube follower, whose nearer carrot may lie on the other side and undo the turn (a livelock
    // seen on S4: the two alternated for 26 s at one corner).
    if (was_rotating && ae >= kRecoverAlignRad) {
      rotating_ = true;
      carrot_ = c;
      return turn;
    }
    return std::nullopt;
  }
  carrot_ = c;
  Twist cmd;
  cmd.v = std::clamp(v, 0.0, robot_.v_max_mps);
  cmd.omega = std::clamp(cmd.v * kappa, -w_max, w_max);
  return cmd;
}

void PathFollower::clear() {
  setPath({});
  rotating_ = false;
}

Point2 PathFollower::closestPathPoint(Point2 p) const {
  if (path_.size() < 2) return path_.empty() ? p : path_[0];
  // Only the part of the path around the robot's projection: from the segment before it to
  // lookahead + 0.5 m ahead, so a far part of a path that loops back is never mistaken for it.
  const double window = params_.lookahead_m + 0.5;
  double best = std::numeric_limits<double>::infinity();
  Point2 out = path_[segment_];
  double ahead = 0.0;
  for (std::size_t i = segment_ > 0 ? segment_ - 1 : 0; i + 1 < path_.size(); ++i) {
    const Point2 q = lerp(path_[i], path_[i + 1], projectParam(p, path_[i], path_[i + 1]));
    const double d = distance(p, q);
    if (d < best) {
      best = d;
      out = q;
    }
    if (i >= segment_) ahead += distance(path_[i], path_[i + 1]) * (i == segment_ ? 1.0 - seg_t_ : 1.0);
    if (ahead > window) break;
  }
  return out;
}

double PathFollower::distanceToPath(Point2 p) const {
  return distance(p, closestPathPoint(p));
}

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

Point2 PathFollower::chooseCarrot(Point2 p, double lookahead) const {
  if (path_.size() < 2) return path_.back();
  const Point2 q0 = lerp(path_[segment_], path_[segment_ + 1], seg_t_);
  std::vector<Point2> between;  // path vertices passed so far, from q0 towards the candidate
  Point2 best = path_[segment_ + 1];
  double travelled = distance(q0, path_[segment_ + 1]);
  if (travelled >= lookahead) return lerp(q0, path_[segment_ + 1], lookahead / travelled);
  auto chord_ok = [&](Point2 c) {
    for (const Point2& v : between) {
      if (distToSegment(v, p, c) > params_.corridor_tolerance_m) return false;
    }
    return true;
  };
  for (std::size_t j = segment_ + 1; j + 1 < path_.size(); ++j) {
    between.push_back(path_[j]);
    const double seg = distance(path_[j], path_[j + 1]);
    const bool beyond = travelled + seg >= lookahead;
    const Point2 c = beyond ? lerp(path_[j], path_[j + 1], (lookahead - travelled) / seg) : path_[j + 1];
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

double PathFollower::fitCarrot(const Pose2& pose) {
  const Point2 p = pose.position();
  auto errorTo = [&](Point2 c) { return wrapAngle(std::atan2(c.y - p.y, c.x - p.x) - pose.yaw); };
  carrot_ = chooseCarrot(p, params_.lookahead_m);
  if (distance(p, carrot_) < 1e-6) carrot_ = path_.back();
  double err = errorTo(carrot_);
  // Bring the carrot closer while the arc through it would bulge more than arc_sagitta_m off its
  // chord: sagitta = (d/2)·tan(|e|/2). Two passes, since a closer carrot changes e a little.
  for (int pass = 0; pass < 2 && std::abs(err) < 0.5 * M_PI; ++pass) {
    const double d = distance(p, carrot_);
    const double half = std::tan(0.5 * std::abs(err));
    if (0.5 * d * half <= params_.arc_sagitta_m) break;
    const double shorter = std::max(params_.min_lookahead_m, 2.0 * params_.arc_sagitta_m / half);
    if (shorter >= d) break;
    const Point2 c = chooseCarrot(p, shorter);
    if (distance(p, c) < 1e-6) break;
    carrot_ = c;
    err = errorTo(carrot_);
  }
  return err;
}

Twist PathFollower::recoveryCommand(const Pose2& pose, double dt_s) const {
  // Turn towards the path's closest point, then drive straight at it (the distance to the path
  // only shrinks along that line).
  const Point2 p = pose.position();
  const Point2 q = closestPathPoint(p);
  const double eq = wrapAngle(std::atan2(q.y - p.y, q.x - p.x) - pose.yaw);
  const double w_max = robot_.omega_max_radps;
  Twist back;
  back.omega = std::clamp(params_.rotate_gain * eq, -w_max, w_max);
  if (std::abs(eq) < kRecoverAlignRad) {
    back.omega = 0.0;
    back.v = std::min(robot_.v_max_mps, distance(p, q) / dt_s);
    // No straight step onto a seen obstacle either (the robot then waits, and the driver's
    // no-progress watch asks for a new path).
    if (stepBlockedByMap(pose, back, dt_s)) back.v = 0.0;
  }
  return back;
}

Twist PathFollower::keepInTube(const Pose2& pose, const Twist& cmd, const Twist& turn, double err, double dt_s) {
  // The step's end and midpoint must stay within max_deviation_m of the path, or at least not get
  // farther than the robot is now. Slower candidates turn at least as fast towards the carrot;
  // turning in place never moves the robot and so always passes.
  const double w_max = robot_.omega_max_radps;
  const double bound = std::max(params_.max_deviation_m, distanceToPath(pose.position()));
  auto inside = [&](const Twist& c) {
    return distanceToPath(integrateUnicycle(pose, c.v, c.omega, 0.5 * dt_s).position()) <= bound &&
           distanceToPath(integrateUnicycle(pose, c.v, c.omega, dt_s).position()) <= bound &&
           !stepBlockedByMap(pose, c, dt_s);
  };
  if (inside(cmd)) return cmd;
  const double w_turn = std::copysign(std::max(std::abs(cmd.omega), std::abs(turn.omega)), err);
  for (double f = 0.5; f > 0.03; f *= 0.5) {
    const Twist slower{cmd.v * f, std::clamp(w_turn, -w_max, w_max)};
    if (inside(slower)) return slower;
  }
  // Already facing the carrot but no forward step stays in the tube (the carrot lies beyond a
  // corner the robot is on the outside of): go back onto the path first instead of waiting.
  if (std::abs(err) < kRecoverAlignRad) recovering_ = true;
  return turn;
}

Twist PathFollower::command(const Pose2& pose, double dt_s) {
  if (!(dt_s > 0.0)) throw InvalidParamsError("PathFollower::command(): dt_s must be > 0");
  if (reached_ || path_.empty()) return {};
  const Point2 p = pose.position();
  advanceProjection(p);
  const double remaining = remainingLength(p);
  if (distance(p, path_.back()) < params_.goal_tolerance_m &&
      remaining < params_.goal_tolerance_m + params_.lookahead_m) {
    reached_ = true;
    return {};
  }
  if (map_ != nullptr && params_.map_lookahead_m > 0.0 && !recovering_) {
    if (const auto cmd = mapCommand(pose, remaining)) return *cmd;
  }
  const double err = fitCarrot(pose);
  const double d = distance(p, carrot_);
  const double ae = std::abs(err);
  if (rotating_ && ae < params_.rotate_exit_rad) rotating_ = false;
  if (!rotating_ && (ae > params_.rotate_enter_rad || ae >= 0.5 * M_PI)) rotating_ = true;
  const double w_max = robot_.omega_max_radps;
  Twist turn;  // turning in place towards the carrot, the always-safe fallback
  turn.omega = std::clamp(params_.rotate_gain * err, -w_max, w_max);
  if (recovering_ && distanceToPath(p) < 0.5 * params_.max_deviation_m) recovering_ = false;
  if (recovering_) return recoveryCommand(pose, dt_s);
  if (rotating_) return turn;

  double v = robot_.v_max_mps;
  if (params_.slowdown_distance_m > 0.0) {
    v = std::max(params_.v_min_mps, robot_.v_max_mps * std::min(1.0, remaining / params_.slowdown_distance_m));
  }
  // Pure-pursuit arc through the carrot; slow down so its turn rate stays within the limit.
  const double kappa = d > 1e-9 ? 2.0 * std::sin(err) / d : 0.0;
  if (std::abs(kappa) * v > w_max) v = w_max / std::abs(kappa);
  Twist cmd;
  cmd.v = std::clamp(v, 0.0, robot_.v_max_mps);
  cmd.omega = std::clamp(cmd.v * kappa, -w_max, w_max);
  return keepInTube(pose, cmd, turn, err, dt_s);
}

}  // namespace gvdtg::sim
