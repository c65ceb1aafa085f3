// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/frontier/morphological_detector.hpp"

#include <gtest/gtest.h>

#include <map>
#include <opencv2/imgproc.hpp>
#include <random>

#include "gvdtg/common/error.hpp"

namespace gvdtg::frontier {
namespace {

// 41×41 free room; the node sits at (20, 20) with a GVD radius of 10 cells (crop radius 11).
// Rows y >= `unknown_from` are unknown; rows in [wall_y0, wall_y1) are wall, except the gap.
OccupancyGrid scene(int unknown_from, int wall_y0, int wall_y1, int gap_x0 = 0, int gap_x1 = 0) {
  OccupancyGrid g(41, 41, 0.05, {}, CellState::Free);
  for (int y = 0; y < 41; ++y) {
    for (int x = 0; x < 41; ++x) {
      if (y >= unknown_from) g(x, y) = CellState::Unknown;
      if (y >= wall_y0 && y < wall_y1 && !(x >= gap_x0 && x < gap_x1)) g(x, y) = CellState::Occupied;
    }
  }
  return g;
}

const CellIndex kCentre{20, 20};
constexpr double kRadius = 10.0;

TEST(FrontierTest, UnknownBehindThickWallIsNotAFrontier) {
  // Paper case 1: unknown separated from the free area by a wall; the node is in free space.
  const auto g = scene(29, 27, 29);
  EXPECT_EQ(classifyCell(g, kCentre, kRadius, {}), FrontierVerdict::SmallContact);
  FrontierParams naive;
  naive.test = FrontierTest::Naive;
  EXPECT_TRUE(isFrontier(classifyCell(g, kCentre, kRadius, naive)));  // the naive test is fooled
}

TEST(FrontierTest, UnknownTouchingOnlyObstacleEdgesIsNotAFrontier) {
  // Paper cases 2/3: the contact between unknown and free lies along obstacle edges.
  const auto thin_wall = scene(28, 27, 28);
  EXPECT_EQ(classifyCell(thin_wall, kCentre, kRadius, {}), FrontierVerdict::ObstacleEdge);
  auto pinhole = scene(29, 27, 29);
  pinhole(20, 27) = CellState::Unknown;
  pinhole(20, 28) = CellState::Unknown;
  EXPECT_EQ(classifyCell(pinhole, kCentre, kRadius, {}), FrontierVerdict::ObstacleEdge);
  FrontierParams naive;
  naive.test = FrontierTest::Naive;
  EXPECT_TRUE(isFrontier(classifyCell(thin_wall, kCentre, kRadius, naive)));
}

TEST(FrontierTest, OpeningInWallIsAFrontier) {
  const auto g = scene(29, 27, 29, 17, 24);
  EXPECT_EQ(classifyCell(g, kCentre, kRadius, {}), FrontierVerdict::Frontier);
}

TEST(FrontierTest, OpenUnknownWithoutObstacleIsAFrontier) {
  const auto g = scene(29, 0, 0);
  EXPECT_EQ(classifyCell(g, kCentre, kRadius, {}), FrontierVerdict::OpenFrontier);
}

TEST(FrontierTest, FullyKnownCellIsNotAFrontier) {
  const auto g = scene(100, 27, 29);
  EXPECT_EQ(classifyCell(g, kCentre, kRadius, {}), FrontierVerdict::NoUnknown);
}

TEST(FrontierTest, ThresholdsAreConfigurableAndValidated) {
  const auto thin_wall = scene(28, 27, 28);
  FrontierParams lax;
  lax.max_obstacle_ratio = 1.0;
  EXPECT_EQ(classifyCell(thin_wall, kCentre, kRadius, lax), FrontierVerdict::Frontier);
  FrontierParams bad;
  bad.max_obstacle_ratio = 1.5;
  EXPECT_THROW(bad.validate(), InvalidParamsError);
  bad = {};
  bad.min_overlap_pixels = -1;
  EXPECT_THROW(MorphologicalDetector{bad}, InvalidParamsError);
}

TEST(FrontierTest, MapEdgeCountsAsObstacle) {
  // The crop of a node near the edge reaches off the map: those cells are obstacles, so the
  // "no obstacle" shortcut does not apply and the dilation tests run.
  OccupancyGrid g(30, 30, 0.05, {}, CellState::Free);
  for (int x = 0; x < 30; ++x) g(x, 29) = CellState::Unknown;
  EXPECT_EQ(classifyCell(g, {15, 24}, 4.0, {}), FrontierVerdict::OpenFrontier);  // crop stays on the map
  EXPECT_EQ(classifyCell(g, {15, 25}, 4.0, {}), FrontierVerdict::Frontier);      // crop reaches row 30
}

GvdNode node(int id, CellIndex c, double r_cells) {
  GvdNode n;
  n.id = id;
  n.cell = c;
  n.position = {(c.x + 0.5) * 0.05, (c.y + 0.5) * 0.05};
  n.radius_m = r_cells * 0.05;
  return n;
}

TEST(MorphologicalDetectorTest, RetestsOnlyNodesWhoseCropChanged) {
  OccupancyGrid prev(100, 40, 0.05, {}, CellState::Unknown);
  auto cur = scene(29, 0, 0);
  // Widen to 100 columns: a second room far to the right, fully known.
  OccupancyGrid g(100, 41, 0.05, {}, CellState::Free);
  for (int y = 29; y < 41; ++y) {
    for (int x = 0; x < 41; ++x) g(x, y) = CellState::Unknown;
  }
  std::vector<GvdNode> nodes{node(1, kCentre, kRadius), node(2, {75, 20}, 10.0)};
  MorphologicalDetector det;
  auto f = det.update(g, nodes, diff(OccupancyGrid{}, g));
  EXPECT_EQ(f, (std::vector<int>{1}));
  EXPECT_EQ(det.lastRetested(), 2u);
  EXPECT_EQ(det.verdict(2), FrontierVerdict::NoUnknown);

  // Reveal the unknown rows above node 1: only node 1 is re-tested and stops being a frontier.
  OccupancyGrid g2 = g;
  for (int y = 29; y < 41; ++y) {
    for (int x = 0; x < 41; ++x) g2(x, y) = CellState::Free;
  }
  f = det.update(g2, nodes, diff(g, g2));
  EXPECT_TRUE(f.empty());
  EXPECT_EQ(det.lastRetested(), 1u);
  EXPECT_EQ(det.verdict(1), FrontierVerdict::NoUnknown);

  // A change far from both crops re-tests nothing; removed nodes are forgotten.
  OccupancyGrid g3 = g2;
  g3(50, 40) = CellState::Occupied;
  det.update(g3, nodes, diff(g2, g3));
  EXPECT_EQ(det.lastRetested(), 0u);
  det.update(g3, {nodes[1]}, MapDelta{});
  EXPECT_THROW(det.verdict(1), Error);
  (void)prev;
  (void)cur;
}

TEST(MorphologicalDetectorTest, IncrementalEqualsFromScratchOnRandomMaps) {
  std::mt19937 rng(17);
  for (int trial = 0; trial < 30; ++trial) {
    OccupancyGrid g(60, 60, 0.05, {}, CellState::Unknown);
    MorphologicalDetector inc;
    std::vector<GvdNode> nodes;
    std::uniform_int_distribution<int> pos(5, 54), rad(2, 8), st(0, 2);
    for (int i = 0; i < 12; ++i) nodes.push_back(node(i, {pos(rng), pos(rng)}, rad(rng)));
    OccupancyGrid prev = g;
    for (int step = 0; step < 8; ++step) {
      // Reveal a random square patch with random states.
      const int cx = pos(rng), cy = pos(rng);
      for (int y = cy - 6; y <= cy + 6; ++y) {
        for (int x = cx - 6; x <= cx + 6; ++x) {
          if (g.inBounds(x, y)) g(x, y) = static_cast<CellState>(st(rng) == 2 ? 2 : 1);
        }
      }
      const auto got = inc.update(g, nodes, diff(prev, g));
      MorphologicalDetector fresh;
      const auto want = fresh.update(g, nodes, diff(OccupancyGrid{}, g));
      ASSERT_EQ(got, want) << "trial " << trial << " step " << step;
      prev = g;
    }
  }
}

// The paper's test written with OpenCV's dilation, the reference
// for classifyCell()'s one-pass 3 x 3 version.
FrontierVerdict referenceVerdict(const OccupancyGrid& map, CellIndex centre, double radius_cells,
                                 const FrontierParams& params) {
  const int r = static_cast<int>(std::ceil(radius_cells)) + params.crop_margin_cells;
  const CellRect rect{centre.x - r, centre.y - r, centre.x + r + 1, centre.y + r + 1};
  const double rr = (radius_cells + params.crop_margin_cells) * (radius_cells + params.crop_margin_cells);
  cv::Mat unknown = cv::Mat::zeros(rect.height(), rect.width(), CV_8U);
  cv::Mat free = unknown.clone(), obstacle = unknown.clone();
  int n_unknown = 0, n_obstacle = 0;
  for (int y = rect.y0; y < rect.y1; ++y) {
    for (int x = rect.x0; x < rect.x1; ++x) {
      const double dx = x - centre.x, dy = y - centre.y;
      if (dx * dx + dy * dy > rr + 1e-9) continue;
      const CellState st = map.get(x, y);  // off the map: Occupied
      cv::Mat& m = st == CellState::Unknown ? unknown : st == CellState::Free ? free : obstacle;
      m.at<std::uint8_t>(y - rect.y0, x - rect.x0) = 1;
      n_unknown += st == CellState::Unknown;
      n_obstacle += st == CellState::Occupied;
    }
  }
  if (n_unknown == 0) return FrontierVerdict::NoUnknown;
  if (n_obstacle == 0) return FrontierVerdict::OpenFrontier;
  const cv::Mat k = cv::getStructuringElement(cv::MORPH_RECT, {3, 3});
  cv::Mat du, df, dob;
  cv::dilate(unknown, du, k);
  cv::dilate(free, df, k);
  cv::dilate(obstacle, dob, k);
  const cv::Mat contact = du.mul(df);
  const int n_contact = cv::countNonZero(contact);
  if (n_contact < params.min_overlap_pixels) return FrontierVerdict::SmallContact;
  const double ratio = static_cast<double>(cv::countNonZero(contact.mul(dob))) / n_contact;
  return ratio > params.max_obstacle_ratio ? FrontierVerdict::ObstacleEdge : FrontierVerdict::Frontier;
}

TEST(FrontierTest, VerdictsEqualTheOpenCvDilationOnRandomCrops) {
  std::mt19937 rng(17);
  std::uniform_int_distribution<int> state(0, 2), cx(0, 59), radius(1, 14), margin(0, 3), overlap(0, 30);
  std::map<FrontierVerdict, int> seen;
  for (int trial = 0; trial < 40; ++trial) {
    OccupancyGrid g(60, 50, 0.05, {}, CellState::Free);
    // Blobs of each state, so that contacts, edges and pure areas all occur.
    for (int b = 0; b < 25; ++b) {
      const auto st = static_cast<CellState>(state(rng));
      const int x0 = cx(rng), y0 = cx(rng) % 50, s = 1 + radius(rng) / 2;
      for (int y = y0; y < std::min(50, y0 + s); ++y)
        for (int x = x0; x < std::min(60, x0 + s); ++x) g(x, y) = st;
    }
    for (int q = 0; q < 30; ++q) {
      const CellIndex c{cx(rng), cx(rng) % 50};  // near the edge too: off-map cells are walls
      const double rc = radius(rng) + 0.25 * (q % 4);
      FrontierParams p;
      p.crop_margin_cells = margin(rng);
      p.min_overlap_pixels = overlap(rng);
      p.max_obstacle_ratio = 0.1 * (q % 10);
      const FrontierVerdict want = referenceVerdict(g, c, rc, p);
      ASSERT_EQ(classifyCell(g, c, rc, p), want) << "trial " << trial << " query " << q;
      ++seen[want];
    }
  }
  for (const FrontierVerdict v :
       {FrontierVerdict::NoUnknown, FrontierVerdict::OpenFrontier, FrontierVerdict::SmallContact,
        FrontierVerdict::ObstacleEdge, FrontierVerdict::Frontier}) {
    EXPECT_GT(seen[v], 5) << toString(v);  // every verdict was compared
  }
}

}  // namespace
}  // namespace gvdtg::frontier
