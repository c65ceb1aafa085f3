// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/topology/mean_shift.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>

#include "gvdtg/common/error.hpp"
#include "topology/topology_test_util.hpp"

namespace gvdtg::topology {
namespace {

using testing::gridFromAscii;
using testing::nodeAt;

ConnectivityOracle plainOracle(const OccupancyGrid& g) {
  ConnectivityParams p;
  p.robot_radius_m = 0.0;
  ConnectivityOracle o(p);
  o.reset(g);
  return o;
}

// r_m capped at r_m over the 0.99-quantile of the pairwise distances: r_m itself in a scene that
// spans more (the tests assert it), else about the scene's extent.
MeanShiftParams fixedBandwidth(double r_m, bool constrained) {
  MeanShiftParams p;
  p.quantile = 0.99;
  p.bandwidth_max_m = r_m;
  p.constrained = constrained;
  return p;
}

// Invariants every constrained clustering must satisfy.
void expectInvariants(const MeanShift& ms, ConnectivityOracle& o, bool exact_label_rule) {
  const OccupancyGrid& g = o.grid();
  const auto centres = ms.topoNodes();
  std::map<int, const TopoNode*> by_id;
  std::set<int> seen;
  for (const TopoNode& t : centres) {
    by_id[t.id] = &t;
    ASSERT_TRUE(g.inBounds(t.cell));
    EXPECT_EQ(g.at(t.cell), CellState::Free) << "centre " << t.id << " in a non-free cell";
    EXPECT_TRUE(o.passable(t.cell));
    EXPECT_FALSE(t.members.empty());
    for (const int m : t.members) {
      EXPECT_TRUE(seen.insert(m).second) << "node " << m << " in two clusters";
      EXPECT_EQ(ms.labelOf(m), t.id);
    }
  }
  std::size_t stranded = 0;
  for (const auto& [id, n] : ms.nodes()) {
    const int l = ms.labelOf(id);
    if (l < 0) {
      EXPECT_FALSE(o.passable(n.cell)) << "passable node " << id << " has no label";
      ++stranded;
      continue;
    }
    ASSERT_TRUE(by_id.count(l));
    EXPECT_TRUE(o.connectedUncached(n.cell, by_id.at(l)->cell)) << "node " << id << " not connected to its centre";
    if (exact_label_rule) {
      double best = std::numeric_limits<double>::infinity();
      for (const TopoNode& t : centres) {
        if (o.connectedUncached(n.cell, t.cell)) best = std::min(best, distance(n.position, t.position));
      }
      EXPECT_NEAR(distance(n.position, by_id.at(l)->position), best, 1e-9) << "label rule violated for node " << id;
    }
  }
  EXPECT_EQ(seen.size() + stranded, ms.nodes().size());
}

TEST(BandwidthTest, ExactQuantileOfHandComputedDistances) {
  // Points at x = 0, 1, 2, 3: distances {1,1,1,2,2,3}.
  const std::vector<Point2> pts{{0, 0}, {1, 0}, {2, 0}, {3, 0}};
  EXPECT_DOUBLE_EQ(pairwiseDistanceQuantile(pts, 0.3, 100, 1000, 1), 1.0);  // rank 1.5 between 1 and 1
  EXPECT_DOUBLE_EQ(pairwiseDistanceQuantile(pts, 0.5, 100, 1000, 1), 1.5);  // rank 2.5 between 1 and 2
  EXPECT_DOUBLE_EQ(pairwiseDistanceQuantile(pts, 0.9, 100, 1000, 1), 2.5);  // rank 4.5 between 2 and 3
  EXPECT_DOUBLE_EQ(pairwiseDistanceQuantile({{1, 1}}, 0.3, 100, 1000, 1), 0.0);
  EXPECT_THROW(pairwiseDistanceQuantile(pts, 1.0, 100, 1000, 1), InvalidParamsError);
}

TEST(BandwidthTest, SampledQuantileIsWithinOnePercentOfExact) {
  std::uniform_real_distribution<double> ux(0.0, 20.0);
  std::uniform_real_distribution<double> uy(0.0, 10.0);
  for (const std::uint32_t seed : {1u, 2u, 3u}) {
    std::mt19937 rng(seed);
    std::vector<Point2> pts(3000);
    for (auto& p : pts) p = {ux(rng), uy(rng)};
    const double exact = pairwiseDistanceQuantile(pts, 0.3, 5000, 1000, seed);
    const double sampled = pairwiseDistanceQuantile(pts, 0.3, 2000, 200000, seed);
    EXPECT_NEAR(sampled / exact, 1.0, 0.01) << "exact " << exact << " sampled " << sampled;
    // Rank of the estimate within the exact distribution: q ± 4σ with σ = sqrt(q(1-q)/m).
    std::size_t below = 0;
    std::size_t total = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      for (std::size_t j = i + 1; j < pts.size(); ++j, ++total) below += distance(pts[i], pts[j]) < sampled ? 1 : 0;
    }
    const double rank = static_cast<double>(below) / static_cast<double>(total);
    EXPECT_NEAR(rank, 0.3, 4.0 * std::sqrt(0.3 * 0.7 / 200000.0));
  }
}

// Paper Fig. mean_shift case 1: two GVD nodes either side of a thin wall.
TEST(MeanShiftTest, ThinWallCasePlainAveragesOntoWallConstrainedDoesNot) {
  std::vector<std::string> rows(11, std::string(21, '.'));
  for (auto& r : rows) r[10] = '#';
  const OccupancyGrid g = gridFromAscii(rows);
  ConnectivityOracle o = plainOracle(g);
  const std::vector<GvdNode> nodes{nodeAt(g, 0, 8, 5, 0.1), nodeAt(g, 1, 12, 5, 0.1)};
  MeanShift plain(fixedBandwidth(0.3, false));
  plain.compute(nodes, o);
  // One pair: r_m is its distance, so each node's window holds the other.
  ASSERT_DOUBLE_EQ(plain.bandwidth(), distance(nodes[0].position, nodes[1].position));
  const auto pc = plain.topoNodes();
  ASSERT_EQ(pc.size(), 1u);
  EXPECT_EQ(g.at(pc[0].cell), CellState::Occupied) << "plain mean shift should land on the wall";
  EXPECT_EQ(pc[0].cell, (CellIndex{10, 5}));

  MeanShift cons(fixedBandwidth(0.3, true));
  cons.compute(nodes, o);
  ASSERT_DOUBLE_EQ(cons.bandwidth(), plain.bandwidth());
  const auto cc = cons.topoNodes();
  ASSERT_EQ(cc.size(), 2u);
  for (const auto& t : cc) EXPECT_EQ(g.at(t.cell), CellState::Free);
  EXPECT_NE(cons.labelOf(0), cons.labelOf(1));
  expectInvariants(cons, o, true);
}

// Paper Fig. mean_shift case 2: a sparse room next to a dense one, a wall between (door far away).
TEST(MeanShiftTest, RoomCasePlainPullsAcrossWallConstrainedKeepsRoomsApart) {
  std::vector<std::string> rows(30, std::string(60, '.'));
  for (int r = 5; r < 30; ++r) rows[static_cast<std::size_t>(r)][30] = '#';  // door at the top rows
  const OccupancyGrid g = gridFromAscii(rows);
  ConnectivityOracle o = plainOracle(g);
  std::vector<GvdNode> nodes;
  int id = 0;
  for (int x = 22; x <= 26; ++x) {
    for (int y = 5; y <= 9; ++y) nodes.push_back(nodeAt(g, id++, x, y, 0.1));  // dense room A
  }
  const int first_b = id;
  for (int y = 6; y <= 8; ++y) nodes.push_back(nodeAt(g, id++, 33, y, 0.1));  // sparse room B
  auto roomOf = [](const TopoNode& t) { return t.cell.x < 30 ? 'A' : 'B'; };

  MeanShift plain(fixedBandwidth(0.5, false));
  plain.compute(nodes, o);
  ASSERT_DOUBLE_EQ(plain.bandwidth(), 0.5);
  int pulled = 0;
  for (int b = first_b; b < id; ++b) pulled += roomOf(*plain.topoNode(plain.labelOf(b))) == 'A' ? 1 : 0;
  EXPECT_EQ(pulled, 3) << "plain mean shift should attract room B's nodes into room A";

  MeanShift cons(fixedBandwidth(0.5, true));
  cons.compute(nodes, o);
  ASSERT_DOUBLE_EQ(cons.bandwidth(), 0.5);
  expectInvariants(cons, o, true);
  std::set<int> a_labels;
  std::set<int> b_labels;
  for (int n = 0; n < id; ++n) {
    const TopoNode t = *cons.topoNode(cons.labelOf(n));
    EXPECT_EQ(roomOf(t), n < first_b ? 'A' : 'B') << "node " << n;
    (n < first_b ? a_labels : b_labels).insert(t.id);
  }
  EXPECT_EQ(a_labels.size(), 1u);
  EXPECT_EQ(b_labels.size(), 1u);
}

TEST(MeanShiftTest, RandomMapsSatisfyInvariantsAndLabelRule) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 6; ++trial) {
    const OccupancyGrid g = testing::randomMap(rng, 80, 60, 14, 2);
    ConnectivityOracle o{ConnectivityParams{}};
    o.reset(g);
    std::vector<GvdNode> nodes = testing::randomNodes(rng, g, 150, 0.15);
    // A few nodes too close to walls for the robot disk: they must end up stranded.
    for (GvdNode& n : testing::randomNodes(rng, g, 5, 0.0, 1000)) {
      if (!o.passable(n.cell)) nodes.push_back(n);
    }
    MeanShift ms;
    const MeanShiftStats& s = ms.compute(nodes, o);
    EXPECT_TRUE(s.full_recluster);
    EXPECT_GT(s.bandwidth_m, 0.0);
    EXPECT_GT(s.centres, 0u);
    EXPECT_LT(s.centres, nodes.size());
    expectInvariants(ms, o, true);
    // centre() reads what topoNode() reports, without the members.
    for (const TopoNode& t : ms.topoNodes()) {
      Point2 p;
      CellIndex c;
      ASSERT_TRUE(ms.centre(t.id, p, c));
      EXPECT_EQ(p, t.position);
      EXPECT_EQ(c, t.cell);
    }
    Point2 p;
    CellIndex c;
    EXPECT_FALSE(ms.centre(-1, p, c));
  }
}

