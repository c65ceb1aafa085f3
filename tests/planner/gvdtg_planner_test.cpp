// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/planner/gvdtg_planner.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <set>

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>
#include <utility>
#include <vector>

#include "gvdtg/common/error.hpp"
#include "gvdtg/grid/grid_algorithms.hpp"
#include "gvdtg/registry/factory.hpp"
#include "planner/internal/honest_end.hpp"

namespace gvdtg::planner {
namespace {

// A plan's circle and polyline layers by name; a layer the plan does not have is empty.
const std::vector<DebugCircle>& circles(const Plan& p, std::string_view name) {
  static const std::vector<DebugCircle> none;
  const auto* l = p.debug.circleLayer(name);
  return l ? *l : none;
}
const std::vector<std::vector<Point2>>& lines(const Plan& p, std::string_view name) {
  static const std::vector<std::vector<Point2>> none;
  const auto* l = p.debug.polylineLayer(name);
  return l ? *l : none;
}

// A closed room (walls 2 cells thick) of w×h cells; cells with x >= unknown_from are unknown.
OccupancyGrid room(int w, int h, int unknown_from) {
  OccupancyGrid g(w, h, 0.05, {}, CellState::Free);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (x < 2 || y < 2 || x >= w - 2 || y >= h - 2) g(x, y) = CellState::Occupied;
      if (x >= unknown_from) g(x, y) = CellState::Unknown;
    }
  }
  return g;
}

// A wall two cells thick at cells x, x + 1 between room()'s inner walls, open for door_y0 <= y < door_y1.
void wallWithDoor(OccupancyGrid& map, int x, int door_y0, int door_y1) {
  for (int y = 2; y < map.height() - 2; ++y) {
    if (y >= door_y0 && y < door_y1) continue;
    map(x, y) = CellState::Occupied;
    map(x + 1, y) = CellState::Occupied;
  }
}

// Sets every cell of `box` to `state`.
void fill(OccupancyGrid& map, CellRect box, CellState state) {
  for (int y = box.y0; y < box.y1; ++y)
    for (int x = box.x0; x < box.x1; ++x) map(x, y) = state;
}

// Every point of the path is a cell the robot disk fits on in `map` (unknown and occupied block),
// checked densely along each segment.
void expectPathClear(const OccupancyGrid& map, const std::vector<Point2>& path, double radius) {
  const auto blocked = inflate(map, radius, true);
  ASSERT_FALSE(path.empty());
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double len = distance(path[i - 1], path[i]);
    const int steps = std::max(1, static_cast<int>(len / (map.resolution() / 4)));
    for (int k = 0; k <= steps; ++k) {
      const Point2 p = path[i - 1] + (static_cast<double>(k) / steps) * (path[i] - path[i - 1]);
      const CellIndex c = map.worldToCell(p);
      ASSERT_TRUE(map.inBounds(c));
      if (i == 1 && distance(p, path.front()) < 0.15) continue;  // the robot may start inside the band
      ASSERT_EQ(blocked[map.index(c)], 0) << "path point (" << p.x << ", " << p.y << ") segment " << i;
    }
  }
}

TEST(GvdtgPlannerTest, GoalIsKnownFreeAndPathClearInHalfKnownRoom) {
  const OccupancyGrid map = room(120, 80, 70);
  GvdtgPlanner planner;
  const Pose2 robot{1.0, 2.0, 0.0};
  const Plan p = planner.plan({map, robot, 0.0});
  ASSERT_EQ(p.status, PlanStatus::Goal) << p.reason;
  const CellIndex g = map.worldToCell(p.goal);
  EXPECT_EQ(map.get(g.x, g.y), CellState::Free);
  EXPECT_GT(p.goal.x, 2.0);  // towards the unknown half
  expectPathClear(map, p.path, 0.105);
  EXPECT_FALSE(circles(p, "gvd_nodes").empty());
  EXPECT_FALSE(circles(p, "topo_nodes").empty());
  EXPECT_FALSE(p.debug.frontiers.empty());
  ASSERT_TRUE(p.debug.chosen.has_value());
  EXPECT_GT(p.debug.chosen->total, 0.0);
  // A first plan keeps no current target, so every runner-up costs more than the choice.
  for (const DebugCandidate& r : p.debug.runners_up) {
    EXPECT_GE(r.total, p.debug.chosen->total);
    EXPECT_TRUE(r.note.starts_with("cost +")) << r.note;
  }
  for (const auto& n : circles(p, "gvd_nodes"))
    EXPECT_EQ(map.get(map.worldToCell({n.x, n.y}).x, map.worldToCell({n.x, n.y}).y), CellState::Free);
}

TEST(GvdtgPlannerTest, DoneInFullyKnownRoom) {
  GvdtgPlanner planner;
  const Plan p = planner.plan({room(80, 60, 1000), Pose2{1.0, 1.0, 0.0}, 0.0});
  EXPECT_EQ(p.status, PlanStatus::Done) << p.reason;
}

TEST(GvdtgPlannerTest, StuckWhenTheOnlyFrontierIsBehindASlit) {
  // Left room known; a wall at x = 40..41 with a 1-cell slit; beyond it a free pocket seen through
  // the slit, touching unknown. The robot disk cannot pass the slit.
  OccupancyGrid map = room(100, 60, 70);
  for (int y = 2; y < 58; ++y) {
    map(40, y) = CellState::Occupied;
    map(41, y) = CellState::Occupied;
  }
  map(40, 30) = CellState::Free;
  map(41, 30) = CellState::Free;
  GvdtgPlanner planner;
  const Plan p = planner.plan({map, Pose2{1.0, 1.5, 0.0}, 0.0});
  EXPECT_EQ(p.status, PlanStatus::Stuck) << p.reason;
  EXPECT_FALSE(p.unreachable_frontiers.empty());
  // Every frontier beyond the slit is listed as dropped, with why; the groups left say the robot
  // cannot get there.
  ASSERT_FALSE(p.debug.dropped.empty());
  for (const DebugCandidate& d : p.debug.dropped) {
    EXPECT_GT(d.target.x, 41 * 0.05) << "a frontier on the robot's side was dropped: " << d.note;
    EXPECT_TRUE(d.note.starts_with("no route") || d.note.starts_with("no stand point") ||
                d.note.starts_with("unreachable"))
        << d.note;
  }
  ASSERT_FALSE(p.frontiers_left.empty());
  for (const FrontierLeft& f : p.frontiers_left) {
    EXPECT_GT(f.at.x, 41 * 0.05);
    EXPECT_TRUE(f.why.starts_with("unreachable: the robot reaches no nearer than")) << f.why;
  }
}

