// SPDX-License-Identifier: BSD-3-Clause
#include "planner/internal/honest_end.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "gvdtg/frontier/frontier_reach.hpp"
#include "gvdtg/frontier/grid_frontiers.hpp"
#include "gvdtg/grid/footprint.hpp"
#include "gvdtg/grid/grid_algorithms.hpp"

namespace gvdtg::planner::internal {
namespace {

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

// `raw` with every cell that is Occupied now but was seen Free set Free (only those marked in
// `only`, when given), except near the passages given up; nullopt when none is.
std::optional<OccupancyGrid> openedMap(const OccupancyGrid& raw, const std::vector<std::uint8_t>& seen_free,
                                       const std::vector<std::uint8_t>* only, const std::vector<Point2>& given_up) {
  OccupancyGrid opened = raw;
  bool any = false;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (raw[i] != CellState::Occupied || !seen_free[i] || (only && !(*only)[i])) continue;
    const Point2 w = raw.cellToWorld(raw.cellOf(i));
    bool near = false;
    for (const Point2& g : given_up) near = near || distance(w, g) < kGivenUpPassageM;
    if (near) continue;
    opened[i] = CellState::Free;
    any = true;
  }
  return any ? std::optional<OccupancyGrid>(std::move(opened)) : std::nullopt;
}

// A cell of the largest frontier group the robot reaches on `opened` only: none of the group's
// cells is reachable on `raw` (a group it reaches as it is, but blacklisted, is not what a closed
// passage keeps it from). The largest, since the small ones beyond once-Free cells are mostly
// laser leaks at the map's edge and speckle, and the rooms behind a door are not. {-1, -1} when
// there is none.
CellIndex frontierBeyond(const OccupancyGrid& raw, const OccupancyGrid& opened, Point2 robot,
                         const frontier::NearestTargetParams& fp) {
  const frontier::FrontierReach reach(opened, robot, fp.inflation_m);
  const frontier::FrontierReach reach_now(raw, robot, fp.inflation_m);
  if (!reach.valid() || !reach_now.valid()) return {-1, -1};
  CellIndex best{-1, -1};
  std::size_t best_size = 0;
  for (const frontier::FrontierGroup& g : frontier::findFrontierGroups(raw, fp.min_frontier_size_m)) {
    if (g.cells.size() <= best_size) continue;
    CellIndex through{-1, -1};
    bool now = false;
    for (const CellIndex& c : g.cells) {
      now = now || reach_now.reachable(c);
      if (through.x < 0 && reach.reachable(c)) through = c;
    }
    if (now || through.x < 0) continue;
    best = through;
    best_size = g.cells.size();
  }
  return best;
}

struct WayOut {
  std::size_t stand = 0;  // the component's cell the way leaves from
  CellIndex passage;      // the first closed cell on the way on
};

// Breadth-first on `open` from every cell of the robot's component on the map as it is (`labels`
// == `mine`) to a cell that sees frontier cell `f` as FrontierReach counts it (near enough, in
// line of sight on `opened`). From the whole component at once, the way leaves it only where it
// must, so its first cell faces the passage; a shortest way from the robot would cross any closed
// speckle near a wall instead.
std::optional<WayOut> wayOut(const OccupancyGrid& raw, const OccupancyGrid& opened, const Passable& open,
                             const std::vector<int>& labels, int mine, CellIndex f, double see_cells) {
  const auto cell = [&](std::size_t i) { return raw.cellOf(i); };
  const auto sees = [&](CellIndex c) {
    return std::hypot(c.x - f.x, c.y - f.y) <= see_cells && lineOfSight(opened, c, f);
  };
  std::vector<int> parent(raw.size(), -2);  // -2 unseen, -1 a source
  std::vector<std::size_t> queue;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (labels[i] != mine) continue;
    parent[i] = -1;
    queue.push_back(i);
    if (!sees(cell(i))) continue;
    // The component sees the frontier through the closed cells: the passage is the first closed
    // cell on that line of sight.
    WayOut w{i, f};
    for (const CellIndex& c : supercoverLine(cell(i), f)) {
      if (raw(c.x, c.y) != CellState::Occupied) continue;
      w.passage = c;
      break;
    }
    return w;
  }
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const CellIndex c = cell(queue[head]);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const CellIndex n{c.x + dx, c.y + dy};
        if ((dx == 0 && dy == 0) || !raw.inBounds(n) || !open(n.x, n.y) || parent[raw.index(n.x, n.y)] != -2) continue;
        const std::size_t ni = raw.index(n.x, n.y);
        parent[ni] = static_cast<int>(queue[head]);
        queue.push_back(ni);
        if (!sees(n)) continue;
        std::vector<std::size_t> back{ni};  // the way from here back to the component
        while (parent[back.back()] != -1) back.push_back(static_cast<std::size_t>(parent[back.back()]));
        WayOut w{back.back(), cell(back[back.size() - 2])};
        for (auto it = back.rbegin(); it != back.rend(); ++it) {
          if (raw[*it] != CellState::Occupied) continue;
          w.passage = cell(*it);
          break;
        }
        return w;
      }
    }
  }
  return std::nullopt;
}

