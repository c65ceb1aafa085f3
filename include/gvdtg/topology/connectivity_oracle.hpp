// SPDX-License-Identifier: BSD-3-Clause
// Straight-segment connectivity between grid cells, with a bounded cache whose entries are
// invalidated by the cycle's mask changes (paper: "connectivity ... stored in an LRU cache").
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "gvdtg/grid/footprint.hpp"
#include "gvdtg/grid/grid_algorithms.hpp"
#include "gvdtg/grid/map_delta.hpp"
#include "gvdtg/grid/occupancy_grid.hpp"

namespace gvdtg::topology {

struct ConnectivityParams {
  /// Robot disk radius [m], >= 0. 0: a segment is connected when its supercover crosses only Free
  /// cells (the paper's test). > 0: the supercover must cross only cells of the mask inflated by
  /// robot_radius_m + res·√2/2 (Unknown blocks), so the robot disk centred anywhere inside any
  /// crossed cell touches no Occupied/Unknown cell.
  double robot_radius_m = 0.105;
  std::size_t cache_capacity = 100000;  // >= 1; LRU within sets of 8
  int bucket_cells = 16;                // >= 1; the buckets' change stamps invalidate cache entries
  /// @throw InvalidParamsError naming the field and value.
  void validate() const;
  /// The params-file keys of this struct (io::loadParams, gvdtg print-params).
  template <typename V>
  void visit(V& v) {
    v.field("cache_capacity", cache_capacity, "LRU connectivity cache entries");
    v.field("bucket_cells", bucket_cells, "invalidation bucket side [cells]");
  }
};

/// Counters of the cache since construction (or resetStats()).
struct ConnectivityStats {
  std::uint64_t hits = 0;
  std::uint64_t misses = 0;
  std::uint64_t lru_evictions = 0;  ///< entries dropped because their set of the cache was full
  std::uint64_t invalidations = 0;  ///< lookups that found their entry stale (a bucket on its segment changed)
  double hitRate() const {
    return hits + misses == 0 ? 0.0 : static_cast<double>(hits) / static_cast<double>(hits + misses);
  }
};

/// Owns a copy of the working map and its blocked mask; answers connected(a, b) for cells.
/// Per cycle call update(grid, delta) once, then pass the returned mask delta to the later stages.
class ConnectivityOracle {
 public:
  /// @throw InvalidParamsError if params are invalid.
  explicit ConnectivityOracle(ConnectivityParams params = {});

  /// Forgets everything and adopts `grid` (O(map)).
  void reset(const OccupancyGrid& grid);

  /// Applies this cycle's change. `grid` is the current map, `delta` = diff(previous, grid).
  /// Re-derives the blocked mask only around the changed cells and stamps the buckets holding a
  /// cell whose blocked state changed: every cached entry whose segment touches such a bucket is
  /// stale from then on (never answered again; recomputed on its next lookup). O(change).
  /// A full_reset delta, a geometry change or a first call falls back to reset().
  /// @return the cells whose *blocked* state changed (linear indices, ascending, + bbox);
  ///         full_reset set when the whole map was re-adopted.
  MapDelta update(const OccupancyGrid& grid, const MapDelta& delta);

  /// True when every supercover cell from a to b is unblocked (see ConnectivityParams).
  /// Symmetric. connected(a, a) == passable(a). Cached.
  bool connected(CellIndex a, CellIndex b);
  /// Same on the cells holding two world points.
  bool connected(Point2 a, Point2 b) { return connected(cellOf(a), cellOf(b)); }
  /// out[k] = connected(a, bs[k]) (1 or 0) for k = 0 .. n-1, asked in that order: the same
  /// answers, cache updates and counters as n calls, with each pair hashed once and its cache set
  /// loaded a few pairs ahead.
  void connectedMany(CellIndex a, const CellIndex* bs, std::size_t n, std::uint8_t* out);
  /// Hint: connected(a, b) will be asked soon; starts loading its cache set (no other effect).
  void prefetch(CellIndex a, CellIndex b) const;
  /// Uncached evaluation (reference for tests).
  bool connectedUncached(CellIndex a, CellIndex b) const;

