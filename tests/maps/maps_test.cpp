// SPDX-License-Identifier: BSD-3-Clause
// Invariants of the built-in maps S1-S4 and of the bundled real maps, read with a tiny PGM/YAML
// reader of this test's own (independent of the library's map loader), and a check that the
// generator reproduces the committed built-in maps byte for byte.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "gvdtg/grid/grid_algorithms.hpp"
#include "gvdtg/grid/occupancy_grid.hpp"
#include "gvdtg/io/map_io.hpp"

namespace {

namespace fs = std::filesystem;
using gvdtg::CellState;
using gvdtg::OccupancyGrid;

const fs::path kMaps = fs::path(GVDTG_SOURCE_DIR) / "maps";

std::string readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Minimal P5 reader: returns pixel rows top to bottom, or nullopt when malformed.
struct Pgm {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // row-major, top row first
};
std::optional<Pgm> readPgm(const fs::path& p) {
  const std::string bytes = readBytes(p);
  std::size_t pos = 0;
  auto token = [&]() {
    std::string t;
    while (pos < bytes.size()) {
      const char ch = bytes[pos];
      if (ch == '#') {
        while (pos < bytes.size() && bytes[pos] != '\n') ++pos;
      } else if (std::isspace(static_cast<unsigned char>(ch))) {
        if (!t.empty()) break;
        ++pos;
      } else {
        t.push_back(ch);
        ++pos;
      }
    }
    return t;
  };
  if (token() != "P5") return std::nullopt;
  Pgm pgm;
  pgm.width = std::stoi(token());
  pgm.height = std::stoi(token());
  if (std::stoi(token()) != 255) return std::nullopt;
  ++pos;  // the single whitespace after maxval
  const std::size_t n = static_cast<std::size_t>(pgm.width) * static_cast<std::size_t>(pgm.height);
  if (bytes.size() - pos != n) return std::nullopt;
  pgm.pixels.assign(bytes.begin() + static_cast<std::ptrdiff_t>(pos), bytes.end());
  return pgm;
}

// Grid with row 0 at the bottom (PGM rows flipped); 254 free, 0 occupied, anything else unknown.
OccupancyGrid toGrid(const Pgm& pgm, double res, gvdtg::Point2 origin) {
  OccupancyGrid g(pgm.width, pgm.height, res, origin);
  for (int r = 0; r < pgm.height; ++r)
    for (int c = 0; c < pgm.width; ++c) {
      const std::uint8_t v =
          pgm.pixels[static_cast<std::size_t>(r) * static_cast<std::size_t>(pgm.width) + static_cast<std::size_t>(c)];
      g(c, pgm.height - 1 - r) = v == 254 ? CellState::Free : v == 0 ? CellState::Occupied : CellState::Unknown;
    }
  return g;
}

// Value text of a top-level `key:` line of a YAML file (comments skipped), or nullopt.
std::optional<std::string> yamlValue(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key + ":", 0) == 0) {
      std::string v = line.substr(key.size() + 1);
      while (!v.empty() && v.front() == ' ') v.erase(v.begin());
      return v;
    }
  }
  return std::nullopt;
}
std::vector<double> yamlList(const std::string& v) {
  std::vector<double> out;
  std::string s = v;
  for (char& ch : s)
    if (ch == '[' || ch == ']' || ch == ',') ch = ' ';
  std::istringstream in(s);
  double d;
  while (in >> d) out.push_back(d);
  return out;
}

struct LoadedMap {
  std::string yaml;
  OccupancyGrid grid;
  gvdtg::Pose2 start;
};
LoadedMap load(const std::string& name) {
  LoadedMap m;
  m.yaml = readBytes(kMaps / (name + ".yaml"));
  EXPECT_FALSE(m.yaml.empty()) << name;
  const auto image = yamlValue(m.yaml, "image");
  const auto res = yamlValue(m.yaml, "resolution");
  const auto origin = yamlValue(m.yaml, "origin");
  const auto start = yamlValue(m.yaml, "start");
  EXPECT_TRUE(image && res && origin && start) << name;
  if (!image || !res || !origin || !start) return m;
  const auto pgm = readPgm(kMaps / *image);
  EXPECT_TRUE(pgm.has_value()) << name;
  if (!pgm) return m;
  const auto o = yamlList(*origin);
  const auto s = yamlList(*start);
  EXPECT_EQ(o.size(), 3u);
  EXPECT_EQ(s.size(), 3u);
  if (o.size() != 3 || s.size() != 3) return m;
  m.grid = toGrid(*pgm, std::stod(*res), {o[0], o[1]});
  m.start = {s[0], s[1], s[2]};
  return m;
}

