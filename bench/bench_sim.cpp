// SPDX-License-Identifier: BSD-3-Clause
// Cost of the simulator's per-step work on a 20 m × 20 m map at 0.05 m (400 × 400 cells).
#include <benchmark/benchmark.h>

#include <random>

#include "gvdtg/sim/lidar.hpp"
#include "gvdtg/sim/mapper.hpp"
#include "gvdtg/sim/world.hpp"

namespace {

using namespace gvdtg;

// Walls around, 60 random 0.2–1 m boxes inside (seeded), the centre kept free.
OccupancyGrid clutteredWorld() {
  OccupancyGrid g(400, 400, 0.05, {}, CellState::Free);
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> pos(5, 390), size(4, 20);
  for (int k = 0; k < 60; ++k) {
    const int x0 = pos(rng), y0 = pos(rng), w = size(rng), h = size(rng);
    for (int y = y0; y < std::min(400, y0 + h); ++y)
      for (int x = x0; x < std::min(400, x0 + w); ++x)
        if (std::abs(x - 200) > 10 || std::abs(y - 200) > 10) g(x, y) = CellState::Occupied;
  }
  for (int i = 0; i < 400; ++i) g(i, 0) = g(i, 399) = g(0, i) = g(399, i) = CellState::Occupied;
  return g;
}

void BM_LidarScan(benchmark::State& state) {
  const OccupancyGrid g = clutteredWorld();
  sim::LidarParams p;
  if (state.range(0) == 360) p.fov_rad = 2.0 * M_PI;
  sim::Lidar lidar(p, 1);
  double yaw = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(lidar.scan(g, {10.0, 10.0, yaw}));
    yaw += 0.01;
  }
  state.SetLabel(std::to_string(lidar.beamCount()) + " beams");
}
BENCHMARK(BM_LidarScan)->Arg(270)->Arg(360)->Unit(benchmark::kMicrosecond);

void BM_MapperIntegrate(benchmark::State& state) {
  const OccupancyGrid g = clutteredWorld();
  sim::Lidar lidar(sim::LidarParams{}, 1);
  const sim::Scan scan = lidar.scan(g, {10.0, 10.0, 0.3});
  sim::LogOddsMapper mapper(400, 400, 0.05, {}, sim::MapperParams{});
  for (auto _ : state) benchmark::DoNotOptimize(mapper.integrate(scan));
}
BENCHMARK(BM_MapperIntegrate)->Unit(benchmark::kMicrosecond);

void BM_ReachableFreeCells(benchmark::State& state) {
  const OccupancyGrid g = clutteredWorld();
  for (auto _ : state) benchmark::DoNotOptimize(sim::reachableFreeCells(g, {10.0, 10.0}, 0.105));
}
BENCHMARK(BM_ReachableFreeCells)->Unit(benchmark::kMillisecond);

}  // namespace
BENCHMARK_MAIN();
