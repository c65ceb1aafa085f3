// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/sim/path_follower.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "gvdtg/common/error.hpp"
#include "gvdtg/grid/footprint.hpp"
#include "gvdtg/grid/grid_algorithms.hpp"
#include "gvdtg/grid/occupancy_grid.hpp"
#include "gvdtg/sim/world.hpp"

namespace gvdtg::sim {
namespace {

constexpr double kDt = 0.1;

OccupancyGrid freeBox(int w, int h) {
  OccupancyGrid g(w, h, 0.05);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) g(x, y) = CellState::Free;
  }
  return g;
}

void fill(OccupancyGrid& g, int x0, int y0, int x1, int y1, CellState s) {
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) g(x, y) = s;
  }
}

// One drive of `f` from `pose` until reached or `max_s`, with what the tests look at.
struct Drive {
  bool reached = false;
  double time_s = 0.0;
  double in_place_s = 0.0;  // steps with v = 0 and ω != 0
  double max_abs_omega = 0.0;
  double max_v = 0.0;
  Pose2 end;
  std::vector<Pose2> poses;  // every step's end and midpoint
  std::vector<Twist> commands;
  std::vector<double> margins;
};
Drive drive(PathFollower& f, Pose2 pose, double max_s = 120.0) {
  Drive r;
  for (; r.time_s < max_s && !f.reached(); r.time_s += kDt) {
    const Twist c = f.command(pose, kDt);
    if (f.reached()) break;
    EXPECT_GE(f.backward() ? -c.v : c.v, 0.0);  // the sign says which end leads
    r.max_v = std::max(r.max_v, std::abs(c.v));
    r.max_abs_omega = std::max(r.max_abs_omega, std::abs(c.omega));
    if (c.v == 0.0 && c.omega != 0.0) r.in_place_s += kDt;
    r.poses.push_back(integrateUnicycle(pose, c.v, c.omega, 0.5 * kDt));
    pose = integrateUnicycle(pose, c.v, c.omega, kDt);
    r.poses.push_back(pose);
    r.commands.push_back(c);
    r.margins.push_back(f.lastMargin());
  }
  r.reached = f.reached();
  r.end = pose;
  return r;
}

bool occupiedWithin(const OccupancyGrid& map, Point2 p, double radius) {
  return diskOverlaps(map, p, radius,
                      [&](int x, int y) { return map.inBounds(x, y) && map(x, y) == CellState::Occupied; });
}
bool unknownWithin(const OccupancyGrid& map, Point2 p, double radius) {
  return diskOverlaps(map, p, radius, [&](int x, int y) { return !map.inBounds(x, y) || map.isUnknown(x, y); });
}

TEST(PathFollower, StraightPathAtFullSpeedAtOnceOrAfterTheAccelerationRamp) {
  PathFollower f(RobotParams{}, FollowerParams{});
  f.setPath({{0.0, 0.0}, {3.0, 0.0}});
  const Twist c = f.command({0.0, 0.0, 0.0});
  EXPECT_DOUBLE_EQ(c.v, 0.3);
  EXPECT_NEAR(c.omega, 0.0, 1e-12);
  // With 0.5 m/s² the speed grows by 0.05 m/s per 0.1 s step: v_max after 6 steps, then stays.
  FollowerParams limited;
  limited.max_accel_mps2 = 0.5;
  PathFollower g(RobotParams{}, limited);
  g.setPath({{0.0, 0.0}, {3.0, 0.0}});
  Pose2 pose{0.0, 0.0, 0.0};
  for (int k = 1; k <= 20; ++k) {
    const Twist s = g.command(pose, kDt);
    EXPECT_NEAR(s.v, std::min(0.3, 0.05 * k), 1e-12) << "step " << k;
    pose = integrateUnicycle(pose, s.v, s.omega, kDt);
  }
  // The lookahead grew with the speed: v_max · lookahead_time_s, within the bounds.
  EXPECT_DOUBLE_EQ(g.lookahead(),
                   std::clamp(0.3 * limited.lookahead_time_s, limited.min_lookahead_m, limited.max_lookahead_m));
}

