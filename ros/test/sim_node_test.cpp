// SPDX-License-Identifier: BSD-3-Clause
// Integration test of gvdtg_sim_node in lock-step on S1 against a real roscore on a free loopback
// port (harness in ros_harness.hpp: every process started is stopped on every path): the map
// grows like a SLAM map, scans and TF flow, and move_base goals sent through actionlib succeed
// or are aborted.
#include <actionlib/client/simple_action_client.h>
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <map_msgs/OccupancyGridUpdate.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "ros_harness.hpp"

namespace {

using gvdtg_test::Process;
using MoveBaseClient = actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction>;
constexpr int kWatchdogSeconds = 150;  // the whole binary; ctest's TIMEOUT is larger

/// Geometry and known-cell count of one published map.
struct MapInfo {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // world bounds [m]
  int width = 0, height = 0;              // [cells]
  std::size_t known = 0;
  double min_margin_m = 0;  // smallest distance from a known cell to an edge of the map
};

MapInfo infoOf(const nav_msgs::OccupancyGrid& m) {
  MapInfo i;
  const double r = m.info.resolution;
  i.width = static_cast<int>(m.info.width);
  i.height = static_cast<int>(m.info.height);
  i.x0 = m.info.origin.position.x;
  i.y0 = m.info.origin.position.y;
  i.x1 = i.x0 + m.info.width * r;
  i.y1 = i.y0 + m.info.height * r;
  int kx0 = static_cast<int>(m.info.width), ky0 = static_cast<int>(m.info.height), kx1 = -1, ky1 = -1;
  for (unsigned y = 0; y < m.info.height; ++y)
    for (unsigned x = 0; x < m.info.width; ++x)
      if (m.data[y * m.info.width + x] >= 0) {
        ++i.known;
        kx0 = std::min(kx0, static_cast<int>(x));
        ky0 = std::min(ky0, static_cast<int>(y));
        kx1 = std::max(kx1, static_cast<int>(x));
        ky1 = std::max(ky1, static_cast<int>(y));
      }
  const int w = static_cast<int>(m.info.width), h = static_cast<int>(m.info.height);
  i.min_margin_m = std::min({kx0, ky0, w - 1 - kx1, h - 1 - ky1}) * r;
  return i;
}

class SimUnderTest {
 public:
  SimUnderTest() : proc_(args(), "sim.log") {
    map_sub_ = nh_.subscribe<nav_msgs::OccupancyGrid>("/map", 10, [this](const auto& m) {
      std::lock_guard lock(mutex_);
      maps_.push_back(infoOf(*m));
      cv_.notify_all();
    });
    update_sub_ = nh_.subscribe<map_msgs::OccupancyGridUpdate>("/map_updates", 50, [this](const auto& u) {
      std::lock_guard lock(mutex_);
      ++updates_;
      // A patch lies inside the map published last (the one it patches).
      if (!maps_.empty() && (u->x < 0 || u->y < 0 || u->x + static_cast<int>(u->width) > maps_.back().width ||
                             u->y + static_cast<int>(u->height) > maps_.back().height))
        ++bad_updates_;
      cv_.notify_all();
    });
    scan_sub_ = nh_.subscribe<sensor_msgs::LaserScan>("/scan", 10, [this](const auto& s) {
      std::lock_guard lock(mutex_);
      scans_.push_back(*s);
      if (scans_.size() > 5) scans_.erase(scans_.begin());
      ++scan_count_;
      cv_.notify_all();
    });
    odom_sub_ = nh_.subscribe<nav_msgs::Odometry>("/odom", 10, [this](const auto& o) {
      std::lock_guard lock(mutex_);
      odom_ = *o;
      cv_.notify_all();
    });
    clock_sub_ = nh_.subscribe<rosgraph_msgs::Clock>("/clock", 10, [this](const auto& c) {
      std::lock_guard lock(mutex_);
      clock_ = c->clock.toSec();
    });
  }

  bool waitFor(double timeout_s, const std::function<bool()>& pred) {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, std::chrono::duration<double>(timeout_s), pred);
  }
  Process& process() { return proc_; }
  double distanceTo(double x, double y) {
    std::lock_guard lock(mutex_);
    return std::hypot(odom_.pose.pose.position.x - x, odom_.pose.pose.position.y - y);
  }

  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<MapInfo> maps_;
  std::size_t updates_ = 0;
  std::size_t bad_updates_ = 0;
  std::vector<sensor_msgs::LaserScan> scans_;
  std::size_t scan_count_ = 0;
  nav_msgs::Odometry odom_;
  double clock_ = 0.0;

