// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/planner/viewpoint_selector.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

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

// The paper's cost and switching rule: no turn cost, no switching floor in seconds.
void paperRules(ViewpointParams& p) {
  p.turn_weight = 0.0;
  p.switch_min_s = 0.0;
}

TEST(ViewpointCostTest, DirectAndTopologicalFormulas) {
  ViewpointParams p;
  paperRules(p);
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
  paperRules(p);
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

TEST(ViewpointSelectorTest, EstimatedSecondsOfACandidate) {
  ViewpointParams p;
  p.tour_weight = 0.5;
  p.v_max_mps = 0.25;
  p.omega_max_radps = 0.5;
  TargetCost d = direct({1, 0}, 2.0, 1.0);
  d.tour_m = 4.0;
  EXPECT_DOUBLE_EQ(estimatedSeconds(d, p), (2.0 + 0.5 * 4.0) / 0.25 + 1.0 / 0.5);
  TargetCost t;
  t.t = 3.0;
  t.d_e = 1.0;
  t.theta_t = 0.5;
  EXPECT_DOUBLE_EQ(estimatedSeconds(t, p), 3.0 / 0.25 + 0.5 / 0.5);
}

TEST(ViewpointSelectorTest, ASwitchMustSaveTheFloorInSeconds) {
  // Close to the current target its own cost is small, so the share margin alone lets a rival a
  // second closer take over, and then the first one back: the floor in seconds holds the target.
  ViewpointParams p;
  p.switch_min_s = 10.0;  // 3 m at 0.3 m/s
  ViewpointSelector s(p);
  std::vector<TargetCost> c{direct({0, 0}, 0.5, 0.0), direct({5, 0}, 3.0, 0.0)};
  c[0].tour_m = 30.0;
  c[1].tour_m = 28.0;
  for (TargetCost& x : c) x.total = x.d_t + x.tour_m;
  EXPECT_EQ(s.choose(c), 0u);  // 30.5 against 31
  c[1].tour_m = 26.0;          // 29 < 30.5 − 0.5·0.5, but only 5 s sooner
  c[1].total = c[1].d_t + c[1].tour_m;
  EXPECT_EQ(s.choose(c), 0u);
  p.switch_min_s = 0.0;  // the paper's rule: switches
  ViewpointSelector paper(p);
  c[1].total = 31.0;
  EXPECT_EQ(paper.choose(c), 0u);
  c[1].total = c[1].d_t + c[1].tour_m;
  EXPECT_EQ(paper.choose(c), 1u);
  c[1].tour_m = 24.0;  // 12 s sooner: the floor lets it through
  c[1].total = c[1].d_t + c[1].tour_m;
  EXPECT_EQ(s.choose(c), 1u);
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
  paperRules(p);
  p.switch_margin = 0.25;
  ViewpointSelector s(p);  // max_failures 2
  std::vector<TargetCost> c{direct({1, 1}, 0, 0), direct({5, 5}, 0, 0)};
  c[0].total = 1.0;
  c[1].total = 2.0;
  EXPECT_EQ(s.choose(c), 0u);
  s.reportFailure({1, 1}, 10.0, "no progress");
  EXPECT_FALSE(s.isBlacklisted({1, 1}));
  EXPECT_EQ(s.choose(c), 0u);
  s.reportFailure({1.1, 1}, 12.0, "no progress");
  EXPECT_TRUE(s.isBlacklisted({1, 1}));
  EXPECT_EQ(s.choose(c), 1u);
  ASSERT_NE(s.blacklistEntries().find({1, 1}), nullptr);
  EXPECT_EQ(s.blacklistEntries().find({1, 1})->reason, "no progress (2 failures)");
  // A change of many cells far away does not lift it; 40 cells near it do, once the back-off
  // (retry_backoff_s = 20 s after the blacklisting at 12 s) is over.
  OccupancyGrid g(200, 200, 0.05, {}, CellState::Unknown);
  OccupancyGrid g2 = g;
  for (int x = 150; x < 190; ++x) g2(x, 150) = CellState::Free;
  s.onMapChange(g2, diff(g, g2), 40.0);
  EXPECT_TRUE(s.isBlacklisted({1, 1}));
  OccupancyGrid g3 = g2;
  for (int x = 15; x < 25; ++x)
    for (int y = 18; y < 22; ++y) g3(x, y) = CellState::Free;
  s.onMapChange(g3, diff(g2, g3), 40.0);
  EXPECT_FALSE(s.isBlacklisted({1, 1}));
  EXPECT_EQ(s.choose(c), 0u);
}

TEST(ViewpointSelectorTest, AllBlacklistedGivesNothing) {
  ViewpointParams p;
  p.max_failures = 1;
  ViewpointSelector s(p);
  std::vector<TargetCost> c{direct({1, 1}, 0, 0)};
  s.reportFailure({1, 1}, 0.0, "path blocked");
  EXPECT_FALSE(s.choose(c).has_value());
  EXPECT_FALSE(s.current().has_value());
}

TEST(ViewpointCostTest, TurnWeightPricesTheFirstTurnAsTheDistanceDrivenMeanwhile) {
  // At 0.3 m/s and 0.15 rad/s a turn of θ takes θ / 0.15 s, in which the robot would drive 2θ m.
  ViewpointParams p;
  p.v_max_mps = 0.3;
  p.omega_max_radps = 0.15;
  p.turn_weight = 0.5;
  TargetCost ahead = direct({3, 0}, 3.0, 0.0);
  TargetCost behind = direct({-2, 0}, 2.0, M_PI);
  evaluateCost(ahead, p);
  evaluateCost(behind, p);
  EXPECT_NEAR(ahead.total, 3.0, 1e-12);
  EXPECT_NEAR(behind.total, 2.0 + 1.0 * M_PI * 2.0 + 0.5 * M_PI * 2.0, 1e-12);
  p.turn_weight = 0.0;  // the paper's cost
  evaluateCost(behind, p);
  EXPECT_NEAR(behind.total, 2.0 + M_PI * 2.0, 1e-12);
}

TEST(ViewpointSelectorTest, MarginIsAShareOfTheOwnCostNotOfTheTour) {
  // Totals carry tour_weight · tour_m; the margin compares against the current target's own C.
  ViewpointParams p;
  paperRules(p);
  p.switch_margin = 0.5;
  p.tour_weight = 1.0;
  ViewpointSelector s(p);
  std::vector<TargetCost> c{direct({0, 0}, 0, 0), direct({5, 0}, 0, 0)};
  c[0].tour_m = 20.0;
  c[0].total = 2.0 + 20.0;  // C = 2
  c[1].tour_m = 18.0;
  c[1].total = 25.0;
  EXPECT_EQ(s.choose(c), 0u);
  c[1].total = 21.5;  // cheaper, but not by 0.5 · 2 = 1: keep
  EXPECT_EQ(s.choose(c), 0u);
  c[1].total = 20.5;  // cheaper by 1.5 > 1: switch (a share of the whole total, 11, would not)
  EXPECT_EQ(s.choose(c), 1u);
}

TEST(ViewpointSelectorTest, ATourThatJumpsForAFewCyclesDoesNotTakeTheTargetAway) {
  // The current target A's onward tour jumps from 116 m to 137 m (another candidate dropped out
  // of the robot's graph component); B's stays. Without a memory B (total 124) would take over
  // from A (now 142), and take turns with it as the tour jumps back. A keeps its smallest recent
  // tour until the jump has lasted kTourMemory choices.
  ViewpointParams p;
  p.tour_weight = 1.0;
  p.turn_weight = 0.0;
  ViewpointSelector s(p);
  std::vector<TargetCost> c{direct({0, 3}, 5.0, 0.0), direct({3, -3}, 8.0, 0.0)};
  auto tours = [&](double a, double b) {
    c[0].tour_m = a;
    c[1].tour_m = b;
    for (TargetCost& x : c) x.total = x.d_t + x.tour_m;
  };
  tours(116.0, 113.0);
  ASSERT_EQ(s.choose(c), 0u);  // 121 against 121: the first cheapest
  tours(137.0, 113.0);
  for (std::size_t k = 0; k < ViewpointSelector::kTourMemory; ++k) EXPECT_EQ(s.choose(c), 0u) << "choice " << k;
  EXPECT_EQ(s.choose(c), 1u) << "a jump that lasts is taken";
  ViewpointSelector fresh(p);
  tours(137.0, 113.0);
  EXPECT_EQ(fresh.choose(c), 1u) << "without a history the tour counts as it is";
}

// Points on a line, distance |xi - xj|, every open tour from each start by brute force.
std::vector<double> lineMatrix(const std::vector<double>& x) {
  std::vector<double> d(x.size() * x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (std::size_t j = 0; j < x.size(); ++j) d[i * x.size() + j] = std::abs(x[i] - x[j]);
  }
  return d;
}

TEST(OnwardTourTest, PointsOnALineByHand) {
  // A = 0, B = 1, C = 2, D = 10. From A: A B C D = 10. From B: B A C D = 1 + 2 + 8 = 11.
  // From C: C B A D = 1 + 1 + 10 = 12. From D: D C B A = 10.
  const std::vector<double> t = onwardTourLengths(lineMatrix({0, 1, 2, 10}), 4);
  ASSERT_EQ(t.size(), 4u);
  EXPECT_DOUBLE_EQ(t[0], 10.0);
  EXPECT_DOUBLE_EQ(t[1], 11.0);
  EXPECT_DOUBLE_EQ(t[2], 12.0);
  EXPECT_DOUBLE_EQ(t[3], 10.0);
  // A pocket behind the start costs its way back: from 1 with stops at 0 and 5, going to the
  // pocket first (1 + 5) beats leaving it for last (4 + 5).
  EXPECT_DOUBLE_EQ(onwardTourLengths(lineMatrix({1, 0, 5}), 3)[0], 6.0);
  EXPECT_DOUBLE_EQ(onwardTourLengths(lineMatrix({7}), 1)[0], 0.0);
  EXPECT_THROW(onwardTourLengths({1.0, 2.0}, 2), InvalidParamsError);
}

TEST(OnwardTourTest, BetweenOptimumAndNearestNeighbourOnRandomPoints) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t n = 2 + trial % 6;  // 2..7: brute force stays small
    std::vector<Point2> pts(n);
    for (auto& q : pts) q = {u(rng), u(rng)};
    std::vector<double> d(n * n);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) d[i * n + j] = distance(pts[i], pts[j]);
    }
    const std::vector<double> got = onwardTourLengths(d, n);
    for (std::size_t s0 = 0; s0 < n; ++s0) {
      std::vector<std::size_t> rest;
      for (std::size_t j = 0; j < n; ++j) {
        if (j != s0) rest.push_back(j);
      }
      double best = std::numeric_limits<double>::infinity();
      do {
        double len = 0.0;
        std::size_t at = s0;
        for (const std::size_t j : rest) {
          len += d[at * n + j];
          at = j;
        }
        best = std::min(best, len);
      } while (std::next_permutation(rest.begin(), rest.end()));
      double nn = 0.0;
      std::vector<char> used(n, 0);
      used[s0] = 1;
      for (std::size_t at = s0, k = 1; k < n; ++k) {
        std::size_t next = n;
        for (std::size_t j = 0; j < n; ++j) {
          if (!used[j] && (next == n || d[at * n + j] < d[at * n + next])) next = j;
        }
        nn += d[at * n + next];
        used[next] = 1;
        at = next;
      }
      EXPECT_GE(got[s0], best - 1e-9) << "trial " << trial << " start " << s0;
      EXPECT_LE(got[s0], nn + 1e-9) << "trial " << trial << " start " << s0;
      if (n <= 3) {
        EXPECT_NEAR(got[s0], best, 1e-9) << "trial " << trial;
      }
    }
  }
}

