// SPDX-License-Identifier: BSD-3-Clause
// Bucket grid of obstacle boundary cells: the sampler's spatial index for nearest-obstacle queries.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "gvdtg/grid/occupancy_grid.hpp"

namespace gvdtg::gvd::internal {

/// std::lround(v) for |v| < 2^31 (half away from zero), inlined: libm's lround is a call, and the
/// GVD queries round every query point. v - trunc(v) is exact in that range.
inline int roundHalfAway(double v) {
  const auto t = static_cast<long long>(v);
  const double f = v - static_cast<double>(t);
  return static_cast<int>(f >= 0.5 ? t + 1 : (f <= -0.5 ? t - 1 : t));
}

/// Holds every boundary obstacle cell of a grid in square buckets of kBucket × kBucket cells.
/// A boundary obstacle is an Occupied cell with at least one non-Occupied 8-neighbour, plus the
/// ring of virtual cells just outside the map (the map edge is a wall). The nearest obstacle of
/// any non-Occupied point is always a boundary obstacle (step from any other obstacle towards the
/// point: the distance shrinks), so queries over this set are exact. Coordinates are in cells,
/// cell (x, y) has its centre at (x, y). Updating a cell costs O(1) amortised.
class ObstacleIndex {
 public:
  static constexpr int kBucket = 8;

  /// Indexes `map` from scratch: O(map).
  void reset(const OccupancyGrid& map);
  /// `map` is the new state; `changed` the cells whose Occupied-ness may have changed.
  void update(const OccupancyGrid& map, const std::vector<CellIndex>& changed);

  bool contains(int x, int y) const;
  std::size_t size() const { return count_; }

  /// The paper's growing search window: the smallest r = r0 + k·dr (k ≥ 0, r ≤ r_cap) for which
  /// the square of half-side r (Chebyshev ball) around cell (x, y) holds an obstacle; nullopt when
  /// none does up to r_cap. Each step only scans the buckets of the new band.
  std::optional<int> chebyshevReach(int x, int y, int r0, int dr, int r_cap) const;

  struct Nearest {
    double distance = 0.0;  ///< [cells]; +inf if none found within the bound
    CellIndex cell;         ///< the nearest obstacle (may be a virtual edge cell, outside the map)
    bool found = false;
  };
  /// Exact nearest obstacle to point (px, py) among those within `bound` cells.
  Nearest nearest(double px, double py, double bound) const;
  /// nearest()'s answer, with the buckets visited in rings around the query point, nearest
  /// first: cheaper when the bound is much larger than the answer (nearest() scans the buckets
  /// row by row, which suits a bound close to the answer).
  Nearest nearestRings(double px, double py, double bound) const;
  /// nearest() without any pruning (reference for tests): same cell, same distance.
  Nearest nearestReference(double px, double py, double bound) const;
  /// Appends every obstacle at distance < `bound` from (px, py).
  void within(double px, double py, double bound, std::vector<CellIndex>& out) const;
  /// True if some obstacle lies at distance < `bound` from (px, py).
  bool anyWithin(double px, double py, double bound) const;
  /// The cells whose membership can decide nearest / within / anyWithin(px, py, bound): the
  /// query's box grown to whole buckets, since the order of a bucket's list (which decides ties)
  /// changes when any of its cells is inserted or erased.
  static CellRect queryBox(double px, double py, double bound) {
    return queryBoxAt(roundHalfAway(px), roundHalfAway(py), bound);
  }
  /// queryBox() for a query point that rounds to cell (cx, cy).
  static CellRect queryBoxAt(int cx, int cy, double bound) {
    const int b = static_cast<int>(std::ceil(bound));
    auto lo = [](int v) { return ((v < -1 ? -1 : v) + 1) / kBucket * kBucket - 1; };
    auto hi = [](int v) { return ((v < -1 ? -1 : v) + 1) / kBucket * kBucket - 1 + kBucket; };  // exclusive
    return {lo(cx - b - 1), lo(cy - b - 1), hi(cx + b + 1), hi(cy + b + 1)};
  }

