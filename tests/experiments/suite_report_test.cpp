// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/experiments/suite_report.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace gvdtg::experiments {
namespace {

sim::Metrics run(const std::string& map, const std::string& planner, bool success, double t, double d = 10.0) {
  sim::Metrics m;
  m.map = map;
  m.planner = planner;
  m.seed = 1;
  m.success = success;
  m.exploration_time_s = t;
  m.distance_m = d;
  m.motion = sim::MotionBreakdown{};
  m.motion->turning_in_place_s = 0.1 * t;
  return m;
}

const std::vector<std::string> kPlanners{"gvdtg", "nearest-frontier", "explore-lite"};

// A: gvdtg 50 s, baselines 100 and 80 s -> best 80, ratio 0.625. B: gvdtg fails at 150 s of a
// 200 s limit (counts 200), baselines 100 and 120 -> best 100, ratio 2. C: nobody succeeds.
std::vector<sim::Metrics> handmade() {
  return {
      run("A", "gvdtg", true, 50, 20), run("A", "nearest-frontier", true, 100),  run("A", "explore-lite", true, 80),
      run("B", "gvdtg", false, 150),   run("B", "nearest-frontier", true, 100),  run("B", "explore-lite", true, 120),
      run("C", "gvdtg", false, 300),   run("C", "nearest-frontier", false, 300), run("C", "explore-lite", false, 300)};
}
const std::vector<SuiteMapInfo> kMaps{{"A", "office", 100, 10.0}, {"B", "maze", 200, 0.0}, {"C", "maze", 300, 0.0}};

TEST(SuiteReport, RatiosAgainstTheBestBaselineCountFailuresAsTheLimit) {
  const SuiteSummary s = summarizeSuite(handmade(), kMaps, kPlanners);
  ASSERT_EQ(s.maps.size(), 3u);
  EXPECT_DOUBLE_EQ(s.maps[0].best_baseline_s, 80.0);
  EXPECT_DOUBLE_EQ(s.maps[0].planners.at("gvdtg").ratio, 0.625);
  EXPECT_DOUBLE_EQ(s.maps[0].planners.at("nearest-frontier").ratio, 1.25);
  EXPECT_DOUBLE_EQ(s.maps[1].planners.at("gvdtg").median_time_s, 200.0);
  EXPECT_DOUBLE_EQ(s.maps[1].planners.at("gvdtg").ratio, 2.0);
  EXPECT_FALSE(s.maps[2].counted);
  EXPECT_EQ(s.unsolved, std::vector<std::string>{"C"});
}

TEST(SuiteReport, SuiteFiguresOfAPlanner) {
  const SuiteSummary s = summarizeSuite(handmade(), kMaps, kPlanners);
  const PlannerFigures& g = s.overall[0];
  EXPECT_EQ(g.planner, "gvdtg");
  EXPECT_EQ(g.maps, 2);  // C is listed, not counted
  EXPECT_EQ(g.runs, 3);
  EXPECT_EQ(g.successes, 1);
  EXPECT_DOUBLE_EQ(g.median_ratio, (0.625 + 2.0) / 2);
  EXPECT_NEAR(g.geomean_ratio, std::sqrt(0.625 * 2.0), 1e-12);
  EXPECT_DOUBLE_EQ(g.win_rate, 0.5);
  EXPECT_DOUBLE_EQ(g.distance_over_reference, 2.0);  // only A has a reference: 20 m / 10 m
  EXPECT_NEAR(g.turning_share, 0.1, 1e-12);
  // Two maps: a resample is {A, A}, {A, B} or {B, B}, each of the extremes with probability 1/4.
  EXPECT_DOUBLE_EQ(g.median_ratio_lo, 0.625);
  EXPECT_DOUBLE_EQ(g.median_ratio_hi, 2.0);
  // Per family: office holds A only.
  EXPECT_DOUBLE_EQ(s.by_family.at("office")[0].median_ratio, 0.625);
  EXPECT_EQ(s.by_family.at("maze")[0].maps, 1);
}

TEST(SuiteReport, EndReasonsAndPrematureEndsPerPlanner) {
  std::vector<sim::Metrics> runs = handmade();
  for (sim::Metrics& m : runs) m.end_reason = m.success ? sim::EndReason::CoverageReached : sim::EndReason::TimeLimit;
  runs[3].end_reason = sim::EndReason::Stuck;  // gvdtg on B gave up at 150 s
  runs[7].end_reason = sim::EndReason::Collision;
  runs[7].collisions = 1;
  runs[8].end_reason = sim::EndReason::NoFrontier;
  const SuiteSummary s = summarizeSuite(runs, kMaps, kPlanners);
  const PlannerFigures& g = s.overall[0];
  EXPECT_EQ(g.premature_ends, 1);
  EXPECT_EQ(g.collision_runs, 0);
  EXPECT_EQ(g.end_reasons.at("coverage_reached"), 1);
  EXPECT_EQ(g.end_reasons.at("stuck"), 1);
  EXPECT_EQ(g.end_reasons.at("time_limit"), 1);  // on C, which counts here though not in the ratios
  EXPECT_EQ(s.overall[1].collision_runs, 1);
  EXPECT_EQ(s.overall[1].premature_ends, 0);
  EXPECT_EQ(s.overall[2].premature_ends, 1);
  EXPECT_EQ(s.by_family.at("maze")[0].premature_ends, 1);
  EXPECT_EQ(s.by_family.at("office")[0].premature_ends, 0);
  const std::string md = suiteMarkdown(s);
  EXPECT_NE(md.find("| gvdtg | 1 | 0 | 1 | 1 | 1 | 0 | 0 |"), std::string::npos) << md;
  const auto j = nlohmann::json::parse(suiteJson(s));
  EXPECT_EQ(j.at("overall")[2].at("end_reasons").at("no_frontier"), 1);
}

TEST(SuiteReport, BootstrapIntervalIsDeterministicAndBracketsTheStatistic) {
  std::vector<double> v;
  for (int i = 1; i <= 101; ++i) v.push_back(i);
  const Interval a = bootstrapInterval(v, medianOf, 2000, 7);
  const Interval b = bootstrapInterval(v, medianOf, 2000, 7);
  EXPECT_EQ(a.lo, b.lo);
  EXPECT_EQ(a.hi, b.hi);
  EXPECT_LT(a.lo, 51.0);
  EXPECT_GT(a.hi, 51.0);
  EXPECT_GT(a.lo, 30.0);  // the median of 101 values moves far less than the range
  EXPECT_LT(a.hi, 72.0);
  const Interval c = bootstrapInterval({1.5, 1.5, 1.5}, geometricMeanOf, 100, 1);
  EXPECT_NEAR(c.lo, 1.5, 1e-12);
  EXPECT_NEAR(c.hi, 1.5, 1e-12);
}

TEST(SuiteReport, JsonAndMarkdownHoldTheFigures) {
  const SuiteSummary s = summarizeSuite(handmade(), kMaps, kPlanners);
  const auto j = nlohmann::json::parse(suiteJson(s));
  EXPECT_EQ(j.at("overall").size(), 3u);
  EXPECT_DOUBLE_EQ(j.at("overall")[0].at("median_ratio").get<double>(), 1.3125);
  EXPECT_EQ(j.at("unsolved")[0], "C");
  EXPECT_TRUE(j.at("families").contains("maze"));
  const std::string md = suiteMarkdown(s);
  EXPECT_NE(md.find("| gvdtg | 2 | 1/3 | 1.312 [0.625, 2.000]"), std::string::npos) << md;
  EXPECT_NE(md.find("No planner succeeded on (not counted): C"), std::string::npos) << md;
}

}  // namespace
}  // namespace gvdtg::experiments
