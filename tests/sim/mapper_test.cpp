// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/sim/mapper.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "gvdtg/common/error.hpp"
#include "sim/test_worlds.hpp"

namespace gvdtg::sim {
namespace {

// A one-beam scan along +x from (0.025, 0.025) (centre of cell (0, 0)).
Scan oneBeam(float range, bool hit) {
  Scan s;
  s.pose = {0.025, 0.025, 0.0};
  s.angle_min = 0.0;
  s.angle_step = 0.01;
  s.range_min = 0.12;
  s.range_max = 3.5;
  s.ranges = {range};
  s.hit = {static_cast<std::uint8_t>(hit ? 1 : 0)};
  return s;
}

TEST(LogOddsMapper, HitBeamMarksTraversedFreeAndHitCellOccupied) {
  LogOddsMapper m(10, 1, 0.05, {}, MapperParams{});
  // End point x = 0.235; with the 0.025 m extension the hit cell holds x = 0.26: cell 5.
  const auto changes = m.integrate(oneBeam(0.21f, true));
  for (int x = 0; x <= 4; ++x) EXPECT_EQ(m.map()(x, 0), CellState::Free) << x;
  EXPECT_EQ(m.map()(5, 0), CellState::Occupied);
  for (int x = 6; x < 10; ++x) EXPECT_EQ(m.map()(x, 0), CellState::Unknown) << x;
  ASSERT_EQ(changes.size(), 6u);
  EXPECT_EQ(changes[5].index, 5u);
  EXPECT_EQ(changes[5].before, CellState::Unknown);
  EXPECT_EQ(changes[5].after, CellState::Occupied);
  EXPECT_EQ(m.takeChangedBox(), (CellRect{0, 0, 6, 1}));
  EXPECT_TRUE(m.takeChangedBox().empty());
}

TEST(LogOddsMapper, MaxRangeBeamIsFreeUpToTheRangeAndDroppedBeamDoesNothing) {
  LogOddsMapper m(10, 1, 0.05, {}, MapperParams{});
  m.integrate(oneBeam(0.3f, false));  // end x = 0.325: cells 0..6
  for (int x = 0; x <= 6; ++x) EXPECT_EQ(m.map()(x, 0), CellState::Free) << x;
  for (int x = 7; x < 10; ++x) EXPECT_EQ(m.map()(x, 0), CellState::Unknown) << x;
  EXPECT_EQ(m.map().count(CellState::Occupied), 0u);
  LogOddsMapper m2(10, 1, 0.05, {}, MapperParams{});
  EXPECT_TRUE(m2.integrate(oneBeam(std::numeric_limits<float>::quiet_NaN(), true)).empty());
  EXPECT_EQ(m2.map().count(CellState::Unknown), 10u);
}

// One beam with its hit in cell 4 here and in cell 7 there (the same beam from a
// pose 0.1 m off): assign() takes the other map over, cell by cell and with its log-odds.
TEST(LogOddsMapper, AssignTakesTheOtherMapOverAndListsTheChangedCells) {
  LogOddsMapper here(10, 1, 0.05, {}, MapperParams{});
  LogOddsMapper there(10, 1, 0.05, {}, MapperParams{});
  here.integrate(oneBeam(0.16f, true));   // free 0..3, hit 4
  there.integrate(oneBeam(0.31f, true));  // free 0..6, hit 7
  (void)here.takeChangedBox();
  const auto changes = here.assign(there);
  // Cell 4 Occupied -> Free, 5 and 6 Unknown -> Free, 7 Unknown -> Occupied.
  ASSERT_EQ(changes.size(), 4u);
  EXPECT_EQ(changes[0].index, 4u);
  EXPECT_EQ(changes[0].before, CellState::Occupied);
  EXPECT_EQ(changes[0].after, CellState::Free);
  EXPECT_EQ(changes[3].index, 7u);
  EXPECT_EQ(changes[3].after, CellState::Occupied);
  EXPECT_TRUE(here.map() == there.map());
  for (int x = 0; x < 10; ++x) EXPECT_EQ(here.logOdds(x, 0), there.logOdds(x, 0)) << x;
  EXPECT_EQ(here.takeChangedBox(), (CellRect{4, 0, 8, 1}));
  EXPECT_TRUE(here.assign(there).empty());
  LogOddsMapper other_size(9, 1, 0.05, {}, MapperParams{});
  EXPECT_THROW(here.assign(other_size), InvalidParamsError);
}

TEST(LogOddsMapper, LogOddsAccumulateAndFlipState) {
  MapperParams p;  // hit +0.85, miss -0.4, threshold 0
  LogOddsMapper m(10, 1, 0.05, {}, p);
  m.integrate(oneBeam(0.21f, true));
  EXPECT_FLOAT_EQ(m.logOdds(5, 0), 0.85f);
  // Beams passing cell 5: 0.85 - 0.4 = 0.45 (Occupied), 0.05 (Occupied), -0.35 (Free).
  m.integrate(oneBeam(0.35f, false));
  EXPECT_EQ(m.map()(5, 0), CellState::Occupied);
  m.integrate(oneBeam(0.35f, false));
  EXPECT_EQ(m.map()(5, 0), CellState::Occupied);
  const auto changes = m.integrate(oneBeam(0.35f, false));
  EXPECT_EQ(m.map()(5, 0), CellState::Free);
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0].index, 5u);
  EXPECT_EQ(changes[0].before, CellState::Occupied);
  // Clamped below at logodds_min.
  for (int i = 0; i < 20; ++i) m.integrate(oneBeam(0.35f, false));
  EXPECT_FLOAT_EQ(m.logOdds(0, 0), static_cast<float>(p.logodds_min));
}