// The slit test's wall (x = 40..41, y = 2..57) with openings in cell rows [first, second): the
// map with them open, and the same map with them closed. Beyond the wall, unknown at x >= 70.
std::pair<OccupancyGrid, OccupancyGrid> wallWithDoors(const std::vector<std::pair<int, int>>& doors) {
  OccupancyGrid open = room(100, 60, 70);
  OccupancyGrid closed = open;
  for (int y = 2; y < 58; ++y) {
    const bool door =
        std::any_of(doors.begin(), doors.end(), [&](const auto& d) { return y >= d.first && y < d.second; });
    for (const int x : {40, 41}) {
      if (!door) open(x, y) = CellState::Occupied;
      closed(x, y) = CellState::Occupied;
    }
  }
  return {std::move(open), std::move(closed)};
}

TEST(GvdtgPlannerTest, ADoorSeenOpenThatClosedIsWatchedBeforeEndingStuck) {
  // The wall of the slit test with a door 0.5 m wide (cells y = 20..29, 1.0-1.5 m) that the first
  // map shows open and the second closed; beyond it free space up to unknown at x >= 70. With the
  // door closed no frontier is reachable, but the door was seen open: the robot is sent to where
  // its side of the map faces the door, the edge of the inflated wall (0.155 m off the wall at
  // x = 2.0 m: cell 36, centre 1.825 m), to see it open again. Standing there it is Stuck (the
  // episode's stuck wait); a wall never seen open leaves it Stuck at once.
  const auto [open, closed] = wallWithDoors({{20, 30}});
  const Pose2 robot{1.0, 1.5, 0.0};
  GvdtgPlanner planner;
  ASSERT_EQ(planner.plan({open, robot, 0.0}).status, PlanStatus::Goal);
  const Plan p = planner.plan({closed, robot, 1.0});
  ASSERT_EQ(p.status, PlanStatus::Goal) << p.reason;
  EXPECT_TRUE(p.reason.starts_with("watching a closed passage at (2.0")) << p.reason;
  EXPECT_NEAR(p.goal.x, 1.825, 0.051);
  EXPECT_GT(p.goal.y, 0.9);
  EXPECT_LT(p.goal.y, 1.6);
  expectPathClear(closed, p.path, 0.105);
  const Plan there = planner.plan({closed, Pose2{p.goal.x, p.goal.y, 0.0}, 2.0});
  EXPECT_EQ(there.status, PlanStatus::Stuck) << there.reason;
  GvdtgPlanner never_open;
  EXPECT_EQ(never_open.plan({closed, robot, 0.0}).status, PlanStatus::Stuck);
}

TEST(GvdtgPlannerTest, ARobotInsideTheInflationBandStillWatchesTheDoor) {
  // The door test with the robot 5 cm from the wall below the door (x = 1.95 m, inside the
  // 0.155 m inflation band), as a robot stops by a door jamb: no frontier is reachable from its
  // own cell, so the search starts from the cell it slides out to, and it is sent to watch.
  const auto [open, closed] = wallWithDoors({{20, 30}});
  const Pose2 jamb{1.95, 0.6, M_PI / 2};
  GvdtgPlanner planner;
  ASSERT_EQ(planner.plan({open, jamb, 0.0}).status, PlanStatus::Goal);
  const Plan p = planner.plan({closed, jamb, 1.0});
  ASSERT_EQ(p.status, PlanStatus::Goal) << p.reason;
  EXPECT_TRUE(p.reason.starts_with("watching a closed passage at (2.0")) << p.reason;
  EXPECT_NEAR(p.goal.x, 1.825, 0.051);
  EXPECT_GT(p.goal.y, 0.9);
  EXPECT_LT(p.goal.y, 1.6);
}

TEST(GvdtgPlannerTest, AClosedPassageWatchedInVainIsGivenUpForTheNextOne) {
  // The wall of the door test with two openings seen open and then closed: y = 1.0-1.5 m (the
  // nearer to the robot) and y = 2.25-2.75 m. The robot watches the nearer one; after
  // kWatchPassageS in vain it goes to watch the other, and after that one too it is Stuck.
  const auto [open, closed] = wallWithDoors({{20, 30}, {45, 55}});
  GvdtgPlanner planner;
  ASSERT_EQ(planner.plan({open, Pose2{1.0, 1.5, 0.0}, 0.0}).status, PlanStatus::Goal);
  const Plan first = planner.plan({closed, Pose2{1.0, 1.5, 0.0}, 1.0});
  ASSERT_TRUE(first.reason.starts_with("watching a closed passage at (2.0")) << first.reason;
  ASSERT_LT(first.goal.y, 1.6);
  const Pose2 at_first{first.goal.x, first.goal.y, 0.0};
  EXPECT_EQ(planner.plan({closed, at_first, 2.0}).status, PlanStatus::Stuck);
  EXPECT_EQ(planner.plan({closed, at_first, 2.0 + 0.5 * internal::kWatchPassageS}).status, PlanStatus::Stuck);
  const Plan second = planner.plan({closed, at_first, 3.0 + internal::kWatchPassageS});
  ASSERT_EQ(second.status, PlanStatus::Goal) << second.reason;
  EXPECT_TRUE(second.reason.starts_with("watching a closed passage at (2.0")) << second.reason;
  EXPECT_GT(second.goal.y, 2.1);
  EXPECT_LT(second.goal.y, 2.9);
  expectPathClear(closed, second.path, 0.105);
  const Pose2 at_second{second.goal.x, second.goal.y, 0.0};
  EXPECT_EQ(planner.plan({closed, at_second, 4.0 + internal::kWatchPassageS}).status, PlanStatus::Stuck);
  EXPECT_EQ(planner.plan({closed, at_second, 5.0 + 2.0 * internal::kWatchPassageS}).status, PlanStatus::Stuck);
}

TEST(GvdtgPlannerTest, AClosedPassageTheRobotCameThroughIsWatchedFirst) {
  // The two openings of the test above, but the robot came in through the farther one (y =
  // 2.25-2.75 m), from beyond the wall: with both closed it watches that one first, though the
  // search over every once-Free cell reaches the nearer one first (the test above). After
  // kWatchPassageS in vain it watches the nearer one.
  const auto [open, closed] = wallWithDoors({{20, 30}, {45, 55}});
  GvdtgPlanner planner;
  planner.plan({open, Pose2{2.6, 2.5, M_PI}, 0.0});
  planner.plan({open, Pose2{1.8, 2.5, M_PI}, 1.0});
  planner.plan({open, Pose2{1.0, 2.5, M_PI}, 2.0});
  ASSERT_EQ(planner.plan({open, Pose2{1.0, 1.5, 0.0}, 3.0}).status, PlanStatus::Goal);
  const Plan first = planner.plan({closed, Pose2{1.0, 1.5, 0.0}, 4.0});
  ASSERT_EQ(first.status, PlanStatus::Goal) << first.reason;
  EXPECT_TRUE(first.reason.starts_with("watching a closed passage at (2.0")) << first.reason;
  EXPECT_GT(first.goal.y, 2.1);
  EXPECT_LT(first.goal.y, 2.9);
  expectPathClear(closed, first.path, 0.105);
  const Pose2 at_first{first.goal.x, first.goal.y, 0.0};
  EXPECT_EQ(planner.plan({closed, at_first, 5.0}).status, PlanStatus::Stuck);
  const Plan second = planner.plan({closed, at_first, 6.0 + internal::kWatchPassageS});
  ASSERT_EQ(second.status, PlanStatus::Goal) << second.reason;
  EXPECT_LT(second.goal.y, 1.6);
}

