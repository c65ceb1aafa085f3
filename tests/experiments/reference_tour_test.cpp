// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/experiments/reference_tour.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "gvdtg/common/error.hpp"
#include "gvdtg/sim/world.hpp"
#include "sim/test_worlds.hpp"

namespace gvdtg::experiments {
namespace {

using sim::reachableFreeCells;
using sim::test::boxWorld;
using sim::test::fillRect;

// Two 3 m × 3 m rooms (60×60 free cells each) side by side, a 1 m thick wall at x = 61..80
// (3.05..4.05 m) with a 0.6 m wide door passage in cells y = 25..36 (1.25..1.85 m). No single point
// sees 95 % of both rooms: from inside a room the other one is seen only through the passage.
OccupancyGrid twoRooms() {
  OccupancyGrid g = boxWorld(142, 62);
  fillRect(g, 61, 1, 81, 61, CellState::Occupied);
  fillRect(g, 61, 25, 81, 37, CellState::Free);
  return g;
}

std::vector<double> euclidean(const std::vector<Point2>& p) {
  const std::size_t n = p.size();
  std::vector<double> d(n * n);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) d[a * n + b] = std::hypot(p[a].x - p[b].x, p[a].y - p[b].y);
  return d;
}

TEST(ReferenceTour, EmptyRoomNeedsOneViewpoint) {
  const OccupancyGrid g = boxWorld(62, 62);  // 3 m × 3 m inside
  ReferenceTourParams p;
  p.count_start_scan = false;
  const ReferenceTour r = computeReferenceTour(g, {1.55, 1.55, 0.0}, p);
  EXPECT_EQ(r.viewpoints.size(), 1u);
  EXPECT_GE(r.coverage, 0.95);
  // With the start scan counted, the centre of a convex 3 m room already sees everything in range.
  p.count_start_scan = true;
  const ReferenceTour s = computeReferenceTour(g, {1.55, 1.55, 0.0}, p);
  EXPECT_EQ(s.viewpoints.size(), 0u);
  EXPECT_GE(s.coverage, 0.95);
  EXPECT_DOUBLE_EQ(s.tour_length_m, 0.0);
}

TEST(ReferenceTour, VisibleCellsStopAtWalls) {
  const OccupancyGrid g = twoRooms();
  const std::vector<std::uint8_t> counted = reachableFreeCells(g, {1.5, 1.5}, 0.105);
  const Point2 p{2.525, 1.575};  // cell (50, 31), centred on the passage
  const std::vector<std::uint32_t> vis = visibleCells(g, p, counted, ReferenceTourParams{});
  ASSERT_FALSE(vis.empty());
  int in_b = 0;
  for (const std::uint32_t i : vis) {
    EXPECT_TRUE(counted[i]);
    const Point2 w = g.cellToWorld(g.cellOf(i));
    EXPECT_LE(std::hypot(w.x - p.x, w.y - p.y), 3.5 + 0.05);
    if (w.x > 4.05) {
      // A ray through both openings 1.525 m away (y 1.25..1.85) climbs at most 0.275 / 1.525 and
      // falls at most 0.325 / 1.525; a cell counts when the ray touches it (half a cell of slack).
      ++in_b;
      const double slope = w.y > p.y ? 0.275 / 1.525 : 0.325 / 1.525;
      EXPECT_LE(std::fabs(w.y - p.y), slope * (w.x - p.x + 0.025) + 0.025);
    }
  }
  EXPECT_GT(in_b, 0);
}

TEST(ReferenceTour, TwoRoomsNeedTwoViewpointsAndTheTourUsesTheDoor) {
  const OccupancyGrid g = twoRooms();
  ReferenceTourParams p;
  p.count_start_scan = false;
  const ReferenceTour r = computeReferenceTour(g, {1.0, 1.0, 0.0}, p);
  ASSERT_GE(r.viewpoints.size(), 2u);
  EXPECT_GE(r.coverage, p.coverage_target);
  bool in_a = false, in_b = false;
  for (const Point2& v : r.viewpoints) {
    in_a = in_a || v.x < 3.05;
    in_b = in_b || v.x > 4.05;
  }
  EXPECT_TRUE(in_a);
  EXPECT_TRUE(in_b);
  // Every polyline segment crossing a wall face (x = 3.05 or 4.05 m) does so inside the door (y 1.25..1.85 m).
  int crossings = 0;
  for (std::size_t k = 1; k < r.polyline.size(); ++k) {
    const Point2 a = r.polyline[k - 1], b = r.polyline[k];
    for (const double wx : {3.05, 4.05}) {
      if ((a.x - wx) * (b.x - wx) >= 0.0) continue;
      const double y = a.y + (b.y - a.y) * (wx - a.x) / (b.x - a.x);
      EXPECT_GT(y, 1.25);
      EXPECT_LT(y, 1.85);
      ++crossings;
    }
  }
  EXPECT_GE(crossings, 2);
  EXPECT_GE(r.grid_length_m, r.tour_length_m - 1e-9);
  EXPECT_GT(r.tour_time_s, r.tour_length_m / p.v_max_mps);
}

TEST(ReferenceTour, GreedySetCoverPicksLargestGainFirst) {
  const std::vector<std::vector<std::uint32_t>> sets{{0, 1}, {0, 1, 2}, {2, 3}, {3, 4, 5}, {0, 5}};
  std::vector<std::uint8_t> covered(6, 0);
  EXPECT_EQ(greedySetCover(sets, covered, 6), (std::vector<std::size_t>{1, 3}));
  EXPECT_EQ(std::count(covered.begin(), covered.end(), 1), 6);
  // A smaller target stops after the first pick; pre-covered elements do not count as gain.
  std::vector<std::uint8_t> c2(6, 0);
  EXPECT_EQ(greedySetCover(sets, c2, 3), (std::vector<std::size_t>{1}));
  std::vector<std::uint8_t> c3{1, 1, 1, 0, 0, 0};
  EXPECT_EQ(greedySetCover(sets, c3, 6), (std::vector<std::size_t>{3}));
}

TEST(ReferenceTour, OnDemandSetCoverMatchesHeldSets) {
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<std::uint32_t> elem(0, 49);
    std::vector<std::vector<std::uint32_t>> sets(30);
    for (auto& set : sets) {
      for (int k = 0; k < 8; ++k) set.push_back(elem(rng));
      std::sort(set.begin(), set.end());
      set.erase(std::unique(set.begin(), set.end()), set.end());
    }
    std::vector<std::uint8_t> a(50, 0), b(50, 0);
    const auto held = greedySetCover(sets, a, 45);
    const auto lazy = greedySetCover(
        sets.size(),
        [&](std::size_t i) {
          std::vector<std::uint32_t> r = sets[i];
          std::reverse(r.begin(), r.end());  // order must not matter
          return r;
        },
        b, 45);
    EXPECT_EQ(held, lazy) << "seed " << seed;
    EXPECT_EQ(a, b);
    // Greedy: each pick's gain is at least the gain any other set would have had at that moment.
    std::vector<std::uint8_t> c(50, 0);
    for (const std::size_t pick : held) {
      auto gain = [&](std::size_t s) {
        return std::count_if(sets[s].begin(), sets[s].end(), [&](std::uint32_t e) { return !c[e]; });
      };
      for (std::size_t s = 0; s < sets.size(); ++s) EXPECT_GE(gain(pick), gain(s));
      for (const std::uint32_t e : sets[pick]) c[e] = 1;
    }
  }
}

