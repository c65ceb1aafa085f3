// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg_ros/sim_robot.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "gvdtg/common/error.hpp"
#include "gvdtg/grid/footprint.hpp"
#include "gvdtg/grid/grid_algorithms.hpp"
#include "gvdtg/sim/progress_watch.hpp"
#include "gvdtg/sim/world.hpp"

namespace gvdtg::ros1 {

namespace {

std::string str(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string at(Point2 p) {
  return "(" + str(p.x) + ", " + str(p.y) + ")";
}

}  // namespace

void DriveParams::validate() const {
  auto positive = [](const char* name, double v) {
    if (!std::isfinite(v) || v <= 0.0) throw InvalidParamsError(std::string(name) + " = " + str(v) + "; must be > 0");
  };
  auto nonNegative = [](const char* name, double v) {
    if (!std::isfinite(v) || v < 0.0) throw InvalidParamsError(std::string(name) + " = " + str(v) + "; must be >= 0");
  };
  positive("path_goal_tolerance", path_goal_tolerance_m);
  nonNegative("path_clearance", path_clearance_m);
  nonNegative("goal_snap", goal_snap_m);
  positive("no_progress_timeout", no_progress_timeout_s);
  positive("no_progress_distance", no_progress_distance_m);
  positive("no_progress_turn", no_progress_turn_rad);
}

std::vector<Point2> gridPath(const OccupancyGrid& explored, Point2 from, Point2 to, double inflate_m, double snap_m,
                             std::string& why) {
  CellIndex goal_cell = explored.worldToCell(to);
  // A goal on a cell edge (a planner's cell centre in a map whose origin was shifted) belongs to
  // either side up to rounding: take a Free one.
  auto free = [&](CellIndex c) { return explored.get(c.x, c.y) == CellState::Free; };
  for (const double dx : {-1e-6, 1e-6}) {
    for (const double dy : {-1e-6, 1e-6}) {
      const CellIndex c = explored.worldToCell({to.x + dx, to.y + dy});
      if (!free(goal_cell) && free(c)) goal_cell = c;
    }
  }
  if (!explored.inBounds(goal_cell)) {
    why = "goal " + at(to) + " is outside the map";
    return {};
  }
  if (explored.at(goal_cell) != CellState::Free) {
    why = std::string("goal ") + at(to) + " is in " +
          (explored.at(goal_cell) == CellState::Occupied ? "an occupied" : "an unknown") + " cell";
    return {};
  }
  const std::vector<std::uint8_t> blocked = inflate(explored, inflate_m, /*unknown_blocks=*/true);
  const Passable passable = passableFromMask(explored, blocked);
  const int snap = static_cast<int>(std::ceil(snap_m / explored.resolution()));
  // The robot may stand inside the inflation (it is allowed to come that close): it starts from
  // the nearest cell it can leave it by.
  const auto s = nearestPassable(explored, explored.worldToCell(from), passable, snap);
  const auto g = nearestPassable(explored, goal_cell, passable, snap);
  if (!s) {
    why = "no passable cell within " + str(snap_m) + " m of the robot " + at(from);
    return {};
  }
  if (!g) {
    why = "no passable cell within " + str(snap_m) + " m of the goal " + at(to) + " (too close to obstacles)";
    return {};
  }
  const GridPath p = aStar(explored, *s, *g, passable);
  if (!p.found()) {
    why = "no path from " + at(from) + " to " + at(to) + " on the explored map";
    return {};
  }
  std::vector<Point2> out{from};
  for (const Point2& q : toWorld(explored, shortcutPath(p.cells, passable))) out.push_back(q);
  if (*g == goal_cell) out.push_back(to);  // else the path ends at the snapped cell's centre
  return out;
}

SimRobot::SimRobot(OccupancyGrid ground_truth, Pose2 start, const sim::SimParams& params, const DriveParams& drive)
    : gt_(std::move(ground_truth)),
      params_(params),
      drive_(drive),
      lidar_(params.lidar, params.episode.seed),
      mapper_(gt_.width(), gt_.height(), gt_.resolution(), gt_.origin(), params.mapper),
      follower_(params.robot, params.follower),
      pose_(start),
      watch_(sim::stepsFor(drive.no_progress_timeout_s, params.episode.dt_s), drive.no_progress_distance_m,
             drive.no_progress_turn_rad) {
  params_.validate();
  drive_.validate();
  if (gt_.empty()) throw InvalidParamsError("the ground-truth map is empty");
  if (!std::isfinite(start.x) || !std::isfinite(start.y) || !std::isfinite(start.yaw))
    throw InvalidParamsError("start pose is not finite");
  if (!gt_.inBounds(gt_.worldToCell(start.position())))
    throw InvalidParamsError("start " + at(start.position()) + " is outside the map");
  if (sim::collides(gt_, start.position(), params_.robot.radius_m))
    throw InvalidParamsError("the robot disk (radius " + str(params_.robot.radius_m) + " m) at the start " +
                             at(start.position()) + " overlaps an obstacle or unknown cell of the map");
  scan_every_ = sim::stepsFor(1.0 / params_.lidar.rate_hz, params_.episode.dt_s);
  follower_.setMap(&mapper_.map());
  reachable_ = sim::reachableFreeCells(gt_, start.position(), params_.robot.radius_m);
  reachable_count_ = static_cast<std::size_t>(std::count(reachable_.begin(), reachable_.end(), std::uint8_t{1}));
}

double SimRobot::coverage() const {
  return reachable_count_ == 0 ? 0.0 : static_cast<double>(covered_) / static_cast<double>(reachable_count_);
}

double SimRobot::time() const {
  // Rounded to 1 ns as the episode does, so that stamps print as the step times they are.
  return std::round(static_cast<double>(k_) * params_.episode.dt_s * 1e9) / 1e9;
}

std::optional<sim::Scan> SimRobot::sense() {
  if (k_ % scan_every_ != 0) return std::nullopt;
  sim::Scan scan = lidar_.scan(gt_, pose_);
  const std::vector<sim::CellChange> changes = mapper_.integrate(scan);
  for (const sim::CellChange& c : changes) {
    if (reachable_[c.index]) {
      if (c.after == CellState::Free) ++covered_;
      if (c.before == CellState::Free) --covered_;
    }
    if (c.before != CellState::Unknown) continue;
    const CellIndex q = gt_.cellOf(c.index);
    known_box_ = known_box_.united({q.x, q.y, q.x + 1, q.y + 1});
  }
  map_changed_ = map_changed_ || !changes.empty();
  return scan;
}

std::size_t SimRobot::shiftMap(const CellRect& block, int dx, int dy) {
  const std::vector<sim::CellChange> changes = mapper_.shiftBlock(block, dx, dy);
  for (const sim::CellChange& c : changes) {
    if (reachable_[c.index]) {
      if (c.after == CellState::Free) ++covered_;
      if (c.before == CellState::Free) --covered_;
    }
    if (c.after == CellState::Unknown) continue;
    // The known box only grows (as a SLAM map's bounds do): cells left Unknown stay inside it.
    const CellIndex q = gt_.cellOf(c.index);
    known_box_ = known_box_.united({q.x, q.y, q.x + 1, q.y + 1});
  }
  map_changed_ = map_changed_ || !changes.empty();
  return changes.size();
}

void SimRobot::abort(std::string reason) {
  state_ = GoalState::Aborted;
  abort_reason_ = std::move(reason);
  path_source_.clear();
  follower_.clear();
  twist_ = {};
}

bool SimRobot::planOwn(const char* context) {
  std::string why;
  std::vector<Point2> path = gridPath(mapper_.map(), pose_.position(), goal_,
                                      params_.robot.radius_m + drive_.path_clearance_m, drive_.goal_snap_m, why);
  if (path.empty()) {
    abort(std::string(context) + why);
    return false;
  }
  follower_.setPath(std::move(path));
  path_source_ = "own";
  return true;
}

bool SimRobot::setGoal(Point2 goal, const std::vector<Point2>& offered) {
  if (!std::isfinite(goal.x) || !std::isfinite(goal.y)) {
    abort("goal is not finite");
    return false;
  }
  goal_ = goal;
  state_ = GoalState::Active;
  abort_reason_.clear();
  watch_.restart(pose_, k_);
  if (offerPath(offered)) return true;
  return planOwn("");
}

bool SimRobot::offerPath(const std::vector<Point2>& path) {
  if (state_ != GoalState::Active || path.empty()) return false;
  if (distance(path.back(), goal_) > drive_.path_goal_tolerance_m) return false;
  follower_.setPath(path);
  path_source_ = "offered";
  return true;
}

void SimRobot::cancelGoal() {
  state_ = GoalState::Idle;
  path_source_.clear();
  follower_.clear();
  twist_ = {};
}

// As the episode checks it: the disk of (radius - margin) anywhere on the path ahead overlaps an
// explored Occupied cell; points within one radius of the robot are skipped.
bool SimRobot::pathBlocked() const {
  const OccupancyGrid& explored = mapper_.map();
  const auto& path = follower_.path();
  if (path.empty()) return false;
  const double radius = params_.robot.radius_m - params_.episode.blocked_check_margin_m;
  const Point2 robot = pose_.position();
  const double step = 0.5 * explored.resolution();
  auto occupied = [&](int x, int y) { return explored.inBounds(x, y) && explored(x, y) == CellState::Occupied; };
  auto check = [&](Point2 q) { return distance(q, robot) > radius && diskOverlaps(explored, q, radius, occupied); };
  if (path.size() == 1) return check(path[0]);
  for (std::size_t i = follower_.segment(); i + 1 < path.size(); ++i) {
    const double len = distance(path[i], path[i + 1]);
    const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
    for (int j = i == follower_.segment() ? 0 : 1; j <= n; ++j) {
      const double t = static_cast<double>(j) / n;
      if (check({path[i].x + t * (path[i + 1].x - path[i].x), path[i].y + t * (path[i + 1].y - path[i].y)})) {
        return true;
      }
    }
  }
  return false;
}

void SimRobot::move() {
  const double dt = params_.episode.dt_s;
  if (state_ == GoalState::Active) {
    // A path that the map now shows blocked is replaced, as move_base's global planner would.
    if (map_changed_ && pathBlocked()) planOwn("path blocked; ");
  }
  map_changed_ = false;
  if (state_ == GoalState::Active && follower_.reached()) {
    state_ = GoalState::Reached;
    path_source_.clear();
    follower_.clear();
  }
  if (state_ != GoalState::Active) {
    twist_ = {};
    ++k_;
    return;
  }
  const sim::Twist cmd = follower_.command(pose_, dt);
  const Pose2 next = sim::integrateUnicycle(pose_, cmd.v, cmd.omega, dt);
  ++k_;
  if (sim::collides(gt_, next.position(), params_.robot.radius_m)) {
    abort("stopped before a collision at " + at(next.position()));
    return;
  }
  twist_ = cmd;
  pose_ = next;
  if (watch_.stalled(pose_, k_)) {
    abort("no progress: moved less than " + str(drive_.no_progress_distance_m) + " m and turned less than " +
          str(drive_.no_progress_turn_rad) + " rad in " + str(drive_.no_progress_timeout_s) + " s");
  }
}

SlamWindow::SlamWindow(double margin_m, double growth_m, double resolution_m) {
  if (!std::isfinite(resolution_m) || resolution_m <= 0.0)
    throw InvalidParamsError("map resolution = " + str(resolution_m) + "; must be > 0");
  if (!std::isfinite(margin_m) || margin_m < 0.0)
    throw InvalidParamsError("map_margin = " + str(margin_m) + "; must be >= 0");
  if (!std::isfinite(growth_m) || growth_m < 0.0)
    throw InvalidParamsError("map_growth = " + str(growth_m) + "; must be >= 0");
  margin_ = static_cast<int>(std::ceil(margin_m / resolution_m - 1e-9));
  growth_ = static_cast<int>(std::ceil(growth_m / resolution_m - 1e-9));
}

bool SlamWindow::cover(const CellRect& known, CellIndex seed) {
  const CellRect core = known.empty() ? CellRect{seed.x, seed.y, seed.x + 1, seed.y + 1} : known;
  const CellRect need = core.expanded(margin_);
  if (!bounds_.empty() && bounds_.united(need) == bounds_) return false;
  if (bounds_.empty()) {
    bounds_ = need.expanded(growth_);
    return true;
  }
  // Only the edges that are too close move, by margin + growth beyond the known part.
  const CellRect grown = core.expanded(margin_ + growth_);
  CellRect b = bounds_;
  if (need.x0 < b.x0) b.x0 = grown.x0;
  if (need.y0 < b.y0) b.y0 = grown.y0;
  if (need.x1 > b.x1) b.x1 = grown.x1;
  if (need.y1 > b.y1) b.y1 = grown.y1;
  bounds_ = b;
  return true;
}

OccupancyGrid SlamWindow::crop(const OccupancyGrid& explored) const {
  const double res = explored.resolution();
  const Point2 origin{explored.origin().x + bounds_.x0 * res, explored.origin().y + bounds_.y0 * res};
  OccupancyGrid out(bounds_.width(), bounds_.height(), res, origin, CellState::Unknown);
  const CellRect inside = bounds_.intersected(explored.bounds());
  for (int y = inside.y0; y < inside.y1; ++y)
    for (int x = inside.x0; x < inside.x1; ++x) out(x - bounds_.x0, y - bounds_.y0) = explored(x, y);
  return out;
}

CellRect SlamWindow::patch(const CellRect& changed) const {
  const CellRect r = changed.intersected(bounds_);
  if (r.empty()) return {};
  return {r.x0 - bounds_.x0, r.y0 - bounds_.y0, r.x1 - bounds_.x0, r.y1 - bounds_.y0};
}

}  // namespace gvdtg::ros1
