// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/sim/path_follower.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <sstream>

#include "gvdtg/common/error.hpp"
#include "gvdtg/grid/grid_algorithms.hpp"
#include "gvdtg/grid/occupancy_grid.hpp"
#include "gvdtg/sim/world.hpp"

namespace gvdtg::sim {
namespace {

double distToPolyline(Point2 p, const std::vector<Point2>& path) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Point2 a = path[i], b = path[i + 1];
    const Point2 ab = b - a;
    const double l2 = ab.x * ab.x + ab.y * ab.y;
    const double t = l2 > 0 ? std::clamp(((p.x - a.x) * ab.x + (p.y - a.y) * ab.y) / l2, 0.0, 1.0) : 0.0;
    best = std::min(best, distance(p, a + t * ab));
  }
  return best;
}

TEST(PathFollower, DrivesStraightAtFullSpeed) {
  PathFollower f(RobotParams{}, FollowerParams{});
  f.setPath({{0.0, 0.0}, {2.0, 0.0}});
  const Twist c = f.command({0.0, 0.0, 0.0});
  EXPECT_DOUBLE_EQ(c.v, 0.3);
  EXPECT_NEAR(c.omega, 0.0, 1e-12);
}

TEST(PathFollower, TurnsInPlaceOnLargeHeadingError) {
  PathFollower f(RobotParams{}, FollowerParams{});
  f.setPath({{0.0, 0.0}, {2.0, 0.0}});
  const Twist c = f.command({0.0, 0.0, M_PI / 2});  // error -π/2
  EXPECT_DOUBLE_EQ(c.v, 0.0);
  EXPECT_DOUBLE_EQ(c.omega, -0.3);
}

TEST(PathFollower, SlowsDownNearTheGoalAndStopsThere) {
  FollowerParams params;
  params.slowdown_distance_m = 0.5;
  params.v_min_mps = 0.05;
  PathFollower f(RobotParams{}, params);
  f.setPath({{0.0, 0.0}, {2.0, 0.0}});
  const Twist c = f.command({1.8, 0.0, 0.0});  // 0.2 m left of a 0.5 m ramp
  EXPECT_NEAR(c.v, 0.3 * 0.2 / 0.5, 1e-12);
  const Twist stop = f.command({1.95, 0.0, 0.0});
  EXPECT_TRUE(f.reached());
  EXPECT_EQ(stop.v, 0.0);
  EXPECT_EQ(stop.omega, 0.0);
}

TEST(PathFollower, DoesNotCutARightAngleCorner) {
  PathFollower f(RobotParams{}, FollowerParams{});
  const std::vector<Point2> path{{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}};
  f.setPath(path);
  Pose2 pose{0.0, 0.0, 0.0};
  double worst = 0.0;
  for (int k = 0; k < 600 && !f.reached(); ++k) {
    const Twist c = f.command(pose);
    pose = integrateUnicycle(pose, c.v, c.omega, 0.1);
    worst = std::max(worst, distToPolyline(pose.position(), path));
  }
  EXPECT_TRUE(f.reached());
  EXPECT_LT(worst, 0.05);
}

TEST(PathFollower, FollowsAnUnsmoothedGridPathAlmostAtFullSpeed) {
  // An 8-connected grid path at 0.05 m: alternating straight and diagonal steps (22.5° overall).
  std::vector<Point2> path{{0.0, 0.0}};
  for (int i = 0; i < 40; ++i) path.push_back(path.back() + Point2{0.05, i % 2 == 0 ? 0.05 : 0.0});
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) length += distance(path[i - 1], path[i]);
  PathFollower f(RobotParams{}, FollowerParams{});
  f.setPath(path);
  Pose2 pose{0.0, 0.0, std::atan2(1.0, 2.0)};
  int steps = 0;
  double worst = 0.0;
  for (; steps < 1000 && !f.reached(); ++steps) {
    const Twist c = f.command(pose);
    pose = integrateUnicycle(pose, c.v, c.omega, 0.1);
    worst = std::max(worst, distToPolyline(pose.position(), path));
  }
  ASSERT_TRUE(f.reached());
  // The zigzag fits in the corridor: no stop at every vertex. Allow the final slow-down ramp.
  EXPECT_LT(steps * 0.1, length / 0.3 + 2.0) << "length " << length;
  EXPECT_LT(worst, 0.05);
}

