// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/sim/episode.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>

#include "gvdtg/common/error.hpp"
#include "gvdtg/grid/grid_algorithms.hpp"
#include "gvdtg/grid/polygon.hpp"
#include "gvdtg/planner/bounded_planner.hpp"
#include "gvdtg/sim/world.hpp"
#include "sim/test_worlds.hpp"

namespace gvdtg::sim {
namespace {

// A tiny nearest-frontier planner for the tests: frontier = explored Free cell 8-adjacent to
// Unknown; goal = the frontier cell with the shortest grid path over Free cells kept
// `clearance_m` away from Occupied ones (frontiers within 0.3 m of the robot only when nothing
// else is left); failed goals are blacklisted within 0.25 m.
class TestFrontierPlanner : public ExplorationPlanner {
 public:
  explicit TestFrontierPlanner(double clearance_m) : clearance_m_(clearance_m) {}
  std::string_view name() const override { return "test-frontier"; }
  void reportFailure(Point2 goal, const std::string& /*reason*/) override { blacklist_.push_back(goal); }
  void reset() override { blacklist_.clear(); }

  Plan plan(const PlanRequest& req) override {
    const OccupancyGrid& m = req.map;
    const std::vector<std::uint8_t> blocked = inflate(m, clearance_m_, /*unknown_blocks=*/false);
    const Passable passable = [&](int x, int y) {
      return m.inBounds(x, y) && m(x, y) == CellState::Free && !blocked[m.index(x, y)];
    };
    const CellIndex start = nearestPassable(m.worldToCell(req.robot.position()), passable);
    Plan plan;
    if (!m.inBounds(start)) {
      plan.status = PlanStatus::Stuck;
      plan.reason = "robot cell not passable";
      return plan;
    }
    const std::vector<float> field = distanceField(m, start, passable);
    CellIndex best_far{-1, -1}, best_near{-1, -1};
    float d_far = INFINITY, d_near = INFINITY;
    for (int y = 0; y < m.height(); ++y) {
      for (int x = 0; x < m.width(); ++x) {
        const float d = field[m.index(x, y)];
        if (!std::isfinite(d) || !isFrontier(m, x, y) || blacklisted(m.cellToWorld(x, y))) continue;
        const bool near = distance(m.cellToWorld(x, y), req.robot.position()) < 0.3;
        if (near && d < d_near) d_near = d, best_near = {x, y};
        if (!near && d < d_far) d_far = d, best_far = {x, y};
      }
    }
    const CellIndex goal = std::isfinite(d_far) ? best_far : best_near;
    if (!m.inBounds(goal)) {
      plan.status = PlanStatus::Done;
      plan.reason = "no reachable frontier";
      return plan;
    }
    const GridPath p = pathFromDistanceField(m, field, goal, passable);
    plan.status = PlanStatus::Goal;
    plan.goal = m.cellToWorld(goal);
    plan.path = toWorld(m, shortcutPath(p.cells, passable));
    return plan;
  }

 private:
  static bool isFrontier(const OccupancyGrid& m, int x, int y) {
    if (m(x, y) != CellState::Free) return false;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (m.isUnknown(x + dx, y + dy)) return true;
    return false;
  }
  bool blacklisted(Point2 p) const {
    for (const Point2& b : blacklist_)
      if (distance(p, b) < 0.25) return true;
    return false;
  }
  static CellIndex nearestPassable(CellIndex c, const Passable& passable) {
    for (int r = 0; r <= 6; ++r)
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx)
          if (std::max(std::abs(dx), std::abs(dy)) == r && passable(c.x + dx, c.y + dy)) return {c.x + dx, c.y + dy};
    return {-1, -1};
  }

