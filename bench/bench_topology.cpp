// SPDX-License-Identifier: BSD-3-Clause
// Topology stage benchmarks: neighbour search (KD-tree vs linear scan) at 1k/10k/100k nodes,
// full clustering with each index, and the per-cycle clustering + graph update during a simulated
// exploration of an S4-like world (incremental vs rebuilt every cycle), with the cache hit rate.
// Run: build/bench/bench_topology --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "gvdtg/grid/map_delta.hpp"
#include "gvdtg/topology/connectivity_oracle.hpp"
#include "gvdtg/topology/mean_shift.hpp"
#include "gvdtg/topology/point_index.hpp"
#include "gvdtg/topology/topo_graph.hpp"

namespace {

using namespace gvdtg;
using namespace gvdtg::topology;

constexpr double kRes = 0.05;
constexpr int kSize = 400;  // 20 m × 20 m

void box(OccupancyGrid& g, int x0, int y0, int x1, int y1) {
  for (int y = std::max(0, y0); y < std::min(g.height(), y1); ++y) {
    for (int x = std::max(0, x0); x < std::min(g.width(), x1); ++x) g(x, y) = CellState::Occupied;
  }
}

// 4×4 rooms of 5 m, 0.1 m walls with 1 m doors, a few boxes per room (deterministic).
OccupancyGrid s4Like() {
  OccupancyGrid g(kSize, kSize, kRes, {}, CellState::Free);
  box(g, 0, 0, kSize, 2);
  box(g, 0, kSize - 2, kSize, kSize);
  box(g, 0, 0, 2, kSize);
  box(g, kSize - 2, 0, kSize, kSize);
  for (int k = 1; k < 4; ++k) {
    const int w = k * 100;
    for (int r = 0; r < 4; ++r) {
      box(g, w - 1, r * 100, w + 1, r * 100 + 40);  // vertical wall segments, door at 40..60
      box(g, w - 1, r * 100 + 60, w + 1, r * 100 + 100);
      box(g, r * 100, w - 1, r * 100 + 40, w + 1);  // horizontal
      box(g, r * 100 + 60, w - 1, r * 100 + 100, w + 1);
    }
  }
  std::mt19937 rng(4);
  std::uniform_int_distribution<int> off(15, 75);
  std::uniform_int_distribution<int> sz(4, 14);
  for (int rx = 0; rx < 4; ++rx) {
    for (int ry = 0; ry < 4; ++ry) {
      for (int k = 0; k < 2; ++k) {
        const int x = rx * 100 + off(rng);
        const int y = ry * 100 + off(rng);
        box(g, x, y, x + sz(rng), y + sz(rng));
      }
    }
  }
  return g;
}

std::vector<double> clearance(const OccupancyGrid& g) {
  cv::Mat free(g.height(), g.width(), CV_8U);
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) free.at<std::uint8_t>(y, x) = g(x, y) == CellState::Free ? 255 : 0;
  }
  cv::Mat dist;
  cv::distanceTransform(free, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  std::vector<double> out(g.size());
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x)
      out[g.index(x, y)] = std::max(0.0, (dist.at<float>(y, x) - 0.5) * g.resolution());
  }
  return out;
}

// Coverage-style nodes (a stand-in for the GVD sampler): candidates on a 4-cell lattice, largest
// clearance first, accepted when outside every accepted disk; r >= 0.15 m.
std::vector<GvdNode> coverageNodes(const OccupancyGrid& g) {
  const std::vector<double> c = clearance(g);
  std::vector<std::size_t> cand;
  for (int y = 2; y < g.height(); y += 4) {
    for (int x = 2; x < g.width(); x += 4) {
      if (c[g.index(x, y)] >= 0.15) cand.push_back(g.index(x, y));
    }
  }
  std::stable_sort(cand.begin(), cand.end(), [&](std::size_t a, std::size_t b) { return c[a] > c[b]; });
  std::vector<GvdNode> out;
  PointIndex idx;
  std::vector<Neighbour> nb;
  for (const std::size_t i : cand) {
    const Point2 p = g.cellToWorld(g.cellOf(i));
    idx.radiusSearch(p, 2.0, nb);
    bool covered = false;
    for (const Neighbour& n : nb) covered |= std::sqrt(n.distance_sq) < out[static_cast<std::size_t>(n.id)].radius_m;
    if (covered) continue;
    GvdNode n;
    n.id = static_cast<int>(out.size());
    n.cell = g.cellOf(i);
    n.position = p;
    n.radius_m = std::min(c[i], 1.75);
    idx.insert(n.id, p);
    out.push_back(n);
  }
  return out;
}

