// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/sim/lidar.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "gvdtg/common/error.hpp"
#include "sim/test_worlds.hpp"

namespace gvdtg::sim {
namespace {

// Distance from p along angle a to the inside faces of a box world's wall ring [lo, hi]².
double analyticBoxDistance(Point2 p, double a, double lo, double hi) {
  const double c = std::cos(a);
  const double s = std::sin(a);
  double d = std::numeric_limits<double>::infinity();
  if (c > 1e-12) d = std::min(d, (hi - p.x) / c);
  if (c < -1e-12) d = std::min(d, (lo - p.x) / c);
  if (s > 1e-12) d = std::min(d, (hi - p.y) / s);
  if (s < -1e-12) d = std::min(d, (lo - p.y) / s);
  return d;
}

TEST(CastRay, MatchesAnalyticDistanceInABox) {
  const OccupancyGrid g = test::boxWorld(40, 40);  // 2 m box, free interior [0.05, 1.95]²
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(0.06, 1.94);
  std::uniform_real_distribution<double> ang(-M_PI, M_PI);
  for (int i = 0; i < 2000; ++i) {
    const Point2 p{pos(rng), pos(rng)};
    const double a = ang(rng);
    EXPECT_NEAR(castRay(g, p, a, 5.0), analyticBoxDistance(p, a, 0.05, 1.95), 1e-9) << p.x << "," << p.y << " a=" << a;
  }
}

TEST(CastRay, AxisAlignedFromCentre) {
  const OccupancyGrid g = test::boxWorld(40, 40);
  EXPECT_NEAR(castRay(g, {1.0, 1.0}, 0.0, 5.0), 0.95, 1e-12);
  EXPECT_NEAR(castRay(g, {1.0, 1.0}, M_PI / 2, 5.0), 0.95, 1e-12);
  EXPECT_NEAR(castRay(g, {1.0, 1.0}, M_PI, 5.0), 0.95, 1e-12);
  EXPECT_NEAR(castRay(g, {1.0, 1.0}, -M_PI / 2, 5.0), 0.95, 1e-12);
  EXPECT_NEAR(castRay(g, {1.0, 1.0}, M_PI / 4, 5.0), 0.95 * std::sqrt(2.0), 1e-9);
}

TEST(CastRay, UnknownAndOutOfBoundsBlockMaxRangeIsReturned) {
  OccupancyGrid g(100, 10, 0.05, {}, CellState::Free);         // 5 m × 0.5 m, no walls
  EXPECT_DOUBLE_EQ(castRay(g, {0.5, 0.25}, 0.0, 3.5), 3.5);    // nothing within range
  EXPECT_NEAR(castRay(g, {4.0, 0.25}, 0.0, 3.5), 1.0, 1e-12);  // map edge at x = 5
  g(50, 5) = CellState::Unknown;                               // [2.5, 2.55) × [0.25, 0.3)
  EXPECT_NEAR(castRay(g, {0.5, 0.26}, 0.0, 3.5), 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(castRay(g, {2.52, 0.27}, 0.0, 3.5), 0.0);  // origin inside a blocking cell
}

TEST(Lidar, BeamLayout270And360) {
  LidarParams p;
  Lidar l270(p, 1);
  EXPECT_EQ(l270.beamCount(), 271u);
  p.fov_rad = 2.0 * M_PI;
  Lidar l360(p, 1);
  EXPECT_EQ(l360.beamCount(), 360u);
  const OccupancyGrid g = test::boxWorld(40, 40);
  const Scan s = l270.scan(g, {1.0, 1.0, 0.3});
  EXPECT_NEAR(s.beamAngle(0), 0.3 - 3.0 * M_PI / 4.0, 1e-12);
  EXPECT_NEAR(s.beamAngle(270), 0.3 + 3.0 * M_PI / 4.0, 1e-12);
}

TEST(Lidar, NoiselessFullCircleScanMatchesAnalytic) {
  LidarParams p;
  p.fov_rad = 2.0 * M_PI;
  p.noise_sigma_m = 0.0;
  Lidar lidar(p, 3);
  const OccupancyGrid g = test::boxWorld(40, 40);
  const Pose2 pose{0.7, 1.3, 0.4};
  const Scan s = lidar.scan(g, pose);
  ASSERT_EQ(s.size(), 360u);
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(s.hit[i], 1);
    EXPECT_NEAR(s.ranges[i], analyticBoxDistance(pose.position(), s.beamAngle(i), 0.05, 1.95), 1e-6);
  }
}

TEST(Lidar, MaxRangeBeamsAreFreeWithoutReturnAndShortOnesDropped) {
  LidarParams p;
  p.noise_sigma_m = 0.0;
  p.fov_rad = 2.0 * M_PI;
  Lidar lidar(p, 1);
  OccupancyGrid g = test::boxWorld(200, 200);  // 10 m box
  const Scan far = lidar.scan(g, {5.0, 5.0, 0.0});
  for (std::size_t i = 0; i < far.size(); ++i) {
    EXPECT_EQ(far.hit[i], 0);
    EXPECT_FLOAT_EQ(far.ranges[i], 3.5f);
  }
  // 0.1 m from the left wall face (x = 0.05): the beam pointing at it (angle π) is below range_min.
  const Scan near = lidar.scan(g, {0.15, 5.0, 0.0});
  EXPECT_TRUE(std::isnan(near.ranges[0]));  // beam 0 points at -π
  EXPECT_EQ(near.hit[180], 0);              // angle 0 sees 3.5 m of free space
}

TEST(Lidar, NoiseIsSeededGaussianWithTheConfiguredSigma) {
  LidarParams p;
  p.fov_rad = 2.0 * M_PI;
  const OccupancyGrid g = test::boxWorld(40, 40);
  const Pose2 pose{1.0, 1.0, 0.0};
  Lidar a(p, 42), b(p, 42), c(p, 43);
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  bool any_differs = false;
  for (int k = 0; k < 50; ++k) {
    const Scan sa = a.scan(g, pose);
    const Scan sb = b.scan(g, pose);
    const Scan sc = c.scan(g, pose);
    for (std::size_t i = 0; i < sa.size(); ++i) {
      ASSERT_EQ(sa.ranges[i], sb.ranges[i]);
      any_differs = any_differs || sa.ranges[i] != sc.ranges[i];
      const double err = sa.ranges[i] - analyticBoxDistance(pose.position(), sa.beamAngle(i), 0.05, 1.95);
      sum += err;
      sum2 += err * err;
      ++n;
    }
  }
  EXPECT_TRUE(any_differs);
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.001);
  EXPECT_NEAR(sd, 0.01, 0.0005);
}

TEST(Lidar, RejectsInvalidParams) {
  LidarParams p;
  p.range_max_m = 0.1;  // below range_min
  EXPECT_THROW(Lidar(p, 1), InvalidParamsError);
  p = {};
  p.angular_step_rad = 0.0;
  EXPECT_THROW(Lidar(p, 1), InvalidParamsError);
}

}  // namespace
}  // namespace gvdtg::sim
