// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/sim/episode.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "gvdtg/common/error.hpp"
#include "gvdtg/grid/grid_algorithms.hpp"
#include "gvdtg/grid/polygon.hpp"
#include "gvdtg/sim/faults.hpp"
#include "gvdtg/sim/lidar.hpp"
#include "gvdtg/sim/mapper.hpp"
#include "gvdtg/sim/path_follower.hpp"
#include "gvdtg/sim/progress_watch.hpp"
#include "gvdtg/sim/world.hpp"

namespace gvdtg::sim {

const char* toString(EndReason r) {
  switch (r) {
    case EndReason::CoverageReached:
      return "coverage_reached";
    case EndReason::NoFrontier:
      return "no_frontier";
    case EndReason::Stuck:
      return "stuck";
    case EndReason::TimeLimit:
      return "time_limit";
    case EndReason::Collision:
      return "collision";
  }
  return "?";
}

MotionBreakdown motionBreakdown(const std::vector<TrajectorySample>& trajectory, double until_t_s, double slow_mps) {
  MotionBreakdown out;
  // docs/simulator.md: a step is "in place" when it is slower than slow_mps while turning faster
  // than kTurningRadps, "stopped" when it neither moves (kStoppedMps) nor turns that fast.
  constexpr double kTurningRadps = 0.1;
  constexpr double kStoppedMps = 0.03;
  for (std::size_t k = 1; k < trajectory.size() && trajectory[k].t <= until_t_s + 1e-9; ++k) {
    const TrajectorySample& a = trajectory[k - 1];
    const TrajectorySample& b = trajectory[k];
    const double dt = b.t - a.t;
    if (!(dt > 0.0)) continue;
    const double v = std::hypot(b.x - a.x, b.y - a.y) / dt;
    const double turn = std::abs(wrapAngle(b.yaw - a.yaw));
    out.rotation_rad += turn;
    if (v < slow_mps && turn / dt > kTurningRadps) {
      out.turning_in_place_s += dt;
    } else if (v < kStoppedMps) {
      out.stopped_s += dt;
    } else {
      out.moving_s += dt;
      if (v < slow_mps) out.slow_s += dt;
    }
  }
  return out;
}

namespace {

// Simulated time of step k [s], rounded to 1 ns so that 2376 · 0.1 prints as 237.6.
double simTime(long k, double dt) {
  return std::round(static_cast<double>(k) * dt * 1e9) / 1e9;
}

PlanningStats planningStats(std::vector<double> ms) {
  PlanningStats s;
  if (ms.empty()) return s;
  std::sort(ms.begin(), ms.end());
  const std::size_t n = ms.size();
  s.median = n % 2 == 1 ? ms[n / 2] : 0.5 * (ms[n / 2 - 1] + ms[n / 2]);
  const std::size_t rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(n)));  // nearest rank
  s.p95 = ms[std::clamp<std::size_t>(rank, 1, n) - 1];
  s.max = ms.back();
  return s;
}

// True when the robot disk, anywhere along the path ahead of the follower's position, overlaps a
// cell the explored map now marks Occupied. Points within one radius of the robot are skipped.
bool pathBlocked(const OccupancyGrid& explored, const PathFollower& follower, Point2 robot, double radius) {
  const auto& path = follower.path();
  if (path.empty()) return false;
  const double step = 0.5 * explored.resolution();
  auto occupied = [&](int x, int y) { return explored.inBounds(x, y) && explored(x, y) == CellState::Occupied; };
  auto check = [&](Point2 q) { return distance(q, robot) > radius && diskOverlaps(explored, q, radius, occupied); };
  if (path.size() == 1) return check(path[0]);
  for (std::size_t i = follower.segment(); i + 1 < path.size(); ++i) {
    const double len = distance(path[i], path[i + 1]);
    const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
    for (int j = i == follower.segment() ? 0 : 1; j <= n; ++j) {
      const double t = static_cast<double>(j) / n;
      if (check({path[i].x + t * (path[i + 1].x - path[i].x), path[i].y + t * (path[i + 1].y - path[i].y)})) {
        return true;
      }
    }
  }
  return false;
}