TEST(MeanShiftTest, FarAdditionTouchesOnlyItsNeighbourhood) {
  const OccupancyGrid g(200, 20, 0.05, {}, CellState::Free);
  ConnectivityOracle o = plainOracle(g);
  std::vector<GvdNode> nodes;
  for (int x = 5; x < 60; x += 3) nodes.push_back(nodeAt(g, static_cast<int>(nodes.size()), x, 10, 0.4));
  MeanShift ms(fixedBandwidth(0.5, true));
  ms.compute(nodes, o);
  ASSERT_DOUBLE_EQ(ms.bandwidth(), 0.5);
  const auto before = ms.topoNodes();
  const MeanShiftStats& s = ms.update({nodeAt(g, 500, 150, 10, 0.4)}, {}, MapDelta{}, o);
  EXPECT_FALSE(s.full_recluster);
  EXPECT_EQ(s.seeds_run, 1u);
  EXPECT_EQ(s.centres_created, 1u);
  EXPECT_EQ(s.centres_removed, 0u);
  const auto after = ms.topoNodes();
  ASSERT_EQ(after.size(), before.size() + 1);
  for (std::size_t i = 0; i < before.size(); ++i) {
    EXPECT_EQ(after[i].id, before[i].id);
    EXPECT_EQ(after[i].members, before[i].members);
  }
  EXPECT_EQ(after.back().members, std::vector<int>{500});
  expectInvariants(ms, o, true);
  // Removing it again drops its centre and leaves the rest alone.
  const MeanShiftStats& s2 = ms.update({}, {500}, MapDelta{}, o);
  EXPECT_EQ(s2.centres_removed, 1u);
  EXPECT_EQ(ms.topoNodes().size(), before.size());
}

