// SPDX-License-Identifier: BSD-3-Clause
// The fault models on handmade grids, each answer worked out by hand in the comments.
#include "gvdtg/sim/faults.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "gvdtg/common/error.hpp"
#include "gvdtg/sim/episode.hpp"
#include "gvdtg/sim/world.hpp"
#include "sim/test_worlds.hpp"

namespace gvdtg::sim {
namespace {

TEST(Faults, NamesParseAndUnknownOnesAreNamed) {
  EXPECT_EQ(parseFaults(""), 0u);
  EXPECT_EQ(parseFaults("movers"), static_cast<unsigned>(Fault::Movers));
  EXPECT_EQ(parseFaults("doors,dropouts"),
            static_cast<unsigned>(Fault::Doors) | static_cast<unsigned>(Fault::Dropouts));
  EXPECT_EQ(parseFaults("all"), kAllFaults);
  EXPECT_EQ(faultNames(kAllFaults), "dropouts,slow-maps,movers,doors,pose-drift");
  EXPECT_EQ(parseFaults("pose-drift"), static_cast<unsigned>(Fault::PoseDrift));
  try {
    parseFaults("movers,ghosts");
    FAIL() << "ghosts accepted";
  } catch (const InvalidParamsError& e) {
    EXPECT_NE(std::string(e.what()).find("'ghosts'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("slow-maps"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parseFaults("movers,"), InvalidParamsError);  // an empty name is no class
}

TEST(Faults, OutOfRangeParametersAreNamed) {
  auto expectBad = [](FaultParams p, const char* field) {
    try {
      p.validate();
      FAIL() << field << " accepted";
    } catch (const InvalidParamsError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  FaultParams p;
  p.validate();
  FaultParams b = p;
  b.mover_radius_m = 0.0;
  expectBad(b, "faults.mover_radius_m");
  b = p;
  b.mover_speed_max_mps = 0.4;  // below the 0.5 minimum
  expectBad(b, "faults.mover_speed_max_mps");
  b = p;
  b.spurious_probability = 1.5;
  expectBad(b, "faults.spurious_probability");
  b = p;
  b.door_share = -0.1;
  expectBad(b, "faults.door_share");
  b = p;
  b.glass_min_incidence_rad = 2.0;
  expectBad(b, "faults.glass_min_incidence_rad");
  b = p;
  b.drift_correction_period_s = 0.0;
  expectBad(b, "faults.drift_correction_period_s");
  b = p;
  b.drift_jump_m = 3.0;
  expectBad(b, "faults.drift_jump_m");
  b = p;
  b.drift_heading_rad_per_sqrt_m = -0.1;
  expectBad(b, "faults.drift_heading_rad_per_sqrt_m");
  b = p;
  b.enabled = "doors,rain";
  expectBad(b, "rain");
}

TEST(Faults, EachClassHasItsOwnReproducibleStream) {
  FaultRng a = FaultRng::forFault(7, Fault::Movers);
  FaultRng b = FaultRng::forFault(7, Fault::Movers);
  FaultRng c = FaultRng::forFault(7, Fault::Doors);
  FaultRng d = FaultRng::forFault(8, Fault::Movers);
  const std::uint64_t x = a.next();
  EXPECT_EQ(x, b.next());
  EXPECT_NE(x, c.next());
  EXPECT_NE(x, d.next());
  for (int i = 0; i < 1000; ++i) {
    const double u = a.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
}

// Pose drift with every noise off and no jumps: dead reckoning of the true motion is exact.
TEST(Faults, PoseDriftWithoutNoiseIsDeadReckoningOfTheTrueMotion) {
  FaultParams p;
  p.drift_translation_m_per_sqrt_m = 0.0;
  p.drift_heading_rad_per_sqrt_m = 0.0;
  p.drift_heading_rad_per_sqrt_rad = 0.0;
  p.drift_jump_rate_hz = 0.0;
  Pose2 truth{1.0, 2.0, 0.3};
  PoseDrift drift(p, 1, truth);
  for (int k = 0; k < 500; ++k) {
    const Pose2 next = integrateUnicycle(truth, 0.3, 0.2 * std::sin(0.01 * k), 0.1);
    drift.move(truth, next);
    truth = next;
  }
  EXPECT_NEAR(drift.estimate().x, truth.x, 1e-9);
  EXPECT_NEAR(drift.estimate().y, truth.y, 1e-9);
  EXPECT_NEAR(wrapAngle(drift.estimate().yaw - truth.yaw), 0.0, 1e-9);
}

// Straight 16 m drives of 400 seeds: the forward error's spread is sigma · sqrt(16 m) and the
// heading's sigma_heading · 4; standing still adds nothing.
TEST(Faults, PoseDriftGrowsWithTheSquareRootOfTheDistance) {
  FaultParams p;
  p.drift_jump_rate_hz = 0.0;
  double sum_fwd2 = 0.0, sum_yaw2 = 0.0;
  constexpr int kSeeds = 400;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const Pose2 start{0.0, 0.0, 0.0};
    PoseDrift drift(p, static_cast<std::uint64_t>(seed), start);
    for (int k = 0; k < 100; ++k) drift.move(start, start);
    ASSERT_EQ(drift.estimate().x, 0.0);
    ASSERT_EQ(drift.estimate().yaw, 0.0);
    for (int k = 0; k < 533; ++k) drift.move({0.03 * k, 0.0, 0.0}, {0.03 * (k + 1), 0.0, 0.0});
    sum_fwd2 += std::pow(drift.estimate().x - 0.03 * 533, 2);
    sum_yaw2 += std::pow(drift.estimate().yaw, 2);
  }
  const double root_m = std::sqrt(0.03 * 533);
  EXPECT_NEAR(std::sqrt(sum_fwd2 / kSeeds), p.drift_translation_m_per_sqrt_m * root_m,
              0.15 * p.drift_translation_m_per_sqrt_m * root_m);
  EXPECT_NEAR(std::sqrt(sum_yaw2 / kSeeds), p.drift_heading_rad_per_sqrt_m * root_m,
              0.15 * p.drift_heading_rad_per_sqrt_m * root_m);
}

// Closures every period put the estimate back on the true pose; a jump moves it by the jump.
TEST(Faults, PoseDriftClosuresResetTheEstimateAndJumpsMoveIt) {
  FaultParams p;
  p.drift_correction_period_s = 10.0;
  p.drift_jump_rate_hz = 0.0;
  const Pose2 truth{2.0, 0.0, 0.0};
  PoseDrift drift(p, 5, {0.0, 0.0, 0.0});
  for (int k = 0; k < 200; ++k) drift.move({0.01 * k, 0.0, 0.0}, {0.01 * (k + 1), 0.0, 0.0});
  EXPECT_GT(distance(drift.estimate().position(), truth.position()), 0.0);
  EXPECT_FALSE(drift.update(9.9, truth));
  EXPECT_TRUE(drift.update(10.0, truth));
  EXPECT_EQ(drift.estimate().position(), truth.position());
  EXPECT_FALSE(drift.update(19.9, truth));
  EXPECT_TRUE(drift.update(20.0, truth));
  EXPECT_EQ(drift.corrections(), 2);

  p.drift_jump_rate_hz = 1.0;  // a jump every second on average
  p.drift_correction_period_s = 1000.0;
  PoseDrift jumpy(p, 5, truth);
  int jumps = 0;
  for (int k = 1; k <= 1000; ++k) {
    const Pose2 before = jumpy.estimate();
    jumpy.update(0.1 * k, truth);
    if (jumpy.jumps() == jumps) {
      EXPECT_EQ(jumpy.estimate().position(), before.position());
      continue;
    }
    jumps = jumpy.jumps();
    EXPECT_NEAR(distance(jumpy.estimate().position(), before.position()), p.drift_jump_m, 1e-9);
    EXPECT_NEAR(std::abs(wrapAngle(jumpy.estimate().yaw - before.yaw)), p.drift_jump_rad, 1e-9);
  }
  EXPECT_GT(jumps, 70);  // about 100 in 100 s
  EXPECT_LT(jumps, 130);
}

// 2 m × 2 m box (40 × 40 cells of 5 cm, walls the outer ring); the robot at its centre (1, 1).
// The right wall's inner face is x = 1.95 m, 0.95 m away.
TEST(Faults, GlassReturnsOnlyNearItsNormalAndDisksBlockBeams) {
  const OccupancyGrid g = test::boxWorld(40, 40);
  std::vector<std::uint8_t> glass(g.size(), 0);
  for (int y = 0; y < 40; ++y) glass[g.index(39, y)] = 1;  // the whole right wall
  ScanExtras ex{nullptr, &glass, 0.5};
  bool no_return = false;
  // Head on: incidence 0 < 0.5 rad, the wall answers at 0.95 m.
  EXPECT_NEAR(castRay(g, {1.0, 1.0}, 0.0, 3.5, ex, &no_return), 0.95, 1e-9);
  EXPECT_FALSE(no_return);
  // 0.4 rad off the normal: still a return, at 0.95 / cos 0.4 = 1.03143 m (it meets the wall at
  // y = 1 + 1.03143 · sin 0.4 = 1.40, well inside the right wall).
  EXPECT_NEAR(castRay(g, {1.0, 1.0}, 0.4, 3.5, ex, &no_return), 0.95 / std::cos(0.4), 1e-9);
  EXPECT_FALSE(no_return);
  // 0.6 rad: beyond 0.5, nothing comes back: a reading of the maximum range.
  EXPECT_EQ(castRay(g, {1.0, 1.0}, 0.6, 3.5, ex, &no_return), 3.5);
  EXPECT_TRUE(no_return);
  // The top wall is not glass: 0.95 m up whatever the angle of the right wall.
  EXPECT_NEAR(castRay(g, {1.0, 1.0}, 0.5 * M_PI, 3.5, ex, &no_return), 0.95, 1e-9);

  // A disk of 0.25 m at (1.5, 1) stands in front of the right wall: the beam along +x stops at
  // 1.5 − 0.25 − 1 = 0.25 m; straight up it misses the disk.
  const std::vector<Disk> disks{{{1.5, 1.0}, 0.25}};
  ScanExtras people{&disks, nullptr, 0.0};
  EXPECT_NEAR(castRay(g, {1.0, 1.0}, 0.0, 3.5, people, &no_return), 0.25, 1e-12);
  EXPECT_NEAR(castRay(g, {1.0, 1.0}, 0.5 * M_PI, 3.5, people, &no_return), 0.95, 1e-9);
  // Behind the robot (−x) the disk is no obstacle: the left wall's face at x = 0.05, 0.95 m.
  EXPECT_NEAR(castRay(g, {1.0, 1.0}, M_PI, 3.5, people, &no_return), 0.95, 1e-9);
  // A disk in front of an oblique glass beam gives the return the glass did not.
  const std::vector<Disk> near_glass{{{1.5, 1.0 + 0.5 * std::tan(0.6)}, 0.1}};
  ScanExtras both{&near_glass, &glass, 0.5};
  EXPECT_NEAR(castRay(g, {1.0, 1.0}, 0.6, 3.5, both, &no_return), 0.5 / std::cos(0.6) - 0.1, 1e-9);
  EXPECT_FALSE(no_return);
}

TEST(Faults, GlassPanelsLieOnWallFaces) {
  const OccupancyGrid g = test::boxWorld(40, 40);
  FaultParams p;
  p.glass_panels = 1;
  p.glass_panel_length_m = 0.5;  // half = 5 cells either way of the seed cell
  const std::vector<std::uint8_t> glass = placeGlass(g, p, 3);
  const long n = std::accumulate(glass.begin(), glass.end(), 0L);
  // A wall face here is 38 cells long, so at least one side of the seed cell has 5 more: 6 to 11 cells.
  EXPECT_GE(n, 6);
  EXPECT_LE(n, 11);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x)
      if (glass[g.index(x, y)]) EXPECT_EQ(g(x, y), CellState::Occupied) << x << "," << y;
  EXPECT_EQ(placeGlass(g, p, 3), glass);
}

TEST(Faults, DropoutsLoseAboutTheExpectedShareAndShortReturnsReplaceBeams) {
  FaultParams p;
  p.dropout_rate_hz = 1.0;  // gaps of mean 1 s
  p.dropout_max_s = 2.0;    // losses of mean 1 s
  ScanDropouts d(p, 11);
  int lost = 0, run = 0, longest = 0;
  const int scans = 50000;  // 10 000 s at 5 Hz
  for (int k = 0; k < scans; ++k) {
    if (d.lost(0.2 * k)) {
      ++lost;
      longest = std::max(longest, ++run);
    } else {
      run = 0;
    }
  }
  // Mean loss 1 s; gap max(1 s, Exp(mean 1 s)), of mean 1 + e^-1 = 1.368 s: a share of
  // 1 / 2.368 = 0.422 of the time lost, within 3 points.
  EXPECT_NEAR(static_cast<double>(lost) / scans, 1.0 / (2.0 + std::exp(-1.0)), 0.03);
  EXPECT_LE(longest, 11);  // at most 2 s of scans 0.2 s apart, both ends included

  FaultParams none;
  none.dropout_rate_hz = 0.0;
  ScanDropouts never(none, 11);
  for (int k = 0; k < 1000; ++k) ASSERT_FALSE(never.lost(0.2 * k));

  Scan s;
  s.range_min = 0.12;
  s.range_max = 3.5;
  s.ranges.assign(100, 3.5f);
  s.hit.assign(100, 0);
  s.ranges[0] = 0.05f;  // a reading already below every short return stays
  p.spurious_probability = 1.0;
  p.spurious_max_range_m = 1.0;
  ScanDropouts every(p, 2);
  EXPECT_EQ(every.addSpuriousReturns(s), 99);
  EXPECT_EQ(s.ranges[0], 0.05f);
  for (std::size_t i = 1; i < 100; ++i) {
    EXPECT_GE(s.ranges[i], 0.12f);
    EXPECT_LE(s.ranges[i], 1.0f);
    EXPECT_EQ(s.hit[i], 1);
  }
}

TEST(Faults, ContactCountsOnlyWhenTheRobotHeadsTowardsTheMover) {
  const double r = 0.105;  // robot; the mover 0.25: they touch below 0.355 m between centres
  const Point2 from{0.0, 0.0}, to{0.1, 0.0};
  // Ahead: 0.3 m from `to`, and the move points at it.
  MoverTouch t = moverTouch(from, to, r, {{0.4, 0.0}, 0.25});
  EXPECT_TRUE(t.overlaps && t.towards);
  // Beside and a little ahead: 0.3 m away, the move has +0.1 · 0.1 > 0 along it.
  t = moverTouch(from, to, r, {{0.1, 0.3}, 0.25});
  EXPECT_TRUE(t.overlaps && t.towards);
  // Beside and a little behind: sqrt(0.15² + 0.3²) = 0.335 m, touching, but 0.1 · −0.05 < 0.
  t = moverTouch(from, to, r, {{-0.05, 0.3}, 0.25});
  EXPECT_TRUE(t.overlaps);
  EXPECT_FALSE(t.towards);
  // Behind: 0.4 m from `to`, no contact at all.
  t = moverTouch(from, to, r, {{-0.3, 0.0}, 0.25});
  EXPECT_FALSE(t.overlaps);
  // Standing still never heads anywhere.
  t = moverTouch(from, from, r, {{0.2, 0.0}, 0.25});
  EXPECT_TRUE(t.overlaps);
  EXPECT_FALSE(t.towards);
}

// A corridor 4 m long whose free width is 0.7 m: a 0.25 m disk has its centres on the middle
// 0.2 m band only, so every mover walks it end to end without touching a wall.
TEST(Faults, MoversWalkFreeSpaceAtTheirSpeedAndStartAwayFromTheRobot) {
  OccupancyGrid g = test::boxWorld(82, 16);  // interior 80 × 14 cells = 4 m × 0.7 m
  FaultParams p;
  p.mover_count = 2;
  p.mover_speed_min_mps = 1.0;
  p.mover_speed_max_mps = 1.0;
  p.mover_pause_max_s = 0.0;
  p.mover_start_clear_m = 2.0;
  const Point2 robot{0.3, 0.4};
  Crowd crowd(g, p, 5, robot);
  ASSERT_EQ(crowd.disks().size(), 2u);
  for (const Disk& d : crowd.disks()) EXPECT_GE(distance(d.c, robot), 2.0);
  double walked = 0.0;
  int moving_steps = 0;
  for (int k = 0; k < 600; ++k) {
    const std::vector<Disk> before = crowd.disks();
    crowd.step(0.1, {});
    for (std::size_t i = 0; i < before.size(); ++i) {
      const Disk& d = crowd.disks()[i];
      ASSERT_FALSE(collides(g, d.c, 0.24)) << "mover " << i << " in a wall at step " << k;
      const double step = distance(before[i].c, d.c);
      ASSERT_LE(step, 0.1 + 1e-9);  // 1 m/s for 0.1 s, corners cut no further
      walked += step;
      moving_steps += step > 0.0 ? 1 : 0;
    }
  }
  // Each mover walks most of the minute: well over 10 m each over 60 s at 1 m/s.
  EXPECT_GT(walked, 20.0);
  EXPECT_GT(moving_steps, 600);
  // A blocked way (every position) stops them where they are.
  const std::vector<Disk> before = crowd.disks();
  crowd.step(0.1, [](Point2, double) { return true; });
  for (std::size_t i = 0; i < before.size(); ++i) EXPECT_EQ(crowd.disks()[i].c, before[i].c);
}

// 3 m × 1.5 m, two rooms split by a wall of cells x = 30, 31 with a 0.5 m door at y = 10..19:
// room A x = 1..29 (29 × 28 = 812 cells), the door 2 × 10 = 20, room B x = 32..58 (27 × 28 = 756).
OccupancyGrid twoRooms() {
  OccupancyGrid g = test::boxWorld(60, 30);
  test::fillRect(g, 30, 1, 32, 10, CellState::Occupied);
  test::fillRect(g, 30, 20, 32, 29, CellState::Occupied);
  return g;
}
const DoorSpan kDoor{{1.55, 0.5}, {1.55, 1.0}};  // on the edge between cells 30 and 31

TEST(Faults, DoorCellsAreTheOpeningAcrossTheWall) {
  const OccupancyGrid g = twoRooms();
  const std::vector<std::size_t> cells = doorCells(g, kDoor);
  ASSERT_EQ(cells.size(), 20u);
  for (const std::size_t i : cells) {
    const CellIndex c = g.cellOf(i);
    EXPECT_TRUE(c.x == 30 || c.x == 31) << c.x;
    EXPECT_TRUE(c.y >= 10 && c.y < 20) << c.y;
  }
  // Through cell centres (x = 1.525 m, the middle of cell 30) one cell thick: 10 cells.
  EXPECT_EQ(doorCells(g, {{1.525, 0.5}, {1.525, 1.0}}).size(), 10u);
}

TEST(Faults, DoorClosesAwayFromTheRobotAndOpensAgain) {
  const OccupancyGrid truth = twoRooms();
  FaultParams p;
  p.door_share = 1.0;
  p.door_mean_open_s = 1.0;  // closes within the 100 s horizon but with probability e^-100
  p.door_mean_closed_s = 1.0;
  p.door_keep_clear_m = 0.5;
  DoorSchedule s(truth, {kDoor}, p, 4, 100.0);
  ASSERT_EQ(s.closingDoors(), 1u);
  OccupancyGrid world = truth;
  // The robot in the doorway (the door's centre is (1.55, 0.75)) holds it open.
  const std::vector<Disk> in_door{{{1.55, 0.75}, 0.105}};
  for (int k = 0; k < 1000; ++k) ASSERT_FALSE(s.update(0.1 * k, world, in_door));
  EXPECT_EQ(s.closings(), 0);
  // 1.5 m away (beyond 0.25 + 0.105 + 0.5) it closes at once: every door cell Occupied.
  const std::vector<Disk> away{{{0.5, 0.75}, 0.105}};
  EXPECT_TRUE(s.update(100.0, world, away));
  EXPECT_EQ(s.closings(), 1);
  for (const std::size_t i : doorCells(truth, kDoor)) EXPECT_EQ(world[i], CellState::Occupied);
  // It opens within a few mean closed intervals, restoring the truth exactly.
  bool opened = false;
  for (int k = 1; k <= 400 && !opened; ++k) opened = s.update(100.0 + 0.1 * k, world, away) && world == truth;
  EXPECT_TRUE(opened);
  // Nothing closes when no door is drawn to.
  p.door_share = 0.0;
  EXPECT_EQ(DoorSchedule(truth, {kDoor}, p, 4, 100.0).closingDoors(), 0u);
}

// Ends at the first plan, so only the coverage target is looked at.
class DonePlanner : public ExplorationPlanner {
 public:
  std::string_view name() const override { return "done"; }
  Plan plan(const PlanRequest&) override {
    Plan p;
    p.status = PlanStatus::Done;
    return p;
  }
  void reset() override {}
};

TEST(Faults, CoverageTargetCountsOnlyWhatAClosedDoorLeavesReachable) {
  const OccupancyGrid gt = twoRooms();
  SimParams sp;
  sp.episode.time_limit_s = 100.0;
  DonePlanner planner;
  // The robot disk reaches every free cell of a rectangular room but its four corner cells: the
  // nearest passable centre is the third cell from each wall (0.175 m in), whose disk covers the
  // first two cells along a wall but leaves the corner cell, 0.075·√2 = 0.106 m > 0.105 m off.
  // Both rooms and the doorway: 812 + 20 + 756 − 8 = 1580.
  EXPECT_EQ(runEpisode(gt, {0.75, 0.75, 0.0}, planner, sp).metrics.reachable_free_cells, 1580u);
  sp.faults.enabled = "doors";
  sp.faults.door_share = 1.0;
  sp.faults.door_mean_open_s = 1.0;
  // No doors given: nothing closes.
  EXPECT_EQ(runEpisode(gt, {0.75, 0.75, 0.0}, planner, sp).metrics.reachable_free_cells, 1580u);
  // The door closes within the time limit: room A alone, 812 − 4 corners (the door's jambs are
  // convex corners, which the disk covers).
  const EpisodeResult r = runEpisode(gt, {0.75, 0.75, 0.0}, planner, sp, {}, {}, {}, EpisodeWorld{{kDoor}});
  EXPECT_EQ(r.metrics.reachable_free_cells, 808u);
  EXPECT_EQ(r.metrics.faults, "doors");
}

class StuckPlanner : public ExplorationPlanner {
 public:
  std::string_view name() const override { return "stuck"; }
  Plan plan(const PlanRequest&) override {
    ++calls;
    Plan p;
    p.status = PlanStatus::Stuck;
    return p;
  }
  void reset() override {}
  int calls = 0;
};

TEST(Faults, StuckWaitAsksAgainEveryPeriodBeforeEnding) {
  const OccupancyGrid gt = test::boxWorld(40, 40);
  SimParams sp;
  sp.episode.stuck_wait_s = 5.0;
  StuckPlanner planner;
  // Stuck at t = 0, asked again at 1, 2, 3, 4 s; at 5 s it has been Stuck for 5 s: 6 calls.
  const EpisodeResult r = runEpisode(gt, {1.0, 1.0, 0.0}, planner, sp);
  EXPECT_EQ(r.metrics.end_reason, EndReason::Stuck);
  EXPECT_EQ(planner.calls, 6);
  EXPECT_DOUBLE_EQ(r.metrics.exploration_time_s, 5.0);
  EXPECT_EQ(r.metrics.distance_m, 0.0);
}

// Drives to a fixed goal and back, recording the map it was given at each call.
class RecordingPlanner : public ExplorationPlanner {
 public:
  std::string_view name() const override { return "recording"; }
  Plan plan(const PlanRequest& req) override {
    known.emplace_back(req.time_s, req.map.size() - req.map.count(CellState::Unknown));
    Plan p;
    p.status = PlanStatus::Goal;
    p.goal = (calls++ / 20) % 2 == 0 ? Point2{3.0, 2.0} : Point2{1.0, 2.0};
    p.path = {req.robot.position(), p.goal};
    return p;
  }
  void reset() override {}
  std::vector<std::pair<double, std::size_t>> known;  // (t, cells known in the map it was given)
  int calls = 0;
};

TEST(Faults, SlowMapsHandThePlannerTheMapOnlyEveryPeriod) {
  const OccupancyGrid gt = test::boxWorld(80, 80);
  SimParams sp;
  sp.episode.time_limit_s = 30.0;
  sp.faults.enabled = "slow-maps";
  sp.faults.map_period_s = 5.0;
  RecordingPlanner planner;
  const EpisodeResult r = runEpisode(gt, {1.0, 2.0, 0.0}, planner, sp);
  ASSERT_GT(planner.known.size(), 10u);
  // Calls at 1 s steps (and when a goal is reached): all in [5j, 5j + 5) see the map of 5j.
  for (const auto& [t, n] : planner.known) {
    const double refresh = 5.0 * std::floor(t / 5.0 + 1e-9);
    for (const auto& [t2, n2] : planner.known) {
      if (t2 >= refresh - 1e-9 && t2 < refresh + 5.0 - 1e-9) EXPECT_EQ(n, n2) << "t " << t << " and " << t2;
    }
  }
  // The robot drove (the follower sees the live map): more than the first scan's view.
  EXPECT_GT(planner.known.back().second, planner.known.front().second);
  EXPECT_EQ(r.metrics.faults, "slow-maps");
}

TEST(Faults, MoversAndDropoutsRunsAreReproducibleAndGoOnAfterContacts) {
  const OccupancyGrid gt = test::boxWorld(80, 80);  // 4 m × 4 m
  SimParams sp;
  sp.episode.time_limit_s = 120.0;
  sp.episode.coverage_target = 1.0;  // shuttle on for the whole time limit
  sp.faults.enabled = "movers,dropouts";
  sp.faults.mover_count = 6;
  sp.faults.mover_start_clear_m = 1.0;
  sp.faults.dropout_rate_hz = 0.5;
  sp.episode.seed = 3;
  RecordingPlanner a, b;
  const EpisodeResult ra = runEpisode(gt, {1.0, 2.0, 0.0}, a, sp);
  const EpisodeResult rb = runEpisode(gt, {1.0, 2.0, 0.0}, b, sp);
  EXPECT_EQ(ra.metrics.trajectory, rb.metrics.trajectory);
  EXPECT_EQ(ra.metrics.mover_contacts, rb.metrics.mover_contacts);
  EXPECT_EQ(ra.metrics.scans_lost, rb.metrics.scans_lost);
  EXPECT_EQ(ra.metrics.collisions, 0);
  EXPECT_NE(ra.metrics.end_reason, EndReason::Collision);
  EXPECT_GT(ra.metrics.scans_lost, 0);
  EXPECT_GT(ra.metrics.spurious_returns, 0);
  // Six people in 16 m² and a robot shuttling 2 m for two minutes: it heads into someone.
  EXPECT_GT(ra.metrics.mover_contacts, 0);
}

// A shuttle with strong drift and a closure every 5 s: reproducible, no collision (the follower
// acts on the estimate, the robot moves in the true world), and coverage counted from the true
// poses, about that of the same shuttle without drift.
TEST(Faults, PoseDriftRunsAreReproducibleAndCoverageComesFromTheTruePoses) {
  const OccupancyGrid gt = test::boxWorld(200, 80);  // 10 m x 4 m: the shuttle never sees the far end
  SimParams sp;
  sp.episode.time_limit_s = 60.0;
  sp.episode.coverage_target = 1.0;
  sp.faults.enabled = "pose-drift";
  sp.faults.drift_translation_m_per_sqrt_m = 0.03;
  sp.faults.drift_heading_rad_per_sqrt_m = 0.02;
  sp.faults.drift_correction_period_s = 5.0;
  RecordingPlanner a, b;
  const EpisodeResult ra = runEpisode(gt, {1.0, 2.0, 0.0}, a, sp);
  const EpisodeResult rb = runEpisode(gt, {1.0, 2.0, 0.0}, b, sp);
  EXPECT_EQ(ra.metrics.trajectory, rb.metrics.trajectory);
  EXPECT_EQ(ra.metrics.collisions, 0) << ra.metrics.end_detail;
  EXPECT_EQ(ra.metrics.end_reason, EndReason::TimeLimit) << ra.metrics.end_detail;
  EXPECT_EQ(ra.metrics.pose_corrections, 12);  // at 5, 10, ..., 60 s (the step at the limit too)
  EXPECT_GT(ra.metrics.max_pose_error_m, 0.005);
  EXPECT_LT(ra.metrics.max_pose_error_m, 0.2);
  EXPECT_EQ(ra.metrics.faults, "pose-drift");
  EXPECT_GT(ra.metrics.distance_m, 10.0);  // it shuttled

  SimParams plain = sp;
  plain.faults.enabled = "";
  RecordingPlanner c;
  const EpisodeResult rc = runEpisode(gt, {1.0, 2.0, 0.0}, c, plain);
  EXPECT_GT(ra.metrics.coverage, 0.5);
  EXPECT_NEAR(ra.metrics.coverage, rc.metrics.coverage, 0.02);
}

TEST(Faults, NoFaultsLeavesTheRunAsItWas) {
  const OccupancyGrid gt = test::boxWorld(80, 80);
  SimParams sp;
  sp.episode.time_limit_s = 40.0;
  RecordingPlanner a, b;
  const EpisodeResult plain = runEpisode(gt, {1.0, 2.0, 0.0}, a, sp);
  // Parameters of classes that are off change nothing.
  sp.faults.mover_count = 9;
  sp.faults.map_period_s = 1.0;
  sp.faults.spurious_probability = 1.0;
  sp.faults.drift_jump_rate_hz = 1.0;
  const EpisodeResult tuned = runEpisode(gt, {1.0, 2.0, 0.0}, b, sp);
  EXPECT_EQ(plain.metrics.trajectory, tuned.metrics.trajectory);
  EXPECT_TRUE(plain.explored == tuned.explored);
  EXPECT_EQ(plain.metrics.faults, "");
}

}  // namespace
}  // namespace gvdtg::sim
