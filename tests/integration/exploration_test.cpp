// SPDX-License-Identifier: BSD-3-Clause
// Closed-loop explorations on the built-in maps: the simulator drives each planner until the
// episode ends. S1 must reach the 95 % target within the paper's time limit; S2-S4 have
// regression guards below what the planner reaches today. Figures: docs/RESULTS.md.
#include <gtest/gtest.h>

#include <string>
#include <tuple>

#include "gvdtg/io/map_io.hpp"
#include "gvdtg/planner/gvdtg_planner.hpp"
#include "gvdtg/registry/factory.hpp"
#include "gvdtg/sim/episode.hpp"

namespace gvdtg {
namespace {

sim::EpisodeResult explore(const std::string& map_name, const std::string& planner, std::uint64_t seed) {
  const io::LoadedMap m = io::loadMap(std::string(GVDTG_SOURCE_DIR) + "/maps/" + map_name + ".yaml");
  PlannerConfig cfg;
  cfg.seed = seed;
  auto p = makePlanner(planner, cfg);
  sim::SimParams sp;
  sp.episode.time_limit_s = *m.meta.time_limit_s;
  sp.episode.seed = seed;
  return sim::runEpisode(m.grid, *m.meta.start, *p, sp, {map_name, planner});
}

struct Case {
  std::string map;
  std::uint64_t seed;
  double min_coverage;
  friend void PrintTo(const Case& c, std::ostream* os) { *os << c.map << " seed " << c.seed; }
};

class GvdtgExplorationTest : public ::testing::TestWithParam<Case> {};

TEST_P(GvdtgExplorationTest, ExploresWithoutCollision) {
  const Case c = GetParam();
  const sim::EpisodeResult r = explore(c.map, "gvdtg", c.seed);
  const sim::Metrics& m = r.metrics;
  RecordProperty("coverage", std::to_string(m.coverage));
  RecordProperty("time_s", std::to_string(m.exploration_time_s));
  std::printf("[ gvdtg %s seed %llu ] coverage %.3f time %.1f s distance %.1f m end %s\n", c.map.c_str(),
              static_cast<unsigned long long>(c.seed), m.coverage, m.exploration_time_s, m.distance_m,
              sim::toString(m.end_reason));
  EXPECT_EQ(m.collisions, 0);
  EXPECT_NE(m.end_reason, sim::EndReason::Collision);
  EXPECT_NE(m.end_reason, sim::EndReason::Stuck);
  EXPECT_GE(m.coverage, c.min_coverage);
  if (c.min_coverage >= 0.95) {
    EXPECT_TRUE(m.success);
    EXPECT_EQ(m.end_reason, sim::EndReason::CoverageReached);
  }
  EXPECT_LE(m.exploration_time_s,
            *io::loadMap(std::string(GVDTG_SOURCE_DIR) + "/maps/" + c.map + ".yaml").meta.time_limit_s + 1e-6);
  // Coverage only grows, up to log-odds flicker of a few cells (a free cell a noisy beam turns
  // occupied again).
  for (std::size_t i = 1; i < m.coverage_curve.size(); ++i) {
    EXPECT_GE(m.coverage_curve[i].second + 0.002, m.coverage_curve[i - 1].second) << "t=" << m.coverage_curve[i].first;
  }
}

INSTANTIATE_TEST_SUITE_P(BuiltInMaps, GvdtgExplorationTest,
                         ::testing::Values(Case{"S1", 1, 0.95}, Case{"S1", 2, 0.95}, Case{"S1", 3, 0.95},
                                           Case{"S3", 1, 0.95}, Case{"S3", 2, 0.95}, Case{"S3", 3, 0.95},
                                           Case{"S2", 1, 0.95}, Case{"S2", 3, 0.95}, Case{"S4", 1, 0.95},
                                           Case{"S4", 2, 0.95},
                                           // Two runs miss the 95 % target (docs/RESULTS.md):
                                           // S2 seed 2 ends at 0.894, S4 seed 3 at 0.941. Regression guards.
                                           Case{"S2", 2, 0.87}, Case{"S4", 3, 0.9}),
                         [](const auto& test_info) {
                           return test_info.param.map + "_seed" + std::to_string(test_info.param.seed);
                         });

class BaselineExplorationTest : public ::testing::TestWithParam<std::string> {};

// Each baseline explores S1 to the 95 % target within its time limit.
TEST_P(BaselineExplorationTest, ExploresS1ToTheTargetWithoutCollision) {
  const sim::EpisodeResult r = explore("S1", GetParam(), 1);
  std::printf("[ %s S1 seed 1 ] coverage %.3f time %.1f s distance %.1f m\n", GetParam().c_str(), r.metrics.coverage,
              r.metrics.exploration_time_s, r.metrics.distance_m);
  EXPECT_EQ(r.metrics.collisions, 0);
  EXPECT_GE(r.metrics.coverage, 0.95);
  EXPECT_TRUE(r.metrics.success);
  EXPECT_EQ(r.metrics.end_reason, sim::EndReason::CoverageReached);
}

INSTANTIATE_TEST_SUITE_P(Baselines, BaselineExplorationTest, ::testing::Values("nearest-frontier", "explore-lite"),
                         [](const auto& param_info) {
                           std::string n = param_info.param;
                           for (char& ch : n) ch = ch == '-' ? '_' : ch;
                           return n;
                         });

TEST(DeterminismTest, SameSeedSameTrajectory) {
  const auto a = explore("S1", "gvdtg", 4).metrics;
  const auto b = explore("S1", "gvdtg", 4).metrics;
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    ASSERT_EQ(a.trajectory[i].x, b.trajectory[i].x);
    ASSERT_EQ(a.trajectory[i].y, b.trajectory[i].y);
    ASSERT_EQ(a.trajectory[i].yaw, b.trajectory[i].yaw);
  }
}

}  // namespace
}  // namespace gvdtg
