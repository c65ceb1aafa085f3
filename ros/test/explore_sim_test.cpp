// SPDX-License-Identifier: BSD-3-Clause
// Closed-loop test: gvdtg_explore explores S1 through ROS topics only, against gvdtg_sim_node in
// lock-step (simulated clock, SLAM-like growing /map, move_base action server), on a real
// roscore on a free loopback port (harness in ros_harness.hpp: every process started is stopped
// on every path). One run is shared by the tests below; the CLI's run on the same map is the
// reference for its time.
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <std_msgs/String.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "gvdtg/io/map_io.hpp"
#include "ros_harness.hpp"

namespace {

using gvdtg_test::Process;
constexpr int kWatchdogSeconds = 400;      // the whole binary; ctest's TIMEOUT is larger
constexpr double kRunWallLimitS = 300.0;   // the closed-loop run; about 30 s on an idle machine
constexpr double kGoalUpdateDistM = 0.25;  // gvdtg_explore's default ~goal_update_distance
const std::string kMap = GVDTG_SOURCE_DIR "/maps/S1.yaml";

struct MapSize {
  double width_m = 0, height_m = 0;
};

/// What one closed-loop run left behind.
struct RunResult {
  std::optional<double> target_time_s;  // simulated time at which the coverage target was reached
  double target_coverage = 0.0;         // coverage then [%]
  double final_coverage = 0.0;          // at shutdown [%]
  std::vector<geometry_msgs::PoseStamped> action_goals;
  std::size_t simple_goals = 0;
  std::vector<MapSize> maps;
  nlohmann::json last_status = nlohmann::json::object();
  std::size_t bad_statuses = 0;  // messages on gvdtg/status that are not a JSON object
  std::string sim_log, explore_log;
};

/// Parses the number after `key` in the first line of `log` holding both `line_mark` and `key`.
std::optional<double> numberAfter(const std::string& log, const std::string& line_mark, const std::string& key) {
  const auto at = log.find(line_mark);
  if (at == std::string::npos) return std::nullopt;
  const auto line_start = log.rfind('\n', at);
  const auto k = log.find(key, line_start == std::string::npos ? 0 : line_start);
  if (k == std::string::npos) return std::nullopt;
  return std::atof(log.c_str() + k + key.size());
}

RunResult runClosedLoop() {
  RunResult run;
  std::mutex mutex;
  ros::NodeHandle nh;
  ros::Subscriber goal_sub = nh.subscribe<move_base_msgs::MoveBaseActionGoal>(
      "/move_base/goal", 100, [&](const move_base_msgs::MoveBaseActionGoalConstPtr& g) {
        std::lock_guard lock(mutex);
        run.action_goals.push_back(g->goal.target_pose);
      });
  ros::Subscriber simple_sub = nh.subscribe<geometry_msgs::PoseStamped>("/move_base_simple/goal", 10, [&](const auto&) {
    std::lock_guard lock(mutex);
    ++run.simple_goals;
  });
  ros::Subscriber map_sub = nh.subscribe<nav_msgs::OccupancyGrid>("/map", 10, [&](const auto& m) {
    std::lock_guard lock(mutex);
    run.maps.push_back({m->info.width * m->info.resolution, m->info.height * m->info.resolution});
  });
  ros::Subscriber status_sub = nh.subscribe<std_msgs::String>("/gvdtg/status", 50, [&](const auto& m) {
    const nlohmann::json j = nlohmann::json::parse(m->data, nullptr, false);
    std::lock_guard lock(mutex);
    if (j.is_object()) {
      run.last_status = j;
    } else {
      ++run.bad_statuses;
    }
  });

  // Both nodes with their defaults: the explore node plans at 1 Hz, the holds come every 1 s.
  Process sim({GVDTG_SIM_NODE, "__name:=sim", "_map:=" + kMap, "_lockstep:=true"}, "closed_loop_sim.log");
  Process explore({GVDTG_EXPLORE_NODE, "__name:=explore", "_goal_interface:=action"}, "closed_loop_explore.log");
  const auto end = gvdtg_test::Clock::now() + std::chrono::duration<double>(kRunWallLimitS);
  while (gvdtg_test::Clock::now() < end && sim.running() && explore.running()) {
    if (sim.log().find("(target ") != std::string::npos) break;
    {
      std::lock_guard lock(mutex);
      const std::string state = run.last_status.value("state", "");
      if (state == "done" || state == "stuck") break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the last status and goals come in
  explore.stop();
  sim.stop();  // its last line has the final coverage
  run.sim_log = sim.log();
  run.explore_log = explore.log();
  run.target_time_s = numberAfter(run.sim_log, "(target ", "at t=");
  run.target_coverage = numberAfter(run.sim_log, "(target ", "coverage ").value_or(0.0);
  run.final_coverage = numberAfter(run.sim_log, "stopped at", "coverage ").value_or(0.0);
  return run;
}

const RunResult& closedLoop() {
  static const RunResult run = runClosedLoop();
  return run;
}

/// The CLI's exploration time of the same map with the same defaults [simulated s].
std::optional<double> cliTime() {
  const std::string out = gvdtg_test::g_tmp_dir + "/cli";
  Process cli({GVDTG_CLI, "explore", "--map", kMap, "--out", out}, "cli.log");
  if (cli.waitExit(120.0) != 0) return std::nullopt;
  std::ifstream in(out + "/metrics.json");
  const nlohmann::json m = nlohmann::json::parse(in, nullptr, false);
  if (!m.is_object() || !m.value("success", false)) return std::nullopt;
  return m.value("exploration_time_s", 0.0);
}

std::string tail(const std::string& log, std::size_t n = 3000) {
  return log.size() > n ? log.substr(log.size() - n) : log;
}

TEST(ClosedLoop, S1ReachesTheCoverageTargetThroughTheActionInterfaceWithin1_2TimesTheCliTime) {
  const RunResult& r = closedLoop();
  ASSERT_TRUE(r.target_time_s.has_value())
      << "coverage target not reached; final coverage " << r.final_coverage << " %\nsim log:\n"
      << tail(r.sim_log) << "\nexplore log:\n"
      << tail(r.explore_log);
  EXPECT_GE(r.target_coverage, 95.0);
  const std::optional<double> cli = cliTime();
  ASSERT_TRUE(cli.has_value()) << "the CLI run failed";
  std::printf("closed loop: coverage %.1f %% at t=%.1f s; CLI: %.1f s\n", r.target_coverage, *r.target_time_s, *cli);
  EXPECT_LE(*r.target_time_s, 1.2 * *cli);
  // Goals went through the action (gvdtg usually moves on to the next target before a goal is
  // reached, so results are not required).
  EXPECT_FALSE(r.action_goals.empty());
  EXPECT_EQ(r.simple_goals, 0u) << "goals on move_base_simple/goal with ~goal_interface action";
  EXPECT_EQ(r.bad_statuses, 0u);
  EXPECT_TRUE(r.last_status.value("action_server_connected", false)) << r.last_status.dump();
  // Most of S1's 347 m^2 of free space is in the explore node's map.
  EXPECT_GT(r.last_status.value("explored_area_m2", 0.0), 0.75 * 347.43) << r.last_status.dump();
}

TEST(ClosedLoop, GoalsAreNeverInAWall) {
  const RunResult& r = closedLoop();
  const gvdtg::OccupancyGrid truth = gvdtg::io::loadMap(kMap).grid;
  ASSERT_FALSE(r.action_goals.empty());
  for (const auto& g : r.action_goals) {
    EXPECT_EQ(g.header.frame_id, "map");
    const gvdtg::CellIndex c = truth.worldToCell({g.pose.position.x, g.pose.position.y});
    EXPECT_TRUE(truth.inBounds(c.x, c.y) && truth.isFree(c.x, c.y))
        << "goal (" << g.pose.position.x << ", " << g.pose.position.y << ") is not in a free cell of the ground truth";
  }
}

TEST(ClosedLoop, AGoalIsReplacedOnlyWhenItMovesBeyondTheUpdateDistanceOrFinished) {
  const RunResult& r = closedLoop();
  const std::size_t cycles = r.last_status.value("cycles", 0u);
  const std::size_t finished = r.last_status.value("goals_succeeded", 0u) + r.last_status.value("goals_failed", 0u);
  // A goal within the update distance of the one before is sent only after that one ended.
  std::size_t close_repeats = 0;
  for (std::size_t i = 1; i < r.action_goals.size(); ++i) {
    const auto& a = r.action_goals[i - 1].pose.position;
    const auto& b = r.action_goals[i].pose.position;
    if (std::hypot(a.x - b.x, a.y - b.y) <= kGoalUpdateDistM) ++close_repeats;
  }
  std::printf("closed loop: %zu goals in %zu planning cycles, %zu finished, %zu close repeats\n", r.action_goals.size(),
              cycles, finished, close_repeats);
  EXPECT_LE(close_repeats, finished);
  EXPECT_LT(r.action_goals.size(), cycles) << "a goal every cycle";
  EXPECT_EQ(r.last_status.value("goals_sent", 0u), r.action_goals.size());
}

TEST(GrowingMap, ThePlannerIsReanchoredAndNeverRecreated) {
  const RunResult& r = closedLoop();
  ASSERT_GE(r.maps.size(), 2u);
  // The sim's map starts around the first scan (about 11 m square on S1's 20 m) and grows.
  std::printf("growing map: first %.1f x %.1f m, last %.1f x %.1f m; %d re-anchors, %d planner creations\n",
              r.maps.front().width_m, r.maps.front().height_m, r.maps.back().width_m, r.maps.back().height_m,
              r.last_status.value("reanchors", 0), r.last_status.value("planner_creations", 0));
  EXPECT_LT(r.maps.front().width_m * r.maps.front().height_m, 0.5 * 20.0 * 20.0);
  EXPECT_GT(r.maps.back().width_m * r.maps.back().height_m, 20.0 * 20.0);
  EXPECT_GE(r.last_status.value("reanchors", 0), 3) << r.last_status.dump();
  EXPECT_EQ(r.last_status.value("planner_creations", 0), 1) << r.last_status.dump();
  EXPECT_EQ(r.last_status.value("planner_resets", 0), 0) << r.last_status.dump();
}

}  // namespace

int main(int argc, char** argv) {
  return gvdtg_test::runWithRoscore(argc, argv, GVDTG_ROSCORE, kWatchdogSeconds, [] {
    ros::param::set("/use_sim_time", true);  // for the nodes; this process keeps the wall clock
  });
}
