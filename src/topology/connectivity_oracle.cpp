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

ConnectivityOracle::ConnectivityOracle(ConnectivityParams params) : params_(params) {
  params_.validate();
}

double ConnectivityOracle::inflationRadius() const {
  return inflationFor(grid().resolution());
}

// The disk swept along a segment between cell centres stays within half a cell diagonal of the
// segment's cells: the mask is inflated by that much more than the robot.
double ConnectivityOracle::inflationFor(double resolution) const {
  if (params_.robot_radius_m <= 0.0) return 0.0;
  return params_.robot_radius_m + resolution * std::sqrt(2.0) / 2.0;
}

void ConnectivityOracle::reset(const OccupancyGrid& grid) {
  mask_ = FootprintMask(inflationFor(grid.resolution()));
  mask_.reset(grid);
  buckets_x_ = (grid.width() + params_.bucket_cells - 1) / params_.bucket_cells;
  buckets_y_ = (grid.height() + params_.bucket_cells - 1) / params_.bucket_cells;
  stamps_.assign(static_cast<std::size_t>(buckets_x_) * static_cast<std::size_t>(buckets_y_), 0);
  epoch_ = 0;
  recent_changes_.fill(CellRect{});
  for (auto& l : recent_buckets_) l.clear();
  tick_ = 0;
  // Sets of kWays entries (one set when the capacity is smaller), never more than the capacity.
  ways_ = std::min(kWays, params_.cache_capacity);
  sets_ = std::max<std::size_t>(1, params_.cache_capacity / ways_);
  slots_.assign(sets_ * ways_, Slot{});
  size_ = 0;
}

MapDelta ConnectivityOracle::update(const OccupancyGrid& grid, const MapDelta& delta) {
  MapDelta out;
  if (this->grid().empty() || delta.full_reset || !this->grid().sameGeometry(grid)) {
    reset(grid);
    out.full_reset = true;
    out.bbox = this->grid().bounds();
    return out;
  }
  out = mask_.update(grid, delta);
  if (out.changed.empty()) return out;
  // Stamp the buckets holding a changed cell: entries computed before this epoch whose segment
  // touches one of them are stale (checked lazily, at lookup).
  ++epoch_;
  recent_changes_[epoch_ % kRecentEpochs] = out.bbox;
  std::vector<std::uint32_t>& listed = recent_buckets_[epoch_ % kRecentEpochs];
  listed.clear();
  for (const std::size_t i : out.changed) {
    const CellIndex c = this->grid().cellOf(i);
    const std::size_t bi =
        static_cast<std::size_t>(c.y / params_.bucket_cells) * buckets_x_ + c.x / params_.bucket_cells;
    if (stamps_[bi] != epoch_) {  // the first changed cell of this bucket in this epoch
      listed.push_back(static_cast<std::uint32_t>(c.y / params_.bucket_cells) << 16 |
                       static_cast<std::uint32_t>(c.x / params_.bucket_cells));
    }
    stamps_[bi] = epoch_;
  }
  return out;
}

std::size_t ConnectivityOracle::setOf(std::uint32_t lo, std::uint32_t hi) const {
  std::uint64_t h = (static_cast<std::uint64_t>(lo) << 32 | hi) * 0x9E3779B97F4A7C15ULL;
  h ^= h >> 29;
  return static_cast<std::size_t>((static_cast<unsigned __int128>(h) * sets_) >> 64);
}

const ConnectivityOracle::Slot* ConnectivityOracle::find(std::uint32_t lo, std::uint32_t hi) const {
  const Slot* set = &slots_[setOf(lo, hi) * ways_];
  for (std::size_t w = 0; w < ways_; ++w) {
    if (set[w].lo == lo && set[w].hi == hi) return &set[w];
  }
  return nullptr;
}

ConnectivityOracle::Slot* ConnectivityOracle::find(std::uint32_t lo, std::uint32_t hi) {
  return const_cast<Slot*>(static_cast<const ConnectivityOracle*>(this)->find(lo, hi));
}

void ConnectivityOracle::prefetch(CellIndex a, CellIndex b) const {
  if (slots_.empty() || !grid().inBounds(a) || !grid().inBounds(b)) return;
  std::uint32_t lo = static_cast<std::uint32_t>(grid().index(a)), hi = static_cast<std::uint32_t>(grid().index(b));
  if (lo > hi) std::swap(lo, hi);
  const char* set = reinterpret_cast<const char*>(&slots_[setOf(lo, hi) * ways_]);
  __builtin_prefetch(set);
  __builtin_prefetch(set + ways_ * sizeof(Slot) - 1);
}