TEST(PathFollower, TurnsInPlaceOnlyAboveTheHeadingErrorBound) {
  const FollowerParams params;
  PathFollower f(RobotParams{}, params);
  f.setPath({{0.0, 0.0}, {2.0, 0.0}});
  // Error −π/2, above the bound: the turn at ω_max on the widest arc that keeps the carrot (at the
  // lookahead L of a robot at rest) outside the turning circle, r = 0.9 · L / 2.
  const Twist side = f.command({0.0, 0.0, M_PI / 2});
  EXPECT_NEAR(side.v, 0.3 * 0.9 * params.min_lookahead_m / 2.0, 1e-9);
  EXPECT_DOUBLE_EQ(side.omega, -0.3);
  // Without turn arcs: on the spot.
  FollowerParams spot = params;
  spot.turn_arc_radius_m = 0.0;
  PathFollower h(RobotParams{}, spot);
  h.setPath({{0.0, 0.0}, {2.0, 0.0}});
  const Twist in_place = h.command({0.0, 0.0, M_PI / 2});
  EXPECT_DOUBLE_EQ(in_place.v, 0.0);
  EXPECT_DOUBLE_EQ(in_place.omega, -0.3);
  PathFollower g(RobotParams{}, params);
  g.setPath({{0.0, 0.0}, {2.0, 0.0}});
  const Twist c = g.command({0.0, 0.0, 0.6});  // error −0.6 rad, below it: turns while driving
  EXPECT_GT(c.v, 0.0);
  EXPECT_LT(c.omega, 0.0);
  // Turning while driving at this error: κ = 2 sin(0.6) / L at the lookahead of a robot at rest,
  // so the turn-rate limit sets v = ω_max / κ.
  const double L = params.min_lookahead_m;
  EXPECT_NEAR(c.v, 0.3 / (2.0 * std::sin(0.6) / L), 1e-9);
  // A replan in the same direction does not stop the robot.
  g.setPath({{0.0, 0.0}, {2.5, 0.0}});
  EXPECT_GT(g.command({0.0, 0.0, 0.6}).v, 0.0);
}

TEST(PathFollower, RoundsARightAngleCornerWithoutTurningInPlace) {
  // From rest on the first leg, the carrots around a 90° corner never lie more than the bound off
  // the heading: the robot turns while driving, within the turn-rate limit.
  PathFollower f(RobotParams{}, FollowerParams{});
  f.setPath({{0.0, 0.0}, {2.0, 0.0}, {2.0, 2.0}});
  const Drive r = drive(f, {0.0, 0.0, 0.0});
  ASSERT_TRUE(r.reached);
  EXPECT_EQ(r.in_place_s, 0.0);
  EXPECT_LE(r.max_abs_omega, 0.3 + 1e-12);
  // Faster than stopping at the corner to turn (4 m at 0.3 m/s plus π/2 at 0.3 rad/s).
  EXPECT_LT(r.time_s, 4.0 / 0.3 + (M_PI / 2) / 0.3);
}

TEST(PathFollower, ApproachesTheGoalWithinToleranceWithoutOvershoot) {
  const FollowerParams params;
  PathFollower f(RobotParams{}, params);
  f.setPath({{0.0, 0.0}, {2.0, 0.0}});
  const Drive r = drive(f, {0.0, 0.0, 0.0});
  ASSERT_TRUE(r.reached);
  EXPECT_LT(distance(r.end.position(), {2.0, 0.0}), params.goal_tolerance_m);
  for (const Pose2& q : r.poses) EXPECT_LE(q.x, 2.0);
  // Within the approach distance the speed falls with the distance left (floored).
  const Twist last = r.commands.back();
  EXPECT_LT(last.v, 0.3 * (params.goal_tolerance_m + 0.03) / params.approach_distance_m + 1e-9);
  EXPECT_GE(last.v, params.approach_min_speed_mps - 1e-12);
  for (std::size_t k = 1; k < r.commands.size(); ++k) {
    if (2.0 - r.poses[2 * k - 1].x < params.approach_distance_m)
      EXPECT_LE(r.commands[k].v, r.commands[k - 1].v + 1e-12);
  }
  EXPECT_EQ(f.command(r.end).v, 0.0);  // reached: no command any more
}

