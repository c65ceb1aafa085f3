// SPDX-License-Identifier: BSD-3-Clause
#include "gvd/internal/obstacle_index.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#if defined(__SSE2__) && !defined(__FMA__)
#include <emmintrin.h>
#endif

namespace gvdtg::gvd::internal {

void ObstacleIndex::reset(const OccupancyGrid& map) {
  w_ = map.width();
  h_ = map.height();
  nbx_ = (w_ + 2 + kBucket - 1) / kBucket;
  nby_ = (h_ + 2 + kBucket - 1) / kBucket;
  buckets_.assign(static_cast<std::size_t>(nbx_) * static_cast<std::size_t>(nby_), {});
  boxes_.assign(buckets_.size(), {});
  nwords_ = (nbx_ + 63) / 64;
  nonempty_.assign(static_cast<std::size_t>(nby_) * static_cast<std::size_t>(nwords_), 0);
  words_ = (w_ + 2 + 63) / 64;
  bits_.assign(static_cast<std::size_t>(h_ + 2) * static_cast<std::size_t>(words_), 0);
  count_ = 0;
  for (int x = -1; x <= w_; ++x) {
    insert(x, -1);
    insert(x, h_);
  }
  for (int y = 0; y < h_; ++y) {
    insert(-1, y);
    insert(w_, y);
  }
  for (int y = 0; y < h_; ++y) {
    for (int x = 0; x < w_; ++x) {
      if (isBoundary(map, x, y)) insert(x, y);
    }
  }
}

bool ObstacleIndex::isBoundary(const OccupancyGrid& map, int x, int y) const {
  if (map(x, y) != CellState::Occupied) return false;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      if ((dx != 0 || dy != 0) && !map.isOccupied(x + dx, y + dy)) return true;
    }
  }
  return false;
}

void ObstacleIndex::insert(int x, int y) {
  const int bi = bucketOf(x, y);
  auto& b = buckets_[static_cast<std::size_t>(bi)];
  b.push_back({x, y});
  Box& box = boxes_[static_cast<std::size_t>(bi)];
  box = b.size() == 1 ? Box{x, y, x, y}
                      : Box{std::min(box.x0, x), std::min(box.y0, y), std::max(box.x1, x), std::max(box.y1, y)};
  const int by = bi / nbx_, bx = bi % nbx_;
  nonempty_[static_cast<std::size_t>(by) * static_cast<std::size_t>(nwords_) + static_cast<std::size_t>(bx >> 6)] |=
      std::uint64_t{1} << (bx & 63);
  setBit(x, y, true);
  ++count_;
}

void ObstacleIndex::erase(int x, int y) {
  const int bi = bucketOf(x, y);
  auto& b = buckets_[static_cast<std::size_t>(bi)];
  auto it = std::find(b.begin(), b.end(), CellIndex{x, y});
  if (it == b.end()) return;
  *it = b.back();
  b.pop_back();
  Box& box = boxes_[static_cast<std::size_t>(bi)];
  if (!b.empty() && (x == box.x0 || x == box.x1 || y == box.y0 || y == box.y1)) {  // it may have been extreme
    box = {b[0].x, b[0].y, b[0].x, b[0].y};
    for (const CellIndex& o : b)
      box = {std::min(box.x0, o.x), std::min(box.y0, o.y), std::max(box.x1, o.x), std::max(box.y1, o.y)};
  }
  if (b.empty()) {
    const int by = bi / nbx_, bx = bi % nbx_;
    nonempty_[static_cast<std::size_t>(by) * static_cast<std::size_t>(nwords_) + static_cast<std::size_t>(bx >> 6)] &=
        ~(std::uint64_t{1} << (bx & 63));
  }
  setBit(x, y, false);
  --count_;
}