bool ConnectivityOracle::fresh(const Slot& s, CellIndex a, CellIndex b) const {
  if (epoch_ == s.epoch) return true;  // no mask change since it was computed
  if (epoch_ - s.epoch <= kRecentEpochs) {
    // Quick test: no cell changed since s.epoch inside the box of a and b grown to whole buckets
    // means no bucket the segment touches (all inside that box) was stamped since: the same
    // answer as the walk below, without reading the stamps.
    const int bc = params_.bucket_cells;
    const int bx0 = std::min(a.x, b.x) / bc, bx1 = std::max(a.x, b.x) / bc;
    const int by0 = std::min(a.y, b.y) / bc, by1 = std::max(a.y, b.y) / bc;
    const CellRect box{bx0 * bc, by0 * bc, (bx1 + 1) * bc, (by1 + 1) * bc};
    bool clear = true;
    for (std::uint32_t e = s.epoch + 1; e <= epoch_ && clear; ++e) {
      clear = recent_changes_[e % kRecentEpochs].intersected(box).empty();
    }
    if (clear) return true;
    // The buckets stamped since s.epoch are exactly those listed for the epochs s.epoch + 1 ..
    // epoch_ (a stamp only grows). When they are few, test each against the segment (the same
    // per-column arithmetic as the walk below, so the same answer) instead of walking every
    // bucket of the segment.
    std::size_t listed = 0;
    for (std::uint32_t e = s.epoch + 1; e <= epoch_; ++e) listed += recent_buckets_[e % kRecentEpochs].size();
    if (listed <= kBucketListLimit && buckets_x_ <= 0x10000 && buckets_y_ <= 0x10000) {  // (by, bx) fit 16 bits each
      for (std::uint32_t e = s.epoch + 1; e <= epoch_; ++e) {
        for (const std::uint32_t bxy : recent_buckets_[e % kRecentEpochs]) {
          const int bx = static_cast<int>(bxy & 0xFFFFu), by = static_cast<int>(bxy >> 16);
          // The walk visits only buckets inside the segment's bucket box (its columns and rows
          // are those of the two end cells' buckets, see forEachSegmentBucket()).
          if (bx < bx0 || bx > bx1 || by < by0 || by > by1) continue;
          if (segmentTouchesBucket(a, b, bx, by)) return false;
        }
      }
      return true;
    }
  }
  bool ok = true;
  forEachSegmentBucket(a, b, [&](int bx, int by) {
    if (stamps_[static_cast<std::size_t>(by) * buckets_x_ + bx] > s.epoch) ok = false;
  });
  return ok;
}

bool ConnectivityOracle::segmentTouchesBucket(CellIndex a, CellIndex b, int bx, int by) const {
  const SegmentSpan s = segmentSpan(a, b);
  if (bx < s.c0 || bx > s.c1 || bx < 0 || bx >= buckets_x_) return false;
  int r0 = 0, r1 = -1;
  segmentColumnRows(s.xa, s.ya, s.xb, s.yb, bx, r0, r1);
  return by >= r0 && by <= r1;
}

bool ConnectivityOracle::clearSupercover(CellIndex a, CellIndex b) const {
  // walkSupercover()'s steps (same cells, same order) on a pointer into the mask: a step in x
  // moves it by sx, a step in y by sy rows, instead of computing y * width + x for every cell.
  // a and b are in bounds, so every cell of the supercover (inside their box) is.
  const std::ptrdiff_t w = grid().width();
  const std::uint8_t* p = mask_.blocked().data() + grid().index(a);
  const int dx = b.x > a.x ? b.x - a.x : a.x - b.x;
  const int dy = b.y > a.y ? b.y - a.y : a.y - b.y;
  const std::ptrdiff_t sx = b.x > a.x ? 1 : -1;
  const std::ptrdiff_t sy = b.y > a.y ? w : -w;
  int error = dx - dy;
  const int ddx = 2 * dx;
  const int ddy = 2 * dy;
  int n = 1 + dx + dy;
  while (n > 0) {
    if (*p != 0) return false;
    if (error > 0) {
      p += sx;
      error -= ddy;
      --n;
    } else if (error < 0) {
      p += sy;
      error += ddx;
      --n;
    } else {
      if (n == 1) break;                           // at b
      if (p[sx] != 0 || p[sy] != 0) return false;  // through a corner: both side cells
      p += sx + sy;
      error += ddx - ddy;
      n -= 2;
    }
  }
  return true;
}

bool ConnectivityOracle::connectedUncached(CellIndex a, CellIndex b) const {
  if (!grid().inBounds(a) || !grid().inBounds(b)) return false;
  if (grid().index(a) > grid().index(b)) std::swap(a, b);
  return walkSupercover(
      a, b, [&](int x, int y) { return grid().inBounds(x, y) && mask_.blocked()[grid().index(x, y)] == 0; });
}

