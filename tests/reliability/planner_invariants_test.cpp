// SPDX-License-Identifier: BSD-3-Clause
// Property tests: thousands of seeded random and adversarial explored maps through the
// GVD-TG planner and the baselines, every cycle checked against the safety and termination
// invariants (docs/RELIABILITY.md, "Invariants").
#include <gtest/gtest.h>

#include <memory>
#include <sstream>
#include <string>

#include "gvdtg/baselines/explore_lite.hpp"
#include "gvdtg/baselines/nearest_frontier.hpp"
#include "gvdtg/planner/gvdtg_planner.hpp"
#include "reliability/adversarial_grids.hpp"

namespace gvdtg::test {
namespace {

constexpr double kRadius = 0.105;   // every planner's default robot_radius_m
constexpr double kNfMargin = 0.05;  // NearestFrontierParams::clearance_margin_m default
constexpr int kCycles = 3;          // planning cycles per scenario (reveal between them)

// GVD-TG's clearance: the oracle's r + res·√2/2, or its grid fallback's r + kNfMargin.
double gvdtgBand(const OccupancyGrid& map) {
  return kRadius + std::max(kNfMargin, map.resolution() * std::sqrt(0.5));
}
constexpr double kBaselineBand = kRadius + kNfMargin;

/// Checks common to every planner: a Goal's goal is a Free cell of `map` and the path ends there
/// and keeps the robot disk clear (robotPathSafe, `band_m` = the planner's clearance).
::testing::AssertionResult goalSafe(const Plan& p, const OccupancyGrid& map, double band_m) {
  if (p.status != PlanStatus::Goal) return ::testing::AssertionSuccess();
  const CellIndex g = map.worldToCell(p.goal);
  if (!map.isFree(g.x, g.y)) {
    return ::testing::AssertionFailure() << "goal (" << p.goal.x << ", " << p.goal.y << ") is "
                                         << toString(map.get(g.x, g.y)) << ", not Free";
  }
  if (p.path.empty()) return ::testing::AssertionFailure() << "Goal plan without a path";
  if (distance(p.path.back(), p.goal) > 1e-9) return ::testing::AssertionFailure() << "path does not end at the goal";
  auto ok = robotPathSafe(map, p.path, kRadius, band_m);
  if (!ok) ok << "\n" << asciiAround(map, p.path.front(), 8, p.path);
  return ok;
}

/// GVD-TG structure: every GVD node and topological centre on a Free cell of the working map,
/// every graph edge keeps the robot disk clear.
::testing::AssertionResult structureSafe(const planner::GvdtgPlanner& pl) {
  const OccupancyGrid& work = pl.workingMap();
  for (const GvdNode& n : pl.sampler().nodes()) {
    if (!work.isFree(n.cell.x, n.cell.y))
      return ::testing::AssertionFailure()
             << "GVD node " << n.id << " on a non-free cell (" << n.cell.x << ", " << n.cell.y << ")";
  }
  for (const topology::TopoNode& t : pl.clusters().topoNodes(false)) {
    const CellIndex c = work.worldToCell(t.position);
    if (!work.isFree(c.x, c.y))
      return ::testing::AssertionFailure()
             << "topological centre " << t.id << " on a non-free cell (" << c.x << ", " << c.y << ")";
  }
  for (const topology::Edge& e : pl.graph().edges()) {
    const auto ok = pathClear(work, e.path, kRadius);
    if (!ok) return ::testing::AssertionFailure() << "edge " << toString(e.kind) << ": " << ok.message();
  }
  return ::testing::AssertionSuccess();
}

/// Done ⇒ no frontier group of at least `min_size_m` on `map`; Stuck ⇒ none of them reachable
/// (FrontierReach with `inflation_m`, checked when the robot's cell is clear of that inflation).
::testing::AssertionResult terminationHonest(const Plan& p, const OccupancyGrid& map, Point2 robot, double min_size_m,
                                             double inflation_m) {
  if (p.status == PlanStatus::Done) {
    const auto groups = frontier::findFrontierGroups(map, min_size_m);
    if (!groups.empty()) {
      return ::testing::AssertionFailure()
             << "Done (" << p.reason << ") but " << groups.size() << " frontier group(s) remain, e.g. at ("
             << groups[0].centroid.x << ", " << groups[0].centroid.y << ")";
    }
  }
  if (p.status == PlanStatus::Stuck) {
    const FrontierReach reach(map, robot, inflation_m);
    const CellIndex f = reach.anyReachableFrontier(min_size_m);
    if (f.x >= 0) {
      return ::testing::AssertionFailure()
             << "Stuck (" << p.reason << ") while frontier cell (" << f.x << ", " << f.y << ") is reachable\n"
             << asciiAround(map, robot, 10, {map.cellToWorld(f)});
    }
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult exploreLiteDoneHonest(const Plan& p, const OccupancyGrid& map, Point2 robot,
                                                 double min_size_m) {
  const CellIndex rc = map.worldToCell(robot);
  if (p.status != PlanStatus::Done || !map.isFree(rc.x, rc.y)) return ::testing::AssertionSuccess();
  // 8-connected without corner cutting over Free cells = 4-connected components.
  const std::vector<int> labels = labelComponents(map, [&](int x, int y) { return map.isFree(x, y); });
  for (const auto& g : frontier::findFrontierGroups(map, min_size_m))
    for (const CellIndex& c : g.cells)
      if (labels[map.index(c)] == labels[map.index(rc)])
        return ::testing::AssertionFailure()
               << "Done but frontier cell (" << c.x << ", " << c.y << ") is in the robot's free component";
  return ::testing::AssertionSuccess();
}

planner::GvdtgParams variedParams(ScenarioGenerator& gen) {
  planner::GvdtgParams p;
  p.explorer.denoise = gen.unit() < 0.7;
  p.explorer.grid_fallback = gen.unit() < 0.7;
  p.gvd.hierarchy = gen.unit() < 0.7;
  p.viewpoint.switching = gen.unit() < 0.7;
  if (gen.unit() < 0.3) p.gvd.r_min_m = 0.0;
  return p;
}

struct Tally {
  int scenarios = 0, goals = 0, done = 0, stuck = 0;
  std::string str() const {
    std::ostringstream o;
    o << scenarios << " scenarios: " << goals << " Goal, " << done << " Done, " << stuck << " Stuck plans";
    return o.str();
  }
  void count(const Plan& p) {
    goals += p.status == PlanStatus::Goal;
    done += p.status == PlanStatus::Done;
    stuck += p.status == PlanStatus::Stuck;
  }
};

// Runs `cycles` planning cycles of `plan_fn` on a scenario: plan, check, jump to the goal, reveal.
template <class PlanFn, class CheckFn>
void runScenario(Scenario s, PlanFn plan_fn, CheckFn check, Tally& tally) {
  for (int k = 0; k < kCycles; ++k) {
    const Plan p = plan_fn(PlanRequest{s.explored, s.robot, 1.0 * k});
    tally.count(p);
    check(p, s.explored, s.robot, k);
    if (::testing::Test::HasFailure()) return;
    if (p.status != PlanStatus::Goal) return;
    s.robot = Pose2{p.goal.x, p.goal.y, s.robot.yaw};
    reveal(s.explored, s.truth, s.robot.position(), 6 + 4 * k);
  }
}

TEST(PlannerInvariants, GvdtgDefaultParamsOnAdversarialGrids) {
  const int n = scaledCount(1200);
  Tally tally;
  for (int i = 0; i < n; ++i) {
    ScenarioGenerator gen(1000 + static_cast<std::uint64_t>(i));
    const Scenario s = gen.make(static_cast<GridKind>(i % kGridKinds));
    SCOPED_TRACE("seed " + std::to_string(1000 + i) + ": " + s.describe());
    planner::GvdtgPlanner pl({}, static_cast<std::uint64_t>(i));
    const planner::ExplorerParams& ex = pl.params().explorer;
    runScenario(
        s, [&](const PlanRequest& r) { return pl.plan(r); },
        [&](const Plan& p, const OccupancyGrid& /*explored*/, const Pose2& robot, int k) {
          SCOPED_TRACE("cycle " + std::to_string(k) + " " + toString(p.status) + ": " + p.reason);
          EXPECT_TRUE(goalSafe(p, pl.workingMap(), gvdtgBand(pl.workingMap())));
          EXPECT_TRUE(structureSafe(pl));
          EXPECT_TRUE(terminationHonest(p, pl.workingMap(), robot.position(), ex.fallback_min_frontier_m,
                                        ex.robot_radius_m + kNfMargin));
        },
        tally);
    ++tally.scenarios;
    if (HasFailure()) break;
  }
  RecordProperty("tally", tally.str());
  // The generator must exercise every outcome, or the invariants above are vacuous.
  EXPECT_GT(tally.goals, n / 8) << tally.str();
  EXPECT_GT(tally.done, n / 50) << tally.str();
  EXPECT_GT(tally.stuck, n / 50) << tally.str();
}

TEST(PlannerInvariants, GvdtgVariedParamsAreSafe) {
  // Without the grid fallback Done/Stuck follow the GVD frontiers alone, so only the safety
  // invariants (goal, path, structure) hold for every variant.
  const int n = scaledCount(800);
  Tally tally;
  for (int i = 0; i < n; ++i) {
    ScenarioGenerator gen(50000 + static_cast<std::uint64_t>(i));
    const Scenario s = gen.make(static_cast<GridKind>(i % kGridKinds));
    const planner::GvdtgParams params = variedParams(gen);
    SCOPED_TRACE("seed " + std::to_string(50000 + i) + ": " + s.describe());
    planner::GvdtgPlanner pl(params, static_cast<std::uint64_t>(i));
    runScenario(
        s, [&](const PlanRequest& r) { return pl.plan(r); },
        [&](const Plan& p, const OccupancyGrid&, const Pose2&, int k) {
          SCOPED_TRACE("cycle " + std::to_string(k) + " " + toString(p.status) + ": " + p.reason);
          EXPECT_TRUE(goalSafe(p, pl.workingMap(), gvdtgBand(pl.workingMap())));
          EXPECT_TRUE(structureSafe(pl));
        },
        tally);
    ++tally.scenarios;
    if (HasFailure()) break;
  }
  RecordProperty("tally", tally.str());
  EXPECT_GT(tally.goals, n / 8) << tally.str();
}

TEST(PlannerInvariants, NearestFrontierOnAdversarialGrids) {
  const int n = scaledCount(1500);
  Tally tally;
  for (int i = 0; i < n; ++i) {
    ScenarioGenerator gen(90000 + static_cast<std::uint64_t>(i));
    const Scenario s = gen.make(static_cast<GridKind>(i % kGridKinds));
    SCOPED_TRACE("seed " + std::to_string(90000 + i) + ": " + s.describe());
    baselines::NearestFrontier pl;
    runScenario(
        s, [&](const PlanRequest& r) { return pl.plan(r); },
        [&](const Plan& p, const OccupancyGrid& map, const Pose2& robot, int k) {
          SCOPED_TRACE("cycle " + std::to_string(k) + " " + toString(p.status) + ": " + p.reason);
          EXPECT_TRUE(goalSafe(p, map, kBaselineBand));
          EXPECT_TRUE(terminationHonest(p, map, robot.position(), pl.params().min_frontier_size_m,
                                        pl.params().robot_radius_m + pl.params().clearance_margin_m));
        },
        tally);
    ++tally.scenarios;
    if (HasFailure()) break;
  }
  RecordProperty("tally", tally.str());
  EXPECT_GT(tally.goals, n / 8) << tally.str();
  EXPECT_GT(tally.stuck, n / 50) << tally.str();
}

TEST(PlannerInvariants, ExploreLiteOnAdversarialGrids) {
  const int n = scaledCount(1500);
  Tally tally;
  for (int i = 0; i < n; ++i) {
    ScenarioGenerator gen(130000 + static_cast<std::uint64_t>(i));
    const Scenario s = gen.make(static_cast<GridKind>(i % kGridKinds));
    SCOPED_TRACE("seed " + std::to_string(130000 + i) + ": " + s.describe());
    baselines::ExploreLite pl;
    runScenario(
        s, [&](const PlanRequest& r) { return pl.plan(r); },
        [&](const Plan& p, const OccupancyGrid& map, const Pose2& robot, int k) {
          SCOPED_TRACE("cycle " + std::to_string(k) + " " + toString(p.status) + ": " + p.reason);
          EXPECT_TRUE(goalSafe(p, map, kBaselineBand));
          // explore_lite searches the robot's 4-connected free component only (its documented
          // semantics): Done ⇒ no frontier group of min size touches that component.
          EXPECT_TRUE(exploreLiteDoneHonest(p, map, robot.position(), pl.params().min_frontier_size_m));
        },
        tally);
    ++tally.scenarios;
    if (HasFailure()) break;
  }
  RecordProperty("tally", tally.str());
  EXPECT_GT(tally.goals, n / 8) << tally.str();
}

}  // namespace
}  // namespace gvdtg::test