TEST(MeanShiftTest, WallAppearingBetweenNodeAndCentreRelabels) {
  OccupancyGrid g(60, 20, 0.05, {}, CellState::Free);
  ConnectivityParams cp;
  cp.robot_radius_m = 0.0;
  ConnectivityOracle o(cp);
  o.update(g, diff(OccupancyGrid{}, g));
  std::vector<GvdNode> nodes;
  for (int x = 20; x <= 40; x += 2) nodes.push_back(nodeAt(g, static_cast<int>(nodes.size()), x, 10, 0.3));
  MeanShift ms(fixedBandwidth(1.0, true));
  ms.compute(nodes, o);
  ASSERT_GT(ms.bandwidth(), 0.9);        // about the row's length (1 m)
  ASSERT_EQ(ms.topoNodes().size(), 1u);  // one open room: one centre near x = 30
  OccupancyGrid walled = g;
  for (int y = 0; y < 20; ++y) walled(31, y) = CellState::Occupied;
  const MapDelta md = o.update(walled, diff(g, walled));
  ASSERT_FALSE(md.changed.empty());
  const MeanShiftStats& s = ms.update({}, {}, md, o);
  EXPECT_FALSE(s.full_recluster);
  EXPECT_GT(s.seeds_run, 0u);
  EXPECT_LT(s.seeds_run, nodes.size());
  expectInvariants(ms, o, false);
  std::set<int> left;
  std::set<int> right;
  for (const GvdNode& n : nodes) (n.cell.x < 31 ? left : right).insert(ms.labelOf(n.id));
  for (const int l : left) EXPECT_FALSE(right.count(l)) << "one centre on both sides of the new wall";
}

