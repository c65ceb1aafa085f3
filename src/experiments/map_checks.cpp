// SPDX-License-Identifier: BSD-3-Clause
// The guarantees of a generated map, checked on the grid as it is (not on how it was built).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "experiments/internal/map_canvas.hpp"
#include "gvdtg/experiments/map_families.hpp"

namespace gvdtg::experiments {

using namespace detail;

namespace {

std::string at(int x, int y) {
  return " at (" + std::to_string(x) + ", " + std::to_string(y) + ")";
}

// Cell-level rules: Free/Occupied only, closed border, no corner-only free pairs, walls >= 2 cells.
void checkCells(const OccupancyGrid& g, const MapChecks& ch, std::vector<std::string>& bad) {
  if (g.count(CellState::Unknown) != 0) bad.push_back(std::to_string(g.count(CellState::Unknown)) + " unknown cells");
  for (int x = 0; x < g.width(); ++x)
    if (g(x, 0) == CellState::Free || g(x, g.height() - 1) == CellState::Free) {
      bad.push_back("border open" + at(x, 0));
      break;
    }
  for (int y = 0; y < g.height(); ++y)
    if (g(0, y) == CellState::Free || g(g.width() - 1, y) == CellState::Free) {
      bad.push_back("border open" + at(0, y));
      break;
    }
  const auto f = [&](int x, int y) { return g.isFree(x, y); };
  for (int y = 0; y + 1 < g.height(); ++y)
    for (int x = 0; x + 1 < g.width(); ++x) {
      const bool a = f(x, y), b = f(x + 1, y), d = f(x, y + 1), e = f(x + 1, y + 1);
      if ((a && e && !b && !d) || (b && d && !a && !e)) {
        bad.push_back("diagonal-only gap" + at(x, y));
        return;
      }
      if (ch.wall_thickness && x > 0 && y > 0 && !f(x, y) &&
          ((f(x - 1, y) && f(x + 1, y)) || (f(x, y - 1) && f(x, y + 1)))) {
        bad.push_back("1-cell wall" + at(x, y));
        return;
      }
    }
}

// Reach rules: one component, start clearance, 0.25 m disk reach, the recorded free area.
void checkReach(const GeneratedMap& m, const MapChecks& ch, std::vector<std::string>& bad) {
  const Canvas c = fromGrid(m.grid);
  int n = 0;
  freeComponents(c, &n);
  if (n != 1) bad.push_back(std::to_string(n) + " free components (want 1)");
  const CellIndex s = m.grid.worldToCell(m.start.position());
  if (!m.grid.inBounds(s) || m.grid(s.x, s.y) != CellState::Free) {
    bad.push_back("start not on a free cell");
    return;
  }
  if (blockedMask(c, 0.5)[c.idx(s.x, s.y)] != 0) bad.push_back("start clearance below 0.5 m");
  if (ch.reach_025) {
    std::vector<int> size;
    unreachedBlobs(c, s, &size);
    const int worst = size.empty() ? 0 : *std::max_element(size.begin(), size.end());
    if (worst > 40)
      bad.push_back("a free region of " + std::to_string(worst) + " cells is out of reach of a 0.25 m disk");
  }
  const double area = reachableFreeArea(m.grid, m.start.position(), 0.105);
  if (std::abs(area - m.free_area_m2) > 1e-6)
    bad.push_back("free_area_m2 " + std::to_string(m.free_area_m2) + " != " + std::to_string(area));
}

}  // namespace

std::vector<std::string> checkMap(const GeneratedMap& m, const MapChecks& ch) {
  std::vector<std::string> bad;
  const OccupancyGrid& g = m.grid;
  if (g.empty()) {
    bad.push_back("empty grid");
  } else {
    if (std::abs(g.resolution() - kRes) > 1e-12)
      bad.push_back("resolution " + std::to_string(g.resolution()) + " != 0.05");
    const double w = g.width() * g.resolution(), h = g.height() * g.resolution();
    const double lo = ch.min_side_m - 1e-9, hi = ch.max_side_m + 1e-9;
    if (w < lo || w > hi || h < lo || h > hi) {
      std::ostringstream why;
      why << "size " << std::to_string(w) << " x " << std::to_string(h) << " m outside " << ch.min_side_m << "-"
          << ch.max_side_m << " m";
      bad.push_back(why.str());
    }
    checkCells(g, ch, bad);
    checkReach(m, ch, bad);
    for (const Door& d : m.doors) {
      const double cw = doorClearWidth(g, d);
      if (cw < ch.min_door_width_m - 1e-9)
        bad.push_back("door at (" + std::to_string(d.a.x) + ", " + std::to_string(d.a.y) + ") " + std::to_string(cw) +
                      " m wide");
    }
  }
  for (std::string& s : bad) s = m.name + ": " + s;
  return bad;
}

double reachableFreeArea(const OccupancyGrid& g, Point2 start, double radius_m) {
  const Canvas c = fromGrid(g);
  const std::vector<std::uint8_t> cover = diskReach(c, g.worldToCell(start), radius_m);
  const auto n = std::count(cover.begin(), cover.end(), std::uint8_t{1});
  return static_cast<double>(n) * g.resolution() * g.resolution();
}

namespace detail {

DoorCells doorCells(const OccupancyGrid& g, const Door& d) {
  DoorCells dc;
  dc.vertical = std::abs(d.b.x - d.a.x) < std::abs(d.b.y - d.a.y);
  const double res = g.resolution();
  const double line = dc.vertical ? (d.a.x - g.origin().x) / res : (d.a.y - g.origin().y) / res;
  dc.line = static_cast<int>(std::floor(line + 1e-6));
  const double lo = dc.vertical ? d.a.y - g.origin().y : d.a.x - g.origin().x;
  const double hi = dc.vertical ? d.b.y - g.origin().y : d.b.x - g.origin().x;
  dc.s0 = static_cast<int>(std::lround(std::min(lo, hi) / res));
  dc.s1 = static_cast<int>(std::lround(std::max(lo, hi) / res));
  return dc;
}

}  // namespace detail

double doorClearWidth(const OccupancyGrid& g, const Door& d) {
  const DoorCells dc = doorCells(g, d);
  int narrowest = -1;
  for (int off = -1; off <= 1; ++off) {
    const int across = dc.line + off;
    int longest = 0;
    for (int t = dc.s0; t < dc.s1; ++t) {
      if (!dc.free(g, across, t)) continue;
      int a = t, b = t;
      while (dc.free(g, across, a - 1)) --a;
      while (dc.free(g, across, b + 1)) ++b;
      longest = std::max(longest, b - a + 1);
      t = b;
    }
    narrowest = narrowest < 0 ? longest : std::min(narrowest, longest);
  }
  return narrowest * g.resolution();
}

}  // namespace gvdtg::experiments
