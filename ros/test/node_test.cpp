// SPDX-License-Identifier: BSD-3-Clause
// Integration test of gvdtg_explore against a real roscore on a free loopback port (harness in
// ros_harness.hpp: every process started is stopped on every path).
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <actionlib/server/simple_action_server.h>
#include <geometry_msgs/PolygonStamped.h>
#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <map_msgs/OccupancyGridUpdate.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <std_msgs/String.h>
#include <std_srvs/SetBool.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>
#include <nlohmann/json.hpp>

#include "gvdtg/frontier/grid_frontiers.hpp"
#include "gvdtg/grid/grid_algorithms.hpp"
#include "gvdtg/io/map_io.hpp"
#include "gvdtg_ros/conversions.hpp"
#include "ros_harness.hpp"

namespace {

using gvdtg_test::Process;
constexpr int kWatchdogSeconds = 200;  // the whole binary; ctest's TIMEOUT is larger

// ---- maps ------------------------------------------------------------------------------------

struct TestMaps {
  gvdtg::OccupancyGrid full;     // S1 ground truth (all known)
  gvdtg::OccupancyGrid partial;  // what a first 360° scan of radius 3 m from the start reveals
  gvdtg::Pose2 start;
};

TestMaps makeMaps() {
  const auto loaded = gvdtg::io::loadMap(std::string(GVDTG_SOURCE_DIR) + "/maps/S1.yaml");
  TestMaps m{loaded.grid, loaded.grid, loaded.meta.start.value_or(gvdtg::Pose2{1.525, 1.525, 0.0})};
  const gvdtg::CellIndex s = m.full.worldToCell(m.start.position());
  const double r_cells = 3.0 / m.full.resolution();
  for (int y = 0; y < m.full.height(); ++y) {
    for (int x = 0; x < m.full.width(); ++x) {
      bool seen = std::hypot(x - s.x, y - s.y) <= r_cells;
      if (seen) {  // visible when no occupied cell lies before it on the line from the start
        gvdtg::forEachSupercoverCell(s, {x, y}, [&](int cx, int cy) {
          if (cx == x && cy == y) return false;
          if (m.full.get(cx, cy) != gvdtg::CellState::Free) seen = false;
          return seen;
        });
      }
      if (!seen) m.partial(x, y) = gvdtg::CellState::Unknown;
    }
  }
  return m;
}

nav_msgs::OccupancyGrid toMsg(const gvdtg::OccupancyGrid& g) {
  nav_msgs::OccupancyGrid msg;
  msg.header.frame_id = "map";
  msg.header.stamp = ros::Time::now();
  msg.info.width = static_cast<unsigned>(g.width());
  msg.info.height = static_cast<unsigned>(g.height());
  msg.info.resolution = static_cast<float>(g.resolution());
  msg.info.origin.position.x = g.origin().x;
  msg.info.origin.position.y = g.origin().y;
  msg.info.origin.orientation.w = 1.0;
  msg.data.resize(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    msg.data[i] = g[i] == gvdtg::CellState::Free ? 0 : g[i] == gvdtg::CellState::Occupied ? 100 : -1;
  }
  return msg;
}

/// The same world in a bigger grid: `pad` unknown cells added on the left and bottom.
gvdtg::OccupancyGrid padded(const gvdtg::OccupancyGrid& g, int pad) {
  gvdtg::OccupancyGrid out(g.width() + pad, g.height() + pad, g.resolution(),
                           {g.origin().x - pad * g.resolution(), g.origin().y - pad * g.resolution()});
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) out(x + pad, y + pad) = g(x, y);
  return out;
}

/// The goal is in a known-free cell and a frontier cell of `map` is within `tol_m` of it.
::testing::AssertionResult goalAtFrontier(const gvdtg::OccupancyGrid& map, double gx, double gy, double tol_m) {
  const gvdtg::CellIndex c = map.worldToCell({gx, gy});
  if (!map.isFree(c.x, c.y))
    return ::testing::AssertionFailure() << "goal (" << gx << ", " << gy << ") is not in a known-free cell";
  const int r = static_cast<int>(std::ceil(tol_m / map.resolution()));
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      if (std::hypot(dx, dy) * map.resolution() <= tol_m && map.inBounds(c.x + dx, c.y + dy) &&
          gvdtg::frontier::isFrontierCell(map, c.x + dx, c.y + dy))
        return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "no frontier cell within " << tol_m << " m of the goal (" << gx << ", " << gy
                                       << ")";
}