void ObstacleIndex::update(const OccupancyGrid& map, const std::vector<CellIndex>& changed) {
  for (const CellIndex& c : changed) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = c.x + dx;
        const int y = c.y + dy;
        if (!map.inBounds(x, y)) continue;
        const bool want = isBoundary(map, x, y);
        const bool have = bit(x, y);
        if (want && !have) {
          insert(x, y);
        } else if (!want && have) {
          erase(x, y);
        }
      }
    }
  }
}

bool ObstacleIndex::contains(int x, int y) const {
  if (x < -1 || y < -1 || x > w_ || y > h_) return false;
  return bit(x, y);
}

template <class F>
void ObstacleIndex::forEachInBox(int x0, int y0, int x1, int y1, double px, double py, const double& max_d2,
                                 F&& f) const {
  // Inclusive cell box, clipped to the indexed extent [-1, w] × [-1, h]. Buckets run row by row
  // (the order decides ties); a bucket whose cell extent lies farther than sqrt(max_d2) from
  // (px, py) is skipped (its obstacles could not pass the callers' distance tests). `max_d2` is
  // re-read per bucket, so a caller may shrink it while visiting. `f` returns false to stop.
  x0 = std::max(x0, -1);
  y0 = std::max(y0, -1);
  x1 = std::min(x1, w_);
  y1 = std::min(y1, h_);
  if (x1 < x0 || y1 < y0) return;
  for (int by = (y0 + 1) / kBucket; by <= (y1 + 1) / kBucket; ++by) {
    const double cy0 = by * kBucket - 1, cy1 = cy0 + kBucket - 1;
    const double ey = std::max({0.0, cy0 - py, py - cy1});
    if (ey * ey > max_d2) continue;
    bool go = true;
    forNonEmpty(by, (x0 + 1) / kBucket, (x1 + 1) / kBucket, [&](int bx) {  // empty buckets add nothing
      if (boxDist2(by * nbx_ + bx, px, py) > max_d2) return true;
      for (const CellIndex& o : buckets_[static_cast<std::size_t>(by * nbx_ + bx)]) {
        if (o.x >= x0 && o.x <= x1 && o.y >= y0 && o.y <= y1) {
          if (!f(o)) return go = false;
        }
      }
      return true;
    });
    if (!go) return;
  }
}

std::optional<int> ObstacleIndex::chebyshevReach(int x, int y, int r0, int dr, int r_cap) const {
  // The square of half-side r around (x, y) holds an obstacle iff the Chebyshev distance d of the
  // nearest one is <= r, so the answer is the first window size of the sequence r0, r0 + dr, ...
  // (capped at r_cap) that reaches d. d comes from the bitmap rows y, y +- 1, ... taking in each
  // row the obstacle next to column x on either side, until the row offset exceeds the best.
  int best = std::numeric_limits<int>::max();
  const int lim = std::max(r_cap, 0);  // no window is larger
  const int xlo = std::max(x - lim, -1), xhi = std::min(x + lim, w_);
  if (xlo <= xhi) {
    for (int j = 0; j <= lim && j < best; ++j) {
      for (const int yy : {y - j, y + j}) {
        if (yy < -1 || yy > h_ || (j == 0 && yy != y)) continue;
        const std::uint64_t* row = &bits_[static_cast<std::size_t>(yy + 1) * static_cast<std::size_t>(words_)];
        const int reach = std::min(best - 1, lim);  // only a strictly better one matters
        const int lo = std::max(xlo, x - reach), hi = std::min(xhi, x + reach);
        const int l = lastSetIn(row, lo + 1, std::min(x, hi) + 1);
        if (l >= 0) best = std::min(best, std::max(j, x - (l - 1)));
        const int r = firstSetIn(row, std::max(x + 1, lo) + 1, hi + 1);
        if (r >= 0) best = std::min(best, std::max(j, (r - 1) - x));
        if (j == 0) break;
      }
    }
  }
  for (int r = std::max(0, r0);; r += std::max(1, dr)) {
    if (r > r_cap) r = r_cap;
    if (best <= r) return r;
    if (r >= r_cap) return std::nullopt;
  }
}

