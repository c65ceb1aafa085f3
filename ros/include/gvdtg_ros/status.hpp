// SPDX-License-Identifier: BSD-3-Clause
// The structured status of gvdtg_explore, published as JSON in a std_msgs/String on gvdtg/status:
// no standard ROS message carries an exploration state, its end reason and its counters. Pure
// functions, unit-tested without a roscore.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gvdtg/common/types.hpp"
#include "gvdtg/planner/exploration_planner.hpp"

namespace gvdtg::ros1 {

/// A goal given up on, with why (e.g. move_base's abort text).
struct FailedGoal {
  Point2 goal;
  std::string reason;
};

/// What gvdtg/status says; docs/ros.md lists the JSON fields.
struct ExploreStatus {
  std::string state = "waiting";  ///< waiting | exploring | paused | done | stuck | error
  std::string detail;             ///< one line on the state: the plan's reason, what is awaited, the error
  std::string end_reason;         ///< for done and stuck: the planner's reason; empty otherwise
  std::string last_error;         ///< the last error seen (kept after it passed); empty when none
  double time_s = 0.0;            ///< ROS time of this status [s]
  double explored_area_m2 = 0.0;  ///< Free cells of the current map x cell area [m^2]
  double known_area_m2 = 0.0;     ///< Free and Occupied cells x cell area [m^2]
  std::size_t frontiers = 0;      ///< frontiers left at the last plan
  std::size_t blacklisted = 0;    ///< frontiers the planner gave up on, at the last plan
  std::string goal_interface;     ///< action | simple
  bool action_server_connected = false;
  std::optional<Point2> goal;  ///< the goal in force (sent and not finished)
  std::uint64_t cycles = 0;    ///< plan() calls
  std::uint64_t goals_sent = 0;
  std::uint64_t goals_succeeded = 0;
  std::uint64_t goals_failed = 0;        ///< aborted, rejected or without progress: reported to the planner
  std::uint64_t planner_creations = 0;   ///< planners made; 1 unless something forced a new one
  std::uint64_t reanchors = 0;           ///< map frame changes handed to reanchor() that kept the state
  std::uint64_t planner_resets = 0;      ///< map frame changes after which the planner reset itself
  std::uint64_t stale_map_updates = 0;   ///< map_updates older than the full map in force, dropped
  std::size_t boundary_vertices = 0;     ///< of the exploration boundary in force; 0 = none
  std::vector<FailedGoal> failed_goals;  ///< the most recent failures, oldest first
  /// The planner's blacklist at the last plan: each entry and why (DebugLayers::blacklisted_why).
  std::vector<FailedGoal> blacklist;
  /// For done and stuck: every frontier group of the map left, with why (Plan::frontiers_left).
  std::vector<FrontierLeft> frontiers_left;

  /// "state" or "state: detail", the one-line form for logs.
  std::string text() const;
};

/// The status as one JSON object (fields as in docs/ros.md; goal is null when none is in force).
std::string toJson(const ExploreStatus& status);

}  // namespace gvdtg::ros1