// ---- the node under test and what it publishes ----------------------------------------------

class NodeUnderTest {
 public:
  NodeUnderTest(const std::string& ns, std::vector<std::string> extra_args = {})
      : nh_(ns), proc_(args(ns, std::move(extra_args)), "node" + ns.substr(1) + ".log") {
    goal_sub_ = nh_.subscribe<geometry_msgs::PoseStamped>("move_base_simple/goal", 10, [this](const auto& m) {
      std::lock_guard lock(mutex_);
      goals_.push_back(*m);
      cv_.notify_all();
    });
    marker_sub_ = nh_.subscribe<visualization_msgs::MarkerArray>("gvdtg/markers", 10, [this](const auto& m) {
      std::lock_guard lock(mutex_);
      markers_.push_back(*m);
      cv_.notify_all();
    });
    status_sub_ = nh_.subscribe<std_msgs::String>("gvdtg/status", 50, [this](const auto& m) {
      std::lock_guard lock(mutex_);
      // Every status is one JSON object; a parse failure fails the test through an empty text.
      const nlohmann::json j = nlohmann::json::parse(m->data, nullptr, false);
      statuses_.push_back(j.is_object() ? j.value("text", "") : "");
      status_json_.push_back(j.is_object() ? j : nlohmann::json::object());
      cv_.notify_all();
    });
    frontier_sub_ = nh_.subscribe<geometry_msgs::PoseArray>("gvdtg/frontiers", 10, [this](const auto& m) {
      std::lock_guard lock(mutex_);
      frontier_counts_.push_back(m->poses.size());
      cv_.notify_all();
    });
    map_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
    update_pub_ = nh_.advertise<map_msgs::OccupancyGridUpdate>("map_updates", 10);
    resume_pub_ = nh_.advertise<std_msgs::Bool>("gvdtg/resume", 1, true);
    boundary_pub_ = nh_.advertise<geometry_msgs::PolygonStamped>("gvdtg/boundary", 1, true);
  }

