// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/topology/free_space_probe.hpp"

#include <gtest/gtest.h>

#include <random>

#include "gvdtg/grid/grid_algorithms.hpp"

namespace gvdtg::topology {
namespace {

// The probe answers what comparing LazyComponents labels answers (the test TopoGraph's A*
// fallback relied on before), on random masks and random query sequences: the exhausted
// components it keeps between queries must not change any later answer.
TEST(FreeSpaceProbeTest, MatchesLazyComponentsOnRandomMasksAndQuerySequences) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 60; ++trial) {
    const int w = 5 + static_cast<int>(rng() % 40), h = 5 + static_cast<int>(rng() % 40);
    const OccupancyGrid g(w, h, 0.05, {}, CellState::Free);
    const double density = 0.2 + 0.5 * static_cast<double>(rng() % 100) / 100.0;
    std::bernoulli_distribution wall(density);
    std::vector<std::uint8_t> blocked(g.size(), 0);
    for (auto& b : blocked) b = wall(rng) ? 1 : 0;
    // A few walls across the map: large components split in two (the interesting case).
    for (int k = 0; k < 2; ++k) {
      const int x = static_cast<int>(rng() % static_cast<unsigned>(w));
      for (int y = 0; y < h; ++y) blocked[g.index(x, y)] = 1;
    }
    LazyComponents ref(g, blocked);
    FreeSpaceProbe probe(g, blocked);
    std::uniform_int_distribution<int> px(-1, w), py(-1, h);  // also just outside the grid
    for (int q = 0; q < 300; ++q) {
      const CellIndex a{px(rng), py(rng)}, b{px(rng), py(rng)};
      const int la = ref.of(a), lb = ref.of(b);
      const bool want = la >= 0 && la == lb;
      ASSERT_EQ(probe.sameComponent(a, b), want)
          << "trial " << trial << " query " << q << " (" << a.x << "," << a.y << ") (" << b.x << "," << b.y << ")";
    }
  }
}

// Probes that share their marks (one per planning cycle, each on the cycle's mask, the grid
// growing and shrinking between them) answer as fresh probes do: the marks an earlier probe
// left, exhausted components included, count as unvisited for the next.
TEST(FreeSpaceProbeTest, ProbesSharingMarksAcrossMasksAndGridSizesMatchLazyComponents) {
  std::mt19937 rng(11);
  FreeSpaceProbe::Marks marks;
  for (int cycle = 0; cycle < 80; ++cycle) {
    const int w = 5 + static_cast<int>(rng() % 30), h = 5 + static_cast<int>(rng() % 30);
    const OccupancyGrid g(w, h, 0.05, {}, CellState::Free);
    std::bernoulli_distribution wall(0.35);
    std::vector<std::uint8_t> blocked(g.size(), 0);
    for (auto& b : blocked) b = wall(rng) ? 1 : 0;
    const int x = static_cast<int>(rng() % static_cast<unsigned>(w));
    for (int y = 0; y < h; ++y) blocked[g.index(x, y)] = 1;
    LazyComponents ref(g, blocked);
    FreeSpaceProbe probe(g, blocked, marks);
    std::uniform_int_distribution<int> px(0, w - 1), py(0, h - 1);
    for (int q = 0; q < 100; ++q) {
      const CellIndex a{px(rng), py(rng)}, b{px(rng), py(rng)};
      const int la = ref.of(a), lb = ref.of(b);
      ASSERT_EQ(probe.sameComponent(a, b), la >= 0 && la == lb)
          << "cycle " << cycle << " query " << q << " (" << a.x << "," << a.y << ") (" << b.x << "," << b.y << ")";
    }
  }
  EXPECT_GT(marks.next, 80u * 2u) << "the probes gave out search ids from the shared counter";
}

// Diagonal moves need both straight neighbours free (LazyComponents' rule), both ways.
TEST(FreeSpaceProbeTest, DiagonalThroughACornerIsNotAMove) {
  const OccupancyGrid g(3, 3, 0.05, {}, CellState::Free);
  std::vector<std::uint8_t> blocked(g.size(), 1);
  blocked[g.index(0, 0)] = blocked[g.index(1, 1)] = 0;
  FreeSpaceProbe probe(g, blocked);
  EXPECT_FALSE(probe.sameComponent({0, 0}, {1, 1}));
  EXPECT_FALSE(probe.sameComponent({1, 1}, {0, 0}));
  blocked[g.index(1, 0)] = 0;
  FreeSpaceProbe open(g, blocked);
  EXPECT_TRUE(open.sameComponent({0, 0}, {1, 1}));
  EXPECT_TRUE(open.sameComponent({1, 1}, {0, 0}));
  EXPECT_TRUE(open.sameComponent({1, 0}, {1, 0}));
  EXPECT_FALSE(open.sameComponent({2, 2}, {2, 2}));  // blocked
}

// A small pocket against a large free area: "no" costs the pocket, not the area.
TEST(FreeSpaceProbeTest, SeparatedPocketCostsThePocketNotTheWholeArea) {
  const OccupancyGrid g(200, 200, 0.05, {}, CellState::Free);
  std::vector<std::uint8_t> blocked(g.size(), 0);
  for (int k = 0; k < 5; ++k) blocked[g.index(k, 5)] = blocked[g.index(5, k)] = 1;  // a 5x5 pocket at the corner
  FreeSpaceProbe probe(g, blocked);
  EXPECT_FALSE(probe.sameComponent({1, 1}, {150, 150}));
  EXPECT_LE(probe.visited(), 2u * 25u + 2u);
  EXPECT_FALSE(probe.sameComponent({150, 150}, {2, 3}));  // the pocket is labelled now: no search
  EXPECT_LE(probe.visited(), 2u * 25u + 2u);
  EXPECT_TRUE(probe.sameComponent({10, 10}, {12, 10}));
}

}  // namespace
}  // namespace gvdtg::topology
