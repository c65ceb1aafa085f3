// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/sim/progress_watch.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

namespace gvdtg::sim {
namespace {

// The steps at which the watch (window 100 steps, 5 cm, 0.5 rad) reports a stall over `steps`
// steps of the pose sequence `at(k)`.
std::vector<long> stalls(const std::function<Pose2(long)>& at, long steps) {
  ProgressWatch w(100, 0.05, 0.5);
  w.restart(at(0), 0);
  std::vector<long> out;
  for (long k = 1; k <= steps; ++k) {
    if (w.stalled(at(k), k)) out.push_back(k);
  }
  return out;
}

TEST(ProgressWatch, AStandingRobotStallsOncePerWindow) {
  EXPECT_EQ(stalls([](long) { return Pose2{1.0, 1.0, 0.0}; }, 250), (std::vector<long>{100, 200}));
}

TEST(ProgressWatch, DrivingAndTurningTowardsAGoalAreProgress) {
  // 1 cm per step: 5 cm every 5 steps.
  EXPECT_TRUE(stalls([](long k) { return Pose2{0.01 * k, 0.0, 0.0}; }, 500).empty());
  // Half a turn on the spot at 0.03 rad per step (0.3 rad/s at 0.1 s): 105 steps, more than a window.
  EXPECT_TRUE(stalls([](long k) { return Pose2{0.0, 0.0, 0.03 * std::min(k, 105L)}; }, 105).empty());
}

TEST(ProgressWatch, RockingOnTheSpotStalls) {
  // ±0.15 rad about a heading, as when the goal flips between two sides every second.
  const auto rock = [](long k) { return Pose2{2.0, 1.0, (k / 10) % 2 == 0 ? 0.15 : -0.15}; };
  EXPECT_EQ(stalls(rock, 210), (std::vector<long>{100, 200}));
  // Rocking by more than the turn bound counts as turning, but only for one full turn's worth.
  const auto wide = [](long k) { return Pose2{2.0, 1.0, (k / 10) % 2 == 0 ? 0.3 : -0.3}; };
  const std::vector<long> s = stalls(wide, 400);
  ASSERT_FALSE(s.empty());
  EXPECT_LE(s.front(), 2 * M_PI / 0.6 * 10 + 100 + 10);
}

TEST(ProgressWatch, SpinningForGoodStallsAfterAFullTurn) {
  // 0.03 rad per step: the turns count until one full turn (about 210 steps), then a window later
  // the spin is a stall.
  const std::vector<long> s = stalls([](long k) { return Pose2{0.0, 0.0, 0.03 * k}; }, 600);
  ASSERT_FALSE(s.empty());
  EXPECT_GT(s.front(), 200);
  EXPECT_LE(s.front(), 2 * M_PI / 0.03 + 100 + 1);
}

}  // namespace
}  // namespace gvdtg::sim
