// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/topology/connectivity_oracle.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "gvdtg/common/error.hpp"

namespace gvdtg::topology {

void ConnectivityParams::validate() const {
  if (!std::isfinite(robot_radius_m) || robot_radius_m < 0.0) {
    throw InvalidParamsError("ConnectivityParams: robot_radius_m = " + std::to_string(robot_radius_m) +
                             "; expected a finite value >= 0");
  }
  if (cache_capacity < 1) throw InvalidParamsError("ConnectivityParams: cache_capacity = 0; expected >= 1");
  if (bucket_cells < 1) {
    throw InvalidParamsError("ConnectivityParams: bucket_cells = " + std::to_string(bucket_cells) + "; expected >= 1");
  }
}

ConnectivityOracle::ConnectivityOracle(ConnectivityParams params) : params_(params) { params_.validate(); }

double ConnectivityOracle::inflationRadius() const {
  if (params_.robot_radius_m <= 0.0) return 0.0;
  return params_.robot_radius_m + grid_.resolution() * std::sqrt(2.0) / 2.0;
}

void ConnectivityOracle::reset(const OccupancyGrid& grid) {
  grid_ = grid;
  blocked_.assign(grid_.size(), 1);
  buckets_x_ = (grid_.width() + params_.bucket_cells - 1) / params_.bucket_cells;
  const int buckets_y = (grid_.height() + params_.bucket_cells - 1) / params_.bucket_cells;
  lru_.clear();
  map_.clear();
  bucket_index_.assign(static_cast<std::size_t>(buckets_x_) * static_cast<std::size_t>(buckets_y), {});
  live_refs_ = 0;
  total_refs_ = 0;
  computeMask(grid_.bounds());
}

void ConnectivityOracle::computeMask(CellRect region) {
  region = region.intersected(grid_.bounds());
  if (region.empty()) return;
  const double radius = inflationRadius();
  if (radius <= 0.0) {
    for (int y = region.y0; y < region.y1; ++y) {
      for (int x = region.x0; x < region.x1; ++x) {
        blocked_[grid_.index(x, y)] = grid_(x, y) == CellState::Free ? 0 : 1;
      }
    }
    return;
  }
  // Inflate a crop whose border lies farther than the inflation reach from `region`, so the crop's
  // own edge (treated as a wall by inflate()) cannot influence the cells written back.
  const int margin = static_cast<int>(std::ceil(radius / grid_.resolution() + 0.5)) + 1;
  const CellRect crop = region.expanded(margin).intersected(grid_.bounds());
  OccupancyGrid sub(crop.width(), crop.height(), grid_.resolution(),
                    grid_.origin() + Point2{crop.x0 * grid_.resolution(), crop.y0 * grid_.resolution()});
  for (int y = crop.y0; y < crop.y1; ++y) {
    for (int x = crop.x0; x < crop.x1; ++x) sub(x - crop.x0, y - crop.y0) = grid_(x, y);
  }
  const std::vector<std::uint8_t> m = inflate(sub, radius, true);
  for (int y = region.y0; y < region.y1; ++y) {
    for (int x = region.x0; x < region.x1; ++x) blocked_[grid_.index(x, y)] = m[sub.index(x - crop.x0, y - crop.y0)];
  }
}

MapDelta ConnectivityOracle::update(const OccupancyGrid& grid, const MapDelta& delta) {
  MapDelta out;
  if (grid_.empty() || delta.full_reset || !grid_.sameGeometry(grid)) {
    reset(grid);
    out.full_reset = true;
    out.bbox = grid_.bounds();
    return out;
  }
  if (delta.changed.empty()) return out;
  for (const std::size_t i : delta.changed) grid_[i] = grid[i];
  const double radius = inflationRadius();
  const int reach = radius > 0.0 ? static_cast<int>(std::ceil(radius / grid_.resolution() + 0.5)) + 1 : 0;
  const CellRect region = delta.bbox.expanded(reach).intersected(grid_.bounds());
  std::vector<std::uint8_t> before;
  before.reserve(static_cast<std::size_t>(region.width()) * static_cast<std::size_t>(region.height()));
  for (int y = region.y0; y < region.y1; ++y) {
    for (int x = region.x0; x < region.x1; ++x) before.push_back(blocked_[grid_.index(x, y)]);
  }
  computeMask(region);
  std::unordered_set<std::size_t> changed;
  std::size_t k = 0;
  for (int y = region.y0; y < region.y1; ++y) {
    for (int x = region.x0; x < region.x1; ++x, ++k) {
      const std::size_t i = grid_.index(x, y);
      if (before[k] != blocked_[i]) {
        out.changed.push_back(i);
        out.bbox = out.bbox.united(CellRect{x, y, x + 1, y + 1});
        changed.insert(i);
      }
    }
  }
  if (changed.empty()) return out;
  // Candidate entries: those indexed under a bucket holding a changed cell.
  std::unordered_set<std::uint32_t> buckets;
  for (const std::size_t i : out.changed) {
    const CellIndex c = grid_.cellOf(i);
    buckets.insert(bucketOf(c.x, c.y));
  }
  std::unordered_set<std::uint64_t> candidates;
  for (const std::uint32_t b : buckets) {
    auto& list = bucket_index_[b];
    // Scan and drop stale keys in the same pass.
    std::size_t keep = 0;
    for (const BucketRef& r : list) {
      if (!liveRef(r)) continue;
      list[keep++] = r;
      candidates.insert(r.key);
    }
    total_refs_ -= list.size() - keep;
    list.resize(keep);
  }
  for (const std::uint64_t key : candidates) {
    auto mit = map_.find(key);
    if (mit == map_.end()) continue;
    const CellIndex a = grid_.cellOf(static_cast<std::size_t>(key >> 32));
    const CellIndex b = grid_.cellOf(static_cast<std::size_t>(key & 0xffffffffULL));
    // Re-walk the prefix the original check visited: up to the first cell blocked before the
    // change. Unchanged cells have the same state now as then.
    bool hit = false;
    forEachSupercoverCell(a, b, [&](int x, int y) {
      const std::size_t i = grid_.index(x, y);
      if (changed.count(i)) {
        hit = true;
        return false;
      }
      return blocked_[i] == 0;
    });
    if (hit) {
      dropEntry(mit->second);
      ++stats_.invalidations;
    }
  }
  return out;
}

std::uint64_t ConnectivityOracle::keyOf(CellIndex a, CellIndex b) const {
  std::uint64_t ia = grid_.index(a);
  std::uint64_t ib = grid_.index(b);
  if (ia > ib) std::swap(ia, ib);
  return (ia << 32) | ib;
}

std::uint32_t ConnectivityOracle::bucketOf(int x, int y) const {
  return static_cast<std::uint32_t>((y / params_.bucket_cells) * buckets_x_ + x / params_.bucket_cells);
}

void ConnectivityOracle::dropEntry(std::list<Entry>::iterator it) {
  live_refs_ -= it->bucket_refs;
  map_.erase(it->key);
  lru_.erase(it);
}

void ConnectivityOracle::compactBuckets() {
  total_refs_ = 0;
  for (auto& list : bucket_index_) {
    std::size_t keep = 0;
    for (const BucketRef& r : list) {
      if (liveRef(r)) list[keep++] = r;
    }
    list.resize(keep);
    total_refs_ += keep;
  }
  live_refs_ = total_refs_;
}

bool ConnectivityOracle::connectedUncached(CellIndex a, CellIndex b) const {
  if (!grid_.inBounds(a) || !grid_.inBounds(b)) return false;
  if (grid_.index(a) > grid_.index(b)) std::swap(a, b);
  return forEachSupercoverCell(a, b, [&](int x, int y) { return grid_.inBounds(x, y) && blocked_[grid_.index(x, y)] == 0; });
}

bool ConnectivityOracle::isCached(CellIndex a, CellIndex b) const {
  if (!grid_.inBounds(a) || !grid_.inBounds(b)) return false;
  return map_.count(keyOf(a, b)) > 0;
}

bool ConnectivityOracle::connected(CellIndex a, CellIndex b) {
  if (!grid_.inBounds(a) || !grid_.inBounds(b)) return false;
  if (a == b) return blocked_[grid_.index(a)] == 0;
  const std::uint64_t key = keyOf(a, b);
  auto mit = map_.find(key);
  if (mit != map_.end()) {
    ++stats_.hits;
    lru_.splice(lru_.begin(), lru_, mit->second);
    return mit->second->value;
  }
  ++stats_.misses;
  if (grid_.index(a) > grid_.index(b)) std::swap(a, b);
  thread_local std::vector<std::uint32_t> touched;
  touched.clear();
  const bool value = forEachSupercoverCell(a, b, [&](int x, int y) {
    const std::uint32_t bk = bucketOf(x, y);
    if (touched.empty() || touched.back() != bk) touched.push_back(bk);
    return blocked_[grid_.index(x, y)] == 0;
  });
  std::sort(touched.begin(), touched.end());
  touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
  if (map_.size() >= params_.cache_capacity) {
    dropEntry(std::prev(lru_.end()));
    ++stats_.lru_evictions;
  }
  const std::uint32_t gen = ++generation_;
  lru_.push_front(Entry{key, value, static_cast<std::uint32_t>(touched.size()), gen});
  map_.emplace(key, lru_.begin());
  for (const std::uint32_t bk : touched) bucket_index_[bk].push_back({key, gen});
  live_refs_ += touched.size();
  total_refs_ += touched.size();
  // Amortised O(1): compact once stale references outnumber live ones.
  if (total_refs_ > 2 * live_refs_ + 4096) compactBuckets();
  const Entry& stored = lru_.front();
  return stored.value;
}

}  // namespace gvdtg::topology