TEST(MeanShiftTest, MaskChangesFarFromCentresReachTheNodesTheyConcern) {
  // One long open room, one wide bandwidth: few centres, long node-to-centre segments.
  // (1) A short wall far from every centre cuts some of those segments: the nodes it cuts must
  //     be relabelled (each node stays connected to its centre).
  // (2) Two stranded nodes far apart are freed in one change: both must get a label (the change
  //     box spans them; its middle is far from either).
  OccupancyGrid g(240, 30, 0.05, {}, CellState::Free);
  ConnectivityParams cp;
  cp.robot_radius_m = 0.0;
  ConnectivityOracle o(cp);
  o.update(g, diff(OccupancyGrid{}, g));
  std::vector<GvdNode> nodes;
  for (int x = 10; x <= 230; x += 4) nodes.push_back(nodeAt(g, static_cast<int>(nodes.size()), x, 15, 0.3));
  MeanShift ms(fixedBandwidth(4.0, true));
  ms.compute(nodes, o);
  ASSERT_DOUBLE_EQ(ms.bandwidth(), 4.0);
  expectInvariants(ms, o, false);
  const auto centres = ms.topoNodes();
  ASSERT_LE(centres.size(), 3u);
  // A wall across the middle row, between two node columns, far from every centre.
  int wall_x = -1;
  for (int x = 30; x < 210 && wall_x < 0; x += 4) {
    const int wx = x + 2;
    bool far = true;
    for (const TopoNode& t : centres) far = far && std::abs(t.cell.x - wx) > 20;
    if (far) wall_x = wx;
  }
  ASSERT_GE(wall_x, 0);
  OccupancyGrid walled = g;
  for (int y = 10; y <= 20; ++y) walled(wall_x, y) = CellState::Occupied;
  MapDelta md = o.update(walled, diff(g, walled));
  ms.update({}, {}, md, o);
  expectInvariants(ms, o, false);
  // Strand two far-apart nodes, then free both at once.
  const GvdNode& a = nodes[3];
  const GvdNode& b = nodes[nodes.size() - 4];
  OccupancyGrid blocked = walled;
  blocked(a.cell.x, a.cell.y) = CellState::Occupied;
  blocked(b.cell.x, b.cell.y) = CellState::Occupied;
  md = o.update(blocked, diff(walled, blocked));
  ms.update({}, {}, md, o);
  EXPECT_LT(ms.labelOf(a.id), 0);
  EXPECT_LT(ms.labelOf(b.id), 0);
  md = o.update(walled, diff(blocked, walled));
  ms.update({}, {}, md, o);
  EXPECT_GE(ms.labelOf(a.id), 0);
  EXPECT_GE(ms.labelOf(b.id), 0);
  expectInvariants(ms, o, false);
}

