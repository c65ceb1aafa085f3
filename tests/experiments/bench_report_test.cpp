// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/experiments/bench_report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "gvdtg/common/error.hpp"
#include "gvdtg/io/outputs.hpp"

namespace gvdtg::experiments {
namespace {

sim::Metrics run(const std::string& map, const std::string& planner, std::uint64_t seed, bool success, double time,
                 double distance, double limit) {
  sim::Metrics m;
  m.map = map;
  m.planner = planner;
  m.seed = seed;
  m.success = success;
  m.coverage = success ? 0.96 : 0.5;
  m.exploration_time_s = time;
  m.distance_m = distance;
  m.average_speed_mps = distance / time;
  m.time_limit_s = limit;
  m.planning_ms = {1.0, 2.0, 3.0};
  m.end_reason = success ? sim::EndReason::CoverageReached : sim::EndReason::TimeLimit;
  m.coverage_curve = {{0.0, 0.1}, {time, m.coverage}};
  return m;
}

// A fixed handmade results set; the expected numbers are worked out by hand in the tests.
std::vector<sim::Metrics> handmadeRuns() {
  return {
      run("S1", "gvdtg", 1, true, 100.0, 30.0, 500.0),
      run("S1", "gvdtg", 2, true, 110.0, 33.0, 500.0),
      run("S1", "gvdtg", 3, true, 120.0, 39.0, 500.0),
      run("S1", "gvdtg", 4, false, 500.0, 90.0, 500.0),  // a failure: counted in runs, not in the means
      run("S1", "nearest-frontier", 1, false, 500.0, 80.0, 500.0),
      run("S1", "nearest-frontier", 2, false, 500.0, 70.0, 500.0),
      run("S2", "gvdtg", 1, true, 200.0, 40.0, 550.0),  // a single success: std 0
      run("S2", "explore-lite", 1, true, 300.0, 60.0, 550.0),
      run("S2", "explore-lite", 2, true, 400.0, 100.0, 550.0),
  };
}

TEST(SummarizeRuns, MeansAndSampleStdsOverSuccessesSuccessOverAllRuns) {
  const std::vector<TableRow> rows = summarizeRuns(handmadeRuns());
  ASSERT_EQ(rows.size(), 4u);
  // S1 gvdtg: times 100, 110, 120 → mean 110, deviations −10, 0, 10 → sample std sqrt(200/2) = 10.
  // distances 30, 33, 39 → mean 34, deviations −4, −1, 5 → sqrt((16+1+25)/2) = sqrt(21).
  // speeds 0.3, 0.3, 0.325 → mean 0.925/3.
  const TableRow& a = rows[0];
  EXPECT_EQ(a.map, "S1");
  EXPECT_EQ(a.planner, "gvdtg");
  EXPECT_EQ(a.runs, 4u);
  EXPECT_EQ(a.successes, 3u);
  EXPECT_DOUBLE_EQ(a.time_limit_s, 500.0);
  EXPECT_DOUBLE_EQ(*a.time_mean_s, 110.0);
  EXPECT_DOUBLE_EQ(*a.time_std_s, 10.0);
  EXPECT_DOUBLE_EQ(*a.distance_mean_m, 34.0);
  EXPECT_NEAR(*a.distance_std_m, std::sqrt(21.0), 1e-12);
  EXPECT_NEAR(*a.speed_mean_mps, (0.3 + 0.3 + 39.0 / 120.0) / 3.0, 1e-12);
  // S1 nearest-frontier: no success → no means.
  const TableRow& b = rows[1];
  EXPECT_EQ(b.planner, "nearest-frontier");
  EXPECT_EQ(b.runs, 2u);
  EXPECT_EQ(b.successes, 0u);
  EXPECT_FALSE(b.time_mean_s.has_value());
  EXPECT_FALSE(b.distance_std_m.has_value());
  EXPECT_FALSE(b.speed_mean_mps.has_value());
  // S2 gvdtg: one run → std 0.
  EXPECT_EQ(rows[2].map, "S2");
  EXPECT_DOUBLE_EQ(*rows[2].time_mean_s, 200.0);
  EXPECT_DOUBLE_EQ(*rows[2].time_std_s, 0.0);
  // S2 explore-lite: 300, 400 → mean 350, std sqrt((50² + 50²)/1) = 70.71…; 60, 100 → 80, 28.28…
  EXPECT_DOUBLE_EQ(*rows[3].time_mean_s, 350.0);
  EXPECT_NEAR(*rows[3].time_std_s, 50.0 * std::sqrt(2.0), 1e-12);
  EXPECT_DOUBLE_EQ(*rows[3].distance_mean_m, 80.0);
  EXPECT_NEAR(*rows[3].distance_std_m, 20.0 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(*rows[3].speed_mean_mps, (0.2 + 0.25) / 2.0, 1e-12);
}

TEST(SummarizeRuns, KeepsFirstAppearanceOrderOfMapsAndPlanners) {
  std::vector<sim::Metrics> runs = handmadeRuns();
  std::swap(runs[0], runs[8]);  // S2 explore-lite now comes first
  const std::vector<TableRow> rows = summarizeRuns(runs);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].map, "S2");
  EXPECT_EQ(rows[0].planner, "explore-lite");
  EXPECT_EQ(rows[1].planner, "gvdtg");
  EXPECT_EQ(rows[2].map, "S1");
}

TEST(TableMarkdown, PaperLayoutWithDashesWhereNothingSucceeded) {
  const std::string md = tableMarkdown(summarizeRuns(handmadeRuns()));
  std::istringstream in(md);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 6u) << md;
  EXPECT_EQ(lines[0],
            "| Scene | Method | Exploration time avg (s) | std (s) | Movement distance avg (m) | std (m) | "
            "Average speed (m/s) | Time limit (s) | Success number | Distance / reference |");
  EXPECT_EQ(lines[2], "| S1 | gvdtg | 110.0 | 10.0 | 34.00 | 4.58 | 0.31 | 500 | 3/4 | – |");
  EXPECT_EQ(lines[3], "|  | nearest-frontier | – | – | – | – | – | 500 | 0/2 | – |");
  EXPECT_EQ(lines[4], "| S2 | gvdtg | 200.0 | 0.0 | 40.00 | 0.00 | 0.20 | 550 | 1/1 | – |");
  EXPECT_EQ(lines[5], "|  | explore-lite | 350.0 | 70.7 | 80.00 | 28.28 | 0.23 | 550 | 2/2 | – |");
}