TEST(PathFollower, CurvatureRegulationSlowsOnATightArc) {
  // A circle of radius R = 0.5 m as a fine polyline, the robot on it and tangent: the carrot lies
  // on the circle, so κ = 2 sin e / d = 1 / R exactly, and below min_turn_radius_m the speed is
  // v_max · R / min_turn_radius_m. A fast-turning robot, so that the turn-rate limit is not what binds.
  RobotParams robot;
  robot.omega_max_radps = 3.0;
  const FollowerParams params;
  const double R = 0.5;
  std::vector<Point2> arc;
  for (int k = 0; k <= 600; ++k) {
    const double a = -M_PI / 2 + k * (1.5 * M_PI / 600);
    arc.push_back({R * std::cos(a), R + R * std::sin(a)});
  }
  PathFollower f(robot, params);
  f.setPath(arc);
  const Twist c = f.command({0.0, 0.0, 0.0});
  EXPECT_NEAR(c.v, 0.3 * R / params.min_turn_radius_m, 1e-3);
  EXPECT_NEAR(c.omega / c.v, 1.0 / R, 2e-3);
  // A straight path from the same pose is driven at v_max.
  PathFollower g(robot, params);
  g.setPath({{0.0, 0.0}, {3.0, 0.0}});
  EXPECT_DOUBLE_EQ(g.command({0.0, 0.0, 0.0}).v, 0.3);
}

TEST(PathFollower, AWallWithinTheSlowClearanceLowersTheSpeed) {
  // A straight path along y = 1 m with a wall whose edge is at y = 1.15 m: the robot disk keeps
  // 0.045 m, below slow_clearance_m = 0.1 m, so v = v_max · 0.045 / slow_clearance_m. Without the
  // wall: v_max.
  FollowerParams params;
  params.slow_clearance_m = 0.1;
  OccupancyGrid room = freeBox(80, 40);
  PathFollower open(RobotParams{}, params);
  open.setMap(&room);
  open.setPath({{0.5, 1.0}, {3.5, 1.0}});
  EXPECT_DOUBLE_EQ(open.command({0.5, 1.0, 0.0}).v, 0.3);
  fill(room, 0, 23, 80, 40, CellState::Occupied);
  PathFollower walled(RobotParams{}, params);
  walled.setMap(&room);
  walled.setPath({{0.5, 1.0}, {3.5, 1.0}});
  const Twist c = walled.command({0.5, 1.0, 0.0});
  EXPECT_NEAR(c.v, 0.3 * 0.045 / params.slow_clearance_m, 0.005);
  // The path keeps only 0.045 m there, so the robot may too: the margin drops to the 1 cm step below.
  EXPECT_DOUBLE_EQ(walled.lastMargin(), 0.04);
}

TEST(PathFollower, ZigzagGridPathAlmostAtFullSpeed) {
  // An 8-connected grid path at 0.05 m: alternating straight and diagonal steps (22.5° overall).
  std::vector<Point2> path{{0.0, 0.0}};
  for (int i = 0; i < 40; ++i) path.push_back(path.back() + Point2{0.05, i % 2 == 0 ? 0.05 : 0.0});
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) length += distance(path[i - 1], path[i]);
  PathFollower f(RobotParams{}, FollowerParams{});
  f.setPath(path);
  const Drive r = drive(f, {0.0, 0.0, std::atan2(1.0, 2.0)});
  ASSERT_TRUE(r.reached);
  EXPECT_LT(r.time_s, length / 0.3 + 1.0) << "length " << length;
}

TEST(PathFollower, NeverExceedsLimitsAndReachesRandomPaths) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coord(0.0, 8.0);
  std::uniform_real_distribution<double> yaw(-M_PI, M_PI);
  std::uniform_int_distribution<int> count(1, 8);
  int reached = 0;
  const int trials = 200;
  for (int trial = 0; trial < trials; ++trial) {
    FollowerParams params;
    params.reverse = trial % 2 == 1;
    PathFollower f(RobotParams{}, params);
    Pose2 pose{coord(rng), coord(rng), yaw(rng)};
    std::vector<Point2> path{pose.position()};
    const int n = count(rng);
    double length = 0.0;
    for (int i = 0; i < n; ++i) {
      path.push_back({coord(rng), coord(rng)});
      length += distance(path[path.size() - 2], path.back());
    }
    f.setPath(path);
    // Generous budget: full speed along the path plus a half turn at every vertex.
    const Drive r = drive(f, pose, length / 0.3 + (n + 1) * M_PI / 0.3 + 10.0);
    EXPECT_LE(r.max_v, 0.3);
    EXPECT_LE(r.max_abs_omega, 0.3);
    if (r.reached) ++reached;
  }
  EXPECT_EQ(reached, trials);
}

// ---- safety against the explored map -------------------------------------------------------------