// Number of 4-connected components of the cells for which `in` holds, and their sizes.
std::vector<int> components4(const OccupancyGrid& g, const std::vector<std::uint8_t>& in) {
  std::vector<int> label(g.size(), -1), sizes;
  std::vector<std::size_t> queue;
  for (std::size_t s = 0; s < g.size(); ++s) {
    if (!in[s] || label[s] >= 0) continue;
    const int id = static_cast<int>(sizes.size());
    sizes.push_back(0);
    queue.assign(1, s);
    label[s] = id;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      ++sizes.back();
      const auto c = g.cellOf(queue[q]);
      const int nx[4] = {c.x + 1, c.x - 1, c.x, c.x}, ny[4] = {c.y, c.y, c.y + 1, c.y - 1};
      for (int k = 0; k < 4; ++k) {
        if (!g.inBounds(nx[k], ny[k])) continue;
        const std::size_t ni = g.index(nx[k], ny[k]);
        if (in[ni] && label[ni] < 0) {
          label[ni] = id;
          queue.push_back(ni);
        }
      }
    }
  }
  return sizes;
}

std::vector<std::uint8_t> freeMask(const OccupancyGrid& g) {
  std::vector<std::uint8_t> m(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) m[i] = g[i] == CellState::Free;
  return m;
}

// Distance from the centre of cell c to the nearest non-free cell's square [m].
double clearance(const OccupancyGrid& g, gvdtg::CellIndex c) {
  double best = 1e9;
  const int w = 40;
  for (int dy = -w; dy <= w; ++dy)
    for (int dx = -w; dx <= w; ++dx) {
      if (g.get(c.x + dx, c.y + dy) == CellState::Free) continue;
      const double ex = std::max(std::abs(dx) - 0.5, 0.0), ey = std::max(std::abs(dy) - 0.5, 0.0);
      best = std::min(best, std::hypot(ex, ey) * g.resolution());
    }
  return best;
}

struct BuiltIn {
  const char* name;
  int time_limit;
};
void PrintTo(const BuiltIn& b, std::ostream* os) {
  *os << b.name;
}
constexpr BuiltIn kBuiltIn[] = {{"S1", 500}, {"S2", 550}, {"S3", 600}, {"S4", 750}};

class BuiltInMapTest : public ::testing::TestWithParam<BuiltIn> {};

TEST_P(BuiltInMapTest, MapServerKeysStartAndTimeLimit) {
  const LoadedMap m = load(GetParam().name);
  EXPECT_EQ(yamlValue(m.yaml, "image"), std::string(GetParam().name) + ".pgm");
  EXPECT_EQ(yamlValue(m.yaml, "mode"), "trinary");
  EXPECT_EQ(std::stod(yamlValue(m.yaml, "resolution").value_or("0")), 0.05);
  EXPECT_EQ(yamlList(yamlValue(m.yaml, "origin").value_or("")), (std::vector<double>{0.0, 0.0, 0.0}));
  EXPECT_EQ(yamlValue(m.yaml, "negate"), "0");
  EXPECT_EQ(yamlValue(m.yaml, "occupied_thresh"), "0.65");
  EXPECT_EQ(yamlValue(m.yaml, "free_thresh"), "0.196");
  EXPECT_EQ(yamlValue(m.yaml, "time_limit"), std::to_string(GetParam().time_limit));
}

TEST_P(BuiltInMapTest, SizeBorderAndPixelValues) {
  const LoadedMap m = load(GetParam().name);
  ASSERT_EQ(m.grid.width(), 400);
  ASSERT_EQ(m.grid.height(), 400);
  EXPECT_EQ(m.grid.count(CellState::Unknown), 0u) << "only 0 and 254 pixels are used";
  for (int i = 0; i < 400; ++i) {
    EXPECT_EQ(m.grid(i, 0), CellState::Occupied);
    EXPECT_EQ(m.grid(i, 399), CellState::Occupied);
    EXPECT_EQ(m.grid(0, i), CellState::Occupied);
    EXPECT_EQ(m.grid(399, i), CellState::Occupied);
  }
  // A sensible exploration scene: most of the area free, but not all.
  const double free_share = static_cast<double>(m.grid.count(CellState::Free)) / static_cast<double>(m.grid.size());
  EXPECT_GT(free_share, 0.7);
  EXPECT_LT(free_share, 0.95);
}

TEST_P(BuiltInMapTest, FreeSpaceIsOneFourConnectedComponent) {
  const LoadedMap m = load(GetParam().name);
  EXPECT_EQ(components4(m.grid, freeMask(m.grid)).size(), 1u);
}

