// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/gvd/hierarchical_sampler.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <string>

#include "gvdtg/common/error.hpp"
#include "gvdtg/grid/grid_algorithms.hpp"

namespace gvdtg::gvd {
namespace {

constexpr double kRes = 0.05;

// Exact Euclidean distance [cells] from every cell centre to the nearest Occupied cell centre, the
// map edge counting as a ring of occupied cells: OpenCV on a map padded by one obstacle cell.
cv::Mat exactClearance(const OccupancyGrid& g) {
  cv::Mat src(g.height() + 2, g.width() + 2, CV_8U, cv::Scalar(0));
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) src.at<std::uint8_t>(y + 1, x + 1) = g(x, y) == CellState::Occupied ? 0 : 255;
  cv::Mat dist;
  cv::distanceTransform(src, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  return dist;
}
double clearanceAt(const cv::Mat& dist, CellIndex c) {
  return dist.at<float>(c.y + 1, c.x + 1);
}

void stamp(OccupancyGrid& g, CellRect r, CellState s) {
  r = r.intersected(g.bounds());
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x) g(x, y) = s;
}

// A deterministic cluttered world: free space with random boxes and disks of obstacle.
OccupancyGrid randomWorld(std::uint32_t seed, int w, int h, int n_obstacles) {
  std::mt19937 rng(seed);
  OccupancyGrid g(w, h, kRes, {}, CellState::Free);
  std::uniform_int_distribution<int> px(0, w - 1), py(0, h - 1), size(2, 14), kind(0, 1);
  for (int k = 0; k < n_obstacles; ++k) {
    const int cx = px(rng), cy = py(rng), s = size(rng);
    if (kind(rng) == 0) {
      stamp(g, {cx, cy, cx + s, cy + size(rng) / 2 + 1}, CellState::Occupied);
    } else {
      for (const CellIndex& o : diskOffsets(s / 2.0))
        if (g.inBounds(cx + o.x, cy + o.y)) g(cx + o.x, cy + o.y) = CellState::Occupied;
    }
  }
  return g;
}

Pose2 poseAt(const OccupancyGrid& g, int x, int y) {
  const Point2 p = g.cellToWorld(x, y);
  return {p.x, p.y, 0.0};
}

// The properties every node set must have on `map` (see the issue): returns the first violation.
void expectValidNodes(const HierarchicalSampler& s, const OccupancyGrid& map) {
  const cv::Mat dist = exactClearance(map);
  const double r_max = s.params().r_max_m / kRes;
  const auto nodes = s.nodes();
  for (const GvdNode& n : nodes) {
    ASSERT_EQ(map(n.cell.x, n.cell.y), CellState::Free) << "node " << n.id;
    const double r = n.radius_m / kRes;
    const double exact = clearanceAt(dist, n.cell);
    ASSERT_LE(r, exact + 1e-4) << "node " << n.id << " disk holds an occupied cell";
    ASSERT_NEAR(r, std::min(exact, r_max), 1.0) << "node " << n.id;
    ASSERT_GT(r, s.params().r_min_m / kRes);
    EXPECT_NEAR(n.position.x, map.cellToWorld(n.cell).x, 1e-12);
  }
  if (!s.params().coverage) return;
  // No node centre in the coverage disk (⌈r⌉+1) of an older node.
  for (const GvdNode& a : nodes) {
    const double ra = std::ceil(a.radius_m / kRes - 1e-9) + 1.0;
    for (const GvdNode& b : nodes) {
      if (b.id <= a.id) continue;
      const double dx = b.cell.x - a.cell.x, dy = b.cell.y - a.cell.y;
      ASSERT_GT(dx * dx + dy * dy, ra * ra + 1e-9) << "node " << b.id << " inside coverage of " << a.id;
    }
  }
  // The coverage map equals a recount from the live nodes.
  std::vector<std::uint16_t> recount(map.size(), 0);
  for (const GvdNode& a : nodes) {
    for (const CellIndex& o : diskOffsets(std::ceil(a.radius_m / kRes - 1e-9) + 1.0)) {
      if (map.inBounds(a.cell.x + o.x, a.cell.y + o.y)) ++recount[map.index(a.cell.x + o.x, a.cell.y + o.y)];
    }
  }
  ASSERT_EQ(recount, s.coverageMap());
}

TEST(SamplerParamsTest, RejectsBadValues) {
  EXPECT_NO_THROW(SamplerParams{}.validate());
  EXPECT_THROW(SamplerParams{.step_high_cells = 0}.validate(), InvalidParamsError);
  EXPECT_THROW(SamplerParams{.step_low_cells = 0}.validate(), InvalidParamsError);
  EXPECT_THROW(SamplerParams{.r_min_m = -0.1}.validate(), InvalidParamsError);
  EXPECT_THROW((SamplerParams{.r_min_m = 1.0, .r_max_m = 0.5}.validate()), InvalidParamsError);
  EXPECT_THROW(SamplerParams{.delta_cells = 0.0}.validate(), InvalidParamsError);
  EXPECT_THROW(SamplerParams{.distinct_factor = -1.0}.validate(), InvalidParamsError);
  EXPECT_THROW(HierarchicalSampler(SamplerParams{.dense_window_m = -1.0}), InvalidParamsError);
  try {
    SamplerParams{.step_low_cells = -3}.validate();
    FAIL();
  } catch (const InvalidParamsError& e) {
    EXPECT_NE(std::string(e.what()).find("step_low_cells"), std::string::npos);
  }
}

TEST(SamplerTest, DegenerateMapsGiveNoNodes) {
  HierarchicalSampler s;
  s.rebuild(OccupancyGrid(), {}, 0);
  EXPECT_EQ(s.size(), 0u);
  s.rebuild(OccupancyGrid(30, 30, kRes, {}, CellState::Occupied), {}, 0);
  EXPECT_EQ(s.size(), 0u);
  s.rebuild(OccupancyGrid(30, 30, kRes, {}, CellState::Unknown), {}, 0);
  EXPECT_EQ(s.size(), 0u);
  s.rebuild(OccupancyGrid(1, 1, kRes, {}, CellState::Free), {}, 0);  // clearance 1 cell < r_min
  EXPECT_EQ(s.size(), 0u);
  EXPECT_EQ(s.coverageCount({-1, 0}), 0);
  EXPECT_EQ(s.node(0), nullptr);
}

// A horizontal corridor: occupied rows 0 and `width`+1, free rows in between. Away from its
// ends, every node lies on the centre line and its radius is half the wall-to-wall distance.
class CorridorTest : public ::testing::TestWithParam<std::tuple<int, int>> {};

TEST_P(CorridorTest, NodesOnCentreLineWithHalfWidthRadius) {
  const auto [free_rows, robot_x] = GetParam();
  const int w = 240, h = free_rows + 2;
  OccupancyGrid g(w, h, kRes, {}, CellState::Free);
  stamp(g, {0, 0, w, 1}, CellState::Occupied);
  stamp(g, {0, h - 1, w, h}, CellState::Occupied);
  HierarchicalSampler s(SamplerParams{.seed = 3});
  s.rebuild(g, poseAt(g, robot_x, h / 2), 0);
  expectValidNodes(s, g);
  const double centre = (h - 1) / 2.0;  // wall rows 0 and h-1
  const double half = (h - 1) / 2.0;
  int interior = 0;
  std::vector<int> xs;
  for (const GvdNode& n : s.nodes()) {
    if (n.cell.x < half + 2 || n.cell.x > w - 1 - half - 2) continue;  // end caps: corner bisectors
    ++interior;
    xs.push_back(n.cell.x);
    EXPECT_NEAR(n.cell.y, centre, 1.0) << "node at " << n.cell.x << "," << n.cell.y;
    EXPECT_NEAR(n.radius_m / kRes, half, 1.0);
  }
  // The coverage disks along the corridor leave no gap: consecutive nodes closer than 2(r+2).
  ASSERT_GT(interior, 0);
  std::sort(xs.begin(), xs.end());
  for (std::size_t i = 1; i < xs.size(); ++i) EXPECT_LE(xs[i] - xs[i - 1], 2 * (half + 2) + 1);
}

INSTANTIATE_TEST_SUITE_P(WidthsAndRobot, CorridorTest,
                         ::testing::Combine(::testing::Values(9, 20, 21, 30),  // free rows
                                            ::testing::Values(120, -500)));    // robot inside / far away

TEST(SamplerTest, RandomWorldsSatisfyAllProperties) {
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    const OccupancyGrid g = randomWorld(seed, 160, 130, 60);
    for (bool coverage : {true, false}) {
      HierarchicalSampler s(SamplerParams{.coverage = coverage, .seed = seed});
      s.rebuild(g, poseAt(g, 80, 65), 0);
      SCOPED_TRACE("seed " + std::to_string(seed) + " coverage " + std::to_string(coverage));
      EXPECT_GT(s.size(), 5u);
      expectValidNodes(s, g);
    }
  }
}

