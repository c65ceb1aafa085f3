// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/planner/viewpoint_selector.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "gvdtg/common/error.hpp"

namespace gvdtg::planner {
namespace {

TargetCost direct(Point2 t, double d, double theta) {
  TargetCost c;
  c.target = t;
  c.direct = true;
  c.d_t = d;
  c.theta_t = theta;
  return c;
}

TEST(ViewpointCostTest, DirectAndTopologicalFormulas) {
  ViewpointParams p;
  p.alpha = 0.5;
  p.beta = 2.0;
  TargetCost d = direct({1, 0}, 4.0, M_PI / 2);
  evaluateCost(d, p);
  EXPECT_NEAR(d.total, 4.0 + 0.5 * (M_PI / 2) * 4.0, 1e-12);
  TargetCost t;
  t.t = 10.0;
  t.n = 3;
  t.d_e = 1.5;
  t.theta_t = 1.0;
  evaluateCost(t, p);
  EXPECT_NEAR(t.total, 10.0 + 0.5 * 3 * 10.0 + 2.0 * 1.0 * 1.5, 1e-12);
  p.selection = Selection::Nearest;
  evaluateCost(t, p);
  EXPECT_DOUBLE_EQ(t.total, 10.0);
}

TEST(ViewpointCostTest, HeadingChange) {
  EXPECT_NEAR(headingChange({0, 0, 0}, {1, 0}), 0.0, 1e-12);
  EXPECT_NEAR(headingChange({0, 0, 0}, {-1, 0}), M_PI, 1e-12);
  EXPECT_NEAR(headingChange({0, 0, M_PI / 2}, {1, 0}), M_PI / 2, 1e-12);
  EXPECT_NEAR(headingChange({0, 0, 3.0}, {-1, -0.1}), std::abs(wrapAngle(std::atan2(-0.1, -1) - 3.0)), 1e-12);
  EXPECT_GE(headingChange({0, 0, -3.1}, {-1, 0.01}), 0.0);
}

TEST(ViewpointSelectorTest, PicksCheapestThenHoldsWithHysteresis) {
  ViewpointParams p;
  p.switch_margin = 0.25;
  ViewpointSelector s(p);
  std::vector<TargetCost> c{direct({0, 0}, 0, 0), direct({5, 0}, 0, 0)};
  c[0].total = 10.0;
  c[1].total = 12.0;
  EXPECT_EQ(s.choose(c), 0u);
  // The other becomes slightly cheaper: keep the current target (no oscillation).
  c[1].total = 9.0;
  EXPECT_EQ(s.choose(c), 0u);
  // Much cheaper: switch.
  c[1].total = 7.0;
  EXPECT_EQ(s.choose(c), 1u);
  // Current target vanished: the best remaining.
  std::vector<TargetCost> only{c[0]};
  EXPECT_EQ(s.choose(only), 0u);
  EXPECT_EQ(*s.current(), (Point2{0, 0}));
}

TEST(ViewpointSelectorTest, NoSwitchingKeepsTargetUntilItVanishes) {
  ViewpointParams p;
  p.switching = false;
  ViewpointSelector s(p);
  std::vector<TargetCost> c{direct({0, 0}, 0, 0), direct({5, 0}, 0, 0)};
  c[0].total = 10.0;
  c[1].total = 12.0;
  EXPECT_EQ(s.choose(c), 0u);
  c[1].total = 0.1;
  EXPECT_EQ(s.choose(c), 0u);
}

TEST(ViewpointSelectorTest, BlacklistAfterRepeatedFailureAndForgiveOnChange) {
  ViewpointParams p;
  p.switch_margin = 0.25;
  ViewpointSelector s(p);  // max_failures 2
  std::vector<TargetCost> c{direct({1, 1}, 0, 0), direct({5, 5}, 0, 0)};
  c[0].total = 1.0;
  c[1].total = 2.0;
  EXPECT_EQ(s.choose(c), 0u);
  s.reportFailure({1, 1});
  EXPECT_FALSE(s.isBlacklisted({1, 1}));
  EXPECT_EQ(s.choose(c), 0u);
  s.reportFailure({1.1, 1});
  EXPECT_TRUE(s.isBlacklisted({1, 1}));
  EXPECT_EQ(s.choose(c), 1u);
  // A change of a few cells far away does not lift it; many cells near it do.
  OccupancyGrid g(200, 200, 0.05, {}, CellState::Unknown);
  OccupancyGrid g2 = g;
  for (int x = 150; x < 190; ++x) g2(x, 150) = CellState::Free;
  s.onMapChange(g2, diff(g, g2));
  EXPECT_TRUE(s.isBlacklisted({1, 1}));
  OccupancyGrid g3 = g2;
  for (int x = 15; x < 25; ++x)
    for (int y = 18; y < 22; ++y) g3(x, y) = CellState::Free;
  s.onMapChange(g3, diff(g2, g3));
  EXPECT_FALSE(s.isBlacklisted({1, 1}));
  EXPECT_EQ(s.choose(c), 0u);
}

TEST(ViewpointSelectorTest, AllBlacklistedGivesNothing) {
  ViewpointParams p;
  p.max_failures = 1;
  ViewpointSelector s(p);
  std::vector<TargetCost> c{direct({1, 1}, 0, 0)};
  s.reportFailure({1, 1});
  EXPECT_FALSE(s.choose(c).has_value());
  EXPECT_FALSE(s.current().has_value());
}

TEST(ViewpointSelectorTest, ParamsValidated) {
  ViewpointParams p;
  p.switch_margin = 1.0;
  EXPECT_THROW(p.validate(), InvalidParamsError);
  p = {};
  p.alpha = -1;
  EXPECT_THROW(ViewpointSelector{p}, InvalidParamsError);
}

}  // namespace
}  // namespace gvdtg::planner
