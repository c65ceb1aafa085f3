// SPDX-License-Identifier: BSD-3-Clause
// SLAM-style edits of a generated ground truth: what gmapping, slam_toolbox or cartographer maps
// used as worlds look like. Edits never touch the start's surroundings or a door's opening
// (except the narrowing edit itself), and the result is checked like a generated map.
#include <algorithm>
#include <cstdlib>

#include "experiments/internal/map_canvas.hpp"
#include "gvdtg/common/error.hpp"
#include "gvdtg/grid/grid_algorithms.hpp"

namespace gvdtg::experiments {

using namespace detail;

namespace {

struct Edit {
  Canvas c;
  std::vector<std::uint8_t> keep;  // 1 = must stay free: the start's surroundings, door openings
  CellIndex start;
  Rng rng;
  bool kept(int x, int y) const { return !c.in(x, y) || keep[c.idx(x, y)] != 0; }
  CellIndex randomCell() { return {rng.uniform(1, c.width() - 2), rng.uniform(1, c.height() - 2)}; }
};

std::vector<std::uint8_t> keepMask(const GeneratedMap& m, const Canvas& c, CellIndex s) {
  std::vector<std::uint8_t> keep(c.data().size(), 0);
  const auto mark = [&](int x, int y) {
    if (c.in(x, y)) keep[c.idx(x, y)] = 1;
  };
  for (const CellIndex& o : diskOffsets(16.0)) mark(s.x + o.x, s.y + o.y);
  for (const Door& d : m.doors) {
    const DoorCells dc = doorCells(m.grid, d);
    for (int a = dc.line - 14; a <= dc.line + 14; ++a)
      for (int t = dc.s0; t < dc.s1; ++t) dc.vertical ? mark(a, t) : mark(t, a);
  }
  return keep;
}

// No corner-only free pair (and with `walls` no 1-cell wall) in [x0, x1] × [y0, y1] grown by 2.
// Every edit is checked so, and undone if it fails: a repair afterwards could fill a whole region.
bool locallyClean(const Canvas& c, int x0, int y0, int x1, int y1, bool walls) {
  for (int y = std::max(1, y0 - 2); y <= std::min(c.height() - 2, y1 + 2); ++y)
    for (int x = std::max(1, x0 - 2); x <= std::min(c.width() - 2, x1 + 2); ++x) {
      const bool a = c.freeAt(x, y), b = c.freeAt(x + 1, y), d = c.freeAt(x, y + 1), f = c.freeAt(x + 1, y + 1);
      if ((a && f && !b && !d) || (b && d && !a && !f)) return false;
      if (walls && !a && ((c.freeAt(x - 1, y) && b) || (c.freeAt(x, y - 1) && d))) return false;
    }
  return true;
}

// Sets cells to `v`, and restores them unless the neighbourhood stays clean.
bool tryEdit(Canvas& c, const std::vector<CellIndex>& cells, std::uint8_t v, bool walls) {
  if (cells.empty()) return false;
  std::vector<std::uint8_t> old;
  int x0 = cells[0].x, x1 = x0, y0 = cells[0].y, y1 = y0;
  for (const CellIndex& q : cells) {
    old.push_back(c.data()[c.idx(q.x, q.y)]);
    c.set(q.x, q.y, v);
    x0 = std::min(x0, q.x), x1 = std::max(x1, q.x), y0 = std::min(y0, q.y), y1 = std::max(y1, q.y);
  }
  if (locallyClean(c, x0, y0, x1, y1, walls)) return true;
  // Backwards, so a cell listed twice gets its first value back.
  for (std::size_t i = cells.size(); i-- > 0;) c.data()[c.idx(cells[i].x, cells[i].y)] = old[i];
  return false;
}

// Obstacle blobs of 1-3 cells on free cells anywhere but the kept ones.
void speckle(Edit& e, double area_m2) {
  const int n = static_cast<int>(area_m2 * e.rng.uniform(3, 8) / 10.0);
  const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
  for (int k = 0; k < n; ++k) {
    CellIndex p = e.randomCell();
    for (int t = 0; t < 50 && (e.c.occ(p.x, p.y) || e.kept(p.x, p.y)); ++t) p = e.randomCell();
    std::vector<CellIndex> blob{p};
    const int size = e.rng.uniform(1, 3);
    while (static_cast<int>(blob.size()) < size) {
      const CellIndex& b = blob[static_cast<std::size_t>(e.rng.uniform(0, static_cast<int>(blob.size()) - 1))];
      const int d = e.rng.uniform(0, 3);
      blob.push_back({b.x + dx[d], b.y + dy[d]});
    }
    bool ok = true;
    for (const CellIndex& b : blob) ok = ok && e.c.freeAt(b.x, b.y) && !e.kept(b.x, b.y);
    if (ok) tryEdit(e.c, blob, 1, false);
  }
}

// A cell on a wall face and the face's outward normal (towards free space).
bool wallFace(Edit& e, CellIndex& p, int& nx, int& ny) {
  const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
  for (int t = 0; t < 200; ++t) {
    p = e.randomCell();
    if (e.c.freeAt(p.x, p.y)) continue;
    const int first = e.rng.uniform(0, 3);
    for (int k = 0; k < 4; ++k) {
      const int d = (first + k) % 4;
      if (e.c.freeAt(p.x + dx[d], p.y + dy[d])) {
        nx = dx[d], ny = dy[d];
        return true;
      }
    }
  }
  return false;
}

// Walls grown or eroded by 1-2 cells over runs of 4-20 cells along their faces; erosion always
// leaves two cells of wall behind, growth never enters kept cells.
void ragged(Edit& e) {
  std::size_t faces = 0;
  for (int y = 1; y + 1 < e.c.height(); ++y)
    for (int x = 1; x + 1 < e.c.width(); ++x)
      if (e.c.occ(x, y) &&
          (e.c.freeAt(x + 1, y) || e.c.freeAt(x - 1, y) || e.c.freeAt(x, y + 1) || e.c.freeAt(x, y - 1)))
        ++faces;
  const int bumps = static_cast<int>(faces / 40);
  for (int b = 0; b < bumps; ++b) {
    CellIndex p;
    int nx = 0, ny = 0;
    if (!wallFace(e, p, nx, ny)) break;
    const int len = e.rng.uniform(4, 20), depth = e.rng.uniform(1, 2);
    const bool grow = e.rng.chance(1, 2);
    const int tx = -ny, ty = nx;  // along the face
    std::vector<CellIndex> cells;
    for (int i = 0; i < len; ++i) {
      const int qx = p.x + i * tx, qy = p.y + i * ty;
      if (!e.c.in(qx, qy) || e.c.freeAt(qx, qy) || e.c.occ(qx + nx, qy + ny)) break;  // the face ends
      if (grow) {
        for (int k = 1; k <= depth; ++k)
          if (!e.kept(qx + k * nx, qy + k * ny) && e.c.freeAt(qx + k * nx, qy + k * ny))
            cells.push_back({qx + k * nx, qy + k * ny});
        continue;
      }
      const int bx = qx - depth * nx, by = qy - depth * ny;
      const bool inner = bx > 0 && by > 0 && bx < e.c.width() - 1 && by < e.c.height() - 1;
      if (!inner || e.c.freeAt(bx, by) || e.c.freeAt(bx - nx, by - ny)) continue;
      for (int k = 0; k < depth; ++k) cells.push_back({qx - k * nx, qy - k * ny});
    }
    tryEdit(e.c, cells, grow ? 1 : 0, true);
  }
}

// Stray pillars and posts, each >= 0.6 m from every obstacle, so they never close a passage.
void pillars(Edit& e, double area_m2) {
  const int n = std::max(3, e.rng.uniform(static_cast<int>(area_m2 / 60.0), static_cast<int>(area_m2 / 25.0)));
  for (int k = 0, placed = 0; k < 40 * n && placed < n; ++k) {
    const int side = e.rng.uniform(6, 14);
    const CellIndex p = e.randomCell();
    const CellRect r{p.x, p.y, p.x + side, p.y + side};
    if (!e.c.allFree(r, kKeep)) continue;
    bool kept = false;
    for (int y = r.y0; y < r.y1 && !kept; ++y)
      for (int x = r.x0; x < r.x1 && !kept; ++x) kept = e.kept(x, y);
    if (kept) continue;
    if (e.rng.chance(1, 2))
      e.c.disk(p.x + side / 2, p.y + side / 2, side / 2);
    else
      e.c.block(r);
    ++placed;
  }
}

// The 4-connected cells of a line from a to b (at an exact corner it steps along x first), so a
// slit cut along it is never two cells wide.
std::vector<CellIndex> line4(CellIndex a, CellIndex b) {
  const int dx = std::abs(b.x - a.x), dy = std::abs(b.y - a.y), sx = b.x > a.x ? 1 : -1, sy = b.y > a.y ? 1 : -1;
  std::vector<CellIndex> out{a};
  int error = dx - dy;
  for (int x = a.x, y = a.y, n = dx + dy; n > 0; --n) {
    if (error >= 0 && x != b.x) {
      x += sx;
      error -= 2 * dy;
    } else {
      y += sy;
      error += 2 * dx;
    }
    out.push_back({x, y});
  }
  return out;
}

// A ray from `from` towards `to` that leaked into the first obstacle it meets: its cells there
// turn free while two more obstacle cells follow on the ray, up to `len` cells. A slit one cell
// wide that never goes through and never touches an earlier slit (`before` is the map without
// any); undone where it would break a cell rule.
void leakRay(Edit& e, const Canvas& before, CellIndex from, CellIndex to, int len) {
  to.x = std::clamp(to.x, 0, e.c.width() - 1);
  to.y = std::clamp(to.y, 0, e.c.height() - 1);
  const std::vector<CellIndex> ray = line4(from, to);
  std::size_t i = 0;
  while (i < ray.size() && e.c.freeAt(ray[i].x, ray[i].y)) ++i;
  std::vector<CellIndex> slit;
  const auto solid = [&](const CellIndex& q) { return e.c.in(q.x, q.y) && e.c.occ(q.x, q.y); };
  for (; i + 2 < ray.size() && static_cast<int>(slit.size()) < len; ++i) {
    const CellIndex& q = ray[i];
    if (q.x < 1 || q.y < 1 || q.x > e.c.width() - 2 || q.y > e.c.height() - 2) break;
    if (!solid(ray[i + 1]) || !solid(ray[i + 2])) break;
    slit.push_back(q);
  }
  for (const CellIndex& q : slit) {
    const CellIndex nb[4] = {{q.x + 1, q.y}, {q.x - 1, q.y}, {q.x, q.y + 1}, {q.x, q.y - 1}};
    for (const CellIndex& n : nb)
      if (e.c.freeAt(n.x, n.y) && before.occ(n.x, n.y) && std::find(slit.begin(), slit.end(), n) == slit.end()) return;
  }
  tryEdit(e.c, slit, 0, true);
}

// Rays through every door into the walls beyond it, and rays from random free cells.
void leaks(Edit& e, const GeneratedMap& m, double area_m2) {
  const Canvas before = e.c;
  for (const Door& d : m.doors) {
    const DoorCells dc = doorCells(m.grid, d);
    const int mid = (dc.s0 + dc.s1) / 2;
    const CellIndex from = dc.vertical ? CellIndex{dc.line, mid} : CellIndex{mid, dc.line};
    if (!e.c.freeAt(from.x, from.y)) continue;
    for (int k = 0; k < 6; ++k) {
      const int side = e.rng.chance(1, 2) ? 1 : -1, across = side * 120, along = e.rng.uniform(-120, 120);
      const CellIndex to =
          dc.vertical ? CellIndex{from.x + across, from.y + along} : CellIndex{from.x + along, from.y + across};
      leakRay(e, before, from, to, e.rng.uniform(3, 12));
    }
  }
  const int n = 40 + static_cast<int>(area_m2 / 8.0);
  for (int k = 0; k < n; ++k) {
    const CellIndex p = e.randomCell();
    if (!e.c.freeAt(p.x, p.y)) continue;
    leakRay(e, before, p, {p.x + e.rng.uniform(-150, 150), p.y + e.rng.uniform(-150, 150)}, e.rng.uniform(3, 12));
  }
}

// Doors narrowed from their jambs by 1-6 cells, never below 11 cells (0.55 m) clear.
void narrowDoors(Edit& e, const GeneratedMap& m) {
  for (const Door& d : m.doors) {
    if (!e.rng.chance(3, 4)) continue;
    const DoorCells dc = doorCells(m.grid, d);
    const auto at = [&](int across, int along) {
      return dc.vertical ? CellIndex{across, along} : CellIndex{along, across};
    };
    const auto isFree = [&](int across, int along) {
      const CellIndex q = at(across, along);
      return e.c.freeAt(q.x, q.y);
    };
    const int mid = (dc.s0 + dc.s1) / 2;
    if (!isFree(dc.line, mid)) continue;
    int ra = mid, rb = mid;
    while (isFree(dc.line, ra - 1)) --ra;
    while (isFree(dc.line, rb + 1)) ++rb;
    const int w = rb - ra + 1;
    if (w <= 11 || w > 40) continue;  // already at the least width, or not a door any more
    const int k = e.rng.uniform(1, std::min(6, w - 11)), k1 = e.rng.uniform(0, k), k2 = k - k1;
    for (int a = dc.line - 1; a <= dc.line + 1; ++a) {
      for (int t = ra; t < ra + k1; ++t) e.c.set(at(a, t).x, at(a, t).y, 1);
      for (int t = rb - k2 + 1; t <= rb; ++t) e.c.set(at(a, t).x, at(a, t).y, 1);
    }
  }
}

// Every centre a 0.105 m disk reaches in `after` is one it reached in `before` or next to one:
// no edit opened a passage.
bool noNewPassage(const Canvas& before, const Canvas& after, CellIndex s) {
  const std::vector<std::uint8_t> b = reachCentres(before, s, 0.105), a = reachCentres(after, s, 0.105);
  for (int y = 1; y + 1 < after.height(); ++y)
    for (int x = 1; x + 1 < after.width(); ++x) {
      if (!a[after.idx(x, y)] || b[after.idx(x, y)]) continue;
      bool near = false;
      for (int dy = -1; dy <= 1 && !near; ++dy)
        for (int dx = -1; dx <= 1 && !near; ++dx) near = b[after.idx(x + dx, y + dy)] != 0;
      if (!near) return false;
    }
  return true;
}

void repair(Canvas& c, CellIndex s, bool thicken) {
  if (thicken) thickenWalls(c);
  fixDiagonals(c);
  keepComponent(c, s);
}

bool hasSpeckle(SlamVariant v) {
  return v == SlamVariant::Speckle || v == SlamVariant::All;
}

// One draw of the edits of `v`; false (with the reason) when the leaks opened a passage.
bool drawVariant(const GeneratedMap& clean, SlamVariant v, Rng rng, Canvas& out, std::string& why) {
  const CellIndex s = clean.grid.worldToCell(clean.start.position());
  Edit e{fromGrid(clean.grid), {}, s, rng};
  e.keep = keepMask(clean, e.c, s);
  const bool all = v == SlamVariant::All;
  const double area = clean.free_area_m2;
  if (all || v == SlamVariant::Ragged) ragged(e);
  if (all || v == SlamVariant::NarrowDoors) narrowDoors(e, clean);
  if (all || v == SlamVariant::Speckle) speckle(e, area);
  if (all || v == SlamVariant::Pillars) pillars(e, area);
  repair(e.c, s, !hasSpeckle(v));
  if (all || v == SlamVariant::Leaks) {
    const Canvas before = e.c;
    leaks(e, clean, area);
    repair(e.c, s, false);
    if (!noNewPassage(before, e.c, s)) {
      why = "a leak opened a passage";
      return false;
    }
  }
  out = std::move(e.c);
  return true;
}

}  // namespace

GeneratedMap applyVariant(const GeneratedMap& clean, SlamVariant v, std::uint64_t seed) {
  const std::string tag = clean.name + "/" + variantName(v);
  const auto where = [&] { return "applyVariant(" + tag + ", seed " + std::to_string(seed) + "): "; };
  if (clean.grid.empty()) throw InvalidParamsError(where() + "the map is empty");
  const CellIndex s = clean.grid.worldToCell(clean.start.position());
  if (!clean.grid.inBounds(s) || clean.grid(s.x, s.y) != CellState::Free)
    throw InvalidParamsError(where() + "the start is not free");
  if (v == SlamVariant::Clean) return clean;
  MapChecks checks;
  checks.wall_thickness = !hasSpeckle(v);
  checks.reach_025 = false;
  checks.min_door_width_m = 0.55;
  std::string why;
  for (std::uint64_t sub = 0; sub < 8; ++sub) {
    Canvas c;
    if (!drawVariant(clean, v, Rng(mixSeed(tag, seed, sub)), c, why)) continue;
    GeneratedMap out = clean;
    out.name = clean.name + "-" + variantName(v);
    out.variant = variantName(v);
    out.grid = toGrid(c);
    relabel(out);
    out.free_area_m2 = reachableFreeArea(out.grid, out.start.position(), 0.105);
    if (out.free_area_m2 < 0.9 * clean.free_area_m2) {
      why =
          "reachable area " + std::to_string(out.free_area_m2) + " m^2 < 90 % of " + std::to_string(clean.free_area_m2);
      continue;
    }
    const std::vector<std::string> bad = checkMap(out, checks);
    if (bad.empty()) return out;
    why = bad.front();
  }
  throw Error(where() + "every draw failed: " + why);
}

}  // namespace gvdtg::experiments