  double clearance_m_;
  std::vector<Point2> blacklist_;
};

// A scripted planner: returns `plan` every call, counts calls and failures.
class ScriptedPlanner : public ExplorationPlanner {
 public:
  explicit ScriptedPlanner(Plan p) : plan_(std::move(p)) {}
  std::string_view name() const override { return "scripted"; }
  Plan plan(const PlanRequest&) override {
    ++calls;
    if (!failures.empty() && stuck_after_failure) {
      Plan s;
      s.status = PlanStatus::Stuck;
      s.reason = "gave up";
      return s;
    }
    return plan_;
  }
  void reportFailure(Point2 goal, const std::string& /*reason*/) override { failures.push_back(goal); }
  void reset() override { failures.clear(); }
  int calls = 0;
  bool stuck_after_failure = false;
  std::vector<Point2> failures;

 private:
  Plan plan_;
};

// 4 m × 4 m room with a 1 m box in the middle and a 2 m wall stub from the left at y = 3 m.
OccupancyGrid room() {
  OccupancyGrid g = test::boxWorld(80, 80);
  test::fillRect(g, 30, 30, 50, 50, CellState::Occupied);
  test::fillRect(g, 0, 60, 40, 62, CellState::Occupied);
  return g;
}

SimParams roomParams() {
  SimParams p;
  p.episode.time_limit_s = 400.0;
  p.episode.seed = 5;
  return p;
}

TEST(Episode, TestPlannerExploresAHandmadeRoom) {
  const OccupancyGrid gt = room();
  TestFrontierPlanner planner(0.105 + 0.05);
  std::vector<double> progress_t;
  const EpisodeResult r = runEpisode(gt, {0.6, 0.6, 0.0}, planner, roomParams(), {"room", ""},
                                     [&](double t, double) { progress_t.push_back(t); });
  const Metrics& m = r.metrics;
  std::printf("room: time %.1f s, distance %.2f m, coverage %.4f, replans %d, reachable %zu\n", m.exploration_time_s,
              m.distance_m, m.coverage, m.replans, m.reachable_free_cells);
  EXPECT_EQ(m.end_reason, EndReason::CoverageReached) << m.end_detail;
  EXPECT_TRUE(m.success);
  EXPECT_EQ(m.collisions, 0);
  EXPECT_GE(m.coverage, 0.95);
  EXPECT_LT(m.exploration_time_s, 400.0);
  EXPECT_EQ(m.planner, "test-frontier");
  EXPECT_EQ(m.map, "room");
  EXPECT_GT(m.replans, 1);
  EXPECT_GT(m.distance_m, 1.0);
  EXPECT_LE(m.average_speed_mps, 0.3 + 1e-12);
  EXPECT_NEAR(m.average_speed_mps, m.distance_m / m.exploration_time_s, 1e-12);
  EXPECT_GE(m.planning_ms.max, m.planning_ms.p95);
  EXPECT_GE(m.planning_ms.p95, m.planning_ms.median);
  // One trajectory sample per 0.1 s step, one coverage sample and progress call per second.
  ASSERT_EQ(m.trajectory.size(), static_cast<std::size_t>(std::lround(m.exploration_time_s / 0.1)) + 1);
  for (std::size_t i = 0; i < m.trajectory.size(); ++i) EXPECT_NEAR(m.trajectory[i].t, 0.1 * i, 1e-9);
  // The curve: one point per progress call (every second), plus the end if it fell between two.
  ASSERT_GE(m.coverage_curve.size(), progress_t.size());
  ASSERT_LE(m.coverage_curve.size(), progress_t.size() + 1);
  for (std::size_t i = 0; i < progress_t.size(); ++i) {
    EXPECT_NEAR(m.coverage_curve[i].first, 1.0 * i, 1e-9);
    EXPECT_EQ(progress_t[i], m.coverage_curve[i].first);
  }
  EXPECT_EQ(m.coverage_curve.back().first, m.exploration_time_s);
  EXPECT_EQ(m.coverage_curve.back().second, m.coverage);
  // Coverage is recomputable from the final map.
  const auto reach = reachableFreeCells(gt, {0.6, 0.6}, 0.105);
  std::size_t total = 0, covered = 0;
  for (std::size_t i = 0; i < gt.size(); ++i) {
    total += reach[i];
    covered += reach[i] && r.explored[i] == CellState::Free;
  }
  EXPECT_EQ(total, m.reachable_free_cells);
  EXPECT_DOUBLE_EQ(m.coverage, static_cast<double>(covered) / static_cast<double>(total));
  for (const auto& s : m.trajectory) EXPECT_FALSE(collides(gt, {s.x, s.y}, 0.105));
  // The motion breakdown covers every step of the exploration.
  ASSERT_TRUE(m.motion.has_value());
  EXPECT_NEAR(m.motion->turning_in_place_s + m.motion->stopped_s + m.motion->moving_s, m.exploration_time_s, 1e-6);
  EXPECT_LE(m.motion->slow_s, m.motion->moving_s);
  EXPECT_GT(m.motion->rotation_rad, 0.0);
}

TEST(Episode, ABoundaryLimitsCoverageAndExplorationToItsInside) {
  // Two 4 m x 4 m rooms side by side, a 0.8 m door between them; the boundary is the left room.
  OccupancyGrid gt = test::boxWorld(160, 80);
  test::fillRect(gt, 79, 0, 81, 80, CellState::Occupied);
  test::fillRect(gt, 79, 32, 81, 48, CellState::Free);
  SimParams p = roomParams();
  const Pose2 start{0.6, 0.6, 0.0};
  TestFrontierPlanner everywhere(0.105 + 0.05);
  const Metrics all = runEpisode(gt, start, everywhere, p, {"rooms", ""}).metrics;
  p.episode.boundary = {{0.0, 0.0}, {4.0, 0.0}, {4.0, 4.0}, {0.0, 4.0}};
  planner::BoundedPlanner inside(std::make_unique<TestFrontierPlanner>(0.105 + 0.05), p.episode.boundary);
  const EpisodeResult r = runEpisode(gt, start, inside, p, {"rooms", ""});
  const Metrics& m = r.metrics;
  ASSERT_EQ(all.end_reason, EndReason::CoverageReached) << all.end_detail;
  ASSERT_EQ(m.end_reason, EndReason::CoverageReached) << m.end_detail;
  // The target counts the reachable free cells of the left room only (their centres x < 4 m).
  const std::vector<std::uint8_t> reach = reachableFreeCells(gt, start.position(), 0.105);
  const std::vector<std::uint8_t> in = polygonCells(gt, p.episode.boundary);
  std::size_t total = 0;
  for (std::size_t i = 0; i < gt.size(); ++i) total += reach[i] && in[i];
  EXPECT_EQ(m.reachable_free_cells, total);
  EXPECT_LT(2 * m.reachable_free_cells, all.reachable_free_cells + 200);
  EXPECT_LT(m.exploration_time_s, all.exploration_time_s);
  // No goal beyond the door: the robot never gets past it.
  for (const auto& s : m.trajectory) EXPECT_LT(s.x, 4.3);
}

TEST(MotionBreakdownTest, StepsByHand) {
  // 0.1 s steps, "slow" below 0.15 m/s: 3 cm straight (0.3 m/s: moving), a 0.03 rad turn without
  // moving (in place), a step that neither moves nor turns (stopped), 1 cm with a 0.005 rad turn
  // (0.1 m/s turning at 0.05 rad/s: moving, slow), 2 mm with a 0.05 rad turn (in place), 1 cm
  // with a 0.02 rad turn (0.1 m/s turning at 0.2 rad/s: in place); the last step is after until_t.
  const std::vector<TrajectorySample> traj{{0.0, 0.0, 0.0, 0.0},     {0.1, 0.03, 0.0, 0.0},   {0.2, 0.03, 0.0, 0.03},
                                           {0.3, 0.03, 0.0, 0.03},   {0.4, 0.04, 0.0, 0.035}, {0.5, 0.042, 0.0, 0.085},
                                           {0.6, 0.052, 0.0, 0.105}, {0.7, 0.5, 0.0, 3.0}};
  const MotionBreakdown b = motionBreakdown(traj, 0.6, 0.15);
  EXPECT_NEAR(b.moving_s, 0.2, 1e-12);
  EXPECT_NEAR(b.slow_s, 0.1, 1e-12);
  EXPECT_NEAR(b.turning_in_place_s, 0.3, 1e-12);
  EXPECT_NEAR(b.stopped_s, 0.1, 1e-12);
  EXPECT_NEAR(b.rotation_rad, 0.105, 1e-12);
  // Heading changes wrap: from 3.1 to -3.1 is 0.083 rad, not 6.2.
  const MotionBreakdown w = motionBreakdown({{0.0, 0.0, 0.0, 3.1}, {0.1, 0.0, 0.0, -3.1}}, 1.0, 0.15);
  EXPECT_NEAR(w.rotation_rad, 2.0 * M_PI - 6.2, 1e-9);
  EXPECT_EQ(motionBreakdown({}, 1.0, 0.15).moving_s, 0.0);
}

TEST(Episode, SameSeedGivesTheSameTrajectoryBitForBit) {
  const OccupancyGrid gt = room();
  SimParams p = roomParams();
  p.episode.time_limit_s = 60.0;
  TestFrontierPlanner a(0.155), b(0.155), c(0.155);
  const EpisodeResult ra = runEpisode(gt, {0.6, 0.6, 0.0}, a, p);
  const EpisodeResult rb = runEpisode(gt, {0.6, 0.6, 0.0}, b, p);
  ASSERT_EQ(ra.metrics.trajectory.size(), rb.metrics.trajectory.size());
  for (std::size_t i = 0; i < ra.metrics.trajectory.size(); ++i) {
    const auto& u = ra.metrics.trajectory[i];
    const auto& v = rb.metrics.trajectory[i];
    ASSERT_TRUE(u.t == v.t && u.x == v.x && u.y == v.y && u.yaw == v.yaw) << "step " << i;
  }
  EXPECT_EQ(ra.explored, rb.explored);
  EXPECT_EQ(ra.metrics.coverage_curve, rb.metrics.coverage_curve);
  p.episode.seed = 6;  // another seed: other noise, another map
  const EpisodeResult rc = runEpisode(gt, {0.6, 0.6, 0.0}, c, p);
  EXPECT_NE(ra.explored, rc.explored);
}

TEST(Episode, CollisionStopsTheRobotAndFailsTheEpisode) {
  OccupancyGrid gt = test::boxWorld(80, 40);
  test::fillRect(gt, 39, 1, 40, 39, CellState::Occupied);  // a wall from x = 1.95 to 2.0 m
  Plan p;
  p.status = PlanStatus::Goal;
  p.goal = {2.5, 1.0};
  p.path = {{1.0, 1.0}, {2.5, 1.0}};  // straight through the right wall
  ScriptedPlanner planner(p);
  SimParams params;
  params.episode.time_limit_s = 30.0;
  // A lidar so noisy that its beams reach past the wall, and a mapper that takes the wall for free
  // space (a hit adds almost nothing): the follower, which only knows the explored map, drives
  // into the wall.
  params.lidar.noise_sigma_m = 0.3;
  params.mapper.logodds_hit = 0.01;
  params.mapper.occupied_threshold = 3.0;
  const EpisodeResult r = runEpisode(gt, {1.0, 1.0, 0.0}, planner, params);
  const Metrics& m = r.metrics;
  EXPECT_EQ(m.end_reason, EndReason::Collision);
  EXPECT_EQ(m.collisions, 1);
  EXPECT_FALSE(m.success);
  const auto& last = m.trajectory.back();
  EXPECT_FALSE(collides(gt, {last.x, last.y}, 0.105));
  EXPECT_GT(last.x, 1.95 - 0.105 - 0.031);  // stopped within one step of the wall
  EXPECT_LT(m.exploration_time_s, 30.0);
}

TEST(Episode, MapAwareFollowerStopsShortOfASeenWallOnABadPath) {
  // The same path through the wall with the default (map-aware) follower: the robot stops at the
  // wall it has seen instead of hitting it, and the blocked path is reported.
  const OccupancyGrid gt = test::boxWorld(40, 40);
  Plan p;
  p.status = PlanStatus::Goal;
  p.goal = {2.5, 1.0};
  p.path = {{1.0, 1.0}, {2.5, 1.0}};
  ScriptedPlanner planner(p);
  SimParams params;
  params.episode.time_limit_s = 30.0;
  const EpisodeResult r = runEpisode(gt, {1.0, 1.0, 0.0}, planner, params);
  EXPECT_EQ(r.metrics.collisions, 0);
  EXPECT_EQ(r.metrics.end_reason, EndReason::TimeLimit);
  EXPECT_FALSE(planner.failures.empty());
  const auto& last = r.metrics.trajectory.back();
  // It did drive up to the wall: to its clearance, less the shortest carrot it checks.
  EXPECT_GT(last.x, 1.95 - 0.105 - 0.05 - 0.1);
  EXPECT_FALSE(collides(gt, {last.x, last.y}, 0.105));
}

TEST(Episode, PlannerDoneOrStuckEndsTheEpisode) {
  const OccupancyGrid gt = test::boxWorld(40, 40);
  Plan done;
  done.status = PlanStatus::Done;
  done.reason = "nothing left";
  ScriptedPlanner pd(done);
  const EpisodeResult rd = runEpisode(gt, {1.0, 1.0, 0.0}, pd, SimParams{});
  EXPECT_EQ(rd.metrics.end_reason, EndReason::NoFrontier);
  EXPECT_EQ(rd.metrics.end_detail, "nothing left");
  EXPECT_EQ(rd.metrics.replans, 1);
  EXPECT_EQ(rd.metrics.exploration_time_s, 0.0);
  EXPECT_FALSE(rd.metrics.success);  // one 270° scan does not cover the box

  Plan stuck;
  stuck.status = PlanStatus::Stuck;
  stuck.reason = "frontiers unreachable";
  stuck.unreachable_frontiers = {{0.3, 0.4}, {1.5, 1.6}};
  ScriptedPlanner ps(stuck);
  const EpisodeResult rs = runEpisode(gt, {1.0, 1.0, 0.0}, ps, SimParams{});
  EXPECT_EQ(rs.metrics.end_reason, EndReason::Stuck);
  EXPECT_EQ(rs.metrics.unreachable_frontiers, stuck.unreachable_frontiers);
  EXPECT_EQ(rs.metrics.end_detail, "frontiers unreachable");
}

TEST(Episode, NoProgressReportsFailureEveryWindowAndTimeLimitEnds) {
  const OccupancyGrid gt = test::boxWorld(40, 40);
  Plan p;
  p.status = PlanStatus::Goal;
  p.goal = {1.8, 1.8};
  p.path = {{1.0, 1.0}};  // a path that ends where the robot stands: it never moves
  ScriptedPlanner planner(p);
  SimParams params;
  params.episode.time_limit_s = 25.0;
  params.episode.coverage_target = 1.0;
  const EpisodeResult r = runEpisode(gt, {1.0, 1.0, 0.0}, planner, params);
  EXPECT_EQ(r.metrics.end_reason, EndReason::TimeLimit);
  EXPECT_DOUBLE_EQ(r.metrics.exploration_time_s, 25.0);
  ASSERT_EQ(planner.failures.size(), 2u);  // at 10 s and 20 s
  EXPECT_EQ(planner.failures[0], p.goal);
  EXPECT_EQ(r.metrics.coverage_curve.size(), 26u);  // t = 0 .. 25 s
  EXPECT_EQ(r.metrics.distance_m, 0.0);
}

// A planner whose goal flips between two points every call, as two frontiers of nearly equal
// cost can make a planner do; each plan's path starts where the robot stands.
class FlippingPlanner : public ExplorationPlanner {
 public:
  FlippingPlanner(Point2 a, Point2 b) : a_(a), b_(b) {}
  std::string_view name() const override { return "flipping"; }
  Plan plan(const PlanRequest& req) override {
    Plan p;
    p.status = PlanStatus::Goal;
    p.goal = (calls++ % 2 == 0) ? a_ : b_;
    p.path = {req.robot.position(), p.goal};
    return p;
  }
  void reportFailure(Point2 goal, const std::string& /*reason*/) override { failures.push_back(goal); }
  void reset() override { failures.clear(); }
  int calls = 0;
  std::vector<Point2> failures;

