// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg_ros/status.hpp"

#include <nlohmann/json.hpp>

namespace gvdtg::ros1 {

std::string ExploreStatus::text() const {
  return detail.empty() ? state : state + ": " + detail;
}

std::string toJson(const ExploreStatus& s) {
  nlohmann::json j;
  j["state"] = s.state;
  j["detail"] = s.detail;
  j["text"] = s.text();
  j["end_reason"] = s.end_reason;
  j["last_error"] = s.last_error;
  j["time"] = s.time_s;
  j["explored_area_m2"] = s.explored_area_m2;
  j["known_area_m2"] = s.known_area_m2;
  j["frontiers"] = s.frontiers;
  j["blacklisted"] = s.blacklisted;
  j["boundary_vertices"] = s.boundary_vertices;
  j["goal_interface"] = s.goal_interface;
  j["action_server_connected"] = s.action_server_connected;
  j["goal"] = s.goal ? nlohmann::json{{"x", s.goal->x}, {"y", s.goal->y}} : nlohmann::json(nullptr);
  j["cycles"] = s.cycles;
  j["goals_sent"] = s.goals_sent;
  j["goals_succeeded"] = s.goals_succeeded;
  j["goals_failed"] = s.goals_failed;
  j["planner_creations"] = s.planner_creations;
  j["reanchors"] = s.reanchors;
  j["planner_resets"] = s.planner_resets;
  j["stale_map_updates"] = s.stale_map_updates;
  nlohmann::json failed = nlohmann::json::array();
  for (const FailedGoal& f : s.failed_goals) failed.push_back({{"x", f.goal.x}, {"y", f.goal.y}, {"reason", f.reason}});
  j["failed_goals"] = std::move(failed);
  nlohmann::json blacklist = nlohmann::json::array();
  for (const FailedGoal& f : s.blacklist) blacklist.push_back({{"x", f.goal.x}, {"y", f.goal.y}, {"why", f.reason}});
  j["blacklist"] = std::move(blacklist);
  nlohmann::json left = nlohmann::json::array();
  for (const FrontierLeft& f : s.frontiers_left) {
    left.push_back({{"x", f.at.x}, {"y", f.at.y}, {"size_m", f.size_m}, {"why", f.why}});
  }
  j["frontiers_left"] = std::move(left);
  // Replace invalid UTF-8 (an abort text from another node may carry any bytes) instead of throwing.
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace gvdtg::ros1
