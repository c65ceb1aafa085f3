// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/io/outputs.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace gvdtg::io {
namespace {

sim::Metrics sampleMetrics() {
  sim::Metrics m;
  m.map = "S1";
  m.planner = "nearest-frontier";
  m.seed = 3;
  m.success = true;
  m.coverage = 0.96;
  m.exploration_time_s = 120.5;
  m.distance_m = 30.25;
  m.average_speed_mps = 30.25 / 120.5;
  m.time_limit_s = 500.0;
  m.collisions = 0;
  m.replans = 130;
  m.planning_ms = {1.5, 4.0, 9.0};
  m.coverage_curve = {{0.0, 0.1}, {1.0, 0.2}};
  m.end_reason = sim::EndReason::CoverageReached;
  return m;
}

TEST(MetricsJson, HasExactlyTheIssueKeysInOrder) {
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(metricsJson(sampleMetrics()));
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  const std::vector<std::string> expected{"map",
                                          "planner",
                                          "seed",
                                          "success",
                                          "coverage",
                                          "exploration_time_s",
                                          "distance_m",
                                          "average_speed_mps",
                                          "time_limit_s",
                                          "collisions",
                                          "replans",
                                          "planning_ms",
                                          "coverage_curve",
                                          "end_reason"};
  EXPECT_EQ(keys, expected);
  EXPECT_EQ(j["map"], "S1");
  EXPECT_EQ(j["seed"], 3);
  EXPECT_EQ(j["success"], true);
  EXPECT_DOUBLE_EQ(j["exploration_time_s"].get<double>(), 120.5);
  EXPECT_DOUBLE_EQ(j["planning_ms"]["p95"].get<double>(), 4.0);
  ASSERT_EQ(j["coverage_curve"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["coverage_curve"][1][0].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["coverage_curve"][1][1].get<double>(), 0.2);
  EXPECT_EQ(j["end_reason"], "coverage_reached");
  // Number arrays sit on one line each.
  EXPECT_NE(metricsJson(sampleMetrics()).find("    [1.0, 0.2]"), std::string::npos) << metricsJson(sampleMetrics());
}

TEST(MetricsJson, MotionBreakdownFollowsTheEndReasonWhenSet) {
  sim::Metrics m = sampleMetrics();
  m.motion = sim::MotionBreakdown{12.5, 1.0, 107.0, 20.0, 33.0};
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(metricsJson(m));
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  ASSERT_EQ(keys.back(), "motion");
  EXPECT_EQ(keys[keys.size() - 2], "end_reason");
  EXPECT_DOUBLE_EQ(j["motion"]["turning_in_place_s"].get<double>(), 12.5);
  EXPECT_DOUBLE_EQ(j["motion"]["stopped_s"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["motion"]["moving_s"].get<double>(), 107.0);
  EXPECT_DOUBLE_EQ(j["motion"]["slow_s"].get<double>(), 20.0);
  EXPECT_DOUBLE_EQ(j["motion"]["rotation_rad"].get<double>(), 33.0);
}

TEST(MetricsJson, StuckListsUnreachableFrontiersAndReturnHomeIsReportedApart) {
  sim::Metrics m = sampleMetrics();
  m.end_reason = sim::EndReason::Stuck;
  m.unreachable_frontiers = {{1.0, 2.0}};
  m.return_home.attempted = true;
  m.return_home.reached = true;
  m.return_home.time_s = 42.0;
  const nlohmann::json j = nlohmann::json::parse(metricsJson(m));
  EXPECT_EQ(j["end_reason"], "stuck");
  ASSERT_EQ(j["unreachable_frontiers"].size(), 1u);
  EXPECT_DOUBLE_EQ(j["unreachable_frontiers"][0][1].get<double>(), 2.0);
  EXPECT_EQ(j["return_home"]["reached"], true);
  EXPECT_DOUBLE_EQ(j["return_home"]["time_s"].get<double>(), 42.0);
  for (auto r : {sim::EndReason::NoFrontier, sim::EndReason::TimeLimit, sim::EndReason::Collision}) {
    m.end_reason = r;
    const nlohmann::json k = nlohmann::json::parse(metricsJson(m));
    EXPECT_FALSE(k.contains("unreachable_frontiers"));
    EXPECT_EQ(k["end_reason"], sim::toString(r));
  }
}

TEST(TrajectoryCsv, HeaderAndRows) {
  const std::string csv = trajectoryCsv({{0.0, 1.0, 2.0, 0.5}, {0.1, 1.03, 2.0, -3.14159}});
  EXPECT_EQ(csv, "t,x,y,yaw\n0.000,1.000000,2.000000,0.500000\n0.100,1.030000,2.000000,-3.141590\n");
}

TEST(WriteOutputs, WritesFilesIntoNewFolders) {
  const std::filesystem::path dir = std::filesystem::path(GVDTG_BINARY_DIR) / "test_out" / "outputs_test";
  std::filesystem::remove_all(dir);
  writeMetricsJson((dir / "metrics.json").string(), sampleMetrics());
  writeTrajectoryCsv((dir / "trajectory.csv").string(), {{0.0, 1.0, 2.0, 0.5}});
  std::ifstream in(dir / "metrics.json");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), metricsJson(sampleMetrics()));
  EXPECT_TRUE(std::filesystem::exists(dir / "trajectory.csv"));
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();  // no temp file left
  }
}

}  // namespace
}  // namespace gvdtg::io
