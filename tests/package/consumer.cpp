// SPDX-License-Identifier: BSD-3-Clause
// Explores nothing: plans once on a small handmade map through the installed package, to prove a
// planner user compiles and links against gvdtg::planners alone.
#include <cstdio>

#include "gvdtg/baselines/nearest_frontier.hpp"
#include "gvdtg/planner/gvdtg_planner.hpp"

int main() {
  gvdtg::OccupancyGrid map(40, 40, 0.05, {0.0, 0.0}, gvdtg::CellState::Unknown);
  for (int y = 10; y < 30; ++y)
    for (int x = 10; x < 30; ++x) map(x, y) = gvdtg::CellState::Free;
  gvdtg::planner::GvdtgPlanner planner;
  const gvdtg::Plan plan = planner.plan({map, {1.0, 1.0, 0.0}});
  std::printf("consumer: %s\n", gvdtg::toString(plan.status));
  return plan.status == gvdtg::PlanStatus::Goal ? 0 : 1;
}
