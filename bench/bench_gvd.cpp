// SPDX-License-Identifier: BSD-3-Clause
// GVD stage benchmarks: full build, one incremental update after one scan-sized change, and node
// counts of hierarchical + coverage-aware sampling against uniform dense sampling.
// Run: build/bench/bench_gvd --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "gvdtg/io/map_io.hpp"

#include <cmath>
#include <random>
#include <vector>

#include "gvdtg/grid/grid_algorithms.hpp"
#include "gvdtg/grid/map_delta.hpp"
#include "gvdtg/gvd/denoiser.hpp"
#include "gvdtg/gvd/hierarchical_sampler.hpp"

namespace {

using namespace gvdtg;

constexpr double kRes = 0.05;
constexpr int kSize = 400;  // 20 m × 20 m, like S4

void box(OccupancyGrid& g, int x0, int y0, int x1, int y1) {
  for (int y = std::max(0, y0); y < std::min(g.height(), y1); ++y)
    for (int x = std::max(0, x0); x < std::min(g.width(), x1); ++x) g(x, y) = CellState::Occupied;
}

// An S4-like complex world, deterministic: 4×4 rooms of 5 m separated by 0.1 m walls with 1 m
// doors, plus furniture-sized boxes and round posts inside the rooms.
OccupancyGrid s4Like() {
  OccupancyGrid g(kSize, kSize, kRes, {}, CellState::Free);
  std::mt19937 rng(4);
  const int room = kSize / 4;
  std::uniform_int_distribution<int> door(10, room - 30);
  for (int k = 1; k < 4; ++k) {
    const int w = k * room;
    for (int j = 0; j < 4; ++j) {
      const int d = j * room + door(rng);
      box(g, w - 1, j * room, w + 1, d);  // vertical wall with a door
      box(g, w - 1, d + 20, w + 1, (j + 1) * room);
      const int e = j * room + door(rng);
      box(g, j * room, w - 1, e, w + 1);  // horizontal wall with a door
      box(g, e + 20, w - 1, (j + 1) * room, w + 1);
    }
  }
  std::uniform_int_distribution<int> p(0, kSize - 1), s(4, 16);
  for (int k = 0; k < 70; ++k) {
    const int x = p(rng), y = p(rng);
    box(g, x, y, x + s(rng), y + s(rng) / 2);
  }
  for (int k = 0; k < 60; ++k) {
    const int cx = p(rng), cy = p(rng);
    for (const CellIndex& o : diskOffsets(2.0))
      if (g.inBounds(cx + o.x, cy + o.y)) g(cx + o.x, cy + o.y) = CellState::Occupied;
  }
  return g;
}

// The built-in map S4 (all known); the generated stand-in only if the map file is missing.
OccupancyGrid s4() {
  const std::string path = std::string(GVDTG_SOURCE_DIR) + "/maps/S4.yaml";
  if (std::filesystem::exists(path)) return io::loadMap(path).grid;
  return s4Like();
}

const OccupancyGrid& world() {
  static const OccupancyGrid g = s4();
  return g;
}

Pose2 centre() {
  return {kSize * kRes / 2, kSize * kRes / 2, 0.0};
}

gvd::SamplerParams uniformDense() {
  gvd::SamplerParams p;
  p.step_low_cells = 1;
  p.step_high_cells = 1;
  p.hierarchy = false;
  p.coverage = false;
  return p;
}

void BM_FullBuild(benchmark::State& state, gvd::SamplerParams params) {
  gvd::HierarchicalSampler s(params);
  for (auto _ : state) {
    s.rebuild(world(), centre(), 0);
    benchmark::DoNotOptimize(s.size());
  }
  state.counters["nodes"] = static_cast<double>(s.size());
  state.counters["candidates"] = static_cast<double>(s.lastStats().candidates);
  // Free cells of the map with no node disk over them (coverage of the node disks themselves).
  std::vector<std::uint8_t> in_disk(world().size(), 0);
  for (const GvdNode& n : s.nodes())
    for (const CellIndex& o : diskOffsets(n.radius_m / kRes))
      if (world().inBounds(n.cell.x + o.x, n.cell.y + o.y)) in_disk[world().index(n.cell.x + o.x, n.cell.y + o.y)] = 1;
  double free = 0, hit = 0;
  for (std::size_t i = 0; i < world().size(); ++i)
    if (world()[i] == CellState::Free) {
      free += 1;
      hit += in_disk[i];
    }
  state.counters["disk_coverage"] = hit / free;
}
// Hierarchical + coverage-aware sampling, project defaults.
BENCHMARK_CAPTURE(BM_FullBuild, hierarchical, gvd::SamplerParams{})->Unit(benchmark::kMillisecond);
// Uniform dense sampling: Δs_l = Δs_h = 1, no coverage map.
BENCHMARK_CAPTURE(BM_FullBuild, uniform_dense, uniformDense())->Unit(benchmark::kMillisecond)->Iterations(3);

// An exploration of the world: the robot walks a lawnmower path and each step reveals the 7 m
// disk (3.5 m lidar range) around it. Precomputed maps; each iteration times one update.
struct Exploration {
  std::vector<OccupancyGrid> maps;
  std::vector<MapDelta> deltas;
  std::vector<Pose2> poses;
};

const Exploration& exploration() {
  static const Exploration e = [] {
    Exploration ex;
    OccupancyGrid known(kSize, kSize, kRes);
    const auto disk = diskOffsets(70.0);
    const int steps = 80;
    for (int k = 0; k < steps; ++k) {
      // Zig-zag rows at y = 60, 200, 340; 0.2 m per step (1 s of travel at 0.2 m/s... ~4 cells).
      const double t = static_cast<double>(k) / steps * 3.0;
      const int row = static_cast<int>(t);
      const double f = t - row;
      const int x = 40 + static_cast<int>((row % 2 == 0 ? f : 1.0 - f) * 320);
      const int y = 60 + row * 140;
      OccupancyGrid next = known;
      for (const CellIndex& o : disk)
        if (next.inBounds(x + o.x, y + o.y)) next(x + o.x, y + o.y) = world()(x + o.x, y + o.y);
      ex.deltas.push_back(diff(known, next));
      ex.maps.push_back(next);
      ex.poses.push_back({x * kRes, y * kRes, 0.0});
      known = next;
    }
    return ex;
  }();
  return e;
}

void BM_IncrementalUpdate(benchmark::State& state) {
  const Exploration& ex = exploration();
  const std::size_t warm = 20;  // time the updates of an exploration well under way
  gvd::HierarchicalSampler s;
  std::size_t k = ex.maps.size();
  double changed = 0, n = 0, cands = 0;
  for (auto _ : state) {
    if (k == ex.maps.size()) {
      state.PauseTiming();
      s = gvd::HierarchicalSampler();
      for (k = 0; k < warm; ++k) s.update(ex.maps[k], ex.deltas[k], ex.poses[k], static_cast<int>(k));
      state.ResumeTiming();
    }
    s.update(ex.maps[k], ex.deltas[k].bbox, ex.poses[k], static_cast<int>(k));
    changed += static_cast<double>(ex.deltas[k].changed.size());
    cands += static_cast<double>(s.lastStats().candidates);
    n += 1;
    ++k;
  }
  state.counters["changed_cells"] = changed / n;
  state.counters["candidates"] = cands / n;
  state.counters["nodes"] = static_cast<double>(s.size());
}
BENCHMARK(BM_IncrementalUpdate)->Unit(benchmark::kMicrosecond);

// The same updates with a full recomputation each time (what the incremental path avoids).
void BM_FullRecomputePerScan(benchmark::State& state) {
  const Exploration& ex = exploration();
  gvd::HierarchicalSampler s;
  std::size_t k = 20;
  for (auto _ : state) {
    s.rebuild(ex.maps[k], ex.poses[k], static_cast<int>(k));
    k = k + 1 == ex.maps.size() ? 20 : k + 1;
  }
  state.counters["nodes"] = static_cast<double>(s.size());
}
BENCHMARK(BM_FullRecomputePerScan)->Unit(benchmark::kMillisecond);

void BM_DenoiseIncrement(benchmark::State& state) {
  const Exploration& ex = exploration();
  gvd::Denoiser d;
  std::size_t k = ex.maps.size();
  for (auto _ : state) {
    if (k == ex.maps.size()) {
      state.PauseTiming();
      d.reset();
      for (k = 0; k < 20; ++k) d.update(ex.maps[k], ex.deltas[k]);
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(d.update(ex.maps[k], ex.deltas[k]));
    ++k;
  }
}
BENCHMARK(BM_DenoiseIncrement)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
