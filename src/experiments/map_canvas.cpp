// SPDX-License-Identifier: BSD-3-Clause
#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "experiments/internal/map_canvas.hpp"
#include "gvdtg/grid/grid_algorithms.hpp"

namespace gvdtg::experiments::detail {

std::uint64_t Rng::next() {
  state_ += 0x9E3779B97F4A7C15ull;
  std::uint64_t z = state_;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

int Rng::uniform(int lo, int hi) {
  if (hi <= lo) return lo;
  const std::uint64_t span = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - lo + 1);
  return lo + static_cast<int>(next() % span);
}

std::uint64_t mixSeed(const std::string& tag, std::uint64_t seed, std::uint64_t sub) {
  std::uint64_t h = 1469598103934665603ull;
  for (const char ch : tag) h = (h ^ static_cast<unsigned char>(ch)) * 1099511628211ull;
  Rng r(h ^ (seed * 0xD1B54A32D192ED03ull) ^ (sub * 0x8CB92BA72F3D8DD7ull));
  r.next();
  return r.next();
}

void Canvas::fill(int x0, int y0, int x1, int y1, std::uint8_t v) {
  x0 = std::max(0, x0), y0 = std::max(0, y0), x1 = std::min(w_, x1), y1 = std::min(h_, y1);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) c_[idx(x, y)] = v;
}

void Canvas::disk(int cx, int cy, int r) {
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      if (dx * dx + dy * dy <= r * r) set(cx + dx, cy + dy, 1);
}

bool Canvas::allFree(const CellRect& r, int margin) const {
  for (int y = r.y0 - margin; y < r.y1 + margin; ++y)
    for (int x = r.x0 - margin; x < r.x1 + margin; ++x)
      if (occ(x, y)) return false;
  return true;
}

void Canvas::border() {
  fill(0, 0, w_, kBorder, 1);
  fill(0, h_ - kBorder, w_, h_, 1);
  fill(0, 0, kBorder, h_, 1);
  fill(w_ - kBorder, 0, w_, h_, 1);
}

int FloorPlan::roomAt(int x, int y) const {
  // The smallest room holding the cell: a room may lie inside a labelled hall or floor.
  int best = -1;
  long long best_area = 0;
  for (std::size_t i = 0; i < rooms.size(); ++i) {
    const CellRect& r = rooms[i].rect;
    const long long area = static_cast<long long>(r.width()) * r.height();
    if (r.contains(x, y) && (best < 0 || area < best_area)) best = static_cast<int>(i), best_area = area;
  }
  return best;
}

FloorPlan newPlan(Rng& rng, int min_w_m, int max_w_m, int min_h_m, int max_h_m) {
  FloorPlan d;
  const int w = rng.uniform(min_w_m * 20, max_w_m * 20), h = rng.uniform(min_h_m * 20, max_h_m * 20);
  d.c = Canvas(w, h, 1);
  return d;
}

CellRect interior(const FloorPlan& d) {
  return {kBorder, kBorder, d.c.width() - kBorder, d.c.height() - kBorder};
}

int FloorPlan::addRoom(const std::string& kind, const CellRect& r) {
  c.carve(r);
  rooms.push_back({kind, r});
  return static_cast<int>(rooms.size()) - 1;
}

// Cell (along, across) of a wall: `vertical` walls run along y, so along is y.
static bool freeWallCell(const Canvas& c, bool vertical, int along, int across) {
  return vertical ? c.freeAt(across, along) : c.freeAt(along, across);
}

// Both sides of the wall are free over the door and two cells beyond it.
static bool doorFits(const Canvas& c, bool vertical, int across0, int thick, int s, int width) {
  for (int a = s - 2; a < s + width + 2; ++a)
    if (!freeWallCell(c, vertical, a, across0 - 1) || !freeWallCell(c, vertical, a, across0 + thick)) return false;
  return true;
}

bool carveDoor(FloorPlan& d, Rng& rng, bool vertical, int across0, int thick, int span_lo, int span_hi, int width) {
  if (span_hi - span_lo < width) return false;
  int s = -1;
  for (int attempt = 0; attempt < 40 && s < 0; ++attempt) {
    const int t = rng.uniform(span_lo, span_hi - width);
    if (doorFits(d.c, vertical, across0, thick, t, width)) s = t;
  }
  // Rooms split further may leave few places between their walls: look at every one in turn.
  for (int t = span_lo; t <= span_hi - width && s < 0; ++t)
    if (doorFits(d.c, vertical, across0, thick, t, width)) s = t;
  if (s < 0) return false;
  CellDoor door{vertical, across0, across0 + thick, s, s + width, -1, -1};
  const int mid = s + width / 2;
  if (vertical) {
    d.c.fill(across0, s, across0 + thick, s + width, 0);
    door.room_a = d.roomAt(across0 - 1, mid);
    door.room_b = d.roomAt(across0 + thick, mid);
  } else {
    d.c.fill(s, across0, s + width, across0 + thick, 0);
    door.room_a = d.roomAt(mid, across0 - 1);
    door.room_b = d.roomAt(mid, across0 + thick);
  }
  d.doors.push_back(door);
  return true;
}