 private:
  Point2 a_, b_;
};

// A 10 m × 0.4 m corridor along x: too narrow for the robot to turn on an arc, too long for the
// lidar to see all of it from one end.
OccupancyGrid corridor() {
  return test::boxWorld(200, 10);
}

TEST(Episode, GoalsThatFlipEveryCycleDoNotHideARobotRockingOnTheSpot) {
  // Facing the side wall, the robot turns towards the east goal for a cycle, then towards the
  // west one: it rocks by 0.3 rad and never leaves its cell. The watch must still fire.
  FlippingPlanner planner({2.5, 0.25}, {0.5, 0.25});
  SimParams params;
  params.episode.time_limit_s = 25.0;
  params.episode.coverage_target = 1.0;
  const EpisodeResult r = runEpisode(corridor(), {1.5, 0.25, M_PI / 2}, planner, params);
  EXPECT_EQ(r.metrics.end_reason, EndReason::TimeLimit);
  EXPECT_LT(r.metrics.distance_m, 0.05);
  EXPECT_EQ(planner.failures.size(), 2u);  // at 10 s and 20 s
}

TEST(Episode, TurningOnTheSpotTowardsAGoalBehindIsProgress) {
  // At the corridor's east end, facing the wall, with the goal 2 m behind, a robot that turns at
  // 0.15 rad/s spends longer than the 10 s window turning on the spot (to the follower's 1.1 rad
  // exit bound: 13.6 s), then drives.
  Plan p;
  p.status = PlanStatus::Goal;
  p.goal = {7.5, 0.25};
  p.path = {{9.6, 0.25}, p.goal};
  ScriptedPlanner planner(p);
  SimParams params;
  params.episode.time_limit_s = 25.0;
  params.episode.coverage_target = 1.0;
  params.robot.omega_max_radps = 0.15;
  const EpisodeResult r = runEpisode(corridor(), {9.6, 0.25, 0.0}, planner, params);
  EXPECT_EQ(r.metrics.end_reason, EndReason::TimeLimit);
  ASSERT_TRUE(r.metrics.motion.has_value());
  EXPECT_GT(r.metrics.motion->turning_in_place_s, 12.0);
  EXPECT_GT(r.metrics.distance_m, 0.5);
  EXPECT_TRUE(planner.failures.empty());
}

// A planner whose goal moves by `step` at every call, along y from `first`, with a path that
// detours through (first.x - 1.5, 1.7): the simulator's own path cuts it short.
class DriftingGoalPlanner : public ExplorationPlanner {
 public:
  DriftingGoalPlanner(Point2 first, double step) : first_(first), step_(step) {}
  std::string_view name() const override { return "drifting"; }
  Plan plan(const PlanRequest& req) override {
    Plan p;
    p.status = PlanStatus::Goal;
    p.goal = {first_.x, first_.y + step_ * static_cast<double>(calls++)};
    p.path = {req.robot.position(), {req.robot.position().x, 1.7}, {p.goal.x, 1.7}, p.goal};
    return p;
  }
  void reportFailure(Point2 /*goal*/, const std::string& /*reason*/) override {}
  void reset() override {}
  int calls = 0;

