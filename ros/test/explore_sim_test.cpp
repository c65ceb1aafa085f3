// SPDX-License-Identifier: BSD-3-Clause
// Closed-loop tests: gvdtg_explore explores S1 and a real bundled map (aws_small_warehouse) through
// ROS topics only, against gvdtg_sim_node in lock-step (simulated clock, SLAM-like growing /map,
// move_base action server), on a real roscore on a free loopback port (harness in
// ros_harness.hpp: every process started is stopped on every path). Each run is shared by the
// tests that read it; the CLI's runs on the same map are the reference for time and goals. Both
// maps are run with lidar seeds 1-3, for a time check on the median against the CLI's median over
// seeds 1-10. Another run moves a block of the
// mapped houseexpo_0a1b29 by 0.2 m mid-run, as a SLAM loop closure does.
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <std_msgs/String.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "gvdtg/io/map_io.hpp"
#include "ros_harness.hpp"

namespace {

using gvdtg_test::Process;
constexpr int kWatchdogSeconds = 600;      // the whole binary; ctest's TIMEOUT is larger
constexpr double kRunWallLimitS = 240.0;   // one closed-loop run; S1 takes about 30 s on an idle machine
constexpr double kGoalUpdateDistM = 0.25;  // gvdtg_explore's default ~goal_update_distance
const std::string kMap = GVDTG_SOURCE_DIR "/maps/S1.yaml";
// A small real map (14.25 m x 21.25 m, racks and aisles): a whole run in lock-step is a few tens
// of seconds.
const std::string kRealMap = GVDTG_SOURCE_DIR "/maps/aws_small_warehouse.yaml";
// The smallest real map (11.85 m x 11.35 m, seven rooms and doorways), for the map correction.
const std::string kHouseMap = GVDTG_SOURCE_DIR "/maps/houseexpo_0a1b29.yaml";

struct MapSize {
  double width_m = 0, height_m = 0;
};

/// The goal of one planning cycle: the end of the path planned at simulated time t.
struct CycleGoal {
  double t = 0.0;
  double x = 0.0, y = 0.0;
};

/// What one closed-loop run left behind.
struct RunResult {
  std::optional<double> target_time_s;  // simulated time at which the coverage target was reached
  double target_coverage = 0.0;         // coverage then [%]
  double final_coverage = 0.0;          // at shutdown [%]
  std::vector<geometry_msgs::PoseStamped> action_goals;
  std::vector<int> goal_cell_in_map;  // per action goal: its cell in the last full /map (-1, 0, 100; -2 outside)
  std::size_t simple_goals = 0;
  std::vector<MapSize> maps;
  std::vector<CycleGoal> cycle_goals;
  nlohmann::json last_status = nlohmann::json::object();
  std::size_t bad_statuses = 0;  // messages on gvdtg/status that are not a JSON object
  std::string sim_log, explore_log;
  bool explore_alive = false, sim_alive = false;  // both still running when the run ended
  double wall_s = 0.0;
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

/// Simulated time of a stamp of gvdtg_sim_node, whose clock starts at 1 s.
double simTime(const ros::Time& stamp) {
  return stamp.toSec() - 1.0;
}

/// One closed-loop run with the sim node's lidar noise seed `seed`; the sim node is named
/// `sim_<name>`, so that private parameters a run sets (`sim_params`, set on the master before the
/// node starts) belong to that run only.
RunResult runClosedLoop(const std::string& map, const std::string& name, int seed = 1,
                        const std::vector<std::pair<std::string, std::vector<double>>>& sim_params = {}) {
  RunResult run;
  std::mutex mutex;
  ros::NodeHandle nh;
  nav_msgs::OccupancyGridConstPtr last_map;
  ros::Subscriber goal_sub = nh.subscribe<move_base_msgs::MoveBaseActionGoal>(
      "/move_base/goal", 100, [&](const move_base_msgs::MoveBaseActionGoalConstPtr& g) {
        std::lock_guard lock(mutex);
        run.action_goals.push_back(g->goal.target_pose);
        // What the explore node's map said there, to tell a planner's mistake from a wrong map.
        int value = -2;
        if (last_map) {
          const auto& info = last_map->info;
          const auto& p = g->goal.target_pose.pose.position;
          const long cx = std::lround(std::floor((p.x - info.origin.position.x) / info.resolution));
          const long cy = std::lround(std::floor((p.y - info.origin.position.y) / info.resolution));
          if (cx >= 0 && cy >= 0 && cx < static_cast<long>(info.width) && cy < static_cast<long>(info.height))
            value = last_map->data[static_cast<std::size_t>(cy) * info.width + static_cast<std::size_t>(cx)];
        }
        run.goal_cell_in_map.push_back(value);
      });
  ros::Subscriber simple_sub = nh.subscribe<geometry_msgs::PoseStamped>("/move_base_simple/goal", 10, [&](const auto&) {
    std::lock_guard lock(mutex);
    ++run.simple_goals;
  });
  ros::Subscriber map_sub = nh.subscribe<nav_msgs::OccupancyGrid>("/map", 10, [&](const auto& m) {
    std::lock_guard lock(mutex);
    run.maps.push_back({m->info.width * m->info.resolution, m->info.height * m->info.resolution});
    last_map = m;
  });
  ros::Subscriber path_sub = nh.subscribe<nav_msgs::Path>("/gvdtg/path", 50, [&](const nav_msgs::PathConstPtr& p) {
    if (p->poses.empty()) return;
    std::lock_guard lock(mutex);
    run.cycle_goals.push_back(
        {simTime(p->header.stamp), p->poses.back().pose.position.x, p->poses.back().pose.position.y});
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
  // Lists cannot be given as _name:= arguments (roscpp reads those as scalars).
  for (const auto& [key, value] : sim_params) {
    const std::string full = "/sim_" + name + "/" + key;
    if (value.size() == 1) {
      ros::param::set(full, value[0]);
    } else {
      ros::param::set(full, value);
    }
  }
  Process sim(
      {GVDTG_SIM_NODE, "__name:=sim_" + name, "_map:=" + map, "_lockstep:=true", "_seed:=" + std::to_string(seed)},
      name + "_sim.log");
  Process explore({GVDTG_EXPLORE_NODE, "__name:=explore", "_goal_interface:=action"}, name + "_explore.log");
  const auto start = gvdtg_test::Clock::now();
  const auto end = start + std::chrono::duration<double>(kRunWallLimitS);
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
  run.wall_s = std::chrono::duration<double>(gvdtg_test::Clock::now() - start).count();
  run.explore_alive = explore.running();
  run.sim_alive = sim.running();
  explore.stop();
  sim.stop();  // its last line has the final coverage
  run.sim_log = sim.log();
  run.explore_log = explore.log();
  run.target_time_s = numberAfter(run.sim_log, "(target ", "at t=");
  run.target_coverage = numberAfter(run.sim_log, "(target ", "coverage ").value_or(0.0);
  run.final_coverage = numberAfter(run.sim_log, "stopped at", "coverage ").value_or(0.0);
  return run;
}

// Exploration times are chaotic: a few centimetres of difference early on (another noise draw, a
// goal sent a cycle later) lead to another order of rooms, and the CLI's own S1 times over seeds
// 1-40 range from 227 s to 423 s. Lock-step runs with one seed repeat one another exactly, so
// repeating a seed samples nothing; the time check compares the median of the closed loop over
// seeds 1-3 with the CLI's over seeds 1-10. A CLI run takes seconds, a closed-loop run half a
// minute; with three seeds the CLI's median alone moved by a third (aws_small_warehouse: 193,
// 227 and 297 s for seeds 1-3; 287 s over seeds 1-10).
constexpr std::size_t kTimedRuns = 3;
constexpr std::size_t kCliRuns = 10;
// The bound on closed-loop median / CLI median. The CLI's own slowest of ten seeds is 1.22 x its
// median on aws_small_warehouse (1.38 x when the simulator plans its own paths, as the closed
// loop's move_base does), so a bound near 1.2 checks chaos, not the ROS side; 1.5 still fails a
// loop that loses a third of its time to the interfaces. Measured: S1 308 s against 312 s (0.99),
// aws_small_warehouse 340 s against 287 s (1.19; over seeds 1-5 373 s, 1.30).
constexpr double kTimeBound = 1.5;

/// Run `i` (0 first, lidar seed i + 1) of `map`, made when first asked for and shared by the
/// tests that read it.
const RunResult& run(const std::string& map, const std::string& name, std::size_t i) {
  static std::map<std::string, RunResult> runs;
  const std::string key = i == 0 ? name : name + "_" + std::to_string(i + 1);
  auto it = runs.find(key);
  if (it == runs.end()) it = runs.emplace(key, runClosedLoop(map, key, static_cast<int>(i) + 1)).first;
  return it->second;
}

const RunResult& closedLoop() {
  return run(kMap, "s1", 0);
}

// A loop closure mid-run: at t=70 s (the robot is in the corridor north of the rooms, CLI run) the
// start room and the rooms east and south of it, all mapped by then, move 0.2 m east: their walls
// land in free space and a 0.2 m strip west of them becomes unknown again.
const std::vector<std::pair<std::string, std::vector<double>>> kCorrection = {
    {"correction_time", {70.0}}, {"correction_block", {4.6, -0.3, 11.7, 5.0}}, {"correction_offset", {0.2, 0.0}}};

const RunResult& correctionRun() {
  static const RunResult run = runClosedLoop(kHouseMap, "correction", 1, kCorrection);
  return run;
}

/// The CLI's run of a map with the same defaults: its exploration time and every cycle's goal.
struct CliRun {
  double time_s = 0.0;  // simulated
  std::vector<CycleGoal> cycle_goals;
};

/// The CLI's run of `map` with seed `seed`, every other setting its default.
std::optional<CliRun> runCli(const std::string& map, const std::string& name, int seed) {
  const std::string out = gvdtg_test::g_tmp_dir + "/cli_" + name;
  Process cli({GVDTG_CLI, "explore", "--map", map, "--seed", std::to_string(seed), "--out", out, "--replay"},
              "cli_" + name + ".log");
  if (cli.waitExit(120.0) != 0) return std::nullopt;
  std::ifstream in(out + "/metrics.json");
  const nlohmann::json m = nlohmann::json::parse(in, nullptr, false);
  if (!m.is_object() || !m.value("success", false)) return std::nullopt;
  CliRun r;
  r.time_s = m.value("exploration_time_s", 0.0);
  std::ifstream replay(out + "/replay.jsonl");
  for (std::string line; std::getline(replay, line);) {
    const nlohmann::json c = nlohmann::json::parse(line, nullptr, false);
    if (!c.is_object() || c.value("type", "") != "cycle" || !c.contains("goal")) continue;
    r.cycle_goals.push_back({c.value("t", 0.0), c["goal"][0].get<double>(), c["goal"][1].get<double>()});
  }
  return r;
}

const std::optional<CliRun>& cliRun(const std::string& map, int seed = 1) {
  static std::map<std::pair<std::string, int>, std::optional<CliRun>> runs;
  const auto key = std::make_pair(map, seed);
  auto it = runs.find(key);
  if (it == runs.end()) it = runs.emplace(key, runCli(map, std::to_string(runs.size()), seed)).first;
  return it->second;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// The median of the CLI's times on `map` over seeds 1..kCliRuns; nullopt if one failed.
std::optional<double> cliMedianTime(const std::string& map) {
  std::vector<double> times;
  for (std::size_t i = 0; i < kCliRuns; ++i) {
    const auto& r = cliRun(map, static_cast<int>(i) + 1);
    if (!r) return std::nullopt;
    std::printf("CLI %s seed %zu: %.1f s\n", map.substr(map.rfind('/') + 1).c_str(), i + 1, r->time_s);
    times.push_back(r->time_s);
  }
  return median(times);
}

std::string tail(const std::string& log, std::size_t n = 3000) {
  return log.size() > n ? log.substr(log.size() - n) : log;
}

/// The times at which each of the kTimedRuns runs of `map` reached the coverage target (each must
/// reach it, at >= 95 %), printed with `cli_s`, the CLI's median over seeds 1..kCliRuns; their median
/// is within kTimeBound x `cli_s`. `check`
/// runs on every run.
void expectMedianTimeWithin1_2TimesTheCli(const std::string& map, const std::string& name, double cli_s,
                                          const std::function<void(const RunResult&)>& check) {
  std::vector<double> times;
  for (std::size_t i = 0; i < kTimedRuns; ++i) {
    SCOPED_TRACE(name + " run " + std::to_string(i + 1));
    const RunResult& r = run(map, name, i);
    check(r);
    ASSERT_TRUE(r.target_time_s.has_value())
        << "coverage target not reached; final coverage " << r.final_coverage << " %\nsim log:\n"
        << tail(r.sim_log) << "\nexplore log:\n"
        << tail(r.explore_log);
    EXPECT_GE(r.target_coverage, 95.0);
    std::printf("%s run %zu: coverage %.1f %% at t=%.1f s (%.0f s wall)\n", name.c_str(), i + 1, r.target_coverage,
                *r.target_time_s, r.wall_s);
    times.push_back(*r.target_time_s);
  }
  const double ros_median = median(times);
  std::printf("%s: median %.1f s over seeds 1-%zu; CLI median %.1f s\n", name.c_str(), ros_median, times.size(), cli_s);
  EXPECT_LE(ros_median, kTimeBound * cli_s);
}

TEST(ClosedLoop, S1ReachesTheCoverageTargetThroughTheActionInterfaceWithin1_5TimesTheCliTime) {
  const std::optional<double> cli = cliMedianTime(kMap);
  ASSERT_TRUE(cli.has_value()) << "the CLI run failed";
  expectMedianTimeWithin1_2TimesTheCli(kMap, "s1", *cli, [](const RunResult& r) {
    // Goals went through the action (gvdtg usually moves on to the next target before a goal is
    // reached, so results are not required).
    EXPECT_FALSE(r.action_goals.empty());
    EXPECT_EQ(r.simple_goals, 0u) << "goals on move_base_simple/goal with ~goal_interface action";
    EXPECT_EQ(r.bad_statuses, 0u);
    EXPECT_TRUE(r.last_status.value("action_server_connected", false)) << r.last_status.dump();
    // Most of S1's 347 m^2 of free space is in the explore node's map.
    EXPECT_GT(r.last_status.value("explored_area_m2", 0.0), 0.75 * 347.43) << r.last_status.dump();
  });
}

/// Every action goal is in a free cell of the ground truth.
void expectGoalsInFreeCells(const RunResult& r, const std::string& map) {
  const gvdtg::OccupancyGrid truth = gvdtg::io::loadMap(map).grid;
  ASSERT_FALSE(r.action_goals.empty());
  for (std::size_t i = 0; i < r.action_goals.size(); ++i) {
    const auto& g = r.action_goals[i];
    EXPECT_EQ(g.header.frame_id, "map");
    const gvdtg::CellIndex c = truth.worldToCell({g.pose.position.x, g.pose.position.y});
    if (truth.inBounds(c.x, c.y) && truth.isFree(c.x, c.y)) continue;
    const int in_map = i < r.goal_cell_in_map.size() ? r.goal_cell_in_map[i] : -3;
    ADD_FAILURE() << "goal (" << g.pose.position.x << ", " << g.pose.position.y << ") at t=" << simTime(g.header.stamp)
                  << " is not in a free cell of the ground truth; the last /map before it had " << in_map << " there";
  }
}

TEST(ClosedLoop, GoalsAreNeverInAWall) {
  for (std::size_t i = 0; i < kTimedRuns; ++i) {
    SCOPED_TRACE("s1 run " + std::to_string(i + 1));
    expectGoalsInFreeCells(run(kMap, "s1", i), kMap);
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

constexpr double kSameGoalM = 0.1;          // two goals this close are the same (two cells)
constexpr std::size_t kSameFirstGoals = 6;  // 10 or 11 were the same in the runs measured

/// The goal of the cycle at time t of `goals` (sorted by t), if one was planned within 0.05 s of t.
std::optional<CycleGoal> goalAt(const std::vector<CycleGoal>& goals, double t) {
  for (const CycleGoal& g : goals)
    if (std::abs(g.t - t) < 0.05) return g;
  return std::nullopt;
}

TEST(GrowingMap, TheGoalSequenceFollowsTheCliRun) {
  const RunResult& r = closedLoop();
  const auto& cli = cliRun(kMap);
  ASSERT_TRUE(cli.has_value()) << "the CLI run failed";
  ASSERT_FALSE(r.cycle_goals.empty());
  // Both plan in the world frame of the ground truth (the sim's map -> odom is the identity), so
  // the re-anchor offset is zero in metres; only cell indices differ.
  const double offset = r.cycle_goals.front().t - cli->cycle_goals.front().t;
  std::printf("growing map: first goal at t=%.1f in ROS, t=%.1f in the CLI\n", r.cycle_goals.front().t,
              cli->cycle_goals.front().t);
  std::size_t compared = 0, same = 0, first_diff = r.cycle_goals.size();
  for (std::size_t i = 0; i < r.cycle_goals.size(); ++i) {
    const CycleGoal& g = r.cycle_goals[i];
    const std::optional<CycleGoal> c = goalAt(cli->cycle_goals, g.t - offset);
    if (!c) continue;
    ++compared;
    const double d = std::hypot(g.x - c->x, g.y - c->y);
    if (d <= kSameGoalM) {
      ++same;
    } else if (first_diff == r.cycle_goals.size()) {
      first_diff = i;
      std::printf("growing map: first differing goal at t=%.1f: ROS (%.3f, %.3f), CLI (%.3f, %.3f)\n", g.t, g.x, g.y,
                  c->x, c->y);
    }
  }
  std::printf("growing map: %zu ROS cycles, %zu at a CLI cycle time, %zu with the same goal (0.1 m), first %zu same\n",
              r.cycle_goals.size(), compared, same, first_diff);
  // The strongest property that holds (docs/ros.md, "Goal sequence against the CLI"): the first
  // cycles plan the same goals as the CLI to a cell or two, on a map that grew and was
  // re-anchored meanwhile; later the runs drift apart (other lidar noise draws, the goal-update
  // policy), so the whole sequence is not required to match.
  EXPECT_GE(first_diff, kSameFirstGoals) << "the first goals differ from the CLI's";
  EXPECT_LE(r.cycle_goals.front().t, 3.0) << "the first goal came late";
}

TEST(RealMap, AwsSmallWarehouseReachesTheCoverageTargetWithin1_5TimesTheCliTime) {
  const std::optional<double> cli = cliMedianTime(kRealMap);
  ASSERT_TRUE(cli.has_value()) << "a CLI run failed";
  expectMedianTimeWithin1_2TimesTheCli(kRealMap, "warehouse", *cli, [](const RunResult& r) {
    EXPECT_EQ(r.simple_goals, 0u);
    EXPECT_EQ(r.bad_statuses, 0u);
    EXPECT_EQ(r.last_status.value("planner_creations", 0), 1) << r.last_status.dump();
    EXPECT_EQ(r.last_status.value("planner_resets", 0), 0) << r.last_status.dump();
  });
}

TEST(RealMap, GoalsAreNeverInAWall) {
  for (std::size_t i = 0; i < kTimedRuns; ++i) {
    SCOPED_TRACE("warehouse run " + std::to_string(i + 1));
    expectGoalsInFreeCells(run(kRealMap, "warehouse", i), kRealMap);
  }
}

// Lock-step makes a run a function of its seed: a second run of the warehouse with seed 1 (the
// other runs of this binary load the machine in between) plans the same goals at the same times
// and reaches the target at the same time.
TEST(LockStep, ASecondRunWithTheSameSeedRepeatsTheFirstExactly) {
  const RunResult& first = run(kRealMap, "warehouse", 0);
  const RunResult again = runClosedLoop(kRealMap, "warehouse_again", 1);
  ASSERT_TRUE(first.target_time_s.has_value());
  ASSERT_TRUE(again.target_time_s.has_value()) << tail(again.sim_log);
  EXPECT_EQ(*again.target_time_s, *first.target_time_s);
  const std::size_t n = std::min(first.cycle_goals.size(), again.cycle_goals.size());
  ASSERT_GT(n, 20u);
  std::size_t same = 0;
  while (same < n && first.cycle_goals[same].t == again.cycle_goals[same].t &&
         first.cycle_goals[same].x == again.cycle_goals[same].x &&
         first.cycle_goals[same].y == again.cycle_goals[same].y)
    ++same;
  std::printf("lock-step repeat: %zu of %zu / %zu cycle goals the same; target at %.1f s and %.1f s\n", same,
              first.cycle_goals.size(), again.cycle_goals.size(), *first.target_time_s, *again.target_time_s);
  // The runs end a few cycles apart in wall time, after the target: compare up to the shorter one.
  EXPECT_EQ(same, n);
}

TEST(MapCorrection, ABlockShiftedBy0_2MMidRunIsSurvivedAndTheExplorationCompletes) {
  const RunResult& r = correctionRun();
  const auto corrected = r.sim_log.find("map correction at t=");
  ASSERT_NE(corrected, std::string::npos) << tail(r.sim_log);
  const std::optional<double> changed = numberAfter(r.sim_log, "map correction at t=", "m, ");
  std::printf("map correction: %s\n", r.sim_log.substr(corrected, r.sim_log.find('\n', corrected) - corrected).c_str());
  EXPECT_GT(changed.value_or(0.0), 100.0) << "the shift changed (almost) nothing";
  ASSERT_TRUE(r.target_time_s.has_value())
      << "coverage target not reached after the correction; final coverage " << r.final_coverage << " %\nsim log:\n"
      << tail(r.sim_log) << "\nexplore log:\n"
      << tail(r.explore_log);
  EXPECT_GT(r.sim_log.find("(target "), corrected) << "the target was reached before the correction";
  EXPECT_GE(r.target_coverage, 95.0);
  EXPECT_TRUE(r.explore_alive) << tail(r.explore_log);
  EXPECT_TRUE(r.sim_alive) << tail(r.sim_log);
  // The cells that changed are ordinary deltas: the same planner, no reset.
  EXPECT_EQ(r.last_status.value("planner_creations", 0), 1) << r.last_status.dump();
  EXPECT_EQ(r.last_status.value("planner_resets", 0), 0) << r.last_status.dump();
  EXPECT_EQ(r.explore_log.find("planning failed"), std::string::npos) << tail(r.explore_log);
  std::printf("map correction: coverage %.1f %% at t=%.1f s (%.0f s wall)\n", r.target_coverage, *r.target_time_s,
              r.wall_s);
}

#if defined(GVDTG_ROSLAUNCH) && defined(GVDTG_ROSBAG)
/// Message counts per topic of `rosbag info --yaml` output.
std::map<std::string, long> bagTopics(const std::string& info) {
  std::map<std::string, long> counts;
  std::istringstream in(info);
  std::string topic;
  for (std::string line; std::getline(in, line);) {
    if (const auto t = line.find("- topic: "); t != std::string::npos) {
      topic = line.substr(t + 9);
    } else if (const auto m = line.find("messages: "); m != std::string::npos && !topic.empty()) {
      counts[topic] = std::atol(line.c_str() + m + 10);
      topic.clear();
    }
  }
  return counts;
}
#endif

// sim.launch with record:=true (docs/ros.md): roslaunch starts both nodes and rosbag record, the
// run ends, and the closed bag holds what a replay into gvdtg_explore needs (map, patches, TF,
// clock) and the run's goals and status.
TEST(SimLaunch, RecordWritesABagWithWhatAReplayNeeds) {
#if !defined(GVDTG_ROSLAUNCH) || !defined(GVDTG_ROSBAG)
  GTEST_SKIP() << "roslaunch or rosbag was not found when configuring (scripts/install-deps.sh --ros installs both)";
#else
  ros::NodeHandle nh;
  std::mutex mutex;
  std::string state;
  ros::Subscriber status_sub = nh.subscribe<std_msgs::String>("/gvdtg/status", 10, [&](const auto& m) {
    const nlohmann::json j = nlohmann::json::parse(m->data, nullptr, false);
    std::lock_guard lock(mutex);
    if (j.is_object()) state = j.value("state", "");
  });
  // The staged package, and Debian's rosbag package.xml for the record node.
  setenv("ROS_PACKAGE_PATH", GVDTG_ROS_PACKAGE_PATH, 1);
  const std::string bag = gvdtg_test::g_tmp_dir + "/launch_run";
  Process launch(
      {GVDTG_ROSLAUNCH, "gvdtg", "sim.launch", "map:=" + kHouseMap, "lockstep:=true", "record:=true", "bag:=" + bag},
      "launch.log");
  const auto end = gvdtg_test::Clock::now() + std::chrono::duration<double>(kRunWallLimitS);
  bool finished = false;
  while (!finished && gvdtg_test::Clock::now() < end && launch.running()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    std::lock_guard lock(mutex);
    finished = state == "done" || state == "stuck";
  }
  EXPECT_TRUE(finished) << "the launched run did not end; state '" << state << "'\n" << tail(launch.log());
  // roslaunch stops its nodes on SIGINT; rosbag needs a moment to close the bag.
  kill(launch.pid(), SIGINT);
  EXPECT_EQ(launch.waitExit(30.0), 0) << tail(launch.log());
  Process info({GVDTG_ROSBAG, "info", "--yaml", bag + ".bag"}, "bag_info.log");
  ASSERT_EQ(info.waitExit(60.0), 0) << info.log();
  const std::map<std::string, long> topics = bagTopics(info.log());
  for (const char* t : {"/clock", "/tf", "/map", "/map_updates", "/scan", "/odom", "/gvdtg/status", "/gvdtg/path",
                        "/move_base/goal", "/move_base/result", "/sim/path"}) {
    const auto it = topics.find(t);
    EXPECT_TRUE(it != topics.end() && it->second > 0) << t << " is not in the bag:\n" << info.log();
  }
  std::printf("sim.launch record: %zu topics, /scan %ld, /map %ld, /move_base/goal %ld messages\n", topics.size(),
              topics.count("/scan") ? topics.at("/scan") : 0L, topics.count("/map") ? topics.at("/map") : 0L,
              topics.count("/move_base/goal") ? topics.at("/move_base/goal") : 0L);
#endif
}

}  // namespace

int main(int argc, char** argv) {
  return gvdtg_test::runWithRoscore(argc, argv, GVDTG_ROSCORE, kWatchdogSeconds, [] {
    ros::param::set("/use_sim_time", true);  // for the nodes; this process keeps the wall clock
  });
}