bool ConnectivityOracle::isCached(CellIndex a, CellIndex b) const {
  if (!grid().inBounds(a) || !grid().inBounds(b) || slots_.empty()) return false;
  std::uint32_t lo = static_cast<std::uint32_t>(grid().index(a)), hi = static_cast<std::uint32_t>(grid().index(b));
  if (lo == hi) return false;
  if (lo > hi) std::swap(lo, hi);
  const Slot* s = find(lo, hi);
  return s != nullptr && fresh(*s, a, b);
}

bool ConnectivityOracle::connected(CellIndex a, CellIndex b) {
  if (!grid().inBounds(a) || !grid().inBounds(b)) return false;
  std::uint32_t lo = static_cast<std::uint32_t>(grid().index(a)), hi = static_cast<std::uint32_t>(grid().index(b));
  if (lo == hi) return mask_.blocked()[lo] == 0;
  if (lo > hi) {
    std::swap(lo, hi);
    std::swap(a, b);
  }
  return lookup(a, b, lo, hi, &slots_[setOf(lo, hi) * ways_]);
}

void ConnectivityOracle::connectedMany(CellIndex a, const CellIndex* bs, std::size_t n, std::uint8_t* out) {
  // Pass 1 answers the pairs that need no cache (a cell off the map: false; the origin itself:
  // its own cell) and hashes the others; pass 2 looks those up in order, loading each set kAhead
  // pairs ahead. Only the lookups touch the cache and its counters, as in connected().
  constexpr std::size_t kAhead = 8;
  if (!grid().inBounds(a)) {
    std::fill(out, out + n, std::uint8_t{0});
    return;
  }
  many_.resize(n);
  const auto w = static_cast<unsigned>(grid().width()), h = static_cast<unsigned>(grid().height());
  const std::uint32_t ia = static_cast<std::uint32_t>(grid().index(a));
  for (std::size_t k = 0; k < n; ++k) {
    const CellIndex b = bs[k];
    Pending& q = many_[k];
    q.set = nullptr;
    if (static_cast<unsigned>(b.x) >= w || static_cast<unsigned>(b.y) >= h) {
      out[k] = 0;
      continue;
    }
    const std::uint32_t ib = static_cast<std::uint32_t>(b.y) * w + static_cast<std::uint32_t>(b.x);
    if (ib == ia) {
      out[k] = mask_.blocked()[ia] == 0 ? 1 : 0;
      continue;
    }
    q.lo = ia < ib ? ia : ib;
    q.hi = ia < ib ? ib : ia;
    q.set = &slots_[setOf(q.lo, q.hi) * ways_];
  }
  auto load = [&](std::size_t k) {
    if (many_[k].set == nullptr) return;
    const char* set = reinterpret_cast<const char*>(many_[k].set);
    __builtin_prefetch(set);
    __builtin_prefetch(set + ways_ * sizeof(Slot) - 1);
  };
  for (std::size_t k = 0; k < kAhead && k < n; ++k) load(k);
  for (std::size_t k = 0; k < n; ++k) {
    if (k + kAhead < n) load(k + kAhead);
    const Pending& q = many_[k];
    if (q.set == nullptr) continue;
    const bool v = q.lo == ia ? lookup(a, bs[k], q.lo, q.hi, q.set) : lookup(bs[k], a, q.lo, q.hi, q.set);
    out[k] = v ? 1 : 0;
  }
}

bool ConnectivityOracle::lookup(CellIndex a, CellIndex b, std::uint32_t lo, std::uint32_t hi, Slot* set) {
  ++tick_;
  Slot* target = nullptr;
  for (std::size_t w = 0; w < ways_; ++w) {
    if (set[w].lo == lo && set[w].hi == hi) {
      target = &set[w];
      break;
    }
  }
  if (target != nullptr) {
    if (fresh(*target, a, b)) {
      // No bucket of its segment changed since target->epoch: the answer holds at this epoch too,
      // so later hits before the next mask change skip the stamp walk.
      target->epoch = epoch_;
      ++stats_.hits;
      target->use = (target->use & kValueBit) | (tick_ & ~kValueBit);
      return (target->use & kValueBit) != 0;
    }
    ++stats_.invalidations;  // recomputed in place below
  } else {
    // An empty way, else the least recently used one (ticks compared modulo 2^31).
    for (std::size_t w = 0; w < ways_ && target == nullptr; ++w) {
      if (set[w].lo == set[w].hi) target = &set[w];
    }
    if (target == nullptr) {
      target = &set[0];
      std::uint32_t oldest = 0;
      for (std::size_t w = 0; w < ways_; ++w) {
        const std::uint32_t age = (tick_ - set[w].use) & ~kValueBit;
        if (age > oldest) {
          oldest = age;
          target = &set[w];
        }
      }
      ++stats_.lru_evictions;
    } else {
      ++size_;
    }
  }
  ++stats_.misses;
  const bool value = clearSupercover(a, b);
  *target = Slot{lo, hi, epoch_, (tick_ & ~kValueBit) | (value ? kValueBit : 0u)};
  return value;
}

}  // namespace gvdtg::topology
