// SPDX-License-Identifier: BSD-3-Clause
// Generates the built-in 20 m x 20 m exploration maps S1-S4 (after the paper's simulation scenes)
// as ROS map_server YAML + PGM, and the 100 m x 100 m office floor O1 of the performance benchmarks
// as YAML + PNG, deterministically: same program, same pixels.
//
//   make_maps --out DIR [--preview PNG]
//
// The scenes are drawn on the map families' canvas (src/experiments/internal/map_canvas.hpp), and
// every map is repaired and checked as a family map is before it is written (closed border, one
// 4-connected free component, no diagonal-only gaps, walls >= 2 cells thick, start clearance
// >= 0.5 m, every free region reachable by a disk of radius 0.25 m: experiments::checkMap); a map
// that fails is a bug here and the program exits 1.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "experiments/internal/map_canvas.hpp"
#include "gvdtg/common/error.hpp"
#include "gvdtg/experiments/map_families.hpp"
#include "gvdtg/io/map_io.hpp"

namespace {

namespace ex = gvdtg::experiments;
using ex::detail::Canvas;
using ex::detail::kRes;  // m/cell

constexpr int kSize = 400;                               // cells per side
constexpr double kBorderM = ex::detail::kBorder * kRes;  // outer wall thickness [m]
constexpr double kWallM = 0.15;                          // inner wall thickness [m]
constexpr double kStartClearanceM = 0.6;                 // wanted clearance at the start (>= 0.5 m required)

int toCell(double m) {
  return static_cast<int>(std::lround(m / kRes));
}

// A scene drawn in metres on the generators' cell canvas (1 = occupied, row 0 at the bottom).
class Sketch : public Canvas {
 public:
  Sketch() : Sketch(kSize) {}
  explicit Sketch(int size) : Canvas(size, size, 0) {}

