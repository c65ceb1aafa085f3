// SPDX-License-Identifier: BSD-3-Clause
// Seeded random and adversarial explored maps for the reliability property tests, and the
// independent invariant checks (robot-disk path clearance, reachable frontiers).
#pragma once

#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "baselines/baseline_properties.hpp"
#include "gvdtg/frontier/frontier_reach.hpp"
#include "gvdtg/frontier/grid_frontiers.hpp"
#include "gvdtg/grid/grid_algorithms.hpp"
#include "sanitized.hpp"

namespace gvdtg::test {

/// `n` cases in Release, n / 10 (at least 1) under a sanitizer.
inline int scaledCount(int n) {
  return kSanitized ? std::max(1, n / 10) : n;
}

/// Resident set size of this process [bytes] (Linux /proc/self/statm), 0 if unreadable.
inline std::size_t residentBytes() {
  std::ifstream f("/proc/self/statm");
  std::size_t pages_total = 0, pages_resident = 0;
  if (!(f >> pages_total >> pages_resident)) return 0;
  return pages_resident * static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
}

/// The family of a generated grid (names appear in failure messages).
enum class GridKind {
  RandomRects,
  Noise,
  Checkerboard,
  Corridors,
  Spiral,
  AllUnknown,
  AllOccupied,
  AllFree,
  BoxedIn,
  RobotInWall,
  Tiny,
  Strip,
};
inline const char* toString(GridKind k) {
  static const char* const names[] = {"random-rects", "noise",         "checkerboard", "corridors",
                                      "spiral",       "all-unknown",   "all-occupied", "all-free",
                                      "boxed-in",     "robot-in-wall", "1x1",          "1x20000"};
  return names[static_cast<int>(k)];
}
inline constexpr int kGridKinds = 12;

/// An explored map, the ground truth behind its unknown cells and where the robot stands.
struct Scenario {
  GridKind kind = GridKind::RandomRects;
  OccupancyGrid explored;
  OccupancyGrid truth;
  Pose2 robot;
  std::string describe() const {
    return std::string(toString(kind)) + " " + std::to_string(explored.width()) + "x" +
           std::to_string(explored.height()) + " robot (" + std::to_string(robot.x) + ", " + std::to_string(robot.y) +
           ")";
  }
};

class ScenarioGenerator {
 public:
  explicit ScenarioGenerator(std::uint64_t seed) : rng_(static_cast<std::mt19937::result_type>(seed)) {}

  int uni(int lo, int hi) { return lo + static_cast<int>(rng_() % static_cast<unsigned>(hi - lo + 1)); }
  double unit() { return std::uniform_real_distribution<double>(0.0, 1.0)(rng_); }
  std::mt19937& rng() { return rng_; }