TEST(SamplerTest, NodesLieOnTheVoronoiRidge) {
  // A GVD node is (nearly) equidistant to two obstacles on different sides: the exact clearance
  // does not grow by more than a cell from the centre in any direction (a local ridge).
  const OccupancyGrid g = randomWorld(9, 160, 130, 60);
  const cv::Mat dist = exactClearance(g);
  HierarchicalSampler s(SamplerParams{.open_space_nodes = false, .seed = 9});
  s.rebuild(g, poseAt(g, 80, 65), 0);
  ASSERT_GT(s.size(), 5u);
  int ridge = 0;
  for (const GvdNode& n : s.nodes()) {
    const double d = clearanceAt(dist, n.cell);
    double slope = 0.0;  // steepest growth of the clearance per cell of displacement
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if ((dx != 0 || dy != 0) && g.inBounds(n.cell.x + dx, n.cell.y + dy))
          slope = std::max(slope, (clearanceAt(dist, {n.cell.x + dx, n.cell.y + dy}) - d) / std::hypot(dx, dy));
    // Off the GVD the clearance grows at ~1 per cell (>= cos 22.5° along the best neighbour);
    // on a ridge between two obstacles it grows slower (cos of half the angle between them).
    ridge += slope < 0.9 ? 1 : 0;
  }
  EXPECT_GE(ridge, static_cast<int>(s.size() * 9 / 10)) << ridge << " of " << s.size();
}