TEST(GvdtgPlannerTest, BlacklistedFrontiersAreRecheckedOnceBeforeEndingStuck) {
  // The room of DoneInFullyKnownRoom with one opening in its top wall to unknown: a single frontier
  // the robot disk reaches. The driver reports its goal failed until both the GVD-TG selector and
  // the grid fallback have blacklisted it. Ending `stuck` then would leave a reachable frontier:
  // the planner re-checks the blacklist on the raw map and sends the robot there once more. When
  // that fails too, it ends `stuck` and says why the frontier was left.
  OccupancyGrid map = room(80, 60, 1000);
  for (int x = 36; x < 44; ++x) {
    map(x, 59) = CellState::Free;
    map(x, 58) = CellState::Free;
  }
  OccupancyGrid grown(80, 70, 0.05, {}, CellState::Unknown);
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 80; ++x) grown(x, y) = map(x, y);
  const Pose2 robot{2.0, 1.0, 0.0};
  GvdtgPlanner planner;
  Plan p = planner.plan({grown, robot, 0.0});
  ASSERT_EQ(p.status, PlanStatus::Goal) << p.reason;
  bool rechecked = false;
  double t = 1.0;
  for (int k = 0; k < 12 && p.status == PlanStatus::Goal; ++k, t += 1.0) {
    rechecked = rechecked || p.reason.starts_with("re-checked before ending");
    planner.reportFailure(p.goal, "no progress");
    p = planner.plan({grown, robot, t});
  }
  EXPECT_TRUE(rechecked) << "never re-checked the blacklist before ending";
  ASSERT_EQ(p.status, PlanStatus::Stuck) << p.reason;
  ASSERT_FALSE(p.frontiers_left.empty());
  for (const FrontierLeft& f : p.frontiers_left) {
    EXPECT_GT(f.at.y, 2.8);
    EXPECT_TRUE(f.why.starts_with("blacklisted at")) << f.why;
    EXPECT_NE(f.why.find("no progress"), std::string::npos) << f.why;
    EXPECT_NE(f.why.find("re-checked before the end"), std::string::npos) << f.why;
  }
}

TEST(GvdtgPlannerTest, ATargetBlacklistedBehindAPersonIsTakenAgainOnceThePersonMovesOn) {
  // A corridor 0.6 m wide (cells y = 2..13) ending in unknown at x = 4.5 m. A person fills it at
  // x = 2.0-2.4 m; the driver reports the goal failed twice before the planner's map shows them
  // (slow maps), so both blacklists hold the target. The next cycle's map shows what blocked the
  // path; once those cells are Free again, the selection takes the target again, rather than
  // leaving it to the grid fallback or the one re-check before the end: the changed cells are
  // 2 m from the target, too far for the retry by nearby changes.
  const OccupancyGrid clear = room(120, 16, 90);
  OccupancyGrid person = clear;
  for (int y = 2; y < 14; ++y)
    for (int x = 40; x < 48; ++x) person(x, y) = CellState::Occupied;
  const Pose2 robot{0.5, 0.4, 0.0};
  GvdtgPlanner planner;
  Plan p = planner.plan({clear, robot, 0.0});
  ASSERT_EQ(p.status, PlanStatus::Goal) << p.reason;
  ASSERT_GT(p.goal.x, 3.0);
  const Point2 goal = p.goal;
  planner.reportFailure(goal, "path blocked");
  planner.reportFailure(goal, "path blocked");
  p = planner.plan({person, robot, 1.0});
  // Nothing to go to but the person, seen where the corridor was Free: watched.
  EXPECT_TRUE(p.status != PlanStatus::Goal || p.reason.starts_with("watching a closed passage")) << p.reason;
  p = planner.plan({clear, robot, 2.0});
  ASSERT_EQ(p.status, PlanStatus::Goal) << p.reason;
  // The GVD-TG selection's own target again, not the grid fallback's way round its blacklist.
  EXPECT_FALSE(p.reason.starts_with("re-checked before ending")) << p.reason;
  EXPECT_FALSE(p.reason.starts_with("grid fallback")) << p.reason;
  EXPECT_LT(distance(p.goal, goal), 0.5);
}

// Parameters under which a 0.4 m door holds no GVD node (r_min 0.25 m) and the graph does not
// join the components on either side of it (no links, no A* joins).
GvdtgParams noNodeInTheDoor() {
  GvdtgParams params;
  params.gvd.r_min_m = 0.25;
  params.graph.join_search_radius_m = 0.05;
  params.graph.astar_fallback = false;
  return params;
}

TEST(GvdtgPlannerTest, AFrontierTheGraphDoesNotReachIsRoutedOnTheGrid) {
  // Left room (x < 2 m) with an unknown patch in its far corner; a wall at x = 2.0..2.1 m with a
  // 0.4 m door; beyond it a 0.9 m strip ending in unknown. With r_min = 0.25 m no GVD node lies in
  // the door, and without joins the strip's nodes form their own graph component: the strip's
  // frontier has no graph route although the robot disk (0.105 m) passes the door.
  OccupancyGrid map = room(90, 60, 60);
  wallWithDoor(map, 40, 26, 34);
  fill(map, {30, 46, 38, 58}, CellState::Unknown);
  GvdtgParams params = noNodeInTheDoor();
  params.viewpoint.tour = false;
  GvdtgPlanner planner(params);
  const Plan p = planner.plan({map, Pose2{1.0, 1.0, 0.0}, 0.0});
  ASSERT_EQ(p.status, PlanStatus::Goal) << p.reason;
  // The nearest of the strip's frontiers is costed by its grid route (the others wait their turn).
  auto beyond = [](Point2 q) { return q.x > 2.1; };
  std::vector<DebugCandidate> costed = p.debug.runners_up;
  costed.push_back(*p.debug.chosen);
  ASSERT_TRUE(std::any_of(costed.begin(), costed.end(), [&](const DebugCandidate& d) { return beyond(d.target); }))
      << "the strip's frontier was not costed";
}

