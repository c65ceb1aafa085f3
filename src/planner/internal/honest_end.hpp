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

/// Every frontier group of the raw explored map with why it was not taken: below the fallback's
/// size, blacklisted (when, why, retries), or unreachable (the nearest cell the robot reaches).
std::vector<FrontierLeft> frontiersLeft(const PlannerCore& core, Point2 robot);

}  // namespace gvdtg::planner::internal