std::vector<Point2> uniformPoints(std::size_t n, std::uint32_t seed) {
  // Density 4 points/m² whatever n: the neighbourhood size stays fixed while n grows.
  const double side = std::sqrt(static_cast<double>(n) / 4.0);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, side);
  std::vector<Point2> pts(n);
  for (auto& p : pts) p = {u(rng), u(rng)};
  return pts;
}

// Radius query (r = 1.5 m, ~28 neighbours) over n points: KD-tree (arg 0) vs linear scan (arg 1).
void BM_NeighbourSearch(benchmark::State& state) {
  const auto kind = state.range(0) == 0 ? PointIndex::Kind::KdTree : PointIndex::Kind::Linear;
  const auto n = static_cast<std::size_t>(state.range(1));
  const std::vector<Point2> pts = uniformPoints(n, 1);
  PointIndex idx(kind);
  for (std::size_t i = 0; i < n; ++i) idx.insert(static_cast<int>(i), pts[i]);
  std::vector<Neighbour> out;
  std::size_t q = 0;
  std::size_t found = 0;
  for (auto _ : state) {
    idx.radiusSearch(pts[q++ % n], 1.5, out);
    found += out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["queries/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["neighbours"] = static_cast<double>(found) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_NeighbourSearch)
    ->ArgNames({"linear", "nodes"})
    ->Args({0, 1000})
    ->Args({1, 1000})  // 1k nodes
    ->Args({0, 10000})
    ->Args({1, 10000})  // 10k nodes
    ->Args({0, 100000})
    ->Args({1, 100000});  // 100k nodes

// Full constrained clustering of n random free-cell nodes in the S4-like world, KD vs linear.
void BM_MeanShiftCompute(benchmark::State& state) {
  const bool linear = state.range(0) != 0;
  const auto n = static_cast<std::size_t>(state.range(1));
  const OccupancyGrid g = s4Like();
  const std::vector<double> c = clearance(g);
  std::vector<std::size_t> cand;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (c[i] >= 0.15) cand.push_back(i);
  }
  std::mt19937 rng(2);
  std::shuffle(cand.begin(), cand.end(), rng);
  std::vector<GvdNode> nodes;
  for (std::size_t k = 0; k < std::min(n, cand.size()); ++k) {
    GvdNode v;
    v.id = static_cast<int>(k);
    v.cell = g.cellOf(cand[k]);
    v.position = g.cellToWorld(v.cell);
    v.radius_m = c[cand[k]];
    nodes.push_back(v);
  }
  MeanShiftParams p;
  p.use_kdtree = !linear;
  MeanShiftStats s;
  for (auto _ : state) {
    ConnectivityOracle o;
    o.reset(g);
    MeanShift ms(p);
    s = ms.compute(nodes, o);
    state.counters["hit_rate"] = o.stats().hitRate();
  }
  state.counters["centres"] = static_cast<double>(s.centres);
  state.counters["bandwidth_m"] = s.bandwidth_m;
}
BENCHMARK(BM_MeanShiftCompute)
    ->ArgNames({"linear", "nodes"})
    ->Args({0, 500})
    ->Args({1, 500})
    ->Args({0, 1000})
    ->Args({1, 1000})
    ->Unit(benchmark::kMillisecond);

// The robot's stops: a serpentine through the four rows of rooms.
std::vector<Point2> serpentineRoute() {
  std::vector<Point2> route;
  for (int ry = 0; ry < 4; ++ry) {
    for (int k = 0; k <= 18; ++k) {
      const double x = ry % 2 == 0 ? 0.5 + k : 18.5 - k;
      route.push_back({x + 0.5, 2.5 + 5.0 * ry});
    }
  }
  return route;
}

// A simulated exploration of the S4-like world: the robot sweeps the rooms in a serpentine, each
// cycle reveals a 3.5 m disk (lidar range) around it; nodes appear when their cell is known.
// arg 0: incremental updates (MeanShift::update + TopoGraph::update); arg 1: both rebuilt from
// scratch every cycle. Counters: mean wall time per cycle, seeds per cycle, cache hit rate.
void BM_ExplorationCycle(benchmark::State& state) {
  const bool rebuild = state.range(0) != 0;
  const OccupancyGrid truth = s4Like();
  const std::vector<GvdNode> all = coverageNodes(truth);
  const std::vector<Point2> route = serpentineRoute();
  double total_ms = 0.0;
  double seeds = 0.0;
  double hit_rate = 0.0;
  std::size_t centres = 0;
  std::size_t components = 0;
  std::size_t cycles = 0;
  for (auto _ : state) {
    OccupancyGrid known(truth.width(), truth.height(), truth.resolution());
    OccupancyGrid prev;
    ConnectivityOracle o;
    MeanShift ms;
    TopoGraph graph;
    std::vector<std::uint8_t> held(all.size(), 0);
    double ms_sum = 0.0;
    double seed_sum = 0.0;
    for (const Point2& robot : route) {
      const CellIndex rc = truth.worldToCell(robot);
      const int r = static_cast<int>(3.5 / kRes);
      for (int y = std::max(0, rc.y - r); y < std::min(kSize, rc.y + r); ++y) {
        for (int x = std::max(0, rc.x - r); x < std::min(kSize, rc.x + r); ++x) {
          if ((x - rc.x) * (x - rc.x) + (y - rc.y) * (y - rc.y) <= r * r) known(x, y) = truth(x, y);
        }
      }
      const auto t0 = std::chrono::steady_clock::now();
      const MapDelta md = o.update(known, diff(prev, known));
      std::vector<GvdNode> added;
      for (const GvdNode& n : all) {
        if (!held[static_cast<std::size_t>(n.id)] && known(n.cell.x, n.cell.y) != CellState::Unknown) {
          added.push_back(n);
          held[static_cast<std::size_t>(n.id)] = 1;
        }
      }
      if (rebuild) {
        std::vector<GvdNode> current;
        for (const GvdNode& n : all) {
          if (held[static_cast<std::size_t>(n.id)]) current.push_back(n);
        }
        seed_sum += static_cast<double>(ms.compute(current, o).seeds_run);
        graph.rebuild(ms, o);
      } else {
        seed_sum += static_cast<double>(ms.update(added, {}, md, o).seeds_run);
        graph.update(ms, added, {}, md, o);
      }
      ms_sum += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      prev = known;
    }
    total_ms = ms_sum;
    seeds = seed_sum;
    hit_rate = o.stats().hitRate();
    centres = ms.topoNodes(false).size();
    components = graph.stats().components;
    cycles = route.size();
  }
  state.counters["ms_per_cycle"] = total_ms / static_cast<double>(cycles);
  state.counters["seeds_per_cycle"] = seeds / static_cast<double>(cycles);
  state.counters["hit_rate"] = hit_rate;
  state.counters["gvd_nodes"] = static_cast<double>(all.size());
  state.counters["centres"] = static_cast<double>(centres);
  state.counters["components"] = static_cast<double>(components);
}
BENCHMARK(BM_ExplorationCycle)->ArgName("rebuild")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
