// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/io/replay.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <set>

#include "gvdtg/common/error.hpp"

namespace gvdtg::io {
namespace {

// A plan's layers by name; a layer it does not have is empty.
const std::vector<DebugCircle>& gvdOf(const Plan& p) {
  static const std::vector<DebugCircle> none;
  const auto* l = p.debug.circleLayer("gvd_nodes");
  return l ? *l : none;
}
const std::vector<std::vector<Point2>>& edgesOf(const Plan& p) {
  static const std::vector<std::vector<Point2>> none;
  const auto* l = p.debug.polylineLayer("edges");
  return l ? *l : none;
}

ReplayInfo smallInfo() {
  ReplayInfo i;
  i.map = "hand";
  i.planner = "gvdtg";
  i.seed = 7;
  i.width = 6;
  i.height = 4;
  i.resolution = 0.5;
  i.origin = {-1.0, 2.0};
  i.start = {0.25, 2.75, 0.5};
  i.time_limit_s = 60.0;
  i.coverage_target = 0.95;
  return i;
}

OccupancyGrid grid(const ReplayInfo& i) {
  return OccupancyGrid(i.width, i.height, i.resolution, i.origin);
}

void record(ReplayRecorder& rec, double t, const OccupancyGrid& map, const Plan& plan) {
  rec.addCycle(sim::PlanCycle{t, Pose2{0.25, 2.75, 0.5}, map, plan, 1.5, 0.25});
}

// Three cycles on a 6 x 4 grid whose deltas are written out by hand below.
struct HandRun {
  ReplayInfo info = smallInfo();
  std::vector<OccupancyGrid> maps;
  std::vector<Plan> plans;
  Replay replay;

