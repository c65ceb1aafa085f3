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