TEST(PathFollowerMap, KeepsTheClearanceOnRandomMaps) {
  // Random rooms with scattered blocks and unknown patches and grid paths through them that keep
  // more than radius + clearance_m: the robot disk grown by clearance_m never overlaps an Occupied
  // cell and the bare disk never an Unknown one, at any step's end or midpoint; every path is
  // driven to its end, forwards only or (every other trial) with `reverse`.
  const RobotParams robot;
  const FollowerParams params;
  std::mt19937 rng(11);
  int driven = 0;
  for (int trial = 0; trial < 40; ++trial) {
    OccupancyGrid room = freeBox(60, 60);
    std::uniform_int_distribution<int> cell(0, 59);
    for (int k = 0; k < 12; ++k) {
      const int cx = cell(rng), cy = cell(rng);
      fill(room, cx, cy, std::min(60, cx + 3), std::min(60, cy + 3),
           k % 3 == 0 ? CellState::Unknown : CellState::Occupied);
    }
    const std::vector<std::uint8_t> blocked = inflate(room, robot.radius_m + params.clearance_m + 0.03, true);
    std::vector<Point2> path;
    CellIndex c{cell(rng), cell(rng)};
    if (blocked[room.index(c.x, c.y)]) continue;
    path.push_back(room.cellToWorld(c));
    for (int leg = 0; leg < 4; ++leg) {
      const CellIndex n{cell(rng), cell(rng)};
      const GridPath gp = aStar(room, c, n, passableFromMask(room, blocked));
      if (!gp.found()) continue;
      for (std::size_t i = 1; i < gp.cells.size(); ++i) path.push_back(room.cellToWorld(gp.cells[i]));
      c = n;
    }
    if (path.size() < 3) continue;
    FollowerParams mode = params;
    mode.reverse = trial % 2 == 1;
    PathFollower f(robot, mode);
    f.setMap(&room);
    f.setPath(path);
    const Point2 a = path[0], b = path[1];
    const Drive r = drive(f, {a.x, a.y, std::atan2(b.y - a.y, b.x - a.x)}, 200.0);
    for (std::size_t k = 0; k < r.poses.size(); ++k) {
      const Pose2& q = r.poses[k];
      ASSERT_FALSE(occupiedWithin(room, q.position(), robot.radius_m + params.clearance_m - 1e-9))
          << "trial " << trial << " at (" << q.x << ", " << q.y << ") step " << k / 2 << " v " << r.commands[k / 2].v
          << " w " << r.commands[k / 2].omega << " m " << r.margins[k / 2];
      ASSERT_FALSE(unknownWithin(room, q.position(), robot.radius_m)) << "trial " << trial;
    }
    EXPECT_TRUE(r.reached) << "trial " << trial << " not reached in 200 s; end " << r.end.x << " " << r.end.y << " "
                           << r.end.yaw << " last v " << r.commands.back().v << " w " << r.commands.back().omega
                           << " m " << r.margins.back() << " carrot " << f.carrot().x << " " << f.carrot().y << " goal "
                           << path.back().x << " " << path.back().y;
    ++driven;
  }
  EXPECT_GE(driven, 15) << "too few random paths to mean anything";
}

TEST(PathFollowerMap, CutsAnOpenCornerButKeepsTheClearanceAtAWallCorner) {
  // A right-angle path in a free room is rounded at speed; with a wall block filling the inside of
  // the bend up to 0.2 m from the path the arc may not come closer than clearance_m to it.
  const std::vector<Point2> path{{1.0, 1.0}, {2.5, 1.0}, {2.5, 2.5}};
  OccupancyGrid room = freeBox(80, 80);
  PathFollower open(RobotParams{}, FollowerParams{});
  open.setMap(&room);
  open.setPath(path);
  const Drive a = drive(open, {1.0, 1.0, 0.0});
  ASSERT_TRUE(a.reached);
  EXPECT_EQ(a.in_place_s, 0.0);
  fill(room, 0, 24, 46, 80, CellState::Occupied);  // x < 2.3 m, y >= 1.2 m
  PathFollower walled(RobotParams{}, FollowerParams{});
  walled.setMap(&room);
  walled.setPath(path);
  const Drive b = drive(walled, {1.0, 1.0, 0.0});
  ASSERT_TRUE(b.reached);
  for (const Pose2& q : b.poses) ASSERT_FALSE(occupiedWithin(room, q.position(), 0.105 + 0.05 - 1e-9));
  EXPECT_GE(b.time_s, a.time_s);
}

