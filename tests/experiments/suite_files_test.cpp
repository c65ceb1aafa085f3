// SPDX-License-Identifier: BSD-3-Clause
// The committed suite files (bench/suites/*.yaml) read, name known planners and an existing params
// file, and standard-full runs exactly the frozen standard's maps. (Making every map and checking
// its hash is what `gvdtg bench --suite` does before any run; the smoke suite's ctest does it.)
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>

#include "gvdtg/io/suite_file.hpp"
#include "gvdtg/registry/factory.hpp"

namespace gvdtg {
namespace {

namespace fs = std::filesystem;

const fs::path kSuites = fs::path(GVDTG_SOURCE_DIR) / "bench" / "suites";

TEST(SuiteFiles, EveryCommittedSuiteReadsWithKnownPlanners) {
  const std::vector<std::string> names = plannerNames();
  const std::set<std::string> known(names.begin(), names.end());
  int suites = 0;
  for (const auto& f : fs::directory_iterator(kSuites)) {
    if (f.path().extension() != ".yaml") continue;
    ++suites;
    const io::SuiteFile s = io::loadSuiteFile(f.path().string());
    EXPECT_EQ(s.name, f.path().stem().string()) << f.path();
    for (const std::string& p : s.planners) EXPECT_TRUE(known.count(p)) << f.path() << ": planner " << p;
    if (!s.config.empty()) EXPECT_TRUE(fs::is_regular_file(s.configPath())) << s.configPath();
  }
  EXPECT_GE(suites, 7);
}

TEST(SuiteFiles, StandardFullRunsTheStandardMapsAndTheWideRobotItsOwnLimits) {
  const io::SuiteFile standard = io::loadSuiteFile((kSuites / "standard.yaml").string());
  const io::SuiteFile full = io::loadSuiteFile((kSuites / "standard-full.yaml").string());
  const io::SuiteFile wide = io::loadSuiteFile((kSuites / "standard-full-wide.yaml").string());
  ASSERT_EQ(full.maps.size(), standard.maps.size());
  ASSERT_EQ(wide.maps.size(), standard.maps.size());
  for (std::size_t i = 0; i < standard.maps.size(); ++i) {
    const io::SuiteMapEntry& a = standard.maps[i];
    EXPECT_EQ(full.maps[i].hash, a.hash);
    EXPECT_EQ(full.maps[i].time_limit_s, a.time_limit_s);
    EXPECT_EQ(wide.maps[i].hash, a.hash) << a.name;
    // The wider robot reaches no more than the standard one.
    EXPECT_LE(wide.maps[i].free_area_m2, a.free_area_m2 + 1e-9) << a.name;
    EXPECT_EQ(wide.maps[i].reference_length_m, 0.0);
  }
  EXPECT_EQ(full.planners.back(), "uniform-gvd");
  EXPECT_EQ(wide.config, "configs/wide-robot.yaml");
}

}  // namespace
}  // namespace gvdtg