  Scenario make(GridKind kind) {
    Scenario s;
    s.kind = kind;
    const double res = unit() < 0.5 ? 0.05 : 0.1;
    switch (kind) {
      case GridKind::RandomRects:
        s.truth = randomExploredMap(rng_, uni(20, 64), uni(20, 64));
        break;
      case GridKind::Noise: {
        s.truth = OccupancyGrid(uni(8, 48), uni(8, 48), res, {}, CellState::Free);
        const double p_occ = 0.05 + 0.4 * unit();
        for (std::size_t i = 0; i < s.truth.size(); ++i) {
          if (unit() < p_occ) s.truth[i] = CellState::Occupied;
        }
        break;
      }
      case GridKind::Checkerboard: {
        const int period = uni(1, 4);
        s.truth = OccupancyGrid(uni(8, 48), uni(8, 48), res, {}, CellState::Free);
        for (int y = 0; y < s.truth.height(); ++y)
          for (int x = 0; x < s.truth.width(); ++x)
            if (((x / period) + (y / period)) % 2 == 1) s.truth(x, y) = CellState::Occupied;
        break;
      }
      case GridKind::Corridors:
        s.truth = corridorMaze(res);
        break;
      case GridKind::Spiral:
        s.truth = spiral(res);
        break;
      case GridKind::AllUnknown:
        s.truth = OccupancyGrid(uni(1, 40), uni(1, 40), res, {}, CellState::Unknown);
        break;
      case GridKind::AllOccupied:
        s.truth = OccupancyGrid(uni(1, 40), uni(1, 40), res, {}, CellState::Occupied);
        break;
      case GridKind::AllFree:
        s.truth = OccupancyGrid(uni(1, 40), uni(1, 40), res, {}, CellState::Free);
        break;
      case GridKind::BoxedIn: {
        s.truth = walledGrid(uni(16, 48), uni(16, 48), res);
        fillRect(s.truth, 1, 1, s.truth.width() / 3, s.truth.height() / 3, CellState::Unknown);
        const int inner = uni(0, 5);
        const int cx = uni(inner + 2, s.truth.width() - inner - 3), cy = uni(inner + 2, s.truth.height() - inner - 3);
        fillRect(s.truth, cx - inner - 1, cy - inner - 1, cx + inner + 2, cy + inner + 2, CellState::Occupied);
        fillRect(s.truth, cx - inner, cy - inner, cx + inner + 1, cy + inner + 1, CellState::Free);
        s.robot = {s.truth.cellToWorld(cx, cy).x, s.truth.cellToWorld(cx, cy).y, 0.0};
        s.explored = s.truth;
        return s;
      }
      case GridKind::RobotInWall: {
        s.truth = randomExploredMap(rng_, uni(16, 48), uni(16, 48));
        const CellIndex c{uni(1, s.truth.width() - 2), uni(1, s.truth.height() - 2)};
        fillRect(s.truth, c.x - 1, c.y - 1, c.x + 2, c.y + 2, CellState::Occupied);
        s.explored = s.truth;
        const Point2 p = s.truth.cellToWorld(c);
        s.robot = {p.x, p.y, 0.0};
        return s;
      }
      case GridKind::Tiny:
        s.truth = OccupancyGrid(1, 1, res, {}, static_cast<CellState>(uni(0, 2)));
        break;
      case GridKind::Strip: {
        const bool wide = unit() < 0.5;
        s.truth = OccupancyGrid(wide ? 20000 : 1, wide ? 1 : 20000, 0.05, {}, CellState::Free);
        for (std::size_t i = 0; i < s.truth.size(); ++i) {
          if (unit() < 0.002) s.truth[i] = CellState::Occupied;
        }
        break;
      }
    }
    s.explored = s.truth;
    // Hide part of the truth: a few unknown rectangles (none for the all-* maps).
    if (kind != GridKind::AllUnknown && kind != GridKind::AllOccupied && kind != GridKind::AllFree &&
        s.truth.size() > 1) {
      const int holes = uni(0, 4);
      for (int k = 0; k < holes; ++k) {
        const int x = uni(0, s.truth.width() - 1), y = uni(0, s.truth.height() - 1);
        fillRect(s.explored, x, y, x + uni(1, std::max(1, s.truth.width() / 2)),
                 y + uni(1, std::max(1, s.truth.height() / 2)), CellState::Unknown);
      }
    }
    s.robot = robotPose(s.explored);
    return s;
  }

 private:
  // Mostly on a cell clear for a 0.105 m disk, sometimes on any cell, rarely off the map.
  Pose2 robotPose(const OccupancyGrid& g) {
    const double yaw = -3.0 + 6.0 * unit();
    const double roll = unit();
    if (roll < 0.05) return {-0.3, g.height() * g.resolution() * unit(), yaw};
    if (roll < 0.75) {
      const CellIndex c = randomClearCell(rng_, g, 0.105);
      if (c.x >= 0) {
        const Point2 p = g.cellToWorld(c);
        return {p.x, p.y, yaw};
      }
    }
    return {g.width() * g.resolution() * unit(), g.height() * g.resolution() * unit(), yaw};
  }

  // Occupied grid with random-walk corridors of width 1..3 cells.
  OccupancyGrid corridorMaze(double res) {
    OccupancyGrid g(uni(12, 64), uni(12, 64), res, {}, CellState::Occupied);
    const int width = uni(1, 3);
    int x = uni(1, g.width() - 2), y = uni(1, g.height() - 2);
    for (int step = 0; step < 40; ++step) {
      const int dir = uni(0, 3), len = uni(2, 12);
      for (int k = 0; k < len; ++k) {
        x = std::clamp(x + (dir == 0) - (dir == 1), 1, g.width() - 2);
        y = std::clamp(y + (dir == 2) - (dir == 3), 1, g.height() - 2);
        fillRect(g, x, y, x + width, y + width, CellState::Free);
      }
    }
    return g;
  }