  // Fills the cells of [x0, x1) x [y0, y1) metres (rounded to the grid) with `v`.
  void rect(double x0, double y0, double x1, double y1, std::uint8_t v = 1) {
    fill(toCell(std::min(x0, x1)), toCell(std::min(y0, y1)), toCell(std::max(x0, x1)), toCell(std::max(y0, y1)), v);
  }
  void clear(double x0, double y0, double x1, double y1) { rect(x0, y0, x1, y1, 0); }
  // Occupies every cell whose centre lies within r of (cx, cy) [m].
  void disk(double cx, double cy, double r) {
    for (int y = toCell(cy - r) - 1; y < toCell(cy + r) + 2; ++y)
      for (int x = toCell(cx - r) - 1; x < toCell(cx + r) + 2; ++x) {
        const double px = (x + 0.5) * kRes - cx;
        const double py = (y + 0.5) * kRes - cy;
        if (px * px + py * py <= r * r) set(x, y, 1);
      }
  }
  // A horizontal wall centred on y from x0 to x1 with door gaps [a, b) (metres).
  void wallH(double y, double x0, double x1, const std::vector<std::pair<double, double>>& doors = {},
             double t = kWallM) {
    rect(x0, y - t / 2, x1, y + t / 2);
    for (const auto& [a, b] : doors) clear(a, y - t / 2, b, y + t / 2);
  }
  void wallV(double x, double y0, double y1, const std::vector<std::pair<double, double>>& doors = {},
             double t = kWallM) {
    rect(x - t / 2, y0, x + t / 2, y1);
    for (const auto& [a, b] : doors) clear(x - t / 2, a, x + t / 2, b);
  }
};

struct MapSpec {
  std::string name;
  std::string description;
  double start_hint_x = 0, start_hint_y = 0, start_yaw = 0;
  int time_limit_s = 0;
  Sketch canvas;
  int obstacles = 0;               // randomly placed clutter (S4, O1)
  std::string image_ext = ".pgm";  // O1 is stored as PNG: 4 MB as PGM, a few tens of kB compressed
};

// ---------------------------------------------------------------------------------------------
// The four scenes.

// S1: open 20 x 20 m room with a few obstacles (boxes, round pillars, an L).
MapSpec makeS1() {
  MapSpec m{"S1", "a few obstacles in an open 20 m x 20 m room", 1.5, 1.5, 0.0, 500, {}};
  Sketch& c = m.canvas;
  c.border();
  c.rect(3.5, 4.0, 5.5, 7.0);      // box
  c.disk(10.0, 6.5, 1.0);          // round pillar
  c.rect(14.0, 2.5, 17.0, 4.0);    // low bench
  c.rect(8.0, 12.0, 12.5, 13.0);   // long bar
  c.rect(3.0, 14.0, 4.0, 18.0);    // L-shape, vertical leg
  c.rect(3.0, 14.0, 7.0, 15.0);    //          horizontal leg
  c.disk(15.5, 9.5, 1.3);          // large round obstacle
  c.rect(15.0, 15.0, 17.5, 17.5);  // box near the far corner
  return m;
}

// S2: a more complex structure - three wings separated by walls whose doors and gaps are
// narrow passages 0.6-0.8 m wide, plus clutter.
MapSpec makeS2() {
  MapSpec m{"S2", "rooms and corridors joined by narrow passages 0.6-0.8 m wide", 2.0, 2.0, 0.0, 550, {}};
  Sketch& c = m.canvas;
  c.border();
  // West wing | east wings: a wall at x = 7 with two doors.
  c.wallV(7.0, 0.0, 20.0, {{3.0, 3.7}, {14.0, 14.8}});
  // East: south and north halves split at y = 10 with two doors.
  c.wallH(10.0, 7.0, 20.0, {{10.0, 10.6}, {16.5, 17.3}});
  // North-east: a partition from the top wall with a 0.6 m slot near its foot.
  c.wallV(13.5, 12.5, 20.0, {{13.0, 13.6}});
  // South-east: two blocks forming a 0.7 m corridor between them.
  c.rect(10.0, 4.0, 13.0, 7.0);
  c.rect(13.7, 4.0, 16.5, 7.0);
  c.disk(17.8, 2.2, 0.6);
  c.rect(8.5, 1.2, 9.5, 2.4);
  // West wing: clutter and a room in the north-west corner with a 0.7 m door.
  c.wallH(15.0, 0.0, 4.5, {});
  c.wallV(4.5, 15.0, 20.0, {{16.0, 16.7}});
  c.rect(2.0, 7.0, 4.5, 8.0);
  c.disk(3.5, 11.5, 0.7);
  c.rect(5.2, 5.5, 6.0, 9.5);
  // North-east clutter.
  c.rect(9.0, 16.0, 11.5, 17.0);
  c.disk(16.8, 16.5, 0.8);
  c.rect(15.0, 12.0, 18.5, 12.8);
  return m;
}

// S3: a long wall partitions the area into a south and a north half; the halves are joined by
// two passages at opposite ends ("bidirectional passage"), so leaving one half unfinished costs a
// long return. Each half has its own structure.
MapSpec makeS3() {
  MapSpec m{"S3", "a partition wall with two passages at opposite ends joining two halves", 10.0, 2.0, M_PI / 2, 600,
            {}};
  Sketch& c = m.canvas;
  c.border();
  // The partition at y = 10 (thicker: 0.25 m), passages 0.8 m near both ends.
  c.wallH(10.0, 0.0, 20.0, {{1.2, 2.0}, {18.0, 18.8}}, 0.25);
  // South half: three bays opening to a corridor along the partition.
  c.wallV(5.0, 0.0, 7.5, {});
  c.wallV(10.0 + 3.0, 0.0, 7.5, {});
  c.wallV(16.0, 3.0, 8.5, {});
  c.rect(7.0, 4.0, 9.5, 5.0);
  c.disk(2.5, 5.0, 0.7);
  c.rect(17.5, 1.0, 18.5, 2.5);
  // North half: an inner room with two doors, pillars, and a 0.7 m slot between two blocks.
  c.wallH(15.0, 5.0, 15.0, {{6.0, 6.8}, {13.0, 13.8}});
  c.wallV(5.0, 15.0, 20.0, {});
  c.wallV(15.0, 15.0, 20.0, {{17.0, 17.8}});
  c.disk(10.0, 17.5, 0.8);
  c.rect(2.0, 12.0, 3.5, 16.5);
  c.rect(8.0, 12.0, 11.0, 13.2);
  c.rect(11.7, 12.0, 14.0, 13.2);
  c.disk(17.5, 13.0, 0.6);
  return m;
}

// A portable uniform integer in [lo, hi] from mt19937 (std distributions differ across libraries).
int uniformInt(std::mt19937& rng, int lo, int hi) {
  const std::uint32_t span = static_cast<std::uint32_t>(hi - lo + 1);
  return lo + static_cast<int>(rng() % span);
}
double uniformReal(std::mt19937& rng, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(rng()) / 4294967296.0);
}

