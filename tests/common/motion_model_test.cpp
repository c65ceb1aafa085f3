// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/common/motion_model.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <numbers>

#include "gvdtg/common/error.hpp"

namespace gvdtg {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(MotionModel, AnLShapedPathDrivesBothLegsAndTurnsOnce) {
  // Facing +x: 3 m east (no turn), a left quarter turn, 1.5 m north. At 0.3 m/s and 0.3 rad/s:
  // 4.5 m / 0.3 = 15 s of driving and (π/2) / 0.3 ≈ 5.236 s of turning.
  const PathTime t = pathTime({{0, 0}, {3, 0}, {3, 1.5}}, 0.0, {});
  EXPECT_DOUBLE_EQ(t.length_m, 4.5);
  EXPECT_NEAR(t.turn_rad, kPi / 2, 1e-12);
  EXPECT_NEAR(t.drive_s, 15.0, 1e-12);
  EXPECT_NEAR(t.turn_s, kPi / 2 / 0.3, 1e-12);
  EXPECT_NEAR(t.total_s(), 15.0 + kPi / 2 / 0.3, 1e-12);
}

TEST(MotionModel, AReversalCostsAHalfTurnFromTheStartHeading) {
  // Facing +x, the goal lies behind: π to turn first, then 2 m back; repeated points add nothing.
  const PathTime t = pathTime({{0, 0}, {0, 0}, {-2, 0}}, 0.0, {0.5, 0.25});
  EXPECT_NEAR(t.turn_rad, kPi, 1e-12);
  EXPECT_NEAR(t.turn_s, kPi / 0.25, 1e-12);
  EXPECT_NEAR(t.drive_s, 4.0, 1e-12);
}

TEST(MotionModel, TurnsAlongThePathOverlapTheDriveUpToTheTurnRateLimit) {
  // 3 m east, a left quarter turn, 3 m north, with a 0.6 m lookahead: chords of 0.3 m, and the
  // π/2 (5.24 s) of turning overlaps the 20 s of driving.
  const PathTime t = pathTime({{0, 0}, {3, 0}, {3, 3}}, 0.0, {0.3, 0.3, 0.6});
  EXPECT_NEAR(t.turn_rad, kPi / 2, 1e-9);
  EXPECT_NEAR(t.overlap_s, t.turn_s, 1e-9);
  EXPECT_NEAR(t.total_s(), 20.0, 1e-9);
  // A zig-zag of 0.6 m legs turning ±π/2 at each vertex (more than 1 rad per metre at 0.3 m/s and
  // 0.3 rad/s): the turning beyond the drive adds time.
  std::vector<Point2> zig{{0, 0}};
  for (int i = 1; i <= 8; ++i) zig.push_back({0.6 * ((i + 1) / 2), 0.6 * (i / 2)});
  const PathTime z = pathTime(zig, 0.0, {0.3, 0.3, 0.6});
  EXPECT_NEAR(z.length_m, 4.8, 1e-9);
  EXPECT_GT(z.turn_s, z.drive_s);
  EXPECT_NEAR(z.total_s(), z.turn_s, 1e-9);
  // A small turn costs nothing more than driving.
  const PathTime s = pathTime({{0, 0}, {3, 0}, {6, 0.3}}, 0.0, {0.3, 0.3, 0.6});
  EXPECT_NEAR(s.overlap_s, s.turn_s, 1e-12);
  EXPECT_NEAR(s.total_s(), s.drive_s, 1e-12);
  // Wiggles within 5 cm of a straight line (a grid path) are not turned at all.
  const PathTime w = pathTime({{0, 0}, {1, 0.03}, {2, 0}, {3, 0.03}, {4, 0}}, 0.0, {0.3, 0.3, 0.6});
  EXPECT_EQ(w.turn_rad, 0.0);
  EXPECT_THROW((MotionLimits{0.3, 0.3, -0.1}.validate()), InvalidParamsError);
}

TEST(MotionModel, EmptyAndSinglePointPathsTakeNoTime) {
  EXPECT_EQ(pathTime({}, 1.0, {}).total_s(), 0.0);
  EXPECT_EQ(pathTime({{1, 1}}, 1.0, {}).total_s(), 0.0);
}

TEST(MotionModel, LimitsMustBePositiveAndFinite) {
  EXPECT_NO_THROW(MotionLimits{}.validate());
  EXPECT_THROW((MotionLimits{0.0, 0.3}.validate()), InvalidParamsError);
  EXPECT_THROW((MotionLimits{0.3, -1.0}.validate()), InvalidParamsError);
  EXPECT_THROW((MotionLimits{0.3, std::numeric_limits<double>::infinity()}.validate()), InvalidParamsError);
}

}  // namespace
}  // namespace gvdtg