  HandRun() {
    ReplayRecorder rec(info);
    OccupancyGrid m = grid(info);
    // Cycle 0: row 0 cells 0..2 Free, cell 3 Occupied; cell (1, 1) Free.
    for (int x = 0; x < 3; ++x) m(x, 0) = CellState::Free;
    m(3, 0) = CellState::Occupied;
    m(1, 1) = CellState::Free;
    Plan p0;
    p0.status = PlanStatus::Goal;
    p0.goal = {1.0, 3.0};
    p0.path = {{0.25, 2.75}, {1.0, 3.0}};
    p0.debug.circleLayer("gvd_nodes") = {{0.1, 2.1, 0.3, 1}, {0.6, 2.4, 0.25, 2}};
    p0.debug.circleLayer("topo_nodes") = {{0.3, 2.3, 0.0, 0}};
    p0.debug.polylineLayer("edges") = {{{0.1, 2.1}, {0.6, 2.4}}};
    p0.debug.frontiers = {{0.6, 2.4}};
    DebugCandidate c;
    c.target = {1.0, 3.0};
    c.terms = {{"D_t", 0.79057, "m"}, {"theta_t", 0.123456, "rad"}};
    c.total = 0.8881;
    c.id = 2;
    p0.debug.chosen = c;
    DebugCandidate r = c;
    r.terms = {{"T", 2.5, "m"}, {"N", 2.0, ""}, {"D_e", 0.4, "m"}, {"theta_t", 0.123456, "rad"}};
    r.total = 9.0;
    r.id = 1;
    r.note = "costlier";
    p0.debug.runners_up = {r};
    p0.debug.stage_ms = {{"gvd", 0.5}, {"selection", 0.25}};
    maps.push_back(m);
    plans.push_back(p0);
    record(rec, 0.0, m, p0);
    // Cycle 1: cell 3 of row 0 turns Free (joins nothing: cells 0..2 did not change), row 2
    // cells 4, 5 Occupied; GVD node 1 gone, node 2 moved, node 3 new; the edge stays, one more.
    m(3, 0) = CellState::Free;
    m(4, 2) = CellState::Occupied;
    m(5, 2) = CellState::Occupied;
    Plan p1 = p0;
    p1.debug.circleLayer("gvd_nodes") = {{0.7, 2.4, 0.25, 2}, {1.1, 2.9, 0.2, 3}};
    p1.debug.polylineLayer("edges") = {{{0.1, 2.1}, {0.6, 2.4}}, {{0.6, 2.4}, {0.9, 2.6}, {1.1, 2.9}}};
    p1.debug.chosen.reset();
    p1.debug.runners_up.clear();
    p1.status = PlanStatus::Done;
    p1.path.clear();
    maps.push_back(m);
    plans.push_back(p1);
    record(rec, 1.0, m, p1);
    // Cycle 2: nothing on the map; the first edge is gone.
    Plan p2 = p1;
    p2.debug.polylineLayer("edges") = {{{0.6, 2.4}, {0.9, 2.6}, {1.1, 2.9}}};
    maps.push_back(m);
    plans.push_back(p2);
    record(rec, 2.0, m, p2);
    sim::Metrics metrics;
    metrics.end_reason = sim::EndReason::NoFrontier;
    metrics.coverage = 0.5;
    metrics.exploration_time_s = 2.0;
    metrics.distance_m = 0.3;
    metrics.trajectory = {{0.0, 0.25, 2.75, 0.5}, {0.1, 0.3, 2.75, 0.5}};
    metrics.coverage_curve = {{0.0, 0.25}, {2.0, 0.5}};
    rec.finish(metrics);
    replay = rec.replay();
  }
};

TEST(ReplayRecorder, DeltasAreTheChangedCellsAndLayers) {
  const HandRun run;
  const Replay& r = run.replay;
  ASSERT_EQ(r.cycles.size(), 3u);
  // Cycle 0 against an all-Unknown map: indices 0..2 Free, 3 Occupied, 7 (= 1·6 + 1) Free.
  const std::vector<CellRun> runs0{{0, 3, CellState::Free}, {3, 1, CellState::Occupied}, {7, 1, CellState::Free}};
  EXPECT_EQ(r.cycles[0].map_runs, runs0);
  EXPECT_EQ(r.cycles[0].gvd_added.size(), 2u);
  EXPECT_TRUE(r.cycles[0].gvd_removed.empty());
  ASSERT_EQ(r.cycles[0].edges_added.size(), 1u);
  EXPECT_EQ(r.cycles[0].edges_added[0].id, 0);
  // Cycle 1: index 3 Free, indices 16, 17 (= 2·6 + 4, 5) Occupied.
  const std::vector<CellRun> runs1{{3, 1, CellState::Free}, {16, 2, CellState::Occupied}};
  EXPECT_EQ(r.cycles[1].map_runs, runs1);
  EXPECT_EQ(r.cycles[1].gvd_removed, (std::vector<int>{1, 2}));
  ASSERT_EQ(r.cycles[1].gvd_added.size(), 2u);
  EXPECT_EQ(r.cycles[1].gvd_added[0], (DebugCircle{0.7, 2.4, 0.25, 2}));
  EXPECT_EQ(r.cycles[1].gvd_added[1], (DebugCircle{1.1, 2.9, 0.2, 3}));
  EXPECT_TRUE(r.cycles[1].topo_added.empty());
  EXPECT_TRUE(r.cycles[1].topo_removed.empty());
  ASSERT_EQ(r.cycles[1].edges_added.size(), 1u);
  EXPECT_EQ(r.cycles[1].edges_added[0].id, 1);
  EXPECT_TRUE(r.cycles[1].edges_removed.empty());
  // Cycle 2: no map change, edge 0 removed.
  EXPECT_TRUE(r.cycles[2].map_runs.empty());
  EXPECT_TRUE(r.cycles[2].edges_added.empty());
  EXPECT_EQ(r.cycles[2].edges_removed, (std::vector<int>{0}));
}

TEST(ReplayRecorder, RoundsToThePrecisionOfTheFile) {
  const HandRun run;
  const DebugCandidate& c = *run.replay.cycles[0].chosen;
  EXPECT_EQ(c.term("D_t"), 0.7906);      // 1e-4
  EXPECT_EQ(c.term("theta_t"), 0.1235);  // 1e-4 rad
  const std::string text = replayText(run.replay);
  EXPECT_NE(text.find("\"terms\":{\"D_t\":0.7906,\"theta_t\":0.1235}"), std::string::npos) << text;
  EXPECT_NE(text.find("\"units\":{\"D_t\":\"m\",\"theta_t\":\"rad\"}"), std::string::npos);
  EXPECT_NE(text.find("\"note\":\"costlier\""), std::string::npos);
}

TEST(Replay, TextRoundTripIsExact) {
  const HandRun run;
  const std::string text = replayText(run.replay);
  // Header, three cycles, end.
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 5);
  const Replay back = parseReplay(text);
  EXPECT_EQ(back, run.replay);
  EXPECT_EQ(back.cycles[1].status, PlanStatus::Done);
  EXPECT_FALSE(back.cycles[1].chosen.has_value());
  EXPECT_EQ(back.cycles[0].stage_ms, run.plans[0].debug.stage_ms);
  EXPECT_EQ(back.end.end_reason, "no_frontier");
  EXPECT_EQ(back.end.trajectory.size(), 2u);
}

TEST(Replay, StateRebuildsEveryRecordedCycle) {
  const HandRun run;
  const Replay back = parseReplay(replayText(run.replay));
  ReplayState state(back.info);
  for (std::size_t k = 0; k < back.cycles.size(); ++k) {
    state.apply(back.cycles[k]);
    EXPECT_EQ(state.map().data(), run.maps[k].data()) << "cycle " << k;
    EXPECT_EQ(state.gvdNodes().size(), gvdOf(run.plans[k]).size());
    for (const DebugCircle& n : gvdOf(run.plans[k])) {
      ASSERT_EQ(state.gvdNodes().count(n.id), 1u);
      EXPECT_EQ(state.gvdNodes().at(n.id), n);
    }
    EXPECT_EQ(state.edges().size(), edgesOf(run.plans[k]).size());
  }
  EXPECT_EQ(state.edges().count(1), 1u);
  EXPECT_EQ(state.edges().at(1).size(), 3u);
}

TEST(Replay, FileRoundTripAndAtomicWrite) {
  const HandRun run;
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "gvdtg_replay_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "replay.jsonl").string();
  writeReplay(path, run.replay);
  EXPECT_EQ(readReplay(path), run.replay);
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename(), "replay.jsonl") << "leftover temporary file";
  }
  std::filesystem::remove_all(dir);
  EXPECT_THROW(readReplay(path), IoError);
}

