// SPDX-License-Identifier: BSD-3-Clause
// Families of open space: halls with clutter, warehouses, mazes and caves.
#include <algorithm>
#include <cstdlib>

#include "experiments/internal/map_canvas.hpp"

namespace gvdtg::experiments::detail {

void hallBlock(FloorPlan& d, Rng& rng, const CellRect& area, int attempts, int keep) {
  d.addRoom("hall", area);
  if (rng.chance(1, 2)) {  // a grid of columns
    const int step = rng.uniform(100, 140), side = rng.uniform(8, 12);
    for (int y = area.y0 + step / 2; y + side < area.y1; y += step)
      for (int x = area.x0 + step / 2; x + side < area.x1; x += step) {
        const CellRect r{x, y, x + side, y + side};
        if (d.c.allFree(r, kKeep)) d.c.block(r);
      }
  }
  const int partitions = rng.uniform(1, 4);  // free-standing partition walls
  for (int attempt = 0, placed = 0; attempt < 40 && placed < partitions; ++attempt) {
    const int len = rng.uniform(40, 120);
    const bool along_x = rng.chance(1, 2);
    const int w = along_x ? len : kWall, h = along_x ? kWall : len;
    if (area.width() <= w + 2 * kKeep || area.height() <= h + 2 * kKeep) continue;
    const int x = rng.uniform(area.x0, area.x1 - w), y = rng.uniform(area.y0, area.y1 - h);
    const CellRect r{x, y, x + w, y + h};
    if (!d.c.allFree(r, kKeep + 4)) continue;
    d.c.block(r);
    ++placed;
  }
  clutter(d.c, rng, area, attempts, 6, 36, keep);
}

FloorPlan buildHall(Rng& rng, bool dense) {
  FloorPlan d = newPlan(rng, 20, 36, 20, 36);
  const CellRect a = interior(d);
  if (dense)
    hallBlock(d, rng, a, 3000, rng.uniform(12, 15));
  else
    hallBlock(d, rng, a, rng.uniform(20, 60), rng.uniform(16, 30));
  const int corner = rng.uniform(0, 3);
  d.start_hint = {corner & 1 ? a.x1 - 30 : a.x0 + 30, corner & 2 ? a.y1 - 30 : a.y0 + 30};
  return d;
}

namespace {

// (u, v) coordinates of a warehouse: u along the racks, v across them.
struct UV {
  bool transposed;
  CellRect rect(int u0, int v0, int u1, int v1) const {
    return transposed ? CellRect{v0, u0, v1, u1} : CellRect{u0, v0, u1, v1};
  }
};

// Rows of racks across [v0, v1): single or back-to-back racks 0.8-2.2 m deep, 4-10 m long, with
// cross aisles between them and aisles 1.2-2.2 m wide between rows.
void rackRows(FloorPlan& d, Rng& rng, const UV& uv, int u0, int u1, int v0, int v1) {
  int v = v0;
  while (true) {
    const int depth = rng.uniform(16, 22) * (rng.chance(1, 3) ? 2 : 1);
    if (v + depth > v1) break;
    int u = u0 + rng.uniform(24, 60);
    while (u < u1 - 64) {
      const int end = std::min(u + rng.uniform(80, 200), u1 - 24);
      if (end - u >= 40) d.c.block(uv.rect(u, v, end, v + depth));
      u = end + rng.uniform(30, 50);
    }
    v += depth + rng.uniform(24, 44);
  }
}

}  // namespace

FloorPlan buildWarehouse(Rng& rng) {
  FloorPlan d = newPlan(rng, 24, 40, 24, 40);
  const CellRect a = interior(d);
  d.addRoom("floor", a);
  const UV uv{rng.chance(1, 2)};
  const int u0 = uv.transposed ? a.y0 : a.x0, u1 = uv.transposed ? a.y1 : a.x1;
  const int v0 = uv.transposed ? a.x0 : a.y0, v1 = uv.transposed ? a.x1 : a.y1;
  const int dock = rng.uniform(100, 140);  // an open loading area along one side
  if (rng.chance(2, 3)) {                  // a site office in a corner of the loading area
    const int ow = rng.uniform(80, 120), oh = rng.uniform(60, 80);
    d.c.block(uv.rect(u1 - ow - kWall, v0, u1 - ow, v0 + oh + kWall));
    d.c.block(uv.rect(u1 - ow - kWall, v0 + oh, u1, v0 + oh + kWall));
    d.rooms.push_back({"office", uv.rect(u1 - ow, v0, u1, v0 + oh)});
    carveDoor(d, rng, uv.transposed, v0 + oh, kWall, u1 - ow + 4, u1 - 4, rng.uniform(16, 20));
  }
  rackRows(d, rng, uv, u0, u1, v0 + dock, v1 - 24);
  clutter(d.c, rng, uv.rect(u0, v0, u1, v0 + dock), 25, 14, 24, kKeep);  // pallets
  const CellRect dock_r = uv.rect(u0, v0, u1, v0 + dock);
  d.start_hint = {(dock_r.x0 + dock_r.x1) / 2, (dock_r.y0 + dock_r.y1) / 2};
  return d;
}

void mazeBlock(FloorPlan& d, Rng& rng, const CellRect& area, int pitch) {
  const int nc = (area.width() + kWall) / pitch, nr = (area.height() + kWall) / pitch, cw = pitch - kWall;
  if (nc < 1 || nr < 1) return;
  // What is left over of the area becomes thicker outer walls, shared out on both sides.
  const int x0 = area.x0 + (area.width() + kWall - nc * pitch) / 2,
            y0 = area.y0 + (area.height() + kWall - nr * pitch) / 2;
  const auto cell = [&](int i, int j) {
    return CellRect{x0 + i * pitch, y0 + j * pitch, x0 + i * pitch + cw, y0 + j * pitch + cw};
  };
  // The wall between cell (i, j) and its east (dir 0) or north (dir 1) neighbour.
  const auto gap = [&](int i, int j, int dir) {
    const CellRect c = cell(i, j);
    return dir == 0 ? CellRect{c.x1, c.y0, c.x1 + kWall, c.y1} : CellRect{c.x0, c.y1, c.x1, c.y1 + kWall};
  };
  for (int j = 0; j < nr; ++j)
    for (int i = 0; i < nc; ++i) d.c.carve(cell(i, j));
  // Randomised depth-first spanning tree: every cell reachable, with dead ends.
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(nc * nr), 0);
  std::vector<int> stack{0};
  seen[0] = 1;
  while (!stack.empty()) {
    const int i = stack.back() % nc, j = stack.back() / nc;
    const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
    int opts[4], n = 0;
    for (int k = 0; k < 4; ++k) {
      const int ni = i + di[k], nj = j + dj[k];
      if (ni >= 0 && nj >= 0 && ni < nc && nj < nr && !seen[static_cast<std::size_t>(nj * nc + ni)]) opts[n++] = k;
    }
    if (n == 0) {
      stack.pop_back();
      continue;
    }
    const int k = opts[rng.uniform(0, n - 1)], ni = i + di[k], nj = j + dj[k];
    d.c.carve(k == 0 ? gap(i, j, 0) : k == 1 ? gap(ni, nj, 0) : k == 2 ? gap(i, j, 1) : gap(ni, nj, 1));
    seen[static_cast<std::size_t>(nj * nc + ni)] = 1;
    stack.push_back(nj * nc + ni);
  }
  // Loops: a few more walls open; chambers: 2 x 2 blocks of cells merged.
  for (int j = 0; j < nr; ++j)
    for (int i = 0; i < nc; ++i) {
      if (i + 1 < nc && rng.chance(1, 10)) d.c.carve(gap(i, j, 0));
      if (j + 1 < nr && rng.chance(1, 10)) d.c.carve(gap(i, j, 1));
    }
  const int chambers = nc > 2 && nr > 2 ? rng.uniform(1, 3) : 0;
  for (int k = 0; k < chambers; ++k) {
    const int i = rng.uniform(0, nc - 2), j = rng.uniform(0, nr - 2);
    d.addRoom("chamber", {cell(i, j).x0, cell(i, j).y0, cell(i + 1, j + 1).x1, cell(i + 1, j + 1).y1});
  }
}