TEST(MeanShiftTest, IncrementalExplorationKeepsInvariants) {
  std::mt19937 rng(9);
  const OccupancyGrid truth = testing::randomMap(rng, 120, 60, 20, 0);
  const std::vector<GvdNode> all = testing::randomNodes(rng, truth, 260, 0.15);
  ConnectivityOracle o{ConnectivityParams{}};
  OccupancyGrid known(truth.width(), truth.height(), truth.resolution());
  OccupancyGrid prev;
  MeanShift ms;
  std::set<int> held;
  bool saw_partial = false;
  for (int cycle = 0; cycle < 12; ++cycle) {
    const int reveal = 20 + 9 * cycle;
    for (int y = 0; y < truth.height(); ++y) {
      for (int x = 0; x < std::min(reveal, truth.width()); ++x) known(x, y) = truth(x, y);
    }
    const MapDelta md = o.update(known, diff(prev, known));
    prev = known;
    std::vector<GvdNode> added;
    for (const GvdNode& n : all) {
      if (n.cell.x < reveal - 3 && !held.count(n.id)) added.push_back(n);
    }
    std::vector<int> removed;
    for (const int id : held) {
      if (id % 17 == cycle) removed.push_back(id);  // the sampler occasionally retires nodes
    }
    const MeanShiftStats& s = ms.update(added, removed, md, o);
    for (const auto& n : added) held.insert(n.id);
    for (const int id : removed) held.erase(id);
    EXPECT_EQ(s.nodes, held.size());
    if (!s.full_recluster && s.seeds_run < s.nodes) saw_partial = true;
    expectInvariants(ms, o, false);
  }
  EXPECT_TRUE(saw_partial) << "every cycle re-clustered everything";
}