// Seeded property: random maps and layers over many cycles are rebuilt exactly from the text.
TEST(Replay, RandomEpisodesRebuildExactly) {
  for (const unsigned seed : {1u, 2u, 3u}) {
    std::mt19937 rng(seed);
    ReplayInfo info = smallInfo();
    info.width = 23;
    info.height = 17;
    ReplayRecorder rec(info);
    OccupancyGrid m = grid(info);
    std::vector<OccupancyGrid> maps;
    std::vector<Plan> plans;
    std::uniform_int_distribution<int> cell(0, info.width * info.height - 1), state(0, 2), count(0, 40);
    std::uniform_int_distribution<int> id(0, 30);
    std::uniform_real_distribution<double> coord(-5.0, 5.0);
    auto mm = [&] { return std::round(coord(rng) * 1000.0) / 1000.0; };
    for (int k = 0; k < 40; ++k) {
      for (int n = count(rng); n > 0; --n)
        m.data()[static_cast<std::size_t>(cell(rng))] = static_cast<CellState>(state(rng));
      Plan p;
      p.status = PlanStatus::Goal;
      std::map<int, DebugCircle> nodes;
      for (int n = count(rng); n > 0; --n) {
        const int i = id(rng);
        nodes[i] = {mm(), mm(), std::abs(mm()), i};
      }
      for (const auto& [i, c] : nodes) p.debug.circleLayer("gvd_nodes").push_back(c);
      for (int n = count(rng) / 8; n > 0; --n) p.debug.polylineLayer("edges").push_back({{mm(), mm()}, {mm(), mm()}});
      maps.push_back(m);
      plans.push_back(p);
      record(rec, k, m, p);
    }
    rec.finish(sim::Metrics{});
    const Replay back = parseReplay(replayText(rec.replay()));
    ASSERT_EQ(back, rec.replay()) << "seed " << seed;
    ReplayState s(back.info);
    for (std::size_t k = 0; k < back.cycles.size(); ++k) {
      s.apply(back.cycles[k]);
      ASSERT_EQ(s.map().data(), maps[k].data()) << "seed " << seed << " cycle " << k;
      std::map<int, DebugCircle> expect;
      for (const DebugCircle& c : gvdOf(plans[k])) expect[c.id] = c;
      ASSERT_EQ(s.gvdNodes(), expect) << "seed " << seed << " cycle " << k;
      auto flat = [](const std::vector<Point2>& line) {
        std::vector<double> v;
        for (const Point2& q : line) v.insert(v.end(), {q.x, q.y});
        return v;
      };
      std::set<std::vector<double>> lines, got;
      for (const auto& line : edgesOf(plans[k])) lines.insert(flat(line));
      for (const auto& [i, line] : s.edges()) got.insert(flat(line));
      ASSERT_EQ(got, lines) << "seed " << seed << " cycle " << k;
    }
  }
}