 private:
  Point2 first_;
  double step_;
};

struct OwnPathRun {
  EpisodeResult r;
  double max_y = 0.0;
};

OwnPathRun ownPathRun(Navigation navigation, double step) {
  // 4 m × 2 m, the robot at (0.5, 1.0) facing the first goal 2.6 m away: all of the straight way
  // is in view from the start, and every goal keeps the clearance of the own path off the walls.
  DriftingGoalPlanner planner({3.0, 0.4}, step);
  SimParams params;
  params.episode.time_limit_s = 6.0;
  params.episode.coverage_target = 1.0;
  params.episode.navigation = navigation;
  OwnPathRun out{runEpisode(test::boxWorld(80, 40), {0.5, 1.0, 0.0}, planner, params)};
  for (const TrajectorySample& s : out.r.metrics.trajectory) out.max_y = std::max(out.max_y, s.y);
  return out;
}

TEST(Episode, OwnPathNavigationDrivesTheSimulatorsPathAndKeepsItForTheSameGoal) {
  const OwnPathRun planner_path = ownPathRun(Navigation::PlannerPath, 0.0);
  EXPECT_GT(planner_path.max_y, 1.3) << "the planner's detour is driven";
  EXPECT_EQ(planner_path.r.metrics.own_paths, 0);
  const OwnPathRun own = ownPathRun(Navigation::OwnPath, 0.0);
  EXPECT_LT(own.max_y, 1.1) << "the simulator's straight path is driven";
  EXPECT_EQ(own.r.metrics.replans, 6);
  EXPECT_EQ(own.r.metrics.own_paths, 1) << "one goal, one path";
  // A goal that moves 0.1 m per plan is the same goal until it has moved 0.25 m from the one the
  // path was planned to: a new path every third plan.
  const OwnPathRun drifting = ownPathRun(Navigation::OwnPath, 0.1);
  EXPECT_EQ(drifting.r.metrics.replans, 6);
  EXPECT_EQ(drifting.r.metrics.own_paths, 2);
  // A goal that moves 0.26 m per plan is a new goal at every plan.
  const OwnPathRun moving = ownPathRun(Navigation::OwnPath, 0.26);
  EXPECT_EQ(moving.r.metrics.replans, 6);
  EXPECT_EQ(moving.r.metrics.own_paths, 6);
}

TEST(Episode, PathThroughASeenObstacleIsReportedBlocked) {
  OccupancyGrid gt = test::boxWorld(80, 40);                // 4 m × 2 m
  test::fillRect(gt, 40, 10, 44, 30, CellState::Occupied);  // pillar at x ∈ [2.0, 2.2)
  Plan p;
  p.status = PlanStatus::Goal;
  p.goal = {3.0, 1.0};
  p.path = {{0.5, 1.0}, {3.0, 1.0}};
  ScriptedPlanner planner(p);
  planner.stuck_after_failure = true;
  const EpisodeResult r = runEpisode(gt, {0.5, 1.0, 0.0}, planner, SimParams{});
  EXPECT_EQ(r.metrics.end_reason, EndReason::Stuck);
  EXPECT_EQ(r.metrics.collisions, 0);
  ASSERT_EQ(planner.failures.size(), 1u);
  EXPECT_EQ(planner.failures[0], p.goal);
  EXPECT_LT(r.metrics.exploration_time_s, 1.0);  // reported right after the first plan
}

// Returns one plan every call and records the heading each request carried.
class HeadingRecorder : public ExplorationPlanner {
 public:
  explicit HeadingRecorder(Plan p) : plan_(std::move(p)) {}
  std::string_view name() const override { return "heading-recorder"; }
  Plan plan(const PlanRequest& req) override {
    yaws.push_back(req.robot.yaw);
    return plan_;
  }
  void reportFailure(Point2, const std::string&) override {}
  void reset() override {}
  std::vector<double> yaws;

