// SPDX-License-Identifier: BSD-3-Clause
// Families of rooms and doors: offices, apartments, partitioned floors and the mixed floor.
// Everything is carved out of solid: a room or corridor is a free rectangle, the walls are the
// 3-cell gaps left between them, a door is a carved gap in such a wall.
#include <algorithm>

#include "experiments/internal/map_canvas.hpp"

namespace gvdtg::experiments::detail {
namespace {

struct Band {
  int y0, y1;
  bool corridor;
};

// Room rows and corridors from the bottom up: a room row, a corridor, a room row, repeated while
// rooms of >= 3 m depth fit; neighbouring room rows of two repeats stand back to back.
std::vector<Band> officeBands(Rng& rng, const CellRect& a) {
  const int cw = rng.uniform(32, 44);
  const int h = a.height();
  const auto depth = [&](int n) { return (h - n * (cw + 2 * kWall) - (n - 1) * kWall) / (2 * n); };
  int n = 1;
  while (depth(n + 1) >= 60) ++n;
  std::vector<Band> bands;
  if (depth(n) < 50) {  // too low for two rows: one row of rooms above a corridor
    bands.push_back({a.y0, a.y0 + cw, true});
    bands.push_back({a.y0 + cw + kWall, a.y1, false});
    return bands;
  }
  const int rd = depth(n);
  int y = a.y0;
  for (int k = 0; k < n; ++k) {
    const int j = rng.uniform(-8, 8);  // rows of one repeat differ in depth
    bands.push_back({y, y + rd + j, false});
    y += rd + j + kWall;
    bands.push_back({y, y + cw, true});
    y += cw + kWall;
    const int top = k == n - 1 ? a.y1 : y + rd - j;
    bands.push_back({y, top, false});
    y = top + kWall;
  }
  return bands;
}

// Rooms side by side in [x0, x1) × [y0, y1), each with a door in the wall at `door_wall` (the
// corridor side) and now and then a door to its neighbour; a few pieces of furniture each.
void roomRow(FloorPlan& d, Rng& rng, int x0, int x1, int y0, int y1, int door_wall) {
  int x = x0;
  while (x1 - x >= 30) {
    int w = rng.uniform(50, 90);
    if (x1 - x - w - kWall < 50) w = x1 - x;  // the rest is too narrow for one more room
    d.addRoom(w > 80 && y1 - y0 > 70 ? "meeting" : "office", {x, y0, x + w, y1});
    carveDoor(d, rng, false, door_wall, kWall, x + 4, x + w - 4, rng.uniform(16, 20));
    if (x > x0 && rng.chance(1, 4)) carveDoor(d, rng, true, x - kWall, kWall, y0 + 4, y1 - 4, rng.uniform(16, 18));
    clutter(d.c, rng, {x, y0, x + w, y1}, 6, 10, 30, kKeep);
    x += w + kWall;
  }
}

// Vertical corridors joining the horizontal ones: one, or two on wide wings.
std::vector<CellRect> connectors(Rng& rng, const CellRect& a, const std::vector<Band>& bands) {
  std::vector<CellRect> out;
  std::vector<const Band*> corr;
  for (const Band& b : bands)
    if (b.corridor) corr.push_back(&b);
  if (corr.size() < 2) return out;
  const int cw = corr.front()->y1 - corr.front()->y0;
  const int n = a.width() > 560 ? 2 : 1;
  for (int k = 0; k < n; ++k) {
    const int lo = a.x0 + a.width() * (2 * k + 1) / (4 * n), hi = a.x0 + a.width() * (2 * k + 3) / (4 * n) - cw;
    const int x = rng.uniform(lo, std::max(lo, hi));
    out.push_back({x, corr.front()->y0, x + cw, corr.back()->y1});
  }
  return out;
}

}  // namespace

std::vector<CellRect> officeWing(FloorPlan& d, Rng& rng, const CellRect& a) {
  const std::vector<Band> bands = officeBands(rng, a);
  std::vector<CellRect> corridors = connectors(rng, a, bands);
  for (const Band& b : bands)
    if (b.corridor) d.c.carve({a.x0, b.y0, a.x1, b.y1});
  for (const CellRect& c : corridors) d.c.carve(c);
  for (std::size_t i = 0; i < bands.size(); ++i) {
    const Band& b = bands[i];
    if (b.corridor) {
      corridors.push_back({a.x0, b.y0, a.x1, b.y1});
      continue;
    }
    const bool above = i + 1 < bands.size() && bands[i + 1].corridor;
    const int door_wall = above ? b.y1 : b.y0 - kWall;
    int x = a.x0;
    for (const CellRect& c : corridors) {  // connectors cut the rows they cross
      if (c.y0 > b.y0 || c.y1 < b.y1) continue;
      roomRow(d, rng, x, c.x0 - kWall, b.y0, b.y1, door_wall);
      x = c.x1 + kWall;
    }
    roomRow(d, rng, x, a.x1, b.y0, b.y1, door_wall);
  }
  // Some rooms beside a connector open onto it too.
  for (const CellRect& c : corridors) {
    if (c.width() > c.height()) continue;
    for (int k = 0; k < 4; ++k) {
      const int y = rng.uniform(c.y0, c.y1 - 30);
      if (rng.chance(1, 2))
        carveDoor(d, rng, true, c.x0 - kWall, kWall, y, y + 30, 16);
      else
        carveDoor(d, rng, true, c.x1, kWall, y, y + 30, 16);
    }
  }
  return corridors;
}

FloorPlan buildOffice(Rng& rng) {
  FloorPlan d = newPlan(rng, 24, 40, 24, 40);
  const std::vector<CellRect> corridors = officeWing(d, rng, interior(d));
  // Start in the lowest horizontal corridor (connectors come first in the list, rows bottom up).
  const CellRect& first =
      *std::find_if(corridors.begin(), corridors.end(), [](const CellRect& r) { return r.width() > r.height(); });
  d.start_hint = {rng.uniform(first.x0 + 20, first.x1 - 20), (first.y0 + first.y1) / 2};
  return d;
}

namespace {

// How a floor is split into rooms: room sides in [min_side, ...], split while a side exceeds
// max_side (and at random near the top), doors of door_lo..door_hi cells.
struct BspStyle {
  int min_side, max_side, door_lo, door_hi;
  bool always_door;    // a door across every split (else only where needed)
  int extra_door_pct;  // chance of a second door across a split
  int clutter_attempts;
  bool apartment;  // room kinds by size
};

const char* apartmentKind(const CellRect& r) {
  const double m2 = r.width() * r.height() * kRes * kRes;
  return m2 < 7.0 ? "bath" : m2 < 16.0 ? "bedroom" : "living";
}

// A room; with a hallway along one side (1 below, 2 above) it gets a door onto it.
void bspLeaf(FloorPlan& d, Rng& rng, const BspStyle& st, const CellRect& r, int hall_side) {
  d.addRoom(st.apartment ? apartmentKind(r) : "room", r);
  if (hall_side != 0)
    carveDoor(d, rng, false, hall_side == 1 ? r.y0 - kWall : r.y1, kWall, r.x0 + 4, r.x1 - 4,
              rng.uniform(st.door_lo, st.door_hi));
  clutter(d.c, rng, r, st.clutter_attempts, 12, 36, kKeep);
}

void doorsAcross(FloorPlan& d, Rng& rng, const BspStyle& st, bool vertical, int wall, int lo, int hi) {
  carveDoor(d, rng, vertical, wall, kWall, lo + 2, hi - 2, rng.uniform(st.door_lo, st.door_hi));
  if (rng.uniform(0, 99) < st.extra_door_pct)
    carveDoor(d, rng, vertical, wall, kWall, lo + 2, hi - 2, rng.uniform(st.door_lo, st.door_hi));
}

// Binary space partition of r into rooms. Doors are cut after both halves exist, so they join
// whichever rooms ended up on either side; a door across every split that needs one keeps all
// rooms connected (rooms on the hallway reach it directly).
void bsp(FloorPlan& d, Rng& rng, const BspStyle& st, const CellRect& r, int hall_side, int depth) {
  const bool can_x = r.width() >= 2 * st.min_side + kWall, can_y = r.height() >= 2 * st.min_side + kWall;
  const bool big = r.width() > st.max_side || r.height() > st.max_side;
  if (!(can_x || can_y) || !(big || (depth < 2 && rng.chance(1, 2)))) {
    bspLeaf(d, rng, st, r, hall_side);
    return;
  }
  const bool split_x = can_x && (!can_y || (r.width() >= r.height() ? rng.chance(4, 5) : rng.chance(1, 5)));
  if (split_x) {
    const int s = rng.uniform(r.x0 + st.min_side, r.x1 - st.min_side - kWall);
    bsp(d, rng, st, {r.x0, r.y0, s, r.y1}, hall_side, depth + 1);
    bsp(d, rng, st, {s + kWall, r.y0, r.x1, r.y1}, hall_side, depth + 1);
    if (hall_side == 0 || st.always_door || rng.chance(1, 4)) doorsAcross(d, rng, st, true, s, r.y0, r.y1);
  } else {
    const int s = rng.uniform(r.y0 + st.min_side, r.y1 - st.min_side - kWall);
    bsp(d, rng, st, {r.x0, r.y0, r.x1, s}, hall_side == 1 ? 1 : 0, depth + 1);
    bsp(d, rng, st, {r.x0, s + kWall, r.x1, r.y1}, hall_side == 2 ? 2 : 0, depth + 1);
    doorsAcross(d, rng, st, false, s, r.x0, r.x1);
  }
}

}  // namespace

FloorPlan buildApartment(Rng& rng) {
  FloorPlan d = newPlan(rng, 20, 30, 20, 30);
  const CellRect a = interior(d);
  const BspStyle st{50, 120, 16, 18, false, 15, 8, true};
  const int hw = rng.uniform(24, 32);
  const int hy = rng.uniform(a.y0 + 110, a.y1 - 110 - hw);
  d.c.carve({a.x0, hy, a.x1, hy + hw});
  CellRect below{a.x0, a.y0, a.x1, hy - kWall}, above{a.x0, hy + hw + kWall, a.x1, a.y1};
  // Half of the apartments have a side hallway off the main one, splitting one side in two.
  CellRect branch{};
  if (rng.chance(1, 2)) {
    const int bx = rng.uniform(a.x0 + 110, a.x1 - 110 - hw);
    const bool up = rng.chance(1, 2);
    const CellRect& side = up ? above : below;
    branch = {bx, up ? hy + hw : side.y0, bx + hw, up ? side.y1 : hy};
    d.c.carve(branch);
    const int hs = up ? 1 : 2;
    bsp(d, rng, st, {side.x0, side.y0, bx - kWall, side.y1}, hs, 0);
    bsp(d, rng, st, {bx + hw + kWall, side.y0, side.x1, side.y1}, hs, 0);
    bsp(d, rng, st, up ? below : above, up ? 2 : 1, 0);
    for (int k = 0; k < 3; ++k) {
      const int len = (branch.height() - 8) / 3, y = branch.y0 + 4 + k * len;
      carveDoor(d, rng, true, rng.chance(1, 2) ? bx - kWall : bx + hw, kWall, y, y + len, rng.uniform(16, 18));
    }
  } else {
    bsp(d, rng, st, below, 2, 0);
    bsp(d, rng, st, above, 1, 0);
  }
  d.start_hint = {rng.uniform(a.x0 + 20, a.x1 - 20), hy + hw / 2};
  return d;
}

FloorPlan buildPartitioned(Rng& rng) {
  FloorPlan d = newPlan(rng, 20, 36, 20, 36);
  const CellRect a = interior(d);
  const BspStyle st{90, 200, 12, 16, true, 30, 10, false};
  bsp(d, rng, st, a, 0, 0);
  d.start_hint = {rng.uniform(a.x0, a.x1), rng.uniform(a.y0, a.y1)};
  return d;
}

FloorPlan buildMixed(Rng& rng) {
  FloorPlan d = newPlan(rng, 32, 40, 20, 28);
  const CellRect a = interior(d);
  const int ww = rng.uniform(200, 250), pitch = rng.uniform(36, 46);
  const int mw = (rng.uniform(170, 210) + kWall) / pitch * pitch - kWall;  // whole maze cells wide
  const CellRect wing{a.x0, a.y0, a.x0 + ww, a.y1};
  const CellRect maze{a.x1 - mw, a.y0, a.x1, a.y1};
  const CellRect hall{wing.x1 + kWall, a.y0, maze.x0 - kWall, a.y1};
  const std::vector<CellRect> corridors = officeWing(d, rng, wing);
  mazeBlock(d, rng, maze, pitch);
  hallBlock(d, rng, hall, 200, rng.uniform(14, 20));
  // Every corridor of the wing that reaches the hall opens into it; the maze has two entrances.
  for (const CellRect& c : corridors)
    if (c.x1 == wing.x1 && c.width() > c.height())
      carveDoor(d, rng, true, wing.x1, kWall, c.y0, c.y1, std::min(c.height() - 4, 28));
  for (int k = 0; k < 2; ++k) {
    const int h = a.height() / 2;
    carveDoor(d, rng, true, hall.x1, kWall, a.y0 + k * h, a.y0 + (k + 1) * h, 20);
  }
  d.start_hint = {(hall.x0 + hall.x1) / 2, (hall.y0 + hall.y1) / 2};
  return d;
}

}  // namespace gvdtg::experiments::detail
