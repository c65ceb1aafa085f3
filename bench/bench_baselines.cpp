// SPDX-License-Identifier: BSD-3-Clause
// Planning time of the grid baselines on a 400 x 400 (20 m x 20 m) explored map: half of it
// known with random obstacles, the other half unknown.
#include <benchmark/benchmark.h>

#include <random>

#include "gvdtg/baselines/explore_lite.hpp"
#include "gvdtg/baselines/nearest_frontier.hpp"

namespace {

using gvdtg::CellState;
using gvdtg::OccupancyGrid;

OccupancyGrid halfExplored() {
  OccupancyGrid g(400, 400, 0.05, {}, CellState::Unknown);
  std::mt19937 rng(7);
  for (int y = 0; y < 400; ++y)
    for (int x = 0; x < 200; ++x) g(x, y) = (x < 4 || y < 4 || y >= 396) ? CellState::Occupied : CellState::Free;
  for (int k = 0; k < 40; ++k) {
    const int x0 = 10 + static_cast<int>(rng() % 170), y0 = 10 + static_cast<int>(rng() % 370);
    const int w = 5 + static_cast<int>(rng() % 30), h = 5 + static_cast<int>(rng() % 30);
    for (int y = y0; y < std::min(400, y0 + h); ++y)
      for (int x = x0; x < std::min(200, x0 + w); ++x) g(x, y) = CellState::Occupied;
  }
  return g;
}

template <class Planner>
void BM_Plan(benchmark::State& state) {
  const OccupancyGrid g = halfExplored();
  Planner planner;
  const gvdtg::Pose2 robot{1.0, 1.0, 0.0};
  if (planner.plan({g, robot, 0.0}).status != gvdtg::PlanStatus::Goal) {
    state.SkipWithError("the bench map gives no goal");
    return;
  }
  for (auto _ : state) {
    auto plan = planner.plan({g, robot, 0.0});
    benchmark::DoNotOptimize(plan);
  }
}
BENCHMARK_TEMPLATE(BM_Plan, gvdtg::baselines::NearestFrontier)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_Plan, gvdtg::baselines::ExploreLite)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