  /// Publishes a map once the node is up and connected (its first status reached us), so no
  /// status it publishes in reaction is missed.
  void publishMap(const nav_msgs::OccupancyGrid& m) {
    waitFor(10.0, [&] { return !statuses_.empty(); });
    map_pub_.publish(m);
  }
  /// Publishes a map update once the node subscribes to them (not latched: sent before, it is lost).
  bool publishUpdate(const map_msgs::OccupancyGridUpdate& u) {
    const auto end = gvdtg_test::Clock::now() + std::chrono::seconds(10);
    while (update_pub_.getNumSubscribers() == 0 && gvdtg_test::Clock::now() < end)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (update_pub_.getNumSubscribers() == 0) return false;
    update_pub_.publish(u);
    return true;
  }
  /// Publishes an exploration boundary (latched) with the given vertices and frame.
  void boundary(const std::vector<std::pair<double, double>>& vertices, const std::string& frame = "map") {
    geometry_msgs::PolygonStamped p;
    p.header.frame_id = frame;
    for (const auto& [x, y] : vertices) {
      geometry_msgs::Point32 q;
      q.x = static_cast<float>(x);
      q.y = static_cast<float>(y);
      p.polygon.points.push_back(q);
    }
    boundary_pub_.publish(p);
  }
  void resume(bool on) {
    std_msgs::Bool b;
    b.data = on;
    resume_pub_.publish(b);
  }
  /// Waits until `pred` holds (checked under the lock) or `timeout_s` passes.
  bool waitFor(double timeout_s, const std::function<bool()>& pred) {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, std::chrono::duration<double>(timeout_s), pred);
  }
  /// Whether a status published so far satisfies `pred` (call under the lock, e.g. in waitFor).
  bool sawJson(const std::function<bool(const nlohmann::json&)>& pred) const {
    for (const auto& j : status_json_)
      if (pred(j)) return true;
    return false;
  }
  nlohmann::json lastStatus() {
    std::lock_guard lock(mutex_);
    return status_json_.empty() ? nlohmann::json::object() : status_json_.back();
  }
  bool sawStatus(const std::string& prefix) const {
    for (const auto& s : statuses_)
      if (s.rfind(prefix, 0) == 0) return true;
    return false;
  }
  std::string statusList() {
    std::lock_guard lock(mutex_);
    std::string all;
    for (const auto& s : statuses_) all += "[" + s + "] ";
    return all;
  }
  Process& process() { return proc_; }

  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<geometry_msgs::PoseStamped> goals_;
  std::vector<visualization_msgs::MarkerArray> markers_;
  std::vector<std::string> statuses_;        // the "text" field of each status
  std::vector<nlohmann::json> status_json_;  // each status as published
  std::vector<std::size_t> frontier_counts_;

 private:
  // The simple goal interface unless a test asks for another.
  static std::vector<std::string> args(const std::string& ns, std::vector<std::string> extra) {
    std::vector<std::string> a = {GVDTG_EXPLORE_NODE, "__ns:=" + ns, "__name:=explore",
                                  "_planner:=" GVDTG_ROS_TEST_PLANNER, "_planner_frequency:=5.0"};
    bool interface_given = false;
    for (auto& e : extra) {
      interface_given = interface_given || e.rfind("_goal_interface:=", 0) == 0;
      a.push_back(std::move(e));
    }
    if (!interface_given) a.push_back("_goal_interface:=simple");
    return a;
  }
  ros::NodeHandle nh_;
  Process proc_;
  ros::Subscriber goal_sub_, marker_sub_, status_sub_, frontier_sub_;
  ros::Publisher map_pub_, update_pub_, resume_pub_, boundary_pub_;
};

const TestMaps& maps() {
  static const TestMaps m = makeMaps();
  return m;
}

constexpr double kFrontierTolM = 1.0;  // goals may stand off the frontier by the robot's clearance

bool markersHaveFrontiers(const std::vector<visualization_msgs::MarkerArray>& all) {
  for (const auto& arr : all)
    for (const auto& mk : arr.markers)
      if (mk.ns == "frontiers" && mk.action == visualization_msgs::Marker::ADD && !mk.points.empty()) return true;
  return false;
}

TEST(ExploreNode, PublishesAFrontierGoalMarkersAndDoneOnS1) {
  ASSERT_LT(maps().partial.count(gvdtg::CellState::Unknown), maps().partial.size());
  NodeUnderTest node("/s1");
  node.publishMap(toMsg(maps().partial));
  ASSERT_TRUE(node.waitFor(15.0, [&] { return !node.goals_.empty(); }))
      << "no goal; statuses " << node.statusList() << "\nnode log:\n"
      << node.process().log();
  {
    std::lock_guard lock(node.mutex_);
    const auto& g = node.goals_.front();
    EXPECT_EQ(g.header.frame_id, "map");
    EXPECT_TRUE(goalAtFrontier(maps().partial, g.pose.position.x, g.pose.position.y, kFrontierTolM));
  }
  EXPECT_TRUE(node.waitFor(5.0, [&] { return markersHaveFrontiers(node.markers_); })) << "no frontier markers";
  EXPECT_TRUE(node.waitFor(5.0, [&] { return !node.frontier_counts_.empty() && node.frontier_counts_.back() > 0; }));
  EXPECT_TRUE(node.waitFor(5.0, [&] { return node.sawStatus("exploring"); })) << node.statusList();

  node.resume(false);
  EXPECT_TRUE(node.waitFor(5.0, [&] { return node.sawStatus("paused"); })) << node.statusList();
  node.resume(true);

  node.publishMap(toMsg(maps().full));
  EXPECT_TRUE(node.waitFor(15.0, [&] { return node.sawStatus("done"); }))
      << "statuses " << node.statusList() << "\nnode log:\n"
      << node.process().log();
  EXPECT_TRUE(node.process().running());
}