// Places up to `attempts` boxes and pillars (0.3 m to max_m) at random inside [x0, x1) x [y0, y1)
// metres, each keeping >= 0.6 m (12 cells) from every occupied cell, so clutter can narrow but
// never close a passage; none is placed with its corner in [0, spare) x [0, spare), the open space
// around a start there. Returns how many were placed.
int clutter(Sketch& c, std::mt19937& rng, double x0, double y0, double x1, double y1, int attempts, double max_m,
            double spare = 0.0) {
  const int keep = toCell(0.6);
  int placed = 0;
  for (int attempt = 0; attempt < attempts; ++attempt) {
    const bool round = uniformInt(rng, 0, 2) == 0;
    const double w = uniformReal(rng, 0.3, max_m);
    const double h = round ? w : uniformReal(rng, 0.3, max_m);
    if (x1 - x0 <= w || y1 - y0 <= h) continue;
    const double x = uniformReal(rng, x0, x1 - w);
    const double y = uniformReal(rng, y0, y1 - h);
    if (x < spare && y < spare) continue;
    if (!c.allFree({toCell(x), toCell(y), toCell(x + w), toCell(y + h)}, keep)) continue;
    if (round)
      c.disk(x + w / 2, y + w / 2, w / 2);
    else
      c.rect(x, y, x + w, y + h);
    ++placed;
  }
  return placed;
}

