// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/io/map_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "gvdtg/common/error.hpp"

namespace gvdtg::io {
namespace {
namespace fs = std::filesystem;

class MapIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gvdtg_map_io_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& content) {
    const auto p = dir_ / name;
    std::ofstream(p, std::ios::binary) << content;
    return p.string();
  }
  std::string yaml(const std::string& body) { return write("m.yaml", body); }
  std::string goodPgm(int w = 3, int h = 2) {
    std::string s = "P5\n# comment\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n";
    for (int i = 0; i < w * h; ++i) s.push_back(static_cast<char>(i % 3 == 0 ? 254 : i % 3 == 1 ? 0 : 205));
    return write("m.pgm", s);
  }
  static constexpr const char* kKeys =
      "image: m.pgm\nresolution: 0.05\norigin: [1.0, -2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: "
      "0.196\n";
  // Expects loadMap to throw E with a message containing every fragment.
  template <typename E>
  void expectError(const std::string& path, std::initializer_list<std::string> fragments) {
    try {
      loadMap(path);
      FAIL() << "no exception for " << path;
    } catch (const E& e) {
      for (const auto& f : fragments) EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      FAIL() << "wrong exception type: " << e.what();
    }
  }
  fs::path dir_;
};

TEST_F(MapIoTest, ReadsPixelsOriginAndRowOrder) {
  goodPgm();
  const auto m = loadMap(yaml(kKeys));
  ASSERT_EQ(m.grid.width(), 3);
  ASSERT_EQ(m.grid.height(), 2);
  EXPECT_DOUBLE_EQ(m.grid.resolution(), 0.05);
  EXPECT_EQ(m.grid.origin(), (Point2{1.0, -2.0}));
  EXPECT_EQ(m.name, "m");
  // Image row 0 (top) is grid row 1: pixels 254, 0, 205.
  EXPECT_EQ(m.grid(0, 1), CellState::Free);
  EXPECT_EQ(m.grid(1, 1), CellState::Occupied);
  EXPECT_EQ(m.grid(2, 1), CellState::Unknown);
  EXPECT_EQ(m.grid(0, 0), CellState::Free);  // pixel 3 → 254
  EXPECT_FALSE(m.meta.start.has_value());
}

TEST_F(MapIoTest, NegateAndExtrasAndAsciiPgm) {
  write("m.pgm", "P2\n2 1\n255\n0 255\n");
  const auto m = loadMap(yaml(std::string(kKeys).replace(std::string(kKeys).find("negate: 0"), 9, "negate: 1") +
                              "start: [0.5, 0.25, 1.5]\ntime_limit: 500\n"));
  EXPECT_EQ(m.grid(0, 0), CellState::Free);      // negate: 0 → p = 0
  EXPECT_EQ(m.grid(1, 0), CellState::Occupied);  // 255 → p = 1
  ASSERT_TRUE(m.meta.start.has_value());
  EXPECT_EQ(*m.meta.start, (Pose2{0.5, 0.25, 1.5}));
  EXPECT_EQ(m.meta.time_limit_s, 500.0);
}

TEST_F(MapIoTest, ReadsPng) {
  cv::Mat img(2, 2, CV_8UC1);
  img.at<unsigned char>(0, 0) = 254;
  img.at<unsigned char>(0, 1) = 0;
  img.at<unsigned char>(1, 0) = 205;
  img.at<unsigned char>(1, 1) = 254;
  cv::imwrite((dir_ / "m.png").string(), img);
  const auto m = loadMap(yaml(std::string(kKeys).replace(0, 12, "image: m.png")));
  EXPECT_EQ(m.grid(0, 1), CellState::Free);
  EXPECT_EQ(m.grid(1, 1), CellState::Occupied);
  EXPECT_EQ(m.grid(0, 0), CellState::Unknown);
}