TEST(ReferenceTour, SetCoverReachesTargetOnRandomWorlds) {
  for (std::uint32_t seed = 1; seed <= 4; ++seed) {
    std::mt19937 rng(seed);
    OccupancyGrid g = boxWorld(100, 100);
    std::uniform_int_distribution<int> pos(5, 85), size(3, 12);
    for (int k = 0; k < 12; ++k) {
      const int x = pos(rng), y = pos(rng);
      fillRect(g, x, y, x + size(rng), y + size(rng), CellState::Occupied);
    }
    fillRect(g, 1, 1, 12, 12, CellState::Free);  // a clear start corner
    for (const double target : {0.9, 0.99}) {
      ReferenceTourParams p;
      p.coverage_target = target;
      const ReferenceTour r = computeReferenceTour(g, {0.3, 0.3, 0.0}, p);
      EXPECT_GE(r.coverage, target) << "seed " << seed;
      EXPECT_EQ(r.polyline.front().x, 0.3);
      // Every viewpoint is a polyline vertex (the tour visits it).
      for (const Point2& v : r.viewpoints) {
        EXPECT_TRUE(std::any_of(r.polyline.begin(), r.polyline.end(),
                                [&](const Point2& q) { return std::hypot(q.x - v.x, q.y - v.y) < 1e-9; }));
      }
    }
  }
}

TEST(ReferenceTour, TwoOptNeverLengthensTheNearestNeighbourTour) {
  int improved = 0;
  for (std::uint32_t seed = 1; seed <= 60; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 10.0);
    const std::size_t n = 3 + seed % 15;
    std::vector<Point2> pts(n);
    for (Point2& q : pts) q = {u(rng), u(rng)};
    const std::vector<double> d = euclidean(pts);
    std::vector<std::size_t> tour = nearestNeighbourTour(d, n);
    ASSERT_EQ(tour.front(), 0u);
    std::vector<std::size_t> sorted = tour;
    std::sort(sorted.begin(), sorted.end());
    std::vector<std::size_t> all(n);
    std::iota(all.begin(), all.end(), 0);
    ASSERT_EQ(sorted, all);
    const double nn = tourLength(d, n, tour);
    twoOpt(d, n, tour);
    EXPECT_EQ(tour.front(), 0u);
    const double opt = tourLength(d, n, tour);
    EXPECT_LE(opt, nn + 1e-9);
    improved += opt < nn - 1e-6 ? 1 : 0;
  }
  EXPECT_GT(improved, 0);
}