TEST(GvdtgPlannerTest, AFrontierBehindADoorTheGraphMissesIsRoutedFromAfar) {
  // A 8 m hall, a wall at x = 8.0..8.1 m with a 0.4 m door, beyond it a 0.9 m strip ending in
  // unknown: as above, no GVD node lies in the door and the strip's nodes form their own
  // component. The robot stands 7 m from the strip, farther than a grid route from the robot is
  // searched; a short grid leg from the strip's stand point through the door joins it to the
  // hall's graph, so the strip stays a target wherever the robot is.
  OccupancyGrid map = room(200, 60, 180);
  wallWithDoor(map, 160, 26, 34);
  GvdtgParams params = noNodeInTheDoor();
  params.explorer.grid_fallback = false;
  GvdtgPlanner planner(params);
  const Plan p = planner.plan({map, Pose2{1.0, 1.5, 0.0}, 0.0});
  ASSERT_EQ(p.status, PlanStatus::Goal) << p.reason;
  ASSERT_TRUE(p.debug.chosen);
  EXPECT_GT(p.debug.chosen->target.x, 8.1);
  EXPECT_NE(p.reason.find("via topological graph"), std::string::npos) << p.reason;
  // The path passes the door (x = 8.0..8.1 m, y = 1.3..1.7 m) and keeps the robot disk clear.
  bool through_door = false;
  for (std::size_t i = 1; i < p.path.size(); ++i) {
    const Point2 a = p.path[i - 1], b = p.path[i];
    if (a.x < 8.0 && b.x > 8.1) {
      const double y = a.y + (b.y - a.y) * (8.05 - a.x) / (b.x - a.x);
      through_door = through_door || (y > 1.3 && y < 1.7);
    }
  }
  EXPECT_TRUE(through_door);
  expectPathClear(map, p.path, params.explorer.robot_radius_m);

  // With an unknown corner beside the robot the strip is a costed runner-up, not dropped as
  // unreachable (without the leg it had no route, and the corner was the only target).
  fill(map, {2, 40, 30, 58}, CellState::Unknown);
  GvdtgPlanner again(params);
  const Plan q = again.plan({map, Pose2{1.0, 1.0, 0.0}, 0.0});
  ASSERT_EQ(q.status, PlanStatus::Goal) << q.reason;
  EXPECT_TRUE(std::any_of(q.debug.runners_up.begin(), q.debug.runners_up.end(),
                          [](const DebugCandidate& d) { return d.target.x > 8.1; }));
  EXPECT_FALSE(std::any_of(q.debug.dropped.begin(), q.debug.dropped.end(),
                           [](const DebugCandidate& d) { return d.target.x > 8.1; }));
}

TEST(GvdtgPlannerTest, FrontiersOnRawSeeAHoleTheDenoiserFilled) {
  // A fully known room but for a 3 x 3 unknown hole in open floor. Every hole cell has more than
  // 3 free cells in its 5 x 5 window, so the denoised map is complete: Done. With the frontier
  // tests on the raw map the hole is a frontier and the robot is sent towards it.
  OccupancyGrid map = room(80, 60, 1000);
  for (int y = 29; y <= 31; ++y) {
    for (int x = 39; x <= 41; ++x) map(x, y) = CellState::Unknown;
  }
  const Pose2 robot{0.5, 0.5, 0.0};
  GvdtgParams params;
  params.explorer.frontiers_on_raw = false;
  GvdtgPlanner denoised(params);
  // The stages see no frontier, but the planner does not end while the raw map has one in reach.
  const Plan d = denoised.plan({map, robot, 0.0});
  EXPECT_EQ(d.status, PlanStatus::Goal);
  EXPECT_TRUE(d.reason.starts_with("re-checked before ending")) << d.reason;
  params.explorer.frontiers_on_raw = true;
  GvdtgPlanner raw(params);
  const Plan p = raw.plan({map, robot, 0.0});
  ASSERT_EQ(p.status, PlanStatus::Goal) << p.reason;
  EXPECT_LT(distance(p.goal, map.cellToWorld({40, 30})), 1.5);
  OccupancyGrid filled = map;  // the path is planned on the denoised map, where the hole is free
  for (int y = 29; y <= 31; ++y) {
    for (int x = 39; x <= 41; ++x) filled(x, y) = CellState::Free;
  }
  expectPathClear(filled, p.path, 0.105);
}

// room(200, 140, 120) with four boxes in the known part and walls across the known/unknown
// border: four corridors, each opening onto the unknown (several frontiers, a tour between them).
OccupancyGrid boxesAndCorridors() {
  OccupancyGrid map = room(200, 140, 120);
  for (const auto& [x0, y0] : {std::pair{30, 30}, std::pair{70, 90}, std::pair{90, 20}, std::pair{45, 110}}) {
    for (int y = y0; y < y0 + 14; ++y) {
      for (int x = x0; x < x0 + 10; ++x) map(x, y) = CellState::Occupied;
    }
  }
  for (const int y0 : {35, 70, 105}) {
    for (int y = y0; y < y0 + 2; ++y) {
      for (int x = 100; x < 140; ++x) map(x, y) = CellState::Occupied;
    }
  }
  return map;
}

TEST(GvdtgPlannerTest, TourLengthsDoNotDependOnWhereTheRobotStands) {
  // Stops, their anchors and the distances between them are properties of the map: two robots a
  // metres apart see the same candidates with the same onward tours. (The routes' last
  // vertices, the anchors before, depend on the robot.)
  const OccupancyGrid map = boxesAndCorridors();
  GvdtgParams params;
  params.gvd.hierarchy = false;  // the dense window follows the robot; uniform sampling does not
  auto tours = [&](Pose2 robot) {
    GvdtgPlanner planner(params);
    const Plan p = planner.plan({map, robot, 0.0});
    std::vector<std::pair<Point2, double>> out;
    if (p.debug.chosen) out.push_back({p.debug.chosen->target, p.debug.chosen->term("tour").value_or(0.0)});
    for (const auto& c : p.debug.runners_up) out.push_back({c.target, c.term("tour").value_or(0.0)});
    std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
      return std::tie(a.first.x, a.first.y) < std::tie(b.first.x, b.first.y);
    });
    return out;
  };
  const auto a = tours({1.0, 3.0, 0.0});
  const auto b = tours({4.5, 5.5, 1.0});
  ASSERT_GE(a.size(), 3u);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i].first.x, b[i].first.x, 1e-9);
    EXPECT_NEAR(a[i].first.y, b[i].first.y, 1e-9);
    EXPECT_NEAR(a[i].second, b[i].second, 1e-9) << "stop " << i;
  }
}

TEST(GvdtgPlannerTest, VisibleUnknownByHand) {
  // A known room (0.05 m cells) with a 10 x 10 cell Unknown square (0.25 m^2), cells x 50-59,
  // y 25-34, seen from cell (30, 30): its near edge is 0.975 m away, its far edge 1.475 m, where
  // the rays (every 2 deg) are at most 5.2 cm apart: nearly every cell is crossed, none beyond it.
  OccupancyGrid map = room(80, 60, 1000);
  GvdtgPlanner empty{GvdtgParams{}};
  empty.plan({map, Pose2{1.525, 1.525, 0.0}, 0.0});
  EXPECT_EQ(empty.visibleUnknown(map.cellToWorld({30, 30})), 0.0);
  for (int y = 25; y < 35; ++y) {
    for (int x = 50; x < 60; ++x) map(x, y) = CellState::Unknown;
  }
  const Point2 stand = map.cellToWorld({30, 30});
  auto visible = [](const OccupancyGrid& m, Point2 at, double range) {
    GvdtgParams params;
    params.viewpoint.pocket_range_m = range;
    GvdtgPlanner planner(params);
    planner.plan({m, Pose2{at.x, at.y, 0.0}, 0.0});
    return planner.visibleUnknown(at);
  };
  const double v = visible(map, stand, 3.5);
  EXPECT_LE(v, 100 * 0.0025 + 1e-12);
  EXPECT_GE(v, 90 * 0.0025);
  EXPECT_EQ(visible(map, stand, 0.9), 0.0) << "the square lies beyond the range";
  OccupancyGrid walled = map;  // an Occupied wall between the stand point and the square
  for (int y = 2; y < 58; ++y) walled(45, y) = CellState::Occupied;
  EXPECT_EQ(visible(walled, stand, 3.5), 0.0);
}