int clutter(Canvas& c, Rng& rng, const CellRect& area, int attempts, int min_side, int max_side, int keep) {
  int placed = 0;
  for (int k = 0; k < attempts; ++k) {
    const bool round = rng.chance(1, 3);
    const int w = rng.uniform(min_side, max_side);
    const int h = round ? w : rng.uniform(min_side, max_side);
    if (area.width() <= w || area.height() <= h) continue;
    const int x = rng.uniform(area.x0, area.x1 - w), y = rng.uniform(area.y0, area.y1 - h);
    const CellRect r{x, y, x + w, y + h};
    if (!c.allFree(r, keep)) continue;
    if (round)
      c.disk(x + w / 2, y + w / 2, w / 2);
    else
      c.block(r);
    ++placed;
  }
  return placed;
}

void fixDiagonals(Canvas& c) {
  bool changed = true;
  while (changed) {
    changed = false;
    for (int y = 0; y + 1 < c.height(); ++y)
      for (int x = 0; x + 1 < c.width(); ++x) {
        const bool a = c.freeAt(x, y), b = c.freeAt(x + 1, y), d = c.freeAt(x, y + 1), e = c.freeAt(x + 1, y + 1);
        if (a && e && !b && !d) {
          c.set(x, y, 1);
          changed = true;
        } else if (b && d && !a && !e) {
          c.set(x + 1, y, 1);
          changed = true;
        }
      }
  }
}

void thickenWalls(Canvas& c) {
  for (int y = 1; y + 1 < c.height(); ++y)
    for (int x = 1; x + 1 < c.width(); ++x) {
      if (c.freeAt(x, y)) continue;
      if (c.freeAt(x - 1, y) && c.freeAt(x + 1, y)) c.set(x + 1, y, 1);
      if (c.freeAt(x, y - 1) && c.freeAt(x, y + 1)) c.set(x, y + 1, 1);
    }
}

std::vector<int> freeComponents(const Canvas& c, int* count) {
  std::vector<int> label(c.data().size(), -1);
  std::vector<int> queue;
  int n = 0;
  const int w = c.width();
  for (std::size_t s = 0; s < label.size(); ++s) {
    if (c.data()[s] != 0 || label[s] >= 0) continue;
    queue.assign(1, static_cast<int>(s));
    label[s] = n;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const int x = queue[q] % w, y = queue[q] / w;
      const int nx[4] = {x + 1, x - 1, x, x}, ny[4] = {y, y, y + 1, y - 1};
      for (int k = 0; k < 4; ++k) {
        if (!c.freeAt(nx[k], ny[k])) continue;
        const std::size_t ni = c.idx(nx[k], ny[k]);
        if (label[ni] >= 0) continue;
        label[ni] = n;
        queue.push_back(static_cast<int>(ni));
      }
    }
    ++n;
  }
  *count = n;
  return label;
}

void keepComponent(Canvas& c, CellIndex keep) {
  int n = 0;
  const std::vector<int> label = freeComponents(c, &n);
  const int k = c.freeAt(keep.x, keep.y) ? label[c.idx(keep.x, keep.y)] : -2;
  for (std::size_t i = 0; i < label.size(); ++i)
    if (label[i] >= 0 && label[i] != k) c.data()[i] = 1;
}

OccupancyGrid toGrid(const Canvas& c) {
  OccupancyGrid g(c.width(), c.height(), kRes, {}, CellState::Free);
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = c.data()[i] ? CellState::Occupied : CellState::Free;
  return g;
}

Canvas fromGrid(const OccupancyGrid& g) {
  Canvas c(g.width(), g.height(), 0);
  for (std::size_t i = 0; i < g.size(); ++i) c.data()[i] = g[i] == CellState::Free ? 0 : 1;
  return c;
}

std::vector<std::uint8_t> blockedMask(const Canvas& c, double radius_m) {
  return inflate(toGrid(c), radius_m, true);
}