// own_path: a goal that moves less than this between plans keeps its path [m].
constexpr double kOwnGoalMoveM = 0.25;

// A grid A* path on the explored map (Occupied and Unknown block, inflated), shortcut, in world.
std::vector<Point2> homePath(const OccupancyGrid& explored, Point2 from, Point2 to, double inflate_m) {
  const std::vector<std::uint8_t> blocked = inflate(explored, inflate_m, /*unknown_blocks=*/true);
  const Passable passable = passableFromMask(explored, blocked);
  const int search = static_cast<int>(std::ceil(0.3 / explored.resolution()));
  const auto s = nearestPassable(explored, explored.worldToCell(from), passable, search);
  const auto g = nearestPassable(explored, explored.worldToCell(to), passable, search);
  if (!s || !g) return {};
  const GridPath p = aStar(explored, *s, *g, passable);
  if (!p.found()) return {};
  std::vector<Point2> out{from};
  for (const Point2& q : toWorld(explored, shortcutPath(p.cells, passable))) out.push_back(q);
  out.push_back(to);
  return out;
}

class Episode {
 public:
  Episode(const OccupancyGrid& gt, const Pose2& start, ExplorationPlanner& planner, const SimParams& params,
          const ProgressCallback& progress, const PlanObserver& observer, const EpisodeWorld& world)
      : gt_(gt),
        start_(start),
        planner_(planner),
        p_(params),
        progress_(progress),
        observer_(observer),
        lidar_(params.lidar, params.episode.seed),
        mapper_(gt.width(), gt.height(), gt.resolution(), gt.origin(), params.mapper),
        follower_(params.robot, params.follower),
        watch_(stepsFor(params.episode.no_progress_window_s, params.episode.dt_s),
               params.episode.no_progress_distance_m, params.episode.no_progress_turn_rad),
        pose_(start),
        faults_(parseFaults(params.faults.enabled)) {
    follower_.setMap(&mapper_.map());
    const std::uint64_t seed = params.episode.seed;
    const FaultParams& f = params.faults;
    if (hasFault(faults_, Fault::Dropouts)) {
      dropouts_.emplace(f, seed);
      glass_ = placeGlass(gt, f, seed);
    }
    if (hasFault(faults_, Fault::SlowMaps)) planner_map_ = mapper_.map();
    if (hasFault(faults_, Fault::Movers)) {
      crowd_.emplace(gt, f, seed, start.position());
      in_contact_.assign(crowd_->disks().size(), 0);
    }
    if (hasFault(faults_, Fault::PoseDrift)) {
      drift_.emplace(f, seed, start);
      truth_mapper_.emplace(gt.width(), gt.height(), gt.resolution(), gt.origin(), params.mapper);
      local_map_ = mapper_.map();
      follower_.setMap(&*local_map_);
    }
    if (hasFault(faults_, Fault::Doors) && !world.doors.empty()) {
      doors_.emplace(gt, world.doors, f, seed, params.episode.time_limit_s);
      world_ = gt;
    }
    // With doors the target is what stays reachable whichever of them are closed.
    reachable_ = doors_ ? reachableFreeCells(doors_->closedWorld(gt), start.position(), params.robot.radius_m)
                        : reachableFreeCells(gt, start.position(), params.robot.radius_m);
    if (!params.episode.boundary.empty()) {
      const std::vector<std::uint8_t> inside = polygonCells(gt, params.episode.boundary);
      for (std::size_t i = 0; i < reachable_.size(); ++i) reachable_[i] &= inside[i];
    }
    total_ = static_cast<std::size_t>(std::count(reachable_.begin(), reachable_.end(), std::uint8_t{1}));
    if (total_ == 0 && !params.episode.boundary.empty()) {
      throw InvalidParamsError("runEpisode(): no free cell reachable from the start pose lies inside the boundary");
    }
    if (total_ == 0) {
      throw InvalidParamsError("runEpisode(): no free cell is reachable from the start pose");
    }
  }