TEST(ViewpointSelectorTest, ParamsValidated) {
  ViewpointParams p;
  p.switch_margin = 1.0;
  EXPECT_THROW(p.validate(), InvalidParamsError);
  p = {};
  p.tour_weight = -0.5;
  EXPECT_THROW(p.validate(), InvalidParamsError);
  p = {};
  p.tour_max_candidates = 1;
  EXPECT_THROW(p.validate(), InvalidParamsError);
  p = {};
  p.pocket_range_m = 0.0;
  EXPECT_THROW(p.validate(), InvalidParamsError);
  p = {};
  p.alpha = -1;
  EXPECT_THROW(ViewpointSelector{p}, InvalidParamsError);
}

// onwardTourOrders() as first written (nearest neighbour, then first-improvement 2-opt moves
// that keep the start, every distance read through an index function): the reference for the
// row-pointer version, which must make the same moves in the same order.
std::vector<std::vector<std::size_t>> referenceTourOrders(const std::vector<double>& d, std::size_t n) {
  auto at = [&](std::size_t a, std::size_t b) { return d[a * n + b]; };
  std::vector<std::vector<std::size_t>> out(n);
  for (std::size_t s = 0; s < n; ++s) {
    std::vector<std::size_t>& tour = out[s];
    std::vector<char> used(n, 0);
    tour.assign(1, s);
    used[s] = 1;
    while (tour.size() < n) {
      std::size_t next = n;
      for (std::size_t j = 0; j < n; ++j) {
        if (!used[j] && (next == n || at(tour.back(), j) < at(tour.back(), next))) next = j;
      }
      used[next] = 1;
      tour.push_back(next);
    }
    const std::size_t m = tour.size();
    for (bool improved = true; improved;) {
      improved = false;
      for (std::size_t i = 1; i + 1 < m; ++i) {
        for (std::size_t j = i + 1; j < m; ++j) {
          const double before = at(tour[i - 1], tour[i]) + (j + 1 < m ? at(tour[j], tour[j + 1]) : 0.0);
          const double after = at(tour[i - 1], tour[j]) + (j + 1 < m ? at(tour[i], tour[j + 1]) : 0.0);
          if (after < before - 1e-9) {
            std::reverse(tour.begin() + static_cast<std::ptrdiff_t>(i),
                         tour.begin() + static_cast<std::ptrdiff_t>(j) + 1);
            improved = true;
          }
        }
      }
    }
  }
  return out;
}