TEST(ExploreNode, ABoundaryTopicEndsExplorationInsideItAndClearingItResumes) {
  // The partial S1 map is known within 3 m of the start (1.525, 1.525): a boundary over
  // [0.3, 2.5]^2 holds no frontier, so the node is done; cleared, the frontiers are targets again.
  NodeUnderTest node("/bnd");
  node.publishMap(toMsg(maps().partial));
  ASSERT_TRUE(node.waitFor(15.0, [&] { return node.sawStatus("exploring"); })) << node.statusList();
  // Another frame: refused and logged. The node keeps one boundary message in its queue, so the
  // next one is published only once this one was handled.
  node.boundary({{0.3, 0.3}, {2.5, 0.3}, {2.5, 2.5}}, "odom");
  const auto refused = [&] { return node.process().log().find("not in the map frame 'map'") != std::string::npos; };
  for (int i = 0; i < 200 && !refused(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_TRUE(refused()) << node.process().log();
  node.boundary({{0.3, 0.3}, {2.5, 0.3}, {2.5, 2.5}, {0.3, 2.5}});
  EXPECT_TRUE(node.waitFor(15.0,
                           [&] {
                             return node.sawJson([](const nlohmann::json& j) {
                               return j["state"] == "done" && j["boundary_vertices"] == 4;
                             });
                           }))
      << node.statusList() << "\nnode log:\n"
      << node.process().log();
  const std::size_t goals_before = [&] {
    std::lock_guard lock(node.mutex_);
    return node.goals_.size();
  }();
  node.boundary({});
  EXPECT_TRUE(node.waitFor(15.0, [&] {
    return node.goals_.size() > goals_before && !node.status_json_.empty() &&
           node.status_json_.back()["boundary_vertices"] == 0;
  })) << node.statusList();
  EXPECT_TRUE(node.process().running());
}

TEST(ExploreNode, ReanchorsTheSamePlannerWhenTheMapOriginAndSizeChange) {
  NodeUnderTest node("/grow");
  node.publishMap(toMsg(maps().partial));
  ASSERT_TRUE(node.waitFor(15.0, [&] { return !node.goals_.empty(); })) << node.process().log();
  const gvdtg::OccupancyGrid bigger = padded(maps().partial, 20);  // SLAM grew the map left and down
  node.publishMap(toMsg(bigger));
  ASSERT_TRUE(node.waitFor(15.0, [&] {
    return node.process().log().find("planner re-anchored, kept") != std::string::npos;
  })) << node.process().log();
  EXPECT_TRUE(node.waitFor(5.0, [&] {
    return node.sawJson([](const nlohmann::json& j) { return j.value("reanchors", 0) >= 1; });
  })) << node.statusList();
  EXPECT_EQ(node.lastStatus().value("planner_creations", 0), 1);
  EXPECT_EQ(node.lastStatus().value("planner_resets", 0), 0);
  // The goal in force (re-sent only when the target changes) is a frontier of the grown map.
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  {
    std::lock_guard lock(node.mutex_);
    const auto& g = node.goals_.back();
    EXPECT_TRUE(goalAtFrontier(bigger, g.pose.position.x, g.pose.position.y, kFrontierTolM));
  }
  EXPECT_TRUE(node.process().running());
}

/// A patch of `w` x `h` Free cells at cell (x, y), stamped `stamp`.
map_msgs::OccupancyGridUpdate freePatch(int x, int y, unsigned w, unsigned h, const ros::Time& stamp) {
  map_msgs::OccupancyGridUpdate u;
  u.header.frame_id = "map";
  u.header.stamp = stamp;
  u.x = x;
  u.y = y;
  u.width = w;
  u.height = h;
  u.data.assign(static_cast<std::size_t>(w) * h, 0);
  return u;
}

TEST(ExploreNode, DropsAMapUpdateOlderThanTheFullMapItArrivesAfter) {
  // As on a SLAM map that grew: a patch cut from the smaller map arrives after the grown one. Its
  // offsets are cells of the smaller map; written into the grown one, its cells would land 20
  // cells off, in unknown space, where the planner then finds free cells that are not there.
  NodeUnderTest node("/stale");
  const gvdtg::OccupancyGrid& small = maps().partial;
  node.publishMap(toMsg(small));
  ASSERT_TRUE(node.waitFor(15.0, [&] { return !node.goals_.empty(); })) << node.process().log();
  const ros::Time small_stamp = ros::Time::now();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  node.publishMap(toMsg(padded(small, 20)));
  ASSERT_TRUE(node.waitFor(15.0, [&] {
    return node.sawJson([](const nlohmann::json& j) { return j.value("reanchors", 0) >= 1; });
  })) << node.statusList();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const double before = node.lastStatus().value("explored_area_m2", 0.0);

  // Both patches lie in the unknown far corner, in either frame.
  const int x = small.width() - 30, y = small.height() - 30;
  ASSERT_TRUE(node.publishUpdate(freePatch(x, y, 10, 10, small_stamp)));          // stale: 100 cells
  ASSERT_TRUE(node.publishUpdate(freePatch(x - 12, y, 6, 5, ros::Time::now())));  // current: 30 cells
  ASSERT_TRUE(node.waitFor(10.0,
                           [&] {
                             return node.sawJson([&](const nlohmann::json& j) {
                               return j.value("explored_area_m2", 0.0) > before + 1e-9;
                             });
                           }))
      << "no update was applied; " << node.statusList();
  std::this_thread::sleep_for(std::chrono::milliseconds(600));  // a few cycles at 5 Hz
  const double cell = small.resolution() * small.resolution();
  const nlohmann::json last = node.lastStatus();
  EXPECT_NEAR(last.value("explored_area_m2", 0.0), before + 30 * cell, 1e-6) << "the stale patch was applied";
  EXPECT_EQ(last.value("stale_map_updates", 0), 1) << last.dump();
  EXPECT_TRUE(node.process().running());
}

TEST(ExploreNode, RejectsAMapWithInconsistentDataSizeAndKeepsRunning) {
  NodeUnderTest node("/bad");
  auto bad = toMsg(maps().partial);
  bad.data.resize(bad.data.size() - 7);
  node.publishMap(bad);
  EXPECT_TRUE(node.waitFor(10.0, [&] { return node.sawStatus("error: map rejected"); }))
      << "statuses " << node.statusList() << "\n"
      << node.process().log();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_TRUE(node.process().running()) << node.process().log();
  EXPECT_NE(node.process().log().find("map rejected"), std::string::npos);
  {
    std::lock_guard lock(node.mutex_);
    EXPECT_TRUE(node.goals_.empty());
  }
  node.publishMap(toMsg(maps().partial));  // a good map afterwards still works
  EXPECT_TRUE(node.waitFor(15.0, [&] { return !node.goals_.empty(); })) << node.process().log();
}

bool lastErrorHas(const nlohmann::json& j, const std::string& text) {
  return j.value("last_error", "").find(text) != std::string::npos;
}

TEST(ExploreNode, RejectsANanOriginAndAZeroResolutionKeepsThePreviousMapAndRecovers) {
  NodeUnderTest node("/badgeo");
  auto nan_origin = toMsg(maps().partial);
  nan_origin.info.origin.position.x = std::nan("");
  node.publishMap(nan_origin);
  EXPECT_TRUE(node.waitFor(10.0,
                           [&] {
                             return node.sawJson([](const nlohmann::json& j) {
                               return j.value("state", "") == "error" && lastErrorHas(j, "map rejected") &&
                                      lastErrorHas(j, "origin") && lastErrorHas(j, "not finite");
                             });
                           }))
      << "statuses " << node.statusList() << "\n"
      << node.process().log();
  auto zero_res = toMsg(maps().partial);
  zero_res.info.resolution = 0.0f;
  node.publishMap(zero_res);
  EXPECT_TRUE(node.waitFor(
      10.0, [&] { return node.sawJson([](const nlohmann::json& j) { return lastErrorHas(j, "resolution"); }); }))
      << "statuses " << node.statusList();
  ASSERT_TRUE(node.process().running()) << node.process().log();
  const std::string log = node.process().log();
  EXPECT_NE(log.find("map rejected: fromMessage(): map origin"), std::string::npos) << log;
  EXPECT_NE(log.find("map rejected: fromMessage(): resolution"), std::string::npos) << log;
  {
    std::lock_guard lock(node.mutex_);
    EXPECT_TRUE(node.goals_.empty()) << "a goal planned on a rejected map";
  }

  // A good map plans; a bad one after it is rejected and the node plans on on the good one.
  node.publishMap(toMsg(maps().partial));
  ASSERT_TRUE(node.waitFor(15.0, [&] { return !node.goals_.empty(); })) << node.process().log();
  node.publishMap(nan_origin);
  ASSERT_TRUE(node.waitFor(10.0, [&] {
    return node.process().log().find("map rejected", log.size()) != std::string::npos;
  })) << node.process().log();
  const auto cycles = node.lastStatus().value("cycles", 0);
  EXPECT_TRUE(node.waitFor(5.0, [&] {
    const auto& j = node.status_json_.back();
    return j.value("cycles", 0) >= cycles + 3 && j.value("state", "") == "exploring";
  })) << node.statusList();
  EXPECT_TRUE(node.process().running());
}

TEST(ExploreNode, ReportsARobotPoseLostFor10SecondsAndRecoversWhenTfIsBack) {
  // Its own robot frame, so that the static map -> base_link of the other cases does not answer.
  const std::string base = "tf_gap_base_link";
  std::atomic<bool> publish{true}, quit{false};
  std::thread tf_thread([&] {
    tf2_ros::TransformBroadcaster br;
    while (!quit) {
      if (publish) {
        geometry_msgs::TransformStamped t;
        t.header.stamp = ros::Time::now();
        t.header.frame_id = "map";
        t.child_frame_id = base;
        t.transform.translation.x = maps().start.x;
        t.transform.translation.y = maps().start.y;
        t.transform.rotation.w = 1.0;
        br.sendTransform(t);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  });
  struct Join {
    std::atomic<bool>& quit;
    std::thread& t;
    ~Join() {
      quit = true;
      t.join();
    }
  } join{quit, tf_thread};
  NodeUnderTest node("/tfgap", {"_robot_base_frame:=" + base});
  node.publishMap(toMsg(maps().partial));
  ASSERT_TRUE(node.waitFor(15.0, [&] { return !node.goals_.empty(); })) << "statuses " << node.statusList() << "\n"
                                                                        << node.process().log();

  publish = false;
  const auto gap_start = gvdtg_test::Clock::now();
  EXPECT_TRUE(node.waitFor(5.0, [&] {
    const auto& j = node.status_json_.back();
    return j.value("state", "") == "error" && lastErrorHas(j, "robot pose lost") && lastErrorHas(j, base);
  })) << node.statusList();
  // It stays so (and alive) for the whole 10 s, without planning.
  const auto cycles = node.lastStatus().value("cycles", 0);
  std::this_thread::sleep_for(std::chrono::duration<double>(10.0) - (gvdtg_test::Clock::now() - gap_start));
  ASSERT_TRUE(node.process().running()) << node.process().log();
  {
    const nlohmann::json j = node.lastStatus();
    EXPECT_EQ(j.value("state", ""), "error") << j.dump();
    EXPECT_EQ(j.value("cycles", 0), cycles) << "planned without a pose";
  }
  const std::string log = node.process().log();
  EXPECT_NE(log.find("ERROR"), std::string::npos) << log;
  EXPECT_NE(log.find("robot pose lost"), std::string::npos) << log;

  publish = true;
  EXPECT_TRUE(node.waitFor(10.0, [&] {
    const auto& j = node.status_json_.back();
    return j.value("state", "") == "exploring" && j.value("cycles", 0) > cycles + 2;
  })) << node.statusList();
  EXPECT_NE(node.process().log().find("robot pose back after"), std::string::npos) << node.process().log();
  EXPECT_TRUE(node.process().running());
}

// A move_base action server inside the test process: it takes goals and does what the test says.
class FakeMoveBase {
 public:
  explicit FakeMoveBase(const std::string& ns) : nh_(ns), server_(nh_, "move_base", false) {
    server_.registerGoalCallback([this] {
      const auto g = server_.acceptNewGoal();
      std::lock_guard lock(mutex_);
      if (g) goals_.push_back(g->target_pose);
      cv_.notify_all();
    });
    server_.registerPreemptCallback([this] {
      if (server_.isNewGoalAvailable()) return;  // replaced, not cancelled
      server_.setPreempted(move_base_msgs::MoveBaseResult(), "cancelled");
      std::lock_guard lock(mutex_);
      ++cancels_;
      cv_.notify_all();
    });
    server_.start();
  }
  bool waitFor(double timeout_s, const std::function<bool()>& pred) {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, std::chrono::duration<double>(timeout_s), pred);
  }
  /// Called without holding mutex_: the server's own lock is taken inside, and its callbacks take mutex_.
  void abort(const std::string& text) { server_.setAborted(move_base_msgs::MoveBaseResult(), text); }
  std::size_t goalCount() {
    std::lock_guard lock(mutex_);
    return goals_.size();
  }

  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<geometry_msgs::PoseStamped> goals_;
  std::size_t cancels_ = 0;

 private:
  ros::NodeHandle nh_;
  actionlib::SimpleActionServer<move_base_msgs::MoveBaseAction> server_;
};

bool hasFailure(const nlohmann::json& j, const std::string& text) {
  if (!j.contains("failed_goals")) return false;
  for (const auto& f : j["failed_goals"])
    if (f.value("reason", "").find(text) != std::string::npos) return true;
  return false;
}

TEST(ExploreNode, SpeaksTheMoveBaseActionBlacklistsAbortsAndSurvivesTheServerGoingAway) {
  auto server = std::make_unique<FakeMoveBase>("/act");
  NodeUnderTest node("/act", {"_goal_interface:=action"});
  node.publishMap(toMsg(maps().partial));
  ASSERT_TRUE(server->waitFor(15.0, [&] { return !server->goals_.empty(); }))
      << "no action goal; statuses " << node.statusList() << "\nnode log:\n"
      << node.process().log();
  geometry_msgs::PoseStamped first;
  {
    std::lock_guard lock(server->mutex_);
    first = server->goals_.front();
  }
  EXPECT_EQ(first.header.frame_id, "map");
  EXPECT_TRUE(goalAtFrontier(maps().partial, first.pose.position.x, first.pose.position.y, kFrontierTolM));

  // Goal-update policy: the map and the pose stand still, so ten more cycles at 5 Hz send nothing.
  const auto cycles0 = node.lastStatus().value("cycles", 0);
  ASSERT_TRUE(node.waitFor(
      10.0, [&] { return !node.status_json_.empty() && node.status_json_.back().value("cycles", 0) >= cycles0 + 10; }));
  EXPECT_EQ(server->goalCount(), 1u) << "the goal was re-sent although the plan did not change";
  {
    std::lock_guard lock(node.mutex_);
    EXPECT_TRUE(node.goals_.empty()) << "goals on move_base_simple/goal with the action interface";
  }

  // ABORTED: reported to the planner with move_base's text; gvdtg blacklists a target after its
  // second failure (viewpoint.max_failures), so two aborts later another target is sent.
  const std::string why = "goal lies in the inflation of the costmap (test)";
  server->abort(why);
  EXPECT_TRUE(node.waitFor(10.0, [&] {
    return node.sawJson([&](const nlohmann::json& j) {
      return j.value("goals_failed", 0) >= 1 && j.value("last_error", "").find(why) != std::string::npos &&
             hasFailure(j, why);
    });
  })) << node.statusList();
  ASSERT_TRUE(server->waitFor(10.0, [&] { return server->goals_.size() >= 2; })) << node.process().log();
  server->abort(why);
  ASSERT_TRUE(server->waitFor(10.0, [&] { return server->goals_.size() >= 3; })) << node.process().log();
  {
    std::lock_guard lock(server->mutex_);
    const auto& third = server->goals_[2].pose.position;
    EXPECT_GT(std::hypot(third.x - first.pose.position.x, third.y - first.pose.position.y), 0.25)
        << "the twice aborted goal was sent again";
  }
  EXPECT_TRUE(node.waitFor(5.0, [&] { return node.status_json_.back().value("blacklisted", 0) >= 1; }))
      << node.statusList();
  EXPECT_NE(node.process().log().find(why), std::string::npos) << "no log line with the abort text";

  // Pause through the service: the goal in force is cancelled; resume sends one again.
  std_srvs::SetBool pause;
  pause.request.data = false;
  ASSERT_TRUE(ros::service::waitForService("/act/gvdtg/set_running", ros::Duration(5.0)));
  ASSERT_TRUE(ros::service::call("/act/gvdtg/set_running", pause));
  EXPECT_TRUE(pause.response.success);
  EXPECT_NE(pause.response.message.find("cancelled"), std::string::npos) << pause.response.message;
  EXPECT_TRUE(server->waitFor(5.0, [&] { return server->cancels_ >= 1; })) << "pause did not cancel the goal";
  EXPECT_TRUE(node.waitFor(5.0, [&] { return node.status_json_.back().value("state", "") == "paused"; }));
  const std::size_t before_resume = server->goalCount();
  std_srvs::SetBool resume;
  resume.request.data = true;
  ASSERT_TRUE(ros::service::call("/act/gvdtg/set_running", resume));
  EXPECT_TRUE(resume.response.success);
  EXPECT_TRUE(server->waitFor(10.0, [&] { return server->goals_.size() > before_resume; })) << "no goal after resume";

  // The server goes away: a clear status and a log line, and the node keeps planning.
  server.reset();
  EXPECT_TRUE(node.waitFor(15.0, [&] {
    const auto& j = node.status_json_.back();
    return j.value("state", "") == "error" && j.value("detail", "").find("went away") != std::string::npos &&
           !j.value("action_server_connected", true);
  })) << node.statusList();
  const auto cycles1 = node.lastStatus().value("cycles", 0);
  EXPECT_TRUE(node.waitFor(5.0, [&] { return node.status_json_.back().value("cycles", 0) > cycles1 + 3; }))
      << "planning stopped without the server";
  EXPECT_TRUE(node.process().running());
  EXPECT_NE(node.process().log().find("went away"), std::string::npos) << node.process().log();
}

struct BadParam {
  std::string arg;
  std::string must_mention;
};

TEST(ExploreNode, BadParametersExitNonZeroNamingTheParameter) {
  const std::vector<BadParam> cases = {
      {"_planner_frequency:=-1.0", "planner_frequency"},
      {"_occupied_threshold:=150", "occupied_threshold"},
      {"_transform_tolerance:=not-a-number", "transform_tolerance"},
      {"_planner:=no-such-planner", "no-such-planner"},
      {"_goal_interface:=topic", "goal_interface"},
      {"_goal_update_distance:=-0.5", "goal_update_distance"},
      {"_max_turn_rate:=0", "max_turn_rate"},
      {"_costmap_inflation_radius:=-1.0", "costmap_inflation_radius"},
  };
  int k = 0;
  for (const auto& c : cases) {
    NodeUnderTest node("/param" + std::to_string(k++), {c.arg});
    const int code = node.process().waitExit(15.0);
    EXPECT_GT(code, 0) << c.arg << " -> exit " << code << "\n" << node.process().log();
    EXPECT_NE(code, -1) << c.arg << ": node still running";
    const std::string log = node.process().log();
    EXPECT_NE(log.find("ERROR"), std::string::npos) << log;
    EXPECT_NE(log.find(c.must_mention), std::string::npos) << c.arg << ":\n" << log;
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::unique_ptr<tf2_ros::StaticTransformBroadcaster> tf;
  return gvdtg_test::runWithRoscore(argc, argv, GVDTG_ROSCORE, kWatchdogSeconds, [&] {
    tf = std::make_unique<tf2_ros::StaticTransformBroadcaster>();
    geometry_msgs::TransformStamped t;
    t.header.stamp = ros::Time::now();
    t.header.frame_id = "map";
    t.child_frame_id = "base_link";
    t.transform.translation.x = maps().start.x;
    t.transform.translation.y = maps().start.y;
    t.transform.rotation.z = std::sin(maps().start.yaw / 2);
    t.transform.rotation.w = std::cos(maps().start.yaw / 2);
    tf->sendTransform(t);
  });
}