// visibleUnknown()'s definition, cast ray by ray: 180 rays every 2 deg, read every half cell
// from the stand cell's centre up to the range, each stopping at an Occupied cell or the map's
// edge; the Unknown cells they cross beyond the stand cell, each counted once [m^2].
double visibleUnknownReference(const OccupancyGrid& map, CellIndex c0, double range_m) {
  const int r = static_cast<int>(std::ceil(range_m / map.resolution()));
  std::set<std::pair<int, int>> seen;
  for (int k = 0; k < 180; ++k) {
    const double a = 2.0 * M_PI * k / 180;
    for (int step = 1; step <= 2 * r; ++step) {
      const int x = c0.x + static_cast<int>(std::floor(0.5 + 0.5 * step * std::cos(a)));
      const int y = c0.y + static_cast<int>(std::floor(0.5 + 0.5 * step * std::sin(a)));
      if (x == c0.x && y == c0.y) continue;
      if (!map.inBounds(x, y) || map.isOccupied(x, y)) break;
      if (map.isUnknown(x, y)) seen.insert({x, y});
    }
  }
  return static_cast<double>(seen.size()) * map.resolution() * map.resolution();
}

TEST(GvdtgPlannerTest, VisibleUnknownEqualsTheRayByRayDefinition) {
  // Random maps; stand points in the middle and 0-6 cells from the map's edge (where rays leave
  // the map), after plan() has filled the planner's ray tables (possibly for a longer range).
  std::mt19937 rng(21);
  for (int trial = 0; trial < 6; ++trial) {
    OccupancyGrid map(150, 130, 0.05, {}, CellState::Free);
    std::uniform_int_distribution<int> kind(0, 19);
    for (int y = 0; y < map.height(); ++y) {
      for (int x = 0; x < map.width(); ++x) {
        const int t = kind(rng);
        if (t < 3) map(x, y) = CellState::Unknown;
        if (t == 3 && (x + y) % 3 == 0) map(x, y) = CellState::Occupied;
      }
    }
    GvdtgParams params;
    params.viewpoint.pocket_range_m = trial % 2 ? 1.0 : 2.2;
    GvdtgPlanner planner(params);
    planner.plan({map, Pose2{3.7, 3.2, 0.0}, 0.0});
    const std::vector<CellIndex> stands{{75, 65}, {0, 0}, {3, 60}, {149, 129}, {146, 2}, {70, 127}, {40, 6}};
    for (const CellIndex& c : stands) {
      EXPECT_EQ(planner.visibleUnknown(map.cellToWorld(c)),
                visibleUnknownReference(planner.frontierMap(), c, params.viewpoint.pocket_range_m))
          << "trial " << trial << " stand " << c.x << "," << c.y;
    }
  }
}

TEST(GvdtgPlannerTest, StandPointIsTheNearestPassableCellOfTheDisk) {
  // Random cluttered maps: for nodes at random cells (in walls, in the inflation band, in the
  // open) and radii, standPoint() equals a scan of the whole disk for the passable cell of
  // least squared offset, the first in row-major order among ties.
  std::mt19937 rng(17);
  std::size_t moved = 0, none = 0;
  for (int trial = 0; trial < 4; ++trial) {
    OccupancyGrid map = room(90, 70, 1000);
    std::uniform_int_distribution<int> cx(1, 88), cy(1, 68);
    for (int k = 0; k < 60; ++k) {  // wall blocks
      const int x0 = cx(rng), y0 = cy(rng), w = 1 + static_cast<int>(rng() % 8), h = 1 + static_cast<int>(rng() % 8);
      for (int y = y0; y < std::min(y0 + h, 69); ++y)
        for (int x = x0; x < std::min(x0 + w, 89); ++x) map(x, y) = CellState::Occupied;
    }
    GvdtgPlanner planner{GvdtgParams{}};
    planner.plan({map, Pose2{map.cellToWorld({45, 35}).x, map.cellToWorld({45, 35}).y, 0.0}, 0.0});
    const OccupancyGrid& work = planner.workingMap();
    for (int q = 0; q < 150; ++q) {
      GvdNode n;
      n.cell = {cx(rng), cy(rng)};
      n.position = work.cellToWorld(n.cell);
      n.radius_m = 0.05 * static_cast<double>(rng() % 40);
      std::optional<Point2> want;
      if (planner.oracle().passable(n.position)) {
        want = n.position;
      } else {
        const int r = static_cast<int>(std::ceil(std::min(n.radius_m, 1.5) / work.resolution()));
        int best = std::numeric_limits<int>::max();
        for (int dy = -r; dy <= r; ++dy) {
          for (int dx = -r; dx <= r; ++dx) {
            const CellIndex c{n.cell.x + dx, n.cell.y + dy};
            const int d2 = dx * dx + dy * dy;
            if (d2 > r * r || d2 >= best || !work.inBounds(c) || !planner.oracle().passable(work.cellToWorld(c)))
              continue;
            best = d2;
            want = work.cellToWorld(c);
          }
        }
        (want ? moved : none) += 1;
      }
      EXPECT_EQ(planner.standPoint(n), want) << "trial " << trial << " cell " << n.cell.x << "," << n.cell.y;
    }
  }
  EXPECT_GT(moved, 50u);
  EXPECT_GT(none, 5u);
}

TEST(GvdtgPlannerTest, VisibleUnknownNeverExceedsTheUnknownInRangeOnRandomMaps) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    OccupancyGrid map = room(60, 60, 1000);
    std::uniform_int_distribution<int> cell(2, 57), kind(0, 9);
    for (int k = 0; k < 900; ++k) {
      const int x = cell(rng), y = cell(rng), t = kind(rng);
      map(x, y) = t < 3 ? CellState::Unknown : t < 4 ? CellState::Occupied : CellState::Free;
    }
    const CellIndex c{30, 30};
    map(c.x, c.y) = CellState::Free;
    GvdtgParams params;
    params.viewpoint.pocket_range_m = 1.0;
    GvdtgPlanner planner(params);
    planner.plan({map, Pose2{map.cellToWorld(c).x, map.cellToWorld(c).y, 0.0}, 0.0});
    const double v = planner.visibleUnknown(map.cellToWorld(c));
    std::size_t in_range = 0;  // Unknown cells whose centre is within range + one cell diagonal
    for (int y = 0; y < 60; ++y) {
      for (int x = 0; x < 60; ++x) {
        if (map.isUnknown(x, y) && std::hypot(x - c.x, y - c.y) <= 20.0 + 1.5) ++in_range;
      }
    }
    EXPECT_LE(v, static_cast<double>(in_range) * 0.0025 + 1e-12) << "trial " << trial;
    // Ring the stand cell with Occupied cells, Free inside: nothing is visible any more.
    for (int dy = -2; dy <= 2; ++dy) {
      for (int dx = -2; dx <= 2; ++dx) {
        map(c.x + dx, c.y + dy) = std::max(std::abs(dx), std::abs(dy)) == 2 ? CellState::Occupied : CellState::Free;
      }
    }
    GvdtgPlanner ringed(params);
    ringed.plan({map, Pose2{map.cellToWorld(c).x, map.cellToWorld(c).y, 0.0}, 0.0});
    EXPECT_EQ(ringed.visibleUnknown(map.cellToWorld(c)), 0.0) << "trial " << trial;
  }
}