// S4: an extremely complex scene - a 4 x 4 grid of 5 m rooms joined as a random maze (a spanning
// tree, hence dead ends, plus a few loops and merged rooms), every room cluttered with obstacles.
// Doors are 0.7-1.1 m; obstacles keep >= 0.6 m from everything else, so no passage is narrower.
MapSpec makeS4() {
  MapSpec m{"S4", "a maze of 16 cluttered rooms with dead ends, loops and doors 0.7-1.1 m", 2.5, 2.5, 0.0, 750, {}};
  Sketch& c = m.canvas;
  c.border();
  std::mt19937 rng(20240604u);
  constexpr int kRooms = 4;
  constexpr double kRoomM = 5.0;
  // Walls between rooms: vertical wall (i, j) between room (i, j) and (i+1, j); horizontal wall
  // (i, j) between (i, j) and (i, j+1). A wall is Solid, has a Door, or is Open (removed).
  enum class W { Solid, Door, Open };
  std::vector<W> vwall((kRooms - 1) * kRooms, W::Solid), hwall(kRooms * (kRooms - 1), W::Solid);
  auto vIdx = [](int i, int j) { return j * (kRooms - 1) + i; };
  auto hIdx = [](int i, int j) { return j * kRooms + i; };
  // Randomised depth-first spanning tree over rooms.
  std::vector<int> visited(kRooms * kRooms, 0);
  std::vector<std::pair<int, int>> stack{{0, 0}};
  visited[0] = 1;
  while (!stack.empty()) {
    auto [i, j] = stack.back();
    std::vector<int> dirs;
    const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
    for (int d = 0; d < 4; ++d) {
      const int ni = i + di[d], nj = j + dj[d];
      if (ni >= 0 && nj >= 0 && ni < kRooms && nj < kRooms && !visited[nj * kRooms + ni]) dirs.push_back(d);
    }
    if (dirs.empty()) {
      stack.pop_back();
      continue;
    }
    const int d = dirs[static_cast<std::size_t>(uniformInt(rng, 0, static_cast<int>(dirs.size()) - 1))];
    const int ni = i + di[d], nj = j + dj[d];
    if (d == 0) vwall[static_cast<std::size_t>(vIdx(i, j))] = W::Door;
    if (d == 1) vwall[static_cast<std::size_t>(vIdx(ni, j))] = W::Door;
    if (d == 2) hwall[static_cast<std::size_t>(hIdx(i, j))] = W::Door;
    if (d == 3) hwall[static_cast<std::size_t>(hIdx(i, nj))] = W::Door;
    visited[static_cast<std::size_t>(nj * kRooms + ni)] = 1;
    stack.push_back({ni, nj});
  }
  // A few extra doors (loops) and two walls removed entirely (open-plan halls).
  for (int k = 0; k < 4; ++k) {
    if (uniformInt(rng, 0, 1) == 0) {
      vwall[static_cast<std::size_t>(uniformInt(rng, 0, static_cast<int>(vwall.size()) - 1))] = W::Door;
    } else {
      hwall[static_cast<std::size_t>(uniformInt(rng, 0, static_cast<int>(hwall.size()) - 1))] = W::Door;
    }
  }
  vwall[static_cast<std::size_t>(uniformInt(rng, 0, static_cast<int>(vwall.size()) - 1))] = W::Open;
  hwall[static_cast<std::size_t>(uniformInt(rng, 0, static_cast<int>(hwall.size()) - 1))] = W::Open;
  auto doorSpan = [&](double lo) {
    const double width = 0.7 + 0.1 * uniformInt(rng, 0, 4);  // 0.7 .. 1.1 m
    const double a = lo + 0.8 + 0.05 * uniformInt(rng, 0, static_cast<int>((kRoomM - 1.6 - width) / 0.05));
    return std::pair<double, double>{a, a + width};
  };
  for (int j = 0; j < kRooms; ++j)
    for (int i = 0; i < kRooms - 1; ++i) {
      const W w = vwall[static_cast<std::size_t>(vIdx(i, j))];
      if (w == W::Open) continue;
      const double x = (i + 1) * kRoomM, y0 = j * kRoomM, y1 = (j + 1) * kRoomM;
      if (w == W::Door)
        c.wallV(x, y0 - kWallM / 2, y1 + kWallM / 2, {doorSpan(y0)});
      else
        c.wallV(x, y0 - kWallM / 2, y1 + kWallM / 2);
    }
  for (int j = 0; j < kRooms - 1; ++j)
    for (int i = 0; i < kRooms; ++i) {
      const W w = hwall[static_cast<std::size_t>(hIdx(i, j))];
      if (w == W::Open) continue;
      const double y = (j + 1) * kRoomM, x0 = i * kRoomM, x1 = (i + 1) * kRoomM;
      if (w == W::Door)
        c.wallH(y, x0 - kWallM / 2, x1 + kWallM / 2, {doorSpan(x0)});
      else
        c.wallH(y, x0 - kWallM / 2, x1 + kWallM / 2);
    }
  // Wall stubs: in about half of the rooms a partial wall 1.5-2.5 m long juts from the middle of a
  // solid side (the border counts), making alcoves and dead ends.
  for (int j = 0; j < kRooms; ++j)
    for (int i = 0; i < kRooms; ++i) {
      if (uniformInt(rng, 0, 1) == 0 || (i == 0 && j == 0)) continue;
      const int side = uniformInt(rng, 0, 3);  // 0 west, 1 east, 2 south, 3 north
      const bool solid = side == 0   ? (i == 0 || vwall[static_cast<std::size_t>(vIdx(i - 1, j))] == W::Solid)
                         : side == 1 ? (i == kRooms - 1 || vwall[static_cast<std::size_t>(vIdx(i, j))] == W::Solid)
                         : side == 2 ? (j == 0 || hwall[static_cast<std::size_t>(hIdx(i, j - 1))] == W::Solid)
                                     : (j == kRooms - 1 || hwall[static_cast<std::size_t>(hIdx(i, j))] == W::Solid);
      if (!solid) continue;
      const double len = 1.5 + 0.25 * uniformInt(rng, 0, 4);
      const double x0 = i * kRoomM, y0 = j * kRoomM, mid = kRoomM / 2;
      if (side == 0) c.wallH(y0 + mid, x0, x0 + len);
      if (side == 1) c.wallH(y0 + mid, x0 + kRoomM - len, x0 + kRoomM);
      if (side == 2) c.wallV(x0 + mid, y0, y0 + len);
      if (side == 3) c.wallV(x0 + mid, y0 + kRoomM - len, y0 + kRoomM);
    }
  // Clutter everywhere but in the open space around the start.
  m.obstacles += clutter(c, rng, 0.2, 0.2, 19.8, 19.8, 2000, 1.8, 4.0);
  return m;
}