std::string errorOf(const std::string& text) {
  try {
    parseReplay(text, "r.jsonl");
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}

TEST(Replay, MalformedTextNamesTheLine) {
  const HandRun run;
  const std::string text = replayText(run.replay);
  const std::size_t end_line = text.rfind('\n', text.size() - 2);
  EXPECT_NE(errorOf(text.substr(0, end_line + 1)).find("no end line"), std::string::npos);
  EXPECT_NE(errorOf("").find("no header"), std::string::npos);
  std::string bad_version = text;
  bad_version.replace(bad_version.find("\"version\":2"), 11, "\"version\":9");
  EXPECT_NE(errorOf(bad_version).find("r.jsonl line 1: version 9"), std::string::npos);
  // A run beyond the 24 cells of the grid, on line 2.
  std::string outside = text;
  outside.replace(outside.find("\"map\":[0,3,1"), 12, "\"map\":[30,3,1");
  EXPECT_NE(errorOf(outside).find("r.jsonl line 2: 'map' run leaves the grid"), std::string::npos);
  std::string not_json = text;
  not_json.insert(text.find('\n') + 1, "{oops\n");
  EXPECT_NE(errorOf(not_json).find("r.jsonl line 2: not JSON"), std::string::npos);
  std::string no_key = text;
  no_key.replace(no_key.find("\"plan_ms\""), 9, "\"plan_xx\"");
  EXPECT_NE(errorOf(no_key).find("line 2: missing key 'plan_ms'"), std::string::npos);
  std::string bad_terms = text;
  const std::string terms = "\"terms\":{\"D_t\":0.7906,\"theta_t\":0.1235}";
  bad_terms.replace(bad_terms.find(terms), terms.size(), "\"terms\":7");
  EXPECT_NE(errorOf(bad_terms).find("line 2: a candidate's 'terms' must be an object"), std::string::npos);
}

TEST(ReplayRecorder, RejectsAMapOfAnotherSize) {
  ReplayRecorder rec(smallInfo());
  const OccupancyGrid other(5, 4, 0.5);
  const Plan p;
  EXPECT_THROW(rec.addCycle(sim::PlanCycle{0.0, Pose2{}, other, p, 0.0, 0.0}), InvalidParamsError);
  ReplayInfo empty = smallInfo();
  empty.width = 0;
  EXPECT_THROW(ReplayRecorder{empty}, InvalidParamsError);
}

}  // namespace
}  // namespace gvdtg::io