TEST(PathFollowerMap, KeepsThePathsOwnClearanceWhereItIsBelowTheMargin) {
  // A straight leg along y = 1.036 m passes a box whose lower edge is at y = 1.15 m: 0.009 m beyond
  // the radius, legal for a planner but below clearance_m. The robot starts turned 6° towards the
  // box; it may come as close as the path does (the margin drops to 0), but no step puts the bare
  // disk on the box.
  OccupancyGrid room = freeBox(80, 60);
  fill(room, 30, 23, 40, 40, CellState::Occupied);  // 1.5 <= x < 2.0, y >= 1.15
  PathFollower f(RobotParams{}, FollowerParams{});
  f.setMap(&room);
  f.setPath({{1.40, 1.036}, {3.0, 1.036}});
  const Drive r = drive(f, {1.40, 1.036, 6.0 * M_PI / 180.0});
  ASSERT_TRUE(r.reached);
  for (const Pose2& q : r.poses) ASSERT_FALSE(occupiedWithin(room, q.position(), 0.105));
}

TEST(PathFollowerMap, LeavesAHairpinWhoseCornerCutIsBlockedFromAnyHeading) {
  // A route that first doubles back (to a graph node behind the robot) and then passes the robot
  // again, with a small obstacle 0.2 m beside the robot blocking the arc that cuts the hairpin:
  // from some headings the farthest carrot (arc blocked) and the nearest one (heading error above
  // the bound) each handed the turn to the other and the robot rocked on the spot for good. From
  // every start heading it must now drive the route to its end without touching the obstacles.
  OccupancyGrid room = freeBox(60, 60);
  fill(room, 0, 0, 60, 1, CellState::Occupied);
  fill(room, 0, 59, 60, 60, CellState::Occupied);
  fill(room, 0, 0, 1, 60, CellState::Occupied);
  fill(room, 59, 0, 60, 60, CellState::Occupied);
  fill(room, 34, 31, 37, 32, CellState::Occupied);  // the speck: 0.2-0.35 m east, 0.05 m north
  fill(room, 30, 24, 34, 25, CellState::Occupied);  // a short wall 0.3 m south
  const Point2 o{1.525, 1.525};
  const std::vector<Point2> route{
      o, {o.x - 0.44, o.y + 0.22}, {o.x + 0.31, o.y + 0.43}, {o.x + 0.96, o.y - 0.07}, {o.x + 1.3, o.y + 0.62}};
  for (int k = -8; k < 8; ++k) {
    const double yaw = k * M_PI / 8.0 + 0.03;
    PathFollower f(RobotParams{}, FollowerParams{});
    f.setMap(&room);
    f.setPath(route);
    const Drive r = drive(f, {o.x, o.y, yaw}, 60.0);
    EXPECT_TRUE(r.reached) << "start yaw " << yaw << " ended at " << r.end.x << ", " << r.end.y << ", " << r.end.yaw;
    for (const Pose2& q : r.poses) ASSERT_FALSE(occupiedWithin(room, q.position(), 0.105)) << "start yaw " << yaw;
  }
}

TEST(PathFollowerMap, StopsShortOfASeenWallOnAPathThroughIt) {
  // The path runs into a wall: the robot stops before its grown disk reaches it.
  OccupancyGrid room = freeBox(80, 40);
  fill(room, 50, 0, 80, 40, CellState::Occupied);  // x >= 2.5 m
  PathFollower f(RobotParams{}, FollowerParams{});
  f.setMap(&room);
  f.setPath({{1.0, 1.0}, {3.5, 1.0}});
  const Drive r = drive(f, {1.0, 1.0, 0.0}, 20.0);
  EXPECT_FALSE(r.reached);
  for (const Pose2& q : r.poses) ASSERT_FALSE(occupiedWithin(room, q.position(), 0.105 + 0.05 - 1e-9));
  EXPECT_GT(r.end.x, 2.5 - 0.155 - 0.1);  // and it got within the shortest carrots of it
}

TEST(PathFollowerMap, ARobotOnANoisyHitStillStopsShortOfTheWallAhead) {
  // A noisy hit (one Occupied cell) overlaps the robot's disk at (2.2, 1.0), beside it; the path
  // runs into the wall at x >= 2.4 m. The robot may drive off the hit, but its bare disk must not
  // enter the wall: no margin is kept while it overlaps the hit, yet no new Occupied cell is touched.
  OccupancyGrid room = freeBox(80, 40);
  fill(room, 48, 0, 80, 40, CellState::Occupied);  // x >= 2.4 m
  room(44, 21) = CellState::Occupied;              // [2.2, 2.25] x [1.05, 1.1]
  PathFollower f(RobotParams{}, FollowerParams{});
  f.setMap(&room);
  f.setPath({{2.2, 1.0}, {3.5, 1.0}});
  ASSERT_TRUE(occupiedWithin(room, {2.2, 1.0}, 0.105));
  const Drive r = drive(f, {2.2, 1.0, 0.0}, 10.0);
  EXPECT_FALSE(r.reached);
  OccupancyGrid wall = freeBox(80, 40);
  fill(wall, 48, 0, 80, 40, CellState::Occupied);
  for (const Pose2& q : r.poses) ASSERT_FALSE(occupiedWithin(wall, q.position(), 0.105)) << q.x << ", " << q.y;
}

