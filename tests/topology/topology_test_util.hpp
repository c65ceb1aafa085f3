// SPDX-License-Identifier: BSD-3-Clause
// Shared helpers for the topology tests: handmade and random grids, GVD nodes with exact
// clearance, a dense robot-disk collision check and free-space components.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "gvdtg/grid/grid_algorithms.hpp"
#include "gvdtg/grid/occupancy_grid.hpp"
#include "gvdtg/gvd/gvd_node.hpp"

namespace gvdtg::topology::testing {

/// Rows are given top (highest y) first: '#' Occupied, '.' Free, '?' Unknown.
inline OccupancyGrid gridFromAscii(const std::vector<std::string>& rows, double res = 0.05) {
  const int h = static_cast<int>(rows.size());
  const int w = static_cast<int>(rows.front().size());
  OccupancyGrid g(w, h, res);
  for (int r = 0; r < h; ++r) {
    for (int x = 0; x < w; ++x) {
      const char ch = rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(x)];
      g(x, h - 1 - r) = ch == '#' ? CellState::Occupied : ch == '?' ? CellState::Unknown : CellState::Free;
    }
  }
  return g;
}

/// Border walls, random rectangular obstacles and (optionally) unknown patches.
inline OccupancyGrid randomMap(std::mt19937& rng, int w, int h, int obstacles, int unknown_patches = 0,
                               double res = 0.05) {
  OccupancyGrid g(w, h, res, {}, CellState::Free);
  for (int x = 0; x < w; ++x) g(x, 0) = g(x, h - 1) = CellState::Occupied;
  for (int y = 0; y < h; ++y) g(0, y) = g(w - 1, y) = CellState::Occupied;
  std::uniform_int_distribution<int> px(1, w - 2);
  std::uniform_int_distribution<int> py(1, h - 2);
  std::uniform_int_distribution<int> len(2, std::max(3, w / 4));
  std::uniform_int_distribution<int> thin(1, 3);
  std::bernoulli_distribution horizontal(0.5);
  auto stamp = [&](CellState s, int x0, int y0, int ww, int hh) {
    for (int y = y0; y < std::min(h - 1, y0 + hh); ++y) {
      for (int x = x0; x < std::min(w - 1, x0 + ww); ++x) g(x, y) = s;
    }
  };
  for (int k = 0; k < obstacles; ++k) {
    const bool hz = horizontal(rng);
    stamp(CellState::Occupied, px(rng), py(rng), hz ? len(rng) : thin(rng), hz ? thin(rng) : len(rng));
  }
  for (int k = 0; k < unknown_patches; ++k) stamp(CellState::Unknown, px(rng), py(rng), len(rng), len(rng));
  return g;
}

/// Clearance of every cell centre to the nearest non-Free cell [m] (0 for non-free cells), from
/// cv::distanceTransform (centre-to-centre distance minus half a cell).
inline std::vector<double> clearance(const OccupancyGrid& g) {
  cv::Mat free(g.height() + 2, g.width() + 2, CV_8U, cv::Scalar(0));  // 1-cell blocking border
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) free.at<std::uint8_t>(y + 1, x + 1) = g(x, y) == CellState::Free ? 255 : 0;
  }
  cv::Mat dist;
  cv::distanceTransform(free, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  std::vector<double> out(g.size(), 0.0);
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) {
      // Centre-to-centre distance minus half a cell ≈ distance to the blocking square's edge.
      const double d = dist.at<float>(y + 1, x + 1);
      out[g.index(x, y)] = d > 0.0 ? std::max(0.0, (d - 0.5) * g.resolution()) : 0.0;
    }
  }
  return out;
}

/// Up to `count` GVD nodes on distinct random free cells with clearance >= r_min_m.
inline std::vector<GvdNode> randomNodes(std::mt19937& rng, const OccupancyGrid& g, int count, double r_min_m,
                                        int first_id = 0) {
  const std::vector<double> c = clearance(g);
  std::vector<std::size_t> cand;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (c[i] >= r_min_m) cand.push_back(i);
  }
  std::shuffle(cand.begin(), cand.end(), rng);
  std::vector<GvdNode> out;
  for (std::size_t k = 0; k < cand.size() && static_cast<int>(out.size()) < count; ++k) {
    GvdNode n;
    n.id = first_id + static_cast<int>(out.size());
    n.cell = g.cellOf(cand[k]);
    n.position = g.cellToWorld(n.cell);
    n.radius_m = c[cand[k]];
    out.push_back(n);
  }
  return out;
}

inline GvdNode nodeAt(const OccupancyGrid& g, int id, int x, int y, double radius_m) {
  GvdNode n;
  n.id = id;
  n.cell = {x, y};
  n.position = g.cellToWorld(n.cell);
  n.radius_m = radius_m;
  return n;
}

/// True when a disk of radius r at every point of the polyline (sampled every res/10) overlaps no
/// Occupied, Unknown or out-of-map cell.
inline bool diskPathCollisionFree(const OccupancyGrid& g, const std::vector<Point2>& poly, double r) {
  const double res = g.resolution();
  const int reach = static_cast<int>(std::ceil(r / res)) + 1;
  auto clear = [&](Point2 p) {
    const CellIndex c = g.worldToCell(p);
    for (int y = c.y - reach; y <= c.y + reach; ++y) {
      for (int x = c.x - reach; x <= c.x + reach; ++x) {
        if (g.inBounds(x, y) && g(x, y) == CellState::Free) continue;
        const double x0 = g.origin().x + x * res;
        const double y0 = g.origin().y + y * res;
        const double dx = std::max({x0 - p.x, 0.0, p.x - (x0 + res)});
        const double dy = std::max({y0 - p.y, 0.0, p.y - (y0 + res)});
        if (dx * dx + dy * dy < r * r - 1e-12) return false;
      }
    }
    return true;
  };
  if (poly.empty()) return true;
  if (!clear(poly.front())) return false;
  for (std::size_t i = 1; i < poly.size(); ++i) {
    const double len = distance(poly[i - 1], poly[i]);
    const int steps = std::max(1, static_cast<int>(std::ceil(len / (res / 10.0))));
    for (int s = 1; s <= steps; ++s) {
      const double t = static_cast<double>(s) / steps;
      if (!clear(poly[i - 1] + t * (poly[i] - poly[i - 1]))) return false;
    }
  }
  return true;
}

/// 4-connected components of the unblocked cells of a mask (same connectivity as the grid A*'s
/// 8-connected moves without corner cutting). Blocked cells get -1.
inline std::vector<int> maskComponents(const OccupancyGrid& g, const std::vector<std::uint8_t>& blocked) {
  std::vector<int> label(g.size(), -1);
  int next = 0;
  std::vector<std::size_t> stack;
  for (std::size_t s = 0; s < g.size(); ++s) {
    if (blocked[s] || label[s] >= 0) continue;
    label[s] = next;
    stack.push_back(s);
    while (!stack.empty()) {
      const CellIndex c = g.cellOf(stack.back());
      stack.pop_back();
      const int dx[4] = {1, -1, 0, 0};
      const int dy[4] = {0, 0, 1, -1};
      for (int k = 0; k < 4; ++k) {
        const int nx = c.x + dx[k];
        const int ny = c.y + dy[k];
        if (!g.inBounds(nx, ny)) continue;
        const std::size_t ni = g.index(nx, ny);
        if (blocked[ni] || label[ni] >= 0) continue;
        label[ni] = next;
        stack.push_back(ni);
      }
    }
    ++next;
  }
  return label;
}

}  // namespace gvdtg::topology::testing