TEST(PathFollower, NeverExceedsLimitsAndReachesRandomPaths) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coord(0.0, 8.0);
  std::uniform_real_distribution<double> yaw(-M_PI, M_PI);
  std::uniform_int_distribution<int> count(1, 8);
  RobotParams robot;
  robot.v_max_mps = 0.3;
  robot.omega_max_radps = 0.3;
  int reached = 0;
  const int trials = 200;
  for (int trial = 0; trial < trials; ++trial) {
    PathFollower f(robot, FollowerParams{});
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
    const int budget = static_cast<int>((length / 0.3 + (n + 1) * M_PI / 0.3) / 0.1) + 100;
    for (int k = 0; k < budget && !f.reached(); ++k) {
      const Twist c = f.command(pose);
      ASSERT_GE(c.v, 0.0);
      ASSERT_LE(c.v, robot.v_max_mps);
      ASSERT_LE(std::abs(c.omega), robot.omega_max_radps);
      pose = integrateUnicycle(pose, c.v, c.omega, 0.1);
    }
    if (f.reached()) ++reached;
  }
  EXPECT_EQ(reached, trials);
}

// Drives `path` from `pose` to the end (dt 0.1 s), checking the limits at every step; returns the
// largest distance of the robot from the path, sampled at every step's end and midpoint.
struct DriveResult {
  bool reached = false;
  double worst = 0.0;
  int steps = 0;
};
DriveResult drive(PathFollower& f, Pose2 pose, const std::vector<Point2>& path, int budget) {
  DriveResult r;
  f.setPath(path);
  for (; r.steps < budget && !f.reached(); ++r.steps) {
    const Twist c = f.command(pose);
    EXPECT_GE(c.v, 0.0);
    EXPECT_LE(c.v, 0.3);
    EXPECT_LE(std::abs(c.omega), 0.3);
    r.worst = std::max(r.worst, distToPolyline(integrateUnicycle(pose, c.v, c.omega, 0.05).position(), path));
    pose = integrateUnicycle(pose, c.v, c.omega, 0.1);
    r.worst = std::max(r.worst, distToPolyline(pose.position(), path));
  }
  r.reached = f.reached();
  return r;
}

TEST(PathFollower, StaysWithinTheDeviationBoundOnRandomAndSharpCorneredPaths) {
  const FollowerParams params;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int reached = 0;
  const int trials = 300;
  double worst = 0.0;
  for (int trial = 0; trial < trials; ++trial) {
    PathFollower f(RobotParams{}, params);
    Pose2 pose{0.0, 0.0, (unit(rng) * 2.0 - 1.0) * M_PI};
    std::vector<Point2> path{pose.position()};
    // Random turns; every third trial only sharp ones (90°–175°, left or right), short legs. Paths
    // that cross or touch themselves (non-adjacent legs closer than 0.15 m) are drawn again: a
    // planner's path never does, and the projection onto the path is ambiguous there.
    const bool sharp = trial % 3 == 0;
    for (bool ok = false; !ok;) {
      path.assign(1, pose.position());
      double dir = pose.yaw + (unit(rng) * 2.0 - 1.0) * M_PI;
      const int n = 2 + static_cast<int>(unit(rng) * 6);
      for (int i = 0; i < n; ++i) {
        const double leg = sharp ? 0.15 + 0.6 * unit(rng) : 0.1 + 2.0 * unit(rng);
        path.push_back(path.back() + Point2{leg * std::cos(dir), leg * std::sin(dir)});
        const double turn = sharp ? (M_PI / 2 + unit(rng) * 1.48) : (unit(rng) * 2.0 - 1.0) * M_PI;
        dir += unit(rng) < 0.5 ? -turn : turn;
      }
      ok = true;
      for (std::size_t i = 0; i + 1 < path.size() && ok; ++i) {
        for (std::size_t j = i + 2; j + 1 < path.size() && ok; ++j) {
          const std::vector<Point2> leg{path[i], path[i + 1]};
          for (int k = 0; k <= 20 && ok; ++k) {
            ok = distToPolyline(path[j] + (k / 20.0) * (path[j + 1] - path[j]), leg) > 0.15;
          }
        }
      }
    }
    const DriveResult r = drive(f, pose, path, 4000);
    if (r.reached)
      ++reached;
    else {
      std::ostringstream os;
      for (const Point2& q : path) os << " (" << q.x << ", " << q.y << ")";
      ADD_FAILURE() << "trial " << trial << " not reached after " << r.steps << " steps; yaw " << pose.yaw << " path"
                    << os.str();
    }
    worst = std::max(worst, r.worst);
  }
  EXPECT_EQ(reached, trials);
  // Only rounding above the bound (the chord of a 0.1 s step is ≤ 3 cm long).
  EXPECT_LE(worst, params.max_deviation_m + 1e-6);
  EXPECT_LT(worst, 0.03);
  EXPECT_GT(worst, 0.5 * params.max_deviation_m);  // the bound is actually used, not trivially met
}