TEST(TableMarkdown, ReferenceRatioIsTheMeanSuccessfulDistanceOverTheReferenceTour) {
  // S1's reference tour is 20 m: gvdtg's successful runs average 34 m -> 1.70; S2 has no reference.
  const ReferenceLengths reference{{"S1", 20.0}};
  const std::vector<TableRow> rows = summarizeRuns(handmadeRuns(), reference);
  ASSERT_TRUE(rows[0].reference_ratio_mean.has_value());
  EXPECT_DOUBLE_EQ(*rows[0].reference_ratio_mean, 34.0 / 20.0);
  EXPECT_FALSE(rows[1].reference_ratio_mean.has_value());  // no success
  EXPECT_FALSE(rows[2].reference_ratio_mean.has_value());  // no reference
  const std::string md = tableMarkdown(rows);
  EXPECT_NE(md.find("| S1 | gvdtg | 110.0 | 10.0 | 34.00 | 4.58 | 0.31 | 500 | 3/4 | 1.70 |"), std::string::npos) << md;
  // Per run, every run carries its own ratio, failures included.
  const std::string csv = resultsCsv(handmadeRuns(), reference);
  EXPECT_NE(csv.find("S1,gvdtg,1,1,0.9600,100.0,30.00,0.300,500.0,0,1.00,2.00,3.00,coverage_reached,1.500,,,,\n"),
            std::string::npos)
      << csv;
  EXPECT_NE(csv.find("S1,gvdtg,4,0,0.5000,500.0,90.00,0.180,500.0,0,1.00,2.00,3.00,time_limit,4.500,,,,\n"),
            std::string::npos)
      << csv;
}