TEST(GvdtgPlannerTest, VisibleUnknownCacheFollowsTheMap) {
  // One planner answers visibleUnknown() at fixed stand points from its cache between plan()
  // calls that change random patches of the map (near the stand points and far from them); a
  // fresh planner on the same map computes every answer anew. They must agree after each change.
  std::mt19937 rng(5);
  OccupancyGrid map = room(120, 120, 1000);
  std::uniform_int_distribution<int> cell(2, 117), kind(0, 9), side(1, 6);
  for (int k = 0; k < 3000; ++k) {
    const int t = kind(rng);
    map(cell(rng), cell(rng)) = t < 4 ? CellState::Unknown : t < 5 ? CellState::Occupied : CellState::Free;
  }
  const std::vector<CellIndex> stands{{30, 30}, {60, 60}, {90, 40}, {40, 95}};
  for (const CellIndex& c : stands) map(c.x, c.y) = CellState::Free;
  GvdtgParams params;
  params.viewpoint.pocket_range_m = 1.5;
  GvdtgPlanner cached(params);
  const Pose2 robot{map.cellToWorld({60, 60}).x, map.cellToWorld({60, 60}).y, 0.0};
  int changed_answers = 0;
  std::vector<double> before;
  for (int step = 0; step < 25; ++step) {
    if (step > 0) {  // one random patch, then every answer again
      const int x0 = cell(rng), y0 = cell(rng), w = side(rng), h = side(rng), t = kind(rng);
      for (int y = y0; y < std::min(y0 + h, 118); ++y) {
        for (int x = x0; x < std::min(x0 + w, 118); ++x) {
          if (std::find(stands.begin(), stands.end(), CellIndex{x, y}) != stands.end()) continue;
          map(x, y) = t < 5 ? CellState::Unknown : t < 7 ? CellState::Occupied : CellState::Free;
        }
      }
    }
    cached.plan({map, robot, static_cast<double>(step)});
    GvdtgPlanner fresh(params);
    fresh.plan({map, robot, 0.0});
    std::vector<double> now;
    for (const CellIndex& c : stands) {
      const double v = cached.visibleUnknown(map.cellToWorld(c));
      EXPECT_EQ(v, fresh.visibleUnknown(map.cellToWorld(c))) << "step " << step << " stand " << c.x << "," << c.y;
      now.push_back(v);
    }
    if (!before.empty()) changed_answers += now != before;
    before = now;
  }
  EXPECT_GT(changed_answers, 0) << "no patch reached a stand point's rays: the test checks nothing";
}

// A free w x h world (0.05 m cells) with `boxes` random obstacle boxes of 2..max_side cells a side.
OccupancyGrid boxWorld(std::mt19937& rng, int w, int h, int boxes, int max_side) {
  OccupancyGrid g(w, h, 0.05, {}, CellState::Free);
  std::uniform_int_distribution<int> cx(4, w - 5), cy(4, h - 5), side(2, max_side);
  for (int k = 0; k < boxes; ++k) {
    const int x0 = cx(rng), y0 = cy(rng), bw = side(rng), bh = side(rng);
    for (int y = y0; y < std::min(y0 + bh, h); ++y) {
      for (int x = x0; x < std::min(x0 + bw, w); ++x) g(x, y) = CellState::Occupied;
    }
  }
  return g;
}

// nearestNodes() keeps its answers between plan() calls; after every call each frontier's answer
// must equal the index's own 12-NN answer now, while the map is revealed around a moving robot
// and random patches flicker (nodes are added and removed near and far from the stand points).
// The frontier nodes (tested again only near the change), the stand points and nearest nodes
// kept between cycles equal fresh answers after every plan().
TEST(GvdtgPlannerTest, KeptFrontiersStandPointsAndNearestNodesEqualFreshAnswers) {
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    std::mt19937 rng(seed);
    const OccupancyGrid truth = boxWorld(rng, 200, 160, 40, 9);
    std::uniform_int_distribution<int> cx(4, 195), cy(4, 155), step(-8, 8), coin(0, 3);
    OccupancyGrid known(truth.width(), truth.height(), truth.resolution());
    GvdtgPlanner planner({}, seed);
    int rx = 100, ry = 80, checked = 0;
    std::size_t frontiers = 0, reaching_checked = 0;
    for (int cycle = 0; cycle < 30; ++cycle) {
      rx = std::clamp(rx + step(rng), 10, 189);
      ry = std::clamp(ry + step(rng), 10, 149);
      for (int y = ry - 30; y <= ry + 30; ++y) {
        for (int x = rx - 30; x <= rx + 30; ++x) {
          if (known.inBounds(x, y) && (x - rx) * (x - rx) + (y - ry) * (y - ry) <= 900) known(x, y) = truth(x, y);
        }
      }
      for (int k = 0; k < (cycle % 2 == 0 ? 6 : 0);
           ++k) {  // flicker anywhere in the known part (odd cycles: only the scan)
        const int x = cx(rng), y = cy(rng);
        if (known(x, y) != CellState::Unknown) known(x, y) = coin(rng) == 0 ? CellState::Occupied : CellState::Free;
      }
      known(rx, ry) = CellState::Free;
      const Point2 robot = known.cellToWorld({rx, ry});
      planner.plan({known, Pose2{robot.x, robot.y, 0.0}, static_cast<double>(cycle)});
      frontier::MorphologicalDetector fresh(planner.params().frontier);
      ASSERT_EQ(planner.frontierDetector().frontiers(), fresh.update(planner.frontierMap(), planner.sampler().nodes(),
                                                                     diff(OccupancyGrid{}, planner.frontierMap())))
          << "seed " << seed << " cycle " << cycle;
      frontiers += planner.frontierDetector().frontiers().size();
      // Every node whose crop meets a random box is among nodesReaching(box).
      for (int q = 0; q < 20; ++q) {
        const int x0 = cx(rng), y0 = cy(rng);
        const CellRect box{x0, y0, x0 + 1 + static_cast<int>(rng() % 30), y0 + 1 + static_cast<int>(rng() % 30)};
        std::set<int> reaching;
        for (const GvdNode* n : planner.nodesReaching(box)) reaching.insert(n->id);
        for (const GvdNode& n : planner.sampler().nodes()) {
          const int r = static_cast<int>(std::ceil(n.radius_m / known.resolution())) +
                        planner.params().frontier.crop_margin_cells;
          const CellRect crop{n.cell.x - r, n.cell.y - r, n.cell.x + r + 1, n.cell.y + r + 1};
          if (crop.intersected(box).empty()) continue;
          ASSERT_TRUE(reaching.count(n.id)) << "seed " << seed << " cycle " << cycle << " node " << n.id;
          ++reaching_checked;
        }
      }
      for (const int id : planner.frontierDetector().frontiers()) {
        const GvdNode* n = planner.sampler().node(id);
        ASSERT_NE(n, nullptr);
        const std::optional<Point2> stand = planner.standPoint(*n);
        ASSERT_EQ(planner.standPoint(*n, true), stand) << "seed " << seed << " cycle " << cycle << " node " << id;
        if (!stand) continue;
        std::vector<topology::Neighbour> near;
        planner.clusters().index().kNearest(*stand, 12, near);
        std::vector<int> ids;
        for (const auto& nb : near) ids.push_back(nb.id);
        ASSERT_EQ(planner.nearestNodes(*stand), ids) << "seed " << seed << " cycle " << cycle << " node " << id;
        ++checked;
      }
    }
    EXPECT_GT(checked, 100) << "seed " << seed;
    EXPECT_GT(frontiers, 100u) << "seed " << seed;
    EXPECT_GT(reaching_checked, 300u) << "seed " << seed;
  }
}