// Small round posts 1.5 cells in radius: many narrow gaps, where sampling density matters.
OccupancyGrid postWorld(std::uint32_t seed, int w, int h, int n_posts) {
  std::mt19937 rng(seed);
  OccupancyGrid g(w, h, kRes, {}, CellState::Free);
  std::uniform_int_distribution<int> px(0, w - 1), py(0, h - 1);
  for (int k = 0; k < n_posts; ++k) {
    const int cx = px(rng), cy = py(rng);
    for (const CellIndex& o : diskOffsets(1.5))
      if (g.inBounds(cx + o.x, cy + o.y)) g(cx + o.x, cy + o.y) = CellState::Occupied;
  }
  return g;
}

// Nodes per free cell inside M_high divided by the same outside.
double densityRatio(const HierarchicalSampler& s, const OccupancyGrid& g) {
  const CellRect win = s.denseWindow();
  double in = 0, out = 0, free_in = 0, free_out = 0;
  for (const GvdNode& n : s.nodes()) (win.contains(n.cell.x, n.cell.y) ? in : out) += 1;
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x)
      if (g(x, y) == CellState::Free) (win.contains(x, y) ? free_in : free_out) += 1;
  return (in / free_in) / (out / free_out);
}

TEST(SamplerTest, DenseWindowHasHigherNodeDensity) {
  for (std::uint32_t seed = 21; seed <= 23; ++seed) {
    const OccupancyGrid g = postWorld(seed, 300, 300, 800);
    HierarchicalSampler on(SamplerParams{.seed = seed});
    HierarchicalSampler off(SamplerParams{.hierarchy = false, .seed = seed});
    on.rebuild(g, poseAt(g, 150, 150), 0);
    off.rebuild(g, poseAt(g, 150, 150), 0);
    EXPECT_EQ(on.denseWindow(), (CellRect{100, 100, 201, 201}));  // 5 m at 0.05 m/cell
    const double r_on = densityRatio(on, g), r_off = densityRatio(off, g);
    EXPECT_GT(r_on, 1.15) << "seed " << seed;
    EXPECT_GT(r_on, r_off + 0.1) << "seed " << seed << ": uniform step gives " << r_off;
    EXPECT_LT(std::abs(r_off - 1.0), 0.15) << "seed " << seed;  // one uniform step: no contrast
    EXPECT_LT(on.size(), off.size());
    expectValidNodes(on, g);
  }
}

