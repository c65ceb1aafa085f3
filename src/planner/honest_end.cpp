// SPDX-License-Identifier: BSD-3-Clause
#include "planner/internal/honest_end.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "gvdtg/frontier/frontier_reach.hpp"
#include "gvdtg/frontier/grid_frontiers.hpp"

namespace gvdtg::planner::internal {
namespace {

std::string blacklistNote(const BlacklistEntry& e) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "blacklisted at %.0f s", e.since_s);
  std::string s = buf;
  if (!e.reason.empty()) s += ": " + e.reason;
  if (e.retries > 0) s += ", retried " + std::to_string(e.retries) + "x";
  if (e.rechecked) s += ", re-checked before the end";
  return s;
}

// The active entry of either blacklist within its radius of a cell of `cells`, preferring one the
// final check re-checked (the group's last attempt), or nullptr.
const BlacklistEntry* blacklistedNear(const PlannerCore& core, const OccupancyGrid& map,
                                      const std::vector<CellIndex>& cells) {
  const BlacklistEntry* found = nullptr;
  for (const CellIndex& c : cells) {
    const Point2 p = map.cellToWorld(c);
    for (const Blacklist* b : {&core.selector.blacklistEntries(), &core.fallback.blacklistEntries()}) {
      const BlacklistEntry* e = b->find(p);
      if (e && (!found || (e->rechecked && !found->rechecked))) found = e;
    }
    if (found && found->rechecked) break;
  }
  return found;
}

}  // namespace

std::optional<Plan> recheckBeforeEnd(PlannerCore& core, Point2 robot) {
  const OccupancyGrid& raw = core.maps.raw();
  if (raw.empty()) return std::nullopt;
  std::vector<Point2> skip = core.selector.blacklistEntries().rechecked();
  for (const Point2& p : core.fallback.blacklistEntries().rechecked()) skip.push_back(p);
  Plan p = core.fallback.plan(raw, robot, skip);
  if (p.status != PlanStatus::Goal) return std::nullopt;
  for (Blacklist* b : {&core.selector.blacklistEntries(), &core.fallback.blacklistEntries()}) {
    b->recheck(p.goal);
    if (p.debug.chosen) b->recheck(p.debug.chosen->target);
  }
  p.reason = "re-checked before ending: " + p.reason;
  return p;
}

std::vector<FrontierLeft> frontiersLeft(const PlannerCore& core, Point2 robot) {
  std::vector<FrontierLeft> out;
  const OccupancyGrid& raw = core.maps.raw();
  if (raw.empty()) return out;
  const frontier::NearestTargetParams& fp = core.fallback.params();
  const frontier::FrontierReach reach(raw, robot, fp.inflation_m);
  for (const frontier::FrontierGroup& g : frontier::findFrontierGroups(raw, 0.0)) {
    FrontierLeft f;
    f.size_m = static_cast<double>(g.cells.size()) * raw.resolution();
    // The group's cell nearest its centroid: a point of the group itself, even for a curved one.
    CellIndex rep = g.cells.front();
    for (const CellIndex& c : g.cells) {
      if (distance(raw.cellToWorld(c), g.centroid) < distance(raw.cellToWorld(rep), g.centroid)) rep = c;
    }
    f.at = raw.cellToWorld(rep);
    char buf[128];
    if (f.size_m < fp.min_frontier_size_m) {
      std::snprintf(buf, sizeof buf, "below size: %.2f m < %.2f m", f.size_m, fp.min_frontier_size_m);
      f.why = buf;
    } else if (const BlacklistEntry* e = blacklistedNear(core, raw, g.cells)) {
      f.why = blacklistNote(*e);
    } else if (!reach.valid()) {
      f.why = "unreachable: the robot's cell is inside the inflated map";
    } else {
      bool any = false;
      for (const CellIndex& c : g.cells) any = any || reach.reachable(c);
      if (any) {
        f.why = "reachable";
      } else {
        const CellIndex n = reach.nearestReachedCell(rep);
        const Point2 w = raw.cellToWorld(n);
        std::snprintf(buf, sizeof buf, "unreachable: the robot reaches no nearer than (%.2f, %.2f), %.2f m away", w.x,
                      w.y, distance(w, f.at));
        f.why = buf;
      }
    }
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace gvdtg::planner::internal