TEST(OnwardTourTest, OrdersEqualTheReferenceOnRandomMatrices) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(0.0, 30.0);
  for (const std::size_t n :
       {std::size_t{1}, std::size_t{2}, std::size_t{3}, std::size_t{7}, std::size_t{20}, std::size_t{40}}) {
    for (int trial = 0; trial < 4; ++trial) {
      // Points in the plane (ties and near-ties when snapped to a coarse grid), and asymmetric
      // detour factors as graph distances give.
      std::vector<double> d(n * n, 0.0);
      std::vector<std::pair<double, double>> p(n);
      for (auto& q : p) q = {trial % 2 ? std::round(u(rng)) : u(rng), trial % 2 ? std::round(u(rng)) : u(rng)};
      for (std::size_t a = 0; a < n; ++a) {
        for (std::size_t b = 0; b < n; ++b) {
          if (a != b)
            d[a * n + b] = std::hypot(p[a].first - p[b].first, p[a].second - p[b].second) *
                           (trial < 2 ? 1.0 : 1.0 + 0.01 * static_cast<double>((a * 7 + b) % 5));
        }
      }
      ASSERT_EQ(onwardTourOrders(d, n), referenceTourOrders(d, n)) << "n " << n << " trial " << trial;
    }
  }
}

}  // namespace
}  // namespace gvdtg::planner