TEST_P(BuiltInMapTest, NoDiagonalGapsAndWallsAtLeastTwoCellsThick) {
  const LoadedMap m = load(GetParam().name);
  const OccupancyGrid& g = m.grid;
  int diagonal = 0, thin = 0;
  for (int y = 0; y + 1 < g.height(); ++y)
    for (int x = 0; x + 1 < g.width(); ++x) {
      const bool a = g.isFree(x, y), b = g.isFree(x + 1, y), c = g.isFree(x, y + 1), d = g.isFree(x + 1, y + 1);
      if ((a && d && !b && !c) || (b && c && !a && !d)) ++diagonal;
    }
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      if (g.isFree(x, y)) continue;
      if ((g.isFree(x - 1, y) && g.isFree(x + 1, y)) || (g.isFree(x, y - 1) && g.isFree(x, y + 1))) ++thin;
    }
  EXPECT_EQ(diagonal, 0);
  EXPECT_EQ(thin, 0);
}

TEST_P(BuiltInMapTest, StartIsFreeWithHalfMetreClearance) {
  const LoadedMap m = load(GetParam().name);
  const auto c = m.grid.worldToCell(m.start.position());
  ASSERT_TRUE(m.grid.inBounds(c));
  EXPECT_EQ(m.grid(c.x, c.y), CellState::Free);
  EXPECT_GE(clearance(m.grid, c), 0.5);
}

TEST_P(BuiltInMapTest, EveryRegionReachableThroughPassagesOfHalfAMetre) {
  // Cells a disk of radius 0.25 m fits on, connected to the start, swept back by the disk:
  // every free cell outside that sweep must belong to a small corner blob.
  const LoadedMap m = load(GetParam().name);
  const OccupancyGrid& g = m.grid;
  const auto blocked = gvdtg::inflate(g, 0.25, true);
  const auto field = gvdtg::distanceField(g, g.worldToCell(m.start.position()), gvdtg::passableFromMask(g, blocked));
  std::vector<std::uint8_t> swept(g.size(), 0);
  const auto disk = gvdtg::diskOffsets(0.25 / g.resolution() + 0.5);
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (!std::isfinite(field[i])) continue;
    const auto c = g.cellOf(i);
    for (const auto& o : disk)
      if (g.isFree(c.x + o.x, c.y + o.y)) swept[g.index(c.x + o.x, c.y + o.y)] = 1;
  }
  std::vector<std::uint8_t> missed(g.size(), 0);
  std::size_t missed_total = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    missed[i] = g[i] == CellState::Free && !swept[i];
    missed_total += missed[i];
  }
  for (int s : components4(g, missed)) EXPECT_LE(s, 40) << "a free region is behind a passage narrower than 0.55 m";
  EXPECT_LT(static_cast<double>(missed_total), 0.005 * static_cast<double>(g.count(CellState::Free)));
}

TEST_P(BuiltInMapTest, NarrowPassageDetectorIsNotVacuous) {
  // The reachability check above must be able to fail: fence the start with a ring whose only
  // opening is 0.35 m wide; the 0.25 m disk must then stay inside the ring.
  LoadedMap m = load(GetParam().name);
  OccupancyGrid& g = m.grid;
  const auto s = g.worldToCell(m.start.position());
  // A ring of occupied cells at radius 0.4-0.5 m around the start with one 0.4 m opening.
  for (int dy = -12; dy <= 12; ++dy)
    for (int dx = -12; dx <= 12; ++dx) {
      const double r = std::hypot(dx, dy);
      if (r >= 8 && r < 10 && !(dx > 0 && std::abs(dy) < 4) && g.inBounds(s.x + dx, s.y + dy))
        g(s.x + dx, s.y + dy) = CellState::Occupied;
    }
  const auto blocked = gvdtg::inflate(g, 0.25, true);
  const auto field = gvdtg::distanceField(g, s, gvdtg::passableFromMask(g, blocked));
  std::size_t reached = 0;
  for (float f : field) reached += std::isfinite(f);
  EXPECT_GT(reached, 0u);
  EXPECT_LT(reached, 400u);  // only the inside of the ring
}

INSTANTIATE_TEST_SUITE_P(Maps, BuiltInMapTest, ::testing::ValuesIn(kBuiltIn),
                         [](const ::testing::TestParamInfo<BuiltIn>& p) { return std::string(p.param.name); });