  void run(Metrics& m) {
    const EpisodeParams& e = p_.episode;
    const long scan_every = stepsFor(1.0 / p_.lidar.rate_hz, e.dt_s);
    const long sample_every = stepsFor(e.coverage_sample_period_s, e.dt_s);
    const long limit = static_cast<long>(std::ceil(e.time_limit_s / e.dt_s - 1e-9));
    const long map_every = stepsFor(p_.faults.map_period_s, e.dt_s);
    std::vector<double> plan_ms;
    GoalState g;
    watch_.restart(pose_, k_);
    m.trajectory.push_back({0.0, pose_.x, pose_.y, pose_.yaw});

    for (;;) {
      const double t = simTime(k_, e.dt_s);
      const bool corrected = drift_ && correctPose(m, t);
      const bool map_changed = (k_ % scan_every == 0 && scanAndMap(m)) || corrected;
      if (planner_map_ && k_ % map_every == 0) {
        *planner_map_ = mapper_.map();
        planner_box_ = planner_box_.united(mapper_.takeChangedBox());
      }
      if (k_ % sample_every == 0) {
        m.coverage_curve.emplace_back(t, coverage());
        if (progress_) progress_(t, coverage());
      }
      if (coverage() >= e.coverage_target) {
        m.end_reason = EndReason::CoverageReached;
        break;
      }
      if (k_ >= limit) {
        m.end_reason = EndReason::TimeLimit;
        break;
      }
      if (needPlan(g, map_changed) && !replan(m, g, t, plan_ms)) break;
      if (!step(m, m.distance_m)) {
        m.end_reason = EndReason::Collision;
        break;
      }
    }
    finish(m, std::move(plan_ms));
  }

  const OccupancyGrid& explored() const { return mapper_.map(); }
  std::size_t reachableCount() const { return total_; }

 private:
  // What run() knows of the current goal between steps.
  struct GoalState {
    bool has_goal = false;
    bool new_path = false;  // a fresh plan's path is checked against the map once, too
    bool waiting = false;   // standing after a Stuck plan, within stuck_wait_s
    double stuck_since = 0.0;
    Point2 goal{};
    long last_plan = std::numeric_limits<long>::min() / 2;
    // own_path: the goal the follower's path was planned to, and whether that path failed
    // (blocked, or no progress) since.
    std::optional<Point2> own_goal;
    bool own_failed = false;
  };

  // Whether to plan at this step: no goal yet, the replanning period is over, the goal is
  // reached, or, reported to the planner as a failure, its path is blocked or the robot made no
  // progress for a whole window.
  bool needPlan(GoalState& g, bool map_changed) {
    const EpisodeParams& e = p_.episode;
    const bool period_over = k_ - g.last_plan >= stepsFor(e.replan_period_s, e.dt_s);
    if (g.waiting) return period_over;
    bool need = !g.has_goal || period_over || follower_.reached();
    if (g.has_goal && (map_changed || g.new_path) &&
        pathBlocked(mapper_.map(), follower_, believed().position(), blockRadius())) {
      planner_.reportFailure(g.goal, "path blocked");
      need = true;
      g.own_failed = true;
    }
    g.new_path = false;
    if (g.has_goal && watch_.stalled(believed(), k_)) {
      planner_.reportFailure(g.goal, "no progress");
      need = true;
      g.own_failed = true;
    }
    return need;
  }