 private:
  static std::vector<std::string> args() {
    // Nothing answers here, so each lock-step wait ends by its (short) timeout.
    return {GVDTG_SIM_NODE,
            "__name:=sim",
            "_map:=" GVDTG_SOURCE_DIR "/maps/S1.yaml",
            "_lockstep:=true",
            "_lockstep_timeout:=0.05",
            "_map_period:=2.0"};
  }
  ros::NodeHandle nh_;
  Process proc_;
  ros::Subscriber map_sub_, update_sub_, scan_sub_, odom_sub_, clock_sub_;
};

SimUnderTest* g_sim = nullptr;

move_base_msgs::MoveBaseGoal goalAt(double x, double y) {
  move_base_msgs::MoveBaseGoal g;
  g.target_pose.header.frame_id = "map";
  g.target_pose.header.stamp = ros::Time::now();
  g.target_pose.pose.position.x = x;
  g.target_pose.pose.position.y = y;
  g.target_pose.pose.orientation.w = 1.0;
  return g;
}

TEST(SimNode, PublishesScansTfAndAGrowingMapWithAnUnknownMargin) {
  SimUnderTest& sim = *g_sim;
  ASSERT_TRUE(sim.waitFor(20.0, [&] { return sim.maps_.size() >= 2 && sim.scan_count_ >= 5; })) << sim.process().log();
  {
    std::lock_guard lock(sim.mutex_);
    const sensor_msgs::LaserScan& s = sim.scans_.back();
    EXPECT_EQ(s.header.frame_id, "base_link");
    EXPECT_EQ(s.ranges.size(), 271u);  // 270 deg at 1 deg
    EXPECT_NEAR(s.angle_min, -2.35619, 1e-4);
    EXPECT_NEAR(s.range_max, 3.5, 1e-6);
    EXPECT_GT(sim.clock_, 1.0);
    for (const MapInfo& m : sim.maps_) EXPECT_GE(m.min_margin_m, 2.0 - 1e-6);
  }
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  std::string error;
  ASSERT_TRUE(buffer.canTransform("map", "base_link", ros::Time(0), ros::Duration(10.0), &error)) << error;
  const auto t = buffer.lookupTransform("map", "base_link", ros::Time(0));
  EXPECT_NEAR(t.transform.translation.x, 1.525, 0.05);
  EXPECT_NEAR(t.transform.translation.y, 1.525, 0.05);
}

TEST(SimNode, ActionGoalIsReachedAndTheMapGrowsAsTheRobotSeesMore) {
  SimUnderTest& sim = *g_sim;
  MoveBaseClient client("move_base", false);
  ASSERT_TRUE(client.waitForServer(ros::Duration(10.0))) << sim.process().log();
  MapInfo before;
  {
    std::lock_guard lock(sim.mutex_);
    ASSERT_FALSE(sim.maps_.empty());
    before = sim.maps_.back();
  }
  std::size_t feedback = 0;
  client.sendGoal(goalAt(4.5, 1.6), MoveBaseClient::SimpleDoneCallback(), MoveBaseClient::SimpleActiveCallback(),
                  [&](const move_base_msgs::MoveBaseFeedbackConstPtr&) { ++feedback; });
  ASSERT_TRUE(client.waitForResult(ros::Duration(60.0))) << sim.process().log();
  EXPECT_EQ(client.getState(), actionlib::SimpleClientGoalState::SUCCEEDED) << client.getState().getText() << "\n"
                                                                            << sim.process().log();
  EXPECT_GT(feedback, 0u);
  // Odometry comes on its own connection, a few steps behind the result at most.
  EXPECT_TRUE(sim.waitFor(
      5.0,
      [&] { return std::hypot(sim.odom_.pose.pose.position.x - 4.5, sim.odom_.pose.pose.position.y - 1.6) < 0.11; }))
      << "robot at distance " << sim.distanceTo(4.5, 1.6) << " from the goal";
  // The next full map holds what was seen on the way: more known cells, bounds grown, margin kept.
  const std::size_t n = sim.maps_.size();
  ASSERT_TRUE(sim.waitFor(20.0, [&] { return sim.maps_.size() > n; }));
  std::lock_guard lock(sim.mutex_);
  const MapInfo& after = sim.maps_.back();
  // Moving, the robot sees new cells with every scan: patches come between the full maps.
  EXPECT_GT(sim.updates_, 0u) << "no map_updates between two maps";
  EXPECT_EQ(sim.bad_updates_, 0u) << "map_updates patches outside the map";
  EXPECT_GT(after.known, before.known);
  EXPECT_GT(after.x1, before.x1) << "the map did not grow towards where the robot went";
  EXPECT_LE(after.x0, before.x0);
  EXPECT_LE(after.y0, before.y0);
  EXPECT_GE(after.min_margin_m, 2.0 - 1e-6);
}

