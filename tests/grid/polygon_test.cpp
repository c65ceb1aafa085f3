// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/grid/polygon.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "gvdtg/common/error.hpp"

namespace gvdtg {
namespace {

// An L: the 4 m x 4 m square at the origin without its upper-right 2 m x 2 m quarter.
const std::vector<Point2> kL{{0, 0}, {4, 0}, {4, 2}, {2, 2}, {2, 4}, {0, 4}};

TEST(Polygon, InsideAnLAndOutsideItsNotch) {
  EXPECT_TRUE(insidePolygon(kL, {1, 1}));
  EXPECT_TRUE(insidePolygon(kL, {3, 1}));
  EXPECT_TRUE(insidePolygon(kL, {1, 3}));
  EXPECT_FALSE(insidePolygon(kL, {3, 3}));  // the notch
  EXPECT_FALSE(insidePolygon(kL, {-1, 1}));
  EXPECT_FALSE(insidePolygon(kL, {5, 1}));
  EXPECT_FALSE(insidePolygon({{0, 0}, {1, 0}}, {0.5, 0}));  // fewer than 3 vertices
}

TEST(Polygon, CellsOfARectangleByHand) {
  // 1 m cells, origin (-1, -1): the cell (x, y) has its centre at (x - 0.5, y - 0.5). The
  // rectangle [1, 5] x [1, 4] holds the centres 1.5 ... 4.5 by 1.5 ... 3.5: cells x 2-5, y 2-4.
  const OccupancyGrid g(10, 10, 1.0, {-1.0, -1.0});
  const std::vector<std::uint8_t> in = polygonCells(g, {{1, 1}, {5, 1}, {5, 4}, {1, 4}});
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 10; ++x) {
      EXPECT_EQ(in[g.index(x, y)], (x >= 2 && x <= 5 && y >= 2 && y <= 4) ? 1 : 0) << x << ", " << y;
    }
  }
}

TEST(Polygon, AVertexFarOffTheMapIsClampedNotOverflowed) {
  // A triangle reaching 1e12 m to the east and west: every row through its middle is inside.
  const OccupancyGrid g(10, 10, 1.0);
  const std::vector<std::uint8_t> in = polygonCells(g, {{-1e12, 0.0}, {1e12, 0.0}, {0.0, 1e12}});
  EXPECT_EQ(std::count(in.begin(), in.end(), std::uint8_t{1}), 100);
}

TEST(Polygon, CellsAgreeWithThePointTestOnRandomPolygons) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.3, 3.3);
  const OccupancyGrid g(60, 60, 0.05);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Point2> v(3 + trial % 6);
    for (Point2& p : v) p = {u(rng), u(rng)};  // often self-crossing: the even-odd rule decides
    const std::vector<std::uint8_t> in = polygonCells(g, v);
    for (int y = 0; y < g.height(); ++y) {
      for (int x = 0; x < g.width(); ++x) {
        ASSERT_EQ(in[g.index(x, y)] == 1, insidePolygon(v, g.cellToWorld(x, y))) << "trial " << trial;
      }
    }
  }
}

TEST(Polygon, ValidationNamesWhatIsWrong) {
  EXPECT_NO_THROW(validatePolygon(kL, "b"));
  try {
    validatePolygon({{0, 0}, {1, 0}}, "boundary.polygon");
    FAIL();
  } catch (const InvalidParamsError& e) {
    EXPECT_STREQ(e.what(), "boundary.polygon needs at least 3 vertices, got 2");
  }
  EXPECT_THROW(validatePolygon({{0, 0}, {1, 1}, {2, 2}}, "b"), InvalidParamsError);  // no area
  EXPECT_THROW(validatePolygon({{0, 0}, {1, 0}, {0, std::nan("")}}, "b"), InvalidParamsError);
}

}  // namespace
}  // namespace gvdtg
