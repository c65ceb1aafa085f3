// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg_ros/conversions.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "gvdtg/common/error.hpp"

namespace gvdtg::ros1 {
namespace {

nav_msgs::OccupancyGrid makeMsg(unsigned w, unsigned h, std::vector<std::int8_t> data, double res = 0.1,
                                double ox = 0.0, double oy = 0.0) {
  nav_msgs::OccupancyGrid msg;
  msg.info.width = w;
  msg.info.height = h;
  msg.info.resolution = static_cast<float>(res);
  msg.info.origin.position.x = ox;
  msg.info.origin.position.y = oy;
  msg.info.origin.orientation.w = 1.0;
  msg.data = std::move(data);
  return msg;
}

TEST(ToCellState, ThresholdsAreInclusiveForOccupiedAndExclusiveForFree) {
  const GridConversionParams p{65, 25};
  EXPECT_EQ(toCellState(-1, p), CellState::Unknown);
  EXPECT_EQ(toCellState(-128, p), CellState::Unknown);
  EXPECT_EQ(toCellState(0, p), CellState::Free);
  EXPECT_EQ(toCellState(24, p), CellState::Free);
  EXPECT_EQ(toCellState(25, p), CellState::Unknown);
  EXPECT_EQ(toCellState(64, p), CellState::Unknown);
  EXPECT_EQ(toCellState(65, p), CellState::Occupied);
  EXPECT_EQ(toCellState(100, p), CellState::Occupied);
  EXPECT_EQ(toCellState(127, p), CellState::Occupied);
}

TEST(GridConversionParams, ValidateNamesTheField) {
  EXPECT_NO_THROW(GridConversionParams{}.validate());
  try {
    GridConversionParams{0, 0}.validate();
    FAIL() << "expected InvalidParamsError";
  } catch (const InvalidParamsError& e) {
    EXPECT_NE(std::string(e.what()).find("occupied_threshold"), std::string::npos);
  }
  try {
    GridConversionParams{50, 60}.validate();
    FAIL() << "expected InvalidParamsError";
  } catch (const InvalidParamsError& e) {
    EXPECT_NE(std::string(e.what()).find("free_threshold"), std::string::npos);
  }
}

TEST(FromMessage, KeepsIndexOrderRowZeroAtTheBottom) {
  // 3 wide, 2 high: bottom row = indices 0..2, top row = 3..5.
  const auto msg = makeMsg(3, 2, {0, 100, -1, 50, 0, 100}, 0.5, -1.0, 2.0);
  const OccupancyGrid g = fromMessage(msg, {});
  ASSERT_EQ(g.width(), 3);
  ASSERT_EQ(g.height(), 2);
  EXPECT_DOUBLE_EQ(g.resolution(), 0.5);
  EXPECT_EQ(g.origin(), (Point2{-1.0, 2.0}));
  EXPECT_EQ(g(0, 0), CellState::Free);
  EXPECT_EQ(g(1, 0), CellState::Occupied);
  EXPECT_EQ(g(2, 0), CellState::Unknown);
  EXPECT_EQ(g(0, 1), CellState::Unknown);  // 50: between the thresholds
  EXPECT_EQ(g(1, 1), CellState::Free);
  EXPECT_EQ(g(2, 1), CellState::Occupied);
  // Cell (1, 1) centre: origin + 1.5 cells.
  const Point2 c = g.cellToWorld(1, 1);
  EXPECT_DOUBLE_EQ(c.x, -1.0 + 0.75);
  EXPECT_DOUBLE_EQ(c.y, 2.0 + 0.75);
}

TEST(FromMessage, RejectsInconsistentDataSize) {
  const auto msg = makeMsg(4, 4, std::vector<std::int8_t>(15, 0));
  try {
    fromMessage(msg, {});
    FAIL() << "expected InvalidMapError";
  } catch (const InvalidMapError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("15"), std::string::npos) << what;
    EXPECT_NE(what.find("16"), std::string::npos) << what;
  }
  EXPECT_THROW(fromMessage(makeMsg(4, 4, std::vector<std::int8_t>(17, 0)), {}), InvalidMapError);
}

TEST(FromMessage, RejectsEmptyBadResolutionAndRotatedOrigin) {
  EXPECT_THROW(fromMessage(makeMsg(0, 4, {}), {}), InvalidMapError);
  EXPECT_THROW(fromMessage(makeMsg(2, 2, {0, 0, 0, 0}, 0.0), {}), InvalidMapError);
  EXPECT_THROW(fromMessage(makeMsg(2, 2, {0, 0, 0, 0}, std::nan("")), {}), InvalidMapError);
  auto rotated = makeMsg(2, 2, {0, 0, 0, 0});
  rotated.info.origin.orientation.z = std::sin(0.25);
  rotated.info.origin.orientation.w = std::cos(0.25);
  EXPECT_THROW(fromMessage(rotated, {}), InvalidMapError);
}

TEST(FromMessage, RejectsANonFiniteOriginNamingIt) {
  // The grid would place every cell at NaN: the planner's geometry would be meaningless, not wrong.
  for (const double bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    auto m = makeMsg(2, 2, {0, 0, 0, 0}, 0.1, bad, 0.0);
    try {
      fromMessage(m, {});
      ADD_FAILURE() << "origin x " << bad << " accepted";
    } catch (const InvalidMapError& e) {
      EXPECT_NE(std::string(e.what()).find("origin"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
    }
    m = makeMsg(2, 2, {0, 0, 0, 0});
    m.info.origin.orientation.w = bad;
    EXPECT_THROW(fromMessage(m, {}), InvalidMapError);
  }
}

TEST(FromMessage, SeededRandomMapsMatchCellByCell) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> value(-1, 100), dim(1, 40);
  const GridConversionParams p{70, 10};
  for (int trial = 0; trial < 20; ++trial) {
    const unsigned w = static_cast<unsigned>(dim(rng)), h = static_cast<unsigned>(dim(rng));
    std::vector<std::int8_t> data(static_cast<std::size_t>(w) * h);
    for (auto& v : data) v = static_cast<std::int8_t>(value(rng));
    const OccupancyGrid g = fromMessage(makeMsg(w, h, data), p);
    for (unsigned y = 0; y < h; ++y) {
      for (unsigned x = 0; x < w; ++x) {
        const int v = data[y * w + x];
        const CellState want = v < 0     ? CellState::Unknown
                               : v >= 70 ? CellState::Occupied
                               : v < 10  ? CellState::Free
                                         : CellState::Unknown;
        ASSERT_EQ(g(static_cast<int>(x), static_cast<int>(y)), want) << x << "," << y;
      }
    }
  }
}

TEST(ApplyUpdate, WritesThePatchAndRejectsBadOnes) {
  OccupancyGrid g = fromMessage(makeMsg(4, 3, std::vector<std::int8_t>(12, -1)), {});
  map_msgs::OccupancyGridUpdate u;
  u.x = 1;
  u.y = 1;
  u.width = 2;
  u.height = 2;
  u.data = {0, 100, 100, 0};  // (1,1) (2,1) / (1,2) (2,2)
  applyUpdate(u, {}, g);
  EXPECT_EQ(g(1, 1), CellState::Free);
  EXPECT_EQ(g(2, 1), CellState::Occupied);
  EXPECT_EQ(g(1, 2), CellState::Occupied);
  EXPECT_EQ(g(2, 2), CellState::Free);
  EXPECT_EQ(g.count(CellState::Unknown), 8u);

  const OccupancyGrid before = g;
  u.data.pop_back();
  EXPECT_THROW(applyUpdate(u, {}, g), InvalidMapError);
  u.data = {0, 0, 0, 0};
  u.x = 3;  // columns 3..4 of a 4-wide map
  EXPECT_THROW(applyUpdate(u, {}, g), InvalidMapError);
  u.x = -1;
  EXPECT_THROW(applyUpdate(u, {}, g), InvalidMapError);
  EXPECT_EQ(g, before);
}

TEST(UpdateIsCurrent, AnUpdateOlderThanTheFullMapIsNot) {
  const ros::Time map(12.0);
  EXPECT_FALSE(updateIsCurrent(ros::Time(11.9), map));
  EXPECT_TRUE(updateIsCurrent(ros::Time(12.0), map));
  EXPECT_TRUE(updateIsCurrent(ros::Time(12.1), map));
  EXPECT_TRUE(updateIsCurrent(ros::Time(), map));  // unstamped: nothing to order by
  EXPECT_TRUE(updateIsCurrent(ros::Time(11.9), ros::Time()));
}

TEST(NeedsReanchor, OnAnyGeometryChangeButNotOnContent) {
  const OccupancyGrid a = fromMessage(makeMsg(2, 2, {0, 0, 0, 0}, 0.1, 0.0, 0.0), {});
  const OccupancyGrid content = fromMessage(makeMsg(2, 2, {100, -1, 0, 0}, 0.1, 0.0, 0.0), {});
  EXPECT_FALSE(needsReanchor(OccupancyGrid{}, a));
  EXPECT_FALSE(needsReanchor(a, content));
  EXPECT_TRUE(needsReanchor(a, fromMessage(makeMsg(2, 2, {0, 0, 0, 0}, 0.05, 0.0, 0.0), {})));
  EXPECT_TRUE(needsReanchor(a, fromMessage(makeMsg(2, 2, {0, 0, 0, 0}, 0.1, -0.1, 0.0), {})));
  EXPECT_TRUE(needsReanchor(a, fromMessage(makeMsg(3, 2, {0, 0, 0, 0, 0, 0}, 0.1, 0.0, 0.0), {})));
}

TEST(ToPose2, ReadsYawFromTheQuaternion) {
  for (double yaw : {0.0, 0.5, -1.2, 3.0, -3.0}) {
    geometry_msgs::Transform t;
    t.translation.x = 1.5;
    t.translation.y = -2.0;
    t.rotation.z = std::sin(yaw / 2);
    t.rotation.w = std::cos(yaw / 2);
    const Pose2 p = toPose2(t);
    EXPECT_DOUBLE_EQ(p.x, 1.5);
    EXPECT_DOUBLE_EQ(p.y, -2.0);
    EXPECT_NEAR(p.yaw, yaw, 1e-12);
    // Round trip through the goal message.
    const auto goal = toPoseStamped({p.x, p.y}, yaw, "map", ros::Time(1.0));
    EXPECT_EQ(goal.header.frame_id, "map");
    geometry_msgs::Transform back;
    back.rotation = goal.pose.orientation;
    EXPECT_NEAR(toPose2(back).yaw, yaw, 1e-12);
  }
}

TEST(FromPolygon, ReadsTheVerticesInTheMapFrameAndRefusesAnother) {
  geometry_msgs::PolygonStamped p;
  for (const auto& [x, y] : {std::pair{0.0, 0.0}, {2.5, 0.0}, {2.5, 1.5}}) {
    geometry_msgs::Point32 q;
    q.x = static_cast<float>(x);
    q.y = static_cast<float>(y);
    q.z = 7.0f;
    p.polygon.points.push_back(q);
  }
  const std::vector<Point2> want{{0.0, 0.0}, {2.5, 0.0}, {2.5, 1.5}};
  EXPECT_EQ(fromPolygon(p, "map"), want);  // an empty frame counts as the map frame
  p.header.frame_id = "map";
  EXPECT_EQ(fromPolygon(p, "map"), want);
  p.header.frame_id = "odom";
  try {
    (void)fromPolygon(p, "map");
    FAIL();
  } catch (const InvalidParamsError& e) {
    EXPECT_NE(std::string(e.what()).find("'odom'"), std::string::npos) << e.what();
  }
}

TEST(ToPath, HeadsEachPoseTowardsTheNextPoint) {
  const auto path = toPath({{0, 0}, {1, 0}, {1, 1}}, "map", ros::Time(2.0));
  ASSERT_EQ(path.poses.size(), 3u);
  auto yaw = [](const geometry_msgs::PoseStamped& p) {
    geometry_msgs::Transform t;
    t.rotation = p.pose.orientation;
    return toPose2(t).yaw;
  };
  EXPECT_NEAR(yaw(path.poses[0]), 0.0, 1e-12);
  EXPECT_NEAR(yaw(path.poses[1]), M_PI / 2, 1e-12);
  EXPECT_NEAR(yaw(path.poses[2]), M_PI / 2, 1e-12);
  EXPECT_DOUBLE_EQ(path.poses[2].pose.position.y, 1.0);
  EXPECT_TRUE(toPath({}, "map", ros::Time(2.0)).poses.empty());
}

TEST(ToMarkers, OneMarkerPerNamespaceDeletesEmptyLayers) {
  DebugLayers d;
  d.circleLayer("gvd_nodes") = {{1.0, 1.0, 0.5, 0}, {2.0, 1.0, 0.4, 1}};
  d.circleLayer("topo_nodes") = {{1.0, 1.0, 0.5, 0}};
  d.polylineLayer("edges") = {{{1.0, 1.0}, {2.0, 1.0}, {2.0, 2.0}}};
  d.polylineLayer("regions") = {{{0.0, 0.0}, {3.0, 0.0}, {3.0, 3.0}, {0.0, 3.0}, {0.0, 0.0}}};
  d.frontiers = {{3.0, 3.0}, {3.1, 3.0}, {3.2, 3.0}};
  DebugCandidate c;
  c.target = {3.1, 3.0};
  c.total = 4.25;
  c.terms = {{"T", 3.5, "m"}, {"N", 2.0, ""}};
  d.chosen = c;
  const auto m = toMarkers(d, "map", ros::Time(3.0));
  ASSERT_EQ(m.markers.size(), kMarkerNamespaces.size());
  for (std::size_t i = 0; i < m.markers.size(); ++i) {
    EXPECT_EQ(m.markers[i].ns, kMarkerNamespaces[i]);
    EXPECT_EQ(m.markers[i].header.frame_id, "map");
  }
  using visualization_msgs::Marker;
  EXPECT_EQ(m.markers[0].action, Marker::ADD);
  EXPECT_EQ(m.markers[0].points.size(), 2u * 16u * 3u);  // two disks, 16 triangles each
  // Every fan vertex lies on its disk's rim or centre.
  for (std::size_t k = 0; k < m.markers[0].points.size(); ++k) {
    const auto& disk = d.circleLayer("gvd_nodes")[k / 48];
    const double r = std::hypot(m.markers[0].points[k].x - disk.x, m.markers[0].points[k].y - disk.y);
    EXPECT_TRUE(std::abs(r) < 1e-9 || std::abs(r - disk.r) < 1e-9) << r;
  }
  EXPECT_EQ(m.markers[1].points.size(), 1u);
  EXPECT_EQ(m.markers[2].points.size(), 4u);  // 2 segments
  ASSERT_EQ(m.markers[3].points.size(), 8u);  // the closed square outline: 4 segments
  EXPECT_DOUBLE_EQ(m.markers[3].points[2].x, 3.0);
  EXPECT_DOUBLE_EQ(m.markers[3].points[7].y, 0.0);
  EXPECT_EQ(m.markers[4].points.size(), 3u);
  EXPECT_EQ(m.markers[5].action, Marker::DELETE);  // no blacklisted frontiers
  EXPECT_EQ(m.markers[6].action, Marker::ADD);
  EXPECT_DOUBLE_EQ(m.markers[6].pose.position.x, 3.1);
  EXPECT_NE(m.markers[7].text.find("C=4.25"), std::string::npos) << m.markers[7].text;
  EXPECT_NE(m.markers[7].text.find("N=2"), std::string::npos) << m.markers[7].text;

  const auto empty = toMarkers(DebugLayers{}, "map", ros::Time(3.0));
  ASSERT_EQ(empty.markers.size(), kMarkerNamespaces.size());
  for (const auto& mk : empty.markers) EXPECT_EQ(mk.action, Marker::DELETE) << mk.ns;
}

TEST(RadiusWarning, SaysWhatGoesWrongWhenTheCostmapKeepsMoreClearance) {
  EXPECT_EQ(radiusWarning(0.105, 0.0), "");  // not given
  EXPECT_EQ(radiusWarning(0.3, 0.25), "");   // gvdtg keeps more than the costmap: consistent
  EXPECT_EQ(radiusWarning(0.25, 0.25), "");
  const std::string w = radiusWarning(0.105, 0.3);
  EXPECT_NE(w.find("~robot_radius 0.105 m"), std::string::npos) << w;
  EXPECT_NE(w.find("inflation radius 0.3 m"), std::string::npos) << w;
  EXPECT_NE(w.find("blacklists"), std::string::npos) << w;
}

TEST(StatusText, NamesTheStateAndTheReason) {
  EXPECT_EQ(statusText(PlanStatus::Goal, ""), "exploring");
  EXPECT_EQ(statusText(PlanStatus::Done, "no frontier left"), "done: no frontier left");
  EXPECT_EQ(statusText(PlanStatus::Stuck, "x"), "stuck: x");
}

}  // namespace
}  // namespace gvdtg::ros1