FloorPlan buildMaze(Rng& rng) {
  FloorPlan d = newPlan(rng, 20, 28, 20, 28);
  const int pitch = rng.uniform(36, 50);
  // The smallest whole number of maze cells that is at least the drawn side (and >= 20 m).
  const auto fit = [&](int side) {
    int n = (side - 2 * kBorder + kWall + pitch - 1) / pitch;
    while (n * pitch - kWall + 2 * kBorder < 400) ++n;
    return n * pitch - kWall + 2 * kBorder;
  };
  d.c = Canvas(fit(d.c.width()), fit(d.c.height()), 1);
  mazeBlock(d, rng, interior(d), pitch);
  d.start_hint = {d.c.width() / 2, d.c.height() / 2};
  return d;
}

namespace {

// A coarse cave: random fill, then the 4-5 rule of cellular automata (a cell becomes rock when
// at least 5 of the 9 cells around it are rock). 1 = rock.
std::vector<std::uint8_t> caveAutomaton(Rng& rng, int gw, int gh) {
  std::vector<std::uint8_t> g(static_cast<std::size_t>(gw * gh), 1);
  const int p = rng.uniform(42, 47);
  for (int j = 1; j + 1 < gh; ++j)
    for (int i = 1; i + 1 < gw; ++i) g[static_cast<std::size_t>(j * gw + i)] = rng.uniform(0, 99) < p ? 1 : 0;
  for (int it = 0; it < 5; ++it) {
    std::vector<std::uint8_t> n = g;
    for (int j = 1; j + 1 < gh; ++j)
      for (int i = 1; i + 1 < gw; ++i) {
        int rock = 0;
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) rock += g[static_cast<std::size_t>((j + dj) * gw + i + di)];
        n[static_cast<std::size_t>(j * gw + i)] = rock >= 5 ? 1 : 0;
      }
    g.swap(n);
  }
  return g;
}