  // Plans once and hands the path to the follower; false when the plan ends the episode (Done or
  // Stuck, recorded in `m`).
  bool replan(Metrics& m, GoalState& g, double t, std::vector<double>& plan_ms) {
    CellRect changed;
    if (planner_map_) {
      changed = planner_box_;
      planner_box_ = {};
    } else {
      changed = mapper_.takeChangedBox();
    }
    const OccupancyGrid& seen = plannerMap();
    const auto t0 = std::chrono::steady_clock::now();
    // The map-sized debug layers only when an observer may draw or record them.
    Plan plan = planner_.plan(PlanRequest{seen, leading(), t, changed, static_cast<bool>(observer_)});
    plan_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    ++m.replans;
    m.layer_counts.push_back(
        {t, plan.debug.count("gvd_nodes"), plan.debug.count("topo_nodes"), plan.debug.frontiers.size()});
    g.last_plan = k_;
    if (observer_) {
      PlanCycle cycle{t, believed(), seen, plan, plan_ms.back(), coverage(), {}, {}};
      if (crowd_) cycle.movers = crowd_->disks();
      if (doors_) cycle.closed_doors = doors_->closedSpans();
      observer_(cycle);
    }
    if (plan.status == PlanStatus::Done) {
      m.end_reason = EndReason::NoFrontier;
      m.end_detail = plan.reason;
      m.frontiers_left = plan.frontiers_left;
      return false;
    }
    if (plan.status == PlanStatus::Stuck && p_.episode.stuck_wait_s > 0.0) {
      if (!g.waiting) g.stuck_since = t;
      if (t - g.stuck_since < p_.episode.stuck_wait_s - 1e-9) {
        g.waiting = true;
        g.has_goal = false;
        follower_.setPath({});
        return true;
      }
    }
    g.waiting = false;
    if (plan.status == PlanStatus::Stuck) {
      m.end_reason = EndReason::Stuck;
      m.end_detail = plan.reason;
      m.unreachable_frontiers = plan.unreachable_frontiers;
      m.frontiers_left = plan.frontiers_left;
      return false;
    }
    if (!g.has_goal) watch_.restart(believed(), k_);
    g.has_goal = true;
    g.goal = plan.goal;
    if (p_.episode.navigation == Navigation::OwnPath) {
      // As move_base does with its default planner_frequency of 0: a path is planned for a new
      // goal, or when the last one failed or was driven to its end, and kept otherwise. A goal
      // that moves less than kOwnGoalMoveM is the same goal (explore_lite sends a new goal only
      // when its target changes).
      if (g.own_goal && !g.own_failed && !follower_.reached() && distance(*g.own_goal, plan.goal) < kOwnGoalMoveM) {
        return true;
      }
      // Its own path to the goal on the map grown by the radius, the follower's clearance and
      // half a cell diagonal (so that straight legs between cell centres keep the clearance too);
      // the planner's path when there is none at that size.
      const double grow = p_.robot.radius_m + p_.follower.clearance_m + 0.5 * std::sqrt(2.0) * gt_.resolution();
      std::vector<Point2> own = homePath(seen, believed().position(), plan.goal, grow);
      if (!own.empty()) plan.path = std::move(own);
      ++m.own_paths;
      g.own_goal = plan.goal;
      g.own_failed = false;
    }
    if (plan.path.empty()) plan.path.push_back(plan.goal);
    follower_.setPath(std::move(plan.path));
    g.new_path = true;
    return true;
  }

  // The episode's summary metrics, then the return home when asked for.
  void finish(Metrics& m, std::vector<double> plan_ms) {
    const EpisodeParams& e = p_.episode;
    m.exploration_time_s = simTime(k_, e.dt_s);
    m.coverage = coverage();
    // The curve ends with the final state, even between two samples.
    if (m.coverage_curve.empty() || m.coverage_curve.back().first < m.exploration_time_s) {
      m.coverage_curve.emplace_back(m.exploration_time_s, m.coverage);
    }
    m.average_speed_mps = m.exploration_time_s > 0.0 ? m.distance_m / m.exploration_time_s : 0.0;
    m.motion = motionBreakdown(m.trajectory, m.exploration_time_s, 0.5 * p_.robot.v_max_mps);
    m.planning_ms = planningStats(std::move(plan_ms));
    m.faults = faultNames(faults_);
    m.door_closings = doors_ ? doors_->closings() : 0;
    if (drift_) {
      m.pose_corrections = drift_->corrections();
      m.pose_jumps = drift_->jumps();
    }
    m.success = m.collisions == 0 && m.coverage >= e.coverage_target && m.exploration_time_s <= e.time_limit_s + 1e-9;
    if (e.return_home && m.end_reason != EndReason::Collision) returnHome(m);
  }

