// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/io/suite_file.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>

#include "gvdtg/common/error.hpp"

namespace gvdtg::io {
namespace {

namespace fs = std::filesystem;

class SuiteFileTest : public ::testing::Test {
 protected:
  fs::path write(const std::string& text) {
    const fs::path p =
        fs::temp_directory_path() / ("gvdtg_suite_" + std::to_string(::getpid()) + "_" +
                                     ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".yaml");
    std::ofstream(p) << text;
    paths_.push_back(p);
    return p;
  }
  void TearDown() override {
    for (const fs::path& p : paths_) fs::remove(p);
  }
  // The error of loading `text`; fails the test when it loads.
  std::string errorOf(const std::string& text) {
    const fs::path p = write(text);
    try {
      (void)loadSuiteFile(p.string());
    } catch (const Error& e) {
      return e.what();
    }
    ADD_FAILURE() << "loaded without error:\n" << text;
    return "";
  }
  std::vector<fs::path> paths_;
};

const char* kHead = "name: t\nplanners: [gvdtg]\nseeds: \"1-2\"\nmaps:\n";

TEST_F(SuiteFileTest, ReadsGeneratedAndFileMapsAndWritesThemBack) {
  const fs::path p = write(std::string(kHead) +
                           "  - {name: a, family: office, seed: 7, variant: speckle, hash: ab12, start: [1, 2, 0.5], "
                           "time_limit: 400, reference_length: 55.5, free_area: 300}\n"
                           "  - {name: S1, file: maps/S1.yaml, hash: ff, start: [1.5, 1.5, 0], time_limit: 500}\n");
  const SuiteFile s = loadSuiteFile(p.string());
  EXPECT_EQ(s.name, "t");
  EXPECT_EQ(s.seeds, "1-2");
  ASSERT_EQ(s.maps.size(), 2u);
  EXPECT_TRUE(s.maps[0].generated());
  EXPECT_EQ(s.maps[0].family, "office");
  EXPECT_EQ(s.maps[0].seed, 7u);
  EXPECT_EQ(s.maps[0].variant, "speckle");
  EXPECT_EQ(s.maps[0].line, 5);
  EXPECT_DOUBLE_EQ(s.maps[0].start.y, 2.0);
  EXPECT_DOUBLE_EQ(s.maps[0].reference_length_m, 55.5);
  EXPECT_FALSE(s.maps[1].generated());
  EXPECT_EQ(s.maps[1].variant, "clean");
  // Written back and read again: the same suite.
  const fs::path q = write(suiteFileText(s));
  const SuiteFile t = loadSuiteFile(q.string());
  ASSERT_EQ(t.maps.size(), 2u);
  EXPECT_EQ(t.maps[0].hash, "ab12");
  EXPECT_EQ(t.maps[1].file, "maps/S1.yaml");
  EXPECT_DOUBLE_EQ(t.maps[0].time_limit_s, 400.0);
  EXPECT_EQ(t.planners, s.planners);
}

TEST_F(SuiteFileTest, ErrorsNameTheFileTheLineAndTheKey) {
  const std::string map = "  - {name: a, family: office, seed: 1, hash: x, start: [1, 1, 0], time_limit: 300}\n";
  std::string e = errorOf(std::string(kHead) + map + map);
  EXPECT_NE(e.find(".yaml:6: duplicate map name 'a'"), std::string::npos) << e;
  e = errorOf(std::string(kHead) + "  - {name: a, seed: 1, hash: x, start: [1, 1, 0], time_limit: 300}\n");
  EXPECT_NE(e.find(":5: map 'a' has neither 'file' nor 'family'"), std::string::npos) << e;
  e = errorOf(std::string(kHead) + "  - {name: a, family: f, seed: 1, hash: x, start: [1, 1], time_limit: 300}\n");
  EXPECT_NE(e.find("'start' must be [x, y, yaw]"), std::string::npos) << e;
  e = errorOf(std::string(kHead) + "  - {name: a, family: f, seed: 1, hash: x, start: [1, 1, 0], time_limit: 0}\n");
  EXPECT_NE(e.find("'time_limit' must be > 0"), std::string::npos) << e;
  e = errorOf(std::string(kHead) + "  - {name: a, family: f, sed: 1, hash: x, start: [1, 1, 0], time_limit: 9}\n");
  EXPECT_NE(e.find(":5: unknown key 'sed'"), std::string::npos) << e;
  e = errorOf("name: t\nplanners: [gvdtg]\nmaps: []\n");
  EXPECT_NE(e.find("no 'seeds' key"), std::string::npos) << e;
  EXPECT_NE(errorOf("name: [\n").find("not valid YAML"), std::string::npos);
  try {
    (void)loadSuiteFile("/nonexistent/suite.yaml");
    ADD_FAILURE();
  } catch (const IoError& err) {
    EXPECT_NE(std::string(err.what()).find("/nonexistent/suite.yaml"), std::string::npos);
  }
}

TEST_F(SuiteFileTest, ConfigIsAParamsFileBesideTheSuite) {
  const std::string map = "  - {name: a, family: office, seed: 1, hash: x, start: [1, 1, 0], time_limit: 300}\n";
  const fs::path params = fs::temp_directory_path() / ("gvdtg_suite_params_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(params) << "sim:\n  robot:\n    radius_m: 0.2\n";
  paths_.push_back(params);
  const fs::path p =
      write("name: t\nplanners: [gvdtg]\nseeds: \"1\"\nconfig: " + params.filename().string() + "\nmaps:\n" + map);
  const SuiteFile s = loadSuiteFile(p.string());
  EXPECT_EQ(s.config, params.filename().string());
  EXPECT_EQ(s.configPath(), params.lexically_normal().string());  // resolved against the suite's folder
  const SuiteFile back = loadSuiteFile(write(suiteFileText(s)).string());
  EXPECT_EQ(back.config, s.config);
  const std::string e = errorOf("name: t\nplanners: [gvdtg]\nseeds: \"1\"\nconfig: no-such.yaml\nmaps:\n" + map);
  EXPECT_NE(e.find(".yaml:4: config 'no-such.yaml': no such file"), std::string::npos) << e;
  EXPECT_TRUE(SuiteFile{}.configPath().empty());
}

}  // namespace
}  // namespace gvdtg::io