namespace {

// The query box of nearest() / nearestReference(): the cells within ceil(bound) + 1 of the
// rounded query point, clipped to the map and its edge ring.
struct QueryBox {
  int x0, y0, x1, y1;
  bool empty() const { return x1 < x0 || y1 < y0; }
};

[[gnu::always_inline]] inline QueryBox cellBox(double px, double py, double bound, int w, int h) {
  const int b = static_cast<int>(std::ceil(bound));
  const int cx = roundHalfAway(px), cy = roundHalfAway(py);
  return {std::max(cx - b - 1, -1), std::max(cy - b - 1, -1), std::min(cx + b + 1, w), std::min(cy + b + 1, h)};
}

// Keeps `o` when strictly nearer than the best so far (ties keep the first found); the first
// obstacle found may sit exactly at the bound.
inline void offer(const CellIndex& o, double px, double py, double& best2, ObstacleIndex::Nearest& best) {
  const double dx = o.x - px, dy = o.y - py;
  const double d2 = dx * dx + dy * dy;
  if (d2 < best2 || (!best.found && d2 <= best2)) {
    best2 = d2;
    best.cell = o;
    best.found = true;
  }
}

// The smallest d2 = (o.x - px)² + (o.y - py)² over the n cells at `o`: the same doubles as
// offer() computes (IEEE subtraction, multiplication and the sum of two squares are exact
// functions of their operands), two cells at a time with SSE2, without branches.
inline double bucketMin2(const CellIndex* o, std::size_t n, double px, double py) {
  static_assert(sizeof(CellIndex) == 2 * sizeof(int));
  std::size_t k = 0;
  double m = std::numeric_limits<double>::infinity();
#if defined(__SSE2__) && !defined(__FMA__)  // with FMA the compiler may fuse the scalar sums differently
  const __m128d p = _mm_set_pd(py, px);     // (px, py)
  __m128d mv = _mm_set1_pd(m);
  for (; k + 2 <= n; k += 2) {
    const __m128i xy = _mm_loadu_si128(reinterpret_cast<const __m128i*>(o + k));    // x0 y0 x1 y1
    const __m128d a = _mm_sub_pd(_mm_cvtepi32_pd(xy), p);                           // (dx0, dy0)
    const __m128d b = _mm_sub_pd(_mm_cvtepi32_pd(_mm_shuffle_epi32(xy, 0x0E)), p);  // (dx1, dy1)
    const __m128d a2 = _mm_mul_pd(a, a), b2 = _mm_mul_pd(b, b);
    const __m128d s = _mm_add_pd(_mm_unpacklo_pd(a2, b2), _mm_unpackhi_pd(a2, b2));  // (d2_0, d2_1)
    mv = _mm_min_pd(s, mv);
  }
  m = std::min(_mm_cvtsd_f64(mv), _mm_cvtsd_f64(_mm_unpackhi_pd(mv, mv)));
#endif
  for (; k < n; ++k) {
    const double dx = o[k].x - px, dy = o[k].y - py;
    const double d2 = dx * dx + dy * dy;
    m = d2 < m ? d2 : m;
  }
  return m;
}

// The first cell of a bucket's list at squared distance m from (px, py) (m = bucketMin2()).
const CellIndex* firstAt(const std::vector<CellIndex>& b, double m, double px, double py) {
  for (const CellIndex& o : b) {
    const double dx = o.x - px, dy = o.y - py;
    if (dx * dx + dy * dy == m) return &o;
  }
  return nullptr;
}

}  // namespace

