// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/grid/polygon.hpp"

#include <algorithm>
#include <cmath>

#include "gvdtg/common/error.hpp"

namespace gvdtg {
namespace {

// The x of every crossing of the horizontal line at `y` with an edge of the outline. An edge
// counts when y lies in [lower end, upper end), so a vertex on the line is crossed once and a
// horizontal edge never.
std::vector<double> crossings(const std::vector<Point2>& v, double y) {
  std::vector<double> xs;
  for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
    const Point2 a = v[j], b = v[i];
    if ((a.y <= y) == (b.y <= y)) continue;
    xs.push_back(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y));
  }
  std::sort(xs.begin(), xs.end());
  return xs;
}

}  // namespace

bool insidePolygon(const std::vector<Point2>& vertices, Point2 p) {
  if (vertices.size() < 3) return false;
  const std::vector<double> xs = crossings(vertices, p.y);
  return std::count_if(xs.begin(), xs.end(), [&](double x) { return x < p.x; }) % 2 == 1;
}

std::vector<std::uint8_t> polygonCells(const OccupancyGrid& grid, const std::vector<Point2>& vertices) {
  std::vector<std::uint8_t> in(grid.size(), 0);
  if (vertices.size() < 3 || grid.empty()) return in;
  const double res = grid.resolution();
  const Point2 o = grid.origin();
  for (int y = 0; y < grid.height(); ++y) {
    const std::vector<double> xs = crossings(vertices, o.y + (y + 0.5) * res);
    // Cells whose centre x lies in [xs[k], xs[k + 1]) for even k: first x with centre >= xs[k].
    // Clamped to the grid before the cast: a vertex far off the map must not overflow an int.
    const auto column = [&](double x) {
      return static_cast<int>(std::clamp(std::ceil((x - o.x) / res - 0.5), 0.0, static_cast<double>(grid.width())));
    };
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      const int x0 = column(xs[k]);
      const int x1 = column(xs[k + 1]);
      for (int x = x0; x < x1; ++x) in[grid.index(x, y)] = 1;
    }
  }
  return in;
}

void validatePolygon(const std::vector<Point2>& vertices, const std::string& what) {
  if (vertices.size() < 3) {
    throw InvalidParamsError(what + " needs at least 3 vertices, got " + std::to_string(vertices.size()));
  }
  double twice_area = 0.0;
  for (std::size_t i = 0, j = vertices.size() - 1; i < vertices.size(); j = i++) {
    const Point2 a = vertices[j], b = vertices[i];
    if (!std::isfinite(b.x) || !std::isfinite(b.y)) {
      throw InvalidParamsError(what + ": vertex " + std::to_string(i) + " is not finite");
    }
    twice_area += a.x * b.y - b.x * a.y;
  }
  if (!(std::abs(twice_area) > 0.0)) throw InvalidParamsError(what + " encloses no area (its vertices are collinear)");
}

}  // namespace gvdtg
