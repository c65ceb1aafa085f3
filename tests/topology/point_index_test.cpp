// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/topology/point_index.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>

#include "gvdtg/common/error.hpp"

namespace gvdtg::topology {
namespace {

std::vector<int> sortedIds(const std::vector<Neighbour>& v) {
  std::vector<int> ids;
  for (const auto& n : v) ids.push_back(n.id);
  std::sort(ids.begin(), ids.end());
  return ids;
}

TEST(PointIndexTest, KdTreeRadiusAndKnnAgreeWithBruteForceUnderInsertErase) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 20.0);
  std::uniform_real_distribution<double> rr(0.0, 4.0);
  PointIndex kd(PointIndex::Kind::KdTree);
  PointIndex lin(PointIndex::Kind::Linear);
  std::map<int, Point2> truth;
  int next = 0;
  for (int round = 0; round < 30; ++round) {
    for (int k = 0; k < 200; ++k) {
      const Point2 p{u(rng), u(rng)};
      kd.insert(next, p);
      lin.insert(next, p);
      truth[next++] = p;
    }
    // Erase about a third (enough over the rounds to trigger the KD-tree's compaction).
    std::vector<int> ids;
    for (const auto& [id, p] : truth) ids.push_back(id);
    std::shuffle(ids.begin(), ids.end(), rng);
    for (std::size_t k = 0; k < ids.size() / 3; ++k) {
      EXPECT_TRUE(kd.erase(ids[k]));
      EXPECT_TRUE(lin.erase(ids[k]));
      truth.erase(ids[k]);
    }
    ASSERT_EQ(kd.size(), truth.size());
    ASSERT_EQ(lin.size(), truth.size());
    std::vector<Neighbour> a, b;
    for (int q = 0; q < 20; ++q) {
      const Point2 c{u(rng), u(rng)};
      const double r = rr(rng);
      std::vector<int> expect;
      for (const auto& [id, p] : truth) {
        if (distance(p, c) <= r) expect.push_back(id);
      }
      kd.radiusSearch(c, r, a);
      lin.radiusSearch(c, r, b);
      EXPECT_EQ(sortedIds(a), expect);
      EXPECT_EQ(sortedIds(b), expect);
      for (const auto& n : a) EXPECT_NEAR(n.distance_sq, std::pow(distance(truth.at(n.id), c), 2), 1e-9);
      kd.kNearest(c, 7, a);
      lin.kNearest(c, 7, b);
      ASSERT_EQ(a.size(), std::min<std::size_t>(7, truth.size()));
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i].distance_sq, b[i].distance_sq, 1e-12);
    }
  }
}

TEST(PointIndexTest, EmptyAndDegenerateCases) {
  for (const auto kind : {PointIndex::Kind::KdTree, PointIndex::Kind::Linear}) {
    PointIndex idx(kind);
    std::vector<Neighbour> out{{1, 2.0}};
    idx.radiusSearch({0, 0}, 10.0, out);
    EXPECT_TRUE(out.empty());
    idx.kNearest({0, 0}, 3, out);
    EXPECT_TRUE(out.empty());
    EXPECT_FALSE(idx.erase(4));
    idx.insert(4, {1.0, 1.0});
    EXPECT_THROW(idx.insert(4, {2.0, 2.0}), InvalidParamsError);
    EXPECT_TRUE(idx.contains(4));
    idx.radiusSearch({1.0, 1.0}, 0.0, out);  // zero radius still finds the coincident point
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].id, 4);
    idx.clear();
    EXPECT_EQ(idx.size(), 0u);
    idx.insert(4, {2.0, 2.0});  // id reusable after clear
    EXPECT_EQ(idx.size(), 1u);
  }
}

}  // namespace
}  // namespace gvdtg::topology