TEST(MakeMapsTest, RegeneratesCommittedMapsByteForByte) {
  const fs::path tmp = fs::temp_directory_path() / ("gvdtg_make_maps_" + std::to_string(::getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  const std::string cmd = std::string("\"") + GVDTG_MAKE_MAPS_EXE + "\" --out \"" + tmp.string() + "\" > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  for (const auto& b : kBuiltIn) {
    for (const char* ext : {".pgm", ".yaml"}) {
      const std::string file = std::string(b.name) + ext;
      const std::string fresh = readBytes(tmp / file);
      ASSERT_FALSE(fresh.empty()) << file;
      EXPECT_TRUE(fresh == readBytes(kMaps / file)) << file << " differs from the generator's output";
    }
  }
  // O1 is a PNG: its bytes depend on the zlib build, so the decoded cells and the YAML are compared.
  EXPECT_TRUE(readBytes(tmp / "O1.yaml") == readBytes(kMaps / "O1.yaml"))
      << "O1.yaml differs from the generator's output";
  const gvdtg::io::LoadedMap fresh = gvdtg::io::loadMap((tmp / "O1.yaml").string());
  const gvdtg::io::LoadedMap committed = gvdtg::io::loadMap((kMaps / "O1.yaml").string());
  EXPECT_TRUE(fresh.grid == committed.grid) << "O1.png decodes to other cells than the generator's output";
  fs::remove_all(tmp);
}

// The 100 m x 100 m office floor of the performance benchmarks (read by the library's loader).
TEST(OfficeMapTest, SizeBorderConnectivityAndStart) {
  const gvdtg::io::LoadedMap m = gvdtg::io::loadMap((kMaps / "O1.yaml").string());
  const OccupancyGrid& g = m.grid;
  ASSERT_EQ(g.width(), 2000);
  ASSERT_EQ(g.height(), 2000);
  EXPECT_EQ(g.resolution(), 0.05);
  EXPECT_EQ(g.count(CellState::Unknown), 0u);
  for (int i = 0; i < 2000; ++i) {
    ASSERT_EQ(g(i, 0), CellState::Occupied);
    ASSERT_EQ(g(i, 1999), CellState::Occupied);
    ASSERT_EQ(g(0, i), CellState::Occupied);
    ASSERT_EQ(g(1999, i), CellState::Occupied);
  }
  const double free_share = static_cast<double>(g.count(CellState::Free)) / static_cast<double>(g.size());
  EXPECT_GT(free_share, 0.8);
  EXPECT_LT(free_share, 0.95);
  EXPECT_EQ(components4(g, freeMask(g)).size(), 1u);
  ASSERT_TRUE(m.meta.start.has_value());
  const auto c = g.worldToCell(m.meta.start->position());
  ASSERT_TRUE(g.inBounds(c));
  EXPECT_EQ(g(c.x, c.y), CellState::Free);
  EXPECT_GE(clearance(g, c), 0.5);
  // Every room is reachable by a disk of 0.25 m: the free cells it cannot sweep are corner blobs.
  const auto blocked = gvdtg::inflate(g, 0.25, true);
  const auto field = gvdtg::distanceField(g, c, gvdtg::passableFromMask(g, blocked));
  std::vector<std::uint8_t> swept(g.size(), 0);
  const auto disk = gvdtg::diskOffsets(0.25 / g.resolution() + 0.5);
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (!std::isfinite(field[i])) continue;
    const auto q = g.cellOf(i);
    for (const auto& o : disk)
      if (g.isFree(q.x + o.x, q.y + o.y)) swept[g.index(q.x + o.x, q.y + o.y)] = 1;
  }
  std::vector<std::uint8_t> missed(g.size(), 0);
  for (std::size_t i = 0; i < g.size(); ++i) missed[i] = g[i] == CellState::Free && !swept[i];
  for (int s : components4(g, missed)) EXPECT_LE(s, 40) << "a free region is behind a passage narrower than 0.55 m";
}

class RealMapTest : public ::testing::TestWithParam<const char*> {};

TEST_P(RealMapTest, StartIsFreeAndNoTimeLimit) {
  const LoadedMap m = load(GetParam());
  ASSERT_FALSE(m.grid.empty());
  EXPECT_FALSE(yamlValue(m.yaml, "time_limit").has_value());
  EXPECT_NE(m.yaml.find("# licence of the source"), std::string::npos);
  const auto c = m.grid.worldToCell(m.start.position());
  ASSERT_TRUE(m.grid.inBounds(c));
  EXPECT_EQ(m.grid(c.x, c.y), CellState::Free);
  EXPECT_GE(clearance(m.grid, c), 0.5);
  EXPECT_EQ(components4(m.grid, freeMask(m.grid)).size(), 1u);
}

INSTANTIATE_TEST_SUITE_P(Maps, RealMapTest,
                         ::testing::Values("houseexpo_0a1b29", "willow_garage", "aws_small_warehouse", "tuw_cave"));

}  // namespace