// uncoveredFrontierStands() keeps each grid frontier group's verdict while the group and the
// covering nodes near it stay; after every plan() the kept answer must equal a recomputation.
TEST(GvdtgPlannerTest, KeptUncoveredStandsEqualARecomputation) {
  std::size_t stands = 0;
  for (std::uint32_t seed = 4; seed <= 6; ++seed) {
    std::mt19937 rng(seed);
    const OccupancyGrid truth = boxWorld(rng, 220, 160, 45, 12);
    std::uniform_int_distribution<int> step(-10, 10), coin(0, 3);
    OccupancyGrid known(truth.width(), truth.height(), truth.resolution());
    GvdtgParams params;
    params.explorer.uncovered_frontiers = true;
    params.explorer.uncovered_min_frontier_m = 0.1;
    params.frontier.min_overlap_pixels = 40;   // fewer GVD frontiers: many groups uncovered, and
    params.frontier.max_obstacle_ratio = 0.3;  // groups change verdict as frontier nodes come and go
    GvdtgPlanner planner(params, seed);
    int rx = 110, ry = 80;
    for (int cycle = 0; cycle < 30; ++cycle) {
      rx = std::clamp(rx + step(rng), 10, 209);
      ry = std::clamp(ry + step(rng), 10, 149);
      for (int y = ry - 35; y <= ry + 35; ++y) {
        for (int x = rx - 35; x <= rx + 35; ++x) {
          if (known.inBounds(x, y) && (x - rx) * (x - rx) + (y - ry) * (y - ry) <= 35 * 35 && coin(rng) != 0) {
            known(x, y) = truth(x, y);  // ragged scans: many small frontier groups
          }
        }
      }
      known(rx, ry) = CellState::Free;
      const Point2 robot = known.cellToWorld({rx, ry});
      planner.plan({known, Pose2{robot.x, robot.y, 0.0}, static_cast<double>(cycle)});
      const std::vector<int>& ids = planner.frontierDetector().frontiers();
      const std::vector<Point2> kept = planner.uncoveredFrontierStands(ids);
      ASSERT_EQ(kept, planner.uncoveredFrontierStands(ids, false)) << "seed " << seed << " cycle " << cycle;
      stands += kept.size();
    }
  }
  EXPECT_GT(stands, 50u);  // the groups were not all covered: the stand search ran
}

TEST(GvdtgPlannerTest, PocketsRankBehindOpenings) {
  // A known 10 m x 7 m room whose right part (x >= 8 m) is Unknown, with an 8 x 8 cell Unknown
  // pocket in open floor 2 m from the robot. The paper's cost takes the near pocket first; with
  // deferred pockets (it sees 0.16 m^2 of Unknown, the opening several m^2) the opening comes first,
  // and once the opening is explored the pocket is the target again.
  OccupancyGrid map = room(200, 140, 160);
  for (int y = 66; y < 74; ++y) {
    for (int x = 58; x < 66; ++x) map(x, y) = CellState::Unknown;
  }
  const Pose2 robot{1.0, 3.5, 0.0};
  auto goal = [&](const OccupancyGrid& m, double pocket_gain) {
    GvdtgParams params;
    params.viewpoint.pocket_gain_m2 = pocket_gain;
    GvdtgPlanner planner(params);
    const Plan p = planner.plan({m, robot, 0.0});
    EXPECT_EQ(p.status, PlanStatus::Goal) << p.reason;
    return p.goal;
  };
  const Point2 pocket = map.cellToWorld({62, 70});
  EXPECT_LT(distance(goal(map, 0.0), pocket), 1.0) << "the paper's cost: the near pocket first";
  const Point2 deferred = goal(map, 4.0);
  EXPECT_GT(deferred.x, 5.5) << "deferred: the opening (x = 8 m) first, not (" << deferred.x << ", " << deferred.y
                             << ")";
  OccupancyGrid explored = room(200, 140, 1000);  // the opening explored: only the pocket is left
  for (int y = 66; y < 74; ++y) {
    for (int x = 58; x < 66; ++x) explored(x, y) = CellState::Unknown;
  }
  EXPECT_LT(distance(goal(explored, 4.0), pocket), 1.0) << "a pocket alone is not deferred";
}

TEST(GvdtgPlannerTest, SameSeedSamePlans) {
  const OccupancyGrid a = room(120, 80, 60);
  const OccupancyGrid b = room(120, 80, 80);
  auto run = [&] {
    GvdtgPlanner planner({}, 7);
    std::vector<Point2> goals;
    goals.push_back(planner.plan({a, Pose2{1.0, 2.0, 0.0}, 0.0}).goal);
    goals.push_back(planner.plan({b, Pose2{1.5, 2.0, 0.3}, 1.0}).goal);
    return goals;
  };
  EXPECT_EQ(run(), run());
}