TEST(PathFollower, StaysWithinTheBoundAcrossReplansOnAGridPath) {
  // Replanning at 1 Hz: every 10 steps a new path starts at the robot's cell centre and rejoins
  // the same 8-connected grid route (0.05 m cells) with a random detour vertex.
  const FollowerParams params;
  std::mt19937 rng(9);
  std::uniform_int_distribution<int> step(0, 7);
  std::vector<Point2> route{{0.025, 0.025}};
  const int dx[] = {1, 1, 0, -1, -1, -1, 0, 1}, dy[] = {0, 1, 1, 1, 0, -1, -1, -1};
  int heading = 0;  // in [-2, 2] eighths of a turn: the route never folds back onto itself
  for (int i = 0; i < 200; ++i) {
    heading = std::clamp(heading + (step(rng) < 2 ? (step(rng) % 3) - 1 : 0), -2, 2);  // mostly straight
    const int h = (heading + 8) % 8;
    route.push_back(route.back() + Point2{0.05 * dx[h], 0.05 * dy[h]});
  }
  PathFollower f(RobotParams{}, params);
  Pose2 pose{0.025, 0.025, 0.0};
  double worst = 0.0;
  std::size_t on = 0;
  for (int k = 0; k < 3000 && on + 1 < route.size(); ++k) {
    if (k % 10 == 0) {
      // The robot's cell centre, then the route from the closest vertex on.
      std::size_t best = on;
      for (std::size_t i = on; i < std::min(route.size(), on + 20); ++i) {
        if (distance(route[i], pose.position()) < distance(route[best], pose.position())) best = i;
      }
      on = best;
      std::vector<Point2> path{{(std::floor(pose.x / 0.05) + 0.5) * 0.05, (std::floor(pose.y / 0.05) + 0.5) * 0.05}};
      path.insert(path.end(), route.begin() + static_cast<long>(on), route.end());
      f.setPath(path);
    }
    const Twist c = f.command(pose);
    ASSERT_LE(std::abs(c.omega), 0.3);
    ASSERT_LE(c.v, 0.3);
    pose = integrateUnicycle(pose, c.v, c.omega, 0.1);
    worst = std::max(worst, distToPolyline(pose.position(), route));
    if (f.reached()) break;
  }
  EXPECT_LT(distance(pose.position(), route.back()), 0.15);
  // The path's first point (a cell centre) is up to 0.035 m off the route: the robot may be that far.
  EXPECT_LT(worst, 0.035 + 1e-6);
}

TEST(PathFollower, TurnsWhileDrivingOnAModerateHeadingError) {
  PathFollower f(RobotParams{}, FollowerParams{});
  f.setPath({{0.0, 0.0}, {2.0, 0.0}});
  const Twist c = f.command({0.0, 0.0, 0.6});  // error -0.6 rad: the old follower turned in place
  EXPECT_GT(c.v, 0.0);
  EXPECT_LT(c.omega, 0.0);
  // A replan with the same direction does not stop the robot.
  f.setPath({{0.0, 0.0}, {2.5, 0.0}});
  EXPECT_GT(f.command({0.0, 0.0, 0.6}).v, 0.0);
}