TEST(SamplerTest, SameSeedSameNodes) {
  const OccupancyGrid g = randomWorld(5, 200, 150, 90);
  auto run = [&](std::uint32_t seed) {
    HierarchicalSampler s(SamplerParams{.seed = seed});
    s.rebuild(g, poseAt(g, 50, 50), 0);
    std::vector<std::tuple<int, int, int, double>> out;
    for (const GvdNode& n : s.nodes()) out.emplace_back(n.id, n.cell.x, n.cell.y, n.radius_m);
    return out;
  };
  EXPECT_EQ(run(4), run(4));
  EXPECT_FALSE(run(4).empty());
}

TEST(SamplerTest, UniformDenseSamplingMakesMoreNodes) {
  const OccupancyGrid g = randomWorld(8, 200, 200, 150);
  HierarchicalSampler hier(SamplerParams{.seed = 1});
  HierarchicalSampler dense(SamplerParams{.step_low_cells = 1, .hierarchy = false, .coverage = false, .seed = 1});
  hier.rebuild(g, poseAt(g, 100, 100), 0);
  dense.rebuild(g, poseAt(g, 100, 100), 0);
  expectValidNodes(dense, g);
  EXPECT_GT(dense.size(), 3 * hier.size()) << dense.size() << " vs " << hier.size();
}

TEST(SamplerTest, NewObstacleRemovesNodesAndReleasesCoverage) {
  // An open room: nodes everywhere; dropping a box into it invalidates the nodes whose disk it hits.
  OccupancyGrid g(120, 120, kRes, {}, CellState::Free);
  HierarchicalSampler s(SamplerParams{.seed = 2});
  s.rebuild(g, poseAt(g, 60, 60), 0);
  ASSERT_GT(s.size(), 0u);
  const auto before = s.nodes();
  OccupancyGrid g2 = g;
  const CellRect box{55, 55, 62, 62};
  stamp(g2, box, CellState::Occupied);
  s.update(g2, box, poseAt(g2, 60, 60), 1);
  std::set<int> hit;
  for (const GvdNode& n : before) {
    for (int y = box.y0; y < box.y1; ++y)
      for (int x = box.x0; x < box.x1; ++x)
        if (std::hypot(x - n.cell.x, y - n.cell.y) < n.radius_m / kRes) hit.insert(n.id);
  }
  ASSERT_FALSE(hit.empty());
  for (int id : hit) {
    EXPECT_EQ(s.node(id), nullptr) << id;
    EXPECT_TRUE(std::binary_search(s.lastStats().removed.begin(), s.lastStats().removed.end(), id));
  }
  EXPECT_FALSE(s.lastStats().added.empty());
  for (int id : s.lastStats().added) EXPECT_EQ(s.node(id)->born_cycle, 1);
  expectValidNodes(s, g2);
  // Ids are never reused.
  for (int id : s.lastStats().added) EXPECT_GT(id, before.back().id);
}

TEST(SamplerTest, IncrementalRevealKeepsEveryPropertyAndCoversTheMap) {
  for (std::uint32_t seed = 31; seed <= 33; ++seed) {
    const OccupancyGrid truth = randomWorld(seed, 260, 200, 160);
    OccupancyGrid known(truth.width(), truth.height(), kRes);
    HierarchicalSampler s(SamplerParams{.seed = seed});
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> step(-40, 40);
    int rx = 130, ry = 100;
    const auto disk = diskOffsets(70.0);  // a 3.5 m scan
    for (int cycle = 0; cycle < 25; ++cycle) {
      rx = std::clamp(rx + step(rng), 0, truth.width() - 1);
      ry = std::clamp(ry + step(rng), 0, truth.height() - 1);
      OccupancyGrid next = known;
      for (const CellIndex& o : disk) {
        const int x = rx + o.x, y = ry + o.y;
        if (truth.inBounds(x, y)) next(x, y) = truth(x, y);
      }
      const MapDelta d = diff(known, next);
      s.update(next, d, poseAt(next, rx, ry), cycle);
      known = next;
      SCOPED_TRACE("seed " + std::to_string(seed) + " cycle " + std::to_string(cycle));
      expectValidNodes(s, known);
      for (int id : s.lastStats().added) EXPECT_EQ(s.node(id)->born_cycle, cycle);
    }
    // After the last update the node set is still a valid GVD sampling of the revealed map,
    // and no removed node survives.
    for (int id : s.lastStats().removed) EXPECT_EQ(s.node(id), nullptr);
  }
}