std::vector<std::uint8_t> reachCentres(const Canvas& c, CellIndex start, double radius_m) {
  const std::vector<std::uint8_t> blocked = blockedMask(c, radius_m);
  std::vector<std::uint8_t> centre(blocked.size(), 0);
  if (!c.in(start.x, start.y) || blocked[c.idx(start.x, start.y)]) return centre;
  std::vector<CellIndex> queue{start};
  centre[c.idx(start.x, start.y)] = 1;
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const CellIndex p = queue[q];
    const CellIndex nb[4] = {{p.x + 1, p.y}, {p.x - 1, p.y}, {p.x, p.y + 1}, {p.x, p.y - 1}};
    for (const CellIndex& n : nb) {
      if (!c.in(n.x, n.y)) continue;
      const std::size_t i = c.idx(n.x, n.y);
      if (blocked[i] || centre[i]) continue;
      centre[i] = 1;
      queue.push_back(n);
    }
  }
  return centre;
}

std::vector<std::uint8_t> diskReach(const Canvas& c, CellIndex start, double radius_m) {
  const std::vector<std::uint8_t> centre = reachCentres(c, start, radius_m);
  std::vector<std::uint8_t> cover(centre.size(), 0);
  const std::vector<CellIndex> foot = footprintOffsets(radius_m / kRes);
  const auto isCentre = [&](int x, int y) { return c.in(x, y) && centre[c.idx(x, y)] != 0; };
  for (int y = 0; y < c.height(); ++y)
    for (int x = 0; x < c.width(); ++x) {
      if (!centre[c.idx(x, y)]) continue;
      cover[c.idx(x, y)] = 1;
      // An inner centre's footprint lies within its neighbours' footprints.
      if (isCentre(x + 1, y) && isCentre(x - 1, y) && isCentre(x, y + 1) && isCentre(x, y - 1)) continue;
      for (const CellIndex& o : foot)
        if (c.freeAt(x + o.x, y + o.y)) cover[c.idx(x + o.x, y + o.y)] = 1;
    }
  return cover;
}

CellIndex findStart(const Canvas& c, CellIndex hint, double clearance_m) {
  const std::vector<std::uint8_t> blocked = blockedMask(c, clearance_m);
  CellIndex best{-1, -1};
  long long best_d = -1;
  for (int y = 0; y < c.height(); ++y)
    for (int x = 0; x < c.width(); ++x) {
      if (blocked[c.idx(x, y)] || c.occ(x, y)) continue;
      const long long dx = x - hint.x, dy = y - hint.y, dd = dx * dx + dy * dy;
      if (best_d < 0 || dd < best_d) best_d = dd, best = {x, y};
    }
  return best;
}

double clearance(const Canvas& c, CellIndex p, int window) {
  double best = window * kRes;
  for (int dy = -window; dy <= window; ++dy)
    for (int dx = -window; dx <= window; ++dx) {
      if (!c.occ(p.x + dx, p.y + dy)) continue;
      const double ex = std::max(std::abs(dx) - 0.5, 0.0), ey = std::max(std::abs(dy) - 0.5, 0.0);
      best = std::min(best, std::hypot(ex, ey) * kRes);
    }
  return best;
}

std::vector<int> unreachedBlobs(const Canvas& c, CellIndex start, std::vector<int>* sizes) {
  const std::vector<std::uint8_t> reach = diskReach(c, start, 0.25);
  Canvas unreached(c.width(), c.height(), 1);
  for (std::size_t i = 0; i < reach.size(); ++i) unreached.data()[i] = (c.data()[i] == 0 && !reach[i]) ? 0 : 1;
  int n = 0;
  std::vector<int> label = freeComponents(unreached, &n);
  sizes->assign(static_cast<std::size_t>(n), 0);
  for (const int l : label)
    if (l >= 0) ++(*sizes)[static_cast<std::size_t>(l)];
  return label;
}

void fillUnreachable(Canvas& c, CellIndex start, int max_blob) {
  for (int round = 0; round < 6; ++round) {
    std::vector<int> size;
    const std::vector<int> label = unreachedBlobs(c, start, &size);
    bool filled = false;
    for (std::size_t i = 0; i < label.size(); ++i)
      if (label[i] >= 0 && size[static_cast<std::size_t>(label[i])] > max_blob) c.data()[i] = 1, filled = true;
    if (!filled) return;
    thickenWalls(c);
    fixDiagonals(c);
    keepComponent(c, start);
  }
}

}  // namespace gvdtg::experiments::detail