TEST(ReferenceTour, TwoOptUncrossesAHandmadeTour) {
  // Start 0 at the origin; 1 = (1,0), 2 = (1,1), 3 = (2,0), 4 = (2,1). The tour 0,1,4,2,3 crosses
  // itself between 1→4 and 2→3; the reversal of [4,2] gives 0,1,2,4,3 (1 + 1 + 1 + 1 = 4).
  const std::vector<Point2> pts{{0, 0}, {1, 0}, {1, 1}, {2, 0}, {2, 1}};
  const std::vector<double> d = euclidean(pts);
  std::vector<std::size_t> tour{0, 1, 4, 2, 3};
  twoOpt(d, 5, tour);
  EXPECT_NEAR(tourLength(d, 5, tour), 4.0, 1e-12);
}

TEST(ReferenceTour, Deterministic) {
  const OccupancyGrid g = twoRooms();
  const ReferenceTour a = computeReferenceTour(g, {1.0, 1.0, 0.3});
  const ReferenceTour b = computeReferenceTour(g, {1.0, 1.0, 0.3});
  ASSERT_EQ(a.viewpoints.size(), b.viewpoints.size());
  for (std::size_t i = 0; i < a.viewpoints.size(); ++i) {
    EXPECT_EQ(a.viewpoints[i].x, b.viewpoints[i].x);
    EXPECT_EQ(a.viewpoints[i].y, b.viewpoints[i].y);
  }
  EXPECT_EQ(a.tour_length_m, b.tour_length_m);
  EXPECT_EQ(a.tour_time_s, b.tour_time_s);
}

TEST(ReferenceTour, ThreadsAndTheExactLegBoundDoNotChangeTheTourOnASmallMap) {
  const OccupancyGrid g = twoRooms();
  const ReferenceTour one = computeReferenceTour(g, {1.0, 1.0, 0.3});
  ReferenceTourParams p;
  p.threads = 2;
  const ReferenceTour two = computeReferenceTour(g, {1.0, 1.0, 0.3}, p);
  EXPECT_EQ(one.viewpoints, two.viewpoints);
  EXPECT_EQ(one.tour_length_m, two.tour_length_m);
  EXPECT_EQ(one.estimated_pairs, 0u);  // every pair lies within exact_leg_m
  // With a bound below the pairs' distances they are estimated, by lower bounds: the tour drives
  // the same legs here (two viewpoints), so the driven length is the same.
  p.exact_leg_m = 0.5;
  const ReferenceTour bounded = computeReferenceTour(g, {1.0, 1.0, 0.3}, p);
  EXPECT_GT(bounded.estimated_pairs, 0u);
  EXPECT_EQ(bounded.viewpoints.size(), one.viewpoints.size());
  EXPECT_NEAR(bounded.tour_length_m, one.tour_length_m, 1e-9);
}

TEST(ReferenceTour, TooManyCandidatesMakeTheLatticeCoarserAndTheCoverStillReachesTheTarget) {
  const OccupancyGrid g = twoRooms();
  const ReferenceTour fine = computeReferenceTour(g, {1.0, 1.0, 0.3});
  EXPECT_DOUBLE_EQ(fine.spacing_m, 0.25);
  ReferenceTourParams p;
  p.max_candidates = fine.candidates / 4;
  const ReferenceTour coarse = computeReferenceTour(g, {1.0, 1.0, 0.3}, p);
  EXPECT_LE(coarse.candidates, p.max_candidates);
  EXPECT_GT(coarse.spacing_m, 0.25);
  EXPECT_GE(coarse.coverage, 0.95);
}

TEST(ReferenceTour, RejectsBadInput) {
  const OccupancyGrid g = boxWorld(62, 62);
  ReferenceTourParams p;
  p.coverage_target = 1.5;
  EXPECT_THROW(computeReferenceTour(g, {1.5, 1.5, 0.0}, p), InvalidParamsError);
  p = {};
  p.max_candidates = 0;
  EXPECT_THROW(computeReferenceTour(g, {1.5, 1.5, 0.0}, p), InvalidParamsError);
  p = {};
  p.threads = 0;
  EXPECT_THROW(computeReferenceTour(g, {1.5, 1.5, 0.0}, p), InvalidParamsError);
  p = {};
  p.exact_leg_m = -1.0;
  EXPECT_THROW(computeReferenceTour(g, {1.5, 1.5, 0.0}, p), InvalidParamsError);
  EXPECT_THROW(computeReferenceTour(g, {10.0, 1.5, 0.0}), InvalidParamsError);
  EXPECT_THROW(computeReferenceTour(g, {0.07, 1.5, 0.0}), InvalidParamsError);  // inside the inflated wall
}

}  // namespace
}  // namespace gvdtg::experiments