// The M_high evaluation cache must give exactly what evaluating again would: after every update,
// each cached answer equals a fresh evaluation on the current map. Small robot steps keep most of
// M_high in place; random obstacle cells appear and vanish near the robot (bucket lists are
// reordered by erasures, which changes how ties between equidistant obstacles resolve).
TEST(SamplerTest, CachedDenseEvaluationsEqualFreshOnes) {
  std::size_t reused = 0, shared = 0;
  for (std::uint32_t seed = 41; seed <= 43; ++seed) {
    const OccupancyGrid truth = randomWorld(seed, 220, 180, 120);
    OccupancyGrid known(truth.width(), truth.height(), kRes);
    HierarchicalSampler s(SamplerParams{.seed = seed});
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> step(-6, 6), near(-45, 45), coin(0, 2);
    int rx = 110, ry = 90;
    const auto disk = diskOffsets(60.0);
    for (int cycle = 0; cycle < 30; ++cycle) {
      rx = std::clamp(rx + step(rng), 0, truth.width() - 1);
      ry = std::clamp(ry + step(rng), 0, truth.height() - 1);
      OccupancyGrid next = known;
      for (const CellIndex& o : disk) {
        const int x = rx + o.x, y = ry + o.y;
        if (truth.inBounds(x, y)) next(x, y) = truth(x, y);
      }
      for (int k = 0; k < 12; ++k) {  // flicker: cells near the robot change state
        const int x = rx + near(rng), y = ry + near(rng);
        if (!next.inBounds(x, y)) continue;
        next(x, y) = coin(rng) == 0 ? CellState::Occupied : (coin(rng) == 0 ? CellState::Unknown : CellState::Free);
      }
      const MapDelta d = diff(known, next);
      s.update(next, d, poseAt(next, rx, ry), cycle);
      known = next;
      SCOPED_TRACE("seed " + std::to_string(seed) + " cycle " + std::to_string(cycle));
      ASSERT_EQ(s.staleCachedEvaluations(), 0u);
      reused += s.lastStats().cached;
      shared += s.lastStats().shared;
    }
  }
  EXPECT_GT(reused, 0u);  // the cache was exercised
  EXPECT_GT(shared, 0u);  // and so was the pass's memo of retracted points (cached entries computed through it)
}

// In open space the retraction walks are long, and many candidates of a pass retract to the same
// points. Every cached answer, computed through the pass memo, must equal an evaluation without
// it (staleCachedEvaluations()), also after obstacles appear and vanish.
TEST(SamplerTest, OpenSpaceCachedEvaluationsEqualFreshOnes) {
  for (std::uint32_t seed = 51; seed <= 53; ++seed) {
    OccupancyGrid g = randomWorld(seed, 240, 200, 6);  // a few obstacles: walks of up to ~70 steps
    HierarchicalSampler s(SamplerParams{.dense_window_m = 10.0, .seed = seed});
    s.rebuild(g, poseAt(g, 120, 100), 0);
    SCOPED_TRACE("seed " + std::to_string(seed));
    ASSERT_EQ(s.staleCachedEvaluations(), 0u);
    expectValidNodes(s, g);
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> near(-90, 90);
    for (int cycle = 1; cycle <= 4; ++cycle) {
      OccupancyGrid next = g;
      for (int k = 0; k < 3; ++k) {  // small obstacles appear and vanish near the robot
        const int x = 120 + near(rng), y = 100 + near(rng);
        if (next.inBounds(x, y)) next(x, y) = next(x, y) == CellState::Occupied ? CellState::Free : CellState::Occupied;
      }
      s.update(next, diff(g, next), poseAt(next, 120, 100), cycle);
      g = next;
      ASSERT_EQ(s.staleCachedEvaluations(), 0u) << "cycle " << cycle;
      expectValidNodes(s, g);
    }
  }
}