// O1: a 100 m x 100 m office floor (2000 x 2000 cells) for the performance benchmarks. Two
// east-west and two north-south corridors 2.4 m wide cut the floor into 3 x 3 blocks. The centre
// block is an open-plan hall with a grid of pillars and desks; every other block holds two rows of
// rooms 5-9 m wide and ~14 m deep. Each room has a door (0.8-1.2 m) to the corridor along its row
// when there is one, and a door to its east neighbour in the row; the end rooms of a row open onto
// the vertical corridor they touch, so every room is reachable. Rooms are cluttered like S4.
MapSpec makeO1() {
  constexpr int kCells = 2000;
  MapSpec m{"O1",
            "a 100 m x 100 m office floor: 4 corridors, 3 x 3 blocks of rooms and an open-plan hall",
            33.3,
            33.3,
            0.0,
            20000,
            Sketch(kCells),
            0,
            ".png"};
  Sketch& c = m.canvas;
  c.border();
  std::mt19937 rng(20261213u);
  constexpr double kSide = 100.0;
  constexpr double kCorridorM = 2.4;
  const double lines[2] = {33.3, 66.7};  // corridor centre lines (both axes)
  // Block b (0..2) spans [lo, hi) along an axis: between the border and the corridors.
  auto blockLo = [&](int b) { return b == 0 ? kBorderM : lines[b - 1] + kCorridorM / 2; };
  auto blockHi = [&](int b) { return b == 2 ? kSide - kBorderM : lines[b] - kCorridorM / 2; };
  auto door = [&](double lo, double hi) {
    const double width = 0.8 + 0.1 * uniformInt(rng, 0, 4);  // 0.8 .. 1.2 m
    const double a =
        lo + 0.6 + 0.05 * uniformInt(rng, 0, std::max(0, static_cast<int>((hi - lo - 1.2 - width) / 0.05)));
    return std::pair<double, double>{a, a + width};
  };
  for (int bj = 0; bj < 3; ++bj)
    for (int bi = 0; bi < 3; ++bi) {
      const double x0 = blockLo(bi), x1 = blockHi(bi), y0 = blockLo(bj), y1 = blockHi(bj);
      // The block's outline: walls along every corridor side (the border closes the others).
      if (bi > 0) c.wallV(x0 + kWallM / 2, y0, y1);
      if (bi < 2) c.wallV(x1 - kWallM / 2, y0, y1);
      if (bj > 0) c.wallH(y0 + kWallM / 2, x0, x1);
      if (bj < 2) c.wallH(y1 - kWallM / 2, x0, x1);
      if (bi == 1 && bj == 1) {
        // Open-plan hall: wide openings on all four sides, a pillar grid and desks.
        const double mx = 0.5 * (x0 + x1), my = 0.5 * (y0 + y1);
        for (const double a : {-8.0, 0.0, 8.0}) {
          c.clear(mx + a - 1.5, y0, mx + a + 1.5, y0 + 2 * kWallM);
          c.clear(mx + a - 1.5, y1 - 2 * kWallM, mx + a + 1.5, y1);
          c.clear(x0, my + a - 1.5, x0 + 2 * kWallM, my + a + 1.5);
          c.clear(x1 - 2 * kWallM, my + a - 1.5, x1, my + a + 1.5);
        }
        for (double px = x0 + 5.0; px < x1 - 3.0; px += 6.0)
          for (double py = y0 + 5.0; py < y1 - 3.0; py += 6.0) c.rect(px - 0.25, py - 0.25, px + 0.25, py + 0.25);
        m.obstacles += clutter(c, rng, x0 + 0.5, y0 + 0.5, x1 - 0.5, y1 - 0.5, 600, 1.6);
        continue;
      }
      // Two rows of rooms split at the block's mid line.
      const double ymid = 0.5 * (y0 + y1);
      c.wallH(ymid, x0, x1);
      for (int row = 0; row < 2; ++row) {
        const double ry0 = row == 0 ? y0 : ymid, ry1 = row == 0 ? ymid : y1;
        const bool corridor_side = row == 0 ? bj > 0 : bj < 2;  // a corridor along the row's outer side
        const double wall_y = row == 0 ? y0 + kWallM / 2 : y1 - kWallM / 2;
        // Room boundaries along x.
        std::vector<double> xs{x0};
        while (x1 - xs.back() > 14.0) xs.push_back(xs.back() + 5.0 + 0.5 * uniformInt(rng, 0, 8));
        xs.push_back(x1);
        for (std::size_t r = 0; r + 1 < xs.size(); ++r) {
          const double rx0 = xs[r], rx1 = xs[r + 1];
          if (r + 1 < xs.size() - 1) c.wallV(rx1, ry0, ry1, {door(ry0 + 0.5, ry1 - 0.5)});
          if (corridor_side && uniformInt(rng, 0, 3) != 0) {
            const auto d = door(rx0, rx1);
            c.clear(d.first, wall_y - kWallM, d.second, wall_y + kWallM);
          }
          m.obstacles += clutter(c, rng, rx0 + 0.3, ry0 + 0.3, rx1 - 0.3, ry1 - 0.3, 40, 1.4);
        }
        // End rooms open onto the vertical corridor they touch.
        const double dy0 = ry0 + 0.5, dy1 = ry1 - 0.5;
        if (bi > 0) {
          const auto d = door(dy0, dy1);
          c.clear(x0, d.first, x0 + 2 * kWallM, d.second);
        }
        if (bi < 2) {
          const auto d = door(dy0, dy1);
          c.clear(x1 - 2 * kWallM, d.first, x1, d.second);
        }
      }
    }
  return m;
}

