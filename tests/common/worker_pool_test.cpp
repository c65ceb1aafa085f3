// SPDX-License-Identifier: BSD-3-Clause
// WorkerPool, and the sampler that runs its passes on one (also built under ThreadSanitizer by
// `make test-tsan`).
#include "gvdtg/common/worker_pool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <random>
#include <stdexcept>
#include <vector>

#include "gvdtg/grid/map_delta.hpp"
#include "gvdtg/gvd/hierarchical_sampler.hpp"

namespace gvdtg {
namespace {

TEST(WorkerPoolTest, EveryIterationRunsOnceOnAValidWorker) {
  for (const int threads : {1, 2, 3}) {
    WorkerPool pool(threads);
    EXPECT_EQ(pool.size(), threads);
    for (const std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{7}, std::size_t{1000}}) {
      for (int round = 0; round < 20; ++round) {  // the same workers, loop after loop
        std::vector<std::atomic<int>> runs(n);
        std::atomic<int> bad_worker{0};
        pool.forEach(n, 16, [&](std::size_t i, int worker) {
          runs[i].fetch_add(1);
          if (worker < 0 || worker >= threads) bad_worker.fetch_add(1);
        });
        for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(runs[i].load(), 1) << "threads " << threads << " i " << i;
        EXPECT_EQ(bad_worker.load(), 0);
      }
    }
  }
}

TEST(WorkerPoolTest, PerWorkerSlotsSumToTheSequentialAnswer) {
  WorkerPool pool(2);
  std::vector<long> sum(static_cast<std::size_t>(pool.size()), 0);
  pool.forEach(10000, 32, [&](std::size_t i, int w) { sum[static_cast<std::size_t>(w)] += static_cast<long>(i); });
  long total = 0;
  for (const long s : sum) total += s;
  EXPECT_EQ(total, 10000L * 9999L / 2);
}

TEST(WorkerPoolTest, AnExceptionReachesTheCallerAndThePoolStaysUsable) {
  WorkerPool pool(2);
  EXPECT_THROW(pool.forEach(500, 8,
                            [](std::size_t i, int) {
                              if (i == 321) throw std::runtime_error("iteration 321");
                            }),
               std::runtime_error);
  std::atomic<int> count{0};
  pool.forEach(500, 8, [&](std::size_t, int) { count.fetch_add(1); });
  EXPECT_EQ(count.load(), 500);
}

// Two samplers, one and two threads, through a rebuild and incremental reveals: the same nodes.
TEST(WorkerPoolTest, ATwoThreadSamplerMakesTheOneThreadNodes) {
  std::mt19937 rng(3);
  OccupancyGrid truth(160, 120, 0.05, {}, CellState::Free);
  std::uniform_int_distribution<int> cx(0, 159), cy(0, 119), side(1, 6);
  for (int k = 0; k < 50; ++k) {
    const int x0 = cx(rng), y0 = cy(rng), w = side(rng), h = side(rng);
    for (int y = y0; y < std::min(y0 + h, 120); ++y) {
      for (int x = x0; x < std::min(x0 + w, 160); ++x) truth(x, y) = CellState::Occupied;
    }
  }
  OccupancyGrid known(truth.width(), truth.height(), truth.resolution());
  gvd::HierarchicalSampler one(gvd::SamplerParams{.seed = 3});
  gvd::HierarchicalSampler two(gvd::SamplerParams{.seed = 3, .threads = 2});
  for (int cycle = 0; cycle < 6; ++cycle) {
    const int rx = 30 + 20 * cycle, ry = 60;
    OccupancyGrid next = known;
    for (int y = 0; y < 120; ++y) {
      for (int x = 0; x < 160; ++x) {
        if ((x - rx) * (x - rx) + (y - ry) * (y - ry) <= 50 * 50) next(x, y) = truth(x, y);
      }
    }
    const MapDelta d = diff(known, next);
    const Point2 p = next.cellToWorld({rx, ry});
    one.update(next, d, Pose2{p.x, p.y, 0.0}, cycle);
    two.update(next, d, Pose2{p.x, p.y, 0.0}, cycle);
    known = next;
    const std::vector<GvdNode> a = one.nodes(), b = two.nodes();
    ASSERT_EQ(a.size(), b.size()) << "cycle " << cycle;
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a[i].id, b[i].id);
      ASSERT_EQ(a[i].cell, b[i].cell);
      ASSERT_EQ(a[i].radius_m, b[i].radius_m);
    }
  }
  EXPECT_GT(one.size(), 20u);
}

}  // namespace
}  // namespace gvdtg
