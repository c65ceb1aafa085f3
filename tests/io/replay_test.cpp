// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/io/replay.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <utility>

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

// A cycle's change of a layer; an unchanged layer's is empty.
const ReplayLayerDelta<DebugCircle>& circlesOf(const ReplayCycle& c, std::string_view name) {
  static const ReplayLayerDelta<DebugCircle> none;
  const auto* d = c.circleDelta(name);
  return d ? *d : none;
}
const ReplayLayerDelta<ReplayPolyline>& polylinesOf(const ReplayCycle& c, std::string_view name) {
  static const ReplayLayerDelta<ReplayPolyline> none;
  const auto* d = c.polylineDelta(name);
  return d ? *d : none;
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

void record(ReplayRecorder& rec, double t, const OccupancyGrid& map, const Plan& plan,
            std::vector<sim::Disk> movers = {}, std::vector<sim::DoorSpan> closed_doors = {}) {
  sim::PlanCycle c{t, Pose2{0.25, 2.75, 0.5}, map, plan, 1.5, 0.25};
  c.movers = std::move(movers);
  c.closed_doors = std::move(closed_doors);
  rec.addCycle(c);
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
    DebugCandidate dropped;
    dropped.target = {2.0, 0.5};
    dropped.id = 7;
    dropped.note = "no route: behind a slit";
    p0.debug.dropped = {dropped};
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
    // A person at (0.8, 1.2) and a closed door from (1.5, 0) to (1.5, 0.5), rounded to the mm.
    record(rec, 1.0, m, p1, {{{0.80004, 1.2}, 0.25}}, {{{1.5, 0.0}, {1.5, 0.50001}}});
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
  EXPECT_EQ(circlesOf(r.cycles[0], "gvd_nodes").added.size(), 2u);
  EXPECT_TRUE(circlesOf(r.cycles[0], "gvd_nodes").removed.empty());
  EXPECT_EQ(circlesOf(r.cycles[0], "topo_nodes").added, (std::vector<DebugCircle>{{0.3, 2.3, 0.0, 0}}));
  ASSERT_EQ(polylinesOf(r.cycles[0], "edges").added.size(), 1u);
  EXPECT_EQ(polylinesOf(r.cycles[0], "edges").added[0].id, 0);
  // Cycle 1: index 3 Free, indices 16, 17 (= 2·6 + 4, 5) Occupied.
  const std::vector<CellRun> runs1{{3, 1, CellState::Free}, {16, 2, CellState::Occupied}};
  EXPECT_EQ(r.cycles[1].map_runs, runs1);
  const auto& gvd1 = circlesOf(r.cycles[1], "gvd_nodes");
  EXPECT_EQ(gvd1.removed, (std::vector<int>{1, 2}));
  ASSERT_EQ(gvd1.added.size(), 2u);
  EXPECT_EQ(gvd1.added[0], (DebugCircle{0.7, 2.4, 0.25, 2}));
  EXPECT_EQ(gvd1.added[1], (DebugCircle{1.1, 2.9, 0.2, 3}));
  EXPECT_EQ(r.cycles[1].circleDelta("topo_nodes"), nullptr) << "an unchanged layer has no delta";
  ASSERT_EQ(polylinesOf(r.cycles[1], "edges").added.size(), 1u);
  EXPECT_EQ(polylinesOf(r.cycles[1], "edges").added[0].id, 1);
  EXPECT_TRUE(polylinesOf(r.cycles[1], "edges").removed.empty());
  // Cycle 2: no map change, edge 0 removed.
  EXPECT_TRUE(r.cycles[2].map_runs.empty());
  EXPECT_TRUE(r.cycles[2].circles.empty());
  EXPECT_TRUE(polylinesOf(r.cycles[2], "edges").added.empty());
  EXPECT_EQ(polylinesOf(r.cycles[2], "edges").removed, (std::vector<int>{0}));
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
  ASSERT_EQ(back.cycles[0].dropped.size(), 1u);
  EXPECT_EQ(back.cycles[0].dropped[0].note, "no route: behind a slit");
  EXPECT_EQ(back.cycles[0].dropped[0].id, 7);
  EXPECT_EQ(back.end.end_reason, "no_frontier");
  EXPECT_EQ(back.end.trajectory.size(), 2u);
  // The world of a fault run: only where it was given, rounded to the file's millimetres.
  EXPECT_TRUE(back.cycles[0].movers.empty());
  ASSERT_EQ(back.cycles[1].movers.size(), 1u);
  EXPECT_EQ(back.cycles[1].movers[0], (sim::Disk{{0.8, 1.2}, 0.25}));
  ASSERT_EQ(back.cycles[1].closed_doors.size(), 1u);
  EXPECT_EQ(back.cycles[1].closed_doors[0], (sim::DoorSpan{{1.5, 0.0}, {1.5, 0.5}}));
  EXPECT_NE(text.find("\"movers\":[0.8,1.2,0.25]"), std::string::npos);
  EXPECT_NE(text.find("\"closed_doors\":[1.5,0.0,1.5,0.5]"), std::string::npos);
}

TEST(Replay, StateRebuildsEveryRecordedCycle) {
  const HandRun run;
  const Replay back = parseReplay(replayText(run.replay));
  ReplayState state(back.info);
  for (std::size_t k = 0; k < back.cycles.size(); ++k) {
    state.apply(back.cycles[k]);
    EXPECT_EQ(state.map().data(), run.maps[k].data()) << "cycle " << k;
    const ReplayState::Circles& gvd = state.circleLayer("gvd_nodes");
    EXPECT_EQ(gvd.size(), gvdOf(run.plans[k]).size());
    for (const DebugCircle& n : gvdOf(run.plans[k])) {
      ASSERT_EQ(gvd.count(n.id), 1u);
      EXPECT_EQ(gvd.at(n.id), n);
    }
    EXPECT_EQ(state.circleLayer("topo_nodes").size(), 1u);
    EXPECT_EQ(state.polylineLayer("edges").size(), edgesOf(run.plans[k]).size());
  }
  EXPECT_EQ(state.polylineLayer("edges").count(1), 1u);
  EXPECT_EQ(state.polylineLayer("edges").at(1).size(), 3u);
  EXPECT_TRUE(state.circleLayer("no_such_layer").empty());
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
      // A layer of another name that comes and goes.
      if (count(rng) % 3 != 0) {
        for (int n = count(rng) / 8; n > 0; --n) p.debug.polylineLayer("walls").push_back({{mm(), mm()}, {mm(), mm()}});
      }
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
      ASSERT_EQ(s.circleLayer("gvd_nodes"), expect) << "seed " << seed << " cycle " << k;
      auto flat = [](const std::vector<Point2>& line) {
        std::vector<double> v;
        for (const Point2& q : line) v.insert(v.end(), {q.x, q.y});
        return v;
      };
      std::set<std::vector<double>> lines, got;
      for (const auto& line : edgesOf(plans[k])) lines.insert(flat(line));
      for (const auto& [i, line] : s.polylineLayer("edges")) got.insert(flat(line));
      ASSERT_EQ(got, lines) << "seed " << seed << " cycle " << k;
      std::set<std::vector<double>> walls, got_walls;
      if (const auto* l = std::as_const(plans[k]).debug.polylineLayer("walls")) {
        for (const auto& line : *l) walls.insert(flat(line));
      }
      for (const auto& [i, line] : s.polylineLayer("walls")) got_walls.insert(flat(line));
      ASSERT_EQ(got_walls, walls) << "seed " << seed << " cycle " << k;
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
  bad_version.replace(bad_version.find("\"version\":3"), 11, "\"version\":9");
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
  std::string bad_layers = text;
  bad_layers.replace(bad_layers.find("\"circles\":{"), 11, "\"circles\":7,\"x\":{");
  EXPECT_NE(errorOf(bad_layers).find("line 2: 'circles' must be an object"), std::string::npos);
  std::string bad_movers = text;
  const std::string movers = "\"movers\":[0.8,1.2,0.25]";
  bad_movers.replace(bad_movers.find(movers), movers.size(), "\"movers\":[0.8,1.2]");
  EXPECT_NE(errorOf(bad_movers).find("line 3: 'movers' must hold a multiple of 3 values"), std::string::npos)
      << errorOf(bad_movers);
  std::string bad_circle = text;
  bad_circle.replace(bad_circle.find("[1,0.1,2.1,0.3]"), 15, "[1,0.1,2.1]");
  EXPECT_NE(errorOf(bad_circle).find("line 2: 'circles.gvd_nodes.add' entries must be [id, x, y, r]"),
            std::string::npos)
      << errorOf(bad_circle);
}

// Layers are recorded by whatever name the planner gives them, not only the gvdtg planner's.
TEST(Replay, TheExplorationBoundaryRoundTripsAndIsOmittedWithoutOne) {
  HandRun run;
  EXPECT_EQ(replayText(run.replay).find("boundary"), std::string::npos);
  run.replay.info.boundary = {{0.0, 0.0}, {1.2, 0.0}, {1.2, 0.9}};
  const std::string text = replayText(run.replay);
  EXPECT_NE(text.find("\"boundary\":[[0.0,0.0],[1.2,0.0],[1.2,0.9]]"), std::string::npos) << text.substr(0, 400);
  EXPECT_EQ(parseReplay(text).info.boundary, run.replay.info.boundary);
  std::string bad = text;
  bad.replace(bad.find("[1.2,0.9]"), 9, "[1.2]");
  EXPECT_NE(errorOf(bad).find("'boundary' must be a list of [x, y] pairs"), std::string::npos) << errorOf(bad);
}

TEST(Replay, AnyNamedLayerRoundTripsByName) {
  const ReplayInfo info = smallInfo();
  ReplayRecorder rec(info);
  const OccupancyGrid m = grid(info);
  Plan p0;
  p0.debug.circleLayer("rooms") = {{0.5, 2.5, 1.25, 4}, {1.5, 3.0, 0.0, 9}};
  p0.debug.polylineLayer("corridors") = {{{0.0, 2.0}, {1.0, 2.5}, {1.5, 3.0}}};
  p0.debug.circleLayer("rooms_again").push_back({0.1, 2.1, 0.1, 1});
  record(rec, 0.0, m, p0);
  Plan p1 = p0;
  p1.debug.circleLayer("rooms") = {{1.5, 3.0, 0.0, 9}};         // room 4 gone
  p1.debug.circles.erase(p1.debug.circles.begin() + 1);         // "rooms_again" no longer given
  p1.debug.circles.push_back({"rooms", {{9.0, 9.0, 9.0, 7}}});  // a repeated name: not recorded
  record(rec, 1.0, m, p1);
  rec.finish(sim::Metrics{});

  const std::string text = replayText(rec.replay());
  EXPECT_NE(text.find("\"circles\":{\"rooms\":{\"add\":[[4,0.5,2.5,1.25],[9,1.5,3.0,0.0]],\"del\":[]}"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("\"polylines\":{\"corridors\":{\"add\":[[0,0.0,2.0,1.0,2.5,1.5,3.0]],\"del\":[]}}"),
            std::string::npos)
      << text;
  const Replay back = parseReplay(text);
  ASSERT_EQ(back, rec.replay());
  ASSERT_EQ(back.cycles.size(), 2u);
  ASSERT_EQ(back.cycles[0].circles.size(), 2u);
  EXPECT_EQ(back.cycles[0].circles[0].name, "rooms");
  EXPECT_EQ(back.cycles[0].circles[1].name, "rooms_again");
  EXPECT_EQ(circlesOf(back.cycles[1], "rooms").removed, (std::vector<int>{4}));
  EXPECT_TRUE(circlesOf(back.cycles[1], "rooms").added.empty());
  EXPECT_EQ(circlesOf(back.cycles[1], "rooms_again").removed, (std::vector<int>{1}));
  EXPECT_EQ(back.cycles[1].polylineDelta("corridors"), nullptr);

  ReplayState s(back.info);
  s.apply(back.cycles[0]);
  EXPECT_EQ(s.circleLayer("rooms"), (ReplayState::Circles{{4, {0.5, 2.5, 1.25, 4}}, {9, {1.5, 3.0, 0.0, 9}}}));
  EXPECT_EQ(s.polylineLayer("corridors"), (ReplayState::Polylines{{0, {{0.0, 2.0}, {1.0, 2.5}, {1.5, 3.0}}}}));
  s.apply(back.cycles[1]);
  EXPECT_EQ(s.circleLayer("rooms"), (ReplayState::Circles{{9, {1.5, 3.0, 0.0, 9}}}));
  EXPECT_TRUE(s.circleLayer("rooms_again").empty());
  EXPECT_EQ(s.polylineLayer("corridors").size(), 1u);
  EXPECT_TRUE(s.circleLayer("gvd_nodes").empty());
}

// A version 2 file: its three fixed layers are read as the named layers of the gvdtg planner.
TEST(Replay, ReadsAVersion2File) {
  const std::string header =
      R"({"type":"header","format":"gvdtg-replay","version":2,"map":"hand","planner":"gvdtg","seed":7,)"
      R"("width":6,"height":4,"resolution":0.5,"origin":[-1.0,2.0],"start":[0.25,2.75,0.5],)"
      R"("time_limit_s":60.0,"coverage_target":0.95,"cell_states":["unknown","free","occupied"]})";
  const std::string cycle =
      [](int i, const std::string& layers) {
        return R"({"type":"cycle","i":)" + std::to_string(i) +
               R"(,"t":0.0,"pose":[0.25,2.75,0.5],"coverage":0.5,"plan_ms":1.5,"stages":{},"status":"done",)"
               R"("reason":"","map":[0,3,1],)" +
               layers + R"("frontiers":[],"blacklisted":[],"path":[],"runners_up":[]})";
      }(0, R"("gvd":{"add":[[1,0.1,2.1,0.3]],"del":[]},"topo":{"add":[[0,0.3,2.3]],"del":[]},)"
           R"("edges":{"add":[[0,0.1,2.1,0.6,2.4]],"del":[]},)");
  const std::string end =
      R"({"type":"end","end_reason":"no_frontier","success":false,"coverage":0.5,"exploration_time_s":2.0,)"
      R"("distance_m":0.3,"coverage_curve":[],"trajectory":[]})";
  const Replay r = parseReplay(header + "\n" + cycle + "\n" + end + "\n", "v2.jsonl");
  ASSERT_EQ(r.cycles.size(), 1u);
  EXPECT_EQ(circlesOf(r.cycles[0], "gvd_nodes").added, (std::vector<DebugCircle>{{0.1, 2.1, 0.3, 1}}));
  EXPECT_EQ(circlesOf(r.cycles[0], "topo_nodes").added, (std::vector<DebugCircle>{{0.3, 2.3, 0.0, 0}}));
  ASSERT_EQ(polylinesOf(r.cycles[0], "edges").added.size(), 1u);
  EXPECT_EQ(polylinesOf(r.cycles[0], "edges").added[0], (ReplayPolyline{0, {{0.1, 2.1}, {0.6, 2.4}}}));
  ReplayState s(r.info);
  s.apply(r.cycles[0]);
  EXPECT_EQ(s.circleLayer("gvd_nodes").size(), 1u);
  EXPECT_EQ(s.circleLayer("topo_nodes").size(), 1u);
  EXPECT_EQ(s.polylineLayer("edges").size(), 1u);
  // Written again, it is a current-version file holding the same layers.
  const std::string again = replayText(r);
  EXPECT_NE(again.find("\"version\":3"), std::string::npos);
  EXPECT_EQ(parseReplay(again), r);
}

TEST(Replay, AnotherVersionIsRefusedNamingTheFileAndVersion) {
  const HandRun run;
  std::string text = replayText(run.replay);
  text.replace(text.find("\"version\":3"), 11, "\"version\":1");
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "gvdtg_replay_version_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "old.jsonl").string();
  std::ofstream(path) << text;
  std::string what;
  try {
    readReplay(path);
  } catch (const IoError& e) {
    what = e.what();
  }
  std::filesystem::remove_all(dir);
  EXPECT_NE(what.find(path), std::string::npos) << what;
  EXPECT_NE(what.find("version 1 is not supported (this reader reads 2 and 3)"), std::string::npos) << what;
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
