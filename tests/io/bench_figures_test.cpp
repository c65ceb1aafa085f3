// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/io/bench_figures.hpp"

#include <gtest/gtest.h>

#include "gvdtg/common/error.hpp"

namespace gvdtg::io {
namespace {

TEST(CoverageBand, StepHoldsLastValueAndAveragesByHand) {
  // Curve a: 0.2 at t=0, 0.6 at t=2, ends there. Curve b: 0.0 at t=0, 0.4 at t=1, 1.0 at t=3.
  const std::vector<CoverageCurve> curves{{{0.0, 0.2}, {2.0, 0.6}}, {{0.0, 0.0}, {1.0, 0.4}, {3.0, 1.0}}, {}};
  const CoverageBand b = coverageBand(curves, 3.5, 1.0);
  ASSERT_EQ(b.t, (std::vector<double>{0.0, 1.0, 2.0, 3.0, 3.5}));
  // t:     0     1     2     3     3.5
  // a:    0.2   0.2   0.6   0.6   0.6
  // b:    0.0   0.4   0.4   1.0   1.0
  const std::vector<double> mean{0.1, 0.3, 0.5, 0.8, 0.8};
  const std::vector<double> lo{0.0, 0.2, 0.4, 0.6, 0.6};
  const std::vector<double> hi{0.2, 0.4, 0.6, 1.0, 1.0};
  for (std::size_t i = 0; i < b.t.size(); ++i) {
    EXPECT_NEAR(b.mean[i], mean[i], 1e-12) << i;
    EXPECT_DOUBLE_EQ(b.min[i], lo[i]) << i;
    EXPECT_DOUBLE_EQ(b.max[i], hi[i]) << i;
  }
  // A curve starting late holds its first value before it starts.
  const CoverageBand late = coverageBand({{{2.0, 0.5}}}, 3.0, 1.0);
  EXPECT_DOUBLE_EQ(late.mean[0], 0.5);
  EXPECT_TRUE(coverageBand({}, 10.0).t.empty());
  EXPECT_THROW(coverageBand(curves, 3.0, 0.0), InvalidParamsError);
  EXPECT_THROW(coverageBand(curves, -1.0, 1.0), InvalidParamsError);
}

TEST(CoverageFigure, OnePanelPerMapAndPlannerColoursDrawn) {
  CoveragePanel p1{
      "S1", 100.0, {{"gvdtg", {{{0.0, 0.1}, {50.0, 0.96}}}}, {"explore-lite", {{{0.0, 0.1}, {100.0, 0.7}}}}}};
  CoveragePanel p2{"S2", 100.0, {{"gvdtg", {{{0.0, 0.1}, {80.0, 0.9}}}}}};
  const RgbImage one = renderCoverageFigure({p1});
  const RgbImage two = renderCoverageFigure({p1, p2});
  EXPECT_EQ(two.height, one.height);
  EXPECT_EQ(two.width, 2 * one.width);
  // The first planner's colour (tab blue 31,119,180) and the second's (orange 255,127,14) appear.
  auto has = [&](const RgbImage& img, std::array<std::uint8_t, 3> c) {
    for (int v = 0; v < img.height; ++v)
      for (int u = 0; u < img.width; ++u)
        if (img.at(u, v) == c) return true;
    return false;
  };
  EXPECT_TRUE(has(one, {31, 119, 180}));
  EXPECT_TRUE(has(one, {255, 127, 14}));
  const RgbImage five = renderCoverageFigure({p1, p2, p1, p2, p1});
  EXPECT_EQ(five.width, 4 * one.width);  // at most 4 panels per row
  EXPECT_GT(five.height, one.height);
}

TEST(TrajectoryGrid, TilesPanelsAndChecksShape) {
  OccupancyGrid g(40, 20, 0.05, {}, CellState::Free);
  const std::vector<sim::TrajectorySample> traj{{0.0, 0.2, 0.2, 0.0}, {1.0, 1.5, 0.8, 0.0}};
  const std::vector<std::vector<TrajectoryCell>> cells{{{&g, traj}, {}}, {{&g, traj}, {&g, {}}}};
  const RgbImage a = renderTrajectoryGrid({"m1", "m2"}, {"p1", "p2"}, cells, "title", 100);
  const RgbImage b = renderTrajectoryGrid({"m1"}, {"p1", "p2"}, {cells[0]}, "title", 100);
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height - b.height, 100 + 8);  // one more row of panels plus its gap
  EXPECT_THROW(renderTrajectoryGrid({"m1"}, {"p1"}, cells, "t", 100), InvalidParamsError);
  EXPECT_THROW(renderTrajectoryGrid({"m1"}, {"p1", "p2"}, {cells[0]}, "t", 8), InvalidParamsError);
}

}  // namespace
}  // namespace gvdtg::io