// One search of watchClosedPassage(): the stand cell facing the first passage on the way out to a
// frontier beyond closed cells (those near `given_up` stay closed), with the path there. The
// closed cells near the robot's own way are opened first, every once-Free cell only when those
// lead to no frontier: a door the robot came through is the one way out known to fit it, where
// the other once-Free cells may be a wall that pose drift or a loop closure moved.
struct Watch {
  Point2 goal, passage, beyond;
  std::vector<Point2> path;
};
std::optional<Watch> findWatch(const PlannerCore& core, Point2 robot, const std::vector<Point2>& given_up) {
  const OccupancyGrid& raw = core.maps.raw();
  const CellIndex start = raw.worldToCell(robot);
  if (raw.empty() || core.seen_free.size() != raw.size() || core.driven.size() != raw.size() || !raw.inBounds(start)) {
    return std::nullopt;
  }
  const frontier::NearestTargetParams& fp = core.fallback.params();
  const std::vector<std::uint8_t> real_mask = inflate(raw, fp.inflation_m, /*unknown_blocks=*/true);
  const Passable real = passableFromMask(raw, real_mask);
  // A robot by a door jamb stands inside the inflation band, where no frontier is reachable and
  // it has no component: the search starts from the cell it slides out to, as every planner's
  // escape does.
  const std::optional<CellIndex> out_of_band = EscapeSearch().find(raw, real, start);
  if (!out_of_band) return std::nullopt;
  const Point2 from = *out_of_band == start ? robot : raw.cellToWorld(*out_of_band);
  std::optional<std::vector<int>> labels;  // flooded once, when a frontier lies beyond
  for (const std::vector<std::uint8_t>* only : {&core.driven, static_cast<const std::vector<std::uint8_t>*>(nullptr)}) {
    const std::optional<OccupancyGrid> opened = openedMap(raw, core.seen_free, only, given_up);
    if (!opened) continue;
    const CellIndex f = frontierBeyond(raw, *opened, from, fp);
    if (f.x < 0) continue;
    if (!labels) labels = labelComponents(raw, real);
    const int mine = (*labels)[raw.index(out_of_band->x, out_of_band->y)];
    if (mine < 0) return std::nullopt;
    const std::vector<std::uint8_t> open_mask = inflate(*opened, fp.inflation_m, /*unknown_blocks=*/true);
    const std::optional<WayOut> w = wayOut(raw, *opened, passableFromMask(*opened, open_mask), *labels, mine, f,
                                           fp.inflation_m / raw.resolution() + 1.5);
    if (!w) continue;
    const CellIndex stand = raw.cellOf(w->stand);
    Watch out{raw.cellToWorld(stand), raw.cellToWorld(w->passage), raw.cellToWorld(f), {robot}};
    if (distance(out.goal, robot) < kWatchingM) return out;  // there already: no path needed
    const GridPath way = aStar(raw, *out_of_band, stand, real);
    if (!way.found()) continue;
    for (const Point2& p : toWorld(raw, shortcutPath(way.cells, real))) out.path.push_back(p);
    return out;
  }
  return std::nullopt;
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

std::optional<Plan> watchClosedPassage(PlannerCore& core, Point2 robot) {
  std::vector<Point2> given_up;
  for (const PlannerCore::WatchedPassage& w : core.watched)
    if (w.given_up) given_up.push_back(w.at);
  // Each round gives one passage up at most; a handful of rounds is plenty per cycle.
  for (int round = 0; round < 4; ++round) {
    const std::optional<Watch> w = findWatch(core, robot, given_up);
    if (!w) return std::nullopt;
    if (distance(w->goal, robot) < kWatchingM) {
      auto it = std::find_if(core.watched.begin(), core.watched.end(), [&](const PlannerCore::WatchedPassage& p) {
        return !p.given_up && distance(p.at, w->passage) < kGivenUpPassageM;
      });
      if (it == core.watched.end()) it = core.watched.insert(core.watched.end(), {w->passage, core.now_s, false});
      if (core.now_s - it->since_s < kWatchPassageS) return std::nullopt;  // watching it
      it->given_up = true;
      given_up.push_back(it->at);
      continue;
    }
    Plan plan;
    plan.status = PlanStatus::Goal;
    plan.goal = w->goal;
    plan.path = w->path;
    char buf[160];
    std::snprintf(buf, sizeof buf, "watching a closed passage at (%.2f, %.2f) on the way to a frontier at (%.2f, %.2f)",
                  w->passage.x, w->passage.y, w->beyond.x, w->beyond.y);
    plan.reason = buf;
    return plan;
  }
  return std::nullopt;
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
      f.why = describe(*e);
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
