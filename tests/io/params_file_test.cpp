// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/io/params_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "gvdtg/common/error.hpp"

namespace gvdtg::io {
namespace {

void expectParamsError(const std::string& text, std::initializer_list<std::string> fragments) {
  try {
    parseParams(text, "p.yaml");
    FAIL() << "accepted: " << text;
  } catch (const InvalidParamsError& e) {
    for (const auto& f : fragments) EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
  }
}

TEST(ParamsFileTest, EmptyFileGivesDefaults) {
  const ParamsFile p = parseParams("", "p.yaml");
  EXPECT_EQ(p.gvdtg.gvd.step_low_cells, gvd::SamplerParams{}.step_low_cells);
  EXPECT_EQ(p.gvdtg.viewpoint.alpha, planner::ViewpointParams{}.alpha);
}

TEST(ParamsFileTest, ReadsValuesOfEveryKind) {
  const ParamsFile p = parseParams(
      "gvd: {step_low_cells: 4, hierarchy: false, r_max_m: 3.0}\n"
      "denoise: {count: known}\n"
      "frontier: {test: naive}\n"
      "viewpoint: {selection: nearest, alpha: 0.7}\n"
      "explore_lite: {potential_scale: 2.5}\n",
      "p.yaml");
  EXPECT_EQ(p.gvdtg.gvd.step_low_cells, 4);
  EXPECT_FALSE(p.gvdtg.gvd.hierarchy);
  EXPECT_DOUBLE_EQ(p.gvdtg.gvd.r_max_m, 3.0);
  EXPECT_EQ(p.gvdtg.denoise.count, gvd::VoteCount::Known);
  EXPECT_EQ(p.gvdtg.frontier.test, frontier::FrontierTest::Naive);
  EXPECT_EQ(p.gvdtg.viewpoint.selection, planner::Selection::Nearest);
  EXPECT_DOUBLE_EQ(p.gvdtg.viewpoint.alpha, 0.7);
  EXPECT_DOUBLE_EQ(p.explore_lite.potential_scale, 2.5);
}

TEST(ParamsFileTest, RejectsUnknownKeysWrongTypesAndBadValues) {
  expectParamsError("gvd: {step_lo_cells: 4}\n", {"p.yaml", "gvd.step_lo_cells", "not a known key"});
  expectParamsError("gvdd: {}\n", {"p.yaml", "unknown section 'gvdd'"});
  expectParamsError("gvd: {step_low_cells: many}\n", {"gvd.step_low_cells", "integer", "many"});
  expectParamsError("gvd: {hierarchy: perhaps}\n", {"gvd.hierarchy", "true or false"});
  expectParamsError("viewpoint: {alpha: .nan}\n", {"viewpoint.alpha", "finite"});
  expectParamsError("viewpoint: {alpha: -1}\n", {"p.yaml", "alpha"});
  expectParamsError("frontier: {test: magic}\n", {"frontier.test", "morphological, naive", "magic"});
  expectParamsError("gvd: 5\n", {"gvd", "mapping"});
  expectParamsError("- a\n", {"p.yaml", "mapping"});
  expectParamsError("gvd: {r_max_m: [1, 2]}\n", {"gvd.r_max_m", "number"});
}

TEST(ParamsFileTest, SimSectionMapsOntoSimParams) {
  const ParamsFile p = parseParams(
      "sim:\n  robot: {radius_m: 0.2}\n  lidar: {range_max_m: 5.0}\n  mapper: {logodds_hit: 1.0}\n"
      "  follower: {max_lookahead_m: 1.4}\n  episode: {time_limit_s: 42, return_home: true}\n",
      "p.yaml");
  EXPECT_DOUBLE_EQ(p.sim.robot.radius_m, 0.2);
  EXPECT_DOUBLE_EQ(p.sim.lidar.range_max_m, 5.0);
  EXPECT_DOUBLE_EQ(p.sim.mapper.logodds_hit, 1.0);
  EXPECT_DOUBLE_EQ(p.sim.follower.max_lookahead_m, 1.4);
  EXPECT_DOUBLE_EQ(p.sim.episode.time_limit_s, 42.0);
  EXPECT_TRUE(p.sim.episode.return_home);
  EXPECT_EQ(p.sim.episode.seed, sim::EpisodeParams{}.seed);  // untouched
  EXPECT_DOUBLE_EQ(p.sim.lidar.fov_rad, sim::LidarParams{}.fov_rad);
  expectParamsError("sim: {episode: {seed: 3}}\n", {"sim.episode.seed", "not a known key"});
  expectParamsError("sim: {robots: {}}\n", {"unknown section 'sim.robots'"});
  expectParamsError("sim: 3\n", {"sim", "mapping"});
  expectParamsError("sim: {robot: {radius_m: fat}}\n", {"sim.robot.radius_m", "number"});
  expectParamsError("sim: {lidar: {range_max_m: -1}}\n", {"p.yaml", "lidar.range_max_m"});
  // Backing up needs a lidar that sees behind the robot.
  expectParamsError("sim: {follower: {reverse: true}}\n", {"p.yaml", "lidar.fov_rad", "follower.reverse"});
  EXPECT_TRUE(parseParams("sim: {follower: {reverse: true}, lidar: {fov_rad: 6.283185307179586}}\n", "p.yaml")
                  .sim.follower.reverse);
}

TEST(ParamsFileTest, DumpRoundTripsAndShippedConfigLoads) {
  const std::string dumped = dumpParams();
  const ParamsFile p = parseParams(dumped, "dump");
  EXPECT_EQ(dumpParams(p), dumped);
  const auto shipped = std::filesystem::path(GVDTG_SOURCE_DIR) / "config" / "gvdtg.yaml";
  ASSERT_TRUE(std::filesystem::exists(shipped));
  const ParamsFile q = loadParams(shipped.string());
  EXPECT_EQ(dumpParams(q), dumped)
      << "config/gvdtg.yaml drifted from the defaults: regenerate it with gvdtg print-params";
  EXPECT_THROW(loadParams("/nonexistent/params.yaml"), IoError);
}

TEST(ParamsFileTest, APlannersScopeHoldsOnlyItsSectionsAndSim) {
  ParamsFile p;
  const std::string nf = dumpParams(p, ParamsScope::NearestFrontier);
  EXPECT_NE(nf.find("nearest_frontier:"), std::string::npos);
  EXPECT_NE(nf.find("sim:"), std::string::npos);
  EXPECT_EQ(nf.find("viewpoint:"), std::string::npos);
  EXPECT_EQ(nf.find("explore_lite:"), std::string::npos);
  const std::string gv = dumpParams(p, ParamsScope::Gvdtg);
  EXPECT_NE(gv.find("explorer:"), std::string::npos);
  EXPECT_NE(gv.find("viewpoint:"), std::string::npos);
  EXPECT_EQ(gv.find("nearest_frontier:"), std::string::npos);
  // A change to gvdtg's params leaves the baselines' scopes as they were; a change to sim does not.
  ParamsFile q = p;
  q.gvdtg.viewpoint.switch_min_s += 5.0;
  EXPECT_EQ(dumpParams(q, ParamsScope::NearestFrontier), nf);
  EXPECT_EQ(dumpParams(q, ParamsScope::ExploreLite), dumpParams(p, ParamsScope::ExploreLite));
  EXPECT_NE(dumpParams(q, ParamsScope::Gvdtg), gv);
  q.sim.robot.v_max_mps = 0.5;
  EXPECT_NE(dumpParams(q, ParamsScope::NearestFrontier), nf);
}

TEST(ParamsFileTest, TheBoundaryReachesTheSimulatorAndEveryPlannersScope) {
  const ParamsFile p = parseParams("boundary:\n  polygon: [[0, 0], [4.5, 0], [4.5, 3], [0, 3]]\n", "p.yaml");
  const std::vector<Point2> want{{0, 0}, {4.5, 0}, {4.5, 3}, {0, 3}};
  EXPECT_EQ(p.boundary.polygon, want);
  EXPECT_EQ(p.sim.episode.boundary, want);
  EXPECT_EQ(parseParams(dumpParams(p), "dump").boundary.polygon, want);
  for (const ParamsScope s : {ParamsScope::Gvdtg, ParamsScope::NearestFrontier, ParamsScope::ExploreLite}) {
    EXPECT_NE(dumpParams(p, s), dumpParams(ParamsFile{}, s));  // a cached run is not reused across boundaries
  }
  EXPECT_TRUE(parseParams("", "p.yaml").sim.episode.boundary.empty());
  expectParamsError("boundary: {polygon: [[0, 0], [1, 1]]}", {"p.yaml", "boundary.polygon", "at least 3 vertices"});
  expectParamsError("boundary: {polygon: [[0, 0], [1, 0], [2, 0]]}", {"boundary.polygon", "no area"});
  expectParamsError("boundary: {polygon: [[0, 0], [1, a], [2, 2]]}", {"boundary.polygon", "vertex 1"});
  expectParamsError("boundary: {polygon: 3}", {"boundary.polygon", "list of [x, y] pairs"});
  expectParamsError("boundary: {poly: []}", {"boundary.poly", "not a known key"});
}

TEST(ParamsFileTest, PrintedDefaultsReadBackBitForBit) {
  // A run with `--config` of the printed defaults must be the run without it: every double reads
  // back exactly (3π/2 and 1° in radians are the values that did not with 15 digits).
  const ParamsFile d;
  const ParamsFile p = parseParams(dumpParams(), "dump");
  EXPECT_EQ(p.sim.lidar.fov_rad, d.sim.lidar.fov_rad);
  EXPECT_EQ(p.sim.lidar.angular_step_rad, d.sim.lidar.angular_step_rad);
  EXPECT_EQ(p.sim.robot.omega_max_radps, d.sim.robot.omega_max_radps);
  EXPECT_EQ(p.gvdtg.viewpoint.switch_margin, d.gvdtg.viewpoint.switch_margin);
  EXPECT_EQ(p.gvdtg.gvd.delta_cells, d.gvdtg.gvd.delta_cells);
  // And an arbitrary value survives too.
  ParamsFile q;
  q.sim.lidar.fov_rad = 1.0 / 3.0;
  EXPECT_EQ(parseParams(dumpParams(q), "dump").sim.lidar.fov_rad, 1.0 / 3.0);
}

}  // namespace
}  // namespace gvdtg::io
