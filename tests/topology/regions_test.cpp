// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/topology/regions.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "topology/topology_test_util.hpp"

namespace gvdtg::topology {
namespace {

// Two 3 m x 3 m rooms (cells x 1..59 and 61..119) behind a wall at x = 60 with a 0.7 m door
// (cells y 23..36), 5 cm cells.
OccupancyGrid twoRooms() {
  OccupancyGrid g(121, 60, 0.05, {}, CellState::Free);
  for (int x = 0; x < 121; ++x) g(x, 0) = g(x, 59) = CellState::Occupied;
  for (int y = 0; y < 60; ++y) {
    g(0, y) = g(120, y) = CellState::Occupied;
    if (y < 23 || y > 36) g(60, y) = CellState::Occupied;
  }
  return g;
}

// GVD nodes every 0.2 m along the line y = 30 through both rooms and the door, each with its
// cell's exact clearance as radius, except the cells of x in [skip_from, skip_to].
std::vector<GvdNode> lineNodes(const OccupancyGrid& g, int skip_from = 1000, int skip_to = -1) {
  const std::vector<double> clear = testing::clearance(g);
  std::vector<GvdNode> nodes;
  for (int x = 8; x <= 112; x += 4) {
    if (x >= skip_from && x <= skip_to) continue;
    nodes.push_back(testing::nodeAt(g, static_cast<int>(nodes.size()), x, 30, clear[g.index(x, 30)]));
  }
  return nodes;
}

struct Built {
  MeanShift clusters;
  TopoGraph graph;
  RegionMap regions;
};

void build(Built& b, const OccupancyGrid& g, const std::vector<GvdNode>& nodes) {
  ConnectivityOracle oracle;
  oracle.reset(g);
  b.clusters.compute(nodes, oracle);
  b.graph.rebuild(b.clusters, oracle);
  b.regions.build(b.graph, b.clusters, g, 0.55);
}

TEST(RegionMapTest, ADoorBetweenTwoRoomsIsAPassageAndTheNarrowEndsJoinTheirRooms) {
  const OccupancyGrid g = twoRooms();
  const std::vector<GvdNode> nodes = lineNodes(g);
  Built b;
  build(b, g, nodes);
  // By hand: the node in the door (x = 60) has the frames 0.35 m away square to either side, a
  // door node; x <= 52 and x >= 68 are at least 0.5 m from the frames, floor. The end nodes
  // (x = 8, 112) are 0.35 m from one wall only: floor, not doors. x = 56 and 64 see the frames
  // ahead at about 60 degrees each way, on the 120-degree border of the test.
  ASSERT_EQ(b.regions.regions().size(), 3u);
  auto regionAt = [&](int x) { return b.regions.regionOf((x - 8) / 4); };
  const int door = regionAt(60);
  const int left = regionAt(8);
  const int right = regionAt(112);
  EXPECT_TRUE(b.regions.regions()[door].passage);
  EXPECT_FALSE(b.regions.regions()[left].passage);
  EXPECT_FALSE(b.regions.regions()[right].passage);
  EXPECT_NE(left, right);
  EXPECT_EQ(left, 0);  // numbered by the smallest node id
  for (int x = 8; x <= 52; x += 4) EXPECT_EQ(regionAt(x), left) << "x = " << x;
  for (int x = 68; x <= 112; x += 4) EXPECT_EQ(regionAt(x), right) << "x = " << x;
  EXPECT_TRUE(regionAt(56) == left || regionAt(56) == door);
  EXPECT_TRUE(regionAt(64) == right || regionAt(64) == door);
  EXPECT_NEAR(b.regions.regions()[door].centroid.x, g.cellToWorld({60, 30}).x, 0.21);
  EXPECT_EQ(b.regions.regionOf(-1), -1);
  EXPECT_EQ(b.regions.regionOf(1000), -1);
}

TEST(RegionMapTest, TwoRoomsWhoseDisksTouchThroughTheDoorStaySeparate) {
  const OccupancyGrid g = twoRooms();
  // No node in the door: the disks of x = 48 and x = 72 (radius about 0.69 m, 1.2 m apart)
  // touch through it, so the graph joins the rooms by that edge; its midpoint is 0.35 m from
  // the door frame.
  const std::vector<GvdNode> nodes = lineNodes(g, 52, 68);
  Built b;
  build(b, g, nodes);
  const auto stats = b.graph.stats();
  ASSERT_EQ(stats.components, 1u);
  ASSERT_EQ(b.regions.regions().size(), 2u);
  for (const GvdNode& n : nodes) EXPECT_EQ(b.regions.regionOf(n.id), n.cell.x < 60 ? 0 : 1) << "x = " << n.cell.x;
  EXPECT_FALSE(b.regions.regions()[0].passage);
  EXPECT_FALSE(b.regions.regions()[1].passage);
}

TEST(RegionMapTest, AnOutlineIsTheClosedHullOfItsNodesDisks) {
  const OccupancyGrid g = twoRooms();
  const std::vector<GvdNode> nodes = lineNodes(g, 52, 68);
  Built b;
  build(b, g, nodes);
  ASSERT_EQ(b.regions.regions().size(), 2u);
  for (const Region& r : b.regions.regions()) {
    const std::vector<Point2>& o = r.outline;
    ASSERT_GE(o.size(), 4u);
    EXPECT_EQ(o.front().x, o.back().x);
    EXPECT_EQ(o.front().y, o.back().y);
    // Counter-clockwise and convex: every node centre is left of every edge, at least its radius in.
    for (const GvdNode& n : nodes) {
      if (b.regions.regionOf(n.id) != r.id) continue;
      for (std::size_t i = 1; i < o.size(); ++i) {
        const Point2 a = o[i - 1], c = o[i];
        const double len = distance(a, c);
        const double left = ((c.x - a.x) * (n.position.y - a.y) - (c.y - a.y) * (n.position.x - a.x)) / len;
        EXPECT_GE(left, n.radius_m * std::cos(M_PI / 8) - 1e-9) << "region " << r.id << " node " << n.id;
      }
    }
  }
  // The left room's rightmost outline point is the east rim point of its last node (x = 48,
  // 2.425 m, clearance 0.67 m to the door frames): 3.09 m, into the door but short of the right
  // room's first node (x = 72, 3.625 m).
  const GvdNode& last = *std::find_if(nodes.begin(), nodes.end(), [](const GvdNode& n) { return n.cell.x == 48; });
  double max_x = -1.0;
  for (const Point2& p : b.regions.regions()[0].outline) max_x = std::max(max_x, p.x);
  EXPECT_NEAR(max_x, last.position.x + last.radius_m, 1e-9);
  EXPECT_NEAR(max_x, 3.09, 0.01);
}

TEST(RegionMapTest, OneOpenHallIsOneRegion) {
  OccupancyGrid g = twoRooms();
  for (int y = 1; y < 59; ++y) g(60, y) = CellState::Free;  // no wall between the rooms
  const std::vector<GvdNode> nodes = lineNodes(g);
  Built b;
  build(b, g, nodes);
  ASSERT_EQ(b.regions.regions().size(), 1u);
  EXPECT_EQ(b.regions.regions()[0].nodes, nodes.size());
  EXPECT_NEAR(b.regions.regions()[0].radius_max_m, 1.375, 0.06);  // the middle of a 6 m x 3 m hall
}

TEST(RegionMapTest, ARegionOwesTheUnknownInsideItsDisksCountedOnce) {
  OccupancyGrid g = twoRooms();
  for (int y = 1; y < 59; ++y) g(60, y) = CellState::Free;  // one hall
  // Two nodes 0.9 m apart on the row y = 30 (their disks overlap), and a 0.5 m x 0.5 m Unknown
  // block (x 64..73, y 34..43) off that row: its farthest cell centre is 0.92 m from the first
  // node, so the first disk holds all of it and the second part of it.
  for (int y = 34; y < 44; ++y)
    for (int x = 64; x < 74; ++x) g(x, y) = CellState::Unknown;
  const std::vector<GvdNode> nodes = {testing::nodeAt(g, 0, 60, 30, 1.0), testing::nodeAt(g, 1, 78, 30, 0.5)};
  Built b;
  build(b, g, nodes);
  ASSERT_EQ(b.regions.regions().size(), 1u);
  EXPECT_NEAR(b.regions.regions()[0].unknown_m2, 100 * 0.05 * 0.05, 1e-9);
}

}  // namespace
}  // namespace gvdtg::topology