// Without the map-sized debug layers a planner plans the same; the layers stay empty and their
// sizes are still reported.
TEST(GvdtgPlannerTest, PlansWithoutDebugLayersEqualPlansWithThem) {
  const OccupancyGrid a = room(120, 80, 60);
  const OccupancyGrid b = room(120, 80, 80);
  GvdtgPlanner with({}, 7), without({}, 7);
  for (const auto& [map, robot] : {std::pair{&a, Pose2{1.0, 2.0, 0.0}}, std::pair{&b, Pose2{1.5, 2.0, 0.3}}}) {
    const Plan p = with.plan({*map, robot, 0.0});
    const Plan q = without.plan({*map, robot, 0.0, std::nullopt, false});
    EXPECT_EQ(p.status, q.status);
    EXPECT_EQ(p.goal, q.goal);
    EXPECT_EQ(p.path, q.path);
    EXPECT_EQ(p.debug.frontiers, q.debug.frontiers);
    ASSERT_FALSE(circles(p, "gvd_nodes").empty());
    ASSERT_FALSE(lines(p, "edges").empty());
    EXPECT_EQ(p.debug.count("gvd_nodes"), circles(p, "gvd_nodes").size());
    EXPECT_EQ(p.debug.count("topo_nodes"), circles(p, "topo_nodes").size());
    EXPECT_TRUE(circles(q, "gvd_nodes").empty() && circles(q, "topo_nodes").empty() && lines(q, "edges").empty());
    EXPECT_EQ(q.debug.count("gvd_nodes"), circles(p, "gvd_nodes").size());
    EXPECT_EQ(q.debug.count("topo_nodes"), circles(p, "topo_nodes").size());
  }
}

TEST(GvdtgPlannerTest, RandomMapsKeepInvariants) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 25; ++trial) {
    OccupancyGrid map = room(90, 70, 90);
    std::uniform_int_distribution<int> x(4, 85), y(4, 65), len(3, 20), st(0, 2);
    for (int k = 0; k < 12; ++k) {  // random wall segments and unknown blobs
      const int x0 = x(rng), y0 = y(rng), l = len(rng);
      const CellState s = st(rng) == 0 ? CellState::Unknown : CellState::Occupied;
      for (int i = 0; i < l; ++i) {
        if (k % 2)
          map.set({std::min(x0 + i, 87), y0}, s);
        else
          map.set({x0, std::min(y0 + i, 67)}, s);
      }
    }
    for (int yy = 2; yy < 68; ++yy)
      for (int xx = 60; xx < 88; ++xx) map(xx, yy) = CellState::Unknown;
    // Start on a free cell with room for the robot.
    const auto blocked = inflate(map, 0.15, true);
    Pose2 robot;
    bool found = false;
    for (int yy = 3; yy < 67 && !found; ++yy)
      for (int xx = 3; xx < 58 && !found; ++xx)
        if (!blocked[map.index(xx, yy)]) {
          robot = {map.cellToWorld(xx, yy).x, map.cellToWorld(xx, yy).y, 0.0};
          found = true;
        }
    ASSERT_TRUE(found);
    GvdtgPlanner planner;
    const Plan p = planner.plan({map, robot, 0.0});
    // The stages work on the denoised map (unknown cells with > 3 free neighbours in 5×5 become
    // free; occupied cells never change): node centres, goals and paths are free there.
    const OccupancyGrid& work = planner.workingMap();
    for (std::size_t i = 0; i < map.size(); ++i) {
      if (map[i] == CellState::Occupied) {
        ASSERT_EQ(work[i], CellState::Occupied);
      }
    }
    for (const auto& n : circles(p, "gvd_nodes")) {
      const CellIndex c = work.worldToCell({n.x, n.y});
      ASSERT_EQ(work.get(c.x, c.y), CellState::Free) << "trial " << trial;
    }
    if (p.status == PlanStatus::Goal) {
      const CellIndex g = work.worldToCell(p.goal);
      ASSERT_EQ(work.get(g.x, g.y), CellState::Free) << "trial " << trial;
      expectPathClear(work, p.path, 0.105);
    } else {
      ASSERT_EQ(p.status, PlanStatus::Stuck) << "trial " << trial << ": " << p.reason;  // unknown remains
    }
  }
}

TEST(GvdtgPlannerTest, FactoryBuildsEveryPlannerAndRejectsUnknownNames) {
  for (const auto& name : plannerNames()) {
    auto p = makePlanner(name, {});
    ASSERT_TRUE(p);
    EXPECT_EQ(p->name(), name);
  }
  try {
    makePlanner("rrt", {});
    FAIL();
  } catch (const InvalidParamsError& e) {
    EXPECT_NE(std::string(e.what()).find("nearest-frontier"), std::string::npos);
  }
  GvdtgParams bad;
  bad.viewpoint.alpha = -1.0;
  EXPECT_THROW(GvdtgPlanner{bad}, InvalidParamsError);
}

// A 4 m x 5 m room (cells x 2..79) whose top-left corner (x 2..49, y 55..97) is unknown, and a
// 0.75 m door (x 80..81, y 30..44) into a second room known for its first metre.
OccupancyGrid roomBesideADoor() {
  OccupancyGrid map = room(200, 100, 100);
  wallWithDoor(map, 80, 30, 45);
  fill(map, {2, 55, 50, 98}, CellState::Unknown);
  return map;
}

TEST(GvdtgPlannerTest, ABlacklistedGoalCarriesItsReasonInTheDebugOutput) {
  const OccupancyGrid map = roomBesideADoor();
  const Pose2 robot{3.5, 1.85, 0.0};
  GvdtgPlanner planner;
  const Plan first = planner.plan({map, robot, 0.0});
  ASSERT_EQ(first.status, PlanStatus::Goal) << first.reason;
  EXPECT_TRUE(first.debug.blacklisted.empty());
  EXPECT_TRUE(first.debug.blacklisted_why.empty());
  planner.reportFailure(first.goal, "path blocked");
  planner.plan({map, robot, 1.0});
  planner.reportFailure(first.goal, "path blocked");  // max_failures = 2: blacklisted now, at t = 1 s
  const Plan after = planner.plan({map, robot, 2.0});
  ASSERT_EQ(after.debug.blacklisted.size(), 1u);
  ASSERT_EQ(after.debug.blacklisted_why.size(), 1u);
  EXPECT_LT(distance(after.debug.blacklisted[0], first.goal), 1e-9);
  EXPECT_EQ(after.debug.blacklisted_why[0], "blacklisted at 1 s: path blocked (2 failures)");
}

TEST(GvdtgPlannerTest, TheRegionsLayerHoldsEachRegionsOutline) {
  const OccupancyGrid map = roomBesideADoor();
  GvdtgPlanner planner;
  const Plan p = planner.plan({map, Pose2{3.5, 1.85, 0.0}, 0.0});
  const topology::RegionMap regions = planner.regions();
  const auto& outlines = lines(p, "regions");
  ASSERT_GE(regions.regions().size(), 2u);  // the two rooms at least
  ASSERT_EQ(outlines.size(), regions.regions().size());
  for (std::size_t i = 0; i < outlines.size(); ++i) {
    ASSERT_EQ(outlines[i].size(), regions.regions()[i].outline.size());
    EXPECT_LT(distance(outlines[i].front(), outlines[i].back()), 1e-12);
  }
  PlanRequest without{map, Pose2{3.5, 1.85, 0.0}, 1.0};
  without.debug_layers = false;
  EXPECT_TRUE(lines(planner.plan(without), "regions").empty());
}

}  // namespace
}  // namespace gvdtg::planner
