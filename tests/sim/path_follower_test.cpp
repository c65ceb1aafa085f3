// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/sim/path_follower.hpp"

#include <gtest/gtest.h>

#include <random>

#include "gvdtg/common/error.hpp"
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
  RobotParams r;
  r.v_max_mps = -1.0;
  EXPECT_THROW(PathFollower(r, FollowerParams{}), InvalidParamsError);
}

}  // namespace
}  // namespace gvdtg::sim