TEST(TableMarkdown, WhereTheTimeWentOverAllRunsWhenRunsCarryMotion) {
  std::vector<sim::Metrics> runs = handmadeRuns();
  // S1 gvdtg: 10, 20, 30 s turning in place and 3, 6, 9 rad over 30, 33, 39 m; the failure has
  // none (a run recorded before the breakdown): the means are over the three.
  runs[0].motion = sim::MotionBreakdown{10.0, 0.0, 90.0, 5.0, 3.0};
  runs[1].motion = sim::MotionBreakdown{20.0, 0.0, 90.0, 5.0, 6.0};
  runs[2].motion = sim::MotionBreakdown{30.0, 0.0, 90.0, 5.0, 9.0};
  const std::vector<TableRow> rows = summarizeRuns(runs);
  ASSERT_TRUE(rows[0].turning_in_place_mean_s.has_value());
  EXPECT_DOUBLE_EQ(*rows[0].turning_in_place_mean_s, 20.0);
  EXPECT_DOUBLE_EQ(*rows[0].rotation_per_m_mean, (3.0 / 30.0 + 6.0 / 33.0 + 9.0 / 39.0) / 3.0);
  EXPECT_DOUBLE_EQ(rows[0].time_all_mean_s, (100.0 + 110.0 + 120.0 + 500.0) / 4.0);
  EXPECT_FALSE(rows[1].turning_in_place_mean_s.has_value());
  const std::string md = tableMarkdown(rows);
  EXPECT_NE(md.find("\n## Where the time went\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| S1 | gvdtg | 207.5 | 0.845 | 20.0 | 0.17 |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("|  | nearest-frontier | 500.0 | 0.500 | – | – |\n"), std::string::npos) << md;
  // Without any motion breakdown the section is left out (the paper's table alone).
  EXPECT_EQ(tableMarkdown(summarizeRuns(handmadeRuns())).find("Where the time went"), std::string::npos);
}

TEST(TableMarkdown, AblationPresetsGetTheirOwnSectionAgainstGvdtg) {
  EXPECT_TRUE(isAblationPreset("gvdtg-no-denoise"));
  EXPECT_FALSE(isAblationPreset("gvdtg"));
  EXPECT_FALSE(isAblationPreset("uniform-gvd"));
  EXPECT_FALSE(isAblationPreset("explore-lite"));
  std::vector<sim::Metrics> runs = handmadeRuns();
  runs.push_back(run("S1", "gvdtg-no-denoise", 1, true, 121.0, 40.0, 500.0));
  runs.back().planning_ms.median = 4.0;
  runs.push_back(run("S1", "gvdtg-no-denoise", 2, false, 500.0, 90.0, 500.0));
  runs.back().planning_ms.median = 6.0;
  runs.push_back(run("S2", "gvdtg-no-coverage", 1, false, 550.0, 70.0, 550.0));
  const std::vector<TableRow> rows = summarizeRuns(runs);
  ASSERT_EQ(rows.size(), 6u);
  // S1 gvdtg: coverages 0.96 × 3 and 0.5 → 3.38 / 4 = 0.845; planning medians all 1 → 1.
  EXPECT_DOUBLE_EQ(rows[0].coverage_mean, 3.38 / 4.0);
  EXPECT_DOUBLE_EQ(rows[0].planning_ms_median, 1.0);
  // S1 no-denoise: median of {4, 6} = 5; coverage (0.96 + 0.5) / 2 = 0.73.
  EXPECT_EQ(rows[2].planner, "gvdtg-no-denoise");
  EXPECT_DOUBLE_EQ(rows[2].planning_ms_median, 5.0);
  EXPECT_DOUBLE_EQ(rows[2].coverage_mean, 0.73);

  const std::string md = tableMarkdown(rows);
  std::istringstream in(md);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  // The paper's table keeps its 4 rows (no preset in it), then a blank line and the section.
  ASSERT_EQ(lines.size(), 6u + 1u + 6u + 4u) << md;
  EXPECT_EQ(lines[5], "|  | explore-lite | 350.0 | 70.7 | 80.00 | 28.28 | 0.23 | 550 | 2/2 | – |");
  EXPECT_EQ(lines[6], "");
  EXPECT_EQ(lines[7], "## Ablations of gvdtg");
  EXPECT_EQ(lines[11],
            "| Scene | Variant | Success number | Exploration time avg (s) | std (s) | Movement distance avg (m) | "
            "std (m) | Time vs gvdtg | Final coverage | Planning ms (median) | Time limit (s) |");
  // S1: gvdtg repeated as the reference, then no-denoise at 121 s against 110 s: +10.0 %.
  EXPECT_EQ(lines[13], "| S1 | gvdtg | 3/4 | 110.0 | 10.0 | 34.00 | 4.58 | (reference) | 0.845 | 1.0 | 500 |");
  EXPECT_EQ(lines[14], "|  | gvdtg-no-denoise | 1/2 | 121.0 | 0.0 | 40.00 | 0.00 | +10.0 % | 0.730 | 5.0 | 500 |");
  // S2: no success for the preset: dashes, and no percentage.
  EXPECT_EQ(lines[15], "| S2 | gvdtg | 1/1 | 200.0 | 0.0 | 40.00 | 0.00 | (reference) | 0.960 | 1.0 | 550 |");
  EXPECT_EQ(lines[16], "|  | gvdtg-no-coverage | 0/1 | – | – | – | – | – | 0.500 | 1.0 | 550 |");
  EXPECT_EQ(lines[8], "");

  // A folder with presets only: just the section, no empty paper table.
  const std::vector<sim::Metrics> only{run("S1", "gvdtg-no-switching", 1, true, 90.0, 30.0, 500.0)};
  const std::string md2 = tableMarkdown(summarizeRuns(only));
  EXPECT_EQ(md2.rfind("## Ablations of gvdtg", 0), 0u) << md2;
  EXPECT_NE(md2.find("| S1 | gvdtg-no-switching | 1/1 | 90.0 | 0.0 | 30.00 | 0.00 | – | 0.960 | 1.0 | 500 |"),
            std::string::npos)
      << md2;
}

TEST(ResultsCsv, OneRowPerRunWithTheIssueColumns) {
  const std::vector<sim::Metrics> runs = handmadeRuns();
  const std::string csv = resultsCsv(runs);
  std::istringstream in(csv);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), runs.size() + 1);
  EXPECT_EQ(
      lines[0],
      "map,planner,seed,success,coverage,time_s,distance_m,average_speed_mps,time_limit_s,collisions,"
      "planning_ms_median,planning_ms_p95,planning_ms_max,end_reason,reference_ratio,turning_in_place_s,rotation_rad,"
      "faults,mover_contacts");
  EXPECT_EQ(lines[1], "S1,gvdtg,1,1,0.9600,100.0,30.00,0.300,500.0,0,1.00,2.00,3.00,coverage_reached,,,,,");
  EXPECT_EQ(lines[4], "S1,gvdtg,4,0,0.5000,500.0,90.00,0.180,500.0,0,1.00,2.00,3.00,time_limit,,,,,");
}