  double blockRadius() const { return p_.robot.radius_m - p_.episode.blocked_check_margin_m; }
  double coverage() const { return static_cast<double>(covered_) / static_cast<double>(total_); }

  // The pose the planner and the follower act on: the true one, or the drifting estimate.
  const Pose2& believed() const { return drift_ ? drift_->estimate() : pose_; }
  // The pose the planner is told: a robot backing up (follower.reverse) travels towards its back,
  // and the planners' heading terms are about the way it travels.
  Pose2 leading() const {
    const Pose2& b = believed();
    return follower_.backward() ? Pose2{b.x, b.y, wrapAngle(b.yaw + M_PI)} : b;
  }

  // Pose drift's events due at `t`; after a loop closure the planner's map is the one built from
  // the true poses, as a SLAM back end re-renders its map from corrected poses (the cells mapped
  // from drifted poses move back where they belong). True when a cell changed.
  bool correctPose(Metrics& m, double t) {
    const bool closed = drift_->update(t, pose_);
    m.max_pose_error_m = std::max(m.max_pose_error_m, distance(drift_->estimate().position(), pose_.position()));
    if (!closed || mapper_.assign(*truth_mapper_).empty()) return false;
    *local_map_ = mapper_.map();
    return true;
  }

  // Pose drift: the follower keeps off the map and off the hits of the latest scan, placed around
  // the estimate as the scan saw them, the way a local costmap marks each scan at once. After a
  // jump the map's walls near the robot are off by the jump until the log-odds of the new hits
  // flip their cells; the scan's own hits are where the walls are relative to the robot.
  void markLatestHits(const Scan& scan) {
    *local_map_ = mapper_.map();
    const double extend = p_.mapper.hit_extension_m;
    for (std::size_t i = 0; i < scan.size(); ++i) {
      if (!scan.hit[i] || !std::isfinite(scan.ranges[i])) continue;
      const double a = scan.beamAngle(i);
      const double r = static_cast<double>(scan.ranges[i]) + extend;
      const CellIndex c = local_map_->worldToCell({scan.pose.x + r * std::cos(a), scan.pose.y + r * std::sin(a)});
      if (local_map_->inBounds(c)) (*local_map_)(c.x, c.y) = CellState::Occupied;
    }
  }

  // One scan into the map; keeps the covered count, which comes from where the scans taken at the
  // true pose reached. True when a cell of the planner's map changed.
  bool scanAndMap(Metrics& m) {
    if (dropouts_ && dropouts_->lost(simTime(k_, p_.episode.dt_s))) {
      ++m.scans_lost;
      return false;
    }
    Scan scan;
    if (crowd_ || !glass_.empty()) {
      scan = lidar_.scan(truth(), pose_,
                         ScanExtras{crowd_ ? &crowd_->disks() : nullptr, glass_.empty() ? nullptr : &glass_,
                                    p_.faults.glass_min_incidence_rad});
    } else {
      scan = lidar_.scan(truth(), pose_);
    }
    if (dropouts_) m.spurious_returns += dropouts_->addSpuriousReturns(scan);
    const std::vector<CellChange> truth_changes =
        truth_mapper_ ? truth_mapper_->integrate(scan) : std::vector<CellChange>{};
    if (drift_) scan.pose = drift_->estimate();
    const std::vector<CellChange> changes = mapper_.integrate(scan);
    if (local_map_) markLatestHits(scan);
    for (const CellChange& c : truth_mapper_ ? truth_changes : changes) {
      if (!reachable_[c.index]) continue;
      if (c.after == CellState::Free) ++covered_;
      if (c.before == CellState::Free) --covered_;
    }
    return !changes.empty();
  }