  // Nested square walls, each with one gap on alternating sides: a spiral-like labyrinth.
  OccupancyGrid spiral(double res) {
    const int n = uni(12, 64);
    const int gap = uni(1, 4);
    OccupancyGrid g(n, n, res, {}, CellState::Free);
    int k = 0;
    for (int d = 0; 2 * d < n; d += gap + 1, ++k) {
      fillRect(g, d, d, n - d, d + 1, CellState::Occupied);
      fillRect(g, d, n - d - 1, n - d, n - d, CellState::Occupied);
      fillRect(g, d, d, d + 1, n - d, CellState::Occupied);
      fillRect(g, n - d - 1, d, n - d, n - d, CellState::Occupied);
      const int mid = n / 2;
      if (k % 2 == 0)
        fillRect(g, d, mid, d + 1, mid + gap, CellState::Free);
      else
        fillRect(g, n - d - 1, mid - gap, n - d, mid, CellState::Free);
    }
    return g;
  }

  std::mt19937 rng_;
};

/// Robot-disk clearance of a plan's path. `band_m` is the planner's own clearance (its inflation
/// radius, > radius_m). From the first path point whose disk of band_m touches no Occupied/Unknown
/// cell, every later segment must keep the robot disk (radius_m) clear (continuous check, 5 mm
/// steps). Before it — the robot starts inside the band, or even in a wall cell — the segments
/// must cross only Free cells (supercover between the cells of their ends; the robot's own cell
/// is exempt): the robot leaves the band over known-free cells.
inline ::testing::AssertionResult robotPathSafe(const OccupancyGrid& g, const std::vector<Point2>& path,
                                                double radius_m, double band_m) {
  std::size_t first_clear = path.size();
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (diskClear(g, path[i], band_m)) {
      first_clear = i;
      break;
    }
  }
  if (path.empty()) return ::testing::AssertionSuccess();
  const CellIndex start = g.worldToCell(path.front());
  for (std::size_t i = 0; i + 1 < path.size() && i < first_clear; ++i) {
    const bool ok = forEachSupercoverCell(g.worldToCell(path[i]), g.worldToCell(path[i + 1]), [&](int x, int y) {
      return CellIndex{x, y} == start || g.isFree(x, y);
    });
    if (!ok) {
      return ::testing::AssertionFailure()
             << "segment " << i << " (" << path[i].x << ", " << path[i].y << ") -> (" << path[i + 1].x << ", "
             << path[i + 1].y << ") crosses a non-free cell while leaving the clearance band";
    }
  }
  if (first_clear >= path.size()) return ::testing::AssertionSuccess();
  const std::vector<Point2> tail(path.begin() + static_cast<std::ptrdiff_t>(first_clear), path.end());
  return pathClear(g, tail, radius_m);
}

using frontier::FrontierReach;

/// ASCII picture of the cells within `rad` of `p` (top row first; '#' occupied, '?' unknown,
/// '.' free, 'R' the cell of p, digits: path points by index mod 10), for failure messages.
inline std::string asciiAround(const OccupancyGrid& g, Point2 p, int rad, const std::vector<Point2>& path = {}) {
  const CellIndex c = g.worldToCell(p);
  std::string out;
  for (int y = c.y + rad; y >= c.y - rad; --y) {
    for (int x = c.x - rad; x <= c.x + rad; ++x) {
      char ch = !g.inBounds(x, y)                ? ' '
                : g(x, y) == CellState::Occupied ? '#'
                : g(x, y) == CellState::Unknown  ? '?'
                                                 : '.';
      for (std::size_t i = 0; i < path.size(); ++i)
        if (g.worldToCell(path[i]) == CellIndex{x, y}) ch = static_cast<char>('0' + i % 10);
      if (CellIndex{x, y} == c) ch = 'R';
      out += ch;
    }
    out += '\n';
  }
  return out;
}

/// Reveals the truth in a square of `rad` cells around `p` (a crude sensor for multi-cycle runs).
inline void reveal(OccupancyGrid& explored, const OccupancyGrid& truth, Point2 p, int rad) {
  const CellIndex c = explored.worldToCell(p);
  for (int y = std::max(0, c.y - rad); y <= std::min(explored.height() - 1, c.y + rad); ++y)
    for (int x = std::max(0, c.x - rad); x <= std::min(explored.width() - 1, c.x + rad); ++x)
      if (explored(x, y) == CellState::Unknown) explored(x, y) = truth(x, y);
}

}  // namespace gvdtg::test
