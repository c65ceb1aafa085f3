// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/experiments/map_families.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>

#include <nlohmann/json.hpp>

#include "gvdtg/common/error.hpp"
#include "gvdtg/grid/grid_algorithms.hpp"
#include "gvdtg/io/map_io.hpp"
#include "sanitized.hpp"

namespace gvdtg::experiments {
namespace {

// A w × h grid, free inside a 2-cell occupied border.
OccupancyGrid box(int w, int h) {
  OccupancyGrid g(w, h, 0.05, {}, CellState::Occupied);
  for (int y = 2; y < h - 2; ++y)
    for (int x = 2; x < w - 2; ++x) g(x, y) = CellState::Free;
  return g;
}

void expectThrowsNaming(const std::function<void()>& f, const std::vector<std::string>& words) {
  try {
    f();
    ADD_FAILURE() << "no InvalidParamsError";
  } catch (const InvalidParamsError& e) {
    for (const std::string& w : words)
      EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what() << " lacks " << w;
  }
}

TEST(MapFamilies, HashIsHexAndChangesWithOneCellOrTheFrame) {
  OccupancyGrid g = box(10, 8);
  const std::string h = contentHash(g);
  EXPECT_EQ(h.size(), 16u);
  EXPECT_EQ(h.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_EQ(contentHash(box(10, 8)), h);
  g(4, 4) = CellState::Occupied;
  EXPECT_NE(contentHash(g), h);
  g(4, 4) = CellState::Free;
  EXPECT_EQ(contentHash(g), h);
  g.setOrigin({0.05, 0.0});
  EXPECT_NE(contentHash(g), h);
  EXPECT_NE(contentHash(box(8, 10)), h);  // same cell count, other shape
}

TEST(MapFamilies, VariantNamesRoundTripAndUnknownNamesAreNamed) {
  std::set<std::string> names;
  for (const SlamVariant v : allVariants()) {
    EXPECT_EQ(parseVariant(variantName(v)), v);
    names.insert(variantName(v));
  }
  EXPECT_EQ(names.size(), 7u);
  EXPECT_EQ(variantName(SlamVariant::All), "slam");
  EXPECT_EQ(parseVariant("narrow-doors"), SlamVariant::NarrowDoors);
  expectThrowsNaming([] { parseVariant("fuzzy"); }, {"'fuzzy'", "speckle", "narrow-doors", "slam"});
}

TEST(MapFamilies, UnknownFamilyIsNamedWithTheSeed) {
  const std::vector<std::string> f = familyNames();
  EXPECT_GE(f.size(), 8u);
  EXPECT_EQ(std::set<std::string>(f.begin(), f.end()).size(), f.size());
  expectThrowsNaming([] { generateMap("castle", 7); }, {"'castle'", "seed 7", "office", "cave"});
}

TEST(MapFamilies, ApplyVariantRejectsAnEmptyMap) {
  GeneratedMap m;
  m.name = "empty-s1";
  expectThrowsNaming([&] { applyVariant(m, SlamVariant::Speckle, 3); }, {"empty-s1", "speckle", "seed 3"});
}

TEST(MapFamilies, DoorClearWidthOfAHandMadeWall) {
  // A 3-cell wall at columns 20..22 with an opening of rows 10..21 (12 cells = 0.6 m).
  OccupancyGrid g = box(40, 40);
  for (int y = 2; y < 38; ++y)
    for (int x = 20; x < 23; ++x) g(x, y) = (y >= 10 && y < 22) ? CellState::Free : CellState::Occupied;
  const Door d{{21 * 0.05 + 0.025, 0.5}, {21 * 0.05 + 0.025, 1.1}, 0.6, -1, -1};
  EXPECT_NEAR(doorClearWidth(g, d), 0.6, 1e-12);
  g(22, 10) = CellState::Occupied;  // one jamb cell on the side line narrows it by a cell
  EXPECT_NEAR(doorClearWidth(g, d), 0.55, 1e-12);
  for (int x = 20; x < 23; ++x) g(x, 15) = CellState::Occupied;  // a post splits it: rows 10-14 and 16-21
  EXPECT_NEAR(doorClearWidth(g, d), 0.3, 1e-12);
}

TEST(MapFamilies, ReachableAreaOfAnOpenBoxIsItsFreeArea) {
  // 20 × 20 free cells = 1 m², less the 4 corner cells: the nearest centre a 2.1-cell disk may
  // take is 2.5 cells from each wall, 1.5 cells from the corner cell on both axes (2.12 > 2.1).
  const OccupancyGrid g = box(24, 24);
  EXPECT_NEAR(reachableFreeArea(g, g.cellToWorld(12, 12), 0.105), 1.0 - 4 * 0.0025, 1e-9);
  // A 1-cell slit into the wall is free, but no disk of 0.105 m covers any of it.
  OccupancyGrid s = box(40, 24);
  for (int x = 22; x < 38; ++x)
    for (int y = 2; y < 22; ++y) s(x, y) = CellState::Occupied;
  for (int x = 22; x < 30; ++x) s(x, 12) = CellState::Free;
  EXPECT_NEAR(reachableFreeArea(s, s.cellToWorld(12, 12), 0.105), 1.0 - 4 * 0.0025, 1e-9);
}

TEST(MapFamilies, CheckMapNamesTheBrokenRules) {
  GeneratedMap m;
  m.name = "hand";
  m.grid = box(420, 420);
  m.start = {10.5, 10.5, 0.0};
  m.free_area_m2 = reachableFreeArea(m.grid, m.start.position(), 0.105);
  EXPECT_TRUE(checkMap(m).empty()) << checkMap(m).front();
  m.grid(100, 100) = CellState::Occupied;  // a lone cell: diagonal pairs around it are fine, ...
  m.grid(101, 101) = CellState::Occupied;  // ... two touching at a corner leave a corner-only free pair
  m.free_area_m2 = reachableFreeArea(m.grid, m.start.position(), 0.105);
  const std::vector<std::string> bad = checkMap(m);
  ASSERT_FALSE(bad.empty());
  EXPECT_NE(bad.front().find("diagonal"), std::string::npos) << bad.front();
  m.grid = box(420, 420);
  m.grid(0, 5) = CellState::Free;
  EXPECT_NE(checkMap(m).front().find("border"), std::string::npos);
}

TEST(MapFamilies, CheckMapHoldsTheSidesToTheirBounds) {
  GeneratedMap m;
  m.name = "hand";
  m.grid = box(420, 420);  // 21 m
  m.start = {10.5, 10.5, 0.0};
  m.free_area_m2 = reachableFreeArea(m.grid, m.start.position(), 0.105);
  MapChecks checks;
  checks.min_side_m = 22.0;
  const std::vector<std::string> bad = checkMap(m, checks);
  ASSERT_EQ(bad.size(), 1u);
  EXPECT_NE(bad.front().find("outside 22-40 m"), std::string::npos) << bad.front();
  checks.min_side_m = 20.0;
  checks.max_side_m = 20.5;
  EXPECT_EQ(checkMap(m, checks).size(), 1u);
  checks.max_side_m = 100.0;
  EXPECT_TRUE(checkMap(m, checks).empty());
}

// Independent of checkMap(): the border is closed and the free cells form one component
// (8-connected without cutting corners, which joins exactly the 4-connected cells).
void expectClosedAndConnected(const GeneratedMap& m) {
  const OccupancyGrid& g = m.grid;
  int open = 0;
  for (int x = 0; x < g.width(); ++x) open += g.isFree(x, 0) + g.isFree(x, g.height() - 1);
  for (int y = 0; y < g.height(); ++y) open += g.isFree(0, y) + g.isFree(g.width() - 1, y);
  EXPECT_EQ(open, 0) << m.name << ": open border cells";
  const std::vector<int> label = labelComponents(g, [&g](int x, int y) { return g.isFree(x, y); });
  std::set<int> labels(label.begin(), label.end());
  labels.erase(-1);
  EXPECT_EQ(labels.size(), 1u) << m.name << ": free components";
}

// The guarantees every generated map keeps, checked on the grid with the library's checker and
// a few independent looks.
void expectCleanGuarantees(const GeneratedMap& m) {
  const std::vector<std::string> bad = checkMap(m);
  EXPECT_TRUE(bad.empty()) << bad.front();
  expectClosedAndConnected(m);
  const OccupancyGrid& g = m.grid;
  EXPECT_GE(g.width(), 400);
  EXPECT_LE(g.width(), 800);
  EXPECT_GE(g.height(), 400);
  EXPECT_LE(g.height(), 800);
  EXPECT_EQ(g.count(CellState::Unknown), 0u);
  const std::vector<std::uint8_t> clear = inflate(g, 0.5, true);
  EXPECT_EQ(clear[g.index(g.worldToCell(m.start.position()))], 0) << m.name << ": start clearance < 0.5 m";
  for (const Door& d : m.doors) EXPECT_GE(d.width_m, 0.6 - 1e-9) << m.name;
  EXPECT_GT(m.free_area_m2, 100.0) << m.name;
  EXPECT_GT(m.time_limit_s, 0.0);
  const nlohmann::json j = nlohmann::json::parse(labelsJson(m));
  EXPECT_EQ(j.at("name"), m.name);
  EXPECT_EQ(j.at("rooms").size(), m.rooms.size());
  EXPECT_EQ(j.at("doors").size(), m.doors.size());
  EXPECT_EQ(j.at("hash"), contentHash(g));
}

class EveryFamily : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryFamily, SeedsOneToThreeMeetTheGuaranteesAndRepeat) {
  std::set<std::string> hashes;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const GeneratedMap m = generateMap(GetParam(), seed);
    EXPECT_EQ(m.family, GetParam());
    EXPECT_EQ(m.name, GetParam() + "-s" + std::to_string(seed));
    expectCleanGuarantees(m);
    EXPECT_EQ(contentHash(generateMap(GetParam(), seed).grid), contentHash(m.grid)) << m.name;
    hashes.insert(contentHash(m.grid));
    EXPECT_FALSE(m.rooms.empty()) << m.name;
  }
  EXPECT_EQ(hashes.size(), 3u) << "seeds draw different maps";
}

TEST_P(EveryFamily, VariantsKeepTheirGuaranteesAndNinetyPercentOfTheArea) {
  // Under a sanitizer seed 1 only: the three seeds are most of the sanitized stage's time.
  const std::uint64_t last_seed = test::kSanitized ? 1 : 3;
  for (std::uint64_t seed = 1; seed <= last_seed; ++seed) {
    const GeneratedMap clean = generateMap(GetParam(), seed);
    for (const SlamVariant v : allVariants()) {
      const GeneratedMap m = applyVariant(clean, v, seed);
      MapChecks checks;
      checks.reach_025 = v == SlamVariant::Clean;
      checks.wall_thickness = v != SlamVariant::Speckle && v != SlamVariant::All;
      checks.min_door_width_m = 0.55;
      const std::vector<std::string> bad = checkMap(m, checks);
      EXPECT_TRUE(bad.empty()) << bad.front();
      expectClosedAndConnected(m);
      EXPECT_GE(m.free_area_m2, 0.9 * clean.free_area_m2) << m.name;
      EXPECT_EQ(m.start, clean.start);
      EXPECT_EQ(m.doors.size(), clean.doors.size()) << m.name;
      if (v != SlamVariant::Clean) {
        EXPECT_EQ(m.name, clean.name + "-" + variantName(v));
      }
      EXPECT_EQ(m.variant, variantName(v));
      EXPECT_EQ(nlohmann::json::parse(labelsJson(m)).at("variant"), variantName(v));
      if (seed == 1) {
        EXPECT_EQ(contentHash(applyVariant(clean, v, seed).grid), contentHash(m.grid)) << m.name;
      }
      const bool edits_always = v == SlamVariant::Speckle || v == SlamVariant::Pillars || v == SlamVariant::All;
      if (edits_always) {
        EXPECT_NE(contentHash(m.grid), contentHash(clean.grid)) << m.name;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(MapFamilies, EveryFamily, ::testing::ValuesIn(familyNames()),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                           std::string n = p.param;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

TEST(MapFamilies, NarrowedDoorsStayAtLeast055mAndSomeNarrow) {
  const GeneratedMap clean = generateMap("office", 2);
  const GeneratedMap m = applyVariant(clean, SlamVariant::NarrowDoors, 2);
  ASSERT_EQ(m.doors.size(), clean.doors.size());
  int narrowed = 0;
  for (std::size_t i = 0; i < m.doors.size(); ++i) {
    EXPECT_GE(m.doors[i].width_m, 0.55 - 1e-9);
    narrowed += m.doors[i].width_m < clean.doors[i].width_m - 1e-9 ? 1 : 0;
  }
  EXPECT_GT(narrowed, static_cast<int>(m.doors.size()) / 3);
}

TEST(MapFamilies, LeaksAreThinSlitsOnly) {
  const GeneratedMap clean = generateMap("apartment", 1);
  const GeneratedMap m = applyVariant(clean, SlamVariant::Leaks, 1);
  std::size_t freed = 0, filled = 0;
  for (std::size_t i = 0; i < m.grid.size(); ++i) {
    filled += clean.grid[i] == CellState::Free && m.grid[i] == CellState::Occupied ? 1 : 0;
    freed += clean.grid[i] == CellState::Occupied && m.grid[i] == CellState::Free ? 1 : 0;
  }
  EXPECT_EQ(filled, 0u) << "leaks only free cells";
  EXPECT_GT(freed, 100u);
  // No 2 × 2 block of freed cells: every slit is one cell wide.
  int blocks = 0;
  for (int y = 0; y + 1 < m.grid.height(); ++y)
    for (int x = 0; x + 1 < m.grid.width(); ++x) {
      int n = 0;
      for (int k = 0; k < 4; ++k) {
        const int cx = x + (k & 1), cy = y + (k >> 1);
        n += clean.grid(cx, cy) == CellState::Occupied && m.grid(cx, cy) == CellState::Free ? 1 : 0;
      }
      blocks += n == 4 ? 1 : 0;
    }
  EXPECT_EQ(blocks, 0);
  // The robot reaches no more than it did: the slits open no passage.
  EXPECT_LE(m.free_area_m2, clean.free_area_m2 + 1.0);
}

TEST(MapFamilies, SavedFilesLoadBackToTheSameHash) {
  const GeneratedMap m = applyVariant(generateMap("maze", 2), SlamVariant::All, 2);
  const std::filesystem::path dir = std::filesystem::path(GVDTG_BINARY_DIR) / "map_families_test";
  std::filesystem::create_directories(dir);
  saveGeneratedMap(m, dir.string());
  const io::LoadedMap back = io::loadMap((dir / (m.name + ".yaml")).string());
  EXPECT_EQ(contentHash(back.grid), contentHash(m.grid));
  ASSERT_TRUE(back.meta.start.has_value());
  EXPECT_NEAR(back.meta.start->x, m.start.x, 1e-12);
  EXPECT_NEAR(back.meta.start->y, m.start.y, 1e-12);
  ASSERT_TRUE(back.meta.time_limit_s.has_value());
  EXPECT_EQ(*back.meta.time_limit_s, m.time_limit_s);
  std::ifstream labels(dir / (m.name + ".labels.json"));
  const nlohmann::json j = nlohmann::json::parse(labels);
  EXPECT_EQ(j.at("hash"), contentHash(m.grid));
}

}  // namespace
}  // namespace gvdtg::experiments