  // Advances one step with the follower's command; false (robot stopped) on a collision.
  bool step(Metrics& m, double& distance_m) {
    const Twist cmd = follower_.command(believed(), p_.episode.dt_s);
    Pose2 next = integrateUnicycle(pose_, cmd.v, cmd.omega, p_.episode.dt_s);
    ++k_;
    const double t = simTime(k_, p_.episode.dt_s);
    moveWorld(t);
    if (crowd_ && touchesMover(m, next)) next = {pose_.x, pose_.y, next.yaw};
    if (collides(truth(), next.position(), p_.robot.radius_m)) {
      ++m.collisions;
      std::ostringstream os;
      os << "collision at t=" << t << " s moving to (" << next.x << ", " << next.y << ")";
      m.end_detail = os.str();
      m.trajectory.push_back({t, pose_.x, pose_.y, pose_.yaw});
      return false;
    }
    distance_m += distance(pose_.position(), next.position());
    if (drift_) drift_->move(pose_, next);
    pose_ = next;
    m.trajectory.push_back({t, pose_.x, pose_.y, pose_.yaw});
    return true;
  }

  // Movers walk and doors change, before the robot's move of the same step is checked.
  void moveWorld(double t) {
    if (crowd_) {
      crowd_->step(p_.episode.dt_s, [this](Point2 q, double r) { return world_ && acrossClosedDoor(q, r); });
    }
    if (doors_) {
      std::vector<Disk> keep{{pose_.position(), p_.robot.radius_m}};
      if (crowd_) keep.insert(keep.end(), crowd_->disks().begin(), crowd_->disks().end());
      doors_->update(t, *world_, keep);
    }
  }

  bool acrossClosedDoor(Point2 q, double r) const {
    return diskOverlaps(*world_, q, r, [this](int x, int y) {
      return world_->inBounds(x, y) && (*world_)(x, y) == CellState::Occupied && gt_(x, y) == CellState::Free;
    });
  }

  // Counts a contact when the move to `next` brings the robot disk onto a mover it was not yet
  // touching while heading towards it; true when such a mover holds the robot back.
  bool touchesMover(Metrics& m, const Pose2& next) {
    bool held = false;
    const auto& disks = crowd_->disks();
    for (std::size_t i = 0; i < disks.size(); ++i) {
      const MoverTouch touch = moverTouch(pose_.position(), next.position(), p_.robot.radius_m, disks[i]);
      if (!touch.overlaps) {
        in_contact_[i] = 0;
        continue;
      }
      if (!touch.towards) continue;
      held = true;
      if (!in_contact_[i]) ++m.mover_contacts;
      in_contact_[i] = 1;
    }
    return held;
  }

  const OccupancyGrid& truth() const { return world_ ? *world_ : gt_; }
  const OccupancyGrid& plannerMap() const { return planner_map_ ? *planner_map_ : mapper_.map(); }

