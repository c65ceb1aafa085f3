// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/io/figures.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>

#include "gvdtg/common/error.hpp"

namespace gvdtg::io {
namespace {

namespace fc = figure_colours;

TEST(TrajectoryFigure, A400CellMapGivesAtLeast800PxAndRowZeroIsAtTheBottom) {
  OccupancyGrid gt(400, 400, 0.05, {}, CellState::Free);
  for (int x = 0; x < 400; ++x) gt(x, 0) = CellState::Occupied;   // bottom row of the map
  for (int x = 0; x < 400; ++x) gt(x, 399) = CellState::Unknown;  // top row
  OccupancyGrid explored(400, 400, 0.05, {}, CellState::Unknown);
  for (int y = 100; y < 200; ++y)
    for (int x = 0; x < 100; ++x) explored(x, y) = CellState::Free;
  const std::vector<sim::TrajectorySample> traj{{0.0, 15.0, 15.0, 0.0}, {1.0, 16.0, 15.0, 0.0}, {2.0, 18.0, 17.0, 0.0}};
  FigureOptions opts;
  opts.colour_bar = false;
  const RgbImage img = renderTrajectoryFigure(gt, explored, traj, opts);
  EXPECT_EQ(img.width, 800);
  EXPECT_EQ(img.height, 800);
  EXPECT_EQ(img.at(400, 799), fc::kObstacle);               // map row 0 → image bottom (scale 2)
  EXPECT_EQ(img.at(400, 0), fc::kOutside);                  // map row 399 → image top
  EXPECT_EQ(img.at(50, 800 - 2 * 150), fc::kExploredFree);  // explored cell (25, 150)
  EXPECT_EQ(img.at(600, 800 - 2 * 150), fc::kUnexploredFree);
  // Start dot at (15 m, 15 m) = pixel (600, 200); the end star at (18, 17) = (720, 120).
  EXPECT_EQ(img.at(600, 200), fc::kStart);
  EXPECT_EQ(img.at(720, 120), fc::kEnd);
  // A path pixel between (16, 15) and (18, 17) is coloured, neither grey nor a marker.
  const auto mid = img.at(680, 160);
  EXPECT_FALSE(mid[0] == mid[1] && mid[1] == mid[2]);
}

TEST(TrajectoryFigure, ColourBarAddsARowAndPngIsWritten) {
  OccupancyGrid gt(50, 30, 0.05, {}, CellState::Free);
  const std::vector<sim::TrajectorySample> traj{{0.0, 0.5, 0.5, 0.0}, {5.0, 2.0, 1.0, 0.0}};
  const RgbImage with_bar = renderTrajectoryFigure(gt, {}, traj);
  EXPECT_EQ(with_bar.width, 50 * 16);  // scale capped at max_scale = 16
  EXPECT_GT(with_bar.height, 30 * 16);
  const std::filesystem::path p = std::filesystem::path(GVDTG_BINARY_DIR) / "test_out" / "figures_test" / "t.png";
  std::filesystem::remove_all(p.parent_path());
  writeTrajectoryPng(p.string(), gt, {}, traj);
  const cv::Mat back = cv::imread(p.string());
  EXPECT_EQ(back.cols, with_bar.width);
  EXPECT_EQ(back.rows, with_bar.height);
}

TEST(TrajectoryFigure, RejectsMismatchedExploredMap) {
  OccupancyGrid gt(50, 30, 0.05);
  OccupancyGrid other(30, 50, 0.05);
  EXPECT_THROW(renderTrajectoryFigure(gt, other, {}), InvalidMapError);
}

}  // namespace
}  // namespace gvdtg::io