TEST(PathFollower, WithReverseDrivesAPathBehindItBackwards) {
  // A straight path 2 m behind the robot. Forwards only, it first turns round (π at ω_max on its
  // arc, then 2 m). With reverse it backs along it at once: every command has v < 0, the heading
  // stays put, and it arrives sooner than the half turn alone takes.
  const std::vector<Point2> behind{{0.0, 0.0}, {-2.0, 0.0}};
  PathFollower forwards(RobotParams{}, FollowerParams{});
  forwards.setPath(behind);
  const Drive f = drive(forwards, {0.0, 0.0, 0.0});
  ASSERT_TRUE(f.reached);
  EXPECT_GT(f.time_s, M_PI / 0.3);
  FollowerParams params;
  params.reverse = true;
  PathFollower backwards(RobotParams{}, params);
  backwards.setPath(behind);
  const Drive b = drive(backwards, {0.0, 0.0, 0.0});
  ASSERT_TRUE(b.reached);
  EXPECT_TRUE(backwards.backward());
  for (const Twist& c : b.commands) EXPECT_LT(c.v, 0.0);
  EXPECT_NEAR(b.end.yaw, 0.0, 1e-9);
  EXPECT_LT(b.time_s, 2.0 / 0.3 + 1.0);
  // A path ahead again (π off the back): its front leads again.
  backwards.setPath({b.end.position(), b.end.position() + Point2{2.0, 0.0}});
  const Drive on = drive(backwards, b.end);
  ASSERT_TRUE(on.reached);
  EXPECT_FALSE(backwards.backward());
  for (const Twist& c : on.commands) EXPECT_GT(c.v, 0.0);
  // A path within π/2 of the back keeps the robot backing (its heading error from the back is
  // below the bound): no flip, it turns while backing.
  PathFollower slanted(RobotParams{}, params);
  slanted.setPath({{0.0, 0.0}, {-2.0, 0.8}});
  const Twist c = slanted.command({0.0, 0.0, 0.0});
  EXPECT_LT(c.v, 0.0);
  EXPECT_LT(c.omega, 0.0);  // the back swings towards +y: the heading turns clockwise
}

TEST(PathFollower, EmptyPathIsReachedAndCommandsNothing) {
  PathFollower f(RobotParams{}, FollowerParams{});
  f.setPath({});
  EXPECT_TRUE(f.reached());
  const Twist c = f.command({});
  EXPECT_EQ(c.v, 0.0);
  EXPECT_EQ(c.omega, 0.0);
}

TEST(PathFollower, RejectsInvalidParams) {
  FollowerParams p;
  p.rotate_exit_rad = p.rotate_enter_rad + 0.1;  // above rotate_enter
  EXPECT_THROW(PathFollower(RobotParams{}, p), InvalidParamsError);
  p = FollowerParams{};
  p.min_lookahead_m = 2.0 * p.max_lookahead_m;
  EXPECT_THROW(PathFollower(RobotParams{}, p), InvalidParamsError);
  p = FollowerParams{};
  p.clearance_m = -0.01;
  EXPECT_THROW(PathFollower(RobotParams{}, p), InvalidParamsError);
  p = FollowerParams{};
  p.regulated_min_speed_mps = 0.5;  // above v_max
  EXPECT_THROW(PathFollower(RobotParams{}, p), InvalidParamsError);
  p = FollowerParams{};
  p.max_accel_mps2 = -1.0;
  EXPECT_THROW(PathFollower(RobotParams{}, p), InvalidParamsError);
  PathFollower ok(RobotParams{}, FollowerParams{});
  ok.setPath({{0.0, 0.0}, {1.0, 0.0}});
  EXPECT_THROW(ok.command({}, 0.0), InvalidParamsError);
  RobotParams r;
  r.v_max_mps = -1.0;
  EXPECT_THROW(PathFollower(r, FollowerParams{}), InvalidParamsError);
}

}  // namespace
}  // namespace gvdtg::sim