TEST(PathFollower, AModerateTurnIsFasterThanStopAndTurn) {
  // A 60° bend: turning while driving must beat stopping at the vertex, turning, and driving on.
  const std::vector<Point2> path{{0.0, 0.0}, {1.0, 0.0}, {1.0 + std::cos(M_PI / 3), std::sin(M_PI / 3)}};
  PathFollower f(RobotParams{}, FollowerParams{});
  const DriveResult r = drive(f, {0.0, 0.0, 0.0}, path, 1000);
  ASSERT_TRUE(r.reached);
  EXPECT_LT(r.worst, 0.03);
  const double stop_and_turn = 2.0 / 0.3 + (M_PI / 3) / 0.3;
  EXPECT_LT(r.steps * 0.1, stop_and_turn);
}

// ---- map-aware corner cutting -------------------------------------------------------------------

// Drives `f` along its path from `start` until reached (or `max_s`), returning the time taken and
// the smallest distance from the robot centre to any Occupied cell square of `map`.
struct MapDriveResult {
  double time_s = 0.0;
  double min_clearance_m = std::numeric_limits<double>::infinity();
  bool reached = false;
};
MapDriveResult mapDrive(PathFollower& f, Pose2 pose, const OccupancyGrid& map, double max_s = 60.0) {
  MapDriveResult r;
  const double dt = 0.1;
  for (; r.time_s < max_s && !f.reached(); r.time_s += dt) {
    const Twist c = f.command(pose, dt);
    pose = integrateUnicycle(pose, c.v, c.omega, dt);
    for (int y = 0; y < map.height(); ++y) {
      for (int x = 0; x < map.width(); ++x) {
        if (map(x, y) != CellState::Occupied) continue;
        const Point2 lo = map.cellToWorld(x, y) - Point2{0.5 * map.resolution(), 0.5 * map.resolution()};
        const double ex = std::max({lo.x - pose.x, 0.0, pose.x - (lo.x + map.resolution())});
        const double ey = std::max({lo.y - pose.y, 0.0, pose.y - (lo.y + map.resolution())});
        r.min_clearance_m = std::min(r.min_clearance_m, std::hypot(ex, ey));
      }
    }
  }
  r.reached = f.reached();
  return r;
}

OccupancyGrid freeBox(int w, int h) {
  OccupancyGrid g(w, h, 0.05);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) g(x, y) = CellState::Free;
  }
  return g;
}

TEST(PathFollowerMap, CutsAnOpenCornerFasterThanTheTube) {
  // A right-angle path in a 4 m x 4 m free room: with the map the robot may round the corner.
  const OccupancyGrid room = freeBox(80, 80);
  const std::vector<Point2> path{{1.0, 1.0}, {2.5, 1.0}, {2.5, 2.5}};
  PathFollower tube(RobotParams{}, FollowerParams{});
  tube.setPath(path);
  const MapDriveResult a = mapDrive(tube, {1.0, 1.0, 0.0}, room);
  PathFollower cut(RobotParams{}, FollowerParams{});
  cut.setMap(&room);
  cut.setPath(path);
  const MapDriveResult b = mapDrive(cut, {1.0, 1.0, 0.0}, room);
  ASSERT_TRUE(a.reached);
  ASSERT_TRUE(b.reached);
  // Stop-and-turn costs about (π/2 − the turn done while driving) / ω_max; rounding saves most of it.
  EXPECT_LT(b.time_s, a.time_s - 2.0) << "tube " << a.time_s << " s, map-aware " << b.time_s << " s";
}

TEST(PathFollowerMap, KeepsItsClearanceAtACornerNextToAWall) {
  // The same corner with a wall block filling the inside of the bend up to 0.2 m from the path:
  // the arc may not come closer than radius + map_clearance_m to it.
  OccupancyGrid room = freeBox(80, 80);
  for (int y = 24; y < 80; ++y) {
    for (int x = 0; x < 46; ++x) room(x, y) = CellState::Occupied;  // x < 2.3 m, y >= 1.2 m
  }
  const std::vector<Point2> path{{1.0, 1.0}, {2.5, 1.0}, {2.5, 2.5}};
  PathFollower f(RobotParams{}, FollowerParams{});
  f.setMap(&room);
  f.setPath(path);
  const MapDriveResult r = mapDrive(f, {1.0, 1.0, 0.0}, room);
  ASSERT_TRUE(r.reached);
  EXPECT_GE(r.min_clearance_m, RobotParams{}.radius_m) << "the robot disk touched the wall";
}

