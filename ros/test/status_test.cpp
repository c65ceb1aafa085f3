// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg_ros/status.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace gvdtg::ros1 {
namespace {

TEST(ExploreStatus, TextIsTheStateAndTheDetail) {
  ExploreStatus s;
  s.state = "paused";
  EXPECT_EQ(s.text(), "paused");
  s.state = "done";
  s.detail = "no frontier left";
  EXPECT_EQ(s.text(), "done: no frontier left");
}

TEST(ExploreStatus, JsonHasEveryDocumentedFieldAndANullGoalWhenNoneIsInForce) {
  ExploreStatus s;
  s.state = "stuck";
  s.detail = "2 frontier(s), none reachable";
  s.end_reason = s.detail;
  s.frontiers = 2;
  s.planner_creations = 1;
  s.failed_goals.push_back({{1.5, -2.0}, "move_base aborted the goal: no path"});
  s.blacklist.push_back({{2.0, 1.0}, "blacklisted at 310 s: no progress (2 failures), retried 1x"});
  s.frontiers_left.push_back(
      {{4.0, 0.5}, 0.85, "unreachable: the robot reaches no nearer than (3.1, 0.5), 0.9 m away"});
  const nlohmann::json j = nlohmann::json::parse(toJson(s));
  for (const char* key : {"state",
                          "detail",
                          "text",
                          "end_reason",
                          "last_error",
                          "time",
                          "explored_area_m2",
                          "known_area_m2",
                          "frontiers",
                          "blacklisted",
                          "goal_interface",
                          "action_server_connected",
                          "goal",
                          "cycles",
                          "goals_sent",
                          "goals_succeeded",
                          "goals_failed",
                          "planner_creations",
                          "reanchors",
                          "planner_resets",
                          "stale_map_updates",
                          "boundary_vertices",
                          "failed_goals",
                          "blacklist",
                          "frontiers_left"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j.size(), 25u) << "a field was added: document it in docs/ros.md and list it here";
  EXPECT_EQ(j["state"], "stuck");
  EXPECT_EQ(j["end_reason"], "2 frontier(s), none reachable");
  EXPECT_EQ(j["frontiers"], 2);
  EXPECT_TRUE(j["goal"].is_null());
  ASSERT_EQ(j["failed_goals"].size(), 1u);
  EXPECT_EQ(j["failed_goals"][0]["x"], 1.5);
  EXPECT_EQ(j["failed_goals"][0]["reason"], "move_base aborted the goal: no path");
  ASSERT_EQ(j["blacklist"].size(), 1u);
  EXPECT_EQ(j["blacklist"][0]["x"], 2.0);
  EXPECT_EQ(j["blacklist"][0]["why"], "blacklisted at 310 s: no progress (2 failures), retried 1x");
  ASSERT_EQ(j["frontiers_left"].size(), 1u);
  EXPECT_EQ(j["frontiers_left"][0]["x"], 4.0);
  EXPECT_EQ(j["frontiers_left"][0]["size_m"], 0.85);
  EXPECT_EQ(j["frontiers_left"][0]["why"], "unreachable: the robot reaches no nearer than (3.1, 0.5), 0.9 m away");

  s.goal = Point2{3.0, 4.0};
  const nlohmann::json g = nlohmann::json::parse(toJson(s));
  EXPECT_EQ(g["goal"]["x"], 3.0);
  EXPECT_EQ(g["goal"]["y"], 4.0);
}

TEST(ExploreStatus, InvalidUtf8InATextFromAnotherNodeStillGivesValidJson) {
  ExploreStatus s;
  s.last_error = std::string("move_base aborted the goal: \xff\xfe bytes");
  const nlohmann::json j = nlohmann::json::parse(toJson(s), nullptr, false);
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["last_error"].get<std::string>().rfind("move_base aborted the goal: ", 0), 0u);
}

}  // namespace
}  // namespace gvdtg::ros1