// Joins every open pocket of >= 10 coarse cells to the largest one by an L-shaped tunnel two
// cells wide; smaller pockets are filled. Returns the cell of the largest pocket nearest the middle.
CellIndex caveConnect(std::vector<std::uint8_t>& g, int gw, int gh) {
  Canvas c(gw, gh, 1);
  c.data() = g;
  int n = 0;
  const std::vector<int> label = freeComponents(c, &n);
  std::vector<int> size(static_cast<std::size_t>(n), 0), first(static_cast<std::size_t>(n), -1);
  for (std::size_t i = 0; i < label.size(); ++i)
    if (label[i] >= 0 && size[static_cast<std::size_t>(label[i])]++ == 0)
      first[static_cast<std::size_t>(label[i])] = static_cast<int>(i);
  if (n == 0) return {gw / 2, gh / 2};
  const int big = static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin());
  for (int k = 0; k < n; ++k) {
    if (k == big) continue;
    const int s = first[static_cast<std::size_t>(k)];
    if (size[static_cast<std::size_t>(k)] < 10) {
      for (std::size_t i = 0; i < label.size(); ++i)
        if (label[i] == k) g[i] = 1;
      continue;
    }
    // The nearest cell (city-block distance) of the largest pocket.
    int best = -1, best_d = 0;
    for (std::size_t i = 0; i < label.size(); ++i) {
      if (label[i] != big) continue;
      const int dd = std::abs(static_cast<int>(i) % gw - s % gw) + std::abs(static_cast<int>(i) / gw - s / gw);
      if (best < 0 || dd < best_d) best = static_cast<int>(i), best_d = dd;
    }
    int x = s % gw, y = s / gw;
    const int tx = best % gw, ty = best / gw;
    const auto open = [&](int cx, int cy) {
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx)
          if (cx + dx > 0 && cy + dy > 0 && cx + dx < gw - 1 && cy + dy < gh - 1)
            g[static_cast<std::size_t>((cy + dy) * gw + cx + dx)] = 0;
    };
    for (; x != tx; x += tx > x ? 1 : -1) open(x, y);
    for (; y != ty; y += ty > y ? 1 : -1) open(x, y);
  }
  // Start near the middle of the cave rather than at its edge.
  int best = first[static_cast<std::size_t>(big)];
  long long best_d = -1;
  for (std::size_t i = 0; i < label.size(); ++i) {
    const long long dx = static_cast<int>(i) % gw - gw / 2, dy = static_cast<int>(i) / gw - gh / 2,
                    dd = dx * dx + dy * dy;
    if (label[i] == big && (best_d < 0 || dd < best_d)) best = static_cast<int>(i), best_d = dd;
  }
  return {best % gw, best / gw};
}

// Majority filter over a (2r+1)² window: rounds the coarse steps into organic walls.
void smooth(Canvas& c, int r) {
  const int w = c.width(), h = c.height();
  std::vector<int> sum(static_cast<std::size_t>((w + 1) * (h + 1)), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      sum[static_cast<std::size_t>((y + 1) * (w + 1) + x + 1)] =
          c.data()[c.idx(x, y)] + sum[static_cast<std::size_t>(y * (w + 1) + x + 1)] +
          sum[static_cast<std::size_t>((y + 1) * (w + 1) + x)] - sum[static_cast<std::size_t>(y * (w + 1) + x)];
  const auto at = [&](int x, int y) { return sum[static_cast<std::size_t>(y * (w + 1) + x)]; };
  for (int y = r; y < h - r; ++y)
    for (int x = r; x < w - r; ++x) {
      const int occ = at(x + r + 1, y + r + 1) - at(x - r, y + r + 1) - at(x + r + 1, y - r) + at(x - r, y - r);
      c.data()[c.idx(x, y)] = 2 * occ > (2 * r + 1) * (2 * r + 1) ? 1 : 0;
    }
}

}  // namespace

FloorPlan buildCave(Rng& rng) {
  FloorPlan d = newPlan(rng, 20, 32, 20, 32);
  constexpr int k = 8;  // coarse cell: 0.4 m
  const int gw = (d.c.width() - 2 * kBorder) / k, gh = (d.c.height() - 2 * kBorder) / k;
  std::vector<std::uint8_t> g = caveAutomaton(rng, gw, gh);
  const CellIndex seed = caveConnect(g, gw, gh);
  for (int y = kBorder; y < kBorder + gh * k; ++y)
    for (int x = kBorder; x < kBorder + gw * k; ++x)
      d.c.set(x, y, g[static_cast<std::size_t>(((y - kBorder) / k) * gw + (x - kBorder) / k)]);
  smooth(d.c, 3);
  smooth(d.c, 3);
  d.c.border();
  d.rooms.push_back({"cave", interior(d)});
  d.start_hint = {kBorder + seed.x * k + k / 2, kBorder + seed.y * k + k / 2};
  return d;
}

}  // namespace gvdtg::experiments::detail
