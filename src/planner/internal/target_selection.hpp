// SPDX-License-Identifier: BSD-3-Clause
// The target choice of one planning cycle (the paper's viewpoint selection): candidates, their
// costs, the tour and pocket ranks, the pick and the path to it.
#pragma once

#include <cstddef>

#include "gvdtg/planner/exploration_planner.hpp"
#include "planner/internal/planner_core.hpp"

namespace gvdtg::planner::internal {

/// Runners-up a plan's debug output keeps (DebugLayers::runners_up). The deferred-pocket
/// shortcut relies on it: it skips costing the pockets only when the choice and this many
/// runners-up are certain to come from the other candidates.
inline constexpr std::size_t kRunnersUp = 5;

/// The target of this cycle, from the stages' state in `core` (updateStages() ran): every GVD
/// frontier node's stand point (and every uncovered grid frontier's), costed by the paper's C
/// (+ the onward tour term), deferred pockets ranked last, chosen with hysteresis by
/// core.selector; the grid fallback when none is reachable.
Plan selectTarget(PlannerCore& core, const Pose2& robot);

}  // namespace gvdtg::planner::internal
