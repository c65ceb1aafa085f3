// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/gvd/denoiser.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "gvdtg/common/error.hpp"

namespace gvdtg::gvd {
namespace {

constexpr CellState U = CellState::Unknown;
constexpr CellState F = CellState::Free;
constexpr CellState O = CellState::Occupied;

std::string show(const OccupancyGrid& g) {
  std::string s;
  for (int y = g.height() - 1; y >= 0; --y) {
    for (int x = 0; x < g.width(); ++x) s += g(x, y) == U ? '?' : (g(x, y) == F ? '.' : '#');
    s += '\n';
  }
  return s;
}

void fill(OccupancyGrid& g, CellRect r, CellState s) {
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x) g(x, y) = s;
}

TEST(DenoiseParamsTest, RejectsBadValues) {
  DenoiseParams p;
  EXPECT_NO_THROW(p.validate());
  p.window = 4;
  EXPECT_THROW(p.validate(), InvalidParamsError);
  p = {};
  p.vote_threshold = -1;
  EXPECT_THROW(p.validate(), InvalidParamsError);
  p = {};
  p.vote_threshold = 24;
  EXPECT_THROW(p.validate(), InvalidParamsError);
  EXPECT_THROW(Denoiser(DenoiseParams{.window = 2}), InvalidParamsError);
  EXPECT_EQ(voteCountFromString("known"), VoteCount::Known);
  EXPECT_EQ(voteCountFromString("free"), VoteCount::Free);
  EXPECT_THROW(voteCountFromString("Free "), InvalidParamsError);
}

TEST(DenoiserTest, RejectsOutOfRangeDelta) {
  OccupancyGrid g(4, 4, 0.05);
  MapDelta d;
  d.changed = {16};
  d.bbox = {0, 0, 4, 4};
  Denoiser dn;
  EXPECT_THROW(dn.update(g, d), OutOfBoundsError);
}

// Case 1 of the paper: beams through a narrow structure leave isolated free pockets (2x2) with
// unknown cells between them. Pockets two cells apart are joined into one free region.
TEST(DenoiserTest, IsolatedFreePocketsAreJoined) {
  OccupancyGrid prev(20, 20, 0.05);
  OccupancyGrid cur = prev;
  for (int py = 4; py <= 12; py += 4)
    for (int px = 4; px <= 12; px += 4) fill(cur, {px, py, px + 2, py + 2}, F);
  Denoiser dn;
  dn.update(prev, diff(OccupancyGrid(), prev));
  const CellRect changed = dn.update(cur, diff(prev, cur));
  const OccupancyGrid& m = dn.map();
  // The unknown gaps between pockets (columns 6,7 / rows 6,7 inside the pocket block) become free.
  for (int y = 4; y < 14; ++y)
    for (int x = 4; x < 14; ++x) EXPECT_EQ(m(x, y), F) << "cell " << x << "," << y << "\n" << show(m);
  // Outside the bounding box of the increment nothing changes.
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x)
      if (!CellRect{4, 4, 14, 14}.contains(x, y)) {
        EXPECT_EQ(m(x, y), U) << x << "," << y;
      }
  EXPECT_EQ(changed, (CellRect{4, 4, 14, 14}));
  // A lone one-cell pocket does not spread: its neighbours see only 1 free cell.
  OccupancyGrid lone(9, 9, 0.05);
  OccupancyGrid lone2 = lone;
  lone2(4, 4) = F;
  Denoiser dn2;
  dn2.update(lone, diff(OccupancyGrid(), lone));
  dn2.update(lone2, diff(lone, lone2));
  EXPECT_EQ(dn2.map(), lone2);
}