// The cache keeps M_high's evaluations in slots by (x mod side, y mod side). An entry whose cell
// leaves the window must go: the map may change under it while the robot is away, and when the
// robot comes back with no change in that cycle the entry would be reused although stale.
TEST(SamplerTest, EntriesLeavingTheDenseWindowAreNotReusedWhenTheRobotReturns) {
  for (std::uint32_t seed = 61; seed <= 63; ++seed) {
    OccupancyGrid g = randomWorld(seed, 300, 120, 25);
    HierarchicalSampler s(SamplerParams{.dense_window_m = 3.0, .seed = seed});  // 61 cells
    s.rebuild(g, poseAt(g, 50, 60), 0);
    ASSERT_GT(s.cachedEvaluations(), 0u);
    // Away (the window at x 220..280 does not reach x < 80): obstacles change near the start.
    OccupancyGrid next = g;
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> near(-25, 25);
    for (int k = 0; k < 40; ++k) {
      const int x = 50 + near(rng), y = 60 + near(rng);
      next(x, y) = next(x, y) == CellState::Occupied ? CellState::Free : CellState::Occupied;
    }
    s.update(next, diff(g, next), poseAt(next, 250, 60), 1);
    g = next;
    // Back, and nothing changes this cycle.
    s.update(g, MapDelta{}, poseAt(g, 50, 60), 2);
    SCOPED_TRACE("seed " + std::to_string(seed));
    EXPECT_GT(s.cachedEvaluations(), 0u);
    EXPECT_EQ(s.staleCachedEvaluations(), 0u);
    expectValidNodes(s, g);
  }
}

// Evaluating a pass on several threads gives the nodes one thread gives (same ids, cells, radii,
// cycles), through a rebuild and incremental updates with flicker near the moving robot.
TEST(SamplerTest, ThreadsDoNotChangeTheNodes) {
  auto same = [](const std::vector<GvdNode>& a, const std::vector<GvdNode>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (a[i].id != b[i].id || !(a[i].cell == b[i].cell) || a[i].radius_m != b[i].radius_m ||
          a[i].born_cycle != b[i].born_cycle) {
        return false;
      }
    }
    return true;
  };
  for (std::uint32_t seed = 71; seed <= 72; ++seed) {
    const OccupancyGrid truth = randomWorld(seed, 260, 200, 90);
    OccupancyGrid known(truth.width(), truth.height(), kRes);
    HierarchicalSampler one(SamplerParams{.seed = seed});
    HierarchicalSampler two(SamplerParams{.seed = seed, .threads = 2});
    HierarchicalSampler three(SamplerParams{.seed = seed, .threads = 3});
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> step(-9, 9), near(-40, 40), coin(0, 2);
    int rx = 130, ry = 100;
    const auto disk = diskOffsets(70.0);
    std::size_t parallel_passes = 0;
    for (int cycle = 0; cycle < 20; ++cycle) {
      rx = std::clamp(rx + step(rng), 0, truth.width() - 1);
      ry = std::clamp(ry + step(rng), 0, truth.height() - 1);
      OccupancyGrid next = known;
      for (const CellIndex& o : disk) {
        if (truth.inBounds(rx + o.x, ry + o.y)) next(rx + o.x, ry + o.y) = truth(rx + o.x, ry + o.y);
      }
      for (int k = 0; k < 10; ++k) {
        const int x = rx + near(rng), y = ry + near(rng);
        if (next.inBounds(x, y)) next(x, y) = coin(rng) == 0 ? CellState::Occupied : CellState::Free;
      }
      const MapDelta d = diff(known, next);
      for (HierarchicalSampler* s : {&one, &two, &three}) s->update(next, d, poseAt(next, rx, ry), cycle);
      known = next;
      SCOPED_TRACE("seed " + std::to_string(seed) + " cycle " + std::to_string(cycle));
      ASSERT_TRUE(same(one.nodes(), two.nodes()));
      ASSERT_TRUE(same(one.nodes(), three.nodes()));
      EXPECT_EQ(one.lastStats().candidates, two.lastStats().candidates);
      EXPECT_EQ(one.lastStats().cached, three.lastStats().cached);
      parallel_passes += one.lastStats().candidates >= 256;
    }
    EXPECT_GT(parallel_passes, 5u);  // passes big enough to be split between threads
  }
}

TEST(SamplerTest, GeometryChangeRebuilds) {
  HierarchicalSampler s;
  const OccupancyGrid a = randomWorld(3, 100, 100, 30);
  s.rebuild(a, poseAt(a, 50, 50), 0);
  const std::size_t before = s.size();
  const OccupancyGrid b = randomWorld(4, 80, 60, 20);
  s.update(b, CellRect{}, poseAt(b, 10, 10), 1);
  EXPECT_EQ(s.lastStats().removed.size(), before);
  expectValidNodes(s, b);
}

}  // namespace
}  // namespace gvdtg::gvd