 private:
  bool isBoundary(const OccupancyGrid& map, int x, int y) const;
  // Bitmap of the indexed cells over [-1, w] x [-1, h]: bit (x + 1) of row (y + 1).
  bool bit(int x, int y) const {
    const std::size_t k =
        static_cast<std::size_t>(y + 1) * static_cast<std::size_t>(words_) * 64 + static_cast<std::size_t>(x + 1);
    return ((bits_[k >> 6] >> (k & 63)) & 1u) != 0;
  }
  void setBit(int x, int y, bool on) {
    const std::size_t k =
        static_cast<std::size_t>(y + 1) * static_cast<std::size_t>(words_) * 64 + static_cast<std::size_t>(x + 1);
    const std::uint64_t m = std::uint64_t{1} << (k & 63);
    bits_[k >> 6] = on ? (bits_[k >> 6] | m) : (bits_[k >> 6] & ~m);
  }
  /// Largest bit position p in [lo, hi] (row-local, 0-based) set in `row`, or -1; firstSetIn: the
  /// smallest. Inline: chebyshevReach() calls them twice per row.
  static int lastSetIn(const std::uint64_t* row, int lo, int hi) {
    if (hi < lo) return -1;
    const int wl = lo >> 6;
    for (int w = hi >> 6; w >= wl; --w) {
      std::uint64_t v = row[w];
      if (w == (hi >> 6) && (hi & 63) != 63) v &= (std::uint64_t{1} << ((hi & 63) + 1)) - 1;  // bits <= hi
      if (w == wl) v &= ~std::uint64_t{0} << (lo & 63);                                       // bits >= lo
      if (v != 0) return w * 64 + 63 - std::countl_zero(v);
    }
    return -1;
  }

  static int firstSetIn(const std::uint64_t* row, int lo, int hi) {
    if (hi < lo) return -1;
    const int wh = hi >> 6;
    for (int w = lo >> 6; w <= wh; ++w) {
      std::uint64_t v = row[w];
      if (w == (lo >> 6)) v &= ~std::uint64_t{0} << (lo & 63);
      if (w == wh && (hi & 63) != 63) v &= (std::uint64_t{1} << ((hi & 63) + 1)) - 1;
      if (v != 0) return w * 64 + std::countr_zero(v);
    }
    return -1;
  }

  void insert(int x, int y);
  void erase(int x, int y);
  int bucketOf(int x, int y) const { return ((y + 1) / kBucket) * nbx_ + (x + 1) / kBucket; }
  template <class F>
  void forEachInBox(int x0, int y0, int x1, int y1, double px, double py, const double& max_d2, F&& f) const;

  int w_ = 0;
  int h_ = 0;
  int nbx_ = 0;
  int nby_ = 0;
  std::size_t count_ = 0;
  std::vector<std::vector<CellIndex>> buckets_;
  /// Calls f(bx) for the buckets bx0..bx1 (ascending) of bucket row `by` that hold an obstacle.
  template <class F>
  void forNonEmpty(int by, int bx0, int bx1, F&& f) const {
    const std::uint64_t* row = &nonempty_[static_cast<std::size_t>(by) * static_cast<std::size_t>(nwords_)];
    const int w0 = bx0 >> 6, w1 = bx1 >> 6;
    const std::uint64_t lo = ~std::uint64_t{0} << (bx0 & 63);         // bits >= bx0 of word w0
    const std::uint64_t hi = ~std::uint64_t{0} >> (63 - (bx1 & 63));  // bits <= bx1 of word w1
    for (int w = w0; w <= w1; ++w) {
      std::uint64_t v = row[w];
      if (w == w0) v &= lo;
      if (w == w1) v &= hi;
      while (v != 0) {
        if (!f(w * 64 + std::countr_zero(v))) return;
        v &= v - 1;
      }
    }
  }
  /// The bounding box of a non-empty bucket's cells (inclusive); meaningless for an empty one.
  struct Box {
    int x0, y0, x1, y1;
  };
  std::vector<Box> boxes_;
  /// Squared distance from (px, py) to bucket bi's box: no more than any of its cells' d2 (the
  /// same roundings, monotone), so a bucket whose box lies farther than the best holds no answer.
  double boxDist2(int bi, double px, double py) const {
    const Box& b = boxes_[static_cast<std::size_t>(bi)];
    const double ex = std::max({0.0, b.x0 - px, px - b.x1});
    const double ey = std::max({0.0, b.y0 - py, py - b.y1});
    return ex * ex + ey * ey;
  }
  int nwords_ = 0;                       ///< 64-bit words per bucket row of nonempty_
  std::vector<std::uint64_t> nonempty_;  ///< one bit per bucket: 1 if it holds an obstacle
  int words_ = 0;                        ///< 64-bit words per bitmap row
  std::vector<std::uint64_t> bits_;      ///< the indexed cells (edge ring included), one bit each
};

}  // namespace gvdtg::gvd::internal
