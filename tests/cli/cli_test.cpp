// SPDX-License-Identifier: BSD-3-Clause
// End-to-end tests of the gvdtg binary: help, explore and topo on tiny handmade maps, print-params,
// and the bad-input matrix (exit 2, a message naming the culprit, nothing written).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gvdtg/experiments/map_families.hpp"
#include "gvdtg/grid/occupancy_grid.hpp"
#include "gvdtg/io/map_io.hpp"
#include "gvdtg/io/replay.hpp"

namespace fs = std::filesystem;

namespace {

struct RunResult {
  int code = -1;
  std::string out;
  std::string err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void spit(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("gvdtg_cli_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// Runs the binary with `args` (already shell-quoted where needed).
  RunResult run(const std::string& args) const {
    const fs::path so = dir_ / "stdout.txt";
    const fs::path se = dir_ / "stderr.txt";
    const std::string cmd =
        std::string("'") + GVDTG_CLI_PATH + "' " + args + " >'" + so.string() + "' 2>'" + se.string() + "'";
    const int status = std::system(cmd.c_str());
    RunResult r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(so);
    r.err = slurp(se);
    return r;
  }

  /// A 3 m x 3 m walled room (60 x 60 cells at 0.05 m) with a start key, written as map.yaml.
  fs::path writeRoom(const std::string& name = "room") const {
    gvdtg::OccupancyGrid g(60, 60, 0.05, {0.0, 0.0}, gvdtg::CellState::Free);
    for (int i = 0; i < 60; ++i) {
      g.set({i, 0}, gvdtg::CellState::Occupied);
      g.set({i, 59}, gvdtg::CellState::Occupied);
      g.set({0, i}, gvdtg::CellState::Occupied);
      g.set({59, i}, gvdtg::CellState::Occupied);
    }
    for (int y = 0; y < 35; ++y) g.set({30, y}, gvdtg::CellState::Occupied);  // a wall half across the room
    gvdtg::io::MapMetadata meta;
    meta.start = gvdtg::Pose2{0.75, 0.75, 0.0};
    meta.time_limit_s = 200.0;
    const fs::path yaml = dir_ / (name + ".yaml");
    gvdtg::io::saveMap(g, yaml.string(), meta);
    return yaml;
  }

  /// A map YAML with the given body beside a valid 4 x 4 PGM (unless the body names another image).
  fs::path writeYaml(const std::string& name, const std::string& body) const {
    spit(dir_ / "ok.pgm", std::string("P5\n4 4\n255\n") + std::string(16, static_cast<char>(254)));
    const fs::path p = dir_ / name;
    spit(p, body);
    return p;
  }

  /// The map_server keys every test YAML needs besides image / resolution / origin.
  static std::string keys() { return "mode: trinary\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"; }

  static std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

  /// Asserts exit code 2, every fragment in stderr, and that `out` is absent or empty.
  void expectBadInput(const std::string& args, const std::vector<std::string>& fragments) const {
    const fs::path out = dir_ / "out";
    fs::remove_all(out);
    const RunResult r = run(args + " --out " + q(out));
    EXPECT_EQ(r.code, 2) << args << "\nstderr: " << r.err;
    for (const auto& f : fragments)
      EXPECT_NE(r.err.find(f), std::string::npos) << args << "\nmissing '" << f << "' in: " << r.err;
    if (fs::exists(out)) {
      EXPECT_TRUE(fs::is_directory(out) && fs::is_empty(out)) << args << ": files left in --out";
    }
  }

  fs::path dir_;
};

TEST_F(CliTest, HelpOnEveryCommandExitsZero) {
  for (const std::string args :
       {"--help", "explore --help", "topo --help", "reference --help", "print-params --help", "view --help"}) {
    const RunResult r = run(args);
    EXPECT_EQ(r.code, 0) << args << ": " << r.err;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << args << ": " << r.out;
  }
  EXPECT_EQ(run("").code, 2);  // a sub-command is required
  EXPECT_EQ(run("no-such-command").code, 2);
}

TEST_F(CliTest, PrintParamsEqualsShippedConfig) {
  const RunResult r = run("print-params");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, slurp(fs::path(GVDTG_SOURCE_DIR) / "config" / "gvdtg.yaml"))
      << "config/gvdtg.yaml drifted: regenerate it with gvdtg print-params";
  EXPECT_NE(r.out.find("sim:"), std::string::npos);
  EXPECT_EQ(r.out.find("seed:"), std::string::npos) << "the seed must stay out of the params file";
}

TEST_F(CliTest, ExploreTinyRoomWritesEveryOutput) {
  const fs::path map = writeRoom();
  const fs::path out = dir_ / "out";
  const RunResult r = run("explore --quiet --map " + q(map) + " --seed 3 --out " + q(out));
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"metrics.json", "trajectory.csv", "trajectory.png", "map.yaml", "map.pgm"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
    EXPECT_GT(fs::file_size(out / f), 0u) << f;
  }
  const auto m = nlohmann::json::parse(slurp(out / "metrics.json"));
  EXPECT_EQ(m.at("map"), "room");
  EXPECT_EQ(m.at("seed"), 3);
  EXPECT_TRUE(m.at("success").get<bool>()) << m.dump();
  EXPECT_GE(m.at("coverage").get<double>(), 0.95);
  // The written map reads back with the room's geometry.
  const gvdtg::io::LoadedMap back = gvdtg::io::loadMap((out / "map.yaml").string());
  EXPECT_EQ(back.grid.width(), 60);
  EXPECT_EQ(back.grid.height(), 60);
  const std::string csv = slurp(out / "trajectory.csv");
  EXPECT_EQ(csv.rfind("t,x,y,yaw\n", 0), 0u);
}

TEST_F(CliTest, ExploreReplayHoldsEveryPlanningCycle) {
  const fs::path map = writeRoom();
  const fs::path out = dir_ / "out";
  ASSERT_EQ(run("explore --quiet --map " + q(map) + " --seed 3 --out " + q(out)).code, 0);
  EXPECT_FALSE(fs::exists(out / "replay.jsonl")) << "written without --replay";
  const RunResult r = run("explore --quiet --replay --map " + q(map) + " --seed 3 --out " + q(out));
  ASSERT_EQ(r.code, 0) << r.err;
  const gvdtg::io::Replay replay = gvdtg::io::readReplay((out / "replay.jsonl").string());
  const auto m = nlohmann::json::parse(slurp(out / "metrics.json"));
  EXPECT_EQ(replay.info.map, "room");
  EXPECT_EQ(replay.info.width, 60);
  EXPECT_EQ(replay.info.seed, 3u);
  EXPECT_EQ(static_cast<int>(replay.cycles.size()), m.at("replans").get<int>());
  EXPECT_EQ(replay.end.end_reason, m.at("end_reason").get<std::string>());
  EXPECT_NEAR(replay.end.coverage, m.at("coverage").get<double>(), 1e-5);
  // One trajectory sample per CSV row (the header aside).
  const std::string csv = slurp(out / "trajectory.csv");
  EXPECT_EQ(replay.end.trajectory.size() + 1, static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')));
  ASSERT_FALSE(replay.cycles.empty());
  EXPECT_FALSE(replay.cycles[0].map_runs.empty()) << "the first cycle holds the first map";
  EXPECT_FALSE(replay.cycles[0].stage_ms.empty()) << "gvdtg times its stages";
  for (std::size_t k = 1; k < replay.cycles.size(); ++k) EXPECT_GE(replay.cycles[k].t_s, replay.cycles[k - 1].t_s);
  // Rebuilt in order, the map keeps growing: the last cycle knows at least the first one's cells.
  gvdtg::io::ReplayState state(replay.info);
  for (const auto& c : replay.cycles) state.apply(c);
  const auto known = [](const gvdtg::OccupancyGrid& g) {
    return std::count_if(g.data().begin(), g.data().end(),
                         [](gvdtg::CellState s) { return s != gvdtg::CellState::Unknown; });
  };
  gvdtg::io::ReplayState first(replay.info);
  first.apply(replay.cycles[0]);
  EXPECT_GT(known(state.map()), known(first.map()));
  EXPECT_FALSE(state.circleLayer("gvd_nodes").empty());
}

TEST_F(CliTest, ViewBadInput) {
  RunResult r = run("view " + q(dir_));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("holds no replay.jsonl"), std::string::npos) << r.err;
  r = run("view " + q(dir_ / "missing"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("is not a folder"), std::string::npos) << r.err;
  spit(dir_ / "replay.jsonl", "{}\n");
  r = run("view " + q(dir_) + " --port 70000");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--port 70000"), std::string::npos) << r.err;
  r = run("view " + q(dir_) + " --viewer-dir " + q(dir_));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("holds no index.html"), std::string::npos) << r.err;
}

TEST_F(CliTest, ExploreParamsFileSimSectionAndFlagsOverride) {
  const fs::path map = writeRoom();
  const fs::path cfg = dir_ / "p.yaml";
  spit(cfg, "sim:\n  episode: {time_limit_s: 7, coverage_target: 0.2}\n");
  const fs::path out = dir_ / "out";
  // The map's time_limit (200 s) beats the file's; the file's coverage target applies.
  RunResult r = run("explore --quiet --map " + q(map) + " --config " + q(cfg) + " --out " + q(out));
  ASSERT_EQ(r.code, 0) << r.err;
  auto m = nlohmann::json::parse(slurp(out / "metrics.json"));
  EXPECT_DOUBLE_EQ(m.at("time_limit_s").get<double>(), 200.0);
  EXPECT_TRUE(m.at("success").get<bool>());
  const double t_low_target = m.at("exploration_time_s").get<double>();
  // --time-limit beats both.
  r = run("explore --quiet --map " + q(map) + " --config " + q(cfg) + " --time-limit 3 --out " + q(out));
  ASSERT_EQ(r.code, 0) << r.err;
  m = nlohmann::json::parse(slurp(out / "metrics.json"));
  EXPECT_DOUBLE_EQ(m.at("time_limit_s").get<double>(), 3.0);
  // --coverage-target beats the file's 0.2: reaching 0.95 takes longer than reaching 0.2.
  r = run("explore --quiet --map " + q(map) + " --config " + q(cfg) + " --coverage-target 0.95 --out " + q(out));
  ASSERT_EQ(r.code, 0) << r.err;
  m = nlohmann::json::parse(slurp(out / "metrics.json"));
  EXPECT_GT(m.at("exploration_time_s").get<double>(), t_low_target);
}

TEST_F(CliTest, BenchParamsFileSimSectionApplies) {
  // gvdtg bench once read only the planner sections of --config; its sim section must apply as
  // in explore, and the same seed must give the same episode in both commands.
  const fs::path map = writeRoom();
  const fs::path cfg = dir_ / "p.yaml";
  spit(cfg, "sim:\n  episode: {coverage_target: 0.2}\n  robot: {v_max_mps: 0.2}\n");
  const fs::path plain = dir_ / "plain";
  const fs::path with = dir_ / "with";
  const fs::path ex = dir_ / "ex";
  const std::string common = "bench --quiet --no-reference --planners gvdtg --seeds 1 --jobs 1 --maps " + q(map);
  ASSERT_EQ(run(common + " --out " + q(plain)).code, 0);
  RunResult r = run(common + " --config " + q(cfg) + " --out " + q(with));
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("explore --quiet --seed 1 --map " + q(map) + " --config " + q(cfg) + " --out " + q(ex));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto m_plain = nlohmann::json::parse(slurp(plain / "room" / "gvdtg" / "1" / "metrics.json"));
  const auto m_with = nlohmann::json::parse(slurp(with / "room" / "gvdtg" / "1" / "metrics.json"));
  const auto m_ex = nlohmann::json::parse(slurp(ex / "metrics.json"));
  EXPECT_LT(m_with.at("coverage").get<double>(), 0.9);
  EXPECT_GE(m_plain.at("coverage").get<double>(), 0.95);
  EXPECT_LT(m_with.at("exploration_time_s").get<double>(), m_plain.at("exploration_time_s").get<double>());
  EXPECT_DOUBLE_EQ(m_with.at("exploration_time_s").get<double>(), m_ex.at("exploration_time_s").get<double>());
  EXPECT_DOUBLE_EQ(m_with.at("distance_m").get<double>(), m_ex.at("distance_m").get<double>());
}
TEST_F(CliTest, TopoTinyRoomWritesGraphAndFigure) {
  const fs::path map = writeRoom();
  const fs::path out = dir_ / "topo";
  const RunResult r = run("topo --map " + q(map) + " --robot 2.2,2.2 --out " + q(out));
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(fs::exists(out / "topology.png"));
  const auto j = nlohmann::json::parse(slurp(out / "graph.json"));
  EXPECT_EQ(j.at("map"), "room");
  EXPECT_GT(j.at("gvd_nodes").size(), 0u);
  EXPECT_GT(j.at("topo_nodes").size(), 0u);
  EXPECT_GT(j.at("edges").size(), 0u);
  EXPECT_TRUE(j.at("frontiers").empty()) << "an all-known room has no frontier";
  EXPECT_DOUBLE_EQ(j.at("robot")[0].get<double>(), 2.2);
  EXPECT_TRUE(j.at("stats").contains("cache_hit_rate"));
}

// ---- the bad-input matrix (docs/RELIABILITY.md) ----

TEST_F(CliTest, BadMapFiles) {
  expectBadInput("explore --map " + q(dir_ / "missing.yaml"), {"missing.yaml"});
  expectBadInput("explore --map " +
                     q(writeYaml("noimg.yaml", keys() + "image: nothere.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n")),
                 {"nothere.pgm"});
  expectBadInput("explore --map " + q(writeYaml("list.yaml", "- a\n- b\n")), {"list.yaml", "mapping"});
  expectBadInput("explore --map " + q(writeYaml("nores.yaml", keys() + "image: ok.pgm\norigin: [0, 0, 0]\n")),
                 {"resolution"});
  for (const std::string res : {"-0.05", "0", ".nan", "1e12"}) {
    expectBadInput("explore --map " +
                       q(writeYaml("res.yaml", keys() + "image: ok.pgm\nresolution: " + res + "\norigin: [0, 0, 0]\n")),
                   {"res.yaml", "resolution"});
  }
  expectBadInput(
      "explore --map " + q(writeYaml("occ.yaml",
                                     "mode: trinary\nnegate: 0\nfree_thresh: 0.196\nimage: ok.pgm\nresolution: 0.05\n"
                                     "origin: [0, 0, 0]\noccupied_thresh: 1.5\n")),
      {"occupied_thresh"});
  expectBadInput(
      "explore --map " + q(writeYaml("free.yaml",
                                     "mode: trinary\nnegate: 0\nimage: ok.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n"
                                     "occupied_thresh: 0.3\nfree_thresh: 0.6\n")),
      {"free_thresh"});
  // Image over the dimension limit, and a truncated PGM.
  spit(dir_ / "wide.pgm", "P5\n20001 1\n255\n" + std::string(20001, static_cast<char>(254)));
  spit(dir_ / "wide.yaml", keys() + "image: wide.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  expectBadInput("explore --map " + q(dir_ / "wide.yaml"), {"wide.pgm", "20001"});
  spit(dir_ / "cut.pgm", "P5\n10 10\n255\n" + std::string(50, static_cast<char>(254)));
  spit(dir_ / "cut.yaml", keys() + "image: cut.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  expectBadInput("explore --map " + q(dir_ / "cut.yaml"), {"cut.pgm", "truncated"});
  // The same map errors reach `topo` too.
  expectBadInput("topo --map " + q(dir_ / "cut.yaml"), {"cut.pgm", "truncated"});
}

TEST_F(CliTest, UnreadableMapFiles) {
  // Unreadable even for root: a folder where the YAML or the image should be.
  fs::create_directories(dir_ / "dir.yaml");
  expectBadInput("explore --map " + q(dir_ / "dir.yaml"), {"dir.yaml", "folder"});
  fs::create_directories(dir_ / "img_dir.pgm");
  expectBadInput("explore --map " +
                     q(writeYaml("imgdir.yaml", keys() + "image: img_dir.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n")),
                 {"img_dir.pgm", "folder"});
  // Bytes that are no image format at all, and an empty image file.
  spit(dir_ / "junk.png", "this is not an image\n");
  expectBadInput(
      "explore --map " + q(writeYaml("junk.yaml", keys() + "image: junk.png\nresolution: 0.05\norigin: [0, 0, 0]\n")),
      {"junk.png"});
  spit(dir_ / "empty.pgm", "");
  expectBadInput(
      "explore --map " + q(writeYaml("empty.yaml", keys() + "image: empty.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n")),
      {"empty.pgm", "empty"});
  // YAML that does not parse.
  expectBadInput("explore --map " + q(writeYaml("broken.yaml", "image: [ok.pgm\nresolution: 0.05\n")),
                 {"broken.yaml", "YAML"});
  // The PGM header claims more than the dimension limit in the other axis, and a 16-bit cut.
  spit(dir_ / "tall.pgm", "P5\n1 20001\n255\n");
  spit(dir_ / "tall.yaml", keys() + "image: tall.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  expectBadInput("explore --map " + q(dir_ / "tall.yaml"), {"tall.pgm", "20001"});
  spit(dir_ / "cut16.pgm", "P5\n4 4\n65535\n" + std::string(20, static_cast<char>(200)));
  spit(dir_ / "cut16.yaml", keys() + "image: cut16.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  expectBadInput("explore --map " + q(dir_ / "cut16.yaml"), {"cut16.pgm", "truncated"});
}

TEST_F(CliTest, MoreBadStartsAndThresholds) {
  const std::string map = "explore --quiet --map " + q(writeRoom());
  expectBadInput(map + " --start -1,1,0", {"start", "outside"});
  expectBadInput(map + " --start 1,inf,0", {"--start"});
  expectBadInput(map + " --time-limit nan", {"--time-limit"});
  for (const std::string t : {"-0.1", ".nan"}) {
    expectBadInput(
        "explore --map " + q(writeYaml("thr.yaml", "mode: trinary\nnegate: 0\nfree_thresh: " + t +
                                                       "\nimage: ok.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n"
                                                       "occupied_thresh: 0.65\n")),
        {"thr.yaml", "free_thresh"});
  }
  // A params file with a section of the wrong shape, and a negative radius.
  spit(dir_ / "shape.yaml", "gvd: 3\n");
  expectBadInput(map + " --config " + q(dir_ / "shape.yaml"), {"shape.yaml", "gvd"});
  spit(dir_ / "neg.yaml", "explorer: {robot_radius_m: -0.1}\n");
  expectBadInput(map + " --config " + q(dir_ / "neg.yaml"), {"robot_radius_m"});
}

TEST_F(CliTest, BadStartsAndEpisodeFlags) {
  const std::string map = "explore --quiet --map " + q(writeRoom());
  expectBadInput(map + " --start 100,100,0", {"start", "outside"});
  expectBadInput(map + " --start 0.01,0.01,0", {"start", "obstacle"});
  expectBadInput(map + " --start nan,1,0", {"--start"});
  expectBadInput(map + " --start 1,1", {"--start"});
  for (const std::string c : {"0", "1.5", "-0.2", "nan"})
    expectBadInput(map + " --coverage-target " + c, {"--coverage-target"});
  expectBadInput(map + " --time-limit -5", {"--time-limit"});
  expectBadInput(map + " --planner magic", {"magic", "gvdtg"});
  const std::string topo = "topo --map " + q(writeRoom());
  expectBadInput(topo + " --robot 50,50", {"--robot", "outside"});
  expectBadInput(topo + " --robot 1,x", {"--robot", "'x'"});
}

TEST_F(CliTest, BadParamsFiles) {
  const std::string map = q(writeRoom());
  spit(dir_ / "key.yaml", "gvd: {step_lo_cells: 4}\n");
  expectBadInput("explore --quiet --map " + map + " --config " + q(dir_ / "key.yaml"),
                 {"key.yaml", "gvd.step_lo_cells"});
  expectBadInput("topo --map " + map + " --config " + q(dir_ / "key.yaml"), {"key.yaml", "gvd.step_lo_cells"});
  spit(dir_ / "type.yaml", "viewpoint: {alpha: lots}\n");
  expectBadInput("explore --quiet --map " + map + " --config " + q(dir_ / "type.yaml"),
                 {"type.yaml", "viewpoint.alpha", "number"});
  spit(dir_ / "simkey.yaml", "sim: {robot: {radius: 0.2}}\n");
  expectBadInput("explore --quiet --map " + map + " --config " + q(dir_ / "simkey.yaml"), {"sim.robot.radius"});
  spit(dir_ / "seed.yaml", "sim: {episode: {seed: 4}}\n");
  expectBadInput("explore --quiet --map " + map + " --config " + q(dir_ / "seed.yaml"), {"sim.episode.seed"});
  spit(dir_ / "simval.yaml", "sim: {lidar: {range_max_m: -1}}\n");
  expectBadInput("explore --quiet --map " + map + " --config " + q(dir_ / "simval.yaml"), {"lidar.range_max_m"});
  expectBadInput("explore --quiet --map " + map + " --config " + q(dir_ / "none.yaml"), {"none.yaml"});
}

TEST_F(CliTest, BadFaults) {
  const std::string map = q(writeRoom());
  expectBadInput("explore --quiet --map " + map + " --faults movers,bogus",
                 {"--faults", "unknown fault 'bogus'", "doors"});
  expectBadInput("explore --quiet --map " + map + " --faults pose-drift,rain", {"--faults", "rain"});
  expectBadInput("bench --maps " + map + " --planners nearest-frontier --seeds 1 --jobs 1 --faults nope",
                 {"--faults", "nope"});
  spit(dir_ / "faultname.yaml", "sim: {faults: {enabled: \"doors,windows\"}}\n");
  expectBadInput("explore --quiet --map " + map + " --config " + q(dir_ / "faultname.yaml"),
                 {"faultname.yaml", "faults.enabled", "windows"});
  spit(dir_ / "faultval.yaml", "sim: {faults: {mover_radius_m: -0.25}}\n");
  expectBadInput("explore --quiet --map " + map + " --config " + q(dir_ / "faultval.yaml"),
                 {"faultval.yaml", "faults.mover_radius_m"});
  spit(dir_ / "faultkey.yaml", "sim: {faults: {movers: 3}}\n");
  expectBadInput("explore --quiet --map " + map + " --config " + q(dir_ / "faultkey.yaml"), {"sim.faults.movers"});
}

TEST_F(CliTest, ExploreWithEveryFaultWritesTheFaultCounts) {
  const fs::path out = dir_ / "faulty";
  const RunResult r = run("explore --quiet --map " + q(writeRoom()) + " --faults all --out " + q(out));
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json m = nlohmann::json::parse(slurp(out / "metrics.json"));
  EXPECT_EQ(m.at("faults"), "dropouts,slow-maps,movers,doors,pose-drift");
  EXPECT_GE(m.at("pose_corrections").get<int>(), 0);
  EXPECT_GE(m.at("max_pose_error_m").get<double>(), 0.0);
  // No collision check: glass seen as free may be driven into (docs/simulator.md, "Faults").
  EXPECT_GE(m.at("mover_contacts").get<int>(), 0);
  EXPECT_GE(m.at("scans_lost").get<int>(), 0);
  EXPECT_EQ(m.at("door_closings"), 0);  // the room has no labels file, so no doors
}

TEST_F(CliTest, UnwritableOutputFolder) {
  const std::string map = q(writeRoom());
  spit(dir_ / "plain_file", "x");
  const fs::path out = dir_ / "plain_file" / "out";
  for (const std::string cmd : {"explore --quiet", "topo"}) {
    const RunResult r = run(cmd + " --map " + map + " --out " + q(out));
    EXPECT_EQ(r.code, 2) << cmd << ": " << r.err;
    EXPECT_NE(r.err.find("plain_file"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
  // --out naming an existing regular file.
  const RunResult r = run("topo --map " + map + " --out " + q(dir_ / "plain_file"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("not a folder"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(dir_ / "plain_file"), "x");
}

TEST_F(CliTest, ReferenceTinyRoomWritesTheTour) {
  const fs::path map = writeRoom();
  const fs::path out = dir_ / "reference";
  const RunResult r = run("reference --map " + q(map) + " --out " + q(out));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("not a proven optimum"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(slurp(out / "reference.json"));
  EXPECT_EQ(j.at("map"), "room");
  // The half wall hides the far side from the start corner: at least one viewpoint is needed.
  EXPECT_GE(j.at("viewpoints").size(), 1u);
  EXPECT_GE(j.at("coverage").get<double>(), 0.95);
  const double len = j.at("tour_length_m").get<double>();
  EXPECT_GT(len, 0.0);
  EXPECT_GE(j.at("tour_time_s").get<double>(), len / 0.3 - 1e-9);
  EXPECT_NE(j.at("note").get<std::string>().find("not a proven optimum"), std::string::npos);
  expectBadInput("reference --map " + q(map) + " --coverage-target 1.5", {"coverage_target", "1.5"});
  expectBadInput("reference --map " + q(map) + " --spacing 0", {"spacing_m"});
  expectBadInput("reference --map " + q(map) + " --start 50,50,0", {"start", "outside"});
  // The command's former name says where it went.
  expectBadInput("oracle --map " + q(map), {"gvdtg reference"});
}

TEST_F(CliTest, SuiteErrorsNameTheFileAndLineBeforeAnyRun) {
  const fs::path map = writeRoom();
  const std::string hash = gvdtg::experiments::contentHash(gvdtg::io::loadMap(map.string()).grid);
  auto suite = [&](const std::string& planners, const std::string& file, const std::string& h) {
    const fs::path p = dir_ / "suite.yaml";
    spit(p, "name: t\nplanners: [" + planners + "]\nseeds: \"1\"\nmaps:\n  - {name: room, file: " + file +
                ", hash: " + h + ", start: [0.75, 0.75, 0], time_limit: 200}\n");
    return "bench --quiet --suite " + q(p);
  };
  expectBadInput(suite("nearest-frontier", "room.yaml", "0123456789abcdef"),
                 {"suite.yaml:5: map 'room'", "hashes to " + hash, "0123456789abcdef"});
  expectBadInput(suite("nearest-frontier", "missing.yaml", hash), {"suite.yaml:5: map 'room'", "missing.yaml"});
  expectBadInput(suite("no-such-planner", "room.yaml", hash), {"suite.yaml", "unknown planner 'no-such-planner'"});
  expectBadInput("bench --quiet --suite no-such-suite", {"--suite 'no-such-suite'", "bench/suites/no-such-suite.yaml"});
  // A good suite runs: its one run and the suite files appear.
  const fs::path out = dir_ / "suite_out";
  const RunResult r = run(suite("nearest-frontier", "room.yaml", hash) + " --out " + q(out));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "room" / "nearest-frontier" / "1" / "key.txt"));
  EXPECT_TRUE(fs::exists(out / "maps" / "room.yaml"));
}

}  // namespace