  void returnHome(Metrics& m) {
    const EpisodeParams& e = p_.episode;
    ReturnHome& rh = m.return_home;
    rh.attempted = true;
    const long scan_every = stepsFor(1.0 / p_.lidar.rate_hz, e.dt_s);
    const long limit = static_cast<long>(std::ceil(e.return_time_limit_s / e.dt_s - 1e-9));
    const long k0 = k_;
    const Point2 home = start_.position();
    bool has_path = false;
    for (;;) {
      const bool changed = k_ % scan_every == 0 && scanAndMap(m);
      if (distance(believed().position(), home) < p_.follower.goal_tolerance_m) {
        rh.reached = true;
        break;
      }
      if (k_ - k0 >= limit) {
        rh.failure = "time limit of the return";
        break;
      }
      if (!has_path || follower_.reached() ||
          (changed && pathBlocked(mapper_.map(), follower_, believed().position(), blockRadius()))) {
        std::vector<Point2> path =
            homePath(mapper_.map(), believed().position(), home, p_.robot.radius_m + e.return_clearance_m);
        if (path.empty()) {
          rh.failure = "no path to the start on the explored map";
          break;
        }
        follower_.setPath(std::move(path));
        has_path = true;
      }
      const int before = m.collisions;
      if (!step(m, rh.distance_m)) {
        m.collisions = before;  // the exploration's count stays the exploration's
        rh.failure = "collision: " + m.end_detail;
        break;
      }
    }
    rh.time_s = simTime(k_ - k0, e.dt_s);
  }

  const OccupancyGrid& gt_;
  Pose2 start_;
  ExplorationPlanner& planner_;
  SimParams p_;
  ProgressCallback progress_;
  PlanObserver observer_;
  Lidar lidar_;
  LogOddsMapper mapper_;
  PathFollower follower_;
  ProgressWatch watch_;
  Pose2 pose_;
  std::vector<std::uint8_t> reachable_;
  std::size_t total_ = 0;
  std::size_t covered_ = 0;
  long k_ = 0;
  FaultSet faults_ = 0;
  std::optional<ScanDropouts> dropouts_;
  std::vector<std::uint8_t> glass_;
  std::optional<OccupancyGrid> planner_map_;  // slow-maps: the map as the planner last got it
  CellRect planner_box_;                      // ... and the cells changed since it was handed over
  std::optional<Crowd> crowd_;
  std::vector<std::uint8_t> in_contact_;
  std::optional<DoorSchedule> doors_;
  std::optional<OccupancyGrid> world_;  // the ground truth with the doors as they stand
  std::optional<PoseDrift> drift_;
  std::optional<LogOddsMapper> truth_mapper_;  // pose drift: the scans mapped at the true poses
  std::optional<OccupancyGrid> local_map_;     // pose drift: what the follower keeps off (markLatestHits)
};

}  // namespace

EpisodeResult runEpisode(const OccupancyGrid& ground_truth, const Pose2& start, ExplorationPlanner& planner,
                         const SimParams& params, const EpisodeLabels& labels, const ProgressCallback& progress,
                         const PlanObserver& observer, const EpisodeWorld& world) {
  params.validate();
  if (ground_truth.empty()) throw InvalidParamsError("runEpisode(): the ground-truth map is empty");
  if (!std::isfinite(start.x) || !std::isfinite(start.y) || !std::isfinite(start.yaw)) {
    throw InvalidParamsError("runEpisode(): start pose is not finite");
  }
  if (!ground_truth.inBounds(ground_truth.worldToCell(start.position()))) {
    std::ostringstream os;
    os << "runEpisode(): start (" << start.x << ", " << start.y << ") is outside the map";
    throw InvalidParamsError(os.str());
  }
  if (collides(ground_truth, start.position(), params.robot.radius_m)) {
    std::ostringstream os;
    os << "runEpisode(): the robot disk (radius " << params.robot.radius_m << " m) at the start (" << start.x << ", "
       << start.y << ") overlaps an obstacle or unknown cell of the ground truth";
    throw InvalidParamsError(os.str());
  }
  Episode episode(ground_truth, start, planner, params, progress, observer, world);
  EpisodeResult result;
  Metrics& m = result.metrics;
  m.map = labels.map;
  m.planner = labels.planner.empty() ? std::string(planner.name()) : labels.planner;
  m.seed = params.episode.seed;
  m.time_limit_s = params.episode.time_limit_s;
  m.reachable_free_cells = episode.reachableCount();
  episode.run(m);
  result.explored = episode.explored();
  return result;
}

}  // namespace gvdtg::sim