TEST(LogOddsMapper, NoiselessScanOfABoxMarksInteriorFreeAndWallsOccupied) {
  const OccupancyGrid gt = test::boxWorld(20, 20);  // 1 m box
  LidarParams lp;
  lp.fov_rad = 2.0 * M_PI;
  lp.noise_sigma_m = 0.0;
  Lidar lidar(lp, 1);
  LogOddsMapper m(20, 20, 0.05, {}, MapperParams{});
  m.integrate(lidar.scan(gt, {0.5, 0.5, 0.0}));
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 20; ++x) {
      const bool border = x == 0 || y == 0 || x == 19 || y == 19;
      const bool corner = (x == 0 || x == 19) && (y == 0 || y == 19);
      if (!border) {
        EXPECT_EQ(m.map()(x, y), CellState::Free) << x << "," << y;
      } else if (!corner) {
        EXPECT_EQ(m.map()(x, y), CellState::Occupied) << x << "," << y;
      }
    }
  }
}

TEST(LogOddsMapper, GapsBetweenBeamsStayUnknownAtLongRange) {
  const OccupancyGrid gt = test::boxWorld(200, 200);  // 10 m box, walls out of range
  LidarParams lp;
  lp.fov_rad = 2.0 * M_PI;
  lp.noise_sigma_m = 0.0;
  Lidar lidar(lp, 1);
  LogOddsMapper m(200, 200, 0.05, {}, MapperParams{});
  const Point2 c{5.0, 5.0};
  m.integrate(lidar.scan(gt, {c.x, c.y, 0.0}));
  int unknown_near = 0, unknown_far = 0, free_far = 0;
  for (int y = 0; y < 200; ++y) {
    for (int x = 0; x < 200; ++x) {
      const double r = distance(m.map().cellToWorld(x, y), c);
      const bool unknown = m.map()(x, y) == CellState::Unknown;
      // 1° spacing is below a cell width (0.05 m) up to 2.86 m: every cell is crossed there.
      if (r < 2.5 && unknown) ++unknown_near;
      if (r > 3.0 && r < 3.4) (unknown ? unknown_far : free_far) += 1;
    }
  }
  EXPECT_EQ(unknown_near, 0);
  EXPECT_GT(unknown_far, 20);  // holes between beams, not papered over
  EXPECT_GT(free_far, unknown_far);
}

}  // namespace
}  // namespace gvdtg::sim