ObstacleIndex::Nearest ObstacleIndex::nearest(double px, double py, double bound) const {
  Nearest best;
  best.distance = std::numeric_limits<double>::infinity();
  double best2 = bound * bound;
  const QueryBox q = cellBox(px, py, bound, w_, h_);
  if (q.empty()) return best;
  const int x0 = q.x0, y0 = q.y0, x1 = q.x1, y1 = q.y1;
  // forEachInBox()'s bucket order and pruning, without its per-obstacle box test: an obstacle
  // outside the box lies more than b + 1 >= bound + 1 from (px, py) on one axis, so it fails
  // d2 <= best2 <= bound² anyway. Pruning by the shrinking best distance keeps the result
  // exact: a skipped bucket holds only obstacles with d2 > best2, which would not replace the
  // best (ties keep the first found) = nearestReference().
  for (int by = (y0 + 1) / kBucket; by <= (y1 + 1) / kBucket; ++by) {
    const double cy0 = by * kBucket - 1, cy1 = cy0 + kBucket - 1;
    const double ey = std::max({0.0, cy0 - py, py - cy1});
    if (ey * ey > best2) continue;
    forNonEmpty(by, (x0 + 1) / kBucket, (x1 + 1) / kBucket, [&](int bx) {  // empty buckets offer nothing
      if (boxDist2(by * nbx_ + bx, px, py) > best2) return true;
      // offer() over the bucket in list order keeps the first cell at the bucket's minimum m
      // when m passes its test, else nothing: find m first (no branch per cell), then the cell.
      const std::vector<CellIndex>& b = buckets_[static_cast<std::size_t>(by * nbx_ + bx)];
      const double m = bucketMin2(b.data(), b.size(), px, py);
      if (!(m < best2 || (!best.found && m <= best2))) return true;
      if (const CellIndex* o = firstAt(b, m, px, py)) {
        best.cell = *o;
        best2 = m;
        best.found = true;
        return true;
      }
      for (const CellIndex& o : b) offer(o, px, py, best2, best);  // not reached: m is some cell's d2
      return true;
    });
  }
  if (best.found) best.distance = std::sqrt(best2);
  return best;
}

ObstacleIndex::Nearest ObstacleIndex::nearestRings(double px, double py, double bound) const {
  // The answer of nearest() (= nearestReference()). nearestReference() takes, among the obstacles with d2 <= bound²,
  // the smallest d2 and, among equal ones, the first in bucket order (bucket row, bucket column, list position). Here
  // the buckets are visited in rings around the query point's bucket, nearest first, so the bound shrinks fast; the tie
  // rule is kept by comparing bucket indices (row-major, so ascending index is bucket order) when a bucket's minimum
  // equals the best so far, and within a bucket the first cell at its minimum is taken. A bucket whose cell extent lies
  // farther than the best is skipped (it holds only d2 > best2), and the rings stop once every further bucket does.
  // Obstacles outside the query box lie farther than the bound, so they never pass.
  Nearest best;
  best.distance = std::numeric_limits<double>::infinity();
  double best2 = bound * bound;
  const QueryBox q = cellBox(px, py, bound, w_, h_);
  if (q.empty()) return best;
  const int bx0 = (q.x0 + 1) / kBucket, bx1 = (q.x1 + 1) / kBucket;
  const int by0 = (q.y0 + 1) / kBucket, by1 = (q.y1 + 1) / kBucket;
  const int pbx = std::clamp((std::clamp(roundHalfAway(px), -1, w_) + 1) / kBucket, bx0, bx1);
  const int pby = std::clamp((std::clamp(roundHalfAway(py), -1, h_) + 1) / kBucket, by0, by1);
  int best_bucket = std::numeric_limits<int>::max();
  auto visit = [&](int by, int bx) {
    const int bi = by * nbx_ + bx;
    if (boxDist2(bi, px, py) > best2) return;
    const std::vector<CellIndex>& b = buckets_[static_cast<std::size_t>(bi)];
    const double m = bucketMin2(b.data(), b.size(), px, py);
    if (!(m < best2 || (m == best2 && (!best.found || bi < best_bucket)))) return;
    if (const CellIndex* o = firstAt(b, m, px, py)) {
      best.cell = *o;
      best2 = m;
      best.found = true;
      best_bucket = bi;
    }
  };
  auto occupied = [&](int by, int bx) {
    return ((nonempty_[static_cast<std::size_t>(by) * static_cast<std::size_t>(nwords_) +
                       static_cast<std::size_t>(bx >> 6)] >>
             (bx & 63)) &
            1u) != 0;
  };
  const int kmax = std::max({pbx - bx0, bx1 - pbx, pby - by0, by1 - pby});
  for (int k = 0; k <= kmax; ++k) {
    if (k > 0) {
      // Every cell of ring k (and beyond) lies at least g from the query point on some axis.
      const double g = std::min({px - ((pbx - k) * kBucket + kBucket - 2), (pbx + k) * kBucket - 1 - px,
                                 py - ((pby - k) * kBucket + kBucket - 2), (pby + k) * kBucket - 1 - py});
      if (g > 0.0 && g * g > best2 * (1.0 + 1e-12) + 1e-12) break;
    }
    const int rx0 = std::max(bx0, pbx - k), rx1 = std::min(bx1, pbx + k);
    for (const int by : {pby - k, pby + k}) {
      if (by < by0 || by > by1) continue;
      forNonEmpty(by, rx0, rx1, [&](int bx) {
        visit(by, bx);
        return true;
      });
      if (k == 0) break;
    }
    if (k == 0) continue;
    const int ry0 = std::max(by0, pby - k + 1), ry1 = std::min(by1, pby + k - 1);
    for (const int bx : {pbx - k, pbx + k}) {
      if (bx < bx0 || bx > bx1) continue;
      for (int by = ry0; by <= ry1; ++by) {
        if (occupied(by, bx)) visit(by, bx);
      }
    }
  }
  if (best.found) best.distance = std::sqrt(best2);
  return best;
}