// stats().stranded (now the held count minus the label count) equals a from-scratch count of the
// unlabelled nodes on random incremental sequences, with walls stranding nodes and going again.
TEST(MeanShiftTest, StrandedCountMatchesAFreshCountOnRandomSequences) {
  for (const unsigned seed : {4u, 8u, 15u}) {
    std::mt19937 rng(seed);
    const OccupancyGrid truth = testing::randomMap(rng, 90, 50, 12, 0);
    const std::vector<GvdNode> all = testing::randomNodes(rng, truth, 150, 0.15);
    ConnectivityOracle o{ConnectivityParams{}};
    OccupancyGrid known = truth;
    OccupancyGrid prev;
    MeanShift ms;
    std::set<int> held;
    std::size_t stranded_seen = 0;
    for (int cycle = 0; cycle < 12; ++cycle) {
      // Block a few cells under held nodes, and clear earlier blocks now and then.
      if (cycle % 4 == 3) known = truth;
      for (const int id : held) {
        if (rng() % 10 == 0) {
          const CellIndex c = all[static_cast<std::size_t>(id)].cell;
          known(c.x, c.y) = CellState::Occupied;
        }
      }
      const MapDelta md = o.update(known, diff(prev, known));
      prev = known;
      std::vector<GvdNode> added;
      for (const GvdNode& n : all) {
        if (!held.count(n.id) && rng() % 3 == 0) added.push_back(n);
      }
      std::vector<int> removed;
      for (const int id : held) {
        if (rng() % 7 == 0) removed.push_back(id);
      }
      const MeanShiftStats& s = ms.update(added, removed, md, o);
      for (const auto& n : added) held.insert(n.id);
      for (const int id : removed) held.erase(id);
      std::size_t want = 0;
      for (const auto& [id, n] : ms.nodes()) want += ms.labelOf(id) < 0 ? 1 : 0;
      EXPECT_EQ(s.stranded, want) << "seed " << seed << " cycle " << cycle;
      EXPECT_EQ(s.nodes, held.size());
      stranded_seen += want;
    }
    EXPECT_GT(stranded_seen, 0u) << "seed " << seed << ": no node was ever stranded";
  }
}

TEST(MeanShiftTest, DegenerateInputsAndErrors) {
  const OccupancyGrid g(10, 10, 0.05, {}, CellState::Free);
  ConnectivityOracle o = plainOracle(g);
  MeanShift ms;
  ms.compute({}, o);
  EXPECT_TRUE(ms.topoNodes().empty());
  ms.compute({nodeAt(g, 7, 4, 4, 0.2)}, o);
  ASSERT_EQ(ms.topoNodes().size(), 1u);
  EXPECT_EQ(ms.topoNodes()[0].position, g.cellToWorld(CellIndex{4, 4}));
  EXPECT_THROW(ms.update({nodeAt(g, 7, 5, 5, 0.2)}, {}, MapDelta{}, o), InvalidParamsError);
  MeanShiftParams p;
  p.quantile = 0.0;
  EXPECT_THROW(MeanShift{p}, InvalidParamsError);
  p = {};
  p.max_iterations = 0;
  EXPECT_THROW(MeanShift{p}, InvalidParamsError);
  p = {};
  p.merge_fraction = -1.0;
  EXPECT_THROW(MeanShift{p}, InvalidParamsError);
  p = {};
  p.bandwidth_max_m = -0.5;
  EXPECT_THROW(MeanShift{p}, InvalidParamsError);
}

TEST(MeanShiftTest, BandwidthCapBoundsTheQuantile) {
  // Nodes at x = 0.25, 0.5, ..., 2.0 m on one row: the 0.3-quantile of their pairwise distances
  // is 0.5 m (28 pairs: 7 at 0.25 m, 6 at 0.5 m; rank 8.1 lies among the 0.5 m ones).
  const OccupancyGrid g(60, 20, 0.05, {}, CellState::Free);
  ConnectivityOracle o = plainOracle(g);
  std::vector<GvdNode> nodes;
  for (int k = 1; k <= 8; ++k) nodes.push_back(nodeAt(g, k, 5 * k, 10, 0.2));
  MeanShift free_bw;
  free_bw.compute(nodes, o);
  EXPECT_NEAR(free_bw.bandwidth(), 0.5, 1e-12);
  MeanShiftParams p;
  p.bandwidth_max_m = 0.3;
  MeanShift capped(p);
  capped.compute(nodes, o);
  EXPECT_DOUBLE_EQ(capped.bandwidth(), 0.3);
  p.bandwidth_max_m = 2.0;  // above the quantile: no effect
  MeanShift loose(p);
  loose.compute(nodes, o);
  EXPECT_NEAR(loose.bandwidth(), 0.5, 1e-12);
}

}  // namespace
}  // namespace gvdtg::topology
