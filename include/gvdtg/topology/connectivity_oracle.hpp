// SPDX-License-Identifier: BSD-3-Clause
// Straight-segment connectivity between grid cells, with an LRU cache that is invalidated
// cell-exactly from the cycle's map delta (paper: "connectivity ... stored in an LRU cache").
#pragma once

#include <cstddef>
#include <cstdint>
#include <list>
#include <unordered_map>
#include <unordered_set>
#include <vector>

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
  /// Maximum number of cached cell pairs (LRU), >= 1.
  std::size_t cache_capacity = 100000;
  /// Edge of the square buckets [cells] indexing cache entries for invalidation, >= 1.
  int bucket_cells = 16;
  /// @throw InvalidParamsError naming the field and value.
  void validate() const;
};

/// Counters of the cache since construction (or resetStats()).
struct ConnectivityStats {
  std::uint64_t hits = 0;
  std::uint64_t misses = 0;
  std::uint64_t lru_evictions = 0;   ///< entries dropped because the cache was full
  std::uint64_t invalidations = 0;   ///< entries dropped because a cell of their segment changed
  double hitRate() const { return hits + misses == 0 ? 0.0 : static_cast<double>(hits) / static_cast<double>(hits + misses); }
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
  /// Re-derives the blocked mask only around the changed cells and evicts exactly the cached
  /// entries whose checked segment crosses a cell whose blocked state changed.
  /// A full_reset delta, a geometry change or a first call falls back to reset().
  /// @return the cells whose *blocked* state changed (linear indices, ascending, + bbox);
  ///         full_reset set when the whole map was re-adopted.
  MapDelta update(const OccupancyGrid& grid, const MapDelta& delta);

  /// True when every supercover cell from a to b is unblocked (see ConnectivityParams).
  /// Symmetric. connected(a, a) == passable(a). Cached.
  bool connected(CellIndex a, CellIndex b);
  /// Same on the cells holding two world points.
  bool connected(Point2 a, Point2 b) { return connected(cellOf(a), cellOf(b)); }
  /// Uncached evaluation (reference for tests).
  bool connectedUncached(CellIndex a, CellIndex b) const;

  /// In bounds and not blocked.
  bool passable(CellIndex c) const {
    return grid_.inBounds(c) && blocked_[grid_.index(c)] == 0;
  }
  bool passable(Point2 p) const { return passable(cellOf(p)); }
  /// Predicate for the grid searches (valid while the oracle lives and is not updated).
  Passable passablePredicate() const { return passableFromMask(grid_, blocked_); }

  CellIndex cellOf(Point2 p) const { return grid_.worldToCell(p); }
  const OccupancyGrid& grid() const { return grid_; }
  /// Row-major, 1 = blocked for the robot (or not Free when robot_radius_m == 0).
  const std::vector<std::uint8_t>& blockedMask() const { return blocked_; }
  const ConnectivityParams& params() const { return params_; }
  /// The radius the grid is inflated by [m] (0 when robot_radius_m == 0).
  double inflationRadius() const;

  const ConnectivityStats& stats() const { return stats_; }
  void resetStats() { stats_ = {}; }
  std::size_t cacheSize() const { return map_.size(); }
  /// Whether the (unordered) pair is currently cached (does not touch LRU order or counters).
  bool isCached(CellIndex a, CellIndex b) const;

 private:
  struct Entry {
    std::uint64_t key;
    bool value;
    std::uint32_t bucket_refs;  // how many bucket lists name this entry
    std::uint32_t generation;   // distinguishes this entry from an earlier one with the same key
  };
  struct BucketRef {
    std::uint64_t key;
    std::uint32_t generation;
  };
  bool liveRef(const BucketRef& r) const {
    auto it = map_.find(r.key);
    return it != map_.end() && it->second->generation == r.generation;
  }
  std::uint64_t keyOf(CellIndex a, CellIndex b) const;
  std::uint32_t bucketOf(int x, int y) const;
  void computeMask(CellRect region);
  void dropEntry(std::list<Entry>::iterator it);
  void compactBuckets();

  ConnectivityParams params_;
  OccupancyGrid grid_;
  std::vector<std::uint8_t> blocked_;
  int buckets_x_ = 0;
  std::list<Entry> lru_;  // front = most recent
  std::unordered_map<std::uint64_t, std::list<Entry>::iterator> map_;
  // Bucket -> keys of entries whose checked cells touch it. Lazy: keys of dropped entries stay
  // until the bucket is scanned or the lists are compacted (when stale refs outnumber live ones).
  std::vector<std::vector<BucketRef>> bucket_index_;
  std::uint32_t generation_ = 0;
  std::size_t live_refs_ = 0;
  std::size_t total_refs_ = 0;
  ConnectivityStats stats_;
};

}  // namespace gvdtg::topology