// ---------------------------------------------------------------------------------------------
// Clean-up and checks.

struct Finished {
  double start_x = 0, start_y = 0;
  double start_clearance = 0;
  double free_area_m2 = 0;
  int unreached_cells = 0;
};

[[noreturn]] void fail(const std::string& what) {
  std::cerr << "make_maps: " << what << "\n";
  std::exit(1);
}

// Repairs the scene as the map families are repaired (walls >= 2 cells, no diagonal-only gaps, one
// free component around the start) and holds it to their guarantees (experiments::checkMap).
Finished finish(MapSpec& m) {
  Canvas& c = m.canvas;
  ex::detail::thickenWalls(c);
  ex::detail::fixDiagonals(c);
  // Start: the free cell nearest the hint with clearance >= kStartClearanceM.
  const gvdtg::CellIndex hint{toCell(m.start_hint_x - kRes / 2), toCell(m.start_hint_y - kRes / 2)};
  const gvdtg::CellIndex s = ex::detail::findStart(c, hint, kStartClearanceM);
  if (s.x < 0) fail(m.name + ": no start cell with enough clearance");
  // Keep only the free component holding the start; others become occupied.
  ex::detail::keepComponent(c, s);
  ex::detail::fixDiagonals(c);
  Finished f;
  f.start_x = (s.x + 0.5) * kRes;
  f.start_y = (s.y + 0.5) * kRes;
  f.start_clearance = ex::detail::clearance(c, s, 40);
  f.free_area_m2 = static_cast<double>(std::count(c.data().begin(), c.data().end(), 0)) * kRes * kRes;
  // Checks: those of a clean family map, but O1 is 100 m wide.
  ex::GeneratedMap g;
  g.name = m.name;
  g.grid = ex::detail::toGrid(c);
  g.start = {f.start_x, f.start_y, m.start_yaw};
  g.free_area_m2 = ex::reachableFreeArea(g.grid, g.start.position(), 0.105);
  ex::MapChecks checks;
  checks.max_side_m = 100.0;
  const std::vector<std::string> bad = ex::checkMap(g, checks);
  if (!bad.empty()) fail(bad.front());
  // The free cells the 0.25 m disk misses: corner blobs of at most 40 cells (checked above).
  std::vector<int> blobs;
  ex::detail::unreachedBlobs(c, s, &blobs);
  for (const int n : blobs) f.unreached_cells += n;
  return f;
}

