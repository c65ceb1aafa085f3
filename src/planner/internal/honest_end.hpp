// SPDX-License-Identifier: BSD-3-Clause
// The last checks before the GVD-TG planner ends a run: a frontier the robot disk still reaches on
// the raw map is a goal again, and what is left is listed with why it was not taken.
#pragma once

#include <optional>
#include <vector>

#include "gvdtg/planner/exploration_planner.hpp"
#include "planner/internal/planner_core.hpp"

namespace gvdtg::planner::internal {

/// A Goal plan to the nearest frontier the robot disk reaches on the raw explored map, skipping
/// only blacklist entries this check lifted before; the entries near that goal are lifted (each at
/// most once per run, Blacklist::recheck()). nullopt when there is no such frontier.
std::optional<Plan> recheckBeforeEnd(PlannerCore& core, Point2 robot);

/// When the robot is shut in by cells that were seen Free and are Occupied now (a door that
/// closed, a person standing in a passage): a Goal plan to the cell of the robot's component on
/// the raw map where the way to a frontier beyond such cells (breadth-first on the raw map with
/// them Free, from the whole component) leaves the component, so that the robot sees the passage
/// when it opens again. nullopt when no frontier lies beyond a closed passage or the robot stands
/// within kWatchingM of that cell already. A passage watched for kWatchPassageS that stays closed
/// is given up (PlannerCore::watched) and the next one looked for: the robot's map marks more
/// once-Free cells Occupied than doors (a person who stood still, walls a loop closure moved), and
/// the nearest such cell can keep it from the door that will open. The search first opens only
/// the closed cells near the robot's own way (PlannerCore::driven), the doors it came through,
/// and every once-Free cell only when that finds no frontier beyond.
std::optional<Plan> watchClosedPassage(PlannerCore& core, Point2 robot);
inline constexpr double kWatchingM = 0.3;
inline constexpr double kWatchPassageS = 20.0;
/// Cells this close to a passage given up stay closed in the search for the next one [m].
inline constexpr double kGivenUpPassageM = 0.6;

/// Every frontier group of the raw explored map with why it was not taken: below the fallback's
/// size, blacklisted (when, why, retries), or unreachable (the nearest cell the robot reaches).
std::vector<FrontierLeft> frontiersLeft(const PlannerCore& core, Point2 robot);

}  // namespace gvdtg::planner::internal