  /// In bounds and not blocked.
  bool passable(CellIndex c) const { return mask_.passable(c); }
  bool passable(Point2 p) const { return passable(cellOf(p)); }
  /// Predicate for the grid searches (valid while the oracle lives and is not updated).
  Passable passablePredicate() const { return mask_.predicate(); }

  CellIndex cellOf(Point2 p) const { return mask_.grid().worldToCell(p); }
  const OccupancyGrid& grid() const { return mask_.grid(); }
  /// Row-major, 1 = blocked for the robot (or not Free when robot_radius_m == 0).
  const std::vector<std::uint8_t>& blockedMask() const { return mask_.blocked(); }
  const ConnectivityParams& params() const { return params_; }
  /// The radius the grid is inflated by [m] (0 when robot_radius_m == 0).
  double inflationRadius() const;

  const ConnectivityStats& stats() const { return stats_; }
  void resetStats() { stats_ = {}; }
  /// Entries held (stale ones included until overwritten), <= cache_capacity.
  std::size_t cacheSize() const { return size_; }
  /// Whether the (unordered) pair has a cached, still valid answer (does not touch LRU order or
  /// counters).
  bool isCached(CellIndex a, CellIndex b) const;
  /// Calls visit(bucket_x, bucket_y) for a superset of the buckets holding a supercover cell of
  /// a-b (every bucket the closed centre-to-centre segment touches). Exposed for tests.
  template <class Visit>
  void forEachSegmentBucket(CellIndex a, CellIndex b, Visit&& visit) const;
  /// Whether forEachSegmentBucket(a, b, ...) visits bucket (bx, by), computed for that bucket's
  /// column alone (the same arithmetic). Exposed for tests.
  bool segmentTouchesBucket(CellIndex a, CellIndex b, int bx, int by) const;
  /// Bytes held by the cache and its stamps (not the map copy and mask).
  std::size_t cacheBytes() const {
    return slots_.capacity() * sizeof(Slot) + stamps_.capacity() * sizeof(std::uint32_t);
  }

 private:
  // One cached pair: linear cell indices lo < hi (lo == hi: empty slot), the epoch whose mask
  // it was computed on, and the last-use tick (LRU within the set) with the answer in its top bit.
  struct Slot {
    std::uint32_t lo = 0;
    std::uint32_t hi = 0;
    std::uint32_t epoch = 0;
    std::uint32_t use = 0;
  };
  static constexpr std::uint32_t kValueBit = 0x80000000u;
  static constexpr std::size_t kWays = 8;
  std::size_t setOf(std::uint32_t lo, std::uint32_t hi) const;
  Slot* find(std::uint32_t lo, std::uint32_t hi);
  const Slot* find(std::uint32_t lo, std::uint32_t hi) const;
  bool fresh(const Slot& s, CellIndex a, CellIndex b) const;
  /// connected() for in-bounds a, b with lo = index(a) < hi = index(b), set = their cache set.
  bool lookup(CellIndex a, CellIndex b, std::uint32_t lo, std::uint32_t hi, Slot* set);
  struct Pending {  // connectedMany()'s pair k: its cache set (nullptr: answered without the cache)
    Slot* set = nullptr;
    std::uint32_t lo = 0;
    std::uint32_t hi = 0;
  };
  std::vector<Pending> many_;  // scratch of connectedMany()
  /// walkSupercover(a, b) over the mask's 0 cells, for in-bounds a and b, stepping a pointer.
  bool clearSupercover(CellIndex a, CellIndex b) const;