std::string fmt(double v, int prec) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(prec);
  o << v;
  return o.str();
}

std::string yamlText(const MapSpec& m, const Finished& f) {
  std::ostringstream y;
  y << "# " << m.name << ": " << m.description << "\n"
    << "# built-in gvdtg map, generated by tools/make_maps.cpp (do not edit by hand)\n"
    << "# " << m.canvas.width() << " x " << m.canvas.height() << " cells, free area " << fmt(f.free_area_m2, 2)
    << " m^2; start clearance " << fmt(f.start_clearance, 2) << " m\n"
    << "# pixels: 254 free, 0 occupied (no unknown)\n"
    << "image: " << m.name << m.image_ext << "\n"
    << "mode: trinary\n"
    << "resolution: 0.05\n"
    << "origin: [0.0, 0.0, 0.0]\n"
    << "negate: 0\n"
    << "occupied_thresh: 0.65\n"
    << "free_thresh: 0.196\n"
    << "start: [" << fmt(f.start_x, 3) << ", " << fmt(f.start_y, 3) << ", " << fmt(m.start_yaw, 4) << "]\n"
    << "time_limit: " << m.time_limit_s << "\n";
  return y.str();
}

// Writes the map's image and YAML into `dir`. @throw gvdtg::IoError naming the file.
void writeMap(const MapSpec& m, const Finished& f, const std::string& dir) {
  std::string pgm = gvdtg::io::mapPgm(ex::detail::toGrid(m.canvas));
  if (m.image_ext == ".png") {
    // The PGM's pixels (its last width x height bytes) as an 8-bit grey PNG, maximum compression.
    const int w = m.canvas.width(), h = m.canvas.height();
    const cv::Mat img(h, w, CV_8UC1, pgm.data() + (pgm.size() - m.canvas.data().size()));
    std::vector<std::uint8_t> png;
    if (!cv::imencode(".png", img, png, {cv::IMWRITE_PNG_COMPRESSION, 9}))
      throw gvdtg::IoError("cannot encode " + m.name + ".png");
    gvdtg::io::writeFileAtomic(dir + "/" + m.name + ".png",
                               std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
  } else {
    gvdtg::io::writeFileAtomic(dir + "/" + m.name + ".pgm", pgm);
  }
  gvdtg::io::writeFileAtomic(dir + "/" + m.name + ".yaml", yamlText(m, f));
}

// A 2 x 2 montage of the maps with their starts (free white, occupied black, start red).
void writePreview(const std::vector<MapSpec>& maps, const std::vector<Finished>& fin, const std::string& path) {
  const int pad = 30;
  cv::Mat img(2 * (kSize + pad) + pad / 2, 2 * (kSize + pad) + pad / 2, CV_8UC3, cv::Scalar(235, 235, 235));
  for (std::size_t k = 0; k < maps.size(); ++k) {
    const int ox = pad / 2 + static_cast<int>(k % 2) * (kSize + pad);
    const int oy = pad + static_cast<int>(k / 2) * (kSize + pad);
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) {
        const std::uint8_t v = maps[k].canvas.occ(x, y) ? 40 : 255;
        img.at<cv::Vec3b>(oy + kSize - 1 - y, ox + x) = cv::Vec3b(v, v, v);
      }
    // 1 m grid ticks along the frame.
    for (int i = 0; i <= 20; ++i) {
      cv::line(img, {ox + i * 20, oy + kSize}, {ox + i * 20, oy + kSize + (i % 5 ? 3 : 7)}, cv::Scalar(0, 0, 0));
    }
    const int px = ox + static_cast<int>(fin[k].start_x / kRes);
    const int py = oy + kSize - 1 - static_cast<int>(fin[k].start_y / kRes);
    cv::circle(img, {px, py}, 6, cv::Scalar(0, 0, 220), cv::FILLED);
    const double yaw = maps[k].start_yaw;
    cv::line(img, {px, py}, {px + static_cast<int>(14 * std::cos(yaw)), py - static_cast<int>(14 * std::sin(yaw))},
             cv::Scalar(0, 0, 220), 2);
    cv::putText(img, maps[k].name + "  (" + std::to_string(maps[k].time_limit_s) + " s)", {ox, oy - 8},
                cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  if (!cv::imwrite(path, img)) fail("cannot write " + path);
}

}  // namespace

int main(int argc, char** argv) {
  std::string out_dir, preview;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc)
      out_dir = argv[++i];
    else if (a == "--preview" && i + 1 < argc)
      preview = argv[++i];
    else if (a == "--help" || a == "-h") {
      std::cout << "usage: make_maps --out DIR [--preview PNG]\n"
                   "Writes S1..S4 (.yaml + .pgm) and the 100 m office floor O1 (.yaml + .png) into DIR;\n"
                   "optionally a 2x2 preview PNG of S1..S4.\n";
      return 0;
    } else {
      std::cerr << "make_maps: unknown argument '" << a << "' (see --help)\n";
      return 2;
    }
  }
  if (out_dir.empty()) {
    std::cerr << "make_maps: --out DIR is required (see --help)\n";
    return 2;
  }
  std::vector<MapSpec> maps;
  maps.push_back(makeS1());
  maps.push_back(makeS2());
  maps.push_back(makeS3());
  maps.push_back(makeS4());
  maps.push_back(makeO1());
  std::vector<Finished> fin;
  for (auto& m : maps) {
    fin.push_back(finish(m));
    try {
      writeMap(m, fin.back(), out_dir);
    } catch (const gvdtg::Error& e) {
      fail(e.what());
    }
    std::cout << m.name << ": start (" << fin.back().start_x << ", " << fin.back().start_y << "), clearance "
              << fin.back().start_clearance << " m, free " << fin.back().free_area_m2 << " m^2, "
              << fin.back().unreached_cells << " corner cells unreached by the 0.25 m disk";
    if (m.obstacles > 0) std::cout << ", " << m.obstacles << " clutter obstacles";
    std::cout << "\n";
  }
  if (!preview.empty()) writePreview({maps.begin(), maps.begin() + 4}, {fin.begin(), fin.begin() + 4}, preview);
  return 0;
}