TEST(SimNode, UnreachableGoalsAreAborted) {
  MoveBaseClient client("move_base", false);
  ASSERT_TRUE(client.waitForServer(ros::Duration(10.0)));
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{{18.5, 18.5}, {-5.0, 1.0}}) {
    client.sendGoal(goalAt(x, y));
    ASSERT_TRUE(client.waitForResult(ros::Duration(20.0)));
    EXPECT_EQ(client.getState(), actionlib::SimpleClientGoalState::ABORTED)
        << "(" << x << ", " << y << "): " << client.getState().getText();
    EXPECT_FALSE(client.getState().getText().empty());
  }
  EXPECT_TRUE(g_sim->process().running());
}

TEST(SimNode, SimpleGoalIsDriven) {
  SimUnderTest& sim = *g_sim;
  ros::NodeHandle nh;
  ros::Publisher pub = nh.advertise<geometry_msgs::PoseStamped>("/move_base_simple/goal", 1, true);
  geometry_msgs::PoseStamped g;
  g.header.frame_id = "map";
  g.pose.position.x = 4.0;
  g.pose.position.y = 2.5;
  g.pose.orientation.w = 1.0;
  pub.publish(g);
  EXPECT_TRUE(sim.waitFor(60.0, [&] {
    return std::hypot(sim.odom_.pose.pose.position.x - 4.0, sim.odom_.pose.pose.position.y - 2.5) < 0.11;
  })) << sim.process().log();
}

bool waitState(MoveBaseClient& c, actionlib::SimpleClientGoalState::StateEnum s, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (c.getState() != s && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  return c.getState() == s;
}

TEST(SimNode, ANewGoalPreemptsTheActiveOneAndACancelStops) {
  SimUnderTest& sim = *g_sim;
  MoveBaseClient first("move_base", false), second("move_base", false);
  ASSERT_TRUE(first.waitForServer(ros::Duration(10.0)) && second.waitForServer(ros::Duration(10.0)));
  first.sendGoal(goalAt(2.5, 3.0));
  ASSERT_TRUE(waitState(first, actionlib::SimpleClientGoalState::ACTIVE, 10.0)) << first.getState().toString();
  second.sendGoal(goalAt(3.5, 2.0));
  EXPECT_TRUE(waitState(first, actionlib::SimpleClientGoalState::PREEMPTED, 10.0)) << first.getState().toString();
  ASSERT_TRUE(second.waitForResult(ros::Duration(60.0)));
  EXPECT_EQ(second.getState(), actionlib::SimpleClientGoalState::SUCCEEDED) << second.getState().getText();

  first.sendGoal(goalAt(2.5, 3.0));
  ASSERT_TRUE(waitState(first, actionlib::SimpleClientGoalState::ACTIVE, 10.0));
  first.cancelGoal();
  EXPECT_TRUE(waitState(first, actionlib::SimpleClientGoalState::PREEMPTED, 10.0)) << first.getState().toString();
  EXPECT_GT(sim.distanceTo(2.5, 3.0), 0.11);  // stopped on the way
}

TEST(SimNode, BadInputExitsNonZeroNamingTheParameterOrFile) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{}, "~map is not set"},
      {{"_map:=/nonexistent/map.yaml"}, "/nonexistent/map.yaml"},
      {{"_map:=" GVDTG_SOURCE_DIR "/maps/S1.yaml", "_rate:=fast"}, "~rate"},
      {{"_map:=" GVDTG_SOURCE_DIR "/maps/S1.yaml", "_map_period:=0.0"}, "~map_period"},
      {{"_map:=" GVDTG_SOURCE_DIR "/maps/S1.yaml", "_start:=[0.0, 0.0, 0.0]"}, "start"},
      {{"_map:=" GVDTG_SOURCE_DIR "/maps/S1.yaml", "_params_file:=/nonexistent/p.yaml"}, "/nonexistent/p.yaml"},
  };
  int k = 0;
  for (const auto& [extra, must_mention] : cases) {
    std::vector<std::string> argv = {GVDTG_SIM_NODE, "__name:=bad" + std::to_string(k)};
    argv.insert(argv.end(), extra.begin(), extra.end());
    Process node(argv, "bad" + std::to_string(k++) + ".log");
    const int code = node.waitExit(15.0);
    EXPECT_EQ(code, 2) << must_mention << "\n" << node.log();
    EXPECT_NE(node.log().find(must_mention), std::string::npos) << must_mention << ":\n" << node.log();
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::unique_ptr<SimUnderTest> sim;
  return gvdtg_test::runWithRoscore(
      argc, argv, GVDTG_ROSCORE, kWatchdogSeconds,
      [&] {
        ros::param::set("/use_sim_time", true);  // for the node; this process keeps the wall clock
        sim = std::make_unique<SimUnderTest>();
        g_sim = sim.get();
      },
      [&] { sim.reset(); });
}