 private:
  Plan plan_;
};

TEST(Episode, ARobotBackingUpTellsThePlannerTheHeadingOfItsBack) {
  // A goal 2.5 m behind the robot in a 4 m corridor. With reverse (and a full-circle lidar) it
  // backs there: its own heading stays 0 while every request after the first says π, the way it
  // travels. Forwards only it turns round, and the requests say what its heading says.
  Plan p;
  p.status = PlanStatus::Goal;
  p.goal = {0.5, 1.0};
  p.path = {{3.0, 1.0}, {0.5, 1.0}};
  SimParams params;
  params.lidar.fov_rad = 2.0 * M_PI;
  params.follower.reverse = true;
  params.episode.time_limit_s = 12.0;
  params.episode.coverage_target = 1.0;  // the corridor is not "explored" before the drive
  params.lidar.range_max_m = 1.0;
  HeadingRecorder backing(p);
  const EpisodeResult r = runEpisode(test::boxWorld(80, 40), {3.0, 1.0, 0.0}, backing, params);
  const TrajectorySample& end = r.metrics.trajectory.back();
  EXPECT_LT(distance({end.x, end.y}, p.goal), 0.15);
  for (const TrajectorySample& s : r.metrics.trajectory) ASSERT_NEAR(s.yaw, 0.0, 1e-6) << "t " << s.t;
  ASSERT_GE(backing.yaws.size(), 3u);
  EXPECT_NEAR(backing.yaws.front(), 0.0, 1e-9);  // at rest, before the follower chose an end
  for (std::size_t k = 1; k < backing.yaws.size(); ++k) EXPECT_NEAR(std::abs(backing.yaws[k]), M_PI, 1e-6) << k;
  params.follower.reverse = false;
  HeadingRecorder turning(p);
  const EpisodeResult f = runEpisode(test::boxWorld(80, 40), {3.0, 1.0, 0.0}, turning, params);
  EXPECT_GT(std::abs(f.metrics.trajectory.back().yaw), 2.0);
  for (const double yaw : turning.yaws) {
    const bool driven = std::any_of(f.metrics.trajectory.begin(), f.metrics.trajectory.end(),
                                    [&](const TrajectorySample& s) { return s.yaw == yaw; });
    EXPECT_TRUE(driven) << "a request heading " << yaw << " that the robot never had";
  }
  EXPECT_GT(std::abs(turning.yaws.back()), 2.0);
}

TEST(Episode, ReturnHomeDrivesBackToTheStart) {
  const OccupancyGrid gt = room();
  TestFrontierPlanner planner(0.155);
  SimParams p = roomParams();
  p.episode.return_home = true;
  const EpisodeResult r = runEpisode(gt, {0.6, 0.6, 0.0}, planner, p);
  const Metrics& m = r.metrics;
  ASSERT_EQ(m.end_reason, EndReason::CoverageReached);
  EXPECT_TRUE(m.return_home.attempted);
  EXPECT_TRUE(m.return_home.reached) << m.return_home.failure;
  EXPECT_GT(m.return_home.time_s, 0.0);
  const auto& last = m.trajectory.back();
  EXPECT_LT(distance({last.x, last.y}, {0.6, 0.6}), p.follower.goal_tolerance_m);
  EXPECT_NEAR(last.t, m.exploration_time_s + m.return_home.time_s, 1e-9);
  EXPECT_EQ(m.collisions, 0);
}

TEST(Episode, RejectsBadStartsAndParams) {
  const OccupancyGrid gt = test::boxWorld(40, 40);
  Plan done;
  ScriptedPlanner planner(done);
  EXPECT_THROW(runEpisode(gt, {5.0, 1.0, 0.0}, planner, SimParams{}), InvalidParamsError);  // outside
  EXPECT_THROW(runEpisode(gt, {0.1, 1.0, 0.0}, planner, SimParams{}), InvalidParamsError);  // in the wall
  EXPECT_THROW(runEpisode(gt, {NAN, 1.0, 0.0}, planner, SimParams{}), InvalidParamsError);
  SimParams bad;
  bad.episode.coverage_target = 1.5;
  EXPECT_THROW(runEpisode(gt, {1.0, 1.0, 0.0}, planner, bad), InvalidParamsError);
}

}  // namespace
}  // namespace gvdtg::sim