TEST(ResultsCsv, RunsWithFaultsCarryTheirSetAndContactsAndTheTableSaysSo) {
  std::vector<sim::Metrics> runs = handmadeRuns();
  EXPECT_EQ(faultsSummary(runs), "");
  runs[0].faults = "dropouts,movers";  // 100 s
  runs[0].mover_contacts = 2;
  runs[1].faults = "dropouts,movers";
  runs[1].mover_contacts = 1;
  runs[2].faults = "doors";
  const std::string csv = resultsCsv(runs);
  EXPECT_NE(csv.find(",coverage_reached,,,,\"dropouts,movers\",2\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",doors,0\n"), std::string::npos) << csv;
  double hours = 0.0;
  for (std::size_t i = 0; i < 3; ++i) hours += runs[i].exploration_time_s / 3600.0;
  const std::string line = faultsSummary(runs);
  EXPECT_NE(line.find("doors in 1 run(s); dropouts,movers in 2 run(s);"), std::string::npos) << line;
  EXPECT_NE(line.find("mover contacts: 3 in "), std::string::npos) << line;
  std::ostringstream rate;
  rate.precision(1);
  rate << std::fixed << 3.0 / hours;
  EXPECT_NE(line.find("(" + rate.str() + " per hour)"), std::string::npos) << line;
}

TEST(MetricsJsonReader, ReadsBackWhatTheWriterWrote) {
  sim::Metrics m = run("S3", "explore-lite", 7, false, 321.5, 45.25, 600.0);
  m.end_reason = sim::EndReason::Stuck;
  m.unreachable_frontiers = {{1.5, 2.5}};
  m.collisions = 2;
  m.replans = 17;
  m.return_home.attempted = true;
  m.return_home.reached = false;
  m.return_home.time_s = 12.0;
  m.return_home.failure = "no path";
  m.motion = sim::MotionBreakdown{40.25, 0.5, 280.75, 30.0, 61.5};
  const sim::Metrics r = parseMetricsJson(io::metricsJson(m), "test");
  EXPECT_EQ(r.map, "S3");
  EXPECT_EQ(r.planner, "explore-lite");
  EXPECT_EQ(r.seed, 7u);
  EXPECT_FALSE(r.success);
  EXPECT_DOUBLE_EQ(r.exploration_time_s, 321.5);
  EXPECT_DOUBLE_EQ(r.distance_m, 45.25);
  EXPECT_DOUBLE_EQ(r.average_speed_mps, m.average_speed_mps);
  EXPECT_EQ(r.collisions, 2);
  EXPECT_EQ(r.replans, 17);
  EXPECT_DOUBLE_EQ(r.planning_ms.p95, 2.0);
  EXPECT_EQ(r.coverage_curve, m.coverage_curve);
  EXPECT_EQ(r.end_reason, sim::EndReason::Stuck);
  ASSERT_EQ(r.unreachable_frontiers.size(), 1u);
  EXPECT_DOUBLE_EQ(r.unreachable_frontiers[0].y, 2.5);
  EXPECT_TRUE(r.return_home.attempted);
  EXPECT_EQ(r.return_home.failure, "no path");
  ASSERT_TRUE(r.motion.has_value());
  EXPECT_DOUBLE_EQ(r.motion->turning_in_place_s, 40.25);
  EXPECT_DOUBLE_EQ(r.motion->slow_s, 30.0);
  EXPECT_DOUBLE_EQ(r.motion->rotation_rad, 61.5);
  EXPECT_EQ(resultsCsv({r}), resultsCsv({m}));
  EXPECT_NE(resultsCsv({m}).find(",40.2,61.5,,\n"), std::string::npos) << resultsCsv({m});
}

TEST(MetricsJsonReader, NamesTheOriginAndKeyOnBadInput) {
  try {
    parseMetricsJson(R"({"map": "S1"})", "'x/metrics.json'");
    FAIL() << "no throw";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("x/metrics.json"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("planner"), std::string::npos);
  }
  EXPECT_THROW(parseMetricsJson("not json", "o"), IoError);
  EXPECT_THROW(parseEndReason("finished"), IoError);
  EXPECT_EQ(parseEndReason("no_frontier"), sim::EndReason::NoFrontier);
}

TEST(TrajectoryCsvReader, RoundTripsAndRejectsGarbage) {
  const std::vector<sim::TrajectorySample> t{{0.0, 1.0, 2.0, 0.5}, {0.1, 1.03, 2.0, -0.25}};
  const std::vector<sim::TrajectorySample> r = parseTrajectoryCsv(io::trajectoryCsv(t), "o");
  ASSERT_EQ(r.size(), 2u);
  EXPECT_DOUBLE_EQ(r[1].t, 0.1);
  EXPECT_DOUBLE_EQ(r[1].x, 1.03);
  EXPECT_DOUBLE_EQ(r[1].yaw, -0.25);
  EXPECT_THROW(parseTrajectoryCsv("a,b\n", "o"), IoError);
  EXPECT_THROW(parseTrajectoryCsv("t,x,y,yaw\n1,2,3\n", "o"), IoError);
  EXPECT_THROW(parseTrajectoryCsv("t,x,y,yaw\n1,2,3,4x\n", "o"), IoError);
}

TEST(DefaultTimeLimit, FloorThenProportionalToFreeArea) {
  // 100 × 100 cells of 0.05 m all Free = 25 m² → 2.25 · 25 = 56 s < floor.
  OccupancyGrid small(100, 100, 0.05, {}, CellState::Free);
  EXPECT_DOUBLE_EQ(defaultTimeLimitS(small), kTimeLimitFloorS);
  // 400 × 400 cells, half Free (rows 0–199) = 200 m² → 450 s; Unknown and Occupied do not count.
  OccupancyGrid big(400, 400, 0.05, {}, CellState::Unknown);
  for (int y = 0; y < 400; ++y)
    for (int x = 0; x < 400; ++x)
      big(x, y) = y < 200 ? CellState::Free : (x % 2 ? CellState::Occupied : CellState::Unknown);
  EXPECT_NEAR(defaultTimeLimitS(big), 450.0, 1e-9);
}

}  // namespace
}  // namespace gvdtg::experiments