TEST_F(MapIoTest, TrinaryRoundTripIsLossless) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> st(0, 2);
  OccupancyGrid g(37, 23, 0.1, {-3.0, 4.5});
  for (auto& c : g.data()) c = static_cast<CellState>(st(rng));
  MapMetadata extras;
  extras.start = Pose2{1, 2, 0.5};
  extras.time_limit_s = 123.0;
  const std::string p = (dir_ / "sub" / "rt.yaml").string();
  saveMap(g, p, extras);
  const auto m = loadMap(p);
  EXPECT_EQ(m.grid, g);
  EXPECT_EQ(*m.meta.start, *extras.start);
  EXPECT_EQ(*m.meta.time_limit_s, 123.0);
  EXPECT_FALSE(fs::exists(p + ".tmp"));
  std::ifstream pgm(dir_ / "sub" / "rt.pgm", std::ios::binary);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(pgm), {}), mapPgm(g)) << "saveMap writes mapPgm()";
}

TEST_F(MapIoTest, MissingFiles) {
  expectError<IoError>((dir_ / "nope.yaml").string(), {"nope.yaml", "does not exist"});
  expectError<IoError>(yaml(kKeys), {"m.pgm", "cannot be opened"});
}

TEST_F(MapIoTest, BadYaml) {
  goodPgm();
  expectError<InvalidMapError>(yaml("- a\n- b\n"), {"m.yaml", "mapping"});
  expectError<InvalidMapError>(yaml("image: [unclosed\n"), {"m.yaml", "not valid YAML"});
  expectError<InvalidMapError>(yaml("image: m.pgm\norigin: [0,0,0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"),
                               {"m.yaml", "missing key 'resolution'"});
  auto with = [&](const std::string& key, const std::string& value) {
    std::string s(kKeys);
    const auto b = s.find(key + ":");
    const auto e = s.find('\n', b);
    return yaml(s.replace(b, e - b, key + ": " + value));
  };
  expectError<InvalidMapError>(with("resolution", "abc"), {"'resolution'", "number", "abc"});
  expectError<InvalidMapError>(with("resolution", "0"), {"'resolution'", "> 0"});
  expectError<InvalidMapError>(with("resolution", "-0.05"), {"'resolution'", "> 0"});
  expectError<InvalidMapError>(with("resolution", ".nan"), {"'resolution'", "finite"});
  expectError<InvalidMapError>(with("resolution", "1e9"), {"'resolution'", "large"});
  expectError<InvalidMapError>(with("occupied_thresh", "1.5"), {"'occupied_thresh'", "[0, 1]"});
  expectError<InvalidMapError>(with("free_thresh", "-0.1"), {"'free_thresh'", "[0, 1]"});
  expectError<InvalidMapError>(with("origin", "[0, x, 0]"), {"'origin'", "numbers"});
  expectError<InvalidMapError>(with("origin", "5"), {"'origin'", "list"});
  expectError<InvalidMapError>(with("origin", "[0, 0, 0.3]"), {"'origin'", "yaw"});
  expectError<InvalidMapError>(yaml(std::string(kKeys) + "mode: raw\n"), {"'mode'", "raw"});
  expectError<InvalidMapError>(yaml(std::string(kKeys) + "start: [1]\n"), {"'start'"});
}

TEST_F(MapIoTest, BadImages) {
  write("m.pgm", "P5\n4 4\n255\nabc");
  expectError<InvalidMapError>(yaml(kKeys), {"m.pgm", "truncated"});
  write("m.pgm", "P2\n2 2\n255\n1 2 3");
  expectError<InvalidMapError>(yaml(kKeys), {"m.pgm", "truncated"});
  write("m.pgm", "P5\n20001 3\n255\n");
  expectError<InvalidMapError>(yaml(kKeys), {"m.pgm", "exceeds the limit"});
  write("m.pgm", "P5\nx\n");
  expectError<InvalidMapError>(yaml(kKeys), {"m.pgm", "header"});
  write("m.pgm", "this is not an image");
  expectError<InvalidMapError>(yaml(kKeys), {"m.pgm", "unreadable"});
}

TEST(SharedMapsTest, RealMapsLoad) {
  const fs::path dir = fs::path(GVDTG_SOURCE_DIR) / ".." / "shared" / "maps";
  if (!fs::exists(dir)) GTEST_SKIP() << "no ../shared/maps beside the checkout";
  int loaded = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    const auto m = loadMap(e.path().string());
    EXPECT_GT(m.grid.count(CellState::Free), 1000u) << e.path();
    EXPECT_DOUBLE_EQ(m.grid.resolution(), 0.05);
    ++loaded;
  }
  EXPECT_GE(loaded, 4);
}

}  // namespace
}  // namespace gvdtg::io