// Case 2 of the paper: a gap between two consecutive scans, read as unknown, is closed.
TEST(DenoiserTest, GapBetweenConsecutiveScansIsClosed) {
  OccupancyGrid prev(20, 20, 0.05);
  fill(prev, {0, 0, 10, 20}, F);  // first scan: x 0..9
  OccupancyGrid cur = prev;
  fill(cur, {11, 0, 20, 20}, F);   // second scan: x 11..19 ...
  fill(cur, {10, 15, 11, 20}, F);  // ... reaching over the top; column 10, rows 0..14 stay unknown
  Denoiser dn;
  dn.update(prev, diff(OccupancyGrid(), prev));
  const CellRect changed = dn.update(cur, diff(prev, cur));
  for (int y = 0; y < 15; ++y) EXPECT_EQ(dn.map()(10, y), F) << y << "\n" << show(dn.map());
  EXPECT_EQ(dn.map().count(U), 0u);
  EXPECT_EQ(changed, (CellRect{10, 0, 20, 20}));
  // The raw map is untouched: column 10 is still unknown there.
  EXPECT_EQ(cur(10, 3), U);
}

TEST(DenoiserTest, OccupiedCellsAreNeverChangedAndCountModesDiffer) {
  // An unknown cell surrounded by 4 occupied and 0 free cells, plus an occupied cell among free ones.
  OccupancyGrid prev(9, 9, 0.05);
  OccupancyGrid cur = prev;
  cur(3, 4) = O;
  cur(5, 4) = O;
  cur(4, 3) = O;
  cur(4, 5) = O;
  fill(cur, {0, 0, 9, 2}, F);
  cur(4, 0) = O;
  for (VoteCount mode : {VoteCount::Free, VoteCount::Known}) {
    Denoiser dn(DenoiseParams{.count = mode});
    dn.update(prev, diff(OccupancyGrid(), prev));
    dn.update(cur, diff(prev, cur));
    EXPECT_EQ(dn.map()(4, 0), O);
    for (int x : {3, 5}) EXPECT_EQ(dn.map()(x, 4), O);
    // (4,4): window rows 2..6 hold 4 occupied cells and no free cell.
    EXPECT_EQ(dn.map()(4, 4), mode == VoteCount::Known ? F : U) << toString(mode) << "\n" << show(dn.map());
  }
}

TEST(DenoiserTest, PriorMapOutsideTheIncrementIsBitIdentical) {
  std::mt19937 rng(11);
  std::discrete_distribution<int> state({5, 3, 2});
  for (int trial = 0; trial < 20; ++trial) {
    OccupancyGrid prev(60, 50, 0.05);
    for (auto& c : prev.data()) c = static_cast<CellState>(state(rng));  // noisy prior map
    Denoiser dn;
    dn.update(prev, diff(OccupancyGrid(), prev));
    const OccupancyGrid before = dn.map();
    OccupancyGrid cur = prev;
    std::uniform_int_distribution<int> px(0, 49), py(0, 39), ps(1, 10);
    const int x0 = px(rng), y0 = py(rng), sw = ps(rng), sh = ps(rng);
    for (int y = y0; y < y0 + sh; ++y)
      for (int x = x0; x < x0 + sw; ++x) cur(x, y) = static_cast<CellState>(state(rng));
    const OccupancyGrid raw = cur;
    const MapDelta d = diff(prev, cur);
    const CellRect changed = dn.update(cur, d);
    EXPECT_EQ(cur, raw);  // raw map untouched
    for (int y = 0; y < 50; ++y) {
      for (int x = 0; x < 60; ++x) {
        const CellState w = dn.map()(x, y);
        if (!d.bbox.contains(x, y)) {
          ASSERT_EQ(w, before(x, y)) << x << "," << y;
        } else if (w != cur(x, y)) {
          ASSERT_EQ(cur(x, y), U);  // only unknown cells are voted, only to free
          ASSERT_EQ(w, F);
        }
        if (w != before(x, y)) {
          ASSERT_TRUE(changed.contains(x, y)) << x << "," << y;
        }
        if (cur(x, y) == O) {
          ASSERT_EQ(w, O);
        }
      }
    }
  }
}

TEST(DenoiserTest, EmptyDeltaChangesNothing) {
  OccupancyGrid g(5, 5, 0.05);
  fill(g, {0, 0, 5, 2}, F);
  Denoiser dn;
  EXPECT_EQ(dn.update(g, diff(OccupancyGrid(), g)), g.bounds());
  const OccupancyGrid before = dn.map();
  EXPECT_TRUE(dn.update(g, diff(g, g)).empty());
  EXPECT_EQ(dn.map(), before);
}

}  // namespace
}  // namespace gvdtg::gvd