  ConnectivityParams params_;
  double inflationFor(double resolution) const;
  FootprintMask mask_;
  int buckets_x_ = 0;
  int buckets_y_ = 0;
  std::size_t ways_ = kWays;
  std::size_t sets_ = 0;
  std::vector<Slot> slots_;  // sets_ × ways_, allocated on the first reset
  std::size_t size_ = 0;
  std::vector<std::uint32_t> stamps_;  // per bucket: the last epoch in which a mask cell changed
  std::uint32_t epoch_ = 0;            // count of updates that changed the mask
  static constexpr std::uint32_t kRecentEpochs = 8;
  std::array<CellRect, kRecentEpochs>
      recent_changes_{};  // bbox of the changed mask cells of epoch e, at [e % kRecentEpochs]
  /// The buckets stamped in epoch e (each once, as by << 16 | bx), at [e % kRecentEpochs]; fresh()
  /// tests a segment against these when they are few instead of walking the segment's buckets.
  std::array<std::vector<std::uint32_t>, kRecentEpochs> recent_buckets_{};
  static constexpr std::size_t kBucketListLimit = 64;  // listed buckets per lookup up to which the list is tested
  /// The rows [r0, r1] of bucket column c that the segment (xa, ya)-(xb, yb) (cell units, centres,
  /// xa <= xb) touches; r0 > r1 when none. The arithmetic of forEachSegmentBucket().
  void segmentColumnRows(double xa, double ya, double xb, double yb, int c, int& r0, int& r1) const;
  /// The segment between the centres of a and b, ordered so that xa <= xb, and the bucket columns
  /// c0..c1 its x range (widened by a rounding margin) spans: the set-up of forEachSegmentBucket().
  struct SegmentSpan {
    double xa, ya, xb, yb;
    int c0, c1;
  };
  SegmentSpan segmentSpan(CellIndex a, CellIndex b) const;
  std::uint32_t tick_ = 0;  // LRU clock
  ConnectivityStats stats_;
};

template <class Visit>
void ConnectivityOracle::forEachSegmentBucket(CellIndex a, CellIndex b, Visit&& visit) const {
  // The supercover cells of a-b are the cells the closed segment between the two centres
  // touches, so the buckets it touches hold them all. Column by column of buckets: the segment's
  // y range over that column's x range (closed, widened by a rounding margin) gives the rows.
  const SegmentSpan s = segmentSpan(a, b);
  for (int c = s.c0; c <= s.c1; ++c) {
    if (c < 0 || c >= buckets_x_) continue;
    int r0 = 0, r1 = -1;
    segmentColumnRows(s.xa, s.ya, s.xb, s.yb, c, r0, r1);
    for (int r = r0; r <= r1; ++r) visit(c, r);
  }
}

inline ConnectivityOracle::SegmentSpan ConnectivityOracle::segmentSpan(CellIndex a, CellIndex b) const {
  const double bc = params_.bucket_cells;
  SegmentSpan s{a.x + 0.5, a.y + 0.5, b.x + 0.5, b.y + 0.5, 0, 0};
  if (s.xa > s.xb) {
    std::swap(s.xa, s.xb);
    std::swap(s.ya, s.yb);
  }
  constexpr double kMargin = 1e-7;
  s.c0 = static_cast<int>((s.xa - kMargin) / bc);
  s.c1 = static_cast<int>((s.xb + kMargin) / bc);
  return s;
}

inline void ConnectivityOracle::segmentColumnRows(double xa, double ya, double xb, double yb, int c, int& r0,
                                                  int& r1) const {
  const double bc = params_.bucket_cells;
  constexpr double kMargin = 1e-7;
  const double lo_x = std::max(xa, c * bc), hi_x = std::min(xb, (c + 1) * bc);
  double y0 = ya, y1 = yb;
  if (xb > xa) {
    const double slope = (yb - ya) / (xb - xa);
    y0 = ya + slope * (std::max(lo_x, xa) - xa);
    y1 = ya + slope * (std::min(hi_x, xb) - xa);
  }
  if (y0 > y1) std::swap(y0, y1);
  r0 = std::max(0, static_cast<int>((y0 - kMargin) / bc));
  r1 = std::min(buckets_y_ - 1, static_cast<int>((y1 + kMargin) / bc));
}

}  // namespace gvdtg::topology