ObstacleIndex::Nearest ObstacleIndex::nearestReference(double px, double py, double bound) const {
  // Every obstacle of the query box in bucket-row order, no pruning: the tie rule nearest() keeps.
  Nearest best;
  best.distance = std::numeric_limits<double>::infinity();
  double best2 = bound * bound;
  const QueryBox q = cellBox(px, py, bound, w_, h_);
  if (q.empty()) return best;
  for (int by = (q.y0 + 1) / kBucket; by <= (q.y1 + 1) / kBucket; ++by) {
    for (int bx = (q.x0 + 1) / kBucket; bx <= (q.x1 + 1) / kBucket; ++bx) {
      for (const CellIndex& o : buckets_[static_cast<std::size_t>(by * nbx_ + bx)]) {
        if (o.x >= q.x0 && o.x <= q.x1 && o.y >= q.y0 && o.y <= q.y1) offer(o, px, py, best2, best);
      }
    }
  }
  if (best.found) best.distance = std::sqrt(best2);
  return best;
}

void ObstacleIndex::within(double px, double py, double bound, std::vector<CellIndex>& out) const {
  const int b = static_cast<int>(std::ceil(bound));
  const int cx = roundHalfAway(px), cy = roundHalfAway(py);
  const double b2 = bound * bound;
  forEachInBox(cx - b - 1, cy - b - 1, cx + b + 1, cy + b + 1, px, py, b2, [&](const CellIndex& o) {
    const double dx = o.x - px, dy = o.y - py;
    if (dx * dx + dy * dy < b2) out.push_back(o);
    return true;
  });
}

bool ObstacleIndex::anyWithin(double px, double py, double bound) const {
  bool any = false;
  const int b = static_cast<int>(std::ceil(bound));
  const int cx = roundHalfAway(px), cy = roundHalfAway(py);
  const double b2 = bound * bound;
  forEachInBox(cx - b - 1, cy - b - 1, cx + b + 1, cy + b + 1, px, py, b2, [&](const CellIndex& o) {
    const double dx = o.x - px, dy = o.y - py;
    any = dx * dx + dy * dy < b2;
    return !any;  // the first hit answers
  });
  return any;
}

}  // namespace gvdtg::gvd::internal
