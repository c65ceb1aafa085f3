// SPDX-License-Identifier: BSD-3-Clause
// Replays the fuzz seed corpora and every crash input ever found (fuzz/regressions/<target>/)
// through the same entry functions the libFuzzer targets call (fuzz/fuzz_entries.hpp).
#include "../../fuzz/fuzz_entries.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace {
namespace fs = std::filesystem;
using gvdtg::fuzz::fuzzMapLoader;
using gvdtg::fuzz::fuzzPlannerCycle;

std::vector<std::uint8_t> readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<fs::path> inputs(const std::string& target) {
  std::vector<fs::path> out;
  for (const char* kind : {"corpus", "regressions"}) {
    const fs::path dir = fs::path(GVDTG_SOURCE_DIR) / "fuzz" / kind / target;
    if (!fs::is_directory(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.is_regular_file() && e.path().filename().string()[0] != '.') out.push_back(e.path());
    }
  }
  return out;
}

std::vector<std::uint8_t> bytesOf(const std::string& s) {
  return {s.begin(), s.end()};
}

TEST(FuzzMapLoader, SeedMapsLoad) {
  // Every checked-in seed is a valid map: the fuzzer starts from inputs that reach the decoder.
  const auto seeds = inputs("map_loader");
  ASSERT_FALSE(seeds.empty());
  for (const auto& p : seeds) {
    if (p.parent_path().parent_path().filename() != "corpus") continue;
    const auto b = readBytes(p);
    EXPECT_TRUE(fuzzMapLoader(b.data(), b.size())) << p;
  }
}

TEST(FuzzMapLoader, RejectsWithGvdtgErrorOnly) {
  const std::string yaml =
      "image: map.pgm\nresolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  // Truncated pixels, a header claiming the maximum size with no pixels, no image at all, not a mapping.
  for (const std::string& in : {yaml + "\n#IMAGE\nP5\n4 3\n255\n\x01\x02", yaml + "\n#IMAGE\nP5\n20000 20000\n255\n",
                                yaml, std::string("- a\n- b\n"), std::string("\x89PNG garbage")}) {
    const auto b = bytesOf(in);
    EXPECT_FALSE(fuzzMapLoader(b.data(), b.size())) << in;
  }
}

TEST(FuzzMapLoader, ReplaysRegressions) {
  for (const auto& p : inputs("map_loader")) {
    const auto b = readBytes(p);
    EXPECT_NO_THROW(fuzzMapLoader(b.data(), b.size())) << p;
  }
}

TEST(FuzzPlannerCycle, OpenRoomRunsEveryCycle) {
  // open_room_32: a 32x32 all-free map; cycle byte 3 → 1 + 3 % 4 = 4 cycles; nothing there is
  // invalid input, so every cycle must complete.
  const auto b = readBytes(fs::path(GVDTG_SOURCE_DIR) / "fuzz/corpus/planner_cycle/open_room_32");
  ASSERT_FALSE(b.empty());
  EXPECT_EQ(fuzzPlannerCycle(b.data(), b.size()), 4);
}

TEST(FuzzPlannerCycle, ReplaysCorpusAndRegressions) {
  const auto all = inputs("planner_cycle");
  ASSERT_FALSE(all.empty());
  for (const auto& p : all) {
    const auto b = readBytes(p);
    EXPECT_NO_THROW(fuzzPlannerCycle(b.data(), b.size())) << p;
  }
}

TEST(FuzzPlannerCycle, EmptyAndShortInputsAreHandled) {
  // Missing bytes read as 0: a 1x1 grid, one cycle.
  EXPECT_NO_THROW(fuzzPlannerCycle(nullptr, 0));
  const std::vector<std::uint8_t> one{5};
  EXPECT_NO_THROW(fuzzPlannerCycle(one.data(), one.size()));
}

}  // namespace