TEST(PathFollowerMap, DoesNotClipABoxCornerAPathGrazes) {
  // The S4 seed-2 collision, by hand: a straight leg along y = 1.036 m passes a box whose lower
  // edge is at y = 1.15 m (cells 23..), 0.114 m off: legal for the planner (≥ the 0.105 m radius),
  // but the robot starts turned 6° towards the box and the 2.5 cm tube alone let it swing within
  // the radius of the corner. With the map, no step may put the bare disk on the box.
  OccupancyGrid room = freeBox(80, 60);
  for (int y = 23; y < 40; ++y) {
    for (int x = 30; x < 40; ++x) room(x, y) = CellState::Occupied;  // 1.5 <= x < 2.0, y >= 1.15
  }
  const std::vector<Point2> path{{1.40, 1.036}, {3.0, 1.036}};
  const Pose2 start{1.40, 1.036, 6.0 * M_PI / 180.0};
  PathFollower tube(RobotParams{}, FollowerParams{});
  tube.setPath(path);
  const MapDriveResult a = mapDrive(tube, start, room);
  PathFollower guarded(RobotParams{}, FollowerParams{});
  guarded.setMap(&room);
  guarded.setPath(path);
  const MapDriveResult b = mapDrive(guarded, start, room);
  ASSERT_TRUE(b.reached);
  EXPECT_LT(a.min_clearance_m, 0.114) << "the tube-only robot did not swing towards the box: the case is not tested";
  EXPECT_GE(b.min_clearance_m, RobotParams{}.radius_m);
}

TEST(PathFollowerMap, NeverEntersUnknownOrNearOccupiedOnRandomMaps) {
  // Random rooms with scattered blocks and unknown patches, random safe polylines through them:
  // whatever the map-aware mode does, the robot disk never touches an Occupied cell.
  std::mt19937 rng(11);
  int driven = 0;
  for (int trial = 0; trial < 30; ++trial) {
    OccupancyGrid room = freeBox(60, 60);
    std::uniform_int_distribution<int> cell(0, 59);
    for (int k = 0; k < 12; ++k) {
      const int cx = cell(rng), cy = cell(rng);
      const CellState s = k % 3 == 0 ? CellState::Unknown : CellState::Occupied;
      for (int y = cy; y < std::min(60, cy + 3); ++y) {
        for (int x = cx; x < std::min(60, cx + 3); ++x) room(x, y) = s;
      }
    }
    // A path of cell centres whose disks (radius + 1 cell) are all free: a grid walk.
    const std::vector<std::uint8_t> blocked = inflate(room, 0.16, true);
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
    PathFollower f(RobotParams{}, FollowerParams{});
    f.setMap(&room);
    f.setPath(path);
    const Point2 a = path[0], b = path[1];
    const MapDriveResult r = mapDrive(f, {a.x, a.y, std::atan2(b.y - a.y, b.x - a.x)}, room, 200.0);
    EXPECT_GE(r.min_clearance_m, RobotParams{}.radius_m) << "trial " << trial;
    // Every path here is clear at radius + 1 cell: the follower must get to its end (a livelock
    // between a map-mode turn and the tube carrot once held the robot at one S4 corner for 26 s).
    EXPECT_TRUE(r.reached) << "trial " << trial << " not reached in 200 s";
    ++driven;
  }
  EXPECT_GE(driven, 15) << "too few random paths to mean anything";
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
  p.min_lookahead_m = 2.0 * p.lookahead_m;
  EXPECT_THROW(PathFollower(RobotParams{}, p), InvalidParamsError);
  p = FollowerParams{};
  p.max_deviation_m = 0.0;
  EXPECT_THROW(PathFollower(RobotParams{}, p), InvalidParamsError);
  p = FollowerParams{};
  p.arc_sagitta_m = -1.0;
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
